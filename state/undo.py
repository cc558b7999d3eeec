"""Undo and redo as a stack of commands (glue's ``core/command.py`` pattern).

A command is plain data with ``do``, ``undo`` and a ``label`` for the menu
("Undo Move Scale up"). Commands that carry the same ``merge_key`` and are
pushed one after another merge into one step, so a slider drag, an arcball
drag or a vertex drag is undone in one go (Orange3's paint-data widget does
the same). ``end_merge`` closes the current run so the next drag is a new step.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any

from state.events import Signal


class Command:
    label: str = ""
    merge_key: Any = None

    def do(self) -> None:  # pragma: no cover - interface
        raise NotImplementedError

    def undo(self) -> None:  # pragma: no cover - interface
        raise NotImplementedError

    def merge(self, later: Command) -> bool:
        """Absorb ``later`` into self; return True when merged."""
        return False

    def is_noop(self) -> bool:
        return False


@dataclass
class SetValueCommand(Command):
    """Replace a value through a setter; both values are kept, so undo is exact."""

    setter: Any
    old: Any
    new: Any
    label: str = ""
    merge_key: Any = None
    extra: dict = field(default_factory=dict)

    def do(self) -> None:
        self.setter(self.new)

    def undo(self) -> None:
        self.setter(self.old)

    def is_noop(self) -> bool:
        try:
            return bool(self.old == self.new)
        except (TypeError, ValueError):
            return False

    def merge(self, later: Command) -> bool:
        if (
            isinstance(later, SetValueCommand)
            and self.merge_key is not None
            and later.merge_key == self.merge_key
            and later.setter == self.setter
        ):
            self.new = later.new
            return True
        return False


class UndoStack:
    def __init__(self, limit: int = 500) -> None:
        self._done: list[Command] = []
        self._undone: list[Command] = []
        self._limit = limit
        self._merge_open = False
        self._clean_index: int | None = 0
        self.changed = Signal()

    def push(self, command: Command) -> None:
        """Do ``command`` and record it."""
        command.do()
        self._undone.clear()
        if self._clean_index is not None and self._clean_index > len(self._done):
            self._clean_index = None  # the saved state was undone and is now unreachable
        if self._merge_open and self._done and self._done[-1].merge(command):
            if self._clean_index == len(self._done):
                self._clean_index = None
            if self._done[-1].is_noop():
                # A drag or a field visit that ended where it started is no step at all; the
                # run is closed so that moving on cannot merge into the step before it.
                self._done.pop()
                self.changed.emit()
                self._merge_open = False
                return
        else:
            self._done.append(command)
            if len(self._done) > self._limit:
                del self._done[0]
                if self._clean_index is not None:
                    self._clean_index -= 1
        self._merge_open = command.merge_key is not None
        self.changed.emit()

    def end_merge(self) -> None:
        self._merge_open = False

    def undo(self) -> bool:
        if not self._done:
            return False
        command = self._done.pop()
        command.undo()
        self._undone.append(command)
        self._merge_open = False
        self.changed.emit()
        return True

    def redo(self) -> bool:
        if not self._undone:
            return False
        command = self._undone.pop()
        command.do()
        self._done.append(command)
        self._merge_open = False
        self.changed.emit()
        return True

    def clear(self) -> None:
        self._done.clear()
        self._undone.clear()
        self._merge_open = False
        self._clean_index = 0
        self.changed.emit()

    def set_clean(self) -> None:
        self._clean_index = len(self._done)
        self.changed.emit()

    def mark_dirty(self) -> None:
        """The document differs from every saved state (recovered work, say) until saved."""
        self._clean_index = None
        self.changed.emit()

    @property
    def is_clean(self) -> bool:
        return self._clean_index == len(self._done)

    @property
    def merge_open(self) -> bool:
        """True while a drag's commands are still merging into the last step."""
        return self._merge_open

    @property
    def can_undo(self) -> bool:
        return bool(self._done)

    @property
    def can_redo(self) -> bool:
        return bool(self._undone)

    @property
    def undo_label(self) -> str:
        return self._done[-1].label if self._done else ""

    @property
    def redo_label(self) -> str:
        return self._undone[-1].label if self._undone else ""

    def __len__(self) -> int:
        return len(self._done)
