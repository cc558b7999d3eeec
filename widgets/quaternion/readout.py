"""The arcball's live readout: the drag's q = [p₀·p₁, p₀×p₁], the accumulated orientation,
its axis and angle, its matrix, and why the object turns twice the arc."""

from __future__ import annotations

from PySide6.QtCore import Qt
from PySide6.QtWidgets import QLabel, QSizePolicy

from state import i18n
from state.i18n import tr
from state.quaternion.arcball import ArcballSession, readout
from widgets.common.binding import subscribe
from widgets.quaternion.text import Fmt, esc

i18n.register(
    {
        "Quaternion readout": "Údaje kvaternionu",
        "This drag": "Toto tažení",
        "Drag in the circle: the readout follows the drag.": "Táhněte v kruhu: údaje sledují "
        "tažení.",
        "p₀ (pressed)": "p₀ (stisk)",
        "p₁ (now)": "p₁ (teď)",
        "arc θ from p₀ to p₁": "oblouk θ z p₀ do p₁",
        "constrained to the {axis} axis": "omezeno na osu {axis}",
        "Orientation (accumulated)": "Natočení (nasčítané)",
        "axis": "osa",
        "angle": "úhel",
        "matrix (column vectors, P′ = R·P)": "matice (sloupcové vektory, P′ = R·P)",
        "Why twice the arc?": "Proč dvojnásobek oblouku?",
        "p₀·p₁ = cos θ and |p₀×p₁| = sin θ, so q = cos θ + n·sin θ, n the unit axis. A "
        "rotation by α is cos(α/2) + n·sin(α/2): here α/2 = θ, so the object turns by α = 2θ. "
        "A drag from the centre to the rim (θ = 90°) turns it 180°, rim to rim 360°.": "p₀·p₁ = "
        "cos θ a |p₀×p₁| = sin θ, takže q = cos θ + n·sin θ, n je jednotková osa. Otočení o α je "
        "cos(α/2) + n·sin(α/2): tady α/2 = θ, objekt se tedy otočí o α = 2θ. Tažení ze středu "
        "na okraj (θ = 90°) ho otočí o 180°, z okraje na okraj o 360°.",
        "Naive trackball": "Naivní trackball",
        "{angle} away from the arcball": "{angle} od arcballu",
        "the same as the arcball": "stejně jako arcball",
        "coordinates: x right, y up, z towards you": "souřadnice: x doprava, y nahoru, z k vám",
    }
)


class QtQuaternionReadout(QLabel):
    def __init__(self, document, session: ArcballSession, parent=None) -> None:
        super().__init__(parent)
        self.document = document
        self.session = session
        self.setObjectName("quaternionReadout")
        self.setAccessibleName(tr("Quaternion readout"))
        self.setTextFormat(Qt.TextFormat.RichText)
        self.setWordWrap(True)
        self.setAlignment(Qt.AlignmentFlag.AlignTop | Qt.AlignmentFlag.AlignLeft)
        self.setTextInteractionFlags(Qt.TextInteractionFlag.TextSelectableByMouse)
        self.setSizePolicy(QSizePolicy.Policy.Preferred, QSizePolicy.Policy.Expanding)
        self.setMinimumWidth(250)
        self.setMargin(6)
        self.refresh()
        subscribe(
            self,
            [
                (document.orientation_changed, self.refresh),
                (document.settings_changed, self._on_settings),
                (session.drag_changed, self.refresh),
                (session.trackball_changed, self.refresh),
            ],
        )

    def _on_settings(self, *_):
        self.refresh()

    def refresh(self) -> None:
        self.setText(self.html())

    def html(self) -> str:
        s = self.document.settings
        f = Fmt(s.decimals, s.exact)
        r = readout(self.session)
        parts = [
            f"<p style='color:gray'>{esc(tr('coordinates: x right, y up, z towards you'))}</p>"
        ]
        parts.append(f"<h3>{esc(tr('This drag'))}</h3>")
        drag = r.drag
        if drag is None:
            parts.append(f"<p>{esc(tr('Drag in the circle: the readout follows the drag.'))}</p>")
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
            parts.append(_table(rows))
        parts.append(f"<h3>{esc(tr('Orientation (accumulated)'))}</h3>")
        parts.append(
            _table(
                [
                    ("(w, x, y, z)", f.vec(r.orientation)),
                    ("q", f.quat(r.orientation)),
                    (tr("axis"), f.vec(r.axis)),
                    (tr("angle"), f.angle(r.angle)),
                ]
            )
        )
        parts.append(f"<p>{esc(tr('matrix (column vectors, P′ = R·P)'))}</p>")
        parts.append(f.matrix(r.matrix))
        if r.trackball is not None:
            parts.append(f"<h3>{esc(tr('Naive trackball'))}</h3>")
            diff = r.trackball_difference
            text = (
                tr("the same as the arcball")
                if diff < 1e-6
                else tr("{angle} away from the arcball", angle=f.angle(diff))
            )
            parts.append(_table([("(w, x, y, z)", f.vec(r.trackball)), ("", text)]))
        parts.append(f"<h3>{esc(tr('Why twice the arc?'))}</h3>")
        parts.append(
            "<p>"
            + esc(
                tr(
                    "p₀·p₁ = cos θ and |p₀×p₁| = sin θ, so q = cos θ + n·sin θ, n the unit axis. "
                    "A rotation by α is cos(α/2) + n·sin(α/2): here α/2 = θ, so the object turns "
                    "by α = 2θ. A drag from the centre to the rim (θ = 90°) turns it 180°, rim to "
                    "rim 360°."
                )
            )
            + "</p>"
        )
        return "".join(parts)


def _table(rows) -> str:
    body = "".join(
        f"<tr><td style='padding-right:8px'>{esc(a)}</td><td>{esc(b)}</td></tr>" for a, b in rows
    )
    return f"<table cellspacing='0' cellpadding='1'>{body}</table>"
