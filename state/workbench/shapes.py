"""The shapes a student can put on the canvas (2D) or in the 3D view.

Vertices are cartesian, (x, y) or (x, y, z); the views label them A, B, C, ... in order. A 3D
shape's faces and edges for drawing come from ``transforms.meshes`` by the shape's name; its
vertices here are the points the mathematics (and a lesson's goal) speaks of.
The two triangles are the lecture's worked examples (erratum 5: the slides
call ABC a square, but it is a triangle).
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from state import i18n
from state.formatting import vertex_name  # noqa: F401 - where the views look for it
from state.i18n import N_


@dataclass(frozen=True)
class Shape:
    name: str
    title_en: str
    vertices: np.ndarray = field(compare=False)
    closed: bool = True

    def title(self, lang: str) -> str:
        return i18n.tr_lang(lang, self.title_en)

    @property
    def dim(self) -> int:
        return int(self.vertices.shape[1])


def _shape(name, en, pts, closed=True):
    arr = np.array(pts, dtype=float)
    arr.setflags(write=False)
    return Shape(name, en, arr, closed)


SHAPES: dict[str, Shape] = {
    s.name: s
    for s in (
        _shape(
            "triangle",
            N_("Triangle A(2,2) B(4,2) C(2,3)"),
            [(2, 2), (4, 2), (2, 3)],
        ),
        _shape(
            "triangle_shear",
            N_("Triangle A(0,0) B(2,0) C(0,2)"),
            [(0, 0), (2, 0), (0, 2)],
        ),
        _shape("square", N_("Unit square"), [(0, 0), (1, 0), (1, 1), (0, 1)]),
        # An F has no symmetry, so every mirror image and rotation of it is distinguishable.
        _shape(
            "letter_f",
            N_("Letter F"),
            [
                (0, 0),
                (0.5, 0),
                (0.5, 1),
                (1.2, 1),
                (1.2, 1.5),
                (0.5, 1.5),
                (0.5, 2),
                (1.5, 2),
                (1.5, 2.5),
                (0, 2.5),
            ],
        ),
        _shape(
            "house",
            N_("House"),
            [(0, 0), (2, 0), (2, 1.5), (1, 2.5), (0, 1.5)],
        ),
    )
}

SHAPES_3D: dict[str, Shape] = {
    s.name: s
    for s in (
        _shape(
            "cube",
            N_("Unit cube"),
            [(x, y, z) for z in (0, 1) for y in (0, 1) for x in (0, 1)],
        ),
    )
}

DEFAULT_SHAPE = "triangle"
DEFAULT_SHAPES = {2: "triangle", 3: "cube"}


def shapes_for(dim: int) -> dict[str, Shape]:
    return SHAPES if dim == 2 else SHAPES_3D


def get_shape(name: str, dim: int = 2) -> Shape:
    shapes = shapes_for(dim)
    try:
        return shapes[name]
    except KeyError:
        known = ", ".join(shapes)
        raise ValueError(f"unknown shape {name!r}; known shapes: {known}") from None
