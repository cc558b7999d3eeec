"""Deprecated: transforms.analysis's reasons are ``transforms.errors.Reason`` objects (an
English template with fields) and are worded in Czech by the catalogue like every other
message: ``state.i18n.localize(reason)``. Kept for modules written before that.
"""

from __future__ import annotations

from state import i18n

__all__ = ["translate"]


def translate(reason) -> str:
    """The Czech of a Reason (other text comes back as it is)."""
    return i18n.localize(reason, "cs")
