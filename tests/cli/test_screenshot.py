"""``app.py screenshot``: images of every exercise in both languages, hand-outs, SVG, --stack.

The command runs in-process (``cli.screenshot.main``) inside the tests' QApplication, once per
language for the whole module; one run goes through the real ``app.py`` in a subprocess
without DISPLAY and QT_QPA_PLATFORM, so it has to start its own virtual X server.
"""

import contextlib
import io
import os
import re
import shutil
import subprocess
import sys
import unicodedata
import xml.etree.ElementTree as ET
from pathlib import Path

import numpy as np
import pytest
from PySide6.QtGui import QColor, QImage, QPainter

from cli import handout, screenshot
from state import i18n
from state.lessons import Lesson, load_lessons
from state.lessons.answers import answer_entries
from widgets import style

ROOT = Path(__file__).resolve().parents[2]
SHIPPED = [e for e in load_lessons() if isinstance(e, Lesson)]
EXERCISES = [(lesson, step) for lesson in SHIPPED for step in lesson.exercises]
SIZE = (960, 600)
SIZE_ARG = f"{SIZE[0]}x{SIZE[1]}"
SUMMARY = re.compile(r"^(\d+) screenshots? in .+/ \(\d+\.\d s\)$")


def _run(capsys, *argv):
    rc = screenshot.main([str(a) for a in argv])
    out, err = capsys.readouterr()
    return rc, out, err


def _pixels(image: QImage) -> np.ndarray:
    image = image.convertToFormat(QImage.Format.Format_RGB32)
    buf = np.frombuffer(image.constBits(), dtype=np.uint8, count=image.sizeInBytes())
    rows = buf.reshape(image.height(), image.bytesPerLine() // 4, 4)
    return rows[:, : image.width(), :3]


def _assert_not_blank(image: QImage, min_colours=64, min_share=0.05):
    assert not image.isNull()
    px = _pixels(image).reshape(-1, 3).astype(np.uint32)
    packed = (px[:, 0] << 16) | (px[:, 1] << 8) | px[:, 2]
    colours, counts = np.unique(packed, return_counts=True)
    assert len(colours) >= min_colours, f"only {len(colours)} colours"
    background_share = counts.max() / packed.size
    assert 1 - background_share >= min_share, f"{background_share:.0%} is one colour"


def _has_colour(image: QImage, hex_colour: str, tol=40, min_pixels=30) -> bool:
    c = QColor(hex_colour)
    px = _pixels(image).astype(int)  # BGRA order in memory on little-endian
    target = np.array([c.blue(), c.green(), c.red()])
    close = np.abs(px - target).max(axis=2) <= tol
    return int(close.sum()) >= min_pixels


def _pdf_pages(path: Path) -> int:
    out = subprocess.run(["pdfinfo", str(path)], capture_output=True, text=True, check=True)
    return int(re.search(r"^Pages:\s+(\d+)", out.stdout, re.M).group(1))


def _pdf_page_image(path: Path, page: int, dpi: int, tmp: Path) -> QImage:
    stem = tmp / f"{path.stem}-{page}"
    subprocess.run(
        ["pdftoppm", "-png", "-r", str(dpi), "-f", str(page), "-l", str(page), "-singlefile",
         str(path), str(stem)],
        check=True,
    )  # fmt: skip
    return QImage(f"{stem}.png")


def _pdf_text(path: Path, page: int) -> str:
    out = subprocess.run(
        ["pdftotext", "-f", str(page), "-l", str(page), str(path), "-"],
        capture_output=True,
        text=True,
        check=True,
    )
    return " ".join(unicodedata.normalize("NFKC", out.stdout).split())  # "ﬁ" is "fi"


def _squeezed(text: str) -> str:
    """``text`` as pdftotext gives it back, without spaces: NFKC ("½" is "1⁄2", "B₂" is "B2")."""
    return "".join(unicodedata.normalize("NFKC", text).split())


def _pdf_words(path: Path, page: int) -> list[tuple[float, float, float, float, str]]:
    """The words on a page with their boxes, in points from the top-left corner."""
    out = subprocess.run(
        ["pdftotext", "-bbox", "-f", str(page), "-l", str(page), str(path), "-"],
        capture_output=True,
        text=True,
        check=True,
    )
    pattern = r'<word xMin="([\d.]+)" yMin="([\d.]+)" xMax="([\d.]+)" yMax="([\d.]+)">(.*?)</word>'
    return [(*map(float, m.groups()[:4]), m.group(5)) for m in re.finditer(pattern, out.stdout)]


def _pdf_images(path: Path) -> list[dict]:
    """``pdfimages -list``: each image's page, pixel size and resolution."""
    out = subprocess.run(["pdfimages", "-list", str(path)], capture_output=True, text=True,
                         check=True)  # fmt: skip
    lines = out.stdout.splitlines()
    head = lines[0].split()
    rows = [dict(zip(head, line.split())) for line in lines[2:] if line.strip()]
    keys = ("page", "width", "height", "x-ppi", "y-ppi")
    return [{k: int(r[k]) for k in keys} for r in rows]


def _svg_raster(path: Path, size) -> QImage:
    from PySide6.QtSvg import QSvgRenderer

    renderer = QSvgRenderer(str(path))
    assert renderer.isValid()
    image = QImage(*size, QImage.Format.Format_ARGB32)
    image.fill(QColor("white"))
    painter = QPainter(image)
    renderer.render(painter)
    painter.end()
    return image


def _bad_blocks(a: QImage, b: QImage, block: int = 16, tolerance: float = 24) -> int:
    """Squares whose mean grey level differs a lot: a piece missing or painted out of place."""
    ga, gb = _pixels(a).astype(float).mean(axis=2), _pixels(b).astype(float).mean(axis=2)
    assert ga.shape == gb.shape
    h, w = (n // block for n in ga.shape)

    def means(g):
        return g[: h * block, : w * block].reshape(h, block, w, block).mean(axis=(1, 3))

    return int((np.abs(means(ga) - means(gb)) > tolerance).sum())


needs_poppler = pytest.mark.skipif(
    not all(shutil.which(t) for t in ("pdfinfo", "pdftoppm", "pdftotext", "pdfimages")),
    reason="needs poppler-utils",
)


@pytest.fixture(scope="module")
def rendered(qapp, tmp_path_factory):
    """Every exercise of every shipped lesson, rendered once per language."""
    runs = {}
    for lang in ("en", "cs"):
        out = tmp_path_factory.mktemp(f"shots-{lang}")
        stdout, stderr = io.StringIO(), io.StringIO()
        with contextlib.redirect_stdout(stdout), contextlib.redirect_stderr(stderr):
            rc = screenshot.main(["--out", str(out), "--lang", lang, "--size", SIZE_ARG])
        runs[lang] = (rc, out, stdout.getvalue(), stderr.getvalue())
    return runs


@pytest.mark.parametrize("lang", ["en", "cs"])
def test_every_exercise_is_rendered_in_both_languages(rendered, lang):
    rc, out, stdout, stderr = rendered[lang]
    assert rc == 0, stderr
    expected = sorted(screenshot.file_name(le.id, s.index, "png") for le, s in EXERCISES)
    assert sorted(p.name for p in out.iterdir()) == expected
    for name in expected:
        image = QImage(str(out / name))
        assert (image.width(), image.height()) == SIZE, name
        _assert_not_blank(image)
        assert _has_colour(image, style.COLORS["shape"]), f"{name}: no shape on the canvas"
    m = SUMMARY.match(stdout.strip().splitlines()[-1])
    assert m and int(m.group(1)) == len(EXERCISES)
    # Not a terminal: one plain progress line per picture.
    lines = [line for line in stderr.splitlines() if line.startswith("[")]
    assert len(lines) == len(EXERCISES)
    assert lines[-1].startswith(f"[{len(EXERCISES)}/{len(EXERCISES)}] ")
    assert i18n.language() == "en"  # the in-process run put the test's language back


def test_the_two_languages_give_different_pictures(rendered):
    lesson, step = EXERCISES[0]
    name = screenshot.file_name(lesson.id, step.index, "png")
    en, cs = (QImage(str(rendered[lang][1] / name)) for lang in ("en", "cs"))
    assert en.size() == cs.size() and en != cs


def test_pictures_are_deterministic(capsys, qapp, tmp_path):
    lesson, step = EXERCISES[0]
    images = []
    for run in ("a", "b"):
        rc, *_ = _run(
            capsys, lesson.id, "--step", step.index, "--size", SIZE_ARG, "--out", tmp_path / run
        )
        assert rc == 0
        name = screenshot.file_name(lesson.id, step.index, "png")
        images.append(QImage(str(tmp_path / run / name)))
    assert images[0] == images[1]


def test_solved_renders_the_solution_state(capsys, qapp, tmp_path):
    lesson = next(le for le in SHIPPED if le.id == "composing-transformations")
    step = next(s for s in lesson.exercises if s.exercise.solution.startswith("T(3, 2) R(90"))
    args = [lesson.id, "--step", step.index, "--size", SIZE_ARG, "--out", tmp_path]
    assert _run(capsys, *args)[0] == 0
    assert _run(capsys, *args, "--solved")[0] == 0
    plain = QImage(str(tmp_path / screenshot.file_name(lesson.id, step.index, "png")))
    solved = QImage(str(tmp_path / screenshot.file_name(lesson.id, step.index, "png", True)))
    _assert_not_blank(solved)
    assert plain != solved


def _record_sheets(argv):
    """Run ``screenshot`` with ``argv`` in-process, recording where write_sheet put things."""
    layouts: dict[str, list] = {}
    write_sheet = screenshot.write_sheet

    def recording(path, lesson, *args, **kwargs):
        return write_sheet(path, lesson, *args, layout=layouts.setdefault(lesson.id, []), **kwargs)

    stdout, stderr = io.StringIO(), io.StringIO()
    with pytest.MonkeyPatch.context() as mp, contextlib.redirect_stdout(stdout), \
            contextlib.redirect_stderr(stderr):  # fmt: skip
        mp.setattr(screenshot, "write_sheet", recording)
        rc = screenshot.main([*argv, "--size", SIZE_ARG])
    return rc, stdout.getvalue(), stderr.getvalue(), layouts


@pytest.fixture(scope="module")
def sheets(qapp, tmp_path_factory):
    """Every hand-out in Czech, once, with where write_sheet put things on each page."""
    out = tmp_path_factory.mktemp("sheets")
    rc, stdout, stderr, layouts = _record_sheets(["--sheet", "--out", str(out), "--lang", "cs"])
    return rc, out, stdout, stderr, layouts


@pytest.fixture(scope="module")
def solved_sheets(qapp, tmp_path_factory):
    """Two lessons' keys in English: a workbench lesson and the gimbal's first."""
    out = tmp_path_factory.mktemp("solved")
    argv = ["composing-transformations", "euler-angles", "normals", "--sheet", "--solved"]
    rc, stdout, stderr, layouts = _record_sheets([*argv, "--out", str(out), "--lang", "en"])
    return rc, out, stdout, stderr, layouts


@pytest.fixture(scope="module")
def labs(qapp):
    """One lab of each kind, to ask the lab contract what a page should hold."""
    from state.labs import lab_info

    made = {}

    def lab(lab_id):
        if lab_id not in made:
            info = lab_info(lab_id)
            widget = info.widget_class()(info)
            widget.resize(*SIZE)
            widget.show()
            made[lab_id] = widget
        return made[lab_id]

    yield lab
    for widget in made.values():
        widget.close()
        widget.deleteLater()


def _contract_matrices(lab, step, solved, lang):
    """What the lab contract says a page of ``step`` holds, in ``lang``."""
    before = i18n.language()
    i18n.set_language(lang)
    try:
        screenshot.configure_step(lab, step, solved)
        rows = lab.sheet_matrices(step, solved, lang)
        return tuple((r.solution, tuple(r.texts())) for r in rows)
    finally:
        i18n.set_language(before)


def _tr_cs(text):
    before = i18n.language()
    i18n.set_language("cs")
    try:
        return i18n.tr(text)
    finally:
        i18n.set_language(before)


@needs_poppler
def test_sheet_is_one_pdf_per_lesson_with_one_page_per_exercise(sheets):
    rc, out, stdout, err, _layouts = sheets
    assert rc == 0, err
    with_exercises = [le for le in SHIPPED if le.exercises]
    assert sorted(p.name for p in out.iterdir()) == sorted(
        screenshot.sheet_name(le.id) for le in with_exercises
    )
    for lesson in with_exercises:
        path = out / screenshot.sheet_name(lesson.id)
        assert path.read_bytes().startswith(b"%PDF")
        assert _pdf_pages(path) == len(lesson.exercises), lesson.id
    pages = sum(len(le.exercises) for le in with_exercises)
    assert f"({pages} pages)" in stdout


def test_sheet_progress_is_one_line_per_file_counting_up(sheets):
    _rc, out, _stdout, err, _layouts = sheets
    lines = [line for line in err.splitlines() if line.startswith("[")]
    files = sorted(p.name for p in out.iterdir())
    assert len(lines) == len(files)  # never a file twice
    n = len(files)
    for i, line in enumerate(lines, 1):
        assert line.startswith(f"[{i}/{n}] "), line
    assert sorted(Path(line.split("] ", 1)[1]).name for line in lines) == files


def test_sheet_page_parts_come_from_the_lab_contract(sheets, labs):
    """The figure is the lab's figure_widget(), the matrices its sheet_matrices()."""
    _rc, _out, _stdout, _err, layouts = sheets
    figures = set()
    for lesson in (le for le in SHIPPED if le.exercises):
        pages = layouts[lesson.id]
        assert len(pages) == len(lesson.exercises)
        for k, (step, page) in enumerate(zip(lesson.exercises, pages), 1):
            where = f"{lesson.id} page {k}"
            lab = labs(step.lab)
            # The lab set to the step first: a lab with tabs prints the one the step opens.
            matrices = _contract_matrices(lab, step, False, "cs")
            assert page.figure == lab.figure_widget().objectName(), where
            assert page.matrices == matrices, where
            typed = step.exercise.answer
            assert page.blanks == (typed.labels if typed is not None else ()), where
            figures.add((step.lab, page.figure))
    # The workbench prints its plot without the toolbar, the gimbal its 3D view alone.
    assert ("workbench2d", "canvasPlot") in figures and ("gimbal", "gimbalGL") in figures


def test_sheet_figure_is_large_readable_and_nothing_runs_off_the_page(sheets):
    _rc, _out, _stdout, _err, layouts = sheets
    for lesson in (le for le in SHIPPED if le.exercises):
        for k, page in enumerate(layouts[lesson.id], 1):
            where = f"{lesson.id} page {k}"
            assert page.page_mm == pytest.approx((210, 297), abs=0.5), where  # A4 portrait
            x, y, w, h = page.figure_mm
            assert w >= 0.55 * page.page_mm[0], where
            assert h >= 0.28 * page.page_mm[1], where
            assert x >= 11.9 and x + w <= page.page_mm[0] - 11.9, where
            assert page.text_pt >= 10, f"{where}: the figure's text prints at {page.text_pt} pt"
            # Room to write, and the box ends above the footer.
            assert page.answer_mm >= 40 if not page.blanks else page.answer_mm >= 50, where
            assert page.content_bottom_mm <= page.footer_top_mm + 0.01, where


@needs_poppler
def test_no_control_of_the_lab_is_on_paper(sheets):
    _rc, out, _stdout, _err, layouts = sheets
    # Anywhere on the page: what only a control says.
    controls = [
        _tr_cs(t)
        for t in (
            "Reset view",
            "Copy M as",
            "Shape:",
            "Convention:",
            " s per block",
            "The stack is empty, so M is the identity matrix.",
            "Drop blocks here from the palette (or press Enter on one)",
            "Sequence:",
            "Euler angles:",
        )
    ]
    assert "Obnovit pohled" in controls  # the Czech names, as the hand-outs print them
    # In the figure: no word of a check box or a tab (the task's prose may use the words).
    labels = {_tr_cs(t) for t in ("Ghost", "Steps", "Frame", "Play", "Analysis", "Vertices")}
    pt = 72 / 25.4
    for lesson in (le for le in SHIPPED if le.exercises):
        path = out / screenshot.sheet_name(lesson.id)
        for k, page in enumerate(layouts[lesson.id], 1):
            text = _pdf_text(path, k)
            for control in controls:
                assert control.strip() not in text, f"{lesson.id} page {k} prints {control!r}"
            assert "M = I" not in text, f"{lesson.id} page {k}: an empty matrix panel"
            x, y, w, h = (v * pt for v in page.figure_mm)
            inside = {
                word
                for x0, y0, x1, y1, word in _pdf_words(path, k)
                if x <= x0 and x1 <= x + w and y <= y0 and y1 <= y + h
            }
            assert not inside & labels, f"{lesson.id} page {k}: {inside & labels}"


@needs_poppler
def test_sheet_pages_show_the_figure_and_the_text(sheets, tmp_path):
    _rc, out, _stdout, _err, layouts = sheets
    dpi = 50
    px_per_mm = dpi / 25.4
    seen = {"vector": 0, "raster": 0}
    for lesson in (le for le in SHIPPED if le.exercises):
        path = out / screenshot.sheet_name(lesson.id)
        images = _pdf_images(path)
        for k, (step, page) in enumerate(zip(lesson.exercises, layouts[lesson.id]), 1):
            where = f"{lesson.id} page {k}"
            image = _pdf_page_image(path, k, dpi, tmp_path)
            assert image.width() == pytest.approx(210 * px_per_mm, abs=2), where
            x, y, w, h = (round(v * px_per_mm) for v in page.figure_mm)
            region = _pixels(image)[y : y + h, x : x + w].astype(int)
            ink = region.min(axis=2) < 240
            assert ink.mean() > 0.05, f"{where}: the figure region is nearly blank"
            cols, rows = np.nonzero(ink.any(axis=0))[0], np.nonzero(ink.any(axis=1))[0]
            assert cols[-1] - cols[0] >= 0.95 * w and rows[-1] - rows[0] >= 0.95 * h, where
            text = _pdf_text(path, k)
            assert lesson.title("cs") in text, where  # a title on every page
            assert " ".join(step.title("cs").split()[:2]) in text, where
            assert re.search(rf"\b{k}\s*/\s*{len(lesson.exercises)}\b", text), where
            for label in page.blanks:  # a typed answer's line: "α = ____"
                assert re.search(rf"{re.escape(label)}\s*=", text), f"{where}: no {label} ="
            for _solution, texts in page.matrices:  # the known matrices, typeset
                for t in texts:
                    assert _squeezed(t) in _squeezed(text), f"{where}: no {t!r}"
            if page.raster_px:
                # An OpenGL figure: one image at print resolution, where the figure is.
                seen["raster"] += 1
                mine = [i for i in images if i["page"] == k]
                assert [(i["width"], i["height"]) for i in mine] == list(page.raster_px), where
                assert all(i["x-ppi"] >= 295 and i["y-ppi"] >= 295 for i in mine), where
                assert _has_colour(image.copy(x, y, w, h), style.COLORS["frame_z"], tol=70,
                                   min_pixels=40), f"{where}: no outer ring"  # fmt: skip
                continue
            seen["vector"] += 1
            assert not [i for i in images if i["page"] == k], f"{where}: a raster in a vector page"
            assert _has_colour(image.copy(x, y, w, h), style.COLORS["shape"], min_pixels=20), (
                f"{where}: no shape in the figure"
            )
            # The figure's text as printed: poppler's word boxes are as tall as the font's
            # ascent + descent; the footer, set at SHEET_SMALL_PT, says how much that is.
            words = _pdf_words(path, k)
            pt = 72 / 25.4
            top, bottom = page.figure_mm[1] * pt, (page.figure_mm[1] + page.figure_mm[3]) * pt
            footer = [b for b in words if b[1] > bottom + 10 and b[4] == "TransformLab"]
            em = (footer[-1][3] - footer[-1][1]) / handout.SHEET_SMALL_PT
            sizes = np.array(
                sorted(
                    (b[3] - b[1]) / em
                    for b in words
                    if top <= b[1]
                    and b[3] <= bottom
                    # not the y axis' title: turned on its side, its box is wider than tall
                    and not (len(b[4]) == 1 and b[2] - b[0] > b[3] - b[1])
                )
            )
            assert len(sizes) >= 15, where
            assert np.median(sizes) >= 10, f"{where}: the figure's text is {np.median(sizes)} pt"
            assert sizes[0] >= 9.95, f"{where}: some of the figure's text is {sizes[0]:.1f} pt"
    assert seen["vector"] and seen["raster"]


@needs_poppler
def test_solved_sheets_add_the_solution_and_its_matrices(sheets, solved_sheets):
    rc, out, _stdout, err, layouts = solved_sheets
    assert rc == 0, err
    plain_out, plain_layouts = sheets[1], sheets[4]
    lessons = [le for le in SHIPPED if le.id in layouts]
    assert {le.id for le in lessons} == {"composing-transformations", "euler-angles", "normals"}
    for lesson in lessons:
        path = out / screenshot.sheet_name(lesson.id, solved=True)
        plain = plain_out / screenshot.sheet_name(lesson.id)
        for k, (step, page) in enumerate(zip(lesson.exercises, layouts[lesson.id]), 1):
            where = f"{lesson.id} page {k}"
            ex = step.exercise
            text = _pdf_text(path, k)
            squeezed = _squeezed(text)
            assert "Solution:" in text, where
            assert page.answer_mm == 0 and page.content_bottom_mm <= page.footer_top_mm, where
            if ex.typed:
                for label, value in answer_entries(ex.answer, "en"):
                    assert f"{label}={value}".replace(" ", "") in squeezed, where
                    assert f"{label} = {value}" not in _pdf_text(plain, k), where
                continue
            assert ex.solution in text, where
            assert ex.solution not in _pdf_text(plain, k), where
            rows = [texts for solution, texts in page.matrices if solution]
            assert len(rows) == 1, f"{where}: the solution's matrices"
            for t in rows[0]:
                assert _squeezed(t) in squeezed, f"{where}: no {t!r}"
            # The known matrices of the plain page are on the key too.
            known = [m for m in plain_layouts[lesson.id][k - 1].matrices]
            assert [m[1][1:] for m in page.matrices if not m[0]] == [m[1][1:] for m in known]


@pytest.mark.parametrize("fmt", ["png", "svg", "pdf"])
def test_with_text_sets_the_step_above_the_picture(capsys, qapp, tmp_path, fmt):
    lesson = next(le for le in SHIPPED if le.id == "rotation")
    step = lesson.exercises[0]
    base = [lesson.id, "--step", step.index, "--size", SIZE_ARG, "--format", fmt]
    rc, _out, err = _run(capsys, *base, "--out", tmp_path / "plain")
    assert rc == 0, err
    rc, _out, err = _run(capsys, *base, "--with-text", "--out", tmp_path / "text")
    assert rc == 0, err
    name = screenshot.file_name(lesson.id, step.index, fmt)
    plain, text = tmp_path / "plain" / name, tmp_path / "text" / name
    if fmt == "png":
        a, b = QImage(str(plain)), QImage(str(text))
        assert b.width() == SIZE[0] and b.height() > SIZE[1] + 40
        top = b.height() - SIZE[1]
        # Under the text, the same picture; above it, dark text on the window colour.
        assert b.copy(0, top, *SIZE).convertToFormat(a.format()) == a
        head = _pixels(b.copy(0, 0, SIZE[0], top)).astype(int)
        assert (head.max(axis=2) < 90).sum() > 500
    elif fmt == "svg":
        root = ET.parse(text).getroot()
        height = int(root.get("height"))
        assert int(root.get("width")) == SIZE[0] and height > SIZE[1] + 40
        assert root.get("viewBox").split() == ["0", "0", str(SIZE[0]), str(height)]
        words = "".join(el.text or "" for el in root.iter())
        assert step.title("en").split(":")[0] in words
    else:
        assert _pdf_pages(text) == 1
        got = _pdf_text(text, 1)
        assert lesson.title("en") in got and step.title("en") in got
        assert " ".join(step.text("en").split()[:6]) in got
        assert step.title("en") not in _pdf_text(plain, 1)


def test_svg_parses_has_paths_and_renders_the_shape(capsys, qapp, tmp_path):
    lesson, step = EXERCISES[0]
    for fmt in ("svg", "png"):
        rc, _out, err = _run(
            capsys, lesson.id, "--step", step.index, "--format", fmt, "--out", tmp_path,
            "--size", SIZE_ARG,
        )  # fmt: skip
        assert rc == 0, err
    path = tmp_path / screenshot.file_name(lesson.id, step.index, "svg")
    root = ET.parse(path).getroot()
    assert root.tag.endswith("svg")
    paths = [el for el in root.iter() if el.tag.rsplit("}", 1)[-1] in ("path", "polyline")]
    assert len(paths) >= 5
    shape = style.COLORS["shape"].lower()
    assert any(
        shape in (el.get("stroke", "") + el.get("fill", "")).lower() for el in root.iter()
    ), "the shape's colour is not in the SVG"
    image = _svg_raster(path, SIZE)
    _assert_not_blank(image)
    assert _has_colour(image, style.COLORS["shape"])
    # What the SVG shows is what the PNG (the screen) shows: nothing spills out of a scroll
    # area, a list or a tab bar, even in QtSvg, which ignores clip-path.
    png = QImage(str(tmp_path / screenshot.file_name(lesson.id, step.index, "png")))
    assert _bad_blocks(png, image) == 0


@pytest.mark.parametrize("size", [SIZE, screenshot.DEFAULT_SIZE, (1100, 1300)])
def test_svg_declares_the_size_asked_for(capsys, qapp, tmp_path, size):
    from PySide6.QtCore import QSize
    from PySide6.QtSvg import QSvgRenderer

    fig = tmp_path / "fig.svg"
    argv = ["--stack", "T(3,2) R(90deg) T(-3,-2)", "--out", fig]
    if size != screenshot.DEFAULT_SIZE:
        argv += ["--size", f"{size[0]}x{size[1]}"]
    rc, out, err = _run(capsys, *argv)
    assert rc == 0, err
    assert f"{size[0]}x{size[1]} SVG" in out
    root = ET.parse(fig).getroot()
    assert (root.get("width"), root.get("height")) == (str(size[0]), str(size[1]))
    assert root.get("viewBox").split() == ["0", "0", str(size[0]), str(size[1])]
    assert QSvgRenderer(str(fig)).defaultSize() == QSize(*size)


@needs_poppler
def test_pdf_format_is_one_page(capsys, qapp, tmp_path):
    lesson, step = EXERCISES[0]
    rc, *_ = _run(capsys, lesson.id, "--step", step.index, "--format", "pdf", "--out", tmp_path)
    assert rc == 0
    path = tmp_path / screenshot.file_name(lesson.id, step.index, "pdf")
    assert _pdf_pages(path) == 1
    image = _pdf_page_image(path, 1, 50, tmp_path)
    assert image.width() > image.height()  # the whole lab, on a landscape page
    _assert_not_blank(image, min_colours=16)
    assert _has_colour(image, style.COLORS["shape"], min_pixels=10)


def test_lessons_can_be_named_by_path_or_id(capsys, qapp, tmp_path):
    a, b = SHIPPED[-1], SHIPPED[-2]
    rc, out, err = _run(capsys, a.path, b.id, "--out", tmp_path, "--size", SIZE_ARG)
    assert rc == 0, err
    names = {p.name for p in tmp_path.iterdir()}
    assert names == {
        screenshot.file_name(le.id, s.index, "png") for le in (a, b) for s in le.exercises
    }


def test_stack_mode_writes_a_figure_for_slides(capsys, qapp, tmp_path):
    fig = tmp_path / "fig.png"
    rc, out, err = _run(
        capsys, "--stack", "T(3,2) R(90deg) T(-3,-2)", "--shape", "triangle", "--out", fig
    )
    assert rc == 0, err
    image = QImage(str(fig))
    assert (image.width(), image.height()) == screenshot.DEFAULT_SIZE
    _assert_not_blank(image)
    assert _has_colour(image, style.COLORS["shape"])
    assert "fig.png" in out


@pytest.mark.parametrize(
    "argv, expected",
    [
        (["no-such-lesson"], "unknown lesson 'no-such-lesson'"),
        (["missing/file.toml"], "no such lesson file"),
        (["--size", "big"], "bad --size 'big'"),
        (["--size", "10x10"], "must be 200 to 8000"),
        (["--stack", "T(1, 2"], "bad --stack"),
        (["--stack", "Q(1)"], "bad --stack"),
        (["--stack", "T(1,2)", "--shape", "blob"], "unknown --shape 'blob'"),
        (["--stack", "T(1,2)", "--out", "x.jpg"], "unknown image format .jpg"),
        (["--stack", "T(1,2)", "rotation"], "does not take LESSON"),
        (["rotation", "--step", "99"], "has steps 1 to"),
        (["rotation", "--step", "1", "--solved"], "not an exercise"),
        (["--sheet", "--format", "png"], "--sheet writes PDF"),
        (["--shape", "square"], "--shape goes with --stack"),
        (["--sheet", "--with-text"], "leave out --with-text"),
        (["--stack", "T(1,2)", "--with-text"], "does not take --with-text"),
    ],
)
def test_bad_input_is_one_line_and_exit_2(capsys, tmp_path, argv, expected):
    rc, out, err = _run(capsys, *argv, *([] if "--out" in argv else ["--out", tmp_path / "o"]))
    assert rc == 2
    assert expected in err
    assert err.count("\n") == 1 and "Traceback" not in err
    assert not (tmp_path / "o").exists() or not any((tmp_path / "o").iterdir())


def test_an_unwritable_out_dir_is_bad_input(capsys, tmp_path):
    blocker = tmp_path / "a-file"
    blocker.write_text("not a folder")
    for out in (blocker, blocker / "sub"):
        rc, _out, err = _run(capsys, "rotation", "--out", out)
        assert rc == 2 and "cannot write to" in err and err.count("\n") == 1


def test_a_broken_lesson_file_named_on_the_command_line(capsys, tmp_path):
    bad = tmp_path / "bad.toml"
    bad.write_text('schema_version = 1\nid = "x"\nodrer = 3\n', encoding="utf-8")
    rc, _out, err = _run(capsys, bad, "--out", tmp_path / "o")
    assert rc == 2 and "bad.toml" in err and err.count("\n") == 1


def test_the_real_command_starts_its_own_display(tmp_path):
    """No DISPLAY, no QT_QPA_PLATFORM: the command must start Xvfb itself (or say it cannot)."""
    lesson, step = EXERCISES[0]
    env = {k: v for k, v in os.environ.items() if k not in ("DISPLAY", "QT_QPA_PLATFORM")}
    env.pop("WAYLAND_DISPLAY", None)
    proc = subprocess.run(
        [
            sys.executable,
            str(ROOT / "app.py"),
            "screenshot",
            lesson.id,
            "--step",
            str(step.index),
            "--out",
            str(tmp_path),
            "--size",
            SIZE_ARG,
        ],
        capture_output=True,
        text=True,
        env=env,
        timeout=120,
        cwd=tmp_path,
    )
    assert proc.returncode == 0, proc.stderr
    assert "Traceback" not in proc.stderr
    if shutil.which("Xvfb") is None:
        assert "no Xvfb" in proc.stderr
    else:
        assert "warning" not in proc.stderr, proc.stderr
    assert SUMMARY.match(proc.stdout.strip())
    image = QImage(str(tmp_path / screenshot.file_name(lesson.id, step.index, "png")))
    assert (image.width(), image.height()) == SIZE
    _assert_not_blank(image)


def test_the_3d_workbench_renders_with_its_view(capsys, qapp, tmp_path):
    from PySide6.QtGui import QGuiApplication

    fig = tmp_path / "fig3d.png"
    rc, out, err = _run(
        capsys, "--lab", "workbench3d", "--stack", "R(120deg, 1,1,1, 1,2,3)", "--out", fig
    )
    assert rc == (1 if QGuiApplication.platformName() == "offscreen" else 0), err
    image = QImage(str(fig))
    assert (image.width(), image.height()) == (1280, 800)
    _assert_not_blank(image)
    if QGuiApplication.platformName() != "offscreen":
        assert _has_colour(image, "#1f77b4")  # the cube, in the 3D view
    else:
        assert "needs OpenGL" in err and "xvfb-run" in err


def test_without_opengl_screenshot_explains_how_to_get_it(tmp_path):
    # A child on the offscreen platform (no OpenGL): the picture shows the tab's notice, the
    # command says how to get OpenGL and ends with status 1.
    env = dict(os.environ, QT_QPA_PLATFORM="offscreen")
    env.pop("DISPLAY", None)
    proc = subprocess.run(
        [sys.executable, str(ROOT / "app.py"), "screenshot", "--lab", "workbench3d", "--stack",
         "Rx(30)", "--out", str(tmp_path / "f.png")],
        cwd=ROOT, env=env, capture_output=True, text=True, timeout=120,
    )  # fmt: skip
    assert proc.returncode == 1, proc.stderr
    assert "the 3D workbench needs OpenGL" in proc.stderr
    assert "apt-get install xvfb xauth libgl1-mesa-dri" in proc.stderr
    assert "Traceback" not in proc.stderr
    assert (tmp_path / "f.png").exists()
