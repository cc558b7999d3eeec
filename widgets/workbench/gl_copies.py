"""Many placed copies of one mesh, drawn as one item: the 3D workbench's intermediate objects.

On software OpenGL (Mesa's llvmpipe, the machines this runs on headless) every pyqtgraph item
costs about a millisecond a frame whatever it draws; ten intermediate objects as ten items
were the largest part of a frame. :class:`QtMeshCopies` holds the mesh's triangles and edges
``capacity`` times in one buffer, each copy tagged with its number, and its shader places copy
k by the k-th matrix of a uniform array. So, as everywhere in the 3D views, the mesh is built
once and an edit changes only transforms (and colours): uniforms, never the buffers. A copy
that is not shown gets the zero matrix, which folds it into a point that draws nothing.

Shading is the shared view's (``widgets.common.gl_view``): the same lights in view space, the
same see-through surfaces that leave no depth, the edges drawn over the faces.
"""

from __future__ import annotations

import ctypes

import numpy as np
from PySide6 import QtOpenGL
from PySide6.QtGui import QOpenGLContext

from transforms.meshes import Mesh
from widgets.common import gl_view

__all__ = ["MAX_COPIES", "QtMeshCopies"]

#: Copies one item can hold: the uniform arrays (3 × 16 floats per copy) stay far below what
#: OpenGL 2.1 promises a vertex shader (512 components would already allow 10; Mesa has 4096).
MAX_COPIES = 16

_VERTEX = f"""
uniform mat4 u_mvp;
uniform mat4 u_model[{MAX_COPIES}];
uniform mat3 u_normal[{MAX_COPIES}];
uniform vec4 u_color[{MAX_COPIES}];
attribute vec4 a_position;
attribute vec3 a_normal;
attribute float a_copy;
varying vec4 v_color;
varying vec3 v_normal;
void main() {{
    int k = int(a_copy + 0.5);
    v_normal = normalize(u_normal[k] * a_normal);
    v_color = u_color[k];
    gl_Position = u_mvp * (u_model[k] * a_position);
}}
"""
_EDGE_VERTEX = f"""
uniform mat4 u_mvp;
uniform mat4 u_model[{MAX_COPIES}];
uniform vec4 u_edge[{MAX_COPIES}];
attribute vec4 a_position;
attribute float a_copy;
varying vec4 v_color;
void main() {{
    int k = int(a_copy + 0.5);
    v_color = u_edge[k];
    gl_Position = u_mvp * (u_model[k] * a_position);
}}
"""
_EDGE_FRAGMENT = """
#ifdef GL_ES
precision mediump float;
#endif
varying vec4 v_color;
void main() {
    gl_FragColor = v_color;
}
"""

_programs: dict[str, object] = {}


def _program(name: str, vertex: str, fragment: str):
    if name not in _programs:
        shaders = gl_view.shaders
        _programs[name] = shaders.ShaderProgram(
            name, [shaders.VertexShader(vertex), shaders.FragmentShader(fragment)]
        )
    return _programs[name]


class QtMeshCopies(gl_view._GraphicsBase):
    """Up to ``capacity`` (≤ MAX_COPIES) copies of ``mesh`` with their edges, opaque or
    see-through.

    :meth:`set_copies` places them: one 4×4 matrix (P′ = M·P), face colour and edge colour
    (RGBA, 0..1) per copy, None for a copy that is not drawn. Mesh groups with their own
    colour take the copy's colour here (the copies are the steps of a sequence).
    """

    def __init__(
        self, mesh: Mesh, capacity: int = MAX_COPIES, *, opaque: bool = True, parentItem=None
    ):
        super().__init__(parentItem=parentItem)
        self.opaque = opaque
        if not 1 <= capacity <= MAX_COPIES:
            raise ValueError(f"capacity must be 1 to {MAX_COPIES}, got {capacity}")
        self.mesh = mesh
        self.capacity = capacity
        # Flat shading: each triangle gets its own three vertices and its face's normal.
        tri = mesh.vertices[mesh.faces].reshape(-1, 3)
        normals = np.repeat(mesh.face_normals(), 3, axis=0)
        n = len(tri)
        copies = np.repeat(np.arange(capacity, dtype=np.float32), n)
        self._faces = np.hstack(
            [np.tile(tri, (capacity, 1)), np.tile(normals, (capacity, 1)), copies[:, None]]
        ).astype(np.float32)
        self._face_count = n * capacity
        edges = mesh.edge_segments().astype(np.float64)
        e = len(edges)
        ecopies = np.repeat(np.arange(capacity, dtype=np.float32), e)
        self._edges = np.hstack([np.tile(edges, (capacity, 1)), ecopies[:, None]]).astype(
            np.float32
        )
        self._edge_count = e * capacity
        self._models = np.zeros((capacity, 4, 4), dtype=np.float64)
        self._colors = np.zeros((capacity, 4), dtype=np.float32)
        self._edge_colors = np.zeros((capacity, 4), dtype=np.float32)
        self._buffers: dict[str, object] = {}
        self._vaos: dict = {}
        if not opaque:
            self.setDepthValue(100)  # after the opaque meshes, as the view's see-through ones

    # -- placing ----------------------------------------------------------------------------

    def set_copies(self, matrices, colors, edge_colors) -> None:
        """Matrices (None: not drawn), face and edge RGBA per copy; at most ``capacity``."""
        matrices = list(matrices)
        if len(matrices) > self.capacity:
            raise ValueError(f"{len(matrices)} copies, but this item holds {self.capacity}")
        self._models[:] = 0.0
        self._colors[:] = 0.0
        self._edge_colors[:] = 0.0
        for k, (m, c, e) in enumerate(zip(matrices, colors, edge_colors)):
            if m is None:
                continue
            self._models[k] = m
            self._colors[k] = c
            self._edge_colors[k] = e
        self.update()

    def matrices(self) -> np.ndarray:
        """The copies' matrices as placed (zero for a copy not drawn)."""
        return self._models.copy()

    def shown(self) -> int:
        """How many copies are drawn."""
        return int(np.count_nonzero(np.any(self._models != 0.0, axis=(1, 2))))

    # -- painting ---------------------------------------------------------------------------

    def _buffer(self, key: str, data: np.ndarray):
        vbo = self._buffers.get(key)
        if vbo is None:
            vbo = QtOpenGL.QOpenGLBuffer(QtOpenGL.QOpenGLBuffer.Type.VertexBuffer)
            vbo.create()
            vbo.bind()
            vbo.allocate(data, data.nbytes)
            vbo.release()
            self._buffers[key] = vbo
        return vbo

    def _vao(self, key, program, vbo, layout):
        ctx = id(QOpenGLContext.currentContext())
        vao = self._vaos.get((key, ctx))
        if vao is None or not vao.isCreated():
            GL = gl_view.GL
            vao = QtOpenGL.QOpenGLVertexArrayObject()
            vao.create()
            vao.bind()
            vbo.bind()
            stride = layout[-1]
            for name, size, offset in layout[:-1]:
                loc = GL.glGetAttribLocation(program, name)
                if loc == -1:
                    continue
                GL.glVertexAttribPointer(
                    loc, size, GL.GL_FLOAT, False, stride, ctypes.c_void_p(offset)
                )
                GL.glEnableVertexAttribArray(loc)
            vbo.release()
            vao.release()
            self._vaos[(key, ctx)] = vao
        return vao

    def paint(self):
        if not np.any(self._models):
            return
        GL = gl_view.GL
        view = self.view()
        context = QOpenGLContext.currentContext()
        es2 = context.hasExtension(b"GL_ARB_ES2_compatibility")
        modelview = view.currentModelView()
        mvp = np.array((view.currentProjection() * modelview).data(), dtype=np.float32)
        mv = np.array(modelview.data(), dtype=np.float64).reshape(4, 4).T
        models_gl = np.ascontiguousarray(np.transpose(self._models, (0, 2, 1)), dtype=np.float32)
        normals = np.zeros((self.capacity, 3, 3))
        for k in range(self.capacity):
            a = (mv @ self._models[k])[:3, :3]
            det = np.linalg.det(a)
            normals[k] = np.linalg.inv(a).T if abs(det) > 1e-300 else a
        normals_gl = np.ascontiguousarray(np.transpose(normals, (0, 2, 1)), dtype=np.float32)

        GL.glEnable(GL.GL_DEPTH_TEST)
        GL.glDisable(GL.GL_CULL_FACE)
        if self.opaque:
            GL.glDisable(GL.GL_BLEND)
        else:
            # See-through faces blend and leave no depth (what lies behind stays visible).
            GL.glEnable(GL.GL_BLEND)
            GL.glBlendFuncSeparate(
                GL.GL_SRC_ALPHA, GL.GL_ONE_MINUS_SRC_ALPHA, GL.GL_ONE, GL.GL_ONE_MINUS_SRC_ALPHA
            )
            GL.glDepthMask(GL.GL_FALSE)
        # Faces are pushed back a little so that the edges win the depth test.
        GL.glEnable(GL.GL_POLYGON_OFFSET_FILL)
        GL.glPolygonOffset(1.0, 1.0)
        faces = _program("transformlab-copies", _VERTEX, gl_view._LIT_FRAGMENT)
        prog = faces.program(es2_compat=es2)
        vbo = self._buffer("faces", self._faces)
        layout = (("a_position", 3, 0), ("a_normal", 3, 12), ("a_copy", 1, 24), 28)
        vao = self._vao("faces", prog, vbo, layout)
        with faces:
            GL.glUniformMatrix4fv(GL.glGetUniformLocation(prog, "u_mvp"), 1, False, mvp)
            GL.glUniformMatrix4fv(
                GL.glGetUniformLocation(prog, "u_model"), self.capacity, False, models_gl
            )
            GL.glUniformMatrix3fv(
                GL.glGetUniformLocation(prog, "u_normal"), self.capacity, False, normals_gl
            )
            GL.glUniform4fv(GL.glGetUniformLocation(prog, "u_color"), self.capacity, self._colors)
            vao.bind()
            GL.glDrawArrays(GL.GL_TRIANGLES, 0, self._face_count)
            vao.release()
        GL.glDisable(GL.GL_POLYGON_OFFSET_FILL)
        GL.glDepthMask(GL.GL_TRUE)
        if self._edge_count:
            GL.glEnable(GL.GL_BLEND)
            GL.glBlendFuncSeparate(
                GL.GL_SRC_ALPHA, GL.GL_ONE_MINUS_SRC_ALPHA, GL.GL_ONE, GL.GL_ONE_MINUS_SRC_ALPHA
            )
            edges = _program("transformlab-copy-edges", _EDGE_VERTEX, _EDGE_FRAGMENT)
            eprog = edges.program(es2_compat=es2)
            evbo = self._buffer("edges", self._edges)
            evao = self._vao("edges", eprog, evbo, (("a_position", 3, 0), ("a_copy", 1, 12), 16))
            with edges:
                GL.glUniformMatrix4fv(GL.glGetUniformLocation(eprog, "u_mvp"), 1, False, mvp)
                GL.glUniformMatrix4fv(
                    GL.glGetUniformLocation(eprog, "u_model"), self.capacity, False, models_gl
                )
                GL.glUniform4fv(
                    GL.glGetUniformLocation(eprog, "u_edge"), self.capacity, self._edge_colors
                )
                evao.bind()
                GL.glDrawArrays(GL.GL_LINES, 0, self._edge_count)
                evao.release()
        GL.glDisable(GL.GL_BLEND)
