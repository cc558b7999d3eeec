"""The gimbal lab's widgets: fields, sliders, sequence and frame, the lock indicator, the
matrix in numbers and symbols, the plot, the table, the mouse on the rings and the airplane,
and pixels where the rings and the lock highlight must be. GL tests skip only offscreen."""

from __future__ import annotations

import math

import numpy as np
import pytest
from PySide6.QtCore import QPoint, Qt
from PySide6.QtGui import QColor, QGuiApplication, QImage
from PySide6.QtTest import QTest
from PySide6.QtWidgets import QApplication

from state.gimbal.scene import ring_points_world
from state.labs import lab_info
from widgets import style

deg = math.radians


def needs_gl():
    if QGuiApplication.platformName() == "offscreen":
        pytest.skip("the offscreen platform has no OpenGL")


@pytest.fixture
def lab(qtbot):
    info = lab_info("gimbal")
    widget = info.widget_class()(info)
    widget.resize(1024, 680)
    widget.show()
    qtbot.waitExposed(widget)
    yield widget
    widget.plot.stop()
    widget.close()
    widget.deleteLater()
    QApplication.processEvents()


def grab(view) -> np.ndarray:
    image = view.grabFramebuffer().convertToFormat(QImage.Format.Format_RGB32)
    h, w = image.height(), image.width()
    buf = np.frombuffer(image.constBits(), dtype=np.uint8, count=image.sizeInBytes())
    return buf.reshape(h, image.bytesPerLine() // 4, 4)[:, :w, [2, 1, 0]].astype(int)


def near(img, point, color, radius=3, tol=70) -> bool:
    x, y = int(round(point[0])), int(round(point[1]))
    patch = img[max(0, y - radius) : y + radius + 1, max(0, x - radius) : x + radius + 1]
    c = np.array(QColor(color).getRgb()[:3])
    return bool((np.abs(patch - c).max(axis=2) < tol).any())


def test_fields_take_expressions_and_keep_the_last_good_angle(lab, qtbot):
    doc = lab.document
    field = lab.controls.fields[1]
    field.setText("90/3")
    field.editingFinished.emit()
    assert math.degrees(doc.angles[1]) == pytest.approx(30)
    assert field.text() == "30.0°"
    field.setText("1e400")
    field.editingFinished.emit()
    assert math.degrees(doc.angles[1]) == pytest.approx(30)
    assert "2px solid" in field.styleSheet() and "angle 2" in field.toolTip()
    field.setFocus()
    QTest.keyClick(field, Qt.Key.Key_Up)
    QTest.keyClick(field, Qt.Key.Key_Up, Qt.KeyboardModifier.ShiftModifier)
    QTest.keyClick(field, Qt.Key.Key_Down, Qt.KeyboardModifier.AltModifier)
    assert math.degrees(doc.angles[1]) == pytest.approx(30 + 1 + 10 - 0.1)
    lab.controls.text.setText("E(XYY, 1, 2, 3)")
    lab.controls.text.editingFinished.emit()
    assert "did you mean" in lab.controls.text.toolTip() and doc.sequence == "ZYX"


def test_a_slider_drag_is_one_undo_step(lab, qtbot):
    doc = lab.document
    slider = lab.controls.sliders[0]
    slider.setSliderDown(True)
    lab.controls._on_slider_press()
    for v in range(0, 600, 25):
        slider.setSliderPosition(v)
    slider.setSliderDown(False)
    doc.end_drag()
    assert math.degrees(doc.angles[0]) == pytest.approx(57.5)
    assert len(doc.undo_stack) == 1
    doc.undo_stack.undo()
    assert doc.angles[0] == 0.0
    assert slider.value() == 0


def test_sequence_and_frame_rebuild_the_rings_and_keep_the_airplane(lab):
    doc = lab.document
    doc.set_euler_text("E(ZYX, 40, 30, 10)")
    before = doc.derived().matrix.copy()
    combo = lab.controls.sequence
    combo.setCurrentIndex(combo.findData("ZXZ"))
    combo.activated.emit(combo.currentIndex())
    assert doc.sequence == "ZXZ"
    np.testing.assert_allclose(doc.derived().matrix, before, atol=1e-9)
    lab.controls.frame.setCurrentIndex(1)
    lab.controls.frame.activated.emit(1)
    assert doc.sequence == "zxz"
    assert "Extrinsic" in lab.controls.factors.text()
    assert "the outer ring is Rz(γ)" in lab.controls.factors.text()
    np.testing.assert_allclose(doc.derived().matrix, before, atol=1e-9)


def test_the_lock_indicator_and_the_symbols(lab, qtbot):
    doc = lab.document
    panel = lab.lock_panel
    doc.set_euler_text("E(ZYX, 40, 30, 10)")
    assert "No lock" in panel.banner.text() and panel.explain.isHidden()
    doc.set_euler_text("E(ZYX, 40, 85, 10)")
    assert "Near gimbal lock" in panel.banner.text()
    assert "11.5×" in panel.rates.text()  # 1/cos 85°
    doc.set_euler_text("E(ZYX, 40, 90, 10)")
    assert "GIMBAL LOCK" in panel.banner.text()
    assert "only on α − γ" in panel.explain.text() and "Lost direction" in panel.explain.text()
    assert "γ = 0" in panel.exact.text() and not panel.exact.isHidden()
    panel.tolerance.setValue(0.01)
    assert doc.settings.lock_tolerance == pytest.approx(0.01)
    matrix = lab.matrix_view
    qtbot.waitUntil(lambda: matrix.symbolic_ready, timeout=60000)
    assert matrix.symbolic_texts()[0] == ["0", "−sin(α − γ)", "cos(α − γ)"]
    assert "depends only on α − γ" in matrix.lock_note.text()
    assert matrix.result_texts()[2] == ["-1", "0", "0"]
    assert "\\sin" in lab.copy("latex_symbolic")
    assert lab.copy("euler") == "E(ZYX, 40°, 90°, 10°)"


def test_the_plot_scrubs_the_airplane_along_the_path(lab):
    doc = lab.document
    plot = lab.plot
    x, y = plot.angle_curves[0].getData()
    assert len(x) == 361 and np.isfinite(y).all()
    plot.scrub.setSliderDown(True)
    plot._on_scrub_press()
    for v in (100, 500, 1000):
        plot.scrub.setValue(v)
    plot.scrub.setSliderDown(False)
    doc.end_drag()
    assert len(doc.undo_stack) == 1
    np.testing.assert_allclose(np.degrees(doc.angles), [150, 50, -160], atol=1e-6)
    plot.kind.setCurrentIndex(1)
    plot.kind.activated.emit(1)
    assert doc.settings.path == "spin" and plot.axis.isVisibleTo(plot)
    plot.axis.setText("0, 0, 0")
    plot.axis.editingFinished.emit()
    assert "2px solid" in plot.axis.styleSheet() and doc.settings.path == "spin"


def test_the_table_switches_sequence_and_solution(lab):
    doc = lab.document
    doc.set_euler_text("E(ZYX, 30, 40, 50)")
    lab.side.setCurrentWidget(lab.table)
    table = lab.table.view
    row = [table.item(r, 0).text() for r in range(24)].index("zxz")
    lab.table._on_click(row, 0)
    assert doc.sequence == "zxz"
    row = [table.item(r, 0).text() for r in range(24)].index("ZYX")
    lab.table._on_click(row, 6)
    np.testing.assert_allclose(np.degrees(doc.angles), [-150, 140, -130], atol=1e-9)
    # The table names the orientation by its principal angles, whatever triple made it.
    assert [table.item(row, c).text() for c in (2, 3, 4)] == ["30.0", "40.0", "50.0"]


def test_the_rings_are_drawn_in_their_axis_colours_and_lock_lights_them(lab):
    needs_gl()
    doc = lab.document
    doc.set_euler_text("E(ZYX, 40, 30, 10)")
    view = lab.gl
    img = grab(view)
    d = doc.derived()
    colors = (style.COLORS["frame_z"], style.COLORS["frame_y"], style.COLORS["frame_x"])
    for k in range(3):
        px = view.project(ring_points_world(d, k, 48))
        hits = sum(near(img, p, colors[k]) for p in px)
        assert hits > 10, (k, hits)
    doc.set_euler_text("E(ZYX, 40, 90, 10)")
    img = grab(view)
    d = doc.derived()
    for k in (0, 2):  # the two rings that now turn about one line
        px = view.project(ring_points_world(d, k, 48))
        assert sum(near(img, p, style.COLORS["highlight"], radius=1) for p in px) > 10, k
    px = view.project(ring_points_world(d, 1, 48))  # the middle ring keeps its colour
    assert sum(near(img, p, style.COLORS["frame_y"], radius=1) for p in px) > 10
    assert lab.gl.lost_shown
    tip = view.project(d.scene.lost_vector * 1.2)  # on the magenta shaft, outside the rings
    assert near(img, tip, "#c2185b", radius=3, tol=80)
    # the "GIMBAL LOCK" banner in the top-left corner
    assert near(img, (20, 20), style.COLORS["highlight"], radius=12, tol=90)


def test_dragging_a_ring_turns_its_angle_and_dragging_the_airplane_turns_it(lab, qtbot):
    needs_gl()
    from state.camera import Camera

    doc = lab.document
    view = lab.gl
    view.set_camera(Camera.preset("top", distance=7.0))
    doc.set_euler_text("E(ZYX, 0, 0, 0)")
    # The outer (yaw) ring stands in the yz-plane: from above it is a line along y; turning
    # it by 30° about z takes its end (0, 1.55, 0) round to (−1.55·sin 30°, 1.55·cos 30°, 0).
    start = view.project([0, 1.55, 0])
    end = view.project([-1.55 * math.sin(deg(30)), 1.55 * math.cos(deg(30)), 0])
    QTest.mousePress(view, Qt.MouseButton.LeftButton, pos=QPoint(*map(round, start)))
    for t in np.linspace(0, 1, 6)[1:]:
        p = start + t * (end - start)
        QTest.mouseMove(view, QPoint(*map(round, p)))
    QTest.mouseRelease(view, Qt.MouseButton.LeftButton, pos=QPoint(*map(round, end)))
    assert math.degrees(doc.angles[0]) == pytest.approx(30, abs=1.5)
    assert len(doc.undo_stack) == 1 and doc.undo_stack.undo_label == "Turn the outer ring"
    # On the airplane, between its nose and its wing: from above the outer and the inner ring
    # are lines along the wing and along the nose.
    a = deg(75)
    centre = view.project([0.3 * math.cos(a), 0.3 * math.sin(a), 0.05])
    QTest.mousePress(view, Qt.MouseButton.LeftButton, pos=QPoint(*map(round, centre)))
    QTest.mouseMove(view, QPoint(round(centre[0]) + 10, round(centre[1]) + 40))
    QTest.mouseRelease(view, Qt.MouseButton.LeftButton,
                       pos=QPoint(round(centre[0]) + 10, round(centre[1]) + 40))  # fmt: skip
    assert len(doc.undo_stack) == 2 and doc.undo_stack.undo_label == "Rotate the airplane"
    assert abs(doc.angles[1]) > deg(5)


def test_pictures_keep_the_labels_and_the_lock_banner(lab, tmp_path):
    needs_gl()
    from widgets.common.export import write_png

    lab.document.set_euler_text("E(ZYX, 40, 90, 10)")
    path = write_png(lab.export_widget(), tmp_path / "lock.png")
    img = QImage(str(path)).convertToFormat(QImage.Format.Format_RGB32)
    top_left = lab.gl.mapTo(lab, QPoint(20, 20))
    c = QColor(img.pixel(top_left))
    assert c.red() - c.blue() > 25  # the banner's orange, not the grey background
    assert lab.matrix_view.symbolic_ready  # a picture never shows "computing…"


def test_lesson_steps_show_their_panels_and_targets(lab):
    from state.lessons import SHIPPED_LESSONS_DIR, load_lesson

    les = load_lesson(SHIPPED_LESSONS_DIR / "euler-angles.toml")
    for step in les.steps:
        lab.apply_step(step)
        assert set(lab.visible_panels()) == set(step.state.panels)
    target = les.step(2)
    lab.apply_step(target)
    if lab.gl is not None:
        assert lab.gl.target.visible()
        lab.apply_step(les.step(1))
        assert not lab.gl.target.visible()


def test_the_angle_labels_never_cover_a_ring_nor_each_other(lab):
    needs_gl()
    view = lab.gl
    for text in ("E(ZYX, 40, 80, 10)", "E(ZYX, 40, 90, 10)", "E(zxz, 10, 20, 30)"):
        lab.document.set_euler_text(text)
        d = lab.document.derived()
        rings = np.concatenate([view.project(ring_points_world(d, k, 180)) for k in range(3)])
        boxes = [box for _, box, _, _ in view.label_boxes()]  # angles, then axis names
        for box in boxes:
            inside = (rings[:, 0] > box.left()) & (rings[:, 0] < box.right())
            inside &= (rings[:, 1] > box.top()) & (rings[:, 1] < box.bottom())
            assert not inside.any(), (text, box)
        for i, a in enumerate(boxes):
            assert not any(a.intersects(b) for b in boxes[:i]), text


def test_the_combos_show_their_whole_text_and_the_product_needs_no_scroll_bar(qtbot):
    from state import i18n

    for lang in ("en", "cs"):
        i18n.set_language(lang)
        try:
            info = lab_info("gimbal")
            widget = info.widget_class()(info)
            widget.resize(1024, 680)
            widget.show()
            qtbot.waitExposed(widget)
            combo = widget.controls.frame
            for i in range(combo.count()):
                assert combo.fontMetrics().horizontalAdvance(combo.itemText(i)) < combo.width()
            assert not widget.matrix_view.numeric_scroll.horizontalScrollBar().isVisible()
            widget.close()
        finally:
            i18n.set_language("en")


def test_the_lesson_player_draws_the_target_airplane_of_each_orientation_goal(qtbot, tmp_path):
    # The player asks the lesson kind for the step's target and hands it to the lab: the
    # see-through airplane must stay after the step opens (a regression hid it at once).
    import app
    from state.gimbal.scene import orientation_matrix
    from state.lessons import SHIPPED_LESSONS_DIR, load_lesson
    from widgets.lessons.player import install_lesson_player

    window = app.build_main_window([])
    qtbot.addWidget(window)
    player = install_lesson_player(window, show=True, progress_dir=tmp_path / "progress")
    window.show()
    try:
        for lesson_id, with_target in (
            ("euler-angles", {2, 5, 7, 8}),
            ("gimbal-lock", {5, 6}),
        ):
            les = load_lesson(SHIPPED_LESSONS_DIR / f"{lesson_id}.toml")
            for step in les.steps:
                player.open_step(lesson_id, step.index)
                lab = window.current_lab
                assert lab.lab_id == "gimbal"
                target = lab.lesson_kind.target(step)
                shown = getattr(target, "orientation", None)
                assert (shown is not None) == (step.index in with_target), (lesson_id, step)
                if lab.gl is None:
                    continue
                assert lab.gl.target.visible() == (shown is not None), (lesson_id, step.index)
                if shown is not None:
                    np.testing.assert_allclose(
                        lab.gl.target.matrix(), orientation_matrix(shown), atol=1e-6
                    )
                    player.reset_step()
                    assert lab.gl.target.visible()
        window.new_document()  # the student's own document: no target
        if window.current_lab.gl is not None:
            assert not window.current_lab.gl.target.visible()
    finally:
        for lab in window.labs.values():
            lab.undo_stack.set_clean()


@pytest.mark.parametrize("lang", ["en", "cs"])
def test_the_lock_text_scrolls_inside_its_panel_and_never_grows_the_window(qtbot, lang):
    import app
    from state import i18n

    i18n.set_language(lang)
    try:
        info = lab_info("gimbal")
        widget = info.widget_class()(info)
        qtbot.addWidget(widget)
        widget.show()
        widget.side.setCurrentWidget(widget.lock_panel)
        for size in ((1280, 800), (1024, 680)):
            widget.resize(*size)
            for text in ("E(ZYX, 40, 30, 10)", "E(ZYX, 40, 89.5, 10)", "E(ZYX, 40, 90, 10)"):
                widget.document.set_euler_text(text)
                QApplication.processEvents()
                assert widget.minimumSizeHint().height() <= 620, (size, text)
                assert widget.size().toTuple() == size, text
        # At lock, 1024×680: every paragraph gets the lines it needs (none drawn over the
        # next), and the lost direction is there to scroll to.
        panel = widget.lock_panel
        labels = [panel.distance, panel.explain, panel.rates, panel.exact]
        assert all(label.isVisibleTo(panel) for label in labels)
        for a, b in zip(labels, labels[1:]):
            assert a.height() >= a.heightForWidth(a.width()) - 1
            assert a.geometry().bottom() < b.geometry().top()
        panel.scroll.ensureWidgetVisible(panel.explain)
        assert i18n.tr("Lost direction (magenta arrow) {vector}: no small change of the three "
                       "angles rotates the airplane about this axis.", vector="")[:8] in \
            panel.explain.text()  # fmt: skip

        # The main window keeps its size when the lock text appears.
        window = app.build_main_window(["--lab", "gimbal"])
        qtbot.addWidget(window)
        window.show()
        window.resize(1280, 770)
        QApplication.processEvents()
        lab = window.current_lab
        lab.side.setCurrentWidget(lab.lock_panel)
        before = window.size().toTuple()
        lab.document.set_euler_text("E(ZYX, 40, 90, 10)")
        QApplication.processEvents()
        assert window.size().toTuple() == before
        lab.undo_stack.set_clean()
    finally:
        i18n.set_language("en")


def _slider_x(slider, degrees):
    from PySide6.QtWidgets import QStyle, QStyleOptionSlider

    opt = QStyleOptionSlider()
    slider.initStyleOption(opt)
    groove = slider.style().subControlRect(
        QStyle.ComplexControl.CC_Slider, opt, QStyle.SubControl.SC_SliderGroove, slider
    )
    handle = slider.style().subControlRect(
        QStyle.ComplexControl.CC_Slider, opt, QStyle.SubControl.SC_SliderHandle, slider
    )
    span = groove.width() - handle.width()
    pos = QStyle.sliderPositionFromValue(
        slider.minimum(), slider.maximum(), round(degrees * 10), span
    )
    return groove.x() + handle.width() // 2 + pos


def test_a_plain_drag_of_the_beta_slider_reaches_lock(lab, qtbot):
    # gimbal-lock step 2 asks for lock within 1°: a plain mouse drag must get there, not
    # only Shift or typing. The slider is wide enough to aim and snaps onto the lock.
    doc = lab.document
    doc.set_euler_text("E(ZYX, 20, 10, 30)")
    doc.undo_stack.clear()
    slider = lab.controls.sliders[1]
    QApplication.processEvents()
    per_px = 360.0 / slider.width()
    assert per_px < 2.5, slider.width()
    y = slider.height() // 2
    start = QPoint(_slider_x(slider, 10), y)
    QTest.mousePress(slider, Qt.MouseButton.LeftButton, pos=start)
    assert slider.isSliderDown()
    end = _slider_x(slider, 90) + 1  # where the pointer happens to stop, a pixel off
    for x in range(start.x(), end + 1, 3):
        QTest.mouseMove(slider, QPoint(x, y))
    QTest.mouseMove(slider, QPoint(end, y))
    QTest.mouseRelease(slider, Qt.MouseButton.LeftButton, pos=QPoint(end, y))
    assert math.degrees(doc.angles[1]) == pytest.approx(90.0, abs=1e-9)
    assert doc.derived().locked and len(doc.undo_stack) == 1
    assert slider.value() == 900 and lab.controls.fields[1].text() == "90.0°"
    # The outer and inner angles never snap, and nor does a fine (Shift) drag.
    from state.gimbal.interaction import snap_to_lock

    assert snap_to_lock("ZYX", 0, deg(89)) == deg(89)
    assert snap_to_lock("ZYX", 1, deg(-88.5)) == pytest.approx(deg(-90))
    assert snap_to_lock("ZXZ", 1, deg(179)) == pytest.approx(deg(180))
    assert snap_to_lock("zxz", 1, deg(-1.5)) == pytest.approx(0.0)
    assert snap_to_lock("ZYX", 1, deg(85)) == deg(85)


def test_the_names_table_shows_the_other_solution_whole_and_never_minus_zero(lab):
    doc = lab.document
    doc.set_euler_text("E(ZYX, -160, 30, -0.01)")
    lab.side.setCurrentWidget(lab.table)
    QApplication.processEvents()
    table = lab.table.view
    table.horizontalScrollBar().setValue(table.horizontalScrollBar().maximum())
    QApplication.processEvents()
    fm = table.fontMetrics()
    texts = [table.item(r, c).text() for r in range(24) for c in range(table.columnCount())]
    assert "−0.0" not in texts and not any(t.startswith("−0.0,") for t in texts)
    assert table.wordWrap() is False and table.textElideMode() == Qt.TextElideMode.ElideNone
    column = 6
    for r in range(24):
        text = table.item(r, column).text()
        assert fm.horizontalAdvance(text) < table.columnWidth(column), text
    # Scrolled fully right, the whole column is in the viewport.
    right = table.columnViewportPosition(column) + table.columnWidth(column)
    assert table.columnViewportPosition(column) >= 0 and right <= table.viewport().width()
    row = [table.item(r, 0).text() for r in range(24)].index("ZYX")
    assert table.item(row, 4).text() == "0.0"


def test_angle_rows_and_the_euler_field_show_their_whole_text_and_errors_stay_visible(qtbot):
    from state import i18n

    for lang in ("en", "cs"):
        i18n.set_language(lang)
        try:
            info = lab_info("gimbal")
            widget = info.widget_class()(info)
            qtbot.addWidget(widget)
            widget.resize(1024, 680)
            widget.show()
            qtbot.waitExposed(widget)
            controls = widget.controls
            widget.document.set_euler_text("E(zyz, -123.456, 150.5, -99.25)")
            QApplication.processEvents()
            for label in controls.labels:  # "inner ring" was cut in half
                assert label.height() >= label.heightForWidth(label.width()), label.text()
                assert label.width() >= 200
            # The Euler field starts at its beginning: the sequence is what it names first.
            field = controls.text
            assert field.cursorPosition() == 0
            assert field.cursorRect().left() < field.width() // 2
            # A bad angle: the field stays red and the message stays under it after Tab.
            angle = controls.fields[1]
            widget.activateWindow()
            qtbot.waitActive(widget)
            angle.setFocus()
            qtbot.waitUntil(angle.hasFocus)
            angle.setText("1e300")
            QTest.keyClick(angle, Qt.Key.Key_Tab)
            qtbot.waitUntil(lambda angle=angle: not angle.hasFocus())
            assert controls.error.isVisibleTo(controls)
            assert "36000" in controls.error.text()
            assert math.degrees(widget.document.angles[1]) == pytest.approx(150.5)
            angle.setText("20")
            angle.editingFinished.emit()
            assert not controls.error.isVisibleTo(controls)
            widget.document.undo_stack.set_clean()
            widget.close()
        finally:
            i18n.set_language("en")


def test_czech_writes_and_reads_the_decimal_comma(qtbot):
    from state import i18n
    from state.lessons import SHIPPED_LESSONS_DIR, load_lesson

    i18n.set_language("cs")
    try:
        info = lab_info("gimbal")
        widget = info.widget_class()(info)
        qtbot.addWidget(widget)
        widget.resize(1024, 680)
        widget.show()
        field = widget.controls.fields[1]
        field.setText("80,5")
        field.editingFinished.emit()
        assert math.degrees(widget.document.angles[1]) == pytest.approx(80.5)
        assert field.text() == "80,5°" and not widget.controls.error.isVisibleTo(widget)
        field.setText("80,5°")  # its own text again: nothing changes, nothing is wrong
        field.editingFinished.emit()
        assert not widget.controls.error.isVisibleTo(widget)
        assert widget.lock_panel.tolerance.text() == "1,00°"
        from state.gimbal.document import Derived, Pose
        from widgets.gimbal.matrix_view import _pose_figures

        figures, _ = _pose_figures(Derived(Pose("ZYX", (0.0, math.radians(80.5), 0.0)), 1.0))
        assert figures[1].sublabel.endswith("80,5°")
        assert "9,50°" in widget.lock_panel.distance.text()
        les = load_lesson(SHIPPED_LESSONS_DIR / "euler-angles.toml")
        goal = les.step(2).kind.goal_text(les.step(2), "cs")
        # The goal is the drawn airplane (no quaternion in chapter 3), its tolerance in Czech.
        assert "průhledného letadla" in goal and "3,0°" in goal
        assert "(within 3.0°)" in les.step(2).kind.goal_text(les.step(2), "en")
        widget.document.undo_stack.set_clean()
    finally:
        i18n.set_language("en")


def test_the_plot_uses_the_rings_colours_and_shows_the_dots_only_on_the_path(lab):
    doc = lab.document
    plot = lab.plot
    lab.side.setCurrentWidget(plot)
    frame = {a: QColor(style.COLORS[f"frame_{a}"]).name() for a in "xyz"}
    for seq, axes in (("ZYX", "zyx"), ("zxz", "zxz"), ("YXZ", "yxz")):
        doc.set_sequence(seq)
        pens = [c.opts["pen"] for c in plot.angle_curves]
        assert [p.color().name() for p in pens] == [frame[a] for a in axes], seq
        # the same colours as the angle rows' squares
        for i, label in enumerate(lab.controls.labels):
            assert style.COLORS[f"frame_{axes[i]}"] in label.text()
        assert [d.brush().color().name() for d in plot.now] == [frame[a] for a in axes]
        dashed = pens[2].style() == Qt.PenStyle.DashLine
        assert dashed == (axes[0] == axes[2]), seq
    # No legend over the curves, no vertical axis titles to collide: a title above each plot.
    assert plot.angle_plot.legend is None and plot.quat_plot.legend is None
    assert not plot.angle_plot.getAxis("left").labelText
    assert not plot.quat_plot.getAxis("left").labelText
    assert "Euler angles" in plot.angle_plot.titleLabel.text
    assert "quaternion" in plot.quat_plot.titleLabel.text
    # The dots mark the current angles at t only while the airplane is on the path there.
    doc.set_sequence("ZYX")
    doc.set_euler_text("E(ZYX, 10, 20, 30)")  # not the path's start
    assert not any(d.isVisible() for d in plot.now)
    plot.scrub.setValue(300)
    assert all(d.isVisible() for d in plot.now)
    t = 300 / 1000
    data = plot.angle_curves[1].getData()
    k = int(np.argmin(np.abs(data[0] - t)))
    assert plot.now[1].pos().y() == pytest.approx(data[1][k], abs=1.0)
    doc.set_angle(0, doc.angles[0] + deg(5))
    assert not any(d.isVisible() for d in plot.now)


def test_shortcut_steps_hold_their_controls_while_the_exercise_is_open(qtbot, tmp_path):
    import app
    from widgets.lessons.player import install_lesson_player

    window = app.build_main_window([])
    qtbot.addWidget(window)
    player = install_lesson_player(window, show=True, progress_dir=tmp_path / "progress")
    window.show()
    try:
        # "Extrinsic as intrinsic": typing E(xyz, 10, 20, 30) and flipping the frame would let
        # the lab do the thinking; the gimbal stays ZYX.
        player.open_step("euler-angles", 5)
        lab = window.current_lab
        controls = lab.controls
        assert not controls.sequence.isEnabled() and not controls.frame.isEnabled()
        controls.text.setText("E(xyz, 10, 20, 30)")
        controls.text.editingFinished.emit()
        assert lab.document.sequence == "ZYX" and not player.is_solved
        assert "keeps the ZYX gimbal" in controls.error.text()
        controls.text.setText("E(ZYX, 30, 20, 10)")
        controls.text.editingFinished.emit()
        assert player.is_solved
        # "A second triple": Switch to the other solution and the table's column are off.
        player.open_step("gimbal-lock", 5)
        action = lab.findChild(type(lab._actions["other"]), "actionOtherSolution")
        assert not action.isEnabled()
        action.trigger()
        row = [lab.table.view.item(r, 0).text() for r in range(24)].index("ZYX")
        lab.table._on_click(row, 6)
        assert np.allclose(np.degrees(lab.document.angles), [30, 40, 50]) and not player.is_solved
        # "Only the difference counts": β and γ stay; only α's field and slider work.
        player.open_step("gimbal-lock", 4)
        assert [f.isEnabled() for f in controls.fields] == [True, False, False]
        assert [s.isEnabled() for s in controls.sliders] == [True, False, False]
        controls.fields[0].setText("70")
        controls.fields[0].editingFinished.emit()
        assert player.result.key == "wrong_combination"
        controls.fields[0].setText("30")
        controls.fields[0].editingFinished.emit()
        assert player.is_solved
        # A text step, or the student's own document: every control is free again.
        player.open_step("gimbal-lock", 1)
        assert controls.sequence.isEnabled() and all(f.isEnabled() for f in controls.fields)
        assert action.isEnabled()
        player.open_step("gimbal-lock", 5)
        window.new_document()
        assert action.isEnabled() and controls.sequence.isEnabled()
    finally:
        for lab in window.labs.values():
            lab.undo_stack.set_clean()


@pytest.mark.parametrize("size", [(1024, 680), (1100, 720), (1280, 800)])
def test_the_view_s_labels_keep_off_each_other_the_airplane_the_banner_and_the_lines(qtbot, size):
    needs_gl()
    from state.gimbal.document import RING_RADII
    from state.gimbal.scene import (
        AXIS_LENGTHS,
        WORLD_AXIS_LENGTH,
        _first_crossing,
        _leader_points,
        keep_out_points,
    )

    info = lab_info("gimbal")
    widget = info.widget_class()(info)
    qtbot.addWidget(widget)
    widget.resize(*size)
    widget.show()
    qtbot.waitExposed(widget)
    view = widget.gl
    # The middle and inner axes' arrows reach well beyond the outer ring (y′ was hidden).
    assert min(AXIS_LENGTHS[1:]) >= RING_RADII[0] + 0.3
    poses = ("E(xyz, 90, 90, 0)", "E(ZYX, 0, 90, 0)", "E(ZYX, 40, 90, 10)", "E(ZYX, 0, 0, 0)",
             "E(ZYX, 30, 20, 10)", "E(zxz, 10, 0, 30)", "E(ZYX, -120, -90, 60)")  # fmt: skip
    for text in poses:
        widget.document.set_euler_text(text)
        QApplication.processEvents()
        d = widget.document.derived()
        labels = view.label_boxes()
        texts = [t for t, *_ in labels]
        # The world's own x, y, z name the outer ring's axis: no second "z" beside it.
        assert not set(texts) & {"x", "y", "z"}, (text, texts)
        boxes = [b for _, b, _, _ in labels]
        for i, a in enumerate(boxes):
            assert not any(a.intersects(b) for b in boxes[:i]), (text, texts[i])
        if d.locked:
            assert not any(b.intersects(view._banner_rect()) for b in boxes), text
        plane = view.project(d.scene.airplane_points)
        world = view.project(np.eye(3) * WORLD_AXIS_LENGTH * 1.1)
        lost = view.project(np.linspace(0.3, 1, 12)[:, None] * d.scene.lost_vector * 2.0)
        for t, box, _, _ in labels:
            for pts in (plane, world) + ((lost,) if d.locked and t != "lost" else ()):
                inside = (pts[:, 0] > box.left()) & (pts[:, 0] < box.right())
                inside &= (pts[:, 1] > box.top()) & (pts[:, 1] < box.bottom())
                assert not inside.any(), (text, t)
        anchors = np.array([a for _, _, a, _ in labels])
        rects = np.array([[b.left(), b.top(), b.right(), b.bottom()] for b in boxes])
        assert _first_crossing(anchors, rects, [led for *_, led in labels]) is None, text
        # A leader line never strikes through another label either way round.
        for i, (a, r) in enumerate(zip(anchors, rects)):
            line = _leader_points(a, r, labels[i][3], 16)[1:-1]
            for j, other in enumerate(rects):
                if j != i and len(line):
                    inside = (line[:, 0] > other[0] + 1) & (line[:, 0] < other[2] - 1)
                    inside &= (line[:, 1] > other[1] + 1) & (line[:, 1] < other[3] - 1)
                    assert not inside.any(), (text, texts[i], texts[j])
        assert len(keep_out_points(d.scene)) > 0
