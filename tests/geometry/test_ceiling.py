"""Wall-ceiling rescue of hidden wall-floor boundary (a ray-cast room with a bench along a wall)."""

import numpy as np
import pytest

from griha.geometry.boundary import FLOOR
from griha.geometry.camera import quat_from_yaw_pitch_roll
from griha.geometry.ceiling import (
    ceiling_lower_boundary,
    feet_seen_in_depth,
    fill_from_ceiling,
    intersect_unit_ceiling,
    pair_by_azimuth,
    photo_ceiling_height,
    rescue_hidden_floor,
    room_ceiling_height,
    storey_ceiling_heights,
)
from griha.geometry.projection import intersect_floor
from griha.geometry.raycast import render_room
from griha.geometry.runs import floor_upper_boundary

#: a 6 x 4 m room; the camera 1.5 m above the floor (floor_y 0), ceiling 2.9 m above the floor
ROOM = np.array([[0.0, 0.0], [6.0, 0.0], [6.0, 4.0], [0.0, 4.0]])
K = np.array([[200.0, 0.0, 160.0], [0.0, 200.0, 120.0], [0.0, 0.0, 1.0]])
CAM = np.array([1.5, 1.0])  # plan
T_WORLD = np.array([CAM[0], 1.5, -CAM[1]])


def _photo(bench_rows: int = 0):
    """Labels of a level photo towards the far corner (6, 4); a bench hides the foot of the
    right-hand wall in ``bench_rows`` rows above the floor boundary (floor labelled wall)."""
    d = np.array([6.0, 4.0]) - CAM
    q = quat_from_yaw_pitch_roll(float(np.arctan2(-d[0], d[1])), 0.0, 0.0)
    lab, _ = render_room(ROOM, K, 320, 240, T_WORLD, q, 0.0, 2.9)
    if bench_rows:
        uv = floor_upper_boundary(lab, border=0).astype(int)
        for u, v in uv[uv[:, 0] > 200]:  # columns of the right-hand part of the photo
            wall = lab[v - 1, u]
            lab[v: v + bench_rows, u] = wall  # the boundary seen at the bench's foot
            assert lab[v + bench_rows, u] == FLOOR
    return lab, q


def _distance_to_walls(xy):
    """Metres from each plan point to the room's nearest wall."""
    x, y = xy[:, 0], xy[:, 1]
    return np.min(np.stack([x, 6.0 - x, y, 4.0 - y]), axis=0)


def _pairs(lab, q):
    xy, ok = intersect_floor(floor_upper_boundary(lab), K, T_WORLD, q, 0.0)
    xy = xy[ok]
    cxy, cok = intersect_unit_ceiling(ceiling_lower_boundary(lab), K, T_WORLD, q)
    return xy, pair_by_azimuth(CAM, xy, cxy[cok])


def test_pairs_measure_the_ceiling_height_above_the_floor():
    lab, q = _photo()
    xy, dc = _pairs(lab, q)
    assert np.isfinite(dc).mean() > 0.95
    heights = 1.5 + np.linalg.norm(xy - CAM, axis=1) / dc
    # pixel edges (half a pixel) are the only error: the ceiling height to 2 %
    assert room_ceiling_height(heights) == pytest.approx(2.9, rel=0.02)


def test_a_photo_measures_the_ceiling_and_how_its_tilt_moves_it():
    """The derivatives against re-intersecting the same photo's rays with its pose pitched."""
    lab, q = _photo()
    d = np.array([6.0, 4.0]) - CAM
    yaw = float(np.arctan2(-d[0], d[1]))

    def measure(pitch):  # the reported pose pitched up by ``pitch``; the photo unchanged
        qq = quat_from_yaw_pitch_roll(yaw, pitch, 0.0)
        xy, ok = intersect_floor(floor_upper_boundary(lab), K, T_WORLD, qq, 0.0)
        cxy, cok = intersect_unit_ceiling(ceiling_lower_boundary(lab), K, T_WORLD, qq)
        return photo_ceiling_height(CAM, xy[ok], pair_by_azimuth(CAM, xy[ok], cxy[cok]), 1.5)

    t, j1, j2 = measure(0.0)
    assert t == pytest.approx(2.9, abs=0.01)
    for pitch in (0.003, -0.003):
        # pitched up by p: every ray's tilt e = -p in its azimuth, i.e. the tilt vector
        # -p * (-d_y, d_x) / |d| about the plan's axes
        tilt = -pitch * np.array([-d[1], d[0]]) / np.linalg.norm(d)
        moved = measure(pitch)[0] - t  # measured: +-0.0256 m, predicted +-0.0257 m
        assert abs(moved) > 0.02
        assert moved == pytest.approx(j1 * tilt[0] + j2 * tilt[1], rel=0.05)
    assert photo_ceiling_height(CAM, np.zeros((0, 2)), np.zeros(0), 1.5) is None


def test_hidden_boundary_is_moved_out_to_the_wall_and_visible_boundary_is_kept():
    lab, q = _photo()
    clean_xy, _ = _pairs(lab, q)
    hidden, q = _photo(bench_rows=12)
    xy, dc = _pairs(hidden, q)
    h = 1.5 + np.linalg.norm(xy - CAM, axis=1) / dc
    height = room_ceiling_height(h)
    assert height == pytest.approx(2.9, rel=0.02)  # the visible stretches are the mode
    before = _distance_to_walls(xy)
    assert np.median(before[before > 0.2]) > 0.3  # the bench's foot is well inside the room
    out, moved = rescue_hidden_floor(CAM, xy, dc, 1.5, height)
    after = _distance_to_walls(out)
    assert moved.sum() > 50
    assert np.all(after[moved] < 0.1)  # 10 cm at 5 m: the ceiling boundary's pixel edges
    assert np.median(after[moved]) < 0.05
    np.testing.assert_array_equal(out[~moved], xy[~moved])
    assert np.median(_distance_to_walls(clean_xy)) < 0.05


def test_an_upper_quantile_of_the_pairs_instead_of_their_mode():
    pairs = [2.5] * 30 + [3.0] * 50 + [3.3] * 20  # 100 pairs: the mode is 3.0
    assert room_ceiling_height(pairs) == 3.0
    assert room_ceiling_height(pairs, quantile=0.9) == 3.3   # beyond the 80th pair
    assert room_ceiling_height(pairs, quantile=0.2) == 2.5
    assert room_ceiling_height([3.0] * 10, quantile=0.5) is None  # too few pairs either way
    with pytest.raises(ValueError, match=r"quantile must lie in \(0, 1\), got 65"):
        room_ceiling_height(pairs, quantile=65)


def test_ceiling_height_needs_enough_pairs_and_lengths_must_match():
    assert room_ceiling_height([2.9] * 10) is None
    assert room_ceiling_height([np.nan] * 40) is None
    with pytest.raises(ValueError, match="3 floor points but 2 ceiling distances"):
        rescue_hidden_floor([0, 0], np.ones((3, 2)), [1.0, 1.0], 1.5, 2.9)


def test_a_room_measured_far_below_the_storey_takes_the_storeys_ceiling():
    heights = {"a": 3.0, "b": 3.04, "c": 2.98, "d": 2.8, "e": 3.5, "f": None}
    # median of the five measured rooms 3.0: d is 0.2 m below it, e above (kept), f unmeasured
    assert storey_ceiling_heights(heights, 0.1) == {
        "a": 3.0, "b": 3.04, "c": 2.98, "d": 3.0, "e": 3.5, "f": None}
    assert storey_ceiling_heights(heights, 0.25) == heights  # nobody that far below
    two = {"a": 3.0, "b": 2.5, "c": None}  # two measured rooms are no storey
    assert storey_ceiling_heights(two, 0.1) == two


def test_a_photo_without_ceiling_pairs_nothing():
    lab, q = _photo()
    lab[lab == 2] = 3  # no ceiling in view
    xy, dc = _pairs(lab, q)
    assert np.isnan(dc).all()
    out, moved = rescue_hidden_floor(CAM, xy, dc, 1.5, 2.9)
    assert not moved.any()


def test_columns_without_floor_get_walls_from_the_ceiling_on_the_walls():
    """The right half of the photo loses its floor (labelled wall, as a photo whose wall foot
    is out of frame): those columns get wall points from the ceiling, on the room's walls."""
    lab, q = _photo()
    cut = lab.copy()
    cut[:, 160:][cut[:, 160:] == FLOOR] = cut[:, 160:].max()
    xy, ok = intersect_floor(floor_upper_boundary(cut), K, T_WORLD, q, 0.0)
    cxy, cok = intersect_unit_ceiling(ceiling_lower_boundary(cut), K, T_WORLD, q)
    out, added = fill_from_ceiling(CAM, xy[ok], cxy[cok], 2.9 - 1.5)
    assert 130 < added.sum() < 165  # about the 158 columns right of the cut
    np.testing.assert_array_equal(out[~added], xy[ok])  # floor points kept, in their order
    assert np.all(_distance_to_walls(out[added]) < 0.1)
    # the points run left to right across the photo: those right of the cut come last
    assert added[-130:].all() and not added[5:-160].any()
    # nothing to add where the floor boundary covers every column, or without a ceiling height
    _, none = fill_from_ceiling(CAM, *(a[o] for a, o in [(xy, ok)]), cxy[cok][:0], 1.4)
    assert not none.any()
    full, _ = intersect_floor(floor_upper_boundary(lab), K, T_WORLD, q, 0.0)
    _, none = fill_from_ceiling(CAM, full, cxy[cok], 1.4)
    assert none.sum() < 5
    _, none = fill_from_ceiling(CAM, xy[ok], cxy[cok], 0.0)
    assert not none.any()


def test_a_floor_point_beyond_the_ceilings_wall_is_pulled_in_when_asked():
    """1.6 m of ceiling above the camera and unit-ceiling distance 2.5: the wall is 4 m away.
    A floor point at 5 m (25 % beyond it) cannot be a wall's foot; one at 4.2 m (5 %) is
    within the tolerance; one at 3 m is hidden and moved out as before."""
    xy = [[0.0, 5.0], [0.0, 4.2], [0.0, 3.0]]
    kept, moved = rescue_hidden_floor([0, 0], xy, [2.5, 2.5, 2.5], 1.5, 3.1)
    assert kept.tolist() == [[0.0, 5.0], [0.0, 4.2], [0.0, 4.0]]
    assert moved.tolist() == [False, False, True]
    out, moved = rescue_hidden_floor([0, 0], xy, [2.5, 2.5, 2.5], 1.5, 3.1, pull_in=0.1)
    assert np.round(out, 9).tolist() == [[0.0, 4.0], [0.0, 4.2], [0.0, 4.0]]
    assert moved.tolist() == [True, False, True]


def _bench_photo(bench_rows: int = 12, bench_factor: float = 0.8):
    """Labels and depth of ``_photo``'s view with a bench hiding the right-hand wall's foot.

    In the columns right of u = 200 the floor boundary is seen ``bench_rows`` lower (the
    bench's foot), and the rows just above that boundary (the bench's front, where the empty
    room shows floor) are ``bench_factor`` times as far as the wall above them.
    """
    lab, q = _photo()
    depth = render_room(ROOM, K, 320, 240, T_WORLD, q, 0.0, 2.9)[1].copy()
    for u, v in floor_upper_boundary(lab, border=0).astype(int):
        if u > 200:
            wall = lab[v - 1, u]
            lab[v: v + bench_rows, u] = wall
            depth[v: v + bench_rows, u] = bench_factor * depth[v - 1, u]
    return lab, q, depth


def test_depth_shows_which_feet_furniture_hides():
    lab, q, depth = _bench_photo()
    uv = floor_upper_boundary(lab)
    xy, ok = intersect_floor(uv, K, T_WORLD, q, 0.0)
    xy, uv = xy[ok], uv[ok]
    ceiling = ceiling_lower_boundary(lab)
    seen = feet_seen_in_depth(xy, 0.0, ceiling, depth, K, T_WORLD, q, (320, 240))
    right = uv[:, 0] > 203  # the band of 2-6 rows above the bench's foot lies on the bench
    left = uv[:, 0] < 198
    assert not seen[right].any()
    assert seen[left].all()
    # a point that is a pixel edge up to rounding error reads the same pixels either side
    for eps in (1e-9, -1e-9):
        assert (feet_seen_in_depth(xy + eps, 0.0, ceiling + eps, depth, K, T_WORLD, q,
                                   (320, 240)) == seen).all()
    # only the ratio of two depths counts: a map at twice the scale, or a quarter of the
    # resolution, judges alike
    assert (feet_seen_in_depth(xy, 0.0, ceiling, 2.0 * depth, K, T_WORLD, q, (320, 240))
            == seen).all()
    small = depth[::4, ::4]
    seen4 = feet_seen_in_depth(xy, 0.0, ceiling, small, K, T_WORLD, q, (320, 240))
    assert not seen4[right].any() and seen4[left].all()
    # a nearer bench front than the tolerance allows is not enough: 0.95 of the wall's range
    _, _, shallow = _bench_photo(bench_factor=0.95)
    assert feet_seen_in_depth(xy, 0.0, ceiling, shallow, K, T_WORLD, q, (320, 240)).all()


def test_feet_without_depth_or_ceiling_are_not_judged():
    lab, q, depth = _bench_photo()
    xy, ok = intersect_floor(floor_upper_boundary(lab), K, T_WORLD, q, 0.0)
    xy = xy[ok]
    ceiling = ceiling_lower_boundary(lab)
    assert feet_seen_in_depth(xy, 0.0, ceiling, np.zeros_like(depth), K, T_WORLD, q,
                              (320, 240)).all()
    assert feet_seen_in_depth(xy, 0.0, ceiling[:1], depth, K, T_WORLD, q, (320, 240)).all()
    left_only = ceiling[ceiling[:, 0] < 100]
    seen = feet_seen_in_depth(xy, 0.0, left_only, depth, K, T_WORLD, q, (320, 240))
    assert seen.all()  # the bench's columns have no ceiling boundary to compare with
    assert feet_seen_in_depth(np.zeros((0, 2)), 0.0, ceiling, depth, K, T_WORLD, q,
                              (320, 240)).shape == (0,)
