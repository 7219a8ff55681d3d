"""Wall-by-wall errors of a plan, in each room's own pose frame.

A plan's rooms sit where the capture's poses put them: ARCore-like drift moves and turns a
whole room, which costs nothing in area or aspect ratio but hides how far each wall is from
where it should be. Here the true room is first carried into the frame of the room's own
photos (the mean pose error of those photos: a turn about the vertical and a shift), and then
each side of the planned rectangle is compared with the true one's, outward positive.
Synthetic captures only: the true poses come from ``synth.json``.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike, NDArray

from griha.geometry.camera import plan_to_world, quat_to_matrix, world_to_plan
from griha.geometry.manhattan import axis_deviation, to_manhattan
from griha.synth.poses import rot_y

__all__ = ["pose_frame_error", "truth_in_pose_frame", "side_errors"]


def pose_frame_error(
    translations: ArrayLike, rotations: ArrayLike, true_translations: ArrayLike,
    true_rotations: ArrayLike,
) -> tuple[float, NDArray[np.float64]]:
    """The mean rigid error of a group of poses: a yaw and a world shift.

    Each written pose is taken as the true one moved by a world turn ``R_y(yaw_i)`` and shift
    ``s_i`` (``c_written = R_y(yaw_i) c_true + s_i``); the group's error is the mean yaw and the
    mean shift at that yaw.

    Args:
        translations: (N, 3) written camera centres, world metres.
        rotations: (N, 4) written camera-to-world quaternions.
        true_translations: (N, 3) true camera centres.
        true_rotations: (N, 4) true quaternions.

    Returns:
        ``(yaw, shift)``: radians (counter-clockwise seen from above, about world +Y) and
        (3,) metres.

    >>> from griha.geometry.camera import quat_from_yaw_pitch_roll
    >>> q = quat_from_yaw_pitch_roll(0.2)
    >>> yaw, s = pose_frame_error([[1.0, 0, 0]], [quat_from_yaw_pitch_roll(0.3)],
    ...                           [[0.0, 0, 0]], [q])
    >>> round(yaw, 6), s.round(6).tolist()
    (0.1, [1.0, 0.0, 0.0])
    """
    t = np.asarray(translations, dtype=np.float64).reshape(-1, 3)
    tt = np.asarray(true_translations, dtype=np.float64).reshape(-1, 3)
    q = np.asarray(rotations, dtype=np.float64).reshape(-1, 4)
    qt = np.asarray(true_rotations, dtype=np.float64).reshape(-1, 4)
    if not (len(t) == len(tt) == len(q) == len(qt)) or len(t) == 0:
        raise ValueError(f"pose_frame_error: expected as many poses as true poses (> 0), got "
                         f"{len(t)}, {len(q)} and {len(tt)}, {len(qt)}")
    yaws = []
    for qi, qti in zip(q, qt, strict=True):
        d = quat_to_matrix(qi) @ quat_to_matrix(qti).T
        yaws.append(np.arctan2(d[0, 2], d[0, 0]))
    yaw = float(np.arctan2(np.mean(np.sin(yaws)), np.mean(np.cos(yaws))))
    return yaw, (t - tt @ rot_y(yaw).T).mean(axis=0)


def truth_in_pose_frame(polygon: ArrayLike, yaw: float, shift: ArrayLike) -> NDArray[np.float64]:
    """A true plan polygon carried by a :func:`pose_frame_error` into the poses' frame.

    Args:
        polygon: (N, 2) plan metres (``x = X_world``, ``y = -Z_world``).
        yaw: radians, about world +Y.
        shift: (3,) world metres.

    Returns:
        (N, 2) plan metres.

    >>> truth_in_pose_frame([[1.0, 0.0]], np.pi / 2, [0.0, 0.0, 1.0]).round(6) + 0.0
    array([[0., 0.]])
    """
    world = plan_to_world(np.asarray(polygon, dtype=np.float64).reshape(-1, 2))
    return world_to_plan(world @ rot_y(yaw).T + np.asarray(shift, dtype=np.float64).reshape(3))


def side_errors(
    estimate: ArrayLike, truth: ArrayLike, theta: float,
) -> dict[tuple[int, int], tuple[float, float, float]]:
    """Outward error of each side of a planned room against the true room.

    The planned room is regularised to the building's Manhattan frame ``theta``; the true one
    may be turned against it by the yaw error its photos keep (each photo's drift differs, and
    the plan takes the building's axes), which would widen the true room's bounding box in
    that frame by a centimetre or two per side and look like walls planned too far in. So the
    true room is first turned about its centroid onto the frame (by its longest side's
    direction, the nearest to ``theta`` modulo 90 degrees). Both are then taken by their
    bounding boxes in the frame (a rectangle is its box); side ``(axis, 0)`` is the box's low
    side along Manhattan coordinate ``axis``, ``(axis, 1)`` its high side.

    Args:
        estimate: (N, 2) planned polygon, plan metres.
        truth: (M, 2) true polygon in the same frame (see :func:`truth_in_pose_frame`).
        theta: the plan's Manhattan angle, radians.

    Returns:
        ``(axis, side) -> (error, planned offset, true offset)``: metres; the error is positive
        where the planned wall lies outside the true one.

    >>> e = side_errors([[0, 0], [4.1, 0], [4.1, 3], [0, 3]], [[0, 0], [4, 0], [4, 3.2], [0, 3.2]],
    ...                 0.0)
    >>> {k: round(v[0], 3) + 0.0 for k, v in e.items()}
    {(0, 0): 0.0, (0, 1): 0.1, (1, 0): 0.0, (1, 1): -0.2}
    """
    tp = np.asarray(truth, dtype=np.float64)
    edges = np.roll(tp, -1, axis=0) - tp
    longest = edges[int(np.argmax(np.hypot(edges[:, 0], edges[:, 1])))]
    turn = float(axis_deviation(np.arctan2(longest[1], longest[0]), theta))
    centre = tp.mean(axis=0)
    tm = to_manhattan(tp - centre, theta + turn) + to_manhattan(centre[None], theta)
    em = to_manhattan(np.asarray(estimate, dtype=np.float64), theta)
    out = {}
    for k in (0, 1):
        for s, pick, sign in ((0, np.min, -1.0), (1, np.max, 1.0)):
            e, t = float(pick(em[:, k])), float(pick(tm[:, k]))
            out[(k, s)] = (sign * (e - t), e, t)
    return out
