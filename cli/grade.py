"""``python app.py grade LESSON [--step N] FILE… | --answer TEXT``: check students' work.

    python app.py grade composing-transformations --step 4 homework/*.tlab
    python app.py grade lessons/rotation.toml --step 2 --answer "R(90deg)" --answer "R(-90deg)"
    python app.py grade translation --step 2 homework/*.tlab --format csv > grades.csv

Each saved file (``.tlab``, any version: ``state.files.upgrade`` migrates it) or typed work is
checked against the exercise of the step with ``state.lessons.check_step``, the check the
lesson player runs, so the teacher reads the feedback the student saw. The check works with the
step's own shape and points: a student who edited the shape is judged on the step's. It knows
labs only through their lesson kinds: ``kind.work_from_document_dict`` reads a file's document
section, ``check_step`` reads a typed ``--answer`` (a stack, or the typed answer of an
``[steps.exercise.answer]`` exercise).

Exit status: 0 when every file and answer passes; 1 when some fail; 2 when the command line
is wrong, reported in one line before anything is graded. The rule that decides between 1 and
2: what the teacher typed is the command line (an unknown lesson, a step without an exercise,
no such file, a file whose name does not end in ``.tlab``), what a student handed in is graded.
So a ``.tlab`` file that is damaged (not JSON, not a TransformLab file, a document the app
cannot open, NaN coordinates, a newer format) or saved in another lab is a FAIL line saying
why, and the others are still graded.
"""

from __future__ import annotations

import argparse
import csv
import io
import json
import math
import sys
import textwrap
from dataclasses import dataclass
from pathlib import Path

from state import files, i18n
from state.i18n import tr
from state.lessons import (
    GoalDetail,
    Lesson,
    LessonError,
    LessonNotFound,
    Step,
    WorkError,
    check_step,
    find_lessons,
)

PROG = "transformlab grade"
FORMATS = ("text", "csv", "json")
EXIT_OK, EXIT_FAILED, EXIT_BAD_INPUT = 0, 1, 2
# The keys of the lines grade gives itself, beside the lesson kinds' feedback keys.
UNREADABLE, WRONG_LAB, ERROR = "unreadable", "wrong_lab", "error"

i18n.register(
    {
        "The file cannot be graded: {reason}": "Soubor nelze ohodnotit: {reason}",
        "The answer cannot be read: {reason}.": "Odpověď nelze přečíst: {reason}.",
        "The file is from the {lab}, but step {n} is an exercise in the {step_lab}.": (
            "Soubor je z laboratoře {lab}, ale krok {n} je úloha pro laboratoř {step_lab}."
        ),
        "Internal error while checking ({error}); please report it.": (
            "Vnitřní chyba při kontrole ({error}); nahlaste ji prosím."
        ),
        "{passed} of {total} passed": "Vyhovuje: {passed}, nevyhovuje: {failed}, celkem: {total}",
    }
)

DESCRIPTION = (
    "Check students' saved files (.tlab) or typed work against an exercise of a lesson and "
    "print one line per file: PASS or FAIL with the feedback the lesson player gives. LESSON "
    "is a lesson file or a shipped lesson's id. Exit status 0 when all pass, 1 when some fail, "
    "2 when the command line is wrong."
)
EPILOG = """examples:
  transformlab grade composing-transformations --step 4 homework/*.tlab
  transformlab grade lessons/rotation.toml --step 2 --answer "R(90deg)" --answer "R(-90deg)"
  transformlab grade translation --step 2 homework/*.tlab --format csv --lang cs > grades.csv
"""


class BadInput(Exception):
    """A problem with the command line, reported in one line with exit status 2."""


@dataclass(frozen=True)
class Grade:
    """The verdict on one file or typed answer."""

    name: str  # as printed: the path as given, or the typed answer in quotes
    file: str | None
    answer: str | None
    passed: bool
    key: str  # the lesson kind's feedback key, or unreadable / wrong_lab / error
    feedback: str
    details: tuple[GoalDetail, ...] = ()


# ---- arguments ------------------------------------------------------------------------------


def add_parser(subparsers) -> argparse.ArgumentParser:
    parser = subparsers.add_parser(
        "grade",
        help="check students' saved files or typed work against an exercise",
        description=_wrapped(DESCRIPTION),
        epilog=EPILOG,
        formatter_class=argparse.RawDescriptionHelpFormatter,
    )
    _arguments(parser)
    parser.set_defaults(func=run)
    _parse_intermixed(parser)
    return parser


def _wrapped(text: str) -> str:
    # The raw formatter keeps the examples' lines, so it would not wrap the description.
    return textwrap.fill(text, width=88)


def _parse_intermixed(parser: argparse.ArgumentParser) -> None:
    """Let FILE… follow ``--step N`` (``grade LESSON --step 4 a.tlab b.tlab``).

    argparse matches positionals one run of them at a time, so files after an option would be
    "unrecognized"; the intermixed parse reads the options first and then every positional.
    The parent parser calls ``parse_known_args`` of a sub-command's parser, so that is where
    the intermixed parse goes in; it calls ``parse_known_args`` itself, hence the guard."""
    plain = parser.parse_known_args
    busy = False

    def parse_known_args(args=None, namespace=None):
        nonlocal busy
        if busy:
            return plain(args, namespace)
        busy = True
        try:
            return parser.parse_known_intermixed_args(args, namespace)
        finally:
            busy = False

    parser.parse_known_args = parse_known_args


def _arguments(p: argparse.ArgumentParser) -> None:
    p.add_argument("lesson", metavar="LESSON", help="a lesson file or a shipped lesson's id")
    p.add_argument("files", nargs="*", metavar="FILE", help="students' saved files (.tlab)")
    p.add_argument(
        "--step",
        type=int,
        metavar="N",
        help="the exercise's step, from 1 (needed unless the lesson has exactly one exercise)",
    )
    p.add_argument(
        "--answer",
        action="append",
        default=[],
        metavar="TEXT",
        help='typed work: a stack ("T(3,2) R(90deg) T(-3,-2)") or the typed answer of the '
        "exercise; may be given more than once",
    )
    p.add_argument("--format", choices=FORMATS, default="text", help="output format")
    p.add_argument(
        "--lang", choices=i18n.LANGUAGES, help="language of the feedback (default: the system's)"
    )

    def one_line_error(message: str):
        # argparse prints usage plus the message; this command's contract is one line.
        sys.stderr.write(f"{PROG}: {message}\n")
        raise SystemExit(EXIT_BAD_INPUT)

    p.error = one_line_error


def main(argv: list[str] | None = None) -> int:
    argv = list(sys.argv[1:] if argv is None else argv)
    if argv and argv[0] == "grade":
        argv = argv[1:]
    parser = argparse.ArgumentParser(
        prog=PROG,
        description=_wrapped(DESCRIPTION),
        epilog=EPILOG,
        formatter_class=argparse.RawDescriptionHelpFormatter,
    )
    _arguments(parser)
    try:
        args = parser.parse_intermixed_args(argv)
    except SystemExit as e:
        return int(e.code or 0) if not isinstance(e.code, str) else EXIT_BAD_INPUT
    return run(args)


def run(args: argparse.Namespace) -> int:
    lang = args.lang or i18n.system_language()
    before = i18n.language()
    i18n.set_language(lang)
    try:
        try:
            lesson = _lesson(args.lesson)
            step = exercise_step(lesson, args.step)
            paths = _check_sources(step, args.files, args.answer)
        except BadInput as exc:
            _write(f"{PROG}: {' '.join(str(exc).split())}\n", sys.stderr)
            return EXIT_BAD_INPUT
        grades = [grade_file(step, path, lang) for path in paths]
        grades += [grade_answer(step, text, lang) for text in args.answer]
        _output(render(grades, args.format, lang), args.format)
    finally:
        i18n.set_language(before)
    return EXIT_OK if all(g.passed for g in grades) else EXIT_FAILED


# ---- what to grade ----------------------------------------------------------------------------


def _lesson(name: str) -> Lesson:
    try:
        return find_lessons([name])[0]
    except LessonError as exc:
        more = len(exc.problems) - 1
        tail = f" (and {more} more; run `python app.py check-lessons {name}`)" if more else ""
        raise BadInput(f"{exc}{tail}") from None
    except LessonNotFound as exc:
        raise BadInput(str(exc)) from None


def exercise_step(lesson: Lesson, number: int | None) -> Step:
    """The step to grade: ``number``, or the lesson's only exercise; BadInput otherwise."""
    numbers = ", ".join(str(s.index) for s in lesson.exercises)
    if number is None:
        if len(lesson.exercises) == 1:
            return lesson.exercises[0]
        if not lesson.exercises:
            raise BadInput(f"lesson {lesson.id} has no exercises, so there is nothing to grade")
        raise BadInput(
            f"lesson {lesson.id} has {len(lesson.exercises)} exercises (steps {numbers}); "
            "choose one with --step N"
        )
    try:
        step = lesson.step(number)
    except IndexError as exc:
        raise BadInput(str(exc)) from None
    if step.exercise is None:
        where = f"the exercises are steps {numbers}" if numbers else "the lesson has none"
        raise BadInput(f"step {number} of lesson {lesson.id} has no exercise; {where}")
    return step


def _check_sources(step: Step, names: list[str], answers: list[str]) -> list[Path]:
    if not names and not answers:
        raise BadInput(
            "nothing to grade: give the students' saved files (FILE.tlab …) or their typed "
            'work with --answer "…"'
        )
    if names and step.exercise.typed:
        raise BadInput(
            f"step {step.index}'s exercise is answered by typing, and a saved file holds no "
            'typed answer; give each student\'s answer with --answer "…"'
        )
    paths = []
    for name in names:
        path = Path(name)
        if path.is_dir():
            raise BadInput(f"{name}: is a folder; give its files, e.g. {name}/*{files.SUFFIX}")
        if not path.exists():
            raise BadInput(f"{name}: no such file")
        if path.suffix.lower() != files.SUFFIX:
            raise BadInput(
                f"{name}: not a {files.SUFFIX} file (TransformLab saves work as name{files.SUFFIX})"
            )
        paths.append(path)
    return paths


# ---- grading ----------------------------------------------------------------------------------


def grade_file(step: Step, path: str | Path, lang: str) -> Grade:
    """Check a saved file against ``step``'s exercise; a damaged file is a failed grade."""
    name = str(path)

    def failed(key: str, feedback: str) -> Grade:
        return Grade(name, name, None, False, key, feedback)

    try:
        lab_id, section = files.read_document(path)
    except files.FileFormatError as exc:
        reason = str(exc).removeprefix(f"{Path(path).name}: ")
        return failed(UNREADABLE, tr("The file cannot be graded: {reason}", reason=reason))
    if lab_id != step.lab:
        from state.labs import lab_info

        text = tr(
            "The file is from the {lab}, but step {n} is an exercise in the {step_lab}.",
            lab=lab_info(lab_id).title_text(),
            n=step.index,
            step_lab=lab_info(step.lab).title_text(),
        )
        return failed(WRONG_LAB, text)
    try:
        work = step.kind.work_from_document_dict(section, step)
    except (ValueError, TypeError, KeyError, AttributeError) as exc:
        reason = exc.localized(lang) if isinstance(exc, WorkError) else str(exc)
        return failed(UNREADABLE, tr("The file cannot be graded: {reason}", reason=reason))
    return _checked(name, name, None, step, work, lang)


def grade_answer(step: Step, text: str, lang: str) -> Grade:
    """Check typed work (a stack, or the typed answer of an answer exercise)."""
    name = f'"{text}"'
    if not step.exercise.typed:
        try:
            work = step.kind.work_from_text(text, step)
        except ValueError as exc:
            reason = exc.localized(lang) if isinstance(exc, WorkError) else str(exc)
            feedback = tr("The answer cannot be read: {reason}.", reason=reason.rstrip("."))
            return Grade(name, None, text, False, UNREADABLE, feedback)
        return _checked(name, None, text, step, work, lang)
    return _checked(name, None, text, step, text, lang)


def _checked(name, file, answer, step: Step, work, lang: str) -> Grade:
    try:
        # view=None: the feedback is worded by the step's own settings (its convention),
        # which is what the player shows while the student keeps the step's view.
        result = check_step(step, work, view=None)
    except Exception as exc:  # noqa: BLE001 - one bad file must not stop the others
        text = tr(
            "Internal error while checking ({error}); please report it.",
            error=f"{type(exc).__name__}: {exc}",
        )
        return Grade(name, file, answer, False, ERROR, text)
    return Grade(
        name, file, answer, result.solved, result.key, result.message(lang), result.details
    )


# ---- output -----------------------------------------------------------------------------------


def render(grades: list[Grade], fmt: str, lang: str) -> str:
    if fmt == "json":
        return json.dumps([_jsonable(g) for g in grades], ensure_ascii=False, indent=1) + "\n"
    if fmt == "csv":
        out = io.StringIO()
        writer = csv.writer(out)  # RFC 4180: quotes where needed, CRLF line ends
        writer.writerow(["file", "passed", "key", "feedback"])
        for g in grades:
            writer.writerow([g.name, "true" if g.passed else "false", g.key, g.feedback])
        return out.getvalue()
    width = max(len(g.name) for g in grades) + 1
    lines = []
    for g in grades:
        if g.passed:
            lines.append(f"PASS  {g.name}")
        else:
            feedback = " ".join(g.feedback.split())
            lines.append(f"FAIL  {(g.name + ':').ljust(width)} {feedback}")
    passed = sum(g.passed for g in grades)
    lines.append(
        tr(
            "{passed} of {total} passed",
            passed=passed,
            failed=len(grades) - passed,
            total=len(grades),
        )
    )
    return "\n".join(lines) + "\n"


def _jsonable(g: Grade) -> dict:
    return {
        "file": g.file,
        "answer": g.answer,
        "passed": g.passed,
        "key": g.key,
        "feedback": g.feedback,
        "details": [
            {
                "name": d.name,
                "passed": d.passed,
                "distance": _number(d.distance),
                "limit": _number(d.limit),
            }
            for d in g.details
        ],
    }


def _number(x):
    # JSON has no infinity (an unreadable typed answer misses by inf): null says "no value".
    x = float(x)
    return x if math.isfinite(x) else None


def _output(text: str, fmt: str) -> None:
    if fmt == "text":
        _write(text)
        return
    # CSV and JSON are files for other programs: UTF-8 whatever the console's code page (a
    # redirect on a Czech Windows would otherwise write cp1250).
    stream = sys.stdout
    buffer = getattr(stream, "buffer", None)
    if buffer is None:
        _write(text)
        return
    stream.flush()
    buffer.write(text.encode("utf-8"))
    buffer.flush()


def _write(text: str, stream=None) -> None:
    stream = stream or sys.stdout
    try:
        stream.write(text)
    except UnicodeEncodeError:
        # A console without UTF-8 (an old Windows code page): keep the rest readable.
        enc = getattr(stream, "encoding", None) or "ascii"
        stream.write(text.encode(enc, errors="replace").decode(enc))
    stream.flush()


if __name__ == "__main__":
    sys.exit(main())
