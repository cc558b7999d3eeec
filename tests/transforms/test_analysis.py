import math

import numpy as np
import pytest
from hypothesis import assume, given, settings
from hypothesis import strategies as st

from transforms import analysis as an
from transforms import matrices2d as m2
from transforms import matrices3d as m3
from transforms.errors import SingularMatrixError, TransformError

FEW = settings(max_examples=150, deadline=None)
finite = st.floats(-10, 10, allow_nan=False, allow_infinity=False)
angles = st.floats(-math.pi, math.pi, allow_nan=False)
scales = st.floats(0.2, 5).flatmap(lambda s: st.sampled_from([s, -s]))
shears = st.floats(-2, 2, allow_nan=False)


@st.composite
def affine2d_built(draw):
    """T·R·Sh·S·(maybe a mirror) with bounded factors, so M is invertible and not too skewed."""
    M = (
        m2.translate2d(draw(finite), draw(finite))
        @ m2.rotate2d(draw(angles))
        # |shx·shy| <= 2·2·0.2 = 0.8 keeps the shear away from shx·shy = 1, where it is singular
        @ m2.shear2d(draw(shears), draw(shears) * 0.2)
        @ m2.scale2d(draw(scales), draw(scales))
    )
    if draw(st.booleans()):
        M = M @ m2.reflect2d(draw(angles))
    return M


@st.composite
def affine3d_built(draw):
    axis = draw(st.tuples(finite, finite, finite).filter(lambda v: max(map(abs, v)) > 1e-2))
    M = (
        m3.translate3d(draw(finite), draw(finite), draw(finite))
        @ m3.rotate_axis(draw(angles), axis)
        @ m3.shear_x(draw(shears), draw(shears))
        @ m3.shear_z(draw(shears) * 0.3, draw(shears) * 0.3)
        @ m3.scale3d(draw(scales), draw(scales), draw(scales))
    )
    return M


def raw_affine(dim):
    n = dim * (dim + 1)
    return st.lists(finite, min_size=n, max_size=n).map(
        lambda v: np.vstack(
            [np.array(v).reshape(dim, dim + 1), np.append(np.zeros(dim), 1.0)[None, :]]
        )
    )


def raw_square(n):
    return st.lists(finite, min_size=n * n, max_size=n * n).map(lambda v: np.array(v).reshape(n, n))


def det_sign(M):
    # Normalised first: the det of subnormal entries underflows even where slogdet is used.
    d = M.shape[0] - 1
    A = M[:d, :d]
    return np.sign(np.linalg.det(A / np.abs(A).max()))


def cond(M):
    return np.linalg.cond(M)


# --- determinant and inverse -------------------------------------------------------------


def test_determinant_exact_values():
    assert an.determinant(m2.scale2d(2, 3)) == 6.0
    assert an.determinant(m2.shear2d(2, 0.5)) == 0.0
    assert an.determinant(m2.reflect2d(0)) == -1.0
    assert an.determinant(m3.scale3d(2, 3, -4) @ m3.translate3d(1, 2, 3)) == -24.0
    assert an.determinant(m3.perspective(1.0, 1.0, 1.0, 3.0)) == pytest.approx(
        np.linalg.det(m3.perspective(1.0, 1.0, 1.0, 3.0))
    )
    assert isinstance(an.determinant(np.eye(3)), float)


def test_inverse_of_known_matrices():
    np.testing.assert_allclose(an.inverse(m2.translate2d(3, 2)), m2.translate2d(-3, -2))
    np.testing.assert_allclose(an.inverse(m2.rotate2d(0.5)), m2.rotate2d(-0.5), atol=1e-15)
    np.testing.assert_allclose(an.inverse(m3.scale3d(2, 4, -8)), m3.scale3d(0.5, 0.25, -0.125))
    inv = an.inverse(m2.affine2d(2, 1, 5, 1, 1, 7))
    np.testing.assert_array_equal(inv[2], [0, 0, 1])
    P = m3.perspective(1.0, 1.5, 0.1, 10.0)
    np.testing.assert_allclose(an.inverse(P) @ P, np.eye(4), atol=1e-12)


@pytest.mark.parametrize(
    ("M", "words"),
    [
        (m2.scale2d(0, 3), ["scale factor sx is 0", "plane collapses onto a line"]),
        (m2.scale2d(0, 0), ["every entry is 0", "single point"]),
        (m3.scale3d(1, 0, 0), ["scale factors sy and sz are 0", "space collapses onto a line"]),
        (m2.shear2d(2, 0.5), ["shx*shy = 1", "(2 × 0.5 = 1)", "plane collapses onto a line"]),
        (m2.affine2d(1, 2, 0, 2, 4, 0), ["row 1 = 2·row 0", "line"]),
        (m2.affine2d(0, 0, 5, 1, 1, 0), ["row 0 is all zeros", "same x"]),
        (m2.affine2d(2, 0, 0, 3, 0, 0), ["column 1 is all zeros", "y direction"]),
        (
            np.array([[1, 2, 3, 0], [4, 5, 6, 0], [7, 8, 9, 0], [0, 0, 0, 1.0]]),
            ["row 1 = 0.5·row 0 + 0.5·row 2", "space collapses onto a plane"],
        ),
        (
            np.array([[1, 2, 3, 0], [2, 4, 6, 0], [1, 1, 1, 0], [0, 0, 0, 1.0]]),
            ["row 1 = 2·row 0", "plane"],
        ),
        (
            np.array([[1, 2, 3, 0], [2, 4, 6, 0], [-1, -2, -3, 0], [0, 0, 0, 1.0]]),
            ["multiples", "row 1 = 2·row 0", "row 2 = −row 0", "onto a line"],
        ),
        (np.array([[1, 0, 0], [0, 1, 0], [1, 0, 0.0]]), ["row 2 = row 0", "projected"]),
    ],
)
def test_singular_matrices_explain_why(M, words):
    with pytest.raises(SingularMatrixError) as info:
        an.inverse(M)
    reason = info.value.reason
    assert reason.startswith("det = 0: ")
    assert str(info.value) == reason
    for w in words:
        assert w in reason, reason


def test_nearly_singular_shear_is_singular():
    with pytest.raises(SingularMatrixError, match="shx\\*shy = 1"):
        an.inverse(m2.shear2d(1.5, 2 / 3))


def test_tiny_but_invertible_scale_is_not_singular():
    M = m2.scale2d(1e-6, 1e-6)
    np.testing.assert_allclose(an.inverse(M) @ M, np.eye(3), atol=1e-12)


@FEW
@given(st.one_of(affine2d_built(), affine3d_built()))
def test_inverse_times_matrix_is_identity(M):
    I = np.eye(M.shape[0])
    np.testing.assert_allclose(M @ an.inverse(M), I, atol=1e-10)
    np.testing.assert_allclose(an.inverse(M) @ M, I, atol=1e-10)


@FEW
@given(st.one_of(raw_square(3), raw_square(4)))
def test_inverse_of_random_matrices(M):
    assume(cond(M) < 1e6)
    np.testing.assert_allclose(M @ an.inverse(M), np.eye(M.shape[0]), atol=1e-8)


@FEW
@given(st.data())
def test_inverse_of_a_product_reverses_the_order(data):
    build = data.draw(st.sampled_from([affine2d_built, affine3d_built]))
    A, B = data.draw(build()), data.draw(build())
    lhs = an.inverse(A @ B)
    rhs = an.inverse(B) @ an.inverse(A)
    np.testing.assert_allclose(lhs, rhs, atol=1e-9 * max(1.0, np.abs(lhs).max()))


# --- input checks ------------------------------------------------------------------------


@pytest.mark.parametrize(
    "fn", [an.determinant, an.inverse, an.classify, an.analyze, an.decompose2d]
)
def test_nan_and_inf_entries_are_named(fn):
    M = np.eye(3)
    M[1, 2] = np.nan
    with pytest.raises(TransformError, match=r"entry \(row 1, column 2\).*NaN"):
        fn(M)
    M[1, 2] = -np.inf
    with pytest.raises(TransformError, match=r"entry \(row 1, column 2\).*infinite"):
        fn(M)


@pytest.mark.parametrize(
    "bad", [np.eye(2), np.eye(5), np.ones((3, 4)), np.ones(3), [[1, 2], [3]], "eye", 3.0]
)
def test_wrong_shapes_are_rejected(bad):
    for fn in (an.determinant, an.inverse, an.classify, an.analyze):
        with pytest.raises(TransformError):
            fn(bad)


def test_decompose_wants_its_own_dimension():
    with pytest.raises(TransformError, match="3x3"):
        an.decompose2d(np.eye(4))
    with pytest.raises(TransformError, match="4x4"):
        an.decompose3d(np.eye(3))


def test_inputs_are_not_modified():
    M = m2.shear2d(1, 2)
    before = M.copy()
    an.analyze(M)
    np.testing.assert_array_equal(M, before)


# --- classification ----------------------------------------------------------------------


@pytest.mark.parametrize(
    ("M", "expected"),
    [
        (np.eye(3), ("linear", "rigid", "preserving", 1.0, 2)),
        (m2.translate2d(1, 2), ("affine", "rigid", "preserving", 1.0, 2)),
        (m2.rotate2d(0.3), ("linear", "rigid", "preserving", 1.0, 2)),
        (m2.rotate2d_about(0.3, 1, 1), ("affine", "rigid", "preserving", 1.0, 2)),
        (m2.reflect2d(0.7), ("linear", "rigid", "reversing", 1.0, 2)),
        (m2.scale2d(-3, 3), ("linear", "similarity", "reversing", 9.0, 2)),
        (m2.scale2d(2, 1), ("linear", "general", "preserving", 2.0, 2)),
        (m2.shear2d(1.5, 0), ("linear", "general", "preserving", 1.0, 2)),
        (m2.shear2d(2, 0.5), ("linear", "general", "degenerate", 0.0, 2)),
        (m2.translate2d(1, 0) @ m2.scale2d(0, 1), ("affine", "general", "degenerate", 0.0, 2)),
        (m3.rotate_axis(1.0, (1, 2, 3), (1, 0, 0)), ("affine", "rigid", "preserving", 1.0, 3)),
        (m3.scale3d(2, 2, 2) @ m3.rotate_y(1), ("linear", "similarity", "preserving", 8.0, 3)),
        (m3.scale3d(1, 1, -1), ("linear", "rigid", "reversing", 1.0, 3)),
        (m3.shear_y(1, 2), ("linear", "general", "preserving", 1.0, 3)),
        (m3.scale3d(2, 3, 4), ("linear", "general", "preserving", 24.0, 3)),
    ],
)
def test_classify(M, expected):
    c = an.classify(M)
    assert (c.kind, c.metric, c.orientation, c.dim) == (
        expected[0],
        expected[1],
        expected[2],
        expected[4],
    )
    assert c.factor == pytest.approx(expected[3], abs=1e-12)
    assert c.kind in c.describe()


def test_classify_projective():
    P = m3.perspective(1.0, 1.5, 0.1, 10.0)
    c = an.classify(P)
    assert c.kind == "projective" and c.metric == "general" and c.dim == 3
    assert c.factor == math.inf  # the origin (the eye) is sent to infinity
    H = np.eye(3)
    H[2] = [0.5, 0, 2]
    c = an.classify(H)
    assert c.kind == "projective"
    # Jacobian of x -> H·x at the origin: det H / w^(d+1) = 2 / 2^3.
    assert c.factor == pytest.approx(0.25)


@FEW
@given(affine2d_built())
def test_classify_factor_is_abs_det(M):
    c = an.classify(M)
    assert c.factor == pytest.approx(abs(np.linalg.det(M[:2, :2])), rel=1e-12)
    assert c.orientation == ("preserving" if np.linalg.det(M) > 0 else "reversing")


# --- decomposition -----------------------------------------------------------------------


def test_decompose2d_recovers_the_factors():
    M = m2.translate2d(1, 2) @ m2.rotate2d(0.5) @ m2.shear2d(0.3, 0) @ m2.scale2d(2, -3)
    d = an.decompose2d(M)
    assert d.translation == (1.0, 2.0)
    assert d.angle == pytest.approx(0.5, abs=1e-15)
    assert d.shear == pytest.approx(0.3, abs=1e-14)
    assert d.scale == pytest.approx((2.0, -3.0), abs=1e-14)
    factors = d.factors()
    assert [f.kind for f in factors] == ["T", "R", "Sh", "S"]
    assert factors[0].params == (1.0, 2.0) and factors[2].params[1] == 0.0
    assert factors[1].params == (d.angle,) and factors[3].params == d.scale
    np.testing.assert_allclose(d.recompose(), M, atol=1e-12)


def test_decompose2d_mirror_goes_into_sy():
    d = an.decompose2d(m2.scale2d(-1, 1))
    assert d.scale[0] > 0 and d.scale[1] < 0
    assert abs(d.angle) == pytest.approx(math.pi)
    np.testing.assert_allclose(d.recompose(), m2.scale2d(-1, 1), atol=1e-15)


def test_decompose2d_refuses_singular_and_projective():
    with pytest.raises(SingularMatrixError, match="shx\\*shy = 1.*no T·R·Sh·S"):
        an.decompose2d(m2.shear2d(2, 0.5))
    H = np.eye(3)
    H[2, 0] = 0.5
    with pytest.raises(TransformError, match=r"last row is \(0.5, 0, 1\).*projective"):
        an.decompose2d(H)


@FEW
@given(st.one_of(affine2d_built(), raw_affine(2)))
def test_decompose2d_recomposes(M):
    assume(cond(M[:2, :2]) < 1e8)
    d = an.decompose2d(M)
    assert d.scale[0] >= 0
    assert (d.scale[1] < 0) == (det_sign(M) < 0)
    assert -math.pi <= d.angle <= math.pi
    np.testing.assert_allclose(d.recompose(), M, rtol=0, atol=1e-12)
    # And the factors multiply in written order to the same matrix.
    out = np.eye(3)
    for f in d.factors():
        out = out @ f.matrix
    np.testing.assert_allclose(out, M, rtol=0, atol=1e-12)


def test_decompose3d_recovers_the_factors():
    M = (
        m3.translate3d(1, 2, 3)
        @ m3.rotate_axis(2.0, (1, 2, 3))
        @ m3.shear_y(0, 0.4)
        @ m3.shear_x(0.3, 0.2)
        @ m3.scale3d(2, 3, -4)
    )
    d = an.decompose3d(M)
    assert d.translation == (1.0, 2.0, 3.0)
    np.testing.assert_allclose(d.rotation, m3.rotate_axis(2.0, (1, 2, 3))[:3, :3], atol=1e-14)
    np.testing.assert_allclose(d.shear, (0.3, 0.2, 0.4), atol=1e-14)
    np.testing.assert_allclose(d.scale, (2, 3, -4), atol=1e-14)
    factors = d.factors()
    assert [f.kind for f in factors] == ["T", "R", "ShY", "ShX", "S"]
    assert factors[0].params == (1.0, 2.0, 3.0)
    angle, *axis = factors[1].params
    assert angle == pytest.approx(2.0, abs=1e-14)
    np.testing.assert_allclose(axis, np.array([1, 2, 3]) / math.sqrt(14), atol=1e-14)
    np.testing.assert_allclose(factors[2].params, (0, 0.4), atol=1e-14)  # the lecture's S_HY
    np.testing.assert_allclose(factors[3].params, (0.3, 0.2), atol=1e-14)  # and S_HX
    np.testing.assert_allclose(factors[4].params, (2, 3, -4), atol=1e-14)
    np.testing.assert_allclose(factors[2].matrix, m3.shear_y(0, 0.4), atol=1e-14)
    np.testing.assert_allclose(factors[3].matrix, m3.shear_x(0.3, 0.2), atol=1e-14)
    np.testing.assert_allclose(d.recompose(), M, atol=1e-12)


def test_decompose3d_rotation_factor_near_half_turn_and_at_zero():
    d = an.decompose3d(m3.rotate_axis(math.pi, (0, 1, 1)))
    angle, *axis = d.factors()[1].params
    assert angle == pytest.approx(math.pi)
    np.testing.assert_allclose(axis, [0, math.sqrt(0.5), math.sqrt(0.5)], atol=1e-12)
    # No rotation: angle 0 about z (every axis is right; the notation needs one).
    assert an.decompose3d(np.eye(4)).factors()[1].params == (0.0, 0.0, 0.0, 1.0)


@FEW
@given(st.one_of(affine3d_built(), raw_affine(3)))
def test_decompose3d_recomposes(M):
    assume(cond(M[:3, :3]) < 1e8)
    d = an.decompose3d(M)
    R = d.rotation
    np.testing.assert_allclose(R.T @ R, np.eye(3), atol=1e-12)
    assert np.linalg.det(R) == pytest.approx(1.0, abs=1e-12)
    assert d.scale[0] >= 0 and d.scale[1] >= 0
    assert (d.scale[2] < 0) == (det_sign(M) < 0)
    np.testing.assert_allclose(d.recompose(), M, rtol=0, atol=1e-12)


def test_decompose3d_refuses_singular_and_projective():
    with pytest.raises(SingularMatrixError, match="scale factor sz is 0"):
        an.decompose3d(m3.scale3d(1, 1, 0))
    with pytest.raises(TransformError, match="projective"):
        an.decompose3d(m3.perspective(1.0, 1.0, 0.1, 10.0))


# --- analyze -----------------------------------------------------------------------------


def test_analyze_invertible():
    M = m2.rotate2d_about(math.pi / 2, 3, 2)
    a = an.analyze(M)
    assert a.det == pytest.approx(1.0)
    np.testing.assert_allclose(a.inverse, m2.rotate2d_about(-math.pi / 2, 3, 2), atol=1e-15)
    assert a.inverse_reason is None and a.decomposition_reason is None
    assert isinstance(a.decomposition, an.Decomposition2D)
    assert a.classification.kind == "affine" and a.classification.metric == "rigid"
    np.testing.assert_allclose(a.decomposition.recompose(), M, atol=1e-12)


def test_analyze_singular():
    a = an.analyze(m2.shear2d(2, 0.5))
    assert a.inverse is None and a.decomposition is None
    assert "shx*shy = 1" in a.inverse_reason
    assert "no T·R·Sh·S decomposition" in a.decomposition_reason
    assert a.classification.orientation == "degenerate"


def test_analyze_projective():
    a = an.analyze(m3.perspective(1.0, 1.0, 0.1, 10.0))
    assert a.inverse is not None and a.decomposition is None
    assert "projective" in a.decomposition_reason
    assert isinstance(an.analyze(np.eye(4)).decomposition, an.Decomposition3D)


# ---- the wording must not depend on rounding (BLAS builds differ in the last bits) -----------


def _nudged(M: np.ndarray, seed: int) -> np.ndarray:
    """M with every entry moved by a few units in the last place, as another BLAS might."""
    rng = np.random.default_rng(seed)
    steps = rng.integers(-3, 4, size=M.shape)
    return M + steps * np.spacing(np.abs(M) + 1.0)


@pytest.mark.parametrize(
    ("rows", "sentence"),
    [
        ([[1, 0, 1], [0, 1, 1], [1, 1, 2]], "(row 2 = row 0 + row 1)"),
        ([[1, 0, 1], [0, 1, 1], [-1, 1, 0]], "(row 2 = −row 0 + row 1)"),
        ([[1, 2, 3], [4, 5, 6], [7, 8, 9]], "(row 1 = 0.5·row 0 + 0.5·row 2)"),
    ],
)
def test_dependent_rows_are_worded_the_same_under_rounding_noise(rows, sentence):
    # Equal coefficients tie; the last row is the one expressed, whatever the noise says.
    M = np.eye(4)
    M[:3, :3] = rows
    for seed in range(40):
        linear = _nudged(M[:3, :3], seed)
        # Nudged entries may leave det barely nonzero; the reason is asked for directly.
        assert sentence in an._singular_reason(linear), seed


@pytest.mark.parametrize("axis", [(1, 1, 0), (1, -1, 0), (0, 1, 1), (1, 1, 1), (-1, 2, 2)])
def test_half_turn_axis_sign_does_not_follow_rounding_noise(axis):
    R = m3.rotate_axis(math.pi, axis)[:3, :3]
    u = np.array(axis, float) / np.linalg.norm(axis)
    expected = u if next(c for c in u if abs(c) > 1e-9) > 0 else -u
    for seed in range(40):
        got, angle = an._axis_angle(_nudged(R, seed))
        assert angle == pytest.approx(math.pi)
        assert np.allclose(got, expected, atol=1e-9), (seed, got)
