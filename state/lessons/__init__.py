"""Lesson files: the model, strict loading, checking and typed answers (no Qt).

``model`` holds what a loaded lesson is; ``reader`` the strict value reader every lab's lesson
kind uses; ``loader`` the files and ``check-lessons``; ``kinds`` the lesson-kind contract;
``answers`` typed answers; ``checking`` the one entry point for a verdict. The workbench's own
state, goals and near-miss feedback are ``state.workbench.lesson`` and
``state.workbench.checking``.
"""

# Imported on first use, so that a lab's lesson kind (state.lessons.kinds) can be imported at
# startup without the loader, the checker and the answers.
_PUBLIC = {
    "check_step": "state.lessons.checking",
    "SCHEMA_VERSION": "state.lessons.loader",
    "SHIPPED_LESSONS_DIR": "state.lessons.loader",
    "check_lesson": "state.lessons.loader",
    "find_lessons": "state.lessons.loader",
    "LessonNotFound": "state.lessons.loader",
    "load_lesson": "state.lessons.loader",
    "load_lesson_files": "state.lessons.loader",
    "load_lessons": "state.lessons.loader",
    "CHAPTERS": "state.lessons.model",
    "DEFAULT_TOLERANCE": "state.lessons.model",
    "LANGUAGES": "state.lessons.model",
    "Answer": "state.lessons.model",
    "CheckResult": "state.lessons.model",
    "Exercise": "state.lessons.model",
    "Feedback": "state.lessons.model",
    "GoalDetail": "state.lessons.model",
    "Lesson": "state.lessons.model",
    "LessonError": "state.lessons.model",
    "LessonLoadFailure": "state.lessons.model",
    "LocalizedText": "state.lessons.model",
    "Message": "state.lessons.model",
    "Step": "state.lessons.model",
    "WorkError": "state.lessons.model",
    "display_path": "state.lessons.model",
}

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
    target = _PUBLIC.get(name) or _WORKBENCH.get(name)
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
