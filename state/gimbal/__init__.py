"""The gimbal lab's state: the document (a sequence and three angles), what the view draws
(``scene``), the mouse (``interaction``), the symbolic matrix (``symbolic``, sympy, lazily) and
the lesson kind (``lesson``); the registry entry is ``state.gimbal.lab``."""

from state.gimbal.document import (
    FRAMES,
    Gimbal,
    GimbalError,
    GimbalSettings,
    Pose,
    check_sequence,
    euler_text,
    parse_euler,
)

__all__ = [
    "FRAMES",
    "Gimbal",
    "GimbalError",
    "GimbalSettings",
    "Pose",
    "check_sequence",
    "euler_text",
    "parse_euler",
]
