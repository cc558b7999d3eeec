"""The meshes of the 3D views: closed, outward, the right size and orientation, sane edges."""

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from transforms import matrices3d as m3
from transforms import meshes as M
from transforms.errors import TransformError

CLOSED = {
    "cube": M.unit_cube,
    "centred cube": lambda: M.unit_cube(centered=True),
    "letter F": M.letter_f,
    "airplane": M.airplane,
    "ring": M.ring,
    "sphere": M.sphere,
    "arrow": M.arrow,
    "cone": M.cone,
    "prism": lambda: M.extrude([(0, 0), (2, 0), (2, 1), (1, 1), (1, 2), (0, 2)]),
}


def parts(mesh):
    """Connected components of faces (sharing vertices)."""
    parent = list(range(len(mesh.vertices)))

    def find(i):
        while parent[i] != i:
            parent[i] = parent[parent[i]]
            i = parent[i]
        return i

    for a, b, c in mesh.faces:
        for u, v in ((a, b), (b, c)):
            parent[find(u)] = find(v)
    roots = np.array([find(f[0]) for f in mesh.faces])
    return [np.flatnonzero(roots == r) for r in np.unique(roots)]


def sub_mesh_volume(mesh, faces):
    a, b, c = (mesh.vertices[mesh.faces[faces, k]] for k in range(3))
    return float(np.einsum("ij,ij->", a, np.cross(b, c)) / 6.0)


@pytest.mark.parametrize("name", CLOSED)
def test_closed_and_wound_outward(name):
    mesh = CLOSED[name]()
    assert mesh.is_closed(), "an edge is not shared by exactly two faces running opposite ways"
    # Every part on its own encloses a positive volume (the airplane's wing passes through
    # its fuselage, so parts are checked separately).
    for faces in parts(mesh):
        assert sub_mesh_volume(mesh, faces) > 0
    assert mesh.signed_volume() > 0
    areas = np.linalg.norm(
        np.cross(
            mesh.vertices[mesh.faces[:, 1]] - mesh.vertices[mesh.faces[:, 0]],
            mesh.vertices[mesh.faces[:, 2]] - mesh.vertices[mesh.faces[:, 0]],
        ),
        axis=1,
    )
    assert areas.min() > 1e-9, "a degenerate triangle has no normal"


@pytest.mark.parametrize("name", ["cube", "centred cube", "sphere", "ring"])
def test_normals_point_away_from_the_inside(name):
    # These shapes are star-shaped about their centre (or, for the ring, about the tube's
    # centre line), so an outward normal points away from that centre.
    mesh = CLOSED[name]()
    centres = mesh.vertices[mesh.faces].mean(axis=1)
    if name == "ring":
        inner = centres.copy()
        inner[:, 2] = 0
        inner[:, :2] *= (1.0 / np.linalg.norm(inner[:, :2], axis=1))[:, None]
        away = centres - inner
    else:
        away = centres - mesh.vertices.mean(axis=0)
    assert np.all(np.einsum("ij,ij->i", mesh.face_normals(), away) > 0)


def test_the_unit_cube_is_the_lectures_cube():
    cube = M.unit_cube()
    np.testing.assert_array_equal(cube.bounds()[0], [0, 0, 0])
    np.testing.assert_array_equal(cube.bounds()[1], [1, 1, 1])
    assert math.isclose(cube.signed_volume(), 1.0)
    assert len(cube.vertices) == 8 and len(cube.faces) == 12
    # Feature edges: the 12 edges of the cube, none of the face diagonals.
    assert len(cube.edges) == 12
    lengths = np.linalg.norm(
        cube.vertices[cube.edges[:, 0]] - cube.vertices[cube.edges[:, 1]], axis=1
    )
    np.testing.assert_allclose(lengths, 1.0)
    centred = M.unit_cube(centered=True)
    np.testing.assert_array_equal(centred.bounds()[0], [-0.5] * 3)


def test_cube_groups_name_their_sides():
    cube = M.unit_cube()
    normals = cube.face_normals()
    for group, axis in (("+x", (1, 0, 0)), ("-y", (0, -1, 0)), ("+z", (0, 0, 1))):
        faces = cube.group_faces(group)
        assert len(faces) == 2
        np.testing.assert_allclose(normals[faces], [axis, axis], atol=1e-12)
    with pytest.raises(TransformError, match="no group"):
        cube.group_faces("top")


def test_the_letter_f_reads_from_the_front_and_its_front_is_marked():
    f = M.letter_f()
    lo, hi = f.bounds()
    np.testing.assert_allclose(lo, [0, 0, 0])
    np.testing.assert_allclose(hi, [0.6, 0.2, 1.0])
    front = f.group_faces("front")
    np.testing.assert_allclose(
        f.face_normals()[front], np.tile([0, -1, 0], (len(front), 1)), atol=1e-12
    )
    np.testing.assert_allclose(f.vertices[f.faces[front]][..., 1], 0.0)
    assert f.group_colors[f.groups.index("front")] is not None
    assert f.group_colors[f.groups.index("back")] is None
    # Asymmetric: a mirror in x (about its middle) does not give back the same shape, so a
    # mirrored F is visible. Arms at the top point along +x.
    top = f.vertices[f.vertices[:, 2] > 0.9]
    assert top[:, 0].max() == pytest.approx(0.6)
    assert top[:, 0].min() == pytest.approx(0.0)
    low_arm = f.vertices[(f.vertices[:, 2] > 0.35) & (f.vertices[:, 2] < 0.65)]
    assert low_arm[:, 0].max() == pytest.approx(0.45)
    # Area 0.33 (stem 0.2, arms 0.05 and 0.08) times depth 0.2.
    assert f.signed_volume() == pytest.approx(0.066)
    # The outline: 10 edges in front, 10 at the back, 10 along the depth.
    assert len(f.edges) == 30


def test_the_airplane_points_its_nose_along_x_left_wing_y_fin_z():
    plane = M.airplane()
    v = plane.vertices
    lo, hi = plane.bounds()
    assert 1.0 <= hi[0] - lo[0] <= 2.0, "about 1–2 units long"
    nose = v[np.argmax(v[:, 0])]
    assert nose[0] > 0.7 and abs(nose[1]) < 1e-9  # the nose tip on the centre line, at +x
    port = v[plane.faces[plane.group_faces("port tip")].ravel()]
    starboard = v[plane.faces[plane.group_faces("starboard tip")].ravel()]
    assert port[:, 1].min() > 0.5 and starboard[:, 1].max() < -0.5
    red = plane.group_colors[plane.groups.index("port tip")]
    green = plane.group_colors[plane.groups.index("starboard tip")]
    assert red[0] > red[1] and green[1] > green[0]  # navigation lights: red left, green right
    tail = v[plane.faces[plane.group_faces("tail")].ravel()]
    assert tail[:, 2].max() == pytest.approx(hi[2]), "the fin is the highest point"
    assert tail[:, 0].max() < 0, "the tail is at the back"
    canopy = v[plane.faces[plane.group_faces("canopy")].ravel()]
    assert canopy[:, 0].mean() > 0 and canopy[:, 2].min() > 0
    # Symmetric about the xz-plane but not about the xy-plane (the fin) or the yz-plane.
    assert hi[1] == pytest.approx(-lo[1])
    assert hi[2] > -2 * lo[2]


def test_ring_and_sphere_sizes_and_outline():
    r = M.ring(2.0, 0.1, segments=96, sides=12)
    lo, hi = r.bounds()
    np.testing.assert_allclose(hi, [2.1, 2.1, 0.1], atol=1e-3)
    np.testing.assert_allclose(lo, [-2.1, -2.1, -0.1], atol=1e-3)
    assert r.smooth
    assert len(r.faces) == 2 * 96 * 12
    assert len(r.edges) == 2 * 96  # the outer and inner rims
    radii = np.linalg.norm(r.vertices[r.edges.ravel()][:, :2], axis=1)
    assert set(np.round(radii, 6)) == {1.9, 2.1}
    np.testing.assert_allclose(r.vertices[r.edges.ravel()][:, 2], 0, atol=1e-15)
    assert r.signed_volume() == pytest.approx(2 * math.pi**2 * 2.0 * 0.1**2, rel=0.05)

    s = M.sphere(1.5, segments=24, rings=12)
    np.testing.assert_allclose(np.linalg.norm(s.vertices, axis=1), 1.5)
    assert s.signed_volume() == pytest.approx(4 / 3 * math.pi * 1.5**3, rel=0.05)
    # A globe's wireframe: meridians and parallels, no diagonals (each edge joins neighbours
    # that share a latitude or a longitude).
    a, b = s.vertices[s.edges[:, 0]], s.vertices[s.edges[:, 1]]
    same_lat = np.isclose(a[:, 2], b[:, 2])
    same_lon = np.isclose(np.arctan2(a[:, 1], a[:, 0]), np.arctan2(b[:, 1], b[:, 0])) | (
        np.isclose(np.abs(a[:, 2]), 1.5) | np.isclose(np.abs(b[:, 2]), 1.5)
    )
    assert np.all(same_lat | same_lon)
    assert len(s.edges) == 24 * 11 + 24 * 12


def test_arrow_runs_along_z_and_places_anywhere():
    a = M.arrow(2.0)
    lo, hi = a.bounds()
    assert lo[2] == 0 and hi[2] == pytest.approx(2.0)
    tip = a.vertices[np.argmax(a.vertices[:, 2])]
    np.testing.assert_allclose(tip, [0, 0, 2.0])
    m = M.arrow_matrix((1, 2, 3), (0, 4, 0), length=2.0)
    moved = a.transformed(m)
    tip2 = moved.vertices[np.argmax(moved.vertices[:, 1])]
    np.testing.assert_allclose(tip2, [1, 6, 3], atol=1e-12)
    assert moved.is_closed() and moved.signed_volume() > 0
    with pytest.raises(TransformError):
        M.arrow(1.0, shaft_radius=0.2, head_radius=0.1)


@settings(max_examples=60, deadline=None)
@given(
    st.tuples(*[st.floats(-10, 10, allow_nan=False)] * 3).filter(lambda v: np.linalg.norm(v) > 1e-3)
)
def test_rotation_from_z_turns_z_onto_the_direction(d):
    r = M.rotation_from_z(d)
    np.testing.assert_allclose(r[:3, :3] @ [0, 0, 1], np.asarray(d) / np.linalg.norm(d), atol=1e-12)
    np.testing.assert_allclose(r[:3, :3].T @ r[:3, :3], np.eye(3), atol=1e-12)
    assert np.linalg.det(r[:3, :3]) == pytest.approx(1.0)


def test_rotation_from_z_handles_both_poles():
    np.testing.assert_allclose(M.rotation_from_z((0, 0, 3)), np.eye(4))
    np.testing.assert_allclose(
        M.rotation_from_z((0, 0, -1))[:3, :3] @ [0, 0, 1], [0, 0, -1], atol=1e-15
    )
    with pytest.raises(TransformError, match="zero vector"):
        M.rotation_from_z((0, 0, 0))


transforms_4x4 = st.sampled_from(
    [
        m3.translate3d(1, -2, 3),
        m3.rotate_axis(1.0, (1, 2, 3)),
        m3.scale3d(2, 0.5, 3),
        m3.scale3d(-1, 1, 1),  # a mirror
        m3.scale3d(1, -2, -3) @ m3.shear_x(0.5, 0.2),
        m3.rotate_axis(2.0, (0, 1, 1), (1, 1, 0)) @ m3.scale3d(1, 1, -1),
    ]
)


@settings(max_examples=30, deadline=None)
@given(transforms_4x4)
def test_transformed_meshes_stay_closed_and_outward_even_mirrored(m):
    f = M.letter_f()
    g = f.transformed(m)
    assert g.is_closed()
    det = np.linalg.det(m[:3, :3])
    assert g.signed_volume() == pytest.approx(abs(det) * f.signed_volume())
    # Normals of the moved mesh are the normal matrix applied to the old ones.
    from transforms.homogeneous import transform_normals

    expected = transform_normals(m, f.face_normals(), normalize=True)
    np.testing.assert_allclose(g.face_normals(), expected, atol=1e-9)


def test_face_colours_keep_coloured_groups():
    f = M.letter_f()
    colors = f.face_colors((0.1, 0.2, 0.3))
    assert colors.shape == (len(f.faces), 4)
    front = f.group_faces("front")
    back = f.group_faces("back")
    np.testing.assert_allclose(colors[back], np.tile([0.1, 0.2, 0.3, 1.0], (len(back), 1)))
    assert not np.allclose(colors[front], colors[back][: len(front)])
    with pytest.raises(TransformError):
        f.face_colors((1, 2))


def test_meshes_are_frozen():
    cube = M.unit_cube()
    with pytest.raises(ValueError):
        cube.vertices[0, 0] = 5.0
    with pytest.raises(AttributeError):
        cube.name = "box"


def test_feature_edges_keep_folds_and_drop_flat_diagonals():
    # A square folded by 90° along its diagonal-free middle line: 2 quads = 4 triangles.
    v = np.array([[0, 0, 0], [1, 0, 0], [1, 1, 0], [0, 1, 0], [0, 0, 1], [1, 0, 1]], float)
    faces = np.array([[0, 1, 2], [0, 2, 3], [0, 4, 5], [0, 5, 1]])
    e = {tuple(x) for x in M.feature_edges(v, faces).tolist()}
    assert (0, 2) not in e  # flat diagonal
    assert (0, 5) not in e
    assert (0, 1) in e  # the fold
    assert (1, 2) in e  # the open border


def test_grid_segments_leave_room_for_the_axes():
    full = M.grid_segments(4, 1)
    assert full.shape == (2 * 2 * 5, 3)
    gapped = M.grid_segments(4, 1, gap=1.5)
    starts, ends = gapped[0::2], gapped[1::2]
    on_x_axis = (np.abs(starts[:, 1]) < 1e-12) & (np.abs(ends[:, 1]) < 1e-12)
    xs = np.sort(np.concatenate([starts[on_x_axis, 0], ends[on_x_axis, 0]]))
    np.testing.assert_allclose(xs, [-2, 0, 1.5, 2])
    assert np.all(gapped[:, 2] == 0)


@pytest.mark.parametrize(
    "call",
    [
        lambda: M.ring(1.0, 2.0),
        lambda: M.ring(1.0, 0.1, segments=2),
        lambda: M.sphere(-1),
        lambda: M.extrude([(0, 0), (1, 1), (2, 2)]),
        lambda: M.extrude([(0, 0), (1, 0), (0, 1)], depth=0),
        lambda: M.letter_f(depth=float("nan")),
        lambda: M.unit_cube().transformed(np.eye(3)),
    ],
)
def test_bad_arguments_are_clear_errors(call):
    with pytest.raises(TransformError):
        call()


def test_combine_joins_meshes_into_groups_with_colours():
    a = M.cone(0.1, 0.2)
    b = a.transformed(m3.translate3d(1, 0, 0))
    both = M.combine([(a, "x", (1, 0, 0, 1)), (b, "y", None)], name="heads")
    assert both.name == "heads" and both.groups == ("x", "y")
    assert len(both.faces) == 2 * len(a.faces) and len(both.edges) == 2 * len(a.edges)
    assert both.is_closed()
    assert both.signed_volume() == pytest.approx(2 * a.signed_volume())
    colors = both.face_colors((0, 0, 1))
    np.testing.assert_allclose(colors[both.group_faces("x")], [[1, 0, 0, 1]] * len(a.faces))
    np.testing.assert_allclose(colors[both.group_faces("y")], [[0, 0, 1, 1]] * len(a.faces))
    with pytest.raises(TransformError, match="nothing to combine"):
        M.combine([])
