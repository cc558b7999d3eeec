"""The chapter-4 lessons: every exercise solvable and not solved at the start, and every answer
worked out again here with independent oracles (scipy.spatial.transform, PyGLM), so a lesson
cannot drift away from the mathematics."""

from __future__ import annotations

import math
import re

import numpy as np
import pytest
from pyglm import glm
from scipy.spatial.transform import Rotation, Slerp

from state.lessons import LANGUAGES, SHIPPED_LESSONS_DIR, check_step, load_lesson
from state.lessons.answers import answer_text
from transforms.opcount import operation_table

CHAPTER_4 = ("quaternion-algebra", "quaternion-rotations", "quaternion-costs-and-slerp", "arcball")


def lesson(id_):
    return load_lesson(SHIPPED_LESSONS_DIR / f"{id_}.toml")


def exercises():
    return [
        pytest.param(les, step, id=f"{les.id}-{step.index}")
        for les in map(lesson, CHAPTER_4)
        for step in les.exercises
    ]


def scipy_rot(q) -> Rotation:
    w, x, y, z = q
    return Rotation.from_quat([x, y, z, w])  # scipy's order is (x, y, z, w)


def wxyz(r: Rotation) -> np.ndarray:
    x, y, z, w = r.as_quat()
    return np.array([w, x, y, z])


def glm4(q) -> np.ndarray:
    return np.array([q.w, q.x, q.y, q.z])


def test_chapter_4_has_enough_exercises_in_both_languages():
    steps = [p.values[1] for p in exercises()]
    assert len(steps) >= 14
    assert sum(s.lab == "quaternion" for s in steps) >= 14
    kinds = {("typed" if s.exercise.typed else "lab") for s in steps}
    assert kinds == {"typed", "lab"}
    for les in map(lesson, CHAPTER_4):
        assert les.chapter == 4


@pytest.mark.parametrize("les, step", exercises())
def test_solution_solves_and_the_start_does_not(les, step):
    ex = step.exercise
    assert ex.hints, "every exercise has hints"
    if ex.typed:
        for lang in LANGUAGES:
            assert check_step(step, answer_text(ex.answer, lang)).solved
        assert not check_step(
            step, "(0, 0, 0, 0)" if ex.answer.kind == "quaternion" else "0"
        ).solved
        return
    assert check_step(step, ex.solution_work).solved, check_step(step, ex.solution_work).message(
        "en"
    )
    start = check_step(step, step.kind.initial_work(step.state))
    assert not start.solved
    for lang in LANGUAGES:
        assert start.message(lang)
    text = step.kind.work_to_text(ex.solution_work)
    assert step.kind.work_from_text(text, step) == ex.solution_work


def find(les_id: str, title_en: str):
    for step in lesson(les_id).steps:
        if step.title is not None and step.title("en") == title_en:
            return step
    raise AssertionError(f"{les_id} has no step {title_en!r}")


def answer(step):
    return np.array(step.exercise.answer.values, dtype=float)


# ---- the answers, worked out again ----------------------------------------------------------


def test_q_of_120_degrees_about_the_diagonal():
    step = find("quaternion-rotations", "Exercise: the quaternion of a turn about the diagonal")
    expected = wxyz(Rotation.from_rotvec(np.radians(120) * np.ones(3) / math.sqrt(3)))
    np.testing.assert_allclose(answer(step)[0], expected, atol=1e-12)
    np.testing.assert_allclose(
        glm4(glm.angleAxis(math.radians(120), glm.normalize(glm.dvec3(1, 1, 1)))),
        expected,
        atol=1e-12,
    )
    assert check_step(step, "-0.5, -0.5, -0.5, -0.5").key == "negated"


def test_rotate_1_2_3_by_half_1_1_1_1():
    step = find("quaternion-rotations", "Exercise: rotate a vector")
    expected = scipy_rot([0.5, 0.5, 0.5, 0.5]).apply([1, 2, 3])
    np.testing.assert_allclose(answer(step)[0], expected, atol=1e-12)
    g = glm.dquat(0.5, 0.5, 0.5, 0.5) * glm.dvec3(1, 2, 3)
    np.testing.assert_allclose(answer(step)[0], list(g), atol=1e-12)


def test_the_matrix_of_half_1_1_1_1():
    step = find("quaternion-rotations", "Exercise: the matrix of a quaternion")
    m = glm.mat3_cast(glm.dquat(0.5, 0.5, 0.5, 0.5))
    rows = [[m[c][r] for c in range(3)] for r in range(3)]  # glm is column-major
    np.testing.assert_allclose(answer(step).ravel(), np.ravel(rows), atol=1e-12)
    np.testing.assert_allclose(answer(step).reshape(3, 3), [[0, 0, 1], [1, 0, 0], [0, 1, 0]])


def test_the_slides_matrix_is_the_rotation_of_the_conjugate():
    step = find("quaternion-rotations", "Find the mistake on the slide: R(q)")
    w, x, y, z = math.sqrt(0.5), 0.0, 0.0, math.sqrt(0.5)
    slide = np.array(
        [
            [1 - 2 * y * y - 2 * z * z, 2 * x * y + 2 * w * z, 2 * x * z - 2 * w * y],
            [2 * x * y - 2 * w * z, 1 - 2 * x * x - 2 * z * z, 2 * y * z + 2 * w * x],
            [2 * x * z + 2 * w * y, 2 * y * z - 2 * w * x, 1 - 2 * x * x - 2 * y * y],
        ]
    )
    typed = answer(step)[0]
    np.testing.assert_allclose(scipy_rot(typed).as_matrix(), slide, atol=1e-12)
    assert "2xy+2wz" in step.text("cs") and "2xy+2wz" in step.text("en")
    after = lesson("quaternion-rotations").step(step.index + 1)
    assert after.exercise is None and "R(q\\*)" in after.text("en")


def test_the_other_quaternion_of_a_rotation():
    step = find("quaternion-rotations", "Exercise: the other quaternion")
    q = np.array([0.5, 0.5, 0.5, 0.5])
    np.testing.assert_allclose(
        scipy_rot(answer(step)[0]).as_matrix(), scipy_rot(q).as_matrix(), atol=1e-12
    )
    assert check_step(step, "1/2 (1, 1, 1, 1)").key == "negated"


def test_first_about_z_then_about_x():
    step = find("quaternion-rotations", "Exercise: first about z, then about x")
    r = Rotation.from_rotvec([math.pi / 2, 0, 0]) * Rotation.from_rotvec([0, 0, math.pi / 2])
    goal = np.array(step.exercise.goal.orientation)
    np.testing.assert_allclose(abs(goal @ wxyz(r)), 1.0, atol=1e-12)
    # The other order is not accepted.
    wrong = wxyz(
        Rotation.from_rotvec([0, 0, math.pi / 2]) * Rotation.from_rotvec([math.pi / 2, 0, 0])
    )
    work = step.kind.work_from_text("orientation = Q(" + ", ".join(map(str, wrong)) + ")", step)
    assert not check_step(step, work).solved


def test_find_the_rotation_x_to_z():
    step = find("quaternion-rotations", "Exercise: find the rotation")
    sol = step.exercise.solution_work
    assert sol.q == "R(-90, 0, 1, 0)"
    np.testing.assert_allclose(
        Rotation.from_euler("y", -90, degrees=True).apply([1, 0, 0]),
        step.exercise.goal.vector,
        atol=1e-12,
    )
    work = step.kind.work_from_text("q = Q(sqrt(2)/2, 0, -sqrt(2)/2, 0)", step)
    assert check_step(step, work).key == "missing_name"  # right, but without R


def test_90_degrees_about_z_with_numbers_only():
    step = find("quaternion-rotations", "Exercise: a quaternion from numbers only")
    expected = wxyz(Rotation.from_euler("z", 90, degrees=True))
    np.testing.assert_allclose(step.exercise.goal.quaternion, expected, atol=1e-12)
    for typed, key in (
        ("q = R(90, 0, 0, 1)", "forbidden_name"),
        ("q = Q(1, 0, 0, 1)", "not_unit"),
        ("q = Q(sqrt(2)/2, 0, 0, -sqrt(2)/2)", "conjugate"),
        ("q = Q(-sqrt(2)/2, 0, 0, -sqrt(2)/2)", "negated"),
    ):
        assert check_step(step, step.kind.work_from_text(typed, step)).key == key, typed


def test_the_algebra_answers():
    les = "quaternion-algebra"
    step = find(les, "Exercise: a product of two quaternions")
    np.testing.assert_allclose(answer(step)[0], glm4(glm.dquat(1, 1, 0, 0) * glm.dquat(1, 0, 1, 0)))
    step = find(les, "Find the mistake on the slide: q·q*")
    q = glm.dquat(1, 1, 1, 1)
    np.testing.assert_allclose(answer(step).ravel(), [(q * glm.conjugate(q)).w])
    assert "q\\*q = qq\\* = 1" in step.text("cs")  # escaped: Markdown would make it italic
    step = find(les, "Exercise: the inverse without inv()")
    np.testing.assert_allclose(step.exercise.goal.quaternion, glm4(glm.inverse(q)))
    for typed, key in (
        ("r = inv(q)", "forbidden_name"),
        ("r = conj(q)", "not_unit"),
        # QA: the answer's numbers were accepted where the step asks to compute with q.
        ("r = Q(0.25, -0.25, -0.25, -0.25)", "forbidden_name"),
        ("r = 0.25 - 0.25*i - 0.25*j - 0.25*k", "forbidden_name"),
        ("r = 0.25 * conj(Q(1, 1, 1, 1))", "forbidden_name"),
    ):
        assert check_step(step, step.kind.work_from_text(typed, step)).key == key, typed
    for typed in ("r = conj(q) / 4", "r = conj(q) / norm(q)**2", "r = conj(q) / (q * conj(q))"):
        assert check_step(step, step.kind.work_from_text(typed, step)).solved, typed
    step = find(les, "Exercise: a product of −1")
    assert check_step(step, step.kind.work_from_text("q = k * j * i", step)).key == "negated"
    assert check_step(step, step.kind.work_from_text("q = -1", step)).key == "wrong_factors"
    assert check_step(step, step.kind.work_from_text("q = i*j*k", step)).solved
    assert check_step(step, step.kind.work_from_text("q = (k * i) * j", step)).solved
    # QA: "each of i, j, k exactly once" accepted a sign or more factors.
    for cheat in ("q = -(k*j*i)", "q = i*j*k*i*i*-1", "q = i*j*k*1", "q = -1*k*j*i"):
        result = check_step(step, step.kind.work_from_text(cheat, step))
        assert not result.solved and result.key == "wrong_factors", cheat
    step = find(les, "Exercise: how many numbers")
    assert answer(step).ravel().tolist() == [9, 4, 3]


def test_the_complex_numbers():
    step = find("quaternion-algebra", "Exercise: find the multiplier")
    assert (2 + 1j) * (1 + 1j) == 1 + 3j
    np.testing.assert_allclose(step.exercise.goal.complex, [1, 3])
    bad = step.kind.work_from_text("z = 1; w = 1 + 3i", step)
    assert check_step(step, bad).key == "changed_input"
    blocks = find("quaternion-algebra", "Exercise: the multiplication as 2D blocks")
    w = 1 + 1j
    m = np.array([[w.real, -w.imag, 0], [w.imag, w.real, 0], [0, 0, 1]])
    np.testing.assert_allclose(blocks.exercise.goal.matrix, m)
    np.testing.assert_allclose(m[:2, :2] @ [2, 1], [1, 3])
    np.testing.assert_allclose(blocks.exercise.solution_stack.matrix, m, atol=1e-12)


def test_the_operation_counts_are_the_measured_ones():
    rows = {r.key: r for r in operation_table()}
    step = find("quaternion-costs-and-slerp", "Exercise: rotating a vector through the matrix")
    via = rows["rotate_via_matrix"]
    assert answer(step).ravel().tolist() == [via.muls, via.adds] == [21, 18]
    step = find("quaternion-costs-and-slerp", "Exercise: composing rotations")
    m, q = rows["compose_matrices"], rows["compose_quaternions"]
    assert answer(step).ravel().tolist() == [m.muls, m.adds, q.muls, q.adds] == [27, 18, 16, 12]


def test_the_slerp_exercises():
    les = "quaternion-costs-and-slerp"
    step = find(les, "Exercise: a third of the way")
    t = step.exercise.goal.t
    key = Rotation.from_euler("z", 120, degrees=True)
    mid = Slerp([0, 1], Rotation.concatenate([Rotation.identity(), key]))(t)
    assert math.isclose(mid.magnitude(), math.radians(40), rel_tol=1e-9)
    step = find(les, "Exercise: the short way and the long way")
    want = step.exercise.goal.quaternion  # halfway along the 240° way: 120° about z
    np.testing.assert_allclose(want, wxyz(Rotation.from_euler("z", 120, degrees=True)), atol=1e-12)
    # scipy's Slerp takes the short way: the long way's halfway point is not its answer.
    short = Slerp(
        [0, 1],
        Rotation.concatenate([Rotation.identity(), Rotation.from_euler("z", 240, degrees=True)]),
    )(0.5)
    assert math.isclose(short.magnitude(), math.radians(60), rel_tol=1e-9)
    assert not check_step(step, step.kind.initial_work(step.state)).solved
    step = find(les, "Exercise: where SLERP and nlerp meet")
    assert step.exercise.goal.t == 0.5
    step = lesson("quaternion-algebra").step(3)  # the matrix lerp collapses
    q1 = Rotation.from_euler("z", 180, degrees=True).as_matrix()
    assert abs(np.linalg.det(0.5 * np.eye(3) + 0.5 * q1)) < 1e-12
    assert step.exercise.goal.t == 0.5


def test_the_arcball_exercises():
    les = "arcball"
    step = find(les, "Exercise: from the centre to the rim")
    assert answer(step).ravel().tolist() == [180]
    step = find(les, "Exercise: from rim to rim")
    p0 = np.array([1.0, 0.0, 0.0])
    p1 = -p0
    np.testing.assert_allclose(answer(step)[0], [p0 @ p1, *np.cross(p0, p1)])
    assert check_step(step, "(1, 0, 0, 0)").key == "negated"
    step = find(les, "Exercise: nose towards you")
    r = Rotation.from_euler("y", -90, degrees=True)
    np.testing.assert_allclose(r.apply([1, 0, 0]), [0, 0, 1], atol=1e-12)
    near = step.kind.work_from_text("orientation = R(-85, 0, 1, 0)", step)
    assert check_step(step, near).solved  # a mouse is a few degrees off
    far = step.kind.work_from_text("orientation = R(-60, 0, 1, 0)", step)
    assert check_step(step, far).key == "too_far"
    step = find(les, "Exercise: upside down, constrained to an axis")
    r = Rotation.from_euler("x", 180, degrees=True)
    np.testing.assert_allclose(r.apply([[1, 0, 0], [0, 0, 1]]), [[1, 0, 0], [0, 0, -1]], atol=1e-12)
    wrong = step.kind.work_from_text("orientation = R(180, 0, 1, 0)", step)  # nose turned back
    assert not check_step(step, wrong).solved


# ---- what the student reads ------------------------------------------------------------------


def _texts(les):
    """Every Markdown text of a lesson: its summary, the steps' texts and hints."""
    yield "summary", les.summary
    for step in les.steps:
        yield f"step {step.index}", step.text
        for i, hint in enumerate(step.exercise.hints if step.exercise else (), 1):
            yield f"step {step.index} hint {i}", hint


@pytest.mark.parametrize("les_id", CHAPTER_4)
def test_no_conjugate_star_turns_into_italics(qapp, les_id):
    # QA: the slide's "q*q = qq* = 1" rendered as "qq = qq = 1" with "q = qq" in italics.
    # Italics in a lesson are the slides' titles; no formula may be emphasised.
    from PySide6.QtGui import QTextDocument

    for where, text in _texts(lesson(les_id)):
        for lang in LANGUAGES:
            doc = QTextDocument()
            doc.setMarkdown(text(lang))
            block = doc.begin()
            while block.isValid():
                it = block.begin()
                while not it.atEnd():
                    frag = it.fragment()
                    if frag.isValid() and frag.charFormat().fontItalic():
                        shown = frag.text()
                        assert not any(c in shown for c in "=·|²"), (where, lang, shown)
                    it += 1
                block = block.next()
            source_stars = text(lang).count("\\*")
            assert doc.toPlainText().count("*") >= source_stars, (where, lang)
    # In the texts and hints every literal star is escaped (\\*) or in code: a star that is
    # neither bold (**…**) nor a slide's title in italics (*Title*) must not remain.
    for where, text in _texts(lesson(les_id)):
        if where == "summary":
            continue  # also a plain tooltip, where an escape would show; checked above
        for lang in LANGUAGES:
            rest = re.sub(r"```.*?```", "", text(lang), flags=re.S)
            rest = re.sub(r"`[^`]*`", "", rest).replace("\\*", "").replace("**", "")
            rest = re.sub(r"\*[A-ZÁČĎÉĚÍŇÓŘŠŤÚŮÝŽ0-9][^*=]*?\*", "", rest)
            assert "*" not in rest, (les_id, where, lang, rest)
    step = find("quaternion-algebra", "Find the mistake on the slide: q·q*")
    doc = QTextDocument()
    doc.setMarkdown(step.text("en"))
    assert "q*q = qq* = 1" in doc.toPlainText()


@pytest.mark.parametrize("les, step", exercises())
def test_no_goal_line_or_title_gives_the_answer_away(les, step):
    # QA: "Goal: t = 0.5", "q = (0.7071, 0, 0, 0.7071)", "r = (0.25, −0.25, …)", a step
    # titled "Exercise: 21 and 18": the goal says what to reach, never the number to find.
    ex = step.exercise
    for lang in LANGUAGES:
        title = step.title(lang) if step.title else ""
        goal = "" if ex.typed else step.kind.goal_text(step, lang)
        if ex.typed:
            values = [v for entry in ex.answer.values for v in entry]
        elif step.lab != "quaternion":
            continue  # the workbench's goals are its own
        else:
            g = ex.goal
            values = list(g.quaternion or ()) + ([g.t] if g.t is not None else [])
            values += list(g.orientation or ())
        for v in values:
            if v in (0, 1, -1, 0.5):  # too common to be the answer itself in words
                continue
            for shown in {f"{v:g}", f"{v:.4f}".rstrip("0"), f"{v:.3f}".rstrip("0")}:
                shown_cs = shown.replace(".", ",")
                for text in (title, goal):
                    assert shown not in text and shown_cs not in text, (lang, text, v)
        if (
            step.lab == "quaternion"
            and not ex.typed
            and (ex.goal.t, ex.goal.quaternion) != (None,) * 2
        ):
            assert ex.goal.text is not None, "say what to reach in words"


def test_typed_answers_are_named_so_the_goal_reads_well():
    # QA: "Type °, and press Enter", "Type R, q, 3D": each blank has a name the text defines.
    for les in map(lesson, CHAPTER_4):
        for step in les.exercises:
            if not step.exercise.typed:
                continue
            for label in step.exercise.answer.labels:
                assert any(ch.isalpha() for ch in label), (les.id, step.index, label)
                if len(step.exercise.answer.labels) > 1 and label not in ("v′",):
                    for lang in LANGUAGES:
                        assert f"**{label}**" in step.text(lang) or label.startswith("r"), (
                            les.id,
                            step.index,
                            label,
                        )


def test_the_classic_half_angle_mistake_is_explained():
    step = find("arcball", "Exercise: from the centre to the rim")
    result = check_step(step, "90")
    assert not result.solved and "half angle" in result.message("en")
    assert "poloviční úhel" in result.message("cs")


@pytest.mark.parametrize("les_id", CHAPTER_4)
def test_formulas_fit_the_lesson_pane(les_id):
    # QA: R(q) in rotations steps 11 and 13 needed scrolling sideways; a code block never
    # wraps, so its lines stay within about 50 characters (lessons/README.md).
    for step in lesson(les_id).steps:
        for lang in LANGUAGES:
            for block in re.findall(r"```(.*?)```", step.text(lang), re.S):
                for line in block.splitlines():
                    assert len(line) <= 50, (les_id, step.index, lang, line)


def test_kept_fields_are_named_as_the_lab_titles_them():
    # QA: "Keep key0, key1 as given." where the tab says "key 1 (t = 0)" and "key 2".
    kept = 0
    for les in map(lesson, CHAPTER_4):
        for step in les.exercises:
            if step.exercise.typed or not getattr(step.exercise.goal, "keep", ()):
                continue
            for lang in ("en", "cs"):
                text = step.kind.goal_text(step, lang)
                assert "key0" not in text and "key1" not in text, (les.id, step.index, text)
            kept += 1
    assert kept, "some step keeps fields"
