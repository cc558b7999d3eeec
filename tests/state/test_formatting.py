"""Numbers and matrices as text: exact forms, -0, LaTeX, NumPy code and GLM's column order."""

from __future__ import annotations

import math
import re

import numpy as np
import pytest
from pyglm import glm

from state.formatting import format_matrix, format_number, format_vector
from state.notation import parse_stack

S2, S3 = math.sqrt(2) / 2, math.sqrt(3) / 2


@pytest.mark.parametrize(
    "x,text",
    [
        (0.0, "0"),
        (-0.0, "0"),
        (1e-13, "0"),
        (-1e-17, "0"),
        (1.0, "1"),
        (-1.0, "-1"),
        (0.5, "½"),
        (-0.5, "-½"),
        (S2, "√2/2"),
        (-S2, "-√2/2"),
        (S3, "√3/2"),
        (-S3, "-√3/2"),
        (math.cos(math.pi / 4), "√2/2"),
        (math.sin(math.pi / 3), "√3/2"),
        (math.cos(math.pi / 2), "0"),
        (3.0, "3"),
        (-7.0000000000001, "-7"),
        (123456.0, "123456"),
        (0.5 + 1e-13, "½"),
        (0.5 + 1e-9, "0.500"),
        # One rule for every exact form: where √2/2 is exact, so are √2, -¼, 3√2/2 ...
        (math.sqrt(2), "√2"),
        (-0.25, "-¼"),
        (0.75, "¾"),
        (1 / 3, "⅓"),
        (-2 / 3, "-⅔"),
        (4 / 3, "4/3"),
        (3 * S2, "3√2/2"),
        (2 * math.sqrt(2), "2√2"),
        (math.sqrt(3), "√3"),
        (math.sqrt(3) / 3, "√3/3"),  # tan 30°
        (math.sqrt(2) * math.sqrt(3) / 2 * math.sqrt(2), "√3"),  # a product's rounding
        (1.5, "1.5"),  # a short decimal is exact as it is, without zeros that say "rounded"
        (-2.25, "-2.25"),
        (1.2, "1.2"),
        (0.1 + 0.2, "0.3"),
        (2 / 7, "0.286"),  # no form: rounded, and its three decimals say so
        (-0.0004, "0.000"),  # never "-0.000"
    ],
)
def test_format_number_exact(x, text):
    assert format_number(x) == text


@pytest.mark.parametrize(
    "x,decimals,text",
    [
        (1.0, 3, "1.000"),
        (0.5, 2, "0.50"),
        (S2, 4, "0.7071"),
        (-0.0001, 3, "0.000"),
        (-0.4, 0, "0"),
        (1.6, 0, "2"),
        (0.1, None, "0.1"),
        (-0.0, None, "0"),
        (2.0, None, "2"),
    ],
)
def test_format_number_inexact(x, decimals, text):
    assert format_number(x, decimals, exact=False) == text


def test_format_number_bad_decimals():
    with pytest.raises(ValueError):
        format_number(1.0, decimals=-1)


def test_format_vector():
    assert format_vector([3.0, 1.0000000000001]) == "(3, 1)"
    assert format_vector(np.array([-0.5, 1, 0])) == "(-½, 1, 0)"
    assert format_vector([1.25, 0], decimals=1, exact=False) == "(1.2, 0.0)"
    assert format_vector([1.25, 0], decimals=1) == "(1.25, 0)"  # exact: as it is


def r45():
    return parse_stack("R(45deg)").matrix


def test_text_is_aligned_in_brackets():
    text = format_matrix(parse_stack("T(3, 2) R(90) T(-3, -2)").matrix, exact=True)
    assert text == "⎡ 0  -1   5 ⎤\n⎢ 1   0  -1 ⎥\n⎣ 0   0   1 ⎦"
    lines = format_matrix(np.array([[1.5, -10], [0, 2]])).splitlines()
    assert lines == ["⎡ 1.500  -10.000 ⎤", "⎣ 0.000    2.000 ⎦"]
    assert len({len(line) for line in lines}) == 1
    assert format_matrix([[1, 2, 3]], exact=True) == "[ 1  2  3 ]"


def test_text_exact_forms_and_no_negative_zero():
    text = format_matrix(r45(), exact=True)
    assert "√2/2" in text and "-√2/2" in text
    tiny = np.array([[-1e-17, 1], [1, -0.00001]])
    assert "-0" not in format_matrix(tiny, exact=False)
    assert "-0" not in format_matrix(tiny, exact=True)


def test_latex_bmatrix():
    text = format_matrix(parse_stack("T(3, 2)").matrix, "latex", exact=True)
    assert text == "\\begin{bmatrix}\n1 & 0 & 3 \\\\\n0 & 1 & 2 \\\\\n0 & 0 & 1\n\\end{bmatrix}"
    exact = format_matrix(r45(), "latex", exact=True)
    assert r"\tfrac{\sqrt{2}}{2} & -\tfrac{\sqrt{2}}{2}" in exact
    rounded = format_matrix(np.array([[0.5, -0.25], [0, 1]]), "latex", decimals=2)
    assert "0.50 & -0.25" in rounded


def _eval_numpy(code: str) -> np.ndarray:
    # The code is ours (not user text); evaluating it is the point of the test.
    return eval(code, {"np": np})  # noqa: S307


@pytest.mark.parametrize(
    "stack",
    ["T(3, 2) R(90) T(-3, -2)", "R(45)", "R(30) S(2, 0.5)", "Rx(30) T(1, 2, 3)", "Sh(1.5, 0)"],
)
def test_numpy_code_evaluates_to_the_matrix(stack):
    m = parse_stack(stack).matrix
    assert np.array_equal(_eval_numpy(format_matrix(m, "numpy", decimals=None)), m)
    assert np.allclose(_eval_numpy(format_matrix(m, "numpy", exact=True)), m, atol=5e-4)
    assert np.allclose(_eval_numpy(format_matrix(m, "numpy", decimals=6)), m, atol=5e-7)
    exact = _eval_numpy(format_matrix(m, "numpy", decimals=2, exact=True))
    if stack in ("R(45)", "T(3, 2) R(90) T(-3, -2)"):
        assert np.allclose(exact, m, atol=1e-15, rtol=0)  # np.sqrt(2) / 2, not 0.71


def test_numpy_code_shape():
    code = format_matrix(r45(), "numpy", exact=True)
    assert code.startswith("np.array([\n") and code.endswith("\n])")
    assert "np.sqrt(2) / 2" in code and "-np.sqrt(2) / 2" in code


def _glm_args(code: str) -> list[float]:
    code = re.sub(r"//[^\n]*", "", code)
    body = code[code.index("(") + 1 : code.rindex(")")]
    return [float(x) for x in body.replace("\n", " ").split(",")]


@pytest.mark.parametrize("stack", ["T(3, 2)", "R(30) T(3, 2)", "T(1, 2, 3) Rx(30)", "Sh(1.5, 0)"])
def test_glm_is_column_major(stack):
    m = parse_stack(stack).matrix
    code = format_matrix(m, "glm", decimals=None)
    n = m.shape[0]
    assert f"glm::dmat{n}(" in code
    assert "column" in code.splitlines()[0].lower() and "COLUMNS" in code
    values = _glm_args(code)
    # PyGLM, like C++ GLM, takes the constructor's numbers column after column.
    g = (glm.dmat3 if n == 3 else glm.dmat4)(*values)
    for col in range(n):
        for row in range(n):
            assert g[col][row] == m[row, col]


def test_glm_translation_is_the_last_column_line():
    code = format_matrix(parse_stack("T(3, 2)").matrix, "glm")
    lines = code.splitlines()
    assert "glm::mat3(" in lines[2]
    assert lines[-1] == "    3.0, 2.0, 1.0)  // column 2"
    assert lines[-3] == "    1.0, 0.0, 0.0,  // column 0"
    assert "glm::mat4(" in format_matrix(np.eye(4), "glm")


def test_unknown_format_and_bad_matrix():
    with pytest.raises(ValueError, match="unknown matrix format"):
        format_matrix(np.eye(3), "rtf")
    with pytest.raises(ValueError):
        format_matrix(np.zeros(3))
    with pytest.raises(ValueError):
        format_matrix(np.eye(5), "glm")


def test_exact_forms_in_latex_and_numpy():
    m = np.array([[math.sqrt(2), -0.25, 4 / 3], [3 * S2, 1.5, math.sqrt(3) / 3], [0, 0, 1]])
    latex = format_matrix(m, "latex", exact=True)
    for part in (r"\sqrt{2}", r"-\tfrac{1}{4}", r"\tfrac{4}{3}", r"\tfrac{3\sqrt{2}}{2}", "1.5"):
        assert part in latex, part
    code = format_matrix(m, "numpy", exact=True)
    assert "np.sqrt(2)" in code and "3 * np.sqrt(2) / 2" in code and "4 / 3" in code
    np.testing.assert_allclose(_eval_numpy(code), m, atol=1e-15, rtol=0)
