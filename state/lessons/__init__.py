"""Lesson files: the model, strict loading, checking and typed answers (no Qt).

``model`` holds what a loaded lesson is; ``reader`` the strict value reader every lab's lesson
kind uses; ``loader`` the files and ``check-lessons``; ``kinds`` the lesson-kind contract;
``answers`` typed answers; ``checking`` the one entry point for a verdict. The workbench's own
state, goals and near-miss feedback are ``state.workbench.lesson`` and
``state.workbench.checking``.
"""

from state.lessons.checking import check_step
from state.lessons.loader import (
    SCHEMA_VERSION,
    SHIPPED_LESSONS_DIR,
    LessonNotFound,
    check_lesson,
    find_lessons,
    load_lesson,
    load_lesson_files,
    load_lessons,
)
from state.lessons.model import (
    CHAPTERS,
    DEFAULT_TOLERANCE,
    LANGUAGES,
    Answer,
    CheckResult,
    Exercise,
    Feedback,
    GoalDetail,
    Lesson,
    LessonError,
    LessonLoadFailure,
    LocalizedText,
    Message,
    Step,
    WorkError,
    display_path,
)

# The workbench's names, where code written before the lesson kinds looks for them.
_WORKBENCH = {
    "PANELS": "state.workbench.lesson",
    "DEFAULT_PANELS": ("state.workbench.lesson", "PANELS"),
    "CONVENTIONS": "state.workbench.lesson",
    "READINGS": "state.workbench.lesson",
    "ANGLE_UNITS": "state.workbench.lesson",
    "POINT_SOURCES": "state.workbench.lesson",
    "StepState": "state.workbench.lesson",
    "Goal": "state.workbench.lesson",
    "NamedPoint": "state.workbench.lesson",
    "NamedVector": "state.workbench.lesson",
    "FEEDBACK_KEYS": "state.workbench.checking",
    "MAX_PERMUTED_BLOCKS": "state.workbench.checking",
    "check_exercise": "state.workbench.checking",
}


def __getattr__(name: str):
    target = _WORKBENCH.get(name)
    if target is None:
        raise AttributeError(f"module 'state.lessons' has no attribute {name!r}")
    import importlib

    module, attr = target if isinstance(target, tuple) else (target, name)
    return getattr(importlib.import_module(module), attr)


__all__ = [
    "CHAPTERS",
    "DEFAULT_TOLERANCE",
    "LANGUAGES",
    "SCHEMA_VERSION",
    "SHIPPED_LESSONS_DIR",
    "Answer",
    "CheckResult",
    "Exercise",
    "Feedback",
    "GoalDetail",
    "Lesson",
    "LessonError",
    "LessonLoadFailure",
    "LessonNotFound",
    "LocalizedText",
    "Message",
    "Step",
    "WorkError",
    "check_lesson",
    "check_step",
    "display_path",
    "find_lessons",
    "load_lesson",
    "load_lesson_files",
    "load_lessons",
]
