"""Step-through: the scrubber and keys apply the first k blocks, Play animates to the end and
stops, the reading switch changes what is read first and which frames the canvas draws."""

from __future__ import annotations

import numpy as np
import pytest
from PySide6.QtCore import QEvent, QObject, QPoint, QRect, Qt
from PySide6.QtGui import QImage
from PySide6.QtTest import QTest
from PySide6.QtWidgets import QApplication, QSizePolicy, QVBoxLayout, QWidget

from state.workbench import Workbench
from transforms import homogeneous
from widgets.common.step_controls import READING_TEXTS, QtStepControls
from widgets.workbench.canvas2d import QtCanvas2D

ROTATE_ABOUT_P = "T(3,2) R(90deg) T(-3,-2)"  # applied: T(-3,-2), then R(90°), then T(3,2)


@pytest.fixture
def workbench():
    wb = Workbench()
    wb.set_stack_text(ROTATE_ABOUT_P)
    return wb


@pytest.fixture
def pair(qtbot, workbench):
    box = QWidget()
    qtbot.addWidget(box)
    layout = QVBoxLayout(box)
    canvas = QtCanvas2D(workbench)
    controls = QtStepControls(workbench)
    layout.addWidget(canvas, 1)
    layout.addWidget(controls)
    box.resize(700, 640)
    box.show()
    qtbot.waitExposed(box)
    yield canvas, controls
    del box  # kept alive until here: qtbot holds only a weak reference


def test_object_names_and_accessible_names(pair):
    _, controls = pair
    for name in ("stepSlider", "playButton", "speedBox", "readingSwitch"):
        widget = controls.findChild(QWidget, name)
        assert widget is not None, name
        assert widget.accessibleName()


def test_slider_k_shows_the_first_k_blocks(pair, workbench):
    canvas, controls = pair
    slider = controls.slider
    assert (slider.minimum(), slider.maximum(), slider.value()) == (0, 3, 3)
    verts = workbench.shape.array()
    for k in range(4):
        slider.setValue(k)
        assert workbench.step == (None if k == 3 else k)
        prefix = workbench.prefix_matrices()[k]
        np.testing.assert_allclose(
            canvas.shape_layer.polygons[0], homogeneous.transform_points(prefix, verts)
        )
    slider.setValue(1)
    # After T(-3, -2) alone the triangle sits at A(-1, 0) B(1, 0) C(-1, 1).
    np.testing.assert_allclose(canvas.shape_layer.polygons[0], [(-1, 0), (1, 0), (-1, 1)])
    canvas.fit_view()
    img = canvas.plot.grab().toImage().convertToFormat(QImage.Format.Format_RGB32)
    bgra = np.frombuffer(img.constBits(), np.uint8, img.sizeInBytes()).reshape(
        img.height(), img.bytesPerLine() // 4, 4
    )[:, : img.width()]
    fill, bg = canvas.shape_fill_color(), canvas._bg
    a = fill.alphaF()
    want = [c1 * a + c0 * (1 - a) for c1, c0 in zip(fill.getRgb()[2::-1], bg.getRgb()[2::-1])]
    ys, xs = np.nonzero(np.abs(bgra[:, :, :3].astype(float) - want).max(axis=2) <= 10)
    target = canvas.data_to_pixel(-1 / 3, 1 / 3)  # the centroid of that triangle
    assert abs(xs.mean() + 0.5 - target.x()) <= 2 and abs(ys.mean() + 0.5 - target.y()) <= 2
    assert controls.label.text() == "after block 1 of 3: T(-3, -2)"
    slider.setValue(0)
    assert "identity" in controls.label.text()


def test_keys_step_through(qtbot, pair, workbench):
    _, controls = pair
    slider = controls.slider
    slider.setFocus()
    QTest.keyClick(slider, Qt.Key.Key_Left)
    assert workbench.step == 2
    QTest.keyClick(slider, Qt.Key.Key_Home)
    assert workbench.step == 0
    QTest.keyClick(slider, Qt.Key.Key_Right)
    assert workbench.step == 1
    QTest.keyClick(slider, Qt.Key.Key_End)
    assert workbench.step is None
    controls.window().activateWindow()
    qtbot.waitUntil(lambda: controls.window().isActiveWindow(), timeout=2000)
    QTest.keyClick(slider, Qt.Key.Key_BracketLeft)
    assert workbench.step == 2
    QTest.keyClick(slider, Qt.Key.Key_BracketLeft)
    QTest.keyClick(slider, Qt.Key.Key_BracketRight)
    assert workbench.step == 2
    # From a fractional position the keys land on the neighbouring whole steps.
    workbench.set_step(1.4)
    controls.step_back()
    assert workbench.step == 1
    workbench.set_step(1.4)
    controls.step_forward()
    assert workbench.step == 2


def test_play_animates_every_block_and_stops_at_the_end(qtbot, pair, workbench):
    canvas, controls = pair
    controls.speed_box.setValue(0.1)
    assert workbench.settings.seconds_per_block == pytest.approx(0.1)
    seen = []
    workbench.step_changed.connect(lambda: seen.append(workbench.step))
    controls.play_button.click()  # at the end, Play starts again from the beginning
    assert controls.playing
    assert controls.play_button.text() == "Pause"
    qtbot.waitUntil(lambda: not controls.playing, timeout=5000)
    assert workbench.step is None
    assert controls.slider.value() == 3
    assert controls.label.text() == "after block 3 of 3: T(3, 2)"
    assert controls.play_button.text() == "Play"
    fractions = [s for s in seen if s is not None and s != int(s)]
    assert fractions, "Play should pass through fractional positions (interpolated blocks)"
    assert seen == sorted(seen, key=lambda s: 3.0 if s is None else s)
    np.testing.assert_allclose(canvas.shape_layer.polygons[0], [(3, 1), (3, 3), (2, 1)])


def test_play_shows_a_block_halfway(pair, workbench):
    canvas, controls = pair
    workbench.set_step(1.5)  # halfway through R(90°): turned by 45° about the origin
    assert "block 2 of 3: R(90°) — 50 %" == controls.label.text()
    expected = homogeneous.transform_points(workbench.matrix_at(1.5), workbench.shape.array())
    np.testing.assert_allclose(canvas.shape_layer.polygons[0], expected)
    r45 = workbench.stack.blocks[1].interpolated(0.5).matrix
    np.testing.assert_allclose(workbench.matrix_at(1.5), r45 @ workbench.prefix_matrices()[1])


def test_pause_keeps_the_position(qtbot, pair, workbench):
    _, controls = pair
    controls.speed_box.setValue(5.0)
    workbench.set_step(0)
    controls.toggle_play()
    qtbot.waitUntil(lambda: workbench.step is not None and workbench.step > 0.01, timeout=3000)
    controls.toggle_play()
    assert not controls.playing
    paused_at = workbench.step
    qtbot.wait(50)
    assert workbench.step == paused_at and 0 < paused_at < 1
    assert "block 1 of 3" in controls.label.text()


def test_scrubbing_pauses_play(qtbot, pair, workbench):
    _, controls = pair
    controls.speed_box.setValue(5.0)
    workbench.set_step(0)
    controls.play()
    controls.slider.setValue(2)
    assert not controls.playing and workbench.step == 2


def test_reading_switch_changes_order_and_drawn_frames(pair, workbench):
    canvas, controls = pair
    switch = controls.reading_switch
    assert switch.currentText() == READING_TEXTS["fixed"]
    controls.slider.setValue(1)
    fixed_arrows = list(canvas.frame_layer.arrows)
    assert len(fixed_arrows) == 2  # the moved frame only
    assert fixed_arrows[0][:2] == pytest.approx((-3, -2))  # T(-3, -2) applied first

    switch.setCurrentIndex(switch.findData("moving"))
    assert workbench.settings.reading == "moving"
    assert controls.label.text() == "after block 1 of 3: T(3, 2)"  # read left to right
    moving_arrows = canvas.frame_layer.arrows
    # The world frame, then the frame after T(3, 2): origin at (3, 2), axes unturned.
    assert len(moving_arrows) == 4
    assert moving_arrows[0][:4] == pytest.approx((0, 0, 1, 0))
    assert moving_arrows[2][:4] == pytest.approx((3, 2, 4, 2))
    controls.slider.setValue(2)
    # ... then R(90°) turns the axes about their own origin: x' points up.
    assert canvas.frame_layer.arrows[-2][:4] == pytest.approx((3, 2, 3, 3))
    controls.slider.setValue(3)
    assert len(canvas.frame_layer.arrows) == 8  # I, T, T·R, T·R·T⁻¹
    # Both readings end with the same M and the same shape.
    np.testing.assert_allclose(canvas.shape_layer.polygons[0], [(3, 1), (3, 3), (2, 1)])

    workbench.update_settings(reading="fixed")
    assert switch.currentData() == "fixed"


def test_empty_stack(qtbot, workbench):
    workbench.set_stack_text("")
    controls = QtStepControls(workbench)
    qtbot.addWidget(controls)
    assert not controls.play_button.isEnabled()
    assert "no blocks" in controls.label.text()
    controls.play()
    assert not controls.playing
    workbench.set_stack_text("R(30deg)")
    assert controls.play_button.isEnabled() and controls.slider.maximum() == 1


def test_new_blocks_show_when_at_the_end(pair, workbench):
    _, controls = pair
    workbench.add_block(workbench.stack.blocks[1])
    assert workbench.step is None and controls.slider.maximum() == 4
    assert controls.slider.value() == 4


# ---- the step label: never in the way, never a relayout --------------------------------------


class _LayoutRequests(QObject):
    def __init__(self) -> None:
        super().__init__()
        self.count = 0

    def eventFilter(self, obj, event) -> bool:
        # Widgets only: the plot's own QGraphicsLayout may redo its axes when Play widens
        # the view, which is the canvas's business and stays inside the scene.
        if event.type() == QEvent.Type.LayoutRequest and isinstance(obj, QWidget):
            self.count += 1
        return False


def test_scrubbing_and_play_do_not_relayout_the_window(qtbot, pair, workbench):
    _, controls = pair
    app = QApplication.instance()
    qtbot.wait(20)  # the first layout of the window is done
    counter = _LayoutRequests()
    app.installEventFilter(counter)
    try:
        height = controls.label.height()
        for i in range(1, 30):
            workbench.set_step(i / 10)  # texts of every length: "block 2 of 3: R(90°) — 70 %"
            app.processEvents()
        controls.slider.setValue(0)
        app.processEvents()
        controls.slider.setValue(3)
        app.processEvents()
    finally:
        app.removeEventFilter(counter)
    assert counter.count == 0
    assert controls.label.height() == height
    assert controls.label.sizePolicy().horizontalPolicy() == QSizePolicy.Policy.Ignored


def _global_rect(widget: QWidget) -> QRect:
    return QRect(widget.mapTo(widget.window(), QPoint(0, 0)), widget.size())


@pytest.mark.parametrize("width", [1000, 1280, 1600, 1920])
def test_step_text_never_runs_into_the_reading_switch(qtbot, width):
    from widgets.workbench.lab import QtWorkbenchLab

    lab = QtWorkbenchLab()
    qtbot.addWidget(lab)
    lab.workbench.set_stack_text("T(3, 2) R(90deg, 3, 2) Sh(0.5, 0.25) T(-3, -2)")
    lab.resize(width, 860)
    lab.show()
    qtbot.waitExposed(lab)
    controls = lab.step_controls
    for step in (None, 2.5, 0):
        lab.workbench.set_step(step)
        qtbot.wait(5)
        label = _global_rect(controls.label)
        shown = controls.label.displayed_text()
        text_width = controls.label.fontMetrics().horizontalAdvance(shown)
        assert text_width <= controls.label.contentsRect().width()
        for other in (controls.reading_label, controls.reading_switch, controls.slider):
            assert not label.intersects(_global_rect(other)), (width, other.objectName())
        # The whole text fits at these widths; text() is always the full text.
        assert shown == controls.label.text() == controls.step_text()
    assert _global_rect(controls.reading_switch).right() <= _global_rect(controls).right()


def test_a_narrow_step_label_elides_and_keeps_the_full_text(qtbot, workbench):
    controls = QtStepControls(workbench)
    qtbot.addWidget(controls)
    controls.resize(180, 90)  # as narrow as it goes
    controls.show()
    qtbot.waitExposed(controls)
    workbench.set_stack_text("T(3, 2) M(1, 0.5, 3, 0.25, 1, 2)")
    workbench.set_step(0.5)
    full = "block 1 of 2: M(1, ½, 3, ¼, 1, 2) — 50 %"  # the exact forms of the matrix panel
    assert controls.label.text() == full and controls.label.toolTip() == full
    shown = controls.label.displayed_text()
    assert shown.endswith("…") and len(shown) < len(full)
    assert controls.label.fontMetrics().horizontalAdvance(shown) <= controls.label.width()
    # Narrow as it is, the switch does not hold the controls open wider than they are.
    assert controls.minimumSizeHint().width() <= 260
    controls.resize(800, 90)
    qtbot.wait(5)
    assert controls.label.displayed_text() == full
