"""The analysis panel: what the composed matrix does, in numbers and in words.

Every number comes from ``transforms.analysis.analyze`` (of M, or of the partial product while
the student steps through the stack); this module only words and draws it. The reasons for a
missing inverse or decomposition are the ones ``analyze`` gives, so the panel, the command
line and the lessons explain a singular matrix the same way.
"""

from __future__ import annotations

import math

import numpy as np
from PySide6.QtCore import Qt
from PySide6.QtGui import QColor, QFont, QPalette
from PySide6.QtWidgets import (
    QFrame,
    QGroupBox,
    QLabel,
    QScrollArea,
    QSizePolicy,
    QVBoxLayout,
    QWidget,
)

from state import i18n
from state.decomposition import factor_text
from state.formatting import format_number
from state.i18n import N_, tr
from widgets import style
from widgets.common.binding import subscribe
from widgets.common.matrix_panel import (
    TRANSPOSE,
    MatrixFigure,
    QtProductScroll,
    QtProductView,
    format_entries,
    product_items,
    transposed_label,
    typeset,
)


def _num(x: float, settings, exact: bool | None = None) -> str:
    return format_number(
        float(x), decimals=settings.decimals, exact=settings.exact if exact is None else exact
    )


def _short(x: float, settings) -> str:
    # "90°" and "0 rad", not "90.000°": an angle is read, not lined up in a column.
    text = _num(x, settings, exact=False)
    text = text.rstrip("0").rstrip(".") if "." in text else text
    return "0" if text in ("-0", "") else text


def _degrees(angle: float, settings) -> str:
    return _short(math.degrees(angle), settings)


def _radians(angle: float, settings) -> str:
    return _short(angle, settings)


def _vector(values, settings) -> str:
    return ", ".join(_num(v, settings) for v in values)


class QtAnalysisPanel(QWidget):
    """Determinant, inverse (or why not), classification and T·R·Sh·S decomposition.

    Public API: ``analysis()`` (the Analysis shown, or None after an error), ``texts()`` (the
    shown texts by section, for tests and automation), ``shown_matrix()``.
    """

    def __init__(self, workbench, parent: QWidget | None = None) -> None:
        super().__init__(parent)
        self._wb = workbench
        self._analysis = None
        self._matrix: np.ndarray | None = None
        self.setObjectName("analysisPanel")
        self.setAccessibleName(tr("Analysis panel"))
        self._build()
        self._connect_state()
        self._refresh()

    # -- construction --

    def _label(self, name: str, parent: QWidget, *, wrap: bool = True) -> QLabel:
        label = QLabel(parent)
        label.setObjectName(name)
        label.setWordWrap(wrap)
        label.setTextInteractionFlags(Qt.TextInteractionFlag.TextSelectableByMouse)
        label.setSizePolicy(QSizePolicy.Policy.Preferred, QSizePolicy.Policy.Minimum)
        return label

    def _missing_label(self, name: str, text: str, parent: QWidget) -> QLabel:
        label = self._label(name, parent)
        label.setText(text)
        font = QFont(label.font())
        font.setBold(True)
        label.setFont(font)
        return label

    def _error_palette(self, label: QLabel) -> None:
        color = QColor(style.COLORS["error"])
        if style.is_dark(self.palette()):
            # The mid red of the light theme is too dark to read on a near-black window.
            color = color.lighter(160)
        pal = label.palette()
        pal.setColor(QPalette.ColorRole.WindowText, color)
        label.setPalette(pal)

    def _product(self, name: str, parent: QWidget) -> tuple[QtProductView, QtProductScroll]:
        view = QtProductView()
        view.setObjectName(name)
        scroll = QtProductScroll(view, parent)
        scroll.setObjectName(name + "Scroll")
        scroll.setFrameShape(QFrame.Shape.NoFrame)
        return view, scroll

    def _build(self) -> None:
        body = QWidget()
        body.setObjectName("analysisBody")
        # Word-wrapped labels report their minimum height at a narrow width, so the body's
        # minimum would be far taller than its real height-for-width and the scroll area
        # would stretch the sections apart; let the scroll area use height-for-width instead.
        body.setSizePolicy(QSizePolicy.Policy.Preferred, QSizePolicy.Policy.Ignored)
        layout = QVBoxLayout(body)

        self._heading = self._label("analysisHeading", body)
        heading_font = QFont(self._heading.font())
        heading_font.setBold(True)
        self._heading.setFont(heading_font)
        layout.addWidget(self._heading)

        self._error = self._label("analysisError", body)
        layout.addWidget(self._error)

        self._det_box = QGroupBox(tr("Determinant"), body)
        self._det_box.setObjectName("determinantBox")
        self._det_box.setAccessibleName(tr("Determinant of M and what it means"))
        box = QVBoxLayout(self._det_box)
        self._det_value = self._label("determinantValue", self._det_box)
        value_font = QFont(self._det_value.font())
        value_font.setPointSizeF(max(value_font.pointSizeF(), 9.0) * 1.2)
        self._det_value.setFont(value_font)
        self._det_meaning = self._label("determinantMeaning", self._det_box)
        box.addWidget(self._det_value)
        box.addWidget(self._det_meaning)
        layout.addWidget(self._det_box)

        self._inv_box = QGroupBox(tr("Inverse"), body)
        self._inv_box.setObjectName("inverseBox")
        self._inv_box.setAccessibleName(tr("The inverse matrix, or why there is none"))
        box = QVBoxLayout(self._inv_box)
        self._inv_view, self._inv_scroll = self._product("inverseView", self._inv_box)
        self._inv_missing = self._missing_label("inverseMissing", tr("No inverse."), self._inv_box)
        self._inv_reason = self._label("inverseReason", self._inv_box)
        box.addWidget(self._inv_scroll)
        box.addWidget(self._inv_missing)
        box.addWidget(self._inv_reason)
        layout.addWidget(self._inv_box)

        self._cls_box = QGroupBox(tr("Classification"), body)
        self._cls_box.setObjectName("classificationBox")
        self._cls_box.setAccessibleName(tr("Classification"))
        box = QVBoxLayout(self._cls_box)
        self._cls_summary = self._label("classificationSummary", self._cls_box)
        summary_font = QFont(self._cls_summary.font())
        summary_font.setBold(True)
        self._cls_summary.setFont(summary_font)
        self._cls_details = self._label("classificationDetails", self._cls_box)
        box.addWidget(self._cls_summary)
        box.addWidget(self._cls_details)
        layout.addWidget(self._cls_box)

        self._dec_box = QGroupBox(tr("Decomposition M = T·R·Sh·S"), body)
        self._dec_box.setObjectName("decompositionBox")
        self._dec_box.setAccessibleName(tr("Decomposition M = T·R·Sh·S"))
        box = QVBoxLayout(self._dec_box)
        self._dec_hint = self._label("decompositionHint", self._dec_box)
        self._dec_hint.setForegroundRole(QPalette.ColorRole.PlaceholderText)
        self._dec_hint.setText(tr("translate · rotate · shear · scale, applied right to left"))
        self._dec_value = self._label("decompositionValue", self._dec_box)
        self._dec_view, self._dec_scroll = self._product("decompositionView", self._dec_box)
        self._dec_missing = self._missing_label(
            "decompositionMissing", tr("No decomposition."), self._dec_box
        )
        self._dec_reason = self._label("decompositionReason", self._dec_box)
        box.addWidget(self._dec_hint)
        box.addWidget(self._dec_value)
        box.addWidget(self._dec_scroll)
        box.addWidget(self._dec_missing)
        box.addWidget(self._dec_reason)
        layout.addWidget(self._dec_box)
        layout.addStretch(1)

        self._scroll = QScrollArea(self)
        self._scroll.setObjectName("analysisScroll")
        self._scroll.setWidget(body)
        self._scroll.setWidgetResizable(True)
        self._scroll.setFrameShape(QFrame.Shape.NoFrame)
        self._scroll.setHorizontalScrollBarPolicy(Qt.ScrollBarPolicy.ScrollBarAlwaysOff)
        outer = QVBoxLayout(self)
        outer.setContentsMargins(0, 0, 0, 0)
        outer.addWidget(self._scroll)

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
        self._refresh()

    def _on_settings_change(self, old=None, new=None) -> None:
        self._refresh()

    def _on_step_change(self) -> None:
        self._refresh()

    def _stepping(self) -> bool:
        wb = self._wb
        return wb.step is not None and wb.step < len(wb.stack.blocks)

    def _refresh(self) -> None:
        wb = self._wb
        n = len(wb.stack.blocks)
        try:
            if self._stepping():
                self._matrix = np.array(wb.shown_matrix(), dtype=float)
                self._analysis = wb.shown_analysis()
                k = wb.step
                k_text = str(int(k)) if float(k).is_integer() else f"{k:.2f}".rstrip("0")
                heading = tr(
                    "Analysis of the partial product: {k} of {n} blocks applied", k=k_text, n=n
                )
            else:
                self._matrix = np.array(wb.matrix, dtype=float)
                self._analysis = wb.analysis()
                heading = tr("Analysis of M")
            self._heading.setText(heading)
            self._show(self._analysis)
        except Exception as error:  # noqa: BLE001
            # Whatever went wrong, a student sees a sentence in the panel, never a traceback
            # dialog or a frozen window; the rest of the workbench keeps working.
            self._analysis = None
            self._heading.setText(tr("Analysis of M"))
            self._error.setText(tr("Could not analyse this matrix: {error}", error=str(error)))
            self._error.setVisible(True)
            for box in (self._det_box, self._inv_box, self._cls_box, self._dec_box):
                box.setVisible(False)

    def _show(self, a) -> None:
        self._error.setVisible(False)
        for box in (self._det_box, self._inv_box, self._cls_box, self._dec_box):
            box.setVisible(True)
        settings = self._wb.settings
        row = settings.convention == "row"
        c = a.classification
        dim = c.dim
        three = dim == 3

        self._det_value.setText(typeset(f"det M = {_num(a.det, settings)}"))
        self._det_meaning.setText(self._det_meaning_text(c, settings))

        m_name = "M" + (TRANSPOSE if row else "")
        if a.inverse is not None:
            inv = a.inverse.T if row else a.inverse
            label = f"({m_name})⁻¹" if row else "M⁻¹"
            figure = MatrixFigure(
                format_entries(inv, settings.decimals, settings.exact), label=label, bold=True
            )
            self._set_product(self._inv_view, self._inv_scroll, [figure])
            self._inv_scroll.setVisible(True)
            self._inv_reason.setText("")
        else:
            self._inv_scroll.setVisible(False)
            self._inv_reason.setText(_sentence(a.inverse_reason))
            self._error_palette(self._inv_missing)
        self._inv_missing.setVisible(a.inverse is None)
        self._inv_reason.setVisible(a.inverse is None)

        factor = _num(c.factor, settings) if math.isfinite(c.factor) else "∞"
        what = tr("volume factor {f}", f=factor) if three else tr("area factor {f}", f=factor)
        orientation = tr(_ORIENTATIONS[c.orientation])
        summary = [tr(_KINDS[c.kind]), tr(_METRICS[c.metric]), orientation, what]
        self._cls_summary.setText(" · ".join(summary))
        self._cls_details.setText("\n".join(self._cls_detail_lines(c)))

        d = a.decomposition
        self._dec_missing.setVisible(d is None)
        self._dec_reason.setVisible(d is None)
        if d is None:
            self._dec_value.setVisible(False)
            self._dec_scroll.setVisible(False)
            self._dec_reason.setText(_sentence(a.decomposition_reason))
            self._error_palette(self._dec_missing)
            return
        self._dec_reason.setText("")
        self._dec_value.setText(typeset("\n".join(self._decomposition_lines(d, three, settings))))
        self._dec_value.setVisible(True)
        factors = []
        # factors() is in written order T, R, Sh, S (3D: T, R, ShY, ShX, S), each captioned in
        # the notation at the panel's decimals; row vectors read them transposed and
        # reversed, exactly like the matrix panel reads the stack.
        pairs = [(factor_text(f, settings.decimals), f.matrix) for f in d.factors()]
        if row:
            pairs = [(transposed_label(lab), m.T) for lab, m in reversed(pairs)]
        for lab, m in pairs:
            factors.append(
                MatrixFigure(format_entries(m, settings.decimals, settings.exact), label=lab)
            )
        shown = self._matrix.T if row else self._matrix
        result = MatrixFigure(
            format_entries(shown, settings.decimals, settings.exact), label=m_name, bold=True
        )
        self._set_product(self._dec_view, self._dec_scroll, product_items(factors, result))
        self._dec_scroll.setVisible(True)

    def _set_product(self, view: QtProductView, scroll: QtProductScroll, items) -> None:
        view.set_items(items)
        scroll.fit()

    @staticmethod
    def _det_meaning_text(c, settings) -> str:
        three = c.dim == 3
        lines = []
        if c.kind == "projective":
            factor = _num(c.factor, settings) if math.isfinite(c.factor) else "∞"
            lines.append(
                tr(
                    "M is projective: the volume factor changes from point to point ({f} at the "
                    "origin)."
                    if three
                    else "M is projective: the area factor changes from point to point ({f} at "
                    "the origin).",
                    f=factor,
                )
            )
        elif c.orientation != "degenerate":
            factor = _num(c.factor, settings)
            if factor == _num(1.0, settings):
                lines.append(
                    tr("Volumes are kept (|det| = 1).")
                    if three
                    else tr("Areas are kept (|det| = 1).")
                )
            else:
                lines.append(
                    tr(
                        "Volumes are multiplied by |det| = {f}."
                        if three
                        else "Areas are multiplied by |det| = {f}.",
                        f=factor,
                    )
                )
        if c.orientation == "preserving":
            lines.append(
                tr(
                    "det > 0: the orientation is preserved (a right-handed frame stays "
                    "right-handed)."
                )
                if three
                else tr(
                    "det > 0: the orientation is preserved (counter-clockwise stays "
                    "counter-clockwise)."
                )
            )
        elif c.orientation == "reversing":
            lines.append(
                tr(
                    "det < 0: the orientation is reversed, a mirror image (right-handed becomes "
                    "left-handed)."
                )
                if three
                else tr(
                    "det < 0: the orientation is reversed, a mirror image (counter-clockwise "
                    "becomes clockwise)."
                )
            )
        else:
            lines.append(
                tr(
                    "det = 0: space collapses onto a plane, a line or a point, so nothing can "
                    "undo M."
                )
                if three
                else tr(
                    "det = 0: the plane collapses onto a line or a point, so nothing can undo M."
                )
            )
        return "\n".join(lines)

    @staticmethod
    def _cls_detail_lines(c) -> list[str]:
        three = c.dim == 3
        kinds = {
            "linear": N_("Linear: the origin stays where it is."),
            "affine": N_(
                "Affine: lines stay lines and parallel lines stay parallel; the origin moves."
            ),
            "projective": N_(
                "Projective: the last row is not (0, 0, 0, 1), so w changes and parallel lines "
                "may meet."
                if three
                else "Projective: the last row is not (0, 0, 1), so w changes and parallel lines "
                "may meet."
            ),
        }
        metrics = {
            "rigid": N_("Rigid: lengths and angles are kept (rotations, translations, mirrors)."),
            "similarity": N_(
                "Similarity: angles are kept and every length is scaled by the same factor."
            ),
            "general": N_("General: lengths and angles may change (a shear or an unequal scale)."),
        }
        lines = [tr(kinds[c.kind])]
        if c.orientation == "degenerate":
            lines.append(
                tr("Degenerate: M flattens space, so it has no inverse.")
                if three
                else tr("Degenerate: M flattens the plane, so it has no inverse.")
            )
        else:
            lines.append(tr(metrics[c.metric]))
        return [f"• {line}" for line in lines]

    @staticmethod
    def _decomposition_lines(d, three: bool, settings) -> list[str]:
        lines = [tr("translation ({v})", v=_vector(d.translation, settings))]
        if three:
            axis, angle = _rotation_axis_angle(d.rotation)
            deg, rad = _degrees(angle, settings), _radians(angle, settings)
            if deg == "0":
                # Every axis is right for no rotation at all; naming one would mislead.
                lines.append(tr("rotation {deg}° = {rad} rad", deg=deg, rad=rad))
            else:
                lines.append(
                    tr(
                        "rotation {deg}° = {rad} rad about ({axis})",
                        deg=deg,
                        rad=rad,
                        axis=_vector(axis, settings),
                    )
                )
            lines.append(tr("shear (xy, xz, yz) = ({v})", v=_vector(d.shear, settings)))
        else:
            lines.append(
                tr(
                    "rotation {deg}° = {rad} rad",
                    deg=_degrees(d.angle, settings),
                    rad=_radians(d.angle, settings),
                )
            )
            lines.append(tr("shear {v}", v=_num(d.shear, settings)))
        scale = tr("scale ({v})", v=_vector(d.scale, settings))
        if any(s < 0 for s in d.scale):
            scale += f" — {tr('a negative scale factor carries the mirror')}"
        lines.append(scale)
        return lines

    # -- what is shown --

    def analysis(self):
        return self._analysis

    def shown_matrix(self) -> np.ndarray | None:
        return None if self._matrix is None else self._matrix.copy()

    def texts(self) -> dict[str, str]:
        """The visible text of each section (empty when hidden), keyed by objectName."""
        labels = [
            self._heading,
            self._error,
            self._det_value,
            self._det_meaning,
            self._inv_missing,
            self._inv_reason,
            self._cls_summary,
            self._cls_details,
            self._dec_value,
            self._dec_missing,
            self._dec_reason,
        ]
        return {lab.objectName(): lab.text() if not lab.isHidden() else "" for lab in labels}

    def inverse_texts(self) -> list[list[str]] | None:
        if self._inv_scroll.isHidden():
            return None
        return [list(r) for r in self._inv_view.items()[0].texts]

    def decomposition_labels(self) -> list[str]:
        if self._dec_scroll.isHidden():
            return []
        return [it.label for it in self._dec_view.items() if isinstance(it, MatrixFigure)]


def _rotation_axis_angle(rotation: np.ndarray) -> tuple[np.ndarray, float]:
    from transforms import quaternion

    return quaternion.to_axis_angle(quaternion.from_matrix(rotation))


def _sentence(reason) -> str:
    """transforms' reason (a Reason: its words come from the catalogue) as a sentence."""
    if not reason:
        return ""
    # Not capitalised: the reasons start with "det = 0", which must stay lower case.
    text = i18n.localize(reason).strip()
    return text if text.endswith(".") else text + "."


# transforms.analysis.Classification's words, as the summary line shows them.
_KINDS = {"linear": N_("linear"), "affine": N_("affine"), "projective": N_("projective")}
_METRICS = {"rigid": N_("rigid"), "similarity": N_("similarity"), "general": N_("general")}
_ORIENTATIONS = {
    "preserving": N_("orientation preserving"),
    "reversing": N_("orientation reversing"),
    "degenerate": N_("degenerate"),
}
