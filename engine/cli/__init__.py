"""The engine's command line: ``reconfig <command> ...`` (also ``python -m engine``).

Each command lives in a module of :mod:`engine.cli.commands` that defines
``register(subparsers)``; the module's parser sets ``func(args) -> int``. Errors meant
for the user (:class:`engine.errors.ReconfigError`) are printed as one message and exit
with status 2, never as a traceback; so are OS errors (a file that cannot be written).
"""

from __future__ import annotations

import argparse
import importlib
import pkgutil
import sys

from .. import __version__
from ..errors import Cancelled, ReconfigError
from .setting_flags import in_flags


def build_parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(
        prog="reconfig",
        description="Design reconfigurable garments: one set of flat panels for two garments.",
    )
    parser.add_argument("--version", action="version", version=f"reconfig {__version__}")
    sub = parser.add_subparsers(dest="command", metavar="COMMAND")
    from . import commands

    for info in sorted(pkgutil.iter_modules(commands.__path__), key=lambda m: m.name):
        module = importlib.import_module(f"{commands.__name__}.{info.name}")
        if hasattr(module, "register"):
            module.register(sub)
    return parser


def main(argv: list[str] | None = None) -> int:
    parser = build_parser()
    args = parser.parse_args(argv)
    if not getattr(args, "func", None):
        parser.print_help()
        return 2
    try:
        return int(args.func(args) or 0)
    except Cancelled:
        print("reconfig: cancelled", file=sys.stderr)
        return 130
    except KeyboardInterrupt:
        print("reconfig: interrupted", file=sys.stderr)
        return 130
    except ReconfigError as exc:
        # the engine names settings ("a larger segment_budget"); here they are flags
        print(f"reconfig: {in_flags(args, str(exc))}", file=sys.stderr)
        return 2
    except OSError as exc:
        # Outputs are checked before the work (engine.files.output_paths); this is the disk
        # filling up or a folder vanishing meanwhile: still one line, never a traceback.
        from ..files.output_paths import os_error_message

        print(f"reconfig: {os_error_message(exc)}", file=sys.stderr)
        return 2


if __name__ == "__main__":
    sys.exit(main())
