import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from transforms import matrices2d as m2
from transforms.errors import TransformError

finite = st.floats(-100, 100, allow_nan=False, allow_infinity=False)
angles = st.floats(-2 * math.pi, 2 * math.pi, allow_nan=False)
FEW = settings(max_examples=100, deadline=None)


def apply(M, x, y):
    p = M @ np.array([x, y, 1.0])
    return p[:2] / p[2]


def test_translate2d_matrix_and_point():
    M = m2.translate2d(3, -2)
    assert M.dtype == np.float64
    np.testing.assert_array_equal(M, [[1, 0, 3], [0, 1, -2], [0, 0, 1]])
    np.testing.assert_array_equal(apply(M, 1, 1), [4, -1])


def test_rotate2d_matrix_is_counter_clockwise():
    a = 0.3
    c, s = math.cos(a), math.sin(a)
    np.testing.assert_allclose(m2.rotate2d(a), [[c, -s, 0], [s, c, 0], [0, 0, 1]], atol=0)
    np.testing.assert_allclose(apply(m2.rotate2d(math.pi / 2), 1, 0), [0, 1], atol=1e-15)


@FEW
@given(angles, finite, finite, finite, finite)
def test_rotate2d_about_is_t_r_t_inverse_and_fixes_the_centre(a, px, py, x, y):
    M = m2.rotate2d_about(a, px, py)
    composed = m2.translate2d(px, py) @ m2.rotate2d(a) @ m2.translate2d(-px, -py)
    np.testing.assert_allclose(M, composed, atol=1e-12)
    np.testing.assert_allclose(apply(M, px, py), [px, py], atol=1e-12)
    # Distances to the centre are kept.
    d0 = math.hypot(x - px, y - py)
    d1 = float(np.hypot(*(apply(M, x, y) - [px, py])))
    assert d1 == pytest.approx(d0, abs=1e-10)


def test_scale2d_and_mirroring():
    np.testing.assert_array_equal(m2.scale2d(2, 3), np.diag([2.0, 3.0, 1.0]))
    np.testing.assert_array_equal(apply(m2.scale2d(-1, 1), 2, 5), [-2, 5])
    np.testing.assert_array_equal(apply(m2.scale2d(1, -1), 2, 5), [2, -5])
    assert np.linalg.det(m2.scale2d(-1, 1)) < 0


@FEW
@given(finite, finite, finite, finite)
def test_shear2d_formula(shx, shy, x, y):
    M = m2.shear2d(shx, shy)
    np.testing.assert_array_equal(M, [[1, shx, 0], [shy, 1, 0], [0, 0, 1]])
    # Cancellation in y + shy·x leaves only an absolute guarantee, relative to the terms.
    tol = 1e-15 * (abs(x) + abs(y)) * (1 + abs(shx) + abs(shy))
    np.testing.assert_allclose(apply(M, x, y), [x + shx * y, y + shy * x], rtol=0, atol=tol)


def test_shear2d_inverse_slide_negates_both_factors():
    np.testing.assert_array_equal(
        m2.shear2d_inverse_slide(2, 3), [[1, -2, 0], [-3, 1, 0], [0, 0, 1]]
    )


def test_reflect2d_special_lines():
    np.testing.assert_allclose(apply(m2.reflect2d(0), 2, 3), [2, -3], atol=1e-15)
    np.testing.assert_allclose(apply(m2.reflect2d(math.pi / 2), 2, 3), [-2, 3], atol=1e-15)
    np.testing.assert_allclose(apply(m2.reflect2d(math.pi / 4), 2, 3), [3, 2], atol=1e-15)


@FEW
@given(angles, finite, finite)
def test_reflect2d_is_an_involution_fixing_its_line(a, t, x):
    M = m2.reflect2d(a)
    np.testing.assert_allclose(M @ M, np.eye(3), atol=1e-12)
    assert np.linalg.det(M) == pytest.approx(-1.0, abs=1e-12)
    on_line = (t * math.cos(a), t * math.sin(a))
    np.testing.assert_allclose(apply(M, *on_line), on_line, atol=1e-12)
    # A point off the line and its mirror image are equally far from the line, on both sides.
    normal = np.array([-math.sin(a), math.cos(a)])
    p = np.array([x, 1.0])
    assert float(normal @ apply(M, *p)) == pytest.approx(-float(normal @ p), abs=1e-10)


def test_affine2d_layout():
    np.testing.assert_array_equal(m2.affine2d(1, 2, 3, 4, 5, 6), [[1, 2, 3], [4, 5, 6], [0, 0, 1]])


def test_window_to_viewport_maps_corners_to_corners():
    window, viewport = (-1, -2, 3, 6), (100, 50, 300, 250)
    M = m2.window_to_viewport(window, viewport)
    np.testing.assert_allclose(apply(M, -1, -2), [100, 50], atol=1e-12)
    np.testing.assert_allclose(apply(M, 3, 6), [300, 250], atol=1e-12)
    np.testing.assert_allclose(apply(M, 1, 2), [200, 150], atol=1e-12)
    assert M[2].tolist() == [0, 0, 1]


def test_window_to_viewport_flip_y_for_screen_coordinates():
    # A 640x480 screen has y = 0 at the top: the window's bottom edge goes to y = 480.
    M = m2.window_to_viewport((0, 0, 1, 1), (0, 0, 640, 480), flip_y=True)
    np.testing.assert_allclose(apply(M, 0, 0), [0, 480], atol=1e-12)
    np.testing.assert_allclose(apply(M, 1, 1), [640, 0], atol=1e-12)
    np.testing.assert_allclose(apply(M, 0.25, 0.75), [160, 120], atol=1e-12)
    assert np.linalg.det(M[:2, :2]) < 0


@FEW
@given(
    st.tuples(finite, finite, finite, finite),
    st.tuples(finite, finite, finite, finite),
    st.booleans(),
)
def test_window_to_viewport_corners_property(w, v, flip):
    if w[0] == w[2] or w[1] == w[3]:
        with pytest.raises(TransformError):
            m2.window_to_viewport(w, v, flip_y=flip)
        return
    try:
        M = m2.window_to_viewport(w, v, flip_y=flip)
    except TransformError as e:
        # Only a window so thin that the scale overflows may be refused.
        assert "too small" in str(e)
        return
    assert np.all(np.isfinite(M))
    tol = 1e-13 * max(1.0, float(np.abs(M).max()))
    lo_y, hi_y = (v[3], v[1]) if flip else (v[1], v[3])
    np.testing.assert_allclose(apply(M, w[0], w[1]), [v[0], lo_y], atol=tol)
    np.testing.assert_allclose(apply(M, w[2], w[3]), [v[2], hi_y], atol=tol)


def test_window_to_viewport_overflowing_scale_is_refused():
    with pytest.raises(TransformError, match="too small"):
        m2.window_to_viewport((0, 0, 5e-324, 1), (0, 0, 100, 100))


@pytest.mark.parametrize(
    ("window", "word"), [((1, 0, 1, 5), "zero width"), ((0, 2, 5, 2), "zero height")]
)
def test_window_to_viewport_degenerate_window(window, word):
    with pytest.raises(TransformError, match=word):
        m2.window_to_viewport(window, (0, 0, 100, 100))


def test_window_to_viewport_bad_rectangles():
    with pytest.raises(TransformError, match="4 numbers"):
        m2.window_to_viewport((0, 0, 1), (0, 0, 1, 1))
    with pytest.raises(TransformError, match="NaN"):
        m2.window_to_viewport((0, 0, 1, 1), (0, float("nan"), 1, 1))


@pytest.mark.parametrize(
    ("call", "name"),
    [
        (lambda: m2.translate2d(float("nan"), 0), "dx"),
        (lambda: m2.translate2d(0, float("inf")), "dy"),
        (lambda: m2.rotate2d(float("nan")), "angle"),
        (lambda: m2.rotate2d_about(0, 0, float("nan")), "py"),
        (lambda: m2.scale2d(float("-inf"), 1), "sx"),
        (lambda: m2.shear2d(0, float("nan")), "shy"),
        (lambda: m2.reflect2d(float("inf")), "angle"),
        (lambda: m2.affine2d(1, 2, 3, 4, float("nan"), 6), "e"),
    ],
)
def test_non_finite_parameters_are_named(call, name):
    with pytest.raises(TransformError, match=name):
        call()


def test_non_numbers_are_rejected():
    with pytest.raises(TransformError, match="real number"):
        m2.translate2d("3", 0)
    with pytest.raises(TransformError):
        m2.rotate2d(1j)
    assert isinstance(TransformError("x"), ValueError)


def test_results_are_fresh_float64_arrays():
    a = m2.scale2d(2, 3)
    a[0, 0] = 99
    assert m2.scale2d(2, 3)[0, 0] == 2
    w = np.array([0.0, 0.0, 1.0, 1.0])
    M = m2.window_to_viewport(w, w)
    assert M.dtype == np.float64 and not np.shares_memory(M, w)
