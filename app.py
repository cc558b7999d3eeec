"""TransformLab: geometric transformations in 2D and 3D, for students of computer graphics.

``python app.py`` opens the GUI; sub-commands work on the command line:

    python app.py compose "T(3,2) R(90deg) T(-3,-2)" --points "(2,2) (4,2) (2,3)"
    python app.py quat "rotate(R(120, 1, 1, 1), V(1, 2, 3))"
    python app.py check-lessons [PATH ...]
    python app.py lesson lessons/<file>.toml [--step N]
    python app.py screenshot [LESSON ...] [--out DIR]
    python app.py grade LESSON [--step N] FILE.tlab ... | --answer TEXT
"""

from __future__ import annotations

import argparse
import importlib
import sys

from about import APP_NAME, version

# Sub-command name -> module with add_parser(subparsers) and run(args) -> int.
# Imported only when used, so the GUI does not pay for the command line.
SUBCOMMANDS = {
    "compose": "cli.compose",
    "quat": "cli.quat",
    "check-lessons": "cli.check_lessons",
    "lesson": "cli.lesson",
    "screenshot": "cli.screenshot",
    "grade": "cli.grade",
}


def _gui_arguments(parser: argparse.ArgumentParser) -> None:
    # Lab ids are not imported here (that would import the labs for --help); the window
    # checks them and says which exist.
    parser.add_argument(
        "--lab", metavar="LAB", help="open this lab: workbench2d (default), workbench3d, ..."
    )
    parser.add_argument(
        "--stack", help='open the workbench with this stack, e.g. "T(3,2) R(90deg)"'
    )
    parser.add_argument("--shape", help="with --stack: the workbench's shape, e.g. letter_f")
    parser.add_argument(
        "--euler", metavar="E(SEQ, a, b, c)", help="open the gimbal lab at these Euler angles"
    )
    parser.add_argument(
        "--quat", metavar="Q(w, x, y, z)", help="open the quaternion lab at this quaternion"
    )
    parser.add_argument("--lang", choices=("cs", "en"), help="language of the UI and the lessons")
    parser.add_argument("--open", metavar="FILE", help="open a saved workbench (.tlab)")


class _VersionAction(argparse.Action):
    """--version, looked up only when asked for (reading the package metadata is slow)."""

    def __init__(self, option_strings, dest=argparse.SUPPRESS, **kwargs):
        kwargs.setdefault("help", "show the program's version number and exit")
        super().__init__(option_strings, dest, nargs=0, default=argparse.SUPPRESS, **kwargs)

    def __call__(self, parser, namespace, values, option_string=None):
        print(f"{APP_NAME} {version()}")  # on stdout, as argparse's own version action
        parser.exit()


def build_parser(only: str | None = None) -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(
        prog="transformlab",
        description="Geometric transformations in 2D and 3D: matrices, composition, "
        "Euler angles, quaternions.",
    )
    parser.add_argument("--version", action=_VersionAction)
    _gui_arguments(parser)
    sub = parser.add_subparsers(dest="command", metavar="COMMAND")
    for name, module_name in SUBCOMMANDS.items():
        if only is not None and name != only:
            # Still list it in --help, without importing its module.
            sub.add_parser(name, add_help=False)
            continue
        importlib.import_module(module_name).add_parser(sub)
    return parser


# Options of the GUI that take a value: "--lang cs quat ..." names the command after them.
_VALUED_OPTIONS = ("--lab", "--stack", "--lang", "--open")


def _command(argv: list[str]) -> str | None:
    skip = False
    for arg in argv:
        if skip:
            skip = False
        elif arg in _VALUED_OPTIONS:
            skip = True
        elif not arg.startswith("-"):
            return arg if arg in SUBCOMMANDS else None
    return None


def main(argv: list[str] | None = None) -> int:
    argv = list(sys.argv[1:] if argv is None else argv)
    command = _command(argv)
    parser = build_parser(only=command or "")
    args = parser.parse_args(argv)
    if args.command:
        module = importlib.import_module(SUBCOMMANDS[args.command])
        try:
            return int(module.run(args) or 0)
        except KeyboardInterrupt:
            print(f"{parser.prog} {args.command}: interrupted", file=sys.stderr)
            return 130
    from widgets.application import run_gui

    return run_gui(args)


def build_main_window(argv: list[str] | None = None):
    """The fully built main window, without starting the event loop (tests, automation)."""
    parser = build_parser(only="")
    args = parser.parse_args(list(argv or []))
    from widgets.application import build_main_window as _build

    return _build(args)


if __name__ == "__main__":
    sys.exit(main())
