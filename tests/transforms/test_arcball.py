"""Shoemake's arcball: sphere mapping, the doubled arc, axis constraints, the drag state."""

import math

import numpy as np
import pytest
from hypothesis import assume, given, settings
from hypothesis import strategies as st

from transforms import arcball as A
from transforms import quaternion as Q
from transforms.errors import TransformError

SETTINGS = settings(max_examples=150, deadline=None)

sizes = st.floats(1.0, 4000.0)
pixels = st.floats(-2000.0, 6000.0)
coord = st.floats(-1.0, 1.0, allow_nan=False)


@st.composite
def sphere_points(draw):
    v = np.array(draw(st.tuples(coord, coord, coord)))
    n = np.linalg.norm(v)
    return v / n if n > 1e-3 else np.array([0.0, 0.0, 1.0])


def same_rotation(q0, q1, tol=1e-12):
    return np.allclose(q0, q1, atol=tol) or np.allclose(q0, -np.asarray(q1), atol=tol)


def arc_angle(p0, p1):
    return 2 * math.atan2(np.linalg.norm(p0 - p1), np.linalg.norm(p0 + p1))


# ------------------------------------------------------------------------------------------
# map_to_sphere


@pytest.mark.parametrize("w, h", [(640, 480), (480, 640), (101, 101), (1, 1)])
def test_centre_maps_to_the_front_pole(w, h):
    assert np.array_equal(A.map_to_sphere(w / 2, h / 2, w, h), [0.0, 0.0, 1.0])


def test_screen_y_down_becomes_sphere_y_up_and_radius_is_half_the_smaller_side():
    w, h = 800, 400  # radius 200, centre (400, 200)
    assert np.allclose(A.map_to_sphere(400, 0, w, h), [0, 1, 0])  # top edge of the circle
    assert np.allclose(A.map_to_sphere(400, 400, w, h), [0, -1, 0])
    assert np.allclose(A.map_to_sphere(600, 200, w, h), [1, 0, 0])
    assert np.allclose(A.map_to_sphere(200, 200, w, h), [-1, 0, 0])
    p = A.map_to_sphere(500, 100, w, h)  # (0.5, 0.5) inside
    assert np.allclose(p, [0.5, 0.5, math.sqrt(0.5)])


@SETTINGS
@given(pixels, pixels, sizes, sizes)
def test_every_pixel_maps_to_a_unit_vector_on_the_front(x, y, w, h):
    p = A.map_to_sphere(x, y, w, h)
    assert math.isclose(np.linalg.norm(p), 1.0, rel_tol=1e-12)
    assert p[2] >= 0.0


@SETTINGS
@given(pixels, pixels, sizes, sizes)
def test_outside_the_circle_maps_to_the_rim_in_the_same_direction(x, y, w, h):
    r = min(w, h) / 2
    dx, dy = (x - w / 2) / r, (h / 2 - y) / r
    assume(math.hypot(dx, dy) > 1.0 + 1e-9)
    p = A.map_to_sphere(x, y, w, h)
    assert p[2] == 0.0
    assert np.allclose(p[:2], np.array([dx, dy]) / math.hypot(dx, dy), atol=1e-12)


def test_bad_viewport_is_rejected():
    with pytest.raises(TransformError, match="positive size"):
        A.map_to_sphere(0, 0, 0, 100)
    with pytest.raises(TransformError, match="x"):
        A.map_to_sphere(float("nan"), 0, 100, 100)


# ------------------------------------------------------------------------------------------
# arc_quaternion


@SETTINGS
@given(sphere_points(), sphere_points())
def test_arc_quaternion_turns_by_twice_the_arc(p0, p1):
    theta = arc_angle(p0, p1)
    assume(1e-6 < theta < math.pi / 2 - 1e-6)  # 2θ stays below 180° so the angle is unique
    q = A.arc_quaternion(p0, p1)
    assert math.isclose(np.linalg.norm(q), 1.0, rel_tol=1e-12)
    axis, angle = Q.to_axis_angle(q)
    assert math.isclose(angle, 2 * theta, abs_tol=1e-9)
    n = np.cross(p0, p1)
    assert np.allclose(axis, n / np.linalg.norm(n), atol=1e-8)
    # p0 turned by 2θ overshoots p1 by θ: it ends at the mirror image of p0 through p1.
    assert np.allclose(Q.rotate_vector(q, p0), 2 * (p0 @ p1) * p1 - p0, atol=1e-12)


@SETTINGS
@given(sphere_points(), sphere_points())
def test_arc_quaternion_is_p1_times_conjugate_p0(p0, p1):
    want = Q.qmul(np.concatenate([[0.0], p1]), Q.conjugate(np.concatenate([[0.0], p0])))
    assert np.allclose(A.arc_quaternion(p0, p1), want, atol=1e-15)


@SETTINGS
@given(sphere_points(), st.floats(-math.pi, math.pi), st.floats(-math.pi, math.pi))
def test_arcs_along_one_great_circle_add_up(p0, t1, t2):
    # No hysteresis: p0 -> p1 -> p2 is the same rotation as p0 -> p2.
    n = np.cross(p0, [0.3, -0.5, 0.8])
    assume(np.linalg.norm(n) > 1e-3)
    n /= np.linalg.norm(n)
    p1 = Q.rotate_vector(Q.from_axis_angle(n, t1), p0)
    p2 = Q.rotate_vector(Q.from_axis_angle(n, t2), p0)
    both = Q.compose(A.arc_quaternion(p0, p1), A.arc_quaternion(p1, p2))
    assert same_rotation(both, A.arc_quaternion(p0, p2), tol=1e-12)


def test_arc_quaternion_examples():
    q = A.arc_quaternion([0, 0, 1], [1, 0, 0])  # a 90° arc is a 180° turn about +y
    assert np.allclose(q, [0, 0, 1, 0])
    q = A.arc_quaternion([0, 0, 1], [0, 0, 1])
    assert np.array_equal(q, Q.identity())
    q = A.arc_quaternion([1, 0, 0], [-1, 0, 0])  # half the circle: a full 360° turn
    assert np.allclose(q, [-1, 0, 0, 0])
    with pytest.raises(TransformError, match="zero vector"):
        A.arc_quaternion([0, 0, 0], [1, 0, 0])


# ------------------------------------------------------------------------------------------
# constrain_to_axis


@SETTINGS
@given(sphere_points(), sphere_points())
def test_constrained_points_lie_on_the_great_circle_of_the_axis(p, axis):
    c = A.constrain_to_axis(p, axis)
    assert math.isclose(np.linalg.norm(c), 1.0, rel_tol=1e-12)
    assert abs(c @ axis) < 1e-12
    proj = p - (p @ axis) * axis
    if np.linalg.norm(proj) > 1e-9:
        assert np.allclose(np.cross(c, proj), 0.0, atol=1e-9)  # same line as the projection


@SETTINGS
@given(sphere_points(), sphere_points(), sphere_points())
def test_constraint_keeps_the_rotation_about_the_axis(p0, p1, axis):
    q = A.arc_quaternion(A.constrain_to_axis(p0, axis), A.constrain_to_axis(p1, axis))
    assert np.allclose(Q.rotate_vector(q, axis), axis, atol=1e-12)
    assert np.allclose(np.cross(q[1:], axis), 0.0, atol=1e-12)


@pytest.mark.parametrize("axis", [[0, 0, 1], [0, 0, -1], [1, 0, 0], [0, 3, 0], [1, 1, 1]])
def test_point_on_the_axis_gets_a_perpendicular(axis):
    a = np.array(axis, dtype=float) / np.linalg.norm(axis)
    for p in (a, -a):
        c = A.constrain_to_axis(p, axis)
        assert math.isclose(np.linalg.norm(c), 1.0, rel_tol=1e-12)
        assert abs(c @ a) < 1e-12


def test_constrained_point_is_kept_on_the_visible_side():
    c = A.constrain_to_axis([0.0, 0.6, -0.8], [1, 0, 0])
    assert np.allclose(c, [0.0, -0.6, 0.8])
    with pytest.raises(TransformError, match="constraint axis"):
        A.constrain_to_axis([0, 0, 1], [0, 0, 0])


# ------------------------------------------------------------------------------------------
# The Arcball state


def test_drag_right_turns_about_up_and_back_undoes_it():
    ball = A.Arcball(400, 400)
    ball.begin(200, 200)
    assert ball.dragging
    q = ball.drag(300, 200)  # half-way to the rim on the right
    axis, angle = Q.to_axis_angle(q)
    assert np.allclose(axis, [0, 1, 0])
    assert math.isclose(angle, 2 * math.asin(0.5), rel_tol=1e-12)  # twice the 30° arc
    assert np.allclose(Q.rotate_vector(q, [0, 0, 1])[0], math.sin(angle))
    q = ball.drag(200, 200)
    assert np.allclose(q, Q.identity())
    assert np.allclose(ball.end(), Q.identity()) and not ball.dragging


def test_drag_across_the_whole_circle_is_a_full_turn():
    ball = A.Arcball(400, 400)
    ball.begin(0, 200)
    assert same_rotation(ball.drag(200, 200), Q.from_axis_angle([0, 1, 0], math.pi))
    assert same_rotation(ball.drag(400, 200), Q.identity())


@SETTINGS
@given(st.lists(st.tuples(pixels, pixels), min_size=2, max_size=6))
def test_drag_composes_onto_the_orientation_at_begin(points):
    start = Q.from_axis_angle([1, 2, 3], 0.7)
    ball = A.Arcball(640, 480, orientation=start)
    (x0, y0), *moves = points
    ball.begin(x0, y0)
    p0 = A.map_to_sphere(x0, y0, 640, 480)
    for x, y in moves:
        q = ball.drag(x, y)
        arc = A.arc_quaternion(p0, A.map_to_sphere(x, y, 640, 480))
        assert np.allclose(q, Q.qmul(arc, start), atol=1e-12)
        assert np.allclose(ball.drag_quaternion, arc, atol=1e-15)
        assert math.isclose(np.linalg.norm(q), 1.0, rel_tol=1e-14)
    ball.drag(x0, y0)  # back to the press point: nothing happened
    assert np.allclose(ball.end(), start, atol=1e-12)


def test_two_drags_accumulate():
    ball = A.Arcball(200, 200)
    ball.begin(100, 100)
    first = ball.drag(150, 100)
    ball.end()
    ball.begin(100, 100)
    second_arc = A.arc_quaternion([0, 0, 1], A.map_to_sphere(100, 50, 200, 200))
    assert np.allclose(ball.drag(100, 50), Q.compose(first, second_arc))


@SETTINGS
@given(st.lists(st.tuples(pixels, pixels), min_size=2, max_size=6), sphere_points())
def test_axis_constraint_keeps_every_drag_about_the_axis(points, axis):
    start = Q.from_axis_angle([0.2, -1, 0.4], 1.1)
    ball = A.Arcball(500, 300, orientation=start, axis=axis)
    (x0, y0), *moves = points
    ball.begin(x0, y0)
    for x, y in moves:
        q = ball.drag(x, y)
        change = Q.qmul(q, Q.conjugate(start))
        assert np.allclose(Q.rotate_vector(change, axis), axis, atol=1e-12)


def test_cancel_restores_and_drag_without_begin_starts_there():
    start = Q.from_axis_angle([0, 0, 1], 0.5)
    ball = A.Arcball(300, 300, orientation=start)
    assert np.allclose(ball.drag(10, 20), start) and ball.dragging
    ball.drag(250, 200)
    assert not np.allclose(ball.orientation, start)
    assert np.allclose(ball.cancel(), start) and not ball.dragging


def test_arcball_properties_and_validation():
    ball = A.Arcball(300, 200, axis=[0, 0, 2])
    assert np.array_equal(ball.axis, [0, 0, 1])
    assert ball.size == (300.0, 200.0)
    ball.axis = None
    assert ball.axis is None
    ball.resize(100, 50)
    assert ball.size == (100.0, 50.0)
    assert np.array_equal(ball.point(50, 25), [0, 0, 1])
    ball.orientation = [2, 0, 0, 0]
    assert np.array_equal(ball.orientation, Q.identity())
    with pytest.raises(TransformError):
        A.Arcball(0, 100)
    with pytest.raises(TransformError, match="zero"):
        A.Arcball(100, 100, orientation=[0, 0, 0, 0])


# ------------------------------------------------------------------------------------------
# Constraint axes, arcs for drawing, the naive trackball


def test_nearest_axis_is_the_one_whose_circle_passes_closest():
    axes = np.eye(3)
    # Near the top of the circle (0, 1, 0) lies on the great circles of x and of z; x's
    # circle (the yz-plane) and z's (the xy-plane) both contain it, y's does not.
    assert A.nearest_axis([0.05, 0.99, 0.1], axes) == 0
    assert A.nearest_axis([0.99, 0.05, 0.1], axes) == 1
    # At the centre (0, 0, 1) the circles of x and y pass through; x comes first on a tie.
    assert A.nearest_axis([0.0, 0.0, 1.0], axes) == 0
    assert A.nearest_axis([0.3, 0.2, 0.05], axes) == 2
    with pytest.raises(TransformError, match="at least one"):
        A.nearest_axis([0, 0, 1], [])
    with pytest.raises(TransformError, match="zero vector"):
        A.nearest_axis([0, 0, 0], axes)


@SETTINGS
@given(sphere_points(), sphere_points())
def test_arc_points_run_along_the_great_circle(p0, p1):
    assume(np.linalg.norm(np.cross(p0, p1)) > 1e-6)
    pts = A.arc_points(p0, p1, 21)
    assert np.allclose(pts[0], p0) and np.allclose(pts[-1], p1, atol=1e-9)
    assert np.allclose(np.linalg.norm(pts, axis=1), 1.0)
    n = np.cross(p0, p1)
    assert np.allclose(pts @ n, 0.0, atol=1e-9)  # all in the plane of p0 and p1
    steps = [arc_angle(a, b) for a, b in zip(pts, pts[1:])]
    assert np.allclose(steps, steps[0], atol=1e-9)  # evenly spaced


@SETTINGS
@given(sphere_points(), sphere_points())
def test_the_doubled_arc_ends_where_the_drag_takes_p0(p0, p1):
    assume(np.linalg.norm(np.cross(p0, p1)) > 1e-6)
    end = A.arc_points(p0, p1, 9, extend=2.0)[-1]
    q = A.arc_quaternion(p0, p1)
    assert np.allclose(end, Q.rotate_vector(q, p0), atol=1e-9)


def test_arc_points_of_equal_and_opposite_points():
    p = np.array([0.0, 0.6, 0.8])
    assert np.allclose(A.arc_points(p, p, 5), p)
    half = A.arc_points(p, -p, 5)
    assert np.allclose(half[0], p) and np.allclose(half[-1], -p)
    with pytest.raises(TransformError, match="at least 2"):
        A.arc_points(p, p, 1)


def test_great_circle_is_closed_and_perpendicular():
    for axis in (np.eye(3)[0], [1, 2, 3]):
        pts = A.great_circle(axis, 37)
        a = np.asarray(axis, float) / np.linalg.norm(axis)
        assert np.allclose(pts @ a, 0) and np.allclose(np.linalg.norm(pts, axis=1), 1)
        assert np.allclose(pts[0], pts[-1])


def test_trackball_matches_the_arcball_for_a_short_move_at_the_centre():
    w = h = 400
    t = A.trackball_quaternion(200, 200, 202, 199, w, h)
    a = A.arc_quaternion(A.map_to_sphere(200, 200, w, h), A.map_to_sphere(202, 199, w, h))
    assert same_rotation(t, a, tol=1e-4)
    assert np.array_equal(A.trackball_quaternion(5, 5, 5, 5, w, h), [1, 0, 0, 0])
    # Dragging right turns about +y (the near side moves right), as the arcball does.
    axis, angle = Q.to_axis_angle(A.trackball_quaternion(200, 200, 300, 200, w, h))
    assert np.allclose(axis, [0, 1, 0]) and math.isclose(angle, 2 * 100 / 200)


def _loop(n=64, r=60.0, cx=200.0, cy=200.0, turns=1):
    t = np.linspace(0, 2 * math.pi * turns, n * turns + 1)
    return [(cx + r * math.cos(a), cy + r * math.sin(a)) for a in t]


def test_a_closed_loop_returns_the_arcball_but_leaves_the_trackball_turned():
    ball = A.Arcball(400, 400)
    path = _loop()
    ball.begin(*path[0])
    tb = Q.identity()
    for a, b in zip(path, path[1:]):
        ball.drag(*b)
        tb = Q.normalize(Q.qmul(A.trackball_quaternion(*a, *b, 400, 400), tb))
    assert same_rotation(ball.end(), Q.identity(), tol=1e-12)
    axis, angle = Q.to_axis_angle(tb)
    # The holonomy of the loop: a turn about the view axis z, of the order of the loop's area.
    assert math.degrees(angle) > 5.0
    assert abs(axis[2]) > 0.8
