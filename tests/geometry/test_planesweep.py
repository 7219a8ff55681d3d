import numpy as np
import pytest

from griha.geometry.camera import pixel_to_world, quat_from_yaw_pitch_roll
from griha.geometry.planesweep import sweep_offset, wall_sweep
from griha.geometry.raycast import render_room

K = np.array([[120.0, 0, 79.5], [0, 120, 59.5], [0, 0, 1]])
W, H = 160, 120
ROOM = np.array([[0, 0], [4, 0], [4, 5], [0, 5]], float)  # the wall y = 5 is swept
FLOOR_Y, CEILING_Y = -1.5, 1.2


def _photo(x: float, yaw: float):
    """A textured photo of the empty room from plan (x, 1.5), 1.5 m above the floor."""
    t = np.array([x, 0.0, -1.5])
    q = quat_from_yaw_pitch_roll(yaw, 0.1)
    lab, dep = render_room(ROOM, K, W, H, t, q, FLOOR_Y, CEILING_Y)
    v, u = np.mgrid[0:H, 0:W].astype(float)
    p = pixel_to_world(np.stack([u, v], -1), dep, K, t, q)
    # texture painted on the surfaces by world position (the same in every photo)
    tex = 128 + 50 * np.sin(7.1 * p[..., 0] + 3.3 * p[..., 1]) * np.cos(5.3 * p[..., 1]) \
        + 30 * np.sin(11.0 * p[..., 0] - 2.0 * p[..., 2])
    return np.clip(tex, 0, 255).astype(np.uint8), lab, t, q


def test_the_sweep_finds_the_wall_from_two_photos():
    photos = [_photo(1.2, 0.25), _photo(2.8, -0.25)]
    offsets = np.arange(4.5, 5.5001, 0.01)
    scores, pairs = wall_sweep([p[0] for p in photos], [p[1] for p in photos], [K, K],
                               [p[2] for p in photos], [p[3] for p in photos], theta=0.0,
                               axis=1, offsets=offsets, reference=5.0, span=(0.0, 4.0),
                               floor_y=FLOOR_Y, min_height=1.0, step=2, blur=0.0)
    assert pairs == 2  # both ordered pairs
    best, margin = sweep_offset(scores, offsets)
    assert best == pytest.approx(5.0, abs=0.015)
    assert margin > 0.3
    # a wrong reference offset picks other pixels but the same wall
    scores2, _ = wall_sweep([p[0] for p in photos], [p[1] for p in photos], [K, K],
                            [p[2] for p in photos], [p[3] for p in photos], theta=0.0, axis=1,
                            offsets=offsets, reference=4.8, span=(0.0, 4.0), blur=0.0)
    assert sweep_offset(scores2, offsets)[0] == pytest.approx(5.0, abs=0.015)


def test_no_shared_view_scores_nothing():
    photo = _photo(2.0, 0.0)
    offsets = np.arange(4.8, 5.2, 0.05)
    scores, pairs = wall_sweep([photo[0]], [photo[1]], [K], [photo[2]], [photo[3]], theta=0.0,
                               axis=1, offsets=offsets, reference=5.0, span=(0.0, 4.0))
    assert pairs == 0 and np.isnan(scores).all()
    assert all(np.isnan(sweep_offset(scores, offsets)))


def test_bad_arguments_are_named():
    photo = _photo(2.0, 0.0)
    with pytest.raises(ValueError, match="one length"):
        wall_sweep([photo[0]], [], [K], [photo[2]], [photo[3]], theta=0.0, axis=1,
                   offsets=[5.0], reference=5.0, span=(0, 4))
    with pytest.raises(ValueError, match="axis"):
        wall_sweep([photo[0]], [photo[1]], [K], [photo[2]], [photo[3]], theta=0.0, axis=2,
                   offsets=[5.0], reference=5.0, span=(0, 4))
    with pytest.raises(ValueError, match="label map"):
        wall_sweep([photo[0]], [photo[1][:-1]], [K], [photo[2]], [photo[3]], theta=0.0, axis=1,
                   offsets=[5.0], reference=5.0, span=(0, 4))
    with pytest.raises(ValueError, match="scores"):
        sweep_offset([0.1, 0.2], [1.0])
