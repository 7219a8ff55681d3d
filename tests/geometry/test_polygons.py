import numpy as np
import pytest
from shapely.geometry import Polygon

from griha.geometry.fixtures import l_building
from griha.geometry.polygons import (
    align_to_boundary,
    building_boundary,
    make_shared_walls_consistent,
    order_ccw,
    points_inside,
    polygon_from_corners,
    rectangle_from_three_corners,
    regularise_polygon,
    resize_at_shared_walls,
    snap_collinear,
)

RECT = np.array([[0, 0], [4, 0], [4, 3], [0, 3]], float)


def test_rectangle_from_three_corners_any_order():
    for tri in ([[4, 3], [0, 0], [4, 0]], [[0, 3], [4, 3], [4, 0]]):
        rect = rectangle_from_three_corners(tri)
        assert Polygon(rect).area == pytest.approx(12.0)
        assert {tuple(p) for p in rect} == {tuple(p) for p in RECT}
    with pytest.raises(ValueError, match=r"\(3, 2\)"):
        rectangle_from_three_corners(RECT)
    with pytest.raises(ValueError, match="at least 3"):
        polygon_from_corners(RECT[:2])


def test_order_ccw():
    shuffled = RECT[[2, 0, 3, 1]]
    np.testing.assert_array_equal(order_ccw(shuffled), RECT)


def test_regularise_skewed_quad_in_rotated_frame():
    theta = np.radians(30)
    R = np.array([[np.cos(theta), -np.sin(theta)], [np.sin(theta), np.cos(theta)]])
    skewed = RECT + np.array([[0.05, -0.04], [-0.03, 0.02], [0.04, 0.03], [-0.02, -0.05]])
    reg = regularise_polygon(skewed @ R.T, theta) @ R  # back in the room's frame
    d = np.roll(reg, -1, axis=0) - reg
    assert np.all(np.min(np.abs(d), axis=1) < 1e-9)  # every side axis-aligned
    # each side sits at the mean of its endpoints' offsets: bottom at (-0.04 + 0.02) / 2
    assert reg[:, 1].min() == pytest.approx(-0.01)


def test_snap_collinear_only_within_tolerance():
    a = RECT.copy()
    b = RECT + [4.2, 0.01]  # bottom 1 cm off a's bottom: snapped
    c = RECT + [8.4, 0.05]  # 5 cm off: kept
    out = snap_collinear([a, b, c], 0.0, tolerance=0.02)
    assert out[0][:, 1].min() == pytest.approx(0.005)
    assert out[1][:, 1].min() == pytest.approx(0.005)
    assert out[2][:, 1].min() == pytest.approx(0.05)


def test_algorithm2_inside_test():
    hull = building_boundary([r.polygon for r in l_building()])
    inside = points_inside([[2, 1], [0, 0], [4, 3], [10, 10]], hull)
    assert inside.tolist() == [True, False, True, False]


def test_algorithm3_aligns_inside_corners_to_outer_wall():
    rooms = [r.polygon.copy() for r in l_building()]
    rooms[1][2, 0] -= 0.05  # room b's top-right corner 5 cm inside the building's right side
    rooms.append(np.array([[7.0, 3.1], [7.1, 3.1], [7.1, 4.0], [7.0, 4.0]]))  # a small room
    out, moved = align_to_boundary(rooms, 0.0, tolerance=0.1)
    assert moved >= 1  # the small room's inner corners are 10 cm from the side too
    np.testing.assert_allclose(out[1][2], [7.1, 3.0])
    # the L's diagonal hull edge attracts nothing: room c's right wall stays
    np.testing.assert_allclose(out[2][:, 0].max(), 4.0)


def test_shared_walls_get_common_thickness_by_moving_rooms():
    a = RECT.copy()
    b = RECT + [4.12, 0.0]  # gap 0.12
    c = RECT + [8.20, 0.0]  # gap to b 0.08
    out, pairs = make_shared_walls_consistent([a, b, c], 0.0, thickness="median")
    assert len(pairs) == 2
    assert out[1][:, 0].min() - out[0][:, 0].max() == pytest.approx(0.10, abs=1e-4)
    assert out[2][:, 0].min() - out[1][:, 0].max() == pytest.approx(0.10, abs=1e-4)
    for before, after in zip([a, b, c], out, strict=True):  # shapes kept
        np.testing.assert_allclose(after - after.mean(0), before - before.mean(0), atol=1e-9)
    far = [a, RECT + [5.0, 0.0]]
    assert make_shared_walls_consistent(far, 0.0)[1] == []


def test_shared_walls_never_overlap():
    a = RECT.copy()
    b = RECT + [3.98, 0.0]  # overlaps a by 2 cm (pose error)
    c = RECT + [8.1, 0.0]  # 12 cm partition: kept
    out, pairs = make_shared_walls_consistent([a, b, c], 0.0)
    assert out[1][:, 0].min() - out[0][:, 0].max() == pytest.approx(0.05, abs=1e-4)
    assert out[2][:, 0].min() - out[1][:, 0].max() == pytest.approx(0.12, abs=1e-4)
    assert Polygon(out[0]).area == pytest.approx(12.0)


def test_resize_at_shared_walls_hand_worked():
    """Two rooms overlapping by 0.15 m, positions held: minimising
    ((x_a + x_b - 0.30) / 0.05)^2 + (x_a / 0.1)^2 + (x_b / 0.1)^2 gives each side
    x = 0.30 * 4 / (8 + 1) = 0.1333 m, so the wall comes out 0.30 - 2 x = 0.0333 m short of
    0.15 m; the other sides stay."""
    a = RECT.copy()
    b = RECT + [3.85, 0.0]
    out, pairs = resize_at_shared_walls([a, b], 0.0, side_sigma=0.1, drift_sigma=1e-9)
    assert [(i, j) for i, j, _ in pairs] == [(0, 1)] and pairs[0][2] == pytest.approx(-0.15)
    x = 0.30 * 4 / 9
    assert out[0][:, 0].max() == pytest.approx(4.0 - x, abs=1e-6)
    assert out[1][:, 0].min() == pytest.approx(3.85 + x, abs=1e-6)
    assert out[0][:, 0].min() == pytest.approx(0.0, abs=1e-6)  # the far sides stay
    assert out[1][:, 0].max() == pytest.approx(7.85, abs=1e-6)
    np.testing.assert_allclose(out[0][:, 1], a[:, 1], atol=1e-9)  # nothing across y


def test_resize_at_shared_walls_leaves_thick_walls_far_rooms_and_drift_alone():
    a = RECT.copy()
    thick = RECT + [4.2, 0.0]  # a 0.2 m partition: at least the target, kept
    far = RECT + [0.0, 3.9]  # 0.9 m above a: deeper than max_overlap the other way
    out, pairs = resize_at_shared_walls([a, thick, far], 0.0, side_sigma=0.1)
    assert pairs == []
    for before, after in zip([a, thick, far], out, strict=True):
        np.testing.assert_allclose(after, before, atol=1e-12)
    # side_sigma 0: a too-thin wall is closed by moving the rooms only (areas kept)
    b = RECT + [3.9, 0.0]
    out, _ = resize_at_shared_walls([a, b], 0.0, side_sigma=0.0, drift_sigma=0.1)
    assert [Polygon(p).area for p in out] == pytest.approx([12.0, 12.0])
    assert out[1][:, 0].min() - out[0][:, 0].max() == pytest.approx(0.25 * 4 / (4 + 0.5) - 0.1,
                                                                    abs=1e-6)


def test_resize_at_shared_walls_moves_l_rooms_whole_and_keeps_half_a_room():
    l_room = np.array([[0, 0], [4, 0], [4, 2], [2, 2], [2, 3], [0, 3]], float)
    b = RECT + [3.8, 0.0]  # overlaps the L's long right side by 0.2 m
    out, pairs = resize_at_shared_walls([l_room, b], 0.0, side_sigma=0.1)
    assert len(pairs) == 1
    np.testing.assert_allclose(out[0] - out[0].mean(0), l_room - l_room.mean(0), atol=1e-9)
    assert Polygon(out[1]).area < 12.0  # the rectangle's side moved
    # an overlap of nearly a whole room cannot shrink a room below min_keep of its extent
    # a 1 m wide room overlapping the L by 0.7 m: its side would take the 0.85 m to a
    # 0.15 m wall (the L only moves, and hardly: drift_sigma tiny), but keeps half its width
    narrow = np.array([[3.3, 0], [4.3, 0], [4.3, 3], [3.3, 3]], float)
    out, pairs = resize_at_shared_walls([l_room, narrow], 0.0, side_sigma=5.0,
                                        drift_sigma=1e-9, min_keep=0.5)
    assert [(i, j, round(g, 6)) for i, j, g in pairs] == [(0, 1, -0.7)]
    assert out[1][:, 0].max() - out[1][:, 0].min() == pytest.approx(0.5)
    assert out[1][:, 0].max() == pytest.approx(4.3)
    np.testing.assert_allclose(out[0], l_room, atol=1e-6)


def test_resize_at_shared_walls_scale_term_keeps_aspect():
    """Scale alone (sides and positions held): minimising 400 (4 s + 0.3)^2 + 2 s^2 (0.05 m
    wall tolerance, scale prior 1) gives s = -960 / 12804 for both rooms, about their
    centres, so each keeps its aspect ratio."""
    a = RECT.copy()
    b = RECT + [3.85, 0.0]
    out, _ = resize_at_shared_walls([a, b], 0.0, side_sigma=0.0, drift_sigma=1e-9,
                                    scale_sigma=1.0)
    s = -960 / 12804
    for before, after in zip([a, b], out, strict=True):
        np.testing.assert_allclose(after, before.mean(0) + (1 + s) * (before - before.mean(0)),
                                   atol=1e-6)


def test_resize_at_shared_walls_refuses_non_positive_scatters():
    with pytest.raises(ValueError, match="drift_sigma and thickness_sigma must be > 0"):
        resize_at_shared_walls([RECT], 0.0, side_sigma=0.1, drift_sigma=0.0)
    with pytest.raises(ValueError, match="side_sigma and scale_sigma >= 0"):
        resize_at_shared_walls([RECT], 0.0, side_sigma=-0.1)
