import numpy as np
import pytest

from griha.geometry.boundary import FLOOR, floor_boundary_edges
from griha.geometry.camera import quat_from_yaw_pitch_roll
from griha.geometry.projection import (
    backproject_floor_edges,
    camera_height_from_depth,
    estimate_floor_y,
    horizontal_ray,
    intersect_floor,
)
from griha.geometry.raycast import render_room

K = np.array([[100.0, 0, 50], [0, 100, 50], [0, 0, 1]])


def test_principal_ray_45_degrees_down_hits_at_camera_height():
    q = quat_from_yaw_pitch_roll(0.0, -np.pi / 4)
    xy, ok = intersect_floor([[50.0, 50.0]], K, [1.0, 0.5, 2.0], q, -1.0)
    # height 1.5 m, 45 degrees down, looking along -Z (plan +y): 1.5 m ahead
    np.testing.assert_allclose(xy, [[1.0, -2.0 + 1.5]], atol=1e-12)
    assert ok.all()


def test_yawed_camera_and_pixel_offset():
    # yaw +90 deg: the camera looks along world -X; a pixel 100 px below the centre of a level
    # camera is 45 degrees down
    q = quat_from_yaw_pitch_roll(np.pi / 2)
    xy, ok = intersect_floor([[50.0, 150.0]], K, [0.0, 2.0, 0.0], q, 0.0)
    np.testing.assert_allclose(xy, [[-2.0, 0.0]], atol=1e-12)


def test_rays_at_or_above_horizon_are_invalid():
    q = quat_from_yaw_pitch_roll(0.0)
    xy, ok = intersect_floor([[50.0, 50.0], [50.0, 0.0], [50.0, 99.0]], K, [0, 1.5, 0], q, 0.0)
    assert ok.tolist() == [False, False, True]
    assert np.isnan(xy[0]).all()
    # a camera below the floor sees no floor
    _, ok = intersect_floor([[50.0, 99.0]], K, [0, -1.0, 0], q, 0.0)
    assert not ok.any()


def _room_view():
    poly = np.array([[0, 0], [4, 0], [4, 3], [0, 3]], float)
    t = np.array([1.0, 0.0, -1.0])
    q = quat_from_yaw_pitch_roll(np.arctan2(-3.0, 2.0), -0.4)
    lab, dep = render_room(poly, K, 100, 100, t, q, -1.5, 1.2)
    return poly, t, q, lab, dep


def test_depth_edges_agree_with_floor_plane():
    poly, t, q, lab, dep = _room_view()
    for floor_uv, edge_uv in floor_boundary_edges(lab, "4").values():
        a, ok_a = backproject_floor_edges(floor_uv, edge_uv, dep, K, t, q)
        b, ok_b = intersect_floor(edge_uv, K, t, q, -1.5)
        m = ok_a & ok_b
        assert m.sum() > 10
        np.testing.assert_allclose(a[m], b[m], atol=1e-6)


def test_camera_height_from_depth_ignores_furniture():
    _, t, q, lab, dep = _room_view()
    v, u = np.nonzero(lab == FLOOR)
    uv = np.stack([u, v], -1)
    assert camera_height_from_depth(uv, dep, K, q) == pytest.approx(1.5, abs=1e-4)
    cluttered = dep.copy()
    cluttered[v[::3], u[::3]] *= 0.6  # a third of the floor hidden by things on it
    assert camera_height_from_depth(uv, cluttered, K, q) == pytest.approx(1.5, abs=1e-4)
    assert camera_height_from_depth(uv[:10], dep, K, q) is None


def test_camera_height_mode_is_unbiased_under_ranging_noise():
    """With 5 % per-pixel depth noise the 95th-percentile window puts the camera too high
    (the noise widens the floor's peak, and its top lies above the floor); the histogram
    peak near the top stays at 1.5 m, with a third of the floor hidden by furniture."""
    _, t, q, lab, dep = _room_view()
    v, u = np.nonzero(lab == FLOOR)
    uv = np.stack([u, v], -1)
    for estimator in ("top", "mode"):  # exact depth: both exact
        assert camera_height_from_depth(uv, dep, K, q, estimator=estimator) == pytest.approx(
            1.5, abs=1e-3)
    noisy = dep * (1 + 0.05 * np.random.default_rng(0).standard_normal(dep.shape))
    noisy[v[::3], u[::3]] *= 0.6
    top = camera_height_from_depth(uv, noisy, K, q)
    mode = camera_height_from_depth(uv, noisy, K, q, estimator="mode")
    assert top > 1.55  # measured: 1.60 m
    assert mode == pytest.approx(1.5, abs=0.02)
    with pytest.raises(ValueError, match="estimator"):
        camera_height_from_depth(uv, dep, K, q, estimator="mean")


def test_estimate_floor_y():
    assert estimate_floor_y([-1.5, None, -1.4, -1.45]) == pytest.approx(-1.45)
    with pytest.raises(ValueError, match="floor"):
        estimate_floor_y([None])


def test_horizontal_ray():
    o, d = horizontal_ray(50.0, 50.0, K, [1.0, 1.0, -2.0], quat_from_yaw_pitch_roll(0.0, -0.3))
    np.testing.assert_allclose(o, [1.0, 2.0])
    np.testing.assert_allclose(d, [0.0, 1.0], atol=1e-12)
