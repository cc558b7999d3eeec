"""Light and dark themes, and switching between them while the app runs: every text stays
legible (measured on grabs as the WCAG contrast of the text against its background)."""

from __future__ import annotations

import numpy as np
import pytest
from PySide6.QtCore import QPoint, QRect
from PySide6.QtGui import QColor, QImage
from PySide6.QtWidgets import QApplication, QTabWidget

import app
from widgets.lessons.player import install_lesson_player


def rgb(widget) -> np.ndarray:
    """``widget`` as painted in its window: grabbed alone, a translucent background (the
    tinted exercise box) would lose what it is painted over."""
    window = widget.window()
    rect = QRect(widget.mapTo(window, QPoint(0, 0)), widget.size())
    image = window.grab(rect).toImage().convertToFormat(QImage.Format.Format_RGB32)
    h, w = image.height(), image.width()
    buf = np.frombuffer(image.constBits(), dtype=np.uint8, count=image.sizeInBytes())
    return buf.reshape(h, image.bytesPerLine() // 4, 4)[:, :w, [2, 1, 0]].astype(float)


def luminance(c: np.ndarray) -> np.ndarray:
    c = c / 255.0
    c = np.where(c <= 0.03928, c / 12.92, ((c + 0.055) / 1.055) ** 2.4)
    return 0.2126 * c[..., 0] + 0.7152 * c[..., 1] + 0.0722 * c[..., 2]


def text_contrast(pixels: np.ndarray) -> float:
    """The contrast of the text in ``pixels`` (h, w, 3) against its background: the most
    common colour is the background, the pixel farthest from it in luminance is the text."""
    flat = pixels.reshape(-1, 3)
    colours, counts = np.unique(flat, axis=0, return_counts=True)
    background = colours[np.argmax(counts)]
    lb = luminance(background)
    lum = luminance(flat)
    far = lum[np.argmax(np.abs(lum - lb))]
    hi, lo = max(lb, far), min(lb, far)
    return (hi + 0.05) / (lo + 0.05)


@pytest.fixture
def window(qtbot, tmp_path, monkeypatch):
    monkeypatch.setenv("TRANSFORMLAB_DATA_DIR", str(tmp_path / "data"))
    monkeypatch.setenv("TRANSFORMLAB_NO_PROMPTS", "1")
    win = app.build_main_window(["--lang", "en"])
    qtbot.addWidget(win)
    install_lesson_player(win, restore=False, show=True, progress_dir=tmp_path / "progress")
    win.resize(1400, 900)
    win.show()
    qtbot.waitExposed(win)
    yield win
    for lab in win.labs.values():
        lab.undo_stack.set_clean()
    win.set_theme("system")


@pytest.mark.parametrize("first, then", [("dark", "light"), ("light", "dark")])
def test_the_solved_box_reads_after_switching_theme(qtbot, window, first, then):
    from widgets.lessons.player import lesson_player

    window.set_theme(first)
    player = lesson_player(window)
    player.open_step("composing-transformations", 5)
    window.current_lab.workbench.set_stack_text("T(3, 2) R(90deg) T(-3, -2)")
    assert player.is_solved
    window.set_theme(then)
    qtbot.wait(50)
    status = player.status
    # The goal line under "Solved!" is in the text colour (the heading is green).
    lower = rgb(status)[status.height() // 2 : -4, 8:-8]  # inside the green border
    assert text_contrast(lower) >= 4.5


@pytest.mark.parametrize("first, then", [("light", "dark"), ("dark", "light"), (None, "dark")])
def test_the_transformed_vertex_columns_read_in_both_themes(qtbot, window, first, then):
    if first:
        window.set_theme(first)
    lab = window.current_lab
    lab.findChild(QTabWidget, "workbenchSide").setCurrentWidget(lab.vertex_table)
    lab.workbench.set_stack_text("T(3, 1)")
    window.set_theme(then)
    qtbot.wait(50)
    table = lab.vertex_table.table
    for col in (2, 3):  # x', y' (read only: quieter than x, y, but legible)
        rect = table.visualRect(table.model().index(0, col))
        cell = rgb(table.viewport())[
            rect.top() + 2 : rect.bottom() - 1, rect.left() + 2 : rect.right() - 1
        ]
        assert text_contrast(cell) >= 3.0, col


def test_every_panel_keeps_legible_text_in_the_dark(qtbot, window):
    # Labels that carry a hard-coded light-theme colour would vanish on a dark window.
    window.set_theme("dark")
    qtbot.wait(50)
    from PySide6.QtWidgets import QLabel

    lab = window.current_lab
    lab.workbench.set_stack_text("R(30deg) T(1, 1)")
    qtbot.wait(50)
    bad = []
    for label in lab.findChildren(QLabel):
        if not label.isVisibleTo(window) or not label.text().strip() or label.height() < 8:
            continue
        if text_contrast(rgb(label)) < 3.0:
            bad.append(label.objectName() or label.text()[:30])
    assert not bad
    QApplication.processEvents()


def _inherits_palette(widget) -> bool:
    from PySide6.QtCore import Qt

    while widget is not None:
        if widget.testAttribute(Qt.WidgetAttribute.WA_SetPalette):
            return False
        widget = widget.parentWidget()
    return True


@pytest.mark.parametrize(
    "themes", [("dark", "light"), ("light", "dark"), ("dark", "light", "dark")]
)
def test_every_widget_follows_a_runtime_theme_switch(qtbot, window, themes):
    # Taking the dark theme's style sheet away before the light palette was set left the
    # whole lesson dock dark: its title and "Step 5 of 5" nearly invisible on a light window.
    from PySide6.QtGui import QPalette
    from PySide6.QtWidgets import QWidget

    from widgets.lessons.player import lesson_player

    player = lesson_player(window)
    window.set_theme(themes[0])
    player.open_step("composing-transformations", 5)
    window.current_lab.workbench.set_stack_text("T(3, 2) R(90deg) T(-3, -2)")
    for theme in themes[1:]:
        window.set_theme(theme)
    qtbot.wait(50)
    expected = QApplication.palette().color(QPalette.ColorRole.Window).name()
    stuck = [
        w.objectName() or type(w).__name__
        for w in [window, *window.findChildren(QWidget)]
        if w.isVisible()
        and _inherits_palette(w)
        and w.palette().color(QPalette.ColorRole.Window).name() != expected
    ]
    assert not stuck
    # As painted: the dock's background is the window's, and its texts read on it.
    header = rgb(player.header)
    colours, counts = np.unique(header.reshape(-1, 3), axis=0, return_counts=True)
    background = colours[np.argmax(counts)]
    assert QColor(*(int(c) for c in background)).name() == expected
    assert text_contrast(header) >= 4.5
    status = player.status
    assert text_contrast(rgb(status)[status.height() // 2 : -4, 8:-8]) >= 4.5
