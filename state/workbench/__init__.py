"""The workbench lab's state (2D and 3D): the document, its pure stack edits, its shapes and
its lesson kind (``state.workbench.lesson``); the registry entries are in
``state.workbench.lab``."""

from state.workbench.document import (
    MAX_MAGNITUDE,
    ExtraPoint,
    Shape,
    Shape2D,
    Workbench,
    WorkbenchSettings,
    kind_title,
    replace_param,
    shape_from_name,
    too_large_param,
)
from state.workbench.edits import (
    collapse_rotate_about_point,
    expand_rotate_about_point,
    stack_insert,
    stack_move,
    stack_remove,
    stack_replace,
)

__all__ = [
    "MAX_MAGNITUDE",
    "ExtraPoint",
    "Shape",
    "Shape2D",
    "Workbench",
    "WorkbenchSettings",
    "collapse_rotate_about_point",
    "expand_rotate_about_point",
    "kind_title",
    "replace_param",
    "shape_from_name",
    "stack_insert",
    "stack_move",
    "stack_remove",
    "stack_replace",
    "too_large_param",
]
