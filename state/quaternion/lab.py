"""The quaternion lab's registry entry (``state.labs``)."""

from __future__ import annotations

import dataclasses

from state.i18n import tr_ctx
from state.labs import LabInfo
from state.notation import NotationError
from state.quaternion.document import (
    ANGLE_UNIT,
    QuaternionDocument,
    evaluate_field,
    unit_orientation,
)
from state.quaternion.lesson import PANELS, QuaternionLessonKind
from transforms import quaternion as Q


def _apply_quat(document: QuaternionDocument, args) -> None:
    """``--quat "Q(w, x, y, z)"``: the object's orientation and the calculator's q, one undo
    step (ValueError with the column if the text is bad)."""
    text = getattr(args, "quat", None)
    if not text:
        return
    try:
        value = evaluate_field("q", text, ANGLE_UNIT)
    except NotationError as exc:
        raise ValueError(f"bad --quat {text!r}: {exc.localized('en')}") from None
    if Q.norm(value) == 0.0:
        # A zero quaternion is a fine q for the algebra but no orientation.
        raise ValueError(
            f"bad --quat {text!r}: the zero quaternion is no rotation; give a non-zero "
            "quaternion such as R(90, 0, 0, 1)"
        )
    content = dataclasses.replace(
        document.content, q=text.strip(), orientation=unit_orientation(value)
    )
    document.set_content(content, tr_ctx("undo", "Edit q"))


LABS = (
    LabInfo(
        lab_id="quaternion",
        title="Quaternions",
        new_document=QuaternionDocument,
        lesson_kind=QuaternionLessonKind(),
        widget="widgets.quaternion.lab:QtQuaternionLab",
        panels=PANELS,
        dim=3,
        cli_options=("quat",),
        apply_cli=_apply_quat,
    ),
)
