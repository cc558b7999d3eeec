"""File → Export screenshot: PNG, SVG and PDF of the whole lab, matrix panel included.

The vector formats must look like the screen: every widget clipped to what of it shows (a
scroll area's content to its viewport, a half-visible list item to its list), in QtSvg's
renderer (which ignores ``clip-path``) and in a PDF viewer (poppler's pdftoppm) alike.
"""

import logging
import re
import shutil
import subprocess
import xml.etree.ElementTree as ET

import numpy as np
import pytest
from PySide6.QtCore import QSize, Qt
from PySide6.QtGui import QColor, QImage, QPainter, QPalette
from PySide6.QtSvg import QSvgRenderer
from PySide6.QtWidgets import QFrame, QListWidget, QListWidgetItem, QScrollArea, QWidget

import app
from cli.screenshot import settle
from widgets.common.export import export_widget

PDF_MARGIN_MM = 10  # write_pdf: landscape A4, 10 mm margins, the widget fitted
PDF_CONTENT_MM = (297 - 2 * PDF_MARGIN_MM, 210 - 2 * PDF_MARGIN_MM)
needs_poppler = pytest.mark.skipif(
    not (shutil.which("pdftoppm") and shutil.which("pdfinfo")), reason="needs poppler-utils"
)


@pytest.fixture
def lab(qtbot):
    win = app.build_main_window(["--stack", "T(3,2) R(90deg) T(-3,-2)"])
    qtbot.addWidget(win)
    win.resize(1280, 800)
    win.show()
    qtbot.waitExposed(win)
    settle(win)  # the fades (a line edit's clear button) at their end, as the screen will be
    lab = win.lab("workbench2d")
    yield lab
    lab.undo_stack.set_clean()


def _distinct_colours(img: QImage, step: int = 7) -> int:
    xs, ys = range(0, img.width(), step), range(0, img.height(), step)
    return len({img.pixel(x, y) for x in xs for y in ys})


def _pixels(image: QImage) -> np.ndarray:
    image = image.convertToFormat(QImage.Format.Format_RGB32)
    buf = np.frombuffer(image.constBits(), dtype=np.uint8, count=image.sizeInBytes())
    rows = buf.reshape(image.height(), image.bytesPerLine() // 4, 4)
    return rows[:, : image.width(), 2::-1].astype(int)  # RGB


def _svg_raster(path, size: QSize) -> QImage:
    renderer = QSvgRenderer(str(path))
    assert renderer.isValid()
    img = QImage(size, QImage.Format.Format_ARGB32)
    img.fill(0xFFFFFFFF)
    painter = QPainter(img)
    renderer.render(painter)
    painter.end()
    return img


def _pdf_raster(path, widget_size: QSize, tmp_path) -> QImage:
    """The PDF page at the resolution where one of the widget's pixels is one raster pixel,
    cropped to where write_pdf placed the widget."""
    mm_per_px = min(
        PDF_CONTENT_MM[0] / widget_size.width(), PDF_CONTENT_MM[1] / widget_size.height()
    )
    dpi = 25.4 / mm_per_px
    stem = tmp_path / "page"
    subprocess.run(
        ["pdftoppm", "-png", "-r", f"{dpi:.4f}", "-singlefile", str(path), str(stem)], check=True
    )
    page = QImage(f"{stem}.png")
    offset = round(PDF_MARGIN_MM / mm_per_px)
    return page.copy(offset, offset, widget_size.width(), widget_size.height())


def _blocks(d: np.ndarray, block: int) -> np.ndarray:
    h, w = (s // block for s in d.shape)
    return d[: h * block, : w * block].reshape(h, block, w, block).mean(axis=(1, 3))


def _bad_blocks(a: QImage, b: QImage, block: int = 16, tolerance: float = 24) -> int:
    """How many block x block squares differ in mean grey level by more than ``tolerance``:
    a piece missing, blanked or painted where it does not belong. (Antialiasing and another
    renderer's font hinting move single pixels, not a square's mean: below 12 here.)"""
    ga, gb = _pixels(a).mean(axis=2), _pixels(b).mean(axis=2)
    assert ga.shape == gb.shape
    return int((np.abs(_blocks(ga, block) - _blocks(gb, block)) > tolerance).sum())


def _unlike_blocks(a: QImage, b: QImage, block: int = 16, tolerance: float = 40) -> int:
    """Stricter, for two rasters made by Qt: squares whose pixels differ by more than
    ``tolerance`` on average (text in another weight or size shows here)."""
    pa, pb = _pixels(a), _pixels(b)
    assert pa.shape == pb.shape
    return int((_blocks(np.abs(pa - pb).max(axis=2), block) > tolerance).sum())


def _pdf_pages(path) -> int:
    info = subprocess.run(["pdfinfo", str(path)], capture_output=True, text=True, check=True)
    return int(re.search(r"^Pages:\s+(\d+)$", info.stdout, re.MULTILINE).group(1))


def test_png(lab, tmp_path):
    out = export_widget(lab.export_widget(), tmp_path / "lab.png")
    img = QImage(str(out))
    assert img.size() == lab.size()
    assert _distinct_colours(img) > 20


def test_svg_opens_and_shows_the_shape(lab, tmp_path):
    out = export_widget(lab.export_widget(), tmp_path / "lab.svg")
    root = ET.parse(out).getroot()
    ns = "{http://www.w3.org/2000/svg}"
    assert len(list(root.iter(f"{ns}path"))) + len(list(root.iter(f"{ns}polyline"))) > 10
    assert list(root.iter(f"{ns}text")), "text should stay text"
    img = _svg_raster(out, QSize(640, 400))
    assert _distinct_colours(img, 5) > 10


def test_svg_declares_the_widget_size_in_pixels(overflowing, tmp_path):
    root = overflowing[0]
    out = export_widget(root, tmp_path / "w.svg", size=QSize(500, 340))
    tree = ET.parse(out).getroot()
    assert (tree.get("width"), tree.get("height")) == ("500", "340")
    assert tree.get("viewBox").split() == ["0", "0", "500", "340"]
    assert QSvgRenderer(str(out)).defaultSize() == QSize(500, 340)


def test_svg_looks_like_the_screen(lab, tmp_path, caplog):
    widget = lab.export_widget()
    png = QImage(str(export_widget(widget, tmp_path / "lab.png")))
    with caplog.at_level(logging.WARNING, logger="widgets.common.export"):
        svg = _svg_raster(export_widget(widget, tmp_path / "lab.svg"), png.size())
    assert not caplog.records, "the clipping paint engine failed on something"
    assert _bad_blocks(png, svg) == 0
    assert _unlike_blocks(png, svg) == 0


@needs_poppler
def test_pdf_has_one_page_that_looks_like_the_screen(lab, tmp_path, caplog):
    widget = lab.export_widget()
    with caplog.at_level(logging.WARNING, logger="widgets.common.export"):
        out = export_widget(widget, tmp_path / "lab.pdf")
    assert not caplog.records, "the clipping paint engine failed on something"
    assert out.read_bytes().startswith(b"%PDF")
    assert _pdf_pages(out) == 1
    png = QImage(str(export_widget(widget, tmp_path / "lab.png")))
    assert _bad_blocks(png, _pdf_raster(out, widget.size(), tmp_path)) == 0


def test_unknown_format_is_refused(lab, tmp_path):
    with pytest.raises(ValueError, match="unknown image format"):
        export_widget(lab, tmp_path / "lab.bmpx")


# ---- clipping, on a widget built to overflow ------------------------------------------------

RED, GREEN = QColor("#e01010"), QColor("#10b010")


@pytest.fixture
def overflowing(qtbot):
    """A scroll area showing a corner of a large red frame, and a list whose last visible item
    (green) is cut by the list's bottom edge; white everywhere else."""
    root = QWidget()
    root.setAutoFillBackground(True)
    pal = root.palette()
    pal.setColor(QPalette.ColorRole.Window, QColor("white"))
    root.setPalette(pal)
    root.resize(420, 320)
    big = QFrame()
    big.setAutoFillBackground(True)
    red = big.palette()
    red.setColor(QPalette.ColorRole.Window, RED)
    big.setPalette(red)
    big.setFixedSize(1000, 1000)
    scroll = QScrollArea(root)
    scroll.setFrameShape(QFrame.Shape.NoFrame)
    scroll.setHorizontalScrollBarPolicy(Qt.ScrollBarPolicy.ScrollBarAlwaysOff)
    scroll.setVerticalScrollBarPolicy(Qt.ScrollBarPolicy.ScrollBarAlwaysOff)
    scroll.setWidget(big)
    scroll.setGeometry(20, 20, 160, 100)
    listing = QListWidget(root)
    listing.setFrameShape(QFrame.Shape.NoFrame)
    listing.setVerticalScrollBarPolicy(Qt.ScrollBarPolicy.ScrollBarAlwaysOff)
    for i in range(20):
        item = QListWidgetItem(f"item {i}")
        item.setBackground(GREEN)
        item.setSizeHint(QSize(150, 30))
        listing.addItem(item)
    listing.setGeometry(220, 20, 160, 100)  # three and a third items
    qtbot.addWidget(root)
    root.show()
    qtbot.waitExposed(root)
    return root, scroll.viewport(), listing.viewport()


def _outside(image: QImage, colour: QColor, rect, tol: int = 60) -> int:
    """Pixels of ``colour`` outside ``rect`` (grown by 2 px for antialiasing)."""
    px = _pixels(image)
    close = np.abs(px - np.array([colour.red(), colour.green(), colour.blue()])).max(axis=2) <= tol
    r = rect.adjusted(-2, -2, 2, 2)
    close[max(r.top(), 0) : r.bottom() + 1, max(r.left(), 0) : r.right() + 1] = False
    return int(close.sum())


def _inside(image: QImage, colour: QColor, rect, tol: int = 60) -> int:
    px = _pixels(image)[rect.top() : rect.bottom() + 1, rect.left() : rect.right() + 1]
    target = np.array([colour.red(), colour.green(), colour.blue()])
    return int((np.abs(px - target).max(axis=2) <= tol).sum())


def _view_rect(view, root):
    return view.rect().translated(view.mapTo(root, view.rect().topLeft()))


def test_text_stays_text_in_its_own_font(qtbot, tmp_path):
    from PySide6.QtWidgets import QLabel, QVBoxLayout

    root = QWidget()
    root.setStyleSheet("QLabel { color: #202020; }")  # as the app's themes do
    box = QVBoxLayout(root)
    heading = QLabel("Heading in bold")
    font = heading.font()
    font.setBold(True)
    font.setPointSizeF(font.pointSizeF() * 1.5)
    heading.setFont(font)
    # Selectable, it is drawn by a QTextDocument, whose text items come with an unresolved font.
    heading.setTextInteractionFlags(Qt.TextInteractionFlag.TextSelectableByMouse)
    box.addWidget(heading)
    box.addWidget(QLabel("<b>rich</b> and <span style='font-size:20pt'>large</span>"))
    styled = QLabel("Styled heading")
    styled.setStyleSheet("font-weight: bold; font-size: 14pt")
    box.addWidget(styled)
    qtbot.addWidget(root)
    root.show()
    qtbot.waitExposed(root)
    out = export_widget(root, tmp_path / "text.svg")
    ns = "{http://www.w3.org/2000/svg}"
    texts = {(el.text or "").strip(): el for el in ET.parse(out).getroot().iter(f"{ns}text")}
    base = float(texts["and"].get("font-size"))
    assert texts["Heading in bold"].get("font-weight") == "700"
    assert float(texts["Heading in bold"].get("font-size")) == pytest.approx(base * 1.5, 0.05)
    assert texts["rich"].get("font-weight") == "700"
    assert texts["and"].get("font-weight") == "400"
    assert float(texts["large"].get("font-size")) > 1.5 * base
    assert texts["Styled heading"].get("font-weight") == "700"
    assert float(texts["Styled heading"].get("font-size")) > 1.3 * base


@pytest.mark.parametrize("fmt", ["png", "svg", "pdf"])
def test_children_are_clipped_to_what_shows(overflowing, tmp_path, fmt):
    if fmt == "pdf" and not shutil.which("pdftoppm"):
        pytest.skip("needs poppler-utils")
    root, scroll_view, list_view = overflowing
    out = export_widget(root, tmp_path / f"clip.{fmt}")
    if fmt == "png":
        image = QImage(str(out))
    elif fmt == "svg":
        image = _svg_raster(out, root.size())
    else:
        image = _pdf_raster(out, root.size(), tmp_path)
    red_box, green_box = _view_rect(scroll_view, root), _view_rect(list_view, root)
    assert _inside(image, RED, red_box) > 0.9 * red_box.width() * red_box.height()
    assert _inside(image, GREEN, green_box) > 0.5 * green_box.width() * green_box.height()
    assert _outside(image, RED, red_box) == 0, "the scroll area's content spills out"
    assert _outside(image, GREEN, green_box) == 0, "the cut list item spills out"
