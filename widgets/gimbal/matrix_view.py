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

from PySide6.QtCore import QObject, Signal
from PySide6.QtWidgets import QApplication, QLabel, QVBoxLayout, QWidget

from state import i18n
from state.formatting import format_matrix
from state.gimbal import symbolic
from state.gimbal.document import Derived, Gimbal
from state.i18n import tr
from widgets.common.binding import subscribe
from widgets.common.matrix_panel import (
    MatrixFigure,
    QtProductScroll,
    QtProductView,
    format_entries,
    product_items,
)

i18n.register(
    {
        "Rotation matrix": "Matice otočení",
        "In symbols (cα = cos α, sβ = sin β):": "V symbolech (cα = cos α, sβ = sin β):",
        "At lock, β = {pole}°: R depends only on {combination}.": "V zámku, β = {pole}°: R "
        "závisí jen na {combination}.",
        "computing the symbols…": "počítám symboly…",
        "outer": "vnější",
        "middle": "prostřední",
        "inner": "vnitřní",
        "at β = {pole}°": "pro β = {pole}°",
    }
)

GREEK = ("α", "β", "γ")
RING_WORDS = ("outer", "middle", "inner")
DECIMALS = 3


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


def pose_items(d: Derived) -> list:
    """R = R₁·R₂·R₃ of a pose in numbers, one factor per ring from the outer one in."""
    figures = []
    for ring, (axis, i, m) in enumerate(d.factors):
        figures.append(
            MatrixFigure(
                format_entries(m, DECIMALS, True),
                label=f"R{axis.lower()}({GREEK[i]})",
                sublabel=f"{tr(RING_WORDS[ring])} · {math.degrees(d.pose.angles[i]):.1f}°",
            )
        )
    result = MatrixFigure(format_entries(d.matrix, DECIMALS, True), label="R", bold=True)
    return product_items(figures, result)


class QtGimbalMatrix(QWidget):
    """objectName ``gimbalMatrix``."""

    def __init__(self, document: Gimbal, parent=None):
        super().__init__(parent)
        self.doc = document
        self.setObjectName("gimbalMatrix")
        self.setAccessibleName(tr("Rotation matrix"))
        layout = QVBoxLayout(self)
        layout.setContentsMargins(4, 4, 4, 4)
        self.numeric = QtProductView()
        self.numeric.setObjectName("gimbalProduct")
        self.numeric_scroll = QtProductScroll(self.numeric)
        layout.addWidget(self.numeric_scroll)
        self.symbol_title = QLabel(tr("In symbols (cα = cos α, sβ = sin β):"))
        layout.addWidget(self.symbol_title)
        self.symbolic_view = QtProductView()
        self.symbolic_view.setObjectName("gimbalSymbolic")
        self.symbolic_scroll = QtProductScroll(self.symbolic_view)
        layout.addWidget(self.symbolic_scroll)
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
        self.numeric.set_items(pose_items(self.doc.derived()))
        self.numeric_scroll.fit()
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
        self.symbolic_view.set_items([MatrixFigure([[tr("computing the symbols…")]], label="R")])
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
        self.symbolic_view.set_items([MatrixFigure(texts, label=label, bold=True)])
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
        return self.numeric.items()[-1].texts

    def symbolic_texts(self) -> list[list[str]]:
        return [list(r) for r in self._shown.entries] if self._shown else []

    def matrix_text(self, fmt: str) -> str:
        if fmt == "latex_symbolic":
            self.wait_symbolic()
            return self._shown.latex
        return format_matrix(self.doc.derived().matrix, fmt, decimals=6)
