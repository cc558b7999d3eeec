from state.undo import SetValueCommand, UndoStack


class Box:
    def __init__(self):
        self.value = 0

    def set(self, v):
        self.value = v


def test_push_undo_redo_labels():
    box, stack = Box(), UndoStack()
    stack.push(SetValueCommand(box.set, 0, 1, label="Set one"))
    stack.push(SetValueCommand(box.set, 1, 2, label="Set two"))
    assert box.value == 2 and stack.undo_label == "Set two"
    assert stack.undo() and box.value == 1
    assert stack.redo_label == "Set two"
    assert stack.redo() and box.value == 2
    assert stack.undo() and stack.undo() and box.value == 0
    assert not stack.undo()
    assert not stack.can_undo and stack.can_redo


def test_continuous_drag_is_one_step_and_end_merge_splits():
    box, stack = Box(), UndoStack()
    for v in range(1, 11):
        stack.push(SetValueCommand(box.set, v - 1, v, label="Drag", merge_key="drag"))
    assert len(stack) == 1 and box.value == 10
    stack.end_merge()
    stack.push(SetValueCommand(box.set, 10, 11, label="Drag", merge_key="drag"))
    assert len(stack) == 2
    stack.undo()
    assert box.value == 10
    stack.undo()
    assert box.value == 0


def test_new_push_clears_redo_and_clean_state():
    box, stack = Box(), UndoStack()
    stack.push(SetValueCommand(box.set, 0, 1, label="a"))
    stack.set_clean()
    assert stack.is_clean
    stack.push(SetValueCommand(box.set, 1, 2, label="b"))
    assert not stack.is_clean
    stack.undo()
    assert stack.is_clean
    stack.undo()
    stack.push(SetValueCommand(box.set, 0, 5, label="c"))
    assert not stack.can_redo
    assert not stack.is_clean  # the saved state can no longer be reached


def test_changed_signal_fires():
    box, stack = Box(), UndoStack()
    seen = []
    stack.changed.connect(lambda: seen.append(1))
    stack.push(SetValueCommand(box.set, 0, 1, label="a"))
    stack.undo()
    stack.redo()
    assert len(seen) == 3


def test_a_drag_back_to_the_start_leaves_no_step():
    box, stack = Box(), UndoStack()
    stack.push(SetValueCommand(box.set, 0, 1, label="Drag", merge_key="d"))
    stack.push(SetValueCommand(box.set, 1, 0, label="Drag", merge_key="d"))
    assert box.value == 0 and not stack.can_undo


def test_moving_on_after_returning_to_the_start_does_not_merge_into_the_step_before():
    box, stack = Box(), UndoStack()
    stack.push(SetValueCommand(box.set, 0, 6, label="Drag", merge_key="d"))
    stack.end_merge()
    stack.push(SetValueCommand(box.set, 6, 7, label="Drag", merge_key="d"))
    stack.push(SetValueCommand(box.set, 7, 6, label="Drag", merge_key="d"))  # back to start
    stack.push(SetValueCommand(box.set, 6, 8, label="Drag", merge_key="d"))
    assert len(stack) == 2
    stack.undo()
    assert box.value == 6
