"""What the interpolation view shows: four objects between two key orientations, each one's
angular speed over t, and the path of each object's nose on its sphere.

Computed once per pair of keys and shortest-path switch (``transforms.interpolation`` does the
mathematics); :meth:`Interpolation.matrices` is what one animation frame asks for.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from state import i18n
from state.i18n import N_
from transforms import interpolation as I
from transforms import quaternion as Q
from transforms.errors import TransformError

METHODS = I.METHODS
METHOD_TITLES = {
    "slerp": N_("SLERP"),
    "nlerp": N_("nlerp"),
    "matrix": N_("matrix lerp"),
    "euler": N_("Euler lerp"),
}
#: Samples of t for the speed plot and the paths: 0, 0.01, ..., 1.
SAMPLES = 101
#: The marks on each path: every tenth sample (t = 0, 0.1, ..., 1), spaced as the object moves.
MARK_EVERY = 10
NOSE = np.array([1.0, 0.0, 0.0])


@dataclass(frozen=True)
class Note:
    template: str
    fields: tuple[tuple[str, str], ...] = ()

    def __str__(self) -> str:
        return i18n.tr(self.template, **dict(self.fields))

    @property
    def message(self) -> str:
        return self.template.format(**dict(self.fields))


def _deg(x: float) -> str:
    return f"{math.degrees(x):.1f}"


class Interpolation:
    """The interpolation between the unit keys q0 and q1 (``shortest``: flip q1 if q0·q1 < 0)."""

    def __init__(self, q0, q1, shortest: bool = True) -> None:
        self.q0 = Q.normalize(q0)
        self.q1 = Q.normalize(q1)
        self.shortest = bool(shortest)
        self.dot = float(self.q0 @ self.q1)
        self.flipped = self.shortest and self.dot < 0.0
        # The two arcs between the orientations: 2·θ and 360° − 2·θ, θ the 4D half angle.
        half = math.acos(max(-1.0, min(1.0, abs(self.dot))))
        self.short_angle = 2.0 * half
        self.long_angle = 2.0 * math.pi - self.short_angle
        takes_long = self.dot < 0.0 and not self.shortest
        self.slerp_angle = self.long_angle if takes_long else self.short_angle
        self.ts = np.linspace(0.0, 1.0, SAMPLES)
        self.paths: dict[str, np.ndarray] = {}
        self.speeds: dict[str, np.ndarray] = {}
        for method in METHODS:
            mats = I.sample(method, self.q0, self.q1, self.ts, self.shortest)
            self.paths[method] = mats @ NOSE
            speeds = I.speeds_of_samples(mats, self.ts, nearest=method == "matrix")
            self.speeds[method] = np.degrees(speeds)  # degrees per unit of t
        self.speed_t = 0.5 * (self.ts[1:] + self.ts[:-1])

    def _matrix(self, method: str, t: float) -> np.ndarray | None:
        try:
            return I.interpolate(method, self.q0, self.q1, t, self.shortest)
        except TransformError:
            return None  # nlerp through the zero quaternion: no orientation there

    def matrices(self, t: float) -> dict[str, np.ndarray | None]:
        """The 3x3 matrix of every method at ``t`` (None where it has none)."""
        return {method: self._matrix(method, t) for method in METHODS}

    def slerp_quaternion(self, t: float) -> np.ndarray:
        if self.shortest:
            return Q.slerp(self.q0, self.q1, t)
        return Q.slerp_unflipped(self.q0, self.q1, t)

    def determinant(self, t: float) -> float:
        """det of the matrix lerp at t: 1 for a rotation; less means the object shrank."""
        return float(np.linalg.det(self._matrix("matrix", t)))

    def notes(self, t: float) -> tuple[Note, ...]:
        out = []
        dot = f"{self.dot:.3f}"
        short, long = _deg(self.short_angle), _deg(self.long_angle)
        if t < 0.0:
            out.append(
                Note(
                    N_("t = {t} < 0: the interpolation extrapolates back beyond key 1"),
                    (("t", f"{t:g}"),),
                )
            )
        elif t > 1.0:
            out.append(
                Note(
                    N_("t = {t} > 1: the interpolation extrapolates on beyond key 2"),
                    (("t", f"{t:g}"),),
                )
            )
        fields = (("dot", dot), ("short", short), ("long", long))
        if self.dot < 0.0 and self.shortest:
            out.append(
                Note(
                    N_(
                        "q₁·q₂ = {dot} < 0: the shortest path uses −q₂ (the same orientation), "
                        "so SLERP turns {short}° instead of {long}°"
                    ),
                    fields,
                )
            )
        elif self.dot < 0.0:
            out.append(
                Note(
                    N_(
                        "q₁·q₂ = {dot} < 0 and the shortest path is off: SLERP and nlerp turn "
                        "the long way round, {long}° instead of {short}°"
                    ),
                    fields,
                )
            )
        else:
            out.append(
                Note(
                    N_("q₁·q₂ = {dot} ≥ 0: the formula already turns the short way, {short}°"),
                    (("dot", dot), ("short", short)),
                )
            )
        if not self.shortest and self.dot <= -1.0 + 1e-12:
            out.append(
                Note(
                    N_(
                        "the keys are q and −q without the shortest path: nlerp passes through the "
                        "zero quaternion at t = 0.5"
                    )
                )
            )
        return tuple(out)
