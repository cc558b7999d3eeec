"""The gimbal lab's shipped lessons: every exercise's answer checked against scipy, every step
applied to a document, and the feedback a student meets on the way."""

from __future__ import annotations

import math

import numpy as np
import pytest
from scipy.spatial.transform import Rotation

from state.gimbal import Gimbal
from state.gimbal.lesson import GimbalLessonKind, GimbalWork
from state.lessons import LANGUAGES, SHIPPED_LESSONS_DIR, check_step, load_lesson
from state.lessons.answers import answer_text
from transforms import gimbal as G
from transforms import quaternion as Q

IDS = ("euler-angles", "gimbal-lock")


def lesson(id_):
    return load_lesson(SHIPPED_LESSONS_DIR / f"{id_}.toml")


def gimbal_exercises():
    return [
        pytest.param(lesson(i), s, id=f"{i}-{s.index}") for i in IDS for s in lesson(i).exercises
    ]


def test_the_gimbal_lessons_have_at_least_ten_exercises_in_chapter_3():
    lessons = [lesson(i) for i in IDS]
    assert all(les.chapter == 3 for les in lessons)
    assert sum(len(les.exercises) for les in lessons) >= 10
    assert all(s.lab == "gimbal" for les in lessons for s in les.steps)


@pytest.mark.parametrize("les, step", gimbal_exercises())
def test_every_answer_is_right_by_scipy(les, step):
    ex = step.exercise
    if ex.typed:
        for lang in LANGUAGES:
            assert check_step(step, answer_text(ex.answer, lang)).solved
        return
    work: GimbalWork = ex.solution_work
    got = Rotation.from_euler(work.sequence, work.angles)
    goal = ex.goal
    if goal.orientation is not None:
        w, x, y, z = goal.orientation
        miss = (Rotation.from_quat([x, y, z, w]).inv() * got).magnitude()
        assert math.degrees(miss) <= goal.tolerance_deg
    if goal.sequence is not None:
        assert work.sequence == goal.sequence
    if goal.lock:
        b = work.angles[1]
        pole = (math.pi / 2, -math.pi / 2) if work.sequence[0] != work.sequence[2] else (0, math.pi)
        assert min(abs(math.remainder(b - p, 2 * math.pi)) for p in pole) < 1e-9
    assert check_step(step, work).solved
    start = GimbalLessonKind().initial_work(step.state)
    assert not check_step(step, start).solved


def test_the_issue_s_worked_answers_by_scipy():
    # E(xyz, 10°, 20°, 30°) as one E(ZYX, …) is (30°, 20°, 10°).
    r = Rotation.from_euler("xyz", [10, 20, 30], degrees=True)
    np.testing.assert_allclose(r.as_euler("ZYX", degrees=True), [30, 20, 10], atol=1e-12)
    # The ZYX angles of Rz(60°)·Ry(30°)·Rx(45°) are (60°, 30°, 45°).
    p = (
        Rotation.from_euler("z", 60, degrees=True)
        * Rotation.from_euler("y", 30, degrees=True)
        * Rotation.from_euler("x", 45, degrees=True)
    )
    np.testing.assert_allclose(p.as_euler("ZYX", degrees=True), [60, 30, 45], atol=1e-12)
    step = lesson("euler-angles").step(3)
    w, x, y, z = step.exercise.goal.orientation
    assert (Rotation.from_quat([x, y, z, w]).inv() * p).magnitude() < 1e-9
    assert step.exercise.solution_work.sequence == "ZYX"
    np.testing.assert_allclose(np.degrees(step.exercise.solution_work.angles), [60, 30, 45])
    nose = next(s for s in lesson("euler-angles").exercises if s.exercise.answer and
                s.exercise.answer.kind == "points")  # fmt: skip
    r = Rotation.from_euler("x", 90, degrees=True) * Rotation.from_euler("z", 90, degrees=True)
    np.testing.assert_allclose(r.apply([1, 0, 0]), nose.exercise.answer.values[0], atol=1e-12)
    rate = next(s for s in lesson("gimbal-lock").exercises if s.exercise.answer and
                s.exercise.answer.labels == ("k",))  # fmt: skip
    assert rate.exercise.answer.values[0][0] == pytest.approx(
        G.rate_factor("ZYX", [0, math.radians(80), 0]), abs=1e-4
    )
    lock = lesson("gimbal-lock").step(4)  # at lock only the difference counts
    a = Rotation.from_euler("ZYX", [50, 90, 20], degrees=True)
    work = lock.exercise.solution_work
    b = Rotation.from_euler(work.sequence, work.angles)
    assert (a.inv() * b).magnitude() < 1e-9
    np.testing.assert_allclose(np.degrees(work.angles), [30, 90, 0])


def test_every_step_applies_to_a_document_and_its_lab():
    kind = GimbalLessonKind()
    for i in IDS:
        for step in lesson(i).steps:
            g = Gimbal()
            kind.apply_state(g, step.state)
            assert g.sequence == step.state.sequence and len(g.undo_stack) == 0
            np.testing.assert_allclose(g.angles, step.state.angles)
            assert set(step.state.panels) <= set(("view", "angles", "lock", "matrix", "plot",
                                                   "table"))  # fmt: skip
            if step.exercise is not None and not step.exercise.typed:
                kind.apply_work(g, step.exercise.solution_work, "Show solution")
                assert check_step(step, kind.work_of(g)).solved
                text = kind.work_to_text(kind.work_of(g))
                assert check_step(step, text).solved  # progress and grade read it back


def test_feedback_on_the_mistakes_euler_angles_invite():
    les = lesson("euler-angles")
    xyz = next(s for s in les.exercises if s.exercise.solution == "E(ZYX, 30, 20, 10)")
    assert check_step(xyz, "E(ZYX, 10, 20, 30)").key == "wrong_order"
    assert "Rx stands on the right" in check_step(xyz, "E(ZYX, 10, 20, 30)").message("en")
    assert check_step(xyz, "E(xyz, 10, 20, 30)").key == "wrong_sequence"
    assert check_step(xyz, "E(ZYX, 31, 20, 10)").key == "close"
    assert check_step(xyz, "E(ZYX, 0, 0, 0)").key == "not_yet"
    assert "off" in check_step(xyz, "E(ZYX, 0, 0, 0)").message("en")
    frame = next(s for s in les.exercises if s.exercise.solution == "E(xyz, 90, 0, 90)")
    assert check_step(frame, "E(xyz, 90, 90, 0)").key == "wrong_frame"
    gl = lesson("gimbal-lock")
    second = next(s for s in gl.exercises if s.exercise.solution == "E(ZYX, -150, 140, -130)")
    assert check_step(second, "E(ZYX, 30, 40, 50)").key == "same_triple"
    locked = next(s for s in gl.exercises if s.exercise.solution == "E(ZYX, 20, 90, 30)")
    result = check_step(locked, "E(ZYX, 20, 80, 30)")
    assert result.key == "not_locked" and "10.0° from lock" in result.message("en")
    assert "10,0° od zámku" in result.message("cs")
    for step in les.exercises + gl.exercises:
        if not step.exercise.typed:
            for lang in LANGUAGES:
                assert step.kind.goal_text(step, lang).startswith(("Goal:", "Cíl:"))


def test_bad_goals_are_clear_errors(tmp_path):
    from state.lessons import LessonError

    text = (SHIPPED_LESSONS_DIR / "gimbal-lock.toml").read_text(encoding="utf-8")
    bad = text.replace('sequence = "ZXZ"', 'sequence = "ZXX"', 1).replace(
        "lock = true\n", "lock = 1\n", 1
    )
    path = tmp_path / "gimbal-lock.toml"
    path.write_text(bad, encoding="utf-8")
    with pytest.raises(LessonError) as info:
        load_lesson(path)
    messages = [str(p) for p in info.value.problems]
    assert any("exercise.goal.sequence: unknown Euler sequence 'ZXX'" in m and "did you mean" in m
               for m in messages)  # fmt: skip
    assert any("exercise.goal.lock: must be true or false" in m for m in messages)
    bad = text.replace('euler = "E(ZYX, 20, 10, 30)"', 'euler = "E(ZYX, 20, inf, 30)"')
    path.write_text(bad, encoding="utf-8")
    with pytest.raises(LessonError, match="state.euler"):
        load_lesson(path)


def test_the_target_quaternion_is_the_solution_s_orientation():
    step = next(s for s in lesson("euler-angles").exercises if not s.exercise.typed)
    q = np.array(step.exercise.goal.orientation)
    work = step.exercise.solution_work
    r = Q.from_matrix(Rotation.from_euler(work.sequence, work.angles).as_matrix())
    assert math.degrees(G.geodesic_angle(q, r)) < 0.05


def test_angles_from_a_product_accept_every_triple_of_that_rotation():
    # Rz(60°)·Ry(30°)·Rx(45°) has a second ZYX triple (α + 180°, 180° − β, γ + 180°) and
    # any angle may be off by whole turns: the same rotation, by scipy, is the same answer.
    step = lesson("euler-angles").step(3)
    assert step.title("en") == "Angles from a product"
    p = Rotation.from_euler("ZYX", [60, 30, 45], degrees=True)
    for angles in ([60, 30, 45], [-120, 150, -135], [420, 30, 45], [60, 30, -315]):
        assert (Rotation.from_euler("ZYX", angles, degrees=True).inv() * p).magnitude() < 1e-9
        text = "E(ZYX, {}, {}, {})".format(*angles)
        assert check_step(step, text).solved, text
    assert check_step(step, "E(ZYX, 45, 30, 60)").key == "wrong_order"
    assert not check_step(step, "E(ZYX, 60, 30, 40)").solved
    # The student reads the angles off the product: no see-through airplane shows them.
    assert step.kind.target(step) is None
    assert "Rz(60) Ry(30) Rx(45)" in step.kind.goal_text(step, "en")
    # The other exercises that name an orientation do draw it.
    reach = lesson("euler-angles").step(2)
    assert reach.kind.target(reach).orientation == reach.exercise.goal.orientation


def test_an_orientation_goal_may_be_a_product_of_rotations_but_only_of_rotations(tmp_path):
    from state.lessons import LessonError

    text = (SHIPPED_LESSONS_DIR / "euler-angles.toml").read_text(encoding="utf-8")
    path = tmp_path / "euler-angles.toml"
    for bad, words in (
        ("T(1, 2, 3) Rx(45)", "is not a rotation"),
        ("S(2, 1, 1)", "is not a rotation"),
        ("Rz(60) Ry(", "Rz(60) Ry(30) Rx(45)"),
    ):
        path.write_text(text.replace('"Rz(60) Ry(30) Rx(45)"', repr(bad), 1), encoding="utf-8")
        with pytest.raises(LessonError) as info:
            load_lesson(path)
        assert any("exercise.goal.orientation" in str(p) and words in str(p)
                   for p in info.value.problems), bad  # fmt: skip


def test_at_lock_the_sum_instead_of_the_difference_gets_its_own_feedback():
    step = lesson("gimbal-lock").step(4)
    # By scipy: at β = 90° the ZYX orientation depends on α − γ only; α + γ = 70 is another.
    a = Rotation.from_euler("ZYX", [50, 90, 20], degrees=True)
    wrong = Rotation.from_euler("ZYX", [70, 90, 0], degrees=True)
    assert (a.inv() * wrong).magnitude() > 0.5
    result = check_step(step, "E(ZYX, 70, 90, 0)")
    assert result.key == "wrong_combination"
    assert "not on the sum" in result.message("en") and "ne na součtu" in result.message("cs")
    assert check_step(step, "E(ZYX, 30, 90, 0)").solved
    assert check_step(step, "E(ZYX, 10, 90, 0)").key == "not_yet"
    # β and γ stay as given: typing the start's own triple is not the answer.
    assert check_step(step, "E(ZYX, 50, 90, 20)").key == "kept_changed"
    target = step.kind.target(step)
    assert target.orientation is None and target.keep == (1, 2)


def test_the_shortcut_steps_hold_the_controls_that_would_think_for_the_student():
    xyz = lesson("euler-angles").step(5)
    assert xyz.title("en") == "Extrinsic as intrinsic"
    assert xyz.kind.target(xyz).forbid == ("sequence",)
    assert "without switching" in xyz.kind.goal_text(xyz, "en")
    for index in (5, 6):  # a second triple; infinitely many triples
        step = lesson("gimbal-lock").step(index)
        assert step.kind.target(step).forbid == ("other_solution",)
        assert step.kind.target(step).orientation == step.exercise.goal.orientation


def test_typed_answers_name_what_is_typed_in_both_languages():
    # The player's prompt is "Type {labels} and press Enter.": a label is the symbol the task
    # defines, not a word of one language ("Type nose", "Type ×").
    for id_ in IDS:
        for step in lesson(id_).exercises:
            if not step.exercise.typed:
                continue
            for label in step.exercise.answer.labels:
                assert label not in ("×", "nose"), (id_, step.index)
                for lang in LANGUAGES:
                    assert label in step.text(lang), (id_, step.index, lang, label)


def test_a_wrong_frame_of_the_right_letters_points_at_the_frame_menu():
    step = lesson("euler-angles").step(5)  # on the ZYX gimbal
    result = check_step(step, "E(zyx, 30, 20, 10)")
    assert result.key == "wrong_sequence"
    en, cs = result.message("en"), result.message("cs")
    assert "Frame menu" in en and "intrinsic (turning axes)" in en and "Sequence menu" not in en
    assert "Soustava" in cs and "vnitřní (otáčené osy)" in cs
    both = check_step(step, "E(xyz, 10, 20, 30)").message("en")
    assert "ZYX in the Sequence menu" in both and "intrinsic (turning axes) in the Frame" in both
    letters = check_step(step, "E(ZXY, 10, 20, 30)").message("en")
    assert "Sequence menu" in letters and "Frame" not in letters


def test_the_angles_jump_step_says_what_its_slerp_does_by_scipy():
    from scipy.spatial.transform import Slerp

    step = lesson("gimbal-lock").step(7)
    assert step.title("en") == "The angles jump"
    s = step.state
    ends = Rotation.from_euler("ZYX", [s.path_start, s.path_end], degrees=True)
    turn = math.degrees((ends[0].inv() * ends[1]).magnitude())
    t = np.linspace(0, 1, 100001)
    e = Slerp([0, 1], ends)(t).as_euler("ZYX", degrees=True)
    beta = np.abs(e[:, 1])
    k = int(beta.argmax())
    assert round(beta[k], 1) == 88.1  # "less than 2° from lock (β reaches 88.1°)"
    assert "88.1°" in step.text("en") and "88,1°" in step.text("cs")
    alpha = np.degrees(np.unwrap(np.radians(e[:, 0])))
    gamma = np.degrees(np.unwrap(np.radians(e[:, 2])))
    w = 4.5 / turn  # "while the airplane turns by less than 9°"
    i, j = np.searchsorted(t, t[k] - w), np.searchsorted(t, t[k] + w)
    assert abs(alpha[j] - alpha[i]) > 130 and abs(gamma[j] - gamma[i]) > 130
    # "in all α by 180° and γ by 170°"
    assert abs(alpha[-1] - alpha[0]) == pytest.approx(180, abs=1e-6)
    assert abs(gamma[-1] - gamma[0]) == pytest.approx(170, abs=1e-6)
    # The lab's own default path goes right through lock, as its comment says.
    from state.gimbal.document import DEFAULT_PATH_END, DEFAULT_PATH_START

    a = Rotation.from_euler("ZYX", DEFAULT_PATH_START, degrees=True)
    b = Rotation.from_euler("ZYX", DEFAULT_PATH_END, degrees=True)
    e = Slerp([0, 1], Rotation.concatenate([a, b]))(t).as_euler("ZYX", degrees=True)
    assert 90 - np.abs(e[:, 1]).max() < 1e-3


def test_an_orientation_goal_is_the_drawn_airplane_not_a_quaternion():
    # QA: euler-angles step 2 (chapter 3) gave its target as q = (0.4367, …), before
    # quaternions are taught; the target is drawn, so the goal names the drawing.
    lessons = [
        load_lesson(SHIPPED_LESSONS_DIR / f"{n}.toml") for n in ("euler-angles", "gimbal-lock")
    ]
    for lesson in lessons:
        for step in lesson.exercises:
            if step.lab != "gimbal" or step.exercise.typed:
                continue
            for lang in LANGUAGES:
                assert "q = (" not in step.kind.goal_text(step, lang), (lesson.id, step.index)
    step = lessons[0].step(2)
    assert "see-through airplane" in step.kind.goal_text(step, "en")
    assert "průhledného letadla" in step.kind.goal_text(step, "cs")
