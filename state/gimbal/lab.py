"""The gimbal lab's registry entry (``state.labs``)."""

from __future__ import annotations

from state import i18n
from state.gimbal.document import Gimbal, GimbalError
from state.gimbal.lesson import PANELS, GimbalLessonKind
from state.labs import LabInfo

i18n.register({"Euler gimbal": "Eulerův kardanův závěs"})


def apply_euler(document: Gimbal, args) -> None:
    """``--euler "E(ZYX, 40, 90, 10)"``: the pose, as an undo step (ValueError if bad)."""
    text = getattr(args, "euler", None)
    if not text:
        return
    try:
        document.set_euler_text(text)
    except GimbalError as exc:
        raise ValueError(f"bad --euler {text!r}: {exc.en}") from None


LABS = (
    LabInfo(
        lab_id="gimbal",
        title="Euler gimbal",
        new_document=Gimbal,
        lesson_kind=GimbalLessonKind(),
        widget="widgets.gimbal.lab:QtGimbalLab",
        panels=PANELS,
        dim=3,
        cli_options=("euler",),
        apply_cli=apply_euler,
    ),
)
