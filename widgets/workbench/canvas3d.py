"""The 3D view of the workbench: the object before and after the stack, in OpenGL.

What is drawn (each from the document's derived values; nothing is computed here):

- the ground grid (the xy-plane: the world is z-up) and the labelled world axes;
- the original object as a see-through ghost, the transformed object shaded with its edges,
  and with "Steps" the object after every prefix of the stack in fading colours;
- with "Frame" the moving frame: the object's axes x′, y′, z′ after the shown product (and
  after each prefix with "Steps", or each frame of the moving-axes reading);
- the extra points (dots) and vectors (arrows from the origin; a vector ignores translation);
- the axis of each rotation about an axis, carried along while the step-through plays the
  lecture's seven factors, with one line saying what the current factor does;
- the normal of a chosen face both ways: M·n (wrong in general) and (M⁻¹)ᵀ·n (right), with
  the angle between them.

Meshes are built once per shape (``transforms.meshes``) and put in place by item
transforms: an edit of the stack or a move of the camera never rebuilds one. The camera is
view state: the lab keeps it in QSettings, never in undo or files.

Without OpenGL (the offscreen platform, a broken driver) the view is ``QtNoOpenGL``, which
says why and how to get it; the toolbar and the rest of the lab keep working.
"""

from __future__ import annotations

import math

import numpy as np
from PySide6.QtCore import QEvent, QSize, Qt, QTimer, Signal
from PySide6.QtGui import QActionGroup, QColor
from PySide6.QtWidgets import (
    QCheckBox,
    QComboBox,
    QHBoxLayout,
    QLabel,
    QMenu,
    QSizePolicy,
    QToolButton,
    QVBoxLayout,
    QWidget,
)

from state import i18n
from state.camera import Camera, CameraError, preset_orientation
from state.i18n import N_, tr
from state.workbench import view3d
from state.workbench.shapes import SHAPES_3D, vertex_name
from transforms import meshes
from widgets import style
from widgets.common import gl_view
from widgets.common.binding import subscribe, updating
from widgets.common.flow_layout import FlowLayout
from widgets.workbench.canvas_layers import MERGE_POLL_MS, label_number, merge_open, quiet
from widgets.workbench.gl_copies import MAX_COPIES, QtMeshCopies

# The toolbar's presets: (camera preset, label); the keys are the view's own (1, 3, 7, 0).
PRESETS = (
    ("front", N_("Front (1)")),
    ("right", N_("Side (3)")),
    ("top", N_("Top (7)")),
    ("isometric", N_("Isometric (0)")),
)
TOGGLES = (
    ("show_ghost", N_("Ghost"), N_("Show the original as a ghost"), "showGhostButton"),
    ("show_intermediates", N_("Steps"), N_("Show intermediate shapes"), "showIntermediatesButton"),
    ("show_frame", N_("Frame"), N_("Show the moved coordinate frame"), "showFrameButton"),
)
# The opposite sides: the same keys pressed again (the list names them, never "Custom").
MORE_PRESETS = (
    ("back", N_("Back (1 again)")),
    ("left", N_("Left (3 again)")),
    ("bottom", N_("Bottom (7 again)")),
)
DEFAULT_CAMERA = Camera.preset("isometric")
_PRESET_QUATERNIONS = tuple(preset_orientation(name) for name, _text in PRESETS + MORE_PRESETS)
# The toolbar folds its view controls into one menu button when it would need more rows.
MAX_ROWS = 3
# The view's column asks for this width (the splitters give it the room when there is some).
PREFERRED_WIDTH = 560
_WRONG = "#ff7f0e"  # M·n: the colour of a mistake that looks plausible
_RIGHT = "#2ca02c"
_POINT_SIZE = 9.0
_ARROW = meshes.arrow(1.0, 0.03, 0.16, 0.075)
_DOT = meshes.sphere(0.045, 12, 6)


def _rgba(color: str | QColor, alpha: float | None = None) -> tuple[float, float, float, float]:
    c = QColor(color)
    r, g, b, a = c.getRgbF()
    return (r, g, b, a if alpha is None else alpha)


class WrappedNote(QLabel):
    """A note over the view that wraps at the view's width (never cut: "(cos α = v_y…").

    Its height is that of the longest text it may show for the stack (``candidates``), so the
    step-through, which changes the text block by block, never moves the picture under it;
    only a new stack or a new width lays it out again.
    """

    def __init__(self, parent=None) -> None:
        super().__init__(parent)
        self.setWordWrap(True)
        self.setTextFormat(Qt.TextFormat.PlainText)
        self.setContentsMargins(4, 0, 4, 0)
        self.setSizePolicy(QSizePolicy.Policy.Ignored, QSizePolicy.Policy.Fixed)
        self._candidates: list[str] = []
        self.setFixedHeight(0)
        self.setVisible(False)

    def set_note(self, text: str, candidates=()) -> None:
        self._candidates = [text, *candidates]
        if text != self.text():
            self.setText(text)
            self.setAccessibleName(text)
        self._fit()
        if self.isHidden() == bool(text):
            self.setVisible(bool(text))

    def _fit(self) -> None:
        width = max(self.contentsRect().width(), 40)
        key = (width, frozenset(self._candidates))
        if key == getattr(self, "_fitted", None):
            return  # Play changes the text every block, never the room it needs
        self._fitted = key
        fm = self.fontMetrics()
        flags = int(Qt.TextFlag.TextWordWrap)
        height = max(
            (
                fm.boundingRect(0, 0, width, 100000, flags, t).height()
                for t in self._candidates
                if t
            ),
            default=0,
        )
        if height and height + 2 != self.height():
            self.setFixedHeight(height + 2)

    def resizeEvent(self, event) -> None:  # noqa: N802 - Qt override
        super().resizeEvent(event)
        if event.oldSize().width() != event.size().width():
            self._fit()


class _Combo(QComboBox):
    """A combo box as wide as the entry it shows (its list as wide as the longest one), and
    never narrower than ``chars`` characters: the toolbar's flow wraps it onto the next row
    rather than cutting its text ("Perspektiv", "Izometrický (")."""

    def __init__(self, chars: int) -> None:
        super().__init__()
        self._chars = chars
        self.setSizeAdjustPolicy(QComboBox.SizeAdjustPolicy.AdjustToContents)
        self.currentIndexChanged.connect(lambda _i: self.updateGeometry())

    def _text_widths(self) -> tuple[int, int]:
        fm = self.fontMetrics()
        widest = max(
            (fm.horizontalAdvance(self.itemText(i)) for i in range(self.count())), default=0
        )
        return widest, fm.horizontalAdvance(self.currentText())

    def sizeHint(self) -> QSize:  # noqa: N802 - Qt override
        hint = super().sizeHint()
        widest, shown = self._text_widths()
        self.view().setMinimumWidth(hint.width())
        return QSize(hint.width() - max(0, widest - shown), hint.height())

    def minimumSizeHint(self) -> QSize:  # noqa: N802 - Qt override
        hint = self.sizeHint()
        least = super().sizeHint().width() - self._text_widths()[0]
        least += self.fontMetrics().horizontalAdvance("x" * self._chars)
        return QSize(min(hint.width(), least), hint.height())


def _far_number(x: float) -> str:
    """A large distance as a student reads it: 2500, 1 × 10⁵, 1,5 × 10¹² (Czech comma)."""
    if x < 1e4:
        text = label_number(x, 0, False)
    else:
        mantissa, exponent = f"{x:.2e}".split("e")
        mantissa = mantissa.rstrip("0").rstrip(".")
        power = str(int(exponent)).translate(str.maketrans("-0123456789", "⁻⁰¹²³⁴⁵⁶⁷⁸⁹"))
        text = f"{mantissa} × 10{power}"
    return text.replace(".", ",") if i18n.language() == "cs" else text


def _flow_rows(widths: list[int], room: int, spacing: int) -> int:
    """How many rows a flow of items of ``widths`` takes in ``room`` pixels."""
    rows, x = 1, 0
    for w in widths:
        if x and x + w > room:
            rows += 1
            x = 0
        x += w + spacing
    return rows


def _labelled(label: QLabel, control: QWidget) -> QWidget:
    """A label and its control as one item of the toolbar's flow (they wrap together)."""
    box = QWidget()
    row = QHBoxLayout(box)
    row.setContentsMargins(0, 0, 0, 0)
    row.addWidget(label)
    row.addWidget(control)
    return box


def shape_mesh(name: str | None) -> meshes.Mesh | None:
    """The mesh that draws a shipped 3D shape (None: its vertices are drawn as points)."""
    info = SHAPES_3D.get(name) if name else None
    mesh_name = info.mesh if info is not None else None
    if mesh_name is None:
        return None
    if mesh_name not in _MESHES:
        _MESHES[mesh_name] = {
            "cube": meshes.unit_cube,
            "letter_f": meshes.letter_f,
            "airplane": meshes.airplane,
        }[mesh_name]()
    return _MESHES[mesh_name]


_MESHES: dict[str, meshes.Mesh] = {}


class QtCanvas3D(QWidget):
    """The workbench's 3D view. Reads the document; writes back only through its intents
    (the shape, the toggles); the camera is its own view state."""

    camera_changed = Signal(object)

    def __init__(self, workbench, parent=None, camera: Camera | None = None) -> None:
        super().__init__(parent)
        self.workbench = workbench
        self.setObjectName("canvas3d")
        self.setAccessibleName(tr("3D canvas"))
        self.setSizePolicy(QSizePolicy.Policy.Expanding, QSizePolicy.Policy.Expanding)
        self._camera = camera or DEFAULT_CAMERA
        self._mesh_name: str | None = None
        self._pool: list = []  # the intermediate objects (QtMeshCopies), kept from edit to edit
        self._vector_items: list = []
        self._ghost_vector_items: list = []
        self._fitted_once = False
        # Until the student moves the camera, it keeps fitting what is shown (a resize, a new
        # shape, an edit that leaves the picture); a camera of their own is left alone.
        self._auto_fit = True

        self._merge_timer = QTimer(self)
        self._merge_timer.setSingleShot(True)
        self._merge_timer.setInterval(MERGE_POLL_MS)
        self._merge_timer.timeout.connect(self._on_merge_poll)
        self._build_toolbar()
        self.note = WrappedNote()
        self.note.setObjectName("stepNote")
        self.normal_note = WrappedNote()
        self.normal_note.setObjectName("normalNote")
        self.far_note = WrappedNote()
        self.far_note.setObjectName("farNote")
        self._left_out = False  # the last fit left out what no camera could frame with the rest
        self._note_candidates: list[str] = []
        available, reason = gl_view.opengl_available()
        self.view = None
        if available:
            self.view = gl_view.QtGLView(self._camera, home=self._camera)
            self.view.setObjectName("glView")
            self.view.camera_changed.connect(self._on_view_camera)
            self._build_scene()
            body: QWidget = self.view
        else:
            body = gl_view.QtNoOpenGL(reason)
        self.body = body
        layout = QVBoxLayout(self)
        layout.setContentsMargins(0, 0, 0, 0)
        layout.setSpacing(2)
        layout.addLayout(self._toolbar)
        layout.addWidget(self.note)
        layout.addWidget(self.normal_note)
        layout.addWidget(self.far_note)
        # A GL view beside other widgets got 0 px width without a stretch (HEADLESS.md).
        layout.addWidget(body, 1)

        subscribe(
            self,
            [
                (workbench.stack_changed, self._on_stack_change),
                (workbench.step_changed, self._on_step_change),
                (workbench.shape_changed, self._on_shape_change),
                (workbench.points_changed, self._on_points_change),
                (workbench.settings_changed, self._on_settings_change),
            ],
        )
        self._sync_toolbar()
        self._rebuild_shape()
        self._update_all()

    # -- construction ------------------------------------------------------------------------

    def _build_toolbar(self) -> None:
        # A flow, not rows: in a narrower column the controls wrap onto the next line with
        # their whole labels instead of being cut ("Pův", "Perspektiv", "Fi…ew") or holding
        # the window wide. Where even that would take more than MAX_ROWS rows (1024 px with the
        # lesson dock open), the view's controls fold into one menu button, "View", and the
        # view keeps the room.
        bar = FlowLayout(spacing=6)
        bar.setContentsMargins(4, 2, 4, 0)
        label = QLabel(tr("Shape:"))
        self.shape_chooser = _Combo(10)
        self.shape_chooser.setObjectName("shapeChooser")
        self.shape_chooser.setAccessibleName(tr("Shape"))
        lang = i18n.language()
        for name, shape in SHAPES_3D.items():
            self.shape_chooser.addItem(shape.title(lang), name)
        self.shape_chooser.addItem(tr("Edited shape (points)"), None)
        label.setBuddy(self.shape_chooser)
        self.shape_chooser.currentIndexChanged.connect(self._on_shape_chosen)
        bar.addWidget(_labelled(label, self.shape_chooser))
        normals = QLabel(tr("Normals:"))
        self.face_chooser = _Combo(8)
        self.face_chooser.setObjectName("normalFaceChooser")
        self.face_chooser.setAccessibleName(tr("Normal of a face"))
        self.face_chooser.setToolTip(
            tr("Show the normal of this face both ways: M·n (wrong) and (M⁻¹)ᵀ·n (right)")
        )
        normals.setBuddy(self.face_chooser)
        self.face_chooser.currentIndexChanged.connect(self._on_face_chosen)
        normals_box = _labelled(normals, self.face_chooser)

        self._toggles: dict[str, QCheckBox] = {}
        self._toggle_texts: dict[str, str] = {}
        for setting, text, tip, name in TOGGLES:
            button = QCheckBox(tr(text))
            button.setToolTip(tr(tip))
            button.setAccessibleName(tr(tip))
            button.setObjectName(name)
            button.toggled.connect(lambda on, s=setting: self._on_toggle(s, on))
            self._toggles[setting] = button
            self._toggle_texts[setting] = tr(tip)
        self.preset_chooser = _Combo(9)
        self.preset_chooser.setObjectName("viewPreset")
        self.preset_chooser.setAccessibleName(tr("View preset"))
        for name, text in PRESETS + MORE_PRESETS:
            self.preset_chooser.addItem(tr(text), name)
        self.preset_chooser.addItem(tr("Custom"), None)
        self.preset_chooser.setToolTip(tr("View preset"))
        self.preset_chooser.activated.connect(self._on_preset_chosen)
        self.projection_switch = _Combo(9)
        self.projection_switch.setObjectName("projectionSwitch")
        self.projection_switch.setAccessibleName(tr("Projection (P)"))
        self.projection_switch.setToolTip(tr("Projection (P)"))
        self.projection_switch.addItem(tr("Perspective"), "perspective")
        self.projection_switch.addItem(tr("Orthographic"), "orthographic")
        self.projection_switch.activated.connect(self._on_projection_chosen)
        self.fit_button = QToolButton()
        self.fit_button.setObjectName("resetViewButton")
        self.fit_button.setText(tr("Fit view"))
        self.fit_button.setToolTip(tr("Fit the view to the objects (Home in the view)"))
        self.fit_button.setAccessibleName(tr("Fit view"))
        self.fit_button.clicked.connect(self.fit_view)
        self._wide_items: list[QWidget] = [
            *self._toggles.values(),
            normals_box,
            self.preset_chooser,
            self.projection_switch,
            self.fit_button,
        ]
        for item in self._wide_items:
            bar.addWidget(item)
        self.view_menu_button = QToolButton()
        self.view_menu_button.setObjectName("viewMenuButton")
        self.view_menu_button.setText(tr("View"))
        self.view_menu_button.setToolTip(
            tr("Normals, ghost, steps, frame, view presets, projection, fit")
        )
        self.view_menu_button.setAccessibleName(tr("View options"))
        self.view_menu_button.setPopupMode(QToolButton.ToolButtonPopupMode.InstantPopup)
        menu = QMenu(self.view_menu_button)
        menu.aboutToShow.connect(lambda: self._fill_view_menu(menu))
        self.view_menu_button.setMenu(menu)
        self.view_menu_button.hide()
        bar.addWidget(self.view_menu_button)
        self._toolbar = bar
        self._compact = False

    def _fill_view_menu(self, menu: QMenu) -> None:
        """The folded toolbar's menu, built from the state as it is when it opens."""
        menu.clear()
        faces = [
            (self.face_chooser.itemData(i), self.face_chooser.itemText(i))
            for i in range(self.face_chooser.count())
        ]
        if self.face_chooser.isEnabled() and len(faces) > 1:
            sub = menu.addMenu(tr("Normals:").rstrip(":"))
            group = QActionGroup(sub)
            for index, (_face, text) in enumerate(faces):
                action = sub.addAction(text)
                action.setCheckable(True)
                action.setChecked(index == self.face_chooser.currentIndex())
                action.triggered.connect(lambda _c=False, i=index: self._choose_face(i))
                group.addAction(action)
        for setting, button in self._toggles.items():
            action = menu.addAction(self._toggle_texts[setting])
            action.setCheckable(True)
            action.setChecked(button.isChecked())
            action.toggled.connect(button.setChecked)
        menu.addSeparator()
        group = QActionGroup(menu)
        for index in range(self.preset_chooser.count() - 1):  # not "Custom"
            action = menu.addAction(self.preset_chooser.itemText(index))
            action.setCheckable(True)
            action.setChecked(index == self.preset_chooser.currentIndex())
            name = self.preset_chooser.itemData(index)
            action.triggered.connect(lambda _c=False, n=name: self.show_preset(n))
            group.addAction(action)
        menu.addSeparator()
        group = QActionGroup(menu)
        for index in range(self.projection_switch.count()):
            action = menu.addAction(self.projection_switch.itemText(index))
            action.setCheckable(True)
            action.setChecked(index == self.projection_switch.currentIndex())
            value = self.projection_switch.itemData(index)
            action.triggered.connect(lambda _c=False, v=value: self.set_projection(v))
            group.addAction(action)
        menu.addSeparator()
        menu.addAction(self.fit_button.text(), self.fit_view)

    def _choose_face(self, index: int) -> None:
        self.face_chooser.setCurrentIndex(index)

    @property
    def compact(self) -> bool:
        """Whether the view's controls are folded into the "View" menu button."""
        return self._compact

    def _update_toolbar_mode(self) -> None:
        width = self.width() - 8
        if width <= 0:
            return
        items = [self._toolbar.itemAt(0).widget(), *self._wide_items]
        compact = _flow_rows([w.sizeHint().width() for w in items], width, 6) > MAX_ROWS
        if compact == self._compact:
            return
        self._compact = compact
        for w in self._wide_items:
            w.setVisible(not compact)
        self.view_menu_button.setVisible(compact)
        self._toolbar.invalidate()

    def _build_scene(self) -> None:
        v = self.view
        gl = gl_view.gl
        v.add_grid(10.0, 1.0)
        # On software OpenGL every item costs about a millisecond a frame whatever it draws,
        # so things of one kind share an item: the world axes' labels and ours, all lines
        # whose points change with an edit (frames and rotation axes), all dots.
        *_axes, self.labels = v.add_axes(view3d.AXES_LENGTH)
        self._axis_labels = list(self.labels.labels)
        self.lines = gl.GLLinePlotItem(
            pos=np.zeros((2, 3)), mode="lines", width=2.0, antialias=True
        )
        self.lines.setDepthValue(450)
        v.addItem(self.lines)
        self.dots = gl.GLScatterPlotItem(pos=np.zeros((1, 3)), size=_POINT_SIZE)
        self.dots.setGLOptions("translucent")
        self.dots.setDepthValue(460)
        v.addItem(self.dots)
        self.wrong_arrow = v.add_mesh(_ARROW, _rgba(_WRONG), edges=False)
        self.right_arrow = v.add_mesh(_ARROW, _rgba(_RIGHT), edges=False)
        self.ghost_item = None
        self.shown_item = None

    # -- the shape's meshes --------------------------------------------------------------------

    def _rebuild_shape(self) -> None:
        """New items for a new shape (the only time meshes are made)."""
        if self.view is None:
            return
        name = self.workbench.shape.name
        mesh = shape_mesh(name)
        mesh_name = mesh.name if mesh is not None else None
        if mesh_name == self._mesh_name and (self.shown_item is not None or mesh is None):
            return
        for item in [self.ghost_item, self.shown_item, *self._pool]:
            if item is not None:
                self.view.removeItem(item)
        self._pool = []
        self.ghost_item = self.shown_item = None
        self._mesh_name = mesh_name
        if mesh is None:
            return
        ghost = _rgba(style.COLORS["ghost"], 0.22)
        self.ghost_item = self.view.add_mesh(mesh, ghost, edge_color=_rgba("#8c8c8c", 0.8))
        self.shown_item = self.view.add_mesh(mesh, _rgba(style.COLORS["shape"]))

    def _intermediate_items(self, n: int) -> list:
        """Items holding at least n copies of the shape (MAX_COPIES each; made as the stack
        grows, for a new shape, and never for an edit)."""
        mesh = shape_mesh(self.workbench.shape.name)
        while len(self._pool) * MAX_COPIES < n and mesh is not None:
            item = QtMeshCopies(mesh)
            self.view.addItem(item)
            self._pool.append(item)
        return self._pool

    # -- handlers: one per kind of change -------------------------------------------------------

    @quiet
    def _on_stack_change(self, old, new) -> None:
        self._update_all()
        if merge_open(self.workbench.undo_stack):
            self._merge_timer.start()  # a drag or a field's visit: look again once it is over
        else:
            self._keep_in_view()

    def _on_merge_poll(self) -> None:
        if merge_open(self.workbench.undo_stack):
            if self.isVisible():
                self._merge_timer.start()
            return
        self._keep_in_view()

    @quiet
    def _on_step_change(self) -> None:
        self._update_shown()
        self._update_intermediates()
        self._update_note()

    @quiet
    def _on_shape_change(self) -> None:
        self._sync_toolbar()
        self._rebuild_shape()
        self._update_all()
        self.fit_view()

    @quiet
    def _on_points_change(self) -> None:
        self._update_shown()
        self._keep_in_view()

    @quiet
    def _on_settings_change(self, old, new) -> None:
        self._sync_toolbar()
        self._update_all()

    def _sync_toolbar(self) -> None:
        wb = self.workbench
        for setting, button in self._toggles.items():
            on = bool(getattr(wb.settings, setting))
            if button.isChecked() != on:
                with updating(button):
                    button.setChecked(on)
        name = wb.shape.name
        index = self.shape_chooser.findData(name) if name else self.shape_chooser.count() - 1
        if index != self.shape_chooser.currentIndex():
            with updating(self.shape_chooser):
                self.shape_chooser.setCurrentIndex(index)
        info = wb.shape_info()
        faces = info.faces if info is not None else ()
        lang = i18n.language()
        wanted = [("", tr("none"))] + [(f.name, f.title(lang)) for f in faces]
        current = [
            (self.face_chooser.itemData(i), self.face_chooser.itemText(i))
            for i in range(self.face_chooser.count())
        ]
        with updating(self.face_chooser):
            if current != wanted:
                self.face_chooser.clear()
                for data, text in wanted:
                    self.face_chooser.addItem(text, data)
            index = self.face_chooser.findData(wb.settings.normal_face)
            self.face_chooser.setCurrentIndex(max(index, 0))
        self.face_chooser.setEnabled(bool(faces))
        self._sync_camera_controls()
        self._update_toolbar_mode()

    def _sync_camera_controls(self) -> None:
        cam = self._camera
        preset = next(
            (
                i
                for i, q in enumerate(_PRESET_QUATERNIONS)
                if max(abs(a - b) for a, b in zip(cam.orientation, q)) <= 1e-9
            ),
            len(_PRESET_QUATERNIONS),
        )
        if self.preset_chooser.currentIndex() != preset:
            with updating(self.preset_chooser):
                self.preset_chooser.setCurrentIndex(preset)
        index = 0 if cam.projection == "perspective" else 1
        if self.projection_switch.currentIndex() != index:
            with updating(self.projection_switch):
                self.projection_switch.setCurrentIndex(index)

    def _on_toggle(self, setting: str, on: bool) -> None:
        if getattr(self.workbench.settings, setting) != on:
            self.workbench.update_settings(**{setting: on})

    def _on_shape_chosen(self, index: int) -> None:
        name = self.shape_chooser.itemData(index)
        if name is None:
            if self.workbench.shape.name is not None:
                self._sync_toolbar()  # "Edited shape" is a state, not a choice
            return
        if name != self.workbench.shape.name:
            self.workbench.set_shape_name(name)

    def _on_face_chosen(self, index: int) -> None:
        face = self.face_chooser.itemData(index) or ""
        if face != self.workbench.settings.normal_face:
            self.workbench.update_settings(normal_face=face)

    # -- the camera ---------------------------------------------------------------------------

    @property
    def camera(self) -> Camera:
        return self._camera

    def set_camera(self, camera: Camera, *, home: bool = False) -> None:
        """Show ``camera`` (view state: no undo step); ``home`` makes it the Home camera."""
        if not isinstance(camera, Camera):
            raise TypeError(f"expected a state.camera.Camera, got {type(camera).__name__}")
        self._camera = camera
        if self.view is not None:
            self.view.set_camera(camera)
            if home:
                self.view.set_home(camera)
        self._sync_camera_controls()
        self.camera_changed.emit(camera)

    def restore_camera(self, camera: Camera) -> None:
        """The camera the student left last time (QSettings): shown as it was, not refitted."""
        self.set_camera(camera, home=True)
        self._fitted_once = True
        self._auto_fit = False

    def _on_view_camera(self, camera: Camera) -> None:
        self._camera = camera
        self._auto_fit = False
        self._sync_camera_controls()
        self.camera_changed.emit(camera)

    def _aspect(self) -> float:
        w = self.body.width() if self.body.width() > 1 else 640
        h = self.body.height() if self.body.height() > 1 else 480
        return w / h

    def fit_view(self) -> None:
        """Keep the camera's direction; move it so that everything shown fits (what no camera
        can frame with the rest, 10⁵ away, is left out, and the far note says so)."""
        points = view3d.content_points(self.workbench)
        cam = view3d.fitted_camera(self._camera, points, self._aspect())
        self._left_out = view3d.unshown_distance(cam, points, self._aspect()) > 0
        self.set_camera(cam, home=True)
        self._fitted_once = True
        self._auto_fit = True
        self._update_far_note(points)

    def show_preset(self, name: str) -> None:
        """Turn the camera to a preset (front, right/side, top, isometric) and fit."""
        cam = view3d.preset_camera(name, self._camera)
        self._camera = cam
        self.fit_view()

    def set_projection(self, projection: str) -> None:
        try:
            cam = self._camera.with_projection(projection)
        except CameraError:
            return
        self.set_camera(cam)

    def _on_preset_chosen(self, index: int) -> None:
        name = self.preset_chooser.itemData(index)
        if name is not None:
            self.show_preset(name)

    def _on_projection_chosen(self, index: int) -> None:
        self.set_projection(self.projection_switch.itemData(index))

    def _keep_in_view(self) -> None:
        """Refit after an edit when something left the picture, when the content came back
        from where no camera could frame it, or when it shrank to a speck (never during a
        drag): the view is never left blank."""
        if self.view is None or not self.isVisible():
            return
        w, h = max(self.body.width(), 1), max(self.body.height(), 1)
        points = view3d.content_points(self.workbench)
        shown = view3d.shown_points(self._camera, points, w / h)
        if (
            self._left_out
            or len(shown) < len(points)
            or not view3d.project_ok(self._camera, shown, w, h)
            or view3d.too_small(self._camera, points, w, h)
        ):
            self.fit_view()
        else:
            self._update_far_note(points)

    def _update_far_note(self, points=None) -> None:
        points = view3d.content_points(self.workbench) if points is None else points
        far = view3d.unshown_distance(self._camera, points, self._aspect())
        if far <= 0:
            self.far_note.set_note("")
            return
        self.far_note.set_note(
            tr(
                "Part of the picture lies {distance} from the origin, too far to show with the "
                "rest: the view shows what is near the origin.",
                distance=_far_number(far),
            )
        )

    def showEvent(self, event) -> None:
        super().showEvent(event)
        if not self._fitted_once:
            self.fit_view()

    def sizeHint(self):  # noqa: N802 - Qt override
        # The width the view would like whatever the toolbar shows: a folded toolbar must not
        # make the column ask for less, or the splitter gives the room to the side panels.
        hint = super().sizeHint()
        return QSize(max(hint.width(), PREFERRED_WIDTH), hint.height())

    def minimumSizeHint(self):  # noqa: N802 - Qt override
        # The toolbar wraps in a narrow column; a box layout asks only for its one-row
        # height, so the rows it wrapped into are added here.
        hint = super().minimumSizeHint()
        rows = self._toolbar.heightForWidth(max(self.width(), hint.width()))
        one_row = self._toolbar.sizeHint().height()
        return hint.expandedTo(QSize(hint.width(), hint.height() + max(0, rows - one_row)))

    def resizeEvent(self, event) -> None:
        super().resizeEvent(event)
        self._update_toolbar_mode()
        rows = self._toolbar.heightForWidth(self.width())
        if rows != getattr(self, "_toolbar_rows", None):
            self._toolbar_rows = rows
            self.updateGeometry()  # the column asks for the new minimum height
        if self._auto_fit and self._fitted_once:
            self.fit_view()

    # -- drawing -----------------------------------------------------------------------------

    @quiet
    def _update_all(self) -> None:
        # Every line the step-through may show for this stack: the note makes room for the
        # longest once (read per stack, not per frame of Play).
        self._note_candidates = self.workbench.step_notes()
        self._update_ghost()
        self._update_intermediates()
        self._update_shown()
        self._update_note()

    def _update_ghost(self) -> None:
        if self.view is None or self.ghost_item is None:
            return
        self.ghost_item.setVisible(self.workbench.settings.show_ghost)

    def _update_intermediates(self) -> None:
        if self.view is None:
            return
        wb = self.workbench
        prefixes = wb.prefix_matrices()[1:] if wb.settings.show_intermediates else []
        hidden = self._coinciding()
        if self.shown_item is None:  # a shape of points: no meshes to place
            return
        n = len(prefixes)
        items = self._intermediate_items(n)
        colors = self._intermediate_colors(n)
        for j, item in enumerate(items):
            part = range(j * MAX_COPIES, min(n, (j + 1) * MAX_COPIES))
            mats = [
                prefixes[i] if i != hidden and np.all(np.isfinite(prefixes[i])) else None
                for i in part
            ]
            item.set_copies(mats, [colors[i][0] for i in part], [colors[i][1] for i in part])
            item.setVisible(bool(part))

    def _intermediate_colors(self, n: int) -> list[tuple]:
        """(face, edge) RGBA of the n fading intermediates; they depend only on n."""
        cached = getattr(self, "_colors_cache", None)
        if cached is None or cached[0] != n:
            # Pale solid colours, paler the earlier the step (the 2D canvas fades them with
            # alpha; in 3D see-through solids cost a third of a software-rendered frame and
            # read worse where they overlap).
            colors = []
            for i in range(n):
                r, g, b, _a = _rgba(style.intermediate_color(i, n))
                pale = 0.72 - 0.32 * (i + 1) / n
                face = tuple(c + (1.0 - c) * pale for c in (r, g, b)) + (1.0,)
                colors.append((face, (r * 0.7, g * 0.7, b * 0.7, 0.9)))
            self._colors_cache = cached = (n, colors)
        return cached[1]

    def _coinciding(self) -> int | None:
        """The intermediate that is the shown object itself (not drawn twice)."""
        wb = self.workbench
        n = len(wb.stack.blocks)
        if wb.step is None:
            return n - 1 if n else None
        if wb.settings.reading == "fixed" and wb.step == int(wb.step) and wb.step >= 1:
            return int(wb.step) - 1
        return None

    def _frames(self) -> tuple[np.ndarray | None, list[np.ndarray]]:
        wb = self.workbench
        if not wb.settings.show_frame:
            return None, []
        current = wb.shown_matrix()
        if np.array_equal(current, np.eye(4)):
            current = None  # the frame is the world's axes, which are drawn already
        old: list[np.ndarray] = []
        if wb.settings.reading == "moving":
            n = len(wb.stack.blocks)
            k = n if wb.step is None else int(math.floor(wb.step))
            old = wb.moving_frames()[: k + 1]
        elif wb.settings.show_intermediates:
            old = wb.prefix_matrices()[:-1]
        eye = np.eye(4)
        keep = [m for m in old if not np.array_equal(m, eye)]
        if current is not None:
            keep = [m for m in keep if not np.array_equal(m, current)]
        return current, keep

    def _update_shown(self) -> None:
        if self.view is None:
            return
        wb = self.workbench
        shown = wb.shown_matrix()
        labels = []
        if self.shown_item is not None:
            ok = bool(np.all(np.isfinite(shown)))
            self.shown_item.setVisible(ok)
            if ok:
                self.shown_item.set_matrix(shown)
        # A shape of points (or an edited shape): dots with their names. Primes mark images
        # only (view3d.image_labels): an empty stack shows P, not P′.
        identity = bool(np.array_equal(shown, np.eye(4)))
        ghost = wb.settings.show_ghost
        dots, ghost_dots = [], []
        if self.shown_item is None:
            verts = wb.transformed_vertices()
            for i, (p, q) in enumerate(zip(wb.shape.array(), verts)):
                at, where = view3d.image_labels(vertex_name(i), p, q, identity)
                dots.append((q, style.COLORS["shape"]))
                labels.append((q + 0.08, at, style.fg(self.palette())))
                if ghost:
                    ghost_dots.append(p)
                    if where:
                        labels.append((p - 0.08, where, style.COLORS["ghost"]))
        # Extra points and vectors.
        moved = wb.transformed_points()
        vectors, ghost_vectors = [], []
        taken = []  # where the points are labelled (the axis' own P is not labelled twice)
        for index, (p, m) in enumerate(zip(wb.points, moved)):
            name = wb.point_name(index)
            m = np.asarray(m, dtype=float)
            before = np.array(p.coords(3), dtype=float)
            at, where = view3d.image_labels(name, before, m, identity)
            if p.is_vector:
                vectors.append(m)
                labels.append((m * 1.08, at, style.COLORS["vector"]))
                if ghost:
                    ghost_vectors.append(before)
                    if where:
                        labels.append((before * 1.08, where, style.COLORS["ghost"]))
            else:
                dots.append((m, style.COLORS["point"]))
                labels.append((m + 0.1, at, style.COLORS["point"]))
                taken.append(m)
                if ghost:
                    ghost_dots.append(before)
                    if where:
                        # Below the ghost: another point's image may land here.
                        labels.append((before - 0.12, where, style.COLORS["ghost"]))
        axes = wb.rotation_axes()
        for axis in axes:
            if np.linalg.norm(axis.point) > 1e-9:  # the axis' point P, where it is now
                dots.append((axis.point, style.COLORS["highlight"]))
                if not any(np.allclose(axis.point, t, atol=1e-6) for t in taken):
                    labels.append((axis.point + 0.12, "P", style.COLORS["highlight"]))
        self._set_dots(
            [d[0] for d in dots] + ghost_dots,
            [d[1] for d in dots] + [style.COLORS["ghost"]] * len(ghost_dots),
            [_POINT_SIZE] * len(dots) + [_POINT_SIZE - 2] * len(ghost_dots),
        )
        self._vector_items = self._place_arrows(
            self._vector_items, vectors, _rgba(style.COLORS["vector"])
        )
        self._ghost_vector_items = self._place_arrows(
            self._ghost_vector_items, ghost_vectors, _rgba(style.COLORS["ghost"], 0.45)
        )
        # The frames (the current one strong, the others faint) and the rotation axes.
        current, old = self._frames()
        segs, colors = self._frame_lines([current] if current is not None else [], 1.0)
        more, more_colors = self._frame_lines(old, 0.4)
        segs, colors = [*segs, *more], [*colors, *more_colors]
        if current is not None and np.all(np.isfinite(current)):
            tips = view3d.frame_segments([current])[[1, 3, 5]]
            for tip, name, key in zip(tips, ("x′", "y′", "z′"), ("frame_x", "frame_y", "frame_z")):
                labels.append((tip * 1.0, name, style.COLORS[key]))
        for axis in axes:
            half = 3.0 if axis.active else 2.0
            segs += [axis.point - half * axis.direction, axis.point + half * axis.direction]
            color = _rgba(style.COLORS["highlight"], 1.0 if axis.active else 0.55)
            colors += [color, color]
            labels.append((axis.point + half * axis.direction * 1.05, tr("v"), "#ff7f0e"))
        self._set_lines(segs, colors)
        # The normal of the chosen face.
        self._update_normals(labels)
        labels = [(p, t, c) for p, t, c in labels if np.all(np.isfinite(p))]
        self.labels.set_labels(self._axis_labels + labels)

    def _update_normals(self, labels: list) -> None:
        wb = self.workbench
        fn = wb.face_normal()
        shown = fn is not None and np.all(np.isfinite(fn.at))
        for item, direction in (
            (self.wrong_arrow, fn.wrong if shown else None),
            (self.right_arrow, fn.right if shown else None),
        ):
            if direction is None:
                item.setVisible(False)
                continue
            item.set_matrix(meshes.arrow_matrix(fn.at, 0.6 * direction, 1.0))
            item.setVisible(True)
        together = fn is not None and fn.angle is not None and fn.angle < math.radians(8)
        if shown and together:  # one arrow over the other: one label for both
            labels.append((fn.at + 0.72 * fn.right, "M·n = (M⁻¹)ᵀ·n", _RIGHT))
        else:
            if shown and fn.wrong is not None:
                labels.append((fn.at + 0.72 * fn.wrong, "M·n", _WRONG))
            if shown and fn.right is not None:
                labels.append((fn.at + 0.72 * fn.right, "(M⁻¹)ᵀ·n", _RIGHT))
        self._update_normal_note(fn)

    def _update_normal_note(self, fn) -> None:
        if fn is None:
            self.normal_note.set_note("")
            return
        face = fn.face.title(i18n.language())
        if fn.right is None:
            text = tr("{face}: no normal matrix: {reason}", face=face, reason=fn.reason)
        elif fn.angle is not None and fn.angle < 1e-9:
            text = tr(
                "{face}: M·n and (M⁻¹)ᵀ·n point the same way: M keeps right angles here",
                face=face,
            )
        else:
            angle = label_number(math.degrees(fn.angle or 0.0), 1, False) + "°"
            if i18n.language() == "cs":
                angle = angle.replace(".", ",")
            text = tr(
                "{face}: M·n (orange, wrong) and (M⁻¹)ᵀ·n (green, right) are {angle} apart",
                face=face,
                angle=angle,
            )
        self.normal_note.set_note(text)

    def _update_note(self) -> None:
        self.note.set_note(self.workbench.step_note(), self._note_candidates)

    # -- helpers -----------------------------------------------------------------------------

    def _fmt(self, x: float) -> str:
        s = self.workbench.settings
        return label_number(x, s.decimals, s.exact)

    def _set_dots(self, points, colors, sizes) -> None:
        item = self.dots
        if not len(points):
            item.setVisible(False)
            return
        pos = np.asarray(points, dtype=np.float32).reshape(-1, 3)
        rgba = np.array([_rgba(c) for c in colors], dtype=np.float32)
        item.setData(pos=pos, color=rgba, size=np.asarray(sizes, dtype=np.float32))
        item.setVisible(True)

    def _set_lines(self, segments, colors) -> None:
        item = self.lines
        if not len(segments):
            item.setVisible(False)
            return
        item.setData(
            pos=np.asarray(segments, dtype=np.float32),
            color=np.asarray(colors, dtype=np.float32),
        )
        item.setVisible(True)

    @staticmethod
    def _frame_lines(matrices, alpha: float) -> tuple[list, list]:
        """End points and colours of the x, y, z axes of ``matrices``' frames."""
        mats = [m for m in matrices if np.all(np.isfinite(m))]
        if not mats:
            return [], []
        segs = view3d.frame_segments(mats)
        axis_colors = [_rgba(style.COLORS[k], alpha) for k in ("frame_x", "frame_y", "frame_z")]
        return list(segs), [c for _ in mats for c in axis_colors for _ in (0, 1)]

    def _place_arrows(self, items: list, vectors, color) -> list:
        while len(items) < len(vectors):
            items.append(self.view.add_mesh(_ARROW, color, edges=False))
        for item, v in zip(items, [*vectors, *[None] * (len(items) - len(vectors))]):
            length = float(np.linalg.norm(v)) if v is not None else 0.0
            if v is None or not math.isfinite(length) or length < 1e-9:
                item.setVisible(False)
                continue
            item.set_color(color)
            item.set_matrix(meshes.arrow_matrix((0, 0, 0), v, 1.0))
            item.setVisible(True)
        return items

    # -- Qt ----------------------------------------------------------------------------------

    def changeEvent(self, event) -> None:
        if event.type() in (QEvent.Type.PaletteChange, QEvent.Type.StyleChange):
            self._update_all()
        super().changeEvent(event)

    def shortcut_rows(self) -> list[tuple[str, str]]:
        return self.view.shortcut_rows() if self.view is not None else []

    def figure_widget(self) -> QWidget:
        """The picture without the toolbar (hand-outs print it): the OpenGL view, or the
        notice in its place."""
        return self.body

    def keyPressEvent(self, event) -> None:
        # The view's keys work from anywhere in the canvas (the toolbar, the note).
        if self.view is not None and event.key() in (
            Qt.Key.Key_1,
            Qt.Key.Key_3,
            Qt.Key.Key_7,
            Qt.Key.Key_0,
            Qt.Key.Key_P,
            Qt.Key.Key_Home,
        ):
            self.view.keyPressEvent(event)
            return
        super().keyPressEvent(event)
