"""Lines in widget pixels drawn by the GL view itself: the arcball's circle, arcs and points.

A QPainter over the 3D scene costs milliseconds a frame on software OpenGL (its paint engine
sets itself up anew each frame and strokes antialiased paths slowly), more than the scene.
These are pyqtgraph line items whose transform maps pixels (x right, y down) onto the near
plane, so a frame costs one draw call per width. Text is drawn as line glyphs (the axis
letters) or left to the panels beside the view.
"""

from __future__ import annotations

import math

import numpy as np

from widgets.common.gl_view import GL, gl, qmatrix

# Letters as strokes in a unit box (x right, y down), for the axis gizmo.
GLYPHS = {
    "x": [((0, 0), (1, 1)), ((1, 0), (0, 1))],
    "y": [((0, 0), (0.5, 0.5)), ((1, 0), (0.5, 0.5)), ((0.5, 0.5), (0.5, 1))],
    "z": [((0, 0), (1, 0)), ((1, 0), (0, 1)), ((0, 1), (1, 1))],
}


def pixels_to_world(camera, width: int, height: int) -> np.ndarray:
    """The 4x4 matrix that puts a pixel (x, y, 0) on the near plane of ``camera``: for an item
    with this transform, projection·view·transform is the pixel → clip-space map."""
    w, h = max(width, 1), max(height, 1)
    s = np.array(
        [
            [2.0 / w, 0.0, 0.0, -1.0],
            [0.0, -2.0 / h, 0.0, 1.0],
            [0.0, 0.0, 0.0, -0.999],
            [0.0, 0.0, 0.0, 1.0],
        ]
    )
    pv = camera.projection_matrix(w / h) @ camera.view_matrix()
    return np.linalg.inv(pv) @ s


class QtScreenLines:
    """Segments in pixels with per-vertex colours, in one GL item (one draw call a frame): a
    thick line is the thin one drawn again a pixel to each side."""

    WIDTHS = (1.6,)
    THICK = ((0.0, 0.0), (1.0, 0.0), (-1.0, 0.0), (0.0, 1.0), (0.0, -1.0))

    def __init__(self, view) -> None:
        self.view = view
        options = {
            GL.GL_DEPTH_TEST: False,
            GL.GL_BLEND: True,
            GL.GL_CULL_FACE: False,
            "glBlendFunc": (GL.GL_SRC_ALPHA, GL.GL_ONE_MINUS_SRC_ALPHA),
        }
        self.items = []
        for width in self.WIDTHS:
            item = gl.GLLinePlotItem(
                pos=np.zeros((2, 3), dtype=np.float32),
                color=(0, 0, 0, 0),
                mode="lines",
                width=width,
                antialias=True,
                glOptions=dict(options),
            )
            item.setDepthValue(3000)  # over everything, the labels too
            view.addItem(item)
            self.items.append(item)
        self._segments: list[list] = [[]]
        self._colors: list[list] = [[]]

    def place(self, camera, width: int, height: int) -> None:
        m = qmatrix(pixels_to_world(camera, width, height))
        for item in self.items:
            item.setTransform(m)

    # -- building a frame --

    def clear(self) -> None:
        self._segments = [[]]
        self._colors = [[]]

    def mark(self) -> tuple[int, int]:
        """Where the lines drawn so far end: ``keep(mark)`` keeps those, drops the rest."""
        return len(self._segments[0]), len(self._colors[0])

    def keep(self, mark: tuple[int, int]) -> None:
        del self._segments[0][mark[0] :]
        del self._colors[0][mark[1] :]

    def segments(self, a, b, color, thick: bool = False) -> None:
        """Segments from the points ``a`` to ``b`` ((N, 2) each, pixels); NaN ones left out."""
        a = np.asarray(a, dtype=np.float64).reshape(-1, 2)
        b = np.asarray(b, dtype=np.float64).reshape(-1, 2)
        ok = np.isfinite(a).all(axis=1) & np.isfinite(b).all(axis=1)
        if not ok.any():
            return
        pairs = np.empty((2 * int(ok.sum()), 2))
        pairs[0::2], pairs[1::2] = a[ok], b[ok]
        if thick:
            pairs = np.concatenate([pairs + offset for offset in self.THICK])
        self._segments[0].append(pairs)
        rgba = np.asarray(color, dtype=np.float64)
        self._colors[0].append(np.broadcast_to(rgba, (len(pairs), 4)))

    def polyline(self, points, color, thick: bool = False, dashed: float = 0.0) -> None:
        """Points (N, 2) in pixels (NaN breaks the line); ``dashed`` the dash length."""
        pts = np.asarray(points, dtype=np.float64).reshape(-1, 2)
        if len(pts) < 2:
            return
        a, b = pts[:-1], pts[1:]
        if dashed <= 0:
            self.segments(a, b, color, thick)
            return
        # Dashes along the arc length: resample the line every half dash, keep every other.
        d = np.hypot(*(b - a).T)
        d = np.where(np.isfinite(d), d, 0.0)
        s = np.concatenate([[0.0], np.cumsum(d)])
        if s[-1] <= 0:
            return
        marks = np.arange(0.0, s[-1] + dashed, dashed)
        x = np.interp(marks, s, pts[:, 0])
        y = np.interp(marks, s, pts[:, 1])
        # A mark inside a NaN gap: drop the dashes that touch it.
        gap = ~np.isfinite(pts).all(axis=1)
        if gap.any():
            bad = np.interp(marks, s, gap.astype(float)) > 0
            x[bad] = np.nan
        p = np.stack([x, y], axis=1)
        self.segments(p[0:-1:2], p[1::2][: len(p[0:-1:2])], color, thick)

    def circle(self, centre, radius, color, thick=False, segments=96) -> None:
        t = np.linspace(0.0, 2.0 * math.pi, segments + 1)
        c = np.asarray(centre, dtype=np.float64)
        self.polyline(c + radius * np.stack([np.cos(t), np.sin(t)], axis=1), color, thick)

    def dot(self, centre, radius, color, fill=None) -> None:
        """A small disc: a few rings in ``fill`` and an outline in ``color``."""
        if fill is not None:  # filled by spokes, one call
            t = np.linspace(0.0, 2.0 * math.pi, 24, endpoint=False)
            c = np.asarray(centre, dtype=np.float64)
            rim = c + (radius - 0.5) * np.stack([np.cos(t), np.sin(t)], axis=1)
            self.segments(np.broadcast_to(c, rim.shape), rim, fill, True)
        self.circle(centre, radius, color, True, 20)

    def text(self, origin, letters: str, size: float, color) -> None:
        """Letters from GLYPHS, ``size`` pixels high, left to right from ``origin``."""
        x0, y0 = origin
        for k, ch in enumerate(letters):
            for (ax, ay), (bx, by) in GLYPHS.get(ch, ()):
                dx = x0 + k * size * 0.9
                self.polyline(
                    [
                        (dx + ax * size * 0.7, y0 + ay * size),
                        (dx + bx * size * 0.7, y0 + by * size),
                    ],
                    color,
                    False,
                )

    def show(self) -> None:
        for item, segs, cols in zip(self.items, self._segments, self._colors):
            if segs:
                flat = np.concatenate(segs)
                pos = np.zeros((len(flat), 3), dtype=np.float32)
                pos[:, :2] = flat
                item.setData(pos=pos, color=np.concatenate(cols).astype(np.float32))
                item.setVisible(True)
            else:
                item.setVisible(False)
