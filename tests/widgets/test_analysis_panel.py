"""The analysis panel: determinant, inverse or why not, classification, decomposition."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
from PySide6.QtGui import QPalette
from PySide6.QtWidgets import QWidget

import widgets.common.analysis_panel as analysis_panel
from state import i18n
from state.formatting import format_number
from state.notation import parse_stack
from state.workbench import Workbench
from tools import translations
from transforms.analysis import analyze
from widgets import style
from widgets.common.analysis_panel import QtAnalysisPanel

SHOTS = Path("/tmp/shots")


def plain(text: str) -> str:
    """The panel typesets minus signs; tests compare with ASCII."""
    return text.replace("\u2212", "-")


def texts_of(m, decimals=3, exact=True):
    return [[format_number(x, decimals, exact) for x in row] for row in np.asarray(m)]


@pytest.fixture
def wb():
    return Workbench()


@pytest.fixture
def panel(qtbot, wb):
    widget = QtAnalysisPanel(wb)
    qtbot.addWidget(widget)
    widget.resize(520, 820)
    widget.show()
    return widget


def shown(panel) -> dict[str, str]:
    return {k: plain(v) for k, v in panel.texts().items()}


def test_rotation_is_linear_rigid_and_preserving(panel, wb):
    wb.set_stack_text("R(30deg)")
    t = shown(panel)
    assert panel.objectName() == "analysisPanel"
    assert t["analysisHeading"] == "Analysis of M"
    assert t["determinantValue"] == "det M = 1"
    assert "Areas are kept" in t["determinantMeaning"]
    assert "orientation is preserved" in t["determinantMeaning"]
    assert t["classificationSummary"] == ("linear · rigid · orientation preserving · area factor 1")
    assert "Rigid: lengths and angles are kept" in t["classificationDetails"]
    # Both units where an angle is read.
    assert "rotation 30° = 0.524 rad" in t["decompositionValue"]
    assert panel.inverse_texts() == texts_of(analyze(wb.matrix).inverse)
    assert t["inverseMissing"] == "" and t["inverseReason"] == ""


def test_rotate_about_point_decomposes_into_its_numbers(panel, wb):
    wb.set_stack_text("T(3,2) R(90deg) T(-3,-2)")
    t = shown(panel)
    assert t["classificationSummary"].startswith("affine · rigid · orientation preserving")
    assert "translation (5, -1)" in t["decompositionValue"]
    assert "rotation 90° = 1.571 rad" in t["decompositionValue"]
    assert "shear 0" in t["decompositionValue"]
    assert "scale (1, 1)" in t["decompositionValue"]
    assert [plain(x) for x in panel.decomposition_labels()] == [
        "T(5, -1)",
        "R(90°)",
        "Sh(0, 0)",
        "S(1, 1)",
        "M",
    ]
    # M⁻¹ rotates back about the same point.
    assert panel.inverse_texts() == [["0", "1", "1"], ["-1", "0", "5"], ["0", "0", "1"]]


def test_mirror_reverses_orientation(panel, wb):
    wb.set_stack_text("Ref(0deg)")
    t = shown(panel)
    assert t["determinantValue"] == "det M = -1"
    assert "orientation is reversed" in t["determinantMeaning"]
    assert "mirror" in t["determinantMeaning"]
    assert "orientation reversing" in t["classificationSummary"]
    assert "rigid" in t["classificationSummary"]
    assert "negative scale factor carries the mirror" in t["decompositionValue"]


@pytest.mark.parametrize(
    ("stack", "metric", "factor"),
    [("S(2, 2)", "similarity", "4"), ("S(2, 1)", "general", "2"), ("S(3)", "similarity", "9")],
)
def test_scale_is_a_similarity_or_general(panel, wb, stack, metric, factor):
    wb.set_stack_text(stack)
    t = shown(panel)
    assert t["classificationSummary"] == (
        f"linear · {metric} · orientation preserving · area factor {factor}"
    )
    assert f"Areas are multiplied by |det| = {factor}." in t["determinantMeaning"]


def test_shear_is_general_and_keeps_area(panel, wb):
    wb.set_stack_text("Sh(1.5, 0)")
    t = shown(panel)
    assert t["classificationSummary"] == (
        "linear · general · orientation preserving · area factor 1"
    )
    assert "General: lengths and angles may change" in t["classificationDetails"]
    assert "shear 1.5" in t["decompositionValue"]
    assert "rotation 0° = 0 rad" in t["decompositionValue"]


def test_singular_matrix_shows_the_reason_instead_of_the_inverse(panel, wb):
    wb.set_stack_text("S(0, 1)")
    t = shown(panel)
    reason = analyze(wb.matrix).inverse_reason
    assert reason
    assert t["determinantValue"] == "det M = 0"
    assert panel.inverse_texts() is None
    assert t["inverseMissing"] == "No inverse."
    assert t["inverseReason"].rstrip(".") == plain(reason).rstrip(".")
    assert "collapses" in t["determinantMeaning"]
    assert "degenerate" in t["classificationSummary"]
    assert t["decompositionMissing"] == "No decomposition."
    assert t["decompositionReason"]
    assert t["decompositionValue"] == ""
    assert panel.decomposition_labels() == []

    # The shear whose factors multiply to 1 has its own reason.
    wb.set_stack_text("Sh(2, 0.5)")
    assert "shx*shy = 1" in panel.texts()["inverseReason"]

    wb.set_stack_text("R(10deg)")
    assert panel.inverse_texts() is not None
    assert shown(panel)["inverseReason"] == ""


def test_step_through_analyses_the_shown_matrix(panel, wb):
    wb.set_stack_text("S(2, 2) R(90deg) Ref(0deg)")
    wb.set_step(1)
    t = shown(panel)
    assert "1 of 3 blocks applied" in t["analysisHeading"]
    np.testing.assert_allclose(panel.shown_matrix(), wb.shown_matrix())
    assert "orientation reversing" in t["classificationSummary"]
    assert "area factor 1" in t["classificationSummary"]

    wb.set_step(None)
    t = shown(panel)
    assert t["analysisHeading"] == "Analysis of M"
    assert "similarity" in t["classificationSummary"]
    assert "area factor 4" in t["classificationSummary"]
    assert panel.analysis().det == pytest.approx(-4)


def test_settings_change_the_numbers(panel, wb):
    wb.set_stack_text("R(45deg)")
    assert panel.inverse_texts()[0][:2] == ["√2/2", "√2/2"]
    wb.update_settings(exact=False, decimals=2)
    assert panel.inverse_texts()[0][:2] == ["0.71", "0.71"]
    assert "rotation 45° = 0.79 rad" in shown(panel)["decompositionValue"]


def test_row_convention_transposes_inverse_and_decomposition(panel, wb):
    wb.set_stack_text("T(3,2) R(90deg) T(-3,-2)")
    wb.update_settings(convention="row")
    assert panel.inverse_texts() == texts_of(analyze(wb.matrix).inverse.T)
    assert [plain(x) for x in panel.decomposition_labels()] == [
        "S(1, 1)ᵀ",
        "Sh(0, 0)ᵀ",
        "R(90°)ᵀ",
        "T(5, -1)ᵀ",
        "Mᵀ",
    ]


def test_3d_analysis_speaks_of_volume_and_axis(qtbot):
    wb = Workbench(dim=3)
    panel = QtAnalysisPanel(wb)
    qtbot.addWidget(panel)
    wb.set_stack(parse_stack("T(1, 2, 3) R(60deg, 1, 1, 0) S(2, 2, 2)", dim=3))
    t = shown(panel)
    assert t["determinantValue"] == "det M = 8"
    assert "Volumes are multiplied by |det| = 8." in t["determinantMeaning"]
    assert "right-handed" in t["determinantMeaning"]
    assert t["classificationSummary"] == (
        "affine · similarity · orientation preserving · volume factor 8"
    )
    assert "rotation 60° = 1.047 rad about (√2/2, √2/2, 0)" in t["decompositionValue"]
    assert "shear (xy, xz, yz) = (0, 0, 0)" in t["decompositionValue"]
    assert "scale (2, 2, 2)" in t["decompositionValue"]
    assert len(panel.inverse_texts()) == 4
    # The captions under the factors are blocks of the notation, and read back.
    labels = [plain(x) for x in panel.decomposition_labels()]
    assert labels == ["T(1, 2, 3)", "R(60°, 1, 1, 0)", "ShY(0, 0)", "ShX(0, 0)", "S(2, 2, 2)", "M"]
    back = parse_stack(" ".join(labels[:-1]), dim=3).matrix
    np.testing.assert_allclose(back, wb.matrix, atol=1e-12)

    wb.set_stack(parse_stack("S(1, 0, 1)", dim=3))
    t = shown(panel)
    assert t["inverseMissing"] == "No inverse."
    assert "space collapses" in t["determinantMeaning"]


class ProjectiveWorkbench(Workbench):
    """No block makes a projective matrix yet (a perspective block will); stand one in."""

    PROJECTIVE = np.array([[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.5, 0.0, 1.0]])

    @property
    def matrix(self):
        return self.PROJECTIVE.copy()

    def analysis(self):
        return analyze(self.PROJECTIVE)


def test_projective_matrix_is_explained(qtbot):
    wb = ProjectiveWorkbench()
    panel = QtAnalysisPanel(wb)
    qtbot.addWidget(panel)
    t = shown(panel)
    assert t["classificationSummary"].startswith("projective · general")
    assert (
        "M is projective: the area factor changes from point to point" in (t["determinantMeaning"])
    )
    assert "Projective: the last row is not (0, 0, 1)" in t["classificationDetails"]
    assert t["decompositionMissing"] == "No decomposition."
    assert "projective matrix has no" in t["decompositionReason"]
    assert panel.inverse_texts() is not None


def test_an_unexpected_error_becomes_a_sentence(panel, wb, monkeypatch):
    def broken(matrix):
        raise RuntimeError("the analysis is broken")

    from state.workbench import document

    # The document computes the analysis once for every view; the panel asks it.
    monkeypatch.setattr(document, "analyze", broken)
    wb.set_stack_text("R(10deg)")
    wb.set_step(0.5)
    t = shown(panel)
    assert t["analysisError"] == "Could not analyse this matrix: the analysis is broken"
    assert panel.analysis() is None
    assert panel.findChild(QWidget, "determinantBox").isHidden()
    monkeypatch.undo()
    wb.set_step(None)
    assert shown(panel)["analysisError"] == ""
    assert not panel.findChild(QWidget, "determinantBox").isHidden()


def test_czech_texts_and_accessible_names(qtbot):
    i18n.set_language("cs")
    try:
        wb = Workbench()
        panel = QtAnalysisPanel(wb)
        qtbot.addWidget(panel)
        wb.set_stack_text("R(30deg)")
        t = shown(panel)
    finally:
        i18n.set_language("en")
    assert t["analysisHeading"] == "Rozbor matice M"
    assert t["classificationSummary"].startswith("lineární · shodnost · zachovává orientaci")
    assert "otočení 30° = 0.524 rad" in t["decompositionValue"]
    assert panel.accessibleName() == "Panel rozboru"
    for name in ("determinantBox", "inverseBox", "classificationBox", "decompositionBox"):
        assert panel.findChild(QWidget, name).accessibleName()


@pytest.mark.parametrize("name", ["light", "dark"])
def test_screenshot_is_legible(qtbot, qapp, name):
    old = QPalette(qapp.palette())
    qapp.setPalette(style.dark_palette() if name == "dark" else qapp.style().standardPalette())
    try:
        wb = Workbench()
        panel = QtAnalysisPanel(wb)
        qtbot.addWidget(panel)
        panel.resize(540, 760)
        panel.show()
        wb.set_stack_text("T(3,2) R(90deg) T(-3,-2)")
        qtbot.wait(50)  # a few rounds of posted layout requests settle the scroll area
        SHOTS.mkdir(parents=True, exist_ok=True)
        assert panel.grab().save(str(SHOTS / f"analysis_panel_{name}.png"))
        pal = panel.findChild(QWidget, "determinantValue").palette()
        text = pal.color(QPalette.ColorRole.WindowText)
        window = pal.color(QPalette.ColorRole.Window)
        assert abs(text.lightness() - window.lightness()) > 150
        # The decomposition product fits without a scroll bar at this width.
        scroll = panel.findChild(QWidget, "decompositionViewScroll")
        assert not scroll.horizontalScrollBar().isVisible()

        wb.set_stack_text("S(0, 1)")
        qtbot.wait(50)
        assert panel.grab().save(str(SHOTS / f"analysis_panel_singular_{name}.png"))
        missing = panel.findChild(QWidget, "inverseMissing")
        red = missing.palette().color(QPalette.ColorRole.WindowText)
        assert abs(red.lightness() - window.lightness()) > 60
    finally:
        qapp.setPalette(old)


def test_every_shown_string_has_a_czech_translation():
    import ast

    found = set()
    tree = ast.parse(Path(analysis_panel.__file__).read_text(encoding="utf-8"))
    for node in ast.walk(tree):
        # tr("...") and the sentences marked N_("...") that tr() sees later (from a dict).
        if isinstance(node, ast.Call) and getattr(node.func, "id", None) in ("tr", "N_"):
            arg = node.args[0]
            options = [arg.body, arg.orelse] if isinstance(arg, ast.IfExp) else [arg]
            found |= {o.value for o in options if isinstance(o, ast.Constant)}
    words = ["linear", "affine", "projective", "rigid", "similarity", "general", "degenerate"]
    found |= set(words) | {"orientation preserving", "orientation reversing"}
    assert len(found) > 30
    catalogue = translations.czech()
    missing = sorted(s for s in found if not catalogue.get((None, s)))
    assert missing == []
