"""The workbench labs' registry entries (``state.labs``)."""

from __future__ import annotations

from state import i18n
from state.labs import LabInfo
from state.workbench.document import Workbench
from state.workbench.lesson import PANELS, WorkbenchLessonKind

i18n.register({"2D workbench": "2D pracoviště", "3D workbench": "3D pracoviště"})


def _apply_stack(document: Workbench, args) -> None:
    """``--stack "T(3,2) R(90deg)"``: the stack, as one undo step (ValueError if bad)."""
    text = getattr(args, "stack", None)
    if text:
        document.set_stack_text(text)


def _workbench(lab_id: str, title: str, dim: int) -> LabInfo:
    return LabInfo(
        lab_id=lab_id,
        title=title,
        new_document=lambda: Workbench(dim),
        lesson_kind=WorkbenchLessonKind(lab_id, dim),
        widget="widgets.workbench.lab:QtWorkbenchLab",
        panels=PANELS,
        dim=dim,
        cli_options=("stack",),
        apply_cli=_apply_stack,
    )


LABS = (_workbench("workbench2d", "2D workbench", 2),)
