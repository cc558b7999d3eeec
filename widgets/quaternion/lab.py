"""The quaternion lab: the arcball, the calculator, complex numbers, interpolation side by side
and the operation counts, one tab each, around one ``state.quaternion.QuaternionDocument``.

This module only assembles the views and offers them through the lab contract
(``widgets.common.lab``); each view subscribes to the document itself. Without OpenGL the 3D
views are replaced by ``QtNoOpenGL`` and the rest of the lab works.
"""

from __future__ import annotations

import dataclasses

from PySide6.QtCore import QSettings, Qt
from PySide6.QtGui import QAction, QActionGroup
from PySide6.QtWidgets import (
    QCheckBox,
    QComboBox,
    QHBoxLayout,
    QLabel,
    QMenu,
    QPushButton,
    QSplitter,
    QTabWidget,
    QVBoxLayout,
    QWidget,
)

from state.formatting import format_matrix
from state.i18n import N_, NC_, tr, tr_ctx
from state.quaternion.arcball import ArcballSession
from state.quaternion.document import QuaternionSettings
from transforms import quaternion as Q
from widgets.common.binding import subscribe
from widgets.common.gl_view import QtNoOpenGL, opengl_available
from widgets.common.lab import QtLab

# The readout's width beside one object, and beside the arcball and the trackball.
READOUT_WIDE, READOUT_NARROW = 320, 240
PERSISTENT = ("decimals", "exact", "compare_trackball", "constraint_frame", "show_double_arc")
COPY_FORMATS = {
    "text": NC_("copy format", "Text"),
    "latex": NC_("copy format", "LaTeX"),
    "numpy": NC_("copy format", "NumPy"),
    "glm": NC_("copy format", "GLM (C++)"),
}


class QtQuaternionLab(QtLab):
    def __init__(self, info=None, parent=None, document=None) -> None:
        if info is None:
            from state.labs import lab_info

            info = lab_info("quaternion")
        super().__init__(info, parent, document)
        doc = self.document
        self.session = ArcballSession(doc)
        self.gl_ok, self.gl_reason = opengl_available()

        self.tabs = QTabWidget()
        self.tabs.setObjectName("quaternionTabs")
        self.arcball_page = self._build_arcball_page()
        self.tabs.addTab(self.arcball_page, tr("Arcball"))
        from widgets.quaternion.calculator import QtQuaternionCalculator
        from widgets.quaternion.complex_view import QtComplexPanel
        from widgets.quaternion.opcount_table import QtOperationCounts
        from widgets.quaternion.slerp_view import QtSlerpPanel

        self.calculator = QtQuaternionCalculator(doc, gl=self.gl_ok, reason=self.gl_reason)
        self.tabs.addTab(self.calculator, tr("Calculator"))
        self.complex_panel = QtComplexPanel(doc)
        self.tabs.addTab(self.complex_panel, tr("Complex numbers"))
        self.slerp_panel = QtSlerpPanel(doc, gl=self.gl_ok, reason=self.gl_reason)
        self.tabs.addTab(self.slerp_panel, tr("Interpolation"))
        self.opcount = QtOperationCounts()
        self.tabs.addTab(self.opcount, tr("Operation counts"))

        layout = QVBoxLayout(self)
        layout.setContentsMargins(4, 4, 4, 4)
        layout.addWidget(self.tabs)
        self._view_actions: dict[str, QAction] = {}
        self._view_action_list = self._build_view_actions()
        subscribe(self, [(doc.settings_changed, self._on_settings_change)])

    # ---- the arcball tab ----

    def _build_arcball_page(self) -> QWidget:
        from widgets.quaternion.readout import QtQuaternionReadout

        doc = self.document
        page = QWidget()
        page.setObjectName("arcballPage")
        # Two short rows, so that every control keeps its whole label in a narrow window (the
        # lesson dock beside it) and in Czech.
        bar = QHBoxLayout()
        bar.setContentsMargins(0, 0, 0, 0)
        bar.addWidget(QLabel(tr("Object:")))
        self.object_box = QComboBox()
        self.object_box.setObjectName("objectBox")
        self.object_box.addItem(tr("Airplane"), "airplane")
        self.object_box.addItem(tr("Letter F"), "letter_f")
        self.object_box.currentIndexChanged.connect(self._on_object_chosen)
        bar.addWidget(self.object_box)
        bar.addSpacing(12)
        bar.addWidget(QLabel(tr("Shift+drag turns about:")))
        self.frame_box = QComboBox()
        self.frame_box.setObjectName("constraintFrame")
        self.frame_box.addItem(tr("the view's axes"), "view")
        self.frame_box.addItem(tr("the object's axes"), "object")
        self.frame_box.currentIndexChanged.connect(
            lambda i: self._set("constraint_frame", self.frame_box.itemData(i))
        )
        bar.addWidget(self.frame_box)
        bar.addStretch(1)
        reset = QPushButton(tr("Reset"))
        reset.setObjectName("resetOrientation")
        reset.setToolTip(tr("Reset the orientation") + " (Home)")
        reset.clicked.connect(
            lambda: doc.set_orientation(Q.identity(), tr_ctx("undo", "Reset orientation"))
        )
        bar.addWidget(reset)
        bar2 = QHBoxLayout()
        bar2.setContentsMargins(0, 0, 0, 0)
        self.compare_box = QCheckBox(tr("Compare with a naive trackball"))
        self.compare_box.setObjectName("compareBox")
        self.compare_box.toggled.connect(lambda on: self._set("compare_trackball", on))
        bar2.addWidget(self.compare_box)
        self.reset_trackball_button = QPushButton(tr("Put the trackball back on the arcball"))
        self.reset_trackball_button.setObjectName("resetTrackball")
        self.reset_trackball_button.clicked.connect(self.session.reset_trackball)
        bar2.addWidget(self.reset_trackball_button)
        bar2.addStretch(1)

        if self.gl_ok:
            from widgets.quaternion.arcball_view import QtArcballView, QtTrackballView

            self.arcball_view = QtArcballView(doc, self.session)
            self.trackball_view = QtTrackballView(doc, self.session)
        else:
            self.arcball_view = QtNoOpenGL(self.gl_reason)
            self.arcball_view.setObjectName("arcballView")
            self.trackball_view = QtNoOpenGL(self.gl_reason)
            self.trackball_view.setObjectName("trackballView")
        self.readout = QtQuaternionReadout(doc, self.session)

        self.arcball_splitter = QSplitter(Qt.Orientation.Horizontal)
        self.arcball_splitter.setObjectName("arcballSplitter")
        self.arcball_splitter.addWidget(self.arcball_view)
        self.arcball_splitter.addWidget(self.trackball_view)
        self.arcball_splitter.addWidget(self.readout)
        self.arcball_splitter.setStretchFactor(0, 3)
        self.arcball_splitter.setStretchFactor(1, 2)
        self.arcball_splitter.setStretchFactor(2, 0)
        self.arcball_splitter.setSizes([600, 360, 320])
        for i in range(3):  # a view or the readout dragged to nothing could not be found again
            self.arcball_splitter.setCollapsible(i, False)
        box = QVBoxLayout(page)
        box.setContentsMargins(4, 4, 4, 4)
        box.addLayout(bar)
        box.addLayout(bar2)
        box.addWidget(self.arcball_splitter, 1)
        self._sync_arcball_controls()
        subscribe(self, [(doc.object_changed, self._sync_arcball_controls)])
        return page

    def _on_object_chosen(self, index: int) -> None:
        name = self.object_box.itemData(index)
        if name and name != self.document.content.object:
            self.document.set_object(name)

    def _sync_arcball_controls(self) -> None:
        doc = self.document
        s = doc.settings
        for box, value in (
            (self.object_box, doc.content.object),
            (self.frame_box, s.constraint_frame),
        ):
            i = box.findData(value)
            if i >= 0 and i != box.currentIndex():
                box.blockSignals(True)
                box.setCurrentIndex(i)
                box.blockSignals(False)
        if self.compare_box.isChecked() != s.compare_trackball:
            self.compare_box.blockSignals(True)
            self.compare_box.setChecked(s.compare_trackball)
            self.compare_box.blockSignals(False)
        shown = s.compare_trackball
        if self.trackball_view.isHidden() == shown:
            self.trackball_view.setVisible(shown)
            self._fit_arcball_splitter()
        self.reset_trackball_button.setVisible(shown)

    def _fit_arcball_splitter(self) -> None:
        """The arcball, the trackball (when comparing) and the readout side by side: two
        objects narrow the readout to make room for them. A readout that was hidden (a
        lesson step without it) has no width of its own to keep: it gets the default one,
        never 0, which would leave it shown but collapsed."""
        compare = self.document.settings.compare_trackball
        sizes = self.arcball_splitter.sizes()
        total = sum(sizes) or self.arcball_splitter.width()
        if self.readout.isHidden():
            readout = 0
        elif sizes[2] <= 0:
            readout = READOUT_NARROW if compare else READOUT_WIDE
        else:
            readout = min(sizes[2], READOUT_NARROW) if compare else max(sizes[2], READOUT_WIDE)
        room = max(total - readout, 0)
        first = room * 11 // 20 if compare else room
        self.arcball_splitter.setSizes([first, room - first, readout])

    # ---- the lab contract ----

    def view_settings(self):
        return self.document.settings

    def panel_widgets(self):
        return {
            "arcball": (self.arcball_page,),
            "readout": (self.readout,),
            "calculator": (self.calculator,),
            "complex": (self.complex_panel,),
            "slerp": (self.slerp_panel,),
            "opcount": (self.opcount,),
        }

    def set_visible_panels(self, panels) -> None:
        panels = tuple(panels)
        super().set_visible_panels(panels)
        self.trackball_view.setVisible(self.document.settings.compare_trackball)
        if not self.readout.isHidden() and self.arcball_splitter.sizes()[2] <= 0:
            self._fit_arcball_splitter()
        # The first panel the step names is the tab the student sees first.
        for name in panels:
            widget = self.panel_widgets()[name][0]
            if self.tabs.indexOf(widget) >= 0:
                self.tabs.setCurrentWidget(widget)
                break

    def copy_menu_title(self) -> str:
        return tr("Copy the rotation matrix as")

    def copy_formats(self) -> dict[str, str]:
        return {fmt: tr_ctx("copy format", text) for fmt, text in COPY_FORMATS.items()}

    def copy(self, fmt: str) -> str | None:
        """The orientation's rotation matrix (column vectors) in ``fmt``."""
        from PySide6.QtWidgets import QApplication

        text = format_matrix(Q.to_matrix(self.document.orientation), fmt, decimals=None)
        QApplication.clipboard().setText(text)
        return text

    def export_widget(self) -> QWidget:
        return self

    def figure_widget(self) -> QWidget:
        """What the current tab shows without its controls: the arcball, the calculator's
        three airplanes (not its numbers: on paper they would be the answers), the complex
        plane, the four interpolations, the table of counts."""
        page = self.tabs.currentWidget()
        figures = {
            self.arcball_page: self.arcball_view,
            self.calculator: self.calculator.objects,
            self.complex_panel: self.complex_panel.figure,
            self.slerp_panel: self.slerp_panel.objects,
            self.opcount: self.opcount.table,
        }
        return figures.get(page, page)

    def view_actions(self) -> list[QAction]:
        return self._view_action_list

    def shortcut_rows(self) -> list[tuple[str, str]]:
        return [
            (tr("Turn the object by 15°"), tr("Arrows")),
            (tr("Turn about the axis towards you"), tr("Shift+Left, Shift+Right")),
            (tr("Constrain the drag to one axis"), tr("Shift+drag")),
            (tr("Reset the orientation"), "Home"),
            (tr("Cancel the drag"), "Esc"),
        ]

    def save_settings(self, s: QSettings) -> None:
        for name in PERSISTENT:
            s.setValue(f"{self.lab_id}/{name}", getattr(self.document.settings, name))
        s.setValue(f"{self.lab_id}/tab", self.tabs.currentIndex())

    def restore_settings(self, s: QSettings) -> None:
        defaults = QuaternionSettings()
        values = self.read_settings(s, defaults, PERSISTENT)
        try:
            self.document.update_settings(**values)
        except ValueError:
            pass  # a hand-edited settings file: keep the defaults rather than fail to start
        try:
            tab = int(s.value(f"{self.lab_id}/tab", 0))
        except (TypeError, ValueError):
            tab = 0
        if 0 <= tab < self.tabs.count():
            self.tabs.setCurrentIndex(tab)

    def reset_view_settings(self) -> None:
        self.document.update_settings(**dataclasses.asdict(QuaternionSettings()))
        self.session.reset_trackball()

    # ---- the View menu's part of this lab ----

    def _build_view_actions(self) -> list[QAction]:
        decimals = QMenu(tr("Decimals"), self)
        group = QActionGroup(self)
        for n in (0, 1, 2, 3, 4, 6):
            act = QAction(str(n), self)
            act.setCheckable(True)
            act.setObjectName(f"action_decimals_{n}")
            act.setChecked(self.document.settings.decimals == n)
            act.triggered.connect(lambda _=False, v=n: self._set("decimals", v))
            group.addAction(act)
            decimals.addAction(act)
            self._view_actions[f"decimals={n}"] = act
        out = [decimals.menuAction()]
        for name, text in (
            ("exact", N_("Exact forms (½, √2/2)")),
            ("compare_trackball", N_("Compare with a naive trackball")),
            ("show_double_arc", N_("Show where the drag takes p₀ (twice the arc)")),
        ):
            act = QAction(tr(text), self)
            act.setCheckable(True)
            act.setObjectName(f"action_{name}")
            act.setChecked(bool(getattr(self.document.settings, name)))
            act.toggled.connect(lambda on, n=name: self._set(n, on))
            self._view_actions[name] = act
            out.append(act)
        return out

    def _set(self, name, value) -> None:
        if getattr(self.document.settings, name) != value:
            self.document.update_settings(**{name: value})

    def _on_settings_change(self, old, new) -> None:
        for key, act in self._view_actions.items():
            name, _, value = key.partition("=")
            current = getattr(new, name)
            checked = (str(current) == value) if value else bool(current)
            if act.isChecked() != checked:
                act.blockSignals(True)
                act.setChecked(checked)
                act.blockSignals(False)
        if old.compare_trackball != new.compare_trackball and new.compare_trackball:
            self.session.reset_trackball()
        self._sync_arcball_controls()
