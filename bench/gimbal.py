"""The gimbal lab's benchmark: an angle slider drag against a bare GLViewWidget, and the
sequence switch.

    python bench/gimbal.py [-n 100]        # or as part of python bench/run.py

(a) floor: a bare pyqtgraph ``GLViewWidget`` (the lab's 3D view's size) with the same meshes
    (three rings, the airplane, four arrows, a grid); a change sets their transforms, until
    painted.
(b) gimbal_drag_vs_floor: in the whole lab, one slider step (the value change) until the
    rings, the airplane, the matrix panel and the plot are painted; goal ≤ 1.3×.
(c) gimbal_sequence_switch: the sequence changed (rings rebuilt, angles read again) until
    painted; goal < 100 ms, measured, not a ratio.

OpenGL needs the xcb platform, so the measurements run in a child process on its own Xvfb.
"""

from __future__ import annotations

import argparse
import json
import statistics
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
if str(ROOT) not in sys.path:  # run as a script: bench.* must import
    sys.path.insert(0, str(ROOT))
_MARK = "GIMBALBENCH "


def figures(n: int = 100, timeout: float = 600.0) -> list[dict]:
    from bench.xvfb_child import run_child

    return run_child(__file__, "gimbal", _MARK, ["-n", str(n)], timeout=timeout, size=(1920, 1080))


def _emit(row: dict) -> None:
    print(_MARK + json.dumps(row), flush=True)


def _measure(n: int) -> None:
    sys.path.insert(0, str(ROOT))
    from PySide6.QtCore import QCoreApplication, Qt

    QCoreApplication.setAttribute(Qt.ApplicationAttribute.AA_ShareOpenGLContexts)
    from PySide6.QtWidgets import QApplication

    app = QApplication.instance() or QApplication(sys.argv[:1])
    import numpy as np
    import pyqtgraph.opengl as gl
    from OpenGL import GL

    from state.gimbal.scene import build_scene
    from state.labs import lab_info
    from transforms import euler, meshes
    from widgets.common.gl_view import opengl_available, qmatrix
    from widgets.gimbal import view as gview

    ok, reason = opengl_available()
    if not ok:
        _emit({"name": "gimbal", "text": f"SKIPPED: no OpenGL ({reason})"})
        return

    def settle(seconds=0.2):
        end = time.perf_counter() + seconds
        while time.perf_counter() < end:
            app.processEvents()

    painted = {"floor": 0, "ours": 0}

    class Floor(gl.GLViewWidget):
        def paintGL(self):  # noqa: N802
            super().paintGL()
            GL.glFinish()
            painted["floor"] += 1

    original = gview.QtGimbalGLView.paintGL

    def counted(self):
        original(self)
        GL.glFinish()
        painted["ours"] += 1

    gview.QtGimbalGLView.paintGL = counted
    info = lab_info("gimbal")
    lab = info.widget_class()(info)
    lab.resize(1024, 680)
    lab.move(0, 0)
    lab.show()
    lab.side.setCurrentWidget(lab.plot)  # the plot is painted on every step too
    settle(0.8)
    size = lab.gl.size()

    floor = Floor()
    floor.resize(size)
    floor.move(1030, 0)
    floor.addItem(gl.GLGridItem())
    items = []
    for k in range(3):
        m = gview._ring_mesh(k)
        md = gl.MeshData(vertexes=m.vertices.astype(np.float32), faces=m.faces.astype(np.uint32))
        items.append(gl.GLMeshItem(meshdata=md, color=(0.2, 0.4, 0.9, 1), shader="shaded"))
    for m in [meshes.airplane()] + [meshes.arrow(1.0, 0.016, 0.1, 0.042)] * 4:
        md = gl.MeshData(vertexes=m.vertices.astype(np.float32), faces=m.faces.astype(np.uint32))
        items.append(gl.GLMeshItem(meshdata=md, color=(0.8, 0.8, 0.8, 1), shader="shaded"))
    for item in items:
        floor.addItem(item)
    floor.show()
    settle(0.5)

    doc = lab.document

    def floor_matrices(beta_deg):
        from state.gimbal.document import Derived, Pose

        scene = build_scene(Derived(Pose("ZYX", np.radians([40, beta_deg, 10])), 1.0))
        return list(scene.rings) + [scene.airplane] + list(scene.axes) + [scene.lost]

    versions = [floor_matrices(30 + (i % 20)) for i in range(20)]

    def wait(key, before, timeout=2.0):
        end = time.perf_counter() + timeout
        while painted[key] <= before and time.perf_counter() < end:
            app.processEvents()

    def time_floor(i):
        before = painted["floor"]
        t0 = time.perf_counter()
        for item, m in zip(items, versions[i % 20]):
            item.setTransform(qmatrix(m))
        floor.update()
        wait("floor", before)
        return time.perf_counter() - t0

    slider = lab.controls.sliders[1]
    slider.setSliderDown(True)
    lab.controls._on_slider_press()

    def time_ours(i):
        before = painted["ours"]
        t0 = time.perf_counter()
        slider.setSliderPosition((300 + (i % 200)) * 1)  # 30.0° … 49.9°: one drag's steps
        wait("ours", before)
        app.processEvents()  # the matrix panel and the plot paint in the same pass
        return time.perf_counter() - t0

    for i in range(10):
        time_floor(i)
        time_ours(i)
    fl, ou = [], []
    for i in range(n):
        fl.append(time_floor(i))
        ou.append(time_ours(i + 10))
    slider.setSliderDown(False)
    doc.end_drag()
    f_ms, o_ms = statistics.median(fl) * 1e3, statistics.median(ou) * 1e3
    _emit({"name": "gimbal_floor", "text": f"bare GLViewWidget {f_ms:.1f} ms"})
    ratio = o_ms / f_ms
    _emit({"name": "gimbal_drag_vs_floor", "text": f"slider step {o_ms:.1f} ms", "ratio": ratio,
           "goal": "<= 1.3x", "ok": ratio <= 1.3})  # fmt: skip
    seqs = euler.SEQUENCES
    times = []
    for i in range(max(24, n // 2)):
        before = painted["ours"]
        t0 = time.perf_counter()
        doc.set_sequence(seqs[i % 24])
        wait("ours", before)
        app.processEvents()
        times.append(time.perf_counter() - t0)
    s_ms = statistics.median(times) * 1e3
    worst = max(times) * 1e3
    _emit({"name": "gimbal_sequence_switch", "text": f"{s_ms:.1f} ms (worst {worst:.1f} ms)",
           "ratio": s_ms / 100.0, "goal": "< 100 ms", "ok": worst < 100})  # fmt: skip
    lab.close()
    floor.close()


def _print(rows) -> None:
    for row in rows:
        if "ratio" in row:
            verdict = "OK" if row["ok"] else "MISSED"
            print(f"{row['name']:<26}{row['text']:<30}ratio {row['ratio']:.2f}  goal {row['goal']}"
                  f"  {verdict}")  # fmt: skip
        else:
            print(f"{row['name']:<26}{row['text']}")


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("-n", type=int, default=100)
    parser.add_argument("--child", action="store_true", help=argparse.SUPPRESS)
    args = parser.parse_args(argv)
    if args.child:
        _measure(args.n)
        return 0
    _print(figures(args.n))
    return 0


if __name__ == "__main__":
    sys.exit(main())
