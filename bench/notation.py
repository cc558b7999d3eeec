"""The notation's speed: a 100-block stack parsed and its matrix built, against numpy
multiplying 100 4×4 matrices, the product any stack of 100 blocks has to compute.

    python bench/notation.py       # alone (no Qt needed); bench/run.py prints the same rows

Rows: parse_stack(text).matrix for a 2D and a 3D stack of 100 blocks (every kind of the
dimension, with expressions, units, inverses and a disabled block), and Stack.matrix alone
for the parsed 3D stack (the prefix products, which views read after every edit).
"""

from __future__ import annotations

import statistics
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
if str(ROOT) not in sys.path:
    sys.path.insert(0, str(ROOT))

import numpy as np  # noqa: E402

from state.notation import parse_stack  # noqa: E402

STACK10_2D = (
    "T(3, 2) R(90deg) T(-3, -2) R(pi/6, 1, 1) S(2, 0.5)^-1 S(1.5) Sh(0.5, 0) "
    "Ref(30deg) M(1, 0.2, 0, 0, 1, 0) ~T(1, 1)"
)
STACK10_3D = (
    "T(1, 2, 3) R(60deg, 1, 1, 0) R(30deg, 0, 0, 1, 2, 0, 0)^-1 S(2, 1, 0.5) Rx(10deg) "
    "Ry(pi/8) Rz(-20deg) ShX(0.5, 0) Q(1, 0, 0, 1) E(ZYX, 30deg, 20deg, 10deg)"
)


def stack_text(ten: str, count: int = 100) -> str:
    return " ".join([ten] * (count // 10))


def _median_ms(fn, n: int) -> float:
    fn()  # warm caches
    samples = []
    for _ in range(n):
        t0 = time.perf_counter()
        fn()
        samples.append(time.perf_counter() - t0)
    return statistics.median(samples) * 1000.0


def _row(name: str, ms: float, peer_ms: float) -> str:
    text = f"{ms:.3f} ms vs {peer_ms:.3f} ms"
    return f"{name:<24}{text:<28}{f'ratio {ms / peer_ms:.1f}x':<14}goal {'(info)':<10}"


def figure_notation(n: int = 100) -> list[str]:
    rng = np.random.default_rng(1)
    mats = [rng.standard_normal((4, 4)) for _ in range(100)]

    def numpy_peer():
        m = np.eye(4)
        for b in mats:
            m = b @ m
        return m

    text2, text3 = stack_text(STACK10_2D), stack_text(STACK10_3D)
    stack3 = parse_stack(text3)
    assert len(stack3.blocks) == 100 and len(parse_stack(text2).blocks) == 100
    peer = _median_ms(numpy_peer, n)
    rows = [
        _row("notation_parse_100_2d", _median_ms(lambda: parse_stack(text2).matrix, n), peer),
        _row("notation_parse_100_3d", _median_ms(lambda: parse_stack(text3).matrix, n), peer),
        _row("notation_matrix_100_3d", _median_ms(lambda: stack3.matrix, n), peer),
    ]
    rows.append(f"    (peer: numpy, 100 4×4 matmuls in a Python loop; median of {n})")
    return rows


if __name__ == "__main__":
    print("\n".join(figure_notation()))
