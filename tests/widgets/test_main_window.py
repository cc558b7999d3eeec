"""The main window as a user meets it: menus, labs, undo labels, files, autosave, settings."""

import json
import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import pytest
from PySide6.QtGui import QFontDatabase
from PySide6.QtWidgets import QApplication

import app
from state import files
from widgets import main_window as mw

ROOT = Path(__file__).resolve().parents[2]
REQUIRED_NAMES = [
    "palette",
    "stack",
    "stackText",
    "matrixPanel",
    "analysisPanel",
    "canvas2d",
    "stepSlider",
    "conventionSwitch",
]


@pytest.fixture
def window(qtbot, tmp_path, monkeypatch):
    monkeypatch.setenv("TRANSFORMLAB_DATA_DIR", str(tmp_path / "data"))
    win = app.build_main_window([])
    qtbot.addWidget(win)
    yield win
    win.lab("workbench2d").undo_stack.set_clean()


def test_fonts_are_installed(qapp):
    # Without fonts Qt draws empty boxes and says nothing (docs/headless.md).
    assert "DejaVu Sans" in QFontDatabase.families()


def test_window_title_menus_and_labs(window):
    assert "TransformLab" in window.windowTitle()
    menus = [a.text().replace("&", "") for a in window.menuBar().actions()]
    assert menus == ["File", "Edit", "View", "Lab", "Help"]
    assert window.tabs.count() >= 1
    assert window.current_lab.objectName() == "workbench2d"


def test_every_required_control_has_its_object_name_and_accessible_name(window):
    from PySide6.QtWidgets import QWidget

    for name in REQUIRED_NAMES:
        widget = window.findChild(QWidget, name)
        assert widget is not None, name
        assert widget.accessibleName(), name


def test_stack_argument_opens_workbench(qtbot):
    win = app.build_main_window(["--stack", "T(3,2) R(90deg) T(-3,-2)"])
    qtbot.addWidget(win)
    wb = win.lab("workbench2d").workbench
    np.testing.assert_allclose(wb.transformed_vertices(), [[3, 1], [3, 3], [2, 1]], atol=1e-12)
    win.lab("workbench2d").undo_stack.set_clean()


def test_undo_menu_names_the_action(window):
    from state.notation import parse_block

    wb = window.lab("workbench2d").workbench
    wb.add_block(parse_block("S(2, 1)"))
    assert window.undo_action.text() == "Undo Add Scale"
    window.undo_action.trigger()
    assert not wb.stack.blocks
    assert window.redo_action.text() == "Redo Add Scale"
    window.redo_action.trigger()
    assert len(wb.stack.blocks) == 1
    keys = {s.toString() for s in window.redo_action.shortcuts()}
    assert {"Ctrl+Shift+Z", "Ctrl+Y"} <= keys
    assert window.undo_action.shortcut().toString() == "Ctrl+Z"


def test_save_open_and_recent(window, tmp_path):
    wb = window.lab("workbench2d").workbench
    wb.set_stack_text("R(30deg) S(2, 1)")
    path = tmp_path / "hw.tlab"
    assert window.save_to(path)
    assert window.lab("workbench2d").undo_stack.is_clean
    assert "hw.tlab" in window.windowTitle()
    wb.set_stack_text("T(1, 1)")
    window.lab("workbench2d").undo_stack.set_clean()
    assert window.open_file(path)
    assert wb.stack.to_text() == "R(30deg) S(2, 1)"
    assert str(path.resolve()) == window.recent_files()[0]


def test_open_damaged_file_keeps_work(window, tmp_path, monkeypatch):
    shown = []
    monkeypatch.setattr(mw.QMessageBox, "warning", lambda *a: shown.append(a[2]))
    wb = window.lab("workbench2d").workbench
    wb.set_stack_text("R(30deg)")
    bad = tmp_path / "bad.tlab"
    bad.write_text("{broken")
    assert not window.open_file(bad)
    assert "not valid JSON" in shown[0]
    assert wb.stack.to_text() == "R(30deg)"


def test_settings_survive_a_restart(qtbot, tmp_path, monkeypatch):
    monkeypatch.setenv("TRANSFORMLAB_CONFIG_DIR", str(tmp_path / "cfg"))
    win = app.build_main_window([])
    qtbot.addWidget(win)
    win.lab("workbench2d").workbench.update_settings(convention="row", decimals=2, angle_unit="rad")
    win.lab("workbench2d").undo_stack.set_clean()
    win.close()
    again = app.build_main_window([])
    qtbot.addWidget(again)
    s = again.lab("workbench2d").workbench.settings
    assert (s.convention, s.decimals, s.angle_unit) == ("row", 2, "rad")


def test_autosave_written_only_with_unsaved_work(window, tmp_path):
    data = Path(os.environ["TRANSFORMLAB_DATA_DIR"])
    assert not window.autosave()
    window.lab("workbench2d").workbench.set_stack_text("S(3, 3)")
    assert window.autosave()
    saved = files.read_autosave(data)
    file_data, _path = files.autosave_entries(saved)["workbench2d"]
    assert file_data["document"]["stack"] == "S(3, 3)"


def test_autosave_recovery_after_the_process_is_killed(qtbot, tmp_path, monkeypatch):
    env = dict(os.environ)
    env.update(
        TRANSFORMLAB_DATA_DIR=str(tmp_path / "data"),
        TRANSFORMLAB_CONFIG_DIR=str(tmp_path / "cfg"),
        TRANSFORMLAB_AUTOSAVE_MS="200",
    )
    proc = subprocess.Popen(
        [sys.executable, str(ROOT / "app.py"), "--stack", "T(3,2) R(90deg) T(-3,-2)"],
        env=env,
        cwd=ROOT,
        stdout=subprocess.DEVNULL,
        stderr=subprocess.PIPE,
    )
    autosave = tmp_path / "data" / files.AUTOSAVE_NAME
    try:
        deadline = time.monotonic() + 30
        while not autosave.exists() and time.monotonic() < deadline:
            assert proc.poll() is None, proc.stderr.read().decode()
            time.sleep(0.1)
        assert autosave.exists(), "no autosave within 30 s"
    finally:
        proc.send_signal(signal.SIGKILL)
        proc.wait(10)
    monkeypatch.setenv("TRANSFORMLAB_DATA_DIR", str(tmp_path / "data"))
    monkeypatch.setenv("TRANSFORMLAB_RESTORE", "yes")
    win = app.build_main_window([])
    qtbot.addWidget(win)
    assert win.offer_recovery()
    wb = win.lab("workbench2d").workbench
    np.testing.assert_allclose(wb.transformed_vertices(), [[3, 1], [3, 3], [2, 1]], atol=1e-12)
    assert not autosave.exists()
    # Recovered work is unsaved work until it is saved: the title says so, and quitting asks.
    assert not win.lab("workbench2d").undo_stack.is_clean
    assert win.isWindowModified() and "[*]" in win.windowTitle()


def test_about_and_shortcuts_do_not_crash(window, monkeypatch):
    seen = []
    monkeypatch.setattr(mw.QMessageBox, "about", lambda *a: seen.append(a[2]))
    from widgets.common import shortcuts_dialog

    def shown(dialog):
        table = dialog.table
        seen.append(" ".join(table.item(r, 1).text() for r in range(table.rowCount())))

    monkeypatch.setattr(shortcuts_dialog.QtShortcutsDialog, "exec", shown)
    window.show_about()
    window.show_shortcuts()
    assert "TransformLab" in seen[0]
    assert "Ctrl+Z" in seen[1]


def test_czech_ui(qtbot):
    win = app.build_main_window(["--lang", "cs"])
    qtbot.addWidget(win)
    menus = [a.text().replace("&", "") for a in win.menuBar().actions()]
    assert menus == ["Soubor", "Úpravy", "Zobrazení", "Laboratoř", "Nápověda"]
    QApplication.processEvents()


def test_switching_the_language_applies_at_once_and_keeps_the_work(qtbot, tmp_path):
    win = app.build_main_window([])
    qtbot.addWidget(win)
    from widgets.lessons.player import install_lesson_player, lesson_player

    install_lesson_player(win, restore=False, show=True, progress_dir=tmp_path / "p")
    player = lesson_player(win)
    lesson = player.lessons()[0]
    player.open_step(lesson.id, 1)
    wb = win.lab("workbench2d").document
    wb.set_stack_text("T(1, 2) R(30deg)")
    menus = [a.text().replace("&", "") for a in win.menuBar().actions()]
    assert menus[:2] == ["File", "Edit"]
    win.set_language("cs")
    menus = [a.text().replace("&", "") for a in win.menuBar().actions()]
    assert menus[:2] == ["Soubor", "Úpravy"]
    # The same document, its undo history and the open step: only the views are new.
    assert win.lab("workbench2d").document is wb
    assert wb.stack.to_text() == "T(1, 2) R(30deg)" and wb.undo_stack.can_undo
    new_player = lesson_player(win)
    assert new_player is not player and new_player.lang == "cs"
    assert (new_player.lesson.id, new_player.step.index) == (lesson.id, 1)
    assert win.tabs.tabText(0) == "2D pracoviště"
    win.set_language("en")
    assert [a.text().replace("&", "") for a in win.menuBar().actions()][0] == "File"
    wb.undo_stack.set_clean()


def test_edit_copy_says_which_matrix_it_copied(window):
    lab = window.current_lab
    lab.workbench.set_stack_text("T(3, 2)")
    lab.workbench.update_settings(convention="row")
    code = window.copy_matrix("numpy")
    assert code.startswith("# Mᵀ")
    assert window.statusBar().currentMessage() == "Copied Mᵀ as NumPy"
    lab.workbench.update_settings(convention="column")
    window.copy_matrix("text")
    assert window.statusBar().currentMessage() == "Copied M as Text"


def test_the_untitled_title_shows_unsaved_changes(qtbot, window):
    window.show()
    qtbot.waitExposed(window)
    handle = window.windowHandle()
    assert handle.title() == "Untitled — TransformLab"
    window.current_lab.workbench.set_stack_text("T(1, 2)")
    assert handle.title() == "Untitled* — TransformLab"
    window.current_lab.undo_stack.undo()
    assert handle.title() == "Untitled — TransformLab"


def test_the_window_shows_every_tab_but_builds_only_the_first_lab():
    # Startup pays for the lab on screen only: the others' state and views load when shown
    # (the lesson player, which reads every lesson, comes after the first frame).
    script = (
        "import sys, app\n"
        "from widgets.application import build_main_window\n"
        "win = build_main_window(app.build_parser(only='').parse_args([]), lessons=False)\n"
        "print(win.tabs.count(), sorted(win.labs))\n"
        "print(sorted(m for m in sys.modules if m.startswith(('state.gimbal', 'widgets.gimbal',"
        " 'pyqtgraph.opengl', 'sympy'))))\n"
    )
    env = dict(os.environ, QT_QPA_PLATFORM="offscreen")
    proc = subprocess.run(
        [sys.executable, "-c", script], cwd=ROOT, env=env, capture_output=True, text=True,
        timeout=120,
    )  # fmt: skip
    assert proc.returncode == 0, proc.stderr
    tabs, loaded = proc.stdout.strip().splitlines()[-2:]
    from state.labs import lab_ids

    assert tabs == f"{len(lab_ids())} ['workbench2d']"
    assert loaded == "[]"


def test_the_manifest_titles_are_the_labs_own():
    from state.labs import BUILTIN_LABS, lab_info

    for lab_id, title, _module in BUILTIN_LABS:
        assert lab_info(lab_id).title == title


# ---- where the window opens ----------------------------------------------------------------


def test_a_window_rect_is_fitted_to_the_screen():
    from PySide6.QtCore import QRect, QSize

    screen = QRect(0, 0, 1280, 800)
    room = QRect(0, 0, 1280 - mw.FRAME_ALLOWANCE.width(), 800 - mw.FRAME_ALLOWANCE.height())
    for rect in (QRect(0, 0, 1400, 900), QRect(-300, -40, 900, 600), QRect(900, 700, 800, 500)):
        fitted = mw.fit_window_rect(rect, screen)
        assert room.contains(fitted), (rect, fitted)
    inside = QRect(40, 30, 1000, 700)
    assert mw.fit_window_rect(inside, screen) == inside  # a rect that fits stays as it is
    # Never below what the window needs: then at the screen's edge.
    wide = mw.fit_window_rect(QRect(500, 100, 900, 600), screen, QSize(1300, 500))
    assert (wide.x(), wide.width(), wide.y(), wide.height()) == (0, 1300, 100, 600)


@pytest.mark.parametrize("lang", ["en", "cs"])
def test_the_window_fits_a_small_screen_and_reopens_where_it_was(qtbot, monkeypatch, lang):
    # On a 1280×800 screen the window opened at 1400×900, and a restored one came back
    # elsewhere (restoreGeometry's own adjustments: y=24 after a start at y=0).
    from PySide6.QtCore import QRect

    small = QRect(0, 0, 1280, 800)
    monkeypatch.setattr(mw, "_available_geometry", lambda screen: small, raising=False)
    win = app.build_main_window(["--lang", lang])
    qtbot.addWidget(win)
    first = QRect(win.pos(), win.size())
    room = small.adjusted(0, 0, -16, -40)  # room for a frame
    assert room.contains(first), first
    win.show()
    qtbot.waitExposed(win)
    win.move(30, 20)
    win.resize(1100, 700)
    QApplication.processEvents()
    placed = QRect(win.pos(), win.size())
    win.close()
    again = app.build_main_window(["--lang", lang])
    qtbot.addWidget(again)
    assert QRect(again.pos(), again.size()) == placed
    again.close()
    # A geometry saved on a bigger screen comes back inside this one.
    from widgets.application import settings

    settings().setValue("window/rect", ["-200", "100", "1900", "1200"])
    third = app.build_main_window(["--lang", lang])
    qtbot.addWidget(third)
    assert room.contains(QRect(third.pos(), third.size()))


@pytest.mark.parametrize("lab_id", ["workbench2d", "workbench3d", "gimbal", "quaternion"])
def test_a_hand_edited_settings_file_never_keeps_a_lab_from_starting(window, tmp_path, lab_id):
    # INI files give every value back as a string; a typo in one must fall back to the
    # default and leave the others as written.
    from PySide6.QtCore import QSettings

    lab = window.lab(lab_id)
    s = QSettings(str(tmp_path / "edited.ini"), QSettings.Format.IniFormat)
    lab.save_settings(s)
    s.sync()
    settings = lab.document.settings
    names = [n for n in vars(type(settings)).get("__dataclass_fields__", {})]
    saved = {n: s.value(f"{lab_id}/{n}") for n in names if s.contains(f"{lab_id}/{n}")}
    assert saved, "the lab keeps some view settings"
    defaults = type(settings)()
    values = lab.read_settings(s, defaults, list(saved))
    assert values == {n: getattr(settings, n) for n in saved}  # types come back, not strings
    first = next(iter(saved))
    kind = type(getattr(defaults, first))
    s.setValue(f"{lab_id}/{first}", "not a value" if kind is not str else "")
    s.sync()
    values = lab.read_settings(s, defaults, list(saved))
    if kind in (int, float):
        assert values[first] == getattr(defaults, first)
    lab.restore_settings(s)  # and the lab still starts: no exception, a usable document
    assert lab.document is not None


def test_a_window_with_nothing_unsaved_leaves_another_instances_autosave(window):
    # QA: a second window (or `lesson` after a crash) found nothing unsaved at its first
    # autosave and deleted the autosave another instance had written: someone's work.
    data = Path(os.environ["TRANSFORMLAB_DATA_DIR"])
    entry = {"workbench2d": {"file": {"format": "transformlab"}, "path": None, "owner": None}}
    files.write_autosave(data, entry)
    raw = json.loads((data / files.AUTOSAVE_NAME).read_text(encoding="utf-8"))
    raw["pid"] = os.getpid() + 1  # written by another process
    (data / files.AUTOSAVE_NAME).write_text(json.dumps(raw), encoding="utf-8")
    window.autosave(force=False)
    window.lab("workbench2d").workbench.set_stack_text("S(2, 2)")
    window.lab("workbench2d").undo_stack.set_clean()
    window.autosave(force=False)
    assert (data / files.AUTOSAVE_NAME).exists()
    # Its own autosave, once nothing is unsaved any more, it takes away.
    window.lab("workbench2d").workbench.set_stack_text("S(3, 3)")
    assert window.autosave()
    window.lab("workbench2d").undo_stack.set_clean()
    window.lab("workbench2d").workbench.set_stack_text("S(3, 3)")
    window.lab("workbench2d").undo_stack.set_clean()
    window.autosave()
    assert not (data / files.AUTOSAVE_NAME).exists()


def test_the_lesson_command_offers_the_work_a_crash_left(qtbot, monkeypatch):
    from PySide6.QtWidgets import QApplication

    from cli import lesson as lesson_cli

    asked = []
    monkeypatch.setattr(mw.QtMainWindow, "offer_recovery", lambda self: asked.append(self))
    # No event loop of its own inside the test run (and no quit queued for a later test).
    monkeypatch.setattr(QApplication, "exec", lambda self: 0)
    path = ROOT / "lessons" / "translation.toml"
    try:
        assert lesson_cli.main([str(path), "--step", "1"]) == 0
        assert len(asked) == 1
    finally:
        for window in asked:
            qtbot.addWidget(window)
            for lab in window.labs.values():
                lab.undo_stack.set_clean()
