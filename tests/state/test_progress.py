"""Per-user lesson progress: what is recorded, that it survives a restart, and damaged files."""

import json

import pytest

from state.progress import FILE_NAME, FORMAT, VERSION, Progress, StepProgress


def test_a_new_record_is_empty(tmp_path):
    p = Progress(tmp_path)
    assert p.position() is None
    assert p.step("rotation", 2) == StepProgress()
    assert p.completed_steps("rotation") == set()
    assert p.last_step("rotation") is None
    assert not (tmp_path / FILE_NAME).exists()  # nothing written until something happens


def test_every_change_is_written_at_once_and_read_back(tmp_path):
    p = Progress(tmp_path)
    p.set_position("rotation", 2)
    p.mark_completed("rotation", 1)
    p.mark_solved("rotation", 2)
    p.set_hints("rotation", 2, 1)
    p.mark_solution_shown("translation", 4)
    p.set_work("translation", 4, "T(1, 2)")

    again = Progress(tmp_path)
    assert again.position() == ("rotation", 2)
    assert again.last_step("rotation") == 2
    assert again.completed_steps("rotation") == {1, 2}
    assert again.step("rotation", 2) == StepProgress(completed=True, solved=True, hints=1)
    shown = again.step("translation", 4)
    assert shown.solution_shown and not shown.solved and not shown.completed
    assert shown.work == "T(1, 2)"
    data = json.loads((tmp_path / FILE_NAME).read_text(encoding="utf-8"))
    assert data["format"] == FORMAT and data["version"] == VERSION


def test_solution_shown_is_not_solved(tmp_path):
    p = Progress(tmp_path)
    p.mark_solution_shown("rotation", 2)
    assert p.completed_steps("rotation") == set()
    assert not p.step("rotation", 2).solved


def test_hints_never_go_back(tmp_path):
    p = Progress(tmp_path)
    p.set_hints("rotation", 2, 2)
    p.set_hints("rotation", 2, 1)
    assert p.step("rotation", 2).hints == 2


def test_no_change_no_write(tmp_path):
    p = Progress(tmp_path)
    assert p.mark_completed("rotation", 1)
    path = tmp_path / FILE_NAME
    before = path.stat().st_mtime_ns
    assert not p.mark_completed("rotation", 1)
    assert p.set_position("rotation", 1)
    assert not p.set_position("rotation", 1)
    assert path.stat().st_mtime_ns >= before


def test_last_step_per_lesson_and_forget(tmp_path):
    p = Progress(tmp_path)
    p.set_position("rotation", 3)
    p.set_position("translation", 2)
    assert p.last_step("rotation") == 3
    assert p.position() == ("translation", 2)
    p.mark_solved("translation", 2)
    p.forget_lesson("translation")
    assert Progress(tmp_path).position() is None
    assert Progress(tmp_path).completed_steps("translation") == set()
    assert Progress(tmp_path).last_step("rotation") == 3


def test_step_numbers_start_at_one(tmp_path):
    with pytest.raises(ValueError, match="start at 1"):
        Progress(tmp_path).mark_completed("rotation", 0)


def test_in_memory_progress_writes_nothing(tmp_path):
    p = Progress(None)
    p.mark_solved("rotation", 2)
    assert p.completed_steps("rotation") == {2}
    assert not p.save()


@pytest.mark.parametrize(
    "content",
    [
        "{not json",
        json.dumps({"format": "something-else", "version": 1}),
        json.dumps([1, 2, 3]),
        json.dumps({"format": FORMAT, "version": "1"}),
        b"\xff\xfe not text",
    ],
)
def test_a_damaged_file_is_set_aside_and_the_student_starts_afresh(tmp_path, content):
    data = content if isinstance(content, bytes) else content.encode("utf-8")
    (tmp_path / FILE_NAME).write_bytes(data)
    p = Progress(tmp_path)
    assert p.position() is None
    assert (tmp_path / (FILE_NAME + ".damaged")).exists()
    p.mark_completed("rotation", 1)
    assert Progress(tmp_path).completed_steps("rotation") == {1}


def test_bad_entries_inside_a_good_file_are_dropped(tmp_path):
    data = {
        "format": FORMAT,
        "version": VERSION,
        "current": {"lesson": "rotation", "step": 0},
        "lessons": {
            "rotation": {
                "last_step": "two",
                "steps": {"1": {"completed": "yes", "hints": -3}, "x": {}, "2": {"solved": True}},
            },
            "broken": 7,
        },
    }
    (tmp_path / FILE_NAME).write_text(json.dumps(data), encoding="utf-8")
    p = Progress(tmp_path)
    assert p.position() is None
    assert p.last_step("rotation") is None
    assert p.step("rotation", 1) == StepProgress()
    assert p.step("rotation", 2).solved


def test_a_file_from_a_newer_app_is_read_but_never_overwritten(tmp_path):
    data = {
        "format": FORMAT,
        "version": VERSION + 1,
        "current": {"lesson": "rotation", "step": 2},
        "lessons": {"rotation": {"steps": {"2": {"completed": True}}}},
        "future": {"keep": "me"},
    }
    path = tmp_path / FILE_NAME
    path.write_text(json.dumps(data), encoding="utf-8")
    p = Progress(tmp_path)
    assert p.position() == ("rotation", 2)
    assert p.completed_steps("rotation") == {2}
    p.mark_completed("rotation", 3)
    assert json.loads(path.read_text(encoding="utf-8"))["future"] == {"keep": "me"}


def test_an_unwritable_folder_is_reported_not_raised(tmp_path):
    blocker = tmp_path / "file"
    blocker.write_text("x")
    p = Progress(blocker / "sub")
    assert p.mark_completed("rotation", 1)  # changed in memory, not saved
    assert p.completed_steps("rotation") == {1}
    assert p.last_error and "cannot save progress" in p.last_error
