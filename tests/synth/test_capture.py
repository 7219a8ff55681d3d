"""griha synth output: contract validity, determinism, ground-truth geometry, pose noise."""

from __future__ import annotations

import json
from dataclasses import replace
from pathlib import Path

import numpy as np
import pytest
from shapely.geometry import Point, Polygon

from griha.cli import main as griha_main
from griha.geometry.camera import pixel_to_world, world_to_plan
from griha.io import CaptureError, read_capture, read_plan
from griha.synth import PRESETS, PoseNoise, SynthOptions, synthesize_capture
from griha.synth.capture import with_true_poses

from .conftest import SMALL


def _files(root: Path) -> dict[str, bytes]:
    return {p.relative_to(root).as_posix(): p.read_bytes() for p in sorted(root.rglob("*"))
            if p.is_file()}


@pytest.mark.parametrize("preset", ["classrooms", "offices", "labs"])
def test_validate_accepts_every_preset(exact_captures, preset, capsys):
    folder = exact_captures[preset]
    assert griha_main(["validate", str(folder)]) == 0
    cap = read_capture(folder)
    assert cap.ground_truth_path is not None
    plan = read_plan(cap.ground_truth_path)
    assert sorted(r.id for r in plan.rooms) == sorted(cap.rooms)
    for room in cap.rooms:
        assert len(cap.frames_of(room, "corner")) == 4
        assert len(cap.frames_of(room, "door")) == 1
    assert all(f.depth and f.layout and f.doors is not None for f in cap.frames)
    assert cap.floor_y is not None and -1.7 < cap.floor_y < -1.1


def test_cli_writes_valid_capture_and_refuses_overwrite(tmp_path, capsys):
    out = tmp_path / "cli"
    args = ["synth", str(out), "--preset", "offices", "--seed", "1", "--width", "64",
            "--height", "48", "--no-pose-noise", "--clutter", "light", "--device", "Pixel 2 XL"]
    assert griha_main(args) == 0
    cap = read_capture(out)
    assert cap.device_model == "Pixel 2 XL"
    assert (cap.intrinsics.width, cap.intrinsics.height) == (64, 48)
    assert cap.intrinsics.fx == pytest.approx(493.0 * 64 / 640)
    assert griha_main(args) == 2
    assert "refusing to overwrite" in capsys.readouterr().err
    assert griha_main(args + ["--overwrite", "--no-floor-y", "--no-depth", "--no-layout"]) == 0
    cap = read_capture(out)
    assert cap.floor_y is None and all(f.depth is None and f.layout is None for f in cap.frames)
    assert not (out / "depth").exists()


def test_bad_arguments_are_clear_errors(tmp_path):
    with pytest.raises(ValueError, match="unknown preset"):
        synthesize_capture(tmp_path / "a", SynthOptions(preset="garages", **SMALL))
    with pytest.raises(ValueError, match="unknown device"):
        synthesize_capture(tmp_path / "b", SynthOptions(device="Nokia 3310", **SMALL))
    with pytest.raises(ValueError, match="views_per_corner"):
        synthesize_capture(tmp_path / "d", SynthOptions(views_per_corner=0, **SMALL))
    with pytest.raises(ValueError, match="not 4:3 or 3:4"):
        synthesize_capture(tmp_path / "c", SynthOptions(width=100, height=100))


def test_upright_photos_are_the_turned_sensor_and_exact(exact_captures, tmp_path):
    """A 3:4 capture is the phone held upright: the device's landscape intrinsics at 96 x 72
    transposed (a quarter turn clockwise: cx = 71 - cy, cy = cx), square pixels, and its
    wall-floor boundary lies on the true walls as a landscape capture's does."""
    land = read_capture(exact_captures["offices"])
    up_dir = tmp_path / "upright"
    synthesize_capture(up_dir, SynthOptions(preset="offices", seed=3, clutter="none",
                                            pose_noise=PoseNoise(enabled=False), width=72,
                                            height=96))
    up = read_capture(up_dir)
    a, b = land.intrinsics, up.intrinsics
    assert (b.width, b.height) == (72, 96) and land.device_model == up.device_model
    assert (b.fx, b.fy) == pytest.approx((a.fy, a.fx)) and b.fx == pytest.approx(b.fy)
    assert (b.cx, b.cy) == pytest.approx((71 - a.cy, a.cx))
    assert up.load_image(up.frames[0]).shape == (96, 72, 3)
    dists, heights = _boundary_distances(up_dir)
    assert len(dists) > 200 and np.median(dists) < 0.02
    assert np.median(heights) < 0.15 and np.min(heights) > -0.01


TWO_OFFICES = replace(PRESETS["offices"], n_rooms=(2, 2))


def test_same_seed_identical_files_other_seed_differs(tmp_path):
    opts = SynthOptions(preset=TWO_OFFICES, seed=11, width=64, height=48)
    synthesize_capture(tmp_path / "a", opts)
    synthesize_capture(tmp_path / "b", opts)
    a, b = _files(tmp_path / "a"), _files(tmp_path / "b")
    assert a.keys() == b.keys() and all(a[k] == b[k] for k in a)
    synthesize_capture(tmp_path / "c", replace(opts, seed=12))
    assert _files(tmp_path / "c")["capture.json"] != a["capture.json"]


def test_pose_noise_does_not_change_images(tmp_path):
    base = {"preset": TWO_OFFICES, "seed": 5, "width": 64, "height": 48}
    synthesize_capture(tmp_path / "noisy", SynthOptions(**base))
    synthesize_capture(tmp_path / "exact", SynthOptions(**base, pose_noise=PoseNoise(False)))
    a, b = _files(tmp_path / "noisy"), _files(tmp_path / "exact")
    assert all(a[k] == b[k] for k in a if k.startswith(("images/", "depth/", "layout/")))
    assert a["ground_truth.json"] == b["ground_truth.json"]
    assert a["capture.json"] != b["capture.json"]


def _boundary_distances(folder: Path) -> tuple[np.ndarray, np.ndarray]:
    """Plan distance to the room polygon and height above floor of wall-floor boundary pixels.

    The boundary pixels are the wall pixels (label >= 3) whose lower neighbour is floor (1).
    """
    cap = read_capture(folder)
    gt = read_plan(cap.ground_truth_path)
    dists, heights = [], []
    for f in cap.frames:
        lay, dep = cap.load_layout(f), cap.load_depth(f)
        m = np.zeros(lay.shape, bool)
        m[:-1] = (lay[:-1] >= 3) & (lay[1:] == 1)
        vs, us = np.nonzero(m)
        if not len(vs):
            continue
        uv = np.stack([us, vs], axis=-1).astype(float)
        pts = pixel_to_world(uv, dep[vs, us], f.intrinsics.K, f.pose.t, f.pose.q)
        ring = Polygon(gt.room(f.room).polygon).exterior
        dists += [ring.distance(Point(p)) for p in world_to_plan(pts)]
        heights += list(pts[:, 1] - cap.floor_y)
    return np.asarray(dists), np.asarray(heights)


@pytest.mark.parametrize("preset", ["classrooms", "offices", "labs"])
def test_wall_floor_boundary_backprojects_onto_ground_truth(exact_captures, preset):
    dists, heights = _boundary_distances(exact_captures[preset])
    assert len(dists) > 200
    assert np.median(dists) < 0.02
    # The boundary pixel row lies just above the floor: within a pixel's footprint of it.
    assert np.median(heights) < 0.15 and np.min(heights) > -0.01


def test_true_poses_recorded_and_noise_bounded(noisy_capture):
    cap = read_capture(noisy_capture)
    record = json.loads((noisy_capture / "synth.json").read_text())
    true = {p["id"]: p for p in record["true_poses"]}
    walked = np.cumsum([p["walked_m"] for p in record["true_poses"]])
    err = np.array([np.linalg.norm(f.pose.t - np.array(true[f.id]["translation"]))
                    for f in cap.frames])
    assert err.max() > 0.005  # noise is on
    # Drift: at most 2 % of the path + jitter + what 1.5 degrees of yaw adds over the path.
    assert np.all(err <= 0.02 * walked + np.deg2rad(1.6) * walked + 0.05)
    assert record["options"]["preset"] == "labs"
    assert record["options"]["preset_params"]["room_type"] == "lab"


def test_with_true_poses_swaps_in_the_recorded_poses(noisy_capture, tmp_path):
    cap = read_capture(noisy_capture)
    true = {p["id"]: p for p in json.loads((noisy_capture / "synth.json").read_text())
            ["true_poses"]}
    exact = with_true_poses(cap)
    assert [f.id for f in exact.frames] == [f.id for f in cap.frames]
    for f, g in zip(cap.frames, exact.frames, strict=True):
        assert g.pose.t == pytest.approx(true[f.id]["translation"])
        assert g.image == f.image and g.room == f.room
    assert not np.allclose(cap.frames[-1].pose.t, exact.frames[-1].pose.t)  # input kept
    # a capture that griha synth did not render has no true poses: the error names the file
    with pytest.raises(CaptureError, match="synth.json"):
        with_true_poses(replace(cap, root=tmp_path))


def test_l_shaped_rooms_are_exact(tmp_path):
    folder = tmp_path / "l"
    synthesize_capture(folder, SynthOptions(preset="offices", seed=21, l_shaped=1.0,
                                            clutter="none", pose_noise=PoseNoise(False), **SMALL))
    cap = read_capture(folder)
    plan = read_plan(cap.ground_truth_path)
    assert any(len(r.polygon) == 6 for r in plan.rooms)
    # In an L room the camera can stand behind a reflex wall's plane: no ray may end there.
    assert all((cap.load_depth(f) > 0).all() for f in cap.frames)
    dists, _ = _boundary_distances(folder)
    assert np.median(dists) < 0.02


def test_door_photos_show_a_door(exact_captures):
    for folder in exact_captures.values():
        cap = read_capture(folder)
        door_frames = [f for f in cap.frames if f.kind == "door"]
        assert sum(bool(f.doors) for f in door_frames) >= 0.8 * len(door_frames)


def test_layout_labels_are_the_wall_planes(exact_captures):
    """Empty rooms: label 3 + k pixels lie on polygon edge k, floor pixels on the floor."""
    from shapely.geometry import LineString

    cap = read_capture(exact_captures["offices"])
    gt = read_plan(cap.ground_truth_path)
    for f in cap.frames[:10]:
        lay, dep = cap.load_layout(f), cap.load_depth(f)
        vs, us = np.nonzero(lay > 0)
        pts = pixel_to_world(np.stack([us, vs], -1).astype(float), dep[vs, us],
                             f.intrinsics.K, f.pose.t, f.pose.q)
        labels = lay[vs, us]
        poly = gt.room(f.room).polygon
        floor = labels == 1
        # Door frames and skirting (1-3 cm proud) are boxes in the depth but not in the layout:
        # medians.
        if floor.any():
            assert np.median(np.abs(pts[floor, 1] - cap.floor_y)) < 0.005
        for label in np.unique(labels[labels >= 3]):
            k = int(label) - 3
            edge = LineString([poly[k], poly[(k + 1) % len(poly)]])
            xy = world_to_plan(pts[labels == label])
            d = np.array([edge.distance(Point(p)) for p in xy[:: max(1, len(xy) // 200)]])
            assert np.median(d) < 0.005, (f.id, k)
