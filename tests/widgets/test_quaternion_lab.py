"""The quaternion lab as a student meets it: real mouse drags on the arcball (a closed loop
brings the arcball back, not the naive trackball), the overlay and the objects in pixels, the
calculator's fields with column-precise errors, the interpolation, complex numbers, the
operation counts, files, the command line and the main window.

GL tests skip only on the offscreen platform (no OpenGL there); under Xvfb + Mesa they run.
"""

from __future__ import annotations

import math

import numpy as np
import pytest
from PySide6.QtCore import QPoint, Qt
from PySide6.QtGui import QGuiApplication, QImage
from PySide6.QtTest import QTest
from PySide6.QtWidgets import QApplication

import app
from state import files, i18n
from state.labs import lab_info
from state.quaternion.document import QuaternionContent, QuaternionDocument
from transforms import quaternion as Q
from transforms.opcount import operation_table


def needs_gl():
    if QGuiApplication.platformName() == "offscreen":
        pytest.skip("the offscreen platform has no OpenGL")


@pytest.fixture
def lab(qtbot):
    needs_gl()
    info = lab_info("quaternion")
    lab = info.widget_class()(info)
    qtbot.addWidget(lab)
    lab.resize(1024, 680)
    lab.show()
    qtbot.waitExposed(lab)
    yield lab
    lab.close()
    QApplication.processEvents()


def grab(view) -> np.ndarray:
    image = view.grabFramebuffer().convertToFormat(QImage.Format.Format_RGB32)
    h, w = image.height(), image.width()
    buf = np.frombuffer(image.constBits(), dtype=np.uint8, count=image.sizeInBytes())
    return buf.reshape(h, image.bytesPerLine() // 4, 4)[:, :w, [2, 1, 0]].astype(int)


def reddish(img):  # the airplane's port (left) wing tip is red
    return (img[..., 0] > 150) & (img[..., 1] < 60) & (img[..., 2] < 60)


def centroid(mask):
    ys, xs = np.nonzero(mask)
    assert len(xs) > 20, "hardly any pixels of that colour"
    return np.array([xs.mean(), ys.mean()])


def drag(view, points, mods=Qt.KeyboardModifier.NoModifier):
    QTest.mousePress(view, Qt.MouseButton.LeftButton, mods, QPoint(*points[0]))
    for p in points[1:]:
        QTest.mouseMove(view, QPoint(*p))
    QTest.mouseRelease(view, Qt.MouseButton.LeftButton, mods, QPoint(*points[-1]))


def angle_deg(q0, q1) -> float:
    return math.degrees(Q.to_axis_angle(Q.qmul(q1, Q.conjugate(q0)))[1])


# ---- the arcball ----------------------------------------------------------------------------


def test_the_arcball_view_shows_the_object_inside_the_circle(lab, qtbot):
    view = lab.arcball_view
    img = grab(view)
    h, w = img.shape[:2]
    r = min(w, h) / 2
    # The circle: dark pixels on its rim, left and right of the centre, on the background.
    for x in (int(w / 2 - r + 2), int(w / 2 + r - 2)):
        column = img[int(h / 2) - 3 : int(h / 2) + 4, x - 2 : x + 3]
        assert (column.sum(axis=2) < 600).any(), x
    # The red port wing tip is up (+y) at the start: the airplane seen from above.
    tip = centroid(reddish(img))
    assert tip[1] < h / 2 - 0.3 * r and abs(tip[0] - w / 2) < 0.3 * r


def test_a_real_drag_turns_the_object_by_twice_the_arc(lab, qtbot):
    view = lab.arcball_view
    doc = lab.document
    w, h = view.width(), view.height()
    cx, cy, r = w // 2, h // 2, min(w, h) / 2
    before = centroid(reddish(grab(view)))
    # From the centre towards the bottom: the near side comes down, about +x.
    end = (cx, int(cy + 0.5 * r))
    drag(view, [(cx, cy), (cx, cy + 10), (cx, cy + 40), end])
    theta = math.asin((end[1] - cy) / r)  # the arc from (0, 0, 1) to the point
    axis, angle = Q.to_axis_angle(doc.orientation)
    assert math.isclose(angle, 2 * theta, rel_tol=1e-3)
    np.testing.assert_allclose(axis, [1, 0, 0], atol=1e-3)
    assert doc.undo_stack.undo_label == "Drag arcball" and len(doc.undo_stack) == 1
    after = centroid(reddish(grab(view)))
    # Turning about +x by 60° moves the tip (at +y) towards the viewer, down the screen.
    assert after[1] > before[1] + 0.2 * r
    doc.undo_stack.undo()
    np.testing.assert_array_equal(doc.orientation, [1, 0, 0, 0])


def test_a_closed_mouse_loop_brings_the_arcball_back_and_not_the_trackball(lab, qtbot):
    view = lab.arcball_view
    lab.compare_box.setChecked(True)
    assert lab.trackball_view.isVisible()
    w, h = view.width(), view.height()
    cx, cy, r = w // 2, h // 2, min(w, h) / 2
    loop = [
        (int(cx + 0.45 * r * math.cos(a)), int(cy + 0.45 * r * math.sin(a)))
        for a in np.linspace(0, 2 * math.pi, 60)
    ]
    loop[-1] = loop[0]
    before = grab(lab.trackball_view)
    drag(view, loop)
    np.testing.assert_allclose(lab.document.orientation, [1, 0, 0, 0], atol=1e-12)
    assert len(lab.undo_stack) == 0  # a drag that ends where it began is no step
    turned = angle_deg(lab.document.orientation, lab.session.trackball)
    assert turned > 10
    assert "away from the arcball" in lab.readout.text()
    after = grab(lab.trackball_view)
    assert np.abs(after - before).sum() > 1000  # the trackball's airplane really turned
    lab.reset_trackball_button.click()
    assert lab.session.trackball_difference() == 0


def test_a_drag_in_comparison_mode_never_grows_the_window(qtbot):
    # QA: 1024×680, comparison on, a small closed loop: mid-drag the readout's labels asked
    # for more height, the window grew to 1385×811, the view grew under the mouse and the
    # loop ended 2° off. Nothing in the lab may grow its window; a drag keeps its geometry.
    needs_gl()
    win = app.build_main_window(["--lab", "quaternion"])
    qtbot.addWidget(win)
    win.resize(1024, 680)
    win.show()
    qtbot.waitExposed(win)
    lab = win.current_lab
    lab.compare_box.setChecked(True)
    qtbot.wait(50)
    size, view = win.size(), lab.arcball_view
    view_size = view.size()
    w, h = view.width(), view.height()
    cx, cy, r = w // 2, h // 2, min(w, h) / 2
    loop = [
        (int(cx + 0.3 * r * math.cos(a)), int(cy + 0.3 * r * math.sin(a)))
        for a in np.linspace(0, 2 * math.pi, 40)
    ]
    loop[-1] = loop[0]
    QTest.mousePress(
        view, Qt.MouseButton.LeftButton, Qt.KeyboardModifier.NoModifier, QPoint(*loop[0])
    )
    for p in loop[1:]:
        QTest.mouseMove(view, QPoint(*p))
        qtbot.wait(15)  # the readout refreshes at most ten times a second: let it
        assert win.size() == size and view.size() == view_size
    QTest.mouseRelease(
        view, Qt.MouseButton.LeftButton, Qt.KeyboardModifier.NoModifier, QPoint(*loop[-1])
    )
    qtbot.wait(50)
    assert win.size() == size and view.size() == view_size
    np.testing.assert_allclose(lab.document.orientation, [1, 0, 0, 0], atol=1e-12)
    # The readout's whole text is still there, in a scroll area of its own.
    assert "away from the arcball" in lab.readout.text()
    assert lab.readout.minimumSizeHint().height() < 200
    for other in win.labs.values():
        other.undo_stack.set_clean()


def test_a_resize_during_a_drag_ends_the_drag_where_it_got_to(lab, qtbot):
    # QA: resized mid-drag, the drag kept its sphere while its dots and arc were drawn on the
    # new circle, ~160 px from the cursor. The drag ends on the resize instead.
    view, doc = lab.arcball_view, lab.document
    w, h = view.width(), view.height()
    cx, cy = w // 2, h // 2
    QTest.mousePress(
        view, Qt.MouseButton.LeftButton, Qt.KeyboardModifier.NoModifier, QPoint(cx, cy)
    )
    QTest.mouseMove(view, QPoint(cx + 30, cy))
    QTest.mouseMove(view, QPoint(cx + 60, cy))
    assert lab.session.dragging
    reached = doc.orientation
    lab.resize(1200, 760)
    qtbot.waitUntil(lambda: view.width() != w or view.height() != h)
    qtbot.wait(30)
    assert not lab.session.dragging and lab.session.drag is None
    assert tuple(lab.session.size) == (view.width(), view.height())
    np.testing.assert_array_equal(doc.orientation, reached)
    assert len(doc.undo_stack) == 1
    # The button is still down: moving on turns nothing, releasing adds nothing.
    QTest.mouseMove(view, QPoint(cx + 90, cy + 20))
    QTest.mouseRelease(
        view, Qt.MouseButton.LeftButton, Qt.KeyboardModifier.NoModifier, QPoint(cx + 90, cy + 20)
    )
    np.testing.assert_array_equal(doc.orientation, reached)
    assert len(doc.undo_stack) == 1
    assert "Drag in the circle" in lab.readout.text()


def test_a_shift_drag_turns_about_one_axis_and_shows_its_circle(lab, qtbot):
    view = lab.arcball_view
    w, h = view.width(), view.height()
    cx, cy, r = w // 2, h // 2, min(w, h) / 2
    shift = Qt.KeyboardModifier.ShiftModifier
    QTest.mousePress(view, Qt.MouseButton.LeftButton, shift, QPoint(cx + 3, int(cy - 0.8 * r)))
    QTest.mouseMove(view, QPoint(cx - 20, cy))
    assert lab.session.drag.axis_index == 0
    during = grab(view)
    QTest.mouseRelease(view, Qt.MouseButton.LeftButton, shift, QPoint(cx - 20, cy))
    axis, angle = Q.to_axis_angle(lab.document.orientation)
    np.testing.assert_allclose(np.abs(axis), [1, 0, 0], atol=1e-9)
    # The x axis's circle is drawn in the x colour (red) down the middle while dragging,
    # under the drag's arc (orange).
    strip = during[int(cy - 0.95 * r) : int(cy + 0.95 * r), cx - 4 : cx + 5]
    red = (strip[..., 0] > 180) & (strip[..., 1] < 80) & (strip[..., 2] < 80)
    orange = (strip[..., 0] > 230) & (abs(strip[..., 1] - 127) < 30) & (strip[..., 2] < 60)
    assert red.sum() > 10 and orange.sum() > 10


def test_the_arcball_shows_a_focus_frame_and_drops_the_circles_when_left(lab, qtbot):
    # QA: no focus frame when tabbed into; after Shift+Tab the constraint circles stayed
    # until the mouse moved.
    from PySide6.QtGui import QPalette

    view = lab.arcball_view
    lab.activateWindow()
    qtbot.waitUntil(lab.isActiveWindow)
    lab.compare_box.setFocus()
    qtbot.wait(30)
    plain = grab(view)
    view.setFocus(Qt.FocusReason.TabFocusReason)
    qtbot.waitUntil(view.hasFocus)
    qtbot.wait(30)
    framed = grab(view)
    h, w = framed.shape[:2]
    hl = view.palette().color(QPalette.ColorRole.Highlight)
    want = np.array([hl.red(), hl.green(), hl.blue()])
    for y, x in ((h // 2, 1), (1, w // 2), (h // 2, w - 2), (h - 2, w // 2)):
        assert np.abs(framed[y, x] - want).max() < 40, (y, x, framed[y, x], want)
        assert np.abs(plain[y, x] - want).max() >= 40
    # Shift held over the view draws the three constraint circles...
    QTest.keyPress(view, Qt.Key.Key_Shift, Qt.KeyboardModifier.ShiftModifier)
    qtbot.wait(30)
    circles = grab(view)
    assert np.abs(circles - framed).sum() > 1000
    # ...and Shift+Tab takes the focus away with Shift still down: the circles go with it.
    lab.compare_box.setFocus(Qt.FocusReason.BacktabFocusReason)
    qtbot.waitUntil(lambda: not view.hasFocus())
    qtbot.wait(30)
    after = grab(view)
    assert np.abs(after - plain).max(axis=2).mean() < 1.0
    QTest.keyRelease(lab.compare_box, Qt.Key.Key_Shift)
    # A click focuses it without the frame: the mouse is already there.
    view.setFocus(Qt.FocusReason.MouseFocusReason)
    qtbot.wait(30)
    assert np.abs(grab(view) - plain).max(axis=2).mean() < 1.0


def test_keys_turn_by_15_degrees_home_resets_escape_cancels(lab, qtbot):
    view = lab.arcball_view
    view.setFocus()
    for _ in range(6):
        QTest.keyClick(view, Qt.Key.Key_Left, Qt.KeyboardModifier.ShiftModifier)
    np.testing.assert_allclose(
        lab.document.orientation, Q.from_axis_angle((0, 0, 1), math.pi / 2), atol=1e-12
    )
    for _ in range(6):
        QTest.keyClick(view, Qt.Key.Key_Down)
    np.testing.assert_allclose(lab.document.orientation, [0.5, 0.5, -0.5, 0.5], atol=1e-12)
    QTest.keyClick(view, Qt.Key.Key_Home)
    np.testing.assert_array_equal(lab.document.orientation, [1, 0, 0, 0])
    w, h = view.width(), view.height()
    QTest.mousePress(
        view, Qt.MouseButton.LeftButton, Qt.KeyboardModifier.NoModifier, QPoint(w // 2, h // 2)
    )
    QTest.mouseMove(view, QPoint(w // 2 + 80, h // 2 + 30))
    assert angle_deg([1, 0, 0, 0], lab.document.orientation) > 10
    QTest.keyClick(view, Qt.Key.Key_Escape)
    QTest.mouseRelease(
        view,
        Qt.MouseButton.LeftButton,
        Qt.KeyboardModifier.NoModifier,
        QPoint(w // 2 + 80, h // 2 + 30),
    )
    np.testing.assert_array_equal(lab.document.orientation, [1, 0, 0, 0])


def test_the_readout_follows_the_drag(lab, qtbot):
    view = lab.arcball_view
    w, h = view.width(), view.height()
    QTest.mousePress(
        view, Qt.MouseButton.LeftButton, Qt.KeyboardModifier.NoModifier, QPoint(w // 2, h // 2)
    )
    QTest.mouseMove(view, QPoint(w // 2 + 60, h // 2))
    text = lab.readout.text()
    assert "q = [p₀·p₁, p₀×p₁]" in text and "2θ" in text
    drag_q = lab.session.drag.quaternion
    assert lab.readout.html() == text
    QTest.mouseRelease(
        view, Qt.MouseButton.LeftButton, Qt.KeyboardModifier.NoModifier, QPoint(w // 2 + 60, h // 2)
    )
    np.testing.assert_allclose(lab.document.orientation, drag_q, atol=1e-12)
    assert "Drag in the circle" in lab.readout.text()


def test_use_as_key_puts_the_orientation_into_the_interpolation(lab):
    q = Q.from_axis_angle((1, 1, 0), 1.2)
    lab.document.set_orientation(q)
    from PySide6.QtWidgets import QPushButton

    lab.findChild(QPushButton, "useAsKey2").click()
    np.testing.assert_allclose(lab.document.values()["key1"], q, atol=1e-15)


# ---- the calculator -------------------------------------------------------------------------


def test_a_bad_expression_shows_its_column_and_keeps_the_last_good_state(lab, qtbot):
    lab.tabs.setCurrentWidget(lab.calculator)
    field = lab.calculator.fields["q"]
    good = lab.document.content
    field.setFocus()
    field.selectAll()
    QTest.keyClicks(field, "Q(1, 2")
    assert lab.document.content == good
    assert field.error.isVisibleTo(lab) and "column 7" in field.error.text()
    assert field.caret.text().endswith("      ^")
    QTest.keyClicks(field, ", 3, 4)")
    assert lab.document.content == good  # right, but not applied before Enter
    assert field.problem is None and "Enter applies it" in field.error.text()
    QTest.keyClick(field, Qt.Key.Key_Return)
    assert not field.error.isVisibleTo(lab)
    np.testing.assert_array_equal(lab.document.values()["q"], [1, 2, 3, 4])
    assert "q·q* = |q|² = 30, not 1" in lab.calculator.output.text()
    assert lab.document.undo_stack.undo_label == "Edit q" and len(lab.undo_stack) == 1
    lab.undo_stack.undo()
    assert field.text() == good.q


def test_a_half_typed_prefix_that_parses_never_becomes_the_state(lab, qtbot):
    # QA: typing conj(q)/norm(q)^2 showed an error, but the calculator showed (and a lesson
    # graded) conj(q)/norm(q), the last prefix that parsed.
    lab.tabs.setCurrentWidget(lab.calculator)
    field, doc = lab.calculator.fields["r"], lab.document
    good = doc.content.r
    shown = lab.calculator.output.text()
    field.setFocus()
    field.selectAll()
    QTest.keyClicks(field, "conj(q)/norm(q)^2")
    assert doc.content.r == good and len(doc.undo_stack) == 0
    assert lab.calculator.output.text() == shown
    assert field.problem is not None and "**" in field.error.text()
    QTest.keyClick(field, Qt.Key.Key_Return)  # Enter on a wrong text applies nothing
    assert doc.content.r == good and field.problem is not None
    field.setText("conj(q)/norm(q)")  # a right text, not applied yet...
    field.textEdited.emit(field.text())
    assert doc.content.r == good
    QTest.keyClick(field, Qt.Key.Key_Escape)  # ...and Esc goes back
    assert field.text() == good and not field.error.isVisibleTo(lab)
    field.selectAll()
    QTest.keyClicks(field, "conj(q)/norm(q)**2")
    QTest.keyClick(field, Qt.Key.Key_Return)
    assert doc.content.r == "conj(q)/norm(q)**2" and len(doc.undo_stack) == 1
    np.testing.assert_allclose(doc.values()["r"], Q.inverse(doc.values()["q"]), atol=1e-12)
    doc.undo_stack.undo()
    assert field.text() == good


def test_the_calculator_shows_q_minus_q_and_the_slides_matrix_on_the_objects(lab, qtbot):
    lab.tabs.setCurrentWidget(lab.calculator)
    lab.document.set_text("q", "R(90, 0, 0, 1)")
    objects = lab.calculator.objects
    r = Q.to_matrix(Q.from_axis_angle((0, 0, 1), math.pi / 2))
    np.testing.assert_allclose(objects.matrix(0)[:3, :3], r, atol=1e-12)
    np.testing.assert_allclose(objects.matrix(1)[:3, :3], r, atol=1e-12)  # −q
    np.testing.assert_allclose(objects.matrix(2)[:3, :3], r.T, atol=1e-12)  # the slide's
    text = lab.calculator.output.text()
    for words in ("The two forms agree.", "R(q*)", "r·q", "−q"):
        assert words in text
    img = grab(objects)
    # The same rotation twice, the other way once: compare the three slots' pixels.
    h, w = img.shape[:2]
    slots = [img[:, : w // 3], img[:, w // 3 : 2 * w // 3], img[:, 2 * w // 3 :]]
    if objects.vertical:
        slots = [img[: h // 3], img[h // 3 : 2 * h // 3], img[2 * h // 3 :]]
    tips = [reddish(s) for s in slots]
    assert tips[0].sum() > 20 and tips[2].sum() > 20
    c0, c2 = centroid(tips[0]), centroid(tips[2])
    ref = np.array([slots[0].shape[1] / 2, slots[0].shape[0] / 2])
    assert np.sign(c0[0] - ref[0]) != np.sign(c2[0] - ref[0])  # turned the other way


def test_the_calculators_objects_are_large_and_clear_in_the_dark_theme(lab, qtbot):
    # QA: in the dark theme the calculator's three airplanes were tiny (a row across a view
    # taller than wide) and dark on dark.
    from widgets import style

    lab.tabs.setCurrentWidget(lab.calculator)
    lab.document.set_text("q", "R(30, 0, 0, 1)")  # seen from above: the whole airplane
    objects = lab.calculator.objects
    lab.calculator.splitter.setSizes([580, 440])
    qtbot.wait(100)
    assert 1.2 * objects.width() < objects.height() < 1.6 * objects.width()
    from PySide6.QtGui import QColor, QPalette

    pal = QPalette(objects.palette())
    pal.setColor(QPalette.ColorRole.Window, QColor(30, 30, 34))
    pal.setColor(QPalette.ColorRole.WindowText, QColor(230, 230, 235))
    objects.setPalette(pal)
    assert style.is_dark(objects.palette())
    qtbot.wait(100)
    img = grab(objects)
    background = img[2, 2].astype(int)
    drawn = np.abs(img - background).sum(axis=2) > 60
    ys, xs = np.nonzero(drawn)
    # Three airplanes one under the other: in a view taller than wide a row would leave
    # them a third of its width each.
    assert objects.vertical
    fy, fx = np.nonzero(drawn[: img.shape[0] // 3])
    assert fx.max() - fx.min() > 0.22 * img.shape[1]
    # ...and they stand out from the dark background (the plain colours, shaded, did not).
    lum = img[drawn].mean(axis=1).mean()
    assert lum - background.mean() > 70, (lum, background)


def test_a_zero_q_says_it_is_no_rotation(lab):
    lab.document.set_text("q", "Q(0, 0, 0, 0)")
    text = lab.calculator.output.text()
    assert "the zero quaternion has no inverse" in text and "no rotation" in text
    # QA: it said "rotations about one axis commute" and left "q and −q" empty.
    assert "commute" not in text
    section = text.split("q and −q are the same rotation")[1].split("<h3")[0]
    assert "the zero quaternion is no rotation" in section


def test_negative_w_and_the_identity_are_said_as_they_are(lab, qtbot):
    # QA: for w < 0 the axis of −q was shown without a word; the identity had axis (1, 0, 0)
    # where quat says "any".
    doc = lab.document
    assert "any (no rotation)" in lab.readout.text()
    doc.set_orientation(-Q.from_axis_angle((0, 0, 1), math.radians(40)))
    assert "axis and angle are those of −q" in lab.readout.text()
    doc.set_orientation(Q.from_axis_angle((0, 0, 1), math.radians(40)))
    assert "those of −q" not in lab.readout.text()
    doc.set_text("q", "-R(40, 0, 0, 1)")
    assert "axis and angle are those of −q" in lab.calculator.output.text()
    doc.set_text("q", "Q(1, 0, 0, 0)")
    assert "no rotation (any axis)" in lab.calculator.output.text()


# ---- interpolation, complex numbers, operation counts ---------------------------------------


def test_the_four_objects_follow_t_and_the_matrix_lerp_shrinks(lab, qtbot):
    lab.tabs.setCurrentWidget(lab.slerp_panel)
    doc = lab.document
    doc.set_text("key1", "R(180, 0, 0, 1)")
    doc.set_t(0.5)
    panel = lab.slerp_panel
    objects = panel.objects
    half = Q.to_matrix(Q.from_axis_angle((0, 0, 1), math.pi / 2))
    np.testing.assert_allclose(objects.matrix(0)[:3, :3], half, atol=1e-12)
    np.testing.assert_allclose(objects.matrix(2)[:3, :3], np.diag([0, 0, 1]), atol=1e-12)
    img = grab(objects)
    from widgets.quaternion.object_row import PATH_RADIUS
    from widgets.quaternion.slerp_view import COLORS

    def body(i, method):
        # The object's own colour inside its sphere (its path and marks are thinner lines).
        cx, cy = objects.project(objects.centre(i))
        edge = objects.project(objects.centre(i) + np.array([PATH_RADIUS * 0.9, 0, 0]))[0]
        r = int(edge - cx)
        patch = img[int(cy) - r : int(cy) + r, int(cx) - r : int(cx) + r]
        want = np.array(COLORS[method][:3]) * 255
        return (np.abs(patch - want).max(axis=2) < 60).sum()

    areas = [body(i, m) for i, m in enumerate(("slerp", "nlerp", "matrix", "euler"))]
    assert areas[0] > 200 and areas[2] < 0.5 * areas[0], areas  # the matrix lerp collapsed
    assert "det = 0.000" in objects.notes[2]
    curve = panel._curves["slerp"].getData()[1]
    np.testing.assert_allclose(curve, 180, rtol=1e-9)
    panel.shortest.setChecked(False)
    assert doc.content.shortest is False
    panel.spin.setValue(1.5)
    assert doc.content.t == 1.5 and "extrapolates" in panel.notes.text()


def test_play_animates_without_undo_steps(lab, qtbot):
    lab.tabs.setCurrentWidget(lab.slerp_panel)
    panel = lab.slerp_panel
    steps = len(lab.undo_stack)
    panel.play.setChecked(True)
    start = panel.shown_t
    qtbot.waitUntil(lambda: abs(panel.shown_t - start) > 0.05, timeout=3000)
    panel.play.setChecked(False)
    assert len(lab.undo_stack) == steps
    assert panel.shown_t == lab.document.content.t


def test_pause_keeps_the_frame_it_stopped_at_everywhere(lab, qtbot):
    # QA: after Play and Pause the slider stayed at ≈0.94 while the objects, the t box and
    # the plot's marker jumped back to the document's 0.5.
    lab.tabs.setCurrentWidget(lab.slerp_panel)
    panel = lab.slerp_panel
    steps = len(lab.undo_stack)
    panel.play.click()
    assert panel.play.isChecked()
    qtbot.waitUntil(lambda: abs(panel.shown_t - 0.5) > 0.15, timeout=3000)
    panel.play.click()
    assert not panel.play.isChecked() and not panel.timer.isActive()
    t = lab.document.content.t
    assert abs(t - 0.5) > 0.1 and t == round(t, 3)
    assert len(lab.undo_stack) == steps + 1 and lab.undo_stack.undo_label == "Change t"
    assert panel.shown_t == t and panel.spin.value() == t
    assert panel.slider.value() == round(t * 1000)
    assert panel._marker.value() == t
    interp = lab.document.interpolation()
    np.testing.assert_allclose(
        panel.objects.matrix(0)[:3, :3], interp.matrices(t)["slerp"], atol=1e-12
    )
    lab.undo_stack.undo()
    assert lab.document.content.t == 0.5 and panel.slider.value() == 500


def test_the_t_box_takes_what_is_typed(lab, qtbot):
    # QA: every keystroke rewrote the box ("0" → "0.000"), so nothing could be typed.
    lab.tabs.setCurrentWidget(lab.slerp_panel)
    panel = lab.slerp_panel
    box = panel.spin.lineEdit()
    panel.spin.setFocus()
    box.selectAll()
    QTest.keyClicks(panel.spin, "0")
    assert box.text() == "0"
    QTest.keyClicks(panel.spin, ".25")
    assert box.text() == "0.25"
    QTest.keyClick(panel.spin, Qt.Key.Key_Return)
    assert lab.document.content.t == 0.25
    assert len(lab.undo_stack) == 1
    assert panel.slider.value() == 250 and panel.shown_t == 0.25
    # The slider writes t, and the box follows it (it is not the one being typed in).
    panel.slider.setValue(700)
    assert lab.document.content.t == 0.7 and panel.spin.value() == 0.7


def test_complex_numbers_and_the_angle_slider(lab, qtbot):
    lab.tabs.setCurrentWidget(lab.complex_panel)
    panel = lab.complex_panel
    x, y = panel._zw.getData()
    np.testing.assert_allclose([x[-1], y[-1]], [1, 3])
    assert "1 + 3i" in panel.info.text()
    panel.angle_slider.setValue(90)
    w = lab.document.values()["w"]
    np.testing.assert_allclose(w, [0, math.sqrt(2)], atol=1e-5)
    field = panel.fields["z"]
    field.setFocus()
    field.selectAll()
    QTest.keyClicks(field, "1 + j")
    assert "no j or k part" in field.error.text()


def test_complex_division_is_allowed_and_a_j_is_marked_where_it_is(lab, qtbot):
    # QA: w = (1+3i)/(2+i) was refused ("dividing by a quaternion is ambiguous"), but
    # complex division commutes; 2+3j was reported at column 1, not at the j.
    lab.tabs.setCurrentWidget(lab.complex_panel)
    panel = lab.complex_panel
    field = panel.fields["w"]
    field.setFocus()
    field.selectAll()
    QTest.keyClicks(field, "(1+3i)/(2+i)")
    QTest.keyClick(field, Qt.Key.Key_Return)
    assert field.problem is None
    np.testing.assert_allclose(lab.document.values()["w"], [1, 1], atol=1e-15)
    z = panel.fields["z"]
    z.setFocus()
    z.selectAll()
    QTest.keyClicks(z, "2+3j")
    assert z.problem is not None and z.problem.column == 4
    assert z.caret.text().splitlines()[1] == "   ^"


def test_the_angle_slider_writes_w_in_polar_form_and_keeps_its_length(lab, qtbot):
    # QA: the slider wrote "0.0246815 + 1.414i" (mixed precision) and |w| drifted.
    lab.tabs.setCurrentWidget(lab.complex_panel)
    panel, doc = lab.complex_panel, lab.document
    for degrees in (90, 89, 37, -120, 180, 3):
        panel.angle_slider.setValue(degrees)
        assert doc.content.w == f"sqrt(2)*(cos({degrees}deg) + i*sin({degrees}deg))"
        assert panel.fields["w"].text() == doc.content.w
        assert abs(complex(*doc.values()["w"])) == pytest.approx(math.sqrt(2), rel=1e-15)
    doc.set_text("w", "0.3 + 0.1i")
    for degrees in (10, 170, -30):
        panel.angle_slider.setValue(degrees)
    assert doc.content.w == "0.316228*(cos(-30deg) + i*sin(-30deg))"
    # Large values: the axes show their numbers, not "1e+273" beside "(x1e+27)".
    doc.set_text("z", "1e99")
    qtbot.wait(30)
    for side in ("bottom", "left"):
        axis = panel.plot.getAxis(side)
        assert axis.autoSIPrefixScale == 1.0 and "x1e" not in axis.labelString()


def test_the_operation_counts_are_the_measured_table(lab):
    table = lab.opcount.table
    rows = operation_table()
    assert table.rowCount() == len(rows)
    for i, row in enumerate(rows):
        assert table.item(i, 1).text() == str(row.muls)
        assert table.item(i, 2).text() == str(row.adds)
    via = next(i for i, r in enumerate(rows) if r.key == "rotate_via_matrix")
    assert table.item(via, 3).text() == "21 / 18"


def test_operation_count_rows_are_as_tall_as_their_text(qtbot, tmp_path):
    # QA: the rows were 3–5 times taller than their text (sized before the columns settled).
    needs_gl()
    from PySide6.QtCore import QRect

    from widgets.lessons.player import install_lesson_player

    win = app.build_main_window(["--lab", "quaternion"])
    qtbot.addWidget(win)
    install_lesson_player(win, restore=False, show=True, progress_dir=tmp_path / "p")
    win.resize(1024, 680)
    win.show()
    qtbot.waitExposed(win)
    qtbot.wait(300)  # the window settles with another tab current; then the table is shown
    lab = win.current_lab
    lab.tabs.setCurrentWidget(lab.opcount)
    table = lab.opcount.table
    fm = table.fontMetrics()

    def rows_fit():
        for i in range(table.rowCount()):
            need = 0
            for j in range(table.columnCount()):
                box = QRect(0, 0, table.columnWidth(j) - 8, 10000)
                flags = int(Qt.TextFlag.TextWordWrap)
                need = max(need, fm.boundingRect(box, flags, table.item(i, j).text()).height())
            assert table.rowHeight(i) <= need + 12, (i, table.rowHeight(i), need)

    qtbot.wait(300)
    rows_fit()
    win.lesson_dock.toggleViewAction().trigger()  # the columns widen
    qtbot.wait(200)
    rows_fit()
    for other in win.labs.values():
        other.undo_stack.set_clean()


# ---- the lab contract -----------------------------------------------------------------------


def test_panels_a_step_shows_and_the_tab_it_opens(lab):
    lab.set_visible_panels(("slerp", "opcount"))
    assert set(lab.visible_panels()) == {"slerp", "opcount"}
    assert lab.tabs.currentWidget() is lab.slerp_panel
    lab.set_visible_panels(("arcball",))
    assert lab.visible_panels() == ("arcball",)
    assert not lab.readout.isVisibleTo(lab)
    lab.set_visible_panels(lab.info.panels)
    assert set(lab.visible_panels()) == set(lab.info.panels)


def test_hiding_the_readout_never_shows_the_arcball_page_behind_another_tab(lab, qtbot):
    # QA: on the Calculator tab, a step showing only the interpolation hid the readout, and
    # hiding it walked up to the arcball page and showed it over the other tabs.
    lab.tabs.setCurrentWidget(lab.calculator)
    qtbot.wait(20)
    lab.set_visible_panels(("slerp",))
    qtbot.wait(20)
    assert lab.tabs.currentWidget() is lab.slerp_panel
    for page in (lab.arcball_page, lab.calculator, lab.complex_panel, lab.opcount):
        assert not page.isVisible(), page.objectName()
    assert not lab.object_box.isVisible() and not lab.arcball_view.isVisible()
    lab.set_visible_panels(("calculator", "readout"))
    qtbot.wait(20)
    assert lab.calculator.isVisible() and not lab.arcball_page.isVisible()
    lab.set_visible_panels(lab.info.panels)
    lab.tabs.setCurrentWidget(lab.opcount)
    qtbot.wait(20)
    assert lab.opcount.isVisible() and not lab.arcball_page.isVisible()
    lab.tabs.setCurrentWidget(lab.arcball_page)
    qtbot.wait(20)
    assert lab.readout.isVisible() and lab.arcball_view.isVisible()


def test_a_readout_shown_again_with_the_trackball_is_not_collapsed(lab, qtbot):
    # QA (arcball step 6, after step 5): the step without the readout, then one with the
    # readout and the comparison; the splitter gave the readout the width it had while
    # hidden, 0, so it was "shown" and could not be seen.
    lab.set_visible_panels(("arcball",))
    lab.document.update_settings(compare_trackball=True)
    lab.set_visible_panels(("arcball", "readout"))
    qtbot.wait(50)
    assert lab.readout.isVisible()
    assert lab.arcball_splitter.sizes()[2] >= lab.readout.minimumWidth() > 0
    box = lab.readout.geometry()
    assert box.left() > lab.trackball_view.geometry().right()
    assert box.right() < lab.arcball_splitter.width() and box.top() >= 0
    assert lab.trackball_view.width() > 100 and lab.arcball_view.width() > 100


def test_copy_the_matrix_and_the_view_settings(lab, qtbot):
    lab.document.set_orientation(Q.from_axis_angle((0, 0, 1), math.pi / 2))
    text = lab.copy("numpy")
    assert "np.array" in text
    from PySide6.QtCore import QSettings

    s = QSettings()
    lab.document.update_settings(decimals=5, compare_trackball=True)
    lab.save_settings(s)
    lab.reset_view_settings()
    assert lab.document.settings.decimals == 3
    lab.restore_settings(s)
    assert lab.document.settings.decimals == 5 and lab.document.settings.compare_trackball


def test_without_opengl_the_lab_says_so_and_works(qtbot, monkeypatch):
    from widgets.quaternion import lab as qlab

    monkeypatch.setattr(qlab, "opengl_available", lambda: (False, "no GL in this test"))
    info = lab_info("quaternion")
    lab = info.widget_class()(info)
    qtbot.addWidget(lab)
    from widgets.common.gl_view import QtNoOpenGL

    assert (
        isinstance(lab.arcball_view, QtNoOpenGL) and "no GL in this test" in lab.arcball_view.reason
    )
    assert isinstance(lab.calculator.objects, QtNoOpenGL)
    assert isinstance(lab.slerp_panel.objects, QtNoOpenGL)
    lab.document.set_text("q", "Q(1, 1, 1, 1)")
    assert "q·q*" in lab.calculator.output.text()
    lab.document.set_t(0.3)


def test_czech(qtbot):
    needs_gl()
    i18n.set_language("cs")
    info = lab_info("quaternion")
    lab = info.widget_class()(info)
    qtbot.addWidget(lab)
    assert lab.tabs.tabText(1) == "Kalkulačka"
    assert "Součin q·r v obou tvarech" in lab.calculator.output.text()
    assert lab.opcount.table.item(0, 0).text() == "složení dvou otočení jako matic 3×3"


# ---- the main window, files and the command line --------------------------------------------


def test_the_main_window_opens_a_quaternion_file_in_its_lab(qtbot, tmp_path):
    needs_gl()
    doc = QuaternionDocument()
    doc.set_text("q", "R(30, 1, 0, 0)")
    path = tmp_path / "q.tlab"
    files.save_document(path, "quaternion", doc)
    win = app.build_main_window([])
    qtbot.addWidget(win)
    assert win.open_file(str(path))
    lab = win.current_lab
    assert lab.lab_id == "quaternion" and lab.document.content.q == "R(30, 1, 0, 0)"
    for other in win.labs.values():
        other.undo_stack.set_clean()


def test_the_quat_option_opens_the_lab_at_that_quaternion(qtbot):
    needs_gl()
    win = app.build_main_window(["--lab", "quaternion", "--quat", "R(90, 0, 0, 1)"])
    qtbot.addWidget(win)
    lab = win.current_lab
    assert lab.lab_id == "quaternion"
    np.testing.assert_allclose(
        lab.document.orientation, Q.from_axis_angle((0, 0, 1), math.pi / 2), atol=1e-12
    )
    for other in win.labs.values():
        other.undo_stack.set_clean()


def test_a_bad_quat_option_is_a_clear_message():
    info = lab_info("quaternion")
    doc = info.new_document()

    class Args:
        quat = "Q(1, 2"

    with pytest.raises(ValueError, match="column 7"):
        info.apply_cli(doc, Args())
    Args.quat = "Q(0, 0, 0, 0)"
    with pytest.raises(ValueError, match="no rotation") as bad:
        info.apply_cli(doc, Args())
    # QA: the message ended in "got shape ()", and q had changed although --quat failed.
    assert "shape" not in str(bad.value) and "zero quaternion is no rotation" in str(bad.value)
    assert doc.content == QuaternionContent() and len(doc.undo_stack) == 0


def test_a_lesson_that_moves_to_another_lab_leaves_every_tab_behind(qtbot, tmp_path):
    # QA: "Quaternions: why…" step 1 (the interpolation only), Previous (a gimbal step),
    # View → Lessons off, Ctrl+3: only the Interpolation tab was left, for good.
    needs_gl()
    from widgets.lessons.player import install_lesson_player

    win = app.build_main_window([])
    qtbot.addWidget(win)
    player = install_lesson_player(win, restore=False, show=True, progress_dir=tmp_path / "p")
    lab = win.lab("quaternion")
    player.open_step("quaternion-algebra", 1)
    assert win.current_lab is lab and set(lab.visible_panels()) < set(lab.info.panels)
    assert player.previous_step()
    assert win.current_lab.lab_id != "quaternion"
    assert set(lab.visible_panels()) == set(lab.info.panels)
    win.lesson_dock.toggleViewAction().trigger()
    win.show_lab("quaternion")
    assert set(lab.visible_panels()) == set(lab.info.panels)
    assert all(lab.tabs.isTabVisible(i) for i in range(lab.tabs.count()))
    # File → New after a lesson step shows everything too.
    win.lesson_dock.toggleViewAction().trigger()
    player.open_step("quaternion-algebra", 1)
    assert set(lab.visible_panels()) < set(lab.info.panels)
    lab.reset_document()
    assert set(lab.visible_panels()) == set(lab.info.panels)
    for other in win.labs.values():
        other.undo_stack.set_clean()


def test_switching_the_language_rebuilds_the_lab_on_the_same_document(qtbot):
    needs_gl()
    win = app.build_main_window(["--lab", "quaternion"])
    qtbot.addWidget(win)
    lab = win.current_lab
    lab.document.set_text("q", "i")
    doc = lab.document
    win.set_language("cs")
    new = win.current_lab
    assert new is not lab and new.document is doc and new.calculator.fields["q"].text() == "i"
    assert new.tabs.tabText(0) == "Arcball"
    win.set_language("en")
    for other in win.labs.values():
        other.undo_stack.set_clean()
