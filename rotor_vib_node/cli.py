"""``rotor-vib``: the one entry point for offline work.

Each sub-command is a function ``(args) -> int`` registered in :data:`COMMANDS` with its argument
set-up. Errors meant for the user (:class:`~rotor_vib_node.errors.RotorVibError`, a missing file)
are printed as one line on stderr with exit code 2, never as a traceback.
"""
from __future__ import annotations

import argparse
import sys
from typing import Callable

from . import __version__
from .errors import RotorVibError

# name -> (help, add_arguments(parser), run(args) -> exit code)
COMMANDS: dict[str, tuple[str, Callable[[argparse.ArgumentParser], None], Callable[[argparse.Namespace], int]]] = {}


def command(name: str, help_text: str, add_arguments: Callable[[argparse.ArgumentParser], None]):
    """Register ``run`` as the sub-command ``name``."""
    def register(run: Callable[[argparse.Namespace], int]):
        COMMANDS[name] = (help_text, add_arguments, run)
        return run
    return register


def build_parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(prog="rotor-vib", description=__doc__.splitlines()[0])
    parser.add_argument("--version", action="version", version=f"rotor-vib {__version__}")
    sub = parser.add_subparsers(dest="command", metavar="COMMAND")
    for name, (help_text, add_arguments, run) in COMMANDS.items():
        p = sub.add_parser(name, help=help_text, description=help_text)
        add_arguments(p)
        p.set_defaults(run=run)
    return parser


def main(argv: list[str] | None = None) -> int:
    parser = build_parser()
    args = parser.parse_args(argv)
    if not getattr(args, "run", None):
        parser.print_help()
        return 1
    try:
        return int(args.run(args) or 0)
    except (RotorVibError, FileNotFoundError, IsADirectoryError, PermissionError) as err:
        print(f"rotor-vib {args.command}: error: {err}", file=sys.stderr)
        return 2
    except KeyboardInterrupt:
        print(f"rotor-vib {args.command}: interrupted", file=sys.stderr)
        return 130


if __name__ == "__main__":
    sys.exit(main())
