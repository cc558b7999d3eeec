import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from transforms import matrices3d as m3
from transforms.errors import TransformError

finite = st.floats(-10, 10, allow_nan=False, allow_infinity=False)
angles = st.floats(-2 * math.pi, 2 * math.pi, allow_nan=False)
vec3 = st.tuples(finite, finite, finite)
axes = vec3.filter(lambda v: max(abs(c) for c in v) > 1e-3)
FEW = settings(max_examples=150, deadline=None)

FACTOR_NAMES = ["T⁻¹", "Rx(α)⁻¹", "Rz(β)⁻¹", "Rx(ω)", "Rz(β)", "Rx(α)", "T"]

# Axes where the lecture's angles degenerate or sit on a boundary of atan2.
SPECIAL_AXES = [
    (1, 0, 0),
    (-1, 0, 0),
    (0, 1, 0),
    (0, -1, 0),
    (0, 0, 1),
    (0, 0, -1),
    (1, 1, 0),
    (1, 0, 1),
    (0, 1, 1),
    (0, -1, -1),
    (-1, -1, 0),
    (-1, 0, -1),
    (1, -0.0, 0),
    (-1, -0.0, -0.0),
    (1, 1e-17, 0),
    (-1, 0, 1e-17),
    (1e-200, 0, 0),
    (0, 3e-300, 0),
    (1e150, 1e150, -1e150),
    (1, 2, 3),
]


def apply(M, p):
    h = M @ np.append(np.asarray(p, float), 1.0)
    return h[:3] / h[3]


def product(factors):
    out = np.eye(4)
    for f in factors:
        out = out @ f.matrix
    return out


def test_translate_and_scale():
    np.testing.assert_array_equal(
        m3.translate3d(1, 2, 3), [[1, 0, 0, 1], [0, 1, 0, 2], [0, 0, 1, 3], [0, 0, 0, 1]]
    )
    np.testing.assert_array_equal(m3.scale3d(2, -3, 4), np.diag([2.0, -3, 4, 1]))


def test_shears_are_the_lecture_matrices():
    np.testing.assert_array_equal(m3.shear_x(2, 3)[0], [1, 2, 3, 0])
    np.testing.assert_array_equal(m3.shear_y(2, 3)[1], [2, 1, 3, 0])
    np.testing.assert_array_equal(m3.shear_z(2, 3)[2], [2, 3, 1, 0])
    for M, row in ((m3.shear_x(2, 3), 0), (m3.shear_y(2, 3), 1), (m3.shear_z(2, 3), 2)):
        others = np.delete(M, row, axis=0)
        np.testing.assert_array_equal(others, np.delete(np.eye(4), row, axis=0))
    np.testing.assert_array_equal(apply(m3.shear_x(2, 3), (1, 1, 1)), [6, 1, 1])
    np.testing.assert_array_equal(apply(m3.shear_y(2, 3), (1, 1, 1)), [1, 6, 1])
    np.testing.assert_array_equal(apply(m3.shear_z(2, 3), (1, 1, 1)), [1, 1, 6])


@pytest.mark.parametrize(
    ("rot", "src", "dst"),
    [
        (m3.rotate_x, (0, 1, 0), (0, 0, 1)),
        (m3.rotate_x, (0, 0, 1), (0, -1, 0)),
        (m3.rotate_y, (0, 0, 1), (1, 0, 0)),
        (m3.rotate_y, (1, 0, 0), (0, 0, -1)),
        (m3.rotate_z, (1, 0, 0), (0, 1, 0)),
        (m3.rotate_z, (0, 1, 0), (-1, 0, 0)),
    ],
)
def test_axis_rotations_follow_the_right_hand_rule(rot, src, dst):
    np.testing.assert_allclose(apply(rot(math.pi / 2), src), dst, atol=1e-15)


def test_axis_rotation_signs():
    a = 0.4
    c, s = math.cos(a), math.sin(a)
    np.testing.assert_array_equal(m3.rotate_x(a)[1:3, 1:3], [[c, -s], [s, c]])
    np.testing.assert_array_equal(m3.rotate_y(a)[[0, 2]][:, [0, 2]], [[c, s], [-s, c]])
    np.testing.assert_array_equal(m3.rotate_z(a)[:2, :2], [[c, -s], [s, c]])


@FEW
@given(angles)
def test_rotate_axis_on_coordinate_axes_equals_rx_ry_rz(a):
    np.testing.assert_allclose(m3.rotate_axis(a, (1, 0, 0)), m3.rotate_x(a), atol=1e-15)
    np.testing.assert_allclose(m3.rotate_axis(a, (0, 2, 0)), m3.rotate_y(a), atol=1e-15)
    np.testing.assert_allclose(m3.rotate_axis(a, (0, 0, 0.5)), m3.rotate_z(a), atol=1e-15)


@FEW
@given(angles, axes, vec3, finite)
def test_rotate_axis_is_a_rotation_about_the_line(a, axis, point, t):
    M = m3.rotate_axis(a, axis, point)
    R = M[:3, :3]
    np.testing.assert_allclose(R.T @ R, np.eye(3), atol=1e-12)
    assert np.linalg.det(R) == pytest.approx(1.0, abs=1e-12)
    u = np.asarray(axis) / np.linalg.norm(axis)
    on_axis = np.asarray(point) + t * u
    np.testing.assert_allclose(apply(M, on_axis), on_axis, atol=1e-10)
    # The opposite axis turns the other way.
    np.testing.assert_allclose(m3.rotate_axis(-a, -np.asarray(axis), point), M, atol=1e-12)
    # Rotation angle read back from the trace.
    assert (np.trace(R) - 1) / 2 == pytest.approx(math.cos(a), abs=1e-12)


def test_rotate_axis_errors():
    with pytest.raises(TransformError, match=r"zero vector \(0, 0, 0\)"):
        m3.rotate_axis(1.0, (0, 0, 0))
    with pytest.raises(TransformError, match="y component of the rotation axis is NaN"):
        m3.rotate_axis(1.0, (1, float("nan"), 0))
    with pytest.raises(TransformError, match="3 numbers"):
        m3.rotate_axis(1.0, (1, 0))
    with pytest.raises(TransformError, match="point on the axis"):
        m3.rotate_axis(1.0, (1, 0, 0), (0, float("inf"), 0))


def test_factor_names_are_in_written_order():
    factors = m3.rotate_axis_factors(0.7, (1, 2, 3), (4, 5, 6))
    assert [f.name for f in factors] == FACTOR_NAMES
    for f in factors:
        assert isinstance(f.matrix, np.ndarray) and f.matrix.shape == (4, 4)
        assert f.label and f.latex
    assert factors[3].angle == 0.7
    assert factors[0].angle is None and factors[6].angle is None
    assert factors[1].angle == factors[5].angle and factors[2].angle == factors[4].angle
    assert factors[3].label == "Rx(40.107°)"
    assert factors[6].label == "T(−4, −5, −6)" and factors[6].latex == "T(-4, -5, -6)"
    assert factors[0].label == "T(−4, −5, −6)⁻¹" and factors[0].latex.endswith("^{-1}")


def check_factors(angle, axis, point):
    factors = {f.name: f.matrix for f in m3.rotate_axis_factors(angle, axis, point)}
    listed = m3.rotate_axis_factors(angle, axis, point)
    np.testing.assert_allclose(product(listed), m3.rotate_axis(angle, axis, point), atol=1e-12)
    # Each step does what the lecture says it does.
    axis = np.asarray(axis, float)
    u = axis / np.max(np.abs(axis))
    u = u / np.linalg.norm(u)
    np.testing.assert_allclose(apply(factors["T"], point), 0, atol=1e-12)
    in_xy = factors["Rx(α)"][:3, :3] @ u
    assert abs(in_xy[2]) <= 1e-12 and in_xy[1] >= -1e-12
    np.testing.assert_allclose(factors["Rz(β)"][:3, :3] @ in_xy, [1, 0, 0], atol=1e-12)
    for name in ("T", "Rx(α)", "Rz(β)"):
        np.testing.assert_allclose(factors[name] @ factors[name + "⁻¹"], np.eye(4), atol=1e-12)
    np.testing.assert_allclose(factors["Rx(ω)"], m3.rotate_x(angle), atol=0)


@pytest.mark.parametrize("axis", SPECIAL_AXES)
@pytest.mark.parametrize("angle", [0.0, 0.3, -2.0, math.pi, 5.0])
def test_factors_equal_rodrigues_on_special_axes(axis, angle):
    check_factors(angle, axis, (1.5, -2.0, 0.25))


def test_factors_of_an_axis_along_x_use_alpha_zero():
    f = m3.rotate_axis_factors(1.0, (1, 0, 0))
    assert f[5].angle == 0.0 and f[4].angle == pytest.approx(0.0, abs=0)
    f = m3.rotate_axis_factors(1.0, (-2, 0, 0))
    assert f[5].angle == 0.0 and abs(f[4].angle) == pytest.approx(math.pi)
    # atan2(0, -0.0) would give π; the convention must not depend on the sign of a zero.
    assert m3.rotate_axis_factors(1.0, (1, -0.0, -0.0))[5].angle == 0.0


@FEW
@given(angles, axes, vec3)
def test_factors_equal_rodrigues_on_random_axes(angle, axis, point):
    check_factors(angle, axis, point)


@FEW
@given(angles, st.sampled_from(SPECIAL_AXES), vec3)
def test_factors_equal_rodrigues_on_special_axes_random_points(angle, axis, point):
    check_factors(angle, axis, point)


def test_look_at_places_the_camera():
    eye, center, up = np.array([3.0, 4.0, 5.0]), np.array([1.0, 0.0, -1.0]), (0, 1, 0)
    V = m3.look_at(eye, center, up)
    np.testing.assert_allclose(apply(V, eye), 0, atol=1e-12)
    dist = np.linalg.norm(center - eye)
    np.testing.assert_allclose(apply(V, center), [0, 0, -dist], atol=1e-12)
    R = V[:3, :3]
    np.testing.assert_allclose(R @ R.T, np.eye(3), atol=1e-12)
    assert np.linalg.det(R) == pytest.approx(1.0)
    up_cam = R @ np.array([0.0, 1.0, 0.0])
    assert abs(up_cam[0]) < 1e-12 and up_cam[1] > 0


def test_look_at_errors():
    with pytest.raises(TransformError, match="same point"):
        m3.look_at((1, 2, 3), (1, 2, 3), (0, 1, 0))
    with pytest.raises(TransformError, match="parallel"):
        m3.look_at((0, 0, 5), (0, 0, 0), (0, 0, 2))
    with pytest.raises(TransformError, match="zero vector"):
        m3.look_at((0, 0, 5), (0, 0, 0), (0, 0, 0))


def test_perspective_maps_the_frustum_onto_the_cube():
    fovy, aspect, n, f = math.radians(60), 16 / 9, 0.5, 50.0
    P = m3.perspective(fovy, aspect, n, f)
    for depth, ndc_z in ((n, -1.0), (f, 1.0)):
        top = depth * math.tan(fovy / 2)
        right = top * aspect
        for sx in (-1, 1):
            for sy in (-1, 1):
                h = P @ np.array([sx * right, sy * top, -depth, 1.0])
                np.testing.assert_allclose(h[:3] / h[3], [sx, sy, ndc_z], atol=1e-12)
                assert h[3] == pytest.approx(depth)


@pytest.mark.parametrize(
    ("args", "word"),
    [
        ((0.0, 1, 0.1, 10), "field of view"),
        ((math.pi, 1, 0.1, 10), "field of view"),
        ((1.0, 0, 0.1, 10), "aspect"),
        ((1.0, -1, 0.1, 10), "aspect"),
        ((1.0, 1, 0, 10), "near"),
        ((1.0, 1, 1, 1), "far"),
        ((1.0, 1, float("nan"), 10), "near"),
    ],
)
def test_perspective_errors(args, word):
    with pytest.raises(TransformError, match=word):
        m3.perspective(*args)


def test_orthographic_maps_the_box_onto_the_cube():
    l, r, b, t, n, f = -2.0, 3.0, -1.0, 4.0, 0.5, 20.0
    O = m3.orthographic(l, r, b, t, n, f)
    for x, ex in ((l, -1), (r, 1)):
        for y, ey in ((b, -1), (t, 1)):
            for z, ez in ((-n, -1), (-f, 1)):
                np.testing.assert_allclose(apply(O, (x, y, z)), [ex, ey, ez], atol=1e-12)
    np.testing.assert_array_equal(O[3], [0, 0, 0, 1])


@pytest.mark.parametrize(
    ("args", "word"),
    [((1, 1, 0, 1, 0, 1), "width"), ((0, 1, 2, 2, 0, 1), "height"), ((0, 1, 0, 1, 3, 3), "depth")],
)
def test_orthographic_errors(args, word):
    with pytest.raises(TransformError, match=word):
        m3.orthographic(*args)
