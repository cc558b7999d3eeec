"""The main window: one tab per lab, a lesson dock, menus, status bar, files and autosave."""

from __future__ import annotations

import os
from datetime import datetime
from pathlib import Path

from PySide6.QtCore import QStandardPaths, Qt, QTimer
from PySide6.QtGui import QAction, QActionGroup, QKeySequence
from PySide6.QtWidgets import (
    QApplication,
    QDockWidget,
    QFileDialog,
    QMainWindow,
    QMessageBox,
    QTabWidget,
)

from state import files, i18n
from state.i18n import tr
from widgets.labs import LABS

i18n.register(
    {
        "&File": "&Soubor",
        "&Edit": "Úp&ravy",
        "&View": "&Zobrazení",
        "&Lab": "&Laboratoř",
        "&Help": "&Nápověda",
        "&New": "&Nový",
        "&Open…": "&Otevřít…",
        "Open &Recent": "Otevřít &nedávné",
        "&Save": "&Uložit",
        "Save &As…": "Uložit &jako…",
        "E&xport screenshot…": "E&xportovat snímek…",
        "&Quit": "&Konec",
        "Undo": "Zpět",
        "Redo": "Znovu",
        "Undo {label}": "Zpět: {label}",
        "Redo {label}": "Znovu: {label}",
        "Copy matrix as": "Kopírovat matici jako",
        "Text": "Text",
        "Theme": "Vzhled",
        "System": "Systémový",
        "Light": "Světlý",
        "Dark": "Tmavý",
        "Language": "Jazyk",
        "The language changes when TransformLab starts next time.": (
            "Jazyk se změní při příštím spuštění TransformLabu."
        ),
        "&About TransformLab": "&O aplikaci TransformLab",
        "&Keyboard shortcuts": "&Klávesové zkratky",
        "Lessons": "Lekce",
        "Ready": "Připraveno",
        "Saved {path}": "Uloženo {path}",
        "Opened {path}": "Otevřeno {path}",
        "Cannot open file": "Soubor nelze otevřít",
        "Cannot save file": "Soubor nelze uložit",
        "TransformLab workbench (*.tlab)": "Pracoviště TransformLab (*.tlab)",
        "Unsaved changes": "Neuložené změny",
        "Save your changes before closing?": "Uložit změny před zavřením?",
        "Restore unsaved work?": "Obnovit neuloženou práci?",
        "TransformLab was not closed properly. Restore the work autosaved at {time}?": (
            "TransformLab nebyl řádně ukončen. Obnovit práci automaticky uloženou v {time}?"
        ),
        "Restored unsaved work from {time}": "Obnovena neuložená práce z {time}",
        "about_text": (
            "<h3>TransformLab {version}</h3><p>Geometrické transformace ve 2D a 3D: "
            "homogenní souřadnice, matice posunutí, otočení, změny měřítka a zkosení, "
            "skládání transformací, Eulerovy úhly a kvaterniony.</p>"
            "<p>Podle přednášky <i>Základy počítačové grafiky — Geometrické transformace "
            "ve 2D a 3D</i> (Brno 2023).</p><p>Konvence: sloupcové vektory P' = M·P, "
            "pravotočivá soustava, jako GLM.</p>"
        ),
        "Shortcuts": "Zkratky",
    }
)

ABOUT_EN = (
    "<h3>TransformLab {version}</h3><p>Geometric transformations in 2D and 3D: homogeneous "
    "coordinates, the translate, rotate, scale and shear matrices, composition, Euler angles "
    "and quaternions.</p><p>Built on the lecture <i>Foundations of computer graphics — "
    "geometric transformations in 2D and 3D</i> (Brno 2023).</p><p>Conventions: column vectors "
    "P' = M·P, right-handed coordinates, as in GLM.</p>"
)

AUTOSAVE_INTERVAL_MS = 3000
MAX_RECENT = 8


def data_dir() -> Path:
    override = os.environ.get("TRANSFORMLAB_DATA_DIR")
    if override:
        return Path(override)
    loc = QStandardPaths.writableLocation(QStandardPaths.StandardLocation.AppDataLocation)
    return Path(loc or Path.home() / ".transformlab")


class QtMainWindow(QMainWindow):
    def __init__(self, parent=None) -> None:
        super().__init__(parent)
        from widgets.application import settings

        self._settings = settings()
        self.setObjectName("mainWindow")
        self.setWindowTitle("TransformLab")
        self.document_path: Path | None = None
        self._autosave_generation = -1

        self.tabs = QTabWidget(self)
        self.tabs.setObjectName("labTabs")
        self.tabs.setAccessibleName("Labs")
        self.tabs.setDocumentMode(True)
        self.setCentralWidget(self.tabs)
        self.labs = {}
        for spec in LABS:
            lab = spec.create(parent=self.tabs)
            self.labs[spec.lab_id] = lab
            self.tabs.addTab(lab, spec.title())
            lab.undo_stack.changed.connect(self._update_undo_actions)
            if hasattr(lab, "status_message"):
                lab.status_message.connect(self._show_status)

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
        self.tabs.currentChanged.connect(self._update_undo_actions)
        self._update_undo_actions()

        self.resize(1400, 900)
        geometry = self._settings.value("window/geometry")
        if geometry is not None:
            self.restoreGeometry(geometry)
        state = self._settings.value("window/state")
        if state is not None:
            self.restoreState(state)

        self._autosave_timer = QTimer(self)
        self._autosave_timer.setInterval(
            int(os.environ.get("TRANSFORMLAB_AUTOSAVE_MS", AUTOSAVE_INTERVAL_MS))
        )
        self._autosave_timer.timeout.connect(self.autosave)
        self._autosave_timer.start()
        self._changes = 0
        for lab in self.labs.values():
            lab.undo_stack.changed.connect(self._count_change)

    # ---- the current lab ----

    @property
    def current_lab(self):
        return self.tabs.currentWidget()

    def lab(self, lab_id: str):
        return self.labs[lab_id]

    def show_lab(self, lab_id: str):
        lab = self.labs[lab_id]
        self.tabs.setCurrentWidget(lab)
        return lab

    def open_stack_text(self, text: str) -> None:
        """``--stack``: open the 2D workbench with this stack; bad text is one clear error."""
        lab = self.show_lab("workbench2d")
        lab.workbench.set_stack_text(text)

    # ---- menus ----

    def _action(self, text, slot=None, shortcut=None, name=None, checkable=False):
        action = QAction(tr(text), self)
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
            self._action("&New", self.new_document, QKeySequence.StandardKey.New, "actionNew")
        )
        file_menu.addAction(
            self._action("&Open…", self.open_dialog, QKeySequence.StandardKey.Open, "actionOpen")
        )
        self.recent_menu = file_menu.addMenu(tr("Open &Recent"))
        self.recent_menu.setObjectName("recentMenu")
        self.recent_menu.aboutToShow.connect(self._fill_recent)
        file_menu.addAction(
            self._action("&Save", self.save, QKeySequence.StandardKey.Save, "actionSave")
        )
        file_menu.addAction(
            self._action("Save &As…", self.save_as, QKeySequence.StandardKey.SaveAs, "actionSaveAs")
        )
        file_menu.addSeparator()
        file_menu.addAction(
            self._action("E&xport screenshot…", self.export_dialog, "Ctrl+E", "actionExport")
        )
        file_menu.addSeparator()
        file_menu.addAction(
            self._action("&Quit", self.close, QKeySequence.StandardKey.Quit, "actionQuit")
        )

        edit = bar.addMenu(tr("&Edit"))
        edit.setObjectName("editMenu")
        self.undo_action = self._action(
            "Undo", self.undo, QKeySequence.StandardKey.Undo, "actionUndo"
        )
        self.redo_action = self._action(
            "Redo",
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
        copy_menu = edit.addMenu(tr("Copy matrix as"))
        copy_menu.setObjectName("copyMenu")
        for fmt, text, key in (
            ("text", "Text", "Ctrl+Shift+C"),
            ("latex", "LaTeX", None),
            ("numpy", "NumPy", None),
            ("glm", "GLM (C++)", None),
        ):
            copy_menu.addAction(
                self._action(
                    text, lambda _=False, f=fmt: self.copy_matrix(f), key, f"actionCopy_{fmt}"
                )
            )

        view = bar.addMenu(tr("&View"))
        view.setObjectName("viewMenu")
        theme_menu = view.addMenu(tr("Theme"))
        group = QActionGroup(self)
        current_theme = self._settings.value("ui/theme", "system", type=str)
        for key, text in (("system", "System"), ("light", "Light"), ("dark", "Dark")):
            act = self._action(
                text,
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
        self.view_menu = view

        lab_menu = bar.addMenu(tr("&Lab"))
        lab_menu.setObjectName("labMenu")
        for i, spec in enumerate(LABS):
            act = self._action(
                spec.title_en,
                lambda _=False, k=spec.lab_id: self.show_lab(k),
                f"Ctrl+{i + 1}",
                f"actionLab_{spec.lab_id}",
            )
            lab_menu.addAction(act)
        self.lab_menu = lab_menu

        help_menu = bar.addMenu(tr("&Help"))
        help_menu.setObjectName("helpMenu")
        help_menu.addAction(
            self._action(
                "&Keyboard shortcuts",
                self.show_shortcuts,
                QKeySequence.StandardKey.HelpContents,
                "actionShortcuts",
            )
        )
        help_menu.addAction(
            self._action("&About TransformLab", self.show_about, None, "actionAbout")
        )

        for lab in self.labs.values():
            if hasattr(lab, "populate_menus"):
                lab.populate_menus(self)

    def _update_undo_actions(self, *_):
        lab = self.current_lab
        stack = getattr(lab, "undo_stack", None)
        if stack is None:
            return
        self.undo_action.setEnabled(stack.can_undo)
        self.redo_action.setEnabled(stack.can_redo)
        self.undo_action.setText(
            tr("Undo {label}", label=tr(stack.undo_label)) if stack.can_undo else tr("Undo")
        )
        self.redo_action.setText(
            tr("Redo {label}", label=tr(stack.redo_label)) if stack.can_redo else tr("Redo")
        )
        self._update_title()

    def _update_title(self):
        name = self.document_path.name if self.document_path else None
        stack = getattr(self.current_lab, "undo_stack", None)
        dirty = stack is not None and not stack.is_clean
        # Qt draws the "modified" mark where the [*] placeholder stands, as platforms expect.
        title = "TransformLab[*]" if not name else f"{name}[*] — TransformLab"
        self.setWindowTitle(title)
        self.setWindowModified(dirty)

    def _show_status(self, text: str, ms: int = 5000):
        self.statusBar().showMessage(text, ms)

    # ---- edit ----

    def undo(self):
        stack = getattr(self.current_lab, "undo_stack", None)
        if stack is not None:
            stack.undo()

    def redo(self):
        stack = getattr(self.current_lab, "undo_stack", None)
        if stack is not None:
            stack.redo()

    def copy_matrix(self, fmt: str):
        lab = self.current_lab
        if hasattr(lab, "copy_matrix"):
            lab.copy_matrix(fmt)
            self._show_status(tr("Copy matrix as") + f" {fmt}", 2000)

    # ---- files ----

    def _lab_for_files(self):
        return self.labs["workbench2d"]

    def new_document(self):
        if not self._maybe_save():
            return
        lab = self._lab_for_files()
        lab.reset_document()
        self.document_path = None
        self._update_title()

    def open_dialog(self):
        if not self._maybe_save():
            return
        path, _ = QFileDialog.getOpenFileName(
            self,
            tr("&Open…").replace("&", ""),
            str(self._last_dir()),
            tr("TransformLab workbench (*.tlab)"),
        )
        if path:
            self.open_file(path)

    def open_file(self, path) -> bool:
        lab = self._lab_for_files()
        try:
            lab.open_file(path)
        except files.FileFormatError as exc:
            QMessageBox.warning(self, tr("Cannot open file"), str(exc))
            return False
        self.document_path = Path(path)
        self._add_recent(path)
        self.show_lab("workbench2d")
        self._show_status(tr("Opened {path}", path=path))
        self._update_title()
        return True

    def save(self) -> bool:
        if self.document_path is None:
            return self.save_as()
        return self.save_to(self.document_path)

    def save_as(self) -> bool:
        start = str(self.document_path or self._last_dir() / "workbench.tlab")
        path, _ = QFileDialog.getSaveFileName(
            self, tr("Save &As…").replace("&", ""), start, tr("TransformLab workbench (*.tlab)")
        )
        if not path:
            return False
        if not path.endswith(files.SUFFIX):
            path += files.SUFFIX
        return self.save_to(path)

    def save_to(self, path) -> bool:
        lab = self._lab_for_files()
        try:
            lab.save_file(path)
        except OSError as exc:
            QMessageBox.warning(self, tr("Cannot save file"), f"{path}: {exc.strerror or exc}")
            return False
        self.document_path = Path(path)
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

    def _maybe_save(self) -> bool:
        """True when it is fine to discard the current document."""
        lab = self._lab_for_files()
        if lab.undo_stack.is_clean or os.environ.get("TRANSFORMLAB_NO_PROMPTS"):
            return True
        answer = QMessageBox.question(
            self,
            tr("Unsaved changes"),
            tr("Save your changes before closing?"),
            QMessageBox.StandardButton.Save
            | QMessageBox.StandardButton.Discard
            | QMessageBox.StandardButton.Cancel,
        )
        if answer == QMessageBox.StandardButton.Save:
            return self.save()
        return answer == QMessageBox.StandardButton.Discard

    def export_dialog(self):
        from widgets.common.export import export_dialog

        export_dialog(self, self.current_lab)

    # ---- autosave and recovery ----

    def _count_change(self):
        self._changes += 1

    def autosave(self, force: bool = False) -> bool:
        """Write every lab's state when something changed since the last autosave."""
        if not force and self._changes == self._autosave_generation:
            return False
        if not force and all(lab.undo_stack.is_clean for lab in self.labs.values()):
            # Nothing unsaved: a crash now would lose nothing, so leave nothing to restore.
            files.clear_autosave(data_dir())
            self._autosave_generation = self._changes
            return False
        labs = {
            lab_id: lab.state_dict()
            for lab_id, lab in self.labs.items()
            if hasattr(lab, "state_dict")
        }
        try:
            files.write_autosave(data_dir(), labs, self.document_path)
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
            for lab_id, state in data["labs"].items():
                lab = self.labs.get(lab_id)
                if lab is not None:
                    try:
                        lab.load_state_dict(state)
                    except (ValueError, files.FileFormatError) as exc:
                        self._show_status(str(exc), 8000)
            path = data.get("document_path")
            self.document_path = Path(path) if path else None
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
        self._settings.setValue("ui/language", lang)
        self._show_status(tr("The language changes when TransformLab starts next time."), 8000)

    def show_about(self):
        from app import APP_VERSION

        text = tr("about_text") if i18n.language() == "cs" else ABOUT_EN
        QMessageBox.about(
            self, tr("&About TransformLab").replace("&", ""), text.format(version=APP_VERSION)
        )

    def shortcut_rows(self) -> list[tuple[str, str]]:
        rows = []
        for menu_action in self.menuBar().actions():
            menu = menu_action.menu()
            if menu is None:
                continue
            for act in menu.actions():
                if act.shortcut().toString():
                    rows.append(
                        (
                            act.text().replace("&", ""),
                            act.shortcut().toString(QKeySequence.SequenceFormat.NativeText),
                        )
                    )
        lab = self.current_lab
        if hasattr(lab, "shortcut_rows"):
            rows.extend(lab.shortcut_rows())
        return rows

    def show_shortcuts(self):
        rows = "".join(f"<tr><td>{a}</td><td><b>{k}</b></td></tr>" for a, k in self.shortcut_rows())
        QMessageBox.information(self, tr("Shortcuts"), f"<table cellspacing=6>{rows}</table>")

    # ---- closing ----

    def closeEvent(self, event):
        if not self._maybe_save():
            event.ignore()
            return
        self._settings.setValue("window/geometry", self.saveGeometry())
        self._settings.setValue("window/state", self.saveState())
        for lab in self.labs.values():
            if hasattr(lab, "save_settings"):
                lab.save_settings(self._settings)
        self._settings.sync()
        self._autosave_timer.stop()
        files.clear_autosave(data_dir())
        super().closeEvent(event)
