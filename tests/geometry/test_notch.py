import numpy as np
import pytest
from shapely.geometry import Polygon

from griha.geometry.manhattan import from_manhattan
from griha.geometry.notch import Notch, find_notch, notched_polygon, rays_cross_box
from griha.geometry.walls import fit_room_rectangle, segment_from_points

RECT = np.array([0.0, 0.0, 4.0, 3.0])


def _seg(frame, a, b, cam, theta=0.0, n=40):
    """Wall points from plan point a to b (Manhattan frame), seen from cam."""
    s = np.linspace(0.0, 1.0, n)[:, None]
    pts = np.asarray(a, float) + s * (np.asarray(b, float) - np.asarray(a, float))
    return segment_from_points(frame, 3, from_manhattan(pts, theta),
                               from_manhattan(np.asarray(cam, float), theta))


def _l_room(theta=0.0, inner=("x", "y")):
    """A 4 x 3 room without its top-right 1 x 1 corner, photographed into its corners."""
    c1, c2 = (1.0, 1.0), (2.0, 1.6)
    segs = [
        _seg("f0", (0.0, 0.0), (4.0, 0.0), c1, theta),   # bottom
        _seg("f0", (0.0, 0.0), (0.0, 3.0), c1, theta),   # left
        _seg("f1", (4.0, 0.0), (4.0, 2.0), c2, theta),   # right, up to the notch
        _seg("f2", (0.0, 3.0), (3.0, 3.0), c1, theta),   # top, up to the notch
    ]
    if "y" in inner:
        segs.append(_seg("f1", (3.0, 2.0), (4.0, 2.0), c2, theta))  # notch wall y = 2
    if "x" in inner:
        segs.append(_seg("f2", (3.0, 2.0), (3.0, 3.0), c1, theta))  # notch wall x = 3
    return segs


@pytest.mark.parametrize("corner,area", [((-1, -1), 11.0), ((1, -1), 11.0), ((1, 1), 11.0),
                                         ((-1, 1), 11.0)])
def test_notched_polygon_every_corner(corner, area):
    x = 1.0 if corner[0] < 0 else 3.0
    y = 1.0 if corner[1] < 0 else 2.0
    poly = notched_polygon(RECT, Notch(corner, x, y, "xy", 0))
    shape = Polygon(poly)
    assert poly.shape == (6, 2)
    assert shape.is_valid and shape.exterior.is_ccw
    assert shape.area == pytest.approx(area)


def test_rays_cross_box_edges():
    lo, hi = np.array([1.0, 1.0]), np.array([2.0, 2.0])
    cams = np.array([[0.0, 1.0], [0.0, 0.0], [1.5, 1.5], [0.0, 0.0]])
    ends = np.array([[3.0, 1.0], [0.9, 5.0], [1.6, 1.6], [1.5, 1.5]])
    # along the box's edge (not inside), left of it, wholly inside, ending inside
    assert rays_cross_box(cams, ends, lo, hi).tolist() == [False, False, True, True]


@pytest.mark.parametrize("theta", [0.0, 0.3])
def test_both_inner_walls_give_the_notch(theta):
    segs = _l_room(theta)
    fit = fit_room_rectangle(segs, theta)
    found = find_notch(fit.polygon, segs, theta)
    assert found is not None
    notch, rect_m = found
    assert notch.corner == (1, 1) and notch.seen == "xy"
    assert (notch.x, notch.y) == pytest.approx((3.0, 2.0), abs=1e-6)
    assert rect_m == pytest.approx(RECT, abs=1e-6)


def test_one_inner_wall_takes_the_middle_of_what_the_photos_allow():
    # Only the notch wall x = 3 is seen, from y = 2.2 up; the right wall is seen up to y = 1.6.
    c1, c2 = (1.0, 1.0), (2.0, 1.6)
    segs = [
        _seg("f0", (0.0, 0.0), (4.0, 0.0), c1), _seg("f0", (0.0, 0.0), (0.0, 3.0), c1),
        _seg("f1", (4.0, 0.0), (4.0, 1.6), c2), _seg("f2", (0.0, 3.0), (3.0, 3.0), c1),
        _seg("f2", (3.0, 2.2), (3.0, 3.0), c1),
    ]
    notch, _ = find_notch(fit_room_rectangle(segs, 0.0).polygon, segs, 0.0)
    assert notch.corner == (1, 1) and notch.seen == "x"
    # depth from the top between 0.8 (the inner wall's end) and 1.4 (the right wall's end)
    assert notch.x == pytest.approx(3.0, abs=1e-6)
    assert notch.y == pytest.approx(3.0 - 1.1, abs=0.03)


def test_rectangle_without_inner_wall_has_no_notch():
    c = (2.0, 1.5)
    segs = [_seg("f0", (0, 0), (4, 0), c), _seg("f1", (4, 0), (4, 3), c),
            _seg("f2", (4, 3), (0, 3), c), _seg("f3", (0, 3), (0, 0), c)]
    assert find_notch(fit_room_rectangle(segs, 0.0).polygon, segs, 0.0) is None


def test_a_desk_edge_is_no_notch_when_the_corner_is_seen():
    # A boundary that stops at a desk (x = 3, y from 2 to 3) looks like the notch's inner
    # wall; three kinds of evidence show that the corner behind it is part of the room.
    desk = _seg("f2", (3.0, 2.0), (3.0, 3.0), (1.0, 1.0))
    base = _l_room(inner=())
    # 1. another photo sees the right wall over its whole height
    segs = [*base[:2], _seg("f1", (4.0, 0.0), (4.0, 3.0), (2.0, 1.6)), base[3], desk]
    assert find_notch(fit_room_rectangle(segs, 0.0).polygon, segs, 0.0) is None
    # 2. a boundary point lies inside the corner
    segs = [*base, desk, _seg("f3", (3.6, 2.4), (3.6, 2.8), (3.8, 0.5))]
    assert find_notch(fit_room_rectangle(segs, 0.0).polygon, segs, 0.0) is None
    # 3. a camera beside the corner sees the top wall through it
    segs = [*base, desk, _seg("f3", (1.5, 3.0), (2.5, 3.0), (3.9, 1.9))]
    assert find_notch(fit_room_rectangle(segs, 0.0).polygon, segs, 0.0) is None
    # without that camera's photo the same segments are an L room
    assert find_notch(fit_room_rectangle(segs[:-1], 0.0).polygon, segs[:-1], 0.0) is not None


def test_notch_too_small_is_ignored():
    segs = _l_room()
    assert find_notch(fit_room_rectangle(segs, 0.0).polygon, segs, 0.0, min_side=1.2) is None


def test_rectangle_fitted_to_the_inner_wall_is_widened():
    # The photos see the notch wall x = 3 more than the right wall: the rectangle fit takes
    # x = 3 as its right side; the notch search starts from the room's full width.
    segs = _l_room()
    segs[2] = _seg("f1", (4.0, 0.0), (4.0, 2.0), (2.0, 1.6), n=12)
    for k in range(3):
        segs.append(_seg(f"g{k}", (3.0, 2.0), (3.0, 3.0), (1.5, 2.0)))
    fit = fit_room_rectangle(segs, 0.0)
    assert np.max(fit.polygon[:, 0]) == pytest.approx(3.0, abs=1e-6)
    notch, rect_m = find_notch(fit.polygon, segs, 0.0)
    assert rect_m[2] == pytest.approx(4.0, abs=1e-6)
    area = Polygon(notched_polygon(rect_m, notch)).area
    assert area == pytest.approx(11.0, abs=1e-6)


def test_far_stray_points_do_not_widen_the_room():
    # A boundary that runs on to the horizon (points up to 22 m from their camera, as a
    # learned boundary near the horizon projects) would make the room 22 m long.
    segs = [*_l_room(), _seg("f9", (1.0, 0.0), (23.0, 0.0), (1.0, 1.0))]
    notch, rect_m = find_notch(fit_room_rectangle(segs, 0.0).polygon, segs, 0.0)
    assert rect_m == pytest.approx(RECT, abs=1e-6)
    assert (notch.x, notch.y) == pytest.approx((3.0, 2.0), abs=1e-6)


def test_without_widening_the_search_keeps_the_fitted_rectangle():
    # (the network's layouts: boundaries stray beyond the walls, so they may not widen it)
    segs = _l_room()
    segs[2] = _seg("f1", (4.0, 0.0), (4.0, 2.0), (2.0, 1.6), n=12)
    segs += [_seg(f"g{k}", (3.0, 2.0), (3.0, 3.0), (1.5, 2.0)) for k in range(3)]
    assert find_notch(fit_room_rectangle(segs, 0.0).polygon, segs, 0.0, widen=0) is None
    assert find_notch(fit_room_rectangle(segs, 0.0).polygon, segs, 0.0, widen=1) is not None


def test_notch_options_are_checked():
    from griha.pipeline import PlanOptions

    with pytest.raises(ValueError, match="notch_min_side"):
        PlanOptions(notch_min_side=0.0).resolved("floorplane", "oracle")
    with pytest.raises(ValueError, match="notch_widen"):
        PlanOptions(notch_widen=-1).resolved("floorplane", "oracle")
    with pytest.raises(ValueError, match="notch_widen"):
        PlanOptions(notch_widen=1.5).resolved("floorplane", "oracle")
    with pytest.raises(ValueError, match="notch_max"):
        PlanOptions(notch_max=0).resolved("floorplane", "oracle")
    with pytest.raises(ValueError, match="notch_corner_gap"):
        PlanOptions(notch_corner_gap=-1.0).resolved("floorplane", "model")
    opts = PlanOptions().resolved("floorplane", "oracle")
    assert opts.notches is True and opts.notch_widen == 1 and opts.notch_max == 4
    opts = PlanOptions().resolved("floorplane", "model")
    assert opts.notches is False and opts.notch_widen == 0
    assert opts.notch_corners is True and opts.notch_corner_gap == 1.0


def _t_room():
    """A 6 x 4 room without its two top corners (1.5 x 1.5 each): a T, eight corners."""
    c = (3.0, 1.0)
    return [
        _seg("f0", (0.0, 0.0), (6.0, 0.0), c), _seg("f0", (0.0, 0.0), (0.0, 2.5), c),
        _seg("f1", (6.0, 0.0), (6.0, 2.5), c), _seg("f1", (1.5, 4.0), (4.5, 4.0), c),
        _seg("f2", (0.0, 2.5), (1.5, 2.5), c), _seg("f2", (1.5, 2.5), (1.5, 4.0), c),
        _seg("f3", (4.5, 2.5), (6.0, 2.5), c), _seg("f3", (4.5, 2.5), (4.5, 4.0), c),
    ]


def test_two_notches_make_a_t_room():
    from griha.geometry.notch import find_notches

    segs = _t_room()
    fit = fit_room_rectangle(segs, 0.0)
    notches, rect_m = find_notches(fit.polygon, segs, 0.0)
    assert sorted(n.corner for n in notches) == [(-1, 1), (1, 1)]
    poly = notched_polygon(rect_m, notches)
    assert poly.shape == (8, 2)
    shape = Polygon(poly)
    assert shape.is_valid and shape.exterior.is_ccw
    assert shape.area == pytest.approx(24.0 - 2 * 1.5 * 1.5, abs=1e-6)
    # one corner at most: the better-supported notch alone
    one, _ = find_notches(fit.polygon, segs, 0.0, max_notches=1)
    assert len(one) == 1 and find_notch(fit.polygon, segs, 0.0)[0] == one[0]


def test_notches_closer_than_min_side_are_not_both_cut():
    from griha.geometry.notch import Notch, _apart

    rect = np.array([0.0, 0.0, 6.0, 4.0])
    left, right = Notch((-1, 1), 2.9, 2.5, "xy", 10), Notch((1, 1), 3.2, 2.5, "xy", 9)
    assert not _apart(left, right, rect, 0.6)  # 0.3 m of top wall left between them
    assert _apart(left, Notch((1, 1), 3.6, 2.5, "xy", 9), rect, 0.6)
    with pytest.raises(ValueError, match="two notches at one corner"):
        notched_polygon(rect, [left, left])
