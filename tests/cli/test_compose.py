"""`compose`: good input, bad input (one line, exit 2), every option, JSON, and app.py itself."""

from __future__ import annotations

import argparse
import json
import math
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from cli import compose
from cli.compose import main

ROOT = Path(__file__).resolve().parents[2]


def run(capsys, *argv):
    code = main(list(argv))
    out, err = capsys.readouterr()
    return code, out, err


def run_json(capsys, *argv):
    code, out, err = run(capsys, *argv, "--format", "json")
    assert code == 0, err
    assert err == ""
    return json.loads(out)


def bad(capsys, *argv, code=2):
    got, out, err = run(capsys, *argv)
    assert got == code, (out, err)
    assert out == ""
    lines = err.splitlines()
    assert len(lines) == 1, err
    assert lines[0].startswith("transformlab compose: ")
    assert "Traceback" not in err
    return lines[0].removeprefix("transformlab compose: ")


# ---- the lecture's worked examples ------------------------------------------------------------


def test_rotation_about_a_point(capsys):
    code, out, err = run(capsys, "T(3,2) R(90deg) T(-3,-2)", "--points", "(2,2) (4,2) (2,3)")
    assert code == 0 and err == ""
    assert "A' = (3, 1)" in out and "B' = (3, 3)" in out and "C' = (2, 1)" in out
    assert "A = (2, 2)" in out
    assert "⎡ 0  -1   5 ⎤" in out
    assert out.splitlines()[0] == "M = T(3, 2) · R(90°) · T(-3, -2)"


def test_shear(capsys):
    code, out, _ = run(capsys, "Sh(1.5,0)", "--points", "(0,0) (2,0) (0,2)")
    assert code == 0
    assert "A' = (0, 0)" in out and "B' = (2, 0)" in out and "C' = (3, 2)" in out


def test_vectors_and_normals_of_the_lecture(capsys):
    code, out, _ = run(capsys, "S(2,1,1)", "--vectors", "(1,1,0)", "--normals", "(-1,1,0)")
    assert code == 0
    assert "v' = (2, 1, 0)" in out
    assert "n' = (-½, 1, 0)" in out
    data = run_json(capsys, "S(2,1,1)", "--vectors", "(1,1,0)", "--normals", "(-1,1,0)")
    v, n = np.array(data["vectors"][0]), np.array(data["normals"][0])
    assert np.allclose(v, [2, 1, 0]) and np.allclose(n, [-0.5, 1, 0])
    assert v @ n == 0


def test_vectors_ignore_translation(capsys):
    data = run_json(capsys, "T(5, 5) R(90)", "--vectors", "(1,0)", "--points", "(1,0)")
    assert np.allclose(data["vectors"], [[0, 1]])
    assert np.allclose(data["points"], [[5, 6]])


# ---- options ---------------------------------------------------------------------------------


def test_json_is_one_object_with_everything_asked(capsys):
    data = run_json(
        capsys,
        "T(1,2,3) Rz(30) Ry(20) Rx(10)",
        "--points",
        "(1,0,0) (0,1,0)",
        "--vectors",
        "(1,0,0)",
        "--normals",
        "(0,0,1)",
        "--steps",
        "--euler",
        "ZYX",
        "--quat",
        "--analyze",
    )
    assert set(data) >= {
        "matrix", "points", "vectors", "normals", "steps", "euler", "quaternion", "analysis",
    }  # fmt: skip
    assert len(data["matrix"]) == 4 and all(len(r) == 4 for r in data["matrix"])
    assert data["matrix"][3] == [0, 0, 0, 1]
    assert len(data["points"]) == 2 and len(data["points"][0]) == 3
    assert data["euler"]["seq"] == "ZYX" and data["euler"]["locked"] is False
    assert np.allclose(data["euler"]["angles_deg"], [30, 20, 10])
    assert len(data["quaternion"]) == 4
    assert [s["block"] for s in data["steps"]] == [
        "Rx(10deg)",
        "Ry(20deg)",
        "Rz(30deg)",
        "T(1, 2, 3)",
    ]
    assert np.allclose(data["steps"][-1]["matrix"], data["matrix"])
    a = data["analysis"]
    assert a["det"] == pytest.approx(1)
    assert a["classification"]["metric"] == "rigid" and a["inverse_reason"] is None
    assert np.allclose(np.array(a["inverse"]) @ np.array(data["matrix"]), np.eye(4))


def test_json_without_options_has_the_matrix_only(capsys):
    data = run_json(capsys, "R(90)")
    assert data["matrix"] == [[0, -1, 0], [1, 0, 0], [0, 0, 1]]  # no 6e-17 noise
    assert "points" not in data and "euler" not in data
    assert data["dim"] == 2 and data["stack"] == "R(90deg)"


def test_json_decimals(capsys):
    data = run_json(capsys, "R(10)", "--decimals", "2")
    assert data["matrix"][0][0] == 0.98
    full = run_json(capsys, "R(10)")
    assert full["matrix"][0][0] == math.cos(math.radians(10))


def test_steps_in_application_order(capsys):
    code, out, _ = run(capsys, "T(3,2) ~S(5,5) R(90deg) T(-3,-2)", "--steps")
    assert code == 0
    lines = [line for line in out.splitlines() if line.strip()[:2] in ("1.", "2.", "3.", "4.")]
    assert lines[0].strip() == "1. add T(-3, -2): M1 = T(-3, -2)"
    assert lines[1].strip() == "2. add R(90°): M2 = R(90°) · T(-3, -2)"
    assert lines[2].strip().startswith("3. ~S(5, 5) is disabled: M3 = M2")
    assert lines[3].strip() == "4. add T(3, 2): M4 = T(3, 2) · R(90°) · T(-3, -2)"
    data = run_json(capsys, "T(3,2) ~S(5,5) R(90deg) T(-3,-2)", "--steps")
    assert [s["enabled"] for s in data["steps"]] == [True, True, False, True]
    assert data["steps"][1]["matrix"] == data["steps"][2]["matrix"]


def test_euler_and_gimbal_lock(capsys):
    code, out, _ = run(capsys, "Rz(30) Ry(20) Rx(10)", "--euler", "ZYX")
    assert code == 0
    assert "Euler angles ZYX (intrinsic, rotating axes): 30° (0.524 rad), 20°" in out
    assert "LOCKED" not in out
    code, out, _ = run(capsys, "Ry(90)", "--euler", "ZYX")
    assert "LOCKED (gimbal lock)" in out
    data = run_json(capsys, "Ry(90)", "--euler", "ZYX")
    assert data["euler"]["locked"] is True
    data = run_json(capsys, "Rx(10) Ry(20) Rz(30)", "--euler", "zyx")
    assert np.allclose(data["euler"]["angles_deg"], [30, 20, 10])


def test_euler_of_a_matrix_that_also_scales(capsys):
    code, out, _ = run(capsys, "S(2,1,1) Rz(30)", "--euler", "ZYX")
    assert code == 0
    assert "polar decomposition" in out
    data = run_json(capsys, "S(2,1,1) Rz(30)", "--euler", "ZYX")
    assert np.allclose(data["euler"]["angles_deg"], [30, 0, 0])
    assert any("polar" in note for note in data["notes"])


def test_quaternion(capsys):
    data = run_json(capsys, "Rz(90)", "--quat")
    h = math.sqrt(2) / 2
    assert np.allclose(data["quaternion"], [h, 0, 0, h])
    code, out, _ = run(capsys, "Rz(90)", "--quat")
    assert "(w, x, y, z) = (√2/2, 0, 0, √2/2)" in out
    assert "q = √2/2 + 0i + 0j + √2/2k" in out
    assert "angle 90°" in out
    data = run_json(capsys, "R(90)", "--quat")  # 2D: about z
    assert np.allclose(data["quaternion"], [h, 0, 0, h])
    mirrored = run_json(capsys, "R(40) S(1, -1)", "--quat")  # its rotation stays in the plane
    assert np.allclose(mirrored["quaternion"][1:3], [0, 0])
    assert "mirrors" in mirrored["notes"][0]


def test_analyze(capsys):
    code, out, _ = run(capsys, "T(3,2) R(90deg) T(-3,-2)", "--analyze")
    assert code == 0
    assert "det = 1" in out and "rigid" in out and "decomposition: M = T(" in out
    code, out, _ = run(capsys, "S(0, 1)", "--analyze")
    assert code == 0 and "no inverse:" in out
    data = run_json(capsys, "S(0, 1)", "--analyze")
    assert data["analysis"]["inverse"] is None and data["analysis"]["inverse_reason"]
    assert data["analysis"]["decomposition"] is None


@pytest.mark.parametrize(
    "fmt,marker",
    [("latex", "\\begin{bmatrix}"), ("numpy", "np.array(["), ("glm", "glm::mat3(")],
)
def test_formats(capsys, fmt, marker):
    code, out, _ = run(capsys, "R(45) T(1, 2)", "--format", fmt)
    assert code == 0 and marker in out


def test_numpy_format_evaluates(capsys):
    code, out, _ = run(capsys, "T(3,2) R(30deg)", "--format", "numpy", "--decimals", "12")
    body = out[out.index("np.array") :]
    m = eval(body, {"np": np})  # noqa: S307 - our own output
    expected = np.array(run_json(capsys, "T(3,2) R(30deg)")["matrix"])
    assert np.allclose(m, expected, atol=1e-12)


def test_decimals_and_angle_unit(capsys):
    code, out, _ = run(capsys, "R(10)", "--decimals", "5")
    assert "0.98481" in out
    data = run_json(capsys, "R(1)", "--angle-unit", "rad")
    assert data["matrix"][0][0] == pytest.approx(math.cos(1))
    assert data["stack"] == "R(1rad)"


def test_3d_flag(capsys):
    data = run_json(capsys, "", "--3d")
    assert data["matrix"] == np.eye(4).tolist()
    data = run_json(capsys, "T(1, 2, 3)", "--3d")
    assert data["dim"] == 3
    message = bad(capsys, "T(1, 2)", "--3d")
    assert message == (
        "column 1: T with 2 numbers is a 2D block but the stack is 3D (the stack was declared 3D)"
    )


def test_points_forms(capsys):
    data = run_json(capsys, "T(1, 1)", "--points", "2,2; (sqrt(2)/2, 2*pi)  (−1,0)")
    assert np.allclose(data["points"], [[3, 3], [1 + math.sqrt(2) / 2, 1 + 2 * math.pi], [0, 1]])


# ---- bad input: one line, exit 2, never a traceback -----------------------------------------


@pytest.mark.parametrize(
    "argv,message",
    [
        (["T(3, 2"], "column 7: expected ')' after 2 arguments of T"),
        (["T(3,2) Rq(1)"], "column 8: unknown block 'Rq'; did you mean R?"),
        (["S(0,1)^-1"], "column 1: S(0, 1) has no inverse: a zero scale factor flattens the plane"),
        (["T(1/0, 1)"], "column 4: division by zero: the value would be infinite"),
        (
            ["T(1,2)", "--points", "(1,2) (3"],
            "--points, point 2: column 9: expected ')' to close the '(' at column 7",
        ),
        (
            ["T(1,2)", "--points", "(1,2) (1,2,3)"],
            "--points, point 2: column 7: expected 2 coordinates for a 2D stack, got 3",
        ),
        (
            ["T(1,2)", "--vectors", "(1, x)"],
            "--vectors, point 1: column 5: unknown name 'x'; numbers may use pi, π, sqrt, sin, "
            "cos, tan",
        ),
        (["T(1,2)", "--points", "(1,)"], "--points, point 1: column 4: empty coordinate"),
        (["T(1,2)", "--points", "  "], '--points: no points given; write them like "(2,2) (4,2)"'),
        (
            ["T(1,2)", "--euler", "ZYX"],
            "--euler needs a 3D stack (Euler angles describe rotations in space); add --3d or "
            "use 3D blocks",
        ),
        (["Rx(1)", "--euler", "ABC"], "--euler: unknown sequence 'ABC'; use one of XYZ, XZY"),
        (["S(0,1,1)", "--euler", "XYZ"], "the linear part is singular (det = 0): it flattens"),
        (["S(0,1)", "--normals", "(1,1)"], "--normals: no normal matrix: the linear part has no"),
        (["T(1,2)", "--decimals", "-1"], "--decimals must be from 0 to 15, not -1"),
        (["T(1,2)", "--format", "rtf"], "argument --format: invalid choice: 'rtf'"),
        (["T(1,2)", "--decimals", "x"], "argument --decimals: invalid int value: 'x'"),
        (["T(1,2)", "--bogus"], "unrecognized arguments: --bogus"),
        ([], "the following arguments are required: stack"),
        (["S(1e300, 1) T(1e300, 0)"], "the product overflows: some entries of the matrix are"),
    ],
)
def test_bad_input(capsys, argv, message):
    assert bad(capsys, *argv).startswith(message)


def test_unexpected_errors_are_one_line_exit_1(capsys, monkeypatch):
    def boom(_):
        raise RuntimeError("kaboom")

    monkeypatch.setattr(compose.analysis, "analyze", boom)
    message = bad(capsys, "T(1,2)", "--analyze", code=1)
    assert message.startswith("internal error (RuntimeError: kaboom)")


def test_help_exits_0(capsys):
    code, out, _ = run(capsys, "--help")
    assert code == 0 and "--points" in out and "rightmost block is applied first" in out


def test_add_parser_and_run_as_the_app_uses_them(capsys):
    parser = argparse.ArgumentParser(prog="transformlab")
    sub = parser.add_subparsers(dest="command")
    compose.add_parser(sub)
    args = parser.parse_args(["compose", "Sh(1.5,0)", "--points", "(0,2)", "--format", "json"])
    assert compose.run(args) == 0
    assert json.loads(capsys.readouterr().out)["points"] == [[3, 2]]
    with pytest.raises(SystemExit) as e:
        parser.parse_args(["compose", "T(1,2)", "--format", "rtf"])
    assert e.value.code == 2
    assert len(capsys.readouterr().err.splitlines()) == 1


def test_main_accepts_the_sub_command_name(capsys):
    code, out, _ = run(capsys, "compose", "T(1,2)")
    assert code == 0 and out.startswith("M = T(1, 2)")


# ---- through app.py, as a student runs it -------------------------------------------------


def app(*argv):
    return subprocess.run(
        [sys.executable, str(ROOT / "app.py"), "compose", *argv],
        cwd=ROOT,
        capture_output=True,
        text=True,
        encoding="utf-8",
        timeout=60,
        env={"PYTHONIOENCODING": "utf-8", "PATH": "/usr/bin:/bin"},
    )


def test_app_compose_worked_example():
    p = app("T(3,2) R(90deg) T(-3,-2)", "--points", "(2,2) (4,2) (2,3)")
    assert p.returncode == 0, p.stderr
    assert "A' = (3, 1)" in p.stdout and "B' = (3, 3)" in p.stdout and "C' = (2, 1)" in p.stdout
    p = app("Sh(1.5,0)", "--points", "(0,0) (2,0) (0,2)")
    assert p.returncode == 0, p.stderr
    assert "A' = (0, 0)" in p.stdout and "B' = (2, 0)" in p.stdout and "C' = (3, 2)" in p.stdout


def test_app_compose_bad_input_is_one_line_exit_2():
    p = app("T(3, 2")
    assert p.returncode == 2
    assert p.stdout == ""
    assert p.stderr == "transformlab compose: column 7: expected ')' after 2 arguments of T\n"


def test_rotation_part_of_a_uniform_mirror_is_the_same_under_rounding_noise():
    # Every direction stretches equally, so the SVD's choice of where to remove the mirror is
    # arbitrary; the printed rotation part must not be.
    from cli.compose import rotation_part

    base = np.diag([-2.0, 2.0, 2.0, 1.0])
    first, _ = rotation_part(base)
    rng = np.random.default_rng(3)
    for _ in range(30):
        noisy = base.copy()
        noisy[:3, :3] += rng.integers(-3, 4, size=(3, 3)) * np.spacing(3.0)
        got, _ = rotation_part(noisy)
        assert np.allclose(got, first, atol=1e-9)
    assert np.allclose(first[:3, :3].T @ first[:3, :3], np.eye(3))
    assert np.linalg.det(first[:3, :3]) == pytest.approx(1.0)


# ---- --expand: the shorthand blocks as the lecture's factors ------------------------------------


def test_expand_writes_the_seven_factors_and_the_same_matrix(capsys):
    from scipy.spatial.transform import Rotation

    code, out, err = run(capsys, "R(120deg, 1,1,1, 1,2,3)", "--expand", "--points", "(2,2,3)")
    assert code == 0, err
    assert (
        "T(-1, -2, -3)^-1 Rx(-45deg)^-1 Rz(-54.7356103172deg)^-1 Rx(120deg) "
        "Rz(-54.7356103172deg) Rx(-45deg) T(-1, -2, -3)"
    ) in out
    assert "cos α = v_y/√(v_y² + v_z²)" in out and "cos β = v_x/|v|" in out
    assert "A' = (1, 3, 3)" in out
    data = run_json(
        capsys, "E(ZYX, 30, 20, 10) Q(0.5, 0.5, 0.5, 0.5) R(90, 3, 2, 1)", "--3d", "--expand"
    )
    expanded = compose.parse_stack(data["expanded"], 3)
    assert [b.kind for b in expanded.blocks] == ["Rx", "Rz", "Rx", "Rz", "Rx"] * 2 + [
        "Rx",
        "Ry",
        "Rz",
    ]
    np.testing.assert_allclose(expanded.matrix, data["matrix"], atol=1e-9)
    r = (
        Rotation.from_euler("ZYX", [30, 20, 10], degrees=True)
        * Rotation.from_quat([0.5, 0.5, 0.5, 0.5])
        * Rotation.from_rotvec(np.radians(90) * np.array([3, 2, 1]) / np.sqrt(14))
    )
    np.testing.assert_allclose(np.array(data["matrix"])[:3, :3], r.as_matrix(), atol=1e-12)


def test_expand_in_2d_and_without_shorthand(capsys):
    assert run_json(capsys, "R(90deg, 3, 2) T(1, 1)", "--expand")["expanded"] == (
        "T(3, 2) R(90deg) T(-3, -2) T(1, 1)"
    )
    assert run_json(capsys, "T(1, 2, 3) S(2, 1, 1)", "--expand")["expanded"] == (
        "T(1, 2, 3) S(2, 1, 1)"
    )
    assert "expanded" not in run_json(capsys, "T(1, 2, 3)")


def test_expand_refuses_bad_input_in_one_line(capsys):
    assert "zero vector" in bad(capsys, "R(90deg, 0, 0, 0)", "--expand")
    assert "zero quaternion" in bad(capsys, "Q(0, 0, 0, 0)", "--expand")


def test_expand_keeps_the_marks_of_a_disabled_block(capsys):
    # A disabled block is kept but not multiplied: the printed products must say so, as the
    # notation does, or "M = T(1, 0, 0) · R(…)" reads as a product the matrix is not.
    code, out, err = run(capsys, "T(1,0,0) ~R(90deg, 0,1,0, 1,0,1)", "--expand")
    assert code == 0, err
    lines = out.splitlines()
    assert lines[0] == "M = T(1, 0, 0) · ~R(90°, 0, 1, 0, 1, 0, 1)"
    product = next(line for line in lines if line.startswith("  = "))
    assert product.count("~") == 7 and product.startswith("  = T(1, 0, 0) · ~T(")
    assert "(disabled)" in next(line for line in lines if "rotation by 90°" in line)
    code, out, err = run(capsys, "~R(90deg, 0,1,0)", "--expand", "--format", "latex")
    assert code == 0, err
    assert out.splitlines()[0].startswith(r"% M = {\sim}R(")
    assert out.count(r"{\sim}") == 1 + 5
