"""The arcball's live readout: the drag's q = [p₀·p₁, p₀×p₁], the accumulated orientation,
its axis and angle, its matrix, and why the object turns twice the arc."""

from __future__ import annotations

import time

from PySide6.QtCore import Qt, QTimer
from PySide6.QtWidgets import QFrame, QScrollArea, QSizePolicy, QVBoxLayout, QWidget

from state.i18n import tr
from state.quaternion.arcball import ArcballSession, readout
from widgets.common.binding import subscribe
from widgets.quaternion.text import Fmt, QtRichText, esc

#: How often the readout follows a drag (refreshes a second).
DRAG_RATE = 10.0


class QtQuaternionReadout(QWidget):
    """The readout as a column of labels: during a drag only the ones whose numbers change are
    set again (and repainted), the explanation stays.

    The column scrolls inside the readout: its height grows with the drag's table and the
    trackball's lines, and a minimum height passed up to the window would grow the window
    (off the screen, and the arcball under the mouse with it) in the middle of a drag."""

    PARTS = ("note", "drag", "orientation", "matrix", "trackball", "why")

    def __init__(self, document, session: ArcballSession, parent=None) -> None:
        super().__init__(parent)
        self.document = document
        self.session = session
        self.setObjectName("quaternionReadout")
        self.setAccessibleName(tr("Quaternion readout"))
        self.setSizePolicy(QSizePolicy.Policy.Preferred, QSizePolicy.Policy.Expanding)
        self.setMinimumWidth(230)
        self.scroll = QScrollArea()
        self.scroll.setObjectName("readoutScroll")
        self.scroll.setWidgetResizable(True)
        self.scroll.setFrameShape(QFrame.Shape.NoFrame)
        self.scroll.setHorizontalScrollBarPolicy(Qt.ScrollBarPolicy.ScrollBarAlwaysOff)
        column = QWidget()
        column.setObjectName("readoutColumn")
        self.scroll.setWidget(column)
        outer = QVBoxLayout(self)
        outer.setContentsMargins(0, 0, 0, 0)
        outer.addWidget(self.scroll)
        layout = QVBoxLayout(column)
        layout.setContentsMargins(6, 6, 6, 6)
        layout.setSpacing(2)
        self.labels: dict[str, QtRichText] = {}
        for name in self.PARTS:
            label = QtRichText()
            label.setObjectName(f"readout_{name}")
            layout.addWidget(label)
            self.labels[name] = label
        layout.addStretch(1)
        self._timer = QTimer(self)
        self._timer.setSingleShot(True)
        self._timer.timeout.connect(self.refresh)
        self._last = 0.0
        self.refresh()
        subscribe(
            self,
            [
                (document.orientation_changed, self._on_change),
                (document.settings_changed, self._on_settings),
                (session.drag_changed, self._on_change),
                (session.trackball_changed, self._on_change),
            ],
        )

    def _on_settings(self, *_):
        self.refresh()

    def _on_change(self, *_) -> None:
        # While dragging, the numbers follow at most DRAG_RATE times a second: faster they
        # cannot be read, and every refresh repaints part of a window that holds an OpenGL
        # view. Any other change (and the end of a drag) shows at once.
        if not self.session.dragging:
            self.refresh()
            return
        wait = 1.0 / DRAG_RATE - (time.perf_counter() - self._last)
        if wait <= 0:
            self.refresh()
        elif not self._timer.isActive():
            self._timer.start(max(1, int(wait * 1000)))

    def refresh(self) -> None:
        self._timer.stop()
        self._last = time.perf_counter()
        for name, html in self.parts().items():
            label = self.labels[name]
            if label.isVisibleTo(self.scroll.widget()) != bool(html):
                label.setVisible(bool(html))
            if html:
                label.setText(html)

    def text(self) -> str:
        """The whole readout as rich text (what a screen reader and the tests read)."""
        return "".join(self.parts().values())

    html = text

    def parts(self) -> dict[str, str]:
        s = self.document.settings
        f = Fmt(s.decimals, s.exact)
        r = readout(self.session)
        out = dict.fromkeys(self.PARTS, "")
        note = esc(tr("coordinates: x right, y up, z towards you"))
        out["note"] = f"<p style='color:gray'>{note}</p>"
        drag = r.drag
        head = f"<h3>{esc(tr('This drag'))}</h3>"
        if drag is None:
            hint = esc(tr("Drag in the circle: the readout follows the drag."))
            out["drag"] = head + f"<p>{hint}</p>"
        else:
            rows = [
                (tr("p₀ (pressed)"), f.vec(drag.p0)),
                (tr("p₁ (now)"), f.vec(drag.p1)),
                ("p₀·p₁", f.num(r.dot)),
                ("p₀×p₁", f.vec(r.cross)),
                ("q = [p₀·p₁, p₀×p₁]", f.vec(drag.quaternion)),
                (tr("arc θ from p₀ to p₁"), f.angle(drag.arc_angle)),
                ("2θ", f.angle(drag.rotation_angle)),
            ]
            if drag.axis_index is not None:
                rows.append(("", tr("constrained to the {axis} axis", axis="xyz"[drag.axis_index])))
            out["drag"] = head + _table(rows)
        still = r.angle < 1e-12
        rows = [
            ("(w, x, y, z)", f.vec(r.orientation)),
            ("q", f.quat(r.orientation)),
            (tr("axis"), tr("any (no rotation)") if still else f.vec(r.axis)),
            (tr("angle"), f.angle(r.angle)),
        ]
        if r.orientation[0] < 0 and not still:
            rows.append(
                ("", tr("w < 0: −q is the same rotation; the axis and angle are those of −q"))
            )
        out["orientation"] = f"<h3>{esc(tr('Orientation (accumulated)'))}</h3>" + _table(rows)
        out["matrix"] = f"<p>{esc(tr('matrix (column vectors, P′ = R·P)'))}</p>" + f.matrix(
            r.matrix
        )
        if r.trackball is not None:
            diff = r.trackball_difference
            text = (
                tr("the same as the arcball")
                if diff < 1e-6
                else tr("{angle} away from the arcball", angle=f.angle(diff))
            )
            out["trackball"] = f"<h3>{esc(tr('Naive trackball'))}</h3>" + _table(
                [("(w, x, y, z)", f.vec(r.trackball)), ("", text)]
            )
        why = tr(
            "p₀·p₁ = cos θ and |p₀×p₁| = sin θ, so q = cos θ + n·sin θ, n the unit axis. "
            "A rotation by α is cos(α/2) + n·sin(α/2): here α/2 = θ, so the object turns "
            "by α = 2θ. A drag from the centre to the rim (θ = 90°) turns it 180°, rim to "
            "rim 360°."
        )
        out["why"] = f"<h3>{esc(tr('Why twice the arc?'))}</h3><p>{esc(why)}</p>"
        return out


def _table(rows) -> str:
    body = "".join(
        f"<tr><td style='padding-right:8px'>{esc(a)}</td><td>{esc(b)}</td></tr>" for a, b in rows
    )
    return f"<table cellspacing='0' cellpadding='1'>{body}</table>"
