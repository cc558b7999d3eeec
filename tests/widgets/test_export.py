"""File → Export screenshot: PNG, SVG and PDF of the whole lab, matrix panel included."""

import re
import shutil
import subprocess
import xml.etree.ElementTree as ET

import pytest
from PySide6.QtCore import QSize
from PySide6.QtGui import QImage, QPainter
from PySide6.QtSvg import QSvgRenderer

import app
from widgets.export import export_widget


@pytest.fixture
def lab(qtbot):
    win = app.build_main_window(["--stack", "T(3,2) R(90deg) T(-3,-2)"])
    qtbot.addWidget(win)
    win.resize(1280, 800)
    win.show()
    lab = win.lab("workbench2d")
    yield lab
    lab.undo_stack.set_clean()


def _distinct_colours(img: QImage, step: int = 7) -> int:
    xs, ys = range(0, img.width(), step), range(0, img.height(), step)
    return len({img.pixel(x, y) for x in xs for y in ys})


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
    renderer = QSvgRenderer(str(out))
    assert renderer.isValid()
    img = QImage(QSize(640, 400), QImage.Format.Format_ARGB32)
    img.fill(0xFFFFFFFF)
    painter = QPainter(img)
    renderer.render(painter)
    painter.end()
    assert _distinct_colours(img, 5) > 10


def test_pdf_has_one_page(lab, tmp_path):
    out = export_widget(lab.export_widget(), tmp_path / "lab.pdf")
    data = out.read_bytes()
    assert data.startswith(b"%PDF")
    if shutil.which("pdfinfo"):
        info = subprocess.run(["pdfinfo", str(out)], capture_output=True, text=True).stdout
        assert re.search(r"^Pages:\s+1$", info, re.MULTILINE), info


def test_unknown_format_is_refused(lab, tmp_path):
    with pytest.raises(ValueError, match="unknown image format"):
        export_widget(lab, tmp_path / "lab.bmpx")
