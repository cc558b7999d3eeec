"""Creating the QApplication, the language and the theme, and running the GUI."""

from __future__ import annotations

import os
import sys

from PySide6.QtCore import QCoreApplication, QSettings, Qt, QTimer
from PySide6.QtWidgets import QApplication

from state import i18n

ORGANIZATION = "TransformLab"
APPLICATION = "TransformLab"


def settings() -> QSettings:
    """One INI file per user; TRANSFORMLAB_CONFIG_DIR moves it (tests, portable installs)."""
    return QSettings(
        QSettings.Format.IniFormat, QSettings.Scope.UserScope, ORGANIZATION, APPLICATION
    )


def _configure_settings_path() -> None:
    QSettings.setDefaultFormat(QSettings.Format.IniFormat)
    config = os.environ.get("TRANSFORMLAB_CONFIG_DIR")
    if config:
        QSettings.setPath(QSettings.Format.IniFormat, QSettings.Scope.UserScope, config)


def ensure_application() -> QApplication:
    app = QApplication.instance()
    if app is None:
        # Before the QApplication exists: pyqtgraph caches shaders for the whole process,
        # so every GL view must share one context (HEADLESS.md).
        QCoreApplication.setAttribute(Qt.ApplicationAttribute.AA_ShareOpenGLContexts)
        app = QApplication(sys.argv[:1])
    app.setOrganizationName(ORGANIZATION)
    app.setApplicationName(APPLICATION)
    app.setApplicationDisplayName(APPLICATION)
    _configure_settings_path()
    return app


def choose_language(requested: str | None) -> str:
    if requested:
        return requested
    stored = settings().value("ui/language", "", type=str)
    return stored if stored in i18n.LANGUAGES else i18n.system_language()


def apply_theme(app: QApplication, theme: str) -> None:
    from widgets import style

    if theme == "dark":
        app.setStyle("Fusion")
        app.setPalette(style.dark_palette())
    elif theme == "light":
        app.setStyle("Fusion")
        app.setPalette(app.style().standardPalette())
    else:
        app.setPalette(app.style().standardPalette())


def build_main_window(args):
    app = ensure_application()
    i18n.set_language(choose_language(getattr(args, "lang", None)))
    apply_theme(app, settings().value("ui/theme", "system", type=str))
    from widgets.main_window import QtMainWindow

    window = QtMainWindow()
    from widgets.lesson_player import install_lesson_player

    # Before --stack/--open, so that what the command line asks for wins over the
    # lesson step the student left open last time.
    install_lesson_player(window)
    stack = getattr(args, "stack", None)
    if stack:
        window.open_stack_text(stack)
    path = getattr(args, "open", None)
    if path:
        window.open_file(path)
    return window


def run_gui(args) -> int:
    try:
        window = build_main_window(args)
    except Exception as exc:  # the command line gets one line, never a traceback
        print(f"transformlab: {exc}", file=sys.stderr)
        return 2
    window.show()
    window.offer_recovery()
    if os.environ.get("TRANSFORMLAB_EXIT_AFTER_PAINT"):
        # Benchmarks: quit as soon as the first frame is on screen.
        QTimer.singleShot(0, lambda: (window.repaint(), QApplication.quit()))
    return QApplication.instance().exec()
