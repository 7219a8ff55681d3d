"""The working-resolution view of a capture (griha.io.scaled) and plans made through it."""

import json

import numpy as np
import pytest

from griha.geometry.fixtures import l_building, write_fixture_capture
from griha.io import read_capture, read_layout_png
from griha.io.scaled import ScaledCapture, scaled_capture, working_size
from griha.io.variants import write_variant
from griha.pipeline import PlanOptions, make_plan


@pytest.fixture(scope="module")
def double(tmp_path_factory):
    """The L building photographed at 160 x 120, and the same capture at 320 x 240."""
    root = tmp_path_factory.mktemp("scaled")
    src = write_fixture_capture(root / "cap", l_building(), width=160, height=120,
                                focal=131.25)
    return src, write_variant(src, root / "double", "double")


def test_the_view_scales_intrinsics_boxes_and_rasters_by_hand(double):
    src, big = (read_capture(p) for p in double)
    view = scaled_capture(big, 160)
    assert isinstance(view, ScaledCapture)
    f, g, s = view.frames[0], big.frames[0], src.frames[0]
    K, K2 = g.intrinsics, f.intrinsics
    assert (K2.width, K2.height) == (160, 120) == (view.intrinsics.width, view.intrinsics.height)
    # pixel centres at integers: (c + 0.5) * s - 0.5 (Intrinsics.scaled)
    assert (K2.fx, K2.cx, K2.cy) == pytest.approx((K.fx / 2, (K.cx + 0.5) / 2 - 0.5,
                                                   (K.cy + 0.5) / 2 - 0.5))
    assert (K2.fx, K2.cx) == pytest.approx((s.intrinsics.fx, s.intrinsics.cx))
    box = next(fr for fr in big.frames if fr.doors).doors[0]
    fid = next(fr for fr in big.frames if fr.doors).id
    assert view.frame(fid).doors[0] == pytest.approx([v / 2 for v in box])
    assert view.load_image(f).shape == (120, 160, 3)
    lab = view.load_layout(f)
    assert lab.shape == (120, 160) and set(np.unique(lab)) <= set(np.unique(big.load_layout(g)))
    assert np.mean(lab == read_layout_png(src.path(s.layout))) > 0.97  # the same room
    depth = view.load_depth(f)
    assert depth.shape == (120, 160)
    np.testing.assert_allclose(np.median(depth), np.median(src.load_depth(s)), rtol=0.01)
    assert f.pose == g.pose
    # nothing larger than the limit: the capture itself
    assert scaled_capture(big, None) is big and scaled_capture(big, 320) is big


def test_working_size_keeps_the_aspect_and_refuses_tiny_limits():
    assert working_size(4032, 3024, 1024) == (1024, 768)
    assert working_size(3024, 4032, 1024) == (768, 1024)
    with pytest.raises(ValueError, match="max_side"):
        working_size(640, 480, 8)
    with pytest.raises(ValueError, match="max_photo_side"):
        PlanOptions(max_photo_side=8).resolved("floorplane")


def test_a_plan_at_the_working_size_is_the_small_captures_plan(double):
    """The 320 x 240 capture planned at 160 px is the 160 x 120 capture's plan (true layouts,
    depth and doors), and at its own size it is within a centimetre of it."""
    src, big = (read_capture(p) for p in double)
    small = make_plan(src)
    scaled = make_plan(big, options=PlanOptions(max_photo_side=160))
    full = make_plan(big, options=PlanOptions(max_photo_side=None))
    assert scaled.sizes == {f.id: (160, 120) for f in big.frames} and full.sizes == {}
    for room in small.plan.rooms:
        assert scaled.plan.room(room.id).area == pytest.approx(room.area, rel=0.01)
        np.testing.assert_allclose(full.plan.room(room.id).polygon, room.polygon, atol=0.02)
    assert len(scaled.plan.doors) == len(small.plan.doors)


def test_dumps_of_a_downscaled_capture_come_back_at_the_photos_size(double, tmp_path):
    from griha.cli import main

    big = read_capture(double[1])
    out = tmp_path / "out"
    assert main(["plan", str(double[1]), "--out", str(out), "--layout", "oracle", "--depth",
                 "oracle", "--doors", "oracle", "--dump", "--max-photo-side", "160"]) == 0
    report = json.loads((out / "report.json").read_text())
    assert report["planned_sizes"][big.frames[0].id] == [160, 120]
    assert "planned downscaled to 160x120 px" in (out / "report.md").read_text()
    boxes = json.loads((out / "dump" / "doors.json").read_text())
    for f in big.frames:
        lab = read_layout_png(out / "dump" / "layout" / f"{f.id}.png")
        assert lab.shape == (240, 320)  # the contract: a layout map has its photo's size
        assert np.mean(lab == big.load_layout(f)) > 0.97
        if f.doors:  # the boxes at the photo's scale again, to the pixel of the half size
            np.testing.assert_allclose([b["box"] for b in boxes[f.id]], f.doors, atol=1e-6)


def test_a_sideways_large_capture_is_turned_then_scaled(double, tmp_path):
    """Stored sideways at 2x: turned upright by the poses, then planned at half size; the plan
    is the small upright capture's, and the dumped maps are as the photos are stored."""
    from griha.cli import main

    side = write_variant(double[1], tmp_path / "side", "sideways")
    small = make_plan(read_capture(double[0]))
    got = make_plan(read_capture(side), options=PlanOptions(max_photo_side=160))
    assert got.turns and got.sizes == {f: (160, 120) for f in got.turns}
    for room in small.plan.rooms:
        assert got.plan.room(room.id).area == pytest.approx(room.area, rel=0.01)
    out = tmp_path / "out"
    assert main(["plan", str(side), "--out", str(out), "--layout", "oracle", "--depth",
                 "oracle", "--doors", "oracle", "--dump", "--max-photo-side", "160"]) == 0
    cap = read_capture(side)
    boxes = json.loads((out / "dump" / "doors.json").read_text())
    for f in cap.frames:
        lab = read_layout_png(out / "dump" / "layout" / f"{f.id}.png")
        assert lab.shape == (320, 240) and np.mean(lab == cap.load_layout(f)) > 0.97
        if f.doors:
            np.testing.assert_allclose([b["box"] for b in boxes[f.id]], f.doors, atol=1e-6)


def test_inputs_made_from_another_view_are_refused(double):
    """True layouts read at the photos' size do not fit a plan made at half of it."""
    from griha.pipeline import PipelineError, load_inputs, planning_view

    big = read_capture(double[1])
    opts = PlanOptions(max_photo_side=160)
    first = make_plan(big, options=opts)
    full = load_inputs(big, layout="oracle", depth="oracle", doors="oracle", options=opts)
    full.stage1_key = first.inputs.stage1_key
    with pytest.raises(PipelineError, match="planned at 160x120.*planning_view"):
        make_plan(big, options=opts, inputs=full)
    view = load_inputs(planning_view(big, opts), layout="oracle", depth="oracle",
                       doors="oracle", options=opts)
    view.stage1_key = first.inputs.stage1_key
    again = make_plan(big, options=opts, inputs=view)
    assert again.plan.rooms[0].area == pytest.approx(first.plan.rooms[0].area, rel=0.005)


def test_a_tiny_max_photo_side_is_refused_by_the_command(double, tmp_path, capsys):
    from griha.cli import main

    with pytest.raises(SystemExit) as exc:
        main(["plan", str(double[1]), "--out", str(tmp_path / "o"), "--max-photo-side", "5"])
    assert exc.value.code == 2
    assert "--max-photo-side: expected 0 (off) or at least 16 pixels, got 5" in (
        capsys.readouterr().err)


def test_jpeg_photos_are_decoded_reduced_and_match_a_full_decode(double, tmp_path):
    """A JPEG at 320 x 240 seen at 80 px: decoded at 1/4 by the JPEG decoder itself, within a
    few grey levels of the full decode resized by area."""
    import cv2

    jpg = read_capture(write_variant(double[1], tmp_path / "jpeg", "jpeg"))
    f = jpg.frames[0]
    assert f.image.endswith((".jpg", ".jpeg"))
    assert jpg.load_image(f, draft=(80, 60)).shape == (60, 80, 3)  # 1/4 of 320 x 240
    view = scaled_capture(jpg, 80)
    got = view.load_image(view.frame(f.id)).astype(np.float64)
    ref = cv2.resize(jpg.load_image(f), (80, 60), interpolation=cv2.INTER_AREA)
    assert got.shape == (60, 80, 3) and np.abs(got - ref).mean() < 4.0
