"""The 2D canvas draws what the mathematics says: pixel checks on grabs of the real widget.

Positions are compared through the canvas's own data → pixel mapping (the ViewBox's), so a
wrong matrix, a wrong order of blocks or a misplaced item all move pixels away from where
M puts the shape.
"""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest
from PySide6.QtCore import QPoint, QPointF, Qt
from PySide6.QtGui import QColor, QImage
from PySide6.QtTest import QTest
from PySide6.QtWidgets import QVBoxLayout, QWidget

from state.notation import parse_stack
from state.workbench import Workbench
from transforms import homogeneous
from widgets import style
from widgets.workbench.canvas2d import QtCanvas2D
from widgets.workbench.canvas_layers import css_color
from widgets.workbench.vertex_table import QtVertexTable

ROTATE_ABOUT_P = "T(3,2) R(90deg) T(-3,-2)"
SHOTS = Path("/tmp/shots")


def grab_rgb(canvas: QtCanvas2D) -> np.ndarray:
    """The plot as an (h, w, 3) uint8 array, in the coordinates of ``data_to_pixel``."""
    image = canvas.plot.grab().toImage().convertToFormat(QImage.Format.Format_RGB32)
    assert image.devicePixelRatio() == 1.0
    h, w = image.height(), image.width()
    buf = np.frombuffer(image.constBits(), dtype=np.uint8, count=image.sizeInBytes())
    bgra = buf.reshape(h, image.bytesPerLine() // 4, 4)[:, :w]
    return bgra[:, :, [2, 1, 0]].astype(int)


def composite(fg: QColor, bg: QColor) -> np.ndarray:
    a = fg.alphaF()
    return np.array(
        [fg.red() * a + bg.red() * (1 - a), fg.green() * a + bg.green() * (1 - a),
         fg.blue() * a + bg.blue() * (1 - a)]
    )  # fmt: skip


def mask_of(img: np.ndarray, rgb, tol: float) -> np.ndarray:
    return np.abs(img - np.asarray(rgb, dtype=float)).max(axis=2) <= tol


def centroid(mask: np.ndarray) -> tuple[float, float]:
    ys, xs = np.nonzero(mask)
    assert len(xs) > 0, "no pixels of that colour"
    return xs.mean() + 0.5, ys.mean() + 0.5  # pixel i covers [i, i + 1)


def px(canvas: QtCanvas2D, x: float, y: float) -> np.ndarray:
    p = canvas.data_to_pixel(x, y)
    return np.array([p.x(), p.y()])


def polygon_area(verts: np.ndarray) -> float:
    x, y = verts[:, 0], verts[:, 1]
    return 0.5 * abs(np.dot(x, np.roll(y, -1)) - np.dot(y, np.roll(x, -1)))


@pytest.fixture
def workbench():
    return Workbench()


@pytest.fixture
def canvas(qtbot, workbench):
    c = QtCanvas2D(workbench)
    qtbot.addWidget(c)
    c.resize(640, 560)
    c.show()
    qtbot.waitExposed(c)
    return c


def settle(qtbot, canvas):
    canvas.fit_view()
    qtbot.wait(10)


def shape_pixels(canvas):
    fill = composite(canvas.shape_fill_color(), canvas._bg)
    return mask_of(grab_rgb(canvas), fill, 10)


def assert_shape_where_m_says(canvas, workbench, near_only=False):
    expected = homogeneous.transform_points(workbench.matrix, workbench.shape.array())
    np.testing.assert_allclose(canvas.shape_layer.polygons[0], expected, atol=1e-12)
    mask = shape_pixels(canvas)
    if near_only:
        # With intermediate shapes on a dark background, two overlapping translucent
        # fills can blend to the shape's shade elsewhere; look only around the shape.
        corners = np.array([px(canvas, *v) for v in expected])
        lo, hi = corners.min(axis=0) - 6, corners.max(axis=0) + 6
        ys, xs = np.mgrid[0 : mask.shape[0], 0 : mask.shape[1]]
        mask &= (xs >= lo[0]) & (xs <= hi[0]) & (ys >= lo[1]) & (ys <= hi[1])
    cx, cy = centroid(mask)
    target = px(canvas, *expected.mean(axis=0))  # a triangle's centroid is its vertex mean
    assert math.hypot(cx - target[0], cy - target[1]) <= 2.0, (cx, cy, target)
    # The pixels found are the whole triangle, not a stray patch of the same colour.
    scale = abs(px(canvas, 1, 0)[0] - px(canvas, 0, 0)[0])
    area = polygon_area(expected) * scale**2
    assert 0.8 * area <= mask.sum() <= 1.1 * area, (mask.sum(), area)


@pytest.mark.parametrize("text", [ROTATE_ABOUT_P, "R(90deg, 3, 2)"])
def test_rotate_about_p_is_drawn_where_m_puts_it(qtbot, canvas, workbench, text):
    workbench.set_stack_text(text)
    settle(qtbot, canvas)
    np.testing.assert_allclose(
        workbench.transformed_vertices(), [(3, 1), (3, 3), (2, 1)], atol=1e-12
    )
    assert_shape_where_m_says(canvas, workbench)


def test_shear_is_drawn_where_m_puts_it(qtbot, canvas, workbench):
    workbench.set_shape_name("triangle_shear")
    workbench.set_stack_text("Sh(1.5, 0)")
    settle(qtbot, canvas)
    np.testing.assert_allclose(
        workbench.transformed_vertices(), [(0, 0), (2, 0), (3, 2)], atol=1e-12
    )
    assert_shape_where_m_says(canvas, workbench)


def test_ghost_stays_at_the_original(qtbot, canvas, workbench):
    workbench.set_stack_text("T(5, -1)")
    settle(qtbot, canvas)
    img = grab_rgb(canvas)
    grey = mask_of(img, QColor(style.COLORS["ghost"]).getRgb()[:3], 40)
    original = workbench.shape.array()
    np.testing.assert_allclose(canvas.ghost_layer.polygons[0], original)
    ys, xs = np.nonzero(grey)
    pts = np.column_stack([xs + 0.5, ys + 0.5])

    def near(p, r):
        return np.hypot(*(pts - p).T).min() <= r

    for v in original:  # the hollow vertex markers of the ghost
        assert near(px(canvas, *v), 4.0)
    # Dashed edges: most sample points along each edge have ghost pixels next to them.
    for a, b in zip(original, np.roll(original, -1, axis=0)):
        samples = [px(canvas, *(a + (b - a) * t)) for t in np.linspace(0.1, 0.9, 17)]
        assert sum(near(s, 2.5) for s in samples) >= 0.5 * len(samples)
    # ... and nothing grey where the transformed shape went.
    for v in workbench.transformed_vertices():
        assert not near(px(canvas, *v), 3.0)


def test_vector_ignores_translation(qtbot, canvas, workbench):
    workbench.set_stack_text("T(3, 2) R(90deg)")
    workbench.add_point(2, 0, vector=True)
    settle(qtbot, canvas)
    canvas.label_layer.setVisible(False)  # its name is drawn in the same colour past the tip
    qtbot.wait(10)
    tip = workbench.transformed_points()[0]
    np.testing.assert_allclose(tip, [0, 2], atol=1e-12)  # R's linear part only
    assert canvas.vector_layer.arrows[-1][:4] == pytest.approx((0, 0, 0, 2), abs=1e-12)

    img = grab_rgb(canvas)
    # Tight: antialiased edges of the red frame arrow blend into pink-like shades.
    pink = mask_of(img, QColor(style.COLORS["vector"]).getRgb()[:3], 20)
    ys, xs = np.nonzero(pink)
    pts = np.column_stack([xs + 0.5, ys + 0.5])
    origin = px(canvas, 0, 0)
    far = pts[np.argmax(np.hypot(*(pts - origin).T))]
    assert np.hypot(*(far - px(canvas, 0, 2))) <= 3.0
    # A point (w = 1) would have gone to M·(2, 0, 1) = (3, 4); no arrow reaches there.
    assert np.hypot(*(pts - px(canvas, 3, 4)).T).min() > 20


def test_point_moves_with_translation(qtbot, canvas, workbench):
    workbench.set_stack_text("T(3, 2) R(90deg)")
    workbench.add_point(2, 0)
    np.testing.assert_allclose(workbench.transformed_points()[0], [3, 4], atol=1e-12)
    dots = [d for d in canvas.dot_layer.dots if d[2] == QColor(style.COLORS["point"])]
    assert (dots[0][0], dots[0][1]) == pytest.approx((3, 4))


def test_moved_frame_and_hover_text(qtbot, canvas, workbench):
    workbench.set_stack_text(ROTATE_ABOUT_P)
    settle(qtbot, canvas)
    x_arrow, y_arrow = canvas.frame_layer.arrows[-2:]
    # M·O = (5, -1); M·e_x − M·O = (0, 1); M·e_y − M·O = (−1, 0)
    assert x_arrow[:4] == pytest.approx((5, -1, 5, 0), abs=1e-12)
    assert y_arrow[:4] == pytest.approx((5, -1, 4, -1), abs=1e-12)
    img = grab_rgb(canvas)
    red = mask_of(img, QColor(style.COLORS["frame_x"]).getRgb()[:3], 40)
    ys, xs = np.nonzero(red)
    mid = px(canvas, 5, -0.5)
    assert np.hypot(xs + 0.5 - mid[0], ys + 0.5 - mid[1]).min() <= 2.0
    assert canvas.hover_text("shape", 0) == "A' = (3, 1)"
    assert canvas.hover_text("ghost", 1) == "B = (4, 2)"


def test_hover_label_follows_the_mouse(qtbot, canvas, workbench):
    workbench.set_stack_text(ROTATE_ABOUT_P)
    settle(qtbot, canvas)
    canvas._on_mouse_moved(canvas.view_box.mapViewToScene(QPointF(3.0, 1.02)))
    assert [lb[2] for lb in canvas.hover_layer.labels] == ["A' = (3, 1)"]
    canvas._on_mouse_moved(canvas.view_box.mapViewToScene(QPointF(0.5, -3.0)))
    assert canvas.hover_layer.labels == []


def test_intermediate_shapes_in_fading_colours(qtbot, canvas, workbench):
    workbench.set_stack_text(ROTATE_ABOUT_P)
    settle(qtbot, canvas)
    without = grab_rgb(canvas)
    workbench.update_settings(show_intermediates=True)
    qtbot.wait(10)
    steps = workbench.intermediate_vertices()
    layers = canvas.intermediate_layer.polygons
    # After block 1 and after blocks 1–2; after all three it is the shape itself.
    assert len(layers) == 2
    for got, want in zip(layers, steps[:2]):
        np.testing.assert_allclose(got, want)
    changed = np.abs(grab_rgb(canvas) - without).max(axis=2) > 12
    ys, xs = np.nonzero(changed)
    pts = np.column_stack([xs + 0.5, ys + 0.5])
    for verts in steps[:2]:
        for a, b in zip(verts, np.roll(verts, -1, axis=0)):
            samples = [px(canvas, *(a + (b - a) * t)) for t in np.linspace(0.1, 0.9, 9)]
            hits = [np.hypot(*(pts - p).T).min() <= 1.5 for p in samples]
            assert sum(hits) >= 7, (a, b)
    colors = {layer_pen.color().rgba() for _, layer_pen, _ in canvas.intermediate_layer._entries}
    assert len(colors) == 2  # each step its own colour

    # Scrubbing back to step 1 shows the final shape as an intermediate instead.
    workbench.set_step(1)
    assert len(canvas.intermediate_layer.polygons) == 2
    np.testing.assert_allclose(canvas.intermediate_layer.polygons[-1], steps[2])
    workbench.update_settings(show_intermediates=False)
    assert canvas.intermediate_layer.polygons == []


def test_view_fits_and_resets(qtbot, canvas, workbench):
    workbench.set_stack_text("T(30, 20)")
    view = canvas.view_box.viewRect()
    assert view.contains(canvas.content_rect()), "the content left the view, so it refits"
    canvas.view_box.translateBy(x=100, y=100)
    assert not canvas.view_box.viewRect().contains(canvas.content_rect())
    canvas.activateWindow()  # shortcuts fire in the active window only (xcb is strict)
    qtbot.waitUntil(canvas.isActiveWindow, timeout=2000)
    canvas.plot.setFocus()
    QTest.keyClick(canvas.plot, Qt.Key.Key_Home)
    assert canvas.view_box.viewRect().contains(canvas.content_rect())
    canvas.view_box.translateBy(x=100, y=100)
    canvas.reset_button.click()
    assert canvas.view_box.viewRect().contains(canvas.content_rect())
    canvas.view_box.translateBy(x=100, y=100)
    centre = canvas.plot.viewport().rect().center()
    QTest.mouseDClick(canvas.plot.viewport(), Qt.MouseButton.LeftButton, pos=centre)
    assert canvas.view_box.viewRect().contains(canvas.content_rect())


def test_small_edits_do_not_move_the_view(qtbot, canvas, workbench):
    workbench.set_stack_text("R(10deg)")
    settle(qtbot, canvas)
    before = canvas.view_box.viewRect()
    workbench.set_block_param(0, 0, "11deg")
    assert canvas.view_box.viewRect() == before


def drag(qtbot, canvas, start: np.ndarray, end: np.ndarray):
    """A real mouse drag on the plot's viewport, in small steps as a hand would."""
    vp = canvas.plot.viewport()
    s = QPoint(int(round(start[0])), int(round(start[1])))
    QTest.mouseMove(vp, s)
    QTest.mousePress(vp, Qt.MouseButton.LeftButton, Qt.KeyboardModifier.NoModifier, s)
    for t in np.linspace(0, 1, 12)[1:]:
        # pyqtgraph drops mouse moves closer than 10 ms apart (its mouseRateLimit).
        qtbot.wait(12)
        p = start + (end - start) * t
        QTest.mouseMove(vp, QPoint(int(round(p[0])), int(round(p[1]))))
    qtbot.wait(12)
    e = QPoint(int(round(end[0])), int(round(end[1])))
    QTest.mouseRelease(vp, Qt.MouseButton.LeftButton, Qt.KeyboardModifier.NoModifier, e)


def test_drag_ghost_vertex_is_one_undo_step(qtbot, canvas, workbench):
    workbench.set_stack_text(ROTATE_ABOUT_P)
    settle(qtbot, canvas)
    undo_depth = len(workbench.undo_stack)
    view_before = canvas.view_box.viewRect()
    drag(qtbot, canvas, px(canvas, 2, 2), px(canvas, 1, 1))
    assert workbench.shape.vertices[0] == pytest.approx((1, 1), abs=0.051)
    assert workbench.shape.vertices[1:] == ((4.0, 2.0), (2.0, 3.0))
    assert len(workbench.undo_stack) == undo_depth + 1
    assert canvas.view_box.viewRect().contains(canvas.content_rect())
    assert workbench.undo_stack.undo()
    assert workbench.shape.vertices[0] == (2.0, 2.0)
    assert canvas.view_box.viewRect() == view_before


def test_drag_elsewhere_pans(qtbot, canvas, workbench):
    settle(qtbot, canvas)
    before = canvas.view_box.viewRect()
    drag(qtbot, canvas, px(canvas, -0.5, 0.6), px(canvas, 0.5, 1.2))
    assert canvas.view_box.viewRect() != before
    assert workbench.shape.vertices == ((2.0, 2.0), (4.0, 2.0), (2.0, 3.0))


def test_drag_transformed_vertex_moves_the_original_through_the_inverse(canvas, workbench):
    workbench.set_stack_text(ROTATE_ABOUT_P)
    workbench.update_settings(show_ghost=False)
    depth = len(workbench.undo_stack)
    assert canvas.begin_vertex_drag("shape", 0)
    for x in np.linspace(3, 4, 5):
        canvas.drag_vertex_to(x, 1.0)
    canvas.end_vertex_drag()
    np.testing.assert_allclose(workbench.transformed_vertices()[0], [4, 1], atol=1e-12)
    assert workbench.shape.vertices[0] == pytest.approx((2, 1), abs=1e-12)  # M⁻¹·(4, 1)
    assert len(workbench.undo_stack) == depth + 1
    workbench.undo_stack.undo()
    assert workbench.shape.vertices[0] == (2.0, 2.0)


def test_singular_matrix_refuses_transformed_drag(canvas, workbench):
    workbench.set_stack_text("S(1, 0)")
    assert not canvas.begin_vertex_drag("shape", 0)
    assert "cannot be dragged" in canvas.hover_text("shape", 0)
    assert canvas.begin_vertex_drag("ghost", 0)  # the original is still free to move
    canvas.end_vertex_drag()


def test_shape_chooser_and_palette_change(qtbot, canvas, workbench):
    chooser = canvas.shape_chooser
    assert chooser.objectName() == "shapeChooser"
    chooser.setCurrentIndex(chooser.findData("letter_f"))
    assert workbench.shape.name == "letter_f"
    assert len(canvas.shape_layer.polygons[0]) == 10
    workbench.move_vertex(0, 0.1, 0)
    assert chooser.currentData() is None  # shown as "Edited shape"
    workbench.undo_stack.undo()
    assert chooser.currentData() == "letter_f"

    canvas.setPalette(style.dark_palette())
    qtbot.wait(10)
    img = grab_rgb(canvas)
    dark_bg = style.bg(style.dark_palette())
    most = np.median(img.reshape(-1, 3), axis=0)  # the background covers most of the plot
    assert np.abs(most - [dark_bg.red(), dark_bg.green(), dark_bg.blue()]).max() <= 3


def test_toggles_follow_and_write_settings(canvas, workbench):
    button = canvas.findChild(QWidget, "showIntermediatesButton")
    button.click()
    assert workbench.settings.show_intermediates
    workbench.update_settings(show_ghost=False)
    assert not canvas.findChild(QWidget, "showGhostButton").isChecked()
    assert canvas.ghost_layer.polygons == []


def test_vertex_table_marks_bad_input_and_keeps_the_last_value(qtbot, workbench):
    table = QtVertexTable(workbench)
    qtbot.addWidget(table)
    assert table.objectName() == "vertexTable"
    workbench.set_stack_text(ROTATE_ABOUT_P)
    assert table.table.item(0, 2).text() == "3" and table.table.item(0, 3).text() == "1"
    table.table.item(0, 0).setText("two")
    assert table.is_marked(0, 0)
    assert "last valid value" in table.table.item(0, 0).toolTip()
    assert workbench.shape.vertices[0] == (2.0, 2.0)
    table.table.item(0, 0).setText("sqrt(2)")
    assert not table.is_marked(0, 0)
    assert workbench.shape.vertices[0] == pytest.approx((math.sqrt(2), 2.0))
    workbench.undo_stack.undo()
    assert table.table.item(0, 0).text() == "2"

    table.point_x.setText("2")
    table.point_y.setText("0")
    table.add_vector_button.click()
    table.point_x.setText("1/0")
    table.add_point_button.click()
    assert table.point_x.property("invalid")
    assert len(workbench.points) == 1 and workbench.points[0].is_vector
    assert "v1'" in table.point_list.item(0).text()
    table.point_x.setText("1")
    table.add_point_button.click()
    assert len(workbench.points) == 2 and not table.point_x.property("invalid")
    table.point_list.setCurrentRow(0)
    table.remove_point_button.click()
    assert [p.is_vector for p in workbench.points] == [False]

    table.add_vertex_button.click()
    assert len(workbench.shape.vertices) == 4
    table.remove_vertex_button.click()
    assert len(workbench.shape.vertices) == 3


def test_screenshots_light_and_dark(qtbot, workbench):
    """Light and dark screenshots of the lecture's example with its intermediate shapes."""
    from widgets.common.step_controls import QtStepControls

    SHOTS.mkdir(parents=True, exist_ok=True)
    workbench.set_stack_text(ROTATE_ABOUT_P)
    workbench.update_settings(show_intermediates=True)
    workbench.add_point(2, 0, vector=True)
    for theme in ("light", "dark"):
        box = QWidget()
        qtbot.addWidget(box)
        if theme == "dark":
            box.setPalette(style.dark_palette())
        layout = QVBoxLayout(box)
        canvas = QtCanvas2D(workbench)
        layout.addWidget(canvas, 1)
        layout.addWidget(QtStepControls(workbench))
        box.resize(820, 690)
        box.show()
        qtbot.waitExposed(box)
        canvas.fit_view()
        qtbot.wait(20)
        path = SHOTS / f"canvas_{theme}.png"
        assert box.grab().save(str(path))
        assert path.stat().st_size > 10_000
        assert canvas._dark == (theme == "dark")
        assert_shape_where_m_says(canvas, workbench, near_only=True)


def test_colour_strings_in_web_order():
    c = css_color("#1f77b440")
    assert (c.red(), c.green(), c.blue(), c.alpha()) == (0x1F, 0x77, 0xB4, 0x40)
    assert css_color("#8c8c8c").alpha() == 255


def test_a_deleted_canvas_stops_listening(qtbot, workbench):
    import shiboken6

    box = QWidget()
    canvas = QtCanvas2D(workbench, parent=box)
    table = QtVertexTable(workbench, parent=box)
    shiboken6.delete(box)
    assert not shiboken6.isValid(canvas) and not shiboken6.isValid(table)
    workbench.set_stack_text("R(30deg)")  # would raise "Internal C++ object already deleted"
    workbench.move_vertex(0, 1, 1)


# ---- the view follows the content both ways ------------------------------------------------


def shape_box(canvas) -> tuple[int, int]:
    """Width and height in pixels of the transformed shape's fill as grabbed."""
    ys, xs = np.nonzero(shape_pixels(canvas))
    assert len(xs), "the shape is not on screen"
    return xs.max() - xs.min() + 1, ys.max() - ys.min() + 1


@pytest.mark.parametrize("far", ["T(100, 100)", "T(1e12, 1e12)", "S(1e12)"])
def test_view_zooms_back_in_when_the_content_shrinks(qtbot, qtlog, capfd, canvas, workbench, far):
    import warnings

    with warnings.catch_warnings():
        warnings.simplefilter("error", RuntimeWarning)  # numpy overflow must not escape
        workbench.set_stack_text(far)
        qtbot.wait(10)
        canvas.plot.grab()
        view = canvas.view_box.viewRect()
        # The view grew to show the far content, but never past the clamp: finite and sane.
        assert all(math.isfinite(v) for v in (view.left(), view.top(), view.width()))
        assert max(abs(view.left()), abs(view.right()), abs(view.top()), abs(view.bottom())) < 1e13
        assert view.contains(QPointF(0, 0))
        workbench.set_stack_text("T(-2, 1)")
        qtbot.wait(10)
        w, h = shape_box(canvas)
    assert w > 40 and h > 40, (w, h)
    assert canvas.view_box.viewRect().contains(canvas.content_rect())
    assert_shape_where_m_says(canvas, workbench)
    assert "Warning" not in capfd.readouterr().err
    assert not [r for r in qtlog.records if "NaN" in r.message or "inf" in r.message]


def test_overflowing_vertices_are_left_out_quietly(qtbot, qtlog, capfd, canvas, workbench):
    import warnings

    workbench.update_settings(show_intermediates=True)
    with warnings.catch_warnings():
        warnings.simplefilter("error", RuntimeWarning)
        # The document refuses such a stack from the student; the canvas must still cope
        # with whatever a document holds (a file from elsewhere, a future block).
        workbench._set_stack(parse_stack("R(45deg) S(1e308)", dim=2))  # x' overflows
        workbench.set_step(1.5)
        workbench.set_step(None)
        canvas.plot.grab()
        view = canvas.view_box.viewRect()
    assert all(math.isfinite(v) for v in (view.left(), view.top(), view.width(), view.height()))
    assert view.width() < 1e13
    assert all(np.isfinite(d[:2]).all() for d in canvas.dot_layer.dots)
    assert all(np.isfinite(lb[:2]).all() for lb in canvas.label_layer.labels)
    assert "Warning" not in capfd.readouterr().err
    assert not [r for r in qtlog.records if "NaN" in r.message]


def test_small_changes_keep_the_view_hysteresis(qtbot, canvas, workbench):
    workbench.set_stack_text("S(3)")
    settle(qtbot, canvas)
    before = canvas.view_box.viewRect()
    workbench.set_stack_text("S(2.6)")  # a little smaller: still well in view, no refit
    assert canvas.view_box.viewRect() == before
    workbench.set_stack_text("S(2.9)")
    assert canvas.view_box.viewRect() == before


def test_the_view_fits_again_when_the_content_shrinks_back(qtbot, canvas, workbench):
    # A student drags S(1) up to S(3) and back: the triangle must not stay a third of its
    # size until Reset view.
    workbench.set_stack_text("S(1)")
    settle(qtbot, canvas)
    fitted = shape_box(canvas)
    workbench.set_stack_text("S(3)")
    for k in (2.5, 2, 1.5, 1):
        workbench.set_block_param(0, 0, str(k), merge_key="slider")
    workbench.undo_stack.end_merge()
    qtbot.waitUntil(lambda: shape_box(canvas)[0] > 0.9 * fitted[0], timeout=2000)
    assert abs(shape_box(canvas)[1] - fitted[1]) <= 3


def test_the_view_fits_again_after_play(qtbot, canvas, workbench):
    from widgets.common.step_controls import QtStepControls

    controls = QtStepControls(workbench)
    qtbot.addWidget(controls)
    # A full turn sweeps a circle around the origin and ends where it began: the view grows
    # while it plays and must come back to the triangle afterwards.
    workbench.set_stack_text("R(360deg)")
    workbench.update_settings(seconds_per_block=0.3)
    settle(qtbot, canvas)
    fitted = canvas.view_box.viewRect()
    controls.play()
    qtbot.waitUntil(lambda: canvas.view_box.viewRect().width() > 1.5 * fitted.width(), timeout=3000)
    qtbot.waitUntil(lambda: not controls.playing, timeout=3000)
    assert workbench.step is None
    after = canvas.view_box.viewRect()
    assert after.width() == pytest.approx(fitted.width(), rel=0.02)


def test_the_view_stays_where_the_student_put_it(qtbot, canvas, workbench):
    workbench.set_stack_text("S(3)")
    settle(qtbot, canvas)
    canvas.view_box.scaleBy((1.5, 1.5))
    canvas.view_box.sigRangeChangedManually.emit([True, True])  # as a wheel turn does
    chosen = canvas.view_box.viewRect()
    workbench.set_stack_text("S(1)")
    assert canvas.view_box.viewRect() == chosen, "a zoomed or panned view is the student's"
    canvas.fit_view()  # Reset view: automatic again
    workbench.set_stack_text("S(3)")
    workbench.set_stack_text("S(1)")
    assert canvas.view_box.viewRect().width() < 0.6 * chosen.width()


def test_a_drag_does_not_refit_until_it_ends(qtbot, canvas, workbench):
    workbench.set_stack_text("R(10deg)")
    settle(qtbot, canvas)
    before = canvas.view_box.viewRect()
    for deg in range(11, 16):  # a slider dragged by a few degrees: nothing moves
        workbench.set_block_param(0, 0, f"{deg}deg", merge_key="slider")
    assert canvas.view_box.viewRect() == before
    workbench.undo_stack.end_merge()
    qtbot.wait(400)
    assert canvas.view_box.viewRect() == before

    workbench.set_stack_text("T(100, 100)")
    grown = canvas.view_box.viewRect()
    assert grown.contains(canvas.content_rect())
    for x, y in ((60, 50), (20, 10), (5, 3), (-2, 1)):  # dragged back: the view stays put
        workbench.set_stack_text(f"T({x}, {y})", merge_key="drag")
        assert canvas.view_box.viewRect() == grown
    assert shape_box(canvas)[0] < 40  # a small triangle in a big view, for now
    workbench.undo_stack.end_merge()  # release: the view refits on its own
    qtbot.waitUntil(lambda: canvas.view_box.viewRect() != grown, timeout=2000)
    w, h = shape_box(canvas)
    assert w > 40 and h > 40
    assert canvas.view_box.viewRect().contains(canvas.content_rect())


def test_undo_of_a_far_move_zooms_back_in(qtbot, canvas, workbench):
    workbench.set_stack_text("T(-2, 1)")
    settle(qtbot, canvas)
    before = canvas.view_box.viewRect()
    workbench.set_stack_text("T(100, 100)")
    assert canvas.view_box.viewRect() != before
    workbench.undo_stack.undo()
    after = canvas.view_box.viewRect()
    assert after.width() == pytest.approx(before.width(), rel=1e-6)
    assert min(shape_box(canvas)) > 40


# ---- labels of vertices that did not move ---------------------------------------------------


def rects_overlap(placed) -> list[tuple[str, str]]:
    out = []
    for i, (a, ta, _) in enumerate(placed):
        for b, tb, _ in placed[i + 1 :]:
            if a.intersects(b):
                out.append((ta, tb))
    return out


def test_a_vertex_on_its_original_has_one_label(qtbot, canvas, workbench):
    settle(qtbot, canvas)  # the identity: every A' lies on its A
    placed = canvas.label_layer.placed()
    texts = [t for _, t, _ in placed]
    assert {"A = A'", "B = B'", "C = C'"} <= set(texts)
    assert not {"A", "A'", "B", "B'", "C", "C'"} & set(texts)
    assert rects_overlap(placed) == []

    workbench.set_stack_text("T(1, 0)")  # A' = (3, 2) lands on B's neighbour, not on A
    settle(qtbot, canvas)
    texts = [t for _, t, _ in canvas.label_layer.placed()]
    assert {"A", "A'", "B", "B'", "C", "C'"} <= set(texts)
    assert "A = A'" not in texts

    workbench.set_stack_text("R(180deg, 2, 2)")  # only A is a fixed point
    settle(qtbot, canvas)
    placed = canvas.label_layer.placed()
    texts = [t for _, t, _ in placed]
    assert "A = A'" in texts and {"B", "B'", "C", "C'"} <= set(texts)
    assert rects_overlap(placed) == []


def test_reason_of_a_singular_matrix_in_czech(qtbot, workbench):
    from state import i18n

    i18n.set_language("cs")
    canvas = QtCanvas2D(workbench)
    qtbot.addWidget(canvas)
    workbench.set_stack_text("S(1, 0)")
    text = canvas.hover_text("shape", 0)
    assert "transformovaný vrchol nelze táhnout" in text
    assert "faktor měřítka sy je 0" in text and "collapses" not in text


# ---- the vertex table explains what it refused ----------------------------------------------


def cell_pixels(table: QtVertexTable, row: int, col: int) -> np.ndarray:
    grid = table.table
    rect = grid.visualItemRect(grid.item(row, col))
    image = grid.viewport().grab(rect).toImage().convertToFormat(QImage.Format.Format_RGB32)
    h, w = image.height(), image.width()
    buf = np.frombuffer(image.constBits(), dtype=np.uint8, count=image.sizeInBytes())
    return buf.reshape(h, image.bytesPerLine() // 4, 4)[:, :w, [2, 1, 0]].astype(int)


@pytest.mark.parametrize(
    ("text", "reason"), [("abc", "unknown name 'abc'"), ("1e999", "too large")]
)
def test_a_refused_cell_reverts_and_says_why(qtbot, workbench, text, reason):
    table = QtVertexTable(workbench)
    qtbot.addWidget(table)
    table.resize(360, 420)
    table.show()
    qtbot.waitExposed(table)
    error = table.findChild(QWidget, "vertexError")
    assert error is not None and not error.isVisible()

    table.table.item(0, 0).setText(text)
    assert table.table.item(0, 0).text() == "2"  # the value in force, not the bad text
    assert workbench.shape.vertices[0] == (2.0, 2.0)
    assert table.is_marked(0, 0)
    assert error.isVisible()
    assert reason in error.text() and "A, x" in error.text() and "(2)" in error.text()
    assert "column" not in error.text()

    # The mark shows on a selected cell too (the selection paints over a background).
    table.table.setFocus()
    table.table.setCurrentCell(0, 0)
    qtbot.wait(10)
    red = QColor(style.COLORS["error"]).getRgb()[:3]
    assert mask_of(cell_pixels(table, 0, 0), red, 40).sum() >= 20
    table.table.setCurrentCell(1, 0)  # a selected cell without a mark has no red in it
    qtbot.wait(10)
    assert mask_of(cell_pixels(table, 1, 0), red, 40).sum() == 0

    table.table.item(0, 0).setText("2.5")
    assert not table.is_marked(0, 0) and not error.isVisible()
    assert workbench.shape.vertices[0] == (2.5, 2.0)


def test_point_fields_say_why_in_words(qtbot, workbench):
    table = QtVertexTable(workbench)
    qtbot.addWidget(table)
    table.show()
    qtbot.waitExposed(table)
    error = table.findChild(QWidget, "pointError")
    assert error is not None and not error.isVisible()
    table.point_x.setText("1/0")
    table.point_y.setText("abc")
    table.add_point_button.click()
    assert workbench.points == ()
    assert error.isVisible()
    assert "x: division by zero" in error.text() and "y: unknown name 'abc'" in error.text()
    table.point_y.clear()
    QTest.keyClicks(table.point_y, "2")  # fixing a field re-checks it as you type
    assert "y:" not in error.text() and error.isVisible()
    table.point_x.clear()
    QTest.keyClicks(table.point_x, "1")
    assert not error.isVisible() and not table.point_x.property("invalid")
    table.add_point_button.click()
    assert [(p.x, p.y) for p in workbench.points] == [(1.0, 2.0)]


def test_screenshot_after_the_view_fix(qtbot, canvas, workbench):
    SHOTS.mkdir(parents=True, exist_ok=True)
    workbench.set_stack_text("T(100, 100)")
    workbench.set_stack_text("T(-2, 1)")
    qtbot.wait(20)
    path = SHOTS / "canvas_fix.png"
    assert canvas.grab().save(str(path))
    assert min(shape_box(canvas)) > 40


def test_refused_cell_reason_in_czech(qtbot, workbench):
    from state import i18n

    i18n.set_language("cs")
    table = QtVertexTable(workbench)
    qtbot.addWidget(table)
    table.table.item(1, 1).setText("1e999")
    error = table.findChild(QWidget, "vertexError")
    assert not error.isHidden()
    assert "příliš velké" in error.text() and "platí dosavadní hodnota (2)" in error.text()
    assert table.table.item(1, 1).text() == "2"


# ---- an exercise's target --------------------------------------------------------------------


def _target_pixels(canvas) -> np.ndarray:
    return mask_of(grab_rgb(canvas), np.array(canvas._target_color.getRgb()[:3]), 40)


@pytest.mark.parametrize("theme", ["light", "dark"])
def test_the_target_is_drawn_where_the_goal_puts_it(qtbot, workbench, theme):
    from state.workbench.lesson import Target
    from widgets.style import dark_palette

    host = QWidget()
    if theme == "dark":
        host.setPalette(dark_palette())
    qtbot.addWidget(host)
    canvas = QtCanvas2D(workbench, host)
    QVBoxLayout(host).addWidget(canvas)
    host.resize(640, 560)
    host.show()
    qtbot.waitExposed(host)
    goal = [(3.0, 1.0), (3.0, 3.0), (2.0, 1.0)]
    canvas.set_target(Target(vertices=tuple(goal), vertex_labels=("A′", "B′", "C′")))
    qtbot.wait(10)
    mask = _target_pixels(canvas)
    assert mask.sum() > 60, "the dashed outline and its rings are drawn"
    # A ring around every target vertex: target-coloured pixels 4-7 px from its centre.
    for x, y in goal:
        cx, cy = px(canvas, x, y)
        ys, xs = np.nonzero(mask)
        d = np.hypot(xs + 0.5 - cx, ys + 0.5 - cy)
        assert ((d > 3.5) & (d < 7.5)).sum() >= 8, (x, y)
    # Along each edge (dashed: some of the points on it, not all).
    for (x0, y0), (x1, y1) in zip(goal, goal[1:] + goal[:1]):
        hits = 0
        for t in np.linspace(0.2, 0.8, 13):
            cx, cy = px(canvas, x0 + t * (x1 - x0), y0 + t * (y1 - y0))
            window = mask[int(cy) - 2 : int(cy) + 3, int(cx) - 2 : int(cx) + 3]
            hits += bool(window.any())
        assert hits >= 6, ((x0, y0), (x1, y1), hits)
    # Nothing of that colour far from the target (the shape, axes and grid are other colours).
    lo = np.min([px(canvas, *p) for p in goal], axis=0) - 40
    hi = np.max([px(canvas, *p) for p in goal], axis=0) + 40
    ys, xs = np.nonzero(mask)
    outside = (xs < lo[0]) | (xs > hi[0]) | (ys < lo[1]) | (ys > hi[1])
    assert outside.sum() == 0
    texts = [t for _, t, _ in canvas.label_layer.placed()]
    assert {"A'", "B'", "C'"} <= set(texts)
    # The initial view holds the shape and the target together.
    view = canvas.view_box.viewRect()
    for x, y in goal + [tuple(v) for v in workbench.shape.array()]:
        assert view.contains(QPointF(x, y)), (x, y)
    canvas.set_target(None)
    qtbot.wait(10)
    assert _target_pixels(canvas).sum() == 0


def test_the_view_fits_a_far_target_and_the_shape(qtbot, canvas, workbench):
    from state.workbench.lesson import Target

    far = ((-9.0, -7.0), (-7.0, -7.0), (-9.0, -6.0))
    before = canvas.view_box.viewRect()
    assert not before.contains(QPointF(-9, -7))
    canvas.set_target(Target(vertices=far, vertex_labels=("A′", "B′", "C′")))
    view = canvas.view_box.viewRect()
    for x, y in far + tuple(tuple(v) for v in workbench.shape.array()):
        assert view.contains(QPointF(x, y)), (x, y)
    # The shape landing on the target leaves one label per vertex, not two.
    workbench.set_stack_text("T(-11, -9)")
    texts = [t for _, t, _ in canvas.label_layer.placed()]
    assert texts.count("A'") == 1 and texts.count("B'") == 1


def test_a_target_of_named_points(qtbot, canvas, workbench):
    from state.workbench.lesson import Target

    workbench.add_point(1, 1)
    canvas.set_target(Target(points=((3.0, 2.0),), point_labels=("P′",)))
    qtbot.wait(10)
    cx, cy = px(canvas, 3, 2)
    mask = _target_pixels(canvas)
    ys, xs = np.nonzero(mask)
    d = np.hypot(xs + 0.5 - cx, ys + 0.5 - cy)
    assert ((d > 3.5) & (d < 7.5)).sum() >= 8
    assert "P'" in [t for _, t, _ in canvas.label_layer.placed()]


@pytest.mark.parametrize(
    "stack", ["", "T(1, 0)", "R(45deg)", "R(90deg)", "S(2, 1)", "T(-2, -1)", "Sh(1.5, 0)"]
)
def test_labels_stay_inside_the_view_and_apart(qtbot, workbench, stack):
    # A small canvas, as in a lesson: "B = B'" at the right edge was cut to "B =", and the
    # frame's y' sat on "A = A'".
    canvas = QtCanvas2D(workbench)
    qtbot.addWidget(canvas)
    canvas.resize(300, 330)
    canvas.show()
    qtbot.waitExposed(canvas)
    workbench.set_stack_text(stack)
    settle(qtbot, canvas)
    layer = canvas.label_layer
    placed = layer.placed()
    vb = layer.getViewBox()
    bounds = vb.mapRectToDevice(vb.boundingRect()).adjusted(2, 2, -2, -2)
    assert bounds is not None and placed
    outside = [text for rect, text, _ in placed if not bounds.contains(rect)]
    assert outside == [], (stack, outside)
    assert rects_overlap(placed) == [], stack
    # ... and what is painted is what placed() says: the whole text of B = B' is there.
    texts = [text for _, text, _ in placed]
    assert any(t.startswith("B") for t in texts)


def test_a_label_that_would_cover_another_turns_aside():
    from PySide6.QtCore import QRectF
    from PySide6.QtGui import QColor, QTransform

    from widgets.workbench.canvas_layers import LabelLayer

    layer = LabelLayer(1)
    # Two points a few pixels apart pushing their labels the same way.
    layer.set_labels(
        [
            (0.0, 0.0, "y'", QColor("green"), 0.0, 1.0),
            (0.3, 0.0, "A = A'", QColor("black"), 0.0, 1.0),
        ]
    )
    t = QTransform.fromTranslate(100, 100).scale(10, -10)
    placed = layer.placed(t, QRectF(0, 0, 400, 400))
    assert rects_overlap(placed) == []
    # Near the view's right edge a label moves in rather than being cut.
    layer.set_labels([(39.5, 0.0, "B = B'", QColor("black"), 1.0, 0.0)])
    ((rect, _, _),) = layer.placed(t, QRectF(0, 0, 500, 400))
    assert rect.right() <= 500
