"""The workbench labs' registry entries (``state.labs``)."""

from __future__ import annotations

from state.i18n import N_
from state.labs import LabInfo
from state.notation import NotationError
from state.workbench.document import Workbench
from state.workbench.lesson import PANELS, WorkbenchLessonKind


def _apply_stack(document: Workbench, args) -> None:
    """``--stack "T(3,2) R(90deg)"`` and ``--shape NAME``: as undo steps (ValueError if bad)."""
    shape = getattr(args, "shape", None)
    if shape:
        try:
            document.set_shape_name(shape)
        except ValueError as exc:
            raise ValueError(f"unknown --shape {shape!r}: {exc}") from None
    text = getattr(args, "stack", None)
    if text:
        try:
            document.set_stack_text(text)
        except NotationError as exc:
            raise ValueError(f"bad --stack {text!r}: {exc}") from None


def _workbench(lab_id: str, title: str, dim: int) -> LabInfo:
    return LabInfo(
        lab_id=lab_id,
        title=title,
        new_document=lambda: Workbench(dim),
        lesson_kind=WorkbenchLessonKind(lab_id, dim),
        widget="widgets.workbench.lab:QtWorkbenchLab",
        panels=PANELS,
        dim=dim,
        cli_options=("stack", "shape"),
        apply_cli=_apply_stack,
    )


LABS = (_workbench("workbench2d", N_("2D workbench"), 2),)
