"""Saving and opening a lab's document, and the autosave that survives a crash.

A ``.tlab`` file is JSON with a format name, a version, the lab it belongs to and the lab's
document section (``document.to_dict()``). Older versions are
upgraded step by step by the functions in ``_MIGRATIONS`` (glue's session
back-compat pattern); a frozen file of every released version is loaded by the
tests, so an upgrade never silently breaks a student's saved homework.

Writes are atomic (a temporary file and ``os.replace``): a kill in the middle
of a save leaves the old file, never half of a new one.
"""

from __future__ import annotations

import json
import os
import tempfile
import time
from pathlib import Path

FORMAT = "transformlab"
VERSION = 2
SUFFIX = ".tlab"
AUTOSAVE_NAME = "autosave.tlab"
# Versions 0 and 1 were workbench files under this format name.
_WORKBENCH_FORMAT = "transformlab-workbench"


class FileFormatError(ValueError):
    """A file that is not a TransformLab file, or a damaged one; the message says where."""


def document_file(lab_id: str, document) -> dict:
    """The whole file for ``document`` of the lab ``lab_id``."""
    return {"format": FORMAT, "version": VERSION, "lab": lab_id, "document": document.to_dict()}


def _upgrade_v0(data: dict) -> dict:
    # Version 0 (the development snapshots of 2026-12) kept the stack as a list of block
    # texts in application order and had no points or settings.
    blocks = data.get("blocks", [])
    if not isinstance(blocks, list) or not all(isinstance(b, str) for b in blocks):
        raise FileFormatError("'blocks' must be a list of block texts")
    return {
        "format": _WORKBENCH_FORMAT,
        "version": 1,
        "dim": 2,
        "stack": " ".join(reversed(blocks)),
        "shape": {"name": data.get("shape"), "vertices": data.get("vertices", [])},
        "points": [],
        "settings": {},
        "step": None,
    }


def _upgrade_v1(data: dict) -> dict:
    # Version 1 was the 2D workbench's own file. Version 2 names the lab and keeps the
    # document in its own section; view settings (units, convention, toggles) are no longer
    # in files: they are the user's preferences, kept by the app.
    dim = data.get("dim", 2)
    lab = "workbench3d" if dim == 3 else "workbench2d"
    document = {k: data[k] for k in ("dim", "stack", "shape", "points", "step") if k in data}
    return {"format": FORMAT, "version": 2, "lab": lab, "document": document}


_MIGRATIONS = {0: _upgrade_v0, 1: _upgrade_v1}


def upgrade(data: dict) -> dict:
    """``data`` as the current version, migrated step by step from older ones."""
    if not isinstance(data, dict) or data.get("format") not in (FORMAT, _WORKBENCH_FORMAT):
        raise FileFormatError("this is not a TransformLab file (no 'format' entry)")
    version = data.get("version")
    if not isinstance(version, int) or isinstance(version, bool):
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
    if not isinstance(data.get("lab"), str):
        raise FileFormatError("the file does not say which lab it belongs to ('lab')")
    if not isinstance(data.get("document"), dict):
        raise FileFormatError("the file has no 'document' section")
    return data


def read_document(path: str | os.PathLike) -> tuple[str, dict]:
    """(lab id, document section) of a saved file; FileFormatError naming the file."""
    from state.labs import lab_ids

    name = Path(path).name
    try:
        data = upgrade(read_json(path))
    except FileFormatError as exc:
        raise FileFormatError(f"{name}: {exc}") from None
    lab = data["lab"]
    if lab not in lab_ids():
        raise FileFormatError(
            f"{name}: the file belongs to the lab {lab!r}, which this TransformLab does not have"
        )
    return lab, data["document"]


def load_document(document, data: dict, *, undoable: bool = True, where: str = "") -> None:
    """Load a document section into ``document``; FileFormatError with the reason."""
    try:
        document.load_dict(data, undoable=undoable)
    except FileFormatError:
        raise
    except (TypeError, ValueError, KeyError, AttributeError) as exc:
        prefix = f"{where}: " if where else ""
        raise FileFormatError(f"{prefix}{exc}") from None


def save_document(path: str | os.PathLike, lab_id: str, document) -> None:
    write_json_atomic(path, document_file(lab_id, document))


def open_document(path: str | os.PathLike, lab_id: str, document) -> None:
    """Open ``path`` into ``document`` of ``lab_id`` (FileFormatError if it is another lab's)."""
    from state.labs import lab_info

    lab, data = read_document(path)
    if lab != lab_id:
        raise FileFormatError(
            f"{Path(path).name}: this file belongs to the {lab_info(lab).title}, "
            f"not the {lab_info(lab_id).title}"
        )
    load_document(document, data, where=Path(path).name)


# ---- the workbench's own names, as tests and older callers use them -------------------------


def workbench_lab_id(wb) -> str:
    return "workbench3d" if wb.dim == 3 else "workbench2d"


def workbench_to_dict(wb) -> dict:
    return document_file(workbench_lab_id(wb), wb)


def apply_dict(wb, data: dict, *, undoable: bool = True) -> None:
    """Load a whole file's ``data`` (any version) into the workbench ``wb``."""
    data = upgrade(data)
    if data["lab"] != workbench_lab_id(wb):
        dim = data["document"].get("dim", 2)
        raise FileFormatError(f"this is a {dim}D workbench; open it in the {dim}D workbench")
    load_document(wb, data["document"], undoable=undoable)


def save_workbench(path: str | os.PathLike, wb) -> None:
    save_document(path, workbench_lab_id(wb), wb)


def open_workbench(path: str | os.PathLike, wb) -> None:
    try:
        apply_dict(wb, read_json(path))
    except FileFormatError as exc:
        raise FileFormatError(f"{Path(path).name}: {exc}") from None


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
    """The JSON in ``path``; FileFormatError saying why not (the caller names the file)."""
    try:
        text = Path(path).read_text(encoding="utf-8")
    except OSError as exc:
        raise FileFormatError(f"cannot read the file: {exc.strerror or exc}") from None
    except UnicodeDecodeError:
        raise FileFormatError("not a text file") from None
    try:
        return json.loads(text)
    except json.JSONDecodeError as exc:
        raise FileFormatError(
            f"not valid JSON at line {exc.lineno}, column {exc.colno}: {exc.msg}"
        ) from None
    except RecursionError:
        raise FileFormatError("not a TransformLab file (its JSON is nested too deeply)") from None


# ---- autosave -----------------------------------------------------------------------------


def write_autosave(directory: str | os.PathLike, labs: dict[str, dict]) -> None:
    """Record the unsaved labs: ``{lab_id: {"file": document_file(...), "path": ...,
    "owner": ...}}`` (``owner``: the lesson step whose work it is, or None); called every few
    seconds while there are unsaved changes."""
    payload = {
        "format": "transformlab-autosave",
        "version": 2,
        "time": time.time(),
        "pid": os.getpid(),
        "labs": labs,
    }
    write_json_atomic(Path(directory) / AUTOSAVE_NAME, payload)


def autosave_entries(data: dict) -> dict[str, tuple[dict, str | None]]:
    """{lab_id: (the file, upgraded, its path or None)} of an autosave of any version; labs
    whose entry is damaged are left out."""
    out = {}
    version = data.get("version", 1)
    for lab_id, entry in data.get("labs", {}).items():
        try:
            if version == 1:  # a whole workbench file per lab, one path for the window
                file_data, path = entry, data.get("document_path")
            else:
                file_data, path = entry["file"], entry.get("path")
            out[lab_id] = (upgrade(file_data), path if isinstance(path, str) else None)
        except (FileFormatError, KeyError, TypeError, AttributeError):
            continue
    return out


def autosave_owners(data: dict) -> dict[str, dict | None]:
    """{lab_id: whose the document was} of an autosave: ``{"lesson": id, "step": n}`` for a
    lesson step's work, None for the user's own document (and for autosaves that did not
    say: recovery must not give a lesson step a document that may be another's)."""
    out: dict[str, dict | None] = {}
    labs = data.get("labs")
    if data.get("version", 1) == 1 or not isinstance(labs, dict):
        return out
    for lab_id, entry in labs.items():
        owner = entry.get("owner") if isinstance(entry, dict) else None
        valid = (
            isinstance(owner, dict)
            and isinstance(owner.get("lesson"), str)
            and isinstance(owner.get("step"), int)
            and not isinstance(owner.get("step"), bool)
        )
        out[lab_id] = {"lesson": owner["lesson"], "step": owner["step"]} if valid else None
    return out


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
