"""``python app.py screenshot``: exercise images and PDF hand-outs, without a display.

    python app.py screenshot                                   every exercise of every lesson
    python app.py screenshot rotation lessons/translation.toml --out out --lang cs
    python app.py screenshot composing-transformations --step 4 --solved --format svg
    python app.py screenshot --sheet --out handouts            one PDF per lesson
    python app.py screenshot --stack "T(3,2) R(90deg) T(-3,-2)" --shape triangle --out fig.png

File names are deterministic: ``<lesson-id>-<NN>.<format>``, where NN is the 1-based number of
the step in its lesson, zero-padded to two digits (``rotation-02.png``), with ``-solved``
before the suffix for ``--solved``; a hand-out is ``<lesson-id>.pdf`` (``<lesson-id>-solved.pdf``).

The images are deterministic too: a fixed window size (``--size``, default 1280x800), the light
theme, the lab's default display settings apart from what the step sets, no animation, no
hover, no focus frame and no caret. With no DISPLAY and no QT_QPA_PLATFORM the command starts
its own virtual X server (Xvfb through PyVirtualDisplay) so OpenGL labs render; without Xvfb
it falls back to Qt's offscreen platform with a one-line warning.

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

from state import i18n

i18n.register(
    {
        "Step {n}": "Krok {n}",
        "Solution: {stack}": "Řešení: {stack}",
        "Your solution:": "Vaše řešení:",
    }
)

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
        "--stack",
        metavar="NOTATION",
        help='render this stack instead of lessons, e.g. "T(3,2) R(90deg) T(-3,-2)"',
    )
    p.add_argument("--shape", help="with --stack: the shape (default triangle)")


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
    jobs: list[Job] = field(default_factory=list)
    stack: object = None  # state.notation.Stack in --stack mode
    shape: str = "triangle"
    mode: str = "images"  # "images", "sheet" or "stack"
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
    if args.stack is not None:
        return _stack_plan(args, size)
    if args.shape is not None:
        raise BadInput("--shape goes with --stack; a lesson step names its own shape")
    if args.sheet and args.format not in (None, "pdf"):
        raise BadInput("--sheet writes PDF hand-outs; leave out --format")
    fmt = "pdf" if args.sheet else (args.format or "png")
    out = Path(args.out or DEFAULT_OUT)
    mode = "sheet" if args.sheet else "images"
    plan = Plan(size=size, fmt=fmt, out=out, solved=args.solved, sheet=args.sheet, mode=mode)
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
        display_path,
        load_lesson,
        load_lessons,
    )

    shipped = None
    if not names:
        shipped = load_lessons()
        for failure in (e for e in shipped if isinstance(e, LessonLoadFailure)):
            plan.warnings.append(f"skipped {display_path(failure.path)}: {failure.errors[0]}")
        return [e for e in shipped if isinstance(e, Lesson)]
    chosen, seen = [], set()
    for name in names:
        path = Path(name)
        if path.is_file() or name.endswith(".toml") or os.sep in name or "/" in name:
            if not path.is_file():
                raise BadInput(f"{name}: no such lesson file")
            try:
                lesson = load_lesson(path)
            except LessonError as exc:
                raise BadInput(str(exc)) from None
        else:
            if shipped is None:
                shipped = load_lessons()
            lesson = next((e for e in shipped if isinstance(e, Lesson) and e.id == name), None)
            if lesson is None:
                failed = next(
                    (e for e in shipped if isinstance(e, LessonLoadFailure) and e.id == name),
                    None,
                )
                if failed is not None:
                    raise BadInput(str(failed.errors[0]))
                known = ", ".join(e.id for e in shipped if isinstance(e, Lesson))
                raise BadInput(f"unknown lesson {name!r}; the shipped lessons are: {known}")
        if lesson.id not in seen:
            seen.add(lesson.id)
            chosen.append(lesson)
    return chosen


def _stack_plan(args: argparse.Namespace, size: tuple[int, int]) -> Plan:
    from state.notation import NotationError, parse_stack
    from state.shapes import SHAPES

    for flag, given in (
        ("LESSON", bool(args.lessons)),
        ("--step", args.step is not None),
        ("--solved", args.solved),
        ("--sheet", args.sheet),
    ):
        if given:
            raise BadInput(f"--stack renders one workbench state; it does not take {flag}")
    try:
        stack = parse_stack(args.stack, dim=2) if args.stack.strip() else None
    except NotationError as exc:
        raise BadInput(f"bad --stack {args.stack!r}: {exc}") from None
    shape = args.shape or "triangle"
    if shape not in SHAPES:
        raise BadInput(f"unknown --shape {shape!r}; the shapes are: {', '.join(SHAPES)}")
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
    return Plan(size=size, fmt=fmt, out=out, stack=stack, shape=shape, mode="stack")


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

        from widgets.labs import lab_spec

        lab = self._labs.get(lab_id)
        if lab is None:
            lab = lab_spec(lab_id).create(parent=None)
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
        from PySide6.QtCore import qInstallMessageHandler
        from PySide6.QtWidgets import QApplication

        for lab in self._labs.values():
            lab.close()
            lab.deleteLater()
        self._labs.clear()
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
    return lab.export_widget() if hasattr(lab, "export_widget") else lab


def write_image(lab, path: Path, fmt: str, size: tuple[int, int]) -> Path:
    from PySide6.QtCore import QSize, Qt

    widget = _target(lab)
    if widget.size() != QSize(*size):
        widget.resize(*size)
    settle(widget)
    if fmt == "svg":
        return _write_svg(widget, path)
    if fmt == "pdf":
        return _write_pdf(widget, path)
    image = widget.grab().toImage()
    if image.size() != QSize(*size):
        # A high-DPI screen grabs at its device pixel ratio; the file has the asked size.
        image = image.scaled(
            QSize(*size),
            Qt.AspectRatioMode.IgnoreAspectRatio,
            Qt.TransformationMode.SmoothTransformation,
        )
    image.setDevicePixelRatio(1.0)
    if image.isNull() or not image.save(str(path), "PNG"):
        raise OSError(f"could not write {path}")
    return path


def render_widget(painter, widget, target=None) -> None:
    """Paint ``widget`` (as vector paths where Qt can) into ``target``, scaled uniformly."""
    from PySide6.QtCore import QPoint

    painter.save()
    try:
        if target is not None:
            scale = min(
                target.width() / max(widget.width(), 1), target.height() / max(widget.height(), 1)
            )
            painter.translate(target.x(), target.y())
            painter.scale(scale, scale)
        # PySide6 6.12 wants the offset spelled out when the target is a painter.
        widget.render(painter, QPoint(0, 0))
    finally:
        painter.restore()


def _write_svg(widget, path: Path) -> Path:
    # pyqtgraph's SVGExporter fails on PySide6 >= 6.11 (HEADLESS.md); QSvgGenerator does not.
    from PySide6.QtCore import QRect
    from PySide6.QtGui import QPainter
    from PySide6.QtSvg import QSvgGenerator

    gen = QSvgGenerator()
    gen.setFileName(str(path))
    gen.setSize(widget.size())
    gen.setViewBox(QRect(0, 0, widget.width(), widget.height()))
    gen.setTitle("TransformLab")
    gen.setDescription(widget.accessibleName() or widget.objectName())
    painter = QPainter(gen)
    if not painter.isActive():
        raise OSError(f"could not write {path}")
    try:
        render_widget(painter, widget)
    finally:
        painter.end()
    return path


def _write_pdf(widget, path: Path) -> Path:
    from PySide6.QtCore import QMarginsF
    from PySide6.QtGui import QPageLayout, QPageSize, QPainter, QPdfWriter

    writer = QPdfWriter(str(path))
    writer.setPageSize(QPageSize(QPageSize.PageSizeId.A4))
    writer.setPageOrientation(QPageLayout.Orientation.Landscape)
    writer.setPageMargins(QMarginsF(10, 10, 10, 10), QPageLayout.Unit.Millimeter)
    writer.setResolution(150)
    writer.setCreator("TransformLab")
    painter = QPainter(writer)
    if not painter.isActive():
        raise OSError(f"could not write {path}")
    try:
        render_widget(painter, widget, painter.viewport())
    finally:
        painter.end()
    return path


def configure_step(lab, step, solved: bool) -> None:
    from state.workbench import WorkbenchSettings
    from widgets.lesson_apply import apply_solution, apply_step_state

    apply_step_state(lab, step, base_settings=WorkbenchSettings())
    if solved and step.exercise is not None:
        apply_solution(lab, step, undoable=False)


def configure_stack(lab, stack, shape: str) -> None:
    import dataclasses

    from state.notation import Stack
    from state.workbench import WorkbenchSettings

    wb = lab.workbench
    wb.update_settings(**dataclasses.asdict(WorkbenchSettings()))
    wb.set_stack(stack if stack is not None else Stack((), 2))
    wb.set_shape_name(shape)
    wb.set_points(())
    wb.set_step(None)
    wb.undo_stack.clear()


def write_sheet(path: Path, lesson, jobs: list[Job], session, plan: Plan, lang: str) -> int:
    """One PDF hand-out: the lesson's title, then one page per exercise (text and picture)."""
    from PySide6.QtCore import QMarginsF, QRect, QRectF, Qt
    from PySide6.QtGui import QColor, QFont, QPageLayout, QPageSize, QPainter, QPdfWriter

    tr = i18n.tr

    writer = QPdfWriter(str(path))
    writer.setPageSize(QPageSize(QPageSize.PageSizeId.A4))
    writer.setPageOrientation(QPageLayout.Orientation.Portrait)
    writer.setPageMargins(QMarginsF(15, 15, 15, 15), QPageLayout.Unit.Millimeter)
    writer.setResolution(150)
    writer.setTitle(lesson.title(lang))
    writer.setCreator("TransformLab")
    painter = QPainter(writer)
    if not painter.isActive():
        raise OSError(f"could not write {path}")
    try:
        page = painter.viewport()
        width = page.width()
        base = QFont(painter.font())
        base.setPointSizeF(10.5)
        for k, job in enumerate(jobs):
            if k:
                writer.newPage()
            lab = session.lab(job.step.lab, plan.size)
            configure_step(lab, job.step, plan.solved)
            widget = _target(lab)
            settle(widget)
            y = 0
            if k == 0:
                title = QFont(base)
                title.setPointSizeF(20)
                title.setBold(True)
                painter.setFont(title)
                rect = painter.boundingRect(
                    QRect(0, 0, width, page.height()),
                    Qt.TextFlag.TextWordWrap,
                    lesson.title(lang),
                )
                painter.drawText(rect, Qt.TextFlag.TextWordWrap, lesson.title(lang))
                y = rect.bottom() + 12
                y = _draw_markdown(painter, writer, lesson.summary(lang), base, width, y, 1e9)
                y += 24
            heading = QFont(base)
            heading.setPointSizeF(14)
            heading.setBold(True)
            painter.setFont(heading)
            step = job.step
            step_title = step.title(lang) if step.title else tr("Step {n}", n=step.index)
            rect = painter.boundingRect(
                QRect(0, y, width, page.height()), Qt.TextFlag.TextWordWrap, step_title
            )
            painter.drawText(rect, Qt.TextFlag.TextWordWrap, step_title)
            y = rect.bottom() + 8
            footer_h = 40
            room = page.height() - footer_h
            # The text gets at most half of what is left, so the picture stays readable.
            y = _draw_markdown(painter, writer, job.step.text(lang), base, width, y, (room - y) / 2)
            if plan.solved and job.step.exercise is not None:
                text = tr("Solution: {stack}", stack=job.step.exercise.solution)
                y = _draw_markdown(painter, writer, f"**{text}**", base, width, y + 6, 1e9)
            y += 16
            box = QRect(0, int(y), width, int(room - y))
            scale = min(box.width() / widget.width(), box.height() / widget.height())
            w, h = int(widget.width() * scale), int(widget.height() * scale)
            target = QRect(box.x() + (box.width() - w) // 2, box.y(), w, h)
            render_widget(painter, widget, target)
            painter.setPen(QColor(120, 120, 120))
            painter.drawRect(QRectF(target).adjusted(-0.5, -0.5, 0.5, 0.5))
            answer_top = target.bottom() + 30
            if not plan.solved and room - answer_top > 120:
                # The rest of the page is for the student's working, as on a paper hand-out.
                painter.setPen(QColor(170, 170, 170))
                painter.drawRoundedRect(QRectF(0, answer_top, width, room - answer_top - 10), 8, 8)
                painter.setFont(base)
                painter.setPen(QColor(110, 110, 110))
                painter.drawText(
                    QRect(12, int(answer_top) + 8, width - 24, 40),
                    Qt.AlignmentFlag.AlignLeft | Qt.AlignmentFlag.AlignTop,
                    tr("Your solution:"),
                )
            small = QFont(base)
            small.setPointSizeF(8)
            painter.setFont(small)
            painter.drawText(
                QRect(0, page.height() - footer_h + 10, width, footer_h - 10),
                Qt.AlignmentFlag.AlignLeft | Qt.AlignmentFlag.AlignBottom,
                f"{lesson.title(lang)} · TransformLab",
            )
            painter.drawText(
                QRect(0, page.height() - footer_h + 10, width, footer_h - 10),
                Qt.AlignmentFlag.AlignRight | Qt.AlignmentFlag.AlignBottom,
                f"{k + 1} / {len(jobs)}",
            )
            painter.setPen(QColor(0, 0, 0))
    finally:
        painter.end()
    return len(jobs)


def _draw_markdown(painter, device, text: str, font, width: int, y: float, max_h: float) -> float:
    """Typeset Markdown at ``y``; shrink it to fit ``max_h``; return the y below it."""
    from PySide6.QtGui import QTextDocument

    doc = QTextDocument()
    doc.documentLayout().setPaintDevice(device)
    doc.setDefaultFont(font)
    doc.setDocumentMargin(0)
    doc.setMarkdown(text)
    doc.setTextWidth(width)
    height = doc.size().height()
    scale = 1.0
    if height > max_h > 0:
        scale = max_h / height
        doc.setTextWidth(width / scale)
        height = doc.size().height()
    painter.save()
    painter.translate(0, y)
    painter.scale(scale, scale)
    doc.drawContents(painter)
    painter.restore()
    return y + height * scale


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
    if plan.mode == "stack":
        lab = session.lab("workbench2d", plan.size)
        configure_stack(lab, plan.stack, plan.shape)
        write_image(lab, plan.out, plan.fmt, plan.size)
        return f"wrote {where}, {plan.size[0]}x{plan.size[1]} {plan.fmt.upper()}"
    if plan.mode == "sheet":
        by_lesson: dict[str, list[Job]] = {}
        for job in plan.jobs:
            by_lesson.setdefault(job.lesson.id, []).append(job)
        bar = _ProgressBar(len(plan.jobs))
        done = pages = 0
        for lesson_id, jobs in by_lesson.items():
            path = plan.out / sheet_name(lesson_id, plan.solved)
            bar.update(done, display_path(path))
            pages += write_sheet(path, jobs[0].lesson, jobs, session, plan, lang)
            done += len(jobs)
            bar.update(done, display_path(path))
        bar.finish()
        n = len(by_lesson)
        noun = "hand-out" if n == 1 else "hand-outs"
        return f"{n} {noun} ({pages} pages) in {where}/"
    bar = _ProgressBar(len(plan.jobs))
    for i, job in enumerate(plan.jobs, 1):
        lab = session.lab(job.step.lab, plan.size)
        configure_step(lab, job.step, plan.solved)
        write_image(lab, job.path, plan.fmt, plan.size)
        bar.update(i, job.path.name)
    bar.finish()
    n = len(plan.jobs)
    return f"{n} screenshot{'s' if n != 1 else ''} in {where}/"


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(prog=PROG, description=DESCRIPTION)
    _arguments(parser)
    return run(parser.parse_args(argv))


if __name__ == "__main__":
    sys.exit(main())
