"""Where the gimbal view puts its items for one pose: 4x4 matrices and label points, no Qt.

The meshes are built once in their own frames (a ring lies in its xy-plane with its pivots
on x and the pivots of the ring it carries on y); a pose only moves them. So the view asks
this module for matrices and never computes a rotation itself.

:func:`place_labels` puts the rings' angle labels in screen space: each is pushed outward
from the gimbal's centre, along the ray through its point on its ring, until it clears every
ring, every arrow and the labels placed before it (a thin leader line joins it to its ring).
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from functools import lru_cache

import numpy as np

from state.gimbal.document import RING_RADII, Derived
from transforms import gimbal
from transforms.meshes import arrow_matrix

#: Where on each ring (degrees round its plane from its pivot axis) its label's leader line
#: starts: apart from the pivots and from each other in the default view.
LABEL_ANGLES = (50.0, 140.0, 230.0)
#: Lengths of the three rotation-axis arrows (outer, middle, inner): different, so that at
#: lock the inner arrow lying along the outer one is still seen as two arrows, and all well
#: beyond the outer ring (radius 1.55), where they are not hidden among the rings.
AXIS_LENGTHS = (2.15, 2.1, 1.9)
LOST_LENGTH = 2.0
#: The world axes' length in the view (its labels sit at 1.1 times it).
WORLD_AXIS_LENGTH = 2.5
#: The airplane's size in the inner ring (its mesh is 1.6 long).
AIRPLANE_SCALE = 1.0
#: The stand's two bearings in the outer ring's own frame: on its pivot axis (its x), which
#: the outer ring's own rotation leaves in place, so they ride on the ring and never change.
STAND = np.array(
    [[RING_RADII[0], 0, 0], [RING_RADII[0] + 0.35, 0, 0],
     [-RING_RADII[0], 0, 0], [-RING_RADII[0] - 0.35, 0, 0]]
)  # fmt: skip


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
    ring_label_points: tuple[np.ndarray, ...]  # world points on the rings for their labels
    axis_label_points: tuple[np.ndarray, ...]  # at the tips of the axis arrows
    lost_label_point: np.ndarray
    stand: np.ndarray  # (4, 3) the two fixed bearings of the outer ring, as line segments
    airplane_points: np.ndarray  # (m, 3) points of the airplane (labels keep off its wings)
    locked: bool = False  # the lost-direction arrow is drawn


def ring_circle(radius: float, n: int = 96) -> np.ndarray:
    """(n, 3) points round a ring of ``radius`` in its own frame (its xy-plane)."""
    return radius * _unit_circle(int(n))


@lru_cache(maxsize=8)
def _unit_circle(n: int) -> np.ndarray:
    t = np.linspace(0.0, 2.0 * math.pi, n, endpoint=False)
    out = np.stack([np.cos(t), np.sin(t), np.zeros(n)], axis=1)
    out.flags.writeable = False
    return out


@lru_cache(maxsize=96)
def _basis(seq: str, ring: int) -> np.ndarray:
    out = gimbal.ring_basis(seq, ring)
    out.flags.writeable = False
    return out


def ring_placement(derived: Derived, ring: int) -> np.ndarray:
    """3x3: the ring's own frame in the world (its frame times its plane's basis)."""
    return derived.frames[ring] @ _basis(derived.pose.sequence, ring)


def _arrow(vector: np.ndarray) -> np.ndarray:
    return arrow_matrix((0.0, 0.0, 0.0), vector, 1.0)


def build_scene(derived: Derived) -> Scene:
    """Everything the view places for this pose (``Derived.scene`` keeps it for the pose, so
    the items, the mouse and the labels share one)."""
    axes_letters, _ = derived.intrinsic
    rings, labels = [], []
    for k in range(3):
        place = ring_placement(derived, k)
        rings.append(_embed(place))
        a = math.radians(LABEL_ANGLES[k])
        r = RING_RADII[k]
        labels.append(place @ np.array([r * math.cos(a), r * math.sin(a), 0.0]))
    w = derived.axes
    axis_mats = tuple(_arrow(w[k] * AXIS_LENGTHS[k]) for k in range(3))
    tips = tuple(w[k] * (AXIS_LENGTHS[k] + 0.14) for k in range(3))
    lost = derived.lost_direction
    return Scene(
        rings=tuple(rings),
        airplane=_embed(derived.matrix, AIRPLANE_SCALE),
        axes=axis_mats,
        axis_vectors=w,
        axis_letters=axes_letters,
        lost=_arrow(lost * LOST_LENGTH),
        lost_vector=lost,
        ring_label_points=tuple(labels),
        axis_label_points=tips,
        lost_label_point=lost * (LOST_LENGTH + 0.16),
        stand=STAND @ rings[0][:3, :3].T,
        airplane_points=_airplane_samples() @ (derived.matrix * AIRPLANE_SCALE).T,
        locked=derived.locked,
    )


@lru_cache(maxsize=1)
def _airplane_samples() -> np.ndarray:
    """The airplane mesh's vertices and its edges' midpoints (its own frame)."""
    from transforms.meshes import airplane

    m = airplane()
    v = np.asarray(m.vertices, dtype=np.float64)
    mids = v[np.asarray(m.edges, dtype=int)].mean(axis=1) if len(m.edges) else v[:0]
    out = np.concatenate([v, mids])
    out.flags.writeable = False
    return out


def ring_points_world(derived: Derived, ring: int, n: int = 96) -> np.ndarray:
    """(n, 3) world points round ring ``ring`` (picking it under the mouse)."""
    return ring_circle(RING_RADII[ring], n) @ ring_placement(derived, ring).T


def keep_out_points(scene: Scene, n: int = 72, arrows: bool = True) -> np.ndarray:
    """World points (sampled) that labels must not cover: the three rings, the airplane, the
    world axes with their heads, and, if shown, the rotation-axis arrows and at lock the
    lost direction's."""
    parts = [_unit_circle(n) * RING_RADII[k] @ scene.rings[k][:3, :3].T for k in range(3)]
    parts.append(scene.airplane_points)
    parts.append(_world_axis_samples())
    t = np.linspace(0.15, 1.0, 16)[:, None]
    if arrows:
        for k in range(3):
            parts.append(t * scene.axis_vectors[k] * AXIS_LENGTHS[k])
    if scene.locked:
        parts.append(t * scene.lost_vector * LOST_LENGTH)
    return np.concatenate(parts)


@lru_cache(maxsize=1)
def _world_axis_samples() -> np.ndarray:
    out = np.concatenate(
        [np.outer(np.linspace(0.3, 1.0, 24) * WORLD_AXIS_LENGTH, a) for a in np.eye(3)]
    )
    out.flags.writeable = False
    return out


def place_labels(
    anchors,
    sizes,
    centre,
    keep_out,
    bounds,
    obstacles=(),
    gap: float = 6.0,
    margin: float = 3.0,
    keep=None,
    leaders=None,
) -> np.ndarray:
    """Screen boxes (n, 4: x0, y0, x1, y1) for texts of ``sizes`` (n, 2: w, h) labelling the
    points ``anchors`` (n, 2), in pixels.

    ``keep`` (n, 2), optional: each box's offset from its anchor last time (top-left minus
    anchor; NaN for none). A box that is still free there, and still outward of its anchor,
    stays: while the gimbal turns the labels ride with their rings instead of hopping about,
    and the search below runs only for the ones that must move.

    Each box starts against its anchor on the side away from ``centre`` and moves outward
    along the ray from the centre through the anchor until no point of ``keep_out`` (m, 2:
    the drawn rings and arrows, sampled) lies within ``gap`` of it and it overlaps neither
    the boxes placed before it, their leader lines, nor ``obstacles`` (k, 4). If that ray
    leaves ``bounds`` (w, h) first, rays turned by up to ±90° are tried and the nearest free
    place wins. When no place is free (a tiny view), the box still stays clear of the other
    labels.

    ``leaders`` (n, bool), optional (default all): which labels are joined to their anchor by
    a line (any label further than LEADER_PIXELS from its anchor is too). When a label's line
    would cross a label placed before it, the two are placed the other way round.

    Along one ray the places each point or box forbids form an interval of the distance, so
    the nearest free place is found exactly, without stepping.
    """
    anchors = np.asarray(anchors, dtype=np.float64).reshape(-1, 2)
    n = len(anchors)
    args = (centre, keep_out, bounds, obstacles, gap, margin)
    order = list(range(n))
    sizes = np.asarray(sizes, dtype=np.float64).reshape(-1, 2)
    keep = None if keep is None else np.asarray(keep, dtype=np.float64).reshape(-1, 2)
    led = np.ones(n, dtype=bool) if leaders is None else np.asarray(leaders, dtype=bool)
    first = None
    for _attempt in range(3):
        boxes = np.empty((n, 4))
        placed = _place_in_order(
            anchors[order],
            sizes[order],
            *args,
            keep=None if keep is None else keep[order],
            leaders=led[order],
        )
        boxes[order] = placed
        crossing = _first_crossing(anchors[order], placed, led[order])
        if crossing is None:
            return boxes
        first = boxes if first is None else first
        i, j = crossing  # the label at position i crosses the one placed at j < i
        order.insert(j, order.pop(i))
        keep = None  # a new order: the labels find new places
    return first


#: A label further than this from its anchor gets a leader line (pixels).
LEADER_PIXELS = 10.0


def leader_end(anchor, box) -> tuple[float, float]:
    """Where a label's leader line from ``anchor`` meets its ``box`` (x0, y0, x1, y1): on the
    way to the box's centre, so the line follows the ray the label was pushed out along."""
    ax, ay = float(anchor[0]), float(anchor[1])
    dx, dy = (box[0] + box[2]) / 2 - ax, (box[1] + box[3]) / 2 - ay
    t = 0.0
    for d, a, lo, hi in ((dx, ax, box[0], box[2]), (dy, ay, box[1], box[3])):
        if lo <= a <= hi:
            continue  # already between this pair of sides
        # The centre is between them and the anchor is not, so d is not 0.
        t = max(t, ((lo if a < lo else hi) - a) / d)
    t = min(t, 1.0)
    return ax + dx * t, ay + dy * t


def _leader_points(anchor, box, led: bool, n: int = 10) -> np.ndarray:
    """Points along the line from ``anchor`` to ``box`` (none when it has no line)."""
    end = leader_end(anchor, box)
    if not led and math.hypot(end[0] - anchor[0], end[1] - anchor[1]) <= LEADER_PIXELS:
        return np.zeros((0, 2))
    t = np.linspace(0.0, 1.0, n)[:, None]
    return np.asarray(anchor, dtype=np.float64) * (1 - t) + np.asarray(end) * t


def _ray_hits(anchor, dx, dy, length, rects) -> np.ndarray:
    """Per ray (dx, dy from ``anchor``, up to ``length``): whether it runs through one of
    ``rects`` (r, 4: x0, y0, x1, y1, taken a pixel smaller)."""
    dx = np.where(np.abs(dx) < 1e-9, 1e-9, dx)[:, None]
    dy = np.where(np.abs(dy) < 1e-9, 1e-9, dy)[:, None]
    x0, y0 = rects[:, 0] + 1 - anchor[0], rects[:, 1] + 1 - anchor[1]
    x1, y1 = rects[:, 2] - 1 - anchor[0], rects[:, 3] - 1 - anchor[1]
    tx0, tx1 = x0 / dx, x1 / dx
    ty0, ty1 = y0 / dy, y1 / dy
    enter = np.maximum(np.minimum(tx0, tx1), np.minimum(ty0, ty1))
    leave = np.minimum(np.maximum(tx0, tx1), np.maximum(ty0, ty1))
    hit = (enter < leave) & (leave > 0) & (enter < np.asarray(length)[:, None])
    return hit.any(axis=1)


def _line_hits(line, rects) -> bool:
    """Whether any point of ``line`` lies inside one of ``rects`` (a pixel smaller)."""
    if not len(line) or not len(rects):
        return False
    r = np.asarray(rects, dtype=np.float64).reshape(-1, 4)
    px, py = line[:, 0][:, None], line[:, 1][:, None]
    inside = (px > r[:, 0] + 1) & (px < r[:, 2] - 1) & (py > r[:, 1] + 1) & (py < r[:, 3] - 1)
    return bool(inside.any())


def _first_crossing(anchors, boxes, leaders):
    """(i, j): the first label i whose leader line runs through a box j placed before it."""
    for i in range(1, len(boxes)):
        line = _leader_points(anchors[i], boxes[i], leaders[i], 16)[1:-1]
        if not len(line):
            continue
        for j in range(i):
            x0, y0, x1, y1 = boxes[j]
            inside = (line[:, 0] > x0 + 1) & (line[:, 0] < x1 - 1)
            inside &= (line[:, 1] > y0 + 1) & (line[:, 1] < y1 - 1)
            if inside.any():
                return i, j
    return None


def _place_in_order(
    anchors,
    sizes,
    centre,
    keep_out,
    bounds,
    obstacles=(),
    gap: float = 6.0,
    margin: float = 3.0,
    keep=None,
    leaders=None,
) -> np.ndarray:
    """:func:`place_labels` for the labels in the order given."""
    anchors = np.asarray(anchors, dtype=np.float64).reshape(-1, 2)
    sizes = np.asarray(sizes, dtype=np.float64).reshape(-1, 2)
    pts = np.asarray(keep_out, dtype=np.float64).reshape(-1, 2)
    c = np.asarray(centre, dtype=np.float64).reshape(2)
    width, height = float(bounds[0]), float(bounds[1])
    placed = [tuple(map(float, r)) for r in np.asarray(obstacles, dtype=np.float64).reshape(-1, 4)]
    keep = None if keep is None else np.asarray(keep, dtype=np.float64).reshape(-1, 2)
    out = []
    lines = [pts]  # and the leader lines placed so far: no label sits on another's line
    for i, (anchor, (w, h)) in enumerate(zip(anchors, sizes)):
        d0 = anchor - c
        pts = np.concatenate(lines) if len(lines) > 1 else lines[0]
        led = True if leaders is None else bool(leaders[i])
        if keep is not None and i < len(keep) and np.isfinite(keep[i]).all():
            x, y = anchor + keep[i]
            box = (float(x), float(y), float(x + w), float(y + h))
            if _still_free(
                x, y, w, h, anchor, d0, pts, placed, width, height, gap, margin
            ) and not (led and _line_hits(_leader_points(anchor, box, led, 16)[1:-1], placed)):
                placed.append(box)
                out.append(box)
                lines.append(_leader_points(anchor, box, led))
                continue
        base = math.atan2(d0[1], d0[0]) if math.hypot(*d0) > 1.0 else -0.25 * math.pi
        # Things to keep clear of, as centres and half sizes (the points grown by the gap);
        # the rays all go forward, so what lies well behind the anchor never matters.
        ahead = (pts - anchor) @ np.array([math.cos(base), math.sin(base)]) > -(w + h + gap)
        pts_here = pts[ahead]
        rects = np.array(placed).reshape(-1, 4)
        qx = np.concatenate([pts_here[:, 0], (rects[:, 0] + rects[:, 2]) / 2])
        qy = np.concatenate([pts_here[:, 1], (rects[:, 1] + rects[:, 3]) / 2])
        hx = np.concatenate(
            [np.full(len(pts_here), w / 2 + gap), w / 2 + 2 + (rects[:, 2] - rects[:, 0]) / 2]
        )
        hy = np.concatenate(
            [np.full(len(pts_here), h / 2 + gap), h / 2 + 2 + (rects[:, 3] - rects[:, 1]) / 2]
        )
        # Straight out and close is what a reader expects: it wins over a turned ray, and
        # only when it is far or blocked are the turned rays tried.
        for tried in (_TURNS[:1], _TURNS):
            turns = np.radians(tried) + base
            dx, dy = np.cos(turns), np.sin(turns)
            # s: how far the box's centre is from the anchor; at ``reach`` its near side is
            # ``gap`` from the anchor.
            reach = gap + np.abs(dx) * w / 2 + np.abs(dy) * h / 2
            lo, hi = reach, np.full(len(turns), math.inf)
            for a, dk, half, size in (
                (anchor[0], dx, w / 2, width),
                (anchor[1], dy, h / 2, height),
            ):
                lo, hi = _clip(lo, hi, a, dk, margin + half, size - margin - half)
            s = _first_free(lo, hi, anchor, dx, dy, qx, qy, hx, hy)
            score = (s - reach) + 1.5 * np.abs(tried)
            score[~np.isfinite(s)] = math.inf
            if led and len(rects):
                # A place whose leader line would run through a label already placed is the
                # last resort (the line would strike its text through).
                length = np.where(np.isfinite(s), s - reach + gap, 0.0)
                score += 1000.0 * _ray_hits(anchor, dx, dy, length, rects)
            k = int(np.argmin(score))
            if score[k] < 40:
                break
        if np.isfinite(score[k]):
            x, y = anchor[0] + dx[k] * s[k] - w / 2, anchor[1] + dy[k] * s[k] - h / 2
        else:
            x, y = _fallback(anchor, w, h, width, height, margin, placed)
        box = (float(x), float(y), float(x + w), float(y + h))
        placed.append(box)
        out.append(box)
        lines.append(_leader_points(anchor, box, led))
    return np.array(out, dtype=np.float64).reshape(-1, 4)


_TURNS = np.array([0, 15, -15, 30, -30, 45, -45, 60, -60, 75, -75, 90, -90], dtype=np.float64)


def _clip(lo, hi, a, d, low, high):
    """Narrow [lo, hi] (per ray) to the s where a + d·s lies in [low, high]."""
    flat = np.abs(d) < 1e-12
    safe = np.where(flat, 1.0, d)
    s1, s2 = (low - a) / safe, (high - a) / safe
    inside = low <= a <= high
    lo = np.where(flat, lo if inside else math.inf, np.maximum(lo, np.minimum(s1, s2)))
    hi = np.where(flat, hi if inside else -math.inf, np.minimum(hi, np.maximum(s1, s2)))
    return lo, hi


def _first_free(lo, hi, anchor, dx, dy, qx, qy, hx, hy):
    """Per ray (rows of dx, dy): the smallest s in [lo, hi] at which the box centred at
    anchor + d·s keeps every (qx, qy) at least (hx, hy) away on one axis; inf if none.

    Each thing forbids an open interval of s (where both axes overlap); sorted by start, the
    first start beyond the running end of the ones before it opens a gap."""
    if not len(qx):
        return np.where(lo <= hi, lo, math.inf)
    # An axis-parallel ray: a tiny slope gives the limits (±huge) the exact formula tends to.
    dx = np.where(np.abs(dx) < 1e-9, 1e-9, dx)[:, None]
    dy = np.where(np.abs(dy) < 1e-9, 1e-9, dy)[:, None]
    ax, ay = qx - anchor[0], qy - anchor[1]
    x1, x2 = (ax - hx) / dx, (ax + hx) / dx
    y1, y2 = (ay - hy) / dy, (ay + hy) / dy
    starts = np.maximum(np.minimum(x1, x2), np.minimum(y1, y2))
    ends = np.minimum(np.maximum(x1, x2), np.maximum(y1, y2))
    ends[starts >= ends] = -math.inf  # forbids nothing
    order = np.argsort(starts, axis=1)
    starts = np.take_along_axis(starts, order, axis=1)
    before = np.maximum.accumulate(np.take_along_axis(ends, order, axis=1), axis=1)
    reached = np.empty_like(starts)
    reached[:, 0] = lo
    np.maximum(before[:, :-1], lo[:, None], out=reached[:, 1:])
    opens = starts >= reached
    rows = np.arange(len(lo))
    first = opens.argmax(axis=1)
    s = np.where(opens[rows, first], reached[rows, first], np.maximum(lo, before[:, -1]))
    return np.where((s <= hi) & (lo <= hi), s, math.inf)


def _still_free(x, y, w, h, anchor, outward, pts, placed, width, height, gap, margin) -> bool:
    """Whether the box at (x, y) is inside the view, clear of ``pts`` and the placed boxes,
    and still on the outer side of its anchor (a ring turning away would leave it inside)."""
    if x < margin or y < margin or x + w > width - margin or y + h > height - margin:
        return False
    if (x + w / 2 - anchor[0]) * outward[0] + (y + h / 2 - anchor[1]) * outward[1] < 0:
        return False
    for r in placed:
        if x < r[2] + 2 and x + w > r[0] - 2 and y < r[3] + 2 and y + h > r[1] - 2:
            return False
    if len(pts):
        inside = (pts[:, 0] > x - gap) & (pts[:, 0] < x + w + gap)
        inside &= (pts[:, 1] > y - gap) & (pts[:, 1] < y + h + gap)
        if inside.any():
            return False
    return True


def _fallback(anchor, w, h, width, height, margin, placed):
    """Beside the anchor, inside the view, moved down past the labels it would cover."""
    x = min(max(float(anchor[0]) + 6.0, margin), max(width - margin - w, margin))
    y = min(max(float(anchor[1]) - h / 2, margin), max(height - margin - h, margin))
    for _ in range(len(placed) + 1):
        over = [r for r in placed if x < r[2] and x + w > r[0] and y < r[3] and y + h > r[1]]
        if not over:
            break
        y = max(r[3] for r in over) + 2.0
    return x, y


def orientation_matrix(q) -> np.ndarray:
    """The 4x4 pose of an airplane at orientation ``q`` (w, x, y, z): a lesson's target."""
    from transforms import quaternion as Q

    return _embed(Q.to_matrix(q), AIRPLANE_SCALE)
