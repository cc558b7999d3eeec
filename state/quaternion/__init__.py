"""The quaternion lab's state: the document (``document``), what the calculator shows
(``calculator``), the interpolation's samples (``interpolation``), complex numbers
(``complex``), the arcball's drags (``arcball``) and the lesson kind (``lesson``); the registry
entry is in ``state.quaternion.lab``."""

from state.quaternion.document import (
    OBJECTS,
    TEXT_FIELDS,
    QuaternionContent,
    QuaternionDocument,
    QuaternionSettings,
    evaluate_field,
)

__all__ = [
    "OBJECTS",
    "TEXT_FIELDS",
    "QuaternionContent",
    "QuaternionDocument",
    "QuaternionSettings",
    "evaluate_field",
]
