"""The 3D workbench's state: the same document in space, the seven factors in the stack, the
axis the view draws, the normals both ways, the camera it fits, the 3D lesson kind."""

from __future__ import annotations

import argparse
import math

import numpy as np
import pytest
from scipy.spatial.transform import Rotation

from state import i18n
from state.camera import Camera
from state.labs import cli_lab, lab_info
from state.notation import NotationError, parse_stack
from state.workbench import Workbench
from state.workbench.document import face_normal
from state.workbench.shapes import SHAPES_3D, get_shape
from state.workbench.view3d import content_points, fitted_camera, frame_segments, project_ok
from transforms import meshes


@pytest.fixture
def wb():
    return Workbench(3)


def test_the_3d_lab_is_registered_with_its_options():
    info = lab_info("workbench3d")
    assert info.dim == 3 and info.needs_opengl
    assert info.cli_options == ("stack", "shape")
    assert info.widget == "widgets.workbench.lab:QtWorkbenchLab"
    doc = info.new_document()
    assert doc.dim == 3 and doc.shape.name == "cube"
    assert not lab_info("workbench2d").needs_opengl


def test_a_3d_stack_on_the_command_line_opens_the_3d_workbench():
    args = argparse.Namespace(stack="T(1, 2, 3)", shape=None)
    assert cli_lab(None, args) == "workbench3d"
    assert cli_lab(None, argparse.Namespace(stack="T(1, 2)", shape=None)) == "workbench2d"
    assert cli_lab("workbench3d", argparse.Namespace(stack="Rx(30)", shape="letter_f"))
    with pytest.raises(ValueError, match="unknown --shape 'triangle'"):
        lab_info("workbench3d").apply_cli(Workbench(3), argparse.Namespace(shape="triangle"))


def test_shapes_of_the_3d_workbench():
    assert set(SHAPES_3D) == {"cube", "letter_f", "airplane", "axis_points"}
    cube = get_shape("cube", 3)
    np.testing.assert_array_equal(cube.vertices, meshes.unit_cube().vertices)
    f = get_shape("letter_f", 3)
    np.testing.assert_array_equal(f.vertices, meshes.letter_f().vertices)
    lo, hi = meshes.airplane().bounds()
    plane = get_shape("airplane", 3).vertices
    assert np.all(plane >= lo - 1e-9) and np.all(plane <= hi + 1e-9)
    assert plane[0][0] == pytest.approx(0.8)  # the nose points along +x
    assert plane[2][1] > 0.8  # the left wing along +y
    assert get_shape("axis_points", 3).mesh is None
    for shape in SHAPES_3D.values():
        for face in shape.faces:
            assert np.linalg.norm(face.normal) == pytest.approx(1)
            assert face.title("cs") and face.title("en") != face.title("cs")


def test_every_cube_face_is_a_face_of_the_mesh():
    mesh = meshes.unit_cube()
    normals = mesh.face_normals()
    for face in get_shape("cube", 3).faces:
        group = mesh.group_faces(face.name)
        np.testing.assert_allclose(normals[group], [face.normal] * len(group), atol=1e-12)


def test_expand_and_collapse_in_the_document_are_undo_steps(wb):
    wb.set_stack_text("T(1, 0, 0) R(120deg, 1, 1, 1, 1, 2, 3)")
    assert wb.expandable(0) and not wb.expandable(1)
    assert len(wb.expansion(0)) == 7
    assert wb.expand_block(0)
    assert len(wb.stack.blocks) == 8
    assert wb.undo_stack.undo_label == "Expand rotation"
    assert wb.collapse_start(3) == 0 and wb.collapse_start(7) is None
    assert wb.collapse_blocks(5)
    assert wb.stack.to_text() == "T(1, 0, 0) R(120deg, 1, 1, 1, 1, 2, 3)"
    wb.undo_stack.undo()
    assert len(wb.stack.blocks) == 8
    wb.undo_stack.undo()
    assert wb.stack.to_text() == "T(1, 0, 0) R(120deg, 1, 1, 1, 1, 2, 3)"


def test_collapse_remembers_the_axis_as_typed(wb):
    wb.set_stack_text("R(60deg, sqrt(3), sqrt(3), sqrt(3))")
    wb.expand_block(0)
    wb.collapse_blocks(0)
    assert wb.stack.to_text() == "R(60deg, sqrt(3), sqrt(3), sqrt(3))"
    # Factors typed by hand collapse too, to the direction read back from α and β.
    wb.set_stack_text(
        "Rx(-45deg)^-1 Rz(-54.7356103172deg)^-1 Rx(60deg) Rz(-54.7356103172deg) Rx(-45deg)"
    )
    assert wb.collapse_blocks(2)
    assert wb.stack.to_text() == "R(60deg, 1, 1, 1)"


def test_euler_angles_and_quaternions_expand(wb):
    wb.set_stack_text("E(ZYX, 30deg, 20deg, 10deg)")
    wb.expand_block(0)
    assert wb.stack.to_text() == "Rz(30deg) Ry(20deg) Rx(10deg)"
    assert wb.undo_stack.undo_label == "Expand Euler angles"
    # The document remembers what it expanded, so these three collapse back; in a document
    # that did not expand them, three rotations could be anything and stay as they are.
    assert wb.collapse_blocks(1) and wb.stack.to_text() == "E(ZYX, 30deg, 20deg, 10deg)"
    other = Workbench(3)
    other.set_stack_text("Rz(30deg) Ry(20deg) Rx(10deg)")
    assert other.collapse_start(0) is None
    wb.set_stack_text("Q(0, 0, 0, 1)")
    wb.expand_block(0)
    assert wb.stack.to_text() == "R(180deg, 0, 0, 1)"


def test_the_axis_rides_with_the_factors(wb):
    wb.set_stack_text("R(90deg, 0, 1, 0, 1, 0, 1)")
    (axis,) = wb.rotation_axes()
    np.testing.assert_allclose(axis.point, [1, 0, 1])
    np.testing.assert_allclose(axis.direction, [0, 1, 0])
    wb.expand_block(0)
    expected = {  # after k blocks: where P is and where the axis points
        1: ([0, 0, 0], [0, 1, 0]),  # T: P at the origin
        2: ([0, 0, 0], [0, 1, 0]),  # Rx(α = 0): already in the XY plane
        3: ([0, 0, 0], [1, 0, 0]),  # Rz(β): onto +x
        4: ([0, 0, 0], [1, 0, 0]),  # Rx(ω): turns about it
        5: ([0, 0, 0], [0, 1, 0]),
        6: ([0, 0, 0], [0, 1, 0]),
    }
    for k, (point, direction) in expected.items():
        wb.set_step(float(k))
        (axis,) = wb.rotation_axes()
        np.testing.assert_allclose(axis.point, point, atol=1e-12)
        np.testing.assert_allclose(axis.direction, direction, atol=1e-12)
        assert axis.active
    wb.set_step(None)
    (axis,) = wb.rotation_axes()
    np.testing.assert_allclose(axis.point, [1, 0, 1], atol=1e-12)
    assert not axis.active


def test_one_line_per_step(wb):
    wb.set_stack_text("R(90deg, 0, 1, 0, 1, 0, 1)")
    assert wb.step_note() == ""
    wb.set_step(0.5)
    assert "select it in the stack and press +" in wb.step_note()
    wb.set_step(None)
    wb.expand_block(0)
    # Everything applied: the last factor's line, and the run's formula under it.
    last, summary = wb.step_note().split("\n")
    assert last.startswith("T⁻¹: move P back to (1, 0, 1)")
    assert summary.startswith("T⁻¹·Rx(α)⁻¹·Rz(β)⁻¹·Rx(ω)·Rz(β)·Rx(α)·T: ω = 90°")
    notes = []
    for k in range(1, 8):
        wb.set_step(k - 0.5)
        notes.append(wb.step_note())
    assert notes[0].startswith("T: move the axis' point P = (1, 0, 1)")
    assert notes[1].startswith("Rx(α), α = 0°") and "XY plane" in notes[1]
    assert notes[2].startswith("Rz(β), β = −90°") and "+x" in notes[2]
    assert notes[3].startswith("Rx(ω), ω = 90°")
    assert notes[4].startswith("Rz(β)⁻¹") and notes[5].startswith("Rx(α)⁻¹")
    assert notes[6].startswith("T⁻¹: move P back to (1, 0, 1)")
    wb.update_settings(reading="moving")  # the written order: T⁻¹ comes first
    wb.set_step(0.5)
    assert wb.step_note().startswith("T⁻¹")
    i18n.set_language("cs")
    wb.update_settings(reading="fixed")
    assert wb.step_note().startswith("T: posunout bod osy P = (1; 0; 1)")


def test_stepping_with_the_keys_reaches_the_last_factors_line(wb):
    # The step-through's last position is "everything applied" (None): there, not only while
    # Play animates block 7, the student reads what T⁻¹ does.
    wb.set_stack_text("R(120deg, 1, 1, 1, 1, 2, 3)")
    wb.expand_block(0)
    seen = []
    for k in range(1, 8):
        wb.set_step(float(k) if k < 7 else None)
        seen.append(wb.step_note())
    assert seen[5].startswith("Rx(α)⁻¹")  # after block 6 of 7
    assert seen[6].startswith("T⁻¹: move P back to (1, 2, 3)")
    assert "α = −45°, β = −54.736°" in seen[6]
    assert all(note in wb.step_notes() for note in seen)
    i18n.set_language("cs")
    wb.set_step(None)
    assert "P = (1; 2; 3)" in wb.step_note() and "β = −54,736°" in wb.step_note()


def test_the_2d_document_has_no_3d_extras():
    wb = Workbench(2)
    wb.set_stack_text("R(90deg, 3, 2)")
    assert wb.rotation_axes() == [] and wb.step_note() == "" and wb.face_normal() is None


@pytest.mark.parametrize(
    "stack, n, wrong, right",
    [
        # The lecture's point: a shear keeps no right angles, (M⁻¹)ᵀ keeps them.
        ("ShX(1, 0)", (1, 0, 0), (1, 0, 0), (1, -1, 0)),
        ("S(2, 1, 1)", (1, 0, 0), (1, 0, 0), (1, 0, 0)),
        ("Rz(90deg)", (1, 0, 0), (0, 1, 0), (0, 1, 0)),
    ],
)
def test_normals_both_ways(stack, n, wrong, right):
    m = parse_stack(stack, 3).matrix
    face = next(f for f in get_shape("cube", 3).faces if f.normal == n)
    fn = face_normal(face, m)
    np.testing.assert_allclose(fn.wrong, np.array(wrong) / np.linalg.norm(wrong), atol=1e-12)
    np.testing.assert_allclose(fn.right, np.array(right) / np.linalg.norm(right), atol=1e-12)
    oracle = np.linalg.inv(m[:3, :3]).T @ np.array(n, dtype=float)
    np.testing.assert_allclose(fn.right, oracle / np.linalg.norm(oracle), atol=1e-12)
    cos = float(np.dot(fn.wrong, fn.right))
    assert fn.angle == pytest.approx(math.acos(min(1.0, cos)), abs=1e-9)
    # The right normal stays perpendicular to the face's edges (tangents).
    for t in np.eye(3):
        if abs(np.dot(t, n)) < 0.5:
            assert np.dot(m[:3, :3] @ t, fn.right) == pytest.approx(0, abs=1e-12)


def test_normals_of_a_singular_matrix_say_why(wb):
    wb.update_settings(normal_face="+x")
    wb.set_stack_text("S(0, 1, 1)")
    fn = wb.face_normal()
    assert fn.right is None and fn.angle is None and "no inverse" in fn.reason
    wb.update_settings(normal_face="nope")
    assert wb.face_normal() is None


def test_why_there_is_no_normal_matrix_is_said_once_and_tiny_scales_still_have_one(wb):
    wb.update_settings(normal_face="+x")
    wb.set_stack_text("S(0, 1, 1)")
    fn = wb.face_normal()
    assert fn.right is None
    assert fn.reason.startswith("M has no inverse (det = 0") and "no normal matrix" not in fn.reason
    # A scale of 10⁻³⁰⁰ has an inverse: the normal of the +x face is still +x (numpy in
    # long arithmetic would overflow |n′|² = 10⁶⁰⁰; the direction does not).
    wb.set_stack_text("S(1e-300, 1, 1)")
    fn = wb.face_normal()
    np.testing.assert_allclose(fn.right, [1, 0, 0])
    np.testing.assert_allclose(fn.wrong, [1, 0, 0])
    assert fn.angle == 0.0 and fn.reason == ""
    # Beyond floating point: a reason all the same.
    wb.set_stack_text("S(1e-310, 1, 1)")
    fn = wb.face_normal()
    assert fn.right is None and "floating-point" in fn.reason


def test_content_and_the_fitted_camera_show_every_step(wb):
    wb.set_stack_text("T(4, 0, 0) Rz(90deg) T(0, 0, 2)")
    pts = content_points(wb)
    for m in wb.prefix_matrices()[1:]:
        corner = m @ np.array([1, 1, 1, 1.0])
        assert np.any(np.all(np.isclose(pts, corner[:3]), axis=1))
    cam = fitted_camera(Camera.preset("isometric"), pts, 4 / 3)
    assert project_ok(cam, pts, 800, 600)
    assert not project_ok(Camera.preset("isometric", distance=1.0), pts, 800, 600)
    # A stack far away: the camera's target stays where OpenGL can still draw.
    far = fitted_camera(Camera(), [[1e9, 0, 0]], 1.0)
    assert max(abs(c) for c in far.target) <= 1e4 and far.distance <= 1000


def test_what_no_camera_can_frame_with_the_rest_is_left_out(wb):
    from state.workbench.view3d import shown_points, too_small, unshown_distance

    wb.set_stack_text("T(1e5, 0, 0)")
    pts = content_points(wb)
    cam = fitted_camera(Camera.preset("isometric"), pts, 4 / 3)
    # The origin, the axes and the ghost are framed; the object 10⁵ away is not.
    shown = shown_points(cam, pts, 4 / 3)
    assert np.max(np.linalg.norm(shown, axis=1)) < 10
    assert project_ok(cam, shown, 800, 600) and not too_small(cam, pts, 800, 600)
    assert unshown_distance(cam, pts, 4 / 3) == pytest.approx(
        1e5 + 1, rel=1e-6
    )  # the far corner (1e5 + 1, 1, 1)
    # Within the camera's reach everything is framed, however spread out.
    wb.set_stack_text("T(200, 0, 0)")
    pts = content_points(wb)
    cam = fitted_camera(Camera.preset("isometric"), pts, 4 / 3)
    assert unshown_distance(cam, pts, 4 / 3) == 0.0 and project_ok(cam, pts, 800, 600)
    # A camera left far away after the content came back near the origin.
    wb.set_stack_text("T(1, 0, 0)")
    assert too_small(cam, content_points(wb), 800, 600)


def test_frame_segments_are_the_images_of_the_unit_axes():
    m = parse_stack("T(1, 2, 3) S(2, 1, 1)", 3).matrix
    segs = frame_segments([m])
    np.testing.assert_allclose(
        segs, [[1, 2, 3], [3, 2, 3], [1, 2, 3], [1, 3, 3], [1, 2, 3], [1, 2, 4]]
    )


def test_too_large_and_bad_values_are_refused_with_the_field_named(wb):
    with pytest.raises(NotationError) as err:
        wb.set_stack_text("R(90deg, 0, 1, 0, 1e300, 0, 0)")
    assert "px of R is too large to draw; use a value up to 1e12" in str(err.value)
    with pytest.raises(NotationError, match="zero vector"):
        wb.set_stack_text("R(90deg, 0, 0, 0)")
    with pytest.raises(NotationError, match="zero quaternion"):
        wb.set_stack_text("Q(0, 0, 0, 0)")
    with pytest.raises(NotationError, match="has no inverse"):
        wb.set_stack_text("S(0, 1, 1)^-1")
    assert wb.stack.blocks == ()  # the last good state


def test_the_rotation_oracle_of_the_lessons_examples():
    # 120° about (1, 1, 1) through P = (1, 2, 3): (2, 2, 3) goes to (1, 3, 3), P stays.
    m = parse_stack("R(120deg, 1, 1, 1, 1, 2, 3)", 3).matrix
    r = Rotation.from_rotvec(math.radians(120) * np.ones(3) / math.sqrt(3)).as_matrix()
    p = np.array([1, 2, 3.0])
    for x in ([2, 2, 3], [1, 2, 3]):
        oracle = r @ (np.array(x, float) - p) + p
        np.testing.assert_allclose((m @ [*x, 1])[:3], oracle, atol=1e-12)
    np.testing.assert_allclose((m @ [2, 2, 3, 1])[:3], [1, 3, 3], atol=1e-12)


def test_a_3d_document_is_saved_and_opened_as_the_3d_workbench(tmp_path):
    from state import files

    wb = Workbench(3)
    wb.set_shape_name("airplane")
    wb.set_stack_text("T(1, 2, 3) R(60deg, 1, 1, 0, 0, 0, 1)")
    wb.add_point(1, 2, 3)
    wb.add_point(0, 0, 1, vector=True)
    path = tmp_path / "plane.tlab"
    files.save_document(path, "workbench3d", wb)
    lab, data = files.read_document(path)
    assert lab == "workbench3d" and data["dim"] == 3
    other = Workbench(3)
    files.open_document(path, "workbench3d", other)
    assert other.stack == wb.stack and other.shape == wb.shape and other.points == wb.points
    with pytest.raises(files.FileFormatError, match="3D workbench, not the 2D workbench"):
        files.open_document(path, "workbench2d", Workbench(2))
    # The camera is view state: not in the file.
    assert "camera" not in path.read_text(encoding="utf-8")
