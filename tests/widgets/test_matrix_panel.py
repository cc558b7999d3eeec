"""The matrix panel: entries, convention switch, copy formats, highlight, step-through, 3D."""

from __future__ import annotations

import ast
import math
import re
from pathlib import Path

import numpy as np
import pytest
from PySide6.QtGui import QAction, QFontDatabase, QGuiApplication, QPalette
from PySide6.QtWidgets import QAbstractButton, QApplication, QComboBox, QWidget

from state import i18n
from state.formatting import format_number
from state.notation import parse_stack
from state.workbench import Workbench
from tools import translations
from widgets import style
from widgets.common.matrix_panel import FORMATS, QtMatrixPanel

ROTATE_ABOUT_P = "T(3,2) R(90deg) T(-3,-2)"
M_ABOUT_P = np.array([[0, -1, 5], [1, 0, -1], [0, 0, 1]], dtype=float)
SHOTS = Path("/tmp/shots")


def texts_of(m, decimals=3, exact=True):
    return [[format_number(x, decimals, exact) for x in row] for row in np.asarray(m)]


def as_floats(texts):
    return np.array([[float(t) for t in row] for row in texts])


@pytest.fixture
def wb():
    return Workbench()


@pytest.fixture
def panel(qtbot, wb, monkeypatch):
    # A shorter fade keeps the tests that wait for it quick; the length is not under test.
    monkeypatch.setattr(QtMatrixPanel, "HIGHLIGHT_MS", 250)
    widget = QtMatrixPanel(wb)
    qtbot.addWidget(widget)
    widget.resize(900, 320)
    widget.show()
    return widget


@pytest.fixture
def theme(qapp):
    """Set a light or dark application palette for one test, then restore the old one."""
    old = QPalette(qapp.palette())

    def apply(name):
        qapp.setPalette(style.dark_palette() if name == "dark" else qapp.style().standardPalette())

    yield apply
    qapp.setPalette(old)


def test_rotate_about_point_shows_blocks_and_product(panel, wb):
    wb.set_stack_text(ROTATE_ABOUT_P)

    assert panel.objectName() == "matrixPanel"
    assert panel.result_texts() == [["0", "-1", "5"], ["1", "0", "-1"], ["0", "0", "1"]]
    # Written order, as the lecture multiplies: the first-applied block is the rightmost.
    assert panel.factor_labels() == ["T(3, 2)", "R(90°)", "T(-3, -2)"]
    assert panel.factor_texts() == [
        [["1", "0", "3"], ["0", "1", "2"], ["0", "0", "1"]],
        [["0", "-1", "0"], ["1", "0", "0"], ["0", "0", "1"]],
        [["1", "0", "-3"], ["0", "1", "-2"], ["0", "0", "1"]],
    ]
    assert "M = B₃ · B₂ · B₁" in panel.formula_text()
    assert "P' = M·P" in panel.formula_text()


def test_product_of_shown_factors_is_the_shown_result(panel, wb):
    wb.update_settings(decimals=12, exact=False)
    wb.set_stack_text("T(1, -2) R(30deg) S(2, 0.5) Sh(0.3, 0)")
    for convention in ("column", "row"):
        wb.update_settings(convention=convention)
        product = np.eye(3)
        for f in panel.factor_texts():
            product = product @ as_floats(f)
        np.testing.assert_allclose(product, as_floats(panel.result_texts()), atol=1e-10)


def test_convention_switch_transposes_and_reverses(panel, wb):
    wb.set_stack_text(ROTATE_ABOUT_P)
    switch = panel.findChild(QComboBox, "conventionSwitch")
    assert switch is not None and switch.accessibleName()
    assert [switch.itemData(i) for i in range(switch.count())] == ["column", "row"]

    switch.setCurrentIndex(switch.findData("row"))

    assert wb.settings.convention == "row"
    assert panel.result_texts() == texts_of(M_ABOUT_P.T)
    # Application order, each factor transposed: Mᵀ = B₁ᵀ·B₂ᵀ·B₃ᵀ.
    assert panel.factor_labels() == ["T(-3, -2)ᵀ", "R(90°)ᵀ", "T(3, 2)ᵀ"]
    assert panel.factor_texts()[0] == [["1", "0", "0"], ["0", "1", "0"], ["-3", "-2", "1"]]
    assert "Mᵀ = B₁ᵀ · B₂ᵀ · B₃ᵀ" in panel.formula_text()
    assert "P' = P·Mᵀ" in panel.formula_text()

    # The switch is a view setting (no undo step) and follows changes made elsewhere.
    assert wb.undo_stack.undo_label != "Change settings"
    wb.update_settings(convention="column")
    assert wb.settings.convention == "column"
    assert switch.currentData() == "column"
    assert panel.result_texts() == texts_of(M_ABOUT_P)
    wb.update_settings(convention="row")
    assert switch.currentData() == "row"


def test_convention_note_says_why_both_exist(panel):
    note = panel.findChild(QWidget, "conventionNote")
    assert "GLM and OpenGL use column vectors" in note.text()
    assert "DirectX" in note.text() and "transposed" in note.text()


def _glm_columns(text):
    """The numbers of each "// column c" line of the GLM constructor, in order."""
    columns = []
    for line in text.splitlines():
        if re.search(r"//\s*column \d+$", line):
            numbers = line.split("//")[0].strip().rstrip(",").rstrip(")")
            columns.append([float(x) for x in numbers.split(",")])
    return np.array(columns)


@pytest.mark.parametrize("convention", ["column", "row"])
def test_every_copy_format_puts_the_matrix_on_the_clipboard(panel, wb, convention):
    wb.set_stack_text(ROTATE_ABOUT_P)
    wb.update_settings(convention=convention)
    shown = M_ABOUT_P.T if convention == "row" else M_ABOUT_P
    clipboard = QGuiApplication.clipboard()

    text = panel.copy_matrix("text")
    assert clipboard.text() == text
    rows = [re.findall(r"-?\d+", line) for line in text.splitlines()]
    assert as_floats(rows).tolist() == shown.tolist()

    latex = panel.copy_matrix("latex")
    assert clipboard.text() == latex
    assert latex.startswith("\\begin{bmatrix}") and latex.rstrip().endswith("\\end{bmatrix}")
    body = latex.split("\n")[1:-1]
    parsed = [[float(x) for x in line.rstrip("\\ ").split("&")] for line in body]
    assert parsed == shown.tolist()

    # Code too is what the panel shows (Mᵀ for row vectors), and says so in a comment.
    status = panel.findChild(QWidget, "copyStatus")
    what = "Mᵀ" if convention == "row" else "M"
    assert status.text() == f"Copied {what} as LaTeX (bmatrix)"
    code = panel.copy_matrix("numpy")
    assert clipboard.text() == code
    value = eval(code, {"np": np, "numpy": np})  # noqa: S307 - our own output, in a test
    np.testing.assert_allclose(value, shown, atol=1e-12)
    assert code.startswith(f"# {what}") and ("p @ " in code) == (convention == "row")
    assert status.text() == f"Copied {what} as NumPy"

    glm = panel.copy_matrix("glm")
    assert clipboard.text() == glm
    assert "glm::mat3" in glm
    np.testing.assert_allclose(_glm_columns(glm), shown.T, atol=1e-12)  # rows = columns
    assert glm.startswith(f"// {what}")
    assert status.text() == f"Copied {what} as GLM (C++)"


def test_copy_actions_and_menu_button(panel, wb):
    wb.set_stack_text("R(45deg)")
    actions = panel.copy_actions()
    assert [a.objectName() for a in actions] == [
        "copyAsText",
        "copyAsLatex",
        "copyAsNumpy",
        "copyAsGlm",
    ]
    assert panel.findChild(QAbstractButton, "copyMatrixButton").menu() is not None
    seen = []
    panel.copied.connect(seen.append)
    panel.findChild(QAction, "copyAsLatex").trigger()
    assert seen == ["latex"]
    assert "\\tfrac{\\sqrt{2}}{2}" in QGuiApplication.clipboard().text()
    numpy_code = panel.copy_matrix("numpy")
    np.testing.assert_allclose(eval(numpy_code, {"np": np}), wb.matrix, atol=1e-15)  # noqa: S307
    with pytest.raises(ValueError):
        panel.copy_matrix("pdf")
    assert set(FORMATS) == {"text", "latex", "numpy", "glm"}


def test_decimals_and_exact_forms_change_the_shown_text(panel, wb):
    wb.set_stack_text("R(45deg)")
    assert panel.result_texts()[0][:2] == ["√2/2", "-√2/2"]
    wb.update_settings(exact=False)
    assert panel.result_texts()[0][:2] == ["0.707", "-0.707"]
    assert panel.result_texts()[2] == ["0.000", "0.000", "1.000"]
    wb.update_settings(decimals=1)
    assert panel.result_texts()[0][:2] == ["0.7", "-0.7"]
    wb.update_settings(decimals=5, exact=True)
    wb.set_stack_text("R(30deg)")
    assert panel.result_texts()[0][:2] == ["√3/2", "-½"]
    assert panel.factor_texts()[0][1][:2] == ["½", "√3/2"]
    wb.set_stack_text("R(10deg)")
    assert panel.result_texts()[0][0] == f"{math.cos(math.radians(10)):.5f}"


def test_highlight_marks_exactly_the_changed_entries(panel, wb, qtbot):
    wb.set_stack_text(ROTATE_ABOUT_P)
    qtbot.waitUntil(lambda: not panel.highlighted_entries(), timeout=3000)

    # T(3, 2) -> T(4, 2) moves only the x of the translation column: M[0, 2] = 5 -> 6.
    wb.set_block_param(2, 0, "4")
    assert panel.highlighted_entries() == {(0, 2)}
    assert panel.result_view().items()[-1].highlight == frozenset({(0, 2)})

    # In row vectors the same entry of M is drawn at (2, 0) of Mᵀ.
    wb.update_settings(convention="row")
    wb.set_block_param(2, 1, "3")  # T(4, 3): M[1, 2] = -1 -> 0
    assert panel.highlighted_entries() == {(1, 2)}
    assert panel.result_view().items()[-1].highlight == frozenset({(2, 1)})

    # A setting changes the text but is not an edit of M: nothing new lights up.
    qtbot.waitUntil(lambda: not panel.highlighted_entries(), timeout=3000)
    wb.update_settings(decimals=2)
    assert panel.highlighted_entries() == set()

    # An edit that leaves M alone highlights nothing.
    wb.set_stack_text("T(4,3) R(90deg) T(-3,-2) R(0deg)")
    assert panel.highlighted_entries() == set()


def test_highlight_is_painted_and_fades(panel, wb, qtbot):
    assert QtMatrixPanel.HIGHLIGHT_MS == 250
    wb.set_stack_text("T(1, 0)")
    qtbot.waitUntil(lambda: not panel.highlighted_entries(), timeout=3000)
    before = panel.result_view().grab().toImage()
    wb.set_stack_text("T(7, 0)")
    lit = panel.result_view().grab().toImage()
    orange = style.COLORS["highlight"]

    def orange_pixels(img):
        count = 0
        for y in range(0, img.height(), 2):
            for x in range(0, img.width(), 2):
                c = img.pixelColor(x, y)
                if 15 <= c.hsvHue() <= 40 and c.hsvSaturation() > 90 and c.value() > 120:
                    count += 1
        return count

    assert orange_pixels(before) == 0
    assert orange_pixels(lit) > 10, f"no {orange} behind the changed entry"
    qtbot.waitUntil(lambda: not panel.highlighted_entries(), timeout=3000)
    assert orange_pixels(panel.result_view().grab().toImage()) == 0


def test_step_through_marks_applied_factors_and_shows_partial_product(panel, wb):
    wb.set_stack_text(ROTATE_ABOUT_P)
    wb.set_step(1)
    # Column order shows B₃ B₂ B₁; in fixed axes only B₁ = T(-3, -2) is applied.
    assert panel.factor_tones() == ["dim", "dim", "normal"]
    assert panel.result_texts() == texts_of(wb.shown_matrix())
    assert panel.result_texts() == [["1", "0", "-3"], ["0", "1", "-2"], ["0", "0", "1"]]
    note = panel.findChild(QWidget, "stepNote")
    assert "1 of 3" in note.text() and note.isVisible()

    wb.set_step(1.5)
    assert panel.factor_tones() == ["dim", "partial", "normal"]
    # Half of R(90°) is drawn as it is being applied: R(45°).
    assert panel.factor_texts()[1] == texts_of(wb.stack.blocks[1].interpolated(0.5).matrix)
    assert panel.factor_texts()[1][0][:2] == ["√2/2", "-√2/2"]
    assert panel.result_texts() == texts_of(wb.shown_matrix())

    # Axes that move with the object read the product left to right.
    wb.update_settings(reading="moving")
    wb.set_step(1)
    assert panel.factor_tones() == ["normal", "dim", "dim"]
    assert panel.result_texts() == texts_of(wb.shown_matrix())

    wb.set_step(3)  # the end of the step-through: everything applied, still said so
    assert panel.factor_tones() == ["normal"] * 3
    assert "3 of 3" in note.text()
    assert panel.result_texts() == texts_of(M_ABOUT_P)

    wb.set_step(None)
    assert panel.factor_tones() == ["normal"] * 3
    assert panel.result_texts() == texts_of(M_ABOUT_P)
    assert not note.isVisible()


def test_disabled_blocks_are_left_out_of_the_product(panel, wb):
    wb.set_stack_text(ROTATE_ABOUT_P)
    wb.set_block_enabled(1, False)
    assert panel.factor_labels() == ["T(3, 2)", "T(-3, -2)"]
    assert panel.result_texts() == texts_of(np.eye(3))
    assert "M = B₃ · B₁" in panel.formula_text()
    note = panel.findChild(QWidget, "disabledNote")
    assert note.isVisible() and "R(90°)" in note.text()


def test_empty_stack_is_the_identity(panel, wb):
    assert panel.result_texts() == texts_of(np.eye(3))
    assert panel.factor_texts() == []
    assert panel.formula_text().endswith("M = I")
    wb.set_stack_text("R(90deg)")
    wb.set_stack_text("")
    assert panel.result_texts() == texts_of(np.eye(3))


def test_singular_matrix_is_shown_without_trouble(panel, wb):
    wb.set_stack_text("S(0, 1) R(30deg)")
    assert panel.result_texts()[0] == ["0", "0", "0"]
    for fmt in FORMATS:
        assert panel.copy_matrix(fmt)


def test_3d_workbench_reuses_the_panel(qtbot):
    wb = Workbench(dim=3)
    panel = QtMatrixPanel(wb)
    qtbot.addWidget(panel)
    panel.show()
    wb.set_stack(parse_stack("T(1, 2, 3) Rx(90deg) S(2, 2, 2)", dim=3))
    expected = wb.matrix
    assert expected.shape == (4, 4)
    assert panel.result_texts() == texts_of(expected)
    assert panel.result_texts()[1] == ["0", "0", "-2", "2"]
    assert panel.factor_labels() == ["T(1, 2, 3)", "Rx(90°)", "S(2, 2, 2)"]
    assert all(len(f) == 4 and len(f[0]) == 4 for f in panel.factor_texts())
    assert "glm::mat4" in panel.copy_matrix("glm")
    code = panel.copy_matrix("numpy")
    np.testing.assert_allclose(eval(code, {"np": np}), expected, atol=1e-12)  # noqa: S307

    wb.update_settings(convention="row")
    assert panel.result_texts() == texts_of(expected.T)
    assert panel.factor_labels() == ["S(2, 2, 2)ᵀ", "Rx(90°)ᵀ", "T(1, 2, 3)ᵀ"]

    # Rx(90°) -> Rx(0°): the y-z block changes; T is applied last, so the translation stays.
    wb.set_block_param(1, 0, "0")
    assert panel.highlighted_entries() == {(1, 1), (1, 2), (2, 1), (2, 2)}
    assert panel.result_texts()[3] == ["1", "2", "3", "1"]  # Mᵀ: the translation is a row


def test_long_stack_is_elided_in_the_middle(panel, wb):
    text = " ".join(f"R({i}deg)" if i % 2 else f"T({i}, 1)" for i in range(100))
    wb.set_stack_text(text)
    labels = panel.factor_labels()
    keep = panel.KEEP_ENDS
    assert len(panel.factor_texts()) == 2 * keep
    assert labels[keep] == "B₉₈···B₃"
    assert "M = B₁₀₀ · B₉₉ ··· B₂ · B₁" in panel.formula_text()
    assert panel.result_texts() == texts_of(wb.matrix)
    # M stays in sight: the result is drawn outside the scrolled factors.
    assert panel.result_view().isVisible()
    assert panel.result_view().geometry().right() <= panel.width()

    show_all = panel.findChild(QAbstractButton, "showAllFactors")
    assert show_all.isVisible()
    show_all.setChecked(True)
    assert len(panel.factor_texts()) == 100
    product = np.eye(3)
    for block in reversed(wb.stack.blocks):
        product = product @ block.matrix
    np.testing.assert_allclose(product, wb.matrix, atol=1e-12)


def test_step_through_of_a_long_stack_keeps_the_current_factor(panel, wb):
    wb.set_stack_text(" ".join(f"R({i}deg)" for i in range(1, 41)))
    wb.set_step(20.5)
    tones = panel.factor_tones()
    assert "partial" in tones
    labels = panel.factor_labels()
    partial = [
        lab for lab, tone in zip([x for x in labels if "···" not in x], tones) if tone == "partial"
    ]
    assert partial == [wb.stack.blocks[20].label]


def test_controls_have_names_and_czech_texts(qtbot):
    i18n.set_language("cs")
    try:
        wb = Workbench()
        panel = QtMatrixPanel(wb)
        qtbot.addWidget(panel)
    finally:
        i18n.set_language("en")
    switch = panel.findChild(QComboBox, "conventionSwitch")
    assert switch.itemText(0).startswith("Sloupcové vektory")
    assert switch.itemText(1).startswith("Řádkové vektory")
    assert "transponovaná" in panel.findChild(QWidget, "conventionNote").text()
    controls = panel.findChildren(QComboBox) + panel.findChildren(QAbstractButton)
    assert len(controls) >= 3
    for control in controls:
        assert control.objectName(), control
        assert control.accessibleName(), control.objectName()
    assert panel.accessibleName()
    assert all(a.objectName() for a in panel.copy_actions())


@pytest.mark.parametrize("name", ["light", "dark"])
def test_screenshot_is_legible(qtbot, theme, name):
    assert "DejaVu Sans" in QFontDatabase.families(), "without fonts Qt draws empty boxes"
    theme(name)
    wb = Workbench()
    panel = QtMatrixPanel(wb)
    qtbot.addWidget(panel)
    panel.resize(900, 300)
    panel.show()
    wb.set_stack_text(ROTATE_ABOUT_P)
    wb.set_step(1.5)
    qtbot.waitUntil(lambda: not panel.highlighted_entries(), timeout=3000)
    wb.set_step(None)
    wb.set_block_param(0, 0, "-4")  # light up the changed entries for the picture
    QApplication.processEvents()
    SHOTS.mkdir(parents=True, exist_ok=True)
    image = panel.grab().toImage()
    assert image.save(str(SHOTS / f"matrix_panel_{name}.png"))

    # Text colour against the paper: both themes keep a strong contrast.
    view = panel.product_view()
    pal = view.palette()
    text, paper = pal.color(QPalette.ColorRole.Text), pal.color(QPalette.ColorRole.Base)
    assert abs(text.lightness() - paper.lightness()) > 150
    assert style.is_dark(pal) == (name == "dark")
    # Nothing clipped: the whole product fits the panel at this size.
    assert view.minimumWidth() + panel.result_view().width() < panel.width()
    assert not panel.findChild(QWidget, "matrixScroll").horizontalScrollBar().isVisible()


def tr_literals(path):
    """Every string literal passed to tr() in a module (both arms of a conditional too)."""
    found = set()
    for node in ast.walk(ast.parse(Path(path).read_text(encoding="utf-8"))):
        if isinstance(node, ast.Call) and getattr(node.func, "id", None) == "tr" and node.args:
            arg = node.args[0]
            options = [arg.body, arg.orelse] if isinstance(arg, ast.IfExp) else [arg]
            found |= {o.value for o in options if isinstance(o, ast.Constant)}
    return found


def test_every_shown_string_has_a_czech_translation():
    import widgets.common.matrix_panel as module

    catalogue = translations.czech()
    strings = tr_literals(module.__file__)
    strings |= {text for _, text in module._FORMAT_ACTIONS.values()}
    assert len(strings) > 20
    missing = sorted(s for s in strings if not catalogue.get((None, s)))
    # The formats' names are of their own context: "Text" here is the copy format.
    missing += sorted(
        s for s in module._FORMAT_TITLES.values() if not catalogue.get(("copy format", s))
    )
    assert missing == []


@pytest.mark.parametrize("width", [900, 360, 300])
def test_the_copy_status_is_never_cut(qtbot, panel, wb, width):
    # "Copied Mᵀ as LaTeX (" was cut at the panel's edge in a narrow centre column.
    from PySide6.QtCore import QPoint, QRect

    wb.set_stack_text("T(3, 2) R(90deg)")
    panel.resize(width, 360)
    qtbot.waitExposed(panel)
    panel.copy_matrix("latex")
    status = panel.findChild(QWidget, "copyStatus")
    qtbot.waitUntil(lambda: status.isVisible() and status.width() > 0)
    qtbot.wait(20)
    top_left = status.mapTo(panel, QPoint(0, 0))
    assert panel.rect().contains(QRect(top_left, status.size())), (top_left, status.size())
    needed = status.fontMetrics().horizontalAdvance(status.text())
    if needed <= width - 20:  # there is room on a line of its own: the whole text
        assert status.shown_text() == "Copied M as LaTeX (bmatrix)"
    else:
        assert status.shown_text().endswith("…") and status.toolTip() == status.text()
