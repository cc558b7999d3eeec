"""Checking a student's work against a step's exercise, whatever the lab.

A typed answer is checked here (``state.lessons.answers``); any other exercise by the lesson
kind of the step's lab. The player, ``check-lessons`` and ``grade`` all come through
:func:`check_step`, so a student and a teacher see the same verdict and the same feedback.
"""

from __future__ import annotations

from typing import Any

from state.lessons.answers import check_answer
from state.lessons.model import CheckResult, Step


def check_step(step: Step, work: Any, *, view: Any = None) -> CheckResult:
    """Check ``work`` (the lab's work, or the typed text of an answer) against ``step``.

    A string for a lab whose work is not text is read with the kind's ``work_from_text``
    (which may raise ValueError)."""
    if step.exercise is None:
        raise ValueError(f"step {step.index} has no exercise")
    if step.exercise.typed:
        return check_answer(step.exercise, work if isinstance(work, str) else str(work or ""))
    kind = step.kind
    if isinstance(work, str):
        work = kind.work_from_text(work, step)
    return kind.check(step, work, view=view)
