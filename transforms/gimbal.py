"""The mechanics of a gimbal of three rings for any of the 24 Euler sequences (numpy only).

A gimbal realises the intrinsic product R = R₁(θ₁)·R₂(θ₂)·R₃(θ₃): the outer ring turns about
the fixed axis a₁ and carries the middle ring, which turns about a₂ (fixed in the outer ring)
and carries the inner ring, which turns about a₃ (fixed in the middle ring) and carries the
object. So the outer ring is the FIRST factor. An extrinsic sequence is the reversed intrinsic
one ("xyz" (a, b, c) = "ZYX" (c, b, a)): its gimbal is the ZYX gimbal with the written angles
in reverse, so the outer ring carries the angle written last.

Each ring is a circle through its own pivots (on its axis a_k) and the pivots of the ring it
carries (on a_{k+1}), as in a real gimbal; the inner ring's second direction is the axis
neither a₂ nor a₃. At the zero pose of a Tait-Bryan gimbal the three rings are mutually
perpendicular. At gimbal lock (middle angle ±90° Tait-Bryan, 0° or 180° proper) the middle
ring lies in the plane of the outer ring and the inner ring's axis lies along the outer
ring's axis: turning the outer or the inner ring turns the object about the same line, and
R depends only on θ₁ ± θ₃.

Angles are radians in the order they are WRITTEN in the sequence (as ``transforms.euler``),
unless a name says "ring" (outer, middle, inner).
"""

from __future__ import annotations

import math

import numpy as np

from transforms import euler
from transforms.errors import TransformError, finite_vector
from transforms.quaternion import from_axis_angle, normalize, qmul, slerp

__all__ = [
    "AXES",
    "angle_rates",
    "angle_track",
    "axis_vector",
    "geodesic_angle",
    "intrinsic_form",
    "jumps",
    "lock_combination",
    "lock_distance",
    "lock_pole",
    "lost_direction",
    "other_solution",
    "rate_curve",
    "rate_factor",
    "ring_angles",
    "ring_basis",
    "ring_frames",
    "rotation_axes",
    "spin_path",
    "slerp_path",
]

AXES = "XYZ"


def axis_vector(axis: str) -> np.ndarray:
    """The unit vector of the coordinate axis "X", "Y" or "Z" (either case)."""
    if not isinstance(axis, str) or axis.upper() not in AXES:
        raise TransformError(f"unknown axis {axis!r}; use X, Y or Z")
    v = np.zeros(3)
    v[AXES.index(axis.upper())] = 1.0
    return v


def _angles(angles) -> np.ndarray:
    a = np.asarray(angles, dtype=np.float64) if not isinstance(angles, str) else None
    if a is not None and a.shape == (3,) and not np.all(np.isfinite(a)):
        i = int(np.flatnonzero(~np.isfinite(a))[0])
        raise TransformError(f"Euler angle {i + 1} is not a finite number (NaN or infinite)")
    return finite_vector(angles, "the list of Euler angles", 3)


def intrinsic_form(seq: str) -> tuple[str, tuple[int, int, int]]:
    """The gimbal's axes from the outer ring in, and which written angle each ring carries.

    "ZYX" → ("ZYX", (0, 1, 2)); the extrinsic "xyz" → ("ZYX", (2, 1, 0)).
    """
    euler.is_intrinsic(seq)  # validates
    if seq.isupper():
        return seq, (0, 1, 2)
    return seq.upper()[::-1], (2, 1, 0)


def ring_angles(seq: str, angles) -> np.ndarray:
    """The angles of the outer, middle and inner ring."""
    _, order = intrinsic_form(seq)
    a = _angles(angles)
    return a[list(order)]


def ring_basis(seq: str, ring: int) -> np.ndarray:
    """3x3 whose columns are ring ``ring``'s pivot axis, its second in-plane axis and its normal,
    in the frame of the ring itself (0 outer, 1 middle, 2 inner).

    The second axis is the pivot axis of the ring it carries (the next axis of the sequence);
    the inner ring's is the axis that is neither the middle's nor its own.
    """
    axes, _ = intrinsic_form(seq)
    if ring not in (0, 1, 2):
        raise TransformError(f"a gimbal has rings 0 (outer), 1 (middle) and 2 (inner), not {ring}")
    a = axis_vector(axes[ring])
    if ring < 2:
        b = axis_vector(axes[ring + 1])
    else:
        b = axis_vector(next(c for c in AXES if c not in axes[1:]))
    return np.column_stack([a, b, np.cross(a, b)])


def ring_frames(seq: str, angles) -> list[np.ndarray]:
    """The orientation (3x3, world) of the outer, middle and inner ring: R₁, R₁·R₂, R₁·R₂·R₃.

    The last one is the object's orientation, ``euler.euler_to_matrix(seq, angles)``.
    """
    axes, _ = intrinsic_form(seq)
    theta = ring_angles(seq, angles)
    frames, f = [], np.eye(3)
    for axis, t in zip(axes, theta):
        f = f @ euler.axis_rotation(axis, t)
        frames.append(f)
    return frames


def rotation_axes(seq: str, angles) -> np.ndarray:
    """Rows: the world directions the outer, middle and inner ring turn about now.

    The outer axis is fixed; the middle one is carried by the outer ring, the inner one by
    the middle ring. An angle's rate turns the object about its ring's axis (ω = Σ θ̇_k·w_k).
    """
    axes, _ = intrinsic_form(seq)
    frames = ring_frames(seq, angles)
    w1 = axis_vector(axes[0])
    w2 = frames[0] @ axis_vector(axes[1])
    w3 = frames[1] @ axis_vector(axes[2])
    return np.array([w1, w2, w3])


def _middle(seq: str, angles) -> float:
    return float(_angles(angles)[1])


def _poles(seq: str) -> tuple[float, float]:
    return (0.5 * math.pi, -0.5 * math.pi) if euler.is_tait_bryan(seq) else (0.0, math.pi)


def _wrap(x: float) -> float:
    r = math.remainder(x, 2.0 * math.pi)
    return math.pi if r <= -math.pi else r + 0.0


def lock_distance(seq: str, angles) -> float:
    """How far (radians) the middle angle is from gimbal lock: from ±π/2 (Tait-Bryan) or
    from 0 and π (proper Euler)."""
    b = _middle(seq, angles)
    return min(abs(_wrap(b - p)) for p in _poles(seq))


def lock_pole(seq: str, angles) -> float:
    """The lock pole nearest the middle angle: π/2 or −π/2 (Tait-Bryan), 0 or π (proper)."""
    b = _middle(seq, angles)
    return min(_poles(seq), key=lambda p: abs(_wrap(b - p)))


def rate_factor(seq: str, angles) -> float:
    """1/|cos β| (Tait-Bryan) or 1/|sin β| (proper): how much faster than the object the
    outer and inner rings must turn to follow a steady rotation at worst; inf at lock."""
    b = _middle(seq, angles)
    c = abs(math.cos(b)) if euler.is_tait_bryan(seq) else abs(math.sin(b))
    return math.inf if c == 0.0 else 1.0 / c


def rate_curve(seq: str, n: int = 361, cap: float = 60.0) -> tuple[np.ndarray, np.ndarray]:
    """(β, rate_factor(β)) over the middle angle's whole turn, −π..π, the factor capped at
    ``cap`` (it is infinite at the poles): for a plot of how the rates grow near lock."""
    n = _samples(n)
    b = np.linspace(-math.pi, math.pi, n)
    c = np.abs(np.cos(b)) if euler.is_tait_bryan(seq) else np.abs(np.sin(b))
    with np.errstate(divide="ignore"):
        f = np.where(c > 1.0 / cap, 1.0 / np.maximum(c, 1e-300), cap)
    return b, f


def lost_direction(seq: str, angles) -> np.ndarray:
    """The unit direction ω the gimbal follows worst: perpendicular to the outer and middle
    axes. At lock the inner axis lies along the outer one, so no small change of the three
    angles turns the object about this direction (the lost degree of freedom).

    Its sign is chosen so the largest component is positive (one answer on every machine).
    """
    w = rotation_axes(seq, angles)
    d = np.cross(w[0], w[1])
    d = d / np.linalg.norm(d)
    k = int(np.argmax(np.abs(d) + np.array([2e-12, 1e-12, 0.0])))  # ties: x before y before z
    return (d if d[k] > 0 else -d) + 0.0


def angle_rates(seq: str, angles, omega) -> np.ndarray:
    """The rates of the written angles that turn the object at the angular velocity ``omega``
    (world, radians per unit time): the solution of Σ θ̇_k·w_k = ω.

    Raises TransformError at lock, where some ω cannot be followed at all.
    """
    w = rotation_axes(seq, angles)
    om = finite_vector(omega, "the angular velocity", 3)
    det = float(np.linalg.det(w.T))
    if abs(det) < 1e-12:
        raise TransformError(
            "at gimbal lock the three ring axes lie in one plane: no angle rates follow a "
            "rotation about the lost direction"
        )
    ring_rates = np.linalg.solve(w.T, om)
    _, order = intrinsic_form(seq)
    out = np.empty(3)
    out[list(order)] = ring_rates
    return out


def other_solution(seq: str, angles) -> np.ndarray:
    """The other angle triple of the same rotation: (α + π, π − β, γ + π) for Tait-Bryan,
    (α + π, −β, γ + π) for proper Euler; every angle in (−π, π]."""
    a, b, c = _angles(angles).tolist()
    mid = math.pi - b if euler.is_tait_bryan(seq) else -b
    return np.array([_wrap(a + math.pi), _wrap(mid), _wrap(c + math.pi)])


def lock_combination(seq: str, pole: float) -> int:
    """s = +1 or −1 such that, with the middle angle at ``pole``, R depends only on α + s·γ
    (the first and the last written angle).

    The middle rotation turns the inner axis onto ε·(the outer axis), so
    R₂(β₀)·R₃(θ₃) = R₁(ε·θ₃)·R₂(β₀) and R = R₁(θ₁ + ε·θ₃)·R₂(β₀); for an extrinsic sequence
    θ₁ and θ₃ are γ and α, which gives the same s.
    """
    if not any(abs(_wrap(pole - p)) < 1e-9 for p in _poles(seq)):
        raise TransformError(f"{pole!r} is not a gimbal-lock pole of {seq}")
    axes, _ = intrinsic_form(seq)
    turned = euler.axis_rotation(axes[1], pole) @ axis_vector(axes[2])
    eps = float(turned @ axis_vector(axes[0]))
    return 1 if eps > 0 else -1


def geodesic_angle(q0, q1) -> float:
    """The angle (radians, 0..π) of the rotation that takes orientation q0 to q1; q and −q are
    the same orientation."""
    a, b = normalize(q0), normalize(q1)
    if float(a @ b) < 0.0:
        b = -b
    return 4.0 * math.atan2(float(np.linalg.norm(a - b)), float(np.linalg.norm(a + b)))


def slerp_path(q0, q1, n: int = 241) -> np.ndarray:
    """(n, 4) unit quaternions from q0 to q1 along the shortest great arc."""
    n = _samples(n)
    return np.array([slerp(q0, q1, t) for t in np.linspace(0.0, 1.0, n)])


def spin_path(q0, axis, turn: float = 2.0 * math.pi, n: int = 241) -> np.ndarray:
    """(n, 4) unit quaternions of a steady spin: R(axis, t·turn)·q0 for t from 0 to 1 (the
    axis is fixed in the world)."""
    n = _samples(n)
    start = normalize(q0)
    out = np.array([qmul(from_axis_angle(axis, t * turn), start) for t in np.linspace(0, 1, n)])
    # Continuous in 4D as the spin is in 3D: the sign of q never flips along the path.
    return out


def _samples(n) -> int:
    if isinstance(n, bool) or not isinstance(n, (int, np.integer)) or not 2 <= n <= 100_000:
        raise TransformError(f"a path needs 2 to 100000 samples, got {n!r}")
    return int(n)


def angle_track(seq: str, quaternions) -> tuple[np.ndarray, np.ndarray]:
    """The written angles (n, 3) of each orientation as ``euler.matrix_to_euler`` reads them
    (principal values, so they wrap and jump), and whether each sample was at lock (n,)."""
    from transforms.quaternion import to_matrix

    qs = np.asarray(quaternions, dtype=np.float64)
    out = np.empty((len(qs), 3))
    locked = np.zeros(len(qs), dtype=bool)
    for i, q in enumerate(qs):
        ea = euler.matrix_to_euler(seq, to_matrix(q))
        out[i] = ea.angles
        locked[i] = ea.locked
    return out, locked


def jumps(values, threshold: float = 0.5 * math.pi) -> np.ndarray:
    """(n − 1,) True where a sampled angle track jumps (changes by more than ``threshold``
    between neighbours): a wrap at ±π or a flip near lock, not a turn."""
    v = np.asarray(values, dtype=np.float64)
    return np.abs(np.diff(v, axis=0)) > threshold
