"""Command line flags for the method's settings, described and checked by the schema
(engine.settings): a flag's help, default and range are its setting's."""

from __future__ import annotations

from typing import Optional

from ..model import Settings
from ..settings import SCHEMA, check_setting, validate

# On each parser: {dest: (flag, setting)} of its setting flags, to check them by flag name.
_FLAGS = "_setting_flags"


def add_setting(p, flag: str, name: str, dest: Optional[str] = None, help: Optional[str] = None,
                metavar: Optional[str] = None) -> None:
    """Flag ``flag`` for setting ``name``; ``dest`` other than the setting's name is a
    value the command uses itself (``reconfig layout --patches`` for one garment), checked
    against the setting's range but not put into the Settings; ``help`` where the setting's
    own would name the wrong garment or read the wrong way round (--no-mirror)."""
    spec = SCHEMA[name]
    dest = dest or name
    text = help or spec.help
    if spec.kind is bool:
        # a switch turns the default over: --symmetric on, --no-mirror off
        p.add_argument(flag, dest=dest, action="store_false" if spec.default else "store_true",
                       help=text.replace("%", "%%"))  # argparse formats help with %
    else:
        p.add_argument(flag, dest=dest, type=spec.kind, default=spec.default,
                       metavar=metavar or flag.lstrip("-").replace("-", "_").upper(),
                       help=f"{text} Default {spec.default_text()}; {spec.range_text()}.".replace("%", "%%"))
    flags = dict(p.get_default(_FLAGS) or {})
    flags[dest] = (flag, name)
    p.set_defaults(**{_FLAGS: flags})


def in_flags(args, text: str) -> str:
    """``text`` (an engine message naming settings, "try max_distortion 0.11") with every
    setting that has a flag on this command named by its flag ("--max-distortion 0.11"),
    so the advice reads as something to type. Other words are left as they are."""
    import re

    for dest, (flag, name) in getattr(args, _FLAGS, {}).items():
        if dest == name:
            text = re.sub(rf"(?<![\w-]){re.escape(name)}(?![\w-])", flag, text)
    return text


def settings_from_args(args, **fixed) -> Settings:
    """The Settings the setting flags ask for (the others at their defaults, ``fixed`` as
    given); a value out of its range is refused naming its flag, before any work."""
    values = {}
    for dest, (flag, name) in getattr(args, _FLAGS, {}).items():
        value = check_setting(name, getattr(args, dest), who=flag)
        if dest == name:
            values[name] = value
    return validate(Settings(**{**values, **fixed}))
