"""Every decomposition the app prints is notation that parses back to the matrix it came from."""

from __future__ import annotations

import math

import numpy as np
from hypothesis import assume, example, given, settings
from hypothesis import strategies as st

from state.decomposition import decomposition_text, factor_text, factor_texts
from state.notation import parse_block, parse_stack
from transforms import analysis
from transforms import matrices2d as m2
from transforms import matrices3d as m3

SETTINGS = settings(max_examples=150, deadline=None)

move = st.floats(-50, 50, allow_nan=False)
angle = st.floats(-2 * math.pi, 2 * math.pi, allow_nan=False)
shear = st.floats(-2, 2, allow_nan=False)
size = st.floats(0.2, 5, allow_nan=False)
sign = st.sampled_from([1.0, -1.0])
axis = st.tuples(shear, shear, shear).filter(lambda v: math.hypot(*v) > 1e-3)


def close(back, M, tol):
    np.testing.assert_allclose(back, M, rtol=0, atol=tol * max(1.0, float(np.max(np.abs(M)))))


@st.composite
def matrices2d(draw):
    M = (
        m2.translate2d(draw(move), draw(move))
        @ m2.rotate2d(draw(angle))
        @ m2.shear2d(draw(shear), draw(shear))
        @ m2.scale2d(draw(size) * draw(sign), draw(size) * draw(sign))
    )
    assume(np.linalg.cond(M[:2, :2]) < 1e6)
    return M


@st.composite
def matrices3d(draw):
    shears = [m3.shear_x, m3.shear_y, m3.shear_z]
    M = m3.translate3d(draw(move), draw(move), draw(move)) @ m3.rotate_axis(draw(angle), draw(axis))
    for k in draw(st.permutations(range(3))):
        M = M @ shears[k](draw(shear), draw(shear))
    M = M @ m3.scale3d(*(draw(size) * draw(sign) for _ in range(3)))
    assume(np.linalg.cond(M[:3, :3]) < 1e6)
    return M


@SETTINGS
@given(st.one_of(matrices2d(), matrices3d()))
def test_the_printed_decomposition_parses_back_to_the_matrix(M):
    dim = M.shape[0] - 1
    d = analysis.analyze(M).decomposition
    text = decomposition_text(d)
    close(parse_stack(text, dim=dim).matrix, M, 1e-9)
    # The same in radians mode: every angle carries its unit.
    close(parse_stack(text, dim=dim, angle_unit="rad").matrix, M, 1e-9)
    # Each factor alone is the block it claims to be.
    for f, t in zip(d.factors(), factor_texts(d), strict=True):
        close(parse_block(t, dim=dim).matrix, f.matrix, 1e-9)


@SETTINGS
@given(st.one_of(matrices2d(), matrices3d()))
@example(np.array([[1.0, 1.75, 0.0], [0.625, 1.0, 0.0], [0.0, 0.0, 1.0]]))
def test_rounded_captions_parse_to_a_matrix_that_close(M):
    dim = M.shape[0] - 1
    d = analysis.analyze(M).decomposition
    text = decomposition_text(d, decimals=3)
    # Each printed factor is off by half a unit in the last place (5e-4); the product of four
    # factors carries that error times the other factors' sizes, so the bound grows with M.
    close(parse_stack(text, dim=dim).matrix, M, 5e-3 * max(1.0, float(np.max(np.abs(M)))))


def test_the_lectures_factors_read_as_written():
    M = parse_stack("T(1,2,3) R(60deg, 1,1,0) ShX(1, 0.5)").matrix
    d = analysis.analyze(M).decomposition
    assert decomposition_text(d) == (
        "T(1, 2, 3) · R(60°, 1, 1, 0) · ShY(0, 0) · ShX(1, 0.5) · S(1, 1, 1)"
    )
    M = parse_stack("T(3,2) R(90deg) T(-3,-2) S(2, -1)").matrix
    assert decomposition_text(analysis.analyze(M).decomposition) == (
        "T(5, -1) · R(90°) · Sh(0, 0) · S(2, -1)"
    )
    d = analysis.decompose3d(m3.rotate_axis(math.pi, (0, 1, 1)))
    assert factor_text(d.factors()[1]) == "R(180°, 0, 1, 1)"
    assert factor_text(analysis.decompose3d(np.eye(4)).factors()[1]) == "R(0°, 0, 0, 1)"


def test_numbers_are_as_short_as_reads_back():
    f = analysis.BlockFactor("S", (2.341614484134931, 1 / 3, 1e-20), np.eye(4))
    assert factor_text(f) == "S(2.34161448413493, 0.333333333333, 1e-20)"
    assert factor_text(f, decimals=2) == "S(2.34, 0.33, 0)"
    assert factor_text(analysis.BlockFactor("Sh", (-2e-16, 0.0), np.eye(3))) == "Sh(0, 0)"
