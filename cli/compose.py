"""``transformlab compose "<stack>"``: the composed matrix of a stack, and what it does.

    transformlab compose "T(3,2) R(90deg) T(-3,-2)" --points "(2,2) (4,2) (2,3)"

prints the matrix and A' = (3, 1), B' = (3, 3), C' = (2, 1). Options add the transformed
vectors and normals, the step-by-step products, Euler angles, the quaternion and the analysis;
``--format json`` prints all of it as one JSON object for scripts.

Bad input exits with status 2 and one line on stderr that names the position
("transformlab compose: column 7: expected ')' after 2 arguments of T"); never a traceback.
"""

from __future__ import annotations

import argparse
import json
import math
import sys
from dataclasses import fields, is_dataclass

import numpy as np

from cli import SUMMARIES
from state.decomposition import factor_texts
from state.expansion import axis_runs, expanded_stack
from state.formatting import format_matrix, format_number, format_vector
from state.notation import SEQUENCES, NotationError, evaluate_expression, parse_stack
from transforms import analysis, euler, homogeneous, quaternion
from transforms.errors import TransformError

PROG = "transformlab compose"
FORMATS = ("text", "latex", "numpy", "glm", "json")
EXIT_OK, EXIT_INTERNAL, EXIT_BAD_INPUT = 0, 1, 2

_DESCRIPTION = (
    "Print the matrix of a stack of transformations written as the lecture writes the product: "
    "the rightmost block is applied first. Blocks: T R S Sh Ref M (2D), T S R Rx Ry Rz ShX ShY "
    "ShZ Q E M (3D); ^-1 inverts a block, ~ disables it."
)
_EPILOG = """examples:
  transformlab compose "T(3,2) R(90deg) T(-3,-2)" --points "(2,2) (4,2) (2,3)"
  transformlab compose "Sh(1.5,0)" --points "(0,0) (2,0) (0,2)"
  transformlab compose "S(2,1,1)" --vectors "(1,1,0)" --normals "(-1,1,0)"
  transformlab compose "Rz(30) Ry(20) Rx(10)" --euler ZYX --quat
  transformlab compose "R(pi/2, 3, 2)" --analyze --format json
  transformlab compose "R(120deg, 1,1,1, 1,2,3)" --expand --points "(2,2,3)"
"""


class CliError(Exception):
    """Bad input found by the command line itself (not by the notation)."""


# ---- arguments ------------------------------------------------------------------------------


def _configure(p: argparse.ArgumentParser) -> argparse.ArgumentParser:
    p.add_argument("stack", help='the stack, e.g. "T(3,2) R(90deg) T(-3,-2)"')
    p.add_argument(
        "--3d", dest="three_d", action="store_true", help="a 3D stack (otherwise inferred)"
    )
    p.add_argument("--points", metavar='"(x,y) ..."', help="points to transform (w = 1)")
    p.add_argument(
        "--vectors", metavar='"(x,y) ..."', help="direction vectors (w = 0: no translation)"
    )
    p.add_argument("--normals", metavar='"(x,y) ..."', help="normals, by the normal matrix (M⁻¹)ᵀ")
    p.add_argument(
        "--steps", action="store_true", help="each product in application order, block by block"
    )
    p.add_argument(
        "--expand",
        action="store_true",
        help="write every shorthand block (rotation about a point or an axis, E(...), Q(...)) "
        "as the lecture's factors",
    )
    p.add_argument(
        "--euler", metavar="SEQ", help="Euler angles of the rotation part (3D), e.g. ZYX"
    )
    p.add_argument(
        "--quat", action="store_true", help="the rotation part as a quaternion (w, x, y, z)"
    )
    p.add_argument(
        "--analyze",
        action="store_true",
        help="determinant, inverse, classification, decomposition",
    )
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

    def one_line_error(message: str):
        # argparse prints usage plus the message; the contract of this command is one line.
        sys.stderr.write(f"{PROG}: {message}\n")
        raise SystemExit(EXIT_BAD_INPUT)

    p.error = one_line_error
    p.set_defaults(func=run)
    return p


def add_parser(subparsers) -> argparse.ArgumentParser:
    """Register the "compose" sub-command (all its options) on an argparse subparsers object."""
    p = subparsers.add_parser(
        "compose",
        help=SUMMARIES["compose"],
        description=_DESCRIPTION,
        epilog=_EPILOG,
        formatter_class=argparse.RawDescriptionHelpFormatter,
    )
    return _configure(p)


def main(argv: list[str] | None = None) -> int:
    """Run with a parser of its own; ``argv`` may start with "compose" or not."""
    argv = list(sys.argv[1:] if argv is None else argv)
    if argv and argv[0] == "compose":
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
    try:
        with np.errstate(all="ignore"):
            text = _compose(args)
    except (NotationError, CliError, TransformError) as e:
        _fail(str(e))
        return EXIT_BAD_INPUT
    except Exception as e:  # noqa: BLE001 - a student must never see a traceback
        _fail(f"internal error ({type(e).__name__}: {e}); please report it")
        return EXIT_INTERNAL
    _write(text)
    return EXIT_OK


def _fail(message: str) -> None:
    line = " ".join(message.split())
    _write(f"{PROG}: {line}\n", sys.stderr)


def _write(text: str, stream=None) -> None:
    stream = stream or sys.stdout
    try:
        stream.write(text)
    except UnicodeEncodeError:
        # A console without UTF-8 (an old Windows code page): keep the numbers readable.
        enc = getattr(stream, "encoding", None) or "ascii"
        stream.write(text.encode(enc, errors="replace").decode(enc))
    stream.flush()


# ---- points ---------------------------------------------------------------------------------


def parse_points(text: str, dim: int, option: str = "--points") -> np.ndarray:
    """ "(2,2) (4,2)" or "2,2 4,2" (';' also separates) -> an (N, dim) array.

    Each coordinate is an expression of the notation (sqrt(2)/2, 2*pi ...). Errors name the
    option, the point number and the column in the option's text.
    """
    points: list[list[float]] = []
    i, n = 0, len(text)
    while i < n:
        ch = text[i]
        if ch.isspace() or ch == ";":
            i += 1
            continue
        k = len(points) + 1
        start = i
        if ch == "(":
            depth, j = 0, i
            while j < n:
                depth += text[j] == "("
                depth -= text[j] == ")"
                if depth == 0:
                    break
                j += 1
            if j >= n:
                raise CliError(
                    f"{option}, point {k}: column {n + 1}: expected ')' to close the '(' "
                    f"at column {i + 1}"
                )
            body, offset, i = text[i + 1 : j], i + 1, j + 1
        else:
            j = i
            while j < n and not (text[j].isspace() or text[j] == ";"):
                j += 1
            body, offset, i = text[i:j], i, j
        points.append(_coordinates(body, offset, dim, option, k, start))
    if not points:
        raise CliError(f'{option}: no points given; write them like "(2,2) (4,2)"')
    return np.array(points, dtype=float)


def _coordinates(body: str, offset: int, dim: int, option: str, k: int, start: int):
    parts, depth, last = [], 0, 0
    for j, ch in enumerate(body):
        depth += ch == "("
        depth -= ch == ")"
        if ch == "," and depth == 0:
            parts.append((body[last:j], last))
            last = j + 1
    parts.append((body[last:], last))
    if len(parts) != dim:
        raise CliError(
            f"{option}, point {k}: column {start + 1}: expected {dim} coordinates for a "
            f"{dim}D stack, got {len(parts)}"
        )
    values = []
    for part, at in parts:
        col0 = offset + at  # 0-based index of the part in the option text
        if not part.strip():
            raise CliError(f"{option}, point {k}: column {col0 + 1}: empty coordinate")
        try:
            values.append(evaluate_expression(part))
        except NotationError as e:
            raise CliError(f"{option}, point {k}: column {col0 + e.column}: {e.message}") from None
    return values


# ---- the rotation part ------------------------------------------------------------------------


def rotation_part(M: np.ndarray) -> tuple[np.ndarray, str | None]:
    """The 3x3 rotation of M (a 2D matrix turns about z) and a note when it had to be extracted.

    A matrix that also scales, shears or mirrors has no rotation of its own; the polar
    decomposition A = R·P gives the rotation nearest to A, which is what a student means.
    """
    d = M.shape[0] - 1
    A = np.array(M[:d, :d], dtype=float)
    det = float(np.linalg.det(A))
    scale = max(1.0, float(np.max(np.abs(A))))
    R = np.eye(3)
    if np.allclose(A.T @ A, np.eye(d), atol=1e-9) and det > 0:
        R[:d, :d] = A
        return R, None
    if abs(det) <= 1e-12 * scale**d:
        raise CliError(
            "the linear part is singular (det = 0): it flattens "
            + ("the plane" if d == 2 else "space")
            + ", so it has no rotation part"
        )
    # Polar decomposition in the matrix's own dimension, so a 2D mirror's rotation part stays
    # in the plane. A mirror is removed along the least-stretched direction (nearest rotation).
    U, s, Vt = np.linalg.svd(A)
    polar = U @ Vt  # unique for an invertible A, whatever basis the SVD picked
    if np.linalg.det(polar) < 0:
        # Remove the mirror along the least-stretched direction n: R = polar·(I − 2·n·nᵀ).
        # When several directions stretch least (a uniformly scaled mirror) the SVD's pick
        # among them is arbitrary, so n is taken from the projector onto all of them: the
        # projection of the coordinate axis it keeps best, the first of equals.
        least = Vt[np.abs(s - s[-1]) <= 1e-9 * s[0]].T
        P = least @ least.T
        keep = np.round(np.linalg.norm(P, axis=0), 9)
        n = P[:, int(np.argmax(keep))]
        n = n / np.linalg.norm(n)
        polar = polar @ (np.eye(d) - 2.0 * np.outer(n, n))
    R[:d, :d] = polar
    if det < 0:
        note = (
            "the linear part mirrors (det < 0), so it is no rotation; its rotation part is "
            "the nearest rotation R, from the polar decomposition A = R·P (the mirror stays in P)"
        )
    else:
        note = (
            "the linear part also scales or shears, so it is no rotation; its rotation part is "
            "the nearest rotation R, from the polar decomposition A = R·P (P symmetric)"
        )
    return R, note


# ---- output ---------------------------------------------------------------------------------


_EXACT_ROOTS = tuple(sign * math.sqrt(n) / 2 for n in (2, 3) for sign in (1, -1))


def _clean(x: float, decimals: int | None) -> float:
    x = float(x)
    if not math.isfinite(x):
        return x
    if decimals is not None:
        x = round(x, decimals)
    else:
        # Float noise (6.1e-17 for cos 90°, 0.49999999999999994 for sin 30°) is not information
        # a script wants: snap to the exact forms the text output shows, within 1e-12.
        for exact in (round(x), round(2 * x) / 2, *_EXACT_ROOTS):
            if abs(x - exact) <= 1e-12:
                x = float(exact)
                break
    return 0.0 if x == 0 else x


def _jsonable(obj, decimals: int | None):
    if is_dataclass(obj) and not isinstance(obj, type):
        return {f.name: _jsonable(getattr(obj, f.name), decimals) for f in fields(obj)}
    if isinstance(obj, np.ndarray):
        return _jsonable(obj.tolist(), decimals)
    if isinstance(obj, dict):
        return {k: _jsonable(v, decimals) for k, v in obj.items()}
    if isinstance(obj, (list, tuple)):
        return [_jsonable(v, decimals) for v in obj]
    if isinstance(obj, (bool, np.bool_)):
        return bool(obj)
    if isinstance(obj, (int, np.integer)):
        return int(obj)
    if isinstance(obj, (float, np.floating)):
        x = _clean(obj, decimals)
        return x if math.isfinite(x) else None
    return obj


def _names(prefix: str, count: int, letters: bool) -> list[str]:
    if letters:
        return [chr(ord("A") + i) if i < 26 else f"P{i + 1}" for i in range(count)]
    return [prefix] if count == 1 else [f"{prefix}{i + 1}" for i in range(count)]


def _deg_rad(angle: float, decimals: int, unit: str) -> str:
    deg = format_number(math.degrees(angle), decimals) + "°"
    rad = format_number(angle, decimals) + " rad"
    return f"{deg} ({rad})" if unit == "deg" else f"{rad} ({deg})"


def _product_label(stack, latex: bool) -> str:
    """The stack as the product is written, a disabled block marked with ~ as in the
    notation (it is kept but not multiplied, so it must not read as a factor of M)."""
    parts = []
    for block in reversed(stack.blocks):
        text = block.latex if latex else block.label
        parts.append(text if block.enabled else ("{\\sim}" if latex else "~") + text)
    return (r" \cdot " if latex else " · ").join(parts)


def _comment(fmt: str) -> str:
    return {"latex": "% ", "numpy": "# ", "glm": "// "}.get(fmt, "")


def _compose(args: argparse.Namespace) -> str:
    fmt = args.format
    if args.decimals is not None and not 0 <= args.decimals <= 15:
        raise CliError(f"--decimals must be from 0 to 15, not {args.decimals}")
    decimals = 3 if args.decimals is None else args.decimals
    json_decimals = args.decimals

    stack = parse_stack(args.stack, dim=3 if args.three_d else None, angle_unit=args.angle_unit)
    d = stack.dim
    M = stack.matrix
    if not np.all(np.isfinite(M)):
        raise CliError("the product overflows: some entries of the matrix are infinite")

    out: dict = {"stack": stack.to_text(), "dim": d, "matrix": M}
    notes: list[str] = []
    text: list[str] = []

    def matrix_text(m: np.ndarray) -> str:
        return format_matrix(m, "text" if fmt == "json" else fmt, decimals, exact=fmt != "glm")

    head = _product_label(stack, fmt == "latex")
    text.append(f"{_comment(fmt)}M = {head or 'I (empty stack)'}")
    text.append(matrix_text(M))

    if args.expand:
        expanded = expanded_stack(stack)
        text.append("")
        text.append("Expanded into the lecture's factors (the rightmost is applied first):")
        text.append(f"  {expanded.to_text() or 'I (empty stack)'}")
        text.append(f"  = {_product_label(expanded, fmt == 'latex') or 'I'}")
        runs = axis_runs(expanded)
        for run in runs:
            f = run.note_fields("en")
            text.append(
                f"  rotation by {f['omega']} about v = {f['v']} through P = {f['p']}: "
                f"α = {f['alpha']} (cos α = v_y/√(v_y² + v_z²)), "
                f"β = {f['beta']} (cos β = v_x/|v|)"
                + ("" if all(expanded.blocks[i].enabled for i in run.indices) else " (disabled)")
            )
        if not np.allclose(expanded.matrix, M, atol=1e-9 * max(1.0, float(np.max(np.abs(M))))):
            raise CliError("internal error: the expansion does not give the same matrix")
        out["expanded"] = expanded.to_text()

    for option, kind in (("points", "points"), ("vectors", "vectors"), ("normals", "normals")):
        raw = getattr(args, option)
        if raw is None:
            continue
        pts = parse_points(raw, d, f"--{option}")
        if kind == "points":
            moved = homogeneous.transform_points(M, pts)
            names = _names("P", len(pts), letters=True)
            title, how = "Points (w = 1): P' = M·P", "{n}' = "
        elif kind == "vectors":
            moved = homogeneous.transform_vectors(M, pts)
            names = _names("v", len(pts), letters=False)
            title, how = "Vectors (w = 0, translation ignored): v' = M·v", "{n}' = "
        else:
            try:
                moved = homogeneous.transform_normals(M, pts)
            except TransformError as e:
                raise CliError(f"--normals: {e}") from None
            names = _names("n", len(pts), letters=False)
            title, how = "Normals by the normal matrix: n' = (M⁻¹)ᵀ·n", "{n}' = "
        out[kind] = moved
        text.append("")
        text.append(title)
        for name, p, q in zip(names, pts, moved):
            arrow = how.format(n=name)
            text.append(
                f"  {name} = {format_vector(p, decimals)}  →  {arrow}{format_vector(q, decimals)}"
            )

    if args.steps:
        text.append("")
        text.append("Steps in application order (the rightmost block first):")
        prefixes = stack.prefix_matrices()
        steps = []
        for k, block in enumerate(stack.blocks, start=1):
            applied = [b.label for b in reversed(stack.blocks[:k]) if b.enabled]
            product = " · ".join(applied) or "I"
            if block.enabled:
                text.append(f"  {k}. add {block.label}: M{k} = {product}")
            else:
                text.append(f"  {k}. ~{block.label} is disabled: M{k} = M{k - 1} = {product}")
            text.append(_indent(matrix_text(prefixes[k]), "     "))
            steps.append(
                {
                    "step": k,
                    "block": block.to_text(),
                    "label": block.label,
                    "enabled": block.enabled,
                    "product": product,
                    "matrix": prefixes[k],
                }
            )
        out["steps"] = steps

    if args.euler is not None:
        seq = args.euler
        if d != 3:
            raise CliError(
                "--euler needs a 3D stack (Euler angles describe rotations in space); "
                "add --3d or use 3D blocks"
            )
        if seq not in SEQUENCES:
            raise CliError(
                f"--euler: unknown sequence {seq!r}; use one of {', '.join(SEQUENCES[:12])} "
                "(intrinsic) or the same in lower case (extrinsic)"
            )
        R, note = rotation_part(M)
        if note:
            notes.append(note)
            text.append("")
            text.append(f"note: {note}")
        ea = euler.matrix_to_euler(seq, R)
        kind = "intrinsic, rotating axes" if seq.isupper() else "extrinsic, fixed axes"
        angles = ", ".join(_deg_rad(a, decimals, args.angle_unit) for a in ea.angles)
        text.append("")
        text.append(f"Euler angles {seq} ({kind}): {angles}")
        if ea.locked:
            text.append(
                "  LOCKED (gimbal lock): the first and third axes line up, so only their "
                "combined turn is determined; angle 3 was set to 0 and angle 1 carries it"
            )
        text.append(f"  {euler.describe_ranges(seq)}")
        out["euler"] = {
            "seq": seq,
            "angles_deg": [math.degrees(a) for a in ea.angles],
            "angles_rad": list(ea.angles),
            "locked": bool(ea.locked),
        }

    if args.quat:
        R, note = rotation_part(M)
        if note and note not in notes:
            notes.append(note)
            text.append("")
            text.append(f"note: {note}")
        q = quaternion.from_matrix(R)
        axis, angle = quaternion.to_axis_angle(q)
        w, x, y, z = (format_number(c, decimals) for c in q)
        text.append("")
        where = " (2D: a rotation about the z axis)" if d == 2 else ""
        text.append(f"Quaternion{where}: (w, x, y, z) = ({w}, {x}, {y}, {z})")
        text.append(f"  q = {w}{_signed(x)}i{_signed(y)}j{_signed(z)}k")
        text.append(
            f"  axis {format_vector(axis, decimals)}, angle {_deg_rad(angle, decimals, 'deg')}"
        )
        out["quaternion"] = q

    if args.analyze:
        a = analysis.analyze(M)
        text.append("")
        text.append("Analysis:")
        text.append(f"  det = {format_number(a.det, decimals)}")
        if a.inverse is not None:
            text.append("  inverse:")
            text.append(_indent(matrix_text(a.inverse), "    "))
        else:
            text.append(f"  no inverse: {a.inverse_reason}")
        c = a.classification
        describe = c.describe() if hasattr(c, "describe") else str(c)
        text.append(f"  {describe}")
        factors = []
        if a.decomposition is not None:
            # Exact notation: the line can be pasted back into compose for the same matrix.
            factors = factor_texts(a.decomposition)
            text.append(f"  decomposition: M = {' · '.join(factors)}")
        else:
            text.append(f"  no decomposition: {a.decomposition_reason}")
        out["analysis"] = {
            "det": a.det,
            "inverse": a.inverse,
            "inverse_reason": a.inverse_reason,
            "classification": c,
            "decomposition": a.decomposition,
            "decomposition_factors": factors,
            "decomposition_reason": a.decomposition_reason,
        }

    if notes:
        out["notes"] = notes
    if fmt == "json":
        return json.dumps(_jsonable(out, json_decimals), ensure_ascii=False, allow_nan=False) + "\n"
    return "\n".join(text) + "\n"


def _signed(number: str) -> str:
    return f" - {number[1:]}" if number.startswith("-") else f" + {number}"


def _indent(block: str, prefix: str) -> str:
    return "\n".join(prefix + line for line in block.splitlines())


if __name__ == "__main__":
    sys.exit(main())
