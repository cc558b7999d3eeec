"""Every shipped lesson loads, and every exercise in it is solvable but not solved at the start.

Like pyqtgraph's test of its examples: a lesson that breaks is found here, not in class.
The worked examples are also recomputed with plain numpy, independently of the notation, so a
lesson cannot drift away from the lecture's results.
"""

from __future__ import annotations

import argparse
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
from state.workbench import WorkbenchSettings

FILES = sorted(SHIPPED_LESSONS_DIR.glob("*.toml"))
BAD = Path(__file__).resolve().parents[1] / "data" / "bad_lessons"


def all_lessons() -> list[Lesson]:
    return [load_lesson(p) for p in FILES]


def all_exercises():
    return [
        pytest.param(lesson, step, id=f"{lesson.id}-{step.index}")
        for lesson in all_lessons()
        for step in lesson.exercises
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
    assert chapters == sorted(chapters) and set(chapters) == {1, 2}
    ids = [e.id for e in entries]
    # The lecture's order: introduction, linear/affine, homogeneous coordinates, the basic
    # transformations, composition, window-to-viewport, normals.
    assert ids.index("introduction") < ids.index("linear-and-affine")
    assert ids.index("homogeneous-coordinates") < ids.index("translation")
    assert ids.index("scale-mirror-shear") < ids.index("composing-transformations")
    assert ids.index("composing-transformations") < ids.index("window-to-viewport")
    assert ids.index("window-to-viewport") < ids.index("normals")


@pytest.mark.parametrize("lesson, step", all_exercises())
def test_solution_solves_and_the_start_does_not(lesson, step):
    solved = check_step(step, step.exercise.solution_stack)
    assert solved.solved, solved.message("en")
    start = check_step(step, step.state.stack)
    assert not start.solved
    for result in (solved, start):
        for lang in LANGUAGES:
            assert result.message(lang)


@pytest.mark.parametrize(
    "lesson, step",
    [p for p in all_exercises() if len(p.values[1].exercise.solution_stack.blocks) > 1],
)
def test_reversing_the_solution_is_explained_as_an_order_mistake(lesson, step):
    blocks = step.exercise.solution_stack.blocks
    reversed_stack = "  ".join(b.to_text() for b in blocks)  # written order = reversed
    result = check_step(step, reversed_stack)
    if not result.solved:  # blocks that commute stay right
        assert result.key == "wrong_order", result.message("en")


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
    assert "P = (3, 2)" in check_step(step, "R(90deg)").message("cs")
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
    # The slide's form is not the inverse here, and the lesson says so when a student tries it.
    slide = check_step(step, "M(1, -1, 0, -0.5, 1, 0)")
    assert not slide.solved and "0.5·I" in slide.message("en") and "0,5·I" in slide.message("cs")
    text = {
        lang: lesson("scale-mirror-shear").step(step.index - 1).text(lang) for lang in LANGUAGES
    }
    assert all("1 − a·b" in t for t in text.values())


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
        assert "xV_min" in les.step(1).text(lang) and "xV_max" in les.step(1).text(lang)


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
