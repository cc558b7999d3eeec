"""The gimbal lab's state: the document's intents and undo, bad input, files, the 24 names,
the sympy matrix, the lesson kind's checks and feedback, the command line."""

import argparse
import json
import math
import re
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from scipy.spatial.transform import Rotation

from state import i18n
from state.gimbal import Gimbal, GimbalError, Pose, parse_euler
from state.gimbal.document import read_pose_dict
from state.gimbal.interaction import ObjectDrag, RingDrag, mouse_ray, pick
from state.gimbal.lab import apply_euler
from state.gimbal.scene import build_scene, ring_points_world
from state.labs import cli_lab, lab_info
from transforms import euler as E
from transforms import quaternion as Q

ROOT = Path(__file__).resolve().parents[2]
deg = np.radians


def scipy(seq, degrees):
    return Rotation.from_euler(seq, degrees, degrees=True).as_matrix()


def test_the_lab_is_registered_with_its_command_line():
    info = lab_info("gimbal")
    assert info.cli_options == ("euler",) and info.dim == 3
    assert info.panels == ("view", "angles", "lock", "matrix", "plot", "table")
    assert cli_lab(None, argparse.Namespace(euler="E(ZYX, 1, 2, 3)")) == "gimbal"
    with pytest.raises(ValueError, match="--stack does not apply to the lab gimbal"):
        cli_lab("gimbal", argparse.Namespace(stack="T(1, 2)"))


def test_angles_are_set_as_undo_steps_with_ring_labels():
    g = Gimbal()
    changes = []
    g.changed.connect(lambda: changes.append(1))
    g.set_angle(1, deg(30))
    assert g.undo_stack.undo_label == "Turn the middle ring"
    g.set_sequence("xyz")
    g.set_angle(0, deg(10))  # xyz: the first written angle is the inner ring's
    assert g.undo_stack.undo_label == "Turn the inner ring"
    g.set_angle(0, deg(10))  # no change, no step, no signal
    assert len(g.undo_stack) == 3 and len(changes) == 3
    g.undo_stack.undo()
    g.undo_stack.undo()
    assert g.pose == Pose("ZYX", (0.0, deg(30), 0.0))


def test_a_drag_is_one_undo_step():
    g = Gimbal()
    for v in range(1, 40):
        g.set_angle(2, deg(v), merge_key=("slider", 2, 1))
    g.end_drag()
    for v in range(1, 10):
        g.set_angle(0, deg(v), merge_key=("slider", 0, 2))
    assert len(g.undo_stack) == 2
    g.undo_stack.undo()
    assert g.angles == (0.0, 0.0, deg(39))


@settings(max_examples=80, deadline=None)
@given(
    st.sampled_from(E.SEQUENCES),
    st.sampled_from(E.SEQUENCES),
    st.tuples(*[st.floats(-179, 179)] * 3),
)
def test_changing_the_sequence_keeps_the_orientation(seq, new, angles):
    g = Gimbal()
    g.set_pose(seq, deg(angles))
    before = scipy(seq, angles)
    g.set_sequence(new)
    assert g.sequence == new
    np.testing.assert_allclose(scipy(new, np.degrees(g.angles)), before, atol=1e-9)
    g.set_frame("extrinsic" if new.isupper() else "intrinsic")
    assert g.sequence == new.swapcase()
    np.testing.assert_allclose(g.derived().matrix, before, atol=1e-9)


@pytest.mark.parametrize("bad", [math.nan, math.inf, -math.inf])
def test_nan_and_infinite_angles_keep_the_last_good_pose(bad):
    g = Gimbal()
    g.set_angles(deg([10, 20, 30]))
    with pytest.raises(GimbalError, match="angle 2 is not a finite number"):
        g.set_angle(1, bad)
    with pytest.raises(GimbalError, match="angle 3 is not a finite number"):
        g.set_angles([0, 0, bad])
    with pytest.raises(GimbalError, match="angle 1"):
        g.set_angle_text(0, "1e400")
    with pytest.raises(GimbalError, match="'nan' is not allowed: NaN and infinity"):
        g.set_euler_text("E(ZYX, nan, 1, 2)")
    assert g.angles == tuple(deg([10, 20, 30]))
    assert len(g.undo_stack) == 1


@pytest.mark.parametrize("bad", ["1e300", "1e20", "-36001", "1e6"])
def test_huge_angles_are_refused_everywhere_with_the_last_good_pose_kept(bad, tmp_path):
    from state import files
    from state.gimbal.document import MAX_ANGLE_DEG, GimbalSettings
    from state.lessons import SHIPPED_LESSONS_DIR, LessonError, load_lesson

    assert MAX_ANGLE_DEG == 36000
    g = Gimbal()
    g.set_angles(deg([10, 20, 30]))
    good = g.pose
    with pytest.raises(GimbalError, match=r"angle 2 is .*°; an angle may be at most 36000°"):
        g.set_angle_text(1, bad)
    with pytest.raises(GimbalError, match="angle 1 is"):
        g.set_angle(0, math.radians(float(bad)))
    with pytest.raises(GimbalError, match="angle 3 is"):
        g.set_euler_text(f"E(ZYX, 1, 2, {bad})")
    with pytest.raises(GimbalError, match="angle 2 is"):
        g.set_angles([0.0, math.radians(float(bad)), 0.0])
    i18n.set_language("cs")
    try:
        with pytest.raises(GimbalError, match="úhel 2 je"):
            g.set_angle_text(1, bad)
    finally:
        i18n.set_language("en")
    # The command line, a .tlab file and an autosave (what a restored session reads).
    with pytest.raises(ValueError, match=r"^bad --euler .*angle 1 is"):
        apply_euler(g, argparse.Namespace(euler=f"E(ZYX, {bad}, 0, 0)"))
    path = tmp_path / "big.tlab"
    document = {"sequence": "ZYX", "angles_deg": [0, float(bad), 0]}
    path.write_text(
        json.dumps({"format": "transformlab", "version": 2, "lab": "gimbal", "document": document})
    )
    with pytest.raises(ValueError, match="'angles_deg': angle 2 is"):
        files.open_document(path, "gimbal", g)
    files.write_autosave(tmp_path, {"gimbal": {"file": json.loads(path.read_text())}})
    ((entry, _where),) = files.autosave_entries(files.read_autosave(tmp_path)).values()
    with pytest.raises(ValueError, match="angle 2 is"):
        files.load_document(g, entry["document"], undoable=False)
    assert g.pose == good and len(g.undo_stack) == 1
    # Settings kept in QSettings (the plotted path's ends) and lesson files.
    with pytest.raises(ValueError, match="path_start"):
        GimbalSettings(path_start=(float(bad), 0.0, 0.0)).validated()
    text = (SHIPPED_LESSONS_DIR / "gimbal-lock.toml").read_text(encoding="utf-8")
    lesson = tmp_path / "gimbal-lock.toml"
    bad_text = text.replace('euler = "E(ZYX, 20, 10, 30)"', f'euler = "E(ZYX, 20, {bad}, 30)"')
    lesson.write_text(bad_text, encoding="utf-8")
    with pytest.raises(LessonError, match="state.euler: angle 2 is"):
        load_lesson(lesson)
    # Up to the limit it is a pose like any other.
    g.set_angle_text(0, "36000")
    assert math.degrees(g.angles[0]) == 36000


def test_unknown_sequences_are_refused_with_a_suggestion_in_both_languages():
    g = Gimbal()
    with pytest.raises(GimbalError) as info:
        g.set_sequence("ZYY")
    assert "unknown Euler sequence 'ZYY'" in info.value.en and "ZYX" in info.value.en
    assert "neznámá posloupnost" in info.value.cs
    with pytest.raises(GimbalError, match="did you mean ZYX"):
        g.set_sequence("zYx")
    with pytest.raises(GimbalError, match="did you mean"):
        g.set_euler_text("E(XYY, 1, 2, 3)")
    with pytest.raises(GimbalError, match="give Euler angles as E"):
        g.set_euler_text("T(1, 2, 3)")
    assert g.pose == Pose() and len(g.undo_stack) == 0
    i18n.set_language("cs")
    with pytest.raises(GimbalError, match="neznámá posloupnost"):
        g.set_sequence("ABC")


def test_expressions_in_the_fields():
    g = Gimbal()
    g.set_angle_text(0, "90/2")
    g.set_angle_text(1, "pi/4")
    g.set_angle_text(2, "-30deg")
    np.testing.assert_allclose(np.degrees(g.angles), [45, 45, -30])
    assert parse_euler("E(zxz, 10°, 20°, 30°)") == ("zxz", tuple(deg([10, 20, 30])))


def test_exactly_at_lock_the_extraction_is_defined_and_said():
    g = Gimbal()
    g.set_euler_text("E(ZYX, 40, 90, 10)")
    d = g.derived()
    assert d.locked and d.exactly_locked and d.lock_sign == -1  # only α − γ
    np.testing.assert_allclose(d.extraction.degrees, [30, 90, 0], atol=1e-9)
    g.set_angle(1, deg(89.5))
    d = g.derived()
    assert d.locked and not d.exactly_locked  # within the 1° the student sees
    g.update_settings(lock_tolerance=0.1)
    assert not g.derived().locked and g.derived().near_lock
    assert len(g.undo_stack) == 2  # settings are no undo step


def test_orientation_from_the_arcball_sets_principal_angles():
    g = Gimbal()
    q = Q.from_axis_angle((1, 2, 3), 2.0)
    g.set_orientation(q, merge_key=("airplane drag", 1))
    np.testing.assert_allclose(g.derived().matrix, Q.to_matrix(q), atol=1e-12)
    a = g.angles
    assert -math.pi / 2 <= a[1] <= math.pi / 2
    with pytest.raises(GimbalError, match="component"):
        g.set_orientation([math.nan, 0, 0, 1])


def test_the_24_names_agree_with_scipy():
    g = Gimbal()
    g.set_euler_text("E(ZYX, 40, 30, 10)")
    rows = g.derived().names
    assert [r.sequence for r in rows] == list(E.SEQUENCES)
    R = scipy("ZYX", [40, 30, 10])
    for row in rows:
        np.testing.assert_allclose(Rotation.from_euler(row.sequence, row.angles).as_matrix(), R,
                                   atol=1e-9)  # fmt: skip
        np.testing.assert_allclose(Rotation.from_euler(row.sequence, row.other).as_matrix(), R,
                                   atol=1e-9)  # fmt: skip
        np.testing.assert_allclose(row.angles, Rotation.from_matrix(R).as_euler(row.sequence),
                                   atol=1e-9)  # fmt: skip


def test_files_round_trip_and_bad_files_name_the_key():
    g = Gimbal()
    g.set_euler_text("E(zxz, 10, 20, 30)")
    data = g.to_dict()
    assert data == {"sequence": "zxz", "angles_deg": pytest.approx([10, 20, 30])}
    h = Gimbal()
    h.load_dict(data)
    assert h.pose.sequence == "zxz" and np.allclose(h.angles, g.angles)
    h.undo_stack.undo()
    assert h.pose == Pose()
    for bad, match in (
        ({"sequence": "ZZZ"}, "'sequence'"),
        ({"angles_deg": [1, 2]}, "'angles_deg'"),
        ({"angles_deg": [1, 2, float("nan")]}, "'angles_deg': angle 3"),
        ({"angle": [1, 2, 3]}, "unknown keys"),
        ([], "JSON object"),
    ):
        with pytest.raises(ValueError, match=match):
            read_pose_dict(bad)


def test_the_command_line_state():
    g = Gimbal()
    apply_euler(g, argparse.Namespace(euler="E(ZYX, 40, 90, 10)"))
    assert g.pose.text() == "E(ZYX, 40°, 90°, 10°)"
    with pytest.raises(ValueError, match=r"^bad --euler 'E\(ZYQ, 1, 2, 3\)': column 3: unknown"):
        apply_euler(g, argparse.Namespace(euler="E(ZYQ, 1, 2, 3)"))
    assert g.pose.text() == "E(ZYX, 40°, 90°, 10°)"


@pytest.mark.parametrize("seq", ["ZYX", "xyz", "ZXZ", "yzy"])
def test_compose_and_the_lab_agree(seq):
    text = f"E({seq}, 40, 90, 10)" if seq[0].upper() != seq[2].upper() else f"E({seq}, 40, 0, 10)"
    out = subprocess.run(
        [sys.executable, str(ROOT / "app.py"), "compose", text, "--euler", seq, "--format", "json"],
        capture_output=True,
        text=True,
        cwd=ROOT,
        check=True,
    ).stdout
    import json

    composed = json.loads(out)["euler"]
    g = Gimbal()
    g.set_euler_text(text)
    d = g.derived()
    np.testing.assert_allclose(composed["angles_deg"], d.extraction.degrees, atol=1e-9)
    assert composed["locked"] == d.exactly_locked is True


def test_the_scene_puts_rings_where_the_frames_say():
    g = Gimbal()
    g.set_euler_text("E(ZYX, 40, 30, 10)")
    d = g.derived()
    scene = build_scene(d)
    np.testing.assert_allclose(scene.airplane[:3, :3], d.matrix, atol=1e-12)
    for k in range(3):
        pts = ring_points_world(d, k, 24)
        assert np.allclose(np.linalg.norm(pts, axis=1), [1.55, 1.3, 1.05][k])
        # each ring holds its own pivot axis
        axis = d.axes[k]
        assert np.abs(pts @ axis).max() == pytest.approx([1.55, 1.3, 1.05][k], rel=1e-3)
    assert scene.axis_letters == "ZYX"


def test_the_mouse_picks_rings_and_turns_them():
    from state.camera import Camera

    g = Gimbal()
    g.set_euler_text("E(ZYX, 40, 30, 10)")
    d = g.derived()
    cam = Camera.preset("isometric", distance=7.0)
    w, h = 600, 400
    for k in range(3):
        # a point of ring k that no other ring hides
        pts = cam.project(ring_points_world(d, k, 96), w, h)
        others = [cam.project(ring_points_world(d, j, 96), w, h) for j in range(3) if j != k]
        best = max(pts, key=lambda p: min(np.linalg.norm(o - p, axis=1).min() for o in others))
        hit = pick(d, cam, w, h, *best)
        assert hit == ("ring", k)
    centre = cam.project([0, 0, 0], w, h)
    assert pick(d, cam, w, h, *centre) == ("airplane", None)
    assert pick(d, cam, w, h, 2, 2) is None
    origin, direction = mouse_ray(cam, w, h, *centre)
    np.testing.assert_allclose(direction, cam.forward, atol=1e-9)
    # turning the outer ring: a quarter turn of the pointer round its axis (z, seen from above)
    top = Camera.preset("top", distance=7.0)
    drag = RingDrag(d, 0, top, w, h, *top.project([1.55, 0, 0], w, h))
    value = drag.move(*top.project([0, 1.55, 0], w, h))
    assert math.degrees(value) == pytest.approx(40 + 90, abs=1e-6)
    q0 = d.quaternion
    obj = ObjectDrag(q0, cam, w, h, 300, 200)
    np.testing.assert_allclose(obj.move(300, 200), q0, atol=1e-12)
    moved = obj.move(360, 200)
    assert math.degrees(2 * math.acos(min(1, abs(float(moved @ q0))))) > 10


def test_the_symbolic_matrix_is_the_numeric_one():
    sympy = pytest.importorskip("sympy")
    from state.gimbal import symbolic

    rng = np.random.default_rng(7)
    for seq in E.SEQUENCES:
        r, syms = symbolic.product(seq)
        values = rng.uniform(-3, 3, 3)
        numeric = np.array(r.subs(dict(zip(syms, values))).evalf(), dtype=float)
        np.testing.assert_allclose(numeric, E.euler_to_matrix(seq, values), atol=1e-12)
    m = symbolic.symbolic_matrix("ZYX")
    assert m.entries[2] == ("−sβ", "cβ·sγ", "cβ·cγ") and m.combination is None
    assert "\\begin{pmatrix}" in m.latex
    for seq in ("ZYX", "xyz", "ZXZ", "yxy"):
        tb = E.is_tait_bryan(seq)
        for pole in (math.pi / 2, -math.pi / 2) if tb else (0.0, math.pi):
            lock = symbolic.symbolic_matrix(seq, pole)
            from transforms.gimbal import lock_combination

            sign = lock_combination(seq, pole)
            assert lock.combination == ("α + γ" if sign > 0 else "α − γ")
            r, (a, b, c) = symbolic.product(seq, pole)
            # depends only on α ± γ: shifting α by t and γ by ∓t changes nothing
            t = sympy.Symbol("t")
            shifted = r.subs({a: a + t, c: c - sign * t}, simultaneous=True)
            assert all(sympy.simplify(e) == 0 for e in (shifted - r))
            assert all("β" not in e for row in lock.entries for e in row)
    assert symbolic.cached_result("ZYX") is m
    with pytest.raises(ValueError, match="not a gimbal-lock pole"):
        symbolic.symbolic_matrix("ZYX", 0.3)


def _evaluate_entry(text: str, alpha: float, beta: float, gamma: float) -> float:
    """A shown entry ("cα·sβ·cγ + sα·sγ", "−sin(α − γ)", "0") as a number: its own reading,
    independent of sympy."""
    names = {"α": alpha, "β": beta, "γ": gamma}
    expr = text.replace("−", "-").replace("·", "*")
    expr = re.sub(r"(sin|cos)\(([^)]*)\)", lambda m: f"math.{m[1]}({m[2]})", expr)
    expr = re.sub(
        r"([cs])([αβγ])", lambda m: f"math.{'cos' if m[1] == 'c' else 'sin'}({m[2]})", expr
    )
    for greek, value in names.items():
        expr = expr.replace(greek, f"({float(value)!r})")
    return float(eval(expr, {"math": math}))  # noqa: S307 - a test's own arithmetic


def test_the_shipped_symbolic_table_names_every_matrix_rightly():
    """All 72 shipped answers, read as arithmetic, are the numeric matrices; the lock forms
    depend only on the combination they name (shifting α by t and γ by ∓t changes nothing)."""
    from state.gimbal import symbolic
    from transforms.gimbal import lock_combination

    rows = json.loads(symbolic.TABLE.read_text(encoding="utf-8"))
    keys = {(r["sequence"], None if r["pole"] is None else round(r["pole"], 9)) for r in rows}
    expected = {(seq, None) for seq in E.SEQUENCES}
    expected |= {(seq, round(p, 9)) for seq in E.SEQUENCES for p in symbolic.poles(seq)}
    assert keys == expected and len(rows) == 72
    rng = np.random.default_rng(11)
    for row in rows:
        seq = row["sequence"]
        for _ in range(3):
            a, b, c = rng.uniform(-3, 3, 3)
            if row["pole"] is not None:
                b = row["pole"]
            shown = np.array([[_evaluate_entry(e, a, b, c) for e in r] for r in row["entries"]])
            np.testing.assert_allclose(shown, E.euler_to_matrix(seq, [a, b, c]), atol=1e-12)
            if row["pole"] is not None:
                sign = lock_combination(seq, row["pole"])
                assert row["combination"] == ("α + γ" if sign > 0 else "α − γ")
                assert all("β" not in e for r in row["entries"] for e in r)
                t = rng.uniform(-2, 2)
                moved = E.euler_to_matrix(seq, [a + t, b, c - sign * t])
                np.testing.assert_allclose(shown, moved, atol=1e-12)
        assert "pmatrix" in row["latex"]


def test_the_shipped_symbolic_table_is_what_sympy_says():
    pytest.importorskip("sympy")
    from state.gimbal import symbolic

    rng = np.random.default_rng(5)
    for seq in ("ZYX", "xzy", "YXY", "zxz"):
        for pole in (None, *symbolic.poles(seq)):
            shipped, fresh = symbolic.cached_result(seq, pole), symbolic.compute(seq, pole)
            assert shipped is not None and shipped.combination == fresh.combination
            a, b, c = rng.uniform(-3, 3, 3)
            b = b if pole is None else pole
            for r in range(3):
                for k in range(3):
                    assert _evaluate_entry(shipped.entries[r][k], a, b, c) == pytest.approx(
                        _evaluate_entry(fresh.entries[r][k], a, b, c), abs=1e-12
                    )


def test_the_lab_shows_symbols_at_once_and_never_waits_for_sympy():
    code = (
        f"import sys; sys.path.insert(0, {str(ROOT)!r});"
        "from state.gimbal import symbolic;"
        "m = symbolic.symbolic_matrix('zxz', 0.0);"
        "print(m.combination, 'sympy' in sys.modules)"
    )
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert out.stdout.split() == ["α", "+", "γ", "False"]


def test_sympy_is_not_imported_by_the_app_s_start():
    code = (
        f"import sys; sys.path.insert(0, {str(ROOT)!r}); import state.labs as L; L.labs();"
        "import state.gimbal.lab, state.gimbal.lesson, state.gimbal.scene;"
        "print('sympy' in sys.modules)"
    )
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert out.stdout.strip() == "False"


def test_the_gimbal_state_imports_no_other_lab():
    import ast

    for path in (ROOT / "state" / "gimbal").glob("*.py"):
        tree = ast.parse(path.read_text(encoding="utf-8"))
        for node in ast.walk(tree):
            names = []
            if isinstance(node, ast.Import):
                names = [a.name for a in node.names]
            elif isinstance(node, ast.ImportFrom):
                names = [node.module or ""]
            for name in names:
                assert not name.startswith(("state.workbench", "state.quaternion", "widgets")), (
                    path.name,
                    name,
                )
    for path in (ROOT / "widgets" / "gimbal").glob("*.py"):
        text = path.read_text(encoding="utf-8")
        assert "widgets.workbench" not in text and "widgets.quaternion" not in text, path.name
        assert "import sympy" not in text, path.name


def test_labels_are_placed_off_the_rings_and_apart():
    from state.gimbal.scene import place_labels

    # A ring (a circle of radius 100 about (200, 150)) and three labels anchored on it.
    t = np.linspace(0, 2 * math.pi, 90, endpoint=False)
    ring = np.stack([200 + 100 * np.cos(t), 150 + 100 * np.sin(t)], axis=1)
    anchors = ring[[0, 2, 45]]  # two of them close together
    sizes = [(70, 16)] * 3
    boxes = place_labels(anchors, sizes, (200, 150), ring, (400, 300), gap=5.0)
    for x0, y0, x1, y1 in boxes:
        assert 0 <= x0 < x1 <= 400 and 0 <= y0 < y1 <= 300
        inside = (ring[:, 0] > x0 - 5) & (ring[:, 0] < x1 + 5)
        inside &= (ring[:, 1] > y0 - 5) & (ring[:, 1] < y1 + 5)
        assert not inside.any()
    for i in range(3):
        for j in range(i):
            a, b = boxes[i], boxes[j]
            assert a[0] >= b[2] or b[0] >= a[2] or a[1] >= b[3] or b[1] >= a[3]
    # A label that is still free where it was stays there (no hopping while the ring turns).
    again = place_labels(anchors, sizes, (200, 150), ring, (400, 300), gap=5.0,
                         keep=boxes[:, :2] - anchors)  # fmt: skip
    np.testing.assert_allclose(again, boxes)
