"""Colours and fonts shared by every view, chosen to stay legible in light and dark themes."""

from __future__ import annotations

from PySide6.QtGui import QColor, QFont, QFontDatabase, QPalette

# Saturated mid-tone colours read on both a white and a near-black background.
COLORS = {
    "shape": "#1f77b4",
    "shape_fill": "#1f77b440",  # CSS order #RRGGBBAA: read it with canvas2d.css_color, not QColor
    "ghost": "#8c8c8c",
    "frame_x": "#d62728",
    "frame_y": "#2ca02c",
    "frame_z": "#1f5fd6",
    "point": "#9467bd",
    "vector": "#e377c2",
    "highlight": "#ff7f0e",
    "error": "#d62728",
    "ok": "#2ca02c",
    "intermediate": ["#ff7f0e", "#17becf", "#bcbd22", "#8c564b", "#e377c2", "#7f7f7f"],
    # An exercise's target: a gold no other item uses, darker on a light background and
    # lighter on a dark one, so its dashed outline and labels read on both.
    "target": "#9a6700",
    "target_dark": "#f2b233",
}


def target_color(palette: QPalette) -> QColor:
    return QColor(COLORS["target_dark" if is_dark(palette) else "target"])


def is_dark(palette: QPalette) -> bool:
    return palette.color(QPalette.ColorRole.Window).lightness() < 128


def fg(palette: QPalette) -> QColor:
    return palette.color(QPalette.ColorRole.WindowText)


def bg(palette: QPalette) -> QColor:
    return palette.color(QPalette.ColorRole.Base)


def grid_color(palette: QPalette) -> QColor:
    c = QColor(fg(palette))
    c.setAlpha(40)
    return c


def intermediate_color(i: int, n: int) -> QColor:
    """Fading colours for the shapes after block 1, 1-2, ...: older ones paler."""
    base = QColor(COLORS["intermediate"][i % len(COLORS["intermediate"])])
    base.setAlpha(int(90 + 140 * (i + 1) / max(n, 1)))
    return base


def mono_font(size: int | None = None) -> QFont:
    font = QFontDatabase.systemFont(QFontDatabase.SystemFont.FixedFont)
    if size:
        font.setPointSize(size)
    return font


def dark_palette() -> QPalette:
    p = QPalette()
    window = QColor(37, 37, 40)
    base = QColor(25, 25, 28)
    text = QColor(230, 230, 230)
    roles = {
        QPalette.ColorRole.Window: window,
        QPalette.ColorRole.WindowText: text,
        QPalette.ColorRole.Base: base,
        QPalette.ColorRole.AlternateBase: QColor(45, 45, 50),
        QPalette.ColorRole.ToolTipBase: QColor(50, 50, 55),
        QPalette.ColorRole.ToolTipText: text,
        QPalette.ColorRole.Text: text,
        QPalette.ColorRole.Button: QColor(50, 50, 55),
        QPalette.ColorRole.ButtonText: text,
        QPalette.ColorRole.BrightText: QColor(255, 80, 80),
        QPalette.ColorRole.Highlight: QColor(42, 130, 218),
        QPalette.ColorRole.HighlightedText: QColor(255, 255, 255),
        QPalette.ColorRole.Link: QColor(90, 160, 255),
        QPalette.ColorRole.PlaceholderText: QColor(140, 140, 140),
    }
    for role, color in roles.items():
        p.setColor(role, color)
    for role in (
        QPalette.ColorRole.Text,
        QPalette.ColorRole.ButtonText,
        QPalette.ColorRole.WindowText,
    ):
        p.setColor(QPalette.ColorGroup.Disabled, role, QColor(120, 120, 120))
    return p
