"""Every shipped lesson loads, and every exercise in it is solvable but not solved at the start.

Like pyqtgraph's test of its examples: a lesson that breaks is found here, not in class.
The worked examples are also recomputed with plain numpy, independently of the notation, so a
lesson cannot drift away from the lecture's results.
"""

from __future__ import annotations

import argparse
import math
import re
from pathlib import Path

import numpy as np
import pytest

from cli import check_lessons
from state.lessons import (
    LANGUAGES,
    SHIPPED_LESSONS_DIR,
    Lesson,
    check_lesson,
    check_step,
    load_lesson,
    load_lessons,
)
from state.lessons.answers import answer_text
from state.workbench import WorkbenchSettings

FILES = sorted(SHIPPED_LESSONS_DIR.glob("*.toml"))
BAD = Path(__file__).resolve().parents[1] / "data" / "bad_lessons"


def all_lessons() -> list[Lesson]:
    return [load_lesson(p) for p in FILES]


def workbench_step(step) -> bool:
    return step.lab.startswith("workbench")


def all_exercises():
    """The workbench's exercises solved by building a stack (typed answers:
    ``typed_exercises``; the gimbal's are tests/lessons/test_gimbal_lessons.py's, the
    quaternion lab's tests/lessons/test_quaternion_lessons.py's)."""
    return [
        pytest.param(lesson, step, id=f"{lesson.id}-{step.index}")
        for lesson in all_lessons()
        for step in lesson.exercises
        if workbench_step(step) and not step.exercise.typed
    ]


def predict_steps():
    """The "predict first" steps of the 2D workbench's lessons: the student types A′ …
    before building the stack."""
    return [
        pytest.param(lesson, step, id=f"{lesson.id}-{step.index}")
        for lesson in all_lessons()
        for step in lesson.exercises
        if step.lab == "workbench2d" and step.exercise.typed
    ]


def typed_exercises():
    return [
        pytest.param(lesson, step, id=f"{lesson.id}-{step.index}")
        for lesson in all_lessons()
        for step in lesson.exercises
        if step.lab.startswith("workbench") and step.exercise.typed
    ]


def texts(lesson: Lesson):
    yield "title", lesson.title
    yield "summary", lesson.summary
    for step in lesson.steps:
        yield f"step {step.index} text", step.text
        if step.title is not None:
            yield f"step {step.index} title", step.title
        if step.exercise is not None:
            for i, hint in enumerate(step.exercise.hints, 1):
                yield f"step {step.index} hint {i}", hint
            for fb in step.exercise.feedback:
                yield f"step {step.index} feedback {fb.when}", fb.text


@pytest.mark.parametrize("path", FILES, ids=[p.stem for p in FILES])
def test_every_shipped_lesson_loads_and_checks(path):
    lesson = load_lesson(path)
    assert lesson.path == path
    assert path.stem == lesson.id, "name the file after the lesson's id"
    assert check_lesson(lesson) == []


def test_the_course_outline():
    entries = load_lessons()
    assert all(isinstance(e, Lesson) for e in entries), [str(e) for e in entries]
    assert len(entries) >= 5
    assert sum(len(e.exercises) for e in entries) >= 12
    orders = [e.order for e in entries]
    assert orders == sorted(orders) and len(set(orders)) == len(orders)
    assert len({e.id for e in entries}) == len(entries)
    chapters = [e.chapter for e in entries]
    assert chapters == sorted(chapters) and set(chapters) == {1, 2, 3, 4}
    ids = [e.id for e in entries]
    # The lecture's order: introduction, linear/affine, homogeneous coordinates, the basic
    # transformations, composition, window-to-viewport, normals.
    assert ids.index("introduction") < ids.index("linear-and-affine")
    assert ids.index("homogeneous-coordinates") < ids.index("translation")
    assert ids.index("scale-mirror-shear") < ids.index("composing-transformations")
    assert ids.index("composing-transformations") < ids.index("window-to-viewport")
    assert ids.index("window-to-viewport") < ids.index("normals")
    # Chapter 3: the 4×4 matrices, the rotations about the axes, the shears, the rotation
    # about a general axis, the normals (at least 12 auto-checked exercises in the 3D
    # workbench); then, as the lecture goes on, Euler angles and gimbal lock.
    assert ids.index("normals") < ids.index("homogeneous-3d") < ids.index("rotation-3d")
    assert ids.index("rotation-3d") < ids.index("shear-3d") < ids.index("rotation-about-axis")
    assert ids.index("rotation-about-axis") < ids.index("normals-3d") < ids.index("euler-angles")
    assert ids.index("euler-angles") < ids.index("gimbal-lock")
    three = [s for e in entries for s in e.exercises if s.lab == "workbench3d"]
    assert len(three) >= 12


@pytest.mark.parametrize("lesson, step", all_exercises())
def test_solution_solves_and_the_start_does_not(lesson, step):
    solved = check_step(step, step.exercise.solution_stack)
    assert solved.solved, solved.message("en")
    start = check_step(step, step.state.stack)
    assert not start.solved
    for result in (solved, start):
        for lang in LANGUAGES:
            assert result.message(lang)


def _reorderable(param) -> bool:
    # The checker tries reorderings of at most MAX_PERMUTED_BLOCKS blocks (the seven factors
    # of a rotation about an axis are beyond it: 7! orders would slow the live check).
    from state.workbench.checking import MAX_PERMUTED_BLOCKS

    return 1 < len(param.values[1].exercise.solution_stack.blocks) <= MAX_PERMUTED_BLOCKS


@pytest.mark.parametrize("lesson, step", [p for p in all_exercises() if _reorderable(p)])
def test_reversing_the_solution_is_explained_as_an_order_mistake(lesson, step):
    blocks = step.exercise.solution_stack.blocks
    reversed_stack = "  ".join(b.to_text() for b in blocks)  # written order = reversed
    result = check_step(step, reversed_stack)
    if not result.solved:  # blocks that commute stay right
        assert result.key == "wrong_order", result.message("en")


@pytest.mark.parametrize("lesson, step", typed_exercises())
def test_typed_answers_are_accepted_and_a_blank_is_not(lesson, step):
    from state.lessons.answers import check_answer

    answer = step.exercise.answer
    if answer.kind == "points":
        text = " ".join("(" + ", ".join(repr(c) for c in p) + ")" for p in answer.values)
    else:
        text = " ".join(repr(c) for v in answer.values for c in v)
    assert check_answer(step.exercise, text).solved, text
    assert not check_answer(step.exercise, "0").solved
    assert step.exercise.hints, "every exercise has at least one hint"


@pytest.mark.parametrize("lesson, step", all_exercises())
def test_exercise_steps_can_be_worked_on(lesson, step):
    assert "stack" in step.state.panels
    assert step.exercise.hints, "every exercise has at least one hint"
    assert step.exercise.solution_stack.dim == step.dim


@pytest.mark.parametrize("path", FILES, ids=[p.stem for p in FILES])
def test_texts_in_both_languages_and_without_latex(path):
    lesson = load_lesson(path)
    for where, text in texts(lesson):
        cs, en = text("cs"), text("en")
        assert cs.strip() and en.strip(), where
        assert cs != en or len(cs) < 25, f"{where}: the Czech text is a copy of the English"
        for lang, t in (("cs", cs), ("en", en)):
            # Formulas are Unicode: Qt's Markdown does not render TeX.
            assert "$" not in t and "\\frac" not in t and "\\begin" not in t, (where, lang)
            assert t.count("```") % 2 == 0, f"{where} ({lang}): unclosed code block"
    for step in lesson.steps:
        # The same number of code blocks (matrices) in both languages.
        assert step.text("cs").count("```") == step.text("en").count("```"), step.index


@pytest.mark.parametrize("path", FILES, ids=[p.stem for p in FILES])
def test_every_step_state_fits_the_workbench(path):
    for step in load_lesson(path).steps:
        if not workbench_step(step):
            continue
        s = step.state
        WorkbenchSettings(
            angle_unit=s.angle_unit,
            convention=s.convention,
            reading=s.reading,
            show_intermediates=s.show_intermediates,
        ).validated()
        assert s.vertices and all(len(v) == step.dim for v in s.vertices)
        assert s.stack.dim == step.dim


# ---- the lecture's worked examples, recomputed --------------------------------------------


def lesson(id_: str) -> Lesson:
    return load_lesson(SHIPPED_LESSONS_DIR / f"{id_}.toml")


def apply(m, pts):
    pts = np.asarray(pts, dtype=float)
    h = np.hstack([pts, np.ones((len(pts), 1))]) @ np.asarray(m).T
    return h[:, :2] / h[:, 2:]


def find_exercise(les: Lesson, solution_like: str):
    for step in les.exercises:
        if step.exercise.solution.replace(" ", "") == solution_like.replace(" ", ""):
            return step
    raise AssertionError(f"{les.id} has no exercise with the solution {solution_like}")


def test_composing_lesson_has_the_rotation_about_p_example():
    les = lesson("composing-transformations")
    assert les.title("cs") == "Skládání transformací"
    assert les.title("en") == "Composing transformations"
    step = find_exercise(les, "T(3, 2) R(90deg) T(-3, -2)")
    assert step.state.shape == "triangle"
    assert step.state.vertices == ((2, 2), (4, 2), (2, 3))
    assert [p.at for p in step.state.points] == [(3, 2)]
    c, s = 0.0, 1.0  # cos and sin of pi/2
    t = np.array([[1, 0, 3], [0, 1, 2], [0, 0, 1]], dtype=float)
    r = np.array([[c, -s, 0], [s, c, 0], [0, 0, 1]])
    t_inv = np.array([[1, 0, -3], [0, 1, -2], [0, 0, 1]], dtype=float)
    expected = apply(t @ r @ t_inv, step.state.vertices)
    np.testing.assert_allclose(expected, [[3, 1], [3, 3], [2, 1]], atol=1e-12)
    np.testing.assert_allclose(step.exercise.goal.points, expected, atol=1e-12)
    assert len(step.exercise.hints) >= 2
    # The student who needs one hint is pointed at the first block to write.
    assert "T(-3, -2)" in step.exercise.hints[0]("cs")
    assert "T(-3, -2)" in step.exercise.hints[0]("en")
    assert "trojúhelník" in step.text("cs") and "triangle" in step.text("en")


def test_the_rotation_example_with_one_hint_scenario():
    """The done-when story: wrong first tries get specific help, the solution is marked."""
    step = find_exercise(lesson("composing-transformations"), "T(3, 2) R(90deg) T(-3, -2)")
    assert check_step(step, "R(90deg)").key == "wrong_centre"
    assert "P(3; 2)" in check_step(step, "R(90deg)").message("cs")
    assert "P(3, 2)" in check_step(step, "R(90deg)").message("en")
    assert check_step(step, "T(-3, -2) R(90deg) T(3, 2)").key == "wrong_order"
    assert check_step(step, "R(-90deg, 3, 2)").key == "wrong_direction"
    assert check_step(step, "T(3, 2) R(pi/2) T(-3, -2)").solved


def test_shear_example_matches_the_lecture():
    les = lesson("scale-mirror-shear")
    step = find_exercise(les, "Sh(1.5, 0)")
    assert step.state.shape == "triangle_shear"
    sh = np.array([[1, 1.5, 0], [0, 1, 0], [0, 0, 1]])
    expected = apply(sh, step.state.vertices)
    np.testing.assert_allclose(expected, [[0, 0], [2, 0], [3, 2]])
    np.testing.assert_allclose(step.exercise.goal.points, expected)
    assert "trojúhelník" in step.text("cs")


def test_shear_inverse_exercise_teaches_erratum_2():
    step = find_exercise(lesson("scale-mirror-shear"), "M(2, -2, 0, -1, 2, 0)")
    a, b = 1.0, 0.5
    sh = np.array([[1, a, 0], [b, 1, 0], [0, 0, 1]])
    correct = np.array([[1, -a, 0], [-b, 1, 0], [0, 0, 1 - a * b]]) / (1 - a * b)
    np.testing.assert_allclose(correct @ sh, np.eye(3), atol=1e-12)
    np.testing.assert_allclose(step.exercise.goal.matrix, correct, atol=1e-12)
    # The step quotes the slide's form; the slide's form is not accepted, and the step after
    # the exercise explains why, with this exercise's factor 1 − a·b = 0.5.
    les = lesson("scale-mirror-shear")
    assert all("−S_hx" in step.text(lang) for lang in LANGUAGES)
    slide = check_step(step, "M(1, -1, 0, -0.5, 1, 0)")
    assert not slide.solved
    after = les.step(step.index + 1)
    assert after.exercise is None
    assert "1 − a·b" in after.text("cs") and "0,5·I" in after.text("cs")
    assert "1 − a·b" in after.text("en") and "0.5·I" in after.text("en")


def test_window_to_viewport_teaches_erratum_1():
    les = lesson("window-to-viewport")
    step = find_exercise(les, "T(-1, -1) S(0.5, 1) T(-1, -1)")
    xw, yw, xv, yv = (1, 5), (1, 3), (-1, 1), (-1, 1)
    sx, sy = (xv[1] - xv[0]) / (xw[1] - xw[0]), (yv[1] - yv[0]) / (yw[1] - yw[0])
    correct = [(sx * (x - xw[0]) + xv[0], sy * (y - yw[0]) + yv[0]) for x, y in step.state.vertices]
    np.testing.assert_allclose(step.exercise.goal.points, correct)
    slide = check_step(step, "T(1, 1) S(0.5, 1) T(-1, -1)")  # the slide's + xV_max
    assert slide.key == "wrong_centre" and "xV_min" in slide.message("en")
    for lang in LANGUAGES:
        assert "+ xV_min" in les.step(1).text(lang)


def test_normals_example_matches_the_lecture():
    les = lesson("normals")
    m = np.diag([2.0, 1.0])
    v, n = np.array([1.0, 1.0]), np.array([-1.0, 1.0])
    v2, n2 = m @ v, np.linalg.inv(m).T @ n
    np.testing.assert_allclose(n2, [-0.5, 1])
    assert v2 @ n2 == 0 and v2 @ (m @ n) == -3
    step = find_exercise(les, "S(0.5, 1)")
    np.testing.assert_allclose(np.array(step.exercise.goal.matrix)[:2, :2], np.linalg.inv(m).T)
    shear = find_exercise(les, "Sh(0, -1)")
    mh = np.array([[1.0, 1.0], [0.0, 1.0]])
    np.testing.assert_allclose(np.array(shear.exercise.goal.matrix)[:2, :2], np.linalg.inv(mh).T)
    for lang in LANGUAGES:
        assert "−3" in les.step(2).text(lang)


def test_the_readme_example_is_a_valid_lesson(tmp_path):
    readme = (SHIPPED_LESSONS_DIR / "README.md").read_text(encoding="utf-8")
    (example,) = re.findall(r"```toml\n(.*?)```", readme, re.S)
    path = tmp_path / "composing-transformations.toml"
    path.write_text(example, encoding="utf-8")
    assert check_lesson(load_lesson(path)) == []


def test_the_readme_describes_every_key():
    from state.labs import labs
    from state.lessons import answers, loader

    readme = (SHIPPED_LESSONS_DIR / "README.md").read_text(encoding="utf-8")
    keys = (
        loader.TOP_KEYS
        + loader.STEP_KEYS
        + loader.EXERCISE_KEYS
        + answers.ANSWER_KEYS
        + answers.FEEDBACK_KEYS
    )
    for info in labs():
        kind = info.lesson_kind
        keys += kind.state_keys + kind.goal_keys + kind.feedback_keys + info.panels
        keys += (info.lab_id,)
    keys += ("Rp",)
    for key in dict.fromkeys(keys):
        assert f"`{key}`" in readme or f'`"{key}"`' in readme, key


# ---- check-lessons --------------------------------------------------------------------------


def test_check_lessons_on_the_shipped_lessons(capsys):
    assert check_lessons.main([]) == 0
    out = capsys.readouterr().out.strip().splitlines()
    entries = load_lessons()
    exercises = sum(len(e.exercises) for e in entries)
    assert out == [f"{len(entries)} lessons, {exercises} exercises: all good"]


def test_check_lessons_on_the_gallery(capsys):
    assert check_lessons.main([str(BAD)]) == 2
    lines = capsys.readouterr().out.strip().splitlines()
    files = sorted(BAD.glob("*.toml"))
    problems, summary = lines[:-1], lines[-1]
    # One line per bad file: all of them but duplicate_id_a.toml, which is valid.
    assert len(problems) == len(files) - 1
    assert summary == f"{len(problems)} problems in {len(problems)} of {len(files)} lesson files"
    by_file = {Path(line.split(":")[0]).name: line for line in problems}
    assert "duplicate_id_a.toml" not in by_file
    assert (
        ": step 1: exercise.solution: 'T(-3, -2) R(90deg) T(3, 2)' does not solve"
        in (by_file["unsolvable.toml"])
    )
    assert ": line 6, column 39: TOML syntax error" in by_file["broken_toml.toml"]
    assert ": step 1: exercise.hint: unknown key `hint`" in by_file["unknown_key.toml"]
    assert ": schema_version: unsupported schema_version 2" in by_file["wrong_schema_version.toml"]
    assert ': id: the id "duplicate-id" is already used by' in by_file["duplicate_id_b.toml"]


def test_check_lessons_single_files_and_missing_paths(capsys, tmp_path):
    good = SHIPPED_LESSONS_DIR / "composing-transformations.toml"
    assert check_lessons.main([str(good), str(good)]) == 0  # the same file twice is no clash
    assert capsys.readouterr().out.strip().endswith("exercises: all good")
    assert check_lessons.main([str(BAD / "unknown_key.toml")]) == 2
    assert check_lessons.main([str(tmp_path / "nope.toml")]) == 2
    assert "nope.toml: no such file or folder" in capsys.readouterr().out
    assert check_lessons.main([str(tmp_path)]) == 2
    assert "no lesson files (*.toml) in this folder" in capsys.readouterr().out


def test_check_lessons_plugs_into_the_app_parser(capsys):
    parser = argparse.ArgumentParser(prog="app.py")
    sub = parser.add_subparsers(dest="command")
    check_lessons.add_parser(sub)
    args = parser.parse_args(["check-lessons", str(BAD / "wrong_type.toml")])
    assert args.func is check_lessons.run
    assert check_lessons.run(args) == 2
    out = capsys.readouterr().out
    assert "wrong_type.toml: step 1: exercise.goal.max_blocks: must be an integer" in out


# ---- exercises that cannot be passed by copying ---------------------------------------------

# A run of blocks in the stack notation inside a text: "T(3, 2) R(90deg) T(-3, -2)".
_BLOCK = r"(?:Ref|ShX|ShY|ShZ|Sh|Rx|Ry|Rz|T|R|S|M|Q|E)\([^()]*\)(?:\^-1|⁻¹)?"
_STACK_RE = re.compile(rf"(?<![\w′]){_BLOCK}(?:[ ·]*{_BLOCK})*")


def stacks_in(text: str, dim: int = 2):
    """The stacks written in ``text`` that parse (symbolic ones such as T(dx, dy) do not)."""
    from state.notation import NotationError, parse_stack

    for m in _STACK_RE.finditer(text.replace("−", "-")):
        try:
            stack = parse_stack(m.group(0), dim)
        except NotationError:
            continue
        if stack.blocks:
            yield m.group(0), stack


def _solves(step, stack) -> bool:
    if stack.dim != step.dim:
        return False
    return check_step(step, stack).solved


def _both(text):
    return [(lang, text(lang)) for lang in LANGUAGES]


# Exercises whose task names the moves on purpose: the exercise is their order, or how to
# compose the lecture's worked example from the given centre and angle.
GIVEN_ANGLES = {
    ("composing-transformations", "R(90deg) T(1, 1)"): "the exercise is the order",
    ("composing-transformations", "T(3, 2) R(90deg) T(-3, -2)"): "the lecture's example",
    ("composing-transformations", "R(pi/2, 3, 2)"): "the same example in one block",
    ("composing-transformations", "T(3, 1) R(90deg)"): "the exercise is the order",
}


@pytest.mark.parametrize("lesson, step", all_exercises())
def test_the_task_does_not_state_the_answer(lesson, step):
    for block in step.exercise.solution_stack.blocks:
        for lang, text in _both(step.text):
            flat = text.replace("−", "-")
            assert block.label.replace("−", "-") not in flat, (lang, block.label)
            assert block.to_text() not in flat, (lang, block.to_text())
        if block.kind == "R" and (lesson.id, step.exercise.solution) not in GIVEN_ANGLES:
            degrees = f"{np.degrees(abs(block.params[0])):g}°"
            for lang, text in _both(step.text):
                assert degrees not in text, (lang, degrees)
            for lang, title in _both(step.title):
                assert degrees not in title, (lang, degrees)


def test_the_translation_exercise_gives_targets_not_the_shift():
    step = find_exercise(lesson("introduction"), "T(3, 1)")
    assert "3 jednotky" not in step.text("cs") and "o 1 nahoru" not in step.text("cs")
    assert "3 units" not in step.text("en") and "1 unit up" not in step.text("en")


@pytest.mark.parametrize("lesson, step", all_exercises())
def test_no_step_before_an_exercise_shows_its_solution(lesson, step):
    for earlier in lesson.steps[: step.index - 1]:
        wb = workbench_step(earlier)
        if wb and earlier.exercise is None and earlier.state.stack.blocks:
            assert not _solves(step, earlier.state.stack), (earlier.index, earlier.state.stack_text)
        parts = [earlier.text] + (
            list(earlier.exercise.hints) + [fb.text for fb in earlier.exercise.feedback]
            if earlier.exercise
            else []
        )
        for part in parts:
            for lang, text in _both(part):
                for written, stack in stacks_in(text, step.dim):
                    assert not _solves(step, stack), (earlier.index, lang, written)


@pytest.mark.parametrize("lesson, step", all_exercises())
def test_hints_are_graded_and_follow_the_goal(lesson, step):
    hints = step.exercise.hints
    kinds = step.exercise.goal.kinds
    for i, hint in enumerate(hints, 1):
        for lang, text in _both(hint):
            for written, stack in stacks_in(text, step.dim):
                if kinds is not None:
                    bad = [b.label for b in stack.blocks if b.goal_kind not in kinds]
                    assert not bad, (i, lang, written, "a hint offers a forbidden kind")
                if i == 1 and len(hints) > 1:
                    assert not _solves(step, stack), (lang, "the first hint gives the answer")


def test_the_linear_part_and_translation_hints_keep_the_tasks_order():
    # The task: a linear transformation *followed by* a translation. A hint that offers the
    # translation first contradicts it (it meets the goal, which cannot see the order).
    step = find_exercise(lesson("linear-and-affine"), "T(1, -1) S(2, 2)")
    assert "[ 2  0   1 ]" not in step.text("cs") and "[ 2  0   1 ]" not in step.text("en")
    for hint in step.exercise.hints:
        for lang, text in _both(hint):
            for written, stack in stacks_in(text):
                kinds = [b.kind for b in stack.blocks]  # in the order they are applied
                if "S" in kinds and "T" in kinds:
                    assert kinds.index("S") < kinds.index("T"), (lang, written)


# Where typing the question and reading Analysis gives the answer: the step's solution, the
# stack a student would type (the matrix the task is about), and what Analysis would show.
REVEALING = [
    ("introduction", "T(-2, -1)", "T(2, 1)", "inverse"),
    ("translation", "T(-3, -2)", "T(3, 2)", "inverse"),
    ("rotation", "R(-30deg)", "M(sqrt(3)/2, 0.5, 0, -0.5, sqrt(3)/2, 0)", "decomposition"),
    ("scale-mirror-shear", "M(2, -2, 0, -1, 2, 0)", "Sh(1, 0.5)", "inverse"),
    ("normals", "S(0.5, 1)", "S(2, 1)", "inverse"),
    ("normals", "Sh(0, -1)", "Sh(1, 0)", "inverse transposed"),
]


@pytest.mark.parametrize("id_, solution, typed, shows", REVEALING, ids=[r[1] for r in REVEALING])
def test_analysis_is_hidden_where_it_would_give_the_answer(id_, solution, typed, shows):
    from state.notation import parse_stack
    from transforms.analysis import analyze

    step = find_exercise(lesson(id_), solution)
    a = analyze(parse_stack(typed, 2).matrix)
    goal = np.array(step.exercise.goal.matrix) if step.exercise.goal.matrix else None
    answer = step.exercise.solution_stack.matrix
    if shows == "inverse":
        np.testing.assert_allclose(a.inverse, answer, atol=1e-9)
    elif shows == "inverse transposed":
        np.testing.assert_allclose(a.inverse[:2, :2].T, goal[:2, :2], atol=1e-9)
    else:
        assert np.isclose(a.decomposition.angle, step.exercise.solution_stack.blocks[0].params[0])
    assert "analysis" not in step.state.panels, "Analysis would show the answer"


def meets_goal(step, matrix) -> bool:
    """Does ``matrix`` meet the geometric goal of ``step`` (whatever blocks would make it)?"""
    from state.workbench.checking import _Context

    ctx = _Context(step.exercise, step.state.vertex_array(), step.state.point_array())
    return ctx.met(np.asarray(matrix, dtype=float))


@pytest.mark.parametrize("lesson, step", all_exercises())
def test_analysis_of_the_initial_stack_does_not_solve_the_exercise(lesson, step):
    # Analysis is on by default and shows the inverse of the stack from the first moment.
    from transforms.analysis import analyze

    if "analysis" in step.state.panels and step.state.stack.blocks:
        inverse = analyze(step.state.stack.matrix).inverse
        assert inverse is None or not meets_goal(step, inverse)


def test_the_matrix_panel_and_inverted_blocks_in_the_shear_inverse():
    # The matrix panel draws every block, forbidden kinds and inverted ones included: typing
    # Sh(1, 0.5)^-1 prints the matrix the student is asked to write as M. So the panel is
    # hidden, and the inverted M block, which is the same matrix, does not count.
    from state.notation import parse_stack

    step = find_exercise(lesson("scale-mirror-shear"), "M(2, -2, 0, -1, 2, 0)")
    shown = parse_stack("Sh(1, 0.5)^-1", 2).matrix
    np.testing.assert_allclose(shown, step.exercise.goal.matrix, atol=1e-12)
    assert "analysis" not in step.state.panels
    result = check_step(step, "M(1, 1, 0, 0.5, 1, 0)^-1")
    assert not result.solved and result.key == "inverted_block"
    assert "matrix" not in step.state.panels


@pytest.mark.parametrize(
    "lesson_id, solution, inverted",
    [
        ("translation", "T(-3, -2)", "T(3, 2)^-1"),
        ("normals", "S(0.5, 1)", "S(2, 1)^-1"),
        ("normals", "Sh(0, -1)", "Sh(0, 1)^-1"),
    ],
)
def test_inverse_exercises_cannot_be_passed_with_the_invert_button(lesson_id, solution, inverted):
    step = find_exercise(lesson(lesson_id), solution)
    assert check_step(step, solution).solved
    result = check_step(step, inverted)
    assert not result.solved and result.key == "inverted_block"


# ---- feedback that is true where it is shown -------------------------------------------------

# A custom text replaces the checker's message for every stack of its situation, so it may
# not guess at the cause ("did you forget…", "you wrote … from the slide").
_GUESSES = ("did you", "forget", "forgot", "nezapomněl", "napsali jste", "použili jste")


@pytest.mark.parametrize("lesson, step", all_exercises())
def test_custom_feedback_does_not_guess_or_give_the_answer(lesson, step):
    goal_points = step.exercise.goal.points or ()
    for fb in step.exercise.feedback:
        for lang, text in _both(fb.text):
            if fb.when != "solved":
                assert not any(g in text.lower() for g in _GUESSES), (fb.when, lang, text)
                for written, stack in stacks_in(text, step.dim):
                    assert not _solves(step, stack), (fb.when, lang, written)
                task = step.text(lang)
                for x, y in goal_points:
                    sep = "; " if lang == "cs" else ", "
                    target = f"({_fmt(x, lang)}{sep}{_fmt(y, lang)})"
                    if target not in task:
                        assert target not in text, (fb.when, lang, "a target not in the task")


def _fmt(x, lang):
    text = f"{x:g}".replace("-", "−")
    return text.replace(".", ",") if lang == "cs" else text


def test_a_wrong_translation_is_not_blamed_on_the_weight():
    step = find_exercise(lesson("homogeneous-coordinates"), "T(2, 1)")
    for typed in ("T(1, 0)", "T(5, 3)"):
        result = check_step(step, typed)
        assert result.key == "wrong_position"
        assert "vah" not in result.message("cs") and "weight" not in result.message("en")


def test_a_wrong_viewport_shift_is_not_blamed_on_the_slide():
    step = find_exercise(lesson("window-to-viewport"), "T(-1, -1) S(0.5, 1) T(-1, -1)")
    result = check_step(step, "S(0.5, 1) T(-1, -1)")  # forgot the last move, not the slide
    assert result.key == "wrong_centre"
    assert "snímk" not in result.message("cs") and "slide" not in result.message("en")


# ---- find the mistake on the slide --------------------------------------------------------


def _mistake_steps(les: Lesson):
    return [
        s
        for s in les.steps
        if s.title is not None
        and s.title("cs").startswith("Najděte chybu na snímku")
        and s.title("en").startswith("Find the mistake on the slide")
    ]


@pytest.mark.parametrize(
    "id_, quoted, wrong",
    [
        ("window-to-viewport", "+ xV_max", "T(3, 4) S(0.5, 1.5) T(2, 1)"),
        ("scale-mirror-shear", "čtverec ABC", "Sh(1, 5)"),
        ("scale-mirror-shear", "−S_hx", "M(1, -1, 0, -0.5, 1, 0)"),
        ("composing-transformations", "tento čtverec", "R(90deg)"),
        # Erratum 3: the slide's Ry is Ry(−α); the slide's matrix at 90° is not accepted.
        ("rotation-3d", "[ cos α  0  −sin α  0 ]", "M(0, 0, -1, 0, 0, 1, 0, 0, 1, 0, 0, 0)"),
    ],
)
def test_each_erratum_has_a_find_the_mistake_step(id_, quoted, wrong):
    les = lesson(id_)
    (step,) = [s for s in _mistake_steps(les) if quoted in s.text("cs")]
    assert quoted in step.text("en"), "the slide is quoted as it is, in both languages"
    assert step.exercise is not None, "the correct form is built and checked"
    assert not check_step(step, wrong).solved, "the slide's reading is not accepted"
    explained = step.index < len(les.steps) and les.step(step.index + 1).exercise is None
    assert explained, "the step after it explains why"
    for _lang, text in _both(step.text):
        assert "README" not in text and "shared" not in text


def test_lessons_cite_the_lecture_not_files():
    for path in FILES:
        for where, text in texts(load_lesson(path)):
            for lang, t in _both(text):
                assert "README" not in t and "shared/" not in t, (path.stem, where, lang)
                assert "slajd" not in t.lower(), (path.stem, where, lang)
    readme = (SHIPPED_LESSONS_DIR / "README.md").read_text(encoding="utf-8")
    assert "../" not in readme and "shared/" not in readme


# ---- "with T and R(α) only" -----------------------------------------------------------------

# These steps mean rotation about the origin: rotation about a point is the goal kind "Rp",
# so the single block R(a, px, py), the same map, must fail here.
T_AND_R_ONLY = ["R(90deg) T(1, 1)", "T(3, 2) R(90deg) T(-3, -2)", "T(3, 1) R(90deg)"]


@pytest.mark.parametrize("solution", T_AND_R_ONLY)
def test_steps_with_t_and_r_only_say_so(solution):
    from state.notation import goal_kinds, parse_stack

    step = find_exercise(lesson("composing-transformations"), solution)
    assert step.exercise.goal.kinds == ("T", "R")
    assert re.search(r"blok(?:y|ů) T a R\(α\)", step.text("cs")), step.text("cs")
    assert "the blocks T and R(α)" in step.text("en") or "T and R(α) only" in step.text("en")
    assert "Rp" in goal_kinds(2)
    m = step.exercise.solution_stack.matrix
    centre = np.linalg.solve(np.eye(2) - m[:2, :2], m[:2, 2])
    angle = math.degrees(math.atan2(m[1, 0], m[0, 0]))
    one_block = f"R({angle}deg, {centre[0]}, {centre[1]})"
    assert meets_goal(step, parse_stack(one_block, 2).matrix)  # the same map, one block
    result = check_step(step, one_block)
    assert not result.solved and result.key == "forbidden_kind"


# ---- Czech and English wording ---------------------------------------------------------------

_OLD_CZECH = (
    "zaškrtávátk",
    "veze s ",
    "splácn",
    "slajd",
    "Matice provedená první",
    "provedená první",
    "dvakrát zvětš",
    "Zvětšete trojúhelník dvakrát",
    "inverzní transpozic",
    "jsou uspořádaná trojice",
    "Rotace",
    "Vlastní matice",
)


@pytest.mark.parametrize("path", FILES, ids=[p.stem for p in FILES])
def test_czech_wording(path):
    for where, text in texts(load_lesson(path)):
        # Slides are cited by their own titles, in italics (*Rotace ve 3D, pokr.*), and
        # quoted as they are (> …): the rule is for the lessons' own words.
        own = re.sub(r"(?<![*\w])\*[^*\n]+\*(?![*\w])", "", text("cs"))
        own = re.sub(r"^>.*$", "", own, flags=re.M)
        for old in _OLD_CZECH:
            assert old not in own, (where, old)


_ITEM = (
    r"\s*[-−+]?\s*(?:\d+(?:[.,]\d+)?[a-z]?|[A-Za-zα-ω√][A-Za-z₀-₉′'/]?(?:_\w+|[A-Z](?:_\w+)?)?)"
    r"(?:\s*[-−+·/*]\s*(?:\d+(?:[.,]\d+)?|[A-Za-z√]\w{0,5}))*\s*"
)
_GROUP = re.compile(rf"([(\[])({_ITEM}(?:[,;]{_ITEM}){{1,3}})[)\]]")
_NOT_COORDINATES = re.compile(
    r"(?:\b(?:Ref|ShX|ShY|ShZ|Sh|Rx|Ry|Rz|T|R|S|M|E|Q|V|f|sin|cos|tan|sqrt)(?:\^-1|⁻¹)?|\[)$"
)


def coordinate_groups(text: str):
    """The coordinate tuples of a text: (…) and […] groups of numbers and symbols, leaving out
    the stack notation, matrices written as [[…]], code blocks, and quotes of the slides."""
    text = re.sub(r"```.*?```", "", text, flags=re.S)
    text = re.sub(r"^>.*$", "", text, flags=re.M)
    text = re.sub(r"„[^“]*“|\"[^\"]*\"", "", text)
    text = re.sub(r"\[\[.*?\]\]", "", text)
    for m in _GROUP.finditer(text):
        if not _NOT_COORDINATES.search(text[: m.start()]):
            yield m.group(0)


@pytest.mark.parametrize("path", FILES, ids=[p.stem for p in FILES])
def test_coordinates_are_written_one_way_per_language(path):
    found = {"cs": 0, "en": 0}
    for where, text in texts(load_lesson(path)):
        for group in coordinate_groups(text("cs")):
            found["cs"] += 1
            assert ", " not in group, (where, group, "Czech separates coordinates with '; '")
        for group in coordinate_groups(text("en")):
            found["en"] += 1
            assert ";" not in group, (where, group, "English separates coordinates with ', '")
            assert not re.search(r"\d,\d", group), (where, group, "English has a decimal point")
    assert found["cs"] == 0 or found["en"] > 0


def test_the_coordinate_scanner():
    assert list(coordinate_groups("A′(3; 1) a T(3, 1), v = (1,5; 2)")) == ["(3; 1)", "(1,5; 2)"]
    assert list(coordinate_groups("[[1, −1], [−1/2, 1]] i [6; 4; 2]")) == ["[6; 4; 2]"]
    assert list(coordinate_groups("(koule, židle …) a (1, 5)")) == ["(1, 5)"]
    assert list(coordinate_groups("„A=(0, 0)“")) == []


@pytest.mark.parametrize("lesson, step", all_exercises())
def test_no_palette_block_as_it_comes_solves_an_exercise(lesson, step):
    # One drag from the palette must not be the answer: its defaults are neutral examples.
    from widgets.stack.qt_palette import palette_entries

    dim = step.dim or 2
    if step.exercise.typed:
        return
    for entry in palette_entries(dim):
        assert not check_step(step, entry.text).solved, (lesson.id, step.index, entry.text)


# ---- predict first: typed answers that cannot be copied --------------------------------------


def _images(step, stack) -> np.ndarray:
    """Every position the canvas of ``step`` shows after ``stack``: vertices, points, and
    vectors (w = 0), as rows."""
    m = np.asarray(stack.matrix, dtype=float)
    s = step.state
    rows = [apply(m, s.vertex_array())]
    if s.points:
        rows.append(apply(m, s.point_array()))
    if s.vectors:
        rows.append(np.array([m[:2, :2] @ np.array(v.dir[:2]) for v in s.vectors]))
    return np.vstack(rows)


def _shows_all(images: np.ndarray, answer) -> bool:
    return all(np.min(np.hypot(*(images - np.asarray(p)).T)) < 1e-6 for p in answer.values)


def _written(point, lang) -> list[str]:
    """How a text would write ``point``: exactly, and rounded to 1 to 3 decimals."""
    sep = "; " if lang == "cs" else ", "
    forms = set()
    for digits in (None, 1, 2, 3):
        xy = [x if digits is None else round(x, digits) for x in point]
        forms.add("(" + sep.join(_fmt(x + 0.0, lang) for x in xy) + ")")
    return sorted(forms)


def test_every_lesson_has_a_predict_first_step():
    for lesson in all_lessons():
        if not all(s.lab == "workbench2d" for s in lesson.steps):
            continue  # the 3D labs' lessons predict in their own way
        steps = [s for s in lesson.exercises if s.exercise.typed]
        assert steps, f"{lesson.id} has no predict-first step"
        for step in steps:
            assert step.title("cs").startswith("Předpověď: "), step.index
            assert step.title("en").startswith("Predict: "), step.index
            assert step.exercise.answer.kind == "points"


@pytest.mark.parametrize("lesson, step", predict_steps())
def test_the_next_step_builds_what_was_predicted(lesson, step):
    answer = step.exercise.answer
    # Predicted before it is built: the step itself offers no stack to build it with.
    assert "stack" not in step.state.panels and "palette" not in step.state.panels
    assert not step.state.stack.blocks
    assert step.kind.target(step) is None, "a prediction's answer is never drawn"
    after = lesson.step(step.index + 1)
    assert after.exercise is not None and not after.exercise.typed, "then the student builds it"
    assert _shows_all(_images(after, after.exercise.solution_stack), answer)
    # ... and sees it: the built step draws the target, or (a normal, a vector) draws the
    # vector the prediction was about.
    vectors = {v.dir for v in after.state.vectors}
    assert after.kind.target(after) is not None or vectors


@pytest.mark.parametrize("lesson, step", predict_steps())
def test_a_prediction_is_checked_tolerantly(lesson, step):
    answer = step.exercise.answer
    assert 1e-3 <= step.exercise.tolerance <= 0.05
    for lang in LANGUAGES:
        assert check_step(step, answer_text(answer, lang)).solved, lang
    # Typed with two decimals, in English and in Czech, with the real minus sign too.
    en = " ".join("(" + ", ".join(f"{x:.2f}" for x in p) + ")" for p in answer.values)
    cs = " ".join(
        "(" + "; ".join(f"{x:.2f}".replace(".", ",") for x in p) + ")" for p in answer.values
    )
    flat = ", ".join(f"{x:.2f}" for p in answer.values for x in p)
    for typed in (en, cs, cs.replace("-", "−"), flat):
        result = check_step(step, typed)
        assert result.solved, (typed, result.message("en"))
    # Copying the canvas (the original positions) does not pass, and a miss names the
    # entries that are off, never their values.
    s = step.state
    start = list(s.vertex_array())
    if s.points:
        start += list(s.point_array())
    if s.vectors:
        start += [np.array(v.dir, dtype=float) for v in s.vectors]
    copied = " ".join(f"({x:g}, {y:g})" for x, y in start[: len(answer.values)])
    result = check_step(step, copied)
    assert not result.solved
    for lang in LANGUAGES:
        for p in answer.values:
            for written in _written(p, lang):
                assert written not in result.message(lang)


@pytest.mark.parametrize("lesson, step", predict_steps())
def test_a_prediction_is_not_given_away(lesson, step):
    answer = step.exercise.answer

    def gives_away(text: str, lang: str) -> bool:
        # A given may equal one entry (O(2; 1) is where B′ lands; a vector stays itself under
        # a translation), so a text gives the answer away when it names an entry with its
        # label, or writes all of them.
        named = any(
            label + w in text
            for label, p in zip(answer.labels, answer.values)
            for w in _written(p, lang)
        )
        return named or all(any(w in text for w in _written(p, lang)) for p in answer.values)

    hints = step.exercise.hints
    own = [step.text, step.title] + ([hints[0]] if len(hints) > 1 else [])
    own += [fb.text for fb in step.exercise.feedback if fb.when != "solved"]
    for part in own:
        for lang, text in _both(part):
            assert not gives_away(text, lang), (lang, text)
    for earlier in lesson.steps[: step.index - 1]:
        parts = [earlier.text]
        if earlier.exercise is not None:
            parts += list(earlier.exercise.hints) + [fb.text for fb in earlier.exercise.feedback]
        for part in parts:
            for lang, text in _both(part):
                assert not gives_away(text, lang), (earlier.index, lang)
        # Nor on an earlier canvas: its start, or the stack its exercise has the student build.
        shown = [earlier.state.stack]
        if earlier.exercise is not None and not earlier.exercise.typed:
            shown.append(earlier.exercise.solution_stack)
        for stack in shown:
            assert not _shows_all(_images(earlier, stack), answer), earlier.index
    assert not _shows_all(_images(step, step.state.stack), answer)
