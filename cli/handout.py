"""A hand-out page (``screenshot --sheet``): one exercise on A4 portrait, laid out for paper.

From the top: the lesson's title (its summary on the first page), the exercise's number and
title, the task (Markdown) and its goal line, the matrices the student knows (typeset as the
matrix panel paints them), the figure, and the answer area: a box to write in, with the
blanks of a typed answer ("A′ = ( ___ , ___ )"); with ``--solved`` the solution and its
matrices instead. A page knows the lab only through the hand-out part of the lab contract
(``widgets.common.lab.QtLab``): ``figure_widget()``, ``fit_figure()``, ``sheet_goal_html()``
and ``sheet_matrices()``. No control of the lab is on paper.

The figure is not the lab shrunk onto a page (that printed the lab's 9 pt text at about 6 pt)
but its figure widget alone, SHEET_FIGURE_PX screen pixels wide drawn across the text width
(186 mm): the lab's 9 pt text prints at 11.1 pt, the canvas' vertex names at 10.5 pt. While
it is drawn, everything else in the lab is hidden and the lab is resized so that the figure
gets exactly the pixels the page wants. Vector-sharp: the figure is painted as vectors
(``widgets.common.export.render_print``), an OpenGL view as an image at 300 dpi.
"""

from __future__ import annotations

from dataclasses import dataclass

from state.i18n import tr

SHEET_MARGINS_MM = (12.0, 14.0, 12.0, 14.0)  # left, top, right, bottom
SHEET_DPI = 300
SHEET_FIGURE_PX = 570  # the figure's width in screen pixels, across the text width
SHEET_MIN_FIGURE_PX = 380  # a long task narrows the figure to this, text size kept
SHEET_FIGURE_ASPECT = (0.5, 0.62)  # the figure's height / width, at least and at most
SHEET_BODY_PT, SHEET_TITLE_PT, SHEET_HEADING_PT, SHEET_SMALL_PT = 11.0, 16.0, 13.0, 10.0
SHEET_MATRIX_PT = 10.5  # the matrices' labels (entries 1.15×: 12 pt, sub-labels 0.85×: 9 pt)
SHEET_ANSWER_MM = 40.0  # at least this much room for the student's working
SHEET_MIN_ANSWER_MM = 22.0  # a long page gives its answer box no less than this
SHEET_BLANK_MM = 16.0  # one number's blank in a typed answer's line
SHEET_FOOTER_MM = 8.0
GREY = (100, 100, 100)


@dataclass
class SheetPage:
    """Where things went on one hand-out page, in millimetres from the page's top-left corner,
    and what it was made of (the tests check them against the lab contract)."""

    page_mm: tuple[float, float]
    figure_mm: tuple[float, float, float, float]  # x, y, width, height
    figure: str  # the objectName of the lab's figure_widget()
    raster_mm: tuple[tuple[float, float, float, float], ...]  # where OpenGL images went
    raster_px: tuple[tuple[int, int], ...]  # and their pixel sizes
    text_pt: float  # the figure's smallest text as printed
    answer_mm: float  # height of the box for the student's work (0: none)
    matrices: tuple[tuple[bool, tuple[str, ...]], ...]  # (solution?, texts()) of each row
    blanks: tuple[str, ...]  # the labels of a typed answer's blanks
    content_bottom_mm: float  # the lowest thing drawn above the footer
    footer_top_mm: float


class Sheet:
    """The painter of one PDF and what every page shares (fonts, sizes in device units)."""

    def __init__(self, painter, writer) -> None:
        from PySide6.QtGui import QColor, QFont

        self.painter = painter
        self.writer = writer
        self.mm = SHEET_DPI / 25.4  # device units per millimetre
        page = painter.viewport()
        self.width, self.bottom = float(page.width()), float(page.height())
        base = QFont(painter.font())
        base.setPointSizeF(SHEET_BODY_PT)
        self.body = base
        self.small = QFont(base)
        self.small.setPointSizeF(SHEET_SMALL_PT)
        self.title = QFont(base)
        self.title.setPointSizeF(SHEET_TITLE_PT)
        self.title.setBold(True)
        self.heading = QFont(base)
        self.heading.setPointSizeF(SHEET_HEADING_PT)
        self.heading.setBold(True)
        self.bold = QFont(base)
        self.bold.setBold(True)
        self.grey = QColor(*GREY)
        size = writer.pageLayout().fullRectPoints().size().toSizeF()
        self.page_mm = (size.width() * 25.4 / 72, size.height() * 25.4 / 72)

    # ---- text ----

    def text(self, text: str, font, *, markdown=False, html=False, colour=None, width=None):
        """A laid-out block of text (draw it with :meth:`draw`)."""
        from PySide6.QtGui import QTextDocument

        doc = QTextDocument()
        doc.documentLayout().setPaintDevice(self.writer)
        doc.setDefaultFont(font)
        doc.setDocumentMargin(0)
        if markdown:
            doc.setMarkdown(text)
        elif html:
            doc.setHtml(text)
        else:
            doc.setPlainText(text)
        doc.setTextWidth(self.width if width is None else width)
        doc.setProperty("colour", colour)
        return doc

    def draw(self, doc, x: float, y: float) -> float:
        """Draw ``doc`` with its top-left corner at (x, y); the y below it."""
        from PySide6.QtGui import QAbstractTextDocumentLayout, QPalette

        context = QAbstractTextDocumentLayout.PaintContext()
        colour = doc.property("colour")
        if colour is not None:
            context.palette.setColor(QPalette.ColorRole.Text, colour)
        self.painter.save()
        self.painter.translate(x, y)
        doc.documentLayout().draw(self.painter, context)
        self.painter.restore()
        return y + doc.size().height()

    # ---- typeset matrices ----

    def matrix_rows(self, rows, indent: float = 0.0) -> list:
        """Each SheetMatrices as (caption or None, [product views, one a line]), wrapped to
        the text width less ``indent``: a line breaks before a "·" or "=", which then starts
        the next line."""
        from widgets.common.matrix_panel import Operator, print_view

        room = self.width - indent - 4 * self.mm
        out = []
        for row in rows:
            lines, current = [], []
            for item in row.items:
                trial = current + [item]
                view = print_view(trial, SHEET_MATRIX_PT)
                if view.width() * self.px_to_device(view) <= room or not current:
                    current = trial
                elif isinstance(current[-1], Operator) and len(current) > 1:
                    lines.append(current[:-1])
                    current = [current[-1], item]
                else:
                    lines.append(current)
                    current = [item]
            if current:
                lines.append(current)
            views = [print_view(line, SHEET_MATRIX_PT) for line in lines]
            caption = self.text(row.caption, self.bold) if row.caption else None
            out.append((caption, views))
        return out

    def px_to_device(self, widget) -> float:
        # A widget's points print as points: one screen pixel is this many device units.
        return SHEET_DPI / widget.logicalDpiY()

    def rows_height(self, rows) -> float:
        gap = 1.5 * self.mm
        return sum(
            (cap.size().height() if cap is not None else 0.0)
            + sum(v.height() * self.px_to_device(v) + gap for v in lines)
            for cap, lines in rows
        )

    def draw_rows(self, rows, y: float, x: float = 0.0) -> float:
        from PySide6.QtCore import QRectF
        from PySide6.QtGui import QColor

        from widgets.common.vector_paint import render_vector

        for caption, lines in rows:
            if caption is not None:
                y = self.draw(caption, x, y)
            for view in lines:
                k = self.px_to_device(view)
                target = QRectF(x + 2 * self.mm, y, view.width() * k, view.height() * k)
                render_vector(self.painter, view, target, paper=QColor("white"))
                y = target.bottom() + 1.5 * self.mm
        return y

    # ---- a typed answer's line ----

    def blanks(self, answer, y: float, lang: str, *, solved: bool) -> float:
        """The typed answer's form: "A′ = ( ___ , ___ )" for each entry (with ``solved`` the
        values instead of the blanks); returns the y below it."""
        from PySide6.QtCore import QPointF
        from PySide6.QtGui import QFontMetricsF, QPen

        from state.lessons.answers import answer_blanks, answer_entries

        p = self.painter
        font = self.bold if solved else self.body
        fm = QFontMetricsF(font, self.writer)
        line_h = max(fm.height() * 1.2, 9 * self.mm)
        sep = "; " if lang == "cs" else ", "
        blank = SHEET_BLANK_MM * self.mm
        x, baseline = 3 * self.mm, y + fm.ascent() + 2 * self.mm
        gap = 8 * self.mm
        values = dict(answer_entries(answer, lang))
        p.save()
        p.setFont(font)
        p.setPen(QPen(self.grey if not solved else QPen().color(), 0.25 * self.mm))
        for label, count in answer_blanks(answer):
            if solved:
                pieces = [(f"{label} = {values[label]}", 0.0)]
            elif count == 1:
                pieces = [(f"{label} = ", blank * 1.5)]
            else:
                pieces = [(f"{label} = (", blank)] + [(sep.strip(), blank)] * (count - 1)
                pieces.append((")", 0.0))
            width = sum(fm.horizontalAdvance(t) + b for t, b in pieces)
            if x > 3 * self.mm and x + width > self.width - 3 * self.mm:
                x, baseline = 3 * self.mm, baseline + line_h
            for text, room in pieces:
                p.drawText(QPointF(x, baseline), text)
                x += fm.horizontalAdvance(text)
                if room:
                    under = baseline + 1.2 * self.mm
                    p.drawLine(QPointF(x + self.mm, under), QPointF(x + room - self.mm, under))
                    x += room
            x += gap
        p.restore()
        return baseline + fm.descent() + 2 * self.mm


def draw_page(sheet: Sheet, lesson, step, number: int, count: int, lab, *, solved, lang):
    """Draw the page of ``step`` (the ``number``-th of ``count``) with ``lab`` already in the
    step's state; returns its :class:`SheetPage`."""
    from PySide6.QtCore import QRectF, Qt
    from PySide6.QtGui import QColor, QPen

    mm, width, p = sheet.mm, sheet.width, sheet.painter
    ex = step.exercise

    # What goes above the figure, laid out first so the figure can take the room left.
    top = [sheet.text(lesson.title(lang), sheet.title)]
    if number == 1 and lesson.summary(lang):
        top.append(sheet.text(lesson.summary(lang), sheet.body, markdown=True, colour=sheet.grey))
    title = step.title(lang) if step.title else tr("Step {n}", n=step.index)
    top.append(sheet.text(f"{number}. {title}", sheet.heading))
    top.append(sheet.text(step.text(lang), sheet.body, markdown=True))
    goal = lab.sheet_goal_html(step, lang)
    if goal:
        top.append(sheet.text(goal, sheet.body, html=True, colour=sheet.grey))
    rows = lab.sheet_matrices(step, solved, lang)
    known = sheet.matrix_rows([r for r in rows if not r.solution])
    solution_rows = sheet.matrix_rows([r for r in rows if r.solution], indent=3 * mm)
    gap = 2.5 * mm
    top_h = sum(d.size().height() + gap for d in top) + 1.5 * mm
    known_h = sheet.rows_height(known) + (gap if known else 0.0)

    # What goes under it: the solution, or the box to work in (a typed answer's blanks first).
    typed = ex.answer if ex is not None and ex.typed else None
    if solved:
        head = sheet.text(tr("Solution:"), sheet.bold)
        if typed is None:
            notation = ex.solution if ex is not None else ""
            body = sheet.text(notation, sheet.body, width=width - 6 * mm)
            under_h = head.size().height() + body.size().height() + sheet.rows_height(solution_rows)
        else:
            body = None
            under_h = head.size().height() + 14 * mm
        under_h += 6 * mm
        answer_min = under_h
    else:
        head = sheet.text(tr("Your answer:") if typed else tr("Your solution:"), sheet.body,
                          colour=sheet.grey)  # fmt: skip
        answer_min = SHEET_ANSWER_MM * mm + (14 * mm if typed else 0.0)
    footer_h = SHEET_FOOTER_MM * mm

    # The figure: as large as the page allows, its text at print size whatever its size.
    scale = width / SHEET_FIGURE_PX  # device units per screen pixel
    lo, hi = SHEET_FIGURE_ASPECT
    room = sheet.bottom - footer_h - top_h - known_h - answer_min - 2 * gap
    if not solved and room < lo * SHEET_FIGURE_PX * scale:
        room += answer_min - SHEET_MIN_ANSWER_MM * mm - (14 * mm if typed else 0.0)
    h_px = int(room / scale)
    w_px = SHEET_FIGURE_PX
    if h_px < lo * w_px:  # a long task: a narrower figure, the same size of text
        w_px = max(SHEET_MIN_FIGURE_PX, int(h_px / lo))
        h_px = int(lo * w_px)
        if h_px * scale > room:  # and only then smaller text: nothing may run off the page
            scale = max(room, 20 * mm) / h_px
    h_px = min(h_px, int(hi * w_px))

    y = 0.0
    for doc in top:
        y = sheet.draw(doc, 0, y) + gap
    y += 1.5 * mm
    if known:
        y = sheet.draw_rows(known, y) + gap - 1.5 * mm
    x0 = (width - w_px * scale) / 2
    figure, fig_rect, rasters, text_pt = _draw_figure(sheet, lab, x0, y, w_px, h_px, scale)
    y = fig_rect.bottom() + gap

    # The answer area takes the rest of the page.
    box = QRectF(0, y, width, max(sheet.bottom - footer_h - y - mm, answer_min))
    answer_mm = 0.0
    p.save()
    p.setBrush(Qt.BrushStyle.NoBrush)
    if solved:
        p.setPen(QPen(QColor(120, 150, 200), 0.3 * mm))
        box.setHeight(min(box.height(), under_h))
        p.drawRoundedRect(box, 2 * mm, 2 * mm)
        yy = sheet.draw(head, 3 * mm, box.top() + 2 * mm)
        if typed is not None:
            yy = sheet.blanks(typed, yy, lang, solved=True)
        else:
            yy = sheet.draw(body, 3 * mm, yy + mm)
            yy = sheet.draw_rows(solution_rows, yy + 1.5 * mm, 3 * mm)
    else:
        p.setPen(QPen(QColor(170, 170, 170), 0.3 * mm))
        p.drawRoundedRect(box, 2 * mm, 2 * mm)
        answer_mm = box.height() / mm
        yy = sheet.draw(head, 3 * mm, box.top() + 2 * mm)
        if typed is not None:
            yy = sheet.blanks(typed, yy, lang, solved=False)
    p.restore()
    content_bottom = max(box.bottom(), yy)

    p.setFont(sheet.small)
    p.setPen(sheet.grey)
    foot = QRectF(0, sheet.bottom - footer_h, width, footer_h)
    align = Qt.AlignmentFlag.AlignBottom
    left, right = f"{lesson.title(lang)} · TransformLab", f"{number} / {count}"
    p.drawText(foot, align | Qt.AlignmentFlag.AlignLeft, left)
    p.drawText(foot, align | Qt.AlignmentFlag.AlignRight, right)

    margin_x, margin_y = SHEET_MARGINS_MM[0], SHEET_MARGINS_MM[1]

    def on_page(r: QRectF) -> tuple[float, float, float, float]:
        return (margin_x + r.x() / mm, margin_y + r.y() / mm, r.width() / mm, r.height() / mm)

    return SheetPage(
        page_mm=sheet.page_mm,
        figure_mm=on_page(fig_rect),
        figure=figure.objectName(),
        raster_mm=tuple(on_page(r) for r, _size in rasters),
        raster_px=tuple(size for _r, size in rasters),
        text_pt=text_pt,
        answer_mm=answer_mm,
        matrices=tuple((r.solution, tuple(r.texts())) for r in rows),
        blanks=tuple(label for label, _n in _blank_labels(typed)),
        content_bottom_mm=margin_y + content_bottom / mm,
        footer_top_mm=margin_y + (sheet.bottom - footer_h) / mm,
    )


def _blank_labels(answer):
    from state.lessons.answers import answer_blanks

    return answer_blanks(answer) if answer is not None else []


def _draw_figure(sheet: Sheet, lab, x: float, y: float, w_px: int, h_px: int, scale: float):
    """The lab's figure, ``w_px`` x ``h_px`` screen pixels, drawn at (x, y) ``scale`` device
    units a pixel, framed. Returns the widget, its rectangle, the OpenGL images' (rectangle,
    pixel size) and the smallest text as printed (pt)."""
    from PySide6.QtCore import QRectF, Qt
    from PySide6.QtGui import QColor, QPen

    from widgets.common.export import render_print

    figure = lab.figure_widget()
    shown = isolate(lab, figure)
    try:
        fit_widget(lab, figure, w_px, h_px)
        lab.fit_figure()
        _settle(lab)
        target = QRectF(x, y, figure.width() * scale, figure.height() * scale)
        _scale, images = render_print(sheet.painter, figure, target, paper=QColor("white"))
        rasters = [(r, (round(r.width()), round(r.height()))) for r in images]
        text_pt = printed_text_pt(figure, scale)
    finally:
        for widget in reversed(shown):
            widget.show()
    p = sheet.painter
    p.save()
    p.setPen(QPen(QColor(150, 150, 150), 0.25 * sheet.mm))
    p.setBrush(Qt.BrushStyle.NoBrush)
    p.drawRect(target)
    p.restore()
    return figure, target, rasters, text_pt


def _settle(widget) -> None:
    from cli.screenshot import settle

    settle(widget)


def isolate(lab, figure) -> list:
    """Hide everything in ``lab`` but ``figure`` and the widgets that hold it, so the figure
    alone fills the lab; returns what was hidden (show it again, last first)."""
    from PySide6.QtCore import Qt
    from PySide6.QtWidgets import QSplitterHandle, QWidget

    hidden = []
    widget = figure
    while widget is not lab and widget.parentWidget() is not None:
        parent = widget.parentWidget()
        for other in parent.findChildren(
            QWidget, options=Qt.FindChildOption.FindDirectChildrenOnly
        ):
            if other is widget or other.isWindow() or isinstance(other, QSplitterHandle):
                continue
            if other.isVisibleTo(lab):
                other.hide()
                hidden.append(other)
        widget = parent
    return hidden


def fit_widget(lab, widget, w_px: int, h_px: int) -> None:
    """Resize ``lab`` until ``widget`` (alone in it, see :func:`isolate`) is ``w_px`` x ``h_px``
    (margins and layouts around it measured, not guessed)."""
    for _ in range(4):
        _settle(lab)
        dw, dh = w_px - widget.width(), h_px - widget.height()
        if dw == 0 and dh == 0:
            break
        lab.resize(max(lab.width() + dw, 120), max(lab.height() + dh, 120))
    _settle(lab)


def printed_text_pt(figure, scale: float) -> float:
    """The smallest text of ``figure`` as printed at ``scale`` device units a pixel: its
    widgets' fonts, and the labels an OpenGL view draws over its scene."""
    from PySide6.QtOpenGLWidgets import QOpenGLWidget
    from PySide6.QtWidgets import QWidget

    dpi = figure.logicalDpiY()
    px = []
    for w in (figure, *figure.findChildren(QWidget)):
        if w is figure or w.isVisibleTo(figure):
            f = w.font()
            px.append(f.pointSizeF() * dpi / 72 if f.pointSizeF() > 0 else float(f.pixelSize()))
    views = [figure] if isinstance(figure, QOpenGLWidget) else []
    views += figure.findChildren(QOpenGLWidget)
    for view in views:
        label = getattr(view, "smallest_label_px", lambda: 0.0)()
        if label > 0:
            px.append(label)
    return min(px) * scale * 72 / SHEET_DPI if px else 0.0
