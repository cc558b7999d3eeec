"""The rotation matrix of the gimbal: R = R₁·R₂·R₃ in numbers (one factor per ring, outer
first) and in symbols; near lock the symbols show that R depends only on α ± γ.

The painted product is the workbench's (``widgets.common.matrix_panel``: QtProductView,
MatrixFigure, the number formatting). The symbolic matrix comes from sympy
(``state.gimbal.symbolic``), computed in a worker thread the first time: importing sympy
takes over a second, which a slider drag must never wait for.
"""

from __future__ import annotations

import gc
import math
import threading

from PySide6.QtCore import QObject, QPoint, QRect, QSize, Signal
from PySide6.QtGui import QPalette
from PySide6.QtWidgets import QApplication, QFrame, QLabel, QLayout, QVBoxLayout, QWidget

from state.formatting import format_matrix
from state.gimbal import symbolic
from state.gimbal.document import Derived, Gimbal, degrees_text
from state.i18n import N_, tr
from widgets.common.binding import subscribe
from widgets.common.matrix_panel import (
    MatrixFigure,
    Operator,
    QtProductScroll,
    QtProductView,
    format_entries,
    product_items,
)

GREEK = ("α", "β", "γ")
RING_WORDS = (N_("outer"), N_("middle"), N_("inner"))
DECIMALS = 3


def _symbols_note() -> str:
    return tr("in symbols: cα = cos α, sβ = sin β")


class _Relay(QObject):
    """Carries results from the worker thread to the GUI thread (a queued signal)."""

    done = Signal(object)


_relay: _Relay | None = None
_pending: set = set()


def _get_relay() -> _Relay:
    global _relay
    if _relay is None:
        _relay = _Relay(QApplication.instance())
        # Queued into the GUI thread, whether or not any view still listens.
        _relay.done.connect(lambda payload: _finished(payload[0]))
    return _relay


def _compute(key) -> None:
    try:
        result = symbolic.symbolic_matrix(*key)
    except Exception:  # noqa: BLE001 - a failure shows no symbols, never a traceback
        result = None
    relay = _relay
    if relay is not None:
        relay.done.emit((key, result))
    else:
        _pending.discard(key)


def _start(key) -> None:
    # Python's cyclic garbage collector runs in whichever thread allocates: in the worker it
    # would free views of the GUI thread (Qt objects and OpenGL items held in cycles) off
    # that thread, which crashes. So it waits while a worker runs, and is turned back on in
    # the GUI thread when the result arrives (_finished).
    if not _pending:
        gc.disable()
    _pending.add(key)
    threading.Thread(target=_compute, args=(key,), daemon=True).start()


def _finished(key) -> None:
    _pending.discard(key)
    if not _pending:
        gc.enable()


def _pose_figures(d: Derived):
    """The factors R₁, R₂, R₃ of a pose (outer ring first) and their product R."""
    figures = []
    for ring, (axis, i, m) in enumerate(d.factors):
        figures.append(
            MatrixFigure(
                format_entries(m, DECIMALS, True),
                label=f"R{axis.lower()}({GREEK[i]})",
                sublabel=f"{tr(RING_WORDS[ring])} · {degrees_text(d.pose.angles[i], 1)}°",
            )
        )
    result = MatrixFigure(format_entries(d.matrix, DECIMALS, True), label="R", bold=True)
    return figures, result


def pose_items(d: Derived) -> list:
    """R = R₁·R₂·R₃ of a pose in numbers, one factor per ring from the outer one in."""
    figures, result = _pose_figures(d)
    return product_items(figures, result)


class _WrapLayout(QLayout):
    """Its widgets side by side while they fit, else each further one on a new line, indented:
    "R₁·R₂·R₃ = R" in one line on a wide panel, "= R" under the factors on a narrow one,
    never a scroll bar for the two together."""

    INDENT = 0  # the next line starts with its own sign ("= R") or label

    def __init__(self, parent=None):
        super().__init__(parent)
        self._items = []
        self.setContentsMargins(0, 0, 0, 0)

    def addItem(self, item):  # noqa: N802 - Qt override
        self._items.append(item)

    def count(self):
        return len(self._items)

    def itemAt(self, index):  # noqa: N802
        return self._items[index] if 0 <= index < len(self._items) else None

    def takeAt(self, index):  # noqa: N802
        return self._items.pop(index) if 0 <= index < len(self._items) else None

    def hasHeightForWidth(self):  # noqa: N802
        return True

    def heightForWidth(self, width):  # noqa: N802
        m = self.contentsMargins()
        return self._arrange(QRect(0, 0, width, 0), move=False) + m.top() + m.bottom()

    def setGeometry(self, rect):  # noqa: N802
        super().setGeometry(rect)
        self._arrange(rect, move=True)

    def sizeHint(self):  # noqa: N802
        hints = [it.sizeHint() for it in self._items]
        m = self.contentsMargins()
        return QSize(
            sum(h.width() for h in hints) + m.left() + m.right(),
            max((h.height() for h in hints), default=0) + m.top() + m.bottom(),
        )

    def minimumSize(self):  # noqa: N802
        hints = [it.minimumSize() for it in self._items]
        m = self.contentsMargins()
        width = max((h.width() for h in hints), default=0) + self.INDENT
        return QSize(
            width + m.left() + m.right(), sum(h.height() for h in hints) + m.top() + m.bottom()
        )

    def _arrange(self, rect: QRect, move: bool) -> int:
        rect = rect.marginsRemoved(self.contentsMargins())
        x, y, line = rect.x(), rect.y(), 0
        for k, item in enumerate(self._items):
            hint = item.sizeHint()
            if k and x + hint.width() > rect.right() + 1:
                x, y, line = rect.x() + self.INDENT, y + line, 0
            width = min(hint.width(), rect.right() + 1 - x)
            if move:
                item.setGeometry(QRect(QPoint(x, y), QSize(max(width, 1), hint.height())))
            x += width
            line = max(line, hint.height())
        return y + line - rect.y()


class QtGimbalMatrix(QWidget):
    """objectName ``gimbalMatrix``."""

    def __init__(self, document: Gimbal, parent=None):
        super().__init__(parent)
        self.doc = document
        self.setObjectName("gimbalMatrix")
        self.setAccessibleName(tr("Rotation matrix"))
        layout = QVBoxLayout(self)
        layout.setContentsMargins(4, 4, 4, 4)
        # The factors (scrolling only when even they do not fit), "= R" and R in symbols, in
        # as few lines as the panel's width allows: side by side on a wide panel, each on a
        # line of its own on a narrow one; the 3D view above gets the height that is saved.
        self.numeric = QtProductView(pad_right=False)
        self.numeric.setObjectName("gimbalProduct")
        self.numeric.set_reserve_sign(True)
        self.numeric_scroll = QtProductScroll(self.numeric, snug=True)
        self.result_view = QtProductView(pad_left=False)
        self.result_view.setObjectName("gimbalResult")
        self.result_view.set_reserve_sign(True)
        row = QFrame()
        row.setObjectName("gimbalProductRow")
        row.setFrameShape(QFrame.Shape.StyledPanel)
        row.setBackgroundRole(QPalette.ColorRole.Base)
        row.setAutoFillBackground(True)
        self.numeric_scroll.setFrameShape(QFrame.Shape.NoFrame)
        wrap = _WrapLayout(row)
        wrap.setContentsMargins(1, 1, 1, 1)
        self.symbolic_view = QtProductView()
        self.symbolic_view.setObjectName("gimbalSymbolic")
        self.symbolic_scroll = QtProductScroll(self.symbolic_view, snug=True)
        self.symbolic_scroll.setFrameShape(QFrame.Shape.NoFrame)
        wrap.addWidget(self.numeric_scroll)
        wrap.addWidget(self.result_view)
        wrap.addWidget(self.symbolic_scroll)
        layout.addWidget(row)
        self.lock_note = QLabel()
        self.lock_note.setObjectName("gimbalLockForm")
        self.lock_note.setWordWrap(True)
        layout.addWidget(self.lock_note)
        layout.addStretch(1)
        self._symbolic_key = None
        self._shown: symbolic.SymbolicMatrix | None = None
        _get_relay().done.connect(self._on_symbolic)
        subscribe(
            self,
            [
                (document.pose_changed, self._on_change),
                (document.settings_changed, self._on_change),
            ],
        )
        self.refresh()

    # -- what is shown --

    def symbolic_key(self):
        d = self.doc.derived()
        pole = d.lock_pole if d.near_lock else None
        return (self.doc.sequence, None if pole is None else round(pole, 12))

    def refresh(self) -> None:
        figures, result = _pose_figures(self.doc.derived())
        self.numeric.set_items(product_items(figures, None))
        self.numeric_scroll.fit()
        self.result_view.set_items([Operator("="), result])
        key = self.symbolic_key()
        if key != self._symbolic_key:
            self._symbolic_key = key
            self._request(key)

    def _request(self, key) -> None:
        result = symbolic.cached_result(*key)
        if result is not None:
            self._show_symbolic(result)
            return
        self._show_placeholder()
        if key not in _pending:
            _start(key)

    def _show_placeholder(self) -> None:
        self._shown = None
        self.symbolic_view.set_items(
            [MatrixFigure([[tr("computing the symbols…")]], label="R", sublabel=_symbols_note())]
        )
        self.symbolic_scroll.fit()
        self.lock_note.hide()

    def _on_symbolic(self, payload) -> None:
        key, result = payload
        if key == self._symbolic_key and result is not None:
            self._show_symbolic(result)

    def _show_symbolic(self, m: symbolic.SymbolicMatrix) -> None:
        self._shown = m
        if m.pole is None:
            label = "R(α, β, γ)"
        else:
            label = f"R · {tr('at β = {pole}°', pole=round(math.degrees(m.pole)))}"
        texts = [list(row) for row in m.entries]
        self.symbolic_view.set_items(
            [MatrixFigure(texts, label=label, sublabel=_symbols_note(), bold=True)]
        )
        self.symbolic_scroll.fit()
        if m.pole is not None and m.combination:
            self.lock_note.setText(
                "<b>"
                + tr(
                    "At lock, β = {pole}°: R depends only on {combination}.",
                    pole=round(math.degrees(m.pole)),
                    combination=m.combination,
                )
                + "</b>"
            )
            self.lock_note.show()
        else:
            self.lock_note.hide()

    def _on_change(self, *_):
        self.refresh()

    # -- for tests, pictures and Copy --

    @property
    def symbolic_ready(self) -> bool:
        return self._shown is not None and self._symbolic_key == (
            self._shown.sequence,
            None if self._shown.pole is None else round(self._shown.pole, 12),
        )

    def wait_symbolic(self, timeout: float = 30.0) -> bool:
        """Finish the symbolic matrix now (a picture must not show "computing…")."""
        if self.symbolic_ready:
            return True
        key = self._symbolic_key
        result = symbolic.symbolic_matrix(*key)
        self._show_symbolic(result)
        return True

    def shown_symbolic(self) -> symbolic.SymbolicMatrix | None:
        return self._shown

    def result_texts(self) -> list[list[str]]:
        return self.result_view.items()[-1].texts

    def symbolic_texts(self) -> list[list[str]]:
        return [list(r) for r in self._shown.entries] if self._shown else []

    def matrix_text(self, fmt: str) -> str:
        if fmt == "latex_symbolic":
            self.wait_symbolic()
            return self._shown.latex
        return format_matrix(self.doc.derived().matrix, fmt, decimals=6)
