"""Connecting views to the Qt-free signals of state/, and writing back without echoes.

``subscribe`` connects a view's handlers to document signals and drops them when the view is
destroyed (the document outlives its views, and its plain-Python signals would otherwise keep
calling into a deleted C++ widget); with ``ignore_own=True`` a handler is not called for a
change the view made itself (``state.events.acting_as(view)``). ``updating`` blocks the Qt
signals of controls while a view puts a state value into them, so that showing a value is
never taken for the user changing it.
"""

from __future__ import annotations

import weakref

from PySide6.QtCore import QSignalBlocker
from PySide6.QtWidgets import QWidget

from state.events import acting_as, current_origin

__all__ = ["acting_as", "current_origin", "subscribe", "unsubscribe", "updating"]


def subscribe(widget: QWidget, pairs, *, ignore_own: bool = False) -> None:
    """Connect ``(signal, handler)`` pairs for as long as ``widget`` lives."""
    registry = getattr(widget, "_subscriptions", None)
    first = registry is None
    if first:
        registry = widget._subscriptions = {}
    own = weakref.ref(widget)
    for signal, handler in pairs:
        if ignore_own:

            def connected(*args, _handler=handler):
                if current_origin() is not own():
                    _handler(*args)

        else:
            connected = handler
        registry[(signal, handler)] = connected
        signal.connect(connected)
    if not first:
        return  # the drop on destruction is already connected
    # Weak: a strong reference from the C++ connection would keep the wrapper alive forever.
    ref = weakref.ref(widget)

    def drop(*_):
        alive = ref()
        for (signal, _handler), connected in getattr(alive, "_subscriptions", {}).items():
            signal.disconnect(connected)

    widget.destroyed.connect(drop)


def unsubscribe(widget: QWidget, pairs) -> None:
    """Undo ``subscribe`` for these pairs (a view that follows another document now)."""
    registry = getattr(widget, "_subscriptions", {})
    for signal, handler in pairs:
        connected = registry.pop((signal, handler), None)
        signal.disconnect(connected if connected is not None else handler)


class updating:
    """Context manager: the controls' Qt signals are blocked while a view sets their value."""

    __slots__ = ("_blockers", "_widgets")

    def __init__(self, *widgets) -> None:
        self._widgets = widgets
        self._blockers: list = []

    def __enter__(self):
        self._blockers = [QSignalBlocker(w) for w in self._widgets if w is not None]
        return self

    def __exit__(self, *exc) -> None:
        for blocker in self._blockers:
            blocker.unblock()
        self._blockers = []
