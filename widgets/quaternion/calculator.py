"""The quaternion calculator: q and r in the calculator's notation and a vector v; the product
in both forms, conjugate, magnitude, inverse, normalised, q·q*, the ijk table, q·v·q* step by
step, r·q against q·r, q and −q, and q → matrix with the slide's transposed R(q).

The numbers come from ``state.quaternion.calculator`` (through the document); this module only
lays them out. Beside the text, the object three times: turned by q, by −q (the same), and by
the slide's R(q) (the other way round, erratum 4).
"""

from __future__ import annotations

from PySide6.QtCore import Qt
from PySide6.QtWidgets import QHBoxLayout, QLabel, QScrollArea, QSplitter, QVBoxLayout, QWidget

from state.i18n import tr
from state.quaternion.calculator import IJK_TABLE, UNITS
from widgets.common.binding import subscribe
from widgets.common.gl_view import QtNoOpenGL
from widgets.quaternion.fields import QtExpressionField, field_grid
from widgets.quaternion.text import Fmt, esc


class QtQuaternionCalculator(QWidget):
    def __init__(self, document, *, gl: bool = True, reason: str = "", parent=None) -> None:
        super().__init__(parent)
        self.document = document
        self.setObjectName("quaternionCalculator")
        self.setAccessibleName(tr("Quaternion calculator"))
        sig = document.calculator_changed
        self.fields = {name: QtExpressionField(document, name, sig) for name in ("q", "r", "v")}
        hint = tr(
            "Q(w, x, y, z), R(angle, ax, ay, az), E(ZYX, a, b, c), i, j, k; * + − /; conj, inv, "
            "norm, normalize, rotate, slerp"
        )
        grid = field_grid(
            [
                ("q =", self.fields["q"], hint),
                ("r =", self.fields["r"], tr("may use q")),
                ("v =", self.fields["v"], tr("a vector V(x, y, z); may use q and r")),
            ]
        )
        self.output = QLabel()
        self.output.setObjectName("calcOutput")
        self.output.setTextFormat(Qt.TextFormat.RichText)
        self.output.setWordWrap(True)
        self.output.setAlignment(Qt.AlignmentFlag.AlignTop | Qt.AlignmentFlag.AlignLeft)
        self.output.setTextInteractionFlags(Qt.TextInteractionFlag.TextSelectableByMouse)
        self.output.setMargin(4)
        scroll = QScrollArea()
        scroll.setObjectName("calcScroll")
        scroll.setWidgetResizable(True)
        scroll.setWidget(self.output)
        left = QWidget()
        lbox = QVBoxLayout(left)
        lbox.setContentsMargins(0, 0, 0, 0)
        lbox.addLayout(grid)
        lbox.addWidget(scroll, 1)

        if gl:
            from widgets.quaternion.object_row import QtObjectRow

            colors = [(0.12, 0.47, 0.71, 1.0), (0.58, 0.40, 0.74, 1.0), (0.84, 0.15, 0.16, 1.0)]
            self.objects = QtObjectRow(
                3, colors, (tr("turned by q"), tr("turned by −q"), tr("slide's R(q)"))
            )
            self.objects.setObjectName("calcObjects")
            self.objects.setMinimumWidth(300)
        else:
            self.objects = QtNoOpenGL(reason)
            self.objects.setObjectName("calcObjects")
        self.splitter = QSplitter(Qt.Orientation.Horizontal)
        self.splitter.setObjectName("calcSplitter")
        self.splitter.addWidget(left)
        self.splitter.addWidget(self.objects)
        self.splitter.setStretchFactor(0, 3)
        self.splitter.setStretchFactor(1, 2)
        self.splitter.setSizes([640, 420])
        layout = QHBoxLayout(self)
        layout.setContentsMargins(4, 4, 4, 4)
        layout.addWidget(self.splitter)
        self.refresh()
        subscribe(
            self,
            [
                (sig, self.refresh),
                (document.object_changed, self.refresh),
                (document.settings_changed, self._on_settings),
            ],
        )

    def _on_settings(self, *_):
        self.refresh()

    def refresh(self) -> None:
        calc = self.document.calculator()
        s = self.document.settings
        f = Fmt(s.decimals, s.exact)
        self.output.setText(calculator_html(calc, f))
        if hasattr(self.objects, "set_matrix"):
            self.objects.set_object(self.document.content.object)
            if calc.rotation_q is not None:
                self.objects.set_matrix(0, calc.rotation_q.matrix)
                self.objects.set_matrix(1, calc.rotation_neg_q.matrix)
                self.objects.set_matrix(2, calc.slide_matrix)
                self.objects.notes = ["", tr("the same"), tr("the other way")]
            else:
                why = tr(calc.problems["rotation_q"])
                self.objects.notes = [tr("no rotation: {why}", why=why), "", ""]
            self.objects.update()


def _h(text: str) -> str:
    return f"<h3 style='margin-bottom:2px'>{esc(text)}</h3>"


def _p(text: str, style: str = "") -> str:
    return f"<p style='margin-top:2px;{style}'>{esc(text)}</p>"


def _rows(rows) -> str:
    body = "".join(
        "<tr>" + "".join(f"<td style='padding-right:10px'>{esc(c)}</td>" for c in row) + "</tr>"
        for row in rows
    )
    return f"<table cellspacing='0' cellpadding='1'>{body}</table>"


def _rotation_words(rot, f: Fmt) -> str:
    if rot.angle < 1e-12:
        return tr("no rotation (any axis)")
    return tr("about {axis} by {angle}", axis=f.vec(rot.axis), angle=f.angle(rot.angle))


def calculator_html(calc, f: Fmt) -> str:
    q, r = calc.q, calc.r
    out = [_h(tr("The quaternions"))]
    out.append(
        _rows(
            [
                ("q", "=", f.quat(q), f.vec(q), f"|q| = {f.num(calc.norm)}"),
                ("r", "=", f.quat(r), f.vec(r), f"|r| = {f.num(float(sum(r * r)) ** 0.5)}"),
            ]
        )
    )
    # The product in both forms.
    p = calc.product
    out.append(_h(tr("The product q·r in both forms")))
    out.append(_p(tr("component by component") + ":", "font-style:italic"))
    c = p.components
    out.append(
        _rows(
            [
                ("w =", "w₁w₂ − x₁x₂ − y₁y₂ − z₁z₂", "=", f.num(c[0])),
                ("x =", "w₁x₂ + x₁w₂ + y₁z₂ − z₁y₂", "=", f.num(c[1])),
                ("y =", "w₁y₂ − x₁z₂ + y₁w₂ + z₁x₂", "=", f.num(c[2])),
                ("z =", "w₁z₂ + x₁y₂ − y₁x₂ + z₁w₂", "=", f.num(c[3])),
            ]
        )
    )
    out.append(
        _p(tr("scalar and vector") + ": ⟨s₁s₂ − v₁·v₂, s₁v₂ + s₂v₁ + v₁×v₂⟩", "font-style:italic")
    )
    out.append(
        _rows(
            [
                ("s₁s₂", "=", f.num(p.s1s2)),
                ("v₁·v₂", "=", f.num(p.v1_dot_v2)),
                ("s₁v₂", "=", f.vec(p.s1v2)),
                ("s₂v₁", "=", f.vec(p.s2v1)),
                ("v₁×v₂", "=", f.vec(p.v1_cross_v2)),
                ("q·r", "=", f.quat(p.scalar_vector)),
            ]
        )
    )
    out.append(
        _p(tr("The two forms agree.") if p.forms_agree else tr("The two forms differ (rounding)."))
    )
    # Conjugate, magnitude, inverse.
    out.append(_h(tr("Conjugate, magnitude, inverse")))
    rows = [
        ("q*", "=", f.quat(calc.conjugate)),
        ("|q|", "=", f.num(calc.norm)),
        ("|q|²", "=", f.num(calc.norm_squared)),
        ("q·q*", "=", f.quat(calc.q_times_conjugate)),
        ("q*·q", "=", f.quat(calc.conjugate_times_q)),
    ]
    if calc.inverse is not None:
        rows.append(("q⁻¹ = q*/|q|²", "=", f.quat(calc.inverse)))
        rows.append(("q/|q|", "=", f.quat(calc.normalized)))
    else:
        rows.append(("q⁻¹", ":", tr(calc.problems["inverse"])))
        rows.append(("q/|q|", ":", tr(calc.problems["normalized"])))
    out.append(_rows(rows))
    if calc.is_unit:
        out.append(_p(tr("q is a unit quaternion: q·q* = |q|² = 1, so q⁻¹ = q*.")))
    else:
        out.append(
            _p(
                tr(
                    "q·q* = |q|² = {n2}, not 1: the slide's q*q = qq* = 1 holds for unit "
                    "quaternions only, so here q⁻¹ = q*/|q|², not q*.",
                    n2=f.num(calc.norm_squared),
                )
            )
        )
    # The ijk table.
    out.append(_h(tr("i, j, k: row · column")))
    head = "<tr><td></td>" + "".join(f"<td align='center'><b>{u}</b></td>" for u in UNITS) + "</tr>"
    body = ""
    for unit, row in zip(UNITS, IJK_TABLE):
        cells = "".join(
            f"<td align='center' style='padding:1px 8px'>{'−' if s == '-' else ''}{u}</td>"
            for s, u in row
        )
        body += f"<tr><td><b>{unit}</b></td>{cells}</tr>"
    out.append(f"<table cellspacing='0' cellpadding='1' border='1'>{head}{body}</table>")
    out.append(_p(tr("i² = j² = k² = ijk = −1; ij = k = −ji, jk = i = −kj, ki = j = −ik.")))
    # q·v·q*.
    out.append(_h(tr("Rotating v: v′ = q·v·q*")))
    vr = calc.vector
    if vr is None:
        out.append(_p(tr("no rotation: {why}", why=tr(calc.problems["rotation_q"]))))
    else:
        out.append(
            _rows(
                [
                    ("v", "=", f.quat(vr.pure), tr("v as a pure quaternion")),
                    ("p = q·v", "=", f.quat(vr.qv), ""),
                    (
                        "p·q*",
                        "=",
                        f.quat(vr.qvq),
                        tr("the real part is 0, as it must be for a pure v"),
                    ),
                ]
            )
        )
        if calc.is_unit:
            out.append(_p(tr("q is a unit quaternion, so v′ = {v}", v=f.vec(vr.rotated))))
        else:
            out.append(
                _p(
                    tr(
                        "|q|² = {n2}: q·v·q* also scales v by |q|²; with q/|q| the rotated "
                        "v′ = {v}",
                        n2=f.num(vr.scale),
                        v=f.vec(vr.rotated),
                    )
                )
            )
        out.append(_p(tr("the same through the matrix: R(q)·v = {v}", v=f.vec(vr.by_matrix))))
    # Composition.
    out.append(_h(tr("Composing: “first q, then r” is r·q")))
    rq, qr = calc.reverse.components, calc.product.components
    rows = []
    for label, value, rot in (
        (tr("r·q (first q, then r)"), rq, calc.first_q_then_r),
        (tr("q·r (first r, then q)"), qr, calc.first_r_then_q),
    ):
        rows.append((label, "=", f.quat(value), _rotation_words(rot, f) if rot is not None else ""))
    out.append(_rows(rows))
    same = bool(abs(rq - qr).max() <= 1e-12 * max(1.0, float(abs(rq).max())))
    if calc.rotation_q is None or calc.rotation_r is None:
        # The zero quaternion commutes with everything, but it is no rotation.
        why = calc.problems.get("rotation_q") or calc.problems.get("rotation_r")
        out.append(_p(tr("no rotation: {why}", why=tr(why))))
    else:
        out.append(
            _p(
                tr("r·q = q·r here: rotations about one axis commute.")
                if same
                else tr("r·q ≠ q·r: the order matters.")
            )
        )
    # q and −q.
    out.append(_h(tr("q and −q are the same rotation")))
    if calc.rotation_q is None:
        out.append(_p(tr("no rotation: {why}", why=tr(calc.problems["rotation_q"]))))
    else:
        out.append(
            _rows(
                [
                    ("q", "=", f.quat(q), _rotation_words(calc.rotation_q, f)),
                    ("−q", "=", f.quat(-q), _rotation_words(calc.rotation_neg_q, f)),
                ]
            )
        )
        if q[0] < 0:
            out.append(_p(tr("w < 0: −q is the same rotation; the axis and angle are those of −q")))
        out.append(
            _p(
                tr(
                    "Every entry of R(q) is a product of two components, so −q gives the same "
                    "matrix: the two objects on the right turn alike. Every rotation has two "
                    "quaternions."
                )
            )
        )
    # q → matrix.
    out.append(_h(tr("q → matrix")))
    if calc.rotation_q is None:
        out.append(_p(tr("no rotation: {why}", why=tr(calc.problems["rotation_q"]))))
    else:
        m, slide = calc.rotation_q.matrix, calc.slide_matrix
        differ = [(i, j) for i in range(3) for j in range(3) if abs(m[i, j] - slide[i, j]) > 1e-12]
        ours = esc(tr("R(q) for column vectors, P′ = R·P (GLM)"))
        theirs = esc(tr("the slide's R(q), the transpose (erratum)"))
        out.append(
            f"<table cellspacing='6'><tr><td>{ours}<br>{f.matrix(m, differ)}</td>"
            f"<td>{theirs}<br>{f.matrix(slide, differ)}</td></tr></table>"
        )
        out.append(
            _p(
                tr(
                    "The slide's matrix has 2xy + 2wz where R(q) has 2xy − 2wz: it is Rᵀ = R(q*), "
                    "the rotation {angle} the other way about the same axis. It is right for row "
                    "vectors (P′ = P·R), wrong for column vectors.",
                    angle=f.angle(calc.rotation_q.angle),
                )
            )
        )
    return "".join(out)
