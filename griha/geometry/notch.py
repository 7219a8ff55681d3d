"""Floor-plane method: L-shaped rooms and others, a rectangle with corners cut away.

Four corner photos of an L-shaped room (six corners, one of them reflex) show most of its
walls, but a rectangle fitted to them covers the missing corner too (on the synthetic world's
L rooms with true layouts 16-21 % area error against 1-2 % for rectangular rooms). This
module looks for that missing corner, the *notch*, in the room's wall segments once the
rectangle is known.

Evidence, all in the Manhattan frame:

- an *inner wall*: a wall segment on one axis lying well inside the rectangle, seen from a
  camera on the room's side of it; it is one of the notch's two edges. The other edge is a
  second inner wall, or else the middle of the range the photos allow: from where the inner
  wall is seen to end (the reflex corner is at least that far from the cut corner) to where
  the rectangle's wall on that side is seen to end or the notch would stop being empty.
- the notch must be *empty*: no camera stands in it, no boundary point of any photo lies
  in it, and no line of sight from a camera to a boundary point it saw crosses it (walls go
  from floor to ceiling, so what a camera sees on the floor or the ceiling is inside the
  room and so is everything in between, in plan).
- the rectangle's walls at the cut corner are seen only up to the notch.

Without an inner wall there is no notch: the room stays a rectangle. A notch narrower than
``min_side`` metres, or leaving a room arm narrower than that, is not considered. Each of the
rectangle's four corners is searched on its own, so a room may lose more than one corner
(an 8-corner T or Z room: two), as long as the notches lie ``min_side`` apart.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from griha.geometry.manhattan import from_manhattan, to_manhattan
from griha.geometry.walls import WallSegment

__all__ = ["Notch", "find_notch", "find_notches", "notched_polygon", "notch_plan_polygon",
           "rays_cross_box"]


@dataclass(frozen=True)
class Notch:
    """The corner cut out of a rectangular room (Manhattan frame, metres).

    Attributes:
        corner: ``(sx, sy)``: the rectangle's corner that is cut, ``-1`` for its low (left,
            bottom) and ``+1`` for its high (right, top) side on x and y.
        x: the notch's edge parallel to the y axis (a wall at ``x``).
        y: the notch's edge parallel to the x axis (a wall at ``y``).
        seen: which of the two edges an inner wall supports: ``"x"``, ``"y"`` or ``"xy"``;
            ``"corners"``: both ends of the notch were photographed as room corners,
            ``"corner"``: one end (:func:`griha.geometry.photo_corners.notches_from_corners`).
        support: boundary points within ``tolerance`` of the notch's two edges.
    """

    corner: tuple[int, int]
    x: float
    y: float
    seen: str
    support: int

    def box(self, rect_m: NDArray[np.float64]) -> tuple[float, float, float, float]:
        """``(x_lo, x_hi, y_lo, y_hi)`` of the notch (metres) in the rectangle ``rect_m``.

        >>> Notch((1, 1), 3.0, 2.0, "xy", 0).box(np.array([0.0, 0.0, 4.0, 3.0]))
        (3.0, 4.0, 2.0, 3.0)
        """
        x0 = float(rect_m[2] if self.corner[0] > 0 else rect_m[0])
        y0 = float(rect_m[3] if self.corner[1] > 0 else rect_m[1])
        return min(x0, self.x), max(x0, self.x), min(y0, self.y), max(y0, self.y)

    def size(self, rect_m: NDArray[np.float64]) -> tuple[float, float]:
        """The notch's extent along x and y (metres) in the rectangle ``rect_m``.

        >>> Notch((1, 1), 3.0, 2.0, "xy", 0).size(np.array([0.0, 0.0, 4.0, 3.0]))
        (1.0, 1.0)
        """
        x_lo, x_hi, y_lo, y_hi = self.box(rect_m)
        return x_hi - x_lo, y_hi - y_lo

    @property
    def corner_name(self) -> str:
        """``"bottom-left"`` ... ``"top-left"`` (the Manhattan frame's axes)."""
        return {(-1, -1): "bottom-left", (1, -1): "bottom-right", (1, 1): "top-right",
                (-1, 1): "top-left"}[self.corner]


def rays_cross_box(
    cameras: NDArray[np.float64], points: NDArray[np.float64], lo: NDArray[np.float64],
    hi: NDArray[np.float64],
) -> NDArray[np.bool_]:
    """Whether the plan segments from ``cameras[i]`` to ``points[i]`` pass through a box.

    Slab test (Liang-Barsky) against the open axis-aligned box ``lo < p < hi``.

    Args:
        cameras: (N, 2) segment starts, metres.
        points: (N, 2) segment ends, metres.
        lo: (2,) the box's low corner, metres.
        hi: (2,) the box's high corner, metres.

    Returns:
        (N,) True where a segment has a stretch of positive length inside the box.

    >>> rays_cross_box(np.array([[0.0, 0.0], [0.0, 0.0]]), np.array([[4.0, 4.0], [4.0, 0.5]]),
    ...                np.array([1.0, 1.0]), np.array([2.0, 2.0])).tolist()
    [True, False]
    """
    c = np.asarray(cameras, dtype=np.float64)
    d = np.asarray(points, dtype=np.float64) - c
    t0 = np.zeros(len(c))
    t1 = np.ones(len(c))
    for ax in (0, 1):
        with np.errstate(divide="ignore", invalid="ignore"):
            a = (lo[ax] - c[:, ax]) / d[:, ax]
            b = (hi[ax] - c[:, ax]) / d[:, ax]
        flat = d[:, ax] == 0
        inside = (c[:, ax] > lo[ax]) & (c[:, ax] < hi[ax])
        t_near = np.where(flat, np.where(inside, -np.inf, np.inf), np.minimum(a, b))
        t_far = np.where(flat, np.where(inside, np.inf, -np.inf), np.maximum(a, b))
        t0 = np.maximum(t0, t_near)
        t1 = np.minimum(t1, t_far)
    return t1 - t0 > 1e-9


def notched_polygon(rect_m: NDArray[np.float64], notches: Notch | Sequence[Notch]
                    ) -> NDArray[np.float64]:
    """The corners (Manhattan frame) of a rectangle with ``notches`` cut away.

    Args:
        rect_m: ``(x_lo, y_lo, x_hi, y_hi)`` metres.
        notches: the corners cut away (at most one per corner, not overlapping).

    Returns:
        (4 + 2 n, 2) counter-clockwise polygon for ``n`` notches, metres.

    >>> notched_polygon(np.array([0.0, 0.0, 4.0, 3.0]), Notch((1, 1), 3.0, 2.0, "xy", 0)).tolist()
    [[0.0, 0.0], [4.0, 0.0], [4.0, 2.0], [3.0, 2.0], [3.0, 3.0], [0.0, 3.0]]
    """
    if isinstance(notches, Notch):
        notches = [notches]
    x_lo, y_lo, x_hi, y_hi = (float(v) for v in rect_m)
    rect = [[x_lo, y_lo], [x_hi, y_lo], [x_hi, y_hi], [x_lo, y_hi]]
    by_corner = {_CORNER_INDEX[n.corner]: n for n in notches}
    if len(by_corner) != len(notches):
        raise ValueError("notched_polygon: two notches at one corner")
    out: list[list[float]] = []
    for k, (cx, cy) in enumerate(rect):
        notch = by_corner.get(k)
        if notch is None:
            out.append([cx, cy])
        elif k in (0, 2):  # walking counter-clockwise, the side into this corner runs along y
            out += [[cx, notch.y], [notch.x, notch.y], [notch.x, cy]]
        else:  # along x
            out += [[notch.x, cy], [notch.x, notch.y], [cx, notch.y]]
    return np.asarray(out, dtype=np.float64)


#: Rectangle corner index (counter-clockwise from the low-low corner) of a notch's corner.
_CORNER_INDEX = {(-1, -1): 0, (1, -1): 1, (1, 1): 2, (-1, 1): 3}


def _segment_table(segments: list[WallSegment], theta: float):
    """Per segment: Manhattan points, camera, axis and offset (median across its axis)."""
    rows = []
    for s in segments:
        if s.axis not in (0, 1) or len(s.points) == 0:
            continue
        p = to_manhattan(s.points, theta)
        rows.append((p, to_manhattan(s.camera, theta), s.axis, float(np.median(p[:, 1 - s.axis])),
                     s.frame))
    return rows


def find_notches(
    rect: NDArray[np.float64],
    segments: list[WallSegment],
    theta: float,
    *,
    min_side: float = 0.6,
    tolerance: float = 0.15,
    min_points: int = 8,
    max_rays: int = 60,
    widen: int = 1,
    max_notches: int = 4,
) -> tuple[list[Notch], NDArray[np.float64]] | None:
    """The corners cut out of a room's rectangle (an L room: one), from its wall segments.

    Each corner of the rectangle is searched on its own (the best-supported candidate that
    the evidence allows); the corners' notches are kept best-supported first while they lie
    at least ``min_side`` apart.

    The rectangle may have been fitted to one of the notch's inner walls (the best supported
    wall on a side); the search then starts from the rectangle widened to the outermost walls
    that photos see on each side.

    Args:
        rect: (4, 2) the room's fitted rectangle, plan metres (any vertex order).
        segments: the room's wall segments with their Manhattan ``axis`` set (as
            :func:`griha.geometry.walls.fit_room_rectangle` leaves them), plan metres.
        theta: the building's Manhattan angle, radians.
        min_side: metres; the notch's sides and the room's arms beside it are at least this.
        tolerance: metres; how far a boundary point may lie inside the notch, or a wall point
            off a wall, and still count as on its edge (pose and boundary noise).
        min_points: boundary points an inner wall needs.
        max_rays: lines of sight tested per segment (evenly subsampled).
        widen: photos that must see a wall beyond a side of ``rect`` for the search to
            start from beyond it (0: never).
        max_notches: the most corners cut (1: an L room at most).

    Returns:
        ``(notches, rect_m)``: the notches and the rectangle ``(x_lo, y_lo, x_hi, y_hi)`` they
        are cut from (Manhattan frame, metres), or None when the evidence shows no notch.
    """
    table = _segment_table(segments, theta)
    if not table:
        return None
    rm = to_manhattan(np.asarray(rect, dtype=np.float64), theta)
    lo, hi = rm.min(0), rm.max(0)
    # Widen to the outermost walls seen, and to where walls are seen to run: an inner wall
    # may have been taken as a side. Not to points far beyond the room's size from their
    # camera (a boundary near the horizon, where a pixel spans metres); each photo counts
    # once, and a side moves out as far as ``widen`` photos see.
    reach = max(8.0, 1.5 * float(np.hypot(*(hi - lo))))
    beyond: dict[tuple[int, int], dict[str, float]] = {}  # (axis, side) -> frame -> extreme
    for p, cam, ax, off, frame in table:
        if len(p) < min_points or np.linalg.norm(p - cam, axis=1).max() > reach:
            continue
        ends = np.percentile(p[:, ax], [2, 98])
        for (axis, side), v in (((1 - ax, 1), off), ((1 - ax, -1), off), ((ax, 1), ends[1]),
                                ((ax, -1), ends[0])):
            seen = beyond.setdefault((axis, side), {})
            if frame not in seen or (v - seen[frame]) * side > 0:
                seen[frame] = float(v)
    for (axis, side), per_frame in beyond.items():
        far = sorted(per_frame.values(), key=lambda v: -v * side)
        if widen >= 1 and len(far) >= widen:
            edge = hi if side > 0 else lo
            if (far[widen - 1] - edge[axis]) * side > 0:
                edge[axis] = far[widen - 1]
    size = hi - lo
    if np.any(size < 2 * min_side):
        return None
    all_pts = np.concatenate([t[0] for t in table])
    rays_c, rays_p = [], []
    for p, cam, *_ in table:
        pick = p[np.linspace(0, len(p) - 1, min(len(p), max_rays)).astype(int)]
        rays_c.append(np.repeat(cam[None], len(pick), 0))
        rays_p.append(pick)
    ray_c, ray_p = np.concatenate(rays_c), np.concatenate(rays_p)
    cams = np.stack([t[1] for t in table])

    def empty(xe: float, ye: float, x0: float, y0: float) -> bool:
        # the notch, shrunk by the tolerance (noise may put a point just inside it)
        box_lo = np.array([min(xe, x0), min(ye, y0)]) + tolerance
        box_hi = np.array([max(xe, x0), max(ye, y0)]) - tolerance
        if np.any(box_hi <= box_lo):
            return True
        if np.any(np.all((all_pts > box_lo) & (all_pts < box_hi), axis=1)):
            return False
        if np.any(np.all((cams > box_lo) & (cams < box_hi), axis=1)):
            return False
        return not rays_cross_box(ray_c, ray_p, box_lo, box_hi).any()

    per_corner: list[tuple[tuple, Notch]] = []  # the best candidate at each corner
    for sx in (-1, 1):
        for sy in (-1, 1):
            best: tuple[tuple, Notch] | None = None
            for notch in _candidates(table, lo, hi, (sx, sy), min_side, tolerance, min_points,
                                     empty):
                key = (len(notch.seen), notch.support)
                if best is None or key > best[0]:
                    best = (key, notch)
            if best is not None:
                per_corner.append(best)
    if not per_corner:
        return None
    per_corner.sort(key=lambda kn: kn[0], reverse=True)
    rect_m = np.array([lo[0], lo[1], hi[0], hi[1]])
    kept: list[Notch] = []
    for _, notch in per_corner:
        if len(kept) < max_notches and all(_apart(notch, o, rect_m, min_side) for o in kept):
            kept.append(notch)
    return kept, rect_m


def find_notch(rect: NDArray[np.float64], segments: list[WallSegment], theta: float, **kwargs
               ) -> tuple[Notch, NDArray[np.float64]] | None:
    """The best-supported notch of :func:`find_notches` (one corner cut at most)."""
    found = find_notches(rect, segments, theta, max_notches=1, **kwargs)
    return None if found is None else (found[0][0], found[1])


def _apart(a: Notch, b: Notch, rect_m: NDArray[np.float64], min_side: float) -> bool:
    """Whether two notches at different corners leave at least ``min_side`` between them."""
    if a.corner == b.corner:
        return False
    (ax0, ax1, ay0, ay1), (bx0, bx1, by0, by1) = a.box(rect_m), b.box(rect_m)
    gap_x = max(bx0 - ax1, ax0 - bx1)
    gap_y = max(by0 - ay1, ay0 - by1)
    return max(gap_x, gap_y) >= min_side


def _candidates(table, lo, hi, corner_sign, min_side, tol, min_points, empty, step=0.05):
    """Notches at one corner of the rectangle ``lo``-``hi`` that the evidence allows.

    Each inner wall gives one of the notch's edges. The other edge is a second inner wall
    where one is seen; otherwise it lies between where the inner wall is seen to end (the
    reflex corner is at least that far from the corner) and where the rectangle's wall on
    that side is seen to end or the notch stops being empty (at most that far): the middle of
    that range is taken.
    """
    sign = np.array(corner_sign, dtype=np.float64)  # towards the corner on each axis
    corner = np.where(sign > 0, hi, lo)
    size = hi - lo
    # inner[e]: candidate offsets on axis e (x edge e=0, y edge e=1) with the wall's far end
    inner: dict[int, list[tuple[float, float]]] = {0: [], 1: []}
    outer_end = {}  # e -> the along-coordinate where the outer wall across e is seen to end
    for p, cam, ax, off, _f in table:
        across = 1 - ax
        along = p[:, ax]
        if abs(off - corner[across]) <= tol:  # an outer wall at this corner
            end = float(along.max() if sign[ax] > 0 else along.min())
            prev = outer_end.get(ax)
            outer_end[ax] = end if prev is None else (max if sign[ax] > 0 else min)(prev, end)
            continue
        if (len(p) < min_points or off - lo[across] < min_side
                or hi[across] - off < min_side):
            continue
        if (cam[across] - off) * sign[across] >= 0:  # seen from the notch's side
            continue
        end = float(along.min() if sign[ax] > 0 else along.max())
        inner[across].append((off, end))

    def dist(e: int, v: float) -> float:  # from the corner, along axis e
        return float((corner[e] - v) * sign[e])

    def edge(e: int, v: float) -> bool:  # a notch depth v on axis e leaves an arm
        return min_side <= dist(e, v) <= size[e] - min_side

    for e in (0, 1):
        other = 1 - e
        for off, end in inner[e]:
            if not edge(e, off):
                continue
            pairs = [(o2, "xy") for o2, _ in inner[other] if edge(other, o2)]
            if not pairs:
                # the other edge: from the inner wall's far end to the outer wall's end
                d_lo = max(dist(other, end), min_side)
                d_hi = size[other] - min_side
                if other in outer_end:
                    d_hi = min(d_hi, dist(other, outer_end[other]))
                ok = [d for d in np.arange(d_lo, d_hi + 1e-9, step)
                      if empty(*_xy(e, off, corner[other] - sign[other] * d), *corner)]
                if ok:
                    mid = corner[other] - sign[other] * 0.5 * (ok[0] + ok[-1])
                    pairs = [(float(mid), "x" if e == 0 else "y")]
            for o2, seen in pairs:
                xe, ye = _xy(e, off, o2)
                if seen == "xy" and not empty(xe, ye, *corner):
                    continue
                support = _edge_support(table, corner[0], corner[1], xe, ye, tol)
                if support >= 0:
                    yield Notch(tuple(int(v) for v in sign), xe, ye, seen, support)


def _xy(e: int, off: float, other: float) -> tuple[float, float]:
    """``(x edge, y edge)`` from an offset on axis ``e`` and one on the other axis."""
    return (float(off), float(other)) if e == 0 else (float(other), float(off))


def _edge_support(table, x0, y0, xe, ye, tol) -> int:
    """Boundary points on the notch's two edges; -1 when a wall runs into the notch.

    The wall at ``x = x0`` may only be seen beyond ``ye`` (away from the corner) and the wall
    at ``y = y0`` only beyond ``xe``; an inner wall on an edge must not run past the notch
    (a segment wholly beyond it on the same line is another wall: a T room's other notch).
    """
    n = 0
    xr = sorted((x0, xe))
    yr = sorted((y0, ye))
    for p, _cam, ax, off, _f in table:
        along = p[:, ax]
        if ax == 1 and abs(off - x0) <= tol:  # outer wall at the cut corner, along y
            if np.any((along > yr[0] + tol) & (along < yr[1] - tol)):
                return -1
        elif ax == 0 and abs(off - y0) <= tol:
            if np.any((along > xr[0] + tol) & (along < xr[1] - tol)):
                return -1
        elif ax == 1 and abs(off - xe) <= tol:  # on the notch's x edge: within its y span
            on = (along >= yr[0] - tol) & (along <= yr[1] + tol)
            if on.any() and not on.all():  # (a wall wholly beyond is another on that line)
                return -1
            n += int(on.sum())
        elif ax == 0 and abs(off - ye) <= tol:
            on = (along >= xr[0] - tol) & (along <= xr[1] + tol)
            if on.any() and not on.all():
                return -1
            n += int(on.sum())
    return n


def notch_plan_polygon(rect_m: NDArray[np.float64], notches: Notch | Sequence[Notch],
                       theta: float) -> NDArray[np.float64]:
    """:func:`notched_polygon` in plan coordinates (metres)."""
    return from_manhattan(notched_polygon(rect_m, notches), theta)
