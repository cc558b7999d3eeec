"""``python app.py check-lessons [PATH…]``: validate lesson files for their authors.

Besides loading each file strictly, it checks what only running an exercise shows: that the
solution meets the goal and that the initial state does not (an exercise solved before the
student touches it teaches nothing). One line per problem, in the ``file: step N: key:
message`` form editors can jump to; exit status 2 when anything is wrong, so it can gate CI.
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

from cli import SUMMARIES
from state.lessons import (
    SHIPPED_LESSONS_DIR,
    Lesson,
    LessonLoadFailure,
    display_path,
    load_lesson_files,
)

EXIT_OK = 0
EXIT_PROBLEMS = 2

DESCRIPTION = (
    "Validate lesson files: strict schema, both languages, the stack notation, and for each "
    "exercise that its solution solves it and its initial state does not. PATH is a lesson "
    "file or a directory of them (default: the shipped lessons)."
)


def add_parser(subparsers) -> argparse.ArgumentParser:
    parser = subparsers.add_parser(
        "check-lessons",
        help=SUMMARIES["check-lessons"],
        description=DESCRIPTION,
    )
    _arguments(parser)
    parser.set_defaults(func=run)
    return parser


def _arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument(
        "paths",
        nargs="*",
        metavar="PATH",
        help=f"lesson files or directories (default: {display_path(SHIPPED_LESSONS_DIR)})",
    )


def run(args: argparse.Namespace) -> int:
    out = sys.stdout
    paths = [Path(p) for p in (args.paths or [SHIPPED_LESSONS_DIR])]
    problems: list[str] = []
    files: list[Path] = []
    for path in paths:
        if path.is_dir():
            found = sorted(path.glob("*.toml"))
            if not found:
                problems.append(f"{display_path(path)}: no lesson files (*.toml) in this folder")
            files.extend(found)
        elif path.exists():
            files.append(path)
        else:
            problems.append(f"{display_path(path)}: no such file or folder")
    # The same file named twice (a folder and a file in it) must not look like a duplicate id.
    unique = list(dict.fromkeys(p.resolve() for p in files))
    entries = load_lesson_files(unique, verify=True)
    lessons = [e for e in entries if isinstance(e, Lesson)]
    failures = [e for e in entries if isinstance(e, LessonLoadFailure)]
    for failure in sorted(failures, key=lambda f: str(f.path)):
        problems.extend(str(e) for e in failure.errors)
    for line in problems:
        print(line, file=out)
    exercises = sum(len(lesson.exercises) for lesson in lessons)
    if problems:
        bad = len(failures)
        noun = "problem" if len(problems) == 1 else "problems"
        print(
            f"{len(problems)} {noun} in {bad} of {len(entries)} lesson files",
            file=out,
        )
        return EXIT_PROBLEMS
    noun = "lesson" if len(lessons) == 1 else "lessons"
    ex_noun = "exercise" if exercises == 1 else "exercises"
    print(f"{len(lessons)} {noun}, {exercises} {ex_noun}: all good", file=out)
    return EXIT_OK


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(prog="check-lessons", description=DESCRIPTION)
    _arguments(parser)
    return run(parser.parse_args(argv))


if __name__ == "__main__":
    sys.exit(main())
