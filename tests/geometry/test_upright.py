"""Quarter turns of sideways photos (griha.geometry.upright, griha.io.upright)."""

import json

import numpy as np
import pytest

from griha.geometry.camera import (
    arcore_to_opencv,
    camera_to_world,
    opencv_to_arcore,
    opencv_to_pixel,
    pixel_to_opencv,
    quat_from_yaw_pitch_roll,
    world_to_camera,
)
from griha.geometry.fixtures import l_building, write_fixture_capture
from griha.geometry.upright import (
    turn_box,
    turn_intrinsics,
    turn_quaternion,
    turn_raster,
    upright_turns,
)
from griha.io import read_capture, read_depth_png, read_layout_png, write_depth_png
from griha.io.upright import UprightCapture, upright_capture
from griha.io.variants import VARIANTS, write_variant
from griha.pipeline import make_plan


def _pixel(point, K, t, q):
    cam = arcore_to_opencv(world_to_camera(np.asarray(point)[None], t, q))
    uv, z = opencv_to_pixel(cam, K)
    assert z[0] > 0
    return uv[0]


@pytest.mark.parametrize("turns", [1, 2, 3])
def test_a_world_point_lands_on_the_turned_pixel(turns):
    """Projecting through the turned camera gives the turned pixel: one turn maps
    (u, v) -> (v, W - 1 - u)."""
    W, H = 64, 48
    t = np.array([0.3, 1.4, -0.2])
    q = quat_from_yaw_pitch_roll(0.7, -0.2, 0.05)
    K = np.array([[50.0, 0, 30.5], [0, 52.0, 22.0], [0, 0, 1]])
    point = np.array([1.0, 0.9, -3.0])
    uv = _pixel(point, K, t, q)
    w, h, fx, fy, cx, cy = turn_intrinsics(W, H, 50.0, 52.0, 30.5, 22.0, turns)
    K2 = np.array([[fx, 0, cx], [0, fy, cy], [0, 0, 1]])
    uv2 = _pixel(point, K2, t, turn_quaternion(q, turns))
    expected, size = uv, (W, H)
    for _ in range(turns):
        expected = np.array([expected[1], size[0] - 1 - expected[0]])
        size = (size[1], size[0])
    assert (w, h) == size
    np.testing.assert_allclose(uv2, expected, atol=1e-9)


def test_turn_raster_matches_the_pixel_map():
    a = np.arange(12).reshape(3, 4)          # H=3, W=4
    b = turn_raster(a, 1)
    assert b.shape == (4, 3)
    for v in range(3):
        for u in range(4):
            assert b[4 - 1 - u, v] == a[v, u]   # (u, v) -> (v, W - 1 - u)
    np.testing.assert_array_equal(turn_raster(b, 3), a)


def test_turns_undo_a_roll_and_boxes_turn_with_the_image():
    q = quat_from_yaw_pitch_roll(1.1, -0.3, 0.0)
    for k in range(4):
        stored = turn_quaternion(q, -k % 4)       # the upright camera, turned back k times
        assert upright_turns(stored) == k
    assert upright_turns(quat_from_yaw_pitch_roll(0.0, -np.pi / 2, 0.0)) == 0  # looks down
    box = (10.0, 20.0, 30.0, 60.0)
    assert turn_box(box, 100, 80, 2) == (70.0, 20.0, 90.0, 60.0)
    assert turn_box(turn_box(box, 100, 80, 1), 80, 100, 3) == pytest.approx(box)


def test_sideways_capture_gives_the_upright_plan(tmp_path):
    turns = 1  # stored turned clockwise: one counter-clockwise turn makes it upright
    src = write_fixture_capture(tmp_path / "cap", l_building(), width=160, height=120,
                                focal=131.25, world_yaw=0.6, world_shift=(2.0, -1.0))
    side = write_variant(src, tmp_path / "side", "sideways")
    cap = read_capture(side)
    view = upright_capture(cap)
    assert isinstance(view, UprightCapture) and set(view.turns.values()) == {turns}
    f0 = view.frames[0]
    assert view.load_layout(f0).shape == (120, 160)
    np.testing.assert_array_equal(view.load_layout(f0), read_layout_png(src / f0.layout))
    np.testing.assert_array_equal(view.load_depth(f0), read_depth_png(src / f0.depth))
    ref = make_plan(read_capture(src))
    got = make_plan(cap)
    assert sorted(got.turns.values()) == [turns] * len(cap.frames)
    assert any("turned upright" in w for w in got.warnings)
    for room in ref.plan.rooms:
        np.testing.assert_allclose(got.plan.room(room.id).polygon, room.polygon, atol=1e-6)
    for a, b in zip(got.plan.doors, ref.plan.doors, strict=True):
        np.testing.assert_allclose(a.center, b.center, atol=1e-6)
    upright = read_capture(src)
    assert upright_capture(upright) is upright       # nothing to turn: the capture itself


def test_dumps_of_a_sideways_capture_are_at_the_stored_orientation(tmp_path):
    from griha.cli import main

    src = write_fixture_capture(tmp_path / "cap", l_building(), width=160, height=120,
                                focal=131.25)
    side = write_variant(src, tmp_path / "side", "sideways")
    out = tmp_path / "out"
    assert main(["plan", str(side), "--out", str(out), "--layout", "oracle", "--depth",
                 "oracle", "--doors", "oracle", "--dump"]) == 0
    cap = read_capture(side)
    report = json.loads((out / "report.json").read_text())
    assert any("turned upright" in w for w in report["warnings"])
    raw = tmp_path / "raw"
    assert main(["plan", str(side), "--out", str(raw), "--layout", "oracle", "--depth",
                 "oracle", "--doors", "oracle", "--no-upright"]) == 0
    assert not any("turned upright" in w
                   for w in json.loads((raw / "report.json").read_text())["warnings"])
    boxes = json.loads((out / "dump" / "doors.json").read_text())
    for f in cap.frames:
        np.testing.assert_array_equal(read_layout_png(out / "dump" / "layout" / f"{f.id}.png"),
                                      read_layout_png(side / f.layout))
        if f.doors:
            np.testing.assert_allclose([b["box"] for b in boxes[f.id]], f.doors, atol=1e-9)


@pytest.fixture(scope="module")
def fixture_capture(tmp_path_factory):
    return write_fixture_capture(tmp_path_factory.mktemp("v") / "cap", l_building(),
                                 width=160, height=120, focal=131.25)


@pytest.mark.parametrize("variant", [pytest.param(v, marks=pytest.mark.slow) if v == "phone"
                                     else v for v in VARIANTS])  # phone: 12 MP photos, slow
def test_variants_are_valid_and_see_the_world_where_the_source_does(fixture_capture, tmp_path,
                                                                      variant):
    out = write_variant(fixture_capture, tmp_path / variant, variant)
    src, var = read_capture(fixture_capture), read_capture(out)
    assert (out / "ground_truth.json").is_file()
    assert (var.floor_y is None) == (variant in ("no_floor_y", "depth_quarter"))
    if variant == "depth_quarter":  # the file at a quarter of the size, read at the image's
        assert read_depth_png(out / var.frames[0].depth).shape == (30, 40)
        assert var.load_depth(var.frames[0]).shape == (120, 160)
    f, g = src.frames[0], var.frames[0]
    if variant == "depth_noisy":  # every frame's depth off by its own scale and pixel noise
        ratios = []
        for a, b in zip(src.frames, var.frames, strict=True):
            d, d2 = src.load_depth(a), var.load_depth(b)
            assert ((d > 0) == (d2 > 0)).all()
            ratios.append(np.median(d2[d > 0] / d[d > 0]))
        assert 0 < np.std(ratios) < 0.05 and not np.allclose(ratios, 1.0, atol=1e-3)
    lab, lab2 = src.load_layout(f), var.load_layout(g)
    assert lab2.shape == (g.intrinsics.height, g.intrinsics.width)
    # a world point on the line of sight of the source's pixel (40, 70) appears in the
    # variant at the pixel that the transform maps it to, with the same layout label
    world = camera_to_world(opencv_to_arcore(pixel_to_opencv([[40.0, 70.0]], [3.0],
                                                             f.intrinsics.K)), f.pose.t, f.pose.q)
    uv = np.round(_pixel(world[0], g.intrinsics.K, g.pose.t, g.pose.q)).astype(int)
    expect = {"sideways": (120 - 1 - 70, 40), "portrait": (40 - 35, 70), "wide": (40, 70 - 15),
              "double": None, "phone": None}.get(variant, (40, 70))
    if expect is not None:
        assert tuple(uv) == expect
        assert lab2[uv[1], uv[0]] == lab[70, 40]
    assert var.frames[0].own_intrinsics == (variant == "frame_intrinsics")
    assert g.image.endswith(".jpg" if variant == "jpeg" else ".png")
    if variant in ("jpeg", "no_floor_y", "depth_quarter", "frame_intrinsics", "depth_noisy"):
        diff = np.abs(var.load_image(g).astype(int) - src.load_image(f))
        assert 0 < diff.mean() < 3 if variant == "jpeg" else diff.max() == 0
    with pytest.raises(FileExistsError):
        write_variant(fixture_capture, out, variant)


def test_double_resolution_gives_the_same_oracle_plan(fixture_capture, tmp_path):
    out = write_variant(fixture_capture, tmp_path / "double", "double")
    ref = make_plan(read_capture(fixture_capture))
    got = make_plan(read_capture(out))
    for room in ref.plan.rooms:
        np.testing.assert_allclose(got.plan.room(room.id).polygon, room.polygon, atol=0.02)


def test_a_capture_mixing_upright_and_sideways_photos(tmp_path):
    """Every other photo stored sideways (its own intrinsics): each is turned on its own."""
    import shutil

    src = write_fixture_capture(tmp_path / "cap", l_building(), width=160, height=120,
                                focal=131.25, world_yaw=0.3)
    mixed = write_variant(src, tmp_path / "mixed", "sideways")
    data = json.loads((mixed / "capture.json").read_text())
    orig = json.loads((src / "capture.json").read_text())
    for i, (f, g) in enumerate(zip(data["frames"], orig["frames"], strict=True)):
        f["intrinsics"] = dict(data["intrinsics"])
        if i % 2 == 0:  # this one as the source stored it, upright
            f.update(image=g["image"], pose=g["pose"], intrinsics=dict(orig["intrinsics"]),
                     doors=g.get("doors"))
            shutil.copy(src / g["image"], mixed / g["image"])
            shutil.copy(src / g["layout"], mixed / g["layout"])
            shutil.copy(src / g["depth"], mixed / g["depth"])
    (mixed / "capture.json").write_text(json.dumps(data))
    cap = read_capture(mixed)
    got = make_plan(cap)
    assert sorted(got.turns) == [f.id for i, f in enumerate(cap.frames) if i % 2]
    ref = make_plan(read_capture(src))
    for room in ref.plan.rooms:
        np.testing.assert_allclose(got.plan.room(room.id).polygon, room.polygon, atol=1e-6)


def test_a_sideways_depth_map_at_a_lower_resolution_is_read_upright_at_the_image_size(tmp_path):
    """The sideways photo is 120x160 as stored, its depth file 60x80: upright, 160x120 (the
    photo's upright size), and the upright full-resolution depth at every second pixel."""
    src = write_fixture_capture(tmp_path / "cap", l_building(), width=160, height=120,
                                focal=131.25)
    side = write_variant(src, tmp_path / "side", "sideways")
    f0 = read_capture(side).frames[0]
    full = read_depth_png(side / f0.depth)
    assert full.shape == (160, 120)
    write_depth_png(side / f0.depth, full[::2, ::2])
    view = upright_capture(read_capture(side))
    depth = view.load_depth(view.frames[0])
    assert depth.shape == (120, 160)
    upright = read_depth_png(src / f0.depth)
    rows, cols = np.nonzero(upright[::2, ::2] > 0)
    assert np.median(np.abs(depth[::2, ::2] - upright[::2, ::2])[rows, cols]) < 0.05


def test_noisy_depth_error_model():
    """``depth_noisy``: one scale per frame and per-pixel noise of 2 % per metre, seeded;
    unknown pixels stay unknown."""
    from griha.io.variants import NOISE_PIXEL, noisy_depth

    d = np.full((200, 200), 2.0)
    d[0, :] = 0.0
    a, b = noisy_depth(d, 7), noisy_depth(d, 7)
    np.testing.assert_array_equal(a, b)
    assert (a[0] == 0).all() and (a[1:] > 0).all()
    ratio = a[1:] / 2.0
    scale = np.mean(ratio)
    assert np.std(ratio / scale) == pytest.approx(NOISE_PIXEL * 2.0, rel=0.05)  # 4 % at 2 m
    assert not np.isclose(scale, np.mean(noisy_depth(d, 8)[1:] / 2.0), atol=1e-3)
