"""The OpenGL view: pixels where the camera's projection says, the arcball under real mouse
events, keys, the overlay, and meshes that are never rebuilt for a camera move.

GL tests skip only on the offscreen platform (no OpenGL there); under Xvfb + Mesa (the tests'
default, and CI) they all run.
"""

from __future__ import annotations

import gc
import math
import os
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
import shiboken6
from PySide6.QtCore import QPoint, QPointF, Qt
from PySide6.QtGui import QColor, QGuiApplication, QImage, QVector3D, QWheelEvent
from PySide6.QtTest import QTest
from PySide6.QtWidgets import QApplication, QVBoxLayout, QWidget

from state import i18n
from state.camera import Camera, CameraDrag
from transforms import matrices3d as m3
from transforms import meshes
from transforms import quaternion as Q
from widgets.common import gl_view
from widgets.common.gl_view import (
    TURN_STEP,
    ZOOM_STEP,
    QtGLView,
    QtNoOpenGL,
    from_qmatrix,
    opengl_available,
    qmatrix,
)

ROOT = Path(__file__).resolve().parents[2]
W, H = 400, 300
RED = (0.9, 0.1, 0.1, 1.0)
GREEN = (0.1, 0.8, 0.1, 1.0)


def needs_gl():
    if QGuiApplication.platformName() == "offscreen":
        pytest.skip("the offscreen platform has no OpenGL")


@pytest.fixture
def make_view(qtbot):
    needs_gl()
    views = []

    def make(camera=None, size=(W, H), **kw):
        view = QtGLView(camera or Camera.preset("front", distance=4.0), **kw)
        view.resize(*size)
        view.show()
        qtbot.waitExposed(view)
        views.append(view)
        return view

    yield make
    for view in views:  # pyqtgraph caches shaders per process: never leave a view behind
        if shiboken6.isValid(view):  # a view inside a closed window went with it
            view.close()
            view.deleteLater()
    QApplication.processEvents()


def grab(view: QtGLView) -> np.ndarray:
    image = view.grabFramebuffer().convertToFormat(QImage.Format.Format_RGB32)
    assert not image.isNull() and image.devicePixelRatio() == 1.0
    h, w = image.height(), image.width()
    buf = np.frombuffer(image.constBits(), dtype=np.uint8, count=image.sizeInBytes())
    return buf.reshape(h, image.bytesPerLine() // 4, 4)[:, :w, [2, 1, 0]].astype(int)


def reddish(img):
    return (img[..., 0] > 120) & (img[..., 1] < 70) & (img[..., 2] < 70)


def greenish(img):
    return (img[..., 1] > 120) & (img[..., 0] < 80) & (img[..., 2] < 80)


def centroid(mask):
    ys, xs = np.nonzero(mask)
    assert len(xs) > 20, "hardly any pixels of that colour"
    return np.array([xs.mean() + 0.5, ys.mean() + 0.5])


def angle_between(q0, q1) -> float:
    return Q.to_axis_angle(Q.qmul(q1, Q.conjugate(q0)))[1]


def drag(view, points, button=Qt.MouseButton.LeftButton, mods=Qt.KeyboardModifier.NoModifier):
    QTest.mousePress(view, button, mods, QPoint(*points[0]))
    for p in points[1:]:
        QTest.mouseMove(view, QPoint(*p))
    QTest.mouseRelease(view, button, mods, QPoint(*points[-1]))


# ------------------------------------------------------------------------------------------
# Without OpenGL


def test_opengl_is_available_here_unless_offscreen(qapp):
    ok, reason = opengl_available()
    if QGuiApplication.platformName() == "offscreen":
        assert not ok and "offscreen" in reason
    else:
        assert ok and reason == ""


def test_offscreen_says_no_opengl_and_the_notice_explains_how_to_get_it():
    # A fresh interpreter on the offscreen platform: no GL view is ever created there.
    code = (
        "from PySide6.QtWidgets import QApplication\n"
        "app = QApplication([])\n"
        "from widgets.common.gl_view import opengl_available, QtNoOpenGL\n"
        "ok, reason = opengl_available()\n"
        "w = QtNoOpenGL(reason)\n"
        "print(ok, '|', reason, '|', w.label.text().replace(chr(10), ' '))\n"
    )
    env = dict(os.environ, QT_QPA_PLATFORM="offscreen")
    out = subprocess.run(
        [sys.executable, "-c", code], cwd=ROOT, env=env, capture_output=True, text=True, timeout=60
    )
    assert out.returncode == 0, out.stderr
    ok, reason, text = (s.strip() for s in out.stdout.strip().splitlines()[-1].split("|"))
    assert ok == "False"
    assert "offscreen" in reason
    assert "xvfb-run -a python app.py" in text and reason in text


def test_the_notice_speaks_czech(qtbot):
    i18n.set_language("cs")
    notice = QtNoOpenGL("platforma Qt „offscreen“ nemá OpenGL")
    qtbot.addWidget(notice)
    assert notice.objectName() == "noOpenGL"
    assert "potřebuje OpenGL" in notice.label.text()
    assert "xvfb-run -a python app.py" in notice.label.text()


# ------------------------------------------------------------------------------------------
# Matrices between numpy and Qt


def test_qmatrix_maps_points_as_the_numpy_matrix_does():
    m = m3.translate3d(1, 2, 3) @ m3.rotate_axis(0.7, (1, 2, 0.5)) @ m3.scale3d(2, -1, 0.5)
    q = qmatrix(m)
    for p in ([0, 0, 0], [1, 0, 0], [0.3, -2, 5]):
        mapped = q.map(QVector3D(*p))
        expected = (m @ [*p, 1.0])[:3]
        np.testing.assert_allclose([mapped.x(), mapped.y(), mapped.z()], expected, atol=1e-5)
    t = qmatrix(m3.translate3d(1, 0, 0))
    assert t.column(3).toTuple() == (1.0, 0.0, 0.0, 1.0)  # the translation is the last column
    np.testing.assert_allclose(from_qmatrix(q), m, atol=1e-6)  # QMatrix4x4 holds floats
    with pytest.raises(ValueError):
        qmatrix(np.eye(3))


# ------------------------------------------------------------------------------------------
# Pixels


def test_a_red_cube_is_red_where_the_projection_puts_it(make_view):
    view = make_view(Camera.preset("front", distance=4.0, projection="orthographic"))
    view.add_mesh(meshes.unit_cube(), RED, edges=False)
    img = grab(view)
    corners = view.project(meshes.unit_cube().vertices)
    (x0, y0), (x1, y1) = corners.min(axis=0), corners.max(axis=0)
    assert x1 - x0 > 50  # a square of about 80 px: front view of [0,1]³, 4 units away
    red = reddish(img)
    inside = red[int(y0) + 3 : int(y1) - 3, int(x0) + 3 : int(x1) - 3]
    assert inside.all()
    outside = red.copy()
    outside[int(y0) - 3 : int(y1) + 4, int(x0) - 3 : int(x1) + 4] = False
    assert not outside.any()


def test_perspective_pixels_follow_the_projection_too(make_view):
    view = make_view(Camera.preset("isometric", distance=5.0))
    cube = meshes.unit_cube(centered=True)
    view.add_mesh(cube, RED, edges=False)
    img = grab(view)
    px = view.project(cube.vertices)
    ys, xs = np.nonzero(reddish(img))
    # The silhouette spans exactly the projected corners (a pixel's centre is at +0.5).
    np.testing.assert_allclose([xs.min(), ys.min()], px.min(axis=0) - 0.5, atol=1.5)
    np.testing.assert_allclose([xs.max(), ys.max()], px.max(axis=0) - 0.5, atol=1.5)


def test_a_mesh_moved_by_t100_appears_to_the_right(make_view):
    view = make_view(Camera.preset("isometric", distance=6.0))
    item = view.add_mesh(meshes.unit_cube(centered=True), RED, edges=False)
    before = centroid(reddish(grab(view)))
    item.set_matrix(m3.translate3d(1, 0, 0))
    after = centroid(reddish(grab(view)))
    expected = view.project([1, 0, 0]) - view.project([0, 0, 0])
    assert expected[0] > 20  # +x runs to the right (and down) in the isometric view
    np.testing.assert_allclose(after - before, expected, atol=3)
    np.testing.assert_allclose(item.matrix(), m3.translate3d(1, 0, 0))


def test_top_view_looks_down_minus_z_with_x_right_and_y_up(make_view):
    view = make_view(Camera.preset("top", distance=6.0))
    small = meshes.unit_cube(centered=True).transformed(m3.scale3d(0.5, 0.5, 0.5))
    view.add_mesh(small, RED, edges=False, matrix=m3.translate3d(1.5, 0, 0))
    view.add_mesh(small, GREEN, edges=False, matrix=m3.translate3d(0, 1.5, 0))
    img = grab(view)
    red, green = centroid(reddish(img)), centroid(greenish(img))
    centre = np.array([W / 2, H / 2])
    assert red[0] > centre[0] + 40 and abs(red[1] - centre[1]) < 3  # +x: right
    assert green[1] < centre[1] - 40 and abs(green[0] - centre[0]) < 3  # +y: up


def test_edges_are_drawn_over_the_faces(make_view):
    view = make_view(Camera.preset("front", distance=4.0, projection="orthographic"))
    view.add_mesh(meshes.unit_cube(), (1.0, 1.0, 1.0, 1.0), edge_color=(0, 0, 0, 1), edge_width=2)
    img = grab(view)
    left, top = view.project([0, 0, 1])
    right, bottom = view.project([1, 0, 0])
    row = img[int((top + bottom) / 2)]
    dark = np.flatnonzero(row.max(axis=1) < 90)
    # The outline at both vertical edges of the square, nothing dark in between.
    assert abs(dark.min() - left) < 3 and abs(dark.max() - right) < 3
    assert not (row[int(left) + 4 : int(right) - 4].max(axis=1) < 150).any()


def test_the_overlay_paints_over_the_scene_every_frame(make_view):
    view = make_view(Camera.preset("front", distance=4.0, projection="orthographic"))
    view.add_mesh(meshes.unit_cube(), RED, edges=False)
    sizes = []

    def overlay(painter, size):
        sizes.append((size.width(), size.height()))
        painter.fillRect(5, 5, 20, 20, QColor("#ff00ff"))

    view.set_overlay(overlay)
    for _ in range(2):  # the GL state QPainter leaves behind does not break the next frame
        img = grab(view)
        np.testing.assert_array_equal(img[15, 15], [255, 0, 255])
        assert reddish(img).sum() > 2000
    assert sizes[-1] == (W, H)
    view.set_overlay(None)
    assert not (grab(view)[15, 15] == [255, 0, 255]).all()


def test_a_failing_overlay_does_not_stop_the_view(make_view, caplog):
    view = make_view(Camera.preset("front", distance=4.0, projection="orthographic"))
    view.add_mesh(meshes.unit_cube(), RED, edges=False)
    view.set_overlay(lambda painter, size: 1 / 0)
    assert reddish(grab(view)).sum() > 2000
    assert "overlay" in caplog.text


def test_grid_axes_and_labels_draw_in_a_small_view(make_view):
    view = make_view(Camera.preset("isometric", distance=6.0), size=(200, 150))
    view.add_grid()
    items = view.add_axes()
    img = grab(view)
    for name, direction in (("x", (1, 0, 0)), ("y", (0, 1, 0)), ("z", (0, 0, 1))):
        color = np.array(QColor(gl_view.AXIS_COLORS[name]).getRgb()[:3])
        mid = view.project(np.multiply(direction, 0.7))
        patch = img[int(mid[1]) - 2 : int(mid[1]) + 3, int(mid[0]) - 2 : int(mid[0]) + 3]
        assert (np.abs(patch - color).max(axis=2) < 60).any(), f"no {name} axis at {mid}"
    assert len(items) == 2  # heads (carrying the shafts) and labels, whatever the axes
    assert [text for _, text, _ in items[1].labels] == ["x", "y", "z"]


def test_labels_are_drawn_centred_on_their_points(make_view):
    view = make_view(Camera.preset("front", distance=4.0))
    point = (0.8, 0.0, 0.6)
    item = view.add_labels([(point, "WWW", "#0000ff")], pixel_size=20)
    img = grab(view)
    blue = (img[..., 2] > 150) & (img[..., 0] < 100) & (img[..., 1] < 100)
    np.testing.assert_allclose(centroid(blue), view.project(point), atol=3)
    item.set_labels([])
    assert not ((grab(view)[..., 2] > 150) & (grab(view)[..., 0] < 100)).any()


def test_render_scaled_is_the_frame_of_a_denser_screen(make_view):
    """Hand-outs print a 3D view as render_scaled(k): k times the pixels, the same picture,
    labels, overlays and line widths k times as large; the view itself is left as it was."""
    view = make_view(Camera.preset("front", distance=4.0))
    view.add_grid()
    view.add_axes()
    view.add_mesh(meshes.unit_cube(), RED, edges=True)
    point = (0.8, 0.0, 0.6)
    labels = view.add_labels([(point, "WWW", "#0000ff")], pixel_size=20)
    view.set_overlay(lambda painter, size: painter.fillRect(5, 5, 20, 20, QColor("#ff00ff")))
    k = 3
    small = grab(view)
    image = view.render_scaled(k).convertToFormat(QImage.Format.Format_RGB32)
    assert (image.width(), image.height()) == (k * W, k * H)
    assert (view.width(), view.height()) == (W, H) and labels.font.pixelSize() == 20
    buf = np.frombuffer(image.constBits(), dtype=np.uint8, count=image.sizeInBytes())
    big = buf.reshape(k * H, image.bytesPerLine() // 4, 4)[:, : k * W, [2, 1, 0]].astype(int)
    # Averaged back to the screen's pixels, it is the screen's frame.
    shrunk = big.reshape(H, k, W, k, 3).mean(axis=(1, 3))
    assert np.abs(shrunk - small).mean() < 6
    np.testing.assert_array_equal(big[k * 15, k * 15], [255, 0, 255])  # the overlay, scaled
    assert not (big[k * 28, k * 28] == [255, 0, 255]).all()
    # The label's pure blue, not the z axis' (#1f5fd6).
    blue = (big[..., 2] > 150) & (big[..., 0] < 60) & (big[..., 1] < 50)
    np.testing.assert_allclose(centroid(blue), k * view.project(point), atol=3 * k)
    small_blue = (small[..., 2] > 150) & (small[..., 0] < 60) & (small[..., 1] < 50)
    rows = np.nonzero(blue.any(axis=1))[0]
    small_rows = np.nonzero(small_blue.any(axis=1))[0]
    assert rows[-1] - rows[0] == pytest.approx(k * (small_rows[-1] - small_rows[0]), rel=0.25)
    np.testing.assert_array_equal(grab(view), small)  # and the screen is as it was


# ------------------------------------------------------------------------------------------
# The mouse: arcball orbit, pan, zoom


def test_a_left_drag_orbits_as_the_arcball_says(make_view, qtbot):
    start = Camera.preset("isometric", distance=5.0)
    view = make_view(start)
    changes = []
    view.camera_changed.connect(changes.append)
    drag(view, [(200, 150), (230, 160), (260, 190)])
    expected = CameraDrag(start, W, H, 200, 150).move(260, 190)
    assert angle_between(view.camera.orientation, expected.orientation) < 1e-12
    assert changes[-1] == view.camera
    assert len(changes) == 2  # one per move; the release at the last point changes nothing
    assert view.drag is None


def test_a_drag_over_the_pole_continues_smoothly(make_view):
    view = make_view(Camera.preset("front", distance=5.0))
    changes = []
    view.camera_changed.connect(changes.append)
    ys = np.linspace(10, 290, 60).astype(int)
    drag(view, [(200, int(y)) for y in ys])
    orientations = [Camera.preset("front").orientation] + [c.orientation for c in changes]
    steps = [angle_between(a, b) for a, b in zip(orientations, orientations[1:])]
    assert max(steps) < math.radians(10)
    eyes = np.array([c.eye / c.distance for c in changes])
    assert eyes[:, 2].max() > 0.99  # went over the top, no clamp at the pole
    np.testing.assert_allclose(eyes[:, 0], 0, atol=1e-9)  # and never flipped sideways


def test_a_second_drag_starting_elsewhere_does_not_jump(make_view):
    view = make_view(Camera.preset("isometric"))
    drag(view, [(100, 100), (300, 250)])
    after_first = view.camera
    changes = []
    view.camera_changed.connect(changes.append)
    QTest.mousePress(
        view, Qt.MouseButton.LeftButton, Qt.KeyboardModifier.NoModifier, QPoint(350, 40)
    )
    QTest.mouseMove(view, QPoint(352, 41))
    QTest.mouseRelease(
        view, Qt.MouseButton.LeftButton, Qt.KeyboardModifier.NoModifier, QPoint(352, 41)
    )
    # The new drag composes onto the camera the first one left: a 2-pixel move turns it by
    # what the arcball gives for 2 pixels from the new press point, and nothing more.
    expected = CameraDrag(after_first, W, H, 350, 40).move(352, 41)
    assert angle_between(expected.orientation, changes[0].orientation) < 1e-12
    assert 0 < angle_between(after_first.orientation, changes[0].orientation) < math.radians(2)


def test_right_drag_and_shift_drag_pan_with_the_mouse(make_view):
    start = Camera.preset("front", distance=5.0)
    view = make_view(start)
    drag(view, [(100, 100), (140, 70)], button=Qt.MouseButton.RightButton)
    np.testing.assert_allclose(view.project(start.target), [W / 2 + 40, H / 2 - 30], atol=1e-6)
    assert view.camera.orientation == start.orientation
    view.set_camera(start)
    drag(view, [(100, 100), (80, 110)], mods=Qt.KeyboardModifier.ShiftModifier)
    np.testing.assert_allclose(view.project(start.target), [W / 2 - 20, H / 2 + 10], atol=1e-6)
    view.set_camera(start)
    drag(view, [(100, 100), (110, 100)], button=Qt.MouseButton.MiddleButton)
    np.testing.assert_allclose(view.project(start.target), [W / 2 + 10, H / 2], atol=1e-6)


def test_the_wheel_zooms(make_view):
    view = make_view(Camera(distance=6.0))
    changes = []
    view.camera_changed.connect(changes.append)
    pos = QPointF(200, 150)
    event = QWheelEvent(
        pos,
        view.mapToGlobal(pos),
        QPoint(0, 0),
        QPoint(0, 120),
        Qt.MouseButton.NoButton,
        Qt.KeyboardModifier.NoModifier,
        Qt.ScrollPhase.NoScrollPhase,
        False,
    )
    QApplication.sendEvent(view, event)
    assert view.camera.distance == pytest.approx(6.0 / ZOOM_STEP)
    assert len(changes) == 1


def test_escape_cancels_a_drag(make_view):
    start = Camera.preset("isometric")
    view = make_view(start)
    QTest.mousePress(
        view, Qt.MouseButton.LeftButton, Qt.KeyboardModifier.NoModifier, QPoint(200, 150)
    )
    QTest.mouseMove(view, QPoint(300, 200))
    assert view.camera != start
    QTest.keyClick(view, Qt.Key.Key_Escape)
    assert view.camera == start
    QTest.mouseRelease(
        view, Qt.MouseButton.LeftButton, Qt.KeyboardModifier.NoModifier, QPoint(300, 200)
    )
    assert view.camera == start


# ------------------------------------------------------------------------------------------
# Keys


def test_preset_keys_and_again_for_the_opposite_side(make_view):
    home = Camera(distance=5.0, target=(1, 0, 0))
    view = make_view(home)
    view.setFocus()
    for key, first, second in (
        (Qt.Key.Key_1, "front", "back"),
        (Qt.Key.Key_3, "right", "left"),
        (Qt.Key.Key_7, "top", "bottom"),
    ):
        QTest.keyClick(view, key)
        assert view.camera == home.with_preset(first)
        QTest.keyClick(view, key)
        assert view.camera == home.with_preset(second)
    QTest.keyClick(view, Qt.Key.Key_0)
    assert view.camera == home.with_preset("isometric")
    QTest.keyClick(view, Qt.Key.Key_1, Qt.KeyboardModifier.KeypadModifier)
    assert view.camera == home.with_preset("front")


def test_projection_zoom_turn_and_home_keys(make_view):
    home = Camera.preset("front", distance=5.0)
    view = make_view(home)
    changes = []
    view.camera_changed.connect(changes.append)
    QTest.keyClick(view, Qt.Key.Key_P)
    assert view.camera.projection == "orthographic"
    QTest.keyClick(view, Qt.Key.Key_5)
    assert view.camera.projection == "perspective"
    QTest.keyClick(view, Qt.Key.Key_Plus)
    assert view.camera.distance == pytest.approx(5.0 / ZOOM_STEP)
    QTest.keyClick(view, Qt.Key.Key_Minus)
    assert view.camera.distance == pytest.approx(5.0)
    QTest.keyClick(view, Qt.Key.Key_Right)
    assert angle_between(home.orientation, view.camera.orientation) == pytest.approx(TURN_STEP)
    assert view.camera == home.turned(right=TURN_STEP)
    for _ in range(6):
        QTest.keyClick(view, Qt.Key.Key_Up)
    # Six steps of 15° up from the front: the camera looks straight down.
    np.testing.assert_allclose(view.camera.forward, [0, 0, -1], atol=1e-9)
    QTest.keyClick(view, Qt.Key.Key_Home)
    assert view.camera == home
    assert len(changes) == 12  # P, 5, +, −, →, six ↑, Home: each one change


def test_set_camera_shows_without_emitting(make_view):
    view = make_view()
    changes = []
    view.camera_changed.connect(changes.append)
    top = Camera.preset("top", distance=3.0)
    view.set_camera(top)
    assert view.camera == top and changes == []
    with pytest.raises(TypeError):
        view.set_camera({"distance": 3})


def test_pyqtgraph_camera_calls_go_through_the_camera(make_view):
    view = make_view(Camera.preset("front", distance=5.0))
    view.setCameraPosition(pos=QVector3D(1, 2, 3), distance=2.0)
    assert view.camera.target == (1.0, 2.0, 3.0) and view.camera.distance == 2.0
    assert view.opts["distance"] == 2.0
    eye = view.cameraPosition()
    np.testing.assert_allclose([eye.x(), eye.y(), eye.z()], view.camera.eye, atol=1e-6)
    with pytest.raises(TypeError, match="set_camera"):
        view.setCameraPosition(azimuth=30)
    with pytest.raises(TypeError):
        view.setCameraParams(elevation=10)
    np.testing.assert_allclose(
        from_qmatrix(view.viewMatrix()), view.camera.view_matrix(), atol=1e-5
    )


def test_a_sub_region_projection_stretches_that_part_over_the_viewport(make_view):
    view = make_view(Camera.preset("front", distance=5.0))
    full = from_qmatrix(view.projectionMatrix((0, 0, W, H), (0, 0, W, H)))
    np.testing.assert_allclose(full, view.camera.projection_matrix(W / H), atol=1e-5)
    right_half = from_qmatrix(view.projectionMatrix((W / 2, 0, W / 2, H), (0, 0, W, H)))
    # The centre of the right half (NDC x = 0.5) becomes the centre of the tile.
    p = np.array([0.5, 0.2, -0.3, 1.0])
    clip_full, clip_half = full @ p, right_half @ p
    assert clip_half[0] / clip_half[3] == pytest.approx(2 * (clip_full[0] / clip_full[3]) - 1)


# ------------------------------------------------------------------------------------------
# Meshes are built once


def test_camera_moves_and_new_poses_never_rebuild_meshes(make_view, monkeypatch):
    view = make_view(Camera.preset("isometric"))
    item = view.add_mesh(meshes.airplane(), (0.7, 0.7, 0.75, 1.0))
    grab(view)  # uploads the buffers
    uploaded = item.vertexes
    calls = {"setMeshData": 0, "meshDataChanged": 0, "upload": 0, "edges": 0}

    def counting(name, fn):
        def wrapper(*a, **k):
            calls[name] += 1
            return fn(*a, **k)

        return wrapper

    monkeypatch.setattr(item, "setMeshData", counting("setMeshData", item.setMeshData))
    monkeypatch.setattr(item, "meshDataChanged", counting("meshDataChanged", item.meshDataChanged))
    monkeypatch.setattr(
        item, "upload_vertex_buffers", counting("upload", item.upload_vertex_buffers)
    )
    assert item.has_edges
    monkeypatch.setattr(item, "upload_edges", counting("edges", item.upload_edges))
    drag(view, [(200, 150), (260, 120), (300, 200)])
    QTest.keyClick(view, Qt.Key.Key_7)
    view.set_camera(Camera.preset("front"))
    item.set_matrix(m3.rotate_z(0.5) @ m3.translate3d(0, 1, 0))
    grab(view)
    assert calls == {"setMeshData": 0, "meshDataChanged": 0, "upload": 0, "edges": 0}
    assert item.vertexes is uploaded
    assert view.items.count(item) == 1


def test_accessible_names_and_shortcut_rows(make_view):
    view = make_view()
    assert view.objectName() == "glView"
    assert view.accessibleName() == "3D view"
    assert view.focusPolicy() == Qt.FocusPolicy.StrongFocus
    rows = view.shortcut_rows()
    assert ("Reset the view", "Home") in rows
    i18n.set_language("cs")
    assert ("Výchozí pohled", "Home") in view.shortcut_rows()


def test_a_view_moved_to_another_window_still_draws(make_view, qtbot):
    # Qt gives a QOpenGLWidget a new context when it moves to another top-level window; the
    # vertex arrays recorded in the old one are gone and must be recorded again.
    view = make_view(Camera.preset("front", distance=4.0, projection="orthographic"))
    view.add_mesh(meshes.unit_cube(), RED, edge_color=(0, 0, 0, 1))
    assert reddish(grab(view)).sum() > 2000
    window = QWidget()
    qtbot.addWidget(window)
    layout = QVBoxLayout(window)
    layout.setContentsMargins(0, 0, 0, 0)
    layout.addWidget(view)
    window.resize(W, H)
    window.show()
    qtbot.waitExposed(window)
    img = grab(view)
    assert reddish(img).sum() > 2000
    assert (img.max(axis=2) < 90).sum() > 100  # and its outline


def test_an_item_rides_on_its_parent(make_view):
    # A gimbal: the inner ring is a child of the outer one and moves with it.
    view = make_view(Camera.preset("top", distance=6.0, projection="orthographic"))
    outer = view.add_mesh(meshes.ring(1.5, 0.08), (0.5, 0.5, 0.5, 1.0), edges=False)
    small = meshes.unit_cube(centered=True).transformed(m3.scale3d(0.4, 0.4, 0.4))
    inner = view.add_mesh(small, RED, edges=False, parent=outer, matrix=m3.translate3d(1, 0, 0))
    assert inner not in view.items  # drawn through its parent
    before = centroid(reddish(grab(view)))
    np.testing.assert_allclose(before, view.project([1, 0, 0]), atol=2)
    outer.set_matrix(m3.rotate_z(math.pi / 2))  # the child's (1, 0, 0) goes to (0, 1, 0)
    after = centroid(reddish(grab(view)))
    np.testing.assert_allclose(after, view.project([0, 1, 0]), atol=2)


def test_a_mirrored_mesh_is_lit_like_the_original(make_view):
    # The normal matrix of a mirror flips the normals with the faces, so the mirror image of
    # a lit side is as bright as the side itself.
    view = make_view(Camera.preset("front", distance=5.0, projection="orthographic"))
    cube = meshes.unit_cube(centered=True)
    view.add_mesh(cube, (0.8, 0.8, 0.8, 1.0), edges=False, matrix=m3.translate3d(-1, 0, 0))
    view.add_mesh(
        cube,
        (0.8, 0.8, 0.8, 1.0),
        edges=False,
        matrix=m3.translate3d(1, 0, 0) @ m3.scale3d(1, -1, 1),
    )
    img = grab(view)
    left, right = view.project([-1, 0, 0]), view.project([1, 0, 0])
    a = img[int(left[1]), int(left[0])]
    b = img[int(right[1]), int(right[0])]
    np.testing.assert_allclose(a, b, atol=3)
    assert a.min() > 100  # lit, not the dark inside


def test_an_item_moved_to_another_view_still_draws(make_view):
    # The two views have two contexts: buffers are shared between them, vertex arrays not.
    first = make_view(Camera.preset("front", distance=4.0, projection="orthographic"))
    item = first.add_mesh(meshes.unit_cube(), RED, edge_color=(0, 0, 0, 1))
    assert reddish(grab(first)).sum() > 2000
    second = make_view(Camera.preset("front", distance=4.0, projection="orthographic"))
    assert second.context() is not first.context()
    first.removeItem(item)
    second.addItem(item)
    img = grab(second)
    assert reddish(img).sum() > 2000
    assert (img.max(axis=2) < 90).sum() > 100  # its outline too
    assert not reddish(grab(first)).any()


def test_no_garbage_collection_while_a_view_paints(make_view, qtbot):
    # Items and views hold each other in cycles, so a view dropped without deleteLater() is
    # freed by the cyclic garbage collector, whenever that runs. Its destructor makes its own
    # GL context current; in the middle of another view's frame that would leave the frame
    # with no context at all (errors for every item, then a crash in the driver). So the
    # collector is off while a QtGLView paints, and the dropped view goes between frames.
    needs_gl()
    old = QtGLView(Camera())
    old.resize(200, 150)
    ring = old.add_mesh(meshes.ring(1.0, 0.05), RED)
    old.add_mesh(meshes.unit_cube(), GREEN, parent=ring)
    old.show()
    qtbot.waitExposed(old)
    grab(old)
    old.close()
    del old, ring
    view = make_view(Camera.preset("front", distance=4.0, projection="orthographic"))
    view.add_mesh(meshes.unit_cube(), RED)
    seen = []

    class Probe(gl_view.gl.GLGraphicsItem.GLGraphicsItem):
        def paint(self):
            seen.append(gc.isenabled())

    view.addItem(Probe())
    assert gc.isenabled()
    img = grab(view)
    assert seen == [False] and gc.isenabled()
    assert reddish(img).sum() > 2000
    gc.collect()  # between frames: harmless
    assert reddish(grab(view)).sum() > 2000


def test_the_overlay_and_the_labels_are_in_a_parents_grab(qtbot):
    # Screenshots and File → Export grab the lab, not the GL view: a QPainter on the widget
    # was redirected to the picture there and covered by the GL frame, so overlays vanished.
    needs_gl()
    from PySide6.QtWidgets import QVBoxLayout, QWidget

    box = QWidget()
    layout = QVBoxLayout(box)
    layout.setContentsMargins(0, 0, 0, 0)
    view = QtGLView(Camera.preset("front", distance=4.0, projection="orthographic"))
    layout.addWidget(view)
    view.add_labels([((0, 0, 0), "X", "#00c000")], pixel_size=40)
    view.set_overlay(lambda painter, size: painter.fillRect(5, 5, 20, 20, QColor("#ff00ff")))
    box.resize(W, H)
    box.show()
    qtbot.waitExposed(box)
    image = box.grab().toImage().convertToFormat(QImage.Format.Format_RGB32)
    assert image.pixelColor(15, 15).name() == "#ff00ff"
    green = [
        image.pixelColor(x, y)
        for x in range(W // 2 - 20, W // 2 + 20)
        for y in range(H // 2 - 20, H // 2 + 20)
    ]
    assert any(c.green() > 150 and c.red() < 80 and c.blue() < 80 for c in green)
    box.close()
    box.deleteLater()
    QApplication.processEvents()
