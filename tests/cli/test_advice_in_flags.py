"""The engine's advice names settings; on the command line it names the flags to type."""

from engine.cli import build_parser
from engine.cli.setting_flags import in_flags


def _design_args():
    return build_parser().parse_args(["design", "a.obj", "b.obj", "-o", "out"])


def test_settings_in_advice_become_the_commands_flags():
    args = _design_args()
    text = ("half of these groups would meet it at max_distortion 0.11; give garment B at least 17 patches "
            "(patches_b), or a larger segment_budget or fold_allowance")
    out = in_flags(args, text)
    assert "at --max-distortion 0.11" in out and "(--patches-b)" in out
    assert "--segment-budget or --fold-allowance" in out
    # only whole names, and only settings this command has a flag for
    assert in_flags(args, "max_distortion_x w_gap") == "max_distortion_x w_gap"


def test_every_setting_the_few_candidates_note_names_has_a_design_flag():
    args = _design_args()
    for name in ("max_distortion", "max_compression", "fold_allowance", "segment_budget", "segment_time_limit",
                 "patches_a", "patches_b"):
        assert in_flags(args, name).startswith("--"), name
