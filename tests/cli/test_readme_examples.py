"""The README's examples name today's steps: a step number that shifted when a lesson got a
new step (a predict-first step before the worked example) would grade the wrong exercise."""

from __future__ import annotations

import re
import shlex
from pathlib import Path

import pytest

from cli import grade
from state.lessons import find_lessons

ROOT = Path(__file__).resolve().parents[2]
README = (ROOT / "README.md").read_text(encoding="utf-8")


def examples(command: str) -> list[list[str]]:
    return [
        shlex.split(line.split("#")[0])[3:]
        for line in README.splitlines()
        if line.startswith(f"$ python app.py {command} ")
    ]


def lesson_and_step(args: list[str]):
    name = args[1]
    step = int(args[args.index("--step") + 1])
    return find_lessons([name], ROOT / "lessons")[0].step(step)


@pytest.mark.parametrize("args", examples("grade"), ids=lambda a: " ".join(a[1:4]))
def test_grade_examples_grade_a_built_exercise(args):
    step = lesson_and_step(args)
    # Saved files and stacks are graded against a built exercise, not a typed prediction.
    assert step.exercise is not None and not step.exercise.typed, step.title("en")


def test_the_worked_example_in_the_readme_is_the_rotation_about_p():
    (args,) = [a for a in examples("grade") if "--answer" in a]
    step = lesson_and_step(args)
    assert "rotation about a point P" in step.title("en")
    answers = [args[i + 1] for i, a in enumerate(args) if a == "--answer"]
    grades = [grade.grade_answer(step, text, "en") for text in answers]
    # The one-block shortcut fails there, the lecture's three blocks pass.
    assert [g.passed for g in grades] == [False, True]


@pytest.mark.parametrize(
    "args",
    [a for a in examples("lesson") + examples("screenshot") if "--step" in a],
    ids=lambda a: " ".join(a[:4]),
)
def test_lesson_and_screenshot_examples_name_an_exercise(args):
    step = lesson_and_step(args)
    assert step.exercise is not None and not step.exercise.typed, step.title("en")


def test_the_readmes_grade_output_is_what_grade_prints():
    # The three homework lines the README shows, for the stacks they describe.
    (args,) = [a for a in examples("grade") if any(x.endswith(".tlab") for x in a)][:1]
    step = lesson_and_step(args)
    shown = re.findall(r"^FAIL  homework/\w+\.tlab: +(.+?) …$", README, re.M)
    bob = grade.grade_answer(step, "R(90deg) T(3,2) T(-3,-2)", "en").feedback
    carol = grade.grade_answer(step, "T(3,2) R(-90deg) T(-3,-2)", "en").feedback
    assert bob.startswith(shown[0]) and carol.startswith(shown[1]), (shown, bob, carol)
