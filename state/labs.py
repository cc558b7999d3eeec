"""The registry of labs, without Qt.

One entry per lab: its id, title, document, lesson kind, panels and the widget class that
shows it (named as a string, so the registry stays free of Qt and the widget is imported only
when its tab is first shown). The main window, the lesson player, files, ``screenshot`` and
``grade`` know labs only through these entries. A new lab adds its module to
``BUILTIN_LABS``; a test may ``register`` a throwaway lab and ``unregister`` it. The lab's
module is imported only when the lab is first needed, so showing the tabs costs nothing.
"""

from __future__ import annotations

import importlib
from collections.abc import Callable
from dataclasses import dataclass, field
from typing import Any, Protocol

from state.events import Signal
from state.i18n import N_
from state.undo import UndoStack

# The labs, in tab order: (id, English title, the module whose ``LABS`` tuple holds its
# LabInfo). The id and title are here so that the window can show its tabs without importing
# any lab; a lab's module is imported when the lab is first needed.
# (id, English title marked for the catalogue, module): the tabs are named before any lab's
# module is imported, so the titles' Czech must not come from those modules.
BUILTIN_LABS = (
    ("workbench2d", N_("2D workbench"), "state.workbench.lab"),
    ("workbench3d", N_("3D workbench"), "state.workbench.lab"),
    ("gimbal", N_("Euler gimbal"), "state.gimbal.lab"),
    ("quaternion", N_("Quaternions"), "state.quaternion.lab"),
)


class Document(Protocol):
    """What every lab's document offers the rest of the app."""

    undo_stack: UndoStack
    changed: Signal  # any change of content (not of view settings)

    def to_dict(self) -> dict: ...

    def load_dict(self, data: dict, *, undoable: bool = True) -> None: ...

    def reset(self) -> None: ...


@dataclass(frozen=True)
class LabInfo:
    lab_id: str
    title: str  # English, marked with N_ where written; shown through tr()
    new_document: Callable[[], Any]
    lesson_kind: Any  # a state.lessons.kinds.LessonKind
    widget: Any  # "package.module:Class", imported when the tab is first shown (or the class)
    panels: tuple[str, ...]
    dim: int | None = None
    # The command-line options (--stack, --euler, --quat) this lab understands, and how they
    # set a document: apply_cli(document, args) -> None, raising ValueError for bad input.
    cli_options: tuple[str, ...] = ()
    apply_cli: Callable[[Any, Any], None] | None = None
    # Whether the lab's main view is OpenGL (screenshot says how to get it when it is missing).
    needs_opengl: bool = False
    extra: dict = field(default_factory=dict, compare=False)

    def title_text(self) -> str:
        from state.i18n import tr

        return tr(self.title)

    def widget_class(self):
        """The QtLab subclass; ``widget`` names it "module:Class" (imported on first use) or
        is the class itself (a lab defined in a test)."""
        if not isinstance(self.widget, str):
            return self.widget
        module, _, name = self.widget.partition(":")
        return getattr(importlib.import_module(module), name)


_registry: dict[str, LabInfo] = {}
_extra: list[str] = []  # labs registered by hand (tests), after the built-in ones


def _manifest() -> list[tuple[str, str, str]]:
    return [entry for entry in BUILTIN_LABS if entry[0] not in _extra]


def _load(module_name: str) -> None:
    for info in importlib.import_module(module_name).LABS:
        _registry.setdefault(info.lab_id, info)


def register(info: LabInfo) -> None:
    if info.lab_id in lab_ids():
        raise ValueError(f"a lab with the id {info.lab_id!r} is already registered")
    _registry[info.lab_id] = info
    _extra.append(info.lab_id)


def unregister(lab_id: str) -> None:
    if lab_id in _extra:
        _extra.remove(lab_id)
        _registry.pop(lab_id, None)


def lab_ids() -> tuple[str, ...]:
    """Every lab's id, in tab order, without importing any lab."""
    return tuple(entry[0] for entry in _manifest()) + tuple(_extra)


def lab_entries() -> list[tuple[str, str]]:
    """(id, English title) of every lab, in tab order, without importing any lab."""
    out = [(lab_id, title) for lab_id, title, _module in _manifest()]
    return out + [(lab_id, _registry[lab_id].title) for lab_id in _extra]


def labs() -> list[LabInfo]:
    """Every lab's entry, in tab order (this imports every lab's state package)."""
    return [lab_info(lab_id) for lab_id in lab_ids()]


def lab_info(lab_id: str) -> LabInfo:
    info = _registry.get(lab_id)
    if info is not None:
        return info
    for entry_id, _title, module_name in _manifest():
        if entry_id == lab_id:
            _load(module_name)
            return _registry[lab_id]
    known = ", ".join(lab_ids())
    raise KeyError(f"unknown lab {lab_id!r}; the labs are {known}")


CLI_OPTIONS = ("stack", "shape", "euler", "quat")


def cli_lab(lab_id: str | None, args) -> str | None:
    """The lab the command line's ``--lab`` and state options (``--stack`` ...) mean, or None
    when it names none; ValueError with one clear sentence when they do not fit."""
    given = [n for n in CLI_OPTIONS if getattr(args, n, None) not in (None, "")]
    if lab_id is None and given:
        # The first lab that understands the first option given and takes its value (--stack:
        # the 2D workbench, or the 3D one for a 3D stack); else the first that understands it.
        able = [i for i in lab_ids() if given[0] in lab_info(i).cli_options]
        lab_id = next((i for i in able if _takes(lab_info(i), args)), able[0] if able else None)
    if lab_id is None:
        return None
    if lab_id not in lab_ids():
        raise ValueError(f"unknown lab {lab_id!r}; the labs are {', '.join(lab_ids())}")
    info = lab_info(lab_id)
    for name in given:
        if name not in info.cli_options:
            accepted = ", ".join(f"--{o}" for o in info.cli_options) or "no state options"
            raise ValueError(f"--{name} does not apply to the lab {lab_id} (it takes {accepted})")
    return lab_id


def _takes(info: LabInfo, args) -> bool:
    if info.apply_cli is None:
        return True
    try:
        info.apply_cli(info.new_document(), args)
    except ValueError:
        return False
    return True
