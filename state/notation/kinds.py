"""The built-in kinds of block, one ``KindSpec`` entry each (fields: ``registry.KindSpec``).

The matrices come from transforms/; a kind's own value checks say what is wrong in the
student's words, before any matrix is computed. Titles, nouns and messages are English
literals; their Czech is in the translation catalogue.
"""

from __future__ import annotations

import math

import numpy as np

from state.i18n import N_
from state.notation.messages import _t
from state.notation.numbers import _short
from state.notation.registry import KindSpec, Variant, register_kind
from transforms import euler, matrices2d, matrices3d, quaternion
from transforms.errors import SingularMatrixError

# ---- shared pieces ----------------------------------------------------------------------------


def _pretty(rows: list[list[str]]) -> str:
    widths = [max(len(r[c]) for r in rows) for c in range(len(rows[0]))]
    lines = []
    for i, row in enumerate(rows):
        left, right = ("⎡", "⎤") if i == 0 else ("⎣", "⎦") if i == len(rows) - 1 else ("⎢", "⎥")
        cells = "  ".join(cell.ljust(w) for cell, w in zip(row, widths))
        lines.append(f"{left}{cells}{right}")
    return "\n".join(lines)


def _m(text: str) -> str:
    """A tooltip matrix from "a b; c d" (a "·" inside a cell prints as a space: "cos·a")."""
    return _pretty([row.split() for row in text.strip().split(";")]).replace("·", " ")


def _negated(b) -> tuple[float, ...]:
    return tuple(-x for x in b.params)


def _angle_negated(b) -> tuple[float, ...]:
    return (-b.params[0], *b.params[1:])


def _transposed(b) -> np.ndarray:
    # A rotation's inverse is its transpose.
    return b.forward_matrix.T.copy()


def _moved(b, params: tuple[float, ...], inverted: bool | None = None):
    """``b`` with other values (and no expressions): a step of an interpolation."""
    inverted = b.inverted if inverted is None else inverted
    return type(b)(b.kind, params, b.dim, inverted, b.enabled, None, b.seq)


def _all_times(b, t: float):
    return _moved(b, tuple(t * x for x in b.params))


def _angle_times(b, t: float):
    return _moved(b, (t * b.params[0], *b.params[1:]))


def _embed3(r: np.ndarray) -> np.ndarray:
    m = np.eye(4)
    m[:3, :3] = r
    return m


# ---- T, R, S ----------------------------------------------------------------------------------


def _translate(b) -> np.ndarray:
    if b.dim == 2:
        return matrices2d.translate2d(*b.params)
    return matrices3d.translate3d(*b.params)


register_kind(
    KindSpec(
        kind="T",
        arities={2: (("dx", "dy"),), 3: (("dx", "dy", "dz"),)},
        title_en=N_("Translate"),
        noun_en=N_("the translation"),
        forward=_translate,
        inverse_values=_negated,
        interpolate=_all_times,
        identity_at_zero=True,
        formulas={2: _m("1 0 dx; 0 1 dy; 0 0 1"), 3: _m("1 0 0 dx; 0 1 0 dy; 0 0 1 dz; 0 0 0 1")},
        examples={2: "T(1, 0)", 3: "T(1, 0, 0)"},
    )
)


def _rotate(b) -> np.ndarray:
    p = b.params
    if b.dim == 2:
        if len(p) == 1:
            return matrices2d.rotate2d(p[0])
        return matrices2d.rotate2d_about(p[0], p[1], p[2])
    point = p[4:7] if len(p) == 7 else (0.0, 0.0, 0.0)
    return matrices3d.rotate_axis(p[0], p[1:4], point)


def _rotate_check(b):
    p = b.params
    if b.dim == 3 and math.hypot(*p[1:4]) <= 1e-12:
        return 1, _t(
            "the rotation axis is the zero vector ({axis}); give a direction",
            axis=", ".join(_short(x) for x in p[1:4]),
        )
    return None


register_kind(
    KindSpec(
        kind="R",
        arities={
            2: (("a",), ("a", "px", "py")),
            3: (("a", "ax", "ay", "az"), ("a", "ax", "ay", "az", "px", "py", "pz")),
        },
        angle_params={"a"},
        title_en=N_("Rotate"),
        noun_en=N_("the rotation"),
        forward=_rotate,
        inverse_values=_angle_negated,
        check=_rotate_check,
        interpolate=_angle_times,
        identity_at_zero=True,
        variants=(Variant("Rp", {2: 3, 3: 7}, N_("Rotate about point")),),
        formulas={
            2: _m("cos·a −sin·a 0; sin·a cos·a 0; 0 0 1")
            + "\nR(a, px, py) = T(px, py) · R(a) · T(−px, −py)",
            3: "R(a, ax, ay, az) = cos a·I + (1 − cos a)·u·uᵀ + sin a·[u]ₓ,  u = (ax, ay, az)/|…|"
            "\nR(a, ax, ay, az, px, py, pz) = T(p) · R(a, u) · T(−p)",
        },
        examples={2: "R(30deg)", 3: "R(30deg, 0, 0, 1)"},
    )
)


def _scale(b) -> np.ndarray:
    p = b.params
    if b.dim == 3:
        return matrices3d.scale3d(*p)
    return matrices2d.scale2d(p[0], p[0]) if len(p) == 1 else matrices2d.scale2d(*p)


def _scale_inverse_values(b) -> tuple[float, ...]:
    if any(x == 0 for x in b.params):
        space = "the plane" if b.dim == 2 else "space"
        raise SingularMatrixError(f"a zero scale factor flattens {space}")
    return tuple(1.0 / x for x in b.params)


def _scale_check(b):
    if b.inverted and any(x == 0 for x in b.params):
        return None, _t(
            "{block} has no inverse: a zero scale factor flattens the plane"
            if b.dim == 2
            else "{block} has no inverse: a zero scale factor flattens space",
            block=b.plain,
        )
    return None


def _scale_interpolate(b, t: float):
    # Factors grow from 1. A negative factor would pass through 0 on the way, where an
    # inverted scale has no matrix, so that one grows its inverse's factors instead.
    p = b.params
    if b.inverted and any(x < 0 for x in p):
        return _moved(b, tuple(1 + t * (1 / x - 1) for x in p), inverted=False)
    return _moved(b, tuple(1 + t * (x - 1) for x in p))


register_kind(
    KindSpec(
        kind="S",
        arities={2: (("sx", "sy"), ("k",)), 3: (("sx", "sy", "sz"),)},
        title_en=N_("Scale"),
        noun_en=N_("the scaling"),
        forward=_scale,
        inverse_values=_scale_inverse_values,
        check=_scale_check,
        interpolate=_scale_interpolate,
        formulas={
            2: _m("sx 0 0; 0 sy 0; 0 0 1") + "\nS(k) = S(k, k)",
            3: _m("sx 0 0 0; 0 sy 0 0; 0 0 sz 0; 0 0 0 1"),
        },
        examples={2: "S(2, 1)", 3: "S(2, 1, 1)"},
    )
)

# ---- the other 2D kinds -----------------------------------------------------------------------


def _shear_check(b):
    p = b.params
    if b.inverted and abs(1 - p[0] * p[1]) <= 1e-12:
        return None, _t(
            "{block} has no inverse: shx·shy = 1, so the plane collapses onto a line",
            block=b.plain,
        )
    return None


def _shear_interpolate(b, t: float):
    # An inverted shear with shx·shy > 1 would cross shx·shy = 1 (no inverse) on the way
    # from 0: that one interpolates its matrix instead.
    if b.inverted and b.params[0] * b.params[1] > 1:
        return None
    return _all_times(b, t)


register_kind(
    KindSpec(
        kind="Sh",
        arities={2: (("shx", "shy"),)},
        title_en=N_("Shear"),
        noun_en=N_("the shear"),
        latex="S_H",
        forward=lambda b: matrices2d.shear2d(*b.params),
        # No closed form: the inverse of a shear in both directions is no shear (erratum 2).
        check=_shear_check,
        interpolate=_shear_interpolate,
        identity_at_zero=True,
        formulas={2: _m("1 shx 0; shy 1 0; 0 0 1") + "\nx' = x + shx·y,  y' = y + shy·x"},
        examples={2: "Sh(1, 0)"},
    )
)

register_kind(
    KindSpec(
        kind="Ref",
        arities={2: (("a",),)},
        angle_params={"a"},
        title_en=N_("Reflect"),
        noun_en=N_("the reflection"),
        latex=r"\mathrm{Ref}",
        forward=lambda b: matrices2d.reflect2d(b.params[0]),
        inverse=lambda b: b.forward_matrix,  # a mirror undoes itself
        formulas={
            2: _m("cos·2a sin·2a 0; sin·2a −cos·2a 0; 0 0 1")
            + "\nmirror about the line through the origin at angle a from +x"
        },
        examples={2: "Ref(0deg)"},
    )
)


def _general(b) -> np.ndarray:
    if b.dim == 2:
        return matrices2d.affine2d(*b.params)
    return np.vstack([np.array(b.params, dtype=float).reshape(3, 4), [0.0, 0.0, 0.0, 1.0]])


register_kind(
    KindSpec(
        kind="M",
        arities={2: (tuple("abcdef"),), 3: (tuple("abcdefghijkl"),)},
        title_en=N_("General affine matrix"),
        noun_en=N_("the matrix"),
        forward=_general,
        formulas={
            2: _m("a b c; d e f; 0 0 1"),
            3: _m("a b c d; e f g h; i j k l; 0 0 0 1"),
        },
        examples={2: "M(1, 0, 0, 0, 1, 0)", 3: "M(1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0)"},
    )
)

# ---- the 3D kinds -----------------------------------------------------------------------------


def _about_axis(kind, fn, title_en, latex, formula) -> KindSpec:
    return KindSpec(
        kind=kind,
        arities={3: (("a",),)},
        angle_params={"a"},
        title_en=title_en,
        noun_en=N_("the rotation"),
        latex=latex,
        forward=lambda b: fn(b.params[0]),
        inverse_values=_angle_negated,
        interpolate=_angle_times,
        identity_at_zero=True,
        formulas={3: _m(formula)},
        examples={3: f"{kind}(30deg)"},
    )


register_kind(
    _about_axis(
        "Rx",
        matrices3d.rotate_x,
        N_("Rotate about X"),
        "R_x",
        "1 0 0 0; 0 cos·a −sin·a 0; 0 sin·a cos·a 0; 0 0 0 1",
    )
)
register_kind(
    _about_axis(
        "Ry",
        matrices3d.rotate_y,
        N_("Rotate about Y"),
        "R_y",
        "cos·a 0 sin·a 0; 0 1 0 0; −sin·a 0 cos·a 0; 0 0 0 1",
    )
)
register_kind(
    _about_axis(
        "Rz",
        matrices3d.rotate_z,
        N_("Rotate about Z"),
        "R_z",
        "cos·a −sin·a 0 0; sin·a cos·a 0 0; 0 0 1 0; 0 0 0 1",
    )
)


def _along_axis(kind, fn, names, title_en, latex, formula) -> KindSpec:
    # The lecture's S_HX, S_HY, S_HZ: a shear that changes one coordinate only, so the
    # opposite shear undoes it.
    return KindSpec(
        kind=kind,
        arities={3: (names,)},
        title_en=title_en,
        noun_en=N_("the shear"),
        latex=latex,
        forward=lambda b: fn(*b.params),
        inverse_values=_negated,
        interpolate=_all_times,
        identity_at_zero=True,
        formulas={3: _m(formula)},
        examples={3: f"{kind}(1, 0)"},
    )


register_kind(
    _along_axis(
        "ShX",
        matrices3d.shear_x,
        ("hy", "hz"),
        N_("Shear along X (S_HX)"),
        "S_{HX}",
        "1 hy hz 0; 0 1 0 0; 0 0 1 0; 0 0 0 1",
    )
)
register_kind(
    _along_axis(
        "ShY",
        matrices3d.shear_y,
        ("hx", "hz"),
        N_("Shear along Y (S_HY)"),
        "S_{HY}",
        "1 0 0 0; hx 1 hz 0; 0 0 1 0; 0 0 0 1",
    )
)
register_kind(
    _along_axis(
        "ShZ",
        matrices3d.shear_z,
        ("hx", "hy"),
        N_("Shear along Z (S_HZ)"),
        "S_{HZ}",
        "1 0 0 0; 0 1 0 0; hx hy 1 0; 0 0 0 1",
    )
)


def _quaternion_check(b):
    if math.hypot(*b.params) <= 1e-12:
        return None, _t(
            "{block} is the zero quaternion, which is no rotation; give a nonzero (w, x, y, z)",
            block=b.plain,
        )
    return None


def _slerp(b, t: float):
    q = quaternion.normalize(np.array(b.params))
    qt = quaternion.slerp(quaternion.identity(), q, t)
    return _moved(b, tuple(float(x) for x in qt))


register_kind(
    KindSpec(
        kind="Q",
        arities={3: (("w", "x", "y", "z"),)},
        title_en=N_("Rotate by a quaternion"),
        noun_en=N_("the quaternion rotation"),
        # Stored as written; the matrix is the normalised quaternion's.
        forward=lambda b: quaternion.to_matrix4(quaternion.normalize(np.array(b.params))),
        inverse=_transposed,
        check=_quaternion_check,
        interpolate=_slerp,
        formulas={
            3: _pretty(
                [
                    ["1 − 2(y² + z²)", "2(xy − wz)", "2(xz + wy)"],
                    ["2(xy + wz)", "1 − 2(x² + z²)", "2(yz − wx)"],
                    ["2(xz − wy)", "2(yz + wx)", "1 − 2(x² + y²)"],
                ]
            )
            + "\nq = w + xi + yj + zk, normalised first"
        },
        examples={3: "Q(1, 0, 0, 0)"},
    )
)

register_kind(
    KindSpec(
        kind="E",
        arities={3: (("a", "b", "c"),)},
        angle_params={"a", "b", "c"},
        title_en=N_("Euler angles"),
        noun_en=N_("the rotation by Euler angles"),
        takes_sequence=True,
        forward=lambda b: _embed3(euler.euler_to_matrix(b.seq, np.array(b.params))),
        inverse=_transposed,
        interpolate=_all_times,
        identity_at_zero=True,
        formulas={
            3: "E(ZYX, a, b, c) = Rz(a) · Ry(b) · Rx(c)   (upper case: intrinsic, rotating axes)"
            "\nE(zyx, a, b, c) = Rx(c) · Ry(b) · Rz(a)   (lower case: extrinsic, fixed axes)"
        },
        examples={3: "E(ZYX, 30deg, 20deg, 10deg)"},
    )
)
