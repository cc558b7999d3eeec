"""The quaternion lab's lesson kind: strict reading of states and goals (every message names
the step and the key), the work as text, and the goal in words."""

from __future__ import annotations

import textwrap

import pytest

from state.lessons import LessonError, check_step, load_lesson
from state.quaternion.document import QuaternionContent
from state.quaternion.lesson import content_from_text, content_to_text, goal_text

HEAD = """
schema_version = 1
id = "q-test"
order = 1
chapter = 4
title = { cs = "Zkouška", en = "Test" }
summary = { cs = "Zkouška.", en = "A test." }
"""


def write(tmp_path, body: str):
    path = tmp_path / "q-test.toml"
    path.write_text(HEAD + textwrap.dedent(body), encoding="utf-8")
    return path


STEP = """
[[steps]]
lab = "quaternion"
text = {{ cs = "Úloha.", en = "A task." }}

[steps.state]
{state}

[steps.exercise]
solution = "{solution}"
hints = [{{ cs = "Nápověda.", en = "A hint." }}]

[steps.exercise.goal]
{goal}
"""


def step_file(tmp_path, state="", goal='value = "q"\nquaternion = [0, 0, 0, 1]', solution="q = k"):
    return write(tmp_path, STEP.format(state=state, goal=goal, solution=solution))


def problems(path) -> list[str]:
    with pytest.raises(LessonError) as info:
        load_lesson(path)
    return [str(p) for p in info.value.problems]


def test_a_valid_step_loads_and_checks(tmp_path):
    les = load_lesson(step_file(tmp_path, state='q = "i"'))
    step = les.steps[0]
    assert check_step(step, step.exercise.solution_work).solved
    assert check_step(step, step.state.content).key == "not_yet"
    # The target quaternion is what the student has to find: the goal line does not say it.
    assert goal_text(step, "en") == "Goal: q as the task asks, with its sign."
    assert goal_text(step, "cs") == "Cíl: q podle zadání, i se znaménkem."


def test_a_goal_in_words_and_a_product_of_given_factors(tmp_path):
    goal = (
        'value = "q"\nquaternion = [-1, 0, 0, 0]\nfactors = ["i", "j", "k"]\n'
        'text = { cs = "q = −1", en = "q = −1" }'
    )
    step = load_lesson(step_file(tmp_path, state='q = "i"', goal=goal, solution="q = i*j*k")).steps[
        0
    ]
    assert goal_text(step, "en") == "Goal: q = −1. A product of i, j, k, each once."
    assert goal_text(step, "cs").startswith("Cíl: q = −1. ")
    work = step.state.content
    for text, key in (
        ("q = j*k*i", "solved"),
        ("q = -(k*j*i)", "wrong_factors"),
        ("q = k*j*i", "negated"),
    ):
        assert check_step(step, content_from_text(text, work)).key == key, text
    bad = step_file(tmp_path, goal='value = "q"\nquaternion = [1, 0, 0, 0]\nfactors = ["x"]')
    assert any("exercise.goal.factors[1]" in p for p in problems(bad))


@pytest.mark.parametrize(
    "state, goal, solution, words",
    [
        (
            'colour = "red"',
            'value = "q"\nquaternion = [0, 0, 0, 1]',
            "q = k",
            "state.colour: unknown key",
        ),
        ('q = "Q(1, 2"', 'value = "q"\nquaternion = [0, 0, 0, 1]', "q = k", "state.q: column 7"),
        (
            "orientation = [0, 0, 0, 0]",
            'value = "q"\nquaternion = [0, 0, 0, 1]',
            "q = k",
            "zero quaternion",
        ),
        (
            'object = "teapot"',
            'value = "q"\nquaternion = [0, 0, 0, 1]',
            "q = k",
            'state.object: unknown value "teapot"',
        ),
        ("", "quaternion = [0, 0, 0, 1]", "q = k", "`quaternion` needs `value`"),
        (
            "",
            'value = "rotated"\nquaternion = [0, 0, 0, 1]',
            "q = k",
            '"rotated" is not a quaternion',
        ),
        ("", 'value = "q"', "q = k", "`value` needs"),
        ("", 'forbid = ["inv"]', "q = k", "checks nothing"),
        (
            "",
            'value = "q"\nquaternion = [0, 0, 0, 1]\nforbid = ["invert"]',
            "q = k",
            'did you mean "inv"',
        ),
        (
            "",
            'value = "q"\nquaternion = [0, 0, 0, 1]\nkeep = ["x"]',
            "q = k",
            "exercise.goal.keep[1]",
        ),
        ("", "directions = [{ of = [1, 0, 0] }]", "q = k", "missing required key `to`"),
        ("", "t = 0.5\nwithin_deg = 5", "t = 0.5", "applies to `orientation`"),
        ("", 'value = "q"\nquaternion = [0, 0, 0, 1]', "qq = k", "unknown key"),
        ("", 'value = "q"\nquaternion = [0, 0, 0, 1]', "q = Q(1,", "exercise.solution: q: column"),
    ],
)
def test_bad_steps_are_reported_with_the_key(tmp_path, state, goal, solution, words):
    found = problems(step_file(tmp_path, state=state, goal=goal, solution=solution))
    assert any(words in p for p in found), found
    assert all("step 1" in p for p in found)


def test_check_lessons_finds_a_solution_that_does_not_solve(tmp_path):
    from state.lessons import check_lesson

    les = load_lesson(step_file(tmp_path, state='q = "i"', solution="q = j"))
    (problem,) = check_lesson(les)
    assert "does not solve" in str(problem) and "q: off by" in str(problem)
    les = load_lesson(step_file(tmp_path, state='q = "k"', solution="q = k"))
    (problem,) = check_lesson(les)
    assert "already solves" in str(problem)


def test_work_as_text_round_trips_and_reports_bad_lines():
    c = QuaternionContent(q="R(30, 1, 0, 0)", t=0.25, shortest=False, object="letter_f")
    assert content_from_text(content_to_text(c), QuaternionContent()) == c
    base = QuaternionContent()
    assert content_from_text("t = 1/4; shortest = false", base).t == 0.25
    for bad, words in (
        ("q R(1)", "not `key = value`"),
        ("speed = 3", "unknown key"),
        ("q = i\nq = j", "given twice"),
        ("shortest = maybe", "true or false"),
        ("orientation = Q(0, 0, 0, 0)", "orientation"),
        ("object = teapot", "object"),
        ("t = half", "t:"),
        ("t = 100", "between"),
    ):
        with pytest.raises(ValueError, match=words):
            content_from_text(bad, base)


def test_grade_checks_quaternion_files_and_typed_work(tmp_path, capsys):
    import app
    from state import files
    from state.quaternion.document import QuaternionDocument

    good, bad = QuaternionDocument(), QuaternionDocument()
    for doc, r in ((good, "conj(q)/4"), (bad, "inv(q)")):
        doc.set_text("q", "Q(1,1,1,1)")  # written without spaces: the same data as the step's
        doc.set_text("r", r)
    files.save_document(tmp_path / "good.tlab", "quaternion", good)
    files.save_document(tmp_path / "bad.tlab", "quaternion", bad)
    argv = ["grade", "quaternion-algebra", "--step", "12"]
    code = app.main([*argv, str(tmp_path / "good.tlab"), str(tmp_path / "bad.tlab")])
    out = capsys.readouterr().out
    assert code == 1 and "PASS" in out and "or with inv() here" in out
    assert app.main([*argv, "--answer", "r = conj(q) / 4"]) == 0
    assert app.main([*argv, "--answer", "r = Q(1,2"]) == 1
    assert "column 6" in capsys.readouterr().out
