"""Four interpolations between two orientations, against scipy's Slerp and PyGLM's slerp."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import assume, given, settings
from hypothesis import strategies as st
from pyglm import glm
from scipy.spatial.transform import Rotation, Slerp

from transforms import interpolation as I
from transforms import quaternion as Q
from transforms.errors import TransformError

SETTINGS = settings(max_examples=80, deadline=None)
comp = st.floats(-1.0, 1.0, allow_nan=False)


@st.composite
def unit_quaternions(draw):
    q = np.array(draw(st.tuples(comp, comp, comp, comp)))
    assume(np.linalg.norm(q) > 1e-2)
    return q / np.linalg.norm(q)


def scipy_rot(q) -> Rotation:
    w, x, y, z = q  # scipy stores (x, y, z, w): converted here, at the boundary
    return Rotation.from_quat([x, y, z, w])


@SETTINGS
@given(unit_quaternions(), unit_quaternions(), st.floats(0.0, 1.0))
def test_slerp_is_scipys_slerp(q0, q1, t):
    assume(abs(q0 @ q1) < 1 - 1e-6)
    ours = I.interpolate("slerp", q0, q1, t)
    theirs = Slerp([0, 1], Rotation.concatenate([scipy_rot(q0), scipy_rot(q1)]))(t)
    np.testing.assert_allclose(ours, theirs.as_matrix(), atol=1e-9)


@SETTINGS
@given(unit_quaternions(), unit_quaternions(), st.floats(0.0, 1.0))
def test_slerp_and_nlerp_are_glms(q0, q1, t):
    assume(abs(q0 @ q1) < 1 - 1e-6)
    a, b = glm.dquat(*q0), glm.dquat(*q1)
    if q0 @ q1 < 0:  # glm.slerp takes the short way; glm.lerp (nlerp's sum) does not flip
        b = -b
    np.testing.assert_allclose(
        I.interpolate("slerp", q0, q1, t), _glm3(glm.slerp(a, b, t)), atol=1e-9
    )
    n = glm.normalize(a * (1 - t) + b * t)
    np.testing.assert_allclose(I.interpolate("nlerp", q0, q1, t), _glm3(n), atol=1e-9)


def _glm3(q) -> np.ndarray:
    m = glm.mat3_cast(q)
    return np.array([[m[c][r] for c in range(3)] for r in range(3)])


def test_slerp_turns_at_a_constant_speed_and_nlerp_does_not():
    q0, q1 = Q.identity(), Q.from_axis_angle((0, 0, 1), math.radians(150))
    ts = np.linspace(0, 1, 41)
    s = I.angular_speeds("slerp", q0, q1, ts)
    np.testing.assert_allclose(s, math.radians(150), rtol=1e-9)
    n = I.angular_speeds("nlerp", q0, q1, ts)
    assert n[len(n) // 2] > 1.1 * n[0]  # faster in the middle
    assert math.isclose(np.sum(n) * (ts[1] - ts[0]), math.radians(150), rel_tol=1e-9)


def test_the_matrix_lerp_shrinks_and_collapses_at_a_half_turn():
    q1 = Q.from_axis_angle((0, 0, 1), math.pi)
    m = I.interpolate("matrix", Q.identity(), q1, 0.5)
    np.testing.assert_allclose(m, np.diag([0.0, 0.0, 1.0]), atol=1e-15)
    q2 = Q.from_axis_angle((1, 1, 0), math.radians(90))
    m2 = I.interpolate("matrix", Q.identity(), q2, 0.5)
    assert 0 < np.linalg.det(m2) < 1  # no rotation: it shrinks
    assert not np.allclose(m2.T @ m2, np.eye(3))
    r = I.nearest_rotation(m2)
    np.testing.assert_allclose(r.T @ r, np.eye(3), atol=1e-12)
    assert math.isclose(np.linalg.det(r), 1.0)
    # Halfway in a turn about one axis the nearest rotation is the half turn.
    np.testing.assert_allclose(r, Q.to_matrix(Q.slerp(Q.identity(), q2, 0.5)), atol=1e-12)


def test_euler_lerp_interpolates_the_angles_scipy_reads():
    q0 = Q.identity()
    q1 = np.array([*scipy_rot_q(Rotation.from_euler("ZYX", [150, 40, 60], degrees=True))])
    for t in (0.25, 0.5, 0.8):
        expected = Rotation.from_euler("ZYX", [150 * t, 40 * t, 60 * t], degrees=True)
        np.testing.assert_allclose(
            I.interpolate("euler", q0, q1, t), expected.as_matrix(), atol=1e-9
        )
    # 170° to −170° of yaw: 20° apart, but the angles go the long way round.
    a = Q.from_axis_angle((0, 0, 1), math.radians(170))
    b = Q.from_axis_angle((0, 0, 1), math.radians(-170))
    mid = I.interpolate("euler", a, b, 0.5)
    np.testing.assert_allclose(mid, np.eye(3), atol=1e-12)  # yaw 0: the far side
    np.testing.assert_allclose(
        I.interpolate("slerp", a, b, 0.5),
        Q.to_matrix(Q.from_axis_angle((0, 0, 1), math.pi)),
        atol=1e-12,
    )


def scipy_rot_q(r: Rotation):
    x, y, z, w = r.as_quat()
    return w, x, y, z


def test_without_the_shortest_path_the_formulas_turn_the_long_way():
    q0 = Q.identity()
    q1 = Q.from_axis_angle((0, 0, 1), math.radians(240))  # q0·q1 = cos 120° < 0
    short = I.interpolate("slerp", q0, q1, 0.5)
    long = I.interpolate("slerp", q0, q1, 0.5, shortest=False)
    np.testing.assert_allclose(
        short, Q.to_matrix(Q.from_axis_angle((0, 0, 1), math.radians(-60))), atol=1e-12
    )
    np.testing.assert_allclose(
        long, Q.to_matrix(Q.from_axis_angle((0, 0, 1), math.radians(120))), atol=1e-12
    )
    speeds = I.angular_speeds("slerp", q0, q1, np.linspace(0, 1, 11), shortest=False)
    np.testing.assert_allclose(speeds, math.radians(240), rtol=1e-9)
    nl = I.interpolate("nlerp", q0, q1, 0.5, shortest=False)
    np.testing.assert_allclose(nl, long, atol=1e-12)  # the same halfway point, by symmetry


def test_nlerp_through_the_zero_quaternion_is_an_error():
    q = Q.from_axis_angle((1, 0, 0), 1.0)
    with pytest.raises(TransformError, match="zero quaternion"):
        I.nlerp_unflipped(q, -q, 0.5)
    with pytest.raises(TransformError, match="unknown interpolation"):
        I.interpolate("cubic", q, q, 0.5)
    with pytest.raises(TransformError, match="increasing"):
        I.angular_speeds("slerp", q, q, [0.5, 0.5])
    with pytest.raises(TransformError, match="one matrix per t"):
        I.speeds_of([np.eye(3)], [0, 1])


def test_speeds_skip_missing_samples():
    s = I.speeds_of([np.eye(3), None, np.eye(3)], [0, 0.5, 1])
    assert np.isnan(s).all()


@SETTINGS
@given(unit_quaternions(), unit_quaternions())
def test_angle_between_is_the_angle_of_the_relative_rotation(q0, q1):
    d = Q.to_axis_angle(Q.qmul(q1, Q.conjugate(q0)))[1]
    assert math.isclose(I.angle_between(Q.to_matrix(q0), Q.to_matrix(q1)), d, abs_tol=1e-7)


@pytest.mark.parametrize("method", I.METHODS)
@pytest.mark.parametrize("shortest", [True, False])
def test_sampling_many_t_at_once_is_interpolate_at_each(method, shortest):
    q0 = Q.from_axis_angle((1, 2, 3), 0.4)
    q1 = -Q.from_axis_angle((0, 1, -1), 2.5)  # q0·q1 < 0: the flip matters
    ts = np.linspace(-0.2, 1.2, 29)
    many = I.sample(method, q0, q1, ts, shortest)
    for t, m in zip(ts, many):
        np.testing.assert_allclose(m, I.interpolate(method, q0, q1, t, shortest), atol=1e-12)
    ts = np.linspace(0, 1, 21)
    mats = I.sample(method, q0, q1, ts, shortest)
    np.testing.assert_allclose(
        I.speeds_of_samples(mats, ts, nearest=method == "matrix"),
        I.angular_speeds(method, q0, q1, ts, shortest),
        atol=1e-9,
    )


def test_sampled_euler_matrices_for_extrinsic_sequences_too():
    angles = np.array([[0.3, -0.7, 1.1], [2.0, 0.1, -0.4]])
    from transforms import euler

    for seq in ("ZYX", "xyz", "ZXZ", "yxy"):
        got = I._euler_matrices(seq, angles)
        for a, m in zip(angles, got):
            np.testing.assert_allclose(m, euler.euler_to_matrix(seq, a), atol=1e-12)
