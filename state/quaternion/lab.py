"""The quaternion lab's registry entry (``state.labs``)."""

from __future__ import annotations

from state.labs import LabInfo
from state.notation import NotationError
from state.quaternion.document import QuaternionDocument
from state.quaternion.lesson import PANELS, QuaternionLessonKind


def _apply_quat(document: QuaternionDocument, args) -> None:
    """``--quat "Q(w, x, y, z)"``: the object's orientation and the calculator's q, one undo
    step (ValueError with the column if the text is bad)."""
    text = getattr(args, "quat", None)
    if not text:
        return
    try:
        document.set_text("q", text)
        document.set_orientation(document.calculator().normalized)
    except NotationError as exc:
        raise ValueError(f"bad --quat {text!r}: {exc.localized('en')}") from None
    except (TypeError, ValueError) as exc:
        # A zero quaternion is a fine q for the algebra but no orientation.
        raise ValueError(f"bad --quat {text!r}: it is no rotation ({exc})") from None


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
