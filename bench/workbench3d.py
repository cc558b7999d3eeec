"""The 3D workbench's benchmark: its view against a bare GLViewWidget, mplot3d, and startup.

    python bench/workbench3d.py [-n 100]     # or as part of python bench/run.py

OpenGL needs the xcb platform, so the view's figures run in a child process on its own Xvfb
(as ``bench/gl.py``). Ratios are measured in one run, sample by sample in turn, so the load of
a busy machine falls on every side alike.

(a) wb3d_edit_vs_floor: the 3D workbench's canvas (``widgets.workbench.canvas3d``), letter F,
    a 10-block stack with every intermediate object shown, the ghost, the frames, grid and
    labelled axes, after a parameter edit of the block applied first: as ``bench/run.py``
    times the 2D canvas, the document takes the edit with its signal held back and the clock
    runs from the announcement of the change (the canvas moves its 10 intermediate items and
    the result, its frames, labels) until the view has painted; against a bare pyqtgraph
    ``GLViewWidget`` 800×600 with a grid and the same 11 meshes given the same 10 new
    transforms (the floor). Goal ≤ 1.3×.
(b) wb3d_edit_vs_mplot3d: the same edit against the same scene drawn by matplotlib's mplot3d
    embedded in Qt (one Poly3DCollection, set_verts + draw), what pytransform3d users get.
    Reported; goal ≤ 0.4×.
(c) wb3d_orbit_vs_floor: an arcball drag on the canvas' view, one mouse move of a few pixels
    until painted, against the floor's plain repaint. Goal ≤ 1.3×.
(d) wb3d_startup: ``python app.py`` with every lab registered until its window is painted,
    against ``bench/bare_window.py``; goal ≤ 1.3×. The 3D lab, OpenGL included, is built only
    when its tab is first shown: a child process checks that the started window has loaded
    neither ``pyqtgraph.opengl`` nor the 3D canvas.
"""

from __future__ import annotations

import argparse
import json
import os
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
SIZE = (800, 600)
_MARK = "WB3DBENCH "
if str(ROOT) not in sys.path:
    sys.path.insert(0, str(ROOT))


def figures(n: int = 100, startup_runs: int = 7, timeout: float = 900.0) -> list[dict]:
    """All four figures; rows as ``bench/gl.py`` gives them (name, text, ratio, goal, ok)."""
    rows = _gl_figures(n, timeout)
    rows += _startup(startup_runs)
    return rows


def _gl_figures(n: int, timeout: float) -> list[dict]:
    from bench.xvfb_child import run_child

    return run_child(
        __file__,
        "wb3d",
        _MARK,
        ["-n", str(n)],
        timeout=timeout,
        size=(1920, 1080),
        private_settings=True,
    )


def _emit(row: dict) -> None:
    print(_MARK + json.dumps(row), flush=True)


def _median_ms(samples) -> float:
    return statistics.median(samples) * 1000.0 if samples else float("nan")


def _ratio_row(name: str, ours: float, peer: float, goal: float) -> dict:
    r = ours / peer
    return {
        "name": name,
        "text": f"{ours:.2f} ms vs {peer:.2f} ms",
        "ratio": r,
        "goal": f"<= {goal:g}x",
        "ok": r <= goal,
    }


STACK = (
    "Rz(20deg) T(0.5, 0.1, 0) S(1.05, 1.05, 1.05) T(-0.3, 0.5, 0.2) Ry(-12deg) Rx(10deg) "
    "S(0.95, 1.05, 1) T(0.4, -0.2, 0.1) Rz(5deg) Rz(5deg)"
)


def _child(n: int) -> None:
    import math

    from PySide6.QtCore import QCoreApplication, QEvent, QPointF, Qt
    from PySide6.QtGui import QMouseEvent, QVector3D
    from PySide6.QtWidgets import QApplication

    QCoreApplication.setAttribute(Qt.ApplicationAttribute.AA_ShareOpenGLContexts)
    app = QApplication.instance() or QApplication(sys.argv[:1])

    import numpy as np
    import pyqtgraph.opengl as gl
    from OpenGL import GL

    from bench.gl import _matplotlib
    from state.workbench import Workbench
    from transforms import meshes
    from widgets.common import gl_view
    from widgets.common.gl_view import qmatrix
    from widgets.workbench.canvas3d import QtCanvas3D

    ok, reason = gl_view.opengl_available()
    if not ok:
        _emit({"name": "wb3d", "text": f"SKIPPED: no OpenGL ({reason})"})
        return

    def counting(view):
        original = view.paintGL

        def paint_gl():
            original()
            GL.glFinish()
            view.painted += 1

        view.painted = 0
        view.paintGL = paint_gl

    wb = Workbench(3)
    wb.set_shape_name("letter_f")
    wb.update_settings(show_intermediates=True)
    wb.set_stack_text(STACK)
    canvas = QtCanvas3D(wb)
    canvas.resize(SIZE[0], SIZE[1] + 80)
    canvas.move(0, 0)
    canvas.show()
    view = canvas.view
    counting(view)

    def settle(seconds=0.3):
        end = time.perf_counter() + seconds
        while time.perf_counter() < end:
            app.processEvents()

    settle(0.5)
    extra = view.height() - SIZE[1]
    if extra:
        canvas.resize(SIZE[0], canvas.height() - extra)
        settle(0.3)
    canvas.fit_view()
    settle(0.3)
    camera = canvas.camera

    # The floor: the same 11 meshes (10 intermediates and the result) in a bare GLViewWidget.
    f_mesh = meshes.letter_f()
    floor = gl.GLViewWidget()
    counting(floor)
    floor.resize(*SIZE)
    floor.setCameraPosition(
        pos=QVector3D(*camera.target), distance=camera.distance, elevation=35.26, azimuth=-45
    )
    floor.opts["fov"] = math.degrees(2 * math.atan(math.tan(camera.fov / 2) * SIZE[0] / SIZE[1]))
    grid = gl.GLGridItem()
    grid.setSize(10, 10, 1)
    floor.addItem(grid)
    md = gl.MeshData(
        vertexes=f_mesh.vertices.astype(np.float32), faces=f_mesh.faces.astype(np.uint32)
    )
    colors = [(0.9, 0.45, 0.1, 0.4)] * 10 + [(0.2, 0.45, 0.85, 1.0)]
    floor_items = []
    for c in colors:
        item = gl.GLMeshItem(meshdata=md, color=c, shader="shaded", smooth=False)
        floor.addItem(item)
        floor_items.append(item)
    floor.move(SIZE[0] + 20, 0)
    floor.show()

    angles = ("5deg", "6deg")

    def versions():
        out = []
        for a in angles:
            probe = Workbench(3)
            probe.set_stack_text(STACK)
            probe.set_block_param(0, 0, a)
            out.append(probe.prefix_matrices()[1:])
        return out

    floor_versions = versions()
    # The peer: the same 11 objects drawn by mplot3d (the 10 moving ones and the original),
    # measured in turn with the GL sides, its window apart from theirs.
    mpl, mpl_update = _matplotlib(f_mesh, colors, [list(v) for v in floor_versions])
    mpl.move(0, SIZE[1] + 120)
    mpl.show()

    def apply_floor(i):
        for item, m in zip(floor_items, floor_versions[i % 2]):
            item.setTransform(qmatrix(m))

    pending = {}

    def prepare_ours(i):
        # As bench/run.py times the 2D canvas: the document takes the edit with its signal
        # held back (the parse and checks are the same for every view), and the clock runs
        # from the announcement of the change until the view has painted.
        old = wb.stack
        with wb.stack_changed.blocked():
            wb.set_block_param(0, 0, angles[i % 2], merge_key="bench")
        pending["change"] = (old, wb.stack)

    def edit_ours(i):
        wb.stack_changed.emit(*pending.pop("change"))

    apply_floor(0)
    settle(0.5)
    shots = os.environ.get("WB3DBENCH_SHOTS")
    if shots:
        view.grabFramebuffer().save(os.path.join(shots, "bench3d-ours.png"))
        floor.grabFramebuffer().save(os.path.join(shots, "bench3d-floor.png"))
        mpl.grab().save(os.path.join(shots, "bench3d-mplot3d.png"))

    def wait_painted(target, before, timeout=5.0) -> bool:
        end = time.perf_counter() + timeout
        while target.painted <= before:
            if time.perf_counter() > end:
                return False
            app.processEvents()
        return True

    def mouse(target, kind, x, y, buttons):
        button = (
            Qt.MouseButton.LeftButton if kind != QEvent.Type.MouseMove else Qt.MouseButton.NoButton
        )
        ev = QMouseEvent(
            kind,
            QPointF(x, y),
            QPointF(target.mapToGlobal(QPointF(x, y))),
            button,
            buttons,
            Qt.KeyboardModifier.NoModifier,
        )
        QApplication.sendEvent(target, ev)

    held = Qt.MouseButton.LeftButton
    path = [(400 + 40 * math.cos(t), 300 + 40 * math.sin(t)) for t in np.linspace(0, 6.28, 37)]

    def orbit(i):
        x, y = path[i % len(path)]
        mouse(view, QEvent.Type.MouseMove, x, y, held)

    def nothing(i):
        return None

    sides = {
        "floor edit": (floor, nothing, apply_floor),
        "our edit": (view, prepare_ours, edit_ours),
        "floor repaint": (floor, nothing, lambda i: floor.update()),
        "our orbit": (view, nothing, orbit),
        "mplot3d edit": (mpl, nothing, mpl_update),
    }
    samples = {name: [] for name in sides}
    misses = dict.fromkeys(sides, 0)
    for i in range(n + 5):
        for name, (target, prepare, change) in sides.items():
            if name == "our orbit" and i == 0:
                mouse(view, QEvent.Type.MouseButtonPress, 400, 300, held)
            prepare(i)
            before = target.painted
            t0 = time.perf_counter()
            change(i)
            if not wait_painted(target, before):
                misses[name] += 1
            elif i >= 5:
                samples[name].append(time.perf_counter() - t0)
    mouse(view, QEvent.Type.MouseButtonRelease, 400, 300, Qt.MouseButton.NoButton)
    view.makeCurrent()
    renderer = GL.glGetString(GL.GL_RENDERER).decode(errors="replace")
    view.doneCurrent()
    sizes = f"ours {view.width()}×{view.height()}, floor {floor.width()}×{floor.height()}"
    mpl_size = f"{mpl.width()}×{mpl.height()}"
    floor.close()
    canvas.close()
    mpl.close()
    settle(0.1)

    a, b = _median_ms(samples["floor edit"]), _median_ms(samples["our edit"])
    p, c = _median_ms(samples["floor repaint"]), _median_ms(samples["our orbit"])
    d = _median_ms(samples["mplot3d edit"])
    _emit({"name": "wb3d_floor_edit", "text": f"{a:.2f} ms (bare GLViewWidget, 11 meshes)"})
    _emit(_ratio_row("wb3d_edit_vs_floor", b, a, 1.3))
    _emit(_ratio_row("wb3d_edit_vs_mplot3d", b, d, 0.4))
    _emit(_ratio_row("wb3d_orbit_vs_floor", c, p, 1.3))
    _emit(
        {
            "name": "",
            "text": f"    ({sizes}, mplot3d {mpl_size}; letter F, 10 blocks, every "
            f"intermediate; {renderer}; median of {n})",
        }
    )
    missed = {k: v for k, v in misses.items() if v}
    if missed:
        _emit({"name": "", "text": f"    WARNING: no paint within 5 s: {missed}"})


# ---- startup -------------------------------------------------------------------------------

_LOADED = r"""
import os, sys
sys.path.insert(0, sys.argv[1])
os.environ["QT_QPA_PLATFORM"] = "offscreen"
import app
window = app.build_main_window([])
names = ("pyqtgraph.opengl", "OpenGL.GL", "widgets.workbench.canvas3d", "widgets.common.gl_view")
print(",".join(n for n in names if n in sys.modules) or "-")
"""


def _spawn(args: list[str], env_extra: dict) -> tuple[float, int, str]:
    tmp = tempfile.mkdtemp(prefix="transformlab-bench3d-")
    env = dict(
        os.environ,
        TRANSFORMLAB_CONFIG_DIR=os.path.join(tmp, "config"),
        TRANSFORMLAB_DATA_DIR=os.path.join(tmp, "data"),
        QT_QPA_PLATFORM="offscreen",
        **env_extra,
    )
    t0 = time.perf_counter()
    try:
        proc = subprocess.run(
            [sys.executable, *args], cwd=ROOT, env=env, capture_output=True, text=True, timeout=30
        )
    except subprocess.TimeoutExpired:
        return float("inf"), -1, "timed out"
    return time.perf_counter() - t0, proc.returncode, proc.stdout.strip() or proc.stderr[-200:]


def _startup(runs: int) -> list[dict]:
    app_t, bare_t = [], []
    for _ in range(runs):
        t, rc, _out = _spawn([str(ROOT / "app.py")], {"TRANSFORMLAB_EXIT_AFTER_PAINT": "1"})
        if rc == 0:
            app_t.append(t)
        t, rc, _out = _spawn([str(ROOT / "bench" / "bare_window.py")], {})
        if rc == 0:
            bare_t.append(t)
    if not app_t or not bare_t:
        return [{"name": "wb3d_startup", "text": "FAILED: app.py or the bare window failed"}]
    a, b = _median_ms(app_t), _median_ms(bare_t)
    rows = [_ratio_row("wb3d_startup", a, b, 1.3)]
    _t, rc, loaded = _spawn(["-c", _LOADED, str(ROOT)], {})
    rows.append(
        {
            "name": "",
            "text": f"    (all labs registered, offscreen, median of {runs}; loaded at start of "
            f"the 3D lab's OpenGL modules: {loaded if rc == 0 else 'FAILED: ' + loaded})",
        }
    )
    return rows


def _print(rows: list[dict]) -> None:
    for row in rows:
        if "ratio" in row:
            verdict = "" if row["ok"] is None else ("OK" if row["ok"] else "MISSED")
            ratio = f"ratio {row['ratio']:.2f}x"
            print(f"{row['name']:<24}{row['text']:<28}{ratio:<14}goal {row['goal']:<10}{verdict}")
        elif row["name"]:
            print(f"{row['name']:<24}{row['text']}")
        else:
            print(row["text"])


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("-n", type=int, default=100, help="samples per figure")
    parser.add_argument("--startup-runs", type=int, default=7)
    parser.add_argument("--child", action="store_true", help=argparse.SUPPRESS)
    args = parser.parse_args(argv)
    if args.child:
        _child(args.n)
        return 0
    _print(figures(args.n, args.startup_runs))
    return 0


if __name__ == "__main__":
    sys.exit(main())
