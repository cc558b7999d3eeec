"""A minimal observer, so state/ can announce changes without Qt.

Widgets connect Qt-free callbacks here; the adapter layer in widgets/ turns
them into repaints. Emitting while a handler disconnects itself is safe.
"""

from __future__ import annotations

from collections.abc import Callable


class Signal:
    __slots__ = ("_handlers", "_blocked")

    def __init__(self) -> None:
        self._handlers: list[Callable] = []
        self._blocked = 0

    def connect(self, handler: Callable) -> None:
        if handler not in self._handlers:
            self._handlers.append(handler)

    def disconnect(self, handler: Callable) -> None:
        try:
            self._handlers.remove(handler)
        except ValueError:
            pass

    def emit(self, *args) -> None:
        if self._blocked:
            return
        for handler in list(self._handlers):
            handler(*args)

    def blocked(self):
        """Context manager: no emission inside (used when a view writes back to state)."""
        signal = self

        class _Block:
            def __enter__(self):
                signal._blocked += 1

            def __exit__(self, *exc):
                signal._blocked -= 1

        return _Block()


# ---- where a change comes from ----------------------------------------------------------------
#
# A view that writes to the document does so inside ``acting_as(self)`` (or of the one control
# that wrote); its handlers can then tell their own change from anyone else's with
# ``current_origin()`` and leave alone what already shows the new value (the field being
# typed in, the slider being dragged). Undo and redo run with no origin, so every view hears
# them. This is napari's event blocker and glue's ignore_callback, in one place.

_origins: list = []


class acting_as:
    """Context manager: changes made inside come from ``origin``."""

    __slots__ = ("origin",)

    def __init__(self, origin) -> None:
        self.origin = origin

    def __enter__(self):
        _origins.append(self.origin)
        return self.origin

    def __exit__(self, *exc) -> None:
        _origins.pop()


def current_origin():
    """Who is making the change being announced now (None: undo, redo, a lesson, a file)."""
    return _origins[-1] if _origins else None
