"""The workbench document on its own: intents, undo/redo, merging, derived values."""

import dataclasses

import numpy as np
import pytest

from state.notation import NotationError, parse_block, parse_stack
from state.workbench import Workbench

ROT_P = "T(3,2) R(90deg) T(-3,-2)"


def make(text=ROT_P):
    wb = Workbench()
    wb.set_stack_text(text)
    wb.undo_stack.clear()
    return wb


def kinds(wb):
    return [b.kind for b in wb.stack.blocks]


def test_lecture_rotation_about_p_from_blocks():
    wb = Workbench()
    wb.add_block(parse_block("T(-3,-2)"))
    wb.add_block(parse_block("R(90deg)"))
    wb.add_block(parse_block("T(3,2)"))
    np.testing.assert_allclose(wb.transformed_vertices(), [[3, 1], [3, 3], [2, 1]], atol=1e-12)
    assert wb.undo_stack.undo_label == "Add Translate"
    assert len(wb.undo_stack) == 3


def test_application_order_is_top_to_bottom():
    wb = make()
    # blocks[0] is applied first: the rightmost T(-3,-2)
    np.testing.assert_allclose(wb.stack.blocks[0].matrix[:2, 2], [-3, -2])
    np.testing.assert_allclose(wb.matrix, [[0, -1, 5], [1, 0, -1], [0, 0, 1]], atol=1e-12)


def test_move_delete_duplicate_toggle_invert_and_undo_each():
    wb = make()
    original = wb.stack
    wb.move_block(0, 2)
    assert wb.undo_stack.undo_label == "Move Translate down"
    assert not np.allclose(wb.matrix, original.matrix)
    wb.undo_stack.undo()
    assert wb.stack == original

    wb.remove_blocks([1])
    assert kinds(wb) == ["T", "T"]
    np.testing.assert_allclose(wb.matrix, np.eye(3), atol=1e-12)
    wb.undo_stack.undo()
    assert wb.stack == original

    wb.duplicate_block(1)
    assert kinds(wb) == ["T", "R", "R", "T"]
    wb.undo_stack.undo()

    wb.set_block_enabled(1, False)
    assert not wb.stack.blocks[1].enabled
    np.testing.assert_allclose(wb.matrix, np.eye(3), atol=1e-12)
    wb.undo_stack.undo()
    assert wb.stack == original

    wb.invert_block(1)
    np.testing.assert_allclose(wb.transformed_vertices(), [[3, 3], [3, 1], [4, 3]], atol=1e-12)
    wb.undo_stack.undo()
    assert wb.stack == original
    wb.undo_stack.redo()
    assert wb.stack.blocks[1].inverted


def test_inverting_a_singular_block_is_refused_and_nothing_changes():
    wb = make("S(0, 1)")
    before = wb.stack
    with pytest.raises(NotationError):
        wb.invert_block(0)
    assert wb.stack == before and not wb.undo_stack.can_undo


def test_parameter_edit_keeps_last_good_value():
    wb = make()
    wb.set_block_param(1, 0, "45")
    assert np.isclose(wb.stack.blocks[1].params[0], np.pi / 4)
    good = wb.stack
    for bad in ("", "abc", "1/0", "nan", "(1+2", "1e999"):
        with pytest.raises(NotationError):
            wb.set_block_param(1, 0, bad)
        assert wb.stack == good
    wb.set_block_param(1, 0, "pi/2")
    assert np.isclose(wb.stack.blocks[1].params[0], np.pi / 2)


def test_slider_drag_is_one_undo_step():
    wb = make()
    for deg in range(0, 46, 5):
        wb.set_block_param(1, 0, f"{deg}deg", merge_key=("drag", 1))
    wb.undo_stack.end_merge()
    assert len(wb.undo_stack) == 1
    wb.undo_stack.undo()
    assert np.isclose(wb.stack.blocks[1].params[0], np.pi / 2)


def test_expand_and_collapse_rotation_about_point():
    wb = make("R(90deg, 3, 2)")
    m = wb.matrix.copy()
    assert wb.expand_block(0)
    assert kinds(wb) == ["T", "R", "T"]
    np.testing.assert_allclose(wb.matrix, m, atol=1e-12)
    assert wb.collapse_blocks(1)
    assert kinds(wb) == ["R"] and len(wb.stack.blocks[0].params) == 3
    np.testing.assert_allclose(wb.matrix, m, atol=1e-12)
    wb.undo_stack.undo()
    assert kinds(wb) == ["T", "R", "T"]
    assert not wb.expand_block(0)  # a translation has nothing to expand


def test_stack_text_errors_leave_stack_alone():
    wb = make()
    before = wb.stack
    for bad in ("T(3,", "Q(0,0,0,0)", "T(1,2) Rx(30deg)", "X(1)"):
        with pytest.raises(NotationError):
            wb.set_stack_text(bad)
        assert wb.stack == before


def test_signals_fire_only_on_real_change():
    wb = make()
    seen = []
    wb.stack_changed.connect(lambda old, new: seen.append(new))
    wb.set_stack_text(wb.stack.to_text())
    assert seen == []
    wb.set_block_param(1, 0, "30")
    assert len(seen) == 1


def test_step_and_intermediates():
    wb = make()
    wb.set_step(1)
    np.testing.assert_allclose(wb.transformed_vertices(), [[-1, 0], [1, 0], [-1, 1]], atol=1e-12)
    wb.set_step(1.5)  # half of the 90° rotation
    c, s = np.cos(np.pi / 4), np.sin(np.pi / 4)
    np.testing.assert_allclose(wb.transformed_vertices()[1], [c, s], atol=1e-12)
    wb.set_step(None)
    inter = wb.intermediate_vertices()
    assert len(inter) == 3
    np.testing.assert_allclose(inter[-1], [[3, 1], [3, 3], [2, 1]], atol=1e-12)


def test_moving_axes_reading_ends_in_the_same_place():
    wb = make()
    wb.update_settings(reading="moving")
    frames = wb.moving_frames()
    np.testing.assert_allclose(frames[1][:2, 2], [3, 2])  # T(3,2) read first, left to right
    np.testing.assert_allclose(frames[-1], wb.matrix, atol=1e-12)
    wb.set_step(1)
    np.testing.assert_allclose(wb.shown_matrix(), frames[1], atol=1e-12)


def test_vectors_ignore_translation():
    wb = make("T(5, 5) R(90deg)")
    wb.add_point(1, 0, vector=True)
    wb.add_point(1, 0)
    vec, pt = wb.transformed_points()
    np.testing.assert_allclose(vec, [0, 1], atol=1e-12)
    np.testing.assert_allclose(pt, [5, 6], atol=1e-12)


def test_vertex_drag_one_step_and_bad_vertex_refused():
    wb = make()
    for i in range(10):
        wb.move_vertex(0, 2 + i / 10, 2, merge_key="vdrag")
    wb.undo_stack.end_merge()
    assert len(wb.undo_stack) == 1
    assert wb.shape.name is None
    with pytest.raises(ValueError):
        wb.move_vertex(0, float("nan"), 1)
    wb.undo_stack.undo()
    assert wb.shape.name == "triangle"


def test_settings_validated():
    wb = make()
    with pytest.raises(ValueError):
        wb.update_settings(convention="diagonal")
    with pytest.raises(ValueError):
        wb.update_settings(decimals=99)
    assert wb.settings.convention == "column"
    wb.update_settings(convention="row")
    assert wb.settings.convention == "row"
    # A view setting is no undo step and does not make the document unsaved.
    assert not wb.undo_stack.can_undo and wb.undo_stack.is_clean


def test_3d_workbench_refuses_2d_blocks():
    wb = Workbench(dim=3)
    wb.set_stack_text("T(1,2,3) Rx(30deg)")
    assert wb.matrix.shape == (4, 4)
    with pytest.raises(NotationError):
        wb.set_stack_text("T(1,2)")
    with pytest.raises(NotationError):
        wb.add_block(parse_block("Sh(1,0)"))


def test_stacks_are_values():
    a = parse_stack(ROT_P)
    b = dataclasses.replace(a)
    assert a == b


def test_point_names_are_kept_or_numbered():
    from state.workbench import ExtraPoint

    wb = make()
    wb.set_points([ExtraPoint(3, 2, name="P"), ExtraPoint(1, 0), ExtraPoint(1, 0, 0.0)])
    assert [wb.point_name(i) for i in range(3)] == ["P", "P2", "v1"]


def test_undo_labels_follow_the_language():
    from state import i18n

    i18n.set_language("cs")
    wb = make()
    wb.move_block(0, 2)
    assert wb.undo_stack.undo_label == "Posunout dolů: Posunutí"
    wb.move_vertex(0, 1, 1)
    assert wb.undo_stack.undo_label == "Posunout vrchol A"


def test_overflowing_product_is_refused():
    wb = make("R(30deg)")
    before = wb.stack
    with pytest.raises(NotationError, match="overflows"):
        wb.set_stack_text(" ".join(["S(1e12, 1)"] * 26))
    assert wb.stack == before
    with pytest.raises(NotationError, match="too large to draw"):
        wb.set_stack_text("S(1e308, 1)")  # beyond what any view can draw
    with pytest.raises(NotationError, match="too large to draw"):
        wb.set_stack_text("R(30deg, 1e300, 0)")  # a centre far away
    assert wb.stack == before


def test_deep_nesting_is_a_notation_error_not_a_crash():
    from state.notation import evaluate_expression, parse_stack

    for text in ("T(" + "-" * 5000 + "1, 0)", "T(" + "(" * 5000 + "1" + ")" * 5000 + ", 0)"):
        with pytest.raises(NotationError, match="nested too deeply"):
            parse_stack(text)
    with pytest.raises(NotationError, match="nested too deeply"):
        evaluate_expression("(" * 5000 + "1" + ")" * 5000)
