"""The workbench checker's feedback on the shipped lessons: what a student is told is true,
names what is off, and never advises what the step forbids (state.workbench.checking)."""

from __future__ import annotations

import math

import pytest

from state.lessons import check_step, find_lessons
from state.notation import evaluate_expression, parse_stack
from state.workbench.checking import _miss


def step(lesson: str, number: int):
    return find_lessons([lesson])[0].step(number)


def test_a_small_miss_is_never_printed_as_zero_and_the_tolerance_is_said():
    # rotation-about-axis step 5 with Rz(-54.74°): 1e-4 off, the tolerance is 1e-6.
    stack = (
        "T(-1, -2, -3)^-1 Rx(-45deg)^-1 Rz(-54.74deg)^-1 Rx(120deg) Rz(-54.74deg) Rx(-45deg) "
        "T(-1, -2, -3)"
    )
    result = check_step(step("rotation-about-axis", 5), stack)
    assert result.key == "not_yet"
    en, cs = result.message("en"), result.message("cs")
    assert "largest miss: 0." not in en.replace("0.00012", "")
    assert "largest miss: 0.00012 (on target means within 10⁻⁶)." in en, en
    assert "největší odchylka: 0,00012 (v cíli znamená nejvýše 10⁻⁶)." in cs, cs


@pytest.mark.parametrize(
    "x, tol, text",
    [
        (2.5, 1e-6, "2.5"),
        (0.0004, 1e-6, "0.0004"),
        (2.1e-5, 1e-6, "2.1·10⁻⁵"),
        (1.2e-6, 1e-6, "1.2·10⁻⁶"),
        (1.04e-6, 1e-6, "1.04·10⁻⁶"),  # two digits would read 1·10⁻⁶, the tolerance itself
        (0.0203, 0.02, "0.0203"),
        (1e-6, 0, "10⁻⁶"),
    ],
)
def test_misses_have_the_digits_that_show_them(x, tol, text):
    assert _miss(x, tol, "en") == text
    assert _miss(x, tol, "cs") == text.replace(".", ",")


def test_the_inverse_trigonometric_functions_give_radians():
    # A hint writes β = −arccos(1/√3); the student can type it.
    (block,) = parse_stack("Rz(-acos(1/sqrt(3)))", dim=3).blocks
    assert math.degrees(block.params[0]) == pytest.approx(-54.7356103172)
    assert parse_stack(block.to_text(), dim=3).blocks[0].params == block.params
    assert evaluate_expression("asin(1)", angle=True) == pytest.approx(math.pi / 2)
    assert evaluate_expression("atan2(1, -1)", angle=True) == pytest.approx(3 * math.pi / 4)
    assert evaluate_expression("atan(1)*4") == pytest.approx(math.pi)
    # ... and in the degrees unit a bare number still means degrees.
    assert evaluate_expression("30", angle=True) == pytest.approx(math.pi / 6)


def test_the_goal_kinds_are_named_as_the_palette_names_them():
    result = check_step(step("rotation-about-axis", 4), "T(1, 0, 0)")
    en, cs = result.message("en"), result.message("cs")
    assert "Rp" not in en and "Rp" not in cs
    assert "allows only the blocks Rotate about point;" in en, en
    assert "jen bloky Otočení kolem bodu;" in cs, cs


def test_advice_respects_the_steps_kinds():
    # rotation-about-axis step 4 allows only R(ω, v, P): no advice to use T(P)·R·T(−P).
    result = check_step(step("rotation-about-axis", 4), "R(120deg, 1, 1, 1, 1, 2, 4)")
    assert result.key == "wrong_centre"
    for lang in ("en", "cs"):
        assert "T(P)" not in result.message(lang), result.message(lang)
    assert "R(ω, vx, vy, vz, px, py, pz)" in result.message("en")
    # Where T is allowed, the lecture's recipe is the advice.
    both = check_step(step("composing-transformations", 5), "T(1, 1) R(90deg) T(-1, -1)")
    assert both.key == "wrong_centre"
    assert "R(90°) on its own rotates about the origin" in both.message("en")


def test_a_transpose_is_told_apart_from_an_inverse():
    normals = step("normals-3d", 2)  # the stack holds M = ShX(1, 0); build (M⁻¹)ᵀ
    transposed = check_step(normals, "ShY(1, 0)")
    assert transposed.key == "transpose_of_start"
    assert transposed.message("en").startswith("You built Mᵀ, not (M⁻¹)ᵀ")
    assert transposed.message("cs").startswith("Sestavili jste Mᵀ, ne (M⁻¹)ᵀ")
    inverse_only = check_step(normals, "ShX(-1, 0)")
    assert inverse_only.key == "transpose"
    assert inverse_only.message("en").startswith("You built M⁻¹, not (M⁻¹)ᵀ")
    assert check_step(normals, "ShY(-1, 0)").solved


def test_a_point_goal_names_the_point_that_is_off():
    homogeneous = step("homogeneous-coordinates", 4)  # move P(1, 1) to (0, 4) with one T
    result = check_step(homogeneous, "T(-2, 3)")
    assert result.key == "wrong_position"
    assert result.message("en") == "P′ lies (−1, 0) off target. Fix the translation."
    assert result.message("cs") == "P′ leží o (−1; 0) mimo cíl. Opravte posunutí."
    assert "shape" not in result.message("en")


def test_the_worked_example_cannot_be_passed_by_the_decomposition():
    example = step("composing-transformations", 5)
    assert "analysis" not in example.state.panels
    shortcut = check_step(example, "T(5, -1) R(90deg)")
    assert not shortcut.solved and shortcut.key == "too_few_blocks"
    assert "at least 3 blocks" in shortcut.message("en")
    assert not check_step(example, "T(5, -1) R(90deg) T(0, 0)").solved
    assert not check_step(example, "R(pi/2, 3, 2)").solved
    assert check_step(example, "T(3, 2) R(90deg) T(-3, -2)").solved
    assert check_step(example, "T(3, 2) R(pi/2) T(-3, -2)").solved


def test_a_goal_given_homogeneously_is_not_drawn_and_is_named_homogeneously():
    from state.workbench.lesson import goal_target

    division = step("homogeneous-coordinates", 5)
    assert division.exercise.goal.points == ((3.0, 2.0),)
    assert division.exercise.goal.homogeneous == ((6.0, 4.0, 2.0),)
    assert goal_target(division) is None
    assert check_step(division, "T(2, 1)").solved
