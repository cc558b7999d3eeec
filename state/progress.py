"""A student's progress through the lessons, without Qt.

One JSON file (``progress.json``) in a directory the caller chooses (the app passes
``widgets.main_window.data_dir()``; tests pass a temporary folder). Every change is written at
once with ``state.files.write_json_atomic``, so ticks survive a crash or a killed process.

Per step it records whether the step is completed (a text step read, an exercise solved), whether
the student solved the exercise, whether the solution was shown (kept apart from "solved": a
shown solution is not the student's work), how many hints were revealed and the stack the student
was working on; per lesson the last step open; and the current lesson and step.

A damaged file never stops the app: it is moved aside as ``progress.json.damaged`` and the
student starts afresh. A file written by a newer TransformLab is read as far as possible but
never overwritten, so an older app cannot destroy a newer one's data.
"""

from __future__ import annotations

import dataclasses
import json
import os
from dataclasses import dataclass
from pathlib import Path

from state.files import write_json_atomic

FORMAT = "transformlab-progress"
VERSION = 1
FILE_NAME = "progress.json"


@dataclass(frozen=True)
class StepProgress:
    completed: bool = False
    solved: bool = False  # by the student, not by "Show solution"
    solution_shown: bool = False
    hints: int = 0  # hints revealed so far
    work: str | None = None  # the student's stack text, when it differs from the step's start

    def to_dict(self) -> dict:
        out = {k: v for k, v in dataclasses.asdict(self).items() if v != _DEFAULTS[k]}
        return out

    @classmethod
    def from_dict(cls, data) -> StepProgress:
        if not isinstance(data, dict):
            return cls()
        values = {}
        for name, default in _DEFAULTS.items():
            value = data.get(name, default)
            if name == "hints":
                ok = isinstance(value, int) and not isinstance(value, bool) and value >= 0
            elif name == "work":
                ok = value is None or isinstance(value, str)
            else:
                ok = isinstance(value, bool)
            values[name] = value if ok else default
        return cls(**values)


_DEFAULTS = {f.name: f.default for f in dataclasses.fields(StepProgress)}


class Progress:
    """The progress record; ``directory=None`` keeps it in memory only (screenshots, tests)."""

    def __init__(self, directory: str | os.PathLike | None) -> None:
        self.path = None if directory is None else Path(directory) / FILE_NAME
        self._read_only = False
        self.last_error: str | None = None  # why the last save failed, for a status message
        self._lessons: dict[str, dict] = {}
        self._current: tuple[str, int] | None = None
        self._load()

    # ---- reading ----

    def step(self, lesson_id: str, step: int) -> StepProgress:
        raw = self._lessons.get(lesson_id, {}).get("steps", {}).get(str(step))
        return StepProgress.from_dict(raw)

    def completed_steps(self, lesson_id: str) -> set[int]:
        steps = self._lessons.get(lesson_id, {}).get("steps", {})
        return {int(k) for k, v in steps.items() if StepProgress.from_dict(v).completed}

    def last_step(self, lesson_id: str) -> int | None:
        value = self._lessons.get(lesson_id, {}).get("last_step")
        return value if _positive_int(value) else None

    def position(self) -> tuple[str, int] | None:
        """The lesson and step open when the student stopped."""
        return self._current

    # ---- changing (each change is saved at once) ----

    def mark_completed(self, lesson_id: str, step: int) -> bool:
        return self._update(lesson_id, step, completed=True)

    def mark_solved(self, lesson_id: str, step: int) -> bool:
        return self._update(lesson_id, step, completed=True, solved=True)

    def mark_solution_shown(self, lesson_id: str, step: int) -> bool:
        return self._update(lesson_id, step, solution_shown=True)

    def set_hints(self, lesson_id: str, step: int, count: int) -> bool:
        """Record ``count`` revealed hints; a revealed hint stays revealed."""
        count = max(int(count), self.step(lesson_id, step).hints)
        return self._update(lesson_id, step, hints=count)

    def set_work(self, lesson_id: str, step: int, stack_text: str | None) -> bool:
        return self._update(lesson_id, step, work=stack_text)

    def set_position(self, lesson_id: str, step: int) -> bool:
        if not _positive_int(step):
            raise ValueError(f"step numbers start at 1, not {step!r}")
        lesson = self._lessons.setdefault(lesson_id, {})
        if self._current == (lesson_id, step) and lesson.get("last_step") == step:
            return False
        lesson["last_step"] = step
        self._current = (lesson_id, step)
        self.save()
        return True

    def forget_lesson(self, lesson_id: str) -> None:
        """Start a lesson over: its ticks, hints and work are dropped."""
        if self._lessons.pop(lesson_id, None) is not None:
            if self._current and self._current[0] == lesson_id:
                self._current = None
            self.save()

    def _update(self, lesson_id: str, step: int, **changes) -> bool:
        if not _positive_int(step):
            raise ValueError(f"step numbers start at 1, not {step!r}")
        old = self.step(lesson_id, step)
        new = dataclasses.replace(old, **changes)
        if new == old:
            return False
        steps = self._lessons.setdefault(lesson_id, {}).setdefault("steps", {})
        data = new.to_dict()
        if data:
            steps[str(step)] = data
        else:
            steps.pop(str(step), None)
        self.save()
        return True

    # ---- the file ----

    def to_dict(self) -> dict:
        current = None
        if self._current is not None:
            current = {"lesson": self._current[0], "step": self._current[1]}
        return {
            "format": FORMAT,
            "version": VERSION,
            "current": current,
            "lessons": self._lessons,
        }

    def save(self) -> bool:
        """Write the file; False (with ``last_error``) when it cannot be written."""
        if self.path is None or self._read_only:
            return False
        try:
            write_json_atomic(self.path, self.to_dict())
        except OSError as exc:
            # Progress is a convenience: a full disk must not take the lesson away.
            self.last_error = f"cannot save progress to {self.path}: {exc.strerror or exc}"
            return False
        self.last_error = None
        return True

    def _load(self) -> None:
        if self.path is None or not self.path.exists():
            return
        try:
            data = json.loads(self.path.read_text(encoding="utf-8"))
            if not isinstance(data, dict) or data.get("format") != FORMAT:
                raise ValueError("not a progress file")
            version = data.get("version")
            if not isinstance(version, int) or isinstance(version, bool):
                raise ValueError("no version")
        except (OSError, UnicodeDecodeError, ValueError):
            self._set_aside()
            return
        if version > VERSION:
            self._read_only = True
        lessons = data.get("lessons")
        if isinstance(lessons, dict):
            self._lessons = {
                str(k): _clean_lesson(v) for k, v in lessons.items() if isinstance(v, dict)
            }
        current = data.get("current")
        if (
            isinstance(current, dict)
            and isinstance(current.get("lesson"), str)
            and _positive_int(current.get("step"))
        ):
            self._current = (current["lesson"], current["step"])

    def _set_aside(self) -> None:
        try:
            os.replace(self.path, self.path.with_name(FILE_NAME + ".damaged"))
        except OSError:
            self._read_only = True  # cannot move it: at least do not overwrite it


def _clean_lesson(raw: dict) -> dict:
    out: dict = {}
    if _positive_int(raw.get("last_step")):
        out["last_step"] = raw["last_step"]
    steps = raw.get("steps")
    if isinstance(steps, dict):
        out["steps"] = {
            k: StepProgress.from_dict(v).to_dict()
            for k, v in steps.items()
            if isinstance(k, str) and k.isdigit() and int(k) >= 1
        }
    return out


def _positive_int(value) -> bool:
    return isinstance(value, int) and not isinstance(value, bool) and value >= 1
