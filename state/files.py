"""Saving and opening a workbench, and the autosave that survives a crash.

A workbench file is JSON with a format name and a version. Older versions are
upgraded step by step by the functions in ``_MIGRATIONS`` (glue's session
back-compat pattern); a frozen file of every released version is loaded by the
tests, so an upgrade never silently breaks a student's saved homework.

Writes are atomic (a temporary file and ``os.replace``): a kill in the middle
of a save leaves the old file, never half of a new one.
"""

from __future__ import annotations

import dataclasses
import json
import math
import os
import tempfile
import time
from pathlib import Path

from state.notation import NotationError, parse_stack
from state.workbench import ExtraPoint, Shape2D, Workbench, WorkbenchSettings

FORMAT = "transformlab-workbench"
VERSION = 1
SUFFIX = ".tlab"
AUTOSAVE_NAME = "autosave.tlab"


class FileFormatError(ValueError):
    """A file that is not a workbench, or a damaged one; the message says where."""


def workbench_to_dict(wb: Workbench) -> dict:
    return {
        "format": FORMAT,
        "version": VERSION,
        "dim": wb.dim,
        "stack": wb.stack.to_text(),
        "shape": {"name": wb.shape.name, "vertices": [list(v) for v in wb.shape.vertices]},
        "points": [
            {
                "x": p.x,
                "y": p.y,
                "w": p.w,
                **({"z": p.z} if p.z else {}),
                **({"name": p.name} if p.name else {}),
            }
            for p in wb.points
        ],
        "settings": dataclasses.asdict(wb.settings),
        "step": wb.step,
    }


def _upgrade_v0(data: dict) -> dict:
    # Version 0 (the development snapshots of 2026-12) kept the stack as a list of block
    # texts in application order and had no points or settings.
    blocks = data.get("blocks", [])
    if not isinstance(blocks, list) or not all(isinstance(b, str) for b in blocks):
        raise FileFormatError("'blocks' must be a list of block texts")
    return {
        "format": FORMAT,
        "version": 1,
        "dim": 2,
        "stack": " ".join(reversed(blocks)),
        "shape": {"name": data.get("shape"), "vertices": data.get("vertices", [])},
        "points": [],
        "settings": {},
        "step": None,
    }


_MIGRATIONS = {0: _upgrade_v0}


def upgrade(data: dict) -> dict:
    if not isinstance(data, dict) or data.get("format") != FORMAT:
        raise FileFormatError("this is not a TransformLab workbench file (no 'format' entry)")
    version = data.get("version")
    if not isinstance(version, int):
        raise FileFormatError("the file has no whole-number 'version'")
    if version > VERSION:
        raise FileFormatError(
            f"the file was written by a newer TransformLab (format version {version}; "
            f"this one reads up to {VERSION}): please update the app"
        )
    if version < VERSION and version not in _MIGRATIONS:
        raise FileFormatError(f"unknown format version {version}; this one reads 0 to {VERSION}")
    while version < VERSION:
        data = _MIGRATIONS[version](data)
        version = data["version"]
    return data


def apply_dict(wb: Workbench, data: dict, *, undoable: bool = True) -> None:
    """Load ``data`` into ``wb``; everything is validated before anything changes."""
    data = upgrade(data)
    try:
        dim = int(data.get("dim", 2))
        if dim != wb.dim:
            raise FileFormatError(f"this is a {dim}D workbench; open it in the {dim}D workbench")
        try:
            stack = parse_stack(str(data.get("stack", "")), dim=dim)
        except NotationError as exc:
            raise FileFormatError(f"'stack': {exc}") from None
        shape = data.get("shape") or {}
        verts = tuple((float(x), float(y)) for x, y in shape.get("vertices", []))
        if not verts:
            raise FileFormatError("'shape' has no vertices")
        points = tuple(
            ExtraPoint(
                float(p["x"]),
                float(p["y"]),
                float(p.get("w", 1.0)),
                float(p.get("z", 0.0)),
                name=str(p["name"]) if p.get("name") else None,
            )
            for p in data.get("points", [])
        )
        if not all(math.isfinite(c) for v in verts for c in v):
            raise FileFormatError("'shape' has a vertex that is not a finite number")
        for i, p in enumerate(points, start=1):
            if not all(math.isfinite(c) for c in (p.x, p.y, p.z)) or p.w not in (0.0, 1.0):
                raise FileFormatError(
                    f"'points' entry {i} needs finite coordinates and w = 1 (point) or 0 (vector)"
                )
        known = {f.name for f in dataclasses.fields(WorkbenchSettings)}
        raw = data.get("settings", {}) or {}
        unknown = set(raw) - known
        if unknown:
            raise FileFormatError(f"unknown settings: {', '.join(sorted(unknown))}")
        settings = dataclasses.replace(WorkbenchSettings(), **raw).validated()
        step = data.get("step")
        step = None if step is None else float(step)
    except FileFormatError:
        raise
    except (TypeError, ValueError, KeyError, AttributeError) as exc:
        raise FileFormatError(f"damaged workbench file: {exc}") from None
    name = shape.get("name")
    shape_obj = Shape2D(name if isinstance(name, str) else None, verts)
    new = (stack, shape_obj, points, settings)
    if undoable:
        # One intent, one undo step: Undo after Open brings back all of the previous work.
        old = (wb.stack, wb.shape, wb.points, wb.settings)
        wb._push(wb._set_document, old, new, "Open file")
    else:
        wb._set_document(new)
    wb.set_step(step)


def write_json_atomic(path: str | os.PathLike, data: dict) -> None:
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    fd, tmp = tempfile.mkstemp(prefix=".tmp-", suffix=path.suffix, dir=path.parent)
    try:
        with os.fdopen(fd, "w", encoding="utf-8") as fh:
            json.dump(data, fh, ensure_ascii=False, indent=1)
            fh.flush()
            os.fsync(fh.fileno())
        os.replace(tmp, path)
    except BaseException:
        try:
            os.unlink(tmp)
        except OSError:
            pass
        raise


def read_json(path: str | os.PathLike) -> dict:
    try:
        text = Path(path).read_text(encoding="utf-8")
    except OSError as exc:
        raise FileFormatError(f"cannot read {path}: {exc.strerror or exc}") from None
    except UnicodeDecodeError:
        raise FileFormatError(f"{path} is not a text file") from None
    try:
        return json.loads(text)
    except json.JSONDecodeError as exc:
        raise FileFormatError(
            f"{path}: not valid JSON at line {exc.lineno}, column {exc.colno}: {exc.msg}"
        ) from None


def save_workbench(path: str | os.PathLike, wb: Workbench) -> None:
    write_json_atomic(path, workbench_to_dict(wb))


def open_workbench(path: str | os.PathLike, wb: Workbench) -> None:
    data = read_json(path)
    try:
        apply_dict(wb, data)
    except FileFormatError as exc:
        raise FileFormatError(f"{Path(path).name}: {exc}") from None


# ---- autosave -----------------------------------------------------------------------------


def write_autosave(directory: str | os.PathLike, labs: dict[str, dict], document_path=None):
    """Record every lab's state; called every few seconds while there are unsaved changes."""
    payload = {
        "format": "transformlab-autosave",
        "version": 1,
        "time": time.time(),
        "pid": os.getpid(),
        "document_path": str(document_path) if document_path else None,
        "labs": labs,
    }
    write_json_atomic(Path(directory) / AUTOSAVE_NAME, payload)


def read_autosave(directory: str | os.PathLike) -> dict | None:
    """The autosave a crashed or killed session left, or None."""
    path = Path(directory) / AUTOSAVE_NAME
    if not path.exists():
        return None
    try:
        data = read_json(path)
    except FileFormatError:
        return None
    if data.get("format") != "transformlab-autosave" or not isinstance(data.get("labs"), dict):
        return None
    return data


def clear_autosave(directory: str | os.PathLike) -> None:
    try:
        (Path(directory) / AUTOSAVE_NAME).unlink()
    except FileNotFoundError:
        pass
