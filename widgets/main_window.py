"""The main window: one tab per lab, a lesson dock, menus, status bar, files and autosave.

It knows labs only through the registry (``state.labs``) and the lab contract
(``widgets.common.lab.QtLab``): a lab's tab is built the first time it is shown, its menus and
View actions are in the menu bar only while its tab is current, and each lab has its own
document, file and undo history.
"""

from __future__ import annotations

import os
from datetime import datetime
from pathlib import Path

from PySide6.QtCore import QPoint, QRect, QSize, QStandardPaths, Qt, QTimer, Signal
from PySide6.QtGui import QAction, QActionGroup, QGuiApplication, QKeySequence
from PySide6.QtWidgets import (
    QApplication,
    QDockWidget,
    QFileDialog,
    QMainWindow,
    QMessageBox,
    QTabWidget,
    QWidget,
)

import about
from state import files, i18n
from state.i18n import N_, tr
from state.labs import lab_entries, lab_info
from widgets.common.binding import updating

ABOUT_EN = (
    "<h3>TransformLab {version}</h3><p>Geometric transformations in 2D and 3D: homogeneous "
    "coordinates, the translate, rotate, scale and shear matrices, composition, Euler angles "
    "and quaternions.</p><p>Built on the lecture <i>Foundations of computer graphics — "
    "geometric transformations in 2D and 3D</i> (Brno 2023).</p><p>Conventions: column vectors "
    "P' = M·P, right-handed coordinates, as in GLM.</p>"
)

AUTOSAVE_INTERVAL_MS = 3000
MAX_RECENT = 8
_QUESTIONS = {
    "open": N_("Save your changes to {name} before opening another file?"),
    "new": N_("Save your changes to {name} before starting a new document?"),
    "lesson": N_("Save your changes to {name} before the lesson step replaces them?"),
    "close": N_("Save your changes to {name} before closing?"),
}
# The same for a document without a file: "Untitled" is no name to put in a sentence (the
# Czech needs its own wording).
_UNTITLED_QUESTIONS = {
    "open": N_("Save your changes to the untitled document before opening another file?"),
    "new": N_("Save your changes to the untitled document before starting a new document?"),
    "lesson": N_(
        "Save your changes to the untitled document before the lesson step replaces them?"
    ),
    "close": N_("Save your changes to the untitled document before closing?"),
}


DEFAULT_SIZE = QSize(1400, 900)
# What a window manager adds around the window (title bar, borders); the real frame is known
# only once the window is shown.
FRAME_ALLOWANCE = QSize(16, 40)


def fit_window_rect(rect: QRect, available: QRect, minimum: QSize | None = None) -> QRect:
    """``rect`` (the frame's top-left, the content's size) shrunk to ``available`` with room
    for a frame, and moved onto it; never smaller than ``minimum``."""
    minimum = minimum or QSize(0, 0)
    room_w = available.width() - FRAME_ALLOWANCE.width()
    room_h = available.height() - FRAME_ALLOWANCE.height()
    w = max(min(rect.width(), room_w), minimum.width(), 1)
    h = max(min(rect.height(), room_h), minimum.height(), 1)
    right = available.x() + available.width() - FRAME_ALLOWANCE.width() - w
    bottom = available.y() + available.height() - FRAME_ALLOWANCE.height() - h
    x = max(min(rect.x(), right), available.x())
    y = max(min(rect.y(), bottom), available.y())
    return QRect(x, y, w, h)


def _available_geometry(screen) -> QRect:
    """The screen's area for windows (without panels and docks); tests give a small one."""
    return screen.availableGeometry() if screen is not None else QRect(0, 0, 1400, 900)


def _saved_rect(value) -> QRect | None:
    try:
        x, y, w, h = (int(v) for v in value)
    except (TypeError, ValueError):
        return None
    return QRect(x, y, w, h) if w > 0 and h > 0 else None


def data_dir() -> Path:
    override = os.environ.get("TRANSFORMLAB_DATA_DIR")
    if override:
        return Path(override)
    loc = QStandardPaths.writableLocation(QStandardPaths.StandardLocation.AppDataLocation)
    return Path(loc or Path.home() / ".transformlab")


class _LabPlaceholder(QWidget):
    """A tab's page until its lab is built (labs are built when first shown)."""

    def __init__(self, lab_id: str, parent=None) -> None:
        super().__init__(parent)
        self.lab_id = lab_id
        self.setObjectName(f"{lab_id}Placeholder")


class QtMainWindow(QMainWindow):
    # A lab's document is about to be / was replaced by File → New or Open or by crash recovery
    # (not by an edit): a lesson exercise that was judging it saves the work it had and lets
    # go. document_replaced says how ("new", "open", "restored"); document_owner() says whose
    # the new document is (a lesson step's, recorded in the autosave, or nobody's).
    document_replacing = Signal(str)
    document_replaced = Signal(str, str)
    # The user answered "Discard" for the lab's unsaved changes.
    document_discarded = Signal(str)
    lab_created = Signal(str)
    language_changed = Signal(str)

    def __init__(self, parent=None) -> None:
        super().__init__(parent)
        from widgets.application import settings

        self._settings = settings()
        self.setObjectName("mainWindow")
        self._autosave_generation = -1
        self._changes = 0
        self.labs: dict = {}  # the labs built so far, by id
        self._paths: dict[str, Path | None] = {}
        self._owners: dict[str, dict | None] = {}  # lab id → the lesson step it shows
        self._lab_menu_actions: list[QAction] = []
        self._lab_view_actions: list[QAction] = []
        self._shown_lab = None

        self.tabs = QTabWidget(self)
        self.tabs.setObjectName("labTabs")
        self.tabs.setAccessibleName("Labs")
        self.tabs.setDocumentMode(True)
        self.setCentralWidget(self.tabs)
        for lab_id, title in lab_entries():  # no lab is imported for its tab
            self.tabs.addTab(_LabPlaceholder(lab_id), tr(title))

        self.lesson_dock = QDockWidget(tr("Lessons"), self)
        self.lesson_dock.setObjectName("lessonDock")
        self.lesson_dock.setAllowedAreas(
            Qt.DockWidgetArea.LeftDockWidgetArea | Qt.DockWidgetArea.RightDockWidgetArea
        )
        self.addDockWidget(Qt.DockWidgetArea.LeftDockWidgetArea, self.lesson_dock)
        self.lesson_dock.hide()  # shown when a lesson player is installed into it

        self._build_menus()
        self.statusBar().setObjectName("statusBar")
        self.statusBar().showMessage(tr("Ready"), 3000)
        self.tabs.currentChanged.connect(self._on_tab_changed)
        self._on_tab_changed(self.tabs.currentIndex())

        self._place_window()
        state = self._settings.value("window/state")
        if state is not None:
            self.restoreState(state)

        self._autosave_timer = QTimer(self)
        self._autosave_timer.setInterval(
            int(os.environ.get("TRANSFORMLAB_AUTOSAVE_MS", AUTOSAVE_INTERVAL_MS))
        )
        self._autosave_timer.timeout.connect(self.autosave)
        self._autosave_timer.start()

    # ---- where the window opens ----

    def _place_window(self) -> None:
        """The first size (DEFAULT_SIZE, centred) or the one saved at the last close, fitted
        to the screen's available area: never larger than the screen, never off it."""
        rect = _saved_rect(self._settings.value("window/rect"))
        legacy = self._settings.value("window/geometry")
        if rect is None and legacy is not None and self.restoreGeometry(legacy):
            rect = QRect(self.pos(), self.size())  # saved by an older version
        screen = QGuiApplication.screenAt(rect.center()) if rect is not None else None
        screen = screen or self.screen() or QGuiApplication.primaryScreen()
        available = _available_geometry(screen)
        if rect is None:
            rect = QRect(QPoint(0, 0), DEFAULT_SIZE)
            rect.moveCenter(available.center())
        fitted = fit_window_rect(rect, available, self.minimumSizeHint())
        self.move(fitted.topLeft())
        self.resize(fitted.size())
        if self._settings.value("window/maximized", False, type=bool):
            self.setWindowState(self.windowState() | Qt.WindowState.WindowMaximized)

    def _save_placement(self) -> None:
        # The frame's top-left (what move() takes) and the content's size, as shown when not
        # maximised: restored as saved, so the window does not creep down at every start.
        if self.isMaximized() or self.isFullScreen():
            normal = self.normalGeometry()
            offset = self.geometry().topLeft() - self.pos()
            rect = [normal.x() - offset.x(), normal.y() - offset.y()]
            rect += [normal.width(), normal.height()]
        else:
            rect = [self.x(), self.y(), self.width(), self.height()]
        self._settings.setValue("window/rect", [str(v) for v in rect])
        self._settings.setValue("window/maximized", self.isMaximized())
        self._settings.remove("window/geometry")

    # ---- labs ----

    def _tab_index(self, lab_id: str) -> int:
        for i in range(self.tabs.count()):
            page = self.tabs.widget(i)
            if getattr(page, "lab_id", None) == lab_id:
                return i
        raise KeyError(f"unknown lab {lab_id!r}")

    def lab(self, lab_id: str):
        """The lab's tab, built now if it was not yet."""
        lab = self.labs.get(lab_id)
        if lab is not None:
            return lab
        info = lab_info(lab_id)
        index = self._tab_index(lab_id)
        lab = info.widget_class()(info, parent=self.tabs)
        lab.restore_settings(self._settings)
        self.labs[lab_id] = lab
        self._paths.setdefault(lab_id, None)
        lab.undo_stack.changed.connect(self._update_undo_actions)
        lab.undo_stack.changed.connect(self._count_change)
        lab.status_message.connect(self._show_status)
        placeholder = self.tabs.widget(index)
        current = self.tabs.currentIndex()
        with updating(self.tabs):
            self.tabs.removeTab(index)
            self.tabs.insertTab(index, lab, info.title_text())
            self.tabs.setCurrentIndex(current)
        placeholder.deleteLater()
        self.lab_created.emit(lab_id)
        if current == index:
            self._show_lab_ui(lab)
        return lab

    @property
    def current_lab(self):
        page = self.tabs.currentWidget()
        lab_id = getattr(page, "lab_id", None)
        return None if lab_id is None else self.lab(lab_id)

    def show_lab(self, lab_id: str):
        lab = self.lab(lab_id)
        self.tabs.setCurrentWidget(lab)
        return lab

    def open_stack_text(self, text: str, lab_id: str = "workbench2d") -> None:
        """``--stack``: open a workbench with this stack; bad text is one clear error."""
        lab = self.show_lab(lab_id)
        lab.document.set_stack_text(text)

    def _on_tab_changed(self, index: int) -> None:
        page = self.tabs.widget(index)
        lab_id = getattr(page, "lab_id", None)
        if lab_id is None:
            return
        lab = self.lab(lab_id)  # builds it on first show
        self._show_lab_ui(lab)

    def _show_lab_ui(self, lab) -> None:
        """The current lab's menus, View actions and Copy formats; the last one's go."""
        if lab is self._shown_lab:
            self._update_undo_actions()
            return
        self._shown_lab = lab
        bar = self.menuBar()
        for act in self._lab_menu_actions:
            bar.removeAction(act)
        for act in self._lab_view_actions:
            self.view_menu.removeAction(act)
        self._lab_menu_actions = [m.menuAction() for m in lab.menus()]
        for act in self._lab_menu_actions:
            bar.insertAction(self.help_menu.menuAction(), act)
        self._lab_view_actions = list(lab.view_actions())
        self.view_menu.addActions(self._lab_view_actions)
        self._fill_copy_menu(lab)
        self._update_undo_actions()

    # ---- menus ----

    def _action(self, text, slot=None, shortcut=None, name=None, checkable=False):
        """An action with ``text`` (translated already)."""
        action = QAction(text, self)
        if shortcut is not None:
            if isinstance(shortcut, (list, tuple)):
                action.setShortcuts([QKeySequence(s) for s in shortcut])
            else:
                action.setShortcut(QKeySequence(shortcut))
        if slot is not None:
            action.triggered.connect(slot)
        if name:
            action.setObjectName(name)
        action.setCheckable(checkable)
        return action

    def _build_menus(self) -> None:
        bar = self.menuBar()
        file_menu = bar.addMenu(tr("&File"))
        file_menu.setObjectName("fileMenu")
        file_menu.addAction(
            self._action(tr("&New"), self.new_document, QKeySequence.StandardKey.New, "actionNew")
        )
        file_menu.addAction(
            self._action(
                tr("&Open…"), self.open_dialog, QKeySequence.StandardKey.Open, "actionOpen"
            )
        )
        self.recent_menu = file_menu.addMenu(tr("Open &Recent"))
        self.recent_menu.setObjectName("recentMenu")
        self.recent_menu.aboutToShow.connect(self._fill_recent)
        file_menu.addAction(
            self._action(tr("&Save"), self.save, QKeySequence.StandardKey.Save, "actionSave")
        )
        file_menu.addAction(
            self._action(
                tr("Save &As…"), self.save_as, QKeySequence.StandardKey.SaveAs, "actionSaveAs"
            )
        )
        file_menu.addSeparator()
        file_menu.addAction(
            self._action(tr("E&xport screenshot…"), self.export_dialog, "Ctrl+E", "actionExport")
        )
        file_menu.addSeparator()
        file_menu.addAction(
            self._action(tr("&Quit"), self.close, QKeySequence.StandardKey.Quit, "actionQuit")
        )

        edit = bar.addMenu(tr("&Edit"))
        edit.setObjectName("editMenu")
        self.undo_action = self._action(
            tr("Undo"), self.undo, QKeySequence.StandardKey.Undo, "actionUndo"
        )
        self.redo_action = self._action(
            tr("Redo"),
            self.redo,
            [QKeySequence.StandardKey.Redo, "Ctrl+Shift+Z", "Ctrl+Y"],
            "actionRedo",
        )
        self.redo_action.setShortcuts(
            list(
                dict.fromkeys(
                    QKeySequence.keyBindings(QKeySequence.StandardKey.Redo)
                    + [QKeySequence("Ctrl+Shift+Z"), QKeySequence("Ctrl+Y")]
                )
            )
        )
        edit.addAction(self.undo_action)
        edit.addAction(self.redo_action)
        edit.addSeparator()
        self.copy_menu = edit.addMenu(tr("Copy as"))
        self.copy_menu.setObjectName("copyMenu")

        view = bar.addMenu(tr("&View"))
        view.setObjectName("viewMenu")
        theme_menu = view.addMenu(tr("Theme"))
        group = QActionGroup(self)
        current_theme = self._settings.value("ui/theme", "system", type=str)
        for key, text in (("system", N_("System")), ("light", N_("Light")), ("dark", N_("Dark"))):
            act = self._action(
                tr(text),
                lambda _=False, k=key: self.set_theme(k),
                name=f"actionTheme_{key}",
                checkable=True,
            )
            act.setChecked(key == current_theme)
            group.addAction(act)
            theme_menu.addAction(act)
        lang_menu = view.addMenu(tr("Language"))
        lgroup = QActionGroup(self)
        for key, text in (("cs", "Čeština"), ("en", "English")):
            act = QAction(text, self)
            act.setCheckable(True)
            act.setChecked(key == i18n.language())
            act.setObjectName(f"actionLanguage_{key}")
            act.triggered.connect(lambda _=False, k=key: self.set_language(k))
            lgroup.addAction(act)
            lang_menu.addAction(act)
        view.addSeparator()
        self.lesson_dock.toggleViewAction().setText(tr("Lessons"))
        view.addAction(self.lesson_dock.toggleViewAction())
        view.addSeparator()  # the current lab's View actions follow
        self.view_menu = view

        lab_menu = bar.addMenu(tr("&Lab"))
        lab_menu.setObjectName("labMenu")
        for i, (lab_id, title) in enumerate(lab_entries()):
            act = self._action(
                tr(title),
                lambda _=False, k=lab_id: self.show_lab(k),
                f"Ctrl+{i + 1}" if i < 9 else None,
                f"actionLab_{lab_id}",
            )
            lab_menu.addAction(act)
        self.lab_menu = lab_menu

        help_menu = bar.addMenu(tr("&Help"))
        help_menu.setObjectName("helpMenu")
        self.help_menu = help_menu
        help_menu.addAction(
            self._action(
                tr("&Keyboard shortcuts"),
                self.show_shortcuts,
                QKeySequence.StandardKey.HelpContents,
                "actionShortcuts",
            )
        )
        help_menu.addAction(
            self._action(tr("&About TransformLab"), self.show_about, None, "actionAbout")
        )

    def _fill_copy_menu(self, lab) -> None:
        self.copy_menu.clear()
        self.copy_menu.setTitle(lab.copy_menu_title())
        formats = lab.copy_formats()
        for i, (fmt, text) in enumerate(formats.items()):
            act = QAction(text, self)
            act.setObjectName(f"actionCopy_{fmt}")
            if i == 0:
                act.setShortcut(QKeySequence("Ctrl+Shift+C"))
            act.triggered.connect(lambda _=False, f=fmt: self.copy_matrix(f))
            self.copy_menu.addAction(act)
        self.copy_menu.setEnabled(bool(formats))

    def _update_undo_actions(self, *_):
        lab = self._shown_lab
        if lab is None:
            return
        stack = lab.undo_stack
        self.undo_action.setEnabled(stack.can_undo)
        self.redo_action.setEnabled(stack.can_redo)
        # The labels were translated when their commands were pushed.
        self.undo_action.setText(
            tr("Undo {label}", label=stack.undo_label) if stack.can_undo else tr("Undo")
        )
        self.redo_action.setText(
            tr("Redo {label}", label=stack.redo_label) if stack.can_redo else tr("Redo")
        )
        self._update_title()

    def document_name(self, lab_id: str | None = None) -> str:
        lab_id = lab_id or self._current_id()
        path = self._paths.get(lab_id) if lab_id else None
        return path.name if path else tr("Untitled")

    def _update_title(self):
        lab = self._shown_lab
        dirty = lab is not None and not lab.undo_stack.is_clean
        # Qt draws the "modified" mark where the [*] placeholder stands, as platforms expect.
        self.setWindowTitle(f"{self.document_name()}[*] — {about.APP_NAME}")
        self.setWindowModified(dirty)

    def _show_status(self, text: str, ms: int = 5000):
        self.statusBar().showMessage(text, ms)

    def _current_id(self) -> str | None:
        return getattr(self.tabs.currentWidget(), "lab_id", None)

    # ---- the current lab's document path ----

    @property
    def document_path(self) -> Path | None:
        lab_id = self._current_id()
        return self._paths.get(lab_id) if lab_id else None

    @document_path.setter
    def document_path(self, path) -> None:
        lab_id = self._current_id()
        if lab_id:
            self._paths[lab_id] = Path(path) if path else None
            self._update_title()

    def path_of(self, lab_id: str) -> Path | None:
        return self._paths.get(lab_id)

    def detach_document(self, lab_id: str) -> None:
        """Let go of the lab's file: what the lab shows next is not that file's content."""
        self._paths[lab_id] = None
        self._update_title()

    def set_document_owner(self, lab_id: str, owner: dict | None) -> None:
        """Whose the lab's document is: ``{"lesson": id, "step": n}`` while a lesson step
        shows its work there, None for the user's own. Kept in the autosave."""
        self._owners[lab_id] = dict(owner) if owner else None

    def document_owner(self, lab_id: str) -> dict | None:
        return self._owners.get(lab_id)

    # ---- edit ----

    def undo(self):
        if self._shown_lab is not None:
            self._shown_lab.undo_stack.undo()

    def redo(self):
        if self._shown_lab is not None:
            self._shown_lab.undo_stack.redo()

    def copy_matrix(self, fmt: str):
        lab = self.current_lab
        if lab is None or fmt not in lab.copy_formats():
            return None
        # First the generic line, so that a lab's own (which matrix: M or Mᵀ) can replace it.
        self._show_status(f"{lab.copy_menu_title()} {lab.copy_formats()[fmt]}", 2000)
        text = lab.copy(fmt)
        if text is None:
            self.statusBar().clearMessage()
        return text

    # ---- files ----

    def new_document(self):
        lab = self.current_lab
        if lab is None or not self.confirm_discard(lab.lab_id, "new"):
            return
        self.document_replacing.emit(lab.lab_id)
        lab.reset_document()
        lab.leave_lesson_view()  # a new document starts from the user's own view settings
        lab.undo_stack.set_clean()
        self.detach_document(lab.lab_id)
        self._owners[lab.lab_id] = None
        self.document_replaced.emit(lab.lab_id, "new")

    def open_dialog(self):
        path, _ = QFileDialog.getOpenFileName(
            self,
            tr("&Open…").replace("&", ""),
            str(self._last_dir()),
            tr("TransformLab files (*.tlab)"),
        )
        if path:
            self.open_file(path)

    def open_file(self, path) -> bool:
        """Open a saved file in its own lab (switching to it); False when it was not opened."""
        try:
            lab_id, data = files.read_document(path)
        except files.FileFormatError as exc:
            QMessageBox.warning(self, tr("Cannot open file"), str(exc))
            return False
        lab = self.lab(lab_id)
        if not self.confirm_discard(lab_id, "open"):
            return False
        self.document_replacing.emit(lab_id)
        try:
            files.load_document(lab.document, data, where=Path(path).name)
        except files.FileFormatError as exc:
            QMessageBox.warning(self, tr("Cannot open file"), str(exc))
            return False
        lab.leave_lesson_view()
        lab.undo_stack.set_clean()
        self._paths[lab_id] = Path(path)
        self._owners[lab_id] = None
        self._add_recent(path)
        self.show_lab(lab_id)
        self._show_status(tr("Opened {path}", path=path))
        self._update_title()
        self.document_replaced.emit(lab_id, "open")
        return True

    def save(self) -> bool:
        if self.document_path is None:
            return self.save_as()
        return self.save_to(self.document_path)

    def save_as(self) -> bool:
        lab_id = self._current_id() or "document"
        start = str(self.document_path or self._last_dir() / f"{lab_id}{files.SUFFIX}")
        path, _ = QFileDialog.getSaveFileName(
            self, tr("Save &As…").replace("&", ""), start, tr("TransformLab files (*.tlab)")
        )
        if not path:
            return False
        if not path.endswith(files.SUFFIX):
            path += files.SUFFIX
        return self.save_to(path)

    def save_to(self, path, lab_id: str | None = None) -> bool:
        lab = self.lab(lab_id) if lab_id else self.current_lab
        try:
            files.save_document(path, lab.lab_id, lab.document)
        except OSError as exc:
            QMessageBox.warning(self, tr("Cannot save file"), f"{path}: {exc.strerror or exc}")
            return False
        lab.undo_stack.set_clean()
        self._paths[lab.lab_id] = Path(path)
        self._add_recent(path)
        self._show_status(tr("Saved {path}", path=path))
        self._update_title()
        return True

    def _last_dir(self) -> Path:
        recent = self.recent_files()
        return Path(recent[0]).parent if recent else Path.home()

    def recent_files(self) -> list[str]:
        value = self._settings.value("files/recent", [])
        if isinstance(value, str):
            value = [value]
        return [v for v in (value or []) if isinstance(v, str)]

    def _add_recent(self, path) -> None:
        path = str(Path(path).resolve())
        recent = [path] + [p for p in self.recent_files() if p != path]
        self._settings.setValue("files/recent", recent[:MAX_RECENT])

    def _fill_recent(self):
        self.recent_menu.clear()
        for path in self.recent_files():
            act = self.recent_menu.addAction(path)
            act.triggered.connect(lambda _=False, p=path: self.open_file(p))
        self.recent_menu.setEnabled(True)

    def confirm_discard(self, lab_id: str, action: str = "close") -> bool:
        """True when the lab's document may be replaced; asks to save unsaved changes with
        the question that fits ``action`` ("open", "new", "lesson", "close")."""
        lab = self.labs.get(lab_id)
        if lab is None or lab.undo_stack.is_clean or os.environ.get("TRANSFORMLAB_NO_PROMPTS"):
            return True
        if self.tabs.currentWidget() is not lab:
            self.show_lab(lab_id)  # the question is about what the student sees
        if self._paths.get(lab_id) is None:
            question = tr(_UNTITLED_QUESTIONS.get(action, _UNTITLED_QUESTIONS["close"]))
        else:
            template = _QUESTIONS.get(action, _QUESTIONS["close"])
            question = tr(template, name=self.document_name(lab_id))
        answer = QMessageBox.question(
            self,
            tr("Unsaved changes"),
            question,
            QMessageBox.StandardButton.Save
            | QMessageBox.StandardButton.Discard
            | QMessageBox.StandardButton.Cancel,
        )
        if answer == QMessageBox.StandardButton.Save:
            return self.save()
        if answer == QMessageBox.StandardButton.Discard:
            if action == "close":
                # Quitting without saving: a lesson's copy of the work goes too. Opening or
                # starting another document only lets the step's document go; the lesson
                # keeps its work, and "Back to the step" brings it back.
                self.document_discarded.emit(lab_id)
            return True
        return False

    def export_dialog(self):
        from widgets.common.export import export_dialog

        export_dialog(self, self.current_lab)

    # ---- autosave and recovery ----

    def _count_change(self):
        self._changes += 1

    def autosave(self, force: bool = False) -> bool:
        """Write every lab's unsaved document when something changed since the last autosave."""
        if not force and self._changes == self._autosave_generation:
            return False
        dirty = {lab_id: lab for lab_id, lab in self.labs.items() if not lab.undo_stack.is_clean}
        if not force and not dirty:
            # Nothing unsaved: a crash now would lose nothing, so leave nothing to restore;
            # but only our own: another instance's (running, or crashed and not yet offered
            # back) is someone's unsaved work.
            data = files.read_autosave(data_dir())
            if data is not None and data.get("pid") == os.getpid():
                files.clear_autosave(data_dir())
            self._autosave_generation = self._changes
            return False
        entries = {
            lab_id: {
                "file": files.document_file(lab_id, lab.document),
                "path": str(self._paths[lab_id]) if self._paths.get(lab_id) else None,
                # A lesson step's work, or the user's own document (recovery gives a lesson
                # step back only its own).
                "owner": self._owners.get(lab_id),
            }
            for lab_id, lab in (dirty or self.labs).items()
        }
        try:
            files.write_autosave(data_dir(), entries)
        except OSError:
            return False
        self._autosave_generation = self._changes
        return True

    def offer_recovery(self) -> bool:
        data = files.read_autosave(data_dir())
        if data is None or data.get("pid") == os.getpid():
            return False
        when = datetime.fromtimestamp(data.get("time", 0)).strftime("%Y-%m-%d %H:%M:%S")
        choice = os.environ.get("TRANSFORMLAB_RESTORE", "ask")
        if choice == "ask":
            answer = QMessageBox.question(
                self,
                tr("Restore unsaved work?"),
                tr(
                    "TransformLab was not closed properly. Restore the work autosaved at {time}?",
                    time=when,
                ),
                QMessageBox.StandardButton.Yes | QMessageBox.StandardButton.No,
            )
            restore = answer == QMessageBox.StandardButton.Yes
        else:
            restore = choice == "yes"
        if restore:
            owners = files.autosave_owners(data)
            for lab_id, (file_data, path) in files.autosave_entries(data).items():
                try:
                    lab = self.lab(lab_id)
                    # Tried on a scratch document first: a damaged entry leaves the lab as
                    # it is (and a lesson step attached to it).
                    files.load_document(lab.info.new_document(), file_data["document"])
                except (KeyError, files.FileFormatError) as exc:
                    self._show_status(str(exc), 8000)
                    continue
                self.document_replacing.emit(lab_id)
                files.load_document(lab.document, file_data["document"], undoable=False)
                lab.undo_stack.clear()
                # Recovered work is unsaved work until it is saved.
                lab.undo_stack.mark_dirty()
                self._paths[lab_id] = Path(path) if path else None
                self._owners[lab_id] = owners.get(lab_id)
                self.document_replaced.emit(lab_id, "restored")
            self._show_status(tr("Restored unsaved work from {time}", time=when), 8000)
        files.clear_autosave(data_dir())
        self._update_title()
        return restore

    # ---- view ----

    def set_theme(self, theme: str):
        from widgets.application import apply_theme

        self._settings.setValue("ui/theme", theme)
        apply_theme(QApplication.instance(), theme)

    def set_language(self, lang: str):
        """Switch the language now: the documents stay, every view is built again in it."""
        from widgets.application import install_qt_translation

        self._settings.setValue("ui/language", lang)
        if lang == i18n.language():
            return
        i18n.set_language(lang)
        install_qt_translation(lang)
        self.retranslate()
        self.language_changed.emit(lang)
        self._show_status(tr("Language: {lang}", lang={"cs": "čeština", "en": "English"}[lang]))

    def retranslate(self) -> None:
        """Build the menus, the labs' views and the lesson player again in the current
        language. The documents, their undo histories, files and the open lesson step stay:
        only the widgets are new (their view settings go through QSettings)."""
        current = self._current_id()
        for lab_id in list(self.labs):
            old = self.labs[lab_id]
            old.save_settings(self._settings)
            info = old.info
            new = info.widget_class()(info, parent=self.tabs, document=old.document)
            new.restore_settings(self._settings)
            new.take_view_from(old)  # a lesson step's view settings stay the step's
            new.status_message.connect(self._show_status)
            index = self.tabs.indexOf(old)
            with updating(self.tabs):
                self.tabs.removeTab(index)
                self.tabs.insertTab(index, new, info.title_text())
            self.labs[lab_id] = new
            old.setParent(None)
            old.deleteLater()
        for i in range(self.tabs.count()):
            lab_id = getattr(self.tabs.widget(i), "lab_id", None)
            if lab_id is not None:
                self.tabs.setTabText(i, tr(dict(lab_entries())[lab_id]))
        self.menuBar().clear()
        self._lab_menu_actions, self._lab_view_actions = [], []
        self._build_menus()
        self.lesson_dock.setWindowTitle(tr("Lessons"))
        self._shown_lab = None
        if current is not None:
            with updating(self.tabs):
                self.tabs.setCurrentIndex(self._tab_index(current))
            self._show_lab_ui(self.lab(current))
        from widgets.lessons.player import install_lesson_player, lesson_player

        if lesson_player(self) is not None:
            install_lesson_player(self, restore=False, show=self.lesson_dock.isVisible())

    def show_about(self):
        QMessageBox.about(
            self,
            tr("&About TransformLab").replace("&", ""),
            tr(ABOUT_EN, version=about.version()),
        )

    def shortcut_rows(self) -> list[tuple[str, str]]:
        rows = []
        native = QKeySequence.SequenceFormat.NativeText

        def walk(menu, prefix: str = "") -> None:
            for act in menu.actions():
                if act.menu() is not None:  # Edit → Copy matrix as → Text
                    walk(act.menu(), act.text().replace("&", "") + ": ")
                    continue
                keys = [
                    seq.toString(native)
                    for seq in act.shortcuts()
                    # The dedicated Undo/Redo/Copy keys of some keyboards are no keys to learn.
                    if not seq.isEmpty() and seq[0].key().value < Qt.Key.Key_Back.value
                ]
                if keys:
                    rows.append((prefix + act.text().replace("&", ""), ", ".join(keys)))

        for menu_action in self.menuBar().actions():
            if menu_action.menu() is not None:
                head = len(rows)
                walk(menu_action.menu())
                if len(rows) > head:  # a menu without keys gets no heading
                    rows.insert(head, (f"<b>{menu_action.text().replace('&', '')}</b>", ""))
        lab = self.current_lab
        if lab is not None:
            rows.extend(lab.shortcut_rows())
        player = self.lesson_dock.widget()
        if hasattr(player, "shortcut_rows"):
            rows.extend(player.shortcut_rows())
        return rows

    def show_shortcuts(self):
        """Help → Keyboard shortcuts (F1): every key, in a table that scrolls."""
        from widgets.common.shortcuts_dialog import QtShortcutsDialog

        dialog = QtShortcutsDialog(self.shortcut_rows(), self)
        dialog.exec()

    # ---- closing ----

    def closeEvent(self, event):
        for lab_id in list(self.labs):
            if not self.confirm_discard(lab_id, "close"):
                event.ignore()
                return
        self._save_placement()
        self._settings.setValue("window/state", self.saveState())
        for lab in self.labs.values():
            lab.save_settings(self._settings)
        self._settings.sync()
        self._autosave_timer.stop()
        files.clear_autosave(data_dir())
        super().closeEvent(event)
