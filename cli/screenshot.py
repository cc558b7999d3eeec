"""``python app.py screenshot``: exercise images and PDF hand-outs, without a display.

    python app.py screenshot                                   every exercise of every lesson
    python app.py screenshot rotation lessons/translation.toml --out out --lang cs
    python app.py screenshot composing-transformations --step 4 --solved --format svg
    python app.py screenshot --sheet --out handouts            one PDF per lesson
    python app.py screenshot rotation --step 2 --with-text     the task above the picture
    python app.py screenshot --stack "T(3,2) R(90deg) T(-3,-2)" --shape triangle --out fig.png

File names are deterministic: ``<lesson-id>-<NN>.<format>``, where NN is the 1-based number of
the step in its lesson, zero-padded to two digits (``rotation-02.png``), with ``-solved``
before the suffix for ``--solved``; a hand-out is ``<lesson-id>.pdf`` (``<lesson-id>-solved.pdf``).

The images are deterministic too: a fixed window size (``--size``, default 1280x800), the light
theme, the lab's default display settings apart from what the step sets, no animation, no
hover, no focus frame and no caret. An image is the whole lab, as a screen shows it; SVG and
PDF are vectors clipped like the screen (``widgets.common.export``), and an SVG declares ``--size``
in pixels. A lab whose panels need more room than ``--size`` is scaled down to fit (a warning
says so), never distorted.

``--with-text`` sets the step's title and task text above each picture (the picture grows by
their height; what is under them is the same picture as without).

A hand-out (``--sheet``) is laid out for paper instead (``cli/handout.py``): A4 portrait, one
page per exercise, the lesson's and the exercise's title, the task and its goal (in the chosen
language), the matrices the step shows typeset, the lab's figure alone at a scale that prints
its text at 10 pt or more, and a box for the answer (with ``--solved``: the solution and its
matrices). One progress line per file written.

With no DISPLAY and no QT_QPA_PLATFORM the command starts its own virtual X server (Xvfb through
PyVirtualDisplay) so OpenGL labs render; without Xvfb it falls back to Qt's offscreen platform
with a one-line warning.

Everything that can be wrong with the command line is found before the first window is made
and reported in one line with exit status 2. Exit status 1 means a shipped lesson could not be
loaded (the others were still rendered).
"""

from __future__ import annotations

import argparse
import os
import re
import sys
import tempfile
import time
from dataclasses import dataclass, field
from pathlib import Path

from cli.handout import SHEET_DPI, SHEET_MARGINS_MM
from state import i18n
from state.i18n import tr, tr_ctx

PROG = "transformlab screenshot"
EXIT_OK, EXIT_FAILED, EXIT_BAD_INPUT = 0, 1, 2
FORMATS = ("png", "svg", "pdf")
DEFAULT_SIZE = (1280, 800)
DEFAULT_OUT = "screenshots"
MIN_SIDE, MAX_SIDE = 200, 8000
SCREEN = (1920, 1080)
# Qt chatter that says nothing to a teacher running the command (offscreen/xcb without a WM).
QUIET_QT_MESSAGES = (
    "propagateSizeHints",
    "setWindowModified",
    "QOpenGLWidget is not supported",
)

DESCRIPTION = (
    "Render exercise steps of lessons as images (PNG, SVG, PDF) or as PDF hand-outs, without a "
    "display. LESSON is a lesson file or a shipped lesson's id (default: every shipped lesson)."
)


class BadInput(Exception):
    """A problem with the command line, reported in one line with exit status 2."""


def add_parser(subparsers) -> argparse.ArgumentParser:
    parser = subparsers.add_parser(
        "screenshot",
        help="render exercises as images or PDF hand-outs",
        description=DESCRIPTION,
    )
    _arguments(parser)
    parser.set_defaults(func=run)
    return parser


def _arguments(p: argparse.ArgumentParser) -> None:
    p.add_argument("lessons", nargs="*", metavar="LESSON", help="lesson files or lesson ids")
    p.add_argument("--step", type=int, metavar="N", help="only step N (from 1) of each lesson")
    p.add_argument(
        "--out",
        metavar="DIR",
        help=f"output folder (default {DEFAULT_OUT}/); with --stack the image file "
        "(default figure.png)",
    )
    p.add_argument("--lang", choices=("cs", "en"), help="language of the UI and the lesson texts")
    p.add_argument(
        "--size",
        default=f"{DEFAULT_SIZE[0]}x{DEFAULT_SIZE[1]}",
        metavar="WxH",
        help="window size in pixels (default %(default)s)",
    )
    p.add_argument("--format", choices=FORMATS, help="image format (default png)")
    p.add_argument("--solved", action="store_true", help="render the solution's state")
    p.add_argument(
        "--sheet",
        action="store_true",
        help="write one PDF hand-out per lesson: each exercise's text and picture, one a page",
    )
    p.add_argument(
        "--with-text",
        action="store_true",
        help="set the step's title and task text above each picture",
    )
    p.add_argument(
        "--lab",
        metavar="LAB",
        help="render this lab in the state the options below give, instead of lessons",
    )
    p.add_argument(
        "--stack",
        metavar="NOTATION",
        help='render this stack instead of lessons, e.g. "T(3,2) R(90deg) T(-3,-2)"',
    )
    p.add_argument("--shape", help="with --stack: the shape (default triangle)")
    p.add_argument("--euler", metavar="E(SEQ, a, b, c)", help="with --lab gimbal: the angles")
    p.add_argument("--quat", metavar="Q(w, x, y, z)", help="with --lab quaternion: the quaternion")


# ---- the plan: everything checked before Qt starts ------------------------------------------


@dataclass
class Job:
    lesson: object  # state.lessons.Lesson
    step: object  # state.lessons.Step
    path: Path


@dataclass
class Plan:
    size: tuple[int, int]
    fmt: str
    out: Path  # a folder, or the image file in --stack mode
    solved: bool = False
    sheet: bool = False
    with_text: bool = False  # the step's title and task above each picture
    jobs: list[Job] = field(default_factory=list)
    lab: str | None = None  # the lab in "state" mode
    args: object = None  # the command line whose --stack, --euler ... set that lab
    mode: str = "images"  # "images", "sheet" or "state"
    warnings: list[str] = field(default_factory=list)


def parse_size(text: str) -> tuple[int, int]:
    m = re.fullmatch(r"\s*(\d+)\s*[xX×]\s*(\d+)\s*", text or "")
    if not m:
        raise BadInput(f"bad --size {text!r}: write WIDTHxHEIGHT in pixels, e.g. 1280x800")
    w, h = int(m.group(1)), int(m.group(2))
    if not (MIN_SIDE <= w <= MAX_SIDE and MIN_SIDE <= h <= MAX_SIDE):
        raise BadInput(
            f"bad --size {text!r}: width and height must be {MIN_SIDE} to {MAX_SIDE} pixels"
        )
    return w, h


def file_name(lesson_id: str, step: int, fmt: str, solved: bool = False) -> str:
    return f"{lesson_id}-{step:02d}{'-solved' if solved else ''}.{fmt}"


def sheet_name(lesson_id: str, solved: bool = False) -> str:
    return f"{lesson_id}{'-solved' if solved else ''}.pdf"


def make_plan(args: argparse.Namespace) -> Plan:
    size = parse_size(args.size)
    options = [n for n in ("stack", "euler", "quat") if getattr(args, n, None) is not None]
    if getattr(args, "lab", None) is not None or options:
        return _state_plan(args, size)
    if args.shape is not None:
        raise BadInput("--shape goes with --stack; a lesson step names its own shape")
    if args.sheet and args.format not in (None, "pdf"):
        raise BadInput("--sheet writes PDF hand-outs; leave out --format")
    with_text = getattr(args, "with_text", False)
    if args.sheet and with_text:
        raise BadInput("--sheet hand-outs always print the task; leave out --with-text")
    fmt = "pdf" if args.sheet else (args.format or "png")
    out = Path(args.out or DEFAULT_OUT)
    mode = "sheet" if args.sheet else "images"
    plan = Plan(
        size=size,
        fmt=fmt,
        out=out,
        solved=args.solved,
        sheet=args.sheet,
        with_text=with_text,
        mode=mode,
    )
    lessons = _select_lessons(args.lessons, plan)
    for lesson in lessons:
        if args.step is not None:
            try:
                steps = [lesson.step(args.step)]
            except IndexError as exc:
                raise BadInput(str(exc)) from None
            if args.solved and steps[0].exercise is None:
                raise BadInput(
                    f"step {args.step} of {lesson.id} is not an exercise, so it has no "
                    "solution to render; leave out --solved"
                )
        else:
            steps = list(lesson.exercises)
        for step in steps:
            name = file_name(lesson.id, step.index, fmt, args.solved)
            plan.jobs.append(Job(lesson, step, out / name))
    if not plan.jobs:
        names = ", ".join(lesson.id for lesson in lessons)
        raise BadInput(f"no exercise steps in {names}; use --step N to render a text step")
    _check_writable(out)
    return plan


def _select_lessons(names: list[str], plan: Plan) -> list:
    from state.lessons import (
        Lesson,
        LessonError,
        LessonLoadFailure,
        LessonNotFound,
        display_path,
        find_lessons,
        load_lessons,
    )

    if not names:
        shipped = load_lessons()
        for failure in (e for e in shipped if isinstance(e, LessonLoadFailure)):
            plan.warnings.append(f"skipped {display_path(failure.path)}: {failure.errors[0]}")
        return [e for e in shipped if isinstance(e, Lesson)]
    try:
        return find_lessons(names)
    except (LessonError, LessonNotFound) as exc:
        raise BadInput(str(exc)) from None


def _state_plan(args: argparse.Namespace, size: tuple[int, int]) -> Plan:
    """--lab LAB with its state options (--stack, --shape, --euler, --quat): one picture."""
    from state.labs import cli_lab, lab_info

    for flag, given in (
        ("LESSON", bool(args.lessons)),
        ("--step", args.step is not None),
        ("--solved", args.solved),
        ("--sheet", args.sheet),
        ("--with-text", getattr(args, "with_text", False)),
    ):
        if given:
            raise BadInput(f"--lab and --stack render one lab state; it does not take {flag}")
    try:
        lab_id = cli_lab(getattr(args, "lab", None), args) or "workbench2d"
        info = lab_info(lab_id)
        if info.apply_cli is not None:
            # Checked now, on a document of its own, so a typo is one line before Qt starts.
            info.apply_cli(info.new_document(), args)
    except ValueError as exc:
        raise BadInput(str(exc)) from None
    out = Path(args.out or "figure.png")
    suffix = out.suffix.lower().lstrip(".")
    if out.is_dir() or not suffix:
        fmt = args.format or "png"
        out = out / f"figure.{fmt}"
    elif suffix not in FORMATS:
        raise BadInput(f"--out {out}: unknown image format .{suffix}; use .png, .svg or .pdf")
    elif args.format and args.format != suffix:
        raise BadInput(f"--out {out} does not end in .{args.format}, the --format asked for")
    else:
        fmt = suffix
    _check_writable(out.parent)
    return Plan(size=size, fmt=fmt, out=out, lab=lab_id, args=args, mode="state")


def _check_writable(folder: Path) -> None:
    where = str(folder) or "."
    if folder.exists() and not folder.is_dir():
        raise BadInput(f"cannot write to {where}: it is a file, not a folder")
    try:
        folder.mkdir(parents=True, exist_ok=True)
        with tempfile.TemporaryFile(dir=folder):
            pass
    except OSError as exc:
        raise BadInput(f"cannot write to {where}: {exc.strerror or exc}") from None


# ---- the display ----------------------------------------------------------------------------


class _Display:
    """A virtual X server when there is no display at all, so that OpenGL labs render."""

    def __init__(self) -> None:
        self._display = None
        self._saved_platform = None
        self.started = False

    def start(self, size: tuple[int, int], warn) -> None:
        from PySide6.QtWidgets import QApplication

        if QApplication.instance() is not None:
            return  # Qt already chose its platform (tests, an embedding app)
        if any(os.environ.get(v) for v in ("QT_QPA_PLATFORM", "DISPLAY", "WAYLAND_DISPLAY")):
            return
        self._saved_platform = os.environ.get("QT_QPA_PLATFORM")
        try:
            from pyvirtualdisplay import Display

            # Larger than the window, so the pointer can be parked outside it (no hover).
            width, height = max(SCREEN[0], size[0] + 64), max(SCREEN[1], size[1] + 64)
            display = Display(visible=False, size=(width, height), color_depth=24)
            display.start()
        except Exception as exc:  # no Xvfb, no xauth, a broken X install: all the same here
            reason = str(exc).splitlines()[0] if str(exc) else type(exc).__name__
            warn(f"no Xvfb ({reason}): rendering offscreen, without OpenGL")
            os.environ["QT_QPA_PLATFORM"] = "offscreen"
            return
        self._display = display
        os.environ["QT_QPA_PLATFORM"] = "xcb"
        self.started = True

    def stop(self) -> None:
        if self._display is not None:
            try:
                self._display.stop()
            finally:
                self._display = None
                if self._saved_platform is None:
                    os.environ.pop("QT_QPA_PLATFORM", None)
                else:
                    os.environ["QT_QPA_PLATFORM"] = self._saved_platform


# ---- the terminal ---------------------------------------------------------------------------


class _ProgressBar:
    """A bar on a terminal; plain lines when stderr is a file or a pipe (CI logs)."""

    WIDTH = 28

    def __init__(self, total: int, stream=None) -> None:
        self.total = max(total, 1)
        self.stream = stream or sys.stderr
        self.tty = bool(getattr(self.stream, "isatty", lambda: False)())
        self._last = 0

    def update(self, done: int, label: str) -> None:
        if self.tty:
            filled = round(self.WIDTH * done / self.total)
            bar = "█" * filled + "·" * (self.WIDTH - filled)
            line = f"\r[{bar}] {done}/{self.total} {label}"
            pad = max(self._last - len(line), 0)
            self.stream.write(line + " " * pad)
            self._last = len(line)
        else:
            self.stream.write(f"[{done}/{self.total}] {label}\n")
        self.stream.flush()

    def finish(self) -> None:
        if self.tty:
            self.stream.write("\n")
            self.stream.flush()


def _warn(text: str) -> None:
    print(f"{PROG}: warning: {text}", file=sys.stderr)


# ---- rendering ------------------------------------------------------------------------------


class _Session:
    """The QApplication set up for deterministic pictures, and put back afterwards (so an
    in-process run from the tests leaves the test's application as it found it)."""

    def __init__(self, lang: str | None) -> None:
        from PySide6.QtCore import qInstallMessageHandler
        from PySide6.QtWidgets import QApplication

        from widgets.application import apply_theme, choose_language, ensure_application

        self.created = QApplication.instance() is None
        self.app = ensure_application()
        self._lang = i18n.language()
        self._style = self.app.style().name()
        self._palette = self.app.palette()
        self._flash = self.app.cursorFlashTime()
        i18n.set_language(choose_language(lang))
        apply_theme(self.app, "light")
        self.app.setCursorFlashTime(0)  # a caret never blinks in a picture
        self._previous_handler = qInstallMessageHandler(_quiet_qt)
        self._labs: dict[str, object] = {}

    def lab(self, lab_id: str, size: tuple[int, int]):
        from PySide6.QtCore import QPoint
        from PySide6.QtGui import QCursor, QGuiApplication
        from PySide6.QtTest import QTest

        from state.labs import lab_info

        lab = self._labs.get(lab_id)
        if lab is None:
            info = lab_info(lab_id)
            lab = info.widget_class()(info, parent=None)
            lab.resize(*size)
            lab.move(0, 0)
            screen = QGuiApplication.primaryScreen()
            if screen is not None:
                corner = screen.geometry().bottomRight()
                QCursor.setPos(QPoint(corner.x(), corner.y()))
            lab.show()
            QTest.qWaitForWindowExposed(lab, 3000)
            self._labs[lab_id] = lab
        return lab

    def close(self) -> None:
        import gc

        from PySide6.QtCore import QEvent, qInstallMessageHandler
        from PySide6.QtWidgets import QApplication

        for lab in self._labs.values():
            lab.close()
            lab.deleteLater()
        self._labs.clear()
        # Delete the labs now: processEvents() outside an event loop leaves deferred deletes
        # pending, and a lab then freed whenever the garbage collector reaches its reference
        # cycles can be freed inside the next session's setStyleSheet, which crashes Qt.
        gc.collect()
        QApplication.sendPostedEvents(None, QEvent.Type.DeferredDelete)
        QApplication.processEvents()
        qInstallMessageHandler(self._previous_handler)
        i18n.set_language(self._lang)
        self.app.setStyle(self._style)
        self.app.setPalette(self._palette)
        self.app.setCursorFlashTime(self._flash)


def _quiet_qt(mode, context, message) -> None:
    from PySide6.QtCore import QtMsgType

    if mode in (QtMsgType.QtDebugMsg, QtMsgType.QtInfoMsg):
        return
    if mode == QtMsgType.QtWarningMsg and any(q in message for q in QUIET_QT_MESSAGES):
        return
    sys.stderr.write(message + "\n")


def settle(widget) -> None:
    """Let the widget finish every layout pass and animation, and drop focus (no caret, no
    focus frame), so that the same state always gives the same pixels."""
    from PySide6.QtCore import QAbstractAnimation
    from PySide6.QtWidgets import QApplication

    QApplication.processEvents()
    for anim in widget.findChildren(QAbstractAnimation):
        if anim.state() == QAbstractAnimation.State.Running:
            if anim.totalDuration() > 0:
                anim.setCurrentTime(anim.totalDuration())
            anim.stop()
    focus = QApplication.focusWidget()
    if focus is not None:
        focus.clearFocus()
    QApplication.processEvents()


def _target(lab):
    return lab.export_widget()


def write_image(
    lab, path: Path, fmt: str, size: tuple[int, int], too_small=None, caption=None
) -> Path:
    """The whole lab as it shows on a screen of ``size``: PNG pixels, or SVG/PDF vectors;
    with a ``caption`` (``widgets.common.export.Caption``) its text above them.

    A lab whose panels need more room than ``size`` stays at its minimum size and the picture
    shows it scaled down to fit (``too_small(lab, needed)`` hears of it), never distorted."""
    from PySide6.QtCore import QSize

    from widgets.common.export import write_pdf, write_png, write_svg

    widget = _target(lab)
    if widget.size() != QSize(*size):
        widget.resize(*size)
    settle(widget)
    if widget.size() != QSize(*size) and too_small is not None:
        too_small(lab, widget.size())
    if fmt == "svg":
        return write_svg(widget, path, QSize(*size), caption=caption)
    if fmt == "pdf":
        return write_pdf(widget, path, caption=caption)
    return write_png(widget, path, QSize(*size), caption=caption)


def step_caption(lesson, step, lang: str):
    """The step's title (after its lesson's) and its task text, for ``--with-text``."""
    from widgets.common.export import Caption

    title = step.title(lang) if step.title else tr("Step {n}", n=step.index)
    return Caption(f"{lesson.title(lang)} — {title}", step.text(lang))


def configure_step(lab, step, solved: bool) -> None:
    """The step's state on the lab's default view settings (the same pixels every time)."""
    lab.reset_view_settings()
    lab.apply_step(step)
    exercise = step.exercise
    if solved and exercise is not None and not exercise.typed:
        lab.lesson_kind.apply_work(
            lab.document, exercise.solution_work, tr_ctx("undo", "Show solution")
        )
        lab.undo_stack.clear()


def configure_state(lab, args) -> None:
    """The lab's default view and a fresh document, then what the command line sets."""
    lab.reset_view_settings()
    lab.reset_document()
    lab.apply_cli(args)
    lab.undo_stack.clear()


# ---- hand-outs ------------------------------------------------------------------------------


def write_sheet(
    path: Path, lesson, jobs: list[Job], session, plan: Plan, lang: str, layout=None
) -> int:
    """One PDF hand-out: an A4 page per exercise (``cli.handout``). ``layout``, a list,
    receives a ``cli.handout.SheetPage`` per page. Returns the number of pages."""
    from widgets.common.export import atomically

    return atomically(path, lambda tmp: _write_sheet_to(tmp, lesson, jobs, session, plan, lang,
                                                         layout))  # fmt: skip


def _write_sheet_to(path: Path, lesson, jobs, session, plan: Plan, lang: str, layout) -> int:
    from PySide6.QtCore import QMarginsF
    from PySide6.QtGui import QPageLayout, QPageSize, QPainter, QPdfWriter

    from cli.handout import Sheet, draw_page

    writer = QPdfWriter(str(path))
    writer.setPageSize(QPageSize(QPageSize.PageSizeId.A4))
    writer.setPageOrientation(QPageLayout.Orientation.Portrait)
    writer.setPageMargins(QMarginsF(*SHEET_MARGINS_MM), QPageLayout.Unit.Millimeter)
    writer.setResolution(SHEET_DPI)
    writer.setTitle(lesson.title(lang))
    writer.setCreator("TransformLab")
    painter = QPainter(writer)
    if not painter.isActive():
        raise OSError(f"could not write {path}")
    pages = []
    try:
        sheet = Sheet(painter, writer)
        for k, job in enumerate(jobs, 1):
            if k > 1:
                writer.newPage()
            lab = session.lab(job.step.lab, plan.size)
            configure_step(lab, job.step, plan.solved)
            settle(lab)
            pages.append(
                draw_page(sheet, lesson, job.step, k, len(jobs), lab, solved=plan.solved, lang=lang)
            )
    finally:
        painter.end()
    if layout is not None:
        layout.extend(pages)
    return len(jobs)


# ---- the command ----------------------------------------------------------------------------


def run(args: argparse.Namespace) -> int:
    started = time.perf_counter()
    try:
        plan = make_plan(args)
    except BadInput as exc:
        print(f"{PROG}: {exc}", file=sys.stderr)
        return EXIT_BAD_INPUT
    for warning in plan.warnings:
        _warn(warning)
    display = _Display()
    display.start(plan.size, _warn)
    session = None
    try:
        session = _Session(args.lang)
        lang = i18n.language()
        summary = _render(plan, session, lang)
    except OSError as exc:
        print(f"{PROG}: {exc.strerror or exc}", file=sys.stderr)
        return EXIT_BAD_INPUT
    except Exception as exc:  # a teacher gets one line, never a traceback
        print(f"{PROG}: failed: {type(exc).__name__}: {exc}", file=sys.stderr)
        return EXIT_FAILED
    finally:
        if session is not None:
            session.close()
            if display.started and session.created:
                # Qt must let go of the X server before the server goes away.
                session.app.shutdown()
        display.stop()
    seconds = time.perf_counter() - started
    print(f"{summary} ({seconds:.1f} s)")
    return EXIT_FAILED if plan.warnings else EXIT_OK


def _render(plan: Plan, session: _Session, lang: str) -> str:
    from state.lessons import display_path

    where = display_path(plan.out)
    needed: dict[str, tuple[int, int]] = {}

    def too_small(lab, size) -> None:
        w, h = needed.get(lab.objectName(), (0, 0))
        needed[lab.objectName()] = (max(w, size.width()), max(h, size.height()))

    def report() -> None:
        for lab_id, (w, h) in needed.items():
            _warn(
                f"{lab_id} needs {w}x{h} pixels for some of these pictures; at --size "
                f"{plan.size[0]}x{plan.size[1]} they show it scaled down to fit"
            )

    if plan.mode == "state":
        lab = session.lab(plan.lab, plan.size)
        configure_state(lab, plan.args)
        write_image(lab, plan.out, plan.fmt, plan.size, too_small)
        report()
        return f"wrote {where}, {plan.size[0]}x{plan.size[1]} {plan.fmt.upper()}"
    if plan.mode == "sheet":
        by_lesson: dict[str, list[Job]] = {}
        for job in plan.jobs:
            by_lesson.setdefault(job.lesson.id, []).append(job)
        # One line a file, when it is written: [1/11] … [11/11].
        bar = _ProgressBar(len(by_lesson))
        pages = 0
        for i, (lesson_id, jobs) in enumerate(by_lesson.items(), 1):
            path = plan.out / sheet_name(lesson_id, plan.solved)
            pages += write_sheet(path, jobs[0].lesson, jobs, session, plan, lang)
            bar.update(i, display_path(path))
        bar.finish()
        n = len(by_lesson)
        noun = "hand-out" if n == 1 else "hand-outs"
        return f"{n} {noun} ({pages} pages) in {where}/"
    bar = _ProgressBar(len(plan.jobs))
    for i, job in enumerate(plan.jobs, 1):
        lab = session.lab(job.step.lab, plan.size)
        configure_step(lab, job.step, plan.solved)
        caption = step_caption(job.lesson, job.step, lang) if plan.with_text else None
        write_image(lab, job.path, plan.fmt, plan.size, too_small, caption)
        bar.update(i, job.path.name)
    bar.finish()
    report()
    n = len(plan.jobs)
    return f"{n} screenshot{'s' if n != 1 else ''} in {where}/"


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(prog=PROG, description=DESCRIPTION)
    _arguments(parser)
    return run(parser.parse_args(argv))


if __name__ == "__main__":
    sys.exit(main())
