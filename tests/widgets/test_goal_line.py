"""The goal line of a workbench exercise and the numbers shown beside it: exact forms, the
palette's names of the allowed blocks, a homogeneous goal as the task gives it, and the
Czech decimal comma."""

from __future__ import annotations

import pytest

from state import i18n
from state.lessons import find_lessons
from state.workbench import Workbench
from widgets.common.step_controls import QtStepControls
from widgets.workbench.lab import goal_html


def step(lesson: str, number: int):
    return find_lessons([lesson])[0].step(number)


@pytest.fixture
def czech():
    i18n.set_language("cs")
    yield
    i18n.set_language("en")


def test_the_goal_line_writes_exact_forms():
    html = goal_html(step("rotation", 3), "en")
    assert "A′(0, 2√2), B′(√2, 3√2), C′(−√2/2, 5√2/2)" in html
    assert "2.828" not in html and "1.414" not in html
    assert "A′(0; 2√2)" in goal_html(step("rotation", 3), "cs")


def test_the_goal_line_names_the_blocks_as_the_palette_does(czech):
    html = goal_html(step("composing-transformations", 5), "cs")
    assert "Použijte nejméně 3 bloky." in html
    assert "Posunutí, Otočení." in html
    assert "Rp" not in goal_html(step("rotation-about-axis", 4), "cs")


def test_the_goal_line_does_not_do_the_division_by_w():
    html = goal_html(step("homogeneous-coordinates", 5), "en")
    assert "P′ = [6, 4, 2]" in html
    assert "(3, 2)" not in html
    assert "P′ = [6; 4; 2]" in goal_html(step("homogeneous-coordinates", 5), "cs")


def test_the_speed_is_written_with_the_decimal_comma_in_czech(qtbot, czech):
    controls = QtStepControls(Workbench())
    qtbot.addWidget(controls)
    text = controls.speed_box.text()
    assert "," in text and "." not in text, text
    assert text.endswith(" s na blok")


def test_the_speed_is_written_with_the_decimal_point_in_english(qtbot):
    controls = QtStepControls(Workbench())
    qtbot.addWidget(controls)
    assert "." in controls.speed_box.text()
