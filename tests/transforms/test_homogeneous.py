import math

import numpy as np
import pytest
from hypothesis import assume, given, settings
from hypothesis import strategies as st

from transforms import homogeneous as hg
from transforms import matrices2d as m2
from transforms import matrices3d as m3
from transforms.errors import SingularMatrixError, TransformError

finite = st.floats(-10, 10, allow_nan=False, allow_infinity=False)
FEW = settings(max_examples=150, deadline=None)


def affine(dim):
    n = dim * dim + dim
    return st.lists(finite, min_size=n, max_size=n).map(
        lambda v: np.vstack(
            [np.array(v).reshape(dim, dim + 1), np.append(np.zeros(dim), 1.0)[None, :]]
        )
    )


def cosine(a, b):
    """cos of the angle between a and b, safe for tiny or huge vectors."""
    a = a / np.max(np.abs(a))
    b = b / np.max(np.abs(b))
    return float(a @ b) / (np.linalg.norm(a) * np.linalg.norm(b))


def well_conditioned(M):
    # A condition number says nothing of the scale: entries near 1e-308 are subnormal floats
    # with a few bits of precision left, where no product of them keeps an angle to 1e-9.
    d = M.shape[0] - 1
    return np.linalg.cond(M[:d, :d]) < 1e6 and np.max(np.abs(M[:d, :d])) > 1e-100


def test_to_homogeneous_points_and_vectors():
    np.testing.assert_array_equal(hg.to_homogeneous([[1, 2], [3, 4]]), [[1, 2, 1], [3, 4, 1]])
    np.testing.assert_array_equal(hg.to_homogeneous([[1, 2, 3]], w=0), [[1, 2, 3, 0]])
    np.testing.assert_array_equal(hg.to_homogeneous([5, 6]), [5, 6, 1])
    with pytest.raises(TransformError, match="2 or 3 coordinates"):
        hg.to_homogeneous([[1, 2, 3, 4]])
    with pytest.raises(TransformError, match=r"row 1, column 0"):
        hg.to_homogeneous([[1, 2], [float("nan"), 4]])
    with pytest.raises(TransformError, match="w"):
        hg.to_homogeneous([[1, 2]], w=float("inf"))


def test_perspective_divide():
    np.testing.assert_array_equal(hg.perspective_divide([[2, 4, 2], [3, 6, 3]]), [[1, 2], [1, 2]])
    np.testing.assert_array_equal(hg.perspective_divide([2, 4, 6, -2]), [-1, -2, -3])
    with pytest.raises(TransformError, match="point 1 has w = 0"):
        hg.perspective_divide([[1, 1, 1], [1, 0, 0]])
    with pytest.raises(TransformError, match="w = 0.*direction"):
        hg.perspective_divide([1, 2, 0])
    with pytest.raises(TransformError, match="3 or 4 coordinates"):
        hg.perspective_divide([[1, 2]])


def test_transform_points_and_vectors_treat_translation_differently():
    M = m2.translate2d(3, 4) @ m2.rotate2d(math.pi / 2)
    pts = np.array([[1.0, 0.0], [0.0, 2.0]])
    np.testing.assert_allclose(hg.transform_points(M, pts), [[3, 5], [1, 4]], atol=1e-15)
    np.testing.assert_allclose(hg.transform_vectors(M, pts), [[0, 1], [-2, 0]], atol=1e-15)
    np.testing.assert_allclose(hg.transform_points(M, [1, 0]), [3, 5], atol=1e-15)
    assert hg.transform_points(M, np.zeros((0, 2))).shape == (0, 2)


def test_transform_points_3d_divides_by_w():
    P = m3.perspective(math.radians(90), 1.0, 1.0, 10.0)
    out = hg.transform_points(P, [[1, 1, -1], [0, 0, -10]])
    np.testing.assert_allclose(out, [[1, 1, -1], [0, 0, 1]], atol=1e-12)
    with pytest.raises(TransformError, match="infinity"):
        hg.transform_points(P, [[1, 1, 0]])


def test_input_shapes_are_checked():
    with pytest.raises(TransformError, match=r"shape \(N, 2\)"):
        hg.transform_points(np.eye(3), [[1, 2, 3]])
    with pytest.raises(TransformError, match="3x3"):
        hg.transform_points(np.eye(2), [[1, 2]])
    with pytest.raises(TransformError, match=r"row 0, column 1"):
        hg.transform_vectors(np.eye(4), [[1, float("inf"), 3]])
    with pytest.raises(TransformError, match="regular array"):
        hg.transform_points(np.eye(3), [[1, 2], [3]])


def test_normal_matrix_is_inverse_transpose_of_the_linear_part():
    M = m3.translate3d(5, 6, 7) @ m3.shear_x(1, 2) @ m3.scale3d(2, 3, 4)
    N = hg.normal_matrix(M)
    assert N.shape == (3, 3)
    np.testing.assert_allclose(N, np.linalg.inv(M[:3, :3]).T, atol=1e-14)
    R = m3.rotate_axis(0.7, (1, 2, 3))
    np.testing.assert_allclose(hg.normal_matrix(R), R[:3, :3], atol=1e-14)


def test_normal_matrix_of_a_singular_map_says_why():
    with pytest.raises(SingularMatrixError, match="scale factor sy is 0") as info:
        hg.normal_matrix(m2.scale2d(2, 0))
    assert "no normal matrix" in info.value.reason


def test_transform_normals_normalize():
    out = hg.transform_normals(m2.scale2d(2, 1), [[-1, 1], [0, 3]], normalize=True)
    np.testing.assert_allclose(np.linalg.norm(out, axis=1), 1.0)
    np.testing.assert_allclose(out[0], np.array([-0.5, 1]) / math.hypot(0.5, 1))
    with pytest.raises(TransformError, match="normal 1 is the zero vector"):
        hg.transform_normals(np.eye(3), [[1, 0], [0, 0]], normalize=True)


@FEW
@given(affine(2), st.tuples(finite, finite))
def test_normals_stay_perpendicular_2d(M, t):
    assume(well_conditioned(M))
    tangent = np.array(t)
    assume(np.linalg.norm(tangent) > 1e-3)
    normal = np.array([-tangent[1], tangent[0]])
    t2 = hg.transform_vectors(M, tangent)
    n2 = hg.transform_normals(M, normal)
    assert abs(cosine(t2, n2)) <= 1e-9


@FEW
@given(affine(3), st.tuples(finite, finite, finite), st.tuples(finite, finite, finite))
def test_normals_stay_perpendicular_3d(M, a, b):
    assume(well_conditioned(M))
    a, b = np.array(a), np.array(b)
    normal = np.cross(a, b)
    assume(np.linalg.norm(normal) > 1e-3)
    n2 = hg.transform_normals(M, normal)
    for tangent in (a, b):
        assume(np.max(np.abs(tangent)) > 1e-3)
        t2 = hg.transform_vectors(M, tangent)
        assert abs(cosine(t2, n2)) <= 1e-9


def test_results_do_not_share_memory_with_inputs():
    pts = np.array([[1.0, 2.0]])
    for out in (
        hg.transform_points(np.eye(3), pts),
        hg.transform_vectors(np.eye(3), pts),
        hg.perspective_divide(np.array([[1.0, 2.0, 1.0]])),
        hg.transform_normals(np.eye(3), pts),
    ):
        assert not np.shares_memory(out, pts)
        assert out.dtype == np.float64


def test_transform_points_each_equals_one_by_one():
    from transforms.homogeneous import transform_points, transform_points_each
    from transforms.matrices2d import rotate2d, shear2d, translate2d

    pts = np.array([[2.0, 2.0], [4.0, 2.0], [2.0, 3.0]])
    ms = [translate2d(1, 2), rotate2d(0.3), shear2d(1.5, 0)]
    out = transform_points_each(ms, pts)
    assert out.shape == (3, 3, 2)
    for m, got in zip(ms, out):
        np.testing.assert_allclose(got, transform_points(m, pts), atol=1e-15)
