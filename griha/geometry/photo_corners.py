"""Floor-plane method: the corner each corner photo shows, and L rooms from two of them.

In the paper's protocol every corner photo aims at one of the room's inner (convex) corners.
An L-shaped room has five of them; photographed into four, it shows two corners *of the same
kind* (both, say, top-right corners in the building's axes) in three cases out of five: the
two ends of the cut-away corner, the *notch*. Such a pair in staircase order (one farther
out on x, the other farther out on y) gives the notch directly: its reflex corner is at the
inner corner's x and the outer corner's y.

This is evidence of another kind than :mod:`griha.geometry.notch`'s inner walls: it needs
no start rectangle that covers the whole L (with the layout network's boundaries the
rectangle fit usually takes one arm of the L, and widening it to the farthest boundary any
photo sees is misled by boundaries that stray beyond the walls), only each photo's own two
walls where they meet. A photo's corner is where a wall run on one axis and a run on the
other meet, both on the camera's side of the meeting point (a reflex corner's walls run
away from the camera); of several, the one nearest the photo's line of sight.

All in the Manhattan frame of the building (see :mod:`griha.geometry.manhattan`), metres.
"""

from __future__ import annotations

import itertools
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike, NDArray

from griha.geometry.manhattan import to_manhattan
from griha.geometry.notch import Notch
from griha.geometry.walls import WallSegment

__all__ = ["PhotoCorner", "photo_corner", "notches_from_corners"]


@dataclass(frozen=True)
class PhotoCorner:
    """The convex room corner one photo shows (Manhattan frame).

    Attributes:
        frame: the photo's frame id.
        point: (2,) the corner, metres.
        kind: ``(sx, sy)``: ``+1`` where the corner lies on the high side of the camera on
            that axis, ``-1`` on the low side; a rectangle's four corners have four kinds.
        camera: (2,) the photo's camera, metres.
    """

    frame: str
    point: NDArray[np.float64]
    kind: tuple[int, int]
    camera: NDArray[np.float64]


def _runs(segments: Sequence[WallSegment], theta: float, min_points: int = 8):
    """Per segment with enough points: ``(axis, offset, points)``, Manhattan frame.

    Axis 0: the run goes along x (a wall at ``y = offset``); 1: along y.
    """
    out = []
    for s in segments:
        if len(s.points) < min_points:
            continue
        p = to_manhattan(s.points, theta)
        d = to_manhattan(s.line.direction[None], theta)[0]
        ax = 0 if abs(d[0]) >= abs(d[1]) else 1
        out.append((ax, float(np.median(p[:, 1 - ax])), p))
    return out


def photo_corner(
    segments: Sequence[WallSegment],
    camera: ArrayLike,
    forward: ArrayLike,
    theta: float,
    *,
    tolerance: float = 0.5,
    tolerance_per_m: float = 0.08,
    min_points: int = 8,
) -> PhotoCorner | None:
    """The convex corner a corner photo aims at, from its own wall segments.

    A candidate is the meeting point of a wall run along x (a wall at ``y = c_y``) and one
    along y (``x = c_x``) of the photo. It is a convex corner seen from inside when both
    runs lie on the camera's side of it (90 % of their points, within the tolerance) and
    both reach it (their nearest point within the tolerance). Of the candidates, the one
    nearest the photo's line of sight is kept.

    Args:
        segments: the photo's wall segments (plan metres; any axis labels).
        camera: (2,) the camera in the plan, metres.
        forward: (2,) the camera's viewing direction in the plan (any length).
        theta: the building's Manhattan angle, radians.
        tolerance: metres a run may stop short of the corner or reach past it ...
        tolerance_per_m: ... plus this much per metre of the corner's distance from the
            camera (boundaries far away are less precise).
        min_points: boundary points a run needs.

    Returns:
        The corner, or None when no pair of runs meets as a convex corner.

    >>> from griha.geometry.walls import segment_from_points
    >>> cam = np.array([1.0, 1.0])
    >>> xs = np.linspace(0.5, 3.0, 20)
    >>> a = segment_from_points("f", 3, np.stack([xs, np.full(20, 3.0)], 1), cam)  # y = 3
    >>> b = segment_from_points("f", 4, np.stack([np.full(20, 3.0), xs], 1), cam)  # x = 3
    >>> c = photo_corner([a, b], cam, [1.0, 1.0], 0.0)
    >>> c.point.round(3).tolist(), c.kind
    ([3.0, 3.0], (1, 1))
    >>> photo_corner([a, b], np.array([4.0, 4.0]), [-1.0, -1.0], 0.0) is None  # reflex
    True
    """
    cam = to_manhattan(np.asarray(camera, dtype=np.float64)[None], theta)[0]
    fwd = to_manhattan(np.asarray(forward, dtype=np.float64)[None], theta)[0]
    fwd = fwd / max(float(np.linalg.norm(fwd)), 1e-12)
    runs: dict[int, list[tuple[float, NDArray[np.float64]]]] = {0: [], 1: []}
    for ax, off, p in _runs(segments, theta, min_points):
        runs[ax].append((off, p))
    frame = segments[0].frame if segments else ""
    best: tuple[float, PhotoCorner] | None = None
    for (y_off, px), (x_off, py) in itertools.product(runs[0], runs[1]):
        c = np.array([x_off, y_off])
        kind = np.sign(c - cam)
        dist = float(np.linalg.norm(c - cam))
        if np.any(kind == 0) or dist < 1e-9:
            continue
        tol = tolerance + tolerance_per_m * dist
        # >= 0 where a point lies between the corner and the camera on the run's axis
        ex = (c[0] - px[:, 0]) * kind[0]
        ey = (c[1] - py[:, 1]) * kind[1]
        if np.quantile(ex, 0.1) < -tol or np.quantile(ey, 0.1) < -tol:
            continue
        if np.abs(ex).min() > tol or np.abs(ey).min() > tol:
            continue
        score = float((c - cam) @ fwd / dist)
        if best is None or score > best[0]:
            best = (score, PhotoCorner(frame, c, (int(kind[0]), int(kind[1])), cam))
    return None if best is None else best[1]


def _pair_candidates(corners: Sequence[PhotoCorner], min_gap: float):
    """``(sign, side, edge, how)`` from two corners of one kind in staircase order.

    The two lie at least ``min_gap`` metres apart on both axes.
    """
    for a, b in itertools.combinations(corners, 2):
        if a.kind != b.kind:
            continue
        sign = np.array(a.kind, dtype=np.float64)
        if (a.point[0] - b.point[0]) * sign[0] < 0:
            a, b = b, a  # a: farther out on x
        gap = (a.point - b.point) * sign
        if gap[0] < min_gap or -gap[1] < min_gap:
            continue  # not a staircase: the same corner twice, or a corner of another room
        yield (sign, np.array([a.point[0], b.point[1]]), np.array([b.point[0], a.point[1]]),
               "corners")


def _single_candidates(corners: Sequence[PhotoCorner], runs, min_side: float, snap: float,
                       tol: float, min_gap: float, fit=None):
    """``(sign, side, edge, how)`` from one corner that is one end of a notch.

    A corner ``A`` of the kind ``(sx, sy)`` (the only one of its kind) that lies where the
    corners of the kind ``(sx, -sy)`` put the room's side on one axis (within ``snap``) but
    at least ``min_gap`` short of where the corners of the kind ``(-sx, sy)`` put it on
    the other (where no corner shows a side: the fitted rectangle ``fit``'s, ``(lo, hi)``)
    is a notch's end: its wall on that axis is the notch's edge. The notch's other edge
    is an inner wall seen between where the room's side wall is seen to end and where the
    notch's first edge is seen to begin, or the middle of that range.
    """
    kinds = [c.kind for c in corners]
    for a in corners:
        if kinds.count(a.kind) > 1:
            continue
        sign = np.array(a.kind, dtype=np.float64)
        for e in (0, 1):  # e: the axis on which A agrees with the room's side
            o = 1 - e
            same = [c.point[e] for c in corners
                    if c.kind[e] == a.kind[e] and c.kind[o] != a.kind[o]]
            across = [c.point[o] for c in corners
                      if c.kind[o] == a.kind[o] and c.kind[e] != a.kind[e]]
            if fit is not None:  # the fitted rectangle's sides where no corner shows them
                lo0, hi0 = fit
                same = same or [float(hi0[e] if sign[e] > 0 else lo0[e])]
                across = across or [float(hi0[o] if sign[o] > 0 else lo0[o])]
            if not same or not across:
                continue
            if min(abs(v - a.point[e]) for v in same) > snap:
                continue
            side_o = max(across, key=lambda v: v * sign[o])
            if (side_o - a.point[o]) * sign[o] < min_gap:
                continue
            # the unknown edge on axis e: beyond where the side wall (at side_o) is seen to
            # run, short of where A's inner wall (at A[o]) is seen to begin
            lo_e = -np.inf
            hi_e = (a.point[e] * sign[e]) - min_side
            for ax, off, p in runs:
                if ax != e:
                    continue
                along = p[:, e] * sign[e]
                if abs(off - side_o) <= snap:
                    lo_e = max(lo_e, float(along.max()))
                elif abs(off - a.point[o]) <= tol:
                    hi_e = min(hi_e, float(along.min()))
            if not np.isfinite(lo_e) or hi_e < lo_e:
                continue
            walls = [off for ax, off, p in runs if ax == o
                     and lo_e - tol <= off * sign[e] <= hi_e + tol
                     and np.median(p[:, o] * sign[o]) > a.point[o] * sign[o]]
            edge_e = (float(np.median(walls)) if walls else 0.5 * (lo_e + hi_e) * sign[e])
            side, edge = np.zeros(2), np.zeros(2)
            side[e], side[o] = a.point[e], side_o
            edge[e], edge[o] = edge_e, a.point[o]
            yield sign, side, edge, "corner"


def notches_from_corners(
    rect: ArrayLike,
    corners: Sequence[PhotoCorner],
    segments: Sequence[WallSegment],
    theta: float,
    *,
    min_side: float = 0.6,
    snap: float = 0.3,
    tolerance: float = 0.15,
    max_inside: float = 0.03,
    max_notches: int = 1,
    single: bool = True,
    min_gap: float = 1.0,
) -> tuple[list[Notch], NDArray[np.float64]] | None:
    """The corners cut out of a room, from the corners its photos show.

    Two corners of the kind ``(sx, sy)``, ``A`` farther out on x and ``B`` farther out on
    y, both by at least ``min_gap``, are the two ends of a notch at the room's ``(sx, sy)``
    corner: the room reaches ``A.x`` on x and ``B.y`` on y, and the notch's edges are at
    ``x = B.x`` and ``y = A.y``. With ``single``, one end alone also gives a notch (see
    :func:`_single_candidates`). Where a side of the fitted rectangle lies within ``snap``
    of one of these (it was fitted to that wall from all the room's photos) it is taken
    instead. The notch must be empty: no camera in it and at most ``max_inside`` of the
    room's boundary points (the layout network's boundaries stray) in it or on the room's
    sides across it, and the room's arms beside it at least ``min_side`` wide.

    Args:
        rect: (4, 2) the room's fitted rectangle, plan metres.
        corners: the room's photo corners (:func:`photo_corner`).
        segments: the room's wall segments, plan metres.
        theta: the building's Manhattan angle, radians.
        min_side: metres; the notch's sides and the arms beside it are at least this.
        snap: metres; a rectangle side this close to a corner's wall replaces it.
        tolerance: metres the notch's inner edges are moved in, and its outer sides out,
            before counting what lies in it (pose and boundary noise).
        max_inside: the largest share of the boundary points that may lie in the notch.
        max_notches: the most corners cut.
        single: also notches of which only one end was photographed.
        min_gap: metres; two corners of one kind lie at least this far apart on both axes,
            a single end at least this far inside the room's side that the other corners
            show (a corner photo whose boundary stops at furniture places its corner up to
            half a metre or more off).

    Returns:
        ``(notches, rect_m)`` as :func:`griha.geometry.notch.find_notches` returns them
        (``rect_m`` = ``(x_lo, y_lo, x_hi, y_hi)``, Manhattan frame), or None.

    >>> kw = dict(frame="f", camera=np.zeros(2))
    >>> cs = [PhotoCorner(point=np.array(p), kind=k, **kw) for p, k in [
    ...     ((0.0, 0.0), (-1, -1)), ((4.0, 0.0), (1, -1)), ((4.0, 2.0), (1, 1)),
    ...     ((3.0, 3.0), (1, 1))]]
    >>> rect = np.array([[0.0, 0.0], [3.0, 0.0], [3.0, 3.0], [0.0, 3.0]])  # one arm
    >>> notches, rect_m = notches_from_corners(rect, cs, [], 0.0)
    >>> rect_m.tolist(), (notches[0].corner, notches[0].x, notches[0].y)
    ([0.0, 0.0, 4.0, 3.0], ((1, 1), 3.0, 2.0))
    """
    rm = to_manhattan(np.asarray(rect, dtype=np.float64), theta)
    lo0, hi0 = rm.min(0), rm.max(0)
    runs = _runs(segments, theta)
    pts = [to_manhattan(s.points, theta) for s in segments if len(s.points)]
    all_pts = np.concatenate(pts) if pts else np.zeros((0, 2))
    cams = np.array([c.camera for c in corners]).reshape(-1, 2)
    cands = list(_pair_candidates(corners, max(min_gap, min_side)))
    if single:
        cands += list(_single_candidates(corners, runs, min_side, snap, tolerance,
                                         max(min_gap, min_side), (lo0, hi0)))
    found: list[tuple[tuple, Notch, float, float]] = []
    for sign, side, edge, how in cands:
        side, edge = side.astype(np.float64).copy(), edge.astype(np.float64).copy()
        for e in (0, 1):  # the fit's sides at this corner, from all the room's photos
            f = float(hi0[e] if sign[e] > 0 else lo0[e])
            if abs(f - side[e]) <= snap:
                side[e] = f
            elif abs(f - edge[e]) <= snap:
                edge[e] = f
        lo, hi = lo0.copy(), hi0.copy()
        for e in (0, 1):
            (hi if sign[e] > 0 else lo)[e] = side[e]
        depth = (side - edge) * sign
        if np.any(depth < min_side) or np.any((hi - lo) - depth < min_side):
            continue
        # the notch from ``tolerance`` inside its inner edges to as far beyond the room's
        # sides (a wall seen on a side's line across the notch rules it out too)
        ends = np.stack([edge, side], 1) + tolerance * sign[:, None]
        box_lo, box_hi = ends.min(1), ends.max(1)
        if np.any(np.all((cams > box_lo) & (cams < box_hi), axis=1)):
            continue
        inside = (np.all((all_pts > box_lo) & (all_pts < box_hi), axis=1).mean()
                  if len(all_pts) else 0.0)
        if inside > max_inside:
            continue
        notch = Notch((int(sign[0]), int(sign[1])), float(edge[0]), float(edge[1]), how, 0)
        found.append(((how != "corners", float(inside)), notch, float(side[0]),
                      float(side[1])))
    if not found:
        return None
    found.sort(key=lambda f: f[0])
    lo, hi = lo0.copy(), hi0.copy()
    kept: list[Notch] = []
    for _, notch, side_x, side_y in found:
        if len(kept) >= max_notches or any(k.corner == notch.corner for k in kept):
            continue
        (hi if notch.corner[0] > 0 else lo)[0] = side_x
        (hi if notch.corner[1] > 0 else lo)[1] = side_y
        kept.append(notch)
    return kept, np.array([lo[0], lo[1], hi[0], hi[1]])
