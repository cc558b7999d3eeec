"""The registry of labs, without Qt.

One entry per lab: its id, title, document, lesson kind, panels and the widget class that
shows it (named as a string, so the registry stays free of Qt and the widget is imported only
when its tab is first shown). The main window, the lesson player, files, ``screenshot`` and
``grade`` know labs only through these entries. A new lab adds its module to
``BUILTIN_LABS``; a test may ``register`` a throwaway lab and ``unregister`` it.
"""

from __future__ import annotations

import importlib
from collections.abc import Callable
from dataclasses import dataclass, field
from typing import Any, Protocol

from state.events import Signal
from state.undo import UndoStack

# Modules whose ``LABS`` tuple holds their LabInfo entries, in tab order.
BUILTIN_LABS = ("state.workbench.lab", "state.quaternion.lab")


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
    title: str  # English; shown through tr()
    new_document: Callable[[], Any]
    lesson_kind: Any  # a state.lessons.kinds.LessonKind
    widget: str  # "package.module:Class"
    panels: tuple[str, ...]
    dim: int | None = None
    # The command-line options (--stack, --euler, --quat) this lab understands, and how they
    # set a document: apply_cli(document, args) -> None, raising ValueError for bad input.
    cli_options: tuple[str, ...] = ()
    apply_cli: Callable[[Any, Any], None] | None = None
    extra: dict = field(default_factory=dict, compare=False)

    def title_text(self) -> str:
        from state.i18n import tr

        return tr(self.title)

    def widget_class(self):
        module, _, name = self.widget.partition(":")
        return getattr(importlib.import_module(module), name)


_registry: dict[str, LabInfo] = {}
_loaded = False


def _load_builtin() -> None:
    global _loaded
    if _loaded:
        return
    _loaded = True
    for module_name in BUILTIN_LABS:
        for info in importlib.import_module(module_name).LABS:
            _registry.setdefault(info.lab_id, info)


def register(info: LabInfo) -> None:
    _load_builtin()
    if info.lab_id in _registry:
        raise ValueError(f"a lab with the id {info.lab_id!r} is already registered")
    _registry[info.lab_id] = info


def unregister(lab_id: str) -> None:
    _registry.pop(lab_id, None)


def labs() -> list[LabInfo]:
    """Every lab, in tab order."""
    _load_builtin()
    return list(_registry.values())


def lab_ids() -> tuple[str, ...]:
    return tuple(info.lab_id for info in labs())


CLI_OPTIONS = ("stack", "shape", "euler", "quat")


def cli_lab(lab_id: str | None, args) -> str | None:
    """The lab the command line's ``--lab`` and state options (``--stack`` ...) mean, or None
    when it names none; ValueError with one clear sentence when they do not fit."""
    given = [n for n in CLI_OPTIONS if getattr(args, n, None) not in (None, "")]
    if lab_id is None and given:
        # The first lab that understands the first option given (--stack: the 2D workbench).
        lab_id = next((i for i in lab_ids() if given[0] in lab_info(i).cli_options), None)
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


def lab_info(lab_id: str) -> LabInfo:
    _load_builtin()
    try:
        return _registry[lab_id]
    except KeyError:
        known = ", ".join(_registry)
        raise KeyError(f"unknown lab {lab_id!r}; the labs are {known}") from None
