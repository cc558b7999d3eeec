"""The lesson format (strict loading, precise messages) and the exercise checker."""

from __future__ import annotations

import math
import pickle
from pathlib import Path

import numpy as np
import pytest

from state.lessons import (
    DEFAULT_PANELS,
    FEEDBACK_KEYS,
    CheckResult,
    Lesson,
    LessonError,
    LessonLoadFailure,
    LocalizedText,
    check_exercise,
    check_lesson,
    check_step,
    load_lesson,
    load_lesson_files,
    load_lessons,
)
from state.notation import parse_stack

BAD = Path(__file__).resolve().parents[1] / "data" / "bad_lessons"

HEADER = """\
schema_version = 1
id = "{id}"
order = {order}
chapter = 2
title = {{ cs = "Skládání transformací", en = "Composing transformations" }}
summary = {{ cs = "Shrnutí", en = "Summary" }}
"""

ROTATE_ABOUT_P = """
[[steps]]
lab = "workbench2d"
text = { cs = "Otočte trojúhelník kolem P(3, 2) o 90°.", en = "Rotate about P(3, 2) by 90°." }

[steps.state]
shape = "triangle"
points = [{ name = "P", at = [3, 2] }]

[steps.exercise]
solution = "T(3, 2) R(90deg) T(-3, -2)"

[steps.exercise.goal]
points = [[3, 1], [3, 3], [2, 1]]
kinds = ["T", "R", "Rp"]
"""


def write(tmp_path: Path, body: str, name: str = "lesson.toml", id="test-lesson", order=10):
    path = tmp_path / name
    path.write_text(HEADER.format(id=id, order=order) + body, encoding="utf-8")
    return path


def error_of(path: Path) -> LessonError:
    with pytest.raises(LessonError) as info:
        load_lesson(path)
    return info.value


def exercise_step(tmp_path: Path, body: str = ROTATE_ABOUT_P):
    return load_lesson(write(tmp_path, body)).steps[0]


# ---- loading a good lesson ------------------------------------------------------------------


def test_a_valid_lesson_loads_with_defaults(tmp_path):
    lesson = load_lesson(write(tmp_path, ROTATE_ABOUT_P))
    assert isinstance(lesson, Lesson)
    assert lesson.id == "test-lesson" and lesson.order == 10 and lesson.chapter == 2
    assert lesson.title("cs") == "Skládání transformací"
    assert lesson.title("en") == "Composing transformations"
    assert lesson.title("de") == "Composing transformations"  # unknown languages get English
    step = lesson.step(1)
    assert step.index == 1 and step.lab == "workbench2d" and step.dim == 2
    assert step.title is None
    state = step.state
    assert state.shape == "triangle"
    assert state.vertices == ((2.0, 2.0), (4.0, 2.0), (2.0, 3.0))
    assert state.points[0].name == "P" and state.points[0].at == (3.0, 2.0)
    assert state.stack_text == "" and state.stack.blocks == ()
    assert (state.convention, state.reading, state.angle_unit) == ("column", "fixed", "deg")
    assert state.show_intermediates is False
    assert state.panels == DEFAULT_PANELS
    ex = step.exercise
    assert ex.tolerance == 1e-6 and ex.hints == () and ex.feedback == ()
    assert ex.solution == "T(3, 2) R(90deg) T(-3, -2)"
    assert [b.kind for b in ex.solution_stack.blocks] == ["T", "R", "T"]
    assert ex.goal.points == ((3.0, 1.0), (3.0, 3.0), (2.0, 1.0))
    assert (
        ex.goal.of == "shape" and ex.goal.kinds == ("T", "R", "Rp") and ex.goal.max_blocks is None
    )
    assert lesson.exercises == (step,)
    with pytest.raises(IndexError):
        lesson.step(2)


def test_lessons_are_frozen(tmp_path):
    lesson = load_lesson(write(tmp_path, ROTATE_ABOUT_P))
    with pytest.raises(AttributeError):
        lesson.id = "other"


def test_expressions_in_numbers_are_evaluated_safely(tmp_path):
    body = """
[[steps]]
lab = "workbench2d"
text = { cs = "a", en = "b" }

[steps.state]
angle_unit = "rad"
points = [{ at = ["sqrt(2)", "1/2"] }]

[steps.exercise]
solution = "R(-pi/6)"

[steps.exercise.goal]
matrix = [["sqrt(3)/2", 0.5, 0], [-0.5, "cos(30deg)", 0], [0, 0, 1]]
"""
    step = load_lesson(write(tmp_path, body)).steps[0]
    assert step.state.points[0].at == pytest.approx((math.sqrt(2), 0.5))
    assert step.exercise.goal.matrix[1][1] == pytest.approx(math.sqrt(3) / 2)
    assert check_step(step, "R(-pi/6)").solved
    # A bare angle follows the step's unit: here radians.
    assert check_step(step, "R(-0.5235987755982988)").solved


def test_explicit_vertices_and_vectors(tmp_path):
    body = """
[[steps]]
lab = "workbench2d"
title = { cs = "Okno", en = "Window" }
text = { cs = "a", en = "b" }

[steps.state]
vertices = [[1, 1], [5, 1], [5, 3], [1, 3]]
vectors = [{ name = "n", dir = [-1, 1] }]
convention = "row"
reading = "moving"
show_intermediates = true
panels = ["canvas", "stack"]
"""
    step = load_lesson(write(tmp_path, body)).steps[0]
    assert step.title("cs") == "Okno"
    assert step.state.shape is None and len(step.state.vertices) == 4
    assert step.state.vectors[0].name == "n" and step.state.vectors[0].dir == (-1.0, 1.0)
    assert step.state.convention == "row" and step.state.reading == "moving"
    assert step.state.panels == ("canvas", "stack")
    assert step.exercise is None


# ---- the gallery of malformed lessons: each gives its precise message -----------------------

# (file, step, key, wording that must appear)
LOAD_ERRORS = [
    (
        "unknown_key.toml",
        1,
        "exercise.hint",
        ["unknown key `hint` in [steps.exercise]", "did you mean `hints`?"],
    ),
    (
        "wrong_type.toml",
        1,
        "exercise.goal.max_blocks",
        ["must be an integer", 'got a string ("1")'],
    ),
    (
        "missing_language.toml",
        2,
        "text.en",
        ["missing English text", 'add `en = "…"`', "Czech and English"],
    ),
    (
        "bad_notation.toml",
        1,
        "exercise.solution",
        ["column 9:", "Rot", "did you mean R?", "T(3, 2) Rot(90deg) T(-3, -2)"],
    ),
    (
        "wrong_schema_version.toml",
        None,
        "schema_version",
        ["unsupported schema_version 2", "reads schema_version = 1"],
    ),
    (
        "wrong_point_count.toml",
        1,
        "exercise.goal.points",
        ["gives 2 target points but there are 3 vertices", "one target for each"],
    ),
    (
        "unknown_lab.toml",
        1,
        "lab",
        ['unknown value "workbench2D"', 'did you mean "workbench2d"?'],
    ),
]


@pytest.mark.parametrize("name, step, key, wording", LOAD_ERRORS, ids=[c[0] for c in LOAD_ERRORS])
def test_malformed_lesson_gives_its_precise_message(name, step, key, wording):
    err = error_of(BAD / name)
    assert Path(err.file).name == name
    assert (err.step, err.key) == (step, key)
    text = str(err)
    prefix = f"{err.file}: " + (f"step {step}: " if step else "") + f"{key}: "
    assert text.startswith(prefix)
    for fragment in wording:
        assert fragment in text
    assert len(err.problems) == 1


def test_broken_toml_gives_line_and_column():
    err = error_of(BAD / "broken_toml.toml")
    assert Path(err.file).name == "broken_toml.toml"
    assert (err.step, err.key) == (None, None)
    assert (err.line, err.column) == (6, 39)
    assert str(err).startswith(f"{err.file}: line 6, column 39: TOML syntax error: ")
    assert "Unclosed inline table" in str(err)


def test_key_path_from_the_top_of_the_file():
    err = error_of(BAD / "wrong_type.toml")
    assert err.path == "steps[1].exercise.goal.max_blocks"
    assert error_of(BAD / "wrong_schema_version.toml").path == "schema_version"


def test_unsolvable_exercise_is_reported_by_check_lesson():
    lesson = load_lesson(BAD / "unsolvable.toml")  # the format itself is fine
    (problem,) = check_lesson(lesson)
    assert Path(problem.file).name == "unsolvable.toml"
    assert (problem.step, problem.key) == (1, "exercise.solution")
    text = str(problem)
    assert "'T(-3, -2) R(90deg) T(3, 2)' does not solve the exercise" in text
    assert "points: off by" in text
    assert "Right blocks, wrong order" in text  # what the student would see
    assert "fix the solution or the goal" in text


def test_initially_solved_exercise_is_reported_by_check_lesson():
    (problem,) = check_lesson(load_lesson(BAD / "initially_solved.toml"))
    assert (problem.step, problem.key) == (1, "state.stack")
    assert "the step's initial state ('R(pi/2)') already solves the exercise" in str(problem)


def test_duplicate_id_fails_the_second_file_only():
    first, second = load_lesson_files([BAD / "duplicate_id_a.toml", BAD / "duplicate_id_b.toml"])
    assert isinstance(first, Lesson) and first.id == "duplicate-id"
    assert isinstance(second, LessonLoadFailure)
    (err,) = second.errors
    assert Path(err.file).name == "duplicate_id_b.toml"
    assert (err.step, err.key) == (None, "id")
    assert 'the id "duplicate-id" is already used by' in str(err)
    assert "duplicate_id_a.toml" in str(err)
    assert "give this lesson another id" in str(err)


def test_every_problem_of_a_file_is_collected(tmp_path):
    body = """
[[steps]]
lab = "workbench2d"
txt = { cs = "a", en = "b" }

[steps.state]
shape = "triangel"
convention = "rows"
"""
    err = error_of(write(tmp_path, body))
    found = {(e.step, e.key) for e in err.problems}
    assert found == {
        (1, "txt"),
        (1, "text"),
        (1, "state.shape"),
        (1, "state.convention"),
    }
    by_key = {e.key: str(e) for e in err.problems}
    assert "did you mean `text`?" in by_key["txt"]
    assert "missing required key `text`" in by_key["text"]
    assert 'did you mean "triangle"?' in by_key["state.shape"]
    assert 'did you mean "row"?' in by_key["state.convention"]


@pytest.mark.parametrize(
    "top, key, wording",
    [
        ('order = "30"', "order", ["must be an integer", 'got a string ("30")']),
        ("order = 3.5", "order", ["must be an integer", "got a number (3.5)"]),
        ("chapter = 7", "chapter", ["must be from 1 to 4", "got 7"]),
        (
            'id = "Composing Transformations"',
            "id",
            ["not kebab-case", '"composing-transformations"'],
        ),
        ('schema_version = "1"', "schema_version", ["must be the integer 1"]),
        ("colour = 1", "colour", ["unknown key `colour` in the lesson (top level)"]),
    ],
)
def test_top_level_errors(tmp_path, top, key, wording):
    text = HEADER.format(id="x", order=10) + ROTATE_ABOUT_P
    name = top.split("=")[0].strip()
    lines = [ln for ln in text.splitlines() if not ln.startswith(f"{name} =")]
    path = tmp_path / "top.toml"
    path.write_text(top + "\n" + "\n".join(lines), encoding="utf-8")
    err = error_of(path)
    assert (err.step, err.key) == (None, key)
    for fragment in wording:
        assert fragment in str(err)


def test_unknown_key_without_a_close_match_lists_the_allowed_keys(tmp_path):
    err = error_of(write(tmp_path, ROTATE_ABOUT_P.replace('kinds = ["T", "R", "Rp"]', "xyz = 1")))
    assert err.key == "exercise.goal.xyz"
    assert "did you mean" not in str(err)
    allowed = (
        "`matrix`, `points`, `of`, `max_blocks`, `min_blocks`, `kinds`, `allow_inverted`, "
        "`orientation`"
    )
    assert allowed in str(err)


@pytest.mark.parametrize(
    "old, new, key, wording",
    [
        (
            'text = { cs = "Otočte trojúhelník kolem P(3, 2) o 90°.", en',
            'text = { de = "x", cs = "y", en',
            "text.de",
            ["unknown key `de`"],
        ),
        ('en = "Rotate about P(3, 2) by 90°."', 'en = "  "', "text.en", ["English text is empty"]),
        (
            'shape = "triangle"',
            'shape = "triangle"\nvertices = [[0, 0]]',
            "state.vertices",
            ["either `shape`", "not both"],
        ),
        ('shape = "triangle"', "shape = 3", "state.shape", ["must be a shape's name"]),
        (
            'kinds = ["T", "R", "Rp"]',
            'kinds = ["T", "Rot"]',
            "exercise.goal.kinds[2]",
            ['"Rot" is not a block kind', 'did you mean "R"?'],
        ),
        ('kinds = ["T", "R", "Rp"]', "kinds = []", "exercise.goal.kinds", ["non-empty array"]),
        (
            "points = [[3, 1], [3, 3], [2, 1]]",
            "points = [[3, 1], [3, 3], [2]]",
            "exercise.goal.points[3]",
            ["must have 2 coordinates"],
        ),
        (
            "points = [[3, 1], [3, 3], [2, 1]]",
            'points = [[3, 1], [3, 3], [2, "1+"]]',
            "exercise.goal.points[3][2]",
            ["the expression '1+' is not valid"],
        ),
        (
            "points = [[3, 1], [3, 3], [2, 1]]",
            "max_blocks = 2",
            "exercise.goal",
            ["checks nothing about the result"],
        ),
        (
            "points = [[3, 1], [3, 3], [2, 1]]",
            "matrix = [[1, 0, 0], [0, 1, 0], [1, 0, 1]]",
            "exercise.goal.matrix",
            ["last row must be [0, 0, 1]"],
        ),
        (
            "points = [[3, 1], [3, 3], [2, 1]]",
            "matrix = [[1, 0], [0, 1]]",
            "exercise.goal.matrix",
            ["must be a 3×3 matrix"],
        ),
        (
            "points = [[3, 1], [3, 3], [2, 1]]",
            "orientation = [1, 0, 0, 0]",
            "exercise.goal.orientation",
            ["goal for the 3D labs", "workbench2d is 2D"],
        ),
        (
            'points = [{ name = "P", at = [3, 2] }]',
            'points = [{ name = "P", at = [3, 2] }]\npanels = ["canvas"]',
            "state.panels",
            ['needs the "stack" panel'],
        ),
        (
            'points = [{ name = "P", at = [3, 2] }]',
            'points = [{ nam = "P", at = [3, 2] }]',
            "state.points[1].nam",
            ["did you mean `name`?"],
        ),
        (
            'points = [{ name = "P", at = [3, 2] }]',
            "points = [[3, 2]]",
            "state.points",
            ['like [{ name = "P", at = [3, 2] }]'],
        ),
        (
            'points = [{ name = "P", at = [3, 2] }]',
            'stack = "Rx(30deg)"',
            "state.stack",
            ["column 1"],
        ),
        (
            'points = [{ name = "P", at = [3, 2] }]',
            'show_intermediates = "yes"',
            "state.show_intermediates",
            ["must be true or false"],
        ),
        (
            'solution = "T(3, 2) R(90deg) T(-3, -2)"',
            'solution = ""',
            "exercise.solution",
            ["is empty"],
        ),
        (
            'solution = "T(3, 2) R(90deg) T(-3, -2)"',
            "solution = 1",
            "exercise.solution",
            ["must be a string"],
        ),
        (
            'solution = "T(3, 2) R(90deg) T(-3, -2)"',
            'solution = "R(90deg, 3, 2)"\ntolerance = 0',
            "exercise.tolerance",
            ["above 0 and at most 0.5"],
        ),
        (
            'solution = "T(3, 2) R(90deg) T(-3, -2)"',
            'solution = "R(90deg, 3, 2)"\nhints = ["a"]',
            "exercise.hints",
            ["[[steps.exercise.hints]]"],
        ),
    ],
)
def test_step_errors(tmp_path, old, new, key, wording):
    assert old in ROTATE_ABOUT_P
    err = error_of(write(tmp_path, ROTATE_ABOUT_P.replace(old, new, 1)))
    assert (err.step, err.key) == (1, key), str(err)
    for fragment in wording:
        assert fragment in str(err)


@pytest.mark.parametrize(
    "entry, key, wording",
    [
        (
            'when = "wrong_ordre"\ncs = "a"\nen = "b"',
            "exercise.feedback[1].when",
            ['did you mean "wrong_order"?'],
        ),
        ('when = "wrong_order"\ncs = "a"', "exercise.feedback[1].en", ["missing English text"]),
        (
            'when = "wrong_order"\ncs = "a"\nen = "b"\nfr = "c"',
            "exercise.feedback[1].fr",
            ["unknown key `fr`"],
        ),
    ],
)
def test_feedback_errors(tmp_path, entry, key, wording):
    err = error_of(write(tmp_path, ROTATE_ABOUT_P + "\n[[steps.exercise.feedback]]\n" + entry))
    assert (err.step, err.key) == (1, key)
    for fragment in wording:
        assert fragment in str(err)


def test_feedback_when_twice_is_an_error(tmp_path):
    entry = '\n[[steps.exercise.feedback]]\nwhen = "empty"\ncs = "a"\nen = "b"\n'
    err = error_of(write(tmp_path, ROTATE_ABOUT_P + entry + entry))
    assert (err.step, err.key) == (1, "exercise.feedback[2].when")
    assert '"empty" already has feedback' in str(err)


def test_steps_must_be_an_array_of_tables(tmp_path):
    path = tmp_path / "x.toml"
    path.write_text(HEADER.format(id="x", order=1) + 'steps = "none"\n', encoding="utf-8")
    err = error_of(path)
    assert err.key == "steps" and "start each step with a [[steps]] header" in str(err)


def test_not_utf8(tmp_path):
    path = tmp_path / "latin2.toml"
    path.write_bytes(HEADER.format(id="x", order=1).encode("cp1250") + b"# \xe8\n")
    err = error_of(path)
    assert "not UTF-8" in str(err)


def test_lesson_error_survives_pickling():
    err = error_of(BAD / "wrong_type.toml")
    copy = pickle.loads(pickle.dumps(err))
    assert str(copy) == str(err) and copy.key == err.key


# ---- load_lessons: a bad file never stops the others ---------------------------------------


def test_load_lessons_keeps_going_and_sorts_by_order(tmp_path):
    write(tmp_path, ROTATE_ABOUT_P, "b.toml", id="second", order=20)
    write(tmp_path, ROTATE_ABOUT_P, "c.toml", id="first", order=10)
    write(tmp_path, ROTATE_ABOUT_P.replace("lab =", "lba ="), "a.toml", id="broken", order=15)
    (tmp_path / "notes.md").write_text("not a lesson", encoding="utf-8")
    entries = load_lessons(tmp_path)
    assert [type(e).__name__ for e in entries] == ["Lesson", "LessonLoadFailure", "Lesson"]
    first, failure, second = entries
    assert (first.id, second.id) == ("first", "second")
    # The failure keeps what could be read, so the browser can place and name it.
    assert failure.id == "broken" and failure.order == 15
    assert failure.title("cs") == "Skládání transformací"
    assert "step 1: lba: unknown key `lba`" in failure.message
    assert "did you mean `lab`?" in failure.message


def test_load_lessons_verify_turns_check_problems_into_failures(tmp_path):
    write(tmp_path, ROTATE_ABOUT_P.replace('"T(3, 2) R(90deg) T(-3, -2)"', '"R(90deg)"'))
    (plain,) = load_lessons(tmp_path)
    assert isinstance(plain, Lesson)
    (failure,) = load_lessons(tmp_path, verify=True)
    assert isinstance(failure, LessonLoadFailure)
    assert failure.errors[0].key == "exercise.solution"


# ---- the checker ----------------------------------------------------------------------------


def check(step, text) -> CheckResult:
    return check_step(step, text)


def test_solution_solves_and_details_report_each_goal(tmp_path):
    step = exercise_step(tmp_path)
    result = check(step, "T(3, 2) R(90deg) T(-3, -2)")
    assert result.solved and result.key == "solved"
    assert result.message("en") == "Solved!" and result.message("cs") == "Vyřešeno!"
    by_name = {d.name: d for d in result.details}
    assert by_name["points"].passed and by_name["points"].distance < 1e-12
    assert by_name["kinds"].passed and by_name["kinds"].distance == 0


def test_rotation_about_a_point_is_its_own_kind(tmp_path):
    # "With the blocks T and R": the one-block rotation about P does not count as R.
    step = exercise_step(
        tmp_path, ROTATE_ABOUT_P.replace('kinds = ["T", "R", "Rp"]', 'kinds = ["T", "R"]')
    )
    assert check(step, "T(3, 2) R(90deg) T(-3, -2)").solved
    result = check(step, "R(pi/2, 3, 2)")
    assert result.key == "forbidden_kind" and not result.solved
    assert "R(90°, 3, 2)" in result.message("en")
    from state.notation import goal_kinds

    assert "Rp" in goal_kinds(2) and "Rp" in goal_kinds(3)


def test_equivalent_stacks_also_solve(tmp_path):
    step = exercise_step(tmp_path)
    for text in ["R(pi/2, 3, 2)", "T(3, 2) · R(pi/2) · T(3, 2)^-1", "~S(2) R(90deg, 3, 2)"]:
        assert check(step, text).solved, text


def test_reversed_order_names_the_blocks_in_both_languages(tmp_path):
    step = exercise_step(tmp_path)
    result = check(step, "T(-3, -2) R(90deg) T(3, 2)")
    assert not result.solved and result.key == "wrong_order"
    en, cs = result.message("en"), result.message("cs")
    assert en.startswith(
        "Right blocks, wrong order: the translation T(3, 2) is applied before "
        "the rotation R(90°); it should be the other way round."
    )
    assert "the block applied first is written rightmost" in en
    assert cs.startswith(
        "Správné bloky, špatné pořadí: posunutí T(3, 2) se provede dříve než "
        "otočení R(90°), má to být naopak."
    )
    assert "se blok, který se provede první, píše úplně vpravo" in cs
    assert not result.details[0].passed and result.details[0].distance > 1


def test_wrong_order_of_two_blocks(tmp_path):
    body = ROTATE_ABOUT_P.replace('"T(3, 2) R(90deg) T(-3, -2)"', '"R(90deg) T(2, 0)"').replace(
        "[[3, 1], [3, 3], [2, 1]]", "[[-2, 4], [-2, 6], [-3, 4]]"
    )
    step = exercise_step(tmp_path, body)
    result = check(step, "T(2, 0) R(90deg)")
    assert result.key == "wrong_order"
    assert "the rotation R(90°) is applied before the translation T(2, 0)" in result.message("en")
    assert "otočení R(90°) se provede dříve než posunutí T(2, 0)" in result.message("cs")


def test_wrong_order_with_row_vectors_explains_the_row_form(tmp_path):
    body = ROTATE_ABOUT_P.replace('shape = "triangle"', 'shape = "triangle"\nconvention = "row"')
    result = check(exercise_step(tmp_path, body), "T(-3, -2) R(90deg) T(3, 2)")
    assert result.key == "wrong_order"
    assert "P′ = P·Mᵀ the matrix applied first is written leftmost" in result.message("en")
    assert "V řádkovém zápisu P′ = P·Mᵀ" in result.message("cs")


def test_wrong_centre_in_both_languages(tmp_path):
    result = check(exercise_step(tmp_path), "R(90deg)")
    assert result.key == "wrong_centre"
    en, cs = result.message("en"), result.message("cs")
    assert en.startswith(
        "Right rotation, wrong centre: the shape is turned correctly but lies (−5, 1) off target."
    )
    assert "T(c)·R·T(−c)" in en
    assert cs.startswith(
        "Správné otočení, špatný střed: obrazec je natočený správně, ale od cíle "
        "je posunutý o (−5; 1)."
    )
    assert "T(c)·R·T(−c)" in cs


def test_wrong_centre_for_a_scale_speaks_of_the_linear_part(tmp_path):
    body = ROTATE_ABOUT_P.replace('"T(3, 2) R(90deg) T(-3, -2)"', '"T(2, 2) S(2) T(-2, -2)"')
    body = body.replace("[[3, 1], [3, 3], [2, 1]]", "[[2, 2], [6, 2], [2, 4]]")
    body = body.replace('kinds = ["T", "R", "Rp"]', 'kinds = ["T", "S"]')
    result = check(exercise_step(tmp_path, body), "S(2, 2)")
    assert result.key == "wrong_centre"
    assert result.message("en").startswith("Right linear part, wrong position:")
    assert "(2, 2) off target" in result.message("en")
    assert result.message("cs").startswith("Lineární část je správně, poloha ne:")


def test_wrong_direction_in_both_languages(tmp_path):
    step = exercise_step(tmp_path)
    for text, label in [
        ("R(-90deg, 3, 2)", "R(-90°, 3, 2)"),
        ("T(3,2) R(-90deg) T(-3,-2)", "R(-90°)"),
    ]:
        result = check(step, text)
        assert result.key == "wrong_direction", text
        assert result.message("en").startswith(
            f"Rotation in the wrong direction: {label} turns the wrong way."
        )
        assert "counter-clockwise" in result.message("en")
        assert result.message("cs").startswith(
            f"Otočení na opačnou stranu: {label} otáčí špatným směrem."
        )
        assert "proti směru hodinových ručiček" in result.message("cs")


def test_matrix_goal_inverse_and_position(tmp_path):
    body = """
[[steps]]
lab = "workbench2d"
text = { cs = "a", en = "b" }

[steps.exercise]
solution = "T(-3, -2)"

[steps.exercise.goal]
matrix = [[1, 0, -3], [0, 1, -2], [0, 0, 1]]
max_blocks = 1
"""
    step = exercise_step(tmp_path, body)
    inverse = check(step, "T(3, 2)")
    assert inverse.key == "inverse"
    assert inverse.message("en").startswith("You built the inverse")
    assert inverse.message("cs").startswith("Sestavili jste inverzní transformaci")
    position = check(step, "T(-3, 2)")
    assert position.key == "wrong_position"
    assert position.message("en") == (
        "Right size and orientation, wrong place: the shape lies (0, 4) off target. "
        "Fix the translation."
    )
    assert position.message("cs") == (
        "Velikost i natočení sedí, poloha ne: obrazec je od cíle posunutý o (0; 4). "
        "Opravte posunutí."
    )
    not_yet = check(step, "S(2, 1.5)")
    assert not_yet.key == "not_yet"
    assert not_yet.message("en") == (
        "Not yet. The matrix differs from the target; largest difference: 3 (the exercise "
        "allows 10⁻⁶)."
    )
    assert not_yet.message("cs") == (
        "Zatím ne. Matice se od cílové liší, největší rozdíl v prvku: 3 (úloha dovoluje 10⁻⁶)."
    )
    assert not_yet.details[0].name == "matrix" and not_yet.details[0].distance == 3


def test_too_many_blocks_and_forbidden_kinds(tmp_path):
    body = ROTATE_ABOUT_P.replace(
        'kinds = ["T", "R", "Rp"]', 'kinds = ["T", "R", "Rp"]\nmax_blocks = 1'
    )
    body = body.replace('"T(3, 2) R(90deg) T(-3, -2)"', '"R(pi/2, 3, 2)"')
    step = exercise_step(tmp_path, body)
    many = check(step, "T(3, 2) R(90deg) T(-3, -2)")
    assert many.key == "too_many_blocks" and not many.solved
    assert many.message("en") == (
        "The result is right, but you used 3 blocks; this exercise allows at most 1 block."
    )
    assert many.message("cs") == (
        "Výsledek je správný, ale použili jste 3 bloky; v této úloze smíte použít nejvýše 1 blok."
    )
    assert {d.name: d.passed for d in many.details} == {
        "points": True,
        "max_blocks": False,
        "kinds": True,
    }
    forbidden = check(step, "R(90deg, 3, 2) S(1, 1)")
    assert forbidden.key == "forbidden_kind" and not forbidden.solved
    assert forbidden.message("en").startswith(
        "This exercise allows only the blocks Translate, Rotate, Rotate about point; remove or "
        "replace S(1, 1)."
    )
    # The palette's names, never the notation's internal "Rp".
    assert forbidden.message("cs").startswith(
        "V této úloze jsou povoleny jen bloky Posunutí, Otočení, Otočení kolem bodu;"
    )
    # A wrong result is explained first; the forbidden block is mentioned after it.
    both = check(step, "S(2, 2)")
    assert [m.key for m in both.messages] == ["not_yet", "forbidden_kind"]
    assert both.message("en").startswith("Not yet. Points on target: 0/3, largest miss: ")


def test_czech_plurals_of_blocks(tmp_path):
    body = ROTATE_ABOUT_P.replace('kinds = ["T", "R", "Rp"]', "max_blocks = 2")
    body = body.replace('"T(3, 2) R(90deg) T(-3, -2)"', '"R(pi/2, 3, 2)"')
    step = exercise_step(tmp_path, body)
    text = check(step, "T(0, 0) T(0, 0) T(0, 0) T(0, 0) R(pi/2, 3, 2)").message("cs")
    assert "použili jste 5 bloků; v této úloze smíte použít nejvýše 2 bloky." in text


def test_empty_stack(tmp_path):
    result = check(exercise_step(tmp_path), "")
    assert result.key == "empty"
    assert result.message("en").startswith("The stack is empty")
    assert result.message("cs").startswith("Zásobník je prázdný")


def test_disabled_blocks_are_ignored(tmp_path):
    step = exercise_step(tmp_path)
    assert check(step, "~S(2, 2) T(3, 2) R(90deg) T(-3, -2)").solved
    assert check(step, "~T(3, 2) ~R(90deg) ~T(-3, -2)").key == "empty"


def test_author_feedback_replaces_the_generic_text(tmp_path):
    body = (
        ROTATE_ABOUT_P
        + """
[[steps.exercise.feedback]]
when = "wrong_centre"
cs = "R(90°) samo otáčí kolem počátku, ne kolem P."
en = "R(90°) on its own rotates about the origin, not about P."

[[steps.exercise.feedback]]
when = "solved"
cs = "Výborně!"
en = "Well done!"
"""
    )
    step = exercise_step(tmp_path, body)
    result = check(step, "R(90deg)")
    assert result.key == "wrong_centre"
    assert result.message("en") == "R(90°) on its own rotates about the origin, not about P."
    assert result.message("cs") == "R(90°) samo otáčí kolem počátku, ne kolem P."
    assert check(step, "R(pi/2, 3, 2)").message("cs") == "Výborně!"
    # Other situations keep their generic text.
    assert check(step, "T(-3, -2) R(90deg) T(3, 2)").message("en").startswith("Right blocks")


def test_points_goal_of_the_steps_points(tmp_path):
    body = """
[[steps]]
lab = "workbench2d"
text = { cs = "a", en = "b" }

[steps.state]
points = [{ name = "P", at = [1, 1] }]

[steps.exercise]
solution = "T(2, 1)"

[steps.exercise.goal]
of = "points"
points = [[3, 2]]
"""
    step = exercise_step(tmp_path, body)
    assert check(step, "T(2, 1)").solved
    assert check(step, "T(5, 3)").key == "wrong_position"
    # The shape is irrelevant here: only P is compared.
    assert check(step, "T(2, 1)").details[0].name == "points"


def test_of_points_without_points_is_an_error(tmp_path):
    body = ROTATE_ABOUT_P.replace('points = [{ name = "P", at = [3, 2] }]', "").replace(
        "points = [[3, 1]", 'of = "points"\npoints = [[3, 1]'
    )
    err = error_of(write(tmp_path, body))
    assert err.key == "exercise.goal.of" and 'of = "points" needs points' in str(err)


def test_check_exercise_directly_with_a_stack_object(tmp_path):
    ex = exercise_step(tmp_path).exercise
    verts = np.array([[2, 2], [4, 2], [2, 3]], dtype=float)
    result = check_exercise(ex, parse_stack("R(90deg, 3, 2)"), verts)
    assert result.solved
    # Other vertices, other answer: the checker uses the vertices it is given.
    assert not check_exercise(ex, "R(90deg, 3, 2)", verts + 1).solved


def test_every_message_key_is_in_the_feedback_vocabulary(tmp_path):
    step = exercise_step(tmp_path)
    seen = set()
    for text in [
        "",
        "R(90deg)",
        "T(-3,-2) R(90deg) T(3,2)",
        "R(-90deg, 3, 2)",
        "S(2)",
        "R(90deg, 3, 2)",
        "R(90deg, 3, 2) S(1)",
    ]:
        result = check(step, text)
        seen |= {m.key for m in result.messages}
        for m in result.messages:
            assert m("cs") and m("en") and m("cs") != m("en")
    assert seen <= set(FEEDBACK_KEYS)
    assert {
        "empty",
        "wrong_centre",
        "wrong_order",
        "wrong_direction",
        "not_yet",
        "solved",
        "forbidden_kind",
    } <= seen


@pytest.fixture
def test3d_lab():
    from state import labs
    from state.workbench import Workbench
    from state.workbench.lesson import PANELS, WorkbenchLessonKind

    labs.register(
        labs.LabInfo(
            lab_id="test3d",
            title="Test 3D",
            new_document=lambda: Workbench(3),
            lesson_kind=WorkbenchLessonKind("test3d", 3),
            widget="widgets.workbench.lab:QtWorkbenchLab",
            panels=PANELS,
            dim=3,
        )
    )
    yield
    labs.unregister("test3d")


def test_orientation_goal_in_a_3d_lab(tmp_path, test3d_lab):
    c = math.cos(math.pi / 4)
    body = f"""
[[steps]]
lab = "test3d"
text = {{ cs = "a", en = "b" }}

[steps.state]
vertices = [[0, 0, 0], [1, 0, 0], [0, 1, 0]]

[steps.exercise]
solution = "Rx(90deg)"

[steps.exercise.goal]
orientation = [{c}, {c}, 0, 0]
"""
    step = exercise_step(tmp_path, body)
    assert step.dim == 3
    assert step.exercise.goal.orientation == pytest.approx((c, c, 0, 0))
    assert check(step, "Rx(90deg)").solved
    assert check(step, "T(1, 2, 3) Rx(pi/2)").solved  # orientation ignores the position
    assert check(step, "Rx(-90deg)").key == "wrong_direction"
    # The same angle about another axis is the 3D labs' own near miss.
    assert check(step, "Ry(90deg)").key == "wrong_axis"
    assert check(step, "Ry(45deg)").key == "not_yet"
    assert not check_lesson(load_lesson(tmp_path / "lesson.toml"))


def test_registering_a_lab(test3d_lab):
    from state import labs

    assert labs.lab_info("test3d").dim == 3
    assert "test3d" in labs.lab_ids()
    with pytest.raises(ValueError, match="already registered"):
        labs.register(labs.lab_info("test3d"))


def test_localized_text():
    text = LocalizedText(cs="ahoj", en="hello")
    assert text("cs") == "ahoj" and text("en") == "hello" and text.get("xx") == "hello"


def test_another_schema_version_is_not_checked_against_this_schema(tmp_path):
    path = tmp_path / "v2.toml"
    path.write_text('schema_version = 2\nsteps = "whatever v2 means"\nnew_key = 1\n', "utf-8")
    err = error_of(path)
    assert [e.key for e in err.problems] == ["schema_version"]


def test_missing_top_level_keys(tmp_path):
    path = tmp_path / "empty.toml"
    path.write_text("schema_version = 1\n", encoding="utf-8")
    err = error_of(path)
    assert [e.key for e in err.problems] == ["id", "order", "chapter", "title", "summary", "steps"]
    assert "missing required key `id` in the lesson (top level); add it" in str(err)


# ---- the target a lab may draw -------------------------------------------------------------


def test_the_target_of_a_goal(tmp_path):
    from state.workbench.lesson import Target

    step = exercise_step(tmp_path)
    target = step.kind.target(step)
    assert target == Target(
        vertices=((3.0, 1.0), (3.0, 3.0), (2.0, 1.0)), vertex_labels=("A′", "B′", "C′")
    )
    np.testing.assert_allclose(target.coordinates(), [(3, 1), (3, 3), (2, 1)])

    of_points = ROTATE_ABOUT_P.replace(
        "points = [[3, 1], [3, 3], [2, 1]]", 'points = [[2, 3]]\nof = "points"'
    ).replace('solution = "T(3, 2) R(90deg) T(-3, -2)"', 'solution = "T(-1, 1)"')
    step = exercise_step(tmp_path, of_points)
    assert step.kind.target(step) == Target(points=((2.0, 3.0),), point_labels=("P′",))

    matrix_only = ROTATE_ABOUT_P.replace(
        "points = [[3, 1], [3, 3], [2, 1]]", "matrix = [[0, -1, 5], [1, 0, -1], [0, 0, 1]]"
    )
    step = exercise_step(tmp_path, matrix_only)
    assert step.kind.target(step) is None, "a matrix has no place to draw"


def test_a_typed_answer_has_no_target(tmp_path):
    # The points of a "predict A′" answer are what the student is asked for: never drawn.
    body = """
[[steps]]
lab = "workbench2d"
text = { cs = "Kam se posunou vrcholy?", en = "Where do the vertices go?" }

[steps.exercise]
tolerance = 0.01
hints = [{ cs = "Přičtěte (1; 0).", en = "Add (1, 0)." }]

[steps.exercise.answer]
points = [[3, 2], [5, 2], [3, 3]]
"""
    step = exercise_step(tmp_path, body)
    assert step.exercise.typed
    assert step.kind.target(step) is None
    text_step = load_lesson(
        write(tmp_path, '[[steps]]\nlab = "workbench2d"\ntext = { cs = "Text", en = "Text" }\n')
    ).steps[0]
    assert text_step.kind.target(text_step) is None
