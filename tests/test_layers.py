"""transforms/ and state/ must import on a machine without Qt, pyqtgraph or OpenGL.

Each check runs in a fresh interpreter whose import system refuses those packages, so a stray
``import pyqtgraph`` anywhere in the lower layers (even one imported indirectly) fails here.
"""

from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]

BLOCKED = ("PySide6", "shiboken6", "pyqtgraph", "OpenGL")

_SCRIPT = r"""
import importlib, importlib.abc, json, pkgutil, sys, traceback

BLOCKED = set(json.loads(sys.argv[1]))
PACKAGES = json.loads(sys.argv[2])
EXTRA = json.loads(sys.argv[3])

class Refuse(importlib.abc.MetaPathFinder):
    def find_spec(self, name, path=None, target=None):
        if name.split(".")[0] in BLOCKED:
            raise ImportError(f"{name} is not available (the layer test blocks it)")
        return None

sys.meta_path.insert(0, Refuse())
sys.path.insert(0, sys.argv[4])

imported, failures = [], {}
def load(name):
    try:
        importlib.import_module(name)
        imported.append(name)
    except BaseException:
        failures[name] = traceback.format_exc(limit=-3)

for pkg_name in PACKAGES:
    load(pkg_name)
    if pkg_name in failures:
        continue
    pkg = sys.modules[pkg_name]
    for info in pkgutil.walk_packages(pkg.__path__, pkg_name + "."):
        load(info.name)
for name in EXTRA:
    load(name)

leaked = sorted(m for m in sys.modules if m.split(".")[0] in BLOCKED)
print(json.dumps({"imported": imported, "failures": failures, "leaked": leaked}))
"""


def _run(packages, extra=()) -> dict:
    proc = subprocess.run(
        [
            sys.executable,
            "-c",
            _SCRIPT,
            json.dumps(BLOCKED),
            json.dumps(list(packages)),
            json.dumps(list(extra)),
            str(ROOT),
        ],
        cwd=ROOT,
        capture_output=True,
        text=True,
        timeout=120,
    )
    assert proc.returncode == 0, proc.stderr
    return json.loads(proc.stdout.strip().splitlines()[-1])


def test_the_blocker_really_blocks():
    result = _run([], extra=["PySide6.QtCore", "pyqtgraph", "OpenGL.GL"])
    assert set(result["failures"]) == {"PySide6.QtCore", "pyqtgraph", "OpenGL.GL"}
    assert all("not available" in tb for tb in result["failures"].values())


def test_transforms_and_state_import_without_qt():
    result = _run(["transforms", "state"], extra=["cli.compose", "cli.quat", "cli.grade"])
    problems = "\n".join(f"{name}:\n{tb}" for name, tb in result["failures"].items())
    assert not result["failures"], problems
    assert not result["leaked"]
    # Not vacuous: the modules everything else stands on were really imported.
    for name in (
        "transforms.matrices2d",
        "transforms.quaternion",
        "state.notation",
        "state.quat_expr",
        "cli.compose",
        "cli.quat",
        "cli.grade",
    ):
        assert name in result["imported"]


_BLOCKER = r"""
import importlib.abc, json, sys

BLOCKED = set(json.loads(sys.argv[1]))

class Refuse(importlib.abc.MetaPathFinder):
    def find_spec(self, name, path=None, target=None):
        if name.split(".")[0] in BLOCKED:
            raise ImportError(f"{name} is not available (the layer test blocks it)")
        return None

sys.meta_path.insert(0, Refuse())
sys.path.insert(0, sys.argv[2])
"""

_RUN_QUAT = (
    _BLOCKER
    + r"""
sys.argv = ["app.py", "quat", "rotate(R(120, 1, 1, 1), V(1, 2, 3))", "--lang", "en"]
import app
code = app.main()
leaked = sorted(m for m in sys.modules if m.split(".")[0] in BLOCKED)
print(json.dumps({"code": code, "leaked": leaked}))
"""
)

_GRADE = (
    _BLOCKER
    + r"""
from cli import grade
from state import files
from state.lessons import find_lessons

step = find_lessons(["composing-transformations"])[0].step(5)
kind = step.kind
for name, stack in (("alice", "T(3, 2) R(90deg) T(-3, -2)"), ("bob", "T(-3, -2) R(90deg) T(3, 2)")):
    document = kind.new_document()
    kind.apply_state(document, step.state)
    kind.apply_work(document, kind.work_from_text(stack, step), "Edit")
    files.save_document(f"{sys.argv[3]}/{name}.tlab", step.lab, document)
code = grade.main(
    ["composing-transformations", "--step", "5", f"{sys.argv[3]}/alice.tlab",
     f"{sys.argv[3]}/bob.tlab", "--answer", "R(pi/2, 3, 2)", "--format", "json"]
)
leaked = sorted(m for m in sys.modules if m.split(".")[0] in BLOCKED)
print(json.dumps({"code": code, "leaked": leaked}))
"""
)


def test_the_quat_command_runs_without_qt():
    # The whole command, through app.py, on a machine without Qt: nothing on its path needs it.
    proc = subprocess.run(
        [sys.executable, "-c", _RUN_QUAT, json.dumps(BLOCKED), str(ROOT)],
        cwd=ROOT,
        capture_output=True,
        text=True,
        timeout=120,
    )
    assert proc.returncode == 0, proc.stderr
    lines = proc.stdout.strip().splitlines()
    assert lines[0] == "v = (3, 1, 2)"
    assert json.loads(lines[-1]) == {"code": 0, "leaked": []}


def test_grade_checks_files_without_qt(tmp_path):
    # Not only importable: grading (lesson kinds, file migration, the checker) runs with Qt,
    # pyqtgraph and OpenGL refused, as it will on a teacher's server.
    proc = subprocess.run(
        [sys.executable, "-c", _GRADE, json.dumps(BLOCKED), str(ROOT), str(tmp_path)],
        cwd=ROOT,
        capture_output=True,
        text=True,
        timeout=120,
    )
    assert proc.returncode == 0, proc.stderr
    *graded, last = proc.stdout.strip().splitlines()
    result = json.loads(last)
    assert result == {"code": 1, "leaked": []}
    rows = json.loads("\n".join(graded))
    assert [(r["passed"], r["key"]) for r in rows] == [
        (True, "solved"),
        (False, "wrong_order"),
        (False, "forbidden_kind"),
    ]


def test_the_import_contracts_hold():
    """pyproject.toml's [tool.importlinter] contracts (layers, labs, the entry point)."""
    import shutil

    exe = shutil.which("lint-imports") or str(Path(sys.executable).parent / "lint-imports")
    proc = subprocess.run(
        [exe, "--no-cache"], cwd=ROOT, capture_output=True, text=True, timeout=300
    )
    assert proc.returncode == 0, proc.stdout[-4000:] + proc.stderr[-2000:]
    assert "0 broken" in proc.stdout
