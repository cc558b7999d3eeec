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
