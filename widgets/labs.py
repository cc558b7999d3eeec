"""The registry of labs: the main window builds one tab per entry, in this order.

A later lab (3D workbench, gimbals, quaternions, arcball) slots in by adding an
entry here; the main window's code does not change.
"""

from __future__ import annotations

import importlib
from dataclasses import dataclass

from state import i18n

i18n.register({"2D workbench": "2D pracoviště"})


@dataclass(frozen=True)
class LabSpec:
    lab_id: str
    title_en: str
    module: str  # imported when the tab is built, so startup pays only for what it shows
    cls: str

    def title(self) -> str:
        return i18n.tr(self.title_en)

    def create(self, parent=None):
        return getattr(importlib.import_module(self.module), self.cls)(parent=parent)


LABS: list[LabSpec] = [
    LabSpec("workbench2d", "2D workbench", "widgets.workbench.lab", "QtWorkbenchLab"),
]


def lab_spec(lab_id: str) -> LabSpec:
    for spec in LABS:
        if spec.lab_id == lab_id:
            return spec
    raise KeyError(f"unknown lab {lab_id!r}; known: {', '.join(s.lab_id for s in LABS)}")
