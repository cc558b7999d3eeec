"""Saving, opening, upgrading old files and the autosave record."""

import json
from pathlib import Path

import numpy as np
import pytest

from state import files
from state.workbench import ExtraPoint, Workbench

DATA = Path(__file__).resolve().parents[1] / "data"


def test_save_open_round_trip(tmp_path):
    wb = Workbench()
    wb.set_stack_text("T(3,2) R(90deg) T(-3,-2)")
    wb.set_shape_name("letter_f")
    wb.add_point(1, 2)
    wb.add_point(1, 0, vector=True)
    wb.set_points([*wb.points, ExtraPoint(3, 2, name="P")])
    wb.update_settings(convention="row", decimals=2, reading="moving")
    path = tmp_path / "work.tlab"
    files.save_workbench(path, wb)
    data = json.loads(path.read_text())
    assert data["format"] == files.FORMAT and data["version"] == files.VERSION == 2
    assert data["lab"] == "workbench2d" and "stack" in data["document"]
    # View settings are the user's preferences, never in a file.
    assert "settings" not in data["document"]

    other = Workbench()
    files.open_workbench(path, other)
    assert other.stack.equivalent(wb.stack)
    assert other.shape == wb.shape
    assert other.points == wb.points
    assert other.settings != wb.settings  # the file did not carry the other's view
    np.testing.assert_allclose(other.matrix, wb.matrix)
    other.undo_stack.undo()  # opening is one undoable change set
    assert other.undo_stack.can_redo


def test_frozen_version_1_file_opens():
    wb = Workbench()
    files.open_workbench(DATA / "workbench_v1.tlab", wb)
    np.testing.assert_allclose(wb.transformed_vertices(), [[3, 1], [3, 3], [2, 1]], atol=1e-12)
    assert [(p.x, p.y, p.w) for p in wb.points] == [(1.0, 0.0, 0.0)]
    # Version 1 kept view settings; they are dropped in the migration, not applied.
    assert wb.settings.convention == "column"


def test_version_1_migrates_to_a_named_lab():
    data = json.loads((DATA / "workbench_v1.tlab").read_text())
    up = files.upgrade(data)
    assert up["version"] == 2 and up["lab"] == "workbench2d"
    assert up["document"]["stack"] == "T(3, 2) R(90deg) T(-3, -2)"
    assert "settings" not in up["document"]


def test_a_file_of_another_lab_is_refused_with_its_name(tmp_path):
    path = tmp_path / "g.tlab"
    path.write_text('{"format": "transformlab", "version": 2, "lab": "nolab", "document": {}}')
    with pytest.raises(files.FileFormatError, match="the lab 'nolab'"):
        files.read_document(path)


def test_frozen_version_0_file_is_upgraded():
    wb = Workbench()
    files.open_workbench(DATA / "workbench_v0.tlab", wb)
    np.testing.assert_allclose(wb.transformed_vertices(), [[3, 1], [3, 3], [2, 1]], atol=1e-12)


@pytest.mark.parametrize(
    "content, message",
    [
        ("{not json", "not valid JSON at line 1"),
        ('{"format": "something-else"}', "not a TransformLab file"),
        ('{"format": "transformlab-workbench", "version": 99}', "newer TransformLab"),
        (
            '{"format": "transformlab-workbench", "version": 1, "stack": "T(1,",'
            ' "shape": {"vertices": [[0,0]]}}',
            "'stack': column",
        ),
        (
            '{"format": "transformlab-workbench", "version": 1, "stack": "",'
            ' "shape": {"vertices": []}}',
            "no vertices",
        ),
        (
            '{"format": "transformlab", "version": 2, "lab": "workbench2d", "document":'
            ' {"stack": "", "shape": {"vertices": [[0,0]]}, "colour": 1}}',
            "unknown keys in the document: colour",
        ),
    ],
)
def test_bad_files_give_a_message_and_change_nothing(tmp_path, content, message):
    path = tmp_path / "bad.tlab"
    path.write_text(content)
    wb = Workbench()
    wb.set_stack_text("R(30deg)")
    before = (wb.stack, wb.shape, wb.settings)
    with pytest.raises(files.FileFormatError) as info:
        files.open_workbench(path, wb)
    assert message in str(info.value)
    assert (wb.stack, wb.shape, wb.settings) == before


def test_missing_file_message(tmp_path):
    with pytest.raises(files.FileFormatError, match="cannot read"):
        files.open_workbench(tmp_path / "nope.tlab", Workbench())


def test_autosave_round_trip(tmp_path):
    wb = Workbench()
    wb.set_stack_text("S(2, 1)")
    entry = {"file": files.workbench_to_dict(wb), "path": None}
    files.write_autosave(tmp_path, {"workbench2d": entry})
    data = files.read_autosave(tmp_path)
    entries = files.autosave_entries(data)
    file_data, path = entries["workbench2d"]
    assert file_data["document"]["stack"] == wb.stack.to_text() and path is None
    files.clear_autosave(tmp_path)
    assert files.read_autosave(tmp_path) is None


def test_atomic_write_leaves_no_temporary_files(tmp_path):
    files.write_json_atomic(tmp_path / "a.tlab", {"x": 1})
    assert [p.name for p in tmp_path.iterdir()] == ["a.tlab"]


@pytest.mark.parametrize(
    "extra, message",
    [
        ('"shape": {"vertices": [[NaN, 0]]}', "not a finite number"),
        ('"shape": {"vertices": [[0, 0]]}, "points": [{"x": 1, "y": 1, "w": 0.5}]', "w = 1"),
    ],
)
def test_bad_values_are_refused_before_anything_changes(tmp_path, extra, message):
    path = tmp_path / "bad.tlab"
    path.write_text(
        '{"format": "transformlab-workbench", "version": 1, "stack": "T(5, 5)", ' + extra + "}"
    )
    wb = Workbench()
    wb.set_stack_text("R(30deg)")
    before = (wb.stack, wb.shape, wb.points)
    with pytest.raises(files.FileFormatError, match=message):
        files.open_workbench(path, wb)
    assert (wb.stack, wb.shape, wb.points) == before


def test_unknown_old_version_is_a_clear_error(tmp_path):
    path = tmp_path / "old.tlab"
    path.write_text('{"format": "transformlab-workbench", "version": -1}')
    with pytest.raises(files.FileFormatError, match="unknown format version -1"):
        files.open_workbench(path, Workbench())


def test_opening_is_one_undo_step_and_keeps_z(tmp_path):
    src = Workbench(3)
    src.set_stack_text("S(2, 1, 1)")
    src.set_points([ExtraPoint(1, 2, 1.0, 3.0, name="Q")])
    path = tmp_path / "a.tlab"
    files.save_workbench(path, src)
    wb = Workbench(3)
    wb.set_stack_text("Rz(30deg)")
    before = (wb.stack, wb.shape, wb.points, wb.settings)
    files.open_workbench(path, wb)
    assert wb.points == src.points and wb.points[0].z == 3.0
    wb.undo_stack.undo()
    assert (wb.stack, wb.shape, wb.points, wb.settings) == before
