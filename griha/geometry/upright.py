"""Photos stored sideways or upside down, turned upright by the pose's gravity.

ARCore's camera image is in the sensor's orientation (landscape) however the phone is held,
and an app that stores it with the sensor's pose (``Camera.getPose``) writes a portrait
photo as a sideways image with a rolled pose. The contract allows that: a pose and its image
agree. But the networks learned upright rooms (floor at the bottom), and the per-column
boundary extraction assumes them, so each such frame is turned upright first, by whole
quarter turns, with its intrinsics, pose, door boxes and rasters turned alike. The plan is in
world coordinates, which a turn does not change.

Conventions (see :mod:`griha.geometry.camera`): pixels ``(u, v)`` with integer pixel centres
(``cx = (W - 1) / 2`` is the image centre), boxes ``[u0, v0, u1, v1]`` in edge coordinates
(``[0, W]``); ARCore camera frame X right, Y up, looking along -Z; quaternions
``[qx, qy, qz, qw]``. One turn is a quarter turn counter-clockwise on screen (``np.rot90``).
"""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike, NDArray

from griha.geometry.camera import matrix_to_quat, quat_to_matrix

__all__ = [
    "upright_turns",
    "turn_intrinsics",
    "turn_quaternion",
    "turn_box",
    "turn_raster",
]

# A quarter turn of the image counter-clockwise maps camera (X, Y) to (-Y, X) for the new
# camera: p_old = RZ_MINUS_90 @ p_new.
_RZ_MINUS_90 = np.array([[0.0, 1.0, 0.0], [-1.0, 0.0, 0.0], [0.0, 0.0, 1.0]])


def upright_turns(q: ArrayLike, *, min_tilt: float = 0.2) -> int:
    """Quarter turns counter-clockwise that bring a photo's world "up" to the image's top.

    The world's up direction (+Y) in the camera frame, ``g = R^T (0, 1, 0)``, seen in the
    image plane at angle ``atan2(g_x, g_y)`` from the image's up: 0 for an upright photo,
    +90 degrees for one stored turned a quarter clockwise (which one counter-clockwise turn
    undoes).

    Args:
        q: (4,) camera-to-world quaternion ``[qx, qy, qz, qw]``.
        min_tilt: the in-image length of ``g`` below which the camera looks (almost) straight
            up or down and no orientation is defined (0 turns).

    Returns:
        0, 1, 2 or 3.

    >>> upright_turns([0, 0, 0, 1])
    0
    >>> s = np.sin(np.pi / 4)
    >>> upright_turns([0, 0, s, s])            # rolled +90 degrees: stored turned clockwise
    1
    >>> upright_turns([0, 0, 1, 0])            # upside down
    2
    """
    g = quat_to_matrix(q).T @ np.array([0.0, 1.0, 0.0])
    if np.hypot(g[0], g[1]) < min_tilt:
        return 0
    return int(np.round(np.degrees(np.arctan2(g[0], g[1])) / 90.0)) % 4


def turn_intrinsics(
    width: int, height: int, fx: float, fy: float, cx: float, cy: float, turns: int
) -> tuple[int, int, float, float, float, float]:
    """Intrinsics of a photo turned ``turns`` quarter turns counter-clockwise.

    One turn maps pixel ``(u, v)`` to ``(v, W - 1 - u)``: the new image is ``H`` wide and
    ``W`` high, ``fx' = fy``, ``fy' = fx``, ``cx' = cy``, ``cy' = W - 1 - cx``.

    Returns:
        ``(width, height, fx, fy, cx, cy)`` of the turned photo (pixels).

    >>> turn_intrinsics(640, 480, 500.0, 510.0, 300.0, 200.0, 1)
    (480, 640, 510.0, 500.0, 200.0, 339.0)
    >>> turn_intrinsics(640, 480, 500.0, 510.0, 300.0, 200.0, 4)
    (640, 480, 500.0, 510.0, 300.0, 200.0)
    """
    for _ in range(turns % 4):
        width, height, fx, fy, cx, cy = height, width, fy, fx, cy, width - 1 - cx
    return width, height, fx, fy, cx, cy


def turn_quaternion(q: ArrayLike, turns: int) -> NDArray[np.float64]:
    """Camera-to-world quaternion of the same camera after ``turns`` image turns.

    ``R' = R @ Rz(-90 degrees)^turns``: the camera's optical axis and position are unchanged,
    its X and Y axes follow the image's.

    Args:
        q: (4,) quaternion ``[qx, qy, qz, qw]``.
        turns: quarter turns counter-clockwise.

    Returns:
        (4,) unit quaternion.
    """
    R = quat_to_matrix(q) @ np.linalg.matrix_power(_RZ_MINUS_90, turns % 4)
    return matrix_to_quat(R)


def turn_box(box: ArrayLike, width: int, height: int, turns: int) -> tuple[float, ...]:
    """A ``[u0, v0, u1, v1]`` box (edge coordinates) after ``turns`` image turns.

    Args:
        box: (4,) pixels, left, top, right, bottom.
        width: pixels, of the image before the turns.
        height: pixels, of the image before the turns.
        turns: quarter turns counter-clockwise.

    >>> turn_box([10, 20, 30, 60], 100, 80, 1)
    (20.0, 70.0, 60.0, 90.0)
    """
    u0, v0, u1, v1 = (float(x) for x in box)
    for _ in range(turns % 4):
        u0, v0, u1, v1 = v0, width - u1, v1, width - u0
        width, height = height, width
    return u0, v0, u1, v1


def turn_raster(a: NDArray, turns: int) -> NDArray:
    """An (H, W, ...) image, depth or label map after ``turns`` turns (a contiguous copy)."""
    return np.ascontiguousarray(np.rot90(a, turns % 4, axes=(0, 1)))
