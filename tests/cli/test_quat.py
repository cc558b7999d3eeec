"""`quat`: the text and JSON output, both languages, bad input (one line, exit 2), app.py itself."""

from __future__ import annotations

import argparse
import json
import math
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from cli import quat
from cli.quat import main
from state import i18n
from state.quat_expr import evaluate

ROOT = Path(__file__).resolve().parents[2]


@pytest.fixture(autouse=True)
def _english_system(monkeypatch):
    # Without --lang the command speaks the system's language.
    for var in ("LC_ALL", "LC_MESSAGES", "LANG", "LANGUAGE"):
        monkeypatch.delenv(var, raising=False)
    monkeypatch.setenv("LANG", "en_US.UTF-8")


def run(capsys, *argv):
    code = main(list(argv))
    out, err = capsys.readouterr()
    return code, out, err


def run_json(capsys, *argv):
    code, out, err = run(capsys, *argv, "--format", "json")
    assert code == 0 and err == "", err
    return json.loads(out)


def bad(capsys, *argv, code=2):
    got, out, err = run(capsys, *argv)
    assert got == code, (out, err)
    assert out == ""
    lines = err.splitlines()
    assert len(lines) == 1, err
    assert lines[0].startswith("transformlab quat: ")
    assert "Traceback" not in err
    return lines[0].removeprefix("transformlab quat: ")


# ---- text ---------------------------------------------------------------------------------------


def test_a_rotation_prints_quaternion_norm_axis_angle_and_matrix(capsys):
    code, out, err = run(capsys, "R(120, 1, 1, 1)")
    assert code == 0 and err == ""
    assert out.splitlines() == [
        "q = ½ + ½i + ½j + ½k",
        "(w, x, y, z) = (½, ½, ½, ½)",
        "|q| = 1: a unit quaternion, so a rotation",
        "axis = (√3/3, √3/3, √3/3)",  # exact forms, as everywhere
        "angle = 120° (2.094 rad)",
        "matrix (column vectors, v' = R·v):",
        "⎡ 0  0  1 ⎤",
        "⎢ 1  0  0 ⎥",
        "⎣ 0  1  0 ⎦",
    ]


def test_rotate_prints_the_vector(capsys):
    code, out, _ = run(capsys, "rotate(R(120, 1, 1, 1), V(1, 2, 3))")
    assert code == 0
    assert out.splitlines() == ["v = (3, 1, 2)", "as a quaternion: 0 + 3i + 1j + 2k", "|v| = 3.742"]


def test_a_number_prints_the_number(capsys):
    assert run(capsys, "norm(Q(1, 1, 1, 1))") == (0, "2\n", "")
    assert run(capsys, "norm(Q(1, 2, 3, 4))", "--decimals", "5")[1] == "5.47723\n"


def test_a_non_unit_quaternion_says_it_is_no_rotation(capsys):
    code, out, _ = run(capsys, "Q(1, 1, 1, 1) * conj(Q(1, 1, 1, 1))")
    assert code == 0
    assert out.splitlines() == [
        "q = 4 + 0i + 0j + 0k",
        "(w, x, y, z) = (4, 0, 0, 0)",
        "|q| = 4: not a unit quaternion, so no rotation by itself (normalize it for one)",
    ]
    out = run(capsys, "inv(Q(1, 1, 1, 1))")[1]
    assert out.startswith("q = ¼ - ¼i - ¼j - ¼k\n")


def test_identity_and_negative_w(capsys):
    out = run(capsys, "Q(1, 0, 0, 0)")[1]
    assert "axis = any (no rotation)" in out and "angle = 0° (0 rad)" in out
    out = run(capsys, "R(240, 0, 0, 1)")[1]
    assert "q = -½ + 0i + 0j + (√3/2)k" in out
    assert "axis = (0, 0, -1)" in out and "angle = 120°" in out
    assert out.endswith(
        "note: w < 0: −q is the same rotation; the axis and angle are those of −q\n"
    )


def test_notes_close_the_output(capsys):
    out = run(capsys, "slerp(Q(1, 0, 0, 0), R(90, 0, 0, 1), 1.5)")[1]
    assert out.splitlines()[-1] == "note: t = 1.5 > 1: slerp extrapolates on beyond r"
    out = run(capsys, "rotate(Q(1, 1, 1, 1), V(1, 2, 3))")[1]
    assert "v = (12, 4, 8)" in out
    assert "note: |q| = 2, not 1: q·v·q* rotates v and also scales it by |q|² = 4" in out


def test_czech(capsys):
    code, out, _ = run(capsys, "slerp(Q(1, 0, 0, 0), R(90, 0, 0, 1), 2)", "--lang", "cs")
    assert code == 0
    assert "|q| = 1: jednotkový kvaternion, tedy otočení" in out
    assert "osa = (0, 0, 1)" in out and "úhel = 180° (3.142 rad)" in out
    assert "matice (sloupcové vektory, v' = R·v):" in out
    assert out.splitlines()[-1] == "poznámka: t = 2 > 1: slerp extrapoluje dál za r"
    assert bad(capsys, "Q(1, 2", "--lang", "cs") == (
        "sloupec 7: očekávána ')', která uzavře Q( ze sloupce 1; nalezeno: konec textu"
    )
    assert i18n.language() == "en"  # the command restores the language it found


def test_the_system_language_is_the_default(capsys, monkeypatch):
    monkeypatch.setenv("LANG", "cs_CZ.UTF-8")
    assert "osa = (0, 0, 1)" in run(capsys, "R(90, 0, 0, 1)")[1]
    assert "axis = (0, 0, 1)" in run(capsys, "R(90, 0, 0, 1)", "--lang", "en")[1]


def test_decimals_and_angle_unit(capsys):
    out = run(capsys, "R(1, 0, 0, 1)", "--angle-unit", "rad", "--decimals", "6")[1]
    assert "angle = 57.295780° (1 rad)" in out
    assert "q = 0.877583 + 0i + 0j + 0.479426k" in out


# ---- json ---------------------------------------------------------------------------------------


KEYS = {
    "expression",
    "kind",
    "quaternion",
    "text",
    "norm",
    "unit",
    "axis",
    "angle_deg",
    "angle_rad",
    "matrix",
    "vector",
    "value",
    "notes",
}


def test_json_of_a_rotation(capsys):
    d = run_json(capsys, "R(120, 1, 1, 1)")
    assert set(d) == KEYS
    assert d["kind"] == "quaternion" and d["unit"] is True
    assert d["quaternion"] == [0.5, 0.5, 0.5, 0.5]
    assert d["text"] == "0.5 + 0.5i + 0.5j + 0.5k"
    assert d["norm"] == 1.0
    np.testing.assert_allclose(d["axis"], np.ones(3) / math.sqrt(3), rtol=1e-15)
    assert d["angle_deg"] == pytest.approx(120, abs=1e-12)
    assert d["angle_rad"] == pytest.approx(2 * math.pi / 3, abs=1e-12)
    assert d["matrix"] == [[0, 0, 1], [1, 0, 0], [0, 1, 0]]
    assert d["vector"] is None and d["value"] is None and d["notes"] == []


def test_json_of_a_vector_and_a_number(capsys):
    d = run_json(capsys, "rotate(R(120, 1, 1, 1), V(1, 2, 3))")
    assert d["kind"] == "vector" and d["vector"] == [3, 1, 2]
    assert d["quaternion"] == [0, 3, 1, 2] and d["text"] == "0 + 3i + 1j + 2k"
    assert d["unit"] is False and d["axis"] is None and d["matrix"] is None
    assert d["norm"] == pytest.approx(math.sqrt(14))
    d = run_json(capsys, "norm(Q(1, 1, 1, 1))")
    assert d["kind"] == "scalar" and d["value"] == 2 and d["quaternion"] is None
    assert d["text"] is None and d["norm"] == 2


def test_json_decimals_notes_and_language(capsys):
    d = run_json(capsys, "slerp(Q(1, 0, 0, 0), R(90, 0, 0, 1), 1.5)", "--decimals", "3")
    assert d["quaternion"] == [0.383, 0, 0, 0.924]
    assert d["notes"] == ["t = 1.5 > 1: slerp extrapolates on beyond r"]
    d = run_json(capsys, "slerp(Q(1, 0, 0, 0), R(90, 0, 0, 1), 1.5)", "--lang", "cs")
    assert d["notes"] == ["t = 1.5 > 1: slerp extrapoluje dál za r"]


def test_json_text_reads_back(capsys):
    for expr in ("R(37, 1, -2, 0.5)", "inv(Q(1, 2, 3, 4))", "slerp(i, R(10, 0, 1, 0), 0.3)"):
        d = run_json(capsys, expr)
        np.testing.assert_array_equal(evaluate(d["text"]).value, evaluate(expr).value)


def test_json_keeps_tiny_and_huge_values_and_snaps_only_noise(capsys):
    # QA: _clean snapped anything within 1e-12 of a half, so inv(Q(1e300, 0, 0, 0)) and
    # 1e-20·q came out as the zero quaternion with norm 0, and Q(2e-12, 1e-12, 0, 0) lost
    # its x while its norm kept it.
    d = run_json(capsys, "inv(Q(1e300, 0, 0, 0))")
    assert d["quaternion"] == [1e-300, 0, 0, 0] and d["norm"] == 1e-300
    d = run_json(capsys, "1e-20 * Q(1, 2, 3, 4)")
    np.testing.assert_allclose(d["quaternion"], [1e-20, 2e-20, 3e-20, 4e-20], rtol=1e-15)
    assert d["norm"] == pytest.approx(math.sqrt(30) * 1e-20, rel=1e-15)
    d = run_json(capsys, "Q(2e-12, 1e-12, 0, 0)")
    assert d["quaternion"] == [2e-12, 1e-12, 0, 0]
    assert d["norm"] == pytest.approx(math.sqrt(5) * 1e-12, rel=1e-15)
    # Noise beside numbers of size 1 still goes: sin 30° is ½, cos 90° is 0.
    d = run_json(capsys, "R(60, 0, 0, 1)")
    assert d["quaternion"][3] == 0.5
    d = run_json(capsys, "rotate(R(90, 0, 0, 1), V(1, 0, 0))")
    assert d["vector"] == [0, 1, 0]


def test_text_shows_tiny_values_instead_of_zeros(capsys):
    code, out, _ = run(capsys, "1e-20 * Q(1, 2, 3, 4)")
    assert code == 0
    assert "q = 1.000e-20 + 2.000e-20i + 3.000e-20j + 4.000e-20k" in out
    assert "|q| = 5.477e-20" in out
    code, out, _ = run(capsys, "inv(Q(1e300, 0, 0, 0))")
    assert "|q| = 1.000e-300" in out and "|q| = 0" not in out


def test_a_result_that_underflows_is_refused(capsys):
    assert bad(capsys, "1e-200 * Q(1e-200, 0, 0, 0)").startswith(
        "column 8: the value at '*' is too small to compute with (it underflows to 0)"
    )


# ---- bad input ----------------------------------------------------------------------------------


@pytest.mark.parametrize(
    "argv, message",
    [
        (["Q(1, 2"], "column 7: expected ')' to close Q( at column 1, found the end of the text"),
        (["rotate(V(1, 0, 0), V(1, 2, 3))"], "column 8: rotate needs a rotation for q, got the"),
        (["R(90, 0, 0, 0)"], "column 7: the rotation axis of R is the zero vector"),
        (["inv(0 * i)"], "column 1: the zero quaternion has no inverse"),
        (["conjj(i)"], "column 1: unknown name 'conjj'; did you mean conj?"),
        (["i", "--decimals", "20"], "--decimals must be from 0 to 15, not 20"),
        (["i", "--format", "xml"], "argument --format: invalid choice: 'xml'"),
        ([], "the following arguments are required: expression (an expression that starts"),
    ],
)
def test_bad_input_is_one_line(capsys, argv, message):
    assert bad(capsys, *argv).startswith(message)


def test_unexpected_errors_are_one_line_exit_1(capsys, monkeypatch):
    def broken(*a, **k):
        raise RuntimeError("boom")

    monkeypatch.setattr(quat, "evaluate", broken)
    line = bad(capsys, "i", code=1)
    assert line == "internal error (RuntimeError: boom); please report it"


def test_help_exits_0(capsys):
    assert main(["--help"]) == 0
    assert "slerp(q, r, t)" in capsys.readouterr().out


def test_add_parser_and_run_as_the_app_uses_them(capsys):
    parser = argparse.ArgumentParser(prog="transformlab")
    quat.add_parser(parser.add_subparsers(dest="command"))
    args = parser.parse_args(["quat", "i * j"])
    assert args.func(args) == 0
    assert capsys.readouterr().out.startswith("q = 0 + 0i + 0j + 1k\n")
    assert main(["quat", "norm(i)"]) == 0  # main accepts the sub-command's name
    assert capsys.readouterr().out == "1\n"


# ---- app.py -------------------------------------------------------------------------------------


def _app(*argv, env_lang="en_US.UTF-8"):
    env = {"PATH": "/usr/bin:/bin", "LANG": env_lang, "PYTHONDONTWRITEBYTECODE": "1"}
    return subprocess.run(
        [sys.executable, str(ROOT / "app.py"), *argv],
        cwd=ROOT,
        env=env,
        capture_output=True,
        text=True,
        timeout=60,
    )


def test_app_quat_lecture_example():
    proc = _app("quat", "rotate(R(120, 1, 1, 1), V(1, 2, 3))")
    assert proc.returncode == 0, proc.stderr
    assert proc.stdout.splitlines()[0] == "v = (3, 1, 2)"
    assert proc.stderr == ""


def test_app_quat_bad_input_is_one_line_exit_2_in_the_system_language():
    proc = _app("quat", "slerp(i, j)", env_lang="cs_CZ.UTF-8")
    assert proc.returncode == 2 and proc.stdout == ""
    assert proc.stderr == (
        "transformlab quat: sloupec 1: slerp potřebuje 3 argumenty (q, r, t), zadáno: 2\n"
    )


def test_app_quat_lang_before_the_command_and_a_leading_minus():
    proc = _app("--lang", "cs", "quat", "R(90, 0, 0, 1)")
    assert proc.returncode == 0, proc.stderr
    assert "osa = (0, 0, 1)" in proc.stdout
    proc = _app("quat", "--", "-i * j")
    assert proc.returncode == 0, proc.stderr
    assert proc.stdout.startswith("q = 0 + 0i + 0j - 1k\n")


def test_app_version_is_read_only_when_asked():
    # Reading the package metadata costs ~40 ms of every start; only --version pays it.
    proc = _app("--version")
    assert proc.returncode == 0 and proc.stdout.startswith("TransformLab ") and proc.stderr == ""
    probe = (
        "import sys; sys.argv = ['app.py', 'quat', 'i']; import app; app.main(); "
        "print('importlib.metadata' in sys.modules)"
    )
    out = subprocess.run(
        [sys.executable, "-c", probe], cwd=ROOT, capture_output=True, text=True, timeout=60
    )
    assert out.stdout.splitlines()[-1] == "False", out.stderr
