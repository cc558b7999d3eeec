"""Quaternions against PyGLM and scipy (independent oracles) and against the lecture's algebra."""

import math

import numpy as np
import pytest
from hypothesis import assume, given, settings
from hypothesis import strategies as st
from pyglm import glm
from scipy.spatial.transform import Rotation

from transforms import quaternion as Q
from transforms.errors import TransformError

SETTINGS = settings(max_examples=150, deadline=None)

coord = st.floats(-1.0, 1.0, allow_nan=False)
angles = st.floats(-2 * math.pi, 2 * math.pi, allow_nan=False)


@st.composite
def axes(draw):
    v = np.array(draw(st.tuples(coord, coord, coord)))
    n = np.linalg.norm(v)
    # Hypothesis likes zeros; a fixed fallback keeps the strategy total instead of filtering.
    return v / n if n > 1e-3 else np.array([0.0, 0.0, 1.0])


@st.composite
def unit_quats(draw):
    axis = draw(axes())
    angle = draw(angles)
    return np.concatenate([[math.cos(angle / 2)], math.sin(angle / 2) * axis])


@st.composite
def quats(draw):
    """Any non-zero quaternion (the algebra must not assume unit length)."""
    return draw(unit_quats()) * draw(st.floats(0.1, 10.0))


@st.composite
def near_half_turn(draw):
    """Unit quaternions within 1e-9 rad of 180°, both sides, where w ≈ 0."""
    axis = draw(axes())
    angle = math.pi + draw(st.sampled_from([-1e-9, -1e-12, 0.0, 1e-12, 1e-9]))
    return np.concatenate([[math.cos(angle / 2)], math.sin(angle / 2) * axis])


vectors = st.tuples(
    st.floats(-10, 10, allow_nan=False),
    st.floats(-10, 10, allow_nan=False),
    st.floats(-10, 10, allow_nan=False),
).map(np.array)


def gq(q):
    return glm.dquat(*map(float, q))


def glm_to_np(m, n=3):
    # GLM is column-major: m[c][r] is row r of column c.
    return np.array([[m[c][r] for c in range(n)] for r in range(n)])


def scipy_quat(q):
    """Our (w, x, y, z) as scipy's (x, y, z, w)."""
    return np.array([q[1], q[2], q[3], q[0]])


def same_rotation(q0, q1, tol=1e-12):
    return np.allclose(q0, q1, atol=tol) or np.allclose(q0, -np.asarray(q1), atol=tol)


def angle4(a, b):
    """The 4D angle between two unit quaternions, accurate when small."""
    a, b = np.asarray(a), np.asarray(b)
    return 2 * math.atan2(np.linalg.norm(a - b), np.linalg.norm(a + b))


def rotation_angle(a, b):
    """Angle of the rotation taking orientation a to orientation b."""
    return Q.to_axis_angle(Q.qmul(b, Q.conjugate(a)))[1]


# ------------------------------------------------------------------------------------------
# The algebra of the lecture


def test_units_multiply_as_the_lecture_says():
    one, i, j, k = np.eye(4)
    for a, b, want in [(i, i, -one), (j, j, -one), (k, k, -one), (i, j, k), (j, k, i)]:
        assert np.array_equal(Q.qmul(a, b), want)
    assert np.array_equal(Q.qmul(k, i), j)
    assert np.array_equal(Q.qmul(j, i), -k)
    assert np.array_equal(Q.qmul(k, j), -i)
    assert np.array_equal(Q.qmul(i, k), -j)
    assert np.array_equal(Q.qmul(Q.qmul(i, j), k), -one)  # ijk = -1


@SETTINGS
@given(quats(), quats())
def test_component_form_equals_scalar_vector_form(q0, q1):
    assert np.allclose(Q.qmul(q0, q1), Q.qmul_sv(q0, q1), atol=1e-12)


@SETTINGS
@given(quats(), quats())
def test_product_matches_glm(q0, q1):
    g = gq(q0) * gq(q1)
    assert np.allclose(Q.qmul(q0, q1), [g.w, g.x, g.y, g.z], atol=1e-12)


@SETTINGS
@given(quats(), quats(), quats())
def test_product_is_associative_and_norm_is_multiplicative(a, b, c):
    assert np.allclose(Q.qmul(Q.qmul(a, b), c), Q.qmul(a, Q.qmul(b, c)), atol=1e-9)
    assert math.isclose(Q.norm(Q.qmul(a, b)), Q.norm(a) * Q.norm(b), rel_tol=1e-12)


def test_product_is_not_commutative():
    q = Q.from_axis_angle([1, 0, 0], 1.0)
    r = Q.from_axis_angle([0, 1, 0], 1.0)
    assert not np.allclose(Q.qmul(q, r), Q.qmul(r, q))


@SETTINGS
@given(quats())
def test_conjugate_product_is_norm_squared_erratum_6(q):
    n2 = Q.norm(q) ** 2
    assert np.allclose(Q.qmul(Q.conjugate(q), q), [n2, 0, 0, 0], atol=1e-10)
    assert np.allclose(Q.qmul(q, Q.conjugate(q)), [n2, 0, 0, 0], atol=1e-10)
    assert np.allclose(Q.qmul(q, Q.inverse(q)), Q.identity(), atol=1e-12)
    assert np.allclose(Q.qmul(Q.inverse(q), q), Q.identity(), atol=1e-12)


def test_conjugate_is_inverse_only_for_unit_quaternions():
    q = np.array([1.0, 1.0, 0.0, 0.0])  # |q|² = 2
    assert np.allclose(Q.qmul(Q.conjugate(q), q), [2, 0, 0, 0])
    assert np.allclose(Q.inverse(q), [0.5, -0.5, 0, 0])
    u = Q.normalize(q)
    assert np.allclose(Q.inverse(u), Q.conjugate(u))


def test_norm_normalize_identity():
    assert Q.norm([1, 2, 2, 4]) == 5.0
    assert np.allclose(Q.normalize([0, 3, 0, 4]), [0, 0.6, 0, 0.8])
    assert np.array_equal(Q.identity(), [1, 0, 0, 0])
    tiny = np.array([1e-200, 0, 0, 1e-200])
    assert np.allclose(Q.normalize(tiny), [math.sqrt(0.5), 0, 0, math.sqrt(0.5)])


def test_results_are_new_float_arrays():
    q = np.array([1.0, 0.0, 0.0, 0.0])
    for out in (Q.normalize(q), Q.conjugate(q), Q.qmul(q, q), Q.inverse(q)):
        assert out.dtype == np.float64
        assert not np.shares_memory(out, q)


@pytest.mark.parametrize(
    "fn", [Q.normalize, Q.inverse, Q.to_matrix, Q.to_axis_angle, lambda q: Q.slerp(q, q, 0.5)]
)
def test_zero_quaternion_is_rejected_with_a_message(fn):
    with pytest.raises(TransformError, match="zero"):
        fn([0, 0, 0, 0])


@pytest.mark.parametrize(
    "bad, words",
    [
        ([1, 2, 3], "4 numbers"),
        ([1, float("nan"), 0, 0], "x component .* NaN"),
        ([float("inf"), 0, 0, 0], "w component .* infinite"),
        ("1234", "text"),
        ([1j, 0, 0, 0], "complex"),
    ],
)
def test_bad_quaternions_raise_transform_error(bad, words):
    with pytest.raises(TransformError, match=words):
        Q.qmul(bad, [1, 0, 0, 0])
    assert issubclass(TransformError, ValueError)


# ------------------------------------------------------------------------------------------
# Axis-angle


@SETTINGS
@given(axes(), angles)
def test_from_axis_angle_matches_glm_and_scipy(axis, angle):
    q = Q.from_axis_angle(axis, angle)
    g = glm.angleAxis(angle, glm.dvec3(*axis))
    assert np.allclose(q, [g.w, g.x, g.y, g.z], atol=1e-12)
    r = Rotation.from_rotvec(angle * axis)
    assert same_rotation(scipy_quat(q), r.as_quat())


def test_from_axis_angle_accepts_non_unit_axes_and_rejects_zero():
    assert np.allclose(Q.from_axis_angle([0, 0, 5], math.pi), [0, 0, 0, 1], atol=1e-16)
    with pytest.raises(TransformError, match=r"zero vector \(0, 0, 0\)"):
        Q.from_axis_angle([0, 0, 0], 1.0)
    with pytest.raises(TransformError, match="angle"):
        Q.from_axis_angle([1, 0, 0], float("nan"))


@SETTINGS
@given(unit_quats())
def test_to_axis_angle_round_trips(q):
    axis, angle = Q.to_axis_angle(q)
    assert 0.0 <= angle <= math.pi
    assert math.isclose(np.linalg.norm(axis), 1.0, rel_tol=1e-12)
    assert same_rotation(Q.from_axis_angle(axis, angle), q, tol=1e-9)


def test_to_axis_angle_of_identity_is_documented():
    axis, angle = Q.to_axis_angle(Q.identity())
    assert angle == 0.0
    assert np.array_equal(axis, Q.AXIS_AT_ZERO_ANGLE)
    assert np.array_equal(axis, [1.0, 0.0, 0.0])
    axis, angle = Q.to_axis_angle([-2, 0, 0, 0])  # -1 is the identity too
    assert angle == 0.0


def test_to_axis_angle_takes_the_short_way():
    q = Q.from_axis_angle([0, 0, 1], 1.5 * math.pi)  # 270° about z = 90° about -z
    axis, angle = Q.to_axis_angle(q)
    assert math.isclose(angle, 0.5 * math.pi, rel_tol=1e-12)
    assert np.allclose(axis, [0, 0, -1])


# ------------------------------------------------------------------------------------------
# Matrices


@SETTINGS
@given(unit_quats())
def test_to_matrix_matches_glm_mat3_cast_and_scipy(q):
    R = Q.to_matrix(q)
    assert np.allclose(R, glm_to_np(glm.mat3_cast(gq(q))), atol=1e-12)
    assert np.allclose(R, Rotation.from_quat(scipy_quat(q)).as_matrix(), atol=1e-12)
    R4 = Q.to_matrix4(q)
    assert np.allclose(R4, glm_to_np(glm.mat4_cast(gq(q)), 4), atol=1e-12)


@SETTINGS
@given(quats())
def test_to_matrix_of_non_unit_quaternion_is_the_rotation(q):
    R = Q.to_matrix(q)
    assert np.allclose(R, Q.to_matrix(Q.normalize(q)), atol=1e-12)
    assert np.allclose(R.T @ R, np.eye(3), atol=1e-12)
    assert math.isclose(np.linalg.det(R), 1.0, rel_tol=1e-12)


def test_to_matrix_quarter_turn_about_z():
    R = Q.to_matrix(Q.from_axis_angle([0, 0, 1], math.pi / 2))
    assert np.allclose(R @ [1, 0, 0], [0, 1, 0])
    assert np.allclose(R, [[0, -1, 0], [1, 0, 0], [0, 0, 1]])


@SETTINGS
@given(unit_quats())
def test_slide_matrix_is_the_transpose_erratum_4(q):
    S = Q.to_matrix_slide(q)
    assert np.allclose(S, Q.to_matrix(q).T, atol=1e-14)
    # For column vectors the slide's matrix turns the other way (the inverse rotation).
    v = np.array([0.3, -1.2, 2.0])
    assert np.allclose(S @ v, Q.rotate_vector(Q.conjugate(q), v), atol=1e-12)
    S4 = Q.to_matrix_slide(q, size=4)
    assert np.allclose(S4[:3, :3], S) and np.array_equal(S4[3], [0, 0, 0, 1])


def test_slide_matrix_first_row_as_printed():
    w, x, y, z = Q.normalize([0.9, 0.3, -0.2, 0.4])
    row0 = [1 - 2 * y * y - 2 * z * z, 2 * x * y + 2 * w * z, 2 * x * z - 2 * w * y]
    assert np.allclose(Q.to_matrix_slide([w, x, y, z])[0], row0)
    assert not np.allclose(Q.to_matrix([w, x, y, z])[0], row0)


@SETTINGS
@given(unit_quats())
def test_quaternion_matrix_round_trip(q):
    p = Q.from_matrix(Q.to_matrix(q))
    assert p[0] >= 0.0
    assert same_rotation(p, q, tol=1e-12)
    assert np.allclose(Q.to_matrix(p), Q.to_matrix(q), atol=1e-12)


@SETTINGS
@given(near_half_turn())
def test_round_trip_near_half_turn_is_accurate(q):
    R = Q.to_matrix(q)
    p = Q.from_matrix(R)
    # Within rounding of the exact answer, where the naive w = sqrt(1 + trace)/2 route
    # would be off by about 1e-8.
    assert same_rotation(p, q, tol=1e-14)
    assert np.allclose(Q.to_matrix(p), R, atol=1e-14)
    assert p[0] >= 0.0


@SETTINGS
@given(st.integers(0, 2**32 - 1))
def test_from_matrix_matches_scipy(seed):
    r = Rotation.random(random_state=seed)
    p = Q.from_matrix(r.as_matrix())
    assert same_rotation(scipy_quat(p), r.as_quat(), tol=1e-12)
    g = glm.quat_cast(glm.dmat3(*[glm.dvec3(*col) for col in r.as_matrix().T]))
    assert same_rotation(p, [g.w, g.x, g.y, g.z], tol=1e-12)


def test_from_matrix_exact_half_turns_and_sign_choice():
    for axis in np.eye(3):
        R = 2 * np.outer(axis, axis) - np.eye(3)  # 180° about axis
        assert np.array_equal(Q.from_matrix(R), np.concatenate([[0.0], axis]))
    p = Q.from_matrix(np.diag([-1.0, -1.0, 1.0]))
    assert np.array_equal(p, [0, 0, 0, 1])
    assert not np.signbit(p[0])  # w is +0.0, not -0.0


def test_from_matrix_accepts_4x4():
    q = Q.from_axis_angle([1, 2, 3], 0.8)
    assert np.allclose(Q.from_matrix(Q.to_matrix4(q)), q, atol=1e-12)


@pytest.mark.parametrize(
    "M, words",
    [
        (np.diag([2.0, 1.0, 1.0]), "not a rotation.*scale or shear"),
        ([[1, 0.5, 0], [0, 1, 0], [0, 0, 1]], "not a rotation"),
        (np.diag([1.0, 1.0, -1.0]), "determinant is -1.*mirror"),
        (np.eye(2), "3x3.*4x4"),
        ([[1, 0, 0, 2], [0, 1, 0, 0], [0, 0, 1, 0], [0, 0, 0, 1]], "translates by \\(2, 0, 0\\)"),
        ([[1, 0, 0, 0], [0, 1, 0, 0], [0, 0, 1, 0], [0, 0, 1, 1]], "bottom row"),
        ([[1, 0, 0], [0, float("nan"), 0], [0, 0, 1]], "NaN"),
    ],
)
def test_from_matrix_rejects_non_rotations(M, words):
    with pytest.raises(TransformError, match=words):
        Q.from_matrix(M)


def test_from_matrix_tolerates_rounded_input():
    R = np.round(Q.to_matrix(Q.from_axis_angle([1, 1, 0], 0.7)), 7)
    assert np.allclose(Q.to_matrix(Q.from_matrix(R)), R, atol=1e-6)


# ------------------------------------------------------------------------------------------
# Rotating vectors, composing


@SETTINGS
@given(unit_quats(), vectors)
def test_rotate_vector_matches_matrix_glm_and_the_naive_product(q, v):
    want = Q.to_matrix(q) @ v
    assert np.allclose(Q.rotate_vector(q, v), want, atol=1e-12)
    assert np.allclose(Q.rotate_vector_naive(q, v), want, atol=1e-12)
    g = gq(q) * glm.dvec3(*v)
    assert np.allclose(Q.rotate_vector(q, v), [g.x, g.y, g.z], atol=1e-12)
    assert np.allclose(Q.rotate_vector(q, v), Rotation.from_quat(scipy_quat(q)).apply(v))


def test_rotate_vector_is_q_v_q_conjugate_with_zero_real_part():
    q = Q.from_axis_angle([1, -2, 0.5], 2.0)
    v = np.array([1.0, 2.0, 3.0])
    full = Q.qmul(Q.qmul(q, np.concatenate([[0.0], v])), Q.conjugate(q))
    assert abs(full[0]) < 1e-15
    assert np.allclose(full[1:], Q.rotate_vector(q, v), atol=1e-14)


def test_rotate_vector_normalises_q_and_takes_many_vectors():
    q = Q.from_axis_angle([0, 1, 0], math.pi / 2)
    assert np.allclose(Q.rotate_vector(3 * q, [0, 0, 1]), [1, 0, 0])
    pts = np.array([[0, 0, 1], [1, 0, 0], [0, 5, 0]], dtype=float)
    assert np.allclose(Q.rotate_vector(q, pts), (Q.to_matrix(q) @ pts.T).T)
    with pytest.raises(TransformError, match="3"):
        Q.rotate_vector(q, [1, 2])
    with pytest.raises(TransformError, match="shape"):
        Q.rotate_vector(q, np.ones((2, 4)))


@SETTINGS
@given(unit_quats(), unit_quats(), vectors)
def test_compose_is_r_after_q(q, r, v):
    rq = Q.compose(q, r)
    assert np.allclose(rq, Q.qmul(r, q))
    assert np.allclose(
        Q.rotate_vector(rq, v), Q.rotate_vector(r, Q.rotate_vector(q, v)), atol=1e-10
    )
    assert np.allclose(Q.to_matrix(rq), Q.to_matrix(r) @ Q.to_matrix(q), atol=1e-12)


def test_generic_elements_pass_through_the_product():
    class Sym:
        def __init__(self, v):
            self.v = v

        def __mul__(self, o):
            return Sym(self.v * (o.v if isinstance(o, Sym) else o))

        __rmul__ = __mul__

        def __add__(self, o):
            return Sym(self.v + (o.v if isinstance(o, Sym) else o))

        __radd__ = __add__

        def __sub__(self, o):
            return Sym(self.v - (o.v if isinstance(o, Sym) else o))

        def __neg__(self):
            return Sym(-self.v)

    q = [0.5, 0.1, -0.3, 0.8]
    r = [0.2, 0.7, 0.4, -0.1]
    out = Q.qmul([Sym(c) for c in q], [Sym(c) for c in r])
    assert isinstance(out, tuple)
    assert np.allclose([c.v for c in out], Q.qmul(q, r))


# ------------------------------------------------------------------------------------------
# Interpolation


@SETTINGS
@given(unit_quats(), unit_quats())
def test_slerp_hits_its_endpoints_and_stays_unit(q0, q1):
    assert np.allclose(Q.slerp(q0, q1, 0.0), q0, atol=1e-12)
    end = Q.slerp(q0, q1, 1.0)
    assert np.allclose(end, q1 if q0 @ q1 >= 0 else -q1, atol=1e-12)
    for t in np.linspace(0, 1, 7):
        assert math.isclose(np.linalg.norm(Q.slerp(q0, q1, t)), 1.0, rel_tol=1e-12)
        assert math.isclose(np.linalg.norm(Q.nlerp(q0, q1, t)), 1.0, rel_tol=1e-12)


@SETTINGS
@given(unit_quats(), unit_quats())
def test_slerp_has_constant_angular_speed(q0, q1):
    ts = np.linspace(0, 1, 9)
    path = [Q.slerp(q0, q1, t) for t in ts]
    steps = [angle4(a, b) for a, b in zip(path, path[1:], strict=False)]
    assert np.allclose(steps, steps[0], atol=1e-9)
    # Shortest: the rotation angle never exceeds 180°; it is split evenly.
    total = rotation_angle(q0, q1)
    assert math.isclose(
        sum(rotation_angle(a, b) for a, b in zip(path, path[1:], strict=False)), total, abs_tol=1e-8
    )


@SETTINGS
@given(unit_quats(), unit_quats(), st.floats(0, 1))
def test_slerp_matches_glm(q0, q1, t):
    g = glm.slerp(gq(q0), gq(q1), t)
    assert np.allclose(Q.slerp(q0, q1, t), [g.w, g.x, g.y, g.z], atol=1e-9)


def test_slerp_takes_the_shortest_arc_between_sign_flipped_inputs():
    q0 = Q.identity()
    q1 = -Q.from_axis_angle([0, 0, 1], math.pi / 2)  # same rotation as +q, dot < 0
    mid = Q.slerp(q0, q1, 0.5)
    assert same_rotation(mid, Q.from_axis_angle([0, 0, 1], math.pi / 4))


@SETTINGS
@given(unit_quats(), unit_quats())
def test_slerp_long_way_takes_the_other_arc(q0, q1):
    short = rotation_angle(q0, q1)
    # Between equal orientations the long way is a full turn about no axis (rejected below).
    assume(short > 1e-3)
    ts = np.linspace(0, 1, 33)
    path = [Q.slerp(q0, q1, t, shortest=False) for t in ts]
    assert same_rotation(path[-1], q1, tol=1e-9)
    travelled = sum(rotation_angle(a, b) for a, b in zip(path, path[1:], strict=False))
    if short < math.pi - 1e-6:  # at exactly 180° both arcs are equally long
        assert math.isclose(travelled, 2 * math.pi - short, abs_tol=1e-7)
    steps = [angle4(a, b) for a, b in zip(path, path[1:], strict=False)]
    assert np.allclose(steps, steps[0], atol=1e-9)


def test_slerp_quarter_turn_midpoint():
    q0 = Q.identity()
    q1 = Q.from_axis_angle([0, 1, 0], math.pi / 2)
    assert np.allclose(Q.slerp(q0, q1, 0.5), Q.from_axis_angle([0, 1, 0], math.pi / 4))
    long_mid = Q.slerp(q0, q1, 0.5, shortest=False)
    assert same_rotation(long_mid, Q.from_axis_angle([0, 1, 0], math.pi / 4 - math.pi))


@pytest.mark.parametrize("eps", [0.0, 1e-15, 1e-12, 1e-9, 1e-6])
def test_slerp_is_safe_for_nearly_equal_orientations(eps):
    q0 = Q.from_axis_angle([1, 2, 3], 0.4)
    q1 = Q.from_axis_angle([1, 2, 3], 0.4 + eps)
    for t in (0.0, 0.25, 0.5, 1.0):
        r = Q.slerp(q0, q1, t)
        assert np.all(np.isfinite(r))
        assert np.allclose(r, Q.from_axis_angle([1, 2, 3], 0.4 + t * eps), atol=1e-14)


def test_slerp_long_way_between_equal_orientations_is_rejected():
    q = Q.from_axis_angle([1, 0, 0], 0.3)
    with pytest.raises(TransformError, match="full turn"):
        Q.slerp(q, q, 0.5, shortest=False)
    with pytest.raises(TransformError, match="zero quaternion"):
        Q.nlerp(q, q, 0.5, shortest=False)


@SETTINGS
@given(unit_quats(), unit_quats())
def test_nlerp_shares_the_endpoints_and_midpoint_with_slerp(q0, q1):
    assert np.allclose(Q.nlerp(q0, q1, 0.0), q0, atol=1e-12)
    assert np.allclose(Q.nlerp(q0, q1, 1.0), Q.slerp(q0, q1, 1.0), atol=1e-12)
    assert np.allclose(Q.nlerp(q0, q1, 0.5), Q.slerp(q0, q1, 0.5), atol=1e-12)


# ------------------------------------------------------------------------------------------
# Complex numbers and 2D rotation


@SETTINGS
@given(angles, st.floats(-10, 10), st.floats(-10, 10))
def test_complex_rotation_equals_the_2d_matrix_and_a_quaternion_about_z(angle, x, y):
    c = Q.complex_rotation(angle)
    assert isinstance(c, complex) and math.isclose(abs(c), 1.0, rel_tol=1e-15)
    xr, yr = Q.rotate_complex(x, y, angle)
    R = np.array([[math.cos(angle), -math.sin(angle)], [math.sin(angle), math.cos(angle)]])
    assert np.allclose([xr, yr], R @ [x, y], atol=1e-12)
    q = Q.from_axis_angle([0, 0, 1], angle)
    assert np.allclose(Q.rotate_vector(q, [x, y, 0]), [xr, yr, 0], atol=1e-12)


def test_complex_quarter_turn():
    assert abs(Q.complex_rotation(math.pi / 2) - 1j) < 1e-16
    assert np.allclose(Q.rotate_complex(1, 0, math.pi / 2), (0, 1))


# --- the matrix kernel, the literal product, the formula without the flip -------------------


@SETTINGS
@given(quats())
def test_to_matrix_doubles_first_and_equals_the_written_entries_bit_for_bit(q):
    # to_matrix computes 2x·y where the formula reads 2(x·y); doubling is exact in binary
    # floating point, so the two agree to the last bit (opcount counts both forms), except
    # where a product underflows into the subnormal numbers and loses bits anyway.
    w, x, y, z = Q.normalize(q).tolist()
    assume(all(c == 0 or abs(c) > 1e-150 for c in (w, x, y, z)))
    written = np.array(
        [
            [1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y)],
            [2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x)],
            [2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)],
        ]
    )
    assert np.array_equal(Q.to_matrix(q), written)


def test_to_matrix_runs_on_generic_elements():
    class Sym:
        def __init__(self, s):
            self.s = s

        def __mul__(self, o):
            return Sym(f"({self.s}*{getattr(o, 's', o)})")

        def __rmul__(self, o):
            return Sym(f"({getattr(o, 's', o)}*{self.s})")

        def __add__(self, o):
            return Sym(f"({self.s}+{getattr(o, 's', o)})")

        __radd__ = __add__

        def __sub__(self, o):
            return Sym(f"({self.s}-{getattr(o, 's', o)})")

        def __rsub__(self, o):
            return Sym(f"({getattr(o, 's', o)}-{self.s})")

    m = Q.to_matrix([Sym(c) for c in "wxyz"])
    assert isinstance(m, tuple) and len(m) == 3 and all(len(row) == 3 for row in m)
    assert m[0][1].s == "(((2*y)*x)-((2*z)*w))"


@SETTINGS
@given(quats(), vectors)
def test_rotate_vector_naive_is_the_literal_product(q, v):
    u = Q.normalize(q)
    full = Q.qmul(Q.qmul(u, np.concatenate([[0.0], v])), Q.conjugate(u))
    assert abs(full[0]) <= 1e-12 * max(1.0, float(np.linalg.norm(v)))
    np.testing.assert_allclose(Q.rotate_vector_naive(q, v), full[1:], rtol=0, atol=1e-12)


@SETTINGS
@given(unit_quats(), unit_quats(), st.floats(-1.5, 2.5))
def test_slerp_unflipped_is_slerp_when_the_dot_is_positive_else_the_long_way(q0, q1, t):
    d = float(q0 @ q1)
    assume(abs(d) < 1 - 1e-6)
    out = Q.slerp_unflipped(q0, q1, t)
    assert abs(np.linalg.norm(out) - 1) < 1e-12
    if d >= 0:
        np.testing.assert_allclose(out, Q.slerp(q0, q1, t), atol=1e-9)
    else:
        np.testing.assert_allclose(out, Q.slerp(q0, q1, t, shortest=False), atol=1e-9)
    np.testing.assert_allclose(Q.slerp_unflipped(q0, q1, 0.0), q0, atol=1e-12)
    np.testing.assert_allclose(Q.slerp_unflipped(q0, q1, 1.0), q1, atol=1e-12)


def test_slerp_unflipped_rejects_opposite_quaternions():
    q = Q.from_axis_angle((0, 0, 1), 0.7)
    with pytest.raises(TransformError, match="divides by sin 180° = 0"):
        Q.slerp_unflipped(q, -q, 0.5)
    # The same orientation from the same side is fine: the path stands still.
    np.testing.assert_allclose(Q.slerp_unflipped(q, 2 * q, 0.3), q, atol=1e-15)
