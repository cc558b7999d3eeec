"""The shapes a student can put on the canvas.

Vertices are cartesian (x, y); the canvas labels them A, B, C, ... in order.
The two triangles are the lecture's worked examples (erratum 5: the slides
call them "čtverec ABC", but ABC is a triangle).
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np


@dataclass(frozen=True)
class Shape:
    name: str
    title_en: str
    title_cs: str
    vertices: np.ndarray = field(compare=False)
    closed: bool = True

    def title(self, lang: str) -> str:
        return self.title_cs if lang == "cs" else self.title_en


def _shape(name, en, cs, pts, closed=True):
    arr = np.array(pts, dtype=float)
    arr.setflags(write=False)
    return Shape(name, en, cs, arr, closed)


SHAPES: dict[str, Shape] = {
    s.name: s
    for s in (
        _shape(
            "triangle",
            "Triangle A(2,2) B(4,2) C(2,3)",
            "Trojúhelník A(2,2) B(4,2) C(2,3)",
            [(2, 2), (4, 2), (2, 3)],
        ),
        _shape(
            "triangle_shear",
            "Triangle A(0,0) B(2,0) C(0,2)",
            "Trojúhelník A(0,0) B(2,0) C(0,2)",
            [(0, 0), (2, 0), (0, 2)],
        ),
        _shape("square", "Unit square", "Jednotkový čtverec", [(0, 0), (1, 0), (1, 1), (0, 1)]),
        # An F has no symmetry, so every mirror image and rotation of it is distinguishable.
        _shape(
            "letter_f",
            "Letter F",
            "Písmeno F",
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
            "House",
            "Domeček",
            [(0, 0), (2, 0), (2, 1.5), (1, 2.5), (0, 1.5)],
        ),
    )
}

DEFAULT_SHAPE = "triangle"


def vertex_name(i: int) -> str:
    """A, B, ..., Z, A1, B1, ... so any number of vertices gets a label."""
    letter = chr(ord("A") + i % 26)
    return letter if i < 26 else f"{letter}{i // 26}"


def get_shape(name: str) -> Shape:
    try:
        return SHAPES[name]
    except KeyError:
        known = ", ".join(SHAPES)
        raise ValueError(f"unknown shape {name!r}; known shapes: {known}") from None
