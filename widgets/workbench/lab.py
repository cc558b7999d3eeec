"""The 2D workbench lab: palette, stack editor, canvas with step-through, matrix and analysis.

This module only assembles the views around one ``state.workbench.Workbench`` and
connects the menus; each view subscribes to the document itself.
"""

from __future__ import annotations

import dataclasses

from PySide6.QtCore import QSettings, Qt, Signal
from PySide6.QtGui import QAction, QActionGroup
from PySide6.QtWidgets import QSplitter, QTabWidget, QVBoxLayout, QWidget

from state import files, i18n
from state.i18n import tr
from state.notation import NotationError
from state.workbench import Workbench, WorkbenchSettings

i18n.register(
    {
        "Angle unit": "Jednotka úhlu",
        "Degrees": "Stupně",
        "Radians": "Radiány",
        "Decimals": "Desetinná místa",
        "Exact forms (½, √2/2)": "Přesné tvary (½, √2/2)",
        "Column vectors (P' = M·P)": "Sloupcové vektory (P' = M·P)",
        "Row vectors (P' = P·Mᵀ)": "Řádkové vektory (P' = P·Mᵀ)",
        "Object moves in fixed axes": "Objekt se pohybuje v pevných osách",
        "Axes move with the object": "Osy se pohybují s objektem",
        "Show intermediate shapes": "Zobrazit mezikroky",
        "Show the moved coordinate frame": "Zobrazit posunutou soustavu souřadnic",
        "Show the original as a ghost": "Zobrazit původní tvar",
        "Vertices": "Vrcholy",
        "Analysis": "Rozbor",
        "Workbench": "Pracoviště",
        "Change settings": "Změna nastavení",
        "Edit stack": "Úprava zásobníku",
        "Open file": "Otevření souboru",
    }
)

# Settings remembered between runs (the rest belongs to the document).
PERSISTENT = ("angle_unit", "decimals", "exact", "convention", "reading", "show_intermediates")


class QtWorkbenchLab(QWidget):
    lab_id = "workbench2d"
    status_message = Signal(str, int)

    def __init__(self, parent=None, dim: int = 2) -> None:
        super().__init__(parent)
        from widgets.common.analysis_panel import QtAnalysisPanel
        from widgets.common.matrix_panel import QtMatrixPanel
        from widgets.common.step_controls import QtStepControls
        from widgets.stack.qt_stack_editor import QtPalette, QtStackEditor
        from widgets.workbench.canvas2d import QtCanvas2D
        from widgets.workbench.vertex_table import QtVertexTable

        self.setObjectName(self.lab_id)
        self.setAccessibleName(tr("2D workbench"))
        self.workbench = Workbench(dim=dim)
        self._load_settings()

        self.palette_view = QtPalette(self.workbench)
        self.stack_editor = QtStackEditor(self.workbench)
        self.canvas = QtCanvas2D(self.workbench)
        self.step_controls = QtStepControls(self.workbench)
        self.matrix_panel = QtMatrixPanel(self.workbench)
        self.analysis_panel = QtAnalysisPanel(self.workbench)
        self.vertex_table = QtVertexTable(self.workbench)

        left = QSplitter(Qt.Orientation.Vertical)
        left.setObjectName("workbenchLeft")
        left.addWidget(self.palette_view)
        left.addWidget(self.stack_editor)
        left.setStretchFactor(0, 0)
        left.setStretchFactor(1, 1)
        left.setSizes([self.palette_view.sizeHint().height(), 700])

        canvas_box = QWidget()
        box = QVBoxLayout(canvas_box)
        box.setContentsMargins(0, 0, 0, 0)
        box.addWidget(self.canvas, 1)
        box.addWidget(self.step_controls)

        centre = QSplitter(Qt.Orientation.Vertical)
        centre.setObjectName("workbenchCentre")
        centre.addWidget(canvas_box)
        centre.addWidget(self.matrix_panel)
        centre.setStretchFactor(0, 1)
        centre.setStretchFactor(1, 0)
        # The product with its labels needs about 260 px; the canvas takes the rest.
        centre.setSizes([600, max(self.matrix_panel.sizeHint().height(), 260)])

        side = QTabWidget()
        side.setObjectName("workbenchSide")
        side.addTab(self.analysis_panel, tr("Analysis"))
        side.addTab(self.vertex_table, tr("Vertices"))

        self.splitter = QSplitter(Qt.Orientation.Horizontal)
        self.splitter.setObjectName("workbenchSplitter")
        self.splitter.addWidget(left)
        self.splitter.addWidget(centre)
        self.splitter.addWidget(side)
        self.splitter.setStretchFactor(0, 0)
        self.splitter.setStretchFactor(1, 1)
        self.splitter.setStretchFactor(2, 0)
        self.splitter.setSizes([330, 780, 300])
        self._splitters = (self.splitter, left, centre)

        layout = QVBoxLayout(self)
        layout.setContentsMargins(4, 4, 4, 4)
        layout.addWidget(self.splitter)
        self.workbench.settings_changed.connect(self._on_settings_change)
        self._view_actions: dict[str, QAction] = {}

    @property
    def undo_stack(self):
        return self.workbench.undo_stack

    # ---- settings kept between runs ----

    def _load_settings(self) -> None:
        from widgets.application import settings

        s = settings()
        defaults = WorkbenchSettings()
        values = {}
        for name in PERSISTENT:
            default = getattr(defaults, name)
            raw = s.value(f"{self.lab_id}/{name}", default)
            try:
                if isinstance(default, bool):
                    value = raw if isinstance(raw, bool) else str(raw).lower() in ("true", "1")
                else:
                    value = type(default)(raw)
            except (TypeError, ValueError):
                value = default
            values[name] = value
        try:
            self.workbench._set_settings(dataclasses.replace(defaults, **values))
        except ValueError:
            pass  # a hand-edited settings file: keep the defaults rather than fail to start

    def save_settings(self, s: QSettings) -> None:
        for name in PERSISTENT:
            s.setValue(f"{self.lab_id}/{name}", getattr(self.workbench.settings, name))
        for splitter in self._splitters:
            s.setValue(f"{self.lab_id}/splitter/{splitter.objectName()}", splitter.saveState())

    def restore_layout(self, s: QSettings) -> None:
        for splitter in self._splitters:
            state = s.value(f"{self.lab_id}/splitter/{splitter.objectName()}")
            if state is not None:
                splitter.restoreState(state)

    # ---- menus ----

    def populate_menus(self, window) -> None:
        from widgets.application import settings

        self.restore_layout(settings())
        view = window.view_menu
        view.addSeparator()
        unit = view.addMenu(tr("Angle unit"))
        self._radio(unit, "angle_unit", (("deg", "Degrees"), ("rad", "Radians")))
        decimals = view.addMenu(tr("Decimals"))
        self._radio(decimals, "decimals", tuple((n, str(n)) for n in (0, 1, 2, 3, 4, 6)))
        self._toggle(view, "exact", "Exact forms (½, √2/2)")
        view.addSeparator()
        conv_group = self._radio(
            view,
            "convention",
            (("column", "Column vectors (P' = M·P)"), ("row", "Row vectors (P' = P·Mᵀ)")),
        )
        del conv_group
        view.addSeparator()
        self._radio(
            view,
            "reading",
            (("fixed", "Object moves in fixed axes"), ("moving", "Axes move with the object")),
        )
        view.addSeparator()
        self._toggle(view, "show_intermediates", "Show intermediate shapes")
        self._toggle(view, "show_frame", "Show the moved coordinate frame")
        self._toggle(view, "show_ghost", "Show the original as a ghost")

    def _radio(self, menu, name, options):
        group = QActionGroup(self)
        for value, text in options:
            act = QAction(tr(text), self)
            act.setCheckable(True)
            act.setObjectName(f"action_{name}_{value}")
            act.setChecked(getattr(self.workbench.settings, name) == value)
            act.triggered.connect(lambda _=False, v=value: self._set(name, v))
            group.addAction(act)
            menu.addAction(act)
            self._view_actions[f"{name}={value}"] = act
        return group

    def _toggle(self, menu, name, text):
        act = QAction(tr(text), self)
        act.setCheckable(True)
        act.setObjectName(f"action_{name}")
        act.setChecked(bool(getattr(self.workbench.settings, name)))
        act.toggled.connect(lambda on: self._set(name, on))
        menu.addAction(act)
        self._view_actions[name] = act

    def _set(self, name, value):
        if getattr(self.workbench.settings, name) != value:
            self.workbench.update_settings(label="Change settings", **{name: value})

    def _on_settings_change(self, old, new):
        for key, act in self._view_actions.items():
            name, _, value = key.partition("=")
            current = getattr(new, name)
            checked = (str(current) == value) if value else bool(current)
            if act.isChecked() != checked:
                act.blockSignals(True)
                act.setChecked(checked)
                act.blockSignals(False)

    # ---- document ----

    def state_dict(self) -> dict:
        return files.workbench_to_dict(self.workbench)

    def load_state_dict(self, data: dict) -> None:
        files.apply_dict(self.workbench, data, undoable=False)
        self.workbench.undo_stack.clear()

    def open_file(self, path) -> None:
        files.open_workbench(path, self.workbench)
        self.workbench.undo_stack.set_clean()

    def save_file(self, path) -> None:
        files.save_workbench(path, self.workbench)
        self.workbench.undo_stack.set_clean()

    def reset_document(self) -> None:
        fresh = Workbench(dim=self.workbench.dim)
        data = files.workbench_to_dict(fresh)
        data["settings"] = dataclasses.asdict(self.workbench.settings)
        files.apply_dict(self.workbench, data, undoable=False)
        self.workbench.undo_stack.clear()

    def set_stack_text(self, text: str) -> bool:
        try:
            self.workbench.set_stack_text(text)
        except NotationError as exc:
            self.status_message.emit(str(exc), 8000)
            return False
        return True

    def copy_matrix(self, fmt: str) -> None:
        self.matrix_panel.copy_matrix(fmt)

    def export_widget(self) -> QWidget:
        return self
