"""``transformlab quat "<expression>"``: a quaternion calculator on the command line.

    transformlab quat "R(120, 1, 1, 1)"                    ½ + ½i + ½j + ½k, its axis, angle, matrix
    transformlab quat "rotate(R(120, 1,1,1), V(1, 2, 3))"  the vector (3, 1, 2)
    transformlab quat "norm(Q(1, 1, 1, 1))"                 2

The language is ``state.quat_expr``'s (Q R E V, i j k, * + - /, conj inv norm normalize rotate
slerp slerp_long nlerp). The text output shows a quaternion as w + xi + yj + zk and (w, x, y, z)
with its norm, and for a unit quaternion the axis, the angle (degrees and radians) and the 3×3
matrix (column vectors); a vector (from V or rotate) as (x, y, z); a number as itself; then the
notes (extrapolation, a non-unit q in rotate, ...). ``--lang`` picks Czech or English (default:
the system's).

``--format json`` prints one object with these keys (null where they do not apply):

    expression   the input
    kind         "quaternion", "vector" or "scalar"
    quaternion   [w, x, y, z] (a vector is [0, x, y, z]; null for a scalar)
    text         "w + xi + yj + zk", full precision, readable by quat again
    norm         |q|, |v| or |s|
    unit         true for a quaternion of norm 1 (within 1e-9): a rotation
    axis         the unit axis [x, y, z] of a rotation (null for no rotation, angle 0)
    angle_deg    the angle of a rotation in [0, 180], and angle_rad in radians
    matrix       the 3×3 rotation matrix (rows), column vectors: v' = R·v
    vector       [x, y, z] of a vector result
    value        the number of a scalar result
    notes        the notes, in the chosen language

Numbers in json have full precision unless ``--decimals`` is given. Bad input exits with status
2 and one line on stderr that names the column ("transformlab quat: column 7: ..."); never a
traceback.
"""

from __future__ import annotations

import argparse
import math
import sys

import numpy as np

from cli import SUMMARIES
from state import i18n
from state.formatting import format_matrix, format_number, format_quaternion, format_vector
from state.notation import NotationError
from state.quat_expr import Result, evaluate
from transforms.errors import TransformError

PROG = "transformlab quat"
FORMATS = ("text", "json")
EXIT_OK, EXIT_INTERNAL, EXIT_BAD_INPUT = 0, 1, 2

_DESCRIPTION = (
    "Evaluate a quaternion expression: Q(w, x, y, z), R(angle, ax, ay, az), E(SEQ, a, b, c), "
    "V(x, y, z), i, j, k, numbers; * (Hamilton product) + - /; conj, inv, norm, normalize, "
    "rotate(q, v), slerp(q, r, t), slerp_long(q, r, t), nlerp(q, r, t)."
)
_EPILOG = """examples:
  transformlab quat "R(120, 1, 1, 1)"
  transformlab quat "rotate(R(120, 1, 1, 1), V(1, 2, 3))"
  transformlab quat "Q(1, 1, 1, 1) * conj(Q(1, 1, 1, 1))"
  transformlab quat "inv(Q(1, 1, 1, 1))" --format json
  transformlab quat "slerp(Q(1, 0, 0, 0), R(90, 0, 0, 1), 0.5)" --lang cs
  transformlab quat -- "-i * j"          (an expression that starts with '-' goes after --)
"""


class CliError(Exception):
    """Bad input found by the command line itself (not by the expression language)."""


# ---- arguments ------------------------------------------------------------------------------


def _configure(p: argparse.ArgumentParser) -> argparse.ArgumentParser:
    p.add_argument("expression", help='a quaternion expression, e.g. "R(120, 1, 1, 1)"')
    p.add_argument("--format", choices=FORMATS, default="text", help="output format")
    p.add_argument(
        "--decimals",
        type=int,
        default=None,
        metavar="N",
        help="decimals of inexact numbers (default 3; json: full precision)",
    )
    p.add_argument(
        "--angle-unit",
        choices=("deg", "rad"),
        default="deg",
        help="unit of an angle written as a bare number (default deg)",
    )
    # SUPPRESS: "transformlab --lang cs quat ..." keeps the value given before the command.
    p.add_argument(
        "--lang",
        choices=i18n.LANGUAGES,
        default=argparse.SUPPRESS,
        help="language (default: the system's)",
    )

    def one_line_error(message: str):
        # argparse prints usage plus the message; the contract of this command is one line.
        if "expression" in message and "required" in message:
            message += " (an expression that starts with '-' goes after --: quat -- \"-i\")"
        sys.stderr.write(f"{PROG}: {message}\n")
        raise SystemExit(EXIT_BAD_INPUT)

    p.error = one_line_error
    p.set_defaults(func=run)
    return p


def add_parser(subparsers) -> argparse.ArgumentParser:
    """Register the "quat" sub-command on an argparse subparsers object."""
    p = subparsers.add_parser(
        "quat",
        help=SUMMARIES["quat"],
        description=_DESCRIPTION,
        epilog=_EPILOG,
        formatter_class=argparse.RawDescriptionHelpFormatter,
    )
    return _configure(p)


def main(argv: list[str] | None = None) -> int:
    """Run with a parser of its own; ``argv`` may start with "quat" or not."""
    argv = list(sys.argv[1:] if argv is None else argv)
    if argv and argv[0] == "quat":
        argv = argv[1:]
    parser = argparse.ArgumentParser(
        prog=PROG,
        description=_DESCRIPTION,
        epilog=_EPILOG,
        formatter_class=argparse.RawDescriptionHelpFormatter,
    )
    _configure(parser)
    try:
        args = parser.parse_args(argv)
    except SystemExit as e:
        return int(e.code or 0) if not isinstance(e.code, str) else EXIT_BAD_INPUT
    return run(args)


def run(args: argparse.Namespace) -> int:
    before = i18n.language()
    i18n.set_language(getattr(args, "lang", None) or i18n.system_language())
    try:
        try:
            text = _evaluate(args)
        except (NotationError, CliError, TransformError) as e:
            _fail(str(e))
            return EXIT_BAD_INPUT
        except Exception as e:  # noqa: BLE001 - a student must never see a traceback
            _fail(
                i18n.tr(
                    "internal error ({error}); please report it", error=f"{type(e).__name__}: {e}"
                )
            )
            return EXIT_INTERNAL
        _write(text)
        return EXIT_OK
    finally:
        i18n.set_language(before)


def _fail(message: str) -> None:
    _write(f"{PROG}: {' '.join(message.split())}\n", sys.stderr)


def _write(text: str, stream=None) -> None:
    stream = stream or sys.stdout
    try:
        stream.write(text)
    except UnicodeEncodeError:
        # A console without UTF-8 (an old Windows code page): keep the numbers readable.
        enc = getattr(stream, "encoding", None) or "ascii"
        stream.write(text.encode(enc, errors="replace").decode(enc))
    stream.flush()


# ---- output ---------------------------------------------------------------------------------


def _evaluate(args: argparse.Namespace) -> str:
    if args.decimals is not None and not 0 <= args.decimals <= 15:
        raise CliError(i18n.tr("--decimals must be from 0 to 15, not {n}", n=args.decimals))
    with np.errstate(all="ignore"):
        result = evaluate(args.expression, angle_unit=args.angle_unit)
    if args.format == "json":
        import json  # only here: every millisecond of the start counts (bench/cli_startup.py)

        return json.dumps(_json(args.expression, result, args.decimals), ensure_ascii=False) + "\n"
    return "\n".join(_text(result, 3 if args.decimals is None else args.decimals)) + "\n"


def _rotation(result: Result):
    """(axis or None for no rotation, angle) of a rotation result, else None."""
    found = result.axis_angle()
    if found is None:
        return None
    axis, angle = found
    return (None if angle == 0.0 else axis), angle


def _tiny(values, decimals: int) -> bool:
    """Non-zero numbers that ``decimals`` fixed decimals would all show as 0."""
    scale = float(np.max(np.abs(np.asarray(values, dtype=float))))
    return 0.0 < scale < 0.5 * 10.0**-decimals


def _sci(x: float, decimals: int) -> str:
    return "0" if x == 0 else f"{x:.{max(decimals, 1)}e}"


def _text_number(x: float, decimals: int) -> str:
    return _sci(x, decimals) if _tiny([x], decimals) else format_number(x, decimals)


def _text_vector(v, decimals: int) -> str:
    if not _tiny(v, decimals):
        return format_vector(v, decimals)
    return "(" + ", ".join(_sci(float(c), decimals) for c in np.ravel(v)) + ")"


def _text_quaternion(q, decimals: int) -> str:
    """w + xi + yj + zk; a quaternion too small for the decimals in scientific notation, so
    that 1e-20·q is not shown as the zero quaternion."""
    if not _tiny(q, decimals):
        return format_quaternion(q, decimals)
    w, *v = (float(c) for c in np.ravel(q))
    text = _sci(w, decimals)
    for c, unit in zip(v, "ijk"):
        text += f" {'-' if c < 0 else '+'} {_sci(abs(c), decimals)}{unit}"
    return text


def _text(result: Result, decimals: int) -> list[str]:
    def num(x: float) -> str:
        return _text_number(x, decimals)

    tr = i18n.tr
    lines: list[str] = []
    q = result.value
    if result.kind == "scalar":
        lines.append(num(result.scalar))
    elif result.kind == "vector":
        lines.append(tr("v = {v}", v=_text_vector(result.vector, decimals)))
        lines.append(tr("as a quaternion: {q}", q=_text_quaternion(q, decimals)))
        lines.append(tr("|v| = {norm}", norm=num(result.norm)))
    else:
        lines.append(f"q = {_text_quaternion(q, decimals)}")
        lines.append(tr("(w, x, y, z) = {q}", q=_text_vector(q, decimals)))
        rotation = _rotation(result)
        if rotation is None:
            lines.append(
                tr(
                    "|q| = {norm}: not a unit quaternion, so no rotation by itself (normalize it "
                    "for one)",
                    norm=num(result.norm),
                )
            )
        else:
            axis, angle = rotation
            lines.append(
                tr("|q| = {norm}: a unit quaternion, so a rotation", norm=num(result.norm))
            )
            if axis is None:
                lines.append(tr("axis = any (no rotation)"))
            else:
                lines.append(tr("axis = {axis}", axis=format_vector(axis, decimals)))
            lines.append(
                tr("angle = {deg}° ({rad} rad)", deg=num(math.degrees(angle)), rad=num(angle))
            )
            lines.append(tr("matrix (column vectors, v' = R·v):"))
            lines.append(format_matrix(result.matrix(), "text", decimals, exact=True))
    for note in _notes(result):
        lines.append(tr("note: {note}", note=note))
    return lines


def _notes(result: Result) -> list[str]:
    notes = [str(n) for n in result.notes]
    if _rotation(result) is not None and result.value[0] < 0:
        notes.append(i18n.tr("w < 0: −q is the same rotation; the axis and angle are those of −q"))
    return notes


def _clean(x: float, decimals: int | None, scale: float | None = None) -> float | None:
    """``x`` for json: rounded to ``decimals``, or with float noise snapped away.

    ``scale`` is the size of the numbers ``x`` comes with (the largest component of its
    quaternion, vector or matrix; ``x`` itself alone). Noise is small against that scale:
    6.1e-17 beside a 1 (cos 90°) or 0.49999999999999994 (sin 30°) snap to 0 and ½, but
    1e-300 (the inverse of 1e300) or the components of 1e-20·q are the value itself."""
    x = float(x)
    if not math.isfinite(x):
        return None
    if decimals is not None:
        x = round(x, decimals)
    else:
        size = abs(x) if scale is None else float(scale)
        half = round(2 * x) / 2
        if abs(x - half) <= 1e-12 * min(size, 1.0):
            x = half
    return 0.0 if x == 0 else x


def _json(expression: str, result: Result, decimals: int | None) -> dict:
    def clean(values):
        if values is None:
            return None
        arr = np.asarray(values, dtype=float)
        if arr.ndim == 0:
            return _clean(arr, decimals)
        finite = np.abs(arr[np.isfinite(arr)])
        scale = float(finite.max()) if finite.size else 0.0
        return _nested(arr, decimals, scale)

    rotation = _rotation(result)
    axis, angle = rotation if rotation is not None else (None, None)
    q = result.value
    return {
        "expression": expression,
        "kind": result.kind,
        "quaternion": None if result.kind == "scalar" else clean(q),
        "text": None if result.kind == "scalar" else format_quaternion(clean(q), None, False),
        "norm": clean(result.norm),
        "unit": rotation is not None,
        "axis": clean(axis),
        "angle_deg": None if angle is None else clean(math.degrees(angle)),
        "angle_rad": None if angle is None else clean(angle),
        "matrix": clean(result.matrix()),
        "vector": clean(result.vector),
        "value": clean(result.scalar),
        "notes": _notes(result),
    }


def _nested(arr: np.ndarray, decimals: int | None, scale: float):
    if arr.ndim == 0:
        return _clean(arr, decimals, scale)
    return [_nested(v, decimals, scale) for v in arr]


if __name__ == "__main__":
    sys.exit(main())
