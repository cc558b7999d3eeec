"""Where the gimbal view puts its items for one pose: 4x4 matrices and label points, no Qt.

The meshes are built once in their own frames (a ring lies in its xy-plane with its pivots
on x and the pivots of the ring it carries on y); a pose only moves them. So the view asks
this module for matrices and never computes a rotation itself.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from state.gimbal.document import RING_RADII, Derived
from transforms import gimbal
from transforms.meshes import arrow_matrix

#: Where on each ring (degrees round its plane from its pivot axis) its label sits: apart
#: from the pivots and from each other in the default view.
LABEL_ANGLES = (50.0, 140.0, 230.0)
#: Lengths of the three rotation-axis arrows (outer, middle, inner): different, so that at
#: lock the inner arrow lying along the outer one is still seen as two arrows.
AXIS_LENGTHS = (2.15, 1.85, 1.6)
LOST_LENGTH = 2.0
#: The airplane's size in the inner ring (its mesh is 1.6 long).
AIRPLANE_SCALE = 1.0


def _embed(m3: np.ndarray, scale: float = 1.0) -> np.ndarray:
    m = np.eye(4)
    m[:3, :3] = m3 * scale
    return m


@dataclass(frozen=True)
class Scene:
    rings: tuple[np.ndarray, ...]  # 4x4 of each ring mesh (outer, middle, inner)
    airplane: np.ndarray  # 4x4
    axes: tuple[np.ndarray, ...]  # 4x4 of the arrow mesh (length 1) along each ring's axis
    axis_vectors: np.ndarray  # rows: the world axes the rings turn about now
    axis_letters: str  # the axis each ring turns about in its own frame, outer first
    lost: np.ndarray  # 4x4 of the lost-direction arrow
    lost_vector: np.ndarray
    ring_label_points: tuple[np.ndarray, ...]  # world points for the rings' labels
    axis_label_points: tuple[np.ndarray, ...]  # at the tips of the axis arrows
    lost_label_point: np.ndarray
    stand: np.ndarray  # (4, 3) the two fixed bearings of the outer ring, as line segments


def ring_circle(radius: float, n: int = 96) -> np.ndarray:
    """(n, 3) points round a ring of ``radius`` in its own frame (its xy-plane)."""
    t = np.linspace(0.0, 2.0 * math.pi, n, endpoint=False)
    return np.stack([radius * np.cos(t), radius * np.sin(t), np.zeros(n)], axis=1)


def ring_placement(derived: Derived, ring: int) -> np.ndarray:
    """3x3: the ring's own frame in the world (its frame times its plane's basis)."""
    seq = derived.pose.sequence
    return derived.frames[ring] @ gimbal.ring_basis(seq, ring)


def build_scene(derived: Derived) -> Scene:
    axes_letters, _ = derived.intrinsic
    rings, labels = [], []
    for k in range(3):
        place = ring_placement(derived, k)
        rings.append(_embed(place))
        a = math.radians(LABEL_ANGLES[k])
        r = RING_RADII[k] + 0.12
        labels.append(place @ np.array([r * math.cos(a), r * math.sin(a), 0.0]))
    w = derived.axes
    axis_mats = tuple(arrow_matrix((0, 0, 0), w[k] * AXIS_LENGTHS[k], 1.0) for k in range(3))
    tips = tuple(w[k] * (AXIS_LENGTHS[k] + 0.14) for k in range(3))
    lost = derived.lost_direction
    a1 = gimbal.axis_vector(axes_letters[0])
    r0 = RING_RADII[0]
    stand = np.array([a1 * r0, a1 * (r0 + 0.35), -a1 * r0, -a1 * (r0 + 0.35)])
    return Scene(
        rings=tuple(rings),
        airplane=_embed(derived.matrix, AIRPLANE_SCALE),
        axes=axis_mats,
        axis_vectors=w,
        axis_letters=axes_letters,
        lost=arrow_matrix((0, 0, 0), lost * LOST_LENGTH, 1.0),
        lost_vector=lost,
        ring_label_points=tuple(labels),
        axis_label_points=tips,
        lost_label_point=lost * (LOST_LENGTH + 0.16),
        stand=stand,
    )


def ring_points_world(derived: Derived, ring: int, n: int = 96) -> np.ndarray:
    """(n, 3) world points round ring ``ring`` (picking it under the mouse)."""
    return ring_circle(RING_RADII[ring], n) @ ring_placement(derived, ring).T


def orientation_matrix(q) -> np.ndarray:
    """The 4x4 pose of an airplane at orientation ``q`` (w, x, y, z): a lesson's target."""
    from transforms import quaternion as Q

    return _embed(Q.to_matrix(q), AIRPLANE_SCALE)
