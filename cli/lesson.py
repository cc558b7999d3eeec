"""``python app.py lesson lessons/<file>.toml [--step N] [--lang cs|en]``: open the GUI at a step.

For students following a link from the course page and for authors trying the lesson they are
writing: the file need not be among the shipped lessons. Everything that can be wrong with the
command line (no such file, a lesson that does not load, a step that does not exist) is found
before any window opens and reported in one line with exit status 2.
"""

from __future__ import annotations

import argparse
import os
import sys
from pathlib import Path

from cli import SUMMARIES

EXIT_BAD_INPUT = 2

DESCRIPTION = "Open TransformLab at a step of a lesson file."


def add_parser(subparsers) -> argparse.ArgumentParser:
    parser = subparsers.add_parser("lesson", help=SUMMARIES["lesson"], description=DESCRIPTION)
    _arguments(parser)
    parser.set_defaults(func=run)
    return parser


def _arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("path", metavar="LESSON", help="a lesson file, e.g. lessons/rotation.toml")
    parser.add_argument(
        "--step", type=int, default=1, metavar="N", help="the step to open, from 1 (default 1)"
    )
    parser.add_argument(
        "--lang", choices=("cs", "en"), help="language of the UI and the lesson texts"
    )


def load(args: argparse.Namespace):
    """The lesson and step number, or a one-line reason why not (``(None, message)``)."""
    from state.lessons import LessonError, display_path, load_lesson

    path = Path(args.path)
    if not path.is_file():
        what = "is a folder, not a lesson file" if path.is_dir() else "no such lesson file"
        return None, f"{display_path(path)}: {what}"
    try:
        lesson = load_lesson(path)
    except LessonError as exc:
        more = len(exc.problems) - 1
        tail = f" (and {more} more; run `python app.py check-lessons {args.path}`)" if more else ""
        return None, f"{exc}{tail}"
    try:
        lesson.step(args.step)
    except IndexError as exc:
        return None, f"{display_path(path)}: {exc}"
    return lesson, None


def open_window(args: argparse.Namespace, lesson):
    """The main window with the player at ``args.step`` of ``lesson`` (not yet shown)."""
    from widgets.application import build_main_window
    from widgets.lessons.player import install_lesson_player

    window = build_main_window(args)
    # The step the command line asks for wins over the one the student had open last time.
    player = install_lesson_player(window, restore=False, show=True)
    player.add_lesson(lesson)
    player.open_step(lesson.id, args.step)
    return window, player


def run(args: argparse.Namespace) -> int:
    lesson, problem = load(args)
    if problem:
        print(f"transformlab lesson: {problem}", file=sys.stderr)
        return EXIT_BAD_INPUT
    from widgets.application import no_display_message

    message = no_display_message("transformlab lesson")
    if message:
        print(message, file=sys.stderr)
        return EXIT_BAD_INPUT
    try:
        window, _player = open_window(args, lesson)
    except Exception as exc:  # one line on the command line, never a traceback
        print(f"transformlab lesson: {exc}", file=sys.stderr)
        return EXIT_BAD_INPUT
    from PySide6.QtCore import QTimer
    from PySide6.QtWidgets import QApplication

    window.show()
    # Work a crash left behind is offered back here too, as at a plain start: otherwise the
    # first autosave of this session would find nothing unsaved and the work would be gone.
    window.offer_recovery()
    if os.environ.get("TRANSFORMLAB_EXIT_AFTER_PAINT"):
        QTimer.singleShot(0, lambda: (window.repaint(), QApplication.quit()))
    return QApplication.instance().exec()


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(prog="transformlab lesson", description=DESCRIPTION)
    _arguments(parser)
    return run(parser.parse_args(argv))


if __name__ == "__main__":
    sys.exit(main())
