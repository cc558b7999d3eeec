"""Putting a lesson step's initial state into a lab (the player, ``lesson`` and ``screenshot``).

The state goes in through the Workbench's own intents, so every view hears about it exactly as
if the student had made the change; the undo stack is cleared afterwards, because "undo the
lesson" is not something a student should be able to do by pressing Ctrl+Z one time too many.
"""

from __future__ import annotations

import dataclasses

from PySide6.QtCore import Qt
from PySide6.QtWidgets import QSplitter, QTabWidget, QWidget

from state.lessons import PANELS, Step
from state.workbench import ExtraPoint, WorkbenchSettings

# Step state panel name -> the lab's attribute(s) holding that view.
PANEL_WIDGETS = {
    "canvas": ("canvas", "step_controls"),
    "stack": ("stack_editor",),
    "palette": ("palette_view",),
    "matrix": ("matrix_panel",),
    "analysis": ("analysis_panel",),
}


def step_settings(step: Step, base: WorkbenchSettings) -> WorkbenchSettings:
    """``base`` (the student's own display preferences) with the keys the step sets."""
    s = step.state
    return dataclasses.replace(
        base,
        convention=s.convention,
        reading=s.reading,
        show_intermediates=s.show_intermediates,
        angle_unit=s.angle_unit,
    ).validated()


def apply_step_state(lab, step: Step, *, base_settings: WorkbenchSettings | None = None) -> None:
    """Configure ``lab`` as ``step`` says; ``base_settings=WorkbenchSettings()`` gives the
    defaults for everything the step leaves open (deterministic screenshots)."""
    wb = lab.workbench
    s = step.state
    wb.update_settings(
        label="Open lesson step",
        **dataclasses.asdict(step_settings(step, base_settings or wb.settings)),
    )
    wb.set_stack(s.stack, "Open lesson step")
    if s.shape is not None:
        wb.set_shape_name(s.shape)
    else:
        wb.set_vertices(s.vertices, "Open lesson step")
    points = [_extra(p.at, 1.0, p.name) for p in s.points] + [
        _extra(v.dir, 0.0, v.name) for v in s.vectors
    ]
    wb.set_points(points, "Open lesson step")
    wb.set_step(None)
    wb.undo_stack.clear()
    set_visible_panels(lab, s.panels)


def apply_solution(lab, step: Step, *, undoable: bool = True) -> None:
    """Put the exercise's solution on the stack (one undo step, or none for screenshots)."""
    if step.exercise is None:
        raise ValueError(f"step {step.index} has no exercise")
    lab.workbench.set_stack(step.exercise.solution_stack, "Show solution")
    lab.workbench.set_step(None)
    if not undoable:
        lab.workbench.undo_stack.clear()


def _extra(coords, w: float, name: str | None = None) -> ExtraPoint:
    x, y, *rest = (float(c) for c in coords)
    return ExtraPoint(x, y, w, rest[0] if rest else 0.0, name or None)


def set_visible_panels(lab, panels) -> None:
    """Show the panels named in ``panels`` and hide the others (see ``PANELS``)."""
    setter = getattr(lab, "set_visible_panels", None)
    if callable(setter):  # a lab that knows its own layout better than the generic walk
        setter(tuple(panels))
        return
    for name in PANELS:
        for attr in PANEL_WIDGETS.get(name, ()):
            widget = getattr(lab, attr, None)
            if isinstance(widget, QWidget):
                _set_panel_visible(lab, widget, name in panels)


def _set_panel_visible(lab: QWidget, widget: QWidget, visible: bool) -> None:
    tabs = _tab_widget_of(widget, lab)
    if tabs is not None:
        tabs.setTabVisible(tabs.indexOf(widget), visible)
        tabs.setVisible(any(tabs.isTabVisible(i) for i in range(tabs.count())))
        _sync_containers(tabs, lab)
        return
    widget.setVisible(visible)
    _sync_containers(widget, lab)


def _tab_widget_of(widget: QWidget, lab: QWidget) -> QTabWidget | None:
    # A page of a QTabWidget sits in the tab widget's internal QStackedWidget.
    stacked = widget.parentWidget()
    tabs = stacked.parentWidget() if stacked is not None else None
    if isinstance(tabs, QTabWidget) and tabs is not lab and tabs.indexOf(widget) >= 0:
        return tabs
    return None


def _sync_containers(widget: QWidget, lab: QWidget) -> None:
    """Hide a splitter or plain box whose children are all hidden, so it leaves no blank
    space; show it again as soon as one child is back."""
    parent = widget.parentWidget()
    while parent is not None and parent is not lab:
        if isinstance(parent, QSplitter):
            children = [parent.widget(i) for i in range(parent.count())]
        elif type(parent) is QWidget:
            children = parent.findChildren(
                QWidget, options=Qt.FindChildOption.FindDirectChildrenOnly
            )
        else:
            return
        if children:
            parent.setVisible(any(c.isVisibleTo(parent) for c in children))
        parent = parent.parentWidget()


def visible_panels(lab) -> tuple[str, ...]:
    """The panels of ``lab`` a student would see now (for tests and the screenshot check)."""
    out = []
    for name in PANELS:
        for attr in PANEL_WIDGETS.get(name, ()):
            widget = getattr(lab, attr, None)
            if not isinstance(widget, QWidget):
                continue
            tabs = _tab_widget_of(widget, lab)
            if tabs is not None:
                shown = tabs.isTabVisible(tabs.indexOf(widget)) and tabs.isVisibleTo(lab)
            else:
                shown = widget.isVisibleTo(lab)
            if shown:
                out.append(name)
                break
    return tuple(out)
