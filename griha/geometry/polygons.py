"""Room polygons: corner ordering, rectangles, Manhattan regularisation, building boundary.

Polygons are (N, 2) plan points in metres, counter-clockwise, without a repeated last point.
``theta`` is the building's Manhattan angle (see :mod:`griha.geometry.manhattan`). A
rectilinear polygon in the Manhattan frame is described by its sides: side ``i`` runs from
vertex ``i`` to vertex ``i + 1``; ``axes[i]`` is 0 when it runs along x (``y = offsets[i]``)
and 1 when it runs along y (``x = offsets[i]``).
"""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike, NDArray

from griha.geometry.manhattan import axis_deviation, from_manhattan, to_manhattan
from griha.io.plan import signed_area

__all__ = [
    "order_ccw",
    "rectangle_from_three_corners",
    "polygon_from_corners",
    "rectilinear_sides",
    "polygon_from_sides",
    "regularise_polygon",
    "snap_collinear",
    "building_boundary",
    "points_inside",
    "align_to_boundary",
    "make_shared_walls_consistent",
    "resize_at_shared_walls",
]


def order_ccw(points: ArrayLike) -> NDArray[np.float64]:
    """(N, 2) points ordered counter-clockwise by angle about their centroid.

    >>> order_ccw([[1, 1], [0, 0], [1, 0], [0, 1]]).tolist()
    [[0.0, 0.0], [1.0, 0.0], [1.0, 1.0], [0.0, 1.0]]
    """
    p = np.asarray(points, dtype=np.float64)
    c = p.mean(0)
    ang = np.arctan2(p[:, 1] - c[1], p[:, 0] - c[0])
    out = p[np.argsort(ang)]
    # start at the lowest-left point for a stable order
    start = int(np.lexsort((out[:, 0], out[:, 1]))[0])
    return np.roll(out, -start, axis=0)


def rectangle_from_three_corners(corners: ArrayLike) -> NDArray[np.float64]:
    """The rectangle (parallelogram) completed from three of its corners.

    The right-angle corner is the one opposite the longest side of the triangle; the fourth
    corner is the sum of its neighbours minus it.

    Args:
        corners: (3, 2) plan points, metres.

    Returns:
        (4, 2) counter-clockwise polygon.

    >>> rectangle_from_three_corners([[0, 0], [4, 0], [4, 3]]).tolist()
    [[0.0, 0.0], [4.0, 0.0], [4.0, 3.0], [0.0, 3.0]]
    """
    c = np.asarray(corners, dtype=np.float64)
    if c.shape != (3, 2):
        raise ValueError(f"expected (3, 2) corners, got shape {c.shape}")
    opp = [np.linalg.norm(c[(i + 1) % 3] - c[(i + 2) % 3]) for i in range(3)]
    i = int(np.argmax(opp))
    a, b = c[(i + 1) % 3], c[(i + 2) % 3]
    d = a + b - c[i]
    return order_ccw(np.stack([c[i], a, d, b]))


def polygon_from_corners(corners: ArrayLike) -> NDArray[np.float64]:
    """A room polygon from its photographed corners (one per corner photo).

    Three corners are completed to a rectangle; four or more are ordered counter-clockwise.

    Raises:
        ValueError: with fewer than three corners.
    """
    c = np.asarray(corners, dtype=np.float64)
    if len(c) < 3:
        raise ValueError(f"a room needs at least 3 corners, got {len(c)}")
    if len(c) == 3:
        return rectangle_from_three_corners(c)
    return order_ccw(c)


def rectilinear_sides(
    polygon_m: ArrayLike,
) -> tuple[NDArray[np.int64], NDArray[np.float64]] | None:
    """Sides of a nearly rectilinear polygon given in the Manhattan frame.

    Each side is classified by its direction (along x or y); a side's offset is the mean of
    its endpoints' coordinate across it. Returns None when two consecutive sides have the same
    axis (the polygon is not rectilinear in this frame).

    Returns:
        ``(axes, offsets)``: (N,) 0 (along x) or 1 (along y), and (N,) metres.
    """
    p = np.asarray(polygon_m, dtype=np.float64)
    d = np.roll(p, -1, axis=0) - p
    axes = (np.abs(d[:, 1]) > np.abs(d[:, 0])).astype(np.int64)
    if np.any(axes == np.roll(axes, -1)):
        return None
    nxt = np.roll(p, -1, axis=0)
    offsets = np.where(axes == 0, 0.5 * (p[:, 1] + nxt[:, 1]), 0.5 * (p[:, 0] + nxt[:, 0]))
    return axes, offsets


def polygon_from_sides(axes: ArrayLike, offsets: ArrayLike) -> NDArray[np.float64]:
    """Vertices (Manhattan frame) of a rectilinear polygon from alternating sides.

    Vertex ``i`` is where side ``i - 1`` meets side ``i``.

    >>> polygon_from_sides([0, 1, 0, 1], [0.0, 4.0, 3.0, 0.0]).tolist()
    [[0.0, 0.0], [4.0, 0.0], [4.0, 3.0], [0.0, 3.0]]
    """
    axes = np.asarray(axes)
    off = np.asarray(offsets, dtype=np.float64)
    prev = np.roll(off, 1)
    x = np.where(axes == 0, prev, off)
    y = np.where(axes == 0, off, prev)
    return np.stack([x, y], axis=-1)


def regularise_polygon(polygon: ArrayLike, theta: float) -> NDArray[np.float64]:
    """Make a room's sides perpendicular: axis-aligned in the Manhattan frame ``theta``.

    A quadrilateral (or any polygon) whose sides alternate between the two axes becomes the
    rectilinear polygon with the same side offsets; otherwise the polygon is replaced by its
    bounding rectangle in the Manhattan frame.

    Args:
        polygon: (N, 2) counter-clockwise plan polygon, metres.
        theta: Manhattan angle, radians.

    Returns:
        (N, 2) or (4, 2) counter-clockwise plan polygon.
    """
    pm = to_manhattan(polygon, theta)
    sides = rectilinear_sides(pm)
    if sides is None:
        lo, hi = pm.min(0), pm.max(0)
        rect = np.array([[lo[0], lo[1]], [hi[0], lo[1]], [hi[0], hi[1]], [lo[0], hi[1]]])
        return from_manhattan(rect, theta)
    return from_manhattan(polygon_from_sides(*sides), theta)


def snap_collinear(
    polygons: list[NDArray[np.float64]], theta: float, *, tolerance: float = 0.05
) -> list[NDArray[np.float64]]:
    """Make nearly collinear sides of different rooms collinear (global regularisation).

    Sides of rectilinear polygons (in the Manhattan frame) on the same axis whose offsets are
    within ``tolerance`` metres of each other (single linkage) are moved to their
    length-weighted mean offset. Polygons that are not rectilinear are left as they are.

    Args:
        polygons: counter-clockwise plan polygons, metres.
        theta: Manhattan angle, radians.
        tolerance: metres.

    Returns:
        The polygons with snapped sides (new arrays).
    """
    sides = []
    for poly in polygons:
        pm = to_manhattan(poly, theta)
        sides.append((pm, rectilinear_sides(pm)))
    entries = []  # (axis, offset, length, polygon index, side index)
    for i, (pm, s) in enumerate(sides):
        if s is None:
            continue
        lengths = np.linalg.norm(np.roll(pm, -1, axis=0) - pm, axis=1)
        for j, (ax, off) in enumerate(zip(*s, strict=True)):
            entries.append((int(ax), float(off), float(lengths[j]), i, j))
    new_offsets = {i: s[1].copy() for i, (_, s) in enumerate(sides) if s is not None}
    for ax in (0, 1):
        group = sorted((e for e in entries if e[0] == ax), key=lambda e: e[1])
        start = 0
        for k in range(1, len(group) + 1):
            if k == len(group) or group[k][1] - group[k - 1][1] > tolerance:
                cluster = group[start:k]
                if len({e[3] for e in cluster}) > 1:
                    w = np.array([e[2] for e in cluster])
                    mean = float(np.sum(w * [e[1] for e in cluster]) / np.sum(w))
                    for e in cluster:
                        new_offsets[e[3]][e[4]] = mean
                start = k
    out = []
    for i, (_pm, s) in enumerate(sides):
        if s is None:
            out.append(np.asarray(polygons[i], dtype=np.float64).copy())
        else:
            out.append(from_manhattan(polygon_from_sides(s[0], new_offsets[i]), theta))
    return out


def building_boundary(polygons: list[NDArray[np.float64]]):
    """The convex hull (shapely Polygon) of all rooms' vertices: the building's boundary."""
    from shapely.geometry import MultiPoint

    pts = np.concatenate([np.asarray(p, dtype=np.float64) for p in polygons])
    hull = MultiPoint([tuple(p) for p in pts]).convex_hull
    if hull.geom_type != "Polygon":
        raise ValueError("the rooms' corners are collinear: no building boundary")
    return hull


def points_inside(points: ArrayLike, boundary, *, on_tolerance: float = 1e-6) -> NDArray[np.bool_]:
    """Algorithm 2: point-in-polygon test (shapely) of (N, 2) points against the boundary.

    A point counts as inside when it lies in the polygon's interior and farther than
    ``on_tolerance`` metres from its edges (points on the boundary are not inside).
    """
    from shapely import contains_xy, distance
    from shapely import points as shp_points

    p = np.asarray(points, dtype=np.float64).reshape(-1, 2)
    inside = contains_xy(boundary, p[:, 0], p[:, 1])
    dist = distance(boundary.exterior, shp_points(p))
    return inside & (dist > on_tolerance)


def align_to_boundary(
    polygons: list[NDArray[np.float64]],
    theta: float,
    *,
    tolerance: float = 0.25,
    angle_tolerance_deg: float = 5.0,
) -> tuple[list[NDArray[np.float64]], int]:
    """Algorithm 3: perpendicular alignment of inside corners to the building boundary.

    The boundary is the convex hull of all rooms (:func:`building_boundary`); corners inside it
    (:func:`points_inside`) that are within ``tolerance`` metres of a hull edge running along a
    Manhattan axis (within ``angle_tolerance_deg``) are moved perpendicularly onto that edge,
    so that rooms along an outer wall share its line. Hull edges across concave parts of the
    building are not Manhattan-aligned and attract nothing.

    Returns:
        ``(polygons, moved)``: new polygons and the number of corners moved.
    """
    hull = building_boundary(polygons)
    hv = np.asarray(hull.exterior.coords)[:-1]
    edges = [(hv[i], hv[(i + 1) % len(hv)]) for i in range(len(hv))]
    aligned = []
    for a, b in edges:
        d = b - a
        length = np.linalg.norm(d)
        if length < 1e-9:
            continue
        dev = abs(float(axis_deviation(np.arctan2(d[1], d[0]), theta)))
        if dev < np.radians(angle_tolerance_deg):
            aligned.append((a, d / length, length))
    out, moved = [], 0
    for poly in polygons:
        p = np.asarray(poly, dtype=np.float64).copy()
        inside = points_inside(p, hull)
        for i in np.nonzero(inside)[0]:
            best = None
            for a, u, length in aligned:
                s = float((p[i] - a) @ u)
                if s < -tolerance or s > length + tolerance:
                    continue
                foot = a + s * u
                dist = float(np.linalg.norm(p[i] - foot))
                if dist < tolerance and (best is None or dist < best[0]):
                    best = (dist, foot)
            if best is not None:
                p[i] = best[1]
                moved += 1
        out.append(p)
    return out, moved


def _facing_pairs(info, max_gap: float, min_overlap: float):
    """Facing sides of different rectilinear rooms (Manhattan frame) closer than ``max_gap``."""
    faces = []  # (room, side, axis, offset, outward sign, lo, hi)
    for i, (pm, s) in enumerate(info):
        if s is None:
            continue
        nxt = np.roll(pm, -1, axis=0)
        for j, (ax, off) in enumerate(zip(*s, strict=True)):
            d = nxt[j] - pm[j]
            # outward normal of a CCW polygon is the edge direction turned clockwise
            normal = np.array([d[1], -d[0]])
            sign = float(np.sign(normal[1] if ax == 0 else normal[0]))
            along = 0 if ax == 0 else 1
            lo, hi = sorted((pm[j][along], nxt[j][along]))
            faces.append((i, j, int(ax), float(off), sign, lo, hi))
    pairs = []
    for a in faces:
        for b in faces:
            if a[0] >= b[0] or a[2] != b[2] or a[4] != -b[4]:
                continue
            overlap = min(a[6], b[6]) - max(a[5], b[5])
            if overlap < min_overlap:
                continue
            lower, upper = (a, b) if a[4] > 0 else (b, a)  # lower faces up (+), upper faces down
            gap = upper[3] - lower[3]
            if -max_gap <= gap <= max_gap:
                pairs.append((lower, upper, gap))
    return pairs


def make_shared_walls_consistent(
    polygons: list[NDArray[np.float64]],
    theta: float,
    *,
    max_gap: float = 0.4,
    min_overlap: float = 0.5,
    thickness: float | str | None = None,
    min_thickness: float = 0.05,
    iterations: int = 20,
) -> tuple[list[NDArray[np.float64]], list[tuple[int, int, float]]]:
    """Make the walls that neighbouring rooms share consistent, by moving whole rooms.

    Two rectilinear rooms share a wall when a side of one faces a side of the other (opposite
    outward normals, same axis), the gap between them is within ``max_gap`` metres (negative:
    the rooms overlap) and they overlap by ``min_overlap`` metres along the wall. Pose drift
    displaces whole rooms against each other while each room's own shape stays good, so the
    rooms are translated (never resized) along the walls' normals until each shared wall has
    its target thickness: when ``thickness`` is None, its own gap but at least
    ``min_thickness`` (rooms never overlap; thicker walls are kept, since partitions
    differ); a number of metres; or ``"median"``: the median gap of all pairs. Conflicting
    pairs are relaxed together (``iterations`` rounds of half-way moves).

    Returns:
        ``(polygons, pairs)``: translated polygons and ``(room i, room j, gap before)`` of each
        shared wall.
    """
    info = []
    for poly in polygons:
        pm = to_manhattan(poly, theta)
        info.append((pm, rectilinear_sides(pm)))
    pairs = _facing_pairs(info, max_gap, min_overlap)
    if not pairs:
        return [np.asarray(p, dtype=np.float64).copy() for p in polygons], []
    if thickness == "median":
        common: float | None = float(np.median([max(g, 0.0) for _, _, g in pairs]))
    elif thickness is None:
        common = None
    else:
        common = float(thickness)
    shift = np.zeros((len(polygons), 2))
    for _ in range(iterations):
        moved = False
        for lower, upper, gap_before in pairs:
            ax = lower[2]
            k = 1 - ax  # the coordinate across the wall
            gap = (upper[3] + shift[upper[0], k]) - (lower[3] + shift[lower[0], k])
            target = common if common is not None else max(gap_before, min_thickness)
            delta = target - gap
            if abs(delta) > 1e-6:
                shift[lower[0], k] -= delta / 2
                shift[upper[0], k] += delta / 2
                moved = True
        if not moved:
            break
    out = [from_manhattan(pm + shift[i], theta) for i, (pm, _) in enumerate(info)]
    return out, [(lo[0], up[0], g) for lo, up, g in pairs]


def resize_at_shared_walls(
    polygons: list[NDArray[np.float64]],
    theta: float,
    *,
    side_sigma: float,
    drift_sigma: float = 0.1,
    scale_sigma: float = 0.0,
    thickness: float = 0.15,
    thickness_sigma: float = 0.05,
    max_overlap: float = 0.8,
    min_overlap: float = 0.5,
    min_keep: float = 0.5,
) -> tuple[list[NDArray[np.float64]], list[tuple[int, int, float]]]:
    """Close the shared walls that come out too thin by moving rooms' sides, not only rooms.

    :func:`make_shared_walls_consistent` explains a shared wall that is too thin (or two
    rooms that overlap) by pose drift and translates whole rooms. With learned layouts a room
    is as often too large on one side: one photo read a desk's top edge as the wall's foot.
    Here each room's correction along each building axis is a translation ``T`` (prior
    standard deviation ``drift_sigma``) plus one offset per side, ``e_min`` and ``e_max``
    (prior ``side_sigma``; rooms that are not rectangles take translations only), and every
    facing pair of sides whose gap is under ``thickness`` (down to ``-max_overlap``: rooms
    overlapping) is pulled to ``thickness`` within ``thickness_sigma``. With ``scale_sigma``
    each room may also scale about its centre (translations and scale only for rooms that
    are not rectangles). The corrections are the least-squares solution of these Gaussian
    terms (linear; the two axes meet only in the scale); gaps of at least ``thickness`` are
    left alone, as partitions differ.

    Args:
        polygons: (N_i, 2) rectilinear room polygons in plan metres, counter-clockwise.
        theta: the building's Manhattan angle, radians.
        side_sigma: metres, the prior scatter of a room's side (the layouts' error);
            0 gives translations only.
        drift_sigma: metres, the prior scatter of a room's position (the poses' drift).
        scale_sigma: the prior scatter of a room's scale about its centre, as a fraction
            (a camera height off by 3 cm in 1.5 m scales the room by 2 %); 0: no scale term.
        thickness: metres, the wall thickness that too-thin shared walls are pulled to.
        thickness_sigma: metres, how closely.
        max_overlap: metres, the deepest overlap of two facing sides still taken for one
            shared wall.
        min_overlap: metres two facing sides must share along the wall.
        min_keep: no side offset shrinks a room below this share of its extent.

    Returns:
        ``(polygons, pairs)``: the corrected polygons and ``(room i, room j, gap before)`` of
        each pair that was pulled (metres).

    Two rooms overlapping by 0.15 m, their positions held (``drift_sigma`` tiny): each of
    the two sides takes half of the 0.3 m that makes a 0.15 m wall, less what the wall's
    own tolerance absorbs (1 / (2 + (0.05 / 0.1)^2) of it each):

    >>> a = np.array([[0, 0], [4, 0], [4, 3], [0, 3]], float)
    >>> b = np.array([[3.85, 0], [7, 0], [7, 3], [3.85, 3]], float)
    >>> out, pairs = resize_at_shared_walls([a, b], 0.0, side_sigma=0.1, drift_sigma=1e-6)
    >>> [float(round(p[:, 0].max() - p[:, 0].min(), 3)) for p in out], round(pairs[0][2], 3)
    ([3.867, 3.017], -0.15)
    """
    if not (drift_sigma > 0 and thickness_sigma > 0 and side_sigma >= 0 and scale_sigma >= 0):
        raise ValueError("resize_at_shared_walls: drift_sigma and thickness_sigma must be > 0, "
                         f"side_sigma and scale_sigma >= 0; got {drift_sigma}, "
                         f"{thickness_sigma}, {side_sigma}, {scale_sigma}")
    info = []
    for poly in polygons:
        pm = to_manhattan(poly, theta)
        info.append((pm, rectilinear_sides(pm)))
    pairs = [(lo, up, gap) for lo, up, gap in
             _facing_pairs(info, max(max_overlap, thickness), min_overlap)
             if -max_overlap <= gap < thickness]
    out = [pm.copy() for pm, _ in info]
    if not pairs:
        return [from_manhattan(pm, theta) for pm in out], []
    n = len(polygons)
    rect = [len(pm) == 4 and s is not None for pm, s in info]
    centre = np.array([(pm.min(0) + pm.max(0)) / 2 for pm, _ in info])  # (n, 2)
    # unknowns per room (7): T_x, T_y, the scale s, then e_min and e_max along x and along y;
    # the face of room i at offset f across coordinate k moves by T_k + s (f - centre_k)
    # (+ e for a rectangle's side)
    rows, rhs = [], []
    for lo, up, gap in pairs:
        k = 1 - lo[2]
        r = np.zeros(7 * n)
        for face, sign, e_col in ((up, 1.0, 3 + 2 * k), (lo, -1.0, 4 + 2 * k)):
            i = face[0]
            r[7 * i + k] += sign  # the upper room's lower face moving up widens the gap
            r[7 * i + 2] += sign * (face[3] - centre[i, k])
            if rect[i]:
                r[7 * i + e_col] += sign
        rows.append(r / thickness_sigma)
        rhs.append((thickness - gap) / thickness_sigma)
    weights = []
    for i in range(n):
        e = side_sigma if rect[i] and side_sigma > 0 else 1e-9
        weights += [1.0 / drift_sigma] * 2 + [1.0 / max(scale_sigma, 1e-9)] + [1.0 / e] * 4
    a = np.vstack([np.array(rows), np.diag(weights)])
    b = np.concatenate([rhs, np.zeros(7 * n)])
    x = np.linalg.lstsq(a, b, rcond=None)[0].reshape(n, 7)
    for i in range(n):
        pm = info[i][0]
        for k in (0, 1):
            col = pm[:, k]
            lo_v, hi_v = col.min(), col.max()
            e_min, e_max = (x[i, 3 + 2 * k], x[i, 4 + 2 * k]) if rect[i] else (0.0, 0.0)
            new = centre[i, k] + (1.0 + x[i, 2]) * (col - centre[i, k]) + x[i, k]
            extent = hi_v - lo_v
            scaled = (1.0 + x[i, 2]) * extent
            if scaled + e_max - e_min < min_keep * extent:  # never below min_keep of it
                f = max(scaled - min_keep * extent, 0.0) / max(e_min - e_max, 1e-12)
                e_min, e_max = e_min * min(f, 1.0), e_max * min(f, 1.0)
            new[np.isclose(col, lo_v)] += e_min
            new[np.isclose(col, hi_v)] += e_max
            out[i][:, k] = new
    return ([from_manhattan(pm, theta) for pm in out],
            [(lo[0], up[0], gap) for lo, up, gap in pairs])


def ensure_ccw(polygon: ArrayLike) -> NDArray[np.float64]:
    """The polygon with counter-clockwise vertex order."""
    p = np.asarray(polygon, dtype=np.float64)
    return p if signed_area(p) >= 0 else p[::-1].copy()
