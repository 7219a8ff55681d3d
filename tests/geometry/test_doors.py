import numpy as np
import pytest

from griha.geometry.camera import quat_from_yaw_pitch_roll
from griha.geometry.doors import (
    DoorEstimate,
    door_foot_offset,
    merge_doors,
    place_door_ratio,
    place_door_rays,
    wall_hit_by_ray,
)
from griha.geometry.raycast import door_box

K = np.array([[200.0, 0, 159.5], [0, 200, 119.5], [0, 0, 1]])
ROOM = np.array([[0, 0], [4, 0], [4, 3], [0, 3]], float)


def _view(pitch):
    # camera at plan (1.5, 2.2), 1.5 m above the floor (floor_y 0), looking at the bottom wall
    t = np.array([1.5, 1.5, -2.2])
    q = quat_from_yaw_pitch_roll(np.radians(180 - 10), pitch)
    return t, q


@pytest.mark.parametrize("pitch", [0.0, -0.35, 0.2])
def test_rays_place_the_door_exactly(pitch):
    t, q = _view(pitch)
    box = door_box(np.array([1.6, 0.0]), np.array([2.5, 0.0]), 0.0, 2.0, K, 320, 240, t, q)
    est = place_door_rays(box, K, t, q, ROOM, image_size=(320, 240))
    assert est.side == 0
    np.testing.assert_allclose(est.center, [2.05, 0.0], atol=0.01)
    assert est.width == pytest.approx(0.9, abs=0.02)
    assert not est.truncated


def test_ratio_d_is_close_but_not_exact():
    t, q = _view(-0.35)
    box = door_box(np.array([1.6, 0.0]), np.array([2.5, 0.0]), 0.0, 2.0, K, 320, 240, t, q)
    est = place_door_ratio(box, K, t, q, ROOM, height=1.0)
    assert est.side == 0
    assert abs(est.center[1]) < 1e-9
    assert abs(est.center[0] - 2.05) < 0.3


def test_wall_hit_by_ray():
    assert wall_hit_by_ray(ROOM, [2, 1], [1, 0])[0] == 1
    assert wall_hit_by_ray(ROOM, [10, 10], [1, 0]) is None


def test_merge_drops_cut_views_of_a_door_seen_whole():
    whole = [DoorEstimate(np.array([2.0, 0.01]), 0.9, 0, "a"),
             DoorEstimate(np.array([2.04, -0.01]), 0.92, 0, "b")]
    cut = DoorEstimate(np.array([2.3, 0.0]), 0.3, 0, "c", truncated=True,
                       jamb=np.array([2.47, 0.0]), toward=np.array([-1.0, 0.0]))
    other = DoorEstimate(np.array([4.0, 2.0]), 1.0, 1, "d")
    merged = merge_doors(whole + [cut, other], ROOM)
    assert len(merged) == 2
    np.testing.assert_allclose(merged[0].center, [2.02, 0.0])
    assert merged[0].width == pytest.approx(0.91)
    assert merged[0].frame == "a,b"


def test_merge_pairs_opposite_jambs_and_completes_lone_ones():
    left = DoorEstimate(np.array([1.2, 0.0]), 0.4, 0, "a", truncated=True,
                        jamb=np.array([1.0, 0.0]), toward=np.array([1.0, 0.0]))
    right = DoorEstimate(np.array([1.8, 0.0]), 0.3, 0, "b", truncated=True,
                         jamb=np.array([2.0, 0.0]), toward=np.array([-1.0, 0.0]))
    lone = DoorEstimate(np.array([4.0, 1.2]), 0.3, 1, "c", truncated=True,
                        jamb=np.array([4.0, 1.0]), toward=np.array([0.0, 1.0]))
    merged = merge_doors([left, right, lone], ROOM)
    assert len(merged) == 2
    np.testing.assert_allclose(merged[0].center, [1.5, 0.0])
    assert merged[0].width == pytest.approx(1.0)
    np.testing.assert_allclose(merged[1].center, [4.0, 1.45])
    assert merged[1].width is None


def test_cut_box_knows_its_visible_jamb():
    t, q = _view(-0.35)
    box = door_box(np.array([1.6, 0.0]), np.array([2.5, 0.0]), 0.0, 2.0, K, 320, 240, t, q)
    cut = [box[0] + 30.0, box[1], 320.0, box[3]]  # pretend the right part is out of view
    est = place_door_rays(cut, K, t, q, ROOM, image_size=(320, 240))
    assert est.truncated and est.jamb is not None
    assert est.toward @ np.array([1.0, 0.0]) > 0.99 or est.toward @ np.array([-1.0, 0.0]) > 0.99


def test_a_box_edge_within_the_cut_margin_of_the_border_is_cut():
    t, q = _view(-0.35)
    box = door_box(np.array([1.6, 0.0]), np.array([2.5, 0.0]), 0.0, 2.0, K, 320, 240, t, q)
    near = [box[0] + 30.0, box[1], 317.0, box[3]]  # right edge 3 px short of the border
    plain = place_door_rays(near, K, t, q, ROOM, image_size=(320, 240))  # 1.5 px: seen whole
    assert not plain.truncated and plain.jamb is None
    cut = place_door_rays(near, K, t, q, ROOM, image_size=(320, 240), cut_margin=3.2)
    assert cut.truncated and cut.jamb is not None
    assert cut.toward @ np.array([1.0, 0.0]) > 0.99 or cut.toward @ np.array([-1.0, 0.0]) > 0.99
    np.testing.assert_allclose(cut.center, plain.center)  # only the jamb reading changes


@pytest.mark.parametrize("pitch", [-0.35, -0.6])
def test_door_foot_offset_door_cupboard_window(pitch):
    """Facing the wall (side 0, y = 0) squarely from 2.2 m: a door in it stands on it, the
    same leaf 0.4 m into the room (a cupboard's front) 0.4 m in front, a leaf from 0.9 m up
    (a window) far beyond; seen at 10 degrees a door still stands on it; a leaf cut by the
    bottom border shows no foot."""
    t, q = np.array([2.0, 1.5, -2.2]), quat_from_yaw_pitch_roll(np.radians(180), pitch)

    def foot(a, b, low, high, t=t, q=q):
        box = door_box(np.array(a), np.array(b), low, high, K, 320, 240, t, q)
        return door_foot_offset(box, K, t, q, 1.5, ROOM, 0, image_size=(320, 240))

    assert foot([1.6, 0.0], [2.5, 0.0], 0.0, 2.0) == 0.0
    assert foot([1.6, 0.4], [2.5, 0.4], 0.0, 2.0) == pytest.approx(-0.4, abs=0.01)
    assert foot([1.6, 0.0], [2.5, 0.0], 0.9, 1.0) > 1.0
    assert foot([1.6, 0.0], [2.5, 0.0], 0.0, 2.0, *_view(pitch)) == 0.0
    # a camera close to the wall (0.6 m), level: the door's foot is below the image
    t, q = np.array([2.0, 1.5, -0.6]), quat_from_yaw_pitch_roll(np.radians(180), 0.0)
    box = door_box(np.array([1.6, 0.0]), np.array([2.5, 0.0]), 0.0, 2.0, K, 320, 240, t, q)
    assert box[3] > 240 - 3.2  # the pipeline's margin: 1 % of the width
    assert door_foot_offset(box, K, t, q, 1.5, ROOM, 0, image_size=(320, 240),
                            cut_margin=3.2) is None
