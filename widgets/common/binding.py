"""Connecting views to the Qt-free signals of state/."""

from __future__ import annotations

import weakref

from PySide6.QtWidgets import QWidget


def subscribe(widget: QWidget, pairs) -> None:
    """Connect document signals to a widget's handlers, and drop them when the widget dies.

    The document outlives its views (a test, or a tab that is rebuilt), and its plain-Python
    signals would otherwise keep calling into a deleted C++ widget.
    """
    subscriptions = list(getattr(widget, "_subscriptions", ())) + list(pairs)
    widget._subscriptions = subscriptions
    for signal, handler in pairs:
        signal.connect(handler)
    if len(subscriptions) > len(pairs):
        return  # the drop on destruction is already connected
    # Weak: a strong reference from the C++ connection would keep the wrapper alive forever.
    ref = weakref.ref(widget)

    def drop(*_):
        alive = ref()
        for signal, handler in getattr(alive, "_subscriptions", ()):
            signal.disconnect(handler)

    widget.destroyed.connect(drop)


def unsubscribe(widget: QWidget, pairs) -> None:
    """Undo ``subscribe`` for these pairs (a view that follows another document now)."""
    pairs = list(pairs)
    for signal, handler in pairs:
        signal.disconnect(handler)
    kept = [p for p in getattr(widget, "_subscriptions", ()) if p not in pairs]
    widget._subscriptions = kept
