"""The building's plan directions from image line segments and the gravity-aligned pose.

A straight edge of the room (wall-ceiling and wall-floor edges, window and door frames,
whiteboards, shelves) is a horizontal world line along one of the building's two axes. With the
camera's rotation known (ARCore's pose is gravity aligned), one image segment fixes the world
direction of such a line: the segment's endpoints and the camera centre span its
*interpretation plane*, with world normal ``n = r0 x r1`` (``r0``, ``r1`` the endpoints' world
rays), and a horizontal line in that plane runs along ``d = n x up``. Its plan angle votes for
the Manhattan angle (directions modulo 90 degrees, see
:func:`griha.geometry.manhattan.dominant_direction`).

Segments whose plane nearly contains the vertical (``|n . up|`` small) are left out: they are
vertical edges (door frames, wall-wall corners), or horizontal lines that point at the camera,
and give no horizontal direction. So are segments whose plane is nearly level (``|n x up|``
small, an edge at eye height, near the horizon): every horizontal direction fits them. This
uses the photo alone, no layout, so it does not inherit a layout network's errors.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike, NDArray

from griha.geometry.projection import pixel_rays_world

__all__ = ["horizontal_directions"]


def horizontal_directions(
    segments: ArrayLike,
    K: ArrayLike,
    rotation: ArrayLike,
    *,
    min_tilt_deg: float = 10.0,
) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    """Plan angles of the horizontal world lines that image segments can be.

    Args:
        segments: (N, 4) ``u0, v0, u1, v1`` pixels (for example from
            :func:`griha.models.layout_lines.detect_segments`).
        K: (3, 3) intrinsics.
        rotation: (4,) camera-to-world quaternion ``[qx, qy, qz, qw]`` (gravity aligned:
            world +Y up).
        min_tilt_deg: degrees; segments whose interpretation plane is within this angle of
            containing the vertical (vertical edges, lines towards the camera) or of being
            level (edges at eye height) are dropped.

    Returns:
        ``(angles, weights)``: (M,) plan direction angles in radians, in ``[0, pi)``
        (counter-clockwise from plan +x; a line's two directions are one angle) and (M,)
        weights (the segments' lengths in pixels), for the M segments kept.

    >>> K = np.array([[100.0, 0, 50], [0, 100, 50], [0, 0, 1]])
    >>> q = [0.0, 0.0, 0.0, 1.0]   # level camera looking along world -Z (plan +y)
    >>> # a horizontal edge 1 m above the camera, 4 m ahead, along world X (plan +x)
    >>> a, w = horizontal_directions([[25.0, 25.0, 75.0, 25.0]], K, q)
    >>> np.round(np.degrees(a), 6).tolist(), w.tolist()
    ([0.0], [50.0])
    >>> # a vertical edge (image column) gives no horizontal direction
    >>> horizontal_directions([[60.0, 10.0, 60.0, 90.0]], K, q)[0].size
    0
    """
    seg = np.asarray(segments, dtype=np.float64).reshape(-1, 4)
    if seg.size == 0:
        return np.zeros(0), np.zeros(0)
    r0 = pixel_rays_world(seg[:, :2], K, rotation)
    r1 = pixel_rays_world(seg[:, 2:], K, rotation)
    n = np.cross(r0, r1)
    norm = np.linalg.norm(n, axis=1)
    ok = norm > 1e-12
    n[ok] /= norm[ok, None]
    sin_min = np.sin(np.radians(min_tilt_deg))
    # |n . up| small: the plane holds the vertical (no horizontal direction in it is special);
    # |n x up| small: the plane is level (an edge at eye height), any direction fits
    keep = ok & (np.abs(n[:, 1]) >= sin_min) & (np.hypot(n[:, 0], n[:, 2]) >= sin_min)
    n = n[keep]
    # d = n x up with up = (0, 1, 0): (-n_z, 0, n_x); plan (x, -z)
    d_plan = np.stack([-n[:, 2], -n[:, 0]], axis=1)
    angles = np.mod(np.arctan2(d_plan[:, 1], d_plan[:, 0]), np.pi)
    weights = np.hypot(seg[keep, 2] - seg[keep, 0], seg[keep, 3] - seg[keep, 1])
    return angles, weights
