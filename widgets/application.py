"""Creating the QApplication, the language and the theme, and running the GUI."""

from __future__ import annotations

import os
import sys

from PySide6.QtCore import (
    QCoreApplication,
    QEvent,
    QLibraryInfo,
    QObject,
    QSettings,
    QSize,
    Qt,
    QTimer,
    QTranslator,
)
from PySide6.QtWidgets import QApplication, QWidget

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


_START_ELSEWHERE = (
    "Start it in a desktop session, or on a machine without a screen under a virtual one:\n"
    "    xvfb-run -a python app.py\n"
    "The commands (compose, quat, check-lessons, screenshot, grade) need no display: "
    "python app.py --help"
)
NO_DISPLAY = (
    "{prog}: there is no display to open the window on (neither DISPLAY nor WAYLAND_DISPLAY "
    "is set).\n" + _START_ELSEWHERE
)
DEAD_DISPLAY = (
    "{prog}: cannot open the display {display} (DISPLAY={display}): no X server answers "
    "there.\n" + _START_ELSEWHERE
)


def no_display_message(
    prog: str = "transformlab", environ=None, platform: str | None = None, probe=None
):
    """The message to print instead of starting the GUI where it cannot start, or None.

    Qt itself aborts with "could not connect to display" and a misleading hint that the
    xcb-cursor0 library is needed; this is checked before a QApplication exists. On Linux and
    the BSDs a window needs X11 or Wayland, unless QT_QPA_PLATFORM names another platform
    (offscreen, vnc ...); Windows and macOS always have their own. An X display named in
    DISPLAY is tried (``probe``, by default :func:`x_display_answers`): a DISPLAY left over
    from a server that is gone is no display either.
    """
    env = os.environ if environ is None else environ
    platform = sys.platform if platform is None else platform
    if platform.startswith(("win", "darwin", "cygwin")):
        return None
    qpa = env.get("QT_QPA_PLATFORM", "")
    if qpa and not qpa.startswith("xcb"):
        return None
    if env.get("WAYLAND_DISPLAY") and not qpa:
        return None
    display = env.get("DISPLAY")
    if not display:
        return NO_DISPLAY.format(prog=prog)
    if not (probe or x_display_answers)(display):
        return DEAD_DISPLAY.format(prog=prog, display=display)
    return None


def x_display_answers(display: str, timeout: float = 3.0) -> bool:
    """Whether the X server of ``display`` (":0", "host:1.0") accepts a connection: through
    libxcb, as Qt will connect (authorisation included), or, without libxcb, its socket."""
    import ctypes

    for name in ("libxcb.so.1", "libxcb.so"):
        try:
            xcb = ctypes.CDLL(name)
        except OSError:
            continue
        xcb.xcb_connect.restype = ctypes.c_void_p
        xcb.xcb_connect.argtypes = [ctypes.c_char_p, ctypes.c_void_p]
        xcb.xcb_connection_has_error.argtypes = [ctypes.c_void_p]
        xcb.xcb_disconnect.argtypes = [ctypes.c_void_p]
        connection = xcb.xcb_connect(display.encode(), None)  # never NULL
        try:
            return xcb.xcb_connection_has_error(connection) == 0
        finally:
            xcb.xcb_disconnect(connection)
    return _x_socket_answers(display, timeout)


def _x_socket_answers(display: str, timeout: float) -> bool:
    import socket

    host, _, rest = display.rpartition(":")
    try:
        number = int(rest.split(".")[0])
    except ValueError:
        return False
    try:
        if host in ("", "unix") or host.startswith("/"):
            path = host if host.startswith("/") else f"/tmp/.X11-unix/X{number}"
            with socket.socket(socket.AF_UNIX, socket.SOCK_STREAM) as sock:
                sock.settimeout(timeout)
                sock.connect(path)
        else:
            with socket.create_connection((host, 6000 + number), timeout=timeout):
                pass
    except OSError:
        return False
    return True


def ensure_application() -> QApplication:
    app = QApplication.instance()
    if app is None:
        # Before the QApplication exists: pyqtgraph caches shaders for the whole process,
        # so every GL view must share one context (docs/headless.md).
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


# Qt's own texts (the standard buttons Yes/No, Save/Discard/Cancel, the file dialog) come
# from the qtbase translation PySide6 ships; the one installed now, if any.
_qt_translator: QTranslator | None = None


def install_qt_translation(lang: str) -> bool:
    """Qt's own dialogs and buttons in ``lang``: installs qtbase_<lang> (removing the one
    installed before); English needs none. Call again when the language changes. False when
    the translation is not there (Qt then stays English)."""
    global _qt_translator
    app = QCoreApplication.instance()
    if app is None:
        return False
    if _qt_translator is not None:
        app.removeTranslator(_qt_translator)
        _qt_translator = None
    if lang == "en":
        return True
    translator = QTranslator(app)
    folder = QLibraryInfo.path(QLibraryInfo.LibraryPath.TranslationsPath)
    if not translator.load(f"qtbase_{lang}", folder):
        return False
    app.installTranslator(translator)
    _qt_translator = translator
    return True


def qt_translation() -> QTranslator | None:
    """The qtbase translator installed now (tests)."""
    return _qt_translator


def apply_theme(app: QApplication, theme: str) -> None:
    from widgets import style

    if theme == "dark":
        app.setStyle("Fusion")
        app.setPalette(style.dark_palette())
        app.setStyleSheet(DARK_INDICATORS)
        return
    if theme == "light":
        app.setStyle("Fusion")
    # The palette before the style sheet goes: taking the sheet away first leaves the lesson
    # dock (and what it holds) in the dark palette it was polished with.
    app.setPalette(app.style().standardPalette())
    app.setStyleSheet("")


# Fusion draws an unchecked box with the window colour darkened, which vanishes on a dark
# window; the ticked state keeps Fusion's own mark.
DARK_INDICATORS = (
    "QCheckBox::indicator:unchecked, QAbstractItemView::indicator:unchecked {"
    " border: 1px solid #8c8c8c; border-radius: 2px; background: #19191c;"
    " width: 12px; height: 12px; }"
)


def build_main_window(args, *, lessons: bool = True):
    """The fully built window; ``lessons=False`` leaves the lesson dock empty for now (see
    ``run_gui``), with its place kept so the layout does not move when the player comes."""
    app = ensure_application()
    i18n.set_language(choose_language(getattr(args, "lang", None)))
    install_qt_translation(i18n.language())
    apply_theme(app, settings().value("ui/theme", "system", type=str))
    from widgets.main_window import QtMainWindow

    window = QtMainWindow()
    if lessons:
        from widgets.lessons.player import install_lesson_player

        # Before --stack/--open, so that what the command line asks for wins over the
        # lesson step the student left open last time.
        install_lesson_player(window)
    else:
        _reserve_lesson_dock(window)
    apply_command_line(window, args)
    path = getattr(args, "open", None)
    if path:
        window.open_file(path)
    return window


def apply_command_line(window, args) -> None:
    """``--lab`` and the lab's own options (``--stack`` ...); ValueError with one clear line."""
    from state.labs import cli_lab

    lab_id = cli_lab(getattr(args, "lab", None), args)
    if lab_id is None:
        return
    from state.labs import CLI_OPTIONS

    lab = window.show_lab(lab_id)
    given = any(getattr(args, n, None) not in (None, "") for n in CLI_OPTIONS)
    if not given:
        return  # --lab alone only chooses the tab
    # What the command line asks for is another document than the lesson step left open
    # last time: the exercise lets go of it, as after File → Open, and does not judge it.
    window.document_replacing.emit(lab_id)
    lab.apply_cli(args)
    window.document_replaced.emit(lab_id, "open")


# As widgets.lessons.player has them; not imported from there, because that import (and
# reading and checking every lesson file) is what the first frame goes without.
_LESSON_DOCK_VISIBLE_KEY = "lessons/dock_visible"
_LESSON_DOCK_SIZE = QSize(440, 600)  # QtLessonPlayer.sizeHint()


class _DockPlaceholder(QWidget):
    def sizeHint(self) -> QSize:  # noqa: N802 - Qt override
        return _LESSON_DOCK_SIZE


def _reserve_lesson_dock(window) -> None:
    dock = window.lesson_dock
    dock.setWidget(_DockPlaceholder())
    dock.setMinimumWidth(320)
    dock.setVisible(settings().value(_LESSON_DOCK_VISIBLE_KEY, True, type=bool))


def _lesson_step_to_reopen() -> bool:
    """Whether the lesson player would reopen a step (it then has to come before --stack).
    Needs the application (its name places the data folder)."""
    from state.progress import Progress
    from widgets.main_window import data_dir

    try:
        return Progress(data_dir()).position() is not None
    except Exception:  # noqa: BLE001 - when in doubt, build the player at once, as always
        return True


def _install_lessons(window) -> None:
    from widgets.lessons.player import install_lesson_player

    placeholder = window.lesson_dock.widget()
    try:
        # No step to reopen (that case is built at once), so nothing the command line or
        # the recovered work put in the lab is replaced.
        install_lesson_player(window, restore=False)
    except Exception as exc:  # noqa: BLE001 - the workbench keeps working without lessons
        print(f"transformlab: lessons: {exc}", file=sys.stderr)
        return
    if isinstance(placeholder, _DockPlaceholder):
        placeholder.deleteLater()


class _FirstFrame(QObject):
    """Calls back (from the event loop) once the window is exposed, i.e. painted."""

    def __init__(self, window, callback) -> None:
        super().__init__(window)
        self._callback = callback
        handle = window.windowHandle()
        if handle is None or handle.isExposed():
            QTimer.singleShot(0, callback)
        else:
            handle.installEventFilter(self)

    def eventFilter(self, obj, event) -> bool:  # noqa: N802 - Qt override
        if event.type() == QEvent.Type.Expose and obj.isExposed():
            obj.removeEventFilter(self)
            # The widgets are painted while the expose event is handled; call back after it.
            QTimer.singleShot(0, self._callback)
        return False


def run_gui(args) -> int:
    message = no_display_message()
    if message:
        print(message, file=sys.stderr)
        return 2
    # The first frame goes without the lesson player unless it has a step to reopen: its
    # module, and reading and checking every lesson file, come right after the first paint.
    ensure_application()
    lessons_now = _lesson_step_to_reopen()
    try:
        window = build_main_window(args, lessons=lessons_now)
    except Exception as exc:  # the command line gets one line, never a traceback
        print(f"transformlab: {exc}", file=sys.stderr)
        return 2
    window.show()
    window.offer_recovery()
    exit_after_paint = bool(os.environ.get("TRANSFORMLAB_EXIT_AFTER_PAINT"))

    def first_frame() -> None:
        if exit_after_paint:
            QApplication.quit()  # benchmarks: the first frame is on screen
        elif not lessons_now:
            _install_lessons(window)

    if exit_after_paint or not lessons_now:
        window._first_frame_hook = _FirstFrame(window, first_frame)
    if exit_after_paint:
        QTimer.singleShot(15000, QApplication.quit)  # a platform that never exposes it
    return QApplication.instance().exec()
