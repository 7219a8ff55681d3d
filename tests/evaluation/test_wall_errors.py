"""griha.evaluation.walls by hand, and eval/wall_errors.py on the bundled offices sample."""

import csv
import shutil

import numpy as np
import pytest

from griha.evaluation.walls import pose_frame_error, side_errors, truth_in_pose_frame
from griha.geometry.camera import matrix_to_quat, quat_from_yaw_pitch_roll, quat_to_matrix
from griha.synth.poses import rot_y

from _helpers import REPO_ROOT, load_script


def test_a_group_turned_and_shifted_gives_back_its_turn_and_shift():
    """Three true poses, each written as the world turned by 0.05 rad and shifted by
    (0.3, 0.02, -0.4) m: both come back exactly, and the true room carried by them lands
    where the written poses put it (a camera 1 m in front of a wall sees it 1 m in front)."""
    rng = np.random.default_rng(0)
    true_t = rng.uniform(-3, 3, (3, 3))
    true_q = [quat_from_yaw_pitch_roll(*rng.uniform(-0.5, 0.5, 3)) for _ in range(3)]
    turn, shift = rot_y(0.05), np.array([0.3, 0.02, -0.4])
    t = true_t @ turn.T + shift
    q = [matrix_to_quat(turn @ quat_to_matrix(qi)) for qi in true_q]
    yaw, s = pose_frame_error(t, q, true_t, true_q)
    assert yaw == pytest.approx(0.05, abs=1e-12)
    assert s == pytest.approx(shift, abs=1e-12)
    # a true plan point carried into the written frame = the world point turned and shifted
    p = np.array([[1.5, -2.0]])
    world = np.array([1.5, 0.0, 2.0]) @ turn.T + shift
    assert truth_in_pose_frame(p, yaw, s) == pytest.approx(
        np.array([[world[0], -world[2]]]), abs=1e-12)


def test_mismatched_pose_groups_are_refused():
    q = quat_from_yaw_pitch_roll(0.0)
    with pytest.raises(ValueError, match="as many poses"):
        pose_frame_error([[0, 0, 0]], [q], [[0, 0, 0], [1, 0, 0]], [q, q])
    with pytest.raises(ValueError, match="as many poses"):
        pose_frame_error(np.zeros((0, 3)), np.zeros((0, 4)), np.zeros((0, 3)), np.zeros((0, 4)))


def test_side_errors_in_a_turned_manhattan_frame():
    """A 4 x 3 m room in a building turned by 0.3 rad, planned 0.1 m too wide on its high x
    side and 0.25 m short on its low y side (that side inward: -0.25)."""
    from griha.geometry.manhattan import from_manhattan

    box = lambda x0, y0, x1, y1: np.array([[x0, y0], [x1, y0], [x1, y1], [x0, y1]], float)  # noqa: E731
    truth = from_manhattan(box(0, 0, 4, 3), 0.3)
    est = from_manhattan(box(0, 0.25, 4.1, 3), 0.3)
    e = side_errors(est, truth, 0.3)
    assert {k: v[0] for k, v in e.items()} == pytest.approx(
        {(0, 0): 0.0, (0, 1): 0.1, (1, 0): -0.25, (1, 1): 0.0}, abs=1e-9)
    assert e[(0, 1)][1:] == pytest.approx((4.1, 4.0))


def test_a_true_room_turned_against_the_frame_is_not_a_wider_one():
    """The true room turned 1 degree about its centroid (its photos kept that much yaw error
    while the plan took the building's axes): the same sides, not a bounding box 2-3 cm
    wider on each side."""
    from griha.geometry.manhattan import from_manhattan, rotation_2d

    box = np.array([[0, 0], [7, 0], [7, 5], [0, 5]], float)
    truth = from_manhattan(box, 0.3)
    c = truth.mean(0)
    turned = (truth - c) @ rotation_2d(np.deg2rad(1.0)).T + c
    e = side_errors(truth, turned, 0.3)
    assert [v[0] for v in e.values()] == pytest.approx([0.0] * 4, abs=1e-9)


def test_sample_with_true_layouts_and_poses_has_walls_to_centimetres(tmp_path):
    """The offices sample with its own layouts and the true poses: every rectangular room's
    sides within 10 cm of the truth in the room's frame; one row per side of each room."""
    we = load_script("eval/wall_errors.py")
    bench = tmp_path / "bench"
    shutil.copytree(REPO_ROOT / "data" / "samples" / "offices", bench / "offices_900000_s")
    out = tmp_path / "walls"
    assert we.main(["--bench", str(bench), "--presets", "offices", "--layout", "oracle",
                    "--poses", "true", "--out", str(out)]) == 0
    rows = list(csv.DictReader(open(out.with_suffix(".csv"))))
    assert rows and len(rows) % 4 == 0
    errs = np.array([float(r["outward_error_m"]) for r in rows])
    assert np.abs(errs).max() < 0.1
    assert all(r["stereo_error_m"] == "nan" for r in rows)  # no --stereo
    assert "| offices |" in out.with_suffix(".md").read_text()


def test_a_bench_without_the_preset_says_so(tmp_path, capsys):
    we = load_script("eval/wall_errors.py")
    (tmp_path / "empty").mkdir()
    assert we.main(["--bench", str(tmp_path / "empty"), "--presets", "labs",
                    "--out", str(tmp_path / "w")]) == 2
    assert "no labs captures" in capsys.readouterr().err


def test_options_change_plan_options_and_a_bad_one_is_named(tmp_path):
    we = load_script("eval/wall_errors.py")
    with pytest.raises(SystemExit, match="no_such_option"):
        we.main(["--bench", str(tmp_path), "--options", "no_such_option=1",
                 "--out", str(tmp_path / "w")])


def test_sample_sweep_with_true_poses_finds_the_walls_it_scores(tmp_path):
    """--stereo on the offices sample with its own layouts and the true poses: the sweep
    scores some sides, most of them within 5 cm of the truth, and its table is written."""
    we = load_script("eval/wall_errors.py")
    bench = tmp_path / "bench"
    shutil.copytree(REPO_ROOT / "data" / "samples" / "offices", bench / "offices_900000_s")
    out = tmp_path / "walls"
    assert we.main(["--bench", str(bench), "--presets", "offices", "--layout", "oracle",
                    "--depth", "oracle", "--poses", "true", "--stereo", "--out", str(out)]) == 0
    rows = list(csv.DictReader(open(out.with_suffix(".csv"))))
    swept = np.array([float(r["stereo_error_m"]) for r in rows])
    swept = swept[np.isfinite(swept)]
    assert len(swept) >= 4
    assert np.mean(np.abs(swept) < 0.05) >= 0.5
    assert "Plane-sweep stereo" in out.with_suffix(".md").read_text()
