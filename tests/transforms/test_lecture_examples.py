"""The lecture's worked examples and each of its errata, checked both ways."""

import math

import numpy as np
import pytest

from transforms import analysis as an
from transforms import homogeneous as hg
from transforms import matrices2d as m2
from transforms import matrices3d as m3
from transforms.errors import SingularMatrixError

# --- worked examples ---------------------------------------------------------------------


def test_shear_triangle_by_1_5_along_x():
    abc = np.array([[0, 0], [2, 0], [0, 2]], float)
    out = hg.transform_points(m2.shear2d(1.5, 0), abc)
    np.testing.assert_array_equal(out, [[0, 0], [2, 0], [3, 2]])


def test_rotate_triangle_about_p_by_half_pi():
    abc = np.array([[2, 2], [4, 2], [2, 3]], float)
    M = m2.translate2d(3, 2) @ m2.rotate2d(math.pi / 2) @ m2.translate2d(-3, -2)
    expected = [[3, 1], [3, 3], [2, 1]]
    np.testing.assert_allclose(hg.transform_points(M, abc), expected, atol=1e-14)
    np.testing.assert_allclose(
        hg.transform_points(m2.rotate2d_about(math.pi / 2, 3, 2), abc), expected, atol=1e-14
    )


def test_rotation_order_matters():
    # The other order rotates about the origin first and then shifts: a different triangle.
    abc = np.array([[2, 2], [4, 2], [2, 3]], float)
    wrong = m2.translate2d(-3, -2) @ m2.rotate2d(math.pi / 2) @ m2.translate2d(3, 2)
    assert not np.allclose(hg.transform_points(wrong, abc), [[3, 1], [3, 3], [2, 1]])


def test_normal_under_nonuniform_scale():
    S = m2.scale2d(2, 1)
    v = np.array([1.0, 1.0, 0.0])
    n = np.array([-1.0, 1.0, 0.0])
    v2 = S @ v
    n2 = np.linalg.inv(S).T @ n
    np.testing.assert_array_equal(v2, [2, 1, 0])
    np.testing.assert_array_equal(n2, [-0.5, 1, 0])
    assert v2 @ n2 == 0
    wrong = S @ n
    np.testing.assert_array_equal(wrong, [-2, 1, 0])
    assert v2 @ wrong == -3
    # The same through the library, in cartesian (w = 0 dropped) form.
    np.testing.assert_array_equal(hg.transform_vectors(S, v[:2]), [2, 1])
    np.testing.assert_array_equal(hg.transform_normals(S, n[:2]), [-0.5, 1])
    np.testing.assert_array_equal(hg.normal_matrix(S), [[0.5, 0], [0, 1]])


def test_general_axis_rotation_follows_the_lecture_formula():
    # M = T⁻¹ · Rx(α)⁻¹ · Rz(β)⁻¹ · Rx(ω) · Rz(β) · Rx(α) · T, multiplied as written.
    factors = m3.rotate_axis_factors(1.1, (1, 1, 1), (2, 0, -1))
    names = [f.name for f in factors]
    assert names == ["T⁻¹", "Rx(α)⁻¹", "Rz(β)⁻¹", "Rx(ω)", "Rz(β)", "Rx(α)", "T"]
    M = np.linalg.multi_dot([f.matrix for f in factors])
    np.testing.assert_allclose(M, m3.rotate_axis(1.1, (1, 1, 1), (2, 0, -1)), atol=1e-12)


# --- erratum 1: window-to-viewport ------------------------------------------------------

WINDOW = (0.0, 0.0, 10.0, 5.0)
VIEWPORT = (100.0, 50.0, 300.0, 250.0)


def slide_window_to_viewport(x, y, window, viewport):
    """The slide's formula, copied literally: + xV_max and + yV_max."""
    xw0, yw0, xw1, yw1 = window
    xv0, yv0, xv1, yv1 = viewport
    sx = (xv1 - xv0) / (xw1 - xw0)
    sy = (yv1 - yv0) / (yw1 - yw0)
    return sx * (x - xw0) + xv1, sy * (y - yw0) + yv1


def inside(p, viewport):
    return viewport[0] <= p[0] <= viewport[2] and viewport[1] <= p[1] <= viewport[3]


def test_erratum1_slide_form_puts_the_window_corner_outside():
    corner = slide_window_to_viewport(WINDOW[2], WINDOW[3], WINDOW, VIEWPORT)
    assert corner == (500.0, 450.0)
    assert not inside(corner, VIEWPORT)
    # Even the window's lower-left corner lands on the viewport's upper-right corner.
    assert slide_window_to_viewport(WINDOW[0], WINDOW[1], WINDOW, VIEWPORT) == (300.0, 250.0)


def test_erratum1_corrected_form_maps_corners_to_corners():
    M = m2.window_to_viewport(WINDOW, VIEWPORT)
    corners = [[0, 0], [10, 0], [10, 5], [0, 5]]
    out = hg.transform_points(M, corners)
    np.testing.assert_allclose(out, [[100, 50], [300, 50], [300, 250], [100, 250]], atol=1e-12)
    assert all(inside(p, VIEWPORT) for p in out)


# --- erratum 2: inverse of a 2D shear -----------------------------------------------------


@pytest.mark.parametrize(("shx", "shy"), [(1.5, 0.0), (0.0, -2.0), (0.0, 0.0)])
def test_erratum2_slide_inverse_is_right_when_one_factor_is_zero(shx, shy):
    S = m2.shear2d(shx, shy)
    np.testing.assert_array_equal(m2.shear2d_inverse_slide(shx, shy) @ S, np.eye(3))


@pytest.mark.parametrize(("shx", "shy"), [(1.5, 0.5), (2.0, -1.0), (0.1, 0.2)])
def test_erratum2_slide_inverse_fails_when_both_are_nonzero(shx, shy):
    S = m2.shear2d(shx, shy)
    slide = m2.shear2d_inverse_slide(shx, shy) @ S
    # The slide's product is diag(1 - shx·shy, 1 - shx·shy, 1), not the identity.
    np.testing.assert_allclose(slide[:2, :2], (1 - shx * shy) * np.eye(2), atol=1e-15)
    assert not np.allclose(slide, np.eye(3))
    ours = an.inverse(S)
    np.testing.assert_allclose(ours @ S, np.eye(3), atol=1e-15)
    expected = np.array([[1, -shx], [-shy, 1]]) / (1 - shx * shy)
    np.testing.assert_allclose(ours[:2, :2], expected, atol=1e-15)


def test_erratum2_shear_with_product_one_is_singular():
    with pytest.raises(SingularMatrixError) as info:
        an.inverse(m2.shear2d(2.0, 0.5))
    assert "shx*shy = 1" in info.value.reason
    assert "collapses onto a line" in info.value.reason
    # Every point lands on one line: B'-A' and C'-A' are parallel.
    pts = hg.transform_points(m2.shear2d(2.0, 0.5), [[0, 0], [1, 0], [0, 1]])
    d1, d2 = pts[1] - pts[0], pts[2] - pts[0]
    assert d1[0] * d2[1] - d1[1] * d2[0] == 0


# --- erratum 3: Ry ------------------------------------------------------------------------


def slide_ry(a):
    c, s = math.cos(a), math.sin(a)
    return np.array([[c, 0, -s, 0], [0, 1, 0, 0], [s, 0, c, 0], [0, 0, 0, 1]])


@pytest.mark.parametrize("a", [0.3, math.pi / 2, -1.2, 2.5])
def test_erratum3_printed_ry_is_ry_of_minus_alpha(a):
    np.testing.assert_array_equal(slide_ry(a), m3.rotate_y(-a))
    assert not np.allclose(slide_ry(a), m3.rotate_y(a))
    # Ours agrees with the right-hand rule about +y (Rodrigues) and with Rx, Rz's convention.
    np.testing.assert_allclose(m3.rotate_y(a), m3.rotate_axis(a, (0, 1, 0)), atol=1e-15)


def test_erratum3_ry_plus_90_takes_z_to_x():
    z = np.array([0, 0, 1.0, 0])
    np.testing.assert_allclose(m3.rotate_y(math.pi / 2) @ z, [1, 0, 0, 0], atol=1e-15)
    np.testing.assert_allclose(slide_ry(math.pi / 2) @ z, [-1, 0, 0, 0], atol=1e-15)
    # The cyclic pattern x->y (Rz), y->z (Rx), z->x (Ry) holds only with the corrected sign.
    np.testing.assert_allclose(m3.rotate_z(math.pi / 2) @ [1, 0, 0, 0], [0, 1, 0, 0], atol=1e-15)
    np.testing.assert_allclose(m3.rotate_x(math.pi / 2) @ [0, 1, 0, 0], [0, 0, 1, 0], atol=1e-15)


def test_erratum3_entries():
    a = 0.7
    R = m3.rotate_y(a)
    assert R[0, 2] == math.sin(a) and R[2, 0] == -math.sin(a)
