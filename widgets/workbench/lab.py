"""The workbench lab: palette, stack editor, canvas with step-through, matrix and analysis.

This module only assembles the views around one ``state.workbench.Workbench`` (the lab's
document) and offers them through the lab contract (``widgets.common.lab``); each view
subscribes to the document itself.
"""

from __future__ import annotations

import dataclasses
import html
import json

from PySide6.QtCore import QSettings, Qt
from PySide6.QtGui import QAction, QActionGroup, QKeySequence, QShortcut
from PySide6.QtWidgets import QMenu, QSplitter, QTabWidget, QVBoxLayout, QWidget

from state.formatting import prose_number, prose_point, vertex_name
from state.i18n import N_, NC_, tr, tr_ctx, tr_n_lang
from state.notation import kind_title
from state.workbench import WorkbenchSettings
from widgets.common.binding import subscribe, updating
from widgets.common.lab import QtLab

# Settings remembered between runs; the step-through speed and the toggles too: they are
# how this user likes to look at things, not part of any document.
PERSISTENT = (
    "angle_unit",
    "decimals",
    "exact",
    "convention",
    "reading",
    "show_intermediates",
    "show_frame",
    "show_ghost",
    "seconds_per_block",
)
# The formats' names are msgids of the context "copy format".
COPY_FORMATS = {
    "text": NC_("copy format", "Text"),
    "latex": NC_("copy format", "LaTeX"),
    "numpy": NC_("copy format", "NumPy"),
    "glm": NC_("copy format", "GLM (C++)"),
}


class QtWorkbenchLab(QtLab):
    def __init__(self, info=None, parent=None, document=None) -> None:
        if info is None:
            from state.labs import lab_info

            info = lab_info("workbench2d")
        super().__init__(info, parent, document)
        from widgets.common.analysis_panel import QtAnalysisPanel
        from widgets.common.matrix_panel import QtMatrixPanel
        from widgets.common.step_controls import QtStepControls
        from widgets.stack.qt_stack_editor import QtPalette, QtStackEditor
        from widgets.workbench.vertex_table import QtVertexTable

        self.workbench = self.document

        self.palette_view = QtPalette(self.workbench)
        self.stack_editor = QtStackEditor(self.workbench)
        if self.workbench.dim == 3:
            # OpenGL is loaded here, when the 3D tab is first shown, never at start-up.
            from widgets.workbench.canvas3d import QtCanvas3D

            self.canvas = QtCanvas3D(self.workbench)
        else:
            from widgets.workbench.canvas2d import QtCanvas2D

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
        # The sides keep their widths as the window narrows and the centre takes the rest; the
        # 3D view needs the room more than the 2D canvas (its toolbar folds, its picture
        # does not), so its sides start closer to their minimum widths.
        sides = (250, 230) if self.workbench.dim == 3 else (330, 300)
        self.splitter.setSizes([sides[0], 780, sides[1]])
        self._splitters = (self.splitter, left, centre)
        if self.workbench.dim == 3:
            # The step-through's keys [ and ] work in the 3D view too: there the arrows turn
            # the camera and + zooms, so the lesson's "step with the keys" needs keys of its own.
            for key, handler in (
                ("[", self.step_controls.step_back),
                ("]", self.step_controls.step_forward),
            ):
                shortcut = QShortcut(QKeySequence(key), self.canvas)
                shortcut.setContext(Qt.ShortcutContext.WidgetWithChildrenShortcut)
                shortcut.activated.connect(handler)

        layout = QVBoxLayout(self)
        layout.setContentsMargins(4, 4, 4, 4)
        layout.addWidget(self.splitter)
        self._view_actions: dict[str, QAction] = {}
        self._view_action_list = self._build_view_actions()
        subscribe(self, [(self.workbench.settings_changed, self._on_settings_change)])

    # ---- the lab contract ----

    def view_settings(self):
        return self.workbench.settings

    def check_signals(self) -> list:
        # The convention words the feedback ("the block applied first is written rightmost").
        return [self.workbench.changed, self.workbench.settings_changed]

    def panel_widgets(self):
        return {
            "canvas": (self.canvas, self.step_controls),
            "stack": (self.stack_editor,),
            "palette": (self.palette_view,),
            "matrix": (self.matrix_panel,),
            "analysis": (self.analysis_panel,),
        }

    def copy_menu_title(self) -> str:
        return tr("Copy matrix as")

    def copy_formats(self) -> dict[str, str]:
        return {fmt: tr_ctx("copy format", text) for fmt, text in COPY_FORMATS.items()}

    def copy(self, fmt: str) -> str | None:
        text = self.matrix_panel.copy_matrix(fmt)
        self.status_message.emit(
            tr(
                "Copied {what} as {fmt}",
                what=self.matrix_panel.shown_name(),
                fmt=self.copy_formats()[fmt],
            ),
            3000,
        )
        return text

    def copy_matrix(self, fmt: str):
        return self.copy(fmt)

    def view_actions(self) -> list[QAction]:
        return self._view_action_list

    def goal_html(self, step, lang: str) -> str:
        return goal_html(step, lang)

    def apply_step(self, step, *, label=None) -> None:
        super().apply_step(step, label=label)
        camera = getattr(step.state, "camera", None)
        if self.workbench.dim == 3:
            if camera:
                self.canvas.show_preset(camera)
            else:
                self.canvas.fit_view()

    def show_target(self, target) -> None:
        # The 3D view draws no target yet: its exercises name their goal in the text.
        if self.workbench.dim == 2:
            self.canvas.set_target(target)

    def shortcut_rows(self) -> list[tuple[str, str]]:
        """Every key of the workbench beyond the menus, grouped by where it works (Help →
        Keyboard shortcuts); the stack's are read from its actions, so they cannot drift."""
        native = QKeySequence.SequenceFormat.NativeText
        rows: list[tuple[str, str]] = [(f"<b>{tr('In the palette')}</b>", "")]
        rows.append((tr("Add the selected block to the stack"), tr("Enter")))
        rows.append((f"<b>{tr('In the stack (the list of blocks)')}</b>", ""))
        for name in ("delete", "duplicate", "invert", "toggle", "up", "down", "expand", "collapse"):
            action = self.stack_editor.action(name)
            rows.append((action.text(), action.shortcut().toString(native)))
        rows.append((tr("The block's context menu"), "Shift+F10"))
        rows += [
            (f"<b>{tr('In a value field')}</b>", ""),
            (tr("Next / previous value field"), tr("Tab / Shift+Tab")),
            (tr("Step by 5° (0.1)"), tr("Up / Down, mouse wheel")),
            (tr("Step by 0.5° (0.01)"), tr("Shift+Up / Shift+Down")),
            (tr("Step by 50° (1)"), tr("Page Up / Page Down")),
            (tr("Change by dragging"), tr("Drag sideways (Shift finer, Ctrl in 5° steps)")),
            (tr("Apply the typed value"), tr("Enter")),
            (tr("Back to the value in force"), tr("Esc")),
            (f"<b>{tr('In the stack as text')}</b>", ""),
            (tr("Apply the text"), tr("Enter")),
            (tr("Back to the stack in force"), tr("Esc")),
        ]
        if self.workbench.dim == 3:
            rows.append((f"<b>{tr('In the 3D view')}</b>", ""))
            rows += self.canvas.shortcut_rows()
            rows.append((tr("Previous / next block of the step-through"), "[ / ]"))
        else:
            rows += [
                (f"<b>{tr('On the canvas')}</b>", ""),
                (tr("Fit the view to the shapes"), tr("Home, double-click")),
                (tr("Pan / zoom"), tr("Drag / mouse wheel")),
                (tr("Move a vertex"), tr("Drag the vertex")),
            ]
        rows += [
            (f"<b>{tr('Step-through')}</b>", ""),
            (tr("Previous / next block"), "[ / ]"),
            (tr("Step on the slider"), tr("Left / Right, Home, End")),
            (f"<b>{tr('Vertices')}</b>", ""),
            (tr("Remove the selected point or vector"), QKeySequence("Del").toString(native)),
        ]
        return rows

    # ---- hand-outs ----

    def figure_widget(self) -> QWidget:
        # The canvas' drawing without its toolbar (2D: the plot; 3D: the OpenGL view).
        return self.canvas.figure_widget()

    def fit_figure(self) -> None:
        self.canvas.fit_view()

    def sheet_goal_html(self, step, lang: str) -> str:
        if step.exercise is None or step.exercise.typed:
            return ""
        return goal_html(step, lang, matrix=False)

    def sheet_matrices(self, step, solved: bool, lang: str) -> list:
        # Not the goal's matrix: in "build (M⁻¹)ᵀ" or "the real inverse of the shear" it is
        # the answer. What the task gives, its text says.
        from widgets.common.matrix_panel import SheetMatrices, stack_items

        settings = self.workbench.settings
        options = {
            "row": step.state.convention == "row",
            "decimals": settings.decimals,
            "exact": settings.exact,
        }
        out = []
        # The starting stack's matrices, where the step shows them (never an empty "M = I").
        if "matrix" in step.state.panels and any(b.enabled for b in step.state.stack.blocks):
            out.append(SheetMatrices(tr("In the stack:"), stack_items(step.state.stack, **options)))
        ex = step.exercise
        if solved and ex is not None and not ex.typed:
            items = stack_items(ex.solution_stack, **options)
            out.append(SheetMatrices("", items, solution=True))
        return out

    def view_state(self) -> dict:
        return {name: getattr(self.workbench.settings, name) for name in self._persistent()}

    def set_view_state(self, values: dict) -> None:
        try:
            self.workbench.update_settings(**values)
        except ValueError:
            pass

    def save_settings(self, s: QSettings) -> None:
        # The user's own, not those a lesson step set.
        for name, value in self.user_view_state().items():
            s.setValue(f"{self.lab_id}/{name}", value)
        for splitter in self._splitters:
            s.setValue(f"{self.lab_id}/splitter/{splitter.objectName()}", splitter.saveState())
        if self.workbench.dim == 3:
            s.setValue(f"{self.lab_id}/camera", json.dumps(self.canvas.camera.to_dict()))

    def _persistent(self) -> tuple[str, ...]:
        return PERSISTENT + (("normal_face",) if self.workbench.dim == 3 else ())

    def restore_settings(self, s: QSettings) -> None:
        defaults = WorkbenchSettings()
        values = self.read_settings(s, defaults, self._persistent())
        try:
            self.workbench.update_settings(**values)
        except ValueError:
            pass  # a hand-edited settings file: keep the defaults rather than fail to start
        for splitter in self._splitters:
            state = s.value(f"{self.lab_id}/splitter/{splitter.objectName()}")
            if state is not None:
                splitter.restoreState(state)
        if self.workbench.dim == 3:
            self._restore_camera(s.value(f"{self.lab_id}/camera"))

    def _restore_camera(self, raw) -> None:
        from state.camera import Camera, CameraError

        if not raw:
            return
        try:
            camera = Camera.from_dict(json.loads(str(raw)), self.canvas.camera)
        except (CameraError, ValueError, TypeError):
            return  # a damaged setting: keep the default camera rather than fail to start
        self.canvas.restore_camera(camera)

    def reset_view_settings(self) -> None:
        self.workbench.update_settings(**dataclasses.asdict(WorkbenchSettings()))
        if self.workbench.dim == 3:
            # The same camera every time: screenshots and hand-outs are reproducible.
            from widgets.workbench.canvas3d import DEFAULT_CAMERA

            self.canvas.set_camera(DEFAULT_CAMERA)
            self.canvas.fit_view()

    # ---- the View menu's part of this lab ----

    def _build_view_actions(self) -> list[QAction]:
        out: list[QAction] = []
        unit = QMenu(tr("Angle unit"), self)
        self._radio(unit, "angle_unit", (("deg", tr("Degrees")), ("rad", tr("Radians"))))
        decimals = QMenu(tr("Decimals"), self)
        self._radio(decimals, "decimals", tuple((n, str(n)) for n in (0, 1, 2, 3, 4, 6)))
        out += [
            unit.menuAction(),
            decimals.menuAction(),
            self._toggle("exact", tr("Exact forms (½, √2/2)")),
        ]
        out.append(_separator(self))
        out += self._radio(
            None,
            "convention",
            (
                ("column", tr("Column vectors (P' = M·P)")),
                ("row", tr("Row vectors (P' = P·Mᵀ)")),
            ),
        )
        out.append(_separator(self))
        out += self._radio(
            None,
            "reading",
            (
                ("fixed", tr("Object moves in fixed axes")),
                ("moving", tr("Axes move with the object")),
            ),
        )
        out.append(_separator(self))
        out.append(self._toggle("show_intermediates", tr("Show intermediate shapes")))
        out.append(self._toggle("show_frame", tr("Show the moved coordinate frame")))
        out.append(self._toggle("show_ghost", tr("Show the original as a ghost")))
        if self.workbench.dim == 3:
            out.append(_separator(self))
            out.append(self._camera_menu().menuAction())
        return out

    def _camera_menu(self) -> QMenu:
        from widgets.workbench.canvas3d import PRESETS

        menu = QMenu(tr("Camera"), self)
        menu.setObjectName("cameraMenu")
        for name, text in PRESETS:
            act = menu.addAction(tr(text))
            act.setObjectName(f"action_camera_{name}")
            act.triggered.connect(lambda _=False, n=name: self.canvas.show_preset(n))
        menu.addSeparator()
        for projection, text in (
            ("perspective", N_("Perspective")),
            ("orthographic", N_("Orthographic")),
        ):
            act = menu.addAction(tr(text))
            act.setObjectName(f"action_camera_{projection}")
            act.triggered.connect(lambda _=False, p=projection: self.canvas.set_projection(p))
        menu.addSeparator()
        fit = menu.addAction(tr("Fit view"))
        fit.setObjectName("action_camera_fit")
        fit.triggered.connect(self.canvas.fit_view)
        return menu

    def _radio(self, menu, name, options) -> list[QAction]:
        """Exclusive actions for ``options``, (value, translated text) pairs."""
        group = QActionGroup(self)
        actions = []
        for value, text in options:
            act = QAction(text, self)
            act.setCheckable(True)
            act.setObjectName(f"action_{name}_{value}")
            act.setChecked(getattr(self.workbench.settings, name) == value)
            act.triggered.connect(lambda _=False, v=value: self._set(name, v))
            group.addAction(act)
            if menu is not None:
                menu.addAction(act)
            actions.append(act)
            self._view_actions[f"{name}={value}"] = act
        return actions

    def _toggle(self, name, text) -> QAction:
        act = QAction(text, self)
        act.setCheckable(True)
        act.setObjectName(f"action_{name}")
        act.setChecked(bool(getattr(self.workbench.settings, name)))
        act.toggled.connect(lambda on: self._set(name, on))
        self._view_actions[name] = act
        return act

    def _set(self, name, value):
        if getattr(self.workbench.settings, name) != value:
            self.workbench.update_settings(**{name: value})

    def _on_settings_change(self, old, new):
        for key, act in self._view_actions.items():
            name, _, value = key.partition("=")
            current = getattr(new, name)
            checked = (str(current) == value) if value else bool(current)
            if act.isChecked() != checked:
                with updating(act):
                    act.setChecked(checked)


def _separator(parent) -> QAction:
    act = QAction(parent)
    act.setSeparator(True)
    return act


# ---- the goal of a workbench exercise, as the player and hand-outs show it -------------------


def _num(x: float, lang: str) -> str:
    return prose_number(x, lang)


def _vec(v, lang: str) -> str:
    # A decimal comma would make "(1,5, 2)" ambiguous, so Czech separates with a semicolon.
    return prose_point(v, lang)


def _homogeneous(v, lang: str) -> str:
    sep = "; " if lang == "cs" else ", "
    return "[" + sep.join(_num(c, lang) for c in v) + "]"


def goal_html(step, lang: str, matrix: bool = True) -> str:
    """What the exercise asks for, in words and numbers (rich text for the status label);
    without ``matrix`` a goal matrix is only named (a hand-out typesets it on its own)."""
    ex = step.exercise
    goal = ex.goal
    parts = []
    if getattr(goal, "text", None) is not None:
        # The author's words instead of the numbers (a matrix that is the answer).
        parts.append(html.escape(goal.text(lang)))
        return _with_limits(goal, lang, parts)
    if goal.points is not None:
        if goal.of == "shape":
            names = [vertex_name(i) for i in range(len(goal.points))]
        else:
            names = [p.name or f"P{i + 1}" for i, p in enumerate(step.state.points)]
        if getattr(goal, "homogeneous", None) is not None:
            targets = ", ".join(
                f"{n}′ = {_homogeneous(p, lang)}" for n, p in zip(names, goal.homogeneous)
            )
        else:
            targets = ", ".join(f"{n}′{_vec(p, lang)}" for n, p in zip(names, goal.points))
        parts.append(tr("move {names} to {targets}", names=", ".join(names), targets=targets))
    if getattr(goal, "vectors", None) is not None:
        names = [v.name or f"v{i + 1}" for i, v in enumerate(step.state.vectors)]
        targets = ", ".join(f"{n}′{_vec(v, lang)}" for n, v in zip(names, goal.vectors))
        parts.append(tr("turn {names} into {targets}", names=", ".join(names), targets=targets))
    if goal.matrix is not None:
        # Goals are stored for column vectors; a row-vector step shows Mᵀ, as its panel does,
        # so the goal never hands over the answer the student is asked to transpose.
        row_step = step.state.convention == "row"
        name = "Mᵀ" if row_step else "M"
        if matrix:
            shown = [list(col) for col in zip(*goal.matrix)] if row_step else goal.matrix
            cells = [[_num(x, lang) for x in row] for row in shown]
            rows = "".join(
                "<tr>" + "".join(f"<td align='right'>&nbsp;{c}&nbsp;</td>" for c in row) + "</tr>"
                for row in cells
            )
            parts.append(
                f"{tr('build the matrix')} {name} ="
                "<table cellspacing='2' cellpadding='2' style='margin-left:16px;"
                " border-left: 1px solid gray; border-right: 1px solid gray'>" + rows + "</table>"
            )
        else:
            parts.append(f"{tr('build the matrix')} {name}")
    if goal.orientation is not None:
        # Where the object's own axes must point: no quaternion, which chapter 3 has not taught.
        x, y, _z = goal.orientation_axes()
        parts.append(
            tr(
                "turn the object so that its x axis points along {x} and its y axis along {y}",
                x=_vec(x, lang),
                y=_vec(y, lang),
            )
        )
    return _with_limits(goal, lang, parts)


def _with_limits(goal, lang: str, parts: list[str]) -> str:
    text = f"<b>{tr('Goal:')}</b> " + "; ".join(parts)
    limits = []
    if getattr(goal, "min_blocks", None) is not None:
        blocks = tr_n_lang(lang, "{n} block", "{n} blocks", goal.min_blocks)
        limits.append(tr("Use at least {n}.", n=blocks))
    if goal.max_blocks is not None:
        blocks = tr_n_lang(lang, "{n} block", "{n} blocks", goal.max_blocks)
        limits.append(tr("Use at most {n}.", n=blocks))
    if goal.kinds is not None:
        # The palette's names: "Rp" is the notation's name of Rotate about point.
        titles = ", ".join(kind_title(k, lang) for k in goal.kinds)
        limits.append(tr("Use only the blocks {kinds}.", kinds=titles))
    if limits:
        text += "<br>" + " ".join(html.escape(s) for s in limits)
    return text
