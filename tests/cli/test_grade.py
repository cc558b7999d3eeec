"""``app.py grade``: a teacher checks students' saved files and typed work.

The files are real ``.tlab`` files, saved from a workbench document that a lesson step set up,
as the app saves them; the verdicts are compared with ``check_step`` (what the player runs) and,
once, with the player itself.
"""

from __future__ import annotations

import csv
import io
import json
import shutil
from pathlib import Path

import pytest

import app
from cli import grade
from state import files, labs
from state.lessons import Lesson, check_step, load_lesson, load_lessons
from state.lessons.kinds import LessonKind
from state.undo import UndoStack

DATA = Path(__file__).resolve().parents[1] / "data"
SHIPPED = [e for e in load_lessons() if isinstance(e, Lesson)]
EXERCISES = [
    (lesson, step)
    for lesson in SHIPPED
    for step in lesson.exercises
    if not step.exercise.typed  # typed answers are graded with --answer, not files
]
COMPOSING = "composing-transformations"
ABOUT_P = "T(3, 2) R(90deg) T(-3, -2)"


def _lesson(lesson_id):
    return next(lesson for lesson in SHIPPED if lesson.id == lesson_id)


def save_work(path: Path, step, stack_text: str, *, vertices=None) -> Path:
    """What a student saves: the step's state put into a fresh document, then their stack
    (and, with ``vertices``, a shape they edited)."""
    kind = step.kind
    document = kind.new_document()
    kind.apply_state(document, step.state)
    kind.apply_work(document, kind.work_from_text(stack_text, step), "Edit stack")
    if vertices is not None:
        document.set_vertices(vertices)
    files.save_document(path, step.lab, document)
    return path


def run(capsys, *argv):
    try:
        code = app.main(["grade", *map(str, argv)])
    except SystemExit as exc:  # argparse's own errors end the process, as on a terminal
        code = exc.code
    out, err = capsys.readouterr()
    return code, out, err


def run_json(capsys, *argv):
    code, out, err = run(capsys, *argv, "--format", "json")
    assert not err
    return code, json.loads(out)


# ---- every shipped exercise -----------------------------------------------------------------


@pytest.mark.parametrize(
    ("lesson", "step"), EXERCISES, ids=[f"{lesson.id}-{s.index}" for lesson, s in EXERCISES]
)
def test_every_shipped_solution_passes_and_the_start_fails(capsys, tmp_path, lesson, step):
    solved = save_work(tmp_path / "solved.tlab", step, step.exercise.solution)
    kind = step.kind
    start = save_work(
        tmp_path / "start.tlab", step, kind.work_to_text(kind.initial_work(step.state))
    )
    code, rows = run_json(capsys, lesson.id, "--step", step.index, solved, start)
    assert code == grade.EXIT_FAILED
    assert [r["passed"] for r in rows] == [True, False]
    assert rows[0]["key"] == "solved"
    # The same verdict as the player's check of the same work.
    expected = check_step(step, step.kind.initial_work(step.state))
    assert rows[1]["key"] == expected.key
    assert rows[1]["feedback"] == expected.message("en")
    code, rows = run_json(capsys, lesson.id, "--step", step.index, solved)
    assert code == grade.EXIT_OK


@pytest.mark.parametrize(
    ("lesson_id", "number", "stack", "key", "start"),
    [
        (COMPOSING, 4, "T(-3, -2) R(90deg) T(3, 2)", "wrong_order", "Right blocks, wrong order"),
        (COMPOSING, 3, "T(1, 1) R(90deg)", "wrong_order", "Right blocks, wrong order"),
        (COMPOSING, 4, "T(3, 2) R(-90deg) T(-3, -2)", "wrong_direction", "Rotation in the wrong"),
        (COMPOSING, 4, "R(90deg)", "wrong_centre", "Right rotation, wrong centre"),
        (COMPOSING, 8, "R(-90deg) T(-3, -1)", "inverse", "You built the inverse"),
        ("translation", 2, "T(2, -1)", "inverse", "You built the inverse"),
        ("rotation", 2, "R(-90deg)", "wrong_direction", "Rotation in the wrong direction"),
    ],
)
def test_near_misses_get_the_players_feedback(
    capsys, tmp_path, lesson_id, number, stack, key, start
):
    step = _lesson(lesson_id).step(number)
    path = save_work(tmp_path / "bob.tlab", step, stack)
    code, out, err = run(capsys, lesson_id, "--step", number, path)
    assert code == grade.EXIT_FAILED and not err
    expected = check_step(step, step.kind.work_from_text(stack, step))
    assert expected.key == key
    line, summary = out.splitlines()
    assert line.startswith(f"FAIL  {path}: ")
    assert line.endswith(expected.message("en")) and start in line
    assert summary == "0 of 1 passed"
    # Typed as --answer, the same stack gets the same verdict.
    code, rows = run_json(capsys, lesson_id, "--step", number, "--answer", stack)
    assert code == grade.EXIT_FAILED
    assert rows[0]["key"] == key and rows[0]["answer"] == stack and rows[0]["file"] is None


def test_text_lines_are_aligned_and_summed_up(capsys, tmp_path):
    step = _lesson(COMPOSING).step(4)
    alice = save_work(tmp_path / "alice.tlab", step, ABOUT_P)
    bob = save_work(tmp_path / "bob.tlab", step, "T(-3, -2) R(90deg) T(3, 2)")
    carol = save_work(tmp_path / "carol-long-name.tlab", step, "R(90deg)")
    dave = save_work(tmp_path / "dave.tlab", step, "R(pi/2, 3, 2)")
    code, out, err = run(capsys, COMPOSING, "--step", "4", alice, bob, carol, dave)
    assert code == grade.EXIT_FAILED and not err
    lines = out.splitlines()
    assert lines[0] == f"PASS  {alice}"
    assert lines[1].startswith(f"FAIL  {bob}: ")
    assert lines[2].startswith(f"FAIL  {carol}: ")
    # The feedback starts in one column, whatever the length of the names.
    assert lines[1].index("Right blocks") == lines[2].index("Right rotation")
    # R about a point is not among the allowed kinds of this exercise.
    assert lines[3].startswith(f"FAIL  {dave}: ")
    assert lines[4] == "1 of 4 passed"


def test_the_feedback_is_the_one_the_player_shows(qtbot, tmp_path, capsys):
    from widgets.lessons.player import install_lesson_player

    window = app.build_main_window([])
    qtbot.addWidget(window)
    player = install_lesson_player(window, restore=False, show=True, progress_dir=tmp_path / "p")
    player.open_step(COMPOSING, 4)
    lab = window.current_lab
    lab.document.set_stack_text("T(-3, -2) R(90deg) T(3, 2)")
    assert player.result.key == "wrong_order"
    path = tmp_path / "bob.tlab"
    assert window.save_to(path)
    code, rows = run_json(capsys, COMPOSING, "--step", "4", path, "--lang", "cs")
    assert code == grade.EXIT_FAILED
    assert rows[0]["key"] == player.result.key
    assert rows[0]["feedback"] == player.result.message("cs")
    lab.undo_stack.set_clean()


# ---- formats and languages ------------------------------------------------------------------


def test_csv_parses_back(capsys, tmp_path):
    step = _lesson(COMPOSING).step(4)
    # A comma, quotes and non-ASCII in a name: the CSV must still parse back.
    alice = save_work(tmp_path / 'Alice, "Ali" Nováková.tlab', step, ABOUT_P)
    bob = save_work(tmp_path / "bob.tlab", step, "T(-3, -2) R(90deg) T(3, 2)")
    code, out, err = run(capsys, COMPOSING, "--step", "4", alice, bob, "--format", "csv")
    assert code == grade.EXIT_FAILED and not err
    rows = list(csv.DictReader(io.StringIO(out)))
    assert list(rows[0]) == ["file", "passed", "key", "feedback"]
    assert [r["file"] for r in rows] == [str(alice), str(bob)]
    assert [r["passed"] for r in rows] == ["true", "false"]
    assert [r["key"] for r in rows] == ["solved", "wrong_order"]
    assert rows[1]["feedback"].startswith("Right blocks, wrong order: ")
    assert "passed" not in out.splitlines()[-1]  # no summary line in CSV


def test_json_parses_back_with_details(capsys, tmp_path):
    step = _lesson(COMPOSING).step(3)
    path = save_work(tmp_path / "a.tlab", step, "T(1, 1) R(90deg)")
    code, rows = run_json(capsys, COMPOSING, "--step", "3", path)
    assert code == grade.EXIT_FAILED
    (row,) = rows
    assert set(row) == {"file", "answer", "passed", "key", "feedback", "details"}
    assert row["file"] == str(path) and row["answer"] is None
    details = {d["name"]: d for d in row["details"]}
    assert set(details) == {"points", "max_blocks", "kinds"}
    assert details["points"]["passed"] is False and details["points"]["distance"] == pytest.approx(
        2
    )
    assert details["points"]["limit"] == pytest.approx(1e-6)
    assert details["max_blocks"] == {
        "name": "max_blocks",
        "passed": True,
        "distance": 2,
        "limit": 2,
    }


def test_czech_feedback(capsys, tmp_path):
    step = _lesson(COMPOSING).step(4)
    alice = save_work(tmp_path / "alice.tlab", step, ABOUT_P)
    bob = save_work(tmp_path / "bob.tlab", step, "T(-3, -2) R(90deg) T(3, 2)")
    code, out, _ = run(capsys, COMPOSING, "--step", "4", alice, bob, "--lang", "cs")
    assert code == grade.EXIT_FAILED
    lines = out.splitlines()
    assert lines[0] == f"PASS  {alice}"
    assert "Správné bloky, špatné pořadí" in lines[1]
    assert lines[2] == "Vyhovuje: 1, nevyhovuje: 1, celkem: 2"


def test_the_default_language_is_the_systems(capsys, tmp_path, monkeypatch):
    monkeypatch.setenv("LC_ALL", "cs_CZ.UTF-8")
    step = _lesson(COMPOSING).step(4)
    bob = save_work(tmp_path / "bob.tlab", step, "T(-3, -2) R(90deg) T(3, 2)")
    code, rows = run_json(capsys, COMPOSING, "--step", "4", bob)
    assert rows[0]["feedback"].startswith("Správné bloky")
    monkeypatch.setenv("LC_ALL", "en_GB.UTF-8")
    code, rows = run_json(capsys, COMPOSING, "--step", "4", bob)
    assert rows[0]["feedback"].startswith("Right blocks")


# ---- what is judged ---------------------------------------------------------------------------


def test_the_step_shape_is_judged_not_the_students(capsys, tmp_path):
    step = _lesson(COMPOSING).step(4)
    # The right stack on a shape the student dragged elsewhere still passes...
    moved = save_work(tmp_path / "moved.tlab", step, ABOUT_P, vertices=[(0, 0), (5, 0), (0, 5)])
    # ...and a wrong stack does not pass because the student moved the shape to fit it.
    fitted = save_work(tmp_path / "fitted.tlab", step, "T(1, 0)", vertices=[(2, 1), (2, 3), (1, 1)])
    code, rows = run_json(capsys, COMPOSING, "--step", "4", moved, fitted)
    assert [r["passed"] for r in rows] == [True, False]


def test_a_version_1_file_is_migrated_and_graded(capsys, tmp_path):
    # The frozen v1 file holds the lecture's rotation about P = (3, 2).
    code, out, _ = run(capsys, COMPOSING, "--step", "4", DATA / "workbench_v1.tlab")
    assert code == grade.EXIT_OK
    assert out.splitlines() == [f"PASS  {DATA / 'workbench_v1.tlab'}", "1 of 1 passed"]
    code, out, _ = run(capsys, COMPOSING, "--step", "4", DATA / "workbench_v0.tlab")
    assert code == grade.EXIT_OK


def test_a_lesson_file_path_works_like_its_id(capsys, tmp_path):
    step = _lesson(COMPOSING).step(4)
    path = save_work(tmp_path / "a.tlab", step, ABOUT_P)
    lesson_file = Path(_lesson(COMPOSING).path)
    assert run(capsys, lesson_file, "--step", "4", path)[0] == grade.EXIT_OK


def test_a_lesson_with_one_exercise_needs_no_step(capsys, tmp_path):
    lesson = next(lesson for lesson in SHIPPED if len(lesson.exercises) == 1)
    step = lesson.exercises[0]
    path = save_work(tmp_path / "a.tlab", step, step.exercise.solution)
    code, out, _ = run(capsys, lesson.id, path)
    assert code == grade.EXIT_OK and out.startswith("PASS")


# ---- damaged files and files of another lab ---------------------------------------------------


def _file(path: Path, text: str) -> Path:
    path.write_text(text, encoding="utf-8")
    return path


def _v2(document, lab="workbench2d") -> str:
    return json.dumps({"format": "transformlab", "version": 2, "lab": lab, "document": document})


def test_damaged_files_fail_with_the_reason_and_the_rest_is_graded(capsys, tmp_path):
    step = _lesson(COMPOSING).step(4)
    good = save_work(tmp_path / "good.tlab", step, ABOUT_P)
    section = json.loads(good.read_text())["document"]
    nan_vertex = dict(section, shape={"name": None, "vertices": [[2, 2], [4, 2], [2, "NaN"]]})
    damaged = {
        "json.tlab": ("{not json", "not valid JSON at line 1"),
        "binary.tlab": (b"\xff\xfe\x00garbage", "not a text file"),
        "other.tlab": ('{"hello": 1}', "not a TransformLab file"),
        "newer.tlab": (
            '{"format": "transformlab", "version": 99, "lab": "workbench2d", "document": {}}',
            "newer TransformLab",
        ),
        "nodoc.tlab": ('{"format": "transformlab", "version": 2, "lab": "workbench2d"}', None),
        "stack.tlab": (_v2(dict(section, stack="T(3, 2")), "'stack'"),
        "nan.tlab": (
            _v2(dict(section, shape={"name": None, "vertices": [[2, 2], [4, 2], [2, None]]})),
            "damaged workbench document",
        ),
        "nanjson.tlab": (
            json.dumps(
                {
                    "format": "transformlab",
                    "version": 2,
                    "lab": "workbench2d",
                    "document": nan_vertex,
                }
            ).replace('"NaN"', "NaN"),
            "not a finite number",
        ),
        "nanpoint.tlab": (
            _v2(dict(section, points=[{"x": 1, "y": 0, "w": 1}])).replace('"x": 1', '"x": NaN'),
            "finite coordinates",
        ),
        "unknownlab.tlab": (_v2(section, lab="nolab"), "the lab 'nolab'"),
        "list.tlab": ("[1, 2]", "not a TransformLab file"),
    }
    paths = []
    for name, (text, _reason) in damaged.items():
        path = tmp_path / name
        if isinstance(text, bytes):
            path.write_bytes(text)
        else:
            _file(path, text)
        paths.append(path)
    code, rows = run_json(capsys, COMPOSING, "--step", "4", good, *paths)
    assert code == grade.EXIT_FAILED
    assert rows[0]["passed"] and rows[0]["file"] == str(good)
    for row, (name, (_text, reason)) in zip(rows[1:], damaged.items()):
        assert row["passed"] is False, name
        assert row["key"] == "unreadable", name
        assert row["feedback"].startswith("The file cannot be graded: "), name
        assert name not in row["feedback"]  # the line names the file once, not twice
        if reason is not None:
            assert reason in row["feedback"], (name, row["feedback"])
        assert row["details"] == []
    code, out, err = run(capsys, COMPOSING, "--step", "4", *paths, "--lang", "cs")
    assert "Traceback" not in out + err
    assert all(
        line.startswith("FAIL") and "Soubor nelze ohodnotit" in line
        for line in out.splitlines()[:-1]
    )


class _TinyKind(LessonKind):
    lab_id = "tiny"


class _TinyDocument:
    def __init__(self):
        self.undo_stack = UndoStack()

    def to_dict(self):
        return {"value": 1}


@pytest.fixture
def tiny_lab():
    labs.register(
        labs.LabInfo(
            lab_id="tiny",
            title="Tiny lab",
            new_document=_TinyDocument,
            lesson_kind=_TinyKind(),
            widget="nowhere:Nothing",
            panels=(),
        )
    )
    yield "tiny"
    labs.unregister("tiny")


def test_a_file_from_another_lab_is_a_failure_line(capsys, tmp_path, tiny_lab):
    step = _lesson(COMPOSING).step(4)
    good = save_work(tmp_path / "good.tlab", step, ABOUT_P)
    other = tmp_path / "other.tlab"
    files.save_document(other, tiny_lab, _TinyDocument())
    code, out, err = run(capsys, COMPOSING, "--step", "4", other, good)
    assert code == grade.EXIT_FAILED and not err
    lines = out.splitlines()
    assert lines[0] == (
        f"FAIL  {other}: The file is from the Tiny lab, but step 4 is an exercise in the "
        "2D workbench."
    )
    assert lines[1] == f"PASS  {good}"
    code, rows = run_json(capsys, COMPOSING, "--step", "4", other, "--lang", "cs")
    assert rows[0]["key"] == "wrong_lab"
    assert rows[0]["feedback"].endswith("úloha pro laboratoř 2D pracoviště.")


# ---- typed answers ----------------------------------------------------------------------------

TYPED_LESSON = """
schema_version = 1
id = "predict"
order = 1
chapter = 2
title = { cs = "Předpověď", en = "Prediction" }
summary = { cs = "Předpovězte obrazy.", en = "Predict the images." }

[[steps]]
lab = "workbench2d"
text = { cs = "Úvod.", en = "Introduction." }

[[steps]]
lab = "workbench2d"
text = { cs = "Kam se dostanou A, B, C?", en = "Where do A, B and C go?" }

[steps.state]
stack = "T(3, 2) R(90deg) T(-3, -2)"

[steps.exercise.answer]
points = [[3, 1], [3, 3], [2, 1]]

[[steps]]
lab = "workbench2d"
text = { cs = "Postavte to.", en = "Build it." }

[steps.exercise]
solution = "T(1, 0)"

[steps.exercise.goal]
matrix = [[1, 0, 1], [0, 1, 0], [0, 0, 1]]
"""


@pytest.fixture
def typed_lesson(tmp_path):
    path = tmp_path / "predict.toml"
    path.write_text(TYPED_LESSON, encoding="utf-8")
    assert load_lesson(path).step(2).exercise.typed
    return path


def test_typed_answers(capsys, typed_lesson):
    answers = [
        "(3, 1) (3, 3) (2, 1)",
        "(3; 1) (3; 3) (2; 1)",
        "(3, 1) (3, 3) (1, 2)",
        "(3, 1",
        "(3, 1) (3, 3)",
    ]
    argv = [typed_lesson, "--step", "2"] + [x for a in answers for x in ("--answer", a)]
    code, rows = run_json(capsys, *argv)
    assert code == grade.EXIT_FAILED
    assert [r["answer"] for r in rows] == answers
    assert [r["passed"] for r in rows] == [True, True, False, False, False]
    assert [r["key"] for r in rows] == ["solved", "solved", "not_yet", "unreadable", "wrong_count"]
    assert rows[2]["feedback"] == "Right: 2 of 3; not yet: C′."
    # An unreadable answer misses by infinity, which JSON has no word for.
    assert rows[3]["details"] == [
        {"name": "answer", "passed": False, "distance": None, "limit": 1e-6}
    ]
    code, out, _ = run(capsys, typed_lesson, "--step", "2", "--answer", answers[2], "--lang", "cs")
    assert out.splitlines()[0] == f'FAIL  "{answers[2]}": Správně: 2 z 3; zatím ne: C′.'
    assert run(capsys, typed_lesson, "--step", "2", "--answer", answers[0])[0] == grade.EXIT_OK


def test_a_typed_answer_exercise_takes_no_files(capsys, typed_lesson, tmp_path):
    path = save_work(tmp_path / "a.tlab", load_lesson(typed_lesson).step(2), "T(1, 0)")
    code, out, err = run(capsys, typed_lesson, "--step", "2", path)
    assert code == grade.EXIT_BAD_INPUT and not out
    assert "answered by typing" in err and "--answer" in err


def test_an_unreadable_typed_stack_fails_in_the_chosen_language(capsys, typed_lesson):
    argv = [typed_lesson, "--step", "3", "--answer", "T(1, 0", "--answer", "T(1, 0)"]
    code, rows = run_json(capsys, *argv, "--lang", "cs")
    assert code == grade.EXIT_FAILED
    assert rows[0]["key"] == "unreadable" and not rows[0]["passed"]
    assert rows[0]["feedback"].startswith("Odpověď nelze přečíst: sloupec 7")
    assert rows[1]["passed"]


# ---- bad command lines: exit status 2, one line, nothing graded ---------------------------------


def test_bad_command_lines(capsys, tmp_path, typed_lesson):
    step = _lesson(COMPOSING).step(4)
    good = save_work(tmp_path / "good.tlab", step, ABOUT_P)
    text_file = tmp_path / "bob.txt"
    shutil.copy(good, text_file)
    folder = tmp_path / "homework"
    folder.mkdir()
    lesson = _lesson(COMPOSING)
    numbers = ", ".join(str(s.index) for s in lesson.exercises)
    text_step = next(s.index for s in lesson.steps if s.exercise is None)
    cases = [
        ([COMPOSING, "--step", "4", good, tmp_path / "missing.tlab"], "missing.tlab: no such file"),
        ([COMPOSING, "--step", "4", good, text_file], "bob.txt: not a .tlab file"),
        ([COMPOSING, "--step", "4", folder], "homework: is a folder"),
        (
            [COMPOSING, good],
            f"has {len(lesson.exercises)} exercises (steps {numbers}); choose one with --step N",
        ),
        (
            [COMPOSING, "--step", text_step, good],
            f"step {text_step} of lesson {COMPOSING} has no exercise; the exercises are "
            f"steps {numbers}",
        ),
        ([COMPOSING, "--step", "40", good], f"has steps 1 to {len(lesson.steps)}, not 40"),
        ([COMPOSING, "--step", "4"], "nothing to grade"),
        (["no-such-lesson", "--step", "4", good], "unknown lesson 'no-such-lesson'"),
        ([tmp_path / "nope.toml", "--step", "4", good], "nope.toml: no such lesson file"),
        ([COMPOSING, "--step", "4", good, "--format", "xml"], "invalid choice: 'xml'"),
        ([COMPOSING, "--step", "four", good], "invalid int value"),
    ]
    for argv, message in cases:
        code, out, err = run(capsys, *argv)
        assert code == grade.EXIT_BAD_INPUT, argv
        assert not out, argv  # nothing was graded
        assert len(err.strip().splitlines()) == 1, err
        assert err.startswith("transformlab grade: ") and message in err, (argv, err)


def test_a_broken_lesson_file_is_bad_input(capsys, tmp_path):
    bad = tmp_path / "bad.toml"
    bad.write_text('schema_version = 1\nid = "Bad Id"\n', encoding="utf-8")
    code, out, err = run(capsys, bad, "--answer", "T(1, 0)")
    assert code == grade.EXIT_BAD_INPUT and not out
    assert "bad.toml" in err and "check-lessons" in err


def test_the_module_runs_on_its_own(capsys, tmp_path):
    step = _lesson(COMPOSING).step(4)
    path = save_work(tmp_path / "a.tlab", step, ABOUT_P)
    # Options may come before, between and after the positionals.
    assert grade.main([COMPOSING, "--step", "4", str(path)]) == grade.EXIT_OK
    assert grade.main(["--step", "4", COMPOSING, str(path)]) == grade.EXIT_OK
    assert grade.main(["grade", COMPOSING, str(path), "--step", "4"]) == grade.EXIT_OK
    assert grade.main([COMPOSING, "--step", "4"]) == grade.EXIT_BAD_INPUT
    capsys.readouterr()
