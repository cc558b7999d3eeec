"""Euler angles against scipy.spatial.transform.Rotation (the oracle for the names' meaning)."""

import math
import warnings

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from pyglm import glm
from scipy.spatial.transform import Rotation

from transforms import euler as E
from transforms import quaternion as Q
from transforms.errors import TransformError

SETTINGS = settings(max_examples=200, deadline=None)

seqs = st.sampled_from(E.SEQUENCES)
angle = st.floats(-math.pi, math.pi, allow_nan=False)
wide_angle = st.floats(-3 * math.pi, 3 * math.pi, allow_nan=False)
# Distances from a gimbal-lock pole: exactly at it, inside the lock tolerance, and just outside.
offsets = st.sampled_from([0.0, 1e-15, 1e-12, 1e-11, 1e-10, 2e-10, 1e-9, 1e-8, 1e-7, 1e-5, 1e-3])
ROUND_TRIP = 1e-9


def scipy_euler(seq, R):
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", UserWarning)  # scipy's "Gimbal lock detected"
        return Rotation.from_matrix(R).as_euler(seq)


def poles(seq):
    return (math.pi / 2, -math.pi / 2) if E.is_tait_bryan(seq) else (0.0, math.pi)


def middle_range(seq):
    return (-math.pi / 2, math.pi / 2) if E.is_tait_bryan(seq) else (0.0, math.pi)


def wrapped_diff(a, b):
    d = np.asarray(a) - np.asarray(b)
    return (d + math.pi) % (2 * math.pi) - math.pi


def distance_from_lock(seq, b):
    return min(abs(b - p) for p in poles(seq))


def assert_in_range(seq, angles):
    lo, hi = middle_range(seq)
    assert -math.pi < angles[0] <= math.pi
    assert -math.pi < angles[2] <= math.pi
    assert lo <= angles[1] <= hi


def test_there_are_24_sequences_named_as_scipy():
    tb = ["XYZ", "XZY", "YXZ", "YZX", "ZXY", "ZYX"]
    proper = ["XYX", "XZX", "YXY", "YZY", "ZXZ", "ZYZ"]
    assert len(E.SEQUENCES) == 24 == len(set(E.SEQUENCES))
    assert set(E.SEQUENCES) == {*tb, *proper, *(s.lower() for s in tb + proper)}
    assert all(s.isupper() for s in E.SEQUENCES[:12])
    assert all(s.islower() for s in E.SEQUENCES[12:])
    assert [s for s in E.SEQUENCES if E.is_tait_bryan(s)] == tb + [s.lower() for s in tb]
    assert E.is_intrinsic("ZYX") and not E.is_intrinsic("zyx")


@pytest.mark.parametrize("bad", ["XYY", "xYz", "ABC", "", "XYZX", 3, None])
def test_invalid_sequence_names_the_valid_ones(bad):
    with pytest.raises(TransformError, match="XYZ, XZY.*ZYZ.*lower case"):
        E.euler_to_matrix(bad, [0, 0, 0])
    with pytest.raises(TransformError, match="unknown Euler sequence"):
        E.matrix_to_euler(bad, np.eye(3))


@SETTINGS
@given(seqs, wide_angle, wide_angle, wide_angle)
def test_euler_to_matrix_matches_scipy(seq, a, b, c):
    R = E.euler_to_matrix(seq, [a, b, c])
    assert R.shape == (3, 3) and R.dtype == np.float64
    assert np.allclose(R, Rotation.from_euler(seq, [a, b, c]).as_matrix(), atol=1e-12)


def test_intrinsic_and_extrinsic_meanings():
    a, b, c = 0.3, -0.7, 1.1

    def rot(axis, t):  # GLM as an independent source of the elementary rotations
        m = glm.rotate(glm.dmat4(1.0), t, glm.dvec3(*np.eye(3)[axis]))
        return np.array([[m[j][i] for j in range(3)] for i in range(3)])

    rx, ry, rz = (lambda t, k=k: rot(k, t) for k in range(3))
    assert np.allclose(E.euler_to_matrix("XYZ", [a, b, c]), rx(a) @ ry(b) @ rz(c))
    assert np.allclose(E.euler_to_matrix("xyz", [a, b, c]), rz(c) @ ry(b) @ rx(a))
    assert np.allclose(E.euler_to_matrix("ZXZ", [a, b, c]), rz(a) @ rx(b) @ rz(c))
    assert np.allclose(E.euler_to_matrix("zxz", [a, b, c]), rz(c) @ rx(b) @ rz(a))
    # Erratum 3: Ry(+90°) takes +z to +x.
    assert np.allclose(E.euler_to_matrix("XYZ", [0, math.pi / 2, 0]) @ [0, 0, 1], [1, 0, 0])


@SETTINGS
@given(seqs, angle, angle, angle)
def test_extrinsic_is_the_reversed_intrinsic(seq, a, b, c):
    rev = seq[::-1].swapcase()
    assert np.allclose(E.euler_to_matrix(seq, [a, b, c]), E.euler_to_matrix(rev, [c, b, a]))


@SETTINGS
@given(st.integers(0, 2**32 - 1), seqs)
def test_matrix_to_euler_round_trips_random_rotations_and_agrees_with_scipy(seed, seq):
    R = Rotation.random(random_state=seed).as_matrix()
    ea = E.matrix_to_euler(seq, R)
    assert ea.seq == seq
    assert_in_range(seq, ea.angles)
    assert np.allclose(E.euler_to_matrix(seq, ea.angles), R, atol=1e-12)
    theirs = scipy_euler(seq, R)
    assert np.allclose(Rotation.from_euler(seq, theirs).as_matrix(), R, atol=1e-9)
    if distance_from_lock(seq, ea.angles[1]) > 1e-4:
        # Away from lock the angles are unique (up to 2π), so they must be scipy's too.
        assert not ea.locked
        assert np.allclose(wrapped_diff(ea.angles, theirs), 0.0, atol=1e-9)


@SETTINGS
@given(seqs, angle, angle, angle)
def test_angles_round_trip_away_from_lock(seq, a, b, c):
    if not E.is_tait_bryan(seq):
        b = abs(b)
    else:
        b = b / 2
    R = E.euler_to_matrix(seq, [a, b, c])
    ea = E.matrix_to_euler(seq, R)
    # Within LOCK_TOL of a pole the zeroed third angle costs up to about 2·LOCK_TOL.
    tol = 1e-12 if distance_from_lock(seq, b) > 1e-6 else ROUND_TRIP
    assert np.allclose(E.euler_to_matrix(seq, ea.angles), R, atol=tol)
    if distance_from_lock(seq, b) > 1e-4:
        assert np.allclose(wrapped_diff(ea.angles, [a, b, c]), 0.0, atol=1e-9)


@SETTINGS
@given(seqs, st.integers(0, 1), offsets, st.sampled_from([1, -1]), angle, angle)
def test_round_trip_at_and_near_gimbal_lock_at_both_poles(seq, pole, offset, side, a, c):
    p = poles(seq)[pole]
    b = p + side * offset
    R = E.euler_to_matrix(seq, [a, b, c])
    ea = E.matrix_to_euler(seq, R)
    assert_in_range(seq, ea.angles)
    assert np.abs(E.euler_to_matrix(seq, ea.angles) - R).max() < ROUND_TRIP
    if offset < E.LOCK_TOL / 2:
        assert ea.locked
    if offset > 2 * E.LOCK_TOL:
        assert not ea.locked
    if ea.locked:
        assert ea.angles[2] == 0.0
        assert abs(ea.angles[1] - p) < 2 * E.LOCK_TOL


@pytest.mark.parametrize("seq", E.SEQUENCES)
def test_exact_lock_sets_third_angle_to_zero_like_scipy(seq):
    for p in poles(seq):
        R = E.euler_to_matrix(seq, [0.4, p, -1.3])
        ea = E.matrix_to_euler(seq, R)
        assert ea.locked
        assert ea.angles[2] == 0.0
        assert np.allclose(E.euler_to_matrix(seq, ea.angles), R, atol=1e-14)
        # scipy makes the same choice, so at exact lock even the angles agree.
        assert np.allclose(wrapped_diff(ea.angles, scipy_euler(seq, R)), 0.0, atol=1e-12)
        # The first angle carries 0.4 ± 1.3 depending on the pole and the axis signs.
        assert min(abs(wrapped_diff(ea.angles[0], v)) for v in (-0.9, 1.7, 0.9, -1.7)) < 1e-12


def test_gimbal_lock_example_yaw_pitch_roll():
    # Pitch 90° in ZYX (yaw, pitch, roll): yaw and roll turn about the same line.
    R1 = E.euler_to_matrix("ZYX", [0.5, math.pi / 2, 0.2])
    R2 = E.euler_to_matrix("ZYX", [0.7, math.pi / 2, 0.0])
    R3 = E.euler_to_matrix("ZYX", [0.4, math.pi / 2, 0.1])
    assert np.allclose(R1, R3)
    assert not np.allclose(R1, R2)  # at +90° only yaw − roll counts: 0.3, 0.3, 0.7
    ea = E.matrix_to_euler("ZYX", R1)
    assert ea.locked and np.allclose(ea.angles, [0.3, math.pi / 2, 0.0])


def test_ranges_and_wrapping_at_pi():
    ea = E.matrix_to_euler("XYZ", E.euler_to_matrix("XYZ", [math.pi, 0.2, -math.pi]))
    assert np.allclose(ea.angles, [math.pi, 0.2, math.pi])
    ea = E.matrix_to_euler("ZXZ", E.euler_to_matrix("ZXZ", [0.3, -0.5, 0.1]))
    # A negative middle angle of a proper sequence comes back as +0.5 with a, c moved by π.
    assert np.allclose(ea.angles, [0.3 - math.pi, 0.5, 0.1 - math.pi])
    assert ea.degrees[1] == pytest.approx(math.degrees(0.5))


def test_identity_is_all_zero_and_locked_only_for_proper():
    for seq in E.SEQUENCES:
        ea = E.matrix_to_euler(seq, np.eye(3))
        assert np.allclose(ea.angles, 0.0)
        assert ea.locked == (not E.is_tait_bryan(seq))


def test_matrix_to_euler_accepts_4x4_and_rejects_non_rotations():
    q = Q.from_axis_angle([1, 2, 3], 0.6)
    ea = E.matrix_to_euler("yxz", Q.to_matrix4(q))
    assert np.allclose(E.euler_to_matrix("yxz", ea.angles), Q.to_matrix(q))
    with pytest.raises(TransformError, match="not a rotation"):
        E.matrix_to_euler("XYZ", np.diag([1.0, 2.0, 1.0]))
    with pytest.raises(TransformError, match="mirror"):
        E.matrix_to_euler("XYZ", np.diag([1.0, 1.0, -1.0]))
    with pytest.raises(TransformError, match="needs 3 numbers"):
        E.euler_to_matrix("XYZ", [1, 2])
    with pytest.raises(TransformError, match="Euler angle 2 is not a finite number"):
        E.euler_to_matrix("XYZ", [1, float("nan"), 2])


@pytest.mark.parametrize("seq", ["XYZ", "zyx", "ZXZ", "yxy"])
def test_describe_ranges_documents_ranges_and_lock(seq):
    text = E.describe_ranges(seq)
    assert seq in text
    assert "(−π, π]" in text
    assert "angle 3 is then set to 0" in text
    if E.is_tait_bryan(seq):
        assert "[−π/2, π/2]" in text and "Tait-Bryan" in text
    else:
        assert "[0, π]" in text and "proper" in text
    assert ("intrinsic" in text) == seq.isupper()


@SETTINGS
@given(seqs, wide_angle, wide_angle, wide_angle)
def test_euler_to_quaternion_has_the_matrix_and_matches_scipy(seq, a, b, c):
    q = E.euler_to_quaternion(seq, [a, b, c])
    assert abs(np.linalg.norm(q) - 1) < 1e-12
    np.testing.assert_allclose(Q.to_matrix(q), E.euler_to_matrix(seq, [a, b, c]), atol=1e-12)
    x, y, z, w = Rotation.from_euler(seq, [a, b, c]).as_quat()
    assert abs(abs(float(q @ [w, x, y, z])) - 1) < 1e-12  # the same rotation, up to sign


def test_euler_to_quaternion_keeps_the_full_turn():
    np.testing.assert_allclose(
        E.euler_to_quaternion("ZYX", [2 * math.pi, 0, 0]), [-1, 0, 0, 0], atol=1e-15
    )
    np.testing.assert_allclose(
        E.euler_to_quaternion("ZYX", [math.pi / 2, 0, 0]),
        [math.sqrt(0.5), 0, 0, math.sqrt(0.5)],
        atol=1e-15,
    )
    with pytest.raises(TransformError, match="unknown Euler sequence"):
        E.euler_to_quaternion("ZZY", [0, 0, 0])
