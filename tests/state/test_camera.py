"""The 3D views' camera: presets, matrices against PyGLM, the arcball orbit, pan, zoom, settings."""

import json
import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from state.camera import (
    MAX_DISTANCE,
    MIN_DISTANCE,
    PRESETS,
    Camera,
    CameraDrag,
    CameraError,
    preset_orientation,
)
from transforms import quaternion as Q

glm = pytest.importorskip("glm")

SETTINGS = settings(max_examples=100, deadline=None)
W, H = 800, 600

components = st.floats(-1.0, 1.0, allow_nan=False)
quaternions = st.tuples(components, components, components, components).filter(
    lambda q: math.hypot(*q) > 1e-2
)
points = st.tuples(*[st.floats(-50, 50, allow_nan=False)] * 3)
distances = st.floats(MIN_DISTANCE, 200.0)
projections = st.sampled_from(["perspective", "orthographic"])
fovs = st.floats(math.radians(10), math.radians(120))


@st.composite
def cameras(draw):
    return Camera(draw(quaternions), draw(distances), draw(points), draw(projections), draw(fovs))


def to_np(m) -> np.ndarray:
    n = len(m)
    return np.array([[m[c][r] for c in range(n)] for r in range(n)], dtype=np.float64)


def angle_between(q0, q1) -> float:
    """The rotation angle from q0 to q1 (radians, 0..π)."""
    return Q.to_axis_angle(Q.qmul(q1, Q.conjugate(q0)))[1]


# ------------------------------------------------------------------------------------------
# Presets


@pytest.mark.parametrize(
    "name, forward, right, up",
    [
        ("front", (0, 1, 0), (1, 0, 0), (0, 0, 1)),
        ("back", (0, -1, 0), (-1, 0, 0), (0, 0, 1)),
        ("right", (-1, 0, 0), (0, 1, 0), (0, 0, 1)),
        ("left", (1, 0, 0), (0, -1, 0), (0, 0, 1)),
        ("top", (0, 0, -1), (1, 0, 0), (0, 1, 0)),
        ("bottom", (0, 0, 1), (1, 0, 0), (0, -1, 0)),
    ],
)
def test_presets_look_the_documented_way(name, forward, right, up):
    cam = Camera.preset(name)
    np.testing.assert_allclose(cam.forward, forward, atol=1e-15)
    np.testing.assert_allclose(cam.right, right, atol=1e-15)
    np.testing.assert_allclose(cam.up, up, atol=1e-15)
    np.testing.assert_allclose(cam.eye, -cam.distance * np.asarray(forward), atol=1e-12)


def test_top_looks_down_minus_z_with_x_right_and_y_up_on_screen():
    cam = Camera.preset("top", target=(1.0, 2.0, 0.0))
    o = cam.project([1.0, 2.0, 0.0], W, H)
    np.testing.assert_allclose(o, [W / 2, H / 2])
    dx = cam.project([2.0, 2.0, 0.0], W, H) - o
    dy = cam.project([1.0, 3.0, 0.0], W, H) - o
    assert dx[0] > 50 and abs(dx[1]) < 1e-9  # +x to the right
    assert dy[1] < -50 and abs(dy[0]) < 1e-9  # +y up (pixel y grows down)


def test_isometric_looks_from_in_front_right_and_above_with_z_up():
    cam = Camera.preset("isometric")
    np.testing.assert_allclose(
        cam.eye / np.linalg.norm(cam.eye), np.array([1, -1, 1]) / math.sqrt(3)
    )
    # In orthographic projection the three axes have equal lengths on screen (that is what
    # isometric means) ...
    ortho = cam.with_projection("orthographic")
    o = ortho.project([0, 0, 0], W, H)
    lengths = [np.linalg.norm(ortho.project(a, W, H) - o) for a in np.eye(3)]
    np.testing.assert_allclose(lengths, lengths[0], rtol=1e-12)
    # ... z points straight up on screen.
    z = ortho.project([0, 0, 1], W, H) - o
    assert abs(z[0]) < 1e-9 and z[1] < 0


def test_default_camera_and_unknown_preset():
    assert Camera().orientation == preset_orientation("isometric")
    with pytest.raises(CameraError, match="unknown view 'side'") as err:
        Camera.preset("side")
    assert err.value.key == "preset"
    assert set(PRESETS) == {"front", "back", "left", "right", "top", "bottom", "isometric"}


def test_with_preset_keeps_target_distance_and_projection():
    cam = Camera(distance=3.0, target=(1, 2, 3), projection="orthographic")
    top = cam.with_preset("top")
    assert (top.distance, top.target, top.projection) == (3.0, (1.0, 2.0, 3.0), "orthographic")


# ------------------------------------------------------------------------------------------
# Matrices against PyGLM


@SETTINGS
@given(cameras())
def test_view_matrix_is_glm_look_at(cam):
    e, t, u = cam.eye, cam.target, cam.up
    expected = to_np(glm.lookAt(glm.dvec3(*e), glm.dvec3(*t), glm.dvec3(*u)))
    np.testing.assert_allclose(cam.view_matrix(), expected, atol=1e-12 * max(1.0, np.abs(e).max()))


@SETTINGS
@given(cameras())
def test_view_matrix_inverts_the_cameras_placement(cam):
    # camera-to-world = T(eye)·R(q); glm.mat4_cast takes glm.dquat(w, x, y, z).
    q = glm.dquat(*cam.orientation)
    placement = glm.translate(glm.dmat4(1), glm.dvec3(*cam.eye)) * glm.mat4_cast(q)
    scale = max(1.0, np.abs(cam.eye).max())
    np.testing.assert_allclose(cam.view_matrix(), to_np(glm.inverse(placement)), atol=1e-11 * scale)
    v = cam.view_matrix()
    np.testing.assert_allclose(v @ [*cam.eye, 1], [0, 0, 0, 1], atol=1e-11 * scale)
    np.testing.assert_allclose(v @ [*cam.target, 1], [0, 0, -cam.distance, 1], atol=1e-11 * scale)


@SETTINGS
@given(cameras(), st.floats(0.2, 5.0))
def test_projection_matrix_is_glm_perspective_or_ortho(cam, aspect):
    near, far = cam.clip_range()
    if cam.projection == "perspective":
        expected = to_np(glm.perspective(cam.fov, aspect, near, far))
    else:
        h = 0.5 * cam.view_height()
        expected = to_np(glm.ortho(-h * aspect, h * aspect, -h, h, near, far))
    # PyGLM builds these in single precision (see test_glm_oracle.py).
    np.testing.assert_allclose(cam.projection_matrix(aspect), expected, rtol=2e-6, atol=1e-6)


@SETTINGS
@given(cameras(), st.floats(-1, 1), st.floats(-1, 1))
def test_both_projections_agree_at_the_targets_depth(cam, a, b):
    # The orthographic box is as high as the frustum at the target, so a point of the target's
    # plane lands on the same pixel in both.
    p = np.asarray(cam.target) + 0.4 * cam.view_height() * (a * cam.right + b * cam.up)
    persp = cam.with_projection("perspective").project(p, W, H)
    ortho = cam.with_projection("orthographic").project(p, W, H)
    np.testing.assert_allclose(persp, ortho, atol=1e-6)


def test_project_puts_the_target_in_the_middle_and_the_fov_at_the_edges():
    cam = Camera.preset("front", distance=4.0)
    np.testing.assert_allclose(cam.project([0, 0, 0], W, H), [W / 2, H / 2], atol=1e-9)
    half = 0.5 * cam.view_height()
    np.testing.assert_allclose(cam.project([0, 0, half], W, H), [W / 2, 0], atol=1e-9)
    assert cam.pixel_size(H) == pytest.approx(cam.view_height() / H)


def test_depth_range_stays_usable_at_every_zoom():
    for d in (MIN_DISTANCE, 1.0, 6.0, MAX_DISTANCE):
        near, far = Camera(distance=d).clip_range()
        assert 0 < near < d < far
        near, far = Camera(distance=d, projection="orthographic").clip_range()
        assert near < 0 < d < far  # nothing between the eye and the target is cut


# ------------------------------------------------------------------------------------------
# Orbit: Shoemake's arcball


def test_a_drag_to_the_right_turns_the_near_side_of_the_world_right():
    cam = Camera.preset("front")
    drag = CameraDrag(cam, W, H, W / 2, H / 2)
    # From the centre to half the radius to the right: an arc of 30°, a turn of 60° about
    # the view's vertical axis (the arcball doubles the arc).
    r = 0.5 * min(W, H)
    moved = drag.move(W / 2 + r * math.sin(math.radians(30)), H / 2)
    np.testing.assert_allclose(moved.up, cam.up, atol=1e-12)
    assert angle_between(cam.orientation, moved.orientation) == pytest.approx(math.radians(60))
    near = np.array([0.0, -1.0, 0.0])  # in front of the target, towards the camera
    assert moved.project(near, W, H)[0] > cam.project(near, W, H)[0] + 10
    np.testing.assert_allclose(moved.target, cam.target)
    assert moved.distance == cam.distance


def test_the_drag_is_the_arcballs_rotation_in_view_axes():
    cam = Camera.preset("isometric", distance=3.0)
    drag = CameraDrag(cam, W, H, 300, 200)
    moved = drag.move(520, 410)
    d = drag.arcball.drag_quaternion
    # The world-to-camera rotation W' = D·W, i.e. the camera's orientation q' = q·D*.
    expected = Q.qmul(cam.orientation, Q.conjugate(d))
    assert angle_between(moved.orientation, expected) < 1e-12


@SETTINGS
@given(st.lists(st.tuples(st.floats(-200, 1000), st.floats(-200, 800)), min_size=1, max_size=20))
def test_a_closed_mouse_path_gives_back_the_start(path):
    cam = Camera.preset("isometric")
    start = (400.0, 300.0)
    drag = CameraDrag(cam, W, H, *start)
    for x, y in path:
        drag.move(x, y)
    back = drag.move(*start)
    assert angle_between(back.orientation, cam.orientation) < 1e-12
    assert drag.end() == back


def test_a_drag_over_the_pole_neither_clamps_nor_flips():
    # From the front view, drag straight down across the whole circle: the camera climbs over
    # the top (looking straight down on the way), passes behind and keeps going, turning by
    # twice the arc between the two ends of the drag, in small steps all the way.
    cam = Camera.preset("front")
    top, bottom = H / 2 - 290, H / 2 + 290
    drag = CameraDrag(cam, W, H, W / 2, top)
    previous = cam
    eyes = []
    for y in np.linspace(top, bottom, 300):
        now = drag.move(W / 2, y)
        assert angle_between(previous.orientation, now.orientation) < math.radians(6)
        previous = now
        eyes.append(now.eye / now.distance)
    eyes = np.array(eyes)
    # The rotation stays about the view's horizontal axis (world x): no roll, no flip.
    np.testing.assert_allclose(eyes[:, 0], 0.0, atol=1e-12)
    # The eye's angle over the top, from the front (−y) towards +z: it only grows.
    climb = np.unwrap(np.arctan2(eyes[:, 2], -eyes[:, 1]))
    assert np.all(np.diff(climb) > 0)
    assert climb[0] == pytest.approx(0.0, abs=1e-12)
    arc = 2 * math.atan2(290 / 300, math.sqrt(1 - (290 / 300) ** 2))
    assert climb[-1] == pytest.approx(2 * arc)
    assert climb[-1] > math.pi  # over the pole (π/2) and past the back (π)


def test_a_second_drag_starting_elsewhere_does_not_jump():
    cam = Camera.preset("isometric")
    first = CameraDrag(cam, W, H, 100, 100)
    first.move(600, 450)
    after = first.end()
    second = CameraDrag(after, W, H, 700, 80)  # far from where the first ended
    assert second.move(700, 80) == after
    nudged = second.move(702, 81)
    assert 0 < angle_between(after.orientation, nudged.orientation) < math.radians(2)


def test_a_drag_without_a_press_begins_at_the_first_move_and_cancel_restores():
    cam = Camera.preset("top")
    drag = CameraDrag(cam, W, H)
    assert drag.move(10, 10) == cam
    assert drag.move(200, 150) != cam
    assert drag.cancel() == cam


def test_turned_matches_the_presets_and_goes_round():
    front = Camera.preset("front")
    left = front.turned(right=math.radians(90))
    assert angle_between(left.orientation, preset_orientation("left")) < 1e-12
    top = front.turned(up=math.radians(-90))
    assert angle_between(top.orientation, preset_orientation("top")) < 1e-12
    cam = Camera.preset("isometric")
    for _ in range(24):
        cam = cam.turned(right=math.radians(15))
    assert angle_between(cam.orientation, preset_orientation("isometric")) < 1e-12


@SETTINGS
@given(cameras(), quaternions, quaternions)
def test_view_rotations_compose_left(cam, a, b):
    two = cam.rotated_in_view(a).rotated_in_view(b)
    one = cam.rotated_in_view(Q.qmul(b, a))
    assert angle_between(two.orientation, one.orientation) < 1e-9


# ------------------------------------------------------------------------------------------
# Pan and zoom


@SETTINGS
@given(
    cameras(),
    st.floats(-300, 300),
    st.floats(-300, 300),
    st.floats(-0.4, 0.4),
    st.floats(-0.4, 0.4),
)
def test_pan_keeps_the_point_under_the_mouse(cam, dx, dy, a, b):
    p = np.asarray(cam.target) + cam.view_height() * (a * cam.right + b * cam.up)
    before = cam.project(p, W, H)
    moved = cam.panned(dx, dy, H)
    after = moved.project(p, W, H)
    np.testing.assert_allclose(after - before, [dx, dy], atol=1e-6 * max(1.0, cam.distance))
    assert moved.orientation == cam.orientation and moved.distance == cam.distance


def test_pan_drag_follows_the_mouse_from_the_press():
    cam = Camera.preset("front", distance=5.0)
    drag = CameraDrag(cam, W, H, 100, 100, mode="pan")
    moved = drag.move(150, 80)
    np.testing.assert_allclose(moved.project(cam.target, W, H), [W / 2 + 50, H / 2 - 20], atol=1e-9)
    assert drag.move(100, 100) == cam


def test_zoom_scales_the_distance_and_is_clamped():
    cam = Camera(distance=6.0)
    assert cam.zoomed(0.5).distance == 3.0
    assert cam.zoomed(0.5).zoomed(2.0).distance == pytest.approx(6.0)
    assert cam.zoomed(1e-9).distance == MIN_DISTANCE
    assert cam.zoomed(1e9).distance == MAX_DISTANCE
    with pytest.raises(CameraError, match="zoom factor"):
        cam.zoomed(0)


def test_projection_toggles():
    cam = Camera()
    assert cam.toggled_projection().projection == "orthographic"
    assert cam.toggled_projection().toggled_projection() == cam
    assert cam.with_projection("orthographic").projection == "orthographic"
    with pytest.raises(CameraError) as err:
        cam.with_projection("fisheye")
    assert err.value.key == "projection"


# ------------------------------------------------------------------------------------------
# Settings


@SETTINGS
@given(cameras())
def test_settings_round_trip_through_json(cam):
    assert Camera.from_dict(json.loads(json.dumps(cam.to_dict()))) == cam


def test_orientation_is_normalised_and_strings_from_settings_are_read():
    cam = Camera(orientation=(2, 0, 0, 0))
    assert cam.orientation == (1.0, 0.0, 0.0, 0.0)
    data = {"orientation": ["1", "0", "0", "0"], "distance": "2.5", "target": ["0", "1", "2"]}
    cam = Camera.from_dict(data)
    assert cam.distance == 2.5 and cam.target == (0.0, 1.0, 2.0)


def test_missing_keys_come_from_the_default_and_unknown_keys_are_ignored():
    default = Camera.preset("top", distance=9.0)
    cam = Camera.from_dict({"projection": "orthographic", "zoom_level": 3}, default=default)
    assert cam == default.with_projection("orthographic")


@pytest.mark.parametrize(
    "data, key",
    [
        ({"orientation": [1, float("nan"), 0, 0]}, "orientation[1]"),
        ({"orientation": [0, 0, 0, 0]}, "orientation"),
        ({"orientation": [1, 0, 0]}, "orientation"),
        ({"orientation": "1,0,0,0"}, "orientation"),
        ({"distance": -2}, "distance"),
        ({"distance": 0}, "distance"),
        ({"distance": float("inf")}, "distance"),
        ({"distance": True}, "distance"),
        ({"target": [0, 0, "x"]}, "target[2]"),
        ({"target": None}, "target"),
        ({"projection": "fisheye"}, "projection"),
        ({"projection": 3}, "projection"),
        ({"fov": float("nan")}, "fov"),
        ({"fov": 0}, "fov"),
        ({"fov": 4.0}, "fov"),
    ],
)
def test_bad_settings_name_the_key(data, key):
    with pytest.raises(CameraError) as err:
        Camera.from_dict(data)
    assert err.value.key == key
    assert key in str(err.value)
    assert isinstance(err.value, ValueError)


def test_settings_that_are_not_a_mapping():
    with pytest.raises(CameraError, match="expected a mapping"):
        Camera.from_dict(["not", "a", "dict"])


def test_bad_viewports_and_modes_for_a_drag():
    with pytest.raises(CameraError, match="viewport"):
        CameraDrag(Camera(), 0, 100)
    with pytest.raises(CameraError, match="drag mode"):
        CameraDrag(Camera(), 100, 100, mode="zoom")
    with pytest.raises(CameraError, match="aspect"):
        Camera().projection_matrix(0)
