"""The Euler gimbal lab: the physical gimbal in 3D, the angles, gimbal lock, the matrix, the
angles along a rotation and the table of names, around one ``state.gimbal.Gimbal``.

This module assembles the views and offers them through the lab contract
(``widgets.common.lab``); each view subscribes to the document itself.
"""

from __future__ import annotations

import dataclasses
import json

from PySide6.QtCore import QSettings, Qt
from PySide6.QtGui import QAction, QActionGroup, QGuiApplication, QKeySequence
from PySide6.QtWidgets import QMenu, QSplitter, QTabWidget, QVBoxLayout, QWidget

from state.camera import Camera, CameraError
from state.gimbal.document import GimbalSettings
from state.i18n import N_, NC_, tr, tr_ctx
from widgets.common.binding import subscribe
from widgets.common.lab import QtLab

# The formats' names are msgids of the context "copy format", as the workbench's.
COPY_FORMATS = {
    "euler": NC_("copy format", "E notation"),
    "text": NC_("copy format", "Matrix as text"),
    "latex": NC_("copy format", "Matrix as LaTeX"),
    "latex_symbolic": NC_("copy format", "Matrix in symbols (LaTeX)"),
    "numpy": NC_("copy format", "NumPy"),
    "glm": NC_("copy format", "GLM (C++)"),
    "quaternion": NC_("copy format", "Quaternion (w, x, y, z)"),
}
PERSISTENT = ("lock_tolerance", "decimals", "show_axes", "show_labels", "path")


def target_matrix(q):
    from state.gimbal.scene import orientation_matrix

    return orientation_matrix(q)


class QtGimbalLab(QtLab):
    def __init__(self, info=None, parent=None, document=None) -> None:
        if info is None:
            from state.labs import lab_info

            info = lab_info("gimbal")
        super().__init__(info, parent, document)
        from widgets.gimbal.controls import QtAngleControls
        from widgets.gimbal.lock_panel import QtLockIndicator
        from widgets.gimbal.matrix_view import QtGimbalMatrix
        from widgets.gimbal.plot import QtEulerPlot
        from widgets.gimbal.table import QtEulerTable
        from widgets.gimbal.view import QtGimbalView

        doc = self.document
        self.gimbal_view = QtGimbalView(doc)
        self.controls = QtAngleControls(doc)
        self.lock_panel = QtLockIndicator(doc)
        self.matrix_view = QtGimbalMatrix(doc)
        self.plot = QtEulerPlot(doc)
        self.table = QtEulerTable(doc)
        self.controls.status.connect(lambda text: self.status_message.emit(text, 6000))

        left = QSplitter(Qt.Orientation.Vertical)
        left.setObjectName("gimbalLeft")
        left.addWidget(self.gimbal_view)
        left.addWidget(self.matrix_view)
        left.setStretchFactor(0, 1)
        left.setStretchFactor(1, 0)
        left.setSizes([440, 230])

        self.side = QTabWidget()
        self.side.setObjectName("gimbalSide")
        self.side.addTab(self.lock_panel, tr("Gimbal lock"))
        self.side.addTab(self.plot, tr("Plot"))
        self.side.addTab(self.table, tr("Names"))

        right = QSplitter(Qt.Orientation.Vertical)
        right.setObjectName("gimbalRight")
        right.addWidget(self.controls)
        right.addWidget(self.side)
        right.setStretchFactor(0, 0)
        right.setStretchFactor(1, 1)
        right.setSizes([250, 420])

        self.splitter = QSplitter(Qt.Orientation.Horizontal)
        self.splitter.setObjectName("gimbalSplitter")
        self.splitter.addWidget(left)
        self.splitter.addWidget(right)
        self.splitter.setStretchFactor(0, 1)
        self.splitter.setStretchFactor(1, 0)
        self.splitter.setSizes([700, 340])  # what is left goes to the 3D view
        self._splitters = (self.splitter, left, right)

        layout = QVBoxLayout(self)
        layout.setContentsMargins(4, 4, 4, 4)
        layout.addWidget(self.splitter)
        self._view_actions: dict[str, QAction] = {}
        self._view_action_list = self._build_view_actions()
        self._menu = self._build_menu()
        subscribe(self, [(doc.settings_changed, self._on_settings_change)])

    # ---- the lab contract ----

    @property
    def gl(self):
        return self.gimbal_view.gl

    def view_settings(self):
        return self.document.settings

    def panel_widgets(self):
        return {
            "view": (self.gimbal_view,),
            "angles": (self.controls,),
            "lock": (self.lock_panel,),
            "matrix": (self.matrix_view,),
            "plot": (self.plot,),
            "table": (self.table,),
        }

    def set_visible_panels(self, panels) -> None:
        super().set_visible_panels(panels)
        # The side opens on the first of its panels the step shows.
        for name in ("lock", "plot", "table"):
            if name in panels:
                self.side.setCurrentWidget(self.panel_widgets()[name][0])
                break

    def apply_step(self, step, *, label=None) -> None:
        super().apply_step(step, label=label)
        # A picture of the step (``screenshot``) shows its target too; the player calls
        # show_target itself whenever the exercise opens or lets go.
        self.show_target(self.lesson_kind.target(step))

    def show_target(self, target) -> None:
        """What the lesson kind's ``target(step)`` gave (``state.gimbal.lesson.GimbalTarget``)
        while an exercise is open: the see-through airplane at its orientation, and the
        controls it holds (the kept angles' fields, sliders and rings; the sequence menus;
        Switch to the other solution) switched off. None: no target, every control free."""
        orientation = getattr(target, "orientation", None)
        keep = tuple(getattr(target, "keep", ()))
        forbid = tuple(getattr(target, "forbid", ()))
        if self.gl is not None:
            self.gl.set_target(None if orientation is None else target_matrix(orientation))
            self.gl.hold(keep)
        fixed = "sequence" in forbid
        other = "other_solution" in forbid or bool(keep)
        self.controls.hold(keep, fixed)
        self.table.hold(sequence=fixed, other=other)
        self._actions["other"].setEnabled(not other)
        self._actions["zero"].setEnabled(not keep)
        self._actions["lock"].setEnabled(1 not in keep)

    def reset_document(self) -> None:
        super().reset_document()
        if self.gl is not None:
            self.gl.set_target(None)

    def copy_formats(self) -> dict[str, str]:
        return {fmt: tr_ctx("copy format", text) for fmt, text in COPY_FORMATS.items()}

    def copy(self, fmt: str) -> str | None:
        doc = self.document
        if fmt == "euler":
            text = doc.pose.text()
        elif fmt == "quaternion":
            q = doc.derived().quaternion
            text = "Q(" + ", ".join(f"{c:.6g}" for c in q) + ")"
        else:
            text = self.matrix_view.matrix_text(fmt)
        QGuiApplication.clipboard().setText(text)
        return text

    def menus(self) -> list[QMenu]:
        return [self._menu]

    def view_actions(self) -> list[QAction]:
        return self._view_action_list

    def export_widget(self) -> QWidget:
        self.matrix_view.wait_symbolic()  # a picture never shows "computing…"
        return self

    # ---- hand-outs ----

    def figure_widget(self) -> QWidget:
        # The 3D gimbal alone (or the notice that there is no OpenGL).
        return self.gl if self.gl is not None else self.gimbal_view

    def sheet_matrices(self, step, solved: bool, lang: str) -> list:
        from state.gimbal.document import Derived, Pose
        from widgets.common.matrix_panel import SheetMatrices
        from widgets.gimbal.matrix_view import pose_items

        tolerance = self.document.settings.lock_tolerance
        out = []
        state = step.state
        # The starting pose's product, where the step shows the matrix (at zero it is I).
        if "matrix" in state.panels and any(state.angles):
            pose = Pose(state.sequence, state.angles)
            caption = tr("At the start, {pose}:", pose=pose.text())
            out.append(SheetMatrices(caption, pose_items(Derived(pose, tolerance))))
        ex = step.exercise
        if solved and ex is not None and not ex.typed:
            work = ex.solution_work
            pose = Pose(work.sequence, work.angles)
            out.append(SheetMatrices("", pose_items(Derived(pose, tolerance)), solution=True))
        return out

    def shortcut_rows(self) -> list[tuple[str, str]]:
        return [
            (tr("Turn a ring"), tr("Drag the ring")),
            (tr("Turn the airplane freely"), tr("Drag the airplane")),
            (tr("Step an angle by 1° (10°, 0.1°)"), tr("Up/Down in its field (Shift, Alt)")),
            (tr("Fine slider"), tr("Shift+drag")),
            *self.gimbal_view.shortcut_rows(),
        ]

    def save_settings(self, s: QSettings) -> None:
        settings = self.document.settings
        for name in PERSISTENT:
            s.setValue(f"{self.lab_id}/{name}", getattr(settings, name))
        s.setValue(f"{self.lab_id}/path_ends", json.dumps(
            [settings.path_start, settings.path_end, settings.spin_axis]))  # fmt: skip
        if self.gl is not None:
            s.setValue(f"{self.lab_id}/camera", json.dumps(self.gl.camera.to_dict()))
        for splitter in self._splitters:
            s.setValue(f"{self.lab_id}/splitter/{splitter.objectName()}", splitter.saveState())

    def restore_settings(self, s: QSettings) -> None:
        defaults = GimbalSettings()
        values = self.read_settings(s, defaults, PERSISTENT)
        try:
            start, end, axis = json.loads(s.value(f"{self.lab_id}/path_ends", "null") or "null")
            values.update(path_start=tuple(start), path_end=tuple(end), spin_axis=tuple(axis))
        except (TypeError, ValueError):
            pass
        try:
            self.document.update_settings(**values)
        except (ValueError, TypeError):
            pass  # a hand-edited settings file: keep the defaults rather than fail to start
        if self.gl is not None:
            raw = s.value(f"{self.lab_id}/camera")
            if raw:
                try:
                    self.gl.set_camera(Camera.from_dict(json.loads(raw), self.gl.home))
                except (CameraError, ValueError, TypeError):
                    pass
        for splitter in self._splitters:
            state = s.value(f"{self.lab_id}/splitter/{splitter.objectName()}")
            if state is not None:
                splitter.restoreState(state)

    def reset_view_settings(self) -> None:
        self.document.update_settings(**dataclasses.asdict(GimbalSettings()))
        if self.gl is not None:
            self.gl.set_camera(self.gl.home)
        self.plot.stop()

    # ---- menus ----

    def _build_menu(self) -> QMenu:
        menu = QMenu(tr("Gimbal"), self)
        menu.setObjectName("gimbalMenu")
        other = menu.addAction(tr("Switch to the other solution"))
        other.setObjectName("actionOtherSolution")
        other.setShortcut(QKeySequence("Ctrl+Shift+O"))
        other.triggered.connect(self.document.switch_to_other_solution)
        zero = menu.addAction(tr("Zero the angles"))
        zero.setObjectName("actionZeroAngles")
        zero.triggered.connect(lambda: self.document.set_angles((0.0, 0.0, 0.0)))
        lock = menu.addAction(tr("Go to gimbal lock"))
        lock.setObjectName("actionGoToLock")
        lock.triggered.connect(self._go_to_lock)
        self._actions = {"other": other, "zero": zero, "lock": lock}
        return menu

    def _go_to_lock(self) -> None:
        doc = self.document
        angles = list(doc.angles)
        angles[1] = doc.derived().lock_pole
        doc.set_angles(angles, "Go to gimbal lock")

    def _build_view_actions(self) -> list[QAction]:
        out = [
            self._toggle("show_axes", N_("Show the rotation axes")),
            self._toggle("show_labels", N_("Show the angle labels")),
        ]
        decimals = QMenu(tr("Angle decimals"), self)
        group = QActionGroup(self)
        for n in (0, 1, 2, 3):
            act = QAction(str(n), self)
            act.setCheckable(True)
            act.setChecked(self.document.settings.decimals == n)
            act.triggered.connect(lambda _=False, n=n: self.document.update_settings(decimals=n))
            group.addAction(act)
            decimals.addAction(act)
            self._view_actions[f"decimals={n}"] = act
        out.append(decimals.menuAction())
        return out

    def _toggle(self, name: str, text: str) -> QAction:
        act = QAction(tr(text), self)
        act.setCheckable(True)
        act.setObjectName(f"action_{name}")
        act.setChecked(bool(getattr(self.document.settings, name)))
        act.toggled.connect(lambda on: self.document.update_settings(**{name: on}))
        self._view_actions[name] = act
        return act

    def _on_settings_change(self, old, new) -> None:
        for key, act in self._view_actions.items():
            name, _, value = key.partition("=")
            current = getattr(new, name)
            checked = (str(current) == value) if value else bool(current)
            if act.isChecked() != checked:
                act.blockSignals(True)
                act.setChecked(checked)
                act.blockSignals(False)
