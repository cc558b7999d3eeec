"""Triangle meshes for the 3D views: a cube, the letter F, an airplane, gimbal rings, arrows, a
sphere. numpy only; built once, then placed by 4x4 matrices (never rebuilt for a new pose).

Conventions, checked by tests/transforms/test_meshes.py:

- Faces are triangles wound counter-clockwise seen from outside (right-hand rule: the normal
  (b − a) × (c − a) points out), so a closed mesh has a positive signed volume.
- The world is z-up (the ground is the xy-plane). The airplane's nose points along +x, its
  left wing along +y and its fin up +z, so yaw, pitch and roll turn it about z, y and x.
- ``edges`` are the lines an outline drawing needs: feature edges where the surface folds
  (the cube's 12 edges, not the diagonals of its faces), chosen lines on smooth surfaces
  (the ring's rims, the sphere's meridians and parallels), never every triangle edge.
- A group names a set of faces (the F's front, the airplane's left wing tip). A group may
  carry its own colour, which says something (red is the port wing tip, as on real
  aircraft); the other faces take the colour the view asks for.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from transforms import homogeneous
from transforms.errors import TransformError, finite_matrix, finite_scalar, finite_vector
from transforms.quaternion import from_axis_angle, to_matrix4

__all__ = [
    "CREASE_DEG",
    "RGBA",
    "Mesh",
    "airplane",
    "arrow",
    "arrow_matrix",
    "combine",
    "cone",
    "extrude",
    "feature_edges",
    "grid_segments",
    "letter_f",
    "ring",
    "rotation_from_z",
    "sphere",
    "unit_cube",
]

RGBA = tuple[float, float, float, float]

#: Adjacent faces that meet at more than this angle get a drawn edge (see ``feature_edges``).
CREASE_DEG = 30.0

_PORT_RED: RGBA = (0.86, 0.12, 0.12, 1.0)
_STARBOARD_GREEN: RGBA = (0.1, 0.65, 0.2, 1.0)
_CANOPY: RGBA = (0.16, 0.22, 0.32, 1.0)
_F_FRONT: RGBA = (1.0, 0.82, 0.25, 1.0)


def _readonly(a: np.ndarray) -> np.ndarray:
    a = np.ascontiguousarray(a)
    a.flags.writeable = False
    return a


@dataclass(frozen=True, eq=False)
class Mesh:
    """A triangle mesh with its outline edges and named face groups (arrays are read-only).

    ``vertices`` (N, 3) float64; ``faces`` (M, 3) int64 indices, counter-clockwise seen from
    outside; ``edges`` (K, 2) int64 pairs (i < j) to draw as lines; ``face_groups`` (M,) the
    index into ``groups`` of each face; ``group_colors`` one entry per group: an RGBA tuple
    (0..1) that the group always keeps, or None for "the colour of the object".
    ``smooth`` says whether the triangles approximate a curved surface (interpolate normals)
    or are the real facets (flat shading).
    """

    name: str
    vertices: np.ndarray
    faces: np.ndarray
    edges: np.ndarray
    face_groups: np.ndarray
    groups: tuple[str, ...]
    group_colors: tuple[RGBA | None, ...]
    smooth: bool = False

    def __post_init__(self):
        v = np.asarray(self.vertices, dtype=np.float64)
        f = np.asarray(self.faces, dtype=np.int64)
        e = np.asarray(self.edges, dtype=np.int64).reshape(-1, 2)
        g = np.asarray(self.face_groups, dtype=np.int64)
        if v.ndim != 2 or v.shape[1] != 3 or not np.all(np.isfinite(v)):
            raise TransformError("mesh vertices must be an (N, 3) array of finite numbers")
        if f.ndim != 2 or f.shape[1] != 3:
            raise TransformError(f"mesh faces must be an (M, 3) array, got shape {f.shape}")
        n = len(v)
        for what, idx in (("faces", f), ("edges", e)):
            if idx.size and (idx.min() < 0 or idx.max() >= n):
                raise TransformError(f"the mesh {what} refer to a vertex that does not exist")
        if g.shape != (len(f),) or (g.size and (g.min() < 0 or g.max() >= len(self.groups))):
            raise TransformError("every face needs the index of one of the mesh's groups")
        if len(self.group_colors) != len(self.groups):
            raise TransformError("the mesh needs one colour entry (or None) per group")
        object.__setattr__(self, "vertices", _readonly(v))
        object.__setattr__(self, "faces", _readonly(f))
        object.__setattr__(self, "edges", _readonly(e))
        object.__setattr__(self, "face_groups", _readonly(g))

    # -- measures --------------------------------------------------------------------------

    def face_normals(self) -> np.ndarray:
        """Unit outward normals (M, 3), from the winding: (b − a) × (c − a)."""
        a, b, c = (self.vertices[self.faces[:, k]] for k in range(3))
        n = np.cross(b - a, c - a)
        return n / np.linalg.norm(n, axis=1)[:, None]

    def signed_volume(self) -> float:
        """Σ a·(b × c) / 6 over the faces: the volume, positive when the faces point out."""
        a, b, c = (self.vertices[self.faces[:, k]] for k in range(3))
        return float(np.einsum("ij,ij->", a, np.cross(b, c)) / 6.0)

    def bounds(self) -> tuple[np.ndarray, np.ndarray]:
        """The corners (min, max) of the axis-aligned box around the vertices."""
        return self.vertices.min(axis=0), self.vertices.max(axis=0)

    def is_closed(self) -> bool:
        """Every edge is shared by exactly two faces, which run along it in opposite directions
        (a closed, consistently wound surface: each directed edge appears exactly once and so
        does its reverse)."""
        d = _directed_edges(self.faces)
        keys = d[:, 0] * len(self.vertices) + d[:, 1]
        rev = d[:, 1] * len(self.vertices) + d[:, 0]
        if len(np.unique(keys)) != len(keys):
            return False
        return bool(np.array_equal(np.sort(keys), np.sort(rev)))

    # -- derived meshes and arrays ---------------------------------------------------------

    def transformed(self, matrix) -> Mesh:
        """The mesh with its vertices moved by a 4x4 matrix (P' = M·P, divided by w).

        A mirroring matrix (det < 0 of the linear part) turns a counter-clockwise triangle
        clockwise, so the faces are rewound to keep pointing out. The views never need this:
        they move meshes with item transforms; it is for exports and tests.
        """
        m = finite_matrix(matrix, "the mesh transformation", sizes=(4,))
        v = homogeneous.transform_points(m, self.vertices)
        faces = self.faces[:, [0, 2, 1]] if np.linalg.det(m[:3, :3]) < 0 else self.faces
        return Mesh(
            self.name,
            v,
            faces,
            self.edges,
            self.face_groups,
            self.groups,
            self.group_colors,
            self.smooth,
        )

    def face_colors(self, color) -> np.ndarray:
        """(M, 4) RGBA per face: ``color`` (RGB or RGBA, 0..1), except in coloured groups."""
        base = np.asarray(color, dtype=np.float64).ravel()
        if base.shape == (3,):
            base = np.append(base, 1.0)
        if base.shape != (4,) or not np.all(np.isfinite(base)):
            raise TransformError("a colour is 3 or 4 numbers between 0 and 1 (RGB or RGBA)")
        table = np.array([base if c is None else c for c in self.group_colors], dtype=np.float64)
        return table[self.face_groups]

    def edge_segments(self) -> np.ndarray:
        """(2K, 3) float32 end points of the edges, two rows per edge (GL "lines" mode)."""
        return self.vertices[self.edges.ravel()].astype(np.float32)

    def group_faces(self, group: str) -> np.ndarray:
        """Indices of the faces of one group."""
        if group not in self.groups:
            raise TransformError(
                f"the mesh {self.name!r} has no group {group!r}; it has {', '.join(self.groups)}"
            )
        return np.flatnonzero(self.face_groups == self.groups.index(group))


def combine(parts, name: str = "meshes") -> Mesh:
    """One mesh of several: ``parts`` are (mesh, group, colour or None) triples, and each
    part's faces become that group. For things drawn together that never move apart (an
    axis cross's three heads): one item to draw instead of three."""
    parts = list(parts)
    if not parts:
        raise TransformError("nothing to combine: give at least one mesh")
    groups: list[str] = []
    colors: list[RGBA | None] = []
    verts, faces, edges, face_groups = [], [], [], []
    offset = 0
    for mesh, group, color in parts:
        if group not in groups:
            groups.append(group)
            colors.append(None if color is None else tuple(float(c) for c in color))
        verts.append(mesh.vertices)
        faces.append(mesh.faces + offset)
        edges.append(mesh.edges + offset)
        face_groups.append(np.full(len(mesh.faces), groups.index(group)))
        offset += len(mesh.vertices)
    return Mesh(
        name,
        np.concatenate(verts),
        np.concatenate(faces),
        np.concatenate(edges),
        np.concatenate(face_groups),
        tuple(groups),
        tuple(colors),
        all(m.smooth for m, _, _ in parts),
    )


def _directed_edges(faces: np.ndarray) -> np.ndarray:
    return np.concatenate([faces[:, [0, 1]], faces[:, [1, 2]], faces[:, [2, 0]]])


def feature_edges(vertices, faces, crease_deg: float = CREASE_DEG) -> np.ndarray:
    """Edges where the surface folds by more than ``crease_deg``, plus open (boundary) edges.

    Coplanar neighbours (the two triangles of a cube's face) share no drawn edge.
    """
    v = np.asarray(vertices, dtype=np.float64)
    f = np.asarray(faces, dtype=np.int64)
    a, b, c = (v[f[:, k]] for k in range(3))
    normals = np.cross(b - a, c - a)
    normals /= np.linalg.norm(normals, axis=1)[:, None]
    d = _directed_edges(f)
    face_of = np.tile(np.arange(len(f)), 3)
    und = np.sort(d, axis=1)
    keys = und[:, 0] * len(v) + und[:, 1]
    order = np.argsort(keys, kind="stable")
    keys, und, face_of = keys[order], und[order], face_of[order]
    starts = np.flatnonzero(np.r_[True, keys[1:] != keys[:-1]])
    counts = np.diff(np.r_[starts, len(keys)])
    cos_crease = math.cos(math.radians(crease_deg))
    keep = counts != 2
    pair = np.flatnonzero(counts == 2)
    n0 = normals[face_of[starts[pair]]]
    n1 = normals[face_of[starts[pair] + 1]]
    keep[pair] = np.einsum("ij,ij->i", n0, n1) < cos_crease
    return und[starts[keep]]


# --------------------------------------------------------------------------------------------
# Building blocks: pieces are (vertices, faces) pairs joined into one mesh with groups.


@dataclass
class _Piece:
    vertices: np.ndarray
    faces: np.ndarray
    group: str
    edges: np.ndarray | None = None  # None: the feature edges of the piece


def _join(
    name: str,
    pieces: list[_Piece],
    colors: dict[str, RGBA] | None = None,
    smooth: bool = False,
) -> Mesh:
    groups: list[str] = []
    verts, faces, edges, face_groups = [], [], [], []
    offset = 0
    for p in pieces:
        if p.group not in groups:
            groups.append(p.group)
        e = feature_edges(p.vertices, p.faces) if p.edges is None else p.edges
        verts.append(p.vertices)
        faces.append(p.faces + offset)
        edges.append(np.asarray(e, dtype=np.int64).reshape(-1, 2) + offset)
        face_groups.append(np.full(len(p.faces), groups.index(p.group)))
        offset += len(p.vertices)
    colors = colors or {}
    return Mesh(
        name,
        np.concatenate(verts),
        np.concatenate(faces),
        np.concatenate(edges),
        np.concatenate(face_groups),
        tuple(groups),
        tuple(colors.get(g) for g in groups),
        smooth,
    )


def _quads(a, b, c, d) -> np.ndarray:
    """Two triangles (a, b, c), (a, c, d) per quad; a → b → c → d counter-clockwise outside."""
    a, b, c, d = (np.asarray(x, dtype=np.int64).ravel() for x in (a, b, c, d))
    return np.concatenate([np.stack([a, b, c], axis=1), np.stack([a, c, d], axis=1)])


def _box(lo, hi, group: str) -> _Piece:
    lo = np.asarray(lo, dtype=np.float64)
    hi = np.asarray(hi, dtype=np.float64)
    # Vertex i has x from bit 0, y from bit 1, z from bit 2.
    v = np.array([[(hi if i >> k & 1 else lo)[k] for k in range(3)] for i in range(8)])
    f = np.concatenate(
        [
            _quads(0, 2, 3, 1),  # z = lo, normal -z
            _quads(4, 5, 7, 6),  # z = hi, +z
            _quads(0, 1, 5, 4),  # y = lo, -y
            _quads(2, 6, 7, 3),  # y = hi, +y
            _quads(0, 4, 6, 2),  # x = lo, -x
            _quads(1, 3, 7, 5),  # x = hi, +x
        ]
    )
    return _Piece(v, f, group)


def _cross2(o, a, b) -> float:
    return (a[0] - o[0]) * (b[1] - o[1]) - (a[1] - o[1]) * (b[0] - o[0])


def _inside_or_on(p, a, b, c) -> bool:
    return _cross2(a, b, p) >= 0 and _cross2(b, c, p) >= 0 and _cross2(c, a, p) >= 0


def _triangulate(poly: np.ndarray) -> np.ndarray:
    """Ear clipping of a simple counter-clockwise polygon: (P − 2, 3) indices.

    An ear is rejected when any other vertex lies inside it or on its border, so no vertex
    ends up in the middle of a diagonal (which would leave a crack in the extruded mesh).
    """
    idx = list(range(len(poly)))
    tris = []
    guard = 0
    while len(idx) > 3:
        guard += 1
        if guard > 10 * len(poly) ** 2:
            raise TransformError("the polygon cannot be triangulated; is it simple and CCW?")
        for k in range(len(idx)):
            i0, i1, i2 = idx[k - 1], idx[k], idx[(k + 1) % len(idx)]
            a, b, c = poly[i0], poly[i1], poly[i2]
            if _cross2(a, b, c) <= 0:
                continue  # reflex or straight: not an ear
            if any(_inside_or_on(poly[j], a, b, c) for j in idx if j not in (i0, i1, i2)):
                continue
            tris.append((i0, i1, i2))
            del idx[k]
            break
    tris.append(tuple(idx))
    return np.array(tris, dtype=np.int64)


def _polygon_area(poly: np.ndarray) -> float:
    x, y = poly[:, 0], poly[:, 1]
    return 0.5 * float(np.sum(x * np.roll(y, -1) - np.roll(x, -1) * y))


def _extrude_piece(polygon, u, v, w0, w1, group: str) -> _Piece:
    """The 2D polygon (in the plane of the unit axes u, v) swept along w = u × v from w0 to w1."""
    poly = np.asarray(polygon, dtype=np.float64)
    if _polygon_area(poly) < 0:
        poly = poly[::-1]
    u = np.asarray(u, dtype=np.float64)
    v = np.asarray(v, dtype=np.float64)
    w = np.cross(u, v)
    lo, hi = sorted((float(w0), float(w1)))
    n = len(poly)
    flat = poly[:, :1] * u + poly[:, 1:2] * v
    verts = np.concatenate([flat + lo * w, flat + hi * w])
    tri = _triangulate(poly)
    k = np.arange(n)
    faces = np.concatenate(
        [
            tri + n,  # the cap at w = hi faces +w: counter-clockwise as drawn
            tri[:, ::-1],  # the cap at w = lo faces -w
            _quads(k, (k + 1) % n, (k + 1) % n + n, k + n),  # the walls face out
        ]
    )
    return _Piece(verts, faces, group)


def _loft_piece(
    sections, sides: int, axis, u, v, group: str, phase: float = 0.0, edges: str = "feature"
) -> _Piece:
    """Rings of ``sides`` points swept along ``axis`` (with u × v = axis).

    ``sections`` are (t, ru, rv, du, dv): the ring at t·axis, half-widths ru along u and rv
    along v, centre shifted by (du, dv). A first or last ring of radius 0 is a tip (one
    vertex); otherwise the ends are closed by flat caps.
    """
    axis, u, v = (np.asarray(x, dtype=np.float64) for x in (axis, u, v))
    theta = phase + 2.0 * np.pi * np.arange(sides) / sides
    cos, sin = np.cos(theta), np.sin(theta)
    rings: list[np.ndarray] = []  # indices of each section's vertices
    verts: list[np.ndarray] = []
    count = 0
    for t, ru, rv, du, dv in sections:
        centre = t * axis + du * u + dv * v
        if ru == 0.0 and rv == 0.0:
            verts.append(centre[None, :])
            rings.append(np.full(sides, count))
            count += 1
        else:
            verts.append(centre + (ru * cos)[:, None] * u + (rv * sin)[:, None] * v)
            rings.append(count + np.arange(sides))
            count += sides
    k = np.arange(sides)
    k1 = (k + 1) % sides
    faces = []
    for r0, r1 in zip(rings[:-1], rings[1:]):
        tip0, tip1 = r0[0] == r0[-1], r1[0] == r1[-1]
        if tip0:
            faces.append(np.stack([r0, r1[k1], r1[k]], axis=1))
        elif tip1:
            faces.append(np.stack([r0[k], r0[k1], r1[k]], axis=1))
        else:
            faces.append(_quads(r0[k], r0[k1], r1[k1], r1[k]))
    first, last = rings[0], rings[-1]
    if first[0] != first[-1]:  # flat cap facing -axis
        verts.append((sections[0][0] * axis + sections[0][3] * u + sections[0][4] * v)[None, :])
        c = count
        count += 1
        faces.append(np.stack([np.full(sides, c), first[k1], first[k]], axis=1))
    if last[0] != last[-1]:  # flat cap facing +axis
        verts.append((sections[-1][0] * axis + sections[-1][3] * u + sections[-1][4] * v)[None, :])
        c = count
        count += 1
        faces.append(np.stack([np.full(sides, c), last[k], last[k1]], axis=1))
    vv = np.concatenate(verts)
    ff = np.concatenate(faces)
    return _Piece(vv, ff, group, None if edges == "feature" else np.zeros((0, 2), np.int64))


# --------------------------------------------------------------------------------------------
# The shapes


def unit_cube(centered: bool = False) -> Mesh:
    """The cube [0, 1]³ of the lecture's examples; ``centered=True`` gives [−½, ½]³.

    Groups "+x", "-x", "+y", "-y", "+z", "-z" name its six sides (two triangles each).
    """
    lo, hi = (-0.5, 0.5) if centered else (0.0, 1.0)
    box = _box((lo,) * 3, (hi,) * 3, "cube")
    names = ("-z", "+z", "-y", "+y", "-x", "+x")  # the order _box writes its sides in
    return Mesh(
        "cube",
        box.vertices,
        box.faces,
        feature_edges(box.vertices, box.faces),
        np.repeat(np.arange(6), 2),
        names,
        (None,) * 6,
    )


# The outline of the letter F in its own plane (u to the right, v up), counter-clockwise.
_F_OUTLINE = (
    (0.0, 0.0),
    (0.2, 0.0),
    (0.2, 0.4),
    (0.45, 0.4),
    (0.45, 0.6),
    (0.2, 0.6),
    (0.2, 0.8),
    (0.6, 0.8),
    (0.6, 1.0),
    (0.0, 1.0),
)


def extrude(polygon, depth=0.2, name: str = "prism") -> Mesh:
    """A simple 2D polygon in the xy-plane (any winding) extruded from z = 0 to z = depth.

    Groups "top" (z = depth), "bottom" and "side".
    """
    depth = finite_scalar(depth, "the depth")
    if depth <= 0:
        raise TransformError(f"the depth must be positive, got {depth:g}")
    poly = np.asarray(polygon, dtype=np.float64)
    if poly.ndim != 2 or poly.shape[1] != 2 or len(poly) < 3 or not np.all(np.isfinite(poly)):
        raise TransformError("the polygon must be at least 3 points (x, y) of finite numbers")
    if abs(_polygon_area(poly)) == 0.0:
        raise TransformError("the polygon has no area")
    piece = _extrude_piece(poly, (1, 0, 0), (0, 1, 0), 0.0, depth, "side")
    return _split_prism(name, piece, len(poly), ("top", "bottom", "side"), None)


def _split_prism(name, piece: _Piece, n: int, names, colors) -> Mesh:
    """Groups the faces of an extruded piece: the +w cap, the −w cap and the walls."""
    caps = n - 2
    groups = np.concatenate([np.zeros(caps), np.ones(caps), np.full(2 * n, 2)]).astype(np.int64)
    return Mesh(
        name,
        piece.vertices,
        piece.faces,
        feature_edges(piece.vertices, piece.faces),
        groups,
        tuple(names),
        tuple((colors or {}).get(g) for g in names),
        False,
    )


def letter_f(depth=0.2) -> Mesh:
    """The letter F, 1 tall and 0.6 wide, standing in the xz-plane and extruded along +y.

    It reads as an F from the front (a camera on −y looking along +y, x to the right, z up),
    so a mirror or a half turn is visible at once. Its stem runs along z from the origin, its
    arms point along +x. The front face (y = 0, facing −y) is group "front" with its own
    colour; the back (y = depth) is "back", the walls are "side".
    """
    depth = finite_scalar(depth, "the depth")
    if depth <= 0:
        raise TransformError(f"the depth must be positive, got {depth:g}")
    # In the (x, z) plane, u × v = x × z = −y, so w runs along −y: the cap at w = 0 is y = 0
    # facing −y (the front), the cap at w = −depth is y = depth.
    piece = _extrude_piece(_F_OUTLINE, (1, 0, 0), (0, 0, 1), -depth, 0.0, "F")
    return _split_prism(
        "letter F", piece, len(_F_OUTLINE), ("front", "back", "side"), {"front": _F_FRONT}
    )


def airplane() -> Mesh:
    """A low-poly airplane 1.6 long, centred on the origin: nose +x, left wing +y, fin +z.

    Groups: "fuselage", "wing", "port tip" (the left wing tip, red, as the left navigation
    light), "starboard tip" (the right one, green), "tail" (fin and tailplane), "canopy"
    (dark, on top, towards the nose). Each part is a closed surface of its own; the wings
    pass through the fuselage.
    """
    x, y, z = np.eye(3)
    oct_phase = np.pi / 8  # flat top, bottom and sides
    fuselage = _loft_piece(
        [
            (-0.80, 0.035, 0.035, 0.0, 0.075),
            (-0.45, 0.085, 0.085, 0.0, 0.025),
            (0.30, 0.11, 0.11, 0.0, 0.0),
            (0.58, 0.085, 0.08, 0.0, -0.01),
            (0.80, 0.0, 0.0, 0.0, -0.025),
        ],
        8,
        x,
        y,
        z,
        "fuselage",
        phase=oct_phase,
    )
    wing_z = (-0.035, 0.005)

    def wing(y0, y1, group):
        # The planform as (x, y): leading edge swept back from 0.22 at the root.
        lead = lambda s: 0.22 - 0.2 * s / 0.85  # noqa: E731
        trail = lambda s: -0.14 + 0.06 * s / 0.85  # noqa: E731
        a, b = abs(y0), abs(y1)
        sign = 1.0 if y1 >= 0 else -1.0
        poly = [
            (lead(a), sign * a),
            (lead(b), sign * b),
            (trail(b), sign * b),
            (trail(a), sign * a),
        ]
        return _extrude_piece(poly, x, y, *wing_z, group)

    tail_plane = _extrude_piece(
        [(-0.55, 0.0), (-0.66, 0.3), (-0.75, 0.3), (-0.79, 0.0), (-0.75, -0.3), (-0.66, -0.3)],
        x,
        y,
        0.06,
        0.09,
        "tail",
    )
    fin = _extrude_piece(
        [(-0.80, 0.07), (-0.56, 0.07), (-0.71, 0.40), (-0.81, 0.40)], x, z, -0.016, 0.016, "tail"
    )
    canopy = _extrude_piece(
        [(0.08, 0.07), (0.50, 0.06), (0.36, 0.165), (0.18, 0.17)], x, z, -0.065, 0.065, "canopy"
    )
    pieces = [
        fuselage,
        wing(0.0, 0.65, "wing"),
        wing(0.65, 0.85, "port tip"),
        wing(0.0, -0.65, "wing"),
        wing(-0.65, -0.85, "starboard tip"),
        tail_plane,
        fin,
        canopy,
    ]
    colors = {"port tip": _PORT_RED, "starboard tip": _STARBOARD_GREEN, "canopy": _CANOPY}
    return _join("airplane", pieces, colors)


def ring(radius=1.0, tube=0.05, segments: int = 96, sides: int = 12) -> Mesh:
    """A torus about the z axis (lying in the xy-plane): a gimbal ring.

    ``radius`` from the axis to the centre of the tube, ``tube`` the tube's radius;
    ``segments`` around the axis, ``sides`` around the tube. Its edges are its outer and
    inner rims in the ring's plane (the outline seen face-on); more lines along a tube this
    thin only read as noise.
    """
    radius = finite_scalar(radius, "the ring radius")
    tube = finite_scalar(tube, "the tube radius")
    if not 0 < tube < radius:
        raise TransformError(
            f"the tube radius must be positive and smaller than the ring radius, got "
            f"{tube:g} and {radius:g}"
        )
    segments, sides = _count(segments, "segments", 3), _count(sides, "sides", 3)
    phi = 2 * np.pi * np.arange(segments) / segments
    theta = 2 * np.pi * np.arange(sides) / sides
    rr = np.broadcast_to(radius + tube * np.cos(theta)[None, :], (segments, sides))
    verts = np.stack(
        [
            rr * np.cos(phi)[:, None],
            rr * np.sin(phi)[:, None],
            np.broadcast_to(tube * np.sin(theta)[None, :], rr.shape),
        ],
        axis=-1,
    ).reshape(-1, 3)
    i = np.arange(segments)[:, None]
    j = np.arange(sides)[None, :]

    def at(ii, jj):
        return (ii % segments) * sides + (jj % sides)

    faces = _quads(at(i, j), at(i + 1, j), at(i + 1, j + 1), at(i, j + 1))
    rims = [0, sides // 2] if sides % 2 == 0 else [0]
    edges = np.concatenate(
        [
            np.stack([at(np.arange(segments), r), at(np.arange(segments) + 1, r)], axis=1)
            for r in rims
        ]
    )
    return _join("ring", [_Piece(verts, faces, "ring", np.sort(edges, axis=1))], smooth=True)


def sphere(radius=1.0, segments: int = 32, rings: int = 16) -> Mesh:
    """A UV sphere about the origin: ``segments`` meridians, ``rings`` bands from pole to pole.

    Its edges are the meridians and parallels (a wireframe globe), not the diagonals.
    """
    radius = finite_scalar(radius, "the sphere radius")
    if radius <= 0:
        raise TransformError(f"the sphere radius must be positive, got {radius:g}")
    segments, rings = _count(segments, "segments", 3), _count(rings, "rings", 2)
    theta = np.pi * np.arange(1, rings) / rings  # from the north pole
    phi = 2 * np.pi * np.arange(segments) / segments
    st, ct = np.sin(theta)[:, None], np.cos(theta)[:, None]
    body = np.stack(
        [st * np.cos(phi), st * np.sin(phi), np.broadcast_to(ct, (rings - 1, segments))], axis=-1
    ).reshape(-1, 3)
    north, south = len(body), len(body) + 1
    verts = radius * np.concatenate([body, [[0, 0, 1.0], [0, 0, -1.0]]])
    i = np.arange(segments)

    def at(k, ii):
        return k * segments + ii % segments

    faces = [np.stack([np.full(segments, north), at(0, i), at(0, i + 1)], axis=1)]
    edges = [np.stack([np.full(segments, north), at(0, i)], axis=1)]
    for k in range(rings - 2):
        faces.append(_quads(at(k, i), at(k + 1, i), at(k + 1, i + 1), at(k, i + 1)))
        edges.append(np.stack([at(k, i), at(k + 1, i)], axis=1))
    last = rings - 2
    faces.append(np.stack([at(last, i), np.full(segments, south), at(last, i + 1)], axis=1))
    edges.append(np.stack([at(last, i), np.full(segments, south)], axis=1))
    for k in range(rings - 1):
        edges.append(np.stack([at(k, i), at(k, i + 1)], axis=1))
    piece = _Piece(verts, np.concatenate(faces), "sphere", np.sort(np.concatenate(edges), axis=1))
    return _join("sphere", [piece], smooth=True)


def arrow(
    length=1.0,
    shaft_radius=None,
    head_length=None,
    head_radius=None,
    segments: int = 16,
) -> Mesh:
    """An arrow from the origin to (0, 0, length): a cylinder and a cone (groups "shaft", "head").

    The head is 0.22·length long and the radii 0.025·length and 0.07·length unless given;
    :func:`arrow_matrix` places it along any vector.
    """
    length = finite_scalar(length, "the arrow length")
    if length <= 0:
        raise TransformError(f"the arrow length must be positive, got {length:g}")
    rs = 0.025 * length if shaft_radius is None else finite_scalar(shaft_radius, "the shaft radius")
    hl = 0.22 * length if head_length is None else finite_scalar(head_length, "the head length")
    rh = 0.07 * length if head_radius is None else finite_scalar(head_radius, "the head radius")
    if not (0 < hl < length and 0 < rs < rh):
        raise TransformError(
            "the arrow needs 0 < head length < length and 0 < shaft radius < head radius"
        )
    segments = _count(segments, "segments", 3)
    x, y, z = np.eye(3)
    base = length - hl
    shaft = _loft_piece([(0.0, rs, rs, 0, 0), (base, rs, rs, 0, 0)], segments, z, x, y, "shaft")
    head = _loft_piece([(base, rh, rh, 0, 0), (length, 0, 0, 0, 0)], segments, z, x, y, "head")
    # A cylinder of 16 flat sides would draw all 16 creases; only its rims are outline.
    k = np.arange(segments)
    rim = np.sort(np.stack([k, (k + 1) % segments], axis=1), axis=1)
    shaft.edges = np.concatenate([rim, rim + segments])  # its two rings come first
    head.edges = rim
    return _join("arrow", [shaft, head])


def cone(radius=0.05, height=0.15, segments: int = 16) -> Mesh:
    """A cone on the xy-plane with its tip at (0, 0, height): an arrowhead alone (group "head").

    For an axis drawn as a line of fixed pixel width, whose shaft would hide the line.
    """
    radius = finite_scalar(radius, "the cone radius")
    height = finite_scalar(height, "the cone height")
    if radius <= 0 or height <= 0:
        raise TransformError("the cone needs a positive radius and height")
    segments = _count(segments, "segments", 3)
    x, y, z = np.eye(3)
    head = _loft_piece(
        [(0.0, radius, radius, 0, 0), (height, 0, 0, 0, 0)], segments, z, x, y, "head"
    )
    k = np.arange(segments)
    head.edges = np.sort(np.stack([k, (k + 1) % segments], axis=1), axis=1)
    return _join("cone", [head])


def _count(n, name: str, least: int) -> int:
    if isinstance(n, bool) or not isinstance(n, (int, np.integer)) or n < least:
        raise TransformError(f"{name} must be a whole number of at least {least}, got {n!r}")
    return int(n)


# --------------------------------------------------------------------------------------------
# Placing meshes


def grid_segments(size=10.0, spacing=1.0, gap=0.0) -> np.ndarray:
    """(2K, 3) end points of a square grid in the xy-plane, ``size`` wide, centred on 0.

    ``gap`` > 0 leaves the lines x = 0 and y = 0 out from 0 to ``gap``, where the positive
    world axes are drawn: two lines in the same place fight over every pixel's depth.
    """
    size = finite_scalar(size, "the grid size")
    spacing = finite_scalar(spacing, "the grid spacing")
    gap = finite_scalar(gap, "the gap")
    if size <= 0 or spacing <= 0 or size / spacing > 10_000:
        raise TransformError("the grid needs a positive size and a spacing of at most size")
    half = 0.5 * size
    n = int(math.floor(half / spacing + 1e-9))
    ticks = spacing * np.arange(-n, n + 1)
    segs = []
    for t in ticks:
        on_axis = abs(t) < 1e-12 and gap > 0
        for a, b in ((-half, 0.0), (min(gap, half), half)) if on_axis else ((-half, half),):
            if b > a:
                segs.append([(a, t, 0.0), (b, t, 0.0)])  # along x
                segs.append([(t, a, 0.0), (t, b, 0.0)])  # along y
    return np.asarray(segs, dtype=np.float64).reshape(-1, 3)


def rotation_from_z(direction) -> np.ndarray:
    """The 4x4 rotation by the smallest angle that turns +z onto ``direction`` (any length)."""
    d = finite_vector(direction, "the direction", 3)
    n = math.hypot(*d.tolist())
    if n == 0.0:
        raise TransformError("the direction is the zero vector (0, 0, 0); give a direction")
    d = d / n
    axis = np.cross([0.0, 0.0, 1.0], d)
    s = math.hypot(*axis.tolist())
    if s < 1e-12:
        # Along ±z: no turn, or a half turn about x (any axis perpendicular to z would do).
        return np.eye(4) if d[2] > 0 else to_matrix4(from_axis_angle((1, 0, 0), math.pi))
    return to_matrix4(from_axis_angle(axis, math.atan2(s, float(d[2]))))


def arrow_matrix(start, vector, length=1.0) -> np.ndarray:
    """The 4x4 matrix that puts an :func:`arrow` of ``length`` from ``start`` to start + vector.

    T(start)·R(+z → vector)·S(1, 1, |vector| / length): the arrow is stretched along its axis,
    head included, and keeps its thickness.
    """
    p = finite_vector(start, "the start of the arrow", 3)
    v = finite_vector(vector, "the vector", 3)
    length = finite_scalar(length, "the arrow length")
    if length <= 0:
        raise TransformError(f"the arrow length must be positive, got {length:g}")
    m = rotation_from_z(v) @ np.diag([1.0, 1.0, math.hypot(*v.tolist()) / length, 1.0])
    m[:3, 3] = p
    return m
