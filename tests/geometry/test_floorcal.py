"""Floor-height self-calibration of the floor-plane method (griha.geometry.floorcal)."""

import numpy as np
import pytest

from griha.geometry.camera import quat_from_yaw_pitch_roll
from griha.geometry.fixtures import l_building, square_room, write_fixture_capture
from griha.geometry.floorcal import (
    _rows,
    calibrate_floors,
    correct_photo_errors,
    offset_trend,
    photo_error_shift,
    scale_segments,
)
from griha.geometry.manhattan import to_manhattan
from griha.geometry.projection import intersect_floor
from griha.geometry.walls import segment_from_points
from griha.io import read_capture, read_plan
from griha.metrics.plan import score_plan
from griha.pipeline import PlanOptions, make_plan

# what the walls alone measure: the capture's depth files (read by default) measure the
# floors too (PlanOptions.sensor_depth_sigma), which these tests leave out
WALLS = {"floor_depth_sigma": 0.0}

SMALL = {"width": 160, "height": 120, "focal": 131.25}
#: standpoints and heights that differ between photos (else the offset is unobservable)
VARIED = {"stand_jitter": 0.3, "height_jitter": 0.25, "seed": 3}


def _wall(frame, y, cam, n=20):
    pts = np.stack([np.linspace(-1, 1, n), np.full(n, y)], 1)
    return segment_from_points(frame, 3, pts, np.asarray(cam, float))


def test_scale_segments_moves_points_radially_about_the_camera():
    seg = _wall("a", 2.0, [0.0, 0.0])
    (out,) = scale_segments([seg], {"a": 1.5}, 0.3)  # factor (1.5 - 0.3) / 1.5 = 0.8
    assert out.points[:, 1] == pytest.approx(np.full(20, 1.6))
    assert out.points[:, 0] == pytest.approx(0.8 * seg.points[:, 0])
    assert out.line.point[1] == pytest.approx(1.6)
    assert seg.points[0, 1] == 2.0  # input unchanged


@pytest.mark.parametrize("range_power", [0.0, 4.0])
def test_two_photos_of_a_wall_at_different_distances_give_the_offset(range_power):
    """Hand-worked: a wall at y = 3 seen from y = 0 (h = 1.5) and y = 1 (h = 1.2).

    With cameras 5 cm too high, the photos see it at 0 + 3 * 1.55 / 1.5 = 3.1 and
    1 + 2 * 1.25 / 1.2 = 3.0833; the calibration must find +5 cm (exact evidence: the
    rows' weights by range do not move it).
    """
    heights = {"a": 1.55, "b": 1.25}
    segs = []
    for fid, cy, h_true in (("a", 0.0, 1.5), ("b", 1.0, 1.2)):
        y = cy + (3.0 - cy) * heights[fid] / h_true
        yb = cy - (1.0 + cy) * heights[fid] / h_true  # opposite wall at y = -1
        segs += [_wall(fid, y, [0.0, cy]), _wall(fid, yb, [0.0, cy])]
        segs[-1].label = 4
        # side walls at x = +-2 (both photos on x = 0, so they carry no evidence)
        for x, lab in ((2.0, 5), (-2.0, 6)):
            pts = np.stack([np.full(20, x * heights[fid] / h_true), np.linspace(-0.8, 2.8, 20)],
                           1)
            segs.append(segment_from_points(fid, lab, pts, np.array([0.0, cy])))
    offsets, cals = calibrate_floors({"r": segs}, heights, 0.0, range_power=range_power)
    assert cals["r"].applied and cals["r"].offset == pytest.approx(0.05, abs=1e-3)
    assert offsets == pytest.approx({"a": 0.05, "b": 0.05}, abs=1e-3)
    # the rows' weights: (1 + a^2)^(-p/2), a = distance-to-height ratio to the wall
    rows = _rows(segs, segs, heights, 0.0, range_power=range_power)
    for _, _, _, a, wt, *_ in rows:
        assert wt == pytest.approx((1 + a**2) ** (-range_power / 2))


def _area_err(result, root, room):
    gt = read_plan(root / "ground_truth.json").room(room).area
    return abs(result.plan.room(room).area - gt) / gt


@pytest.mark.parametrize("delta", [0.12, -0.08])
def test_calibration_recovers_a_camera_height_error(tmp_path, delta):
    rooms = square_room()
    rooms[0].polygon = rooms[0].polygon * [1.5, 1.5]  # 6 x 4.5 m
    root = write_fixture_capture(tmp_path / "cap", rooms, **SMALL, **VARIED,
                                 height_error={"room": delta})
    capture = read_capture(root)
    plain = make_plan(capture, options=PlanOptions(**WALLS, floor="capture"))
    cal = make_plan(capture, options=PlanOptions(**WALLS))
    rep = cal.rooms[0]
    assert rep.floor.applied and rep.floor.offset == pytest.approx(delta, abs=0.01)
    assert rep.to_dict()["floor_offset"] == pytest.approx(delta, abs=0.01)
    assert _area_err(plain, root, "room") > 0.08  # the whole room scaled by about 1 + delta/h
    assert _area_err(cal, root, "room") < 0.01


def test_calibration_fixes_one_drifted_room_among_others(tmp_path):
    """A jump of the tracking in room b: its own photos measure it well, so it leaves the trend."""
    root = write_fixture_capture(tmp_path / "cap", l_building(), **SMALL, stand_jitter=0.4,
                                 height_jitter=0.3, seed=1, height_error={"b": 0.1})
    capture = read_capture(root)
    gt = read_plan(root / "ground_truth.json")
    plain = score_plan(make_plan(capture, options=PlanOptions(**WALLS, floor="capture")).plan, gt)
    result = make_plan(capture, options=PlanOptions(**WALLS))
    by_id = {r.id: r for r in result.rooms}
    assert by_id["b"].floor.offset == pytest.approx(0.1, abs=0.01)
    assert abs(by_id["a"].floor.offset) < 0.015 and abs(by_id["c"].floor.offset) < 0.015
    assert score_plan(result.plan, gt).area_mape < 1.0 < plain.area_mape


def test_clean_capture_is_left_unchanged(tmp_path):
    root = write_fixture_capture(tmp_path / "cap", l_building(), **SMALL, **VARIED)
    capture = read_capture(root)
    gt = read_plan(root / "ground_truth.json")
    result = make_plan(capture, options=PlanOptions(**WALLS))
    for r in result.rooms:
        assert abs(r.floor.offset) < 0.01
    assert score_plan(result.plan, gt).area_mape < 0.5


def test_symmetric_protocol_has_no_evidence_and_keeps_the_floor(tmp_path):
    """Photos that see each wall from the same distance and height cannot tell the offset."""
    root = write_fixture_capture(tmp_path / "cap", square_room(), **SMALL,
                                 height_error={"room": 0.1})
    result = make_plan(read_capture(root), options=PlanOptions(**WALLS))
    rep = result.rooms[0]
    assert not rep.floor.applied and rep.floor.offset == 0.0
    assert any("too little multi-view evidence" in w for w in result.warnings)


def _stray_room(heights):
    """Four photos of a 4 x 4 m room (walls y = 3, y = -1, x = +-2), cameras too high.

    Photos c and d also see a desk edge at y = 2 with many points, the same in both (an edge
    of furniture, not a wall, so it does not move with the camera heights).
    """
    cams = {"a": (0.0, 1.5), "b": (1.0, 1.2), "c": (0.5, 1.4), "d": (-0.5, 1.3)}
    segs = []
    for fid, (cy, h_true) in cams.items():
        k = heights[fid] / h_true
        cam = [0.0, cy]
        if fid in "abc":
            segs.append(_wall(fid, cy + (3.0 - cy) * k, cam))
        if fid in "ad":
            segs.append(_wall(fid, cy - (1.0 + cy) * k, cam))
            segs[-1].label = 4
        for x, lab in ((2.0, 5), (-2.0, 6)):
            pts = np.stack([np.full(20, x * k), np.linspace(-0.8, 2.8, 20)], 1)
            segs.append(segment_from_points(fid, lab, pts, np.array(cam)))
        if fid in "cd":
            desk = segment_from_points(fid, 7, np.stack([np.linspace(-0.5, 0.5, 50),
                                                         np.full(50, 2.0)], 1), np.array(cam))
            segs.append(desk)
    return segs


def test_consensus_support_keeps_a_desk_edge_out_of_the_calibration():
    """With ``support="points"`` the desk edge (100 points from two photos) outweighs the top
    wall (60 points from three photos) and pulls the offset; the consensus of photos does not."""
    heights = {"a": 1.55, "b": 1.25, "c": 1.45, "d": 1.35}
    segs = _stray_room(heights)
    _, by_points = calibrate_floors({"r": segs}, heights, 0.0, support="points")
    _, by_photos = calibrate_floors({"r": segs}, heights, 0.0, support="consensus")
    assert by_photos["r"].applied and by_photos["r"].offset == pytest.approx(0.05, abs=1e-3)
    assert abs(by_points["r"].offset - 0.05) > 0.005


#: a wide lens, held almost level: every corner photo shows the wall-floor and the wall-ceiling
#: boundary
WIDE_LEVEL = {"width": 160, "height": 120, "focal": 80.0, "pitch": -0.1}


@pytest.mark.parametrize("protocol", ["symmetric", "varied"])
def test_the_ceiling_measures_a_drifted_room(tmp_path, protocol):
    """Room b's cameras 10 cm too high: its photos measure a ceiling 2.8 * 1.6 / 1.5 m high.

    One ceiling height for the storey ties b to rooms a and c even where the walls give no
    evidence (the symmetric protocol); the fixture's poses have no tilt jitter.
    """
    kw = VARIED if protocol == "varied" else {}
    root = write_fixture_capture(tmp_path / "cap", l_building(), **WIDE_LEVEL, **kw,
                                 height_error={"b": 0.1})
    capture = read_capture(root)
    gt = read_plan(root / "ground_truth.json")
    walls = make_plan(capture, options=PlanOptions(**WALLS, ceiling_level=False))
    # the fixture: no tilt jitter, one exact ceiling height
    level = make_plan(capture, options=PlanOptions(**WALLS, ceiling_tilt=0.0, ceiling_sigma=0.005))
    seen = {room: [o.ceiling_measured[0] for o in level.observations.values()
                   if o.frame.room == room and o.ceiling_measured is not None] for room in "abc"}
    assert all(len(t) >= 2 for t in seen.values())
    assert seen["a"] + seen["c"] == pytest.approx([2.8] * len(seen["a"] + seen["c"]), abs=0.01)
    # 2.8 * (h + 0.1) / h: 2.987 m at the symmetric protocol's h = 1.5 m
    assert all(2.95 < t < 3.05 for t in seen["b"])
    by_id = {r.id: r.floor.offset for r in level.rooms}
    assert by_id["b"] == pytest.approx(0.1, abs=0.015)
    assert abs(by_id["a"]) < 0.015 and abs(by_id["c"]) < 0.015
    # measured: 5.75 -> 1.90 % (symmetric), 3.53 -> 0.70 % (varied)
    assert score_plan(level.plan, gt).area_mape < 2.0 < score_plan(walls.plan, gt).area_mape - 1


def test_a_photo_error_moves_floor_points_as_its_pitched_pose_does():
    """The linearised tilt displacement against re-intersecting the rays with a pitched pose."""
    K = np.array([[200.0, 0.0, 160.0], [0.0, 200.0, 120.0], [0.0, 0.0, 1.0]])
    cam, h, yaw = np.array([0.5, -0.3]), 1.5, 0.4
    t_world = np.array([cam[0], h, -cam[1]])
    uv = np.stack(np.meshgrid(np.arange(20, 300, 40.0), np.arange(130, 240, 20.0)), -1)
    uv = uv.reshape(-1, 2)
    level, ok = intersect_floor(uv, K, t_world, quat_from_yaw_pitch_roll(yaw, -0.2, 0.0), 0.0)
    for dp in (0.003, -0.003):
        pitched, ok2 = intersect_floor(uv, K, t_world,
                                       quat_from_yaw_pitch_roll(yaw, -0.2 + dp, 0.0), 0.0)
        m = ok & ok2
        moved = pitched[m] - level[m]
        # the photo's azimuth from the level points: pitched up by dp, every ray's depression
        # falls by dp, the tilt vector dp * (d_y, -d_x) about the plan's axes
        d = np.median(level[m] - cam, axis=0)
        d /= np.linalg.norm(d)
        errors = (0.0, dp * d[1], -dp * d[0], 0.0, 0.0)
        predicted = photo_error_shift(level[m] - cam, h, errors)
        assert np.abs(moved).max() > 0.02  # far points move by centimetres
        # measured: points move by up to 8.3 cm, the prediction is off by at most 0.7 cm
        assert np.abs(moved - predicted).max() < 0.15 * np.abs(moved).max()
    seg = segment_from_points("a", 3, level[ok], cam)
    (back,) = correct_photo_errors([seg], {"a": h}, 0.3, {"a": (0.01, 0.002, -0.001, 0.02, 0.0)})
    shifted = photo_error_shift(to_manhattan(seg.points - cam, 0.3), h,
                                (0.01, 0.002, -0.001, 0.02, 0.0))
    assert to_manhattan(back.points, 0.3) == pytest.approx(
        to_manhattan(seg.points, 0.3) - shifted)
    assert to_manhattan(back.camera, 0.3) == pytest.approx(to_manhattan(cam, 0.3) - [0.02, 0])


def test_per_photo_tilt_errors_are_taken_out(tmp_path):
    """Gravity 0.3 degrees off per photo (pitch and roll) bends far walls by centimetres; the
    calibration's per-photo terms (on by default with true layouts) take most of it out
    (measured on seeds 0-5 of this fixture: better on all six, 1.0-9.2 % -> 0.1-2.6 % area)."""
    root = write_fixture_capture(tmp_path / "cap", l_building(), stand_jitter=0.3,
                                 height_jitter=0.25, seed=0, tilt_noise_deg=0.3)
    capture = read_capture(root)
    gt = read_plan(root / "ground_truth.json")
    off = score_plan(make_plan(capture, options=PlanOptions(**WALLS, floor_tilt=False)).plan, gt)
    result = make_plan(capture, options=PlanOptions(**WALLS))
    on = score_plan(result.plan, gt)
    assert all(r.floor.photo_errors for r in result.rooms)
    errs = result.rooms[0].to_dict()["floor_calibration"]["photo_errors"]
    assert set(errs) == {f.id for f in capture.frames_of(result.rooms[0].id)} & set(errs)
    assert errs and all(max(map(abs, e["tilt_deg"])) < 2.0 for e in errs.values())
    assert on.area_mape < 0.6 * off.area_mape, (off.area_mape, on.area_mape)  # 4.06 -> 1.70


def _drifted_room(prefix, delta):
    """The hand-worked room above (walls y = 3, y = -1, x = +-2; photos at y = 0 and 1 with
    true heights 1.5 and 1.2) with its cameras ``delta`` metres too high."""
    heights, segs = {}, []
    for fid, cy, h_true in ((prefix + "a", 0.0, 1.5), (prefix + "b", 1.0, 1.2)):
        heights[fid] = h_true + delta
        k = heights[fid] / h_true
        segs += [_wall(fid, cy + (3.0 - cy) * k, [0.0, cy]), _wall(fid, cy - (1.0 + cy) * k,
                                                                   [0.0, cy])]
        segs[-1].label = 4
        for x, lab in ((2.0, 5), (-2.0, 6)):
            pts = np.stack([np.full(20, x * k), np.linspace(-0.8, 2.8, 20)], 1)
            segs.append(segment_from_points(fid, lab, pts, np.array([0.0, cy])))
    return segs, heights


def test_a_room_without_walls_to_measure_follows_the_capture_trend():
    """Drift +2 cm per metre of path: rooms r1 (path 2 m) and r2 (4 m) measure +4 and +8 cm;
    r3 (6 m) shows one wall only, so its own floor cannot be measured: it takes the trend's
    value there, not floor_y's 0. Hand-worked MAP trend (cm; priors a ~ N(0, 3), rate b ~
    N(0, 1) per m, room departures ~ N(0, 1), the two rooms fitted exactly): minimising
    a^2/9 + b^2 + (4 - a - 2b)^2 + (8 - a - 4b)^2 gives 19a/9 + 6b = 12, 6a + 21b = 40, so
    b = 1.49, a = 1.44 and a + 6b = 10.4 cm at r3."""
    rooms, heights, path = {}, {}, {}
    for room, s in (("r1", 2.0), ("r2", 4.0)):
        rooms[room], h = _drifted_room(room, 0.02 * s)
        heights.update(h)
        path.update({f: s for f in h})
    rooms["r3"] = [_wall("r3a", 2.0, [0.0, 0.0])]
    heights["r3a"], path["r3a"] = 1.5, 6.0
    offsets, cals = calibrate_floors(rooms, heights, 0.0, path=path)
    assert cals["r1"].offset == pytest.approx(0.04, abs=0.005)
    assert cals["r2"].offset == pytest.approx(0.08, abs=0.005)
    r3 = cals["r3"]
    assert r3.applied and r3.offset == pytest.approx(0.104, abs=0.006)
    assert offsets["r3a"] == r3.offset and "trend" in r3.warning
    assert "floor calibration skipped" in r3.warning
    # without a path there is no trend: the room keeps floor_y
    _, cals = calibrate_floors(rooms, heights, 0.0)
    assert not cals["r3"].applied and cals["r3"].offset == 0.0



def test_offset_trend_is_the_drift_line_through_rooms_measured_on_their_own():
    """Rooms measured -3 cm per 10 m of path: the trend is that line, and one room's
    measurement 31 cm off (at 20 m) is down-weighted instead of lifting the line by 6 cm."""
    wide = {"prior_offset": 1.0, "prior_rate": 1.0}
    theta, cov = offset_trend([0.0, -0.03, -0.06], [0.0, 10.0, 20.0], 0.01, **wide)
    assert theta == pytest.approx([0.0, -0.003], abs=1e-6)
    # extrapolated to 30 m: the line's standard error there (a + 30 b of a 3-point fit)
    x = np.array([1.0, 30.0])
    assert np.sqrt(x @ cov @ x) == pytest.approx(0.01 * np.sqrt(1 / 3 + 20**2 / 200), rel=0.01)
    rooms = ([0.0, -0.03, 0.25, -0.09, -0.12], [0.0, 10.0, 20.0, 30.0, 40.0])
    robust, _ = offset_trend(*rooms, 0.01, **wide, rounds=20)
    plain, _ = offset_trend(*rooms, 0.01, **wide, huber=1e9)
    assert robust @ [1.0, 20.0] == pytest.approx(-0.055, abs=0.002)  # measured: -0.0550
    assert plain @ [1.0, 20.0] == pytest.approx(0.002, abs=0.002)  # least squares: +0.0020
    # the priors: one room at the start, as uncertain as the start prior -> half-way
    theta, _ = offset_trend([0.1], [0.0], 0.03, prior_offset=0.03)
    assert theta[0] == pytest.approx(0.05, abs=1e-6)
    with pytest.raises(ValueError, match="differ in length"):
        offset_trend([0.0, 0.1], [0.0], 0.01)
    with pytest.raises(ValueError, match="sigma must be > 0"):
        offset_trend([0.0], [0.0], 0.0)



def test_offset_trend_with_a_common_bias_keeps_only_the_drift_rate():
    """Rooms measured 8 cm high plus the -3 cm per 10 m drift: with ``bias_prior`` the 8 cm is
    the measurements' bias, the trend starts at the start prior's 0 and keeps the rate; without
    it the start prior (3 cm) and the data share the 8 cm: hand-worked posterior below."""
    rooms = ([0.08, 0.05, 0.02], [0.0, 10.0, 20.0])
    theta, cov = offset_trend(*rooms, 0.01, prior_offset=0.03, prior_rate=1.0, bias_prior=10.0)
    assert theta == pytest.approx([0.0, -0.003], abs=1e-4)
    # the start's uncertainty is the prior's again: the data cannot tell a from the bias
    assert np.sqrt(cov[0, 0]) == pytest.approx(0.03, rel=0.01)
    theta, _ = offset_trend(*rooms, 0.01, prior_offset=0.03, prior_rate=1.0)
    # no bias term: the line's intercept has variance 0.01**2 (1/3 + 10**2 / 200) from the data
    # (precision 12000) against the prior's 1 / 0.03**2: a = 0.08 * 12000 / (12000 + 1111)
    assert theta[0] == pytest.approx(0.08 * 12000 / (12000 + 1 / 0.0009), abs=1e-4)
    with pytest.raises(ValueError, match="bias_prior must be > 0"):
        offset_trend(*rooms, 0.01, bias_prior=0.0)
