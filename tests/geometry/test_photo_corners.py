import numpy as np
import pytest
from shapely.geometry import Polygon

from griha.geometry.manhattan import from_manhattan
from griha.geometry.notch import notched_polygon
from griha.geometry.photo_corners import PhotoCorner, notches_from_corners, photo_corner
from griha.geometry.walls import fit_room_rectangle, segment_from_points

# An L room: the 5 x 4 rectangle without its top-right 2 x 1.5 corner (Manhattan frame).
L_ROOM = np.array([[0.0, 0.0], [5.0, 0.0], [5.0, 2.5], [3.0, 2.5], [3.0, 4.0], [0.0, 4.0]])
# Its convex corners, each with the camera that photographs it (from inside, 1.2-1.8 m off).
SHOTS = {
    "bl": ((0.0, 0.0), (1.3, 1.2)),
    "br": ((5.0, 0.0), (3.8, 1.1)),
    "tr_low": ((5.0, 2.5), (3.9, 1.3)),   # the notch's end on the right wall
    "tr_high": ((3.0, 4.0), (1.8, 2.8)),  # the notch's end on the top wall
    "tl": ((0.0, 4.0), (1.2, 2.7)),
}


def _seg(frame, a, b, cam, theta, label, n=30):
    s = np.linspace(0.0, 1.0, n)[:, None]
    pts = np.asarray(a, float) + s * (np.asarray(b, float) - np.asarray(a, float))
    return segment_from_points(frame, label, from_manhattan(pts, theta),
                               from_manhattan(np.asarray(cam, float), theta))


def _corner_photo(name, theta=0.0, reach=1.6):
    """A photo of one corner: both its walls, from the corner ``reach`` metres back."""
    (cx, cy), cam = SHOTS[name]
    k = np.argmin(np.linalg.norm(L_ROOM - [cx, cy], axis=1))
    prev, nxt = L_ROOM[k - 1], L_ROOM[(k + 1) % len(L_ROOM)]
    segs = []
    for label, other in ((3, prev), (4, nxt)):
        d = (other - L_ROOM[k]) / np.linalg.norm(other - L_ROOM[k])
        segs.append(_seg(name, L_ROOM[k], L_ROOM[k] + reach * d, cam, theta, label))
    forward = from_manhattan(np.asarray([cx, cy]) - cam, theta)
    return segs, from_manhattan(np.asarray(cam, float), theta), forward


@pytest.mark.parametrize("theta", [0.0, 0.4])
@pytest.mark.parametrize("name,kind", [("bl", (-1, -1)), ("br", (1, -1)), ("tr_low", (1, 1)),
                                       ("tr_high", (1, 1)), ("tl", (-1, 1))])
def test_each_corner_photo_gives_its_corner_and_kind(name, kind, theta):
    segs, cam, fwd = _corner_photo(name, theta)
    c = photo_corner(segs, cam, fwd, theta)
    assert c is not None and c.kind == kind and c.frame == name
    assert c.point == pytest.approx(SHOTS[name][0], abs=1e-6)
    assert c.camera == pytest.approx(SHOTS[name][1], abs=1e-6)


def test_reflex_corner_and_runs_that_do_not_meet_give_no_corner():
    cam = np.array([1.5, 1.5])  # in the room, looking at the reflex corner (3, 2.5)
    a = _seg("f", (3.0, 2.5), (5.0, 2.5), cam, 0.0, 3)  # walls running away from the camera
    b = _seg("f", (3.0, 2.5), (3.0, 4.0), cam, 0.0, 4)
    assert photo_corner([a, b], cam, [1.5, 1.0], 0.0) is None
    # seen from the other side (inside the notch) the same walls make a convex corner
    assert photo_corner([a, b], np.array([4.0, 3.5]), [-1.0, -1.0], 0.0).kind == (-1, -1)
    cam = np.array([1.0, 1.0])
    a = _seg("f", (0.0, 3.0), (1.5, 3.0), cam, 0.0, 3)   # stops 1.5 m short of x = 3
    b = _seg("f", (3.0, 0.0), (3.0, 3.0), cam, 0.0, 4)
    assert photo_corner([a, b], cam, [1.0, 1.0], 0.0) is None
    assert photo_corner([], cam, [1.0, 1.0], 0.0) is None


def test_of_two_corners_in_view_the_one_aimed_at_is_kept():
    cam = np.array([2.5, 1.0])
    bottom_right = [_seg("f", (0.0, 0.0), (5.0, 0.0), cam, 0.0, 3),
                    _seg("f", (5.0, 0.0), (5.0, 2.0), cam, 0.0, 4)]
    bottom_left = [_seg("f", (0.0, 0.0), (0.0, 2.0), cam, 0.0, 5)]
    segs = bottom_right + bottom_left
    assert photo_corner(segs, cam, [1.0, -0.4], 0.0).point.tolist() == [5.0, 0.0]
    assert photo_corner(segs, cam, [-1.0, -0.4], 0.0).point.tolist() == [0.0, 0.0]


def _room(names, theta=0.0):
    segs, corners = [], []
    for n in names:
        s, cam, fwd = _corner_photo(n, theta)
        segs += s
        c = photo_corner(s, cam, fwd, theta)
        assert c is not None
        corners.append(c)
    return segs, corners


@pytest.mark.parametrize("theta", [0.0, 0.4])
def test_both_notch_ends_photographed_cut_the_notch(theta):
    segs, corners = _room(["bl", "br", "tr_low", "tr_high"], theta)
    # the rectangle fit of these four photos takes one arm (here: the fit's own choice)
    fit = fit_room_rectangle(segs, theta)
    found = notches_from_corners(fit.polygon, corners, segs, theta)
    assert found is not None
    (notch,), rect_m = found
    assert notch.corner == (1, 1) and notch.seen == "corners"
    assert (notch.x, notch.y) == pytest.approx((3.0, 2.5), abs=1e-6)
    assert rect_m == pytest.approx([0.0, 0.0, 5.0, 4.0], abs=1e-6)
    poly = notched_polygon(rect_m, [notch])
    assert Polygon(poly).area == pytest.approx(Polygon(L_ROOM).area)
    # the same from a rectangle that is one arm only, far from the L's full extent
    arm = from_manhattan(np.array([[0.0, 0.0], [3.0, 0.0], [3.0, 4.0], [0.0, 4.0]]), theta)
    (notch2,), rect2 = notches_from_corners(arm, corners, segs, theta)
    assert rect2 == pytest.approx(rect_m) and (notch2.x, notch2.y) == pytest.approx((3.0, 2.5))


def test_one_notch_end_takes_the_other_edge_from_what_the_photos_allow():
    segs, corners = _room(["bl", "br", "tr_low", "tl"])  # the top wall's end not photographed
    rect = np.array([[0.0, 0.0], [5.0, 0.0], [5.0, 4.0], [0.0, 4.0]])
    assert notches_from_corners(rect, corners, segs, 0.0, single=False) is None
    (notch,), rect_m = notches_from_corners(rect, corners, segs, 0.0)
    assert notch.corner == (1, 1) and notch.seen == "corner" and notch.y == pytest.approx(2.5)
    # the top wall is seen up to x = 1.6, the notch's wall y = 2.5 from x = 3.4: the middle
    assert notch.x == pytest.approx(2.5) and rect_m == pytest.approx([0.0, 0.0, 5.0, 4.0])
    # an inner wall seen in that range is the edge
    wall = _seg("w", (3.0, 2.6), (3.0, 3.9), (1.8, 2.8), 0.0, 5)
    (notch,), _ = notches_from_corners(rect, corners, segs + [wall], 0.0)
    assert notch.x == pytest.approx(3.0)


def test_a_side_no_corner_shows_is_the_fitted_rectangles():
    segs, corners = _room(["bl", "tr_low", "tl"])  # no bottom-right corner photo
    full = np.array([[0.0, 0.0], [5.0, 0.0], [5.0, 4.0], [0.0, 4.0]])
    (notch,), rect_m = notches_from_corners(full, corners, segs, 0.0)
    assert notch.corner == (1, 1) and notch.y == pytest.approx(2.5)
    # a rectangle fitted to the other arm does not confirm the right side: no notch
    arm = np.array([[0.0, 0.0], [3.0, 0.0], [3.0, 4.0], [0.0, 4.0]])
    assert notches_from_corners(arm, corners, segs, 0.0) is None


def test_a_rectangle_or_one_corner_twice_gives_no_notch():
    cam = np.array([2.5, 2.0])
    rect = np.array([[0.0, 0.0], [5.0, 0.0], [5.0, 4.0], [0.0, 4.0]])
    segs = [_seg("f", a, b, cam, 0.0, 3) for a, b in
            [((0, 0), (5, 0)), ((5, 0), (5, 4)), ((5, 4), (0, 4)), ((0, 4), (0, 0))]]
    corners = [PhotoCorner("f", np.array(p, float), k, cam) for p, k in
               [((0, 0), (-1, -1)), ((5, 0), (1, -1)), ((5, 4), (1, 1)), ((0, 4), (-1, 1))]]
    assert notches_from_corners(rect, corners, segs, 0.0) is None
    twice = corners + [PhotoCorner("g", np.array([5.05, 4.05]), (1, 1), cam)]
    assert notches_from_corners(rect, twice, segs, 0.0) is None
    # one corner misplaced inward (a boundary on furniture): the walls seen across the
    # would-be notch rule it out
    inward = corners[:2] + [PhotoCorner("h", np.array([5.0, 3.0]), (1, 1), cam)] + corners[3:]
    assert notches_from_corners(rect, inward, segs, 0.0) is None


def test_a_notch_with_a_camera_or_boundary_in_it_is_refused():
    segs, corners = _room(["bl", "br", "tr_low", "tr_high"])
    rect = np.array([[0.0, 0.0], [5.0, 0.0], [5.0, 4.0], [0.0, 4.0]])
    assert notches_from_corners(rect, corners, segs, 0.0) is not None
    in_notch = PhotoCorner("h", np.array([0.0, 0.0]), (-1, -1), np.array([4.0, 3.3]))
    assert notches_from_corners(rect, corners + [in_notch], segs, 0.0) is None
    cam = np.array([2.0, 2.0])
    wall_beyond = _seg("w", (5.0, 2.6), (5.0, 4.0), cam, 0.0, 3, n=200)  # across the notch
    assert notches_from_corners(rect, corners, segs + [wall_beyond], 0.0) is None
    # a few stray points are tolerated (max_inside, the share of the room's points)
    stray = _seg("s", (4.0, 3.0), (4.2, 3.0), cam, 0.0, 3, n=8)  # 8 of 248 points
    assert notches_from_corners(rect, corners, segs + [stray], 0.0, max_inside=0.05)
    assert notches_from_corners(rect, corners, segs + [stray], 0.0, max_inside=0.02) is None


def test_a_notch_leaving_a_thin_arm_is_refused():
    segs, corners = _room(["bl", "br", "tr_low", "tr_high"])
    rect = np.array([[0.0, 0.0], [5.0, 0.0], [5.0, 4.0], [0.0, 4.0]])
    assert notches_from_corners(rect, corners, segs, 0.0, min_side=1.6) is None  # 1.5 m
    assert notches_from_corners(rect, corners, segs, 0.0, min_side=1.4) is not None
