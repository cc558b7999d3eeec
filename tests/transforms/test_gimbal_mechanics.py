"""The gimbal's mechanics against scipy.spatial.transform.Rotation and against calculus:
ring frames, the rotation axes and the angle rates, the lock, the other solution, paths."""

import math
import warnings

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from scipy.spatial.transform import Rotation

from transforms import euler as E
from transforms import gimbal as G
from transforms import quaternion as Q
from transforms.errors import TransformError

SETTINGS = settings(max_examples=150, deadline=None)
seqs = st.sampled_from(E.SEQUENCES)
angle = st.floats(-math.pi, math.pi, allow_nan=False)


def scipy_matrix(seq, angles):
    return Rotation.from_euler(seq, angles).as_matrix()


def poles(seq):
    return (math.pi / 2, -math.pi / 2) if E.is_tait_bryan(seq) else (0.0, math.pi)


@SETTINGS
@given(seqs, angle, angle, angle)
def test_the_inner_ring_carries_the_object_as_scipy_rotates_it(seq, a, b, c):
    frames = G.ring_frames(seq, [a, b, c])
    np.testing.assert_allclose(frames[-1], scipy_matrix(seq, [a, b, c]), atol=1e-12)
    # Each ring carries the next: frame k+1 = frame k times the next ring's own turn.
    axes, order = G.intrinsic_form(seq)
    theta = np.array([a, b, c])[list(order)]
    for k in range(2):
        turn = Rotation.from_euler(axes[k + 1].lower(), theta[k + 1]).as_matrix()
        np.testing.assert_allclose(frames[k + 1], frames[k] @ turn, atol=1e-12)


def test_an_extrinsic_sequence_is_the_reversed_intrinsic_gimbal():
    assert G.intrinsic_form("ZYX") == ("ZYX", (0, 1, 2))
    assert G.intrinsic_form("xyz") == ("ZYX", (2, 1, 0))
    assert G.intrinsic_form("zxz") == ("ZXZ", (2, 1, 0))
    np.testing.assert_allclose(G.ring_angles("xyz", [1, 2, 3]), [3, 2, 1])
    with pytest.raises(TransformError, match="unknown Euler sequence"):
        G.intrinsic_form("XYY")


@pytest.mark.parametrize("seq", E.SEQUENCES)
def test_rings_at_the_zero_pose(seq):
    bases = [G.ring_basis(seq, k) for k in range(3)]
    for b in bases:
        np.testing.assert_allclose(b.T @ b, np.eye(3), atol=1e-15)
        assert np.linalg.det(b) == pytest.approx(1.0)
    normals = [b[:, 2] for b in bases]
    axes, _ = G.intrinsic_form(seq)
    # Each ring holds its own pivots and the pivots of the ring it carries.
    for k in range(2):
        np.testing.assert_allclose(bases[k][:, 1], G.axis_vector(axes[k + 1]))
    if E.is_tait_bryan(seq):  # three mutually perpendicular rings
        assert abs(normals[0] @ normals[1]) < 1e-15 and abs(normals[1] @ normals[2]) < 1e-15
        assert abs(normals[0] @ normals[2]) < 1e-15
    else:  # a proper gimbal starts in lock: outer and middle in one plane
        assert abs(abs(normals[0] @ normals[1]) - 1) < 1e-15


@SETTINGS
@given(seqs, angle, angle, angle)
def test_at_lock_the_inner_axis_lies_along_the_outer_and_the_middle_ring_in_its_plane(
    seq, a, c, which
):
    pole = poles(seq)[0 if which > 0 else 1]
    angles = [a, pole, c]
    w = G.rotation_axes(seq, angles)
    assert abs(abs(w[0] @ w[2]) - 1.0) < 1e-12
    frames = G.ring_frames(seq, angles)
    n = [frames[k] @ G.ring_basis(seq, k)[:, 2] for k in range(3)]
    assert abs(abs(n[0] @ n[1]) - 1.0) < 1e-12  # coplanar rings have parallel normals
    lost = G.lost_direction(seq, angles)
    assert np.abs(w @ lost).max() < 1e-12  # perpendicular to every ring's axis
    assert G.lock_distance(seq, angles) < 1e-12
    assert G.rate_factor(seq, angles) > 1e12
    with pytest.raises(TransformError, match="lost direction"):
        G.angle_rates(seq, angles, lost)


@SETTINGS
@given(seqs, angle, angle, angle, st.tuples(angle, angle, angle))
def test_angle_rates_turn_the_object_at_the_asked_angular_velocity(seq, a, b, c, omega):
    angles = np.array([a, b, c])
    if G.lock_distance(seq, angles) < 0.05:
        return
    omega = np.array(omega)
    rates = G.angle_rates(seq, angles, omega)
    h = 1e-6
    r0 = scipy_matrix(seq, angles)
    r1 = scipy_matrix(seq, angles + h * rates)
    skew = (r1 - r0) / h @ r0.T  # dR/dt · Rᵀ = [ω]× (world angular velocity)
    got = np.array([skew[2, 1], skew[0, 2], skew[1, 0]])
    np.testing.assert_allclose(got, omega, atol=1e-4 * (1 + np.abs(rates).max()))


@pytest.mark.parametrize("seq", ["ZYX", "XYZ", "zxy", "ZXZ", "yxy"])
def test_near_lock_the_outer_and_inner_rates_grow_like_one_over_cos_beta(seq):
    pole = poles(seq)[0]
    for d in (0.2, 0.05, 0.01, 0.001):
        angles = [0.3, pole - d, -0.4]
        lost = G.lost_direction(seq, angles)
        rates = G.angle_rates(seq, angles, lost)
        _, order = G.intrinsic_form(seq)
        factor = G.rate_factor(seq, angles)
        expected = 1 / abs(math.sin(d))  # |cos(π/2 − d)| = |sin(0 − d)| = sin d
        assert factor == pytest.approx(expected, rel=1e-9)
        assert abs(rates[order[2]]) == pytest.approx(factor, rel=1e-6)
        assert abs(rates[order[0]]) == pytest.approx(factor * math.cos(d), rel=1e-6)


@SETTINGS
@given(seqs, angle, angle, angle)
def test_the_other_solution_is_the_same_rotation_as_scipy_sees_it(seq, a, b, c):
    other = G.other_solution(seq, [a, b, c])
    np.testing.assert_allclose(scipy_matrix(seq, other), scipy_matrix(seq, [a, b, c]), atol=1e-12)
    assert all(-math.pi < x <= math.pi for x in other)


def test_the_other_solution_formula():
    deg = np.radians
    np.testing.assert_allclose(
        np.degrees(G.other_solution("ZYX", deg([30, 40, 50]))), [-150, 140, -130], atol=1e-12
    )
    np.testing.assert_allclose(
        np.degrees(G.other_solution("ZXZ", deg([30, 40, 50]))), [-150, -40, -130], atol=1e-12
    )


@pytest.mark.parametrize("seq", E.SEQUENCES)
def test_at_lock_only_alpha_plus_or_minus_gamma_counts(seq):
    for pole in poles(seq):
        s = G.lock_combination(seq, pole)
        base = scipy_matrix(seq, [0.7, pole, 0.2])
        for t in (0.3, -1.1, 2.5):
            moved = scipy_matrix(seq, [0.7 + t, pole, 0.2 - s * t])
            np.testing.assert_allclose(moved, base, atol=1e-12)
        # and the other combination does change it
        assert not np.allclose(scipy_matrix(seq, [0.7 + 0.3, pole, 0.2 + s * 0.3]), base)
    with pytest.raises(TransformError, match="not a gimbal-lock pole"):
        G.lock_combination(seq, 0.4)


def test_at_exact_lock_the_extraction_sets_the_third_angle_to_zero_as_scipy():
    for seq in E.SEQUENCES:
        pole = poles(seq)[0]
        R = scipy_matrix(seq, [0.5, pole, 0.2])
        ours = E.matrix_to_euler(seq, R)
        with warnings.catch_warnings():
            warnings.simplefilter("ignore", UserWarning)
            theirs = Rotation.from_matrix(R).as_euler(seq)
        assert ours.locked and ours.angles[2] == 0.0
        np.testing.assert_allclose(scipy_matrix(seq, ours.angles), R, atol=1e-9)
        np.testing.assert_allclose(theirs[2], 0.0, atol=1e-12)


@SETTINGS
@given(st.tuples(angle, angle, angle), st.tuples(angle, angle, angle))
def test_geodesic_angle_is_the_magnitude_of_the_relative_rotation(a, b):
    ra, rb = Rotation.from_euler("ZYX", a), Rotation.from_euler("ZYX", b)
    qa = Q.from_matrix(ra.as_matrix())
    qb = Q.from_matrix(rb.as_matrix())
    expected = (ra.inv() * rb).magnitude()
    assert G.geodesic_angle(qa, qb) == pytest.approx(expected, abs=1e-9)
    assert G.geodesic_angle(qa, -qa) == pytest.approx(0.0, abs=1e-12)


def test_paths_are_smooth_in_quaternions_and_jump_in_angles():
    q0 = Q.from_matrix(scipy_matrix("ZYX", np.radians([-30, 45, 20])))
    q1 = Q.from_matrix(scipy_matrix("ZYX", np.radians([150, 50, -160])))
    qs = G.slerp_path(q0, q1, 361)
    assert np.abs(np.diff(qs, axis=0)).max() < 0.02
    np.testing.assert_allclose(qs[0], q0, atol=1e-12)
    angles, locked = G.angle_track("ZYX", qs)
    for q, a in zip(qs[::40], angles[::40]):
        np.testing.assert_allclose(scipy_matrix("ZYX", a), Q.to_matrix(q), atol=1e-9)
    jumps = G.jumps(angles)
    assert jumps[:, 0].sum() == 1 and jumps[:, 2].sum() == 1 and not jumps[:, 1].any()
    spin = G.spin_path(q0, (0, 1, 0), 2 * math.pi, 73)
    assert np.abs(np.diff(spin, axis=0)).max() < 0.1
    np.testing.assert_allclose(Q.to_matrix(spin[-1]), Q.to_matrix(q0), atol=1e-12)
    with pytest.raises(TransformError, match="samples"):
        G.slerp_path(q0, q1, 1)


def test_rate_curve_and_bad_input():
    b, f = G.rate_curve("ZYX", 5, cap=10)
    np.testing.assert_allclose(np.degrees(b), [-180, -90, 0, 90, 180])
    np.testing.assert_allclose(f, [1, 10, 1, 10, 1])
    with pytest.raises(TransformError, match="angle 2 is not a finite"):
        G.ring_frames("ZYX", [0, math.nan, 0])
    with pytest.raises(TransformError, match="angle 1 is not a finite"):
        G.rotation_axes("ZYX", [math.inf, 0, 0])
    with pytest.raises(TransformError, match="rings 0"):
        G.ring_basis("ZYX", 3)
    with pytest.raises(TransformError, match="unknown axis"):
        G.axis_vector("W")
