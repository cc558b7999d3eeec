"""The quaternion lab's benchmark: an arcball drag and an interpolation frame, each against a
bare pyqtgraph GLViewWidget drawing the same meshes (the floor), in one run.

    python bench/quaternion.py [-n 100]        # or as part of python bench/run.py

OpenGL needs the xcb platform, so :func:`figures` runs the measurements in a child process
that starts its own Xvfb (as ``bench/gl.py`` does).

(a) arcball_drag_vs_floor: one mouse move on the lab's arcball view (a hand's few pixels, on a
    circle of 40 px), until the object, the arc overlay and the readout have painted, against
    the floor: a GLViewWidget as large and at the same place in a window as large as the lab
    (1024×680), the airplane mesh (pyqtgraph's "shaded" shader), its new rotation set, until
    painted. Goal ≤ 1.3×.
(b) slerp_frame_vs_floor: one animation frame of the interpolation tab (four airplanes, the
    spheres and paths, the t marker on the speed plot, the titles and notes), until the 3D
    view and the plot have painted, against the floor: four airplane meshes in a bare
    GLViewWidget placed as ours, four new rotations, until painted. Goal ≤ 1.3×.

A GL widget's window is composed as a whole on every frame, so a floor alone in a small
window of its own would measure the window's size, not the lab's work.

"Painted" is until paintGL has run and finished (glFinish), and for the readout and the plot
until a paint event was delivered to them; each figure is the median of n samples, the two
sides measured in turn so that a busy machine's load falls on both alike.
"""

from __future__ import annotations

import argparse
import json
import math
import statistics
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
if str(ROOT) not in sys.path:  # run as a script: bench.* must import
    sys.path.insert(0, str(ROOT))
LAB_SIZE = (1024, 680)
_MARK = "QBENCH "


def figures(n: int = 100, timeout: float = 900.0) -> list[dict]:
    """Run the figures in a child process on its own Xvfb; one row per figure."""
    from bench.xvfb_child import run_child

    return run_child(
        __file__, "quaternion", _MARK, ["-n", str(n)], timeout=timeout, size=(1920, 1080)
    )


def report(n: int = 100) -> list[str]:
    """The figures as printed lines (bench/run.py prints these)."""
    out = []
    for row in figures(n):
        if "ratio" in row:
            verdict = "OK" if row["ok"] else "MISSED"
            ratio = f"ratio {row['ratio']:.2f}x"
            out.append(
                f"{row['name']:<24}{row['text']:<28}{ratio:<14}goal {row['goal']:<10}{verdict}"
            )
        elif row["name"]:
            out.append(f"{row['name']:<24}{row['text']}")
        else:
            out.append(row["text"])
    return out


def _emit(row: dict) -> None:
    print(_MARK + json.dumps(row), flush=True)


def _ratio_row(name: str, ours: float, floor: float, goal: float) -> dict:
    ratio = ours / floor
    return {
        "name": name,
        "text": f"{ours:.2f} ms vs {floor:.2f} ms",
        "ratio": ratio,
        "goal": f"≤ {goal}x",
        "ok": ratio <= goal,
    }


def _measure(n: int) -> None:
    sys.path.insert(0, str(ROOT))
    from PySide6.QtCore import QCoreApplication, QEvent, QObject, QPoint, QPointF, QRect, Qt
    from PySide6.QtGui import QMouseEvent
    from PySide6.QtWidgets import QApplication, QWidget

    QCoreApplication.setAttribute(Qt.ApplicationAttribute.AA_ShareOpenGLContexts)
    app = QApplication.instance() or QApplication(sys.argv[:1])

    import numpy as np
    import pyqtgraph.opengl as gl
    from OpenGL import GL

    from state.labs import lab_info
    from transforms import quaternion as Q
    from widgets.common.gl_view import QtGLView, opengl_available, qmatrix
    from widgets.quaternion.arcball_view import camera_for, object_color, object_mesh

    ok, reason = opengl_available()
    if not ok:
        _emit({"name": "quaternion", "text": f"SKIPPED: no OpenGL ({reason})"})
        return

    # Every GL view counts its finished frames.
    original = QtGLView.paintGL

    def counted(self):
        original(self)
        GL.glFinish()
        self.painted = getattr(self, "painted", 0) + 1

    QtGLView.paintGL = counted

    class Floor(gl.GLViewWidget):
        painted = 0

        def paintGL(self):  # noqa: N802
            super().paintGL()
            GL.glFinish()
            self.painted += 1

    class PaintCounter(QObject):
        def __init__(self, widget):
            super().__init__()
            self.painted = 0
            widget.installEventFilter(self)
            for child in widget.findChildren(QObject):
                if hasattr(child, "installEventFilter") and child.isWidgetType():
                    child.installEventFilter(self)

        def eventFilter(self, obj, ev):  # noqa: N802
            if ev.type() == QEvent.Type.Paint:
                self.painted += 1
            return False

    def settle(seconds=0.2):
        end = time.perf_counter() + seconds
        while time.perf_counter() < end:
            app.processEvents()

    def wait(counters, before, timeout=3.0) -> bool:
        end = time.perf_counter() + timeout
        while any(c.painted <= b for c, b in zip(counters, before)):
            if time.perf_counter() > end:
                return False
            app.processEvents()
        return True

    info = lab_info("quaternion")
    lab = info.widget_class()(info)
    lab.resize(*LAB_SIZE)
    lab.move(0, 0)
    lab.show()
    settle(0.5)
    arcball = lab.arcball_view
    readout = PaintCounter(lab.readout)

    mesh = object_mesh("airplane")
    md = gl.MeshData(vertexes=mesh.vertices.astype("float32"), faces=mesh.faces.astype("uint32"))

    def floor_view(like, count):
        """A bare GLViewWidget as large as ``like`` and at the same place in a window as large
        as the lab's (the rest of it empty): the window is composed on every frame as ours
        is, so the figure is what the lab adds, not what a bigger window costs."""
        window = QWidget()
        window.resize(*LAB_SIZE)
        view = Floor(window)
        view.setGeometry(QRect(like.mapTo(lab, QPoint(0, 0)), like.size()))
        size = (like.width(), like.height())
        cam = camera_for(*size)
        view.setCameraPosition(distance=cam.distance, elevation=90, azimuth=-90)
        view.opts["fov"] = math.degrees(2 * math.atan(math.tan(cam.fov / 2) * size[0] / size[1]))
        items = []
        for _ in range(count):
            item = gl.GLMeshItem(meshdata=md, color=object_color(), shader="shaded", smooth=False)
            view.addItem(item)
            items.append(item)
        window.move(0, 720)
        window.show()
        view.window_ = window
        return view, items

    a_size = (arcball.width(), arcball.height())
    a_floor, a_items = floor_view(arcball, 1)
    # The project's GL view with the same mesh and nothing else: what the lab adds on top of
    # the 3D view it is built on (its lighting and outlines cost more than pyqtgraph's).
    bare_window = QWidget()
    bare_window.resize(*LAB_SIZE)
    bare = QtGLView(camera_for(*a_size), bare_window)
    bare.setGeometry(QRect(arcball.mapTo(lab, QPoint(0, 0)), arcball.size()))
    bare_item = bare.add_mesh(mesh, object_color())
    bare_window.move(1030, 0)
    bare_window.show()
    settle(0.5)

    def mouse(view, kind, x, y):
        button = (
            Qt.MouseButton.NoButton if kind == QEvent.Type.MouseMove else Qt.MouseButton.LeftButton
        )
        ev = QMouseEvent(
            kind,
            QPointF(x, y),
            QPointF(view.mapToGlobal(QPointF(x, y))),
            button,
            Qt.MouseButton.LeftButton,
            Qt.KeyboardModifier.NoModifier,
        )
        QApplication.sendEvent(view, ev)

    cx, cy = arcball.width() / 2, arcball.height() / 2
    path = [(cx + 40 * math.cos(t), cy + 40 * math.sin(t)) for t in np.linspace(0, 6.28, 37)]
    floor_rots = [
        Q.to_matrix4(Q.from_axis_angle((math.cos(t), math.sin(t), 0.3), 0.4))
        for t in np.linspace(0, 6.28, 37)
    ]
    from widgets.quaternion.readout import DRAG_RATE

    # A drag is measured a circle at a time (36 moves): each move until the object and its
    # overlay have painted, and at the end until the readout shows the last move, divided by
    # the moves. The readout follows a drag DRAG_RATE times a second, so its repaints fall on
    # some of the moves; per circle they are all counted. The floor does the same circle.
    mouse(arcball, QEvent.Type.MouseButtonPress, cx + 40, cy)
    samples = {"ours": [], "floor": [], "ours_move": []}
    misses = {"ours": 0, "floor": 0}
    circles = max(8, n // 6)
    for c in range(circles + 1):
        t0 = time.perf_counter()
        for x, y in path[1:]:
            before = (_Painted(arcball).painted,)
            t1 = time.perf_counter()
            mouse(arcball, QEvent.Type.MouseMove, x, y)
            if not wait([_Painted(arcball)], before):
                misses["ours"] += 1
            if c:
                samples["ours_move"].append(time.perf_counter() - t1)
        before = (readout.painted,)
        expected = lab.session.drag.quaternion.copy()
        end = time.perf_counter() + 1.0
        while time.perf_counter() < end and readout.painted <= before[0]:
            app.processEvents()
        if c:
            samples["ours"].append((time.perf_counter() - t0) / (len(path) - 1))
        del expected
        t0 = time.perf_counter()
        for i in range(1, len(path)):
            before = (a_floor.painted,)
            a_items[0].setTransform(qmatrix(floor_rots[i]))
            a_floor.update()
            if not wait([a_floor], before):
                misses["floor"] += 1
        if c:
            samples["floor"].append((time.perf_counter() - t0) / (len(path) - 1))
        t0 = time.perf_counter()
        for i in range(1, len(path)):
            before = (_Painted(bare).painted,)
            bare_item.set_matrix(floor_rots[i])
            bare.update()
            wait([_Painted(bare)], before)
        if c:
            samples.setdefault("bare", []).append((time.perf_counter() - t0) / (len(path) - 1))
    mouse(arcball, QEvent.Type.MouseButtonRelease, *path[-1])
    a_ms = statistics.median(samples["ours"]) * 1000
    f_ms = statistics.median(samples["floor"]) * 1000
    m_ms = statistics.median(samples["ours_move"]) * 1000
    _emit({"name": "arcball_floor", "text": f"{f_ms:.2f} ms (bare GLViewWidget, 1 airplane)"})
    _emit(_ratio_row("arcball_drag_vs_floor", a_ms, f_ms, 1.3))
    b_ms = statistics.median(samples["bare"]) * 1000
    _emit(
        {
            "name": "  one move, no readout",
            "text": f"{m_ms:.2f} ms (readout {DRAG_RATE:g} times a second, median of moves)",
        }
    )
    _emit(
        {
            "name": "  QtGLView, same mesh",
            "text": f"{b_ms:.2f} ms: the 3D view alone is {b_ms / f_ms:.2f}x the floor",
        }
    )
    a_floor.window_.close()
    bare_window.close()

    # (b) one frame of the interpolation.
    lab.tabs.setCurrentWidget(lab.slerp_panel)
    panel = lab.slerp_panel
    settle(0.5)
    objects = panel.objects
    plot = PaintCounter(panel.plot.viewport())
    s_size = (objects.width(), objects.height())
    s_floor, s_items = floor_view(objects, 4)
    s_floor.setCameraPosition(distance=objects.camera.distance, elevation=90, azimuth=-90)
    settle(0.5)
    interp = lab.document.interpolation()
    ts = np.linspace(0, 1, 61)
    frames = [interp.matrices(t) for t in ts]
    samples = {"ours": [], "floor": []}
    for i in range(n + 5):
        t = ts[i % len(ts)]
        before = (objects.painted if hasattr(objects, "painted") else 0, plot.painted)
        t0 = time.perf_counter()
        panel.slider.blockSignals(True)
        panel.slider.setValue(round(t * 1000))
        panel.slider.blockSignals(False)
        panel.show_t(t)
        if not wait([_Painted(objects), plot], before):
            misses["ours"] += 1
        elif i >= 5:
            samples["ours"].append(time.perf_counter() - t0)
        mats = frames[i % len(frames)]
        before = (s_floor.painted,)
        t0 = time.perf_counter()
        for k, (item, method) in enumerate(zip(s_items, ("slerp", "nlerp", "matrix", "euler"))):
            m = np.eye(4)
            m[:3, :3] = mats[method]
            m[:3, 3] = objects.centre(k)
            item.setTransform(qmatrix(m))
        s_floor.update()
        if not wait([s_floor], before):
            misses["floor"] += 1
        elif i >= 5:
            samples["floor"].append(time.perf_counter() - t0)
    s_ms = statistics.median(samples["ours"]) * 1000
    sf_ms = statistics.median(samples["floor"]) * 1000
    _emit({"name": "slerp_floor", "text": f"{sf_ms:.2f} ms (bare GLViewWidget, 4 airplanes)"})
    _emit(_ratio_row("slerp_frame_vs_floor", s_ms, sf_ms, 1.3))
    arcball.makeCurrent()
    renderer = GL.glGetString(GL.GL_RENDERER).decode(errors="replace")
    arcball.doneCurrent()
    _emit(
        {
            "name": "",
            "text": f"    (arcball view {a_size[0]}×{a_size[1]}, interpolation view "
            f"{s_size[0]}×{s_size[1]}, airplane of {len(mesh.faces)} triangles; {renderer}; "
            f"median of {n})",
        }
    )
    if any(misses.values()):
        _emit({"name": "", "text": f"    WARNING: no paint within 3 s: {misses}"})
    s_floor.window_.close()
    lab.close()


class _Painted:
    """A GL view's frame count as a counter (``paintGL`` counts them in the child)."""

    def __init__(self, view):
        self.view = view

    @property
    def painted(self) -> int:
        return getattr(self.view, "painted", 0)


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("-n", type=int, default=100, help="samples per figure")
    parser.add_argument("--child", action="store_true", help=argparse.SUPPRESS)
    args = parser.parse_args(argv)
    if args.child:
        _measure(args.n)
        return 0
    print(*report(args.n), sep="\n")
    return 0


if __name__ == "__main__":
    sys.exit(main())
