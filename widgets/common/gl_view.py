"""The one OpenGL view of the 3D labs: pyqtgraph's GLViewWidget rendering a ``state.camera``.

The camera is view state the caller keeps (``camera_changed`` tells it about every change the
user makes; ``set_camera`` shows one). The widget overrides pyqtgraph's ``viewMatrix`` and
``projectionMatrix`` so pyqtgraph's own azimuth/elevation orbit is never used: it clamps at the
poles and jumps when a new drag starts elsewhere (pyqtgraph #2843), and its
``rotationMethod='quaternion'`` breaks the grid items (#3629, #3634).

Mouse: left drag orbits (Shoemake's arcball), right or middle drag or Shift+left pans, the
wheel zooms. Keys: see :meth:`QtGLView.shortcut_rows`.

Meshes (``transforms.meshes``) become items once; poses change item transforms only
(:meth:`QtMeshItem.set_matrix`), and a camera move changes nothing but two matrices.

Without OpenGL (the offscreen platform, a broken driver) a lab shows :class:`QtNoOpenGL`
instead; :func:`opengl_available` says which. Creating a GLViewWidget on the offscreen
platform prints warnings and its grabs come back empty, so never do it there.
"""

from __future__ import annotations

import gc
import logging
import math
from collections.abc import Callable
from dataclasses import replace

import numpy as np
from PySide6.QtCore import QEvent, QPointF, QRectF, QSize, Qt, Signal
from PySide6.QtGui import (
    QColor,
    QFont,
    QFontMetricsF,
    QGuiApplication,
    QImage,
    QMatrix4x4,
    QOffscreenSurface,
    QOpenGLContext,
    QPainter,
    QVector3D,
)
from PySide6.QtWidgets import QLabel, QSizePolicy, QVBoxLayout, QWidget

from state import i18n
from state.camera import Camera, CameraDrag, CameraError
from state.i18n import tr
from transforms.meshes import Mesh, arrow_matrix, combine, cone, grid_segments
from widgets import style

try:  # PyOpenGL is a dependency, but a broken libGL must not take the whole app down
    import pyqtgraph.opengl as gl
    from OpenGL import GL
    from pyqtgraph.opengl import shaders

    _IMPORT_ERROR = ""
    _GLBase = gl.GLViewWidget
    _MeshBase = gl.GLMeshItem
    _LineBase = gl.GLLinePlotItem
    from pyqtgraph.opengl.GLGraphicsItem import GLGraphicsItem as _GraphicsBase
    from PySide6 import QtOpenGL
except Exception as exc:  # noqa: BLE001 - any failure to load GL means "no OpenGL"
    gl = GL = shaders = None
    _IMPORT_ERROR = f"{type(exc).__name__}: {exc}"
    _GLBase = QWidget
    _MeshBase = _LineBase = _GraphicsBase = object

__all__ = [
    "QtGLView",
    "QtMeshItem",
    "QtNoOpenGL",
    "from_qmatrix",
    "opengl_available",
    "qmatrix",
]

log = logging.getLogger(__name__)

i18n.register(
    {
        "3D view": "3D pohled",
        "Drag to orbit, right-drag or Shift+drag to pan, wheel to zoom; "
        "keys 1, 3, 7 and 0 choose a view.": "Táhněte pro otáčení, pravým tlačítkem nebo "
        "s Shiftem pro posun, kolečkem pro přiblížení; klávesy 1, 3, 7 a 0 volí pohled.",
        "This view needs OpenGL, which is not available here: {reason}.": "Tento pohled "
        "potřebuje OpenGL, které tu není k dispozici: {reason}.",
        "Run TransformLab on a desktop, or without a screen under Xvfb with Mesa: "
        "xvfb-run -a python app.py": "Spusťte TransformLab na ploše, nebo bez obrazovky pod "
        "Xvfb s Mesou: xvfb-run -a python app.py",
        "no Qt application is running": "neběží žádná aplikace Qt",
        "the Qt platform “{name}” has no OpenGL": "platforma Qt „{name}“ nemá OpenGL",
        "PyOpenGL could not be loaded ({error})": "PyOpenGL nelze načíst ({error})",
        "no OpenGL context could be created": "nelze vytvořit kontext OpenGL",
        "OpenGL {version} is too old (2.1 or newer is needed)": "OpenGL {version} je příliš "
        "staré (je potřeba 2.1 nebo novější)",
        "Orbit the view": "Otáčet pohledem",
        "Pan the view": "Posouvat pohled",
        "Zoom": "Přiblížit / oddálit",
        "Front view (again: back)": "Pohled zepředu (znovu: zezadu)",
        "Right view (again: left)": "Pohled zprava (znovu: zleva)",
        "Top view (again: bottom)": "Pohled shora (znovu: zdola)",
        "Isometric view": "Izometrický pohled",
        "Perspective / orthographic": "Perspektiva / pravoúhlé promítání",
        "Zoom in / out": "Přiblížit / oddálit",
        "Turn the view by 15°": "Otočit pohled o 15°",
        "Reset the view": "Výchozí pohled",
        "Cancel the drag": "Zrušit tažení",
        "Left drag": "Tažení levým",
        "Right or middle drag, Shift+left drag": "Tažení pravým nebo prostředním, Shift+levým",
        "Wheel": "Kolečko",
        "Arrows": "Šipky",
    }
)

#: One arrow key turns the view by this much.
TURN_STEP = math.radians(15.0)
#: One wheel notch or +/- key changes the distance by this factor.
ZOOM_STEP = 1.2

AXIS_COLORS = {
    "x": style.COLORS["frame_x"],
    "y": style.COLORS["frame_y"],
    "z": style.COLORS["frame_z"],
}

# Pressing a preset key again shows the opposite side (Ctrl+digit switches labs).
_PRESET_KEYS = {
    Qt.Key.Key_1: ("front", "back"),
    Qt.Key.Key_3: ("right", "left"),
    Qt.Key.Key_7: ("top", "bottom"),
    Qt.Key.Key_0: ("isometric", "isometric"),
}

_opengl_cache: dict[str, tuple[bool, str]] = {}


def opengl_available() -> tuple[bool, str]:
    """(True, "") when a GL view can work here, else (False, a reason for the student).

    False on the offscreen and minimal platforms (no OpenGL at all), when PyOpenGL cannot be
    loaded, or when no OpenGL 2.1 context can be created. Needs a QGuiApplication.
    """
    if QGuiApplication.instance() is None:
        return False, tr("no Qt application is running")
    platform = QGuiApplication.platformName()
    if platform in ("offscreen", "minimal"):
        return False, tr("the Qt platform “{name}” has no OpenGL", name=platform)
    if _IMPORT_ERROR:
        return False, tr("PyOpenGL could not be loaded ({error})", error=_IMPORT_ERROR)
    if platform not in _opengl_cache:
        _opengl_cache[platform] = _probe_context()
    return _opengl_cache[platform]


def _probe_context() -> tuple[bool, str]:
    context = QOpenGLContext()
    if not context.create():
        return False, tr("no OpenGL context could be created")
    surface = QOffscreenSurface()
    surface.setFormat(context.format())
    surface.create()
    try:
        if not context.makeCurrent(surface):
            return False, tr("no OpenGL context could be created")
        version = context.format().version()
        context.doneCurrent()
    finally:
        surface.destroy()
    if not context.isOpenGLES() and tuple(version) < (2, 1):
        return False, tr(
            "OpenGL {version} is too old (2.1 or newer is needed)",
            version=f"{version[0]}.{version[1]}",
        )
    return True, ""


class QtNoOpenGL(QWidget):
    """What a 3D lab shows in place of its view when there is no OpenGL."""

    def __init__(self, reason: str, parent: QWidget | None = None):
        super().__init__(parent)
        self.setObjectName("noOpenGL")
        self.reason = reason
        label = QLabel(
            tr("This view needs OpenGL, which is not available here: {reason}.", reason=reason)
            + "\n\n"
            + tr(
                "Run TransformLab on a desktop, or without a screen under Xvfb with Mesa: "
                "xvfb-run -a python app.py"
            )
        )
        label.setObjectName("noOpenGLText")
        label.setWordWrap(True)
        label.setAlignment(Qt.AlignmentFlag.AlignCenter)
        label.setTextInteractionFlags(Qt.TextInteractionFlag.TextSelectableByMouse)
        self.setAccessibleName(label.text())
        layout = QVBoxLayout(self)
        layout.addStretch(1)
        layout.addWidget(label)
        layout.addStretch(1)
        self.label = label
        self.setSizePolicy(QSizePolicy.Policy.Expanding, QSizePolicy.Policy.Expanding)


# --------------------------------------------------------------------------------------------
# Matrices


def qmatrix(m) -> QMatrix4x4:
    """A numpy 4x4 (column vectors, m[row, col]) as a QMatrix4x4 that maps points the same way.

    QMatrix4x4's 16-number constructor takes the entries row by row, so the numpy matrix is
    passed as it is written, not transposed (Qt stores columns internally, GLM too).
    """
    a = np.asarray(m, dtype=np.float64)
    if a.shape != (4, 4) or not np.all(np.isfinite(a)):
        raise ValueError("expected a 4x4 matrix of finite numbers")
    return QMatrix4x4(*a.ravel().tolist())


def from_qmatrix(m: QMatrix4x4) -> np.ndarray:
    """A QMatrix4x4 as a numpy 4x4, m[row, col]."""
    return np.array([[m[r, c] for c in range(4)] for r in range(4)], dtype=np.float64)


def _rgba(color) -> tuple[float, float, float, float]:
    """An RGBA tuple (0..1) from a QColor, a colour name / #hex, or 3-4 numbers in 0..1."""
    if isinstance(color, (str, QColor)):
        c = QColor(color)
        if not c.isValid():
            raise ValueError(f"not a colour: {color!r}")
        return c.getRgbF()
    values = tuple(float(v) for v in color)
    if len(values) == 3:
        values += (1.0,)
    if len(values) != 4:
        raise ValueError(f"a colour is 3 or 4 numbers in 0..1, got {color!r}")
    return values


# --------------------------------------------------------------------------------------------
# Items

# Lit from the upper left and a little from the front, in view space, so every side a student
# turns towards the camera is lit and no two sides of a box look the same. A weak light from
# the lower right keeps the shadow side from going black.
_LIT_VERTEX = """
uniform mat4 u_mvp;
uniform mat3 u_normal;
attribute vec4 a_position;
attribute vec3 a_normal;
attribute vec4 a_color;
varying vec4 v_color;
varying vec3 v_normal;
void main() {
    v_normal = normalize(u_normal * a_normal);
    v_color = a_color;
    gl_Position = u_mvp * a_position;
}
"""
_LIT_FRAGMENT = """
#ifdef GL_ES
precision mediump float;
#endif
varying vec4 v_color;
varying vec3 v_normal;
void main() {
    vec3 n = normalize(v_normal);
    float key = max(dot(n, normalize(vec3(-0.45, 0.6, 0.65))), 0.0);
    float fill = max(dot(n, normalize(vec3(0.5, -0.4, 0.3))), 0.0);
    vec3 rgb = v_color.rgb * (0.38 + 0.55 * key + 0.2 * fill);
    gl_FragColor = vec4(min(rgb, vec3(1.0)), v_color.a);
}
"""
_lit_program = None


def _lit_shader():
    global _lit_program
    if _lit_program is None:
        _lit_program = shaders.ShaderProgram(
            "transformlab-lit",
            [shaders.VertexShader(_LIT_VERTEX), shaders.FragmentShader(_LIT_FRAGMENT)],
        )
    return _lit_program


def _face_options(opaque: bool) -> dict:
    # Faces are pushed back a little in depth so that the edge lines drawn on them win the
    # depth test everywhere (no stitching).
    opts = {
        GL.GL_DEPTH_TEST: True,
        GL.GL_CULL_FACE: False,
        GL.GL_POLYGON_OFFSET_FILL: True,
        "glPolygonOffset": (1.0, 1.0),
    }
    if opaque:
        opts[GL.GL_BLEND] = False
    else:
        # A see-through surface leaves no depth, so what lies behind it stays visible (the
        # item also paints after the opaque ones; QtMeshItem.paint turns writes back on).
        opts["glDepthMask"] = (GL.GL_FALSE,)
        opts[GL.GL_BLEND] = True
        opts["glBlendFuncSeparate"] = (
            GL.GL_SRC_ALPHA,
            GL.GL_ONE_MINUS_SRC_ALPHA,
            GL.GL_ONE,
            GL.GL_ONE_MINUS_SRC_ALPHA,
        )
    return opts


_GRID_OPTIONS = (
    {
        GL.GL_DEPTH_TEST: True,
        GL.GL_BLEND: True,
        GL.GL_CULL_FACE: False,
        "glBlendFunc": (GL.GL_SRC_ALPHA, GL.GL_ONE_MINUS_SRC_ALPHA),
        "glDepthMask": (GL.GL_FALSE,),
    }
    if GL is not None
    else {}
)


_locations: dict[int, dict[str, int]] = {}


def _program_locations(program) -> dict[str, int]:
    """Attribute and uniform locations of a linked program, looked up once (not every frame)."""
    key = int(program)
    locs = _locations.get(key)
    if locs is None:
        locs = {
            n: GL.glGetAttribLocation(program, n) for n in ("a_position", "a_normal", "a_color")
        }
        locs |= {n: GL.glGetUniformLocation(program, n) for n in ("u_mvp", "u_normal")}
        _locations[key] = locs
    return locs


def _upload(vbo, arr) -> None:
    if not vbo.isCreated():
        vbo.create()
    vbo.bind()
    vbo.allocate(arr, arr.nbytes)
    vbo.release()


class QtMeshItem(_MeshBase):
    """A ``transforms.meshes.Mesh`` in a GL view: shaded faces and its outline edges.

    The GPU buffers are built once; :meth:`set_matrix` moves the item without touching them.
    The outline is drawn by the item itself, right after its faces, rather than by a child
    line item: on software OpenGL every pyqtgraph item costs about a millisecond a frame
    whatever it draws, and an outline per mesh would double the scene's cost.
    """

    def __init__(
        self,
        mesh: Mesh,
        color=(0.6, 0.6, 0.6, 1.0),
        *,
        edges: bool = True,
        edge_color=None,
        edge_width: float = 1.5,
        faces: bool = True,
        shaded: bool = True,
        parentItem=None,
    ):
        rgba = _rgba(color)
        fixed = any(c is not None for c in mesh.group_colors)
        md = gl.MeshData(
            vertexes=np.asarray(mesh.vertices, dtype=np.float32),
            faces=np.asarray(mesh.faces, dtype=np.uint32),
            faceColors=mesh.face_colors(rgba).astype(np.float32) if fixed else None,
        )
        super().__init__(
            parentItem=parentItem,
            meshdata=md,
            color=rgba,
            # pyqtgraph can interpolate normals only with per-vertex colours; a mesh with
            # coloured groups is drawn flat (its groups are flat parts anyway).
            smooth=mesh.smooth and not fixed,
            drawFaces=faces,
            shader=_lit_shader() if shaded else None,
            glOptions=_face_options(rgba[3] >= 1.0),
        )
        self.mesh = mesh
        self._fixed_colors = fixed
        if rgba[3] < 1.0:
            self.setDepthValue(100)  # after the opaque meshes, before outlines and grid
        self._edge_pos = mesh.edge_segments() if edges and len(mesh.edges) else None
        if edge_color is None:
            # A dark shade of the face: it outlines as well as black and is quieter on
            # curved things with many edges (a ring's rims).
            edge_color = (*(0.3 * c for c in rgba[:3]), 1.0) if faces else rgba
        self._edge_color = _rgba(edge_color)
        self._edge_width = float(edge_width)
        self._edge_vbo = QtOpenGL.QOpenGLBuffer(QtOpenGL.QOpenGLBuffer.Type.VertexBuffer)
        self._edges_uploaded = False
        self._vaos: dict = {}

    @property
    def has_edges(self) -> bool:
        return self._edge_pos is not None

    def set_matrix(self, matrix) -> None:
        """Place the mesh by a 4x4 matrix (column vectors, P' = M·P), relative to its parent."""
        self.setTransform(qmatrix(matrix))

    def matrix(self) -> np.ndarray:
        return from_qmatrix(self.transform())

    def set_color(self, color) -> None:
        """A new colour for the faces outside coloured groups."""
        rgba = _rgba(color)
        if self._fixed_colors:
            self.opts["meshdata"].setFaceColors(self.mesh.face_colors(rgba).astype(np.float32))
            self.meshDataChanged()
        self.setColor(rgba)

    def set_edge_color(self, color) -> None:
        self._edge_color = _rgba(color)
        self.update()

    def upload_edges(self) -> None:
        _upload(self._edge_vbo, self._edge_pos)
        self._edges_uploaded = True

    def paint(self):
        # GLMeshItem.paint, leaner: vertex arrays recorded once in a VAO per program (so a
        # frame makes a handful of GL calls per mesh, not twenty), and the outline drawn here.
        self.setupGLState()
        if dirty := self.parseMeshData():
            self.upload_vertex_buffers(dirty)
            self._vaos.clear()
        if self._edge_pos is not None and not self._edges_uploaded:
            self.upload_edges()
        view = self.view()
        modelview = view.currentModelView()
        mvp = np.array((view.currentProjection() * modelview).data(), dtype=np.float32)
        context = QOpenGLContext.currentContext()
        if self.opts["drawFaces"] and self.vertexes is not None:
            self._paint_faces(mvp, modelview, context)
            GL.glDepthMask(GL.GL_TRUE)  # a see-through surface turned it off
        if self._edge_pos is not None:
            batch = getattr(view, "_outline_batch", None)
            if batch is None:  # in a plain GLViewWidget: draw the outline now
                _OutlinePass.draw(context, [(mvp, self)])
            else:
                batch.append((mvp, self))

    def _vao(self, key, record):
        # A VAO belongs to one context (unlike buffers, it is not shared between views): one
        # per context, recorded again when Qt has destroyed it with its context.
        key = (key, id(QOpenGLContext.currentContext()))
        vao = self._vaos.get(key)
        if vao is None or not vao.isCreated():
            vao = QtOpenGL.QOpenGLVertexArrayObject()
            vao.create()
            vao.bind()
            record()
            vao.release()
            self._vaos[key] = vao
        return vao

    def _record_faces(self, locs) -> None:
        arrays = (
            ("a_position", self.m_vbo_position, 3),
            ("a_normal", self.m_vbo_normal if self.normals is not None else None, 3),
            ("a_color", self.m_vbo_color if self.colors is not None else None, 4),
        )
        for name, vbo, size in arrays:
            if (loc := locs[name]) != -1 and vbo is not None:
                vbo.bind()
                GL.glVertexAttribPointer(loc, size, GL.GL_FLOAT, False, 0, None)
                GL.glEnableVertexAttribArray(loc)
                vbo.release()
        if self.faces is not None:
            self.m_ibo_faces.bind()  # the element buffer is part of the VAO: left bound

    def _paint_faces(self, mvp, modelview, context) -> None:
        shader = self.shader()
        program = shader.program(es2_compat=context.hasExtension(b"GL_ARB_ES2_compatibility"))
        locs = _program_locations(program)
        vao = self._vao(int(program), lambda: self._record_faces(locs))
        # Constant attributes are context state, not VAO state: set them every frame.
        if self.normals is None and locs["a_normal"] != -1:
            GL.glVertexAttrib3f(locs["a_normal"], 0, 0, 1)
        if self.colors is None and locs["a_color"] != -1:
            color = self.opts["color"]
            GL.glVertexAttrib4f(
                locs["a_color"], *(color.getRgbF() if isinstance(color, QColor) else color)
            )
        vao.bind()
        with shader:
            GL.glUniformMatrix4fv(locs["u_mvp"], 1, False, mvp)
            if locs["u_normal"] != -1:
                normal = np.array(modelview.normalMatrix().data(), dtype=np.float32)
                GL.glUniformMatrix3fv(locs["u_normal"], 1, False, normal)
            if self.faces is None:
                GL.glDrawArrays(GL.GL_TRIANGLES, 0, int(np.prod(self.vertexes.shape[:-1])))
            else:
                GL.glDrawElements(GL.GL_TRIANGLES, self.faces.size, GL.GL_UNSIGNED_INT, None)
        vao.release()

    def _record_edges(self) -> None:
        self._edge_vbo.bind()
        GL.glVertexAttribPointer(0, 3, GL.GL_FLOAT, False, 0, None)
        GL.glEnableVertexAttribArray(0)
        self._edge_vbo.release()


class _OutlinePass(_GraphicsBase):
    """Draws the outlines of every QtMeshItem of a view in one go, after all faces.

    Each mesh item queues (its mvp, itself) while it paints its faces; this item, painted
    after them, sets the line state and the program once and then needs four GL calls per
    outline instead of fifteen, which is most of what an outline costs on software OpenGL.
    """

    def __init__(self):
        super().__init__()
        self.setDepthValue(400)  # after the meshes, before the grid and the labels

    def paint(self):
        view = self.view()
        batch = getattr(view, "_outline_batch", None)
        if batch:
            self.draw(QOpenGLContext.currentContext(), batch)
            batch.clear()

    @staticmethod
    def draw(context, batch) -> None:
        program = gl.GLLinePlotItem.getShaderProgram()  # a_position at 0, a_color at 1
        u_mvp = _program_locations(program)["u_mvp"]
        GL.glEnable(GL.GL_DEPTH_TEST)
        GL.glDepthMask(GL.GL_TRUE)
        GL.glEnable(GL.GL_BLEND)
        GL.glBlendFuncSeparate(
            GL.GL_SRC_ALPHA, GL.GL_ONE_MINUS_SRC_ALPHA, GL.GL_ONE, GL.GL_ONE_MINUS_SRC_ALPHA
        )
        smooth = not context.isOpenGLES()
        if smooth:
            GL.glEnable(GL.GL_LINE_SMOOTH)
        wide = _wide_lines(context)
        width = None
        GL.glUseProgram(program)
        for mvp, item in batch:
            vao = item._vao("edges", item._record_edges)
            if wide and item._edge_width != width:
                width = item._edge_width
                GL.glLineWidth(width)
            vao.bind()
            GL.glVertexAttrib4f(1, *item._edge_color)
            GL.glUniformMatrix4fv(u_mvp, 1, False, mvp)
            GL.glDrawArrays(GL.GL_LINES, 0, len(item._edge_pos))
        vao.release()
        GL.glUseProgram(0)
        if smooth:
            GL.glDisable(GL.GL_LINE_SMOOTH)
        GL.glDisable(GL.GL_BLEND)
        if wide:
            GL.glLineWidth(1.0)


def _wide_lines(context) -> bool:
    # A forward-compatible core profile rejects any line width but 1.
    fmt = context.format()
    return not (
        fmt.profile() == fmt.OpenGLContextProfile.CoreProfile
        and not fmt.testOption(fmt.FormatOption.DeprecatedFunctions)
    )


def _framebuffer_painter(view) -> QPainter:
    """A QPainter on the view's current framebuffer.

    ``QPainter(view)`` would do on screen, but while a parent is grabbed (``grab()``,
    screenshots, File → Export) Qt redirects a widget's painters to the picture and then draws
    the GL frame over it, so the overlay and the labels vanished from every export.
    """
    dpr = view.devicePixelRatioF()
    device = QtOpenGL.QOpenGLPaintDevice(view.size() * dpr)
    device.setDevicePixelRatio(dpr)
    painter = QPainter(device)
    painter._device = device  # the device must outlive the painter
    return painter


class _LabelsItem(_GraphicsBase):
    """Texts at 3D points, painted with one QPainter after the scene (GLTextItem opens a
    painter per text, which costs a millisecond each on software OpenGL)."""

    def __init__(self, font: QFont):
        super().__init__()
        self.font = font
        self.labels: list[tuple[np.ndarray, str, QColor]] = []
        self.setDepthValue(1000)  # painted last, so no mesh hides a label

    def set_labels(self, labels) -> None:
        self.labels = [(np.asarray(p, dtype=np.float64), str(t), QColor(c)) for p, t, c in labels]
        self.update()

    def paint(self):
        view = self.view()
        if not self.labels or view is None:
            return
        rect = QRectF(view.rect())
        to_pixels = QMatrix4x4()
        to_pixels.viewport(rect.left(), rect.bottom(), rect.width(), -rect.height())
        project = to_pixels * self.mvpMatrix()
        metrics = QFontMetricsF(self.font)
        painter = _framebuffer_painter(view)
        try:
            painter.setRenderHint(QPainter.RenderHint.TextAntialiasing)
            painter.setFont(self.font)
            for pos, text, color in self.labels:
                p = project.map(QVector3D(*pos.tolist())).toPointF()
                box = metrics.tightBoundingRect(text)
                painter.setPen(color)
                painter.drawText(QPointF(p.x() - box.width() / 2, p.y() + box.height() / 2), text)
        finally:
            painter.end()


class _GridItem(_LineBase):
    """The ground grid, drawn after the meshes, depth-tested but leaving no depth behind.

    So it is hidden by what stands on the ground, shows faintly over what is below it, and
    never covers an axis: seen edge-on (the front view) the grid lines in front of the x axis
    would otherwise hide it.
    """

    def __init__(self, **kwds):
        super().__init__(glOptions=dict(_GRID_OPTIONS), **kwds)
        self.setDepthValue(500)

    def paint(self):
        try:
            super().paint()
        finally:
            GL.glDepthMask(GL.GL_TRUE)  # or the next frame's glClear keeps the old depths


def _all_items(view) -> list:
    out, todo = [], list(view.items)
    while todo:
        item = todo.pop()
        if item not in out:
            out.append(item)
            todo.extend(item.childItems())
    return out


def _scale_pixel_sizes(view, scale: float) -> Callable[[], None]:
    """Multiply what the items of ``view`` measure in screen pixels (line widths, outline
    widths, point sizes in pixel mode, label fonts) by ``scale``; returns the undo."""
    undo: list[Callable[[], None]] = []
    for item in _all_items(view):
        if isinstance(item, _LabelsItem):
            font = item.font
            bigger = QFont(font)
            bigger.setPixelSize(max(1, round(font.pixelSize() * scale)))
            item.font = bigger
            undo.append(lambda item=item, font=font: setattr(item, "font", font))
        if isinstance(item, QtMeshItem):
            width = item._edge_width
            item._edge_width = width * scale
            undo.append(lambda item=item, width=width: setattr(item, "_edge_width", width))
        if isinstance(item, gl.GLLinePlotItem):
            width = item.width
            item.width = width * scale
            undo.append(lambda item=item, width=width: setattr(item, "width", width))
        if isinstance(item, gl.GLScatterPlotItem) and item.pxMode:
            size = item.size
            if isinstance(size, np.ndarray):
                item.setData(size=size * np.float32(scale))
            else:
                item.setData(size=float(size) * scale)
            undo.append(lambda item=item, size=size: item.setData(size=size))
    return lambda: [u() for u in reversed(undo)]


# --------------------------------------------------------------------------------------------
# The view


class QtGLView(_GLBase):
    """A 3D view whose camera is a ``state.camera.Camera`` (see the module's docstring).

    ``camera_changed(Camera)`` is emitted for every change the user makes (drag, wheel, keys);
    :meth:`set_camera` shows a camera without emitting. ``home`` is the camera Home returns
    to (the starting camera unless given).
    """

    camera_changed = Signal(object)

    def __init__(
        self,
        camera: Camera | None = None,
        parent: QWidget | None = None,
        home: Camera | None = None,
    ):
        if gl is None:
            raise RuntimeError(f"OpenGL is not available: {_IMPORT_ERROR}")
        self._camera = camera or Camera()
        self._home = home or self._camera
        self._drag: CameraDrag | None = None
        self._drag_button = Qt.MouseButton.NoButton
        self._overlay: Callable[[QPainter, QSize], None] | None = None
        self._grid = None
        self._grid_spec = (10.0, 1.0)
        self._axes_length = 0.0
        super().__init__(parent)
        self.setObjectName("glView")
        self.setAccessibleName(tr("3D view"))
        self.setAccessibleDescription(
            tr(
                "Drag to orbit, right-drag or Shift+drag to pan, wheel to zoom; "
                "keys 1, 3, 7 and 0 choose a view."
            )
        )
        self.setToolTip(self.accessibleDescription())
        self.setFocusPolicy(Qt.FocusPolicy.StrongFocus)
        self.setSizePolicy(QSizePolicy.Policy.Expanding, QSizePolicy.Policy.Expanding)
        self.setMinimumSize(160, 120)
        self._apply_palette()
        self._sync_opts()
        self._outline_batch: list = []
        self._pixel_scale = 1.0  # > 1 only inside render_scaled()
        self._outline_pass = _OutlinePass()
        self.addItem(self._outline_pass)
        self._ready = True

    # -- the camera ------------------------------------------------------------------------

    @property
    def camera(self) -> Camera:
        return self._camera

    def set_camera(self, camera: Camera) -> None:
        """Render ``camera`` (no ``camera_changed``: the caller knows). A drag in progress is
        dropped, so the next one starts from this camera."""
        if not isinstance(camera, Camera):
            raise TypeError(f"expected a state.camera.Camera, got {type(camera).__name__}")
        self._drag = None
        self._drag_button = Qt.MouseButton.NoButton
        if camera != self._camera:
            self._camera = camera
            self._sync_opts()
            self.update()

    @property
    def home(self) -> Camera:
        return self._home

    def set_home(self, camera: Camera) -> None:
        self._home = camera

    @property
    def drag(self) -> CameraDrag | None:
        """The drag in progress (for an overlay that draws it), or None."""
        return self._drag

    def _change(self, camera: Camera) -> None:
        if camera == self._camera:
            return
        self._camera = camera
        self._sync_opts()
        self.update()
        self.camera_changed.emit(camera)

    def _sync_opts(self) -> None:
        # Items and helpers of pyqtgraph read these (GLScatterPlotItem's pixel sizes read the
        # horizontal fov, pixelSize() the distance); they follow the camera, never lead it.
        cam = self._camera
        self.opts["center"] = QVector3D(*cam.target)
        self.opts["distance"] = cam.distance
        aspect = max(self.width(), 1) / max(self.height(), 1)
        self.opts["fov"] = math.degrees(2.0 * math.atan(math.tan(0.5 * cam.fov) * aspect))

    def project(self, points) -> np.ndarray:
        """World points → widget pixels (x right, y down), for overlays and tests."""
        w, h = self._logical_size()
        return self._camera.project(points, w, h)

    def _logical_size(self) -> tuple[float, float]:
        # While render_scaled() draws a larger frame, overlays still work in the view's own
        # pixels (their painter is scaled up), so world points project into those.
        s = self._pixel_scale
        return max(self.width(), 1) / s, max(self.height(), 1) / s

    # pyqtgraph's hooks: the two matrices come from the camera.

    def viewMatrix(self) -> QMatrix4x4:  # noqa: N802 - pyqtgraph override
        return qmatrix(self._camera.view_matrix())

    def projectionMatrix(self, region, viewport) -> QMatrix4x4:  # noqa: N802
        x0, y0, w, h = viewport
        p = self._camera.projection_matrix(w / h if h else 1.0)
        if tuple(region) != tuple(viewport):
            # pyqtgraph renders a sub-rectangle of the viewport (renderToArray tiles, picking):
            # stretch that rectangle's part of normalised device space over the whole of it.
            rx, ry, rw, rh = region
            left, right = (rx - x0) * 2.0 / w - 1.0, (rx + rw - x0) * 2.0 / w - 1.0
            bottom, top = (ry - y0) * 2.0 / h - 1.0, (ry + rh - y0) * 2.0 / h - 1.0
            s = np.eye(4)
            s[0, 0], s[0, 3] = 2.0 / (right - left), -(right + left) / (right - left)
            s[1, 1], s[1, 3] = 2.0 / (top - bottom), -(top + bottom) / (top - bottom)
            p = s @ p
        return qmatrix(p)

    def cameraPosition(self) -> QVector3D:  # noqa: N802
        return QVector3D(*self._camera.eye.tolist())

    def setCameraPosition(
        self, pos=None, distance=None, elevation=None, azimuth=None, rotation=None
    ):  # noqa: N802
        """Only ``pos`` (the target) and ``distance``: the orientation is the Camera's."""
        if elevation is not None or azimuth is not None or rotation is not None:
            raise TypeError(
                "QtGLView has no azimuth/elevation/rotation; give it a state.camera.Camera "
                "with set_camera()"
            )
        cam = self._camera
        fields = {}
        if pos is not None:
            xyz = (pos.x(), pos.y(), pos.z()) if isinstance(pos, QVector3D) else pos
            fields["target"] = tuple(float(c) for c in xyz)
        if distance is not None:
            fields["distance"] = distance
        if fields:
            self._change(replace(cam, **fields))

    def setCameraParams(self, **kwds):  # noqa: N802
        unknown = set(kwds) - {"center", "distance"}
        if unknown:
            raise TypeError(
                f"QtGLView's camera is a state.camera.Camera; cannot set {sorted(unknown)}"
            )
        self.setCameraPosition(pos=kwds.get("center"), distance=kwds.get("distance"))

    def cameraParams(self):  # noqa: N802
        return {
            "center": self.opts["center"],
            "distance": self.opts["distance"],
            "fov": self.opts["fov"],
        }

    def orbit(self, azim, elev):
        """Turn by degrees about the view's axes (pyqtgraph's signature, the arcball's axes)."""
        self._change(self._camera.turned(math.radians(-azim), math.radians(elev)))

    def pan(self, dx, dy, dz=0.0, relative="global"):
        """``global``: move the target by (dx, dy, dz); ``view``: follow the mouse by pixels."""
        if relative == "global":
            t = np.asarray(self._camera.target) + (dx, dy, dz)
            self.setCameraPosition(pos=tuple(t.tolist()))
        else:
            self._change(self._camera.panned(dx, dy, max(self.height(), 1)))

    def reset(self):
        # GLViewMixin.__init__ calls reset() to fill opts; afterwards it means Home.
        super().reset()
        if getattr(self, "_ready", False):
            self._apply_palette()
            self._sync_opts()
            self._change(self._home)

    def resizeGL(self, w, h):  # noqa: N802
        super().resizeGL(w, h)
        self._sync_opts()

    # -- mouse and keys --------------------------------------------------------------------

    def mousePressEvent(self, ev):  # noqa: N802
        button, mods = ev.button(), ev.modifiers()
        if button == Qt.MouseButton.LeftButton and not (
            mods & (Qt.KeyboardModifier.ShiftModifier | Qt.KeyboardModifier.ControlModifier)
        ):
            mode = "orbit"
        elif button in (
            Qt.MouseButton.LeftButton,
            Qt.MouseButton.RightButton,
            Qt.MouseButton.MiddleButton,
        ):
            mode = "pan"
        else:
            ev.ignore()
            return
        pos = ev.position()
        try:
            self._drag = CameraDrag(
                self._camera, max(self.width(), 1), max(self.height(), 1), pos.x(), pos.y(), mode
            )
        except CameraError as exc:
            log.warning("no camera drag: %s", exc)
            return
        self._drag_button = button
        ev.accept()

    def mouseMoveEvent(self, ev):  # noqa: N802
        if self._drag is None:
            ev.ignore()
            return
        if not ev.buttons() & self._drag_button:  # the release went elsewhere
            self._end_drag()
            return
        pos = ev.position()
        self._change(self._drag.move(pos.x(), pos.y()))
        ev.accept()

    def mouseReleaseEvent(self, ev):  # noqa: N802
        if self._drag is not None and ev.button() == self._drag_button:
            pos = ev.position()
            self._change(self._drag.move(pos.x(), pos.y()))
            self._end_drag()
            ev.accept()

    def _end_drag(self) -> None:
        if self._drag is not None:
            self._drag.end()
        self._drag = None
        self._drag_button = Qt.MouseButton.NoButton
        self.update()

    def wheelEvent(self, ev):  # noqa: N802
        delta = ev.angleDelta().y() or ev.angleDelta().x()
        if delta:
            self._change(self._camera.zoomed(ZOOM_STEP ** (-delta / 120.0)))
        ev.accept()

    def keyPressEvent(self, ev):  # noqa: N802
        key = ev.key()
        cam = self._camera
        if key == Qt.Key.Key_Escape and self._drag is not None:
            self._change(self._drag.cancel())
            self._end_drag()
        elif key in _PRESET_KEYS and not ev.modifiers() & Qt.KeyboardModifier.ControlModifier:
            first, second = _PRESET_KEYS[key]
            target = cam.with_preset(first)
            if np.allclose(target.orientation, cam.orientation, atol=1e-9):
                target = cam.with_preset(second)
            self._change(target)
        elif key in (Qt.Key.Key_P, Qt.Key.Key_5):
            self._change(cam.toggled_projection())
        elif key in (Qt.Key.Key_Plus, Qt.Key.Key_Equal):
            self._change(cam.zoomed(1.0 / ZOOM_STEP))
        elif key in (Qt.Key.Key_Minus, Qt.Key.Key_Underscore):
            self._change(cam.zoomed(ZOOM_STEP))
        elif key == Qt.Key.Key_Left:
            self._change(cam.turned(right=-TURN_STEP))
        elif key == Qt.Key.Key_Right:
            self._change(cam.turned(right=TURN_STEP))
        elif key == Qt.Key.Key_Up:
            self._change(cam.turned(up=-TURN_STEP))
        elif key == Qt.Key.Key_Down:
            self._change(cam.turned(up=TURN_STEP))
        elif key == Qt.Key.Key_Home:
            self._change(self._home)
        else:
            ev.ignore()
            return
        ev.accept()

    def keyReleaseEvent(self, ev):  # noqa: N802
        ev.ignore()  # pyqtgraph's key timer would orbit with azimuth/elevation

    def shortcut_rows(self) -> list[tuple[str, str]]:
        """(what, keys) rows for Help → Keyboard shortcuts."""
        return [
            (tr("Orbit the view"), tr("Left drag")),
            (tr("Pan the view"), tr("Right or middle drag, Shift+left drag")),
            (tr("Zoom"), tr("Wheel")),
            (tr("Front view (again: back)"), "1"),
            (tr("Right view (again: left)"), "3"),
            (tr("Top view (again: bottom)"), "7"),
            (tr("Isometric view"), "0"),
            (tr("Perspective / orthographic"), "P, 5"),
            (tr("Zoom in / out"), "+, −"),
            (tr("Turn the view by 15°"), tr("Arrows")),
            (tr("Reset the view"), "Home"),
            (tr("Cancel the drag"), "Esc"),
        ]

    # -- painting --------------------------------------------------------------------------

    def set_overlay(self, paint: Callable[[QPainter, QSize], None] | None) -> None:
        """``paint(painter, size)`` draws over the 3D scene after every frame (None: nothing).

        The painter works in widget pixels (x right, y down); :meth:`project` maps world
        points there.
        """
        self._overlay = paint
        self.update()

    def paint(self, *, region, viewport, useItemNames=False):  # noqa: N803
        self._outline_batch.clear()  # what an interrupted frame left
        super().paint(region=region, viewport=viewport, useItemNames=useItemNames)

    def clear(self):
        super().clear()
        self.addItem(self._outline_pass)

    def paintGL(self):  # noqa: N802
        # No cyclic garbage collection while this view's context is current: pyqtgraph's items
        # and their views hold each other in cycles, and a dropped GL view collected in the
        # middle of this frame would make its own context current to clean up and leave this
        # frame with none (errors for every item, then a crash in the driver).
        collecting = gc.isenabled()
        gc.disable()
        try:
            super().paintGL()
            if self._overlay is not None:
                self._paint_overlay()
        finally:
            if collecting:
                gc.enable()

    def _paint_overlay(self) -> None:
        painter = _framebuffer_painter(self)
        try:
            painter.setRenderHint(QPainter.RenderHint.Antialiasing)
            s = self._pixel_scale
            painter.scale(s, s)
            w, h = self._logical_size()
            self._overlay(painter, QSize(round(w), round(h)))
        except Exception:  # an overlay bug must not stop the 3D view from painting
            log.exception("the overlay of the 3D view failed")
        finally:
            painter.end()

    def render_scaled(self, scale: float) -> QImage:
        """A frame of the view ``scale`` times as many pixels wide and high, drawn as a screen
        of that pixel density would draw it: labels, overlays, line widths and point sizes
        grow with it, so the picture is the screen's, only sharper.

        Hand-outs print a 3D view as this image at the printer's resolution, because OpenGL
        has no vector form a PDF could hold. The view is resized for the one frame (its
        framebuffer follows) and put back; the layout around it never sees it.
        """
        scale = max(float(scale), 1.0)
        if scale == 1.0 or not self.isVisible():
            return self.grabFramebuffer()
        size = self.size()
        undo = _scale_pixel_sizes(self, scale)
        self._pixel_scale = scale
        try:
            # A visible widget gets its resize event (and a framebuffer of the new size) at
            # once; grabFramebuffer() then renders a frame of its own into it.
            self.resize(round(size.width() * scale), round(size.height() * scale))
            image = self.grabFramebuffer()
        finally:
            self._pixel_scale = 1.0
            undo()
            self.resize(size)
        return image

    def smallest_label_px(self) -> float:
        """The pixel size of the smallest text the view draws over its scene (0: none)."""
        sizes = [
            item.font.pixelSize()
            for item in _all_items(self)
            if isinstance(item, _LabelsItem) and item.visible() and item.labels
        ]
        return float(min(sizes)) if sizes else 0.0

    def changeEvent(self, ev):  # noqa: N802
        if ev.type() == QEvent.Type.PaletteChange:
            self._apply_palette()
        super().changeEvent(ev)

    def _apply_palette(self) -> None:
        dark = style.is_dark(self.palette())
        self.setBackgroundColor((26, 26, 30) if dark else (250, 250, 251))
        if self._grid is not None:
            self._grid.setData(color=self._grid_color())

    def _grid_color(self) -> tuple[float, float, float, float]:
        return (0.8, 0.8, 0.84, 0.25) if style.is_dark(self.palette()) else (0.2, 0.2, 0.24, 0.2)

    # -- scene helpers ---------------------------------------------------------------------

    def add_grid(self, size: float = 10.0, spacing: float = 1.0):
        """The ground grid: the xy-plane, ``size`` wide, centred on the origin (one item)."""
        self._grid_spec = (float(size), float(spacing))
        grid = _GridItem(
            pos=grid_segments(size, spacing, self._axes_length).astype(np.float32),
            mode="lines",
            color=self._grid_color(),
            width=1.0,
            antialias=True,
        )
        if self._grid is not None:
            self.removeItem(self._grid)
        self.addItem(grid)
        self._grid = grid
        return grid

    def add_axes(self, length: float = 1.5, labels: bool = True) -> list:
        """The world axes x, y, z from the origin: red, green and blue arrows, labelled.

        Three items whatever the axes: the heads (one mesh), the shafts (one line item, of a
        fixed pixel width: a cylinder thin enough to look like an axis breaks up in a small
        view) and the labels.
        """
        self._axes_length = float(length)
        if self._grid is not None:  # open the grid where the axes lie
            self._grid.setData(
                pos=grid_segments(*self._grid_spec, self._axes_length).astype(np.float32)
            )
        head_length = 0.1 * length
        head = cone(0.035 * length, head_length)
        axes = np.eye(3)
        colors = [_rgba(AXIS_COLORS[n]) for n in "xyz"]
        heads = combine(
            [
                (
                    head.transformed(
                        arrow_matrix(a * (length - head_length), a * head_length, head_length)
                    ),
                    n,
                    c,
                )
                for a, n, c in zip(axes, "xyz", colors)
            ],
            name="axis heads",
        )
        items = [self.add_mesh(heads, colors[0], edges=False)]
        shafts = gl.GLLinePlotItem(
            pos=np.concatenate([[np.zeros(3), a * (length - 0.5 * head_length)] for a in axes]),
            color=np.repeat(np.array(colors, dtype=np.float32), 2, axis=0),
            mode="lines",
            width=2.5,
            antialias=True,
            glOptions="translucent",
        )
        self.addItem(shafts)
        items.append(shafts)
        if labels:
            text = self.add_labels(
                [(a * length * 1.1, n, AXIS_COLORS[n]) for a, n in zip(axes, "xyz")]
            )
            items.append(text)
        return items

    def add_labels(self, labels, pixel_size: int = 15, bold: bool = True):
        """Texts centred on 3D points, drawn over the scene: ``labels`` are (point, text,
        colour) triples. Returns the item; ``item.set_labels(...)`` changes them."""
        font = QFont(self.font())
        font.setPixelSize(pixel_size)
        font.setBold(bold)
        item = _LabelsItem(font)
        item.set_labels(labels)
        self.addItem(item)
        return item

    def add_mesh(
        self,
        mesh: Mesh,
        color=(0.6, 0.6, 0.6, 1.0),
        *,
        matrix=None,
        edges: bool = True,
        edge_color=None,
        edge_width: float = 1.5,
        faces: bool = True,
        shaded: bool = True,
        parent=None,
    ) -> QtMeshItem:
        """Add a mesh (built once); place it later with ``item.set_matrix(M)``.

        ``color`` as a QColor, a name or #hex, or RGB(A) in 0..1 (alpha < 1 blends);
        groups of the mesh with their own colour keep it. ``edges`` draws its outline,
        ``faces=False`` only the outline (a wireframe, in ``color`` unless ``edge_color``).
        ``parent``: an item whose transform this one rides on (a gimbal's rings).
        """
        item = QtMeshItem(
            mesh,
            color,
            edges=edges,
            edge_color=edge_color,
            edge_width=edge_width,
            faces=faces,
            shaded=shaded,
            parentItem=parent,
        )
        if matrix is not None:
            item.set_matrix(matrix)
        if parent is None:
            self.addItem(item)
        return item
