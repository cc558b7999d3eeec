"""The shorthand blocks as the lecture's factors, and back (state/expansion.py).

The seven factors M = T⁻¹·Rx(α)⁻¹·Rz(β)⁻¹·Rx(ω)·Rz(β)·Rx(α)·T are checked against Rodrigues'
formula written out here, against PyGLM's glm.rotate and scipy's Rotation, for axes along
±x, ±y, ±z, in the coordinate planes and in general; α and β against the lecture's
cos α = v_y/√(v_y² + v_z²) and cos β = v_x/|v|.
"""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import assume, given, settings
from hypothesis import strategies as st
from pyglm import glm
from scipy.spatial.transform import Rotation

from state import i18n
from state.expansion import (
    AXIS_ROLES,
    axis_runs,
    collapse_blocks,
    expand_block,
    expanded_stack,
    nice_axis,
)
from state.notation import Stack, parse_block, parse_stack

AXES = [
    (1, 0, 0),
    (-1, 0, 0),
    (0, 1, 0),
    (0, -1, 0),
    (0, 0, 1),
    (0, 0, -1),
    (1, 1, 0),  # the coordinate planes
    (0, 1, 1),
    (1, 0, 1),
    (-2, 0, 3),
    (0, -1, 2),
    (1, 1, 1),  # general
    (1, 2, 3),
    (-0.3, 0.8, -2.5),
]


def rodrigues(angle: float, axis, point=(0, 0, 0)) -> np.ndarray:
    u = np.asarray(axis, dtype=float)
    u = u / np.linalg.norm(u)
    k = np.array([[0, -u[2], u[1]], [u[2], 0, -u[0]], [-u[1], u[0], 0]])
    r = np.eye(3) + math.sin(angle) * k + (1 - math.cos(angle)) * k @ k
    m = np.eye(4)
    m[:3, :3] = r
    p = np.asarray(point, dtype=float)
    m[:3, 3] = p - r @ p
    return m


def glm_rotate(angle: float, axis, point=(0, 0, 0)) -> np.ndarray:
    t = glm.translate(glm.dmat4(1), glm.dvec3(*point))
    r = glm.rotate(glm.dmat4(1), angle, glm.dvec3(*axis))
    back = glm.translate(glm.dmat4(1), -glm.dvec3(*point))
    m = t * r * back
    return np.array([[m[c][r_] for c in range(4)] for r_ in range(4)])


def product(blocks) -> np.ndarray:
    return Stack(tuple(blocks), 3).matrix


def block_text(angle_deg: float, axis, point=None) -> str:
    args = [f"{angle_deg!r}deg", *map(repr, map(float, axis))]
    if point is not None:
        args += list(map(repr, map(float, point)))
    return f"R({', '.join(args)})"


@pytest.mark.parametrize("axis", AXES, ids=str)
@pytest.mark.parametrize("point", [None, (1, 2, 3), (-0.5, 0, 4)], ids=str)
def test_the_seven_factors_are_the_rotation(axis, point):
    angle = 73.0
    block = parse_block(block_text(angle, axis, point), dim=3)
    parts = expand_block(block)
    assert [b.kind for b in parts] == (
        ["T", "Rx", "Rz", "Rx", "Rz", "Rx", "T"] if point else ["Rx", "Rz", "Rx", "Rz", "Rx"]
    )
    inverted = [b.inverted for b in parts]
    assert inverted == ([False] * 4 + [True] * 3 if point else [False] * 3 + [True] * 2)
    m = product(parts)
    p = point or (0, 0, 0)
    a = math.radians(angle)
    np.testing.assert_allclose(m, rodrigues(a, axis, p), atol=1e-12)
    np.testing.assert_allclose(m, glm_rotate(a, axis, p), atol=1e-12)
    r = Rotation.from_rotvec(a * np.asarray(axis, float) / np.linalg.norm(axis))
    np.testing.assert_allclose(m[:3, :3], r.as_matrix(), atol=1e-12)
    np.testing.assert_allclose(m, block.matrix, atol=1e-12)


@pytest.mark.parametrize("axis", AXES, ids=str)
def test_alpha_and_beta_are_the_lectures_angles(axis):
    v = np.asarray(axis, dtype=float)
    parts = expand_block(parse_block(block_text(30.0, axis), dim=3))
    alpha, beta = parts[0].params[0], parts[1].params[0]
    d = math.hypot(v[1], v[2])
    if d > 0:
        assert math.cos(alpha) == pytest.approx(v[1] / d, abs=1e-12)
    else:
        assert alpha == 0  # along ±x any α works; the lecture's formula is 0/0
    assert math.cos(beta) == pytest.approx(v[0] / np.linalg.norm(v), abs=1e-12)
    # Rx(α) puts the axis into the XY plane, Rz(β) then onto +x.
    u = v / np.linalg.norm(v)
    in_plane = parts[0].matrix[:3, :3] @ u
    assert in_plane[2] == pytest.approx(0, abs=1e-12) and in_plane[1] >= -1e-12
    on_x = parts[1].matrix[:3, :3] @ in_plane
    np.testing.assert_allclose(on_x, [1, 0, 0], atol=1e-12)


def test_the_expansion_is_written_as_the_lecture_writes_it():
    stack = Stack(tuple(expand_block(parse_block("R(120deg, 1,1,1, 1,2,3)", 3))), 3)
    assert stack.to_text() == (
        "T(-1, -2, -3)^-1 Rx(-45deg)^-1 Rz(-54.7356103172deg)^-1 Rx(120deg) "
        "Rz(-54.7356103172deg) Rx(-45deg) T(-1, -2, -3)"
    )
    # The printed form parses back to the same matrix: α and β are printed to 12 digits (the
    # notation's exact text), which seven factors bring to about 1e-12.
    np.testing.assert_allclose(parse_stack(stack.to_text(), 3).matrix, stack.matrix, atol=1e-11)


@pytest.mark.parametrize(
    "text",
    [
        "R(120deg, 1, 1, 1, 1, 2, 3)",
        "R(60deg, 1, 1, 0)",
        "R(90deg, 0, 1, 0, 1, 0, 1)",
        "R(30deg, -1, 0, 0)",
        "R(45deg, 1, 2, 3, -1, 0.5, 2)",
        "R(90deg, 0, 1, 0, 1, 0, 1)^-1",
        "~R(90deg, 0, 0, 1)",
        "R(pi/3, 0, 0, 2, sqrt(2), 0, 0)",
    ],
)
def test_collapse_gives_back_the_block(text):
    block = parse_block(text, 3)
    parts = expand_block(block)
    back = collapse_blocks(parts)
    assert back is not None
    np.testing.assert_allclose(back.matrix, block.matrix, atol=1e-12)
    assert (back.inverted, back.enabled) == (block.inverted, block.enabled)
    if "sqrt" not in text:
        assert back.to_text() == block.to_text()


def test_the_inverse_is_the_same_run_with_the_rotation_inverted():
    parts = expand_block(parse_block("R(90deg, 0, 1, 0, 1, 0, 1)^-1", 3))
    assert [b.inverted for b in parts] == [False, False, False, True, True, True, True]
    np.testing.assert_allclose(
        product(parts), np.linalg.inv(parse_block("R(90deg, 0,1,0, 1,0,1)", 3).matrix), atol=1e-12
    )


def test_no_collapse_for_what_is_not_such_a_run():
    run = list(expand_block(parse_block("R(50deg, 1, 2, 3, 1, 1, 1)", 3)))
    assert collapse_blocks(run[:6]) is None
    broken = list(run)
    broken[4] = parse_block("Rz(10deg)^-1", 3)  # not the inverse of Rz(β)
    assert collapse_blocks(broken) is None
    broken = list(run)
    broken[6] = parse_block("T(2, 1, 1)", 3)  # does not move P back
    assert collapse_blocks(broken) is None
    assert collapse_blocks(parse_stack("Rx(1) Ry(2) Rz(3)", 3).blocks) is None


def test_any_alpha_and_beta_give_some_axis():
    blocks = parse_stack("Rx(20deg)^-1 Rz(-70deg)^-1 Rx(33deg) Rz(-70deg) Rx(20deg)", 3).blocks
    merged = collapse_blocks(blocks)
    assert merged is not None and merged.kind == "R" and len(merged.params) == 4
    np.testing.assert_allclose(merged.matrix, product(blocks), atol=1e-12)


@settings(max_examples=60, deadline=None)
@given(
    angle=st.floats(-720, 720, allow_nan=False),
    axis=st.tuples(*[st.floats(-10, 10, allow_nan=False)] * 3),
    point=st.tuples(*[st.floats(-100, 100, allow_nan=False)] * 3),
)
def test_property_expand_then_collapse_keeps_the_matrix(angle, axis, point):
    assume(np.linalg.norm(axis) > 1e-3)
    block = parse_block(block_text(angle, axis, point), 3)
    parts = expand_block(block)
    scale = max(1.0, float(np.max(np.abs(point))))
    np.testing.assert_allclose(product(parts), block.matrix, atol=1e-11 * scale)
    np.testing.assert_allclose(
        product(parts), rodrigues(math.radians(angle), axis, point), atol=1e-11 * scale
    )
    back = collapse_blocks(parts)
    np.testing.assert_allclose(back.matrix, block.matrix, atol=1e-10 * scale)


@pytest.mark.parametrize(
    "seq, expected",
    [
        ("ZYX", "Rz(30deg) Ry(20deg) Rx(10deg)"),
        ("zyx", "Rx(10deg) Ry(20deg) Rz(30deg)"),
        ("ZXZ", "Rz(30deg) Rx(20deg) Rz(10deg)"),
        ("xyz", "Rz(10deg) Ry(20deg) Rx(30deg)"),
    ],
)
def test_euler_angles_expand_into_their_three_rotations(seq, expected):
    block = parse_block(f"E({seq}, 30deg, 20deg, 10deg)", 3)
    parts = expand_block(block)
    assert Stack(tuple(parts), 3).to_text() == expected
    np.testing.assert_allclose(product(parts), block.matrix, atol=1e-12)
    r = Rotation.from_euler(seq, [30, 20, 10], degrees=True).as_matrix()
    np.testing.assert_allclose(product(parts)[:3, :3], r, atol=1e-12)
    inv = expand_block(parse_block(f"E({seq}, 30deg, 20deg, 10deg)^-1", 3))
    np.testing.assert_allclose(product(inv), np.linalg.inv(block.matrix), atol=1e-12)


def test_a_quaternion_becomes_its_axis_and_angle_then_the_five_factors():
    block = parse_block("Q(0.5, 0.5, 0.5, 0.5)", 3)
    (r,) = expand_block(block)
    assert r.to_text() == "R(120deg, 1, 1, 1)"
    full = expanded_stack(Stack((block,), 3))
    assert [b.kind for b in full.blocks] == ["Rx", "Rz", "Rx", "Rz", "Rx"]
    np.testing.assert_allclose(full.matrix, block.matrix, atol=1e-12)
    # scipy's quaternions are (x, y, z, w)
    oracle = Rotation.from_quat([0.5, 0.5, 0.5, 0.5]).as_matrix()
    np.testing.assert_allclose(full.matrix[:3, :3], oracle, atol=1e-12)


def test_the_2d_rotation_about_a_point_is_unchanged():
    parts = expand_block(parse_block("R(90deg, 3, 2)", 2))
    assert Stack(tuple(parts), 2).to_text() == "T(3, 2) R(90deg) T(-3, -2)"
    assert collapse_blocks(parts).to_text() == "R(90deg, 3, 2)"


def test_expanded_stack_expands_every_shorthand_and_keeps_the_rest():
    stack = parse_stack("T(1, 0, 0) E(ZYX, 30, 0, 0) R(90, 0, 1, 0, 1, 0, 1) S(2, 1, 1)", 3)
    out = expanded_stack(stack)
    assert [b.kind for b in out.blocks] == (
        ["S", "T", "Rx", "Rz", "Rx", "Rz", "Rx", "T"] + ["Rx", "Ry", "Rz", "T"]
    )
    np.testing.assert_allclose(out.matrix, stack.matrix, atol=1e-12)
    assert expanded_stack(parse_stack("T(1,2) S(2,1)", 2)).to_text() == "T(1, 2) S(2, 1)"


def test_axis_runs_say_what_each_factor_does():
    stack = expanded_stack(parse_stack("T(5, 0, 0) R(90deg, 0, 1, 0, 1, 0, 1)", 3))
    (run,) = axis_runs(stack)
    assert (run.start, run.size) == (0, 7)
    np.testing.assert_allclose(run.point, [1, 0, 1], atol=1e-12)
    np.testing.assert_allclose(run.axis, [0, 1, 0], atol=1e-12)
    assert [run.role(i) for i in run.indices] == list(AXIS_ROLES)
    assert run.role(7) is None and run.note(7) == ""
    assert "P = (1, 0, 1)" in run.note(0)
    assert "cos α = v_y/√(v_y² + v_z²)" in run.note(1)
    assert "cos β = v_x/|v|" in run.note(2)
    assert "ω = 90°" in run.note(3)
    i18n.set_language("cs")
    assert "posunout bod osy P = (1; 0; 1)" in run.note(0)
    assert "v rovině XY" in run.note(1)


def test_nice_axis():
    assert nice_axis([0.5773502691896258] * 3) == ["1", "1", "1"]
    assert nice_axis([0.2672612419124244, 0.5345224838248488, 0.8017837257372732]) == [
        "1",
        "2",
        "3",
    ]
    assert nice_axis([0.6, 0.8, 1e-17]) == ["3", "4", "0"]
    assert nice_axis([-1, 0, 0]) == ["-1", "0", "0"]
    assert nice_axis([0.123456, 0.7, 0.1]) == ["0.1763657142857143", "1", "0.14285714285714288"]
