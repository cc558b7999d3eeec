"""The matrix panel: each enabled block's matrix and their product M, drawn as in a textbook.

The product is painted by one ``QtProductView`` (a QWidget with QPainter, inside a horizontal
QScrollArea) rather than a grid of labels: a 100-block stack would otherwise mean thousands of
child widgets to create and lay out on every edit. Long products are elided in the middle, so
an edit formats and measures only the handful of factors a student can actually read.

Column vectors (P' = M·P) show M = Bₙ···B₂·B₁; row vectors (P' = P·Mᵀ) show every matrix
transposed and the product reversed, Mᵀ = B₁ᵀ·B₂ᵀ···Bₙᵀ, which reads left to right in the
order the blocks are applied. Both are views of the same column-vector state (docs/architecture.md).

Copying: every format copies what is shown (Mᵀ for row vectors), and says which: the status
line names M or Mᵀ, NumPy and GLM code starts with a comment on how to use it (``p @ Mt`` for
a row vector, GLM's ``p * Mt``).
"""

from __future__ import annotations

import functools
import math
from dataclasses import dataclass

import numpy as np
from PySide6.QtCore import QEasingCurve, QPointF, QRectF, QSize, Qt, QTimer, QVariantAnimation
from PySide6.QtCore import Signal as QtSignal
from PySide6.QtGui import (
    QAction,
    QColor,
    QFont,
    QFontMetricsF,
    QGuiApplication,
    QPainter,
    QPalette,
    QPen,
    QStaticText,
)
from PySide6.QtWidgets import (
    QCheckBox,
    QComboBox,
    QFrame,
    QHBoxLayout,
    QLabel,
    QMenu,
    QPushButton,
    QScrollArea,
    QSizePolicy,
    QVBoxLayout,
    QWidget,
)

from state.formatting import format_matrix, format_number
from state.i18n import N_, NC_, tr, tr_ctx
from widgets import style
from widgets.common.binding import subscribe, updating
from widgets.common.flow_layout import FlowLayout

FORMATS = ("text", "latex", "numpy", "glm")
# Msgids of the context "copy format": "Text" is one word here, whatever it is elsewhere.
_FORMAT_TITLES = {
    "text": NC_("copy format", "Text"),
    "latex": NC_("copy format", "LaTeX (bmatrix)"),
    "numpy": NC_("copy format", "NumPy"),
    "glm": NC_("copy format", "GLM (C++)"),
}
_FORMAT_ACTIONS = {
    "text": ("copyAsText", N_("Copy M as text")),
    "latex": ("copyAsLatex", N_("Copy M as LaTeX (bmatrix)")),
    "numpy": ("copyAsNumpy", N_("Copy M as NumPy code")),
    "glm": ("copyAsGlm", N_("Copy M as GLM (C++) code")),
}

_SUBSCRIPTS = str.maketrans("0123456789", "₀₁₂₃₄₅₆₇₈₉")
TRANSPOSE = "ᵀ"


def subscript(n: int) -> str:
    return str(n).translate(_SUBSCRIPTS)


@functools.lru_cache(maxsize=8192)
def _number(x: float, decimals: int, exact: bool) -> str:
    # Stacks repeat the same few values (0, 1, cos 30°...) in every factor, and a drag
    # re-formats them on every mouse move, so the formatter's answers are worth keeping.
    return format_number(x, decimals=decimals, exact=exact)


def format_entries(m: np.ndarray, decimals: int, exact: bool) -> list[list[str]]:
    """The shown text of every entry of ``m`` (rows of strings), as format_number writes it."""
    return [[_number(float(x), decimals, exact) for x in row] for row in np.asarray(m)]


def typeset(text: str) -> str:
    # format_number writes ASCII "-" (it must paste into code); on screen the typographic
    # minus is as wide as "+" and lines columns up the way a printed matrix does.
    return text.replace("-", "\u2212")


def transposed_label(label: str) -> str:
    # "T(3, 2)⁻¹ᵀ" would read as the inverse of a transpose sign; bracket anything compound.
    if len(label) <= 2:
        return label + TRANSPOSE
    return f"({label}){TRANSPOSE}" if label.endswith("⁻¹") else label + TRANSPOSE


# ---- the painted product -------------------------------------------------------------------


@dataclass
class MatrixFigure:
    """One bracketed matrix with a label (and a smaller sub-label) underneath."""

    texts: list[list[str]]
    label: str = ""
    sublabel: str = ""
    tone: str = "normal"  # "normal" | "dim" (not applied yet) | "partial" (being applied)
    bold: bool = False
    highlight: frozenset = frozenset()  # (row, col) of the shown matrix


@dataclass
class Operator:
    """A "·" or "=" between factors, or the "···" standing for an elided run of factors."""

    text: str
    label: str = ""
    sublabel: str = ""
    tone: str = "normal"


class QtProductView(QWidget):
    """Paints a row of matrices and operators: [B₃]·[B₂]·[B₁] = [M]."""

    def __init__(
        self, parent: QWidget | None = None, pad_left: bool = True, pad_right: bool = True
    ) -> None:
        super().__init__(parent)
        self.setObjectName("productView")
        self._pad_sides = (pad_left, pad_right)
        self.setAutoFillBackground(True)
        self.setBackgroundRole(QPalette.ColorRole.Base)
        self.setFocusPolicy(Qt.FocusPolicy.StrongFocus)
        self.setSizePolicy(QSizePolicy.Policy.Expanding, QSizePolicy.Policy.Expanding)
        self._items: list[MatrixFigure | Operator] = []
        self._layout: list[tuple[float, float, dict]] = []  # (x, width, geometry) per item
        self._size = QSize(0, 0)
        self._highlight_level = 0.0
        self._reserve_sign = False
        self._metrics()

    # -- content --

    def set_items(self, items: list[MatrixFigure | Operator]) -> None:
        old_items, old_layout = self._items, self._layout
        self._items = list(items)
        self._relayout(repaint=False)
        if len(old_items) == len(self._items) and [g[:2] for g in old_layout] == [
            g[:2] for g in self._layout
        ]:
            # Same places: repaint only the figures whose numbers changed (a drag changes one
            # factor and the result, not the whole product).
            for index, (old, new) in enumerate(zip(old_items, self._items)):
                if old != new:
                    self.update(self.item_rect(index).toAlignedRect().adjusted(-2, 0, 2, 0))
        else:
            self.update()

    def set_reserve_sign(self, on: bool) -> None:
        """Columns as wide as their entries with a minus sign, whatever their sign: numbers
        that change sign while a slider moves then never change the product's size (each
        change of size is a relayout of the panels around it)."""
        self._reserve_sign = bool(on)
        self._relayout()

    def set_padding(self, left: bool, right: bool) -> None:
        """Whether the product keeps its margin on each side (off where views sit side by side)."""
        self._pad_sides = (left, right)

    def items(self) -> list[MatrixFigure | Operator]:
        return list(self._items)

    def set_highlight_level(self, level: float) -> None:
        self._highlight_level = max(0.0, min(1.0, float(level)))
        self.update()

    def item_rect(self, index: int) -> QRectF:
        x, w, _ = self._layout[index]
        return QRectF(x, 0, w, self._size.height())

    # -- geometry --

    def _metrics(self) -> None:
        base = QFont(self.font())
        size = base.pointSizeF() if base.pointSizeF() > 0 else 10.0
        self._entry_font = QFont(base)
        self._entry_font.setPointSizeF(size * 1.15)
        self._label_font = QFont(base)
        self._bold_font = QFont(base)
        self._bold_font.setBold(True)
        self._sub_font = QFont(base)
        self._sub_font.setPointSizeF(size * 0.85)
        self._op_font = QFont(base)
        self._op_font.setPointSizeF(size * 1.6)
        self._fm = QFontMetricsF(self._entry_font)
        self._widths: dict = {}  # measured texts: entries by text, labels by a tuple
        self._statics: dict[str, QStaticText] = {}
        self._lfm = QFontMetricsF(self._bold_font)
        self._sfm = QFontMetricsF(self._sub_font)
        self._ofm = QFontMetricsF(self._op_font)
        em = self._fm.horizontalAdvance("M")
        self._em = em
        self._pad = round(em * 0.6)
        self._row_h = self._fm.height() * 1.3
        self._col_gap = em * 1.0
        self._bracket_w = max(5.0, em * 0.4)
        self._inner = em * 0.45
        self._vpad = em * 0.2
        self._label_gap = em * 0.3

    def _entry_width(self, text: str) -> float:
        # A long product repeats the same few entries ("0", "1", "0.940"); measuring each
        # text once keeps a 100-factor relayout cheap.
        if self._reserve_sign and not text.startswith("-"):
            text = "-" + text
        width = self._widths.get(text)
        if width is None:
            width = self._widths[text] = self._fm.horizontalAdvance(typeset(text))
        return width

    def _label_width(self, label: str, sublabel: str) -> float:
        width = self._widths.get(("label", label, sublabel))
        if width is None:
            width = max(
                self._lfm.horizontalAdvance(typeset(label)), self._sfm.horizontalAdvance(sublabel)
            )
            if len(self._widths) > 8192:  # angles in sub-labels: every drag brings new ones
                self._widths.clear()
            self._widths[("label", label, sublabel)] = width
        return width

    def _static(self, text: str) -> QStaticText:
        # Entries repeat from frame to frame; a QStaticText keeps its laid-out glyphs, which
        # drawText would lay out again on every paint.
        st = self._statics.get(text)
        if st is None:
            st = QStaticText(typeset(text))
            st.setTextFormat(Qt.TextFormat.PlainText)
            st.prepare(font=self._entry_font)
            if len(self._statics) > 4096:
                self._statics.clear()
            self._statics[text] = st
        return st

    def _rows(self) -> int:
        return max((len(it.texts) for it in self._items if isinstance(it, MatrixFigure)), default=3)

    def _matrix_height(self) -> float:
        return self._rows() * self._row_h + 2 * self._vpad

    def _relayout(self, repaint: bool = True) -> None:
        x = float(self._pad if self._pad_sides[0] else 0)
        self._layout = []
        for item in self._items:
            label_w = self._label_width(item.label, item.sublabel)
            if isinstance(item, MatrixFigure):
                cols = max((len(r) for r in item.texts), default=0)
                col_w = [
                    max(self._entry_width(r[c]) for r in item.texts if c < len(r))
                    for c in range(cols)
                ]
                body = sum(col_w) + self._col_gap * max(cols - 1, 0) + 2 * self._inner
                mat_w = body + 2 * self._bracket_w * 0.25  # the bracket's stroke sits outside
                w = max(mat_w, label_w) + self._em * 0.1
                geo = {"col_w": col_w, "mat_w": mat_w}
            else:
                op_w = self._ofm.horizontalAdvance(item.text) + self._em * 0.7
                w = max(op_w, label_w + self._em * 0.4)
                geo = {}
            self._layout.append((x, w, geo))
            x += w
        width = math.ceil(x + (self._pad if self._pad_sides[1] else 0))
        has_sub = any(item.sublabel for item in self._items)
        height = math.ceil(
            2 * self._pad
            + self._matrix_height()
            + self._label_gap
            + self._lfm.height()
            + (self._sfm.height() if has_sub else 0)
            + 2 * self._bracket_w * 0.2
        )
        size = QSize(width, height)
        if size != self._size:
            # Only a real change of size asks the layouts above for a new geometry: each
            # request climbs to the main window, whose tab widget then repaints everything.
            self._size = size
            self.setMinimumSize(size)
            self.updateGeometry()
        if repaint:
            self.update()

    def sizeHint(self) -> QSize:  # noqa: N802 - Qt override
        return self._size

    def minimumSizeHint(self) -> QSize:  # noqa: N802 - Qt override
        return self._size

    def changeEvent(self, event) -> None:  # noqa: N802 - Qt override
        if event.type() == event.Type.FontChange:
            self._metrics()
            self._relayout()
        super().changeEvent(event)

    # -- painting --

    def _tone_color(self, tone: str) -> QColor:
        pal = self.palette()
        color = QColor(pal.color(QPalette.ColorRole.Text))
        if tone == "dim":
            color.setAlphaF(0.35)
        return color

    def paintEvent(self, event) -> None:  # noqa: N802 - Qt override
        painter = QPainter(self)
        painter.setRenderHint(QPainter.RenderHint.Antialiasing, True)
        painter.setRenderHint(QPainter.RenderHint.TextAntialiasing, True)
        exposed = event.rect()
        top = self._pad + self._bracket_w * 0.2
        mat_h = self._matrix_height()
        # Paint only what the scroll area exposes: a wide "show all" product costs no more.
        for item, (x, w, geo) in zip(self._items, self._layout):
            if x > exposed.right() + 1 or x + w < exposed.left() - 1:
                continue
            if isinstance(item, MatrixFigure):
                self._paint_matrix(painter, item, x, w, geo, top, mat_h)
            else:
                self._paint_operator(painter, item, x, w, top, mat_h)
        painter.end()

    def _paint_labels(self, painter: QPainter, item, x: float, w: float, y: float) -> None:
        color = self._tone_color(item.tone)
        if item.tone == "partial":
            color = QColor(style.COLORS["highlight"])
        painter.setPen(color)
        painter.setFont(self._bold_font if getattr(item, "bold", False) else self._label_font)
        lh = self._lfm.height()
        painter.drawText(QRectF(x, y, w, lh), Qt.AlignmentFlag.AlignCenter, typeset(item.label))
        if item.sublabel:
            sub = QColor(color)
            sub.setAlphaF(color.alphaF() * 0.7)
            painter.setPen(sub)
            painter.setFont(self._sub_font)
            painter.drawText(
                QRectF(x, y + lh, w, self._sfm.height()),
                Qt.AlignmentFlag.AlignCenter,
                item.sublabel,
            )

    def _paint_matrix(self, painter, item: MatrixFigure, x, w, geo, top, mat_h) -> None:
        col_w, mat_w = geo["col_w"], geo["mat_w"]
        left = x + (w - mat_w) / 2
        right = left + mat_w
        bottom = top + mat_h
        color = self._tone_color(item.tone)
        ext = self._bracket_w * 0.2  # brackets reach a little past the first and last row

        pen = QPen(color, max(1.4, self._em / 9))
        pen.setCapStyle(Qt.PenCapStyle.FlatCap)
        pen.setJoinStyle(Qt.PenJoinStyle.MiterJoin)
        painter.setPen(pen)
        bw = self._bracket_w
        painter.drawPolyline(
            [
                QPointF(left + bw, top - ext),
                QPointF(left, top - ext),
                QPointF(left, bottom + ext),
                QPointF(left + bw, bottom + ext),
            ]
        )
        painter.drawPolyline(
            [
                QPointF(right - bw, top - ext),
                QPointF(right, top - ext),
                QPointF(right, bottom + ext),
                QPointF(right - bw, bottom + ext),
            ]
        )

        level = self._highlight_level
        hl = QColor(style.COLORS["highlight"])
        painter.setFont(self._entry_font)
        cx = left + self._inner + self._bracket_w * 0.25
        col_x = []
        for cw in col_w:
            col_x.append(cx)
            cx += cw + self._col_gap
        for r, row in enumerate(item.texts):
            y = top + self._vpad + r * self._row_h
            for c, text in enumerate(row):
                cell = QRectF(col_x[c], y, col_w[c], self._row_h)
                if level > 0 and (r, c) in item.highlight:
                    back = QColor(hl)
                    back.setAlphaF(0.55 * level)
                    painter.setPen(Qt.PenStyle.NoPen)
                    painter.setBrush(back)
                    m = self._col_gap * 0.35
                    painter.drawRoundedRect(cell.adjusted(-m, 1, m, -1), 3, 3)
                    painter.setBrush(Qt.BrushStyle.NoBrush)
                painter.setPen(color)
                st = self._static(text)
                size = st.size()
                painter.drawStaticText(
                    QPointF(
                        cell.x() + (cell.width() - size.width()) / 2,
                        cell.y() + (cell.height() - size.height()) / 2,
                    ),
                    st,
                )
        self._paint_labels(painter, item, x, w, bottom + ext + self._label_gap)

    def _paint_operator(self, painter, item: Operator, x, w, top, mat_h) -> None:
        painter.setPen(self._tone_color(item.tone))
        painter.setFont(self._op_font)
        painter.drawText(QRectF(x, top, w, mat_h), Qt.AlignmentFlag.AlignCenter, item.text)
        if item.label or item.sublabel:
            ext = self._bracket_w * 0.2
            self._paint_labels(painter, item, x, w, top + mat_h + ext + self._label_gap)


class QtProductScroll(QScrollArea):
    """A horizontal scroller exactly as tall as its product, plus the scroll bar when needed."""

    def __init__(
        self, view: QtProductView, parent: QWidget | None = None, snug: bool = False
    ) -> None:
        super().__init__(parent)
        self._view = view
        self._snug = snug  # no wider than the product, so what follows it sits right after it
        self._fitted_hint = None
        self.setWidget(view)
        self.setWidgetResizable(True)
        self.setVerticalScrollBarPolicy(Qt.ScrollBarPolicy.ScrollBarAlwaysOff)
        self.setHorizontalScrollBarPolicy(Qt.ScrollBarPolicy.ScrollBarAsNeeded)
        self.setSizePolicy(QSizePolicy.Policy.Expanding, QSizePolicy.Policy.Fixed)
        self.viewport().setBackgroundRole(QPalette.ColorRole.Base)
        self.viewport().setAutoFillBackground(True)

    def fit(self) -> None:
        frame = 2 * self.frameWidth()
        # Reserving the scroll bar always would leave an empty strip under short products.
        needed = self._view.minimumWidth() > self.width() - frame
        bar = self.horizontalScrollBar().sizeHint().height() if needed else 0
        height = self._view.minimumHeight() + frame + bar
        if height != self.height() or self.minimumHeight() != height:
            self.setFixedHeight(height)
        if self._snug:
            # setMaximumWidth() asks for a new layout itself when the width changes; the size
            # hint (the view's width, this height) is announced only when it changed.
            self.setMaximumWidth(self._view.minimumWidth() + frame)
            hint = (self._view.minimumWidth(), self.height())
            if hint != self._fitted_hint:
                self._fitted_hint = hint
                self.updateGeometry()

    def sizeHint(self) -> QSize:  # noqa: N802 - Qt override
        if not self._snug:
            return super().sizeHint()
        frame = 2 * self.frameWidth()
        return QSize(self._view.minimumWidth() + frame, self.height())

    def minimumSizeHint(self) -> QSize:  # noqa: N802 - Qt override
        return QSize(min(120, self._view.minimumWidth()), self.height())

    def resizeEvent(self, event) -> None:  # noqa: N802 - Qt override
        super().resizeEvent(event)
        self.fit()


def product_items(
    factors: list[MatrixFigure], result: MatrixFigure | None, eq: str = "="
) -> list[MatrixFigure | Operator]:
    """Factors separated by "·" (an Operator in the list is kept as it is), then "= result"."""
    items: list[MatrixFigure | Operator] = []
    for f in factors:
        if items and isinstance(f, MatrixFigure) and isinstance(items[-1], MatrixFigure):
            items.append(Operator("·"))
        items.append(f)
    if result is not None:
        if items:
            items.append(Operator(eq))
        items.append(result)
    return items


def stack_items(
    stack, *, row: bool, decimals: int, exact: bool, result: str = "M"
) -> list[MatrixFigure | Operator]:
    """A stack's enabled blocks and their product as the panel paints them, [Bₙ]···[B₁] = [M]
    (row vectors: every matrix transposed, the product reversed); one block is not repeated
    as its own product."""
    enabled = [(i, b) for i, b in enumerate(stack.blocks) if b.enabled]
    order = enabled if row else enabled[::-1]
    t = TRANSPOSE if row else ""
    factors = [
        MatrixFigure(
            format_entries(b.matrix.T if row else b.matrix, decimals, exact),
            label=transposed_label(b.label) if row else b.label,
            sublabel=f"B{subscript(i + 1)}{t}",
        )
        for i, b in order
    ]
    m = stack.matrix.T if row else stack.matrix
    product = MatrixFigure(format_entries(m, decimals, exact), label=result + t, bold=True)
    if len(factors) == 1:
        factors[0].sublabel = result + t
        return factors
    return product_items(factors, product)


@dataclass
class SheetMatrices:
    """One row of typeset matrices on a hand-out page: what it is ("In the stack:"; "" for
    none: a solution's row is printed under the solution) and the product, as a matrix
    panel paints it."""

    caption: str
    items: list[MatrixFigure | Operator]
    solution: bool = False  # part of the solution (printed with it, only with --solved)

    def texts(self) -> list[str]:
        """Every label and entry, as printed (tests look for them in the PDF's text)."""
        out = [self.caption]
        for item in self.items:
            out += [item.label, item.sublabel]
            if isinstance(item, MatrixFigure):
                out += [typeset(t) for line in item.texts for t in line]
            else:
                out.append(item.text)
        return [t for t in out if t]


def print_view(items: list[MatrixFigure | Operator], point_size: float) -> QtProductView:
    """A product view laid out for paper (not shown): ``items`` with the labels at
    ``point_size``, the entries a little larger, the sub-labels a little smaller."""
    view = QtProductView(pad_left=False, pad_right=False)
    font = QFont(view.font())
    font.setPointSizeF(point_size)
    view.setFont(font)
    view.set_items(items)
    view.resize(view.sizeHint())
    return view


# ---- the panel -----------------------------------------------------------------------------


class QtMatrixPanel(QWidget):
    """Each enabled block's matrix and the composed M, for 2D (3x3) and 3D (4x4) workbenches.

    Public API: ``copy_matrix(fmt)`` / ``matrix_text(fmt)`` for fmt in FORMATS (the Edit menu
    calls them), ``highlighted_entries()`` (entries of M, in column-vector indexing, that the
    last edit changed and are still lit), ``result_texts()`` / ``factor_texts()`` /
    ``factor_labels()`` (what is shown, for tests and automation), ``copy_actions()``.
    """

    MAX_FACTORS = 8  # more enabled blocks than this and the middle of the product is elided
    KEEP_ENDS = 2  # factors kept at each end of an elided product
    HIGHLIGHT_MS = 1000

    copied = QtSignal(str)  # the format, after the clipboard was set

    def __init__(self, workbench, parent: QWidget | None = None) -> None:
        super().__init__(parent)
        self._wb = workbench
        self.setObjectName("matrixPanel")
        self.setAccessibleName(tr("Matrix panel"))
        self._result_m_texts: list[list[str]] | None = None
        self._highlight: frozenset = frozenset()
        self._show_all = False
        self._build()
        self._anim = QVariantAnimation(self)
        self._anim.setStartValue(1.0)
        self._anim.setEndValue(0.0)
        self._anim.setDuration(self.HIGHLIGHT_MS)
        # Stay bright for a moment, then fade: a quick edit is noticed, a slow drag stays lit.
        self._anim.setEasingCurve(QEasingCurve.Type.InQuad)
        self._anim.valueChanged.connect(self._result_view.set_highlight_level)
        self._anim.finished.connect(self._on_highlight_end)
        self._connect_state()
        self._sync_convention()
        self._refresh()

    def _build(self) -> None:
        self.setContextMenuPolicy(Qt.ContextMenuPolicy.CustomContextMenu)
        self.customContextMenuRequested.connect(self._show_context_menu)

        self._convention = QComboBox(self)
        self._convention.setObjectName("conventionSwitch")
        self._convention.setAccessibleName(tr("Convention"))
        self._convention.setToolTip(
            tr("Choose how points are written: as columns (GLM, OpenGL) or as rows (DirectX)")
        )
        self._convention.addItem(tr("Column vectors: P' = M·P"), "column")
        self._convention.addItem(tr("Row vectors: P' = P·Mᵀ"), "row")
        self._convention.currentIndexChanged.connect(self._on_convention_pick)
        self._convention.setSizeAdjustPolicy(
            QComboBox.SizeAdjustPolicy.AdjustToMinimumContentsLengthWithIcon
        )
        self._convention.setMinimumContentsLength(10)
        convention_label = QLabel(tr("Convention:"), self)
        convention_label.setBuddy(self._convention)

        self._actions: dict[str, QAction] = {}
        self._copy_menu = QMenu(self)
        self._copy_menu.setObjectName("copyMatrixMenu")
        for fmt in FORMATS:
            name, text = _FORMAT_ACTIONS[fmt]
            action = QAction(tr_ctx("copy format", _FORMAT_TITLES[fmt]), self)
            action.setObjectName(name)
            action.setToolTip(tr(text))
            action.setStatusTip(tr(text))
            action.triggered.connect(functools.partial(self.copy_matrix, fmt))
            self._actions[fmt] = action
            self._copy_menu.addAction(action)
        # A QPushButton draws its menu arrow beside the text; a QToolButton's overlaps it.
        self._copy_button = QPushButton(self)
        self._copy_button.setObjectName("copyMatrixButton")
        self._copy_button.setText(tr("Copy M as"))
        self._copy_button.setAccessibleName(tr("Copy M as"))
        self._copy_button.setToolTip(
            tr("Copy the composed matrix M to the clipboard")
            + "\n"
            + tr(
                "Every format copies the matrix as shown: Mᵀ for row vectors; code says which "
                "in a comment."
            )
        )
        self._copy_button.setMenu(self._copy_menu)

        self._show_all_box = QCheckBox(tr("Show all factors"), self)
        self._show_all_box.setObjectName("showAllFactors")
        self._show_all_box.setAccessibleName(tr("Show all factors"))
        self._show_all_box.setToolTip(
            tr("Draw every block's matrix instead of eliding the middle of a long product")
        )
        self._show_all_box.toggled.connect(self._on_show_all_toggle)

        self._status = _ElidedLabel(self)
        self._status.setObjectName("copyStatus")
        self._status_timer = QTimer(self)
        self._status_timer.setSingleShot(True)
        self._status_timer.setInterval(2500)
        self._status_timer.timeout.connect(self._status.clear)

        # A flow, so a narrow centre column wraps the controls instead of holding the window
        # wide; each label stays with its control.
        top = FlowLayout(spacing=12)
        convention_box = QWidget(self)
        convention_row = QHBoxLayout(convention_box)
        convention_row.setContentsMargins(0, 0, 0, 0)
        convention_row.addWidget(convention_label)
        convention_row.addWidget(self._convention)
        copy_box = QWidget(self)
        copy_row = QHBoxLayout(copy_box)
        copy_row.setContentsMargins(0, 0, 0, 0)
        copy_row.addWidget(self._copy_button)
        top.addWidget(convention_box)
        top.addWidget(copy_box)
        top.addWidget(self._show_all_box)
        # Its own item of the flow: a long "Copied Mᵀ as LaTeX (bmatrix)" goes to the next
        # line instead of being cut at the panel's edge (and is elided only where even a
        # line of its own is too narrow).
        top.addWidget(self._status)

        self._note = QLabel(
            tr(
                "GLM and OpenGL use column vectors; DirectX and some textbooks use row "
                "vectors — the same transformation, transposed."
            ),
            self,
        )
        self._note.setObjectName("conventionNote")
        self._note.setWordWrap(True)
        self._note.setForegroundRole(QPalette.ColorRole.PlaceholderText)

        self._formula = QLabel(self)
        self._formula.setObjectName("productFormula")
        self._formula.setTextInteractionFlags(Qt.TextInteractionFlag.TextSelectableByMouse)
        formula_font = QFont(self._formula.font())
        formula_font.setPointSizeF(max(formula_font.pointSizeF(), 9.0) * 1.1)
        self._formula.setFont(formula_font)

        self._step_note = QLabel(self)
        self._step_note.setObjectName("stepNote")
        self._step_note.setWordWrap(True)

        # The factors scroll; "= M" is pinned beside them, so M stays in sight however long
        # the product is and wherever the student scrolled to.
        self._product_frame = QFrame(self)
        self._product_frame.setObjectName("productFrame")
        self._product_frame.setFrameShape(QFrame.Shape.StyledPanel)
        self._product_frame.setBackgroundRole(QPalette.ColorRole.Base)
        self._product_frame.setAutoFillBackground(True)
        self._product_frame.setSizePolicy(QSizePolicy.Policy.Expanding, QSizePolicy.Policy.Fixed)
        self._view = QtProductView(pad_right=False)
        self._view.setAccessibleName(tr("Matrix product"))
        self._view.setAccessibleDescription(tr("The blocks' matrices and their product M"))
        self._view.setContextMenuPolicy(Qt.ContextMenuPolicy.NoContextMenu)
        self._scroll = QtProductScroll(self._view, self._product_frame, snug=True)
        self._scroll.setObjectName("matrixScroll")
        self._scroll.setFrameShape(QFrame.Shape.NoFrame)
        self._result_view = QtProductView(self._product_frame, pad_left=False)
        self._result_view.setObjectName("resultView")
        self._result_view.setAccessibleName("M")
        self._result_view.setContextMenuPolicy(Qt.ContextMenuPolicy.NoContextMenu)
        self._result_view.setSizePolicy(QSizePolicy.Policy.Fixed, QSizePolicy.Policy.Fixed)
        frame_layout = QHBoxLayout(self._product_frame)
        frame_layout.setContentsMargins(1, 1, 1, 1)
        frame_layout.setSpacing(0)
        frame_layout.addWidget(self._scroll, 1, Qt.AlignmentFlag.AlignTop)
        frame_layout.addWidget(self._result_view, 0, Qt.AlignmentFlag.AlignTop)
        frame_layout.addStretch(0)

        self._disabled_note = QLabel(self)
        self._disabled_note.setObjectName("disabledNote")
        self._disabled_note.setWordWrap(True)
        self._disabled_note.setForegroundRole(QPalette.ColorRole.PlaceholderText)

        # Everything sits in a scroll area: a short window (1024×680 with the lesson dock) then
        # scrolls the panel instead of cutting off the product under the canvas.
        self._body = QWidget()
        self._body.setObjectName("matrixPanelBody")
        layout = QVBoxLayout(self._body)
        layout.addLayout(top)
        layout.addWidget(self._note)
        layout.addWidget(self._formula)
        layout.addWidget(self._step_note)
        layout.addWidget(self._product_frame)
        layout.addWidget(self._disabled_note)
        layout.addStretch(1)
        self._body_scroll = QScrollArea(self)
        self._body_scroll.setObjectName("matrixPanelScroll")
        self._body_scroll.setFrameShape(QFrame.Shape.NoFrame)
        self._body_scroll.setWidgetResizable(True)
        self._body_scroll.setWidget(self._body)
        outer = QVBoxLayout(self)
        outer.setContentsMargins(0, 0, 0, 0)
        outer.addWidget(self._body_scroll)

    def sizeHint(self) -> QSize:  # noqa: N802 - Qt override
        return self._body.sizeHint()

    def minimumSizeHint(self) -> QSize:  # noqa: N802 - Qt override
        # Narrower than the product (√3/2 entries, a long M) scrolls sideways too.
        bar = self._body_scroll.verticalScrollBar().sizeHint().width()
        body = self._body.minimumSizeHint()
        return QSize(min(body.width() + bar, 200), min(body.height(), 120))

    def _connect_state(self) -> None:
        wb = self._wb
        links = [
            (wb.stack_changed, self._on_stack_change),
            (wb.settings_changed, self._on_settings_change),
            (wb.step_changed, self._on_step_change),
        ]
        subscribe(self, links)

    # -- state -> view --

    def _on_stack_change(self, old=None, new=None) -> None:
        self._refresh(highlight=True)

    def _on_settings_change(self, old=None, new=None) -> None:
        self._sync_convention()
        self._refresh()

    def _on_step_change(self) -> None:
        self._refresh()

    def _sync_convention(self) -> None:
        index = self._convention.findData(self._wb.settings.convention)
        if index >= 0 and index != self._convention.currentIndex():
            with updating(self._convention):
                self._convention.setCurrentIndex(index)

    def _on_convention_pick(self, index: int) -> None:
        convention = self._convention.itemData(index)
        if convention and convention != self._wb.settings.convention:
            self._wb.update_settings(convention=convention)

    def _on_show_all_toggle(self, checked: bool) -> None:
        self._show_all = bool(checked)
        self._refresh()

    def _step_state(self, index: int, n: int) -> tuple[str, float]:
        """("applied" | "partial" | "pending", fraction) of block ``index`` at the step."""
        return self._wb.block_state(index)

    def _visible_positions(self, count: int, keep: set[int]) -> list[int]:
        if self._show_all or count <= self.MAX_FACTORS:
            return list(range(count))
        ends = set(range(self.KEEP_ENDS)) | set(range(count - self.KEEP_ENDS, count))
        return sorted(ends | {p for p in keep if 0 <= p < count})

    def _refresh(self, highlight: bool = False) -> None:
        wb = self._wb
        settings = wb.settings
        decimals, exact = settings.decimals, settings.exact
        row = settings.convention == "row"
        blocks = wb.stack.blocks
        n = len(blocks)
        # step == n (every block applied) is still a step-through: the note says "3 of 3".
        stepping = wb.step is not None
        enabled = [i for i, b in enumerate(blocks) if b.enabled]
        # Displayed order: written order (Bₙ first) for column vectors, application order for rows.
        order = enabled if row else enabled[::-1]

        states = {i: self._step_state(i, n) for i in enabled}
        keep: set[int] = set()
        if stepping:
            for pos, i in enumerate(order):
                if states[i][0] == "partial":
                    keep |= {pos - 1, pos, pos + 1}
            # The frontier between applied and pending factors is what the student watches.
            for pos in range(len(order) - 1):
                if states[order[pos]][0] != states[order[pos + 1]][0]:
                    keep |= {pos, pos + 1}
        positions = self._visible_positions(len(order), keep)
        self._show_all_box.setVisible(len(order) > self.MAX_FACTORS)

        factors: list[MatrixFigure | Operator] = []
        names: list[str] = []
        previous = -1
        for pos in positions:
            if pos != previous + 1:
                hidden = order[previous + 1 : pos]
                a, b = hidden[0] + 1, hidden[-1] + 1
                name = f"B{subscript(a)}{'ᵀ' if row else ''}···B{subscript(b)}{'ᵀ' if row else ''}"
                tones = {states[i][0] for i in hidden}
                factors.append(
                    Operator(
                        "···",
                        label=name,
                        sublabel=tr("{n} more", n=len(hidden)),
                        tone="dim" if tones == {"pending"} else "normal",
                    )
                )
                names.append("···")
            previous = pos
            i = order[pos]
            block = blocks[i]
            state, t = states[i]
            m = block.matrix if state != "partial" else block.interpolated(t).matrix
            if row:
                m = m.T
            label = transposed_label(block.label) if row else block.label
            sub = f"B{subscript(i + 1)}{TRANSPOSE if row else ''}"
            names.append(sub)
            if state == "partial":
                sub += f"  {round(t * 100)} %"
            factors.append(
                MatrixFigure(
                    format_entries(m, decimals, exact),
                    label=label,
                    sublabel=sub,
                    tone={"applied": "normal", "partial": "partial", "pending": "dim"}[state],
                )
            )

        result_m = wb.shown_matrix() if stepping else wb.matrix
        m_texts = format_entries(result_m, decimals, exact)
        if highlight and self._result_m_texts is not None:
            old = self._result_m_texts
            if len(old) == len(m_texts):
                changed = frozenset(
                    (r, c)
                    for r, line in enumerate(m_texts)
                    for c, text in enumerate(line)
                    if old[r][c] != text
                )
                if changed:
                    self._start_highlight(changed)
        self._result_m_texts = m_texts
        shown = [list(col) for col in zip(*m_texts)] if row else m_texts
        lit = frozenset((c, r) for r, c in self._highlight) if row else self._highlight
        m_name = "M" + (TRANSPOSE if row else "")
        result = MatrixFigure(
            shown,
            label=m_name,
            sublabel=tr("applied so far") if stepping else "",
            bold=True,
            highlight=lit,
        )
        self._view.set_items(product_items(factors, None))
        self._result_view.set_padding(not factors, True)
        self._result_view.set_items([Operator("="), result] if factors else [result])
        self._scroll.setVisible(bool(factors))
        self._scroll.fit()
        if stepping:
            QTimer.singleShot(0, self._reveal_step)

        vectors = "P' = P·Mᵀ" if row else "P' = M·P"
        product = "I" if not enabled else " · ".join(names).replace(" · ··· · ", " ··· ")
        self._formula.setText(f"{vectors}      {m_name} = {product}")
        if not blocks:
            self._step_note.setText(tr("The stack is empty, so M is the identity matrix."))
        elif stepping:
            k = wb.step
            k_text = str(int(k)) if float(k).is_integer() else f"{k:.2f}".rstrip("0")
            self._step_note.setText(
                tr(
                    "Step-through: {k} of {n} blocks applied; dimmed factors are not applied yet.",
                    k=k_text,
                    n=n,
                )
            )
        else:
            self._step_note.setText("")
        self._step_note.setVisible(bool(self._step_note.text()))
        disabled = [b.label for b in blocks if not b.enabled]
        self._disabled_note.setText(
            tr("Not in the product (disabled): {labels}", labels=", ".join(disabled))
            if disabled
            else ""
        )
        self._disabled_note.setVisible(bool(disabled))
        self._result_view.setAccessibleDescription(
            f"{m_name} = " + "; ".join(", ".join(line) for line in shown)
        )

    # -- highlight --

    def _start_highlight(self, entries: frozenset) -> None:
        self._highlight = entries
        self._anim.stop()
        self._result_view.set_highlight_level(1.0)
        self._anim.start()

    def _on_highlight_end(self) -> None:
        self._highlight = frozenset()
        self._result_view.set_highlight_level(0.0)
        self._refresh_highlight_only()

    def _refresh_highlight_only(self) -> None:
        items = self._result_view.items()
        if items and isinstance(items[-1], MatrixFigure):
            items[-1].highlight = frozenset()
            self._result_view.update()

    def highlighted_entries(self) -> set[tuple[int, int]]:
        """Entries (row, col) of the column-vector M that the last edit changed, while lit."""
        if self._anim.state() != QVariantAnimation.State.Running:
            return set()
        return set(self._highlight)

    # -- what is shown (for tests, automation and screen readers) --

    def result_texts(self) -> list[list[str]]:
        """The entries of the shown result (Mᵀ for row vectors), as displayed."""
        items = self._result_view.items()
        return [list(r) for r in items[-1].texts]

    def factor_texts(self) -> list[list[list[str]]]:
        """The entries of every drawn factor, left to right (elided ones are not drawn)."""
        return [[list(r) for r in it.texts] for it in self._view.items() if _is_factor(it)]

    def factor_labels(self) -> list[str]:
        """Labels under the drawn factors left to right; "···" items give their B-range."""
        return [
            it.label
            for it in self._view.items()
            if _is_factor(it) or (isinstance(it, Operator) and it.text == "···")
        ]

    def factor_tones(self) -> list[str]:
        return [it.tone for it in self._view.items() if _is_factor(it)]

    def formula_text(self) -> str:
        return self._formula.text()

    def product_view(self) -> QtProductView:
        """The painted factors (without "= M", which is ``result_view()``)."""
        return self._view

    def result_view(self) -> QtProductView:
        return self._result_view

    def _reveal_step(self) -> None:
        # Keep the factor being applied in view while Play walks through a long product.
        items = self._view.items()
        factors = [i for i, it in enumerate(items) if isinstance(it, MatrixFigure)]
        target = next((i for i in factors if items[i].tone == "partial"), None)
        if target is None:
            for a, b in zip(factors, factors[1:]):
                if items[a].tone != items[b].tone:
                    target = a if items[a].tone == "dim" else b
                    break
        if target is not None:
            rect = self._view.item_rect(target)
            self._scroll.ensureVisible(int(rect.center().x()), 0, int(rect.width()), 0)

    # -- copying --

    def copy_actions(self) -> list[QAction]:
        """The four "Copy M as ..." actions, for the main window's Edit menu."""
        return [self._actions[fmt] for fmt in FORMATS]

    def shown_name(self) -> str:
        """The name of the matrix the panel shows: M, or Mᵀ for row vectors."""
        return "Mᵀ" if self._wb.settings.convention == "row" else "M"

    def matrix_text(self, fmt: str) -> str:
        """The shown result in ``fmt``: M, or Mᵀ for row vectors, in every format (what the
        student sees is what is pasted); code says in a comment which and how to use it."""
        if fmt not in FORMATS:
            raise ValueError(f"unknown format {fmt!r}; use one of {', '.join(FORMATS)}")
        wb = self._wb
        settings = wb.settings
        m = wb.shown_matrix() if wb.step is not None else wb.matrix
        row = settings.convention == "row"
        if row:
            m = m.T
        # NumPy code can say np.sqrt(2) / 2; GLM's exact literal would be the full double, where
        # cos 90° shows up as 6.123e-17, so GLM gets the shown decimals instead.
        exact = settings.exact and fmt != "glm"
        text = format_matrix(m, fmt, decimals=settings.decimals, exact=exact)
        if fmt == "numpy":
            note = (
                "# Mᵀ, for row vectors: p_new = p @ Mt (p a row [x, y, 1])"
                if row
                else "# M, for column vectors: p_new = M @ p (p a column [x, y, 1])"
            )
            text = f"{note}\n{text}"
        elif fmt == "glm":
            # GLM's vec * mat treats the vector as a row, so Mᵀ is used as p * Mt.
            note = (
                "// Mᵀ, for row vectors: p_new = p * Mt (GLM's vec * mat)"
                if row
                else "// M, for column vectors: p_new = M * p"
            )
            text = f"{note}\n{text}"
        return text

    def copy_matrix(self, fmt: str) -> str:
        """Put the shown matrix on the clipboard in ``fmt`` (one of FORMATS); the text."""
        text = self.matrix_text(fmt)
        QGuiApplication.clipboard().setText(text)
        what = self.shown_name()
        title = tr_ctx("copy format", _FORMAT_TITLES[fmt])
        self._status.setText(tr("Copied {what} as {fmt}", what=what, fmt=title))
        self._status_timer.start()
        self.copied.emit(fmt)
        return text

    def _show_context_menu(self, pos) -> None:
        self._copy_menu.exec(self.mapToGlobal(pos))


class _ElidedLabel(QLabel):
    """A one-line label that shows "…" at the end where its text does not fit, the whole
    text in its tooltip; it asks for its whole text's width."""

    def setText(self, text: str) -> None:  # noqa: N802 - Qt override
        super().setText(text)
        self.setToolTip(text)
        self.updateGeometry()

    def minimumSizeHint(self) -> QSize:  # noqa: N802 - Qt override
        return QSize(0, super().minimumSizeHint().height())

    def paintEvent(self, event) -> None:  # noqa: N802 - Qt override
        painter = QPainter(self)
        metrics = self.fontMetrics()
        shown = metrics.elidedText(self.text(), Qt.TextElideMode.ElideRight, self.width())
        painter.setPen(self.palette().color(self.foregroundRole()))
        painter.drawText(self.rect(), int(Qt.AlignmentFlag.AlignVCenter), shown)

    def shown_text(self) -> str:
        """The text as painted (for the tests)."""
        metrics = self.fontMetrics()
        return metrics.elidedText(self.text(), Qt.TextElideMode.ElideRight, self.width())


def _is_factor(item) -> bool:
    return isinstance(item, MatrixFigure)
