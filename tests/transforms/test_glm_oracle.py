"""PyGLM as an independent oracle for the matrices GLM also builds.

translate, rotate, scale and lookAt are compared in double precision (dmat4, dvec3) to 1e-12.
PyGLM builds perspective and ortho only in single precision (its wrappers convert every
argument to float), so those are compared at float32 accuracy here; their double-precision
behaviour is checked against the frustum in test_matrices3d.
"""

import math

import numpy as np
import pytest
from hypothesis import assume, given, settings
from hypothesis import strategies as st

from transforms import matrices3d as m3

glm = pytest.importorskip("glm")

FEW = settings(max_examples=150, deadline=None)
finite = st.floats(-100, 100, allow_nan=False, allow_infinity=False)
angles = st.floats(-2 * math.pi, 2 * math.pi, allow_nan=False)
vec3 = st.tuples(finite, finite, finite)


def to_np(m) -> np.ndarray:
    """GLM stores columns: m[col][row]. Index explicitly rather than trust array layout."""
    n = len(m)
    return np.array([[m[c][r] for c in range(n)] for r in range(n)], dtype=np.float64)


def test_conversion_with_a_known_translate():
    m = glm.translate(glm.dmat4(1), glm.dvec3(1, 2, 3))
    assert isinstance(m, glm.dmat4)
    M = to_np(m)
    np.testing.assert_array_equal(M[:3, 3], [1, 2, 3])
    np.testing.assert_array_equal(M[3], [0, 0, 0, 1])
    # PyGLM's buffer is column-major and numpy reads it as such, so np.array(m) is already
    # the mathematical matrix; transposing it would be wrong.
    np.testing.assert_array_equal(np.array(m), M)


@FEW
@given(vec3)
def test_translate(d):
    np.testing.assert_allclose(
        m3.translate3d(*d), to_np(glm.translate(glm.dmat4(1), glm.dvec3(*d))), rtol=0, atol=0
    )


@FEW
@given(vec3)
def test_scale(s):
    np.testing.assert_allclose(
        m3.scale3d(*s), to_np(glm.scale(glm.dmat4(1), glm.dvec3(*s))), rtol=0, atol=0
    )


@FEW
@given(angles, vec3.filter(lambda v: max(map(abs, v)) > 1e-3))
def test_rotate(angle, axis):
    ours = m3.rotate_axis(angle, axis)
    theirs = to_np(glm.rotate(glm.dmat4(1), angle, glm.dvec3(*axis)))
    np.testing.assert_allclose(ours, theirs, rtol=0, atol=1e-12)


@FEW
@given(angles, vec3.filter(lambda v: max(map(abs, v)) > 1e-3), vec3)
def test_rotate_about_a_point(angle, axis, p):
    P = glm.dvec3(*p)
    g = glm.translate(glm.dmat4(1), P)
    g = glm.rotate(g, angle, glm.dvec3(*axis))
    g = glm.translate(g, -P)
    np.testing.assert_allclose(m3.rotate_axis(angle, axis, p), to_np(g), rtol=0, atol=1e-12)


@pytest.mark.parametrize("axis_name", ["x", "y", "z"])
@given(angle=angles)
@FEW
def test_axis_rotations(axis_name, angle):
    axis = {"x": (1, 0, 0), "y": (0, 1, 0), "z": (0, 0, 1)}[axis_name]
    ours = {"x": m3.rotate_x, "y": m3.rotate_y, "z": m3.rotate_z}[axis_name](angle)
    theirs = to_np(glm.rotate(glm.dmat4(1), angle, glm.dvec3(*axis)))
    np.testing.assert_allclose(ours, theirs, rtol=0, atol=1e-15)


small = st.floats(-10, 10, allow_nan=False)
small3 = st.tuples(small, small, small)


@FEW
@given(small3, small3, small3)
def test_look_at(eye, center, up):
    e, c, u = np.array(eye), np.array(center), np.array(up)
    f = c - e
    assume(np.linalg.norm(f) > 1e-3 and np.linalg.norm(u) > 1e-3)
    # Near-parallel up vectors amplify rounding in both libraries alike; keep them apart.
    assume(np.linalg.norm(np.cross(f / np.linalg.norm(f), u / np.linalg.norm(u))) > 1e-2)
    theirs = to_np(glm.lookAt(glm.dvec3(*eye), glm.dvec3(*center), glm.dvec3(*up)))
    np.testing.assert_allclose(m3.look_at(eye, center, up), theirs, rtol=0, atol=1e-12)


def f32(x) -> float:
    return float(np.float32(x))


@FEW
@given(
    st.floats(0.05, 3.0),
    st.floats(0.1, 4.0),
    st.floats(0.01, 10.0),
    st.floats(1.5, 1000.0),
)
def test_perspective_float32(fovy, aspect, near, ratio):
    # Inputs rounded to float32 first, so that only GLM's float arithmetic differs.
    fovy, aspect, near = f32(fovy), f32(aspect), f32(near)
    far = f32(near * ratio)
    ours = m3.perspective(fovy, aspect, near, far)
    theirs = to_np(glm.perspective(fovy, aspect, near, far))
    np.testing.assert_allclose(ours, theirs, rtol=2e-6, atol=1e-6 * np.abs(ours).max())
    np.testing.assert_array_equal(ours == 0, theirs == 0)


@FEW
@given(finite, finite, finite, finite, finite, finite)
def test_orthographic_float32(l, r, b, t, n, f):
    l, r, b, t, n, f = (f32(x) for x in (l, r, b, t, n, f))
    assume(abs(r - l) > 1e-2 and abs(t - b) > 1e-2 and abs(f - n) > 1e-2)
    ours = m3.orthographic(l, r, b, t, n, f)
    theirs = to_np(glm.ortho(l, r, b, t, n, f))
    np.testing.assert_allclose(ours, theirs, rtol=1e-5, atol=1e-5 * np.abs(ours).max())
