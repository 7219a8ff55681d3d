"""Plan directions of horizontal edges from image segments and the pose (hand-made views)."""

from __future__ import annotations

import numpy as np
import pytest

from griha.geometry.camera import quat_from_yaw_pitch_roll, world_to_pixel
from griha.geometry.manhattan import dominant_direction
from griha.geometry.vanishing import horizontal_directions

K = np.array([[250.0, 0, 160], [0, 250, 120], [0, 0, 1]])


def _segment(a, b, t, q):
    uv, z = world_to_pixel(np.array([a, b], float), K, t, q)
    assert np.all(z > 0)
    return np.concatenate([uv[0], uv[1]])


@pytest.mark.parametrize("phi_deg", [0.0, 60.0, -10.0])  # none of the edges points at the camera
def test_edges_of_a_rotated_room_give_its_axes(phi_deg):
    """Edges along plan directions phi and phi + 90 deg, seen by a yawed, pitched, rolled camera."""
    phi = np.radians(phi_deg)
    t = np.array([0.3, 1.4, -0.2])
    q = quat_from_yaw_pitch_roll(np.radians(20.0), np.radians(-12.0), np.radians(3.0))
    # the camera looks along world -Z rotated by its yaw; put the edges ahead of it
    ahead = np.array([-np.sin(np.radians(20.0)), 0.0, -np.cos(np.radians(20.0))])
    c = t + 4.0 * ahead
    e1 = np.array([np.cos(phi), 0.0, -np.sin(phi)])  # plan (x, -z) direction phi
    e2 = np.array([-np.sin(phi), 0.0, -np.cos(phi)])  # plan direction phi + 90 deg
    segs = [
        _segment(c + [0, 1.2, 0] - 0.5 * e1, c + [0, 1.2, 0] + 0.5 * e1, t, q),  # ceiling edge
        _segment(c - [0, 1.3, 0] - 0.6 * e2, c - [0, 1.3, 0] + 0.6 * e2, t, q),  # floor edge
        _segment(c + [0.4, -1.0, 0], c + [0.4, 1.0, 0], t, q),  # vertical edge: dropped
        _segment(c - 0.5 * e1, c + 0.5 * e1, t, q),  # at eye height: ambiguous, dropped
    ]
    angles, weights = horizontal_directions(np.stack(segs), K, q)
    assert angles.shape == (2,) and weights.shape == (2,)
    want = np.array([phi, phi + np.pi / 2])
    assert np.all((angles >= 0) & (angles < np.pi))
    # equal as lines: modulo 180 degrees
    np.testing.assert_allclose(np.sin(angles - want), 0.0, atol=1e-9)
    np.testing.assert_allclose(weights, [np.hypot(*(s[2:] - s[:2])) for s in segs[:2]])
    # the Manhattan angle is defined modulo 90 degrees
    assert np.sin(2 * (dominant_direction(angles, weights) - phi)) == pytest.approx(0, abs=1e-9)


def test_no_segments():
    angles, weights = horizontal_directions(np.zeros((0, 4)), K, [0, 0, 0, 1])
    assert angles.size == 0 and weights.size == 0
