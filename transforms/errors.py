"""Errors raised by transforms/, and the input checks that raise them.

The checks are shared by every module of transforms/ so that all bad input is reported the
same way: a short sentence a student can act on, naming the parameter and, for arrays, the
entry ("entry (row 1, column 2) of the matrix is NaN").
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from numbers import Real

import numpy as np

__all__ = [
    "Reason",
    "SingularMatrixError",
    "TransformError",
    "finite_matrix",
    "finite_points",
    "finite_scalar",
    "finite_vector",
]

_AXES = "xyzw"


class Reason(str):
    """An English sentence that keeps its template and fields, so that the layer above can
    word it in another language (transforms/ itself knows only English).

    ``Reason("the scale factor {name} is 0", name="sx")`` is the string "the scale factor sx
    is 0" with ``template`` and ``fields``. A field may be a Reason itself (translated too),
    or a tuple of parts written one after another ("−row 0 + 2·row 1"); anything else is
    printed as it is.
    """

    template: str
    fields: dict[str, object]

    def __new__(cls, template: str, /, **fields):
        self = super().__new__(cls, template.format(**{k: _text(v) for k, v in fields.items()}))
        self.template = template
        self.fields = fields
        return self

    def __reduce__(self):
        return (_reason, (self.template, self.fields))


def _reason(template: str, fields: dict) -> Reason:
    return Reason(template, **fields)


def _text(value) -> str:
    if isinstance(value, tuple):
        return "".join(_text(v) for v in value)
    return str(value)


class TransformError(ValueError):
    """Bad input to a transformation, with a message meant for the student; ``reason`` is
    the message (a :class:`Reason` where it can be put into other languages)."""

    def __init__(self, reason: str):
        super().__init__(reason)
        self.reason = reason


class SingularMatrixError(TransformError):
    """The matrix has no inverse; ``reason`` says why in words."""


def _bad_value_word(x: float) -> str:
    return "NaN (not a number)" if math.isnan(x) else "infinite"


def finite_scalar(value, name: str) -> float:
    """``value`` as a finite float, or TransformError naming ``name``."""
    if isinstance(value, (str, bytes)) or isinstance(value, complex):
        raise TransformError(f"{name} must be a real number, got {value!r}")
    if isinstance(value, np.ndarray):
        if value.shape != ():
            raise TransformError(f"{name} must be a single number, got an array of {value.shape}")
        value = value.item()
    if not isinstance(value, Real):
        try:
            value = float(value)
        except (TypeError, ValueError):
            raise TransformError(f"{name} must be a real number, got {value!r}") from None
    x = float(value)
    if not math.isfinite(x):
        raise TransformError(f"{name} is {_bad_value_word(x)}; give a finite number")
    return x


def _as_float_array(value, name: str) -> np.ndarray:
    if isinstance(value, (str, bytes)):
        raise TransformError(f"{name} must be numbers, got the text {value!r}")
    try:
        raw = np.asarray(value)
    except (TypeError, ValueError):
        raise TransformError(f"{name} must be a regular array of numbers") from None
    if raw.dtype == object:
        raise TransformError(f"{name} must be a regular array of numbers (rows of equal length)")
    if np.iscomplexobj(raw):
        raise TransformError(f"{name} must be real numbers, got complex ones")
    try:
        # np.array (not asarray) so the result never shares memory with the caller's data.
        return np.array(raw, dtype=np.float64)
    except (TypeError, ValueError):
        raise TransformError(f"{name} must be numbers, got {raw.dtype}") from None


def finite_vector(value, name: str, size: int | Sequence[int]) -> np.ndarray:
    """A 1-D float64 copy of ``value`` with ``size`` finite components."""
    sizes = (size,) if isinstance(size, int) else tuple(size)
    v = _as_float_array(value, name)
    if v.ndim != 1 or v.shape[0] not in sizes:
        want = " or ".join(str(s) for s in sizes)
        got = f"{v.shape[0]}" if v.ndim == 1 else f"an array of shape {v.shape}"
        raise TransformError(f"{name} needs {want} numbers, got {got}")
    bad = np.flatnonzero(~np.isfinite(v))
    if bad.size:
        i = int(bad[0])
        comp = f"{_AXES[i]} component" if v.shape[0] <= 4 else f"component {i}"
        raise TransformError(
            f"the {comp} of {name} is {_bad_value_word(v[i])}; give a finite number"
        )
    return v


def finite_matrix(value, name: str = "the matrix", sizes: Sequence[int] = (3, 4)) -> np.ndarray:
    """A square float64 copy of ``value`` with finite entries and size in ``sizes``."""
    m = _as_float_array(value, name)
    if m.ndim != 2 or m.shape[0] != m.shape[1] or m.shape[0] not in sizes:
        kinds = {2: "2x2", 3: "3x3 (2D)", 4: "4x4 (3D)"}
        want = " or ".join(kinds.get(s, f"{s}x{s}") for s in sizes)
        raise TransformError(f"{name} must be a {want} matrix, got shape {m.shape}")
    bad = np.argwhere(~np.isfinite(m))
    if bad.size:
        r, c = (int(i) for i in bad[0])
        raise TransformError(
            f"entry (row {r}, column {c}) of {name} is {_bad_value_word(m[r, c])}; "
            "every entry must be a finite number"
        )
    return m


def finite_points(value, name: str, dim: int) -> tuple[np.ndarray, bool]:
    """``value`` as an (N, dim) float64 copy; the flag says a single (dim,) point was given."""
    p = _as_float_array(value, name)
    single = p.ndim == 1
    if single:
        p = p.reshape(1, -1)
    if p.ndim != 2 or p.shape[1] != dim:
        shape = p.shape[1:] if single else p.shape
        raise TransformError(
            f"{name} must have {dim} coordinates each (an array of shape (N, {dim})), "
            f"got shape {shape}"
        )
    bad = np.argwhere(~np.isfinite(p))
    if bad.size:
        r, c = (int(i) for i in bad[0])
        where = f"coordinate {c}" if single else f"entry (row {r}, column {c})"
        raise TransformError(
            f"{where} of {name} is {_bad_value_word(p[r, c])}; give finite numbers"
        )
    return p, single
