"""The 3D view's benchmark: QtGLView against a bare pyqtgraph GLViewWidget and mplot3d.

    python bench/gl.py [-n 100]        # or as part of python bench/run.py

OpenGL needs the xcb platform (the offscreen one has none), so :func:`figures` runs the
measurements in a child process that starts its own Xvfb (PyVirtualDisplay) before Qt.

The scene is the 3D workbench's worst edit: a 10-block stack shown with every intermediate
shape, 11 letter-F meshes, and an edit of the block applied first, which moves 10 of them.

(a) floor: a bare ``GLViewWidget`` 800×600 with a grid and the 11 meshes (pyqtgraph's
    "shaded" shader), the 10 new transforms set, until painted.
(b) gl_edit_vs_floor: QtGLView (grid, labelled axes, the meshes with their outlines) with the
    same change; goal ≤ 1.3×.
(c) gl_orbit_vs_floor: an arcball orbit on QtGLView, one mouse move (a few pixels, as a hand
    drags) until painted, against the floor's plain repaint (``update()`` with nothing
    changed); goal ≤ 1.3×. Printed beside it: the floor orbiting with its own
    azimuth/elevation drag, and our own plain repaint (what the scene costs without the
    camera's work).
(d) gl_edit_vs_mplot3d: the same edit drawn by matplotlib's mplot3d embedded in Qt
    (FigureCanvasQTAgg, one Poly3DCollection: set_verts + draw); goal ≤ 0.4×.

"Until painted" is until the view's paintGL has run and finished (glFinish, on every side),
waited for with processEvents; each figure is the median of n samples after a warm-up.
"""

from __future__ import annotations

import argparse
import json
import os
import statistics
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
if str(ROOT) not in sys.path:  # run as a script: bench.* must import
    sys.path.insert(0, str(ROOT))
SIZE = (800, 600)
_MARK = "GLBENCH "


def figures(n: int = 100, timeout: float = 900.0) -> list[dict]:
    """Run the 3D figures in a child process on its own Xvfb; one row per figure.

    A row has ``name``, ``text`` and, for a figure with a goal, ``ratio``, ``goal`` and
    ``ok``; rows without a ratio are notes. The X server is started here and outlives the
    child, so Qt never sees its display vanish.
    """
    from bench.xvfb_child import run_child

    return run_child(__file__, "gl", _MARK, ["-n", str(n)], timeout=timeout, size=(1700, 1300))


# ---- the child -----------------------------------------------------------------------------


def _stack_matrices(angle_deg: float):
    """The intermediate matrices of a 10-block stack B1·…·B10 (B10 applied first): the
    shape after B10, after B9·B10, …, after all ten. ``angle_deg`` is B10's angle."""
    import math

    from transforms import matrices3d as m3

    blocks = [
        m3.rotate_z(math.radians(5)),
        m3.translate3d(0.4, -0.2, 0.1),
        m3.scale3d(0.95, 1.05, 1.0),
        m3.rotate_x(math.radians(10)),
        m3.rotate_y(math.radians(-12)),
        m3.translate3d(-0.3, 0.5, 0.2),
        m3.scale3d(1.05, 1.05, 1.05),
        m3.rotate_z(math.radians(20)),
        m3.translate3d(0.5, 0.1, 0.0),
        m3.rotate_z(math.radians(angle_deg)),
    ]
    out, m = [], None
    for b in reversed(blocks):
        m = b if m is None else b @ m
        out.append(m)
    return out


def _median_ms(samples) -> float:
    return statistics.median(samples) * 1000.0


def _child(n: int) -> None:
    sys.path.insert(0, str(ROOT))
    _measure(n)


def _emit(row: dict) -> None:
    print(_MARK + json.dumps(row), flush=True)


def _measure(n: int) -> None:
    import math

    from PySide6.QtCore import QCoreApplication, QEvent, QPointF, Qt
    from PySide6.QtGui import QMouseEvent, QVector3D
    from PySide6.QtWidgets import QApplication

    QCoreApplication.setAttribute(Qt.ApplicationAttribute.AA_ShareOpenGLContexts)
    app = QApplication.instance() or QApplication(sys.argv[:1])

    import numpy as np
    import pyqtgraph.opengl as gl
    from OpenGL import GL

    from state.camera import Camera
    from transforms import meshes
    from widgets.common.gl_view import QtGLView, opengl_available, qmatrix

    ok, reason = opengl_available()
    if not ok:
        _emit({"name": "gl", "text": f"SKIPPED: no OpenGL ({reason})"})
        return

    class Floor(gl.GLViewWidget):
        painted = 0

        def paintGL(self):  # noqa: N802
            super().paintGL()
            GL.glFinish()
            self.painted += 1

    class Ours(QtGLView):
        painted = 0

        def paintGL(self):  # noqa: N802
            super().paintGL()
            GL.glFinish()
            self.painted += 1

    f_mesh = meshes.letter_f()
    colors = [(0.9, 0.45, 0.1, 1.0)] * 10 + [(0.2, 0.45, 0.85, 1.0)]
    camera = Camera(distance=7.0, target=(0.8, 0.4, 0.6))
    versions = [_stack_matrices(5.0), _stack_matrices(6.0)]

    floor = Floor()
    floor.resize(*SIZE)
    # The same framing as ours: pyqtgraph's isometric angles and its horizontal fov.
    floor.setCameraPosition(
        pos=QVector3D(*camera.target), distance=7.0, elevation=35.26, azimuth=-45
    )
    floor.opts["fov"] = math.degrees(2 * math.atan(math.tan(camera.fov / 2) * SIZE[0] / SIZE[1]))
    grid = gl.GLGridItem()
    grid.setSize(10, 10, 1)  # as large as ours
    floor.addItem(grid)
    floor_items = []
    md = gl.MeshData(
        vertexes=f_mesh.vertices.astype(np.float32), faces=f_mesh.faces.astype(np.uint32)
    )
    for c in colors:
        item = gl.GLMeshItem(meshdata=md, color=c, shader="shaded", smooth=False)
        floor.addItem(item)
        floor_items.append(item)

    floor.setWindowTitle("floor")
    ours = Ours(camera)
    ours.resize(*SIZE)
    ours.add_grid()
    ours.add_axes()
    our_items = [ours.add_mesh(f_mesh, c) for c in colors]

    def apply_floor(ms):
        for item, m in zip(floor_items, ms):
            item.setTransform(qmatrix(m))

    def apply_ours(ms):
        for item, m in zip(our_items, ms):
            item.set_matrix(m)

    mpl, mpl_update = _matplotlib(f_mesh, colors, versions)

    floor.move(0, 0)
    ours.move(820, 0)
    mpl.move(0, 660)  # three windows side by side, none over another
    floor.show()
    ours.show()
    mpl.show()

    def settle(seconds=0.2):
        end = time.perf_counter() + seconds
        while time.perf_counter() < end:
            app.processEvents()

    apply_floor(versions[0])
    apply_ours(versions[0])
    settle(0.5)
    shots = os.environ.get("GLBENCH_SHOTS")  # a folder: look at what is being timed
    if shots:
        floor.grabFramebuffer().save(os.path.join(shots, "bench-floor.png"))
        ours.grabFramebuffer().save(os.path.join(shots, "bench-ours.png"))
        mpl.grab().save(os.path.join(shots, "bench-mplot3d.png"))

    def wait_painted(view, before, timeout=5.0) -> bool:
        end = time.perf_counter() + timeout
        while view.painted <= before:
            if time.perf_counter() > end:
                return False
            app.processEvents()
        return True

    def mouse(view, kind, x, y, buttons):
        button = Qt.MouseButton.LeftButton
        if kind == QEvent.Type.MouseMove:
            button = Qt.MouseButton.NoButton
        ev = QMouseEvent(
            kind,
            QPointF(x, y),
            QPointF(view.mapToGlobal(QPointF(x, y))),
            button,
            buttons,
            Qt.KeyboardModifier.NoModifier,
        )
        QApplication.sendEvent(view, ev)

    held = Qt.MouseButton.LeftButton
    # A drag as a hand makes it: a few pixels per mouse event (a circle of 40 px in 36 steps),
    # so the camera stays near the floor's and both draw about the same pixels.
    path = [(400 + 40 * math.cos(t), 300 + 40 * math.sin(t)) for t in np.linspace(0, 6.28, 37)]

    def orbit(view):
        def move(i):
            x, y = path[i % len(path)]
            mouse(view, QEvent.Type.MouseMove, x, y, held)

        return move

    # (side, view, change): measured in turn, sample by sample, so that the load of a busy
    # machine falls on every side alike. The 11th shape (the original) does not move.
    sides = {
        "floor edit": (floor, lambda i: apply_floor(versions[i % 2])),
        "our edit": (ours, lambda i: apply_ours(versions[i % 2])),
        "floor repaint": (floor, lambda i: floor.update()),
        "our repaint": (ours, lambda i: ours.update()),
        "our orbit": (ours, orbit(ours)),
        "floor orbit": (floor, orbit(floor)),
        "mplot3d edit": (mpl, mpl_update),
    }
    samples = {name: [] for name in sides}
    misses = dict.fromkeys(sides, 0)
    for view in (ours, floor):
        mouse(view, QEvent.Type.MouseButtonPress, 400, 300, held)
    for i in range(n + 5):
        for name, (view, change) in sides.items():
            before = view.painted
            t0 = time.perf_counter()
            change(i)
            if not wait_painted(view, before):
                misses[name] += 1
            elif i >= 5:  # the first few warm caches up
                samples[name].append(time.perf_counter() - t0)
            # Let the X server finish this side's image (matplotlib's is a large one) before
            # the next side's clock starts.
            app.sync()
            settle(0.03 if view is mpl else 0.005)
    for view in (ours, floor):
        mouse(view, QEvent.Type.MouseButtonRelease, 400, 300, Qt.MouseButton.NoButton)

    ours.makeCurrent()
    gl_renderer = GL.glGetString(GL.GL_RENDERER).decode(errors="replace")
    ours.doneCurrent()
    sizes = f"floor {floor.width()}×{floor.height()}, ours {ours.width()}×{ours.height()}"
    size = f"{mpl.width()}×{mpl.height()}"
    for w in (floor, ours, mpl):
        w.close()
    settle(0.1)

    a, b = _median_ms(samples["floor edit"]), _median_ms(samples["our edit"])
    p, c = _median_ms(samples["floor repaint"]), _median_ms(samples["our orbit"])
    e, d = _median_ms(samples["floor orbit"]), _median_ms(samples["mplot3d edit"])
    r = _median_ms(samples["our repaint"])
    _emit({"name": "gl_floor_edit", "text": f"{a:.2f} ms (bare GLViewWidget, 10 setTransform)"})
    _emit(_ratio_row("gl_edit_vs_floor", b, a, 1.3))
    _emit(_ratio_row("gl_orbit_vs_floor", c, p, 1.3))
    _emit(
        {
            "name": "  floor's own orbit",
            "text": f"{e:.2f} ms vs {p:.2f} ms",
            "ratio": e / p,
            "goal": "(info)",
            "ok": None,
        }
    )
    _emit(
        {
            "name": "  our plain repaint",
            "text": f"{r:.2f} ms vs {p:.2f} ms",
            "ratio": r / p,
            "goal": "(info)",
            "ok": None,
        }
    )
    _emit(_ratio_row("gl_edit_vs_mplot3d", b, d, 0.4))
    note = (
        f"    ({sizes}, mplot3d {size}; 11 letter-F meshes of {len(f_mesh.faces)} "
        f"triangles; {gl_renderer}; median of {n})"
    )
    _emit({"name": "", "text": note})
    missed = {k: v for k, v in misses.items() if v}
    if missed:
        _emit({"name": "", "text": f"    WARNING: no paint within 5 s: {missed}"})


def _ratio_row(name: str, ours: float, peer: float, goal: float) -> dict:
    r = ours / peer
    return {
        "name": name,
        "text": f"{ours:.2f} ms vs {peer:.2f} ms",
        "ratio": r,
        "goal": f"<= {goal:g}x",
        "ok": r <= goal,
    }


def _matplotlib(mesh, colors, versions):
    """The peer: mplot3d in a FigureCanvasQTAgg 800×600, one Poly3DCollection of all the
    triangles. Returns the canvas (with a ``painted`` count) and its ``update(i)``."""
    import numpy as np
    from matplotlib.backends.backend_qtagg import FigureCanvasQTAgg
    from matplotlib.figure import Figure
    from mpl_toolkits.mplot3d.art3d import Poly3DCollection
    from PySide6.QtCore import QEvent

    from transforms import homogeneous

    fig = Figure(figsize=(8, 6), dpi=100)
    ax = fig.add_subplot(1, 1, 1, projection="3d")
    ax.set_xlim(-2, 3)
    ax.set_ylim(-2, 3)
    ax.set_zlim(-1, 2.5)
    ax.set_xlabel("x")
    ax.set_ylabel("y")
    ax.set_zlabel("z")
    ax.view_init(elev=35, azim=-45)
    face_colors = np.repeat(np.array(colors), len(mesh.faces), axis=0)
    collection = Poly3DCollection(
        np.zeros((len(colors) * len(mesh.faces), 3, 3)),
        facecolors=face_colors,
        edgecolors=(0.1, 0.1, 0.12, 1.0),
        linewidths=0.5,
    )
    ax.add_collection3d(collection)

    class Canvas(FigureCanvasQTAgg):
        painted = 0

        def event(self, ev):
            if ev.type() == QEvent.Type.Paint:
                self.painted += 1
            return super().event(ev)

    canvas = Canvas(fig)
    canvas.resize(800, 600)

    def update(i):
        # The vertices are moved on the CPU: matplotlib has no item transforms.
        ms = versions[i % 2] + [np.eye(4)]
        tris = [homogeneous.transform_points(m, mesh.vertices)[mesh.faces] for m in ms]
        collection.set_verts(np.concatenate(tris))
        canvas.draw()

    update(0)
    return canvas, update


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
    parser.add_argument("-n", type=int, default=100, help="samples per figure (at least 50)")
    parser.add_argument("--child", action="store_true", help=argparse.SUPPRESS)
    args = parser.parse_args(argv)
    if args.child:
        _child(args.n)
        return 0
    _print(figures(args.n))
    return 0


if __name__ == "__main__":
    sys.exit(main())
