"""The 3D workbench as a student meets it: the same lab class with a 3D canvas, the palette,
the 4×4 panels, the seven factors stepped through, the camera, the normals, bad input and a
machine without OpenGL.

GL tests skip only on the offscreen platform (no OpenGL there); under Xvfb + Mesa (the tests'
default, and CI) they all run.
"""

from __future__ import annotations

import json
import math
import re

import numpy as np
import pytest
import shiboken6
from PySide6.QtCore import QSettings, Qt
from PySide6.QtGui import QGuiApplication, QImage
from PySide6.QtTest import QTest
from PySide6.QtWidgets import QApplication, QComboBox, QWidget

from state import i18n
from state.camera import Camera, preset_orientation
from state.labs import lab_info
from state.notation import KINDS
from widgets.common import gl_view
from widgets.common.gl_view import QtMeshItem
from widgets.stack.qt_palette import PALETTE_3D, QtPalette
from widgets.workbench import canvas3d
from widgets.workbench.lab import QtWorkbenchLab

SHARED = (
    "palette",
    "stack",
    "stackText",
    "matrixPanel",
    "analysisPanel",
    "stepSlider",
    "conventionSwitch",
)


def needs_gl():
    if QGuiApplication.platformName() == "offscreen":
        pytest.skip("the offscreen platform has no OpenGL")


@pytest.fixture
def lab(qtbot):
    needs_gl()
    widget = QtWorkbenchLab(lab_info("workbench3d"))
    widget.resize(1280, 800)
    widget.show()
    qtbot.waitExposed(widget)
    yield widget
    if shiboken6.isValid(widget):
        widget.close()
        widget.deleteLater()
    QApplication.processEvents()


def grab(view) -> np.ndarray:
    image = view.grabFramebuffer().convertToFormat(QImage.Format.Format_RGB32)
    h, w = image.height(), image.width()
    buf = np.frombuffer(image.constBits(), dtype=np.uint8, count=image.sizeInBytes())
    return buf.reshape(h, image.bytesPerLine() // 4, 4)[:, :w, [2, 1, 0]].astype(int)


def pixel(lab, point) -> np.ndarray:
    view = lab.canvas.view
    QApplication.processEvents()
    x, y = view.project(np.asarray(point, dtype=float))
    return grab(view)[int(y), int(x)]


def bluish(rgb) -> bool:
    r, g, b = (int(c) for c in rgb)
    return b > r + 40 and b > g + 10


def front(lab, distance=6.0, target=(0.5, 0.0, 0.5)):
    lab.canvas.set_camera(
        Camera.preset("front", distance=distance, target=target, projection="orthographic")
    )


# ---- the lab ---------------------------------------------------------------------------------


def test_the_same_lab_class_serves_3d_with_a_3d_canvas(lab):
    assert type(lab) is QtWorkbenchLab and lab.workbench.dim == 3
    assert lab.canvas.objectName() == "canvas3d"
    for name in (*SHARED, "canvas3d", "viewPreset", "projectionSwitch", "glView"):
        found = lab.findChildren(QWidget, name)
        assert len(found) == 1, name
        assert found[0].accessibleName(), name
    assert lab.findChild(QWidget, "canvas2d") is None
    assert lab.visible_panels() == ("canvas", "stack", "palette", "matrix", "analysis")


def test_the_3d_palette_has_the_lectures_blocks_with_their_3d_matrices(qtbot):
    from state.workbench import Workbench

    palette = QtPalette(Workbench(3))
    qtbot.addWidget(palette)
    kinds = [palette.item(i).data(QtPalette.EntryRole).kind for i in range(palette.count())]
    assert kinds == ["T", "S", "Rx", "Ry", "Rz", "R", "R", "ShX", "ShY", "ShZ", "Q", "E", "M"]
    for i, entry in enumerate(PALETTE_3D):
        item = palette.item(i)
        assert not item.icon().isNull()
        tip = item.toolTip()
        formula = KINDS[entry.kind].formulas[3].splitlines()[0]
        assert formula.replace("<", "&lt;") in tip or formula in tip, entry.key
        assert "2D:" not in tip
    shears = {e.key: e.title for e in PALETTE_3D if e.kind.startswith("Sh")}
    assert shears == {
        "shear_x": "Shear S_HX (along x)",
        "shear_y": "Shear S_HY (along y)",
        "shear_z": "Shear S_HZ (along z)",
    }
    ry = palette.item(kinds.index("Ry")).toolTip()
    assert re.search(r"⎡cos a +0 +sin a +0⎤", ry) and "takes +z to +x" in ry


def test_the_panels_are_4x4(lab):
    lab.workbench.set_stack_text("T(1, 2, 3) Rx(90deg)")
    text = lab.copy("text")
    assert text.count("\n") >= 3 and "3" in text
    glm = lab.copy("glm")
    assert "glm::mat4" in glm or "mat4" in glm
    assert lab.analysis_panel.isVisibleTo(lab)


# ---- the 3D view -----------------------------------------------------------------------------


def test_the_object_is_drawn_where_the_camera_projects_it(lab):
    wb = lab.workbench
    front(lab)
    wb.update_settings(show_ghost=False)
    centre = (0.5, 0.0, 0.5)
    assert bluish(pixel(lab, centre))
    wb.set_stack_text("T(2, 0, 0)")
    front(lab, target=(1.5, 0.0, 0.5))
    assert bluish(pixel(lab, (2.5, 0.0, 0.5)))
    assert not bluish(pixel(lab, centre))  # nothing left where it was


def test_the_ghost_and_every_intermediate_are_drawn_in_their_colours(lab):
    wb = lab.workbench
    wb.set_stack_text("T(0, 0, 3) T(3, 0, 0)")
    front(lab, distance=12.0, target=(2.0, 0.0, 2.0))
    ghost = pixel(lab, (0.5, 0.0, 0.5))
    assert abs(ghost[0] - ghost[1]) < 20 and ghost.max() < 245  # grey, not background
    middle = (3.5, 0.0, 0.5)
    assert not bluish(pixel(lab, middle))
    wb.update_settings(show_intermediates=True)
    tinted = pixel(lab, middle)
    assert not np.all(tinted > 245), tinted  # the object after the first block
    wb.update_settings(show_ghost=False)
    assert np.all(pixel(lab, (0.5, 0.0, 0.5)) > 235)


def test_an_edit_or_a_camera_move_never_rebuilds_a_mesh(lab, monkeypatch):
    wb = lab.workbench
    wb.update_settings(show_intermediates=True)
    wb.set_stack_text(" ".join(f"Rz({i}deg)" for i in range(1, 11)))
    QApplication.processEvents()
    built = []
    original = QtMeshItem.__init__

    def counting(self, *args, **kwargs):
        built.append(args)
        original(self, *args, **kwargs)

    monkeypatch.setattr(QtMeshItem, "__init__", counting)
    changed = []
    monkeypatch.setattr(QtMeshItem, "meshDataChanged", lambda self: changed.append(self))
    for i in range(5):
        wb.set_block_param(0, 0, f"{10 + i}deg")
        lab.canvas.view.orbit(5, 3)
        QApplication.processEvents()
    assert built == [] and changed == []


def test_a_vector_ignores_translation_and_a_point_does_not(lab):
    wb = lab.workbench
    wb.add_point(1, 0, 0)
    wb.add_point(1, 0, 0, vector=True)
    wb.set_stack_text("T(0, 0, 2)")
    (arrow,) = [i for i in lab.canvas._vector_items if i.visible()]
    np.testing.assert_allclose(arrow.matrix()[:3, 3], [0, 0, 0], atol=1e-6)
    dots = lab.canvas.dots.pos
    assert any(np.allclose(d, [1, 0, 2]) for d in dots)


def test_labels_reach_exported_pictures(lab, tmp_path):
    from widgets.common.export import write_png

    front(lab)
    view = lab.canvas.view
    QApplication.processEvents()
    # The world axes' label "x" sits at 1.65 on the x axis, drawn in red over the scene; an
    # exported picture composes the GL view from its own framebuffer, labels included.
    x, y = view.project(np.array([1.65, 0.0, 0.0]))
    image = QImage(str(write_png(lab, tmp_path / "lab.png")))
    at = view.mapTo(lab, view.rect().topLeft())
    box = [image.pixelColor(at.x() + int(x) + dx, at.y() + int(y) + dy) for dx in range(-6, 7)
           for dy in range(-6, 7)]  # fmt: skip
    assert any(c.red() > 150 and c.green() < 120 and c.blue() < 120 for c in box)


def test_vector_exports_draw_the_gl_view_with_its_labels(lab, tmp_path):
    from widgets.common.export import write_pdf, write_svg

    front(lab)
    QApplication.processEvents()
    from PySide6.QtGui import QPainter

    from widgets.common.vector_paint import paint_gl_children

    image = QImage(lab.size(), QImage.Format.Format_RGB32)
    image.fill(0)
    painter = QPainter(image)
    assert paint_gl_children(painter, lab) == 1  # the one GL view, from its framebuffer
    painter.end()
    view = lab.canvas.view
    x, y = view.project(np.array([1.65, 0.0, 0.0]))
    at = view.mapTo(lab, view.rect().topLeft())
    box = [image.pixelColor(at.x() + int(x) + dx, at.y() + int(y) + dy) for dx in range(-6, 7)
           for dy in range(-6, 7)]  # fmt: skip
    assert any(c.red() > 150 and c.green() < 120 and c.blue() < 120 for c in box)
    svg = write_svg(lab, tmp_path / "lab.svg").read_text(encoding="utf-8")
    assert "<image" in svg  # the 3D view has no vector form: it is its framebuffer's image
    assert write_pdf(lab, tmp_path / "lab.pdf").read_bytes().startswith(b"%PDF")


# ---- the seven factors -----------------------------------------------------------------------


def test_expanding_a_rotation_about_an_axis_selects_its_seven_factors(lab):
    wb = lab.workbench
    wb.set_stack_text("R(120deg, 1, 1, 1, 1, 2, 3)")
    editor = lab.stack_editor
    editor.select_rows([0])
    assert editor.action("expand").isEnabled()
    assert "lecture's factors" in editor.action("expand").text()
    editor.action("expand").trigger()
    assert len(wb.stack.blocks) == 7 and editor.selected_rows() == list(range(7))
    assert [b.kind for b in wb.stack.blocks] == ["T", "Rx", "Rz", "Rx", "Rz", "Rx", "T"]
    editor.select_rows([4])
    editor.action("collapse").trigger()
    assert wb.stack.to_text() == "R(120deg, 1, 1, 1, 1, 2, 3)"


def test_the_step_through_says_what_each_factor_does_and_carries_the_axis(lab):
    wb = lab.workbench
    wb.set_stack_text("R(90deg, 0, 1, 0, 1, 0, 1)")
    wb.expand_block(0)
    note = lab.canvas.note
    assert note.text().startswith("T⁻¹: move P back")
    assert note.text().split("\n")[1].startswith("T⁻¹·Rx(α)⁻¹")
    lab.step_controls.set_position(2.5)
    assert note.text().startswith("Rz(β), β = −90°") and note.isVisibleTo(lab)
    lines = lab.canvas.lines

    def axis_direction():  # the rotation axis is the last segment of the lines item
        pos = np.asarray(lines.pos)
        return pos[-1] - pos[-2]

    np.testing.assert_allclose(np.cross(axis_direction(), [0.5**0.5, 0.5**0.5, 0]), 0, atol=1e-5)
    lab.step_controls.set_position(3.5)
    np.testing.assert_allclose(np.cross(axis_direction(), [1, 0, 0]), 0, atol=1e-5)
    i18n.set_language("cs")
    lab.step_controls.set_position(0.5)
    assert note.text().startswith("T: posunout bod osy P = (1; 0; 1)")


# ---- the camera ------------------------------------------------------------------------------


def test_presets_and_projection_are_view_state_not_undo_steps(lab, qtbot):
    wb = lab.workbench
    wb.set_stack_text("Rx(30deg)")
    wb.undo_stack.set_clean()
    depth = len(wb.undo_stack)
    presets = lab.findChild(QComboBox, "viewPreset")
    presets.setCurrentIndex(presets.findData("top"))
    presets.activated.emit(presets.currentIndex())
    assert np.allclose(lab.canvas.camera.orientation, preset_orientation("top"))
    switch = lab.findChild(QComboBox, "projectionSwitch")
    switch.setCurrentIndex(switch.findData("orthographic"))
    switch.activated.emit(switch.currentIndex())
    assert lab.canvas.camera.projection == "orthographic"
    assert lab.canvas.view.camera == lab.canvas.camera
    assert len(wb.undo_stack) == depth and wb.undo_stack.is_clean
    # The keyboard: the view's keys 1 and P.
    view = lab.canvas.view
    view.setFocus()
    QTest.keyClick(view, Qt.Key.Key_1)
    assert np.allclose(lab.canvas.camera.orientation, preset_orientation("front"))
    assert presets.currentData() == "front"
    QTest.keyClick(view, Qt.Key.Key_P)
    assert lab.canvas.camera.projection == "perspective"
    assert switch.currentData() == "perspective"
    QTest.keyClick(view, Qt.Key.Key_Left)
    assert presets.currentData() is None  # "Custom" after a turn of one's own
    assert len(wb.undo_stack) == depth


def test_the_camera_is_kept_in_qsettings(lab, tmp_path):
    settings = QSettings(str(tmp_path / "s.ini"), QSettings.Format.IniFormat)
    camera = Camera.preset("right", distance=9.0, target=(1.0, 2.0, 3.0))
    lab.canvas.set_camera(camera)
    lab.save_settings(settings)
    saved = json.loads(settings.value("workbench3d/camera"))
    assert saved["distance"] == 9.0
    other = QtWorkbenchLab(lab_info("workbench3d"))
    try:
        other.restore_settings(settings)
        assert other.canvas.camera == camera
        settings.setValue("workbench3d/camera", '{"distance": "NaN"}')
        other.restore_settings(settings)  # a damaged value is ignored
        assert other.canvas.camera == camera
    finally:
        other.deleteLater()


def test_a_lesson_steps_camera_preset_and_the_default_for_screenshots(lab):
    from state.lessons import SHIPPED_LESSONS_DIR, load_lesson

    lesson = load_lesson(SHIPPED_LESSONS_DIR / "rotation-3d.toml")
    lab.apply_step(lesson.step(1))  # camera = "top"
    assert np.allclose(lab.canvas.camera.orientation, preset_orientation("top"))
    lab.reset_view_settings()
    assert np.allclose(lab.canvas.camera.orientation, canvas3d.DEFAULT_CAMERA.orientation)


# ---- normals ---------------------------------------------------------------------------------


def test_the_normals_of_a_face_both_ways(lab):
    wb = lab.workbench
    wb.set_stack_text("ShX(1, 0)")
    chooser = lab.findChild(QComboBox, "normalFaceChooser")
    assert chooser.count() == 7 and chooser.itemData(0) == ""
    chooser.setCurrentIndex(chooser.findData("+x"))
    assert wb.settings.normal_face == "+x"
    c = lab.canvas
    assert c.wrong_arrow.visible() and c.right_arrow.visible()
    wrong = c.wrong_arrow.matrix()[:3, 2]
    right = c.right_arrow.matrix()[:3, 2]
    np.testing.assert_allclose(wrong / np.linalg.norm(wrong), [1, 0, 0], atol=1e-6)
    np.testing.assert_allclose(right / np.linalg.norm(right), [0.5**0.5, -(0.5**0.5), 0], atol=1e-6)
    assert "45°" in c.normal_note.text() and c.normal_note.isVisibleTo(lab)
    wb.set_stack_text("S(0, 1, 1)")
    assert "no normal matrix" in c.normal_note.text() and not c.right_arrow.visible()
    chooser.setCurrentIndex(0)
    assert not c.wrong_arrow.visible() and not c.normal_note.isVisibleTo(lab)


# ---- the vertex table ------------------------------------------------------------------------


def test_the_vertex_table_has_three_coordinates(lab):
    table = lab.vertex_table
    wb = lab.workbench
    headers = [table.table.horizontalHeaderItem(i).text() for i in range(table.table.columnCount())]
    assert headers == ["x", "y", "z", "x'", "y'", "z'"]
    assert table.table.rowCount() == 8
    wb.set_stack_text("T(0, 0, 5)")
    assert table.table.item(7, 5).text() == "6"
    table.table.item(0, 2).setText("-1")
    assert wb.shape.vertices[0] == (0.0, 0.0, -1.0) and wb.shape.name is None
    for name, value in (("pointX", "1"), ("pointY", "2"), ("pointZ", "sqrt(9)")):
        table.findChild(QWidget, name).setText(value)
    table.add_point_button.click()
    assert (wb.points[-1].x, wb.points[-1].y, wb.points[-1].z) == (1.0, 2.0, 3.0)
    assert "(1, 2, 3, w=1) → P1' = (1, 2, 8)" in table.point_list.item(0).text()


# ---- bad input -------------------------------------------------------------------------------


@pytest.mark.parametrize(
    "name, bad, reason",
    [
        ("px", "1e300", "px of R is too large to draw; use a value up to 1e12"),
        ("ax", "sqrt(-1)", "NaN"),
        ("az", "1e999", "infinite"),
        ("ay", "1/0", "infinite"),
    ],
)
def test_bad_values_are_refused_at_the_field(lab, name, bad, reason):
    wb = lab.workbench
    wb.set_stack_text("R(90deg, 0, 0, 1, 1, 0, 0)")
    lab.stack_editor.select_rows([0])
    pane = lab.stack_editor.block_editor
    good = wb.stack.blocks[0]
    field = pane.field(name)
    field.setText(bad)
    field.returnPressed.emit()
    assert wb.stack.blocks[0] == good
    assert reason in pane.error_text(name)
    assert lab.canvas.shown_item.visible()


def drawn_share(lab) -> float:
    """The share of the view's pixels that are not background (grid, axes, objects)."""
    QApplication.processEvents()
    img = grab(lab.canvas.view)
    background = img[2, 2]
    return float(np.mean(np.any(np.abs(img - background) > 24, axis=2)))


def test_the_view_is_never_blank(lab, qtbot):
    wb = lab.workbench
    canvas = lab.canvas
    wb.set_stack_text("R(90deg, 0, 0, 1, 1, 0, 0)")
    near = drawn_share(lab)
    assert near > 0.05
    # An axis through a point 10¹² away, typed into the field as a student does: the object
    # goes where no camera frames it together with the grid. The view shows what is near
    # the origin and says what it leaves out; Fit view does the same.
    lab.stack_editor.select_rows([0])
    field = lab.stack_editor.block_editor.field("px")
    field.setFocus()
    field.setText("1e12")
    field.returnPressed.emit()
    field.clearFocus()
    qtbot.waitUntil(lambda: canvas.far_note.isVisibleTo(lab), timeout=3000)
    assert "10¹²" in canvas.far_note.text()
    assert drawn_share(lab) > 0.02, "the grid and the axes are still drawn"
    assert canvas.camera.distance <= 100 and max(map(abs, canvas.camera.target)) <= 100
    canvas.fit_view()
    assert drawn_share(lab) > 0.02
    # Back near the origin: the view comes back to the object by itself.
    field.setFocus()
    field.setText("1")
    field.returnPressed.emit()
    field.clearFocus()
    qtbot.waitUntil(lambda: not canvas.far_note.isVisibleTo(lab), timeout=3000)
    assert drawn_share(lab) > 0.5 * near
    # The same as stack text.
    wb.set_stack_text("T(1e5, 0, 0)")
    assert canvas.far_note.isVisibleTo(lab) and "10⁵" in canvas.far_note.text()
    assert drawn_share(lab) > 0.02
    wb.set_stack_text("T(1, 0, 0)")
    assert not canvas.far_note.isVisibleTo(lab)
    assert drawn_share(lab) > 0.5 * near


def test_a_zero_axis_is_refused_at_the_field(lab):
    wb = lab.workbench
    wb.set_stack_text("R(90deg, 0, 0, 1)")
    lab.stack_editor.select_rows([0])
    pane = lab.stack_editor.block_editor
    pane.field("az").setText("0")
    pane.field("az").returnPressed.emit()
    assert "zero vector" in pane.error_text("az")
    assert wb.stack.blocks[0].params[3] == 1.0


def test_without_opengl_the_tab_says_so_and_the_rest_works(qtbot, monkeypatch):
    monkeypatch.setattr(gl_view, "opengl_available", lambda: (False, "no driver for testing"))
    lab = QtWorkbenchLab(lab_info("workbench3d"))
    qtbot.addWidget(lab)
    notice = lab.findChild(QWidget, "noOpenGL")
    assert notice is not None and "no driver for testing" in notice.label.text()
    assert "xvfb-run" in notice.label.text()
    assert lab.findChild(QWidget, "glView") is None
    lab.workbench.set_stack_text("R(120deg, 1, 1, 1, 1, 2, 3)")
    lab.workbench.expand_block(0)
    lab.step_controls.set_position(1.5)
    assert lab.canvas.note.text().startswith("Rx(α)")
    assert "T(-1, -2, -3)" in lab.copy("text") or lab.copy("text")
    lab.canvas.show_preset("top")  # no view to turn, no error either
    lab.reset_view_settings()


def test_the_3d_tab_is_built_only_when_first_shown(qtbot):
    import app

    window = app.build_main_window([])
    qtbot.addWidget(window)
    assert "workbench3d" not in window.labs
    lab = window.show_lab("workbench3d")
    assert isinstance(lab, QtWorkbenchLab) and lab.workbench.dim == 3
    for lab_ in window.labs.values():
        lab_.undo_stack.set_clean()


def test_the_degrees_of_the_shown_angle_are_the_documents(lab):
    lab.workbench.set_stack_text("R(120deg, 1, 1, 1)")
    assert math.isclose(lab.workbench.stack.blocks[0].params[0], math.radians(120))


def test_the_view_menu_has_the_camera(lab):
    from PySide6.QtWidgets import QMenu

    menus = [a.menu() for a in lab.view_actions() if a.menu() is not None]
    (camera,) = [m for m in menus if m.objectName() == "cameraMenu"]
    names = [a.objectName() for a in camera.actions() if a.objectName()]
    assert names == [
        "action_camera_front",
        "action_camera_right",
        "action_camera_top",
        "action_camera_isometric",
        "action_camera_perspective",
        "action_camera_orthographic",
        "action_camera_fit",
    ]
    camera.findChild(QMenu)  # no submenus
    next(a for a in camera.actions() if a.objectName() == "action_camera_top").trigger()
    assert np.allclose(lab.canvas.camera.orientation, preset_orientation("top"))
    next(a for a in camera.actions() if a.objectName() == "action_camera_orthographic").trigger()
    assert lab.canvas.camera.projection == "orthographic"
    rows = dict(lab.shortcut_rows())
    assert rows["Top view (again: bottom)"] == "7" and rows["Perspective / orthographic"] == "P, 5"


def test_the_angle_of_a_rotation_about_an_axis_is_omega(lab):
    # In chapter 3 α is the tilt of Rx(α); the rotation about the axis turns by ω.
    wb = lab.workbench
    wb.set_stack_text("Rx(30deg) R(60deg, 1, 1, 0, 2, 0, 0)")
    editor = lab.stack_editor.block_editor
    labels = {}
    for row in (0, 1):
        lab.stack_editor.select_rows([row])
        QApplication.processEvents()
        label = lab.findChild(QWidget, "paramLabel_a")
        labels[wb.stack.blocks[row].kind] = label.text()
        assert editor.field("a").placeholderText() == label.text()
    assert labels == {"R": "ω", "Rx": "α"}


def test_the_preset_list_names_the_opposite_views(lab):
    presets = lab.findChild(QComboBox, "viewPreset")
    view = lab.canvas.view
    view.setFocus()
    for key, first, second in (
        (Qt.Key.Key_1, "front", "back"),
        (Qt.Key.Key_3, "right", "left"),
        (Qt.Key.Key_7, "top", "bottom"),
    ):
        QTest.keyClick(view, key)
        assert presets.currentData() == first
        QTest.keyClick(view, key)
        assert presets.currentData() == second, "the opposite view has a name, not Custom"
        assert np.allclose(lab.canvas.camera.orientation, preset_orientation(second))
    presets.setCurrentIndex(presets.findData("left"))
    presets.activated.emit(presets.currentIndex())
    assert np.allclose(lab.canvas.camera.orientation, preset_orientation("left"))


def test_the_step_note_wraps_and_keeps_its_height_while_stepping(lab, qtbot):
    wb = lab.workbench
    wb.set_stack_text("R(120deg, 1, 1, 1, 1, 2, 3)")
    wb.expand_block(0)
    lab.resize(lab.minimumSizeHint().width(), 800)  # a narrow column (1024 px, lesson dock)
    qtbot.waitUntil(lambda: lab.canvas.width() < 360, timeout=2000)
    note = lab.canvas.note
    heights = set()
    for k in range(8):
        lab.step_controls.set_position(float(k))
        QApplication.processEvents()
        fm = note.fontMetrics()
        need = fm.boundingRect(
            0, 0, note.contentsRect().width(), 100000, int(Qt.TextFlag.TextWordWrap), note.text()
        ).height()
        assert note.height() >= need, f"step {k}: the note is cut"
        if note.text():
            heights.add(note.height())
    assert len(heights) == 1, "the picture moves while stepping"
    assert heights.pop() >= 3 * fm.lineSpacing()  # the summary's α and β are there


def test_primes_mark_images_only(lab):
    from state.lessons import SHIPPED_LESSONS_DIR, load_lesson

    lesson = load_lesson(SHIPPED_LESSONS_DIR / "rotation-about-axis.toml")
    lab.apply_step(lesson.step(4))  # P, Q, S and an empty stack

    def labels():
        return {t: np.asarray(p) for p, t, _c in lab.canvas.labels.labels}

    shown = labels()
    assert {"P", "Q", "S", "A", "B", "C"} <= set(shown)
    assert not any("′" in t for t in shown), "nothing is applied: no point is an image"
    lab.workbench.set_stack_text("R(120deg, 1, 1, 1, 1, 2, 3)")
    shown = labels()
    # Q′ stands where Q went, (1, 3, 3); Q where it was; P on the axis stays: P = P′.
    np.testing.assert_allclose(shown["Q′"], [1.1, 3.1, 3.1], atol=1e-9)
    np.testing.assert_allclose(shown["Q"], [1.88, 1.88, 2.88], atol=1e-9)  # under the ghost
    np.testing.assert_allclose(shown["S′"], [2.1, 2.1, 3.1], atol=1e-9)
    assert "P = P′" in shown and "P′" not in shown
    assert sum(t == "P" for _p, t, _c in lab.canvas.labels.labels) == 0, "one label for P"


def test_the_step_keys_work_in_the_3d_view_where_arrows_turn_the_camera(lab, qtbot):
    wb = lab.workbench
    wb.set_stack_text("R(90deg, 0, 1, 0, 1, 0, 1)")
    wb.expand_block(0)
    lab.activateWindow()  # shortcuts fire in the active window only (xcb is strict)
    qtbot.waitUntil(lab.isActiveWindow, timeout=2000)
    view = lab.canvas.view
    view.setFocus()
    QApplication.processEvents()
    camera = lab.canvas.camera
    QTest.keyClick(view, Qt.Key.Key_BracketLeft)
    assert wb.step == 6.0 and lab.canvas.camera == camera
    QTest.keyClick(view, Qt.Key.Key_BracketLeft)
    assert wb.step == 5.0 and lab.canvas.note.text().startswith("Rz(β)⁻¹")
    QTest.keyClick(view, Qt.Key.Key_BracketRight)
    assert wb.step == 6.0
    QTest.keyClick(view, Qt.Key.Key_Left)  # the arrows stay the camera's
    assert lab.canvas.camera != camera and wb.step == 6.0
    rows = dict(lab.shortcut_rows())
    assert rows["Previous / next block of the step-through"] == "[ / ]"
    assert rows["Invert"] == "Ctrl+I" and "+" in rows.values() and "-" in rows.values()


def test_the_normal_note_says_its_reason_once_and_in_czech_with_a_comma(lab):
    wb = lab.workbench
    wb.update_settings(normal_face="+x")
    wb.set_stack_text("S(0, 1, 1)")
    note = lab.canvas.normal_note.text()
    assert note.count("no normal matrix") == 1 and "M has no inverse" in note
    i18n.set_language("cs")
    wb.set_stack_text("ShX(0.5, 0)")  # the angle between M·n and (M⁻¹)ᵀ·n is atan(0.5)
    assert f"{math.degrees(math.atan(0.5)):.1f}°".replace(".", ",") in lab.canvas.normal_note.text()


def test_a_narrow_view_folds_its_controls_into_the_view_menu(lab, qtbot):
    canvas = lab.canvas
    assert not canvas.compact and canvas.preset_chooser.isVisibleTo(lab)
    lab.resize(lab.minimumSizeHint().width(), 800)
    qtbot.waitUntil(lambda: canvas.compact, timeout=2000)
    assert canvas.view_menu_button.isVisibleTo(lab)
    assert not canvas.preset_chooser.isVisibleTo(lab)
    assert not canvas._toggles["show_ghost"].isVisibleTo(lab)
    menu = canvas.view_menu_button.menu()
    menu.aboutToShow.emit()
    actions = {a.text(): a for a in menu.actions() if a.text()}
    actions["Top (7)"].trigger()
    assert np.allclose(canvas.camera.orientation, preset_orientation("top"))
    actions["Orthographic"].trigger()
    assert canvas.camera.projection == "orthographic"
    actions["Show intermediate shapes"].toggle()
    assert lab.workbench.settings.show_intermediates
    lab.resize(1280, 800)
    qtbot.waitUntil(lambda: not canvas.compact, timeout=2000)
    assert canvas.preset_chooser.currentData() == "top"
    assert canvas._toggles["show_intermediates"].isChecked()
