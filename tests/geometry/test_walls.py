import numpy as np
import pytest

from griha.geometry.walls import (
    RoomFitError,
    adjust_to_corner_rays,
    correct_photo_yaw,
    fit_room_rectangle,
    photo_yaw_correction,
    segment_from_points,
)


def _wall(a, b, n=40):
    s = np.linspace(0.1, 0.9, n)[:, None]
    return np.asarray(a, float) + s * (np.asarray(b, float) - a)


def _segments(rect=((0, 0), (4, 3)), offsets=None, cam=(2.0, 1.5)):
    (x0, y0), (x1, y1) = rect
    offsets = offsets or {}
    walls = {
        "bottom": _wall((x0, y0), (x1, y0)), "right": _wall((x1, y0), (x1, y1)),
        "top": _wall((x1, y1), (x0, y1)), "left": _wall((x0, y1), (x0, y0)),
    }
    segs = []
    for photo, names in enumerate((("bottom", "right"), ("right", "top"), ("top", "left"),
                                   ("left", "bottom"))):
        for k, name in enumerate(names):
            pts = walls[name] + np.asarray(offsets.get((photo, name), (0.0, 0.0)))
            segs.append(segment_from_points(f"f{photo}", 3 + k, pts, np.array(cam)))
    return segs


def test_exact_rectangle():
    fit = fit_room_rectangle(_segments(), 0.0)
    assert sorted(map(tuple, np.round(fit.polygon, 9))) == [(0, 0), (0, 3), (4, 0), (4, 3)]
    assert fit.frames == ["f0", "f1", "f2", "f3"]


def test_each_photo_counts_once_and_outlier_photo_is_rejected():
    # photo 0 sees the bottom wall 2 cm low, photo 3 sees it right: mean of the two
    fit = fit_room_rectangle(_segments(offsets={(0, "bottom"): (0, -0.02)}), 0.0)
    assert fit.polygon[:, 1].min() == pytest.approx(-0.01)
    segs = _segments()
    extra = [segment_from_points(f"g{i}", 3, _wall((0, 3 + d), (4, 3 + d)), np.array([2, 1.5]))
             for i, d in enumerate((0.001, -0.001, 0.002, 0.25))]
    fit = fit_room_rectangle(segs + extra, 0.0)  # the photo 25 cm off is rejected (3 MAD)
    assert fit.polygon[:, 1].max() == pytest.approx(3.0, abs=0.002)
    assert not fit.warnings
    far = segment_from_points("h", 3, _wall((0, 3.8), (4, 3.8)), np.array([2, 1.5]))
    fit = fit_room_rectangle(segs + [far], 0.0)  # 80 cm off: a second candidate wall
    assert fit.polygon[:, 1].max() == pytest.approx(3.0)
    assert any("candidate walls" in w for w in fit.warnings)


def test_range_power_weighs_near_photos_more():
    # the bottom wall (y = 0) seen right by two photos 1.5 m away, and 2.4 cm low by one 0.5 m
    # above it; equal weights: the mean -0.8 cm; range_power 2: weights 1 / (1 + r^2)
    segs = _segments()
    near = segment_from_points("g", 3, _wall((0, -0.024), (4, -0.024)), np.array([2.0, 0.5]))
    fit = fit_room_rectangle(segs + [near], 0.0)
    assert fit.polygon[:, 1].min() == pytest.approx(-0.008)
    w_far, w_near = 1 / (1 + 1.5**2), 1 / (1 + 0.524**2)
    fit = fit_room_rectangle(segs + [near], 0.0, range_power=2.0)
    assert fit.polygon[:, 1].min() == pytest.approx(-0.024 * w_near / (w_near + 2 * w_far))
    with pytest.raises(ValueError, match="range_power"):
        fit_room_rectangle(segs, 0.0, range_power=-1.0)


@pytest.mark.parametrize("support", ["points", "consensus"])
def test_a_photo_with_a_run_in_front_of_its_wall_counts_its_outer_run(support):
    # photo 0 sees the right wall (x = 4) and, in front of it, a desk's foot at x = 3.9 (a
    # learned boundary that stops at the desk); photo 1 sees the wall alone
    segs = _segments()
    desk = segment_from_points("f0", 9, _wall((3.9, 0.5), (3.9, 1.5)), np.array([2.0, 1.5]))
    mean = fit_room_rectangle(segs + [desk], 0.0, support=support)
    outer = fit_room_rectangle(segs + [desk], 0.0, support=support, photo_offset="outer")
    assert mean.polygon[:, 0].max() == pytest.approx((3.95 + 4.0) / 2)  # f0: (3.9 + 4) / 2
    assert outer.polygon[:, 0].max() == pytest.approx(4.0)
    # a quarter of the way from f0's mean (3.95) to its outer run (4.0): 3.9625; with f1's 4.0
    quarter = fit_room_rectangle(segs + [desk], 0.0, support=support, photo_offset=0.25)
    assert quarter.polygon[:, 0].max() == pytest.approx((3.9625 + 4.0) / 2)
    # on the left (side -1) the outer run is the smaller offset
    segs = _segments()
    desk = segment_from_points("f2", 9, _wall((0.2, 2.5), (0.2, 1.5)), np.array([2.0, 1.5]))
    outer = fit_room_rectangle(segs + [desk], 0.0, support=support, photo_offset="outer")
    assert outer.polygon[:, 0].min() == pytest.approx(0.0)
    for bad in ("median", 1.5, -0.1):
        with pytest.raises(ValueError, match="photo_offset"):
            fit_room_rectangle(segs, 0.0, photo_offset=bad)


@pytest.mark.parametrize("support", ["points", "consensus"])
def test_runs_within_the_outer_gap_are_averaged_with_the_outer_run(support):
    # photo 0's desk run at x = 3.9 lies 0.1 m inside its wall run at x = 4.0: a gap of
    # 0.15 m averages the two (3.95, with photo 1's 4.0: 3.975), one of 0.05 m keeps 4.0
    segs = _segments()
    desk = segment_from_points("f0", 9, _wall((3.9, 0.5), (3.9, 1.5)), np.array([2.0, 1.5]))
    wide = fit_room_rectangle(segs + [desk], 0.0, support=support, photo_offset="outer",
                              outer_gap=0.15)
    assert wide.polygon[:, 0].max() == pytest.approx((3.95 + 4.0) / 2)
    narrow = fit_room_rectangle(segs + [desk], 0.0, support=support, photo_offset="outer",
                                outer_gap=0.05)
    assert narrow.polygon[:, 0].max() == pytest.approx(4.0)
    for bad in (-0.1, float("nan"), "0.1"):
        with pytest.raises(ValueError, match="outer_gap"):
            fit_room_rectangle(segs, 0.0, outer_gap=bad)


def test_rotated_frame():
    theta = np.radians(17)
    R = np.array([[np.cos(theta), -np.sin(theta)], [np.sin(theta), np.cos(theta)]])
    segs = [segment_from_points(s.frame, s.label, s.points @ R.T, s.camera @ R.T)
            for s in _segments()]
    fit = fit_room_rectangle(segs, theta)
    assert abs(np.linalg.det(np.stack([fit.polygon[1] - fit.polygon[0],
                                       fit.polygon[3] - fit.polygon[0]]))) == pytest.approx(12.0)


def test_missing_wall_is_an_error():
    segs = [s for s in _segments() if not np.allclose(s.points[:, 0], 0.0)]
    with pytest.raises(RoomFitError, match="left") as err:
        fit_room_rectangle(segs, 0.0)
    assert err.value.missing == ["left"]
    with pytest.raises(RoomFitError, match="no wall-floor") as err:
        fit_room_rectangle([], 0.0)
    assert err.value.missing == []


def test_yaw_correction_undoes_a_turned_photo():
    segs = [s for s in _segments() if s.frame == "f0"]
    angle = np.radians(1.5)
    R = np.array([[np.cos(angle), -np.sin(angle)], [np.sin(angle), np.cos(angle)]])
    turned = [segment_from_points(s.frame, s.label, (s.points - s.camera) @ R.T + s.camera,
                                  s.camera) for s in segs]
    est = photo_yaw_correction(turned, 0.0)
    assert np.degrees(est) == pytest.approx(1.5, abs=1e-6)
    back = correct_photo_yaw(turned, est)
    np.testing.assert_allclose(back[0].points, segs[0].points, atol=1e-9)


def test_short_segments_are_dropped():
    assert segment_from_points("f", 3, np.zeros((3, 2)), np.zeros(2)) is None
    assert segment_from_points("f", 3, _wall((0, 0), (0.1, 0)), np.zeros(2)) is None


def test_photo_offset_registers_a_shifted_photo():
    from griha.geometry.walls import photo_offset

    room = np.array([[0, 0], [4, 0], [4, 3], [0, 3]], float)
    segs = [s for s in _segments(offsets={(0, "bottom"): (0.0, -0.04), (0, "right"): (0.03, 0.0)})
            if s.frame == "f0"]
    np.testing.assert_allclose(photo_offset(segs, room, 0.0), [-0.03, 0.04], atol=1e-9)
    far = [segment_from_points("f", 3, _wall((0, -1.0), (4, -1.0)), np.array([2.0, 1.5]))]
    np.testing.assert_allclose(photo_offset(far, room, 0.0), [0.0, 0.0])


def test_fill_missing_places_a_missing_wall_at_the_points_percentile():
    segs = [s for s in _segments() if not np.allclose(s.points[:, 0], 0.0)]
    fit = fit_room_rectangle(segs, 0.0, fill_missing=True)
    xs = np.concatenate([s.points[:, 0] for s in segs])
    assert fit.polygon[:, 0].min() == pytest.approx(np.percentile(xs, 5))
    assert fit.polygon[:, 0].max() == pytest.approx(4.0)  # the seen walls are unchanged
    assert any("left side: no wall segment" in w for w in fit.warnings)
    # no boundary point at all left of the cameras: still an error
    right_only = [s for s in segs if s.points[:, 0].min() > 2.0]
    with pytest.raises(RoomFitError):
        fit_room_rectangle(right_only, 0.0, fill_missing=True)


def _ray(cam, corner):
    d = np.asarray(corner, float) - cam
    return np.asarray(cam, float), d / np.linalg.norm(d)


def test_a_missing_wall_is_placed_where_corner_rays_meet_the_neighbouring_walls():
    """Room x in [0, 4], y in [0, 3] without its left wall's segments; a photo at (2.5, 1)
    sees the corner (0, 3) along (-2.5, 2): that ray meets the top wall y = 3 at x = 0."""
    segs = [s for s in _segments() if not np.allclose(s.points[:, 0], 0.0)]
    rays = [_ray((2.5, 1.0), (0.0, 3.0)), _ray((2.5, 1.0), (4.0, 3.0))]  # the second: right
    fit = fit_room_rectangle(segs, 0.0, fill_missing=True, corner_rays=rays)
    assert fit.polygon[:, 0].min() == pytest.approx(0.0, abs=1e-9)
    assert any("left side: no wall segment; placed where 1 photo(s) see the room's corners"
               in w for w in fit.warnings)
    # a ray that would meet a neighbour behind its camera or on the other side is not used
    away = [_ray((2.5, 1.0), (4.0, 0.0))]
    fit = fit_room_rectangle(segs, 0.0, fill_missing=True, corner_rays=away)
    assert any("percentile" in w for w in fit.warnings)


def test_corner_rays_pull_a_wall_that_one_photo_puts_too_far():
    """Right wall seen by one photo 20 cm too far (x = 4.2, standard deviation 5 cm); two
    photos near it look along it at the right-hand corners (4, 0) and (4, 3), 2.8 m away
    (sd 2.8 cm each, almost all of it across x). Hand-worked, without the Huber weights and
    the small coupling to the top and bottom walls: x = (4.2 / 0.05**2 + 2 * 4.0 / 0.0284**2)
    / (1 / 0.05**2 + 2 / 0.0284**2) = 4.028; the Huber weights then take the wall's own
    observation (3.4 sd off) down and bring it closer still (measured: 4.017)."""
    segs = [s for s in _segments(offsets={(0, "right"): (0.2, 0.0)})
            if not (s.frame == "f1" and np.allclose(s.points[:, 0], 4.0))]
    fit0 = fit_room_rectangle(segs, 0.0)
    assert fit0.polygon[:, 0].max() == pytest.approx(4.2)
    rays = [_ray((3.7, 0.2), (4.0, 3.0)), _ray((3.7, 2.8), (4.0, 0.0))]
    fit = fit_room_rectangle(segs, 0.0, corner_rays=rays, corner_adjust=True)
    xs, ys = fit.polygon[:, 0], fit.polygon[:, 1]
    assert 4.0 <= xs.max() < 4.03
    assert xs.min() == pytest.approx(0.0, abs=0.005) and ys.min() == pytest.approx(0.0, abs=0.02)
    assert ys.max() == pytest.approx(3.0, abs=0.02)
    assert any("corner rays" in w for w in fit.warnings)
    # walls that already agree with the rays are left where they are
    walls = {(w.axis, s): w for w, s in zip(fit_room_rectangle(_segments(), 0.0).walls,
                                               (-1, 1, 1, -1), strict=True)}
    assert adjust_to_corner_rays(walls, rays, 0.0) == 2
    assert [walls[k].offset for k in ((1, -1), (1, 1), (0, -1), (0, 1))] == pytest.approx(
        [0.0, 4.0, 0.0, 3.0])


def test_askew_segments_are_ignored_with_one_warning_per_photo():
    cam = np.array([2.0, 1.5])
    askew = [segment_from_points("f9", 100 + k, _wall((1.0 + k, 1.0), (1.8 + k, 1.3)), cam)
             for k in range(2)]  # atan(0.3 / 0.8) = 20.6 deg off the x axis
    fit = fit_room_rectangle(_segments() + askew, 0.0, axis_tolerance_deg=15.0)
    assert "f9" not in fit.frames
    assert sorted(map(tuple, np.round(fit.polygon, 9))) == [(0, 0), (0, 3), (4, 0), (4, 3)]
    msgs = [w for w in fit.warnings if w.startswith("f9")]
    assert msgs == ["f9: 2 wall segments run +21 to +21 deg off the building's axes; ignored"]


@pytest.mark.parametrize(("support", "right_x"), [("points", 5.5), ("consensus", 4.0)])
def test_one_photo_far_off_against_four_that_agree(support, right_x):
    """Four photos (f0, f1, g0, g1; 40 points each) see the right wall at x = 4; one photo's
    boundary puts it at x = 5.5 with 200 points. Most points: the far one; most photos: x = 4."""
    segs = _segments()
    cam = np.array([2.0, 1.5])
    for k in range(2):
        segs.append(segment_from_points(f"g{k}", 3, _wall((4, 0), (4, 3)), cam))
    segs.append(segment_from_points("far", 3, _wall((5.5, 0), (5.5, 3), n=200), cam))
    fit = fit_room_rectangle(segs, 0.0, support=support)
    xs = sorted({round(float(x), 6) for x in fit.polygon[:, 0]})
    assert xs == [0.0, right_x]


def test_a_wall_with_the_rooms_own_cameras_outside_it_moves_out_beyond_them():
    """Room x in [0, 4], y in [0, 3] whose left wall a corner ray put at x = 1.6 (the ray met
    the wrong corner): the cameras at x = 1.2 and 0.8 stood outside it, so the left wall moves
    to 0.3 m beyond the farthest, x = 0.5; the other walls (cameras inside) stay."""
    segs = [s for s in _segments() if not np.allclose(s.points[:, 0], 0.0)]
    rays = [_ray((2.5, 1.0), (1.6, 3.0))]
    fit = fit_room_rectangle(segs, 0.0, fill_missing=True, corner_rays=rays)
    assert fit.polygon[:, 0].min() == pytest.approx(1.6)  # without the cameras
    cams = [(2.0, 1.5), (0.8, 2.0), (1.2, 1.0), (3.5, 1.0)]
    fit = fit_room_rectangle(segs, 0.0, fill_missing=True, corner_rays=rays, cameras=cams)
    assert fit.polygon[:, 0].min() == pytest.approx(0.5)
    assert fit.polygon[:, 0].max() == pytest.approx(4.0)
    assert sorted(fit.polygon[:, 1]) == pytest.approx([0, 0, 3, 3])
    assert any("left side: 2 of the room's own camera(s) stood outside it; moved out 1.10 m"
               in w for w in fit.warnings)
    # in a turned frame the same, and cameras inside every wall change nothing
    theta = np.deg2rad(30.0)
    R = np.array([[np.cos(theta), -np.sin(theta)], [np.sin(theta), np.cos(theta)]])
    turned = [segment_from_points(s.frame, s.label, s.points @ R.T, R @ s.camera)
              for s in segs]
    fit = fit_room_rectangle(turned, theta, fill_missing=True,
                             corner_rays=[(R @ o, R @ d) for o, d in rays],
                             cameras=np.asarray(cams) @ R.T, camera_margin=0.2)
    xs = (fit.polygon @ R)[:, 0]  # back to the room's frame
    assert xs.min() == pytest.approx(0.6) and xs.max() == pytest.approx(4.0)
    full = fit_room_rectangle(_segments(), 0.0, cameras=cams)
    assert sorted(map(tuple, np.round(full.polygon, 9))) == [(0, 0), (0, 3), (4, 0), (4, 3)]
    assert not any("outside" in w for w in full.warnings)


def test_frame_weights_let_a_firm_far_photo_outvote_a_smeared_near_one():
    """The top wall (y = 3) seen by photo f1 and f2 of the square protocol; a near photo "n"
    (0.8 m from the wall, 3 segments of 60 points) puts it 1.2 m in, at y = 1.8 (a desk's
    feet), and f1, f2 see it only from 1.5 m. Without weights: two photos against one, the
    wall stays. With f2 dropped, one photo each: the near photo's points (60 / (1 + 0.8^2)
    each) beat f1's (40 / (1 + 1.5^2)) and the room comes out 1.8 m deep. With the layout's
    support as votes (n 0.2, f1 0.6), f1 wins again."""
    segs = [s for s in _segments() if not (s.frame == "f2" and s.points[:, 1].min() > 2.9)]
    cam = np.array([2.0, 1.0])
    for k in range(3):
        segs.append(segment_from_points("n", 3 + k, _wall((0.5 + k, 1.8), (1.5 + k, 1.8), n=60),
                                        cam))
    fit = fit_room_rectangle(segs, 0.0, support="consensus")
    assert fit.polygon[:, 1].max() == pytest.approx(1.8)
    fit = fit_room_rectangle(segs, 0.0, support="consensus",
                             frame_weights={"n": 0.2, "f1": 0.6})
    assert fit.polygon[:, 1].max() == pytest.approx(3.0)
    # a photo not listed votes 1: n at weight 1 against f1 at 0.6 wins again
    fit = fit_room_rectangle(segs, 0.0, support="consensus", frame_weights={"f1": 0.6})
    assert fit.polygon[:, 1].max() == pytest.approx(1.8)
