"""Doors on room walls from door boxes in photos.

Boxes are ``[u0, v0, u1, v1]`` pixels (left, top, right, bottom) of the visible door leaf, in
pixel-edge coordinates as detectors and COCO use them (a box covering columns 3..5 is
``u0 = 3, u1 = 6``); pixel centres are at integers, so the box's edges are at centre coordinates
``u0 - 0.5`` and ``u1 - 0.5``.
Rooms are counter-clockwise plan polygons (metres); the camera of the photo is inside the room.

- :func:`place_door_ratio` is the paper's Ratio_D: the box centre's position between the
  wall's two corners in the image, applied along the wall in the plan.
- :func:`place_door_rays` (floor-plane method): the rays through the box's left and right
  edges meet the wall's line in the plan at the door's two jambs; the door is their midpoint
  and its width their distance (exact for a door in the wall plane).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike, NDArray

from griha.geometry.camera import plan_to_world, world_to_pixel
from griha.geometry.projection import horizontal_ray, intersect_floor

__all__ = [
    "DoorEstimate",
    "wall_hit_by_ray",
    "place_door_ratio",
    "place_door_rays",
    "door_foot_offset",
    "merge_doors",
    "snap_to_boundary",
]


@dataclass
class DoorEstimate:
    """A door placed on a room wall.

    Plan ``center`` (2,) metres, ``width`` metres or None, the polygon ``side`` index, the
    source ``frame`` and whether its box touched the image
    border (then only part of the door may be visible).
    """

    center: NDArray[np.float64]
    width: float | None
    side: int
    frame: str
    truncated: bool = False
    jamb: NDArray[np.float64] | None = None
    toward: NDArray[np.float64] | None = None


def _ray_segment(origin, direction, a, b) -> float | None:
    d = b - a
    A = np.array([[direction[0], -d[0]], [direction[1], -d[1]]])
    if abs(np.linalg.det(A)) < 1e-12:
        return None
    s, t = np.linalg.solve(A, a - origin)
    if s > 1e-9 and -1e-9 <= t <= 1 + 1e-9:
        return float(s)
    return None


def wall_hit_by_ray(
    polygon: ArrayLike, origin: ArrayLike, direction: ArrayLike
) -> tuple[int, NDArray[np.float64]] | None:
    """First polygon side hit by a plan ray: ``(side index, hit point (2,))`` or None.

    Side ``i`` runs from vertex ``i`` to vertex ``i + 1``.

    >>> wall_hit_by_ray([[0, 0], [4, 0], [4, 3], [0, 3]], [2, 1], [0, -1])
    (0, array([2., 0.]))
    """
    p = np.asarray(polygon, dtype=np.float64)
    o = np.asarray(origin, dtype=np.float64)
    d = np.asarray(direction, dtype=np.float64)
    best = None
    for i in range(len(p)):
        s = _ray_segment(o, d, p[i], p[(i + 1) % len(p)])
        if s is not None and (best is None or s < best[0]):
            best = (s, i)
    if best is None:
        return None
    return best[1], o + best[0] * d


def _box_cut(box, width: int, margin: float = 1.5) -> tuple[bool, bool]:
    """Whether the box touches the image's left and right borders (pixel-edge coordinates)."""
    u0, _, u1, _ = box
    return u0 <= margin, u1 >= width - margin


def _jamb_row(u: float, v0: float, v1: float, inward: float, K: ArrayLike,
              rotation: ArrayLike) -> float:
    """The box row at which a door jamb (a vertical line) touches the box edge ``u``.

    With a pitched camera, vertical lines converge towards the vanishing point of the world's
    vertical, so a jamb reaches the box's left (right) edge at the top or the bottom row. The
    row is the one from which the jamb's image line stays inside the box (``inward`` is +1 for
    the left edge, -1 for the right one).
    """
    from griha.geometry.camera import OPENCV_TO_ARCORE, quat_to_matrix

    up_cv = OPENCV_TO_ARCORE @ (quat_to_matrix(rotation).T @ np.array([0.0, 1.0, 0.0]))
    vp = np.asarray(K, dtype=np.float64) @ up_cv
    if abs(vp[2]) < 1e-9:
        return 0.5 * (v0 + v1)  # verticals are parallel in the image
    vpu, vpv = vp[0] / vp[2], vp[1] / vp[2]
    for row, other in ((v0, v1), (v1, v0)):
        if abs(vpv - row) < 1e-9:
            continue
        u_other = u + (other - row) * (vpu - u) / (vpv - row)
        if (u_other - u) * inward >= -1e-6:
            return row
    return 0.5 * (v0 + v1)


def _facing_wall(box, K, translation, rotation, polygon):
    """The wall a door box faces: the side hit by the horizontal ray through the box centre.

    Returns:
        ``(box, poly, origin, side)``: the box in pixel-centre coordinates, the (N, 2) polygon,
        the ray's plan origin (camera, metres) and the side's index (None: no side is hit).
    """
    u0, v0, u1, v1 = (float(x) - 0.5 for x in box)  # pixel edges -> centre coordinates
    poly = np.asarray(polygon, dtype=np.float64)
    o, dc = horizontal_ray(0.5 * (u0 + u1), 0.5 * (v0 + v1), K, translation, rotation)
    hit = wall_hit_by_ray(poly, o, dc)
    return (u0, v0, u1, v1), poly, o, None if hit is None else hit[0]


def place_door_rays(
    box: ArrayLike, K: ArrayLike, translation: ArrayLike, rotation: ArrayLike,
    polygon: ArrayLike, *, frame: str = "", image_size: tuple[int, int] | None = None,
    cut_margin: float = 1.5,
) -> DoorEstimate | None:
    """Floor-plane door placement: intersect the box edges' rays with the wall they face.

    The wall is the side of ``polygon`` hit by the ray through the box centre; the rays through
    the points where the door's jambs touch the box's left and right edges (top or bottom row,
    depending on how vertical lines converge in the photo) are intersected with that side's
    line.

    Args:
        box: ``[u0, v0, u1, v1]`` pixels.
        K: (3, 3) intrinsics.
        translation: (3,) camera centre (world, metres).
        rotation: (4,) camera-to-world quaternion.
        polygon: (N, 2) room polygon, plan metres.
        frame: frame id recorded in the estimate.
        image_size: ``(width, height)`` to flag boxes cut by the image border.
        cut_margin: pixels, a box edge this close to the left or right image border counts
            as cut by it (only the other jamb is seen).

    Returns:
        The :class:`DoorEstimate`, or None when the rays miss the room's walls.
    """
    (u0, v0, u1, v1), poly, o, side = _facing_wall(box, K, translation, rotation, polygon)
    if side is None:
        return None
    a, b = poly[side], poly[(side + 1) % len(poly)]
    wall_dir = (b - a) / np.linalg.norm(b - a)
    jambs = []
    for u, side_sign in ((u0, 1.0), (u1, -1.0)):
        v = _jamb_row(u, v0, v1, side_sign, K, rotation)
        _, d = horizontal_ray(u, v, K, translation, rotation)
        A = np.array([[d[0], -wall_dir[0]], [d[1], -wall_dir[1]]])
        if abs(np.linalg.det(A)) < 1e-9:
            return None
        s, t = np.linalg.solve(A, a - o)
        if s <= 0:
            return None
        jambs.append(a + t * wall_dir)
    center = 0.5 * (jambs[0] + jambs[1])
    width = float(np.linalg.norm(jambs[1] - jambs[0]))
    cut_left, cut_right = (_box_cut(box, image_size[0], cut_margin) if image_size
                           else (False, False))
    est = DoorEstimate(center, width, side, frame, cut_left or cut_right)
    if cut_left != cut_right and width > 1e-6:
        seen, hidden = (jambs[1], jambs[0]) if cut_left else (jambs[0], jambs[1])
        est.jamb, est.toward = seen, (hidden - seen) / np.linalg.norm(hidden - seen)
    return est


def door_foot_offset(
    box: ArrayLike, K: ArrayLike, translation: ArrayLike, rotation: ArrayLike,
    camera_height: float, polygon: ArrayLike, side: int, *, image_size: tuple[int, int],
    cut_margin: float = 1.5,
) -> float | None:
    """Signed distance in metres from its wall to where a door box's bottom row meets the floor.

    A door stands in its wall and reaches the floor, so the lowest point of its leaf in the
    photo, somewhere on the box's bottom row, is a point of its foot on the wall's line. The
    rays through that row meet the floor plane along a line; of the part of it between the
    box's left and right edges, this is the signed distance from the wall's line of the point
    nearest to it: 0 where the part crosses the wall (a door), about minus its depth for
    furniture standing in front of the wall (a cupboard, a bookshelf), positive beyond the
    wall where the box's bottom is off the floor (a window's sill, a door seen over a desk),
    ``inf`` where the whole row lies above the horizon. Where the photo looks at the wall
    squarely the part runs along the wall and the distance is sharp; obliquely it spans a
    range of distances and the test is looser.

    Args:
        box: ``[u0, v0, u1, v1]`` pixels (pixel-edge coordinates).
        K: (3, 3) intrinsics.
        translation: (3,) camera centre (world, metres).
        rotation: (4,) camera-to-world quaternion.
        camera_height: metres of the camera above the floor.
        polygon: (N, 2) room polygon, counter-clockwise, plan metres.
        side: index of the polygon side the door is placed on (from ``polygon[side]`` to
            ``polygon[side + 1]``).
        image_size: ``(width, height)`` pixels; a box whose bottom edge lies within
            ``cut_margin`` of the image's bottom border shows no foot.
        cut_margin: pixels.

    Returns:
        Metres, positive beyond the wall (outside the room), negative in front of it; None
        when the box's bottom edge is cut by the image border.

    >>> K = np.array([[100.0, 0, 50], [0, 100, 50], [0, 0, 1]])
    >>> room = [[-2.0, -1.0], [2.0, -1.0], [2.0, 3.0], [-2.0, 3.0]]  # wall y = 3 ahead
    >>> q = [0.0, 0.0, 0.0, 1.0]  # level, looking along plan +y (world -Z)
    >>> # the wall 3 m ahead, the floor 1.5 m below: a foot there is at row 50 + 100 * 1.5 / 3
    >>> door_foot_offset([40, 0, 60, 100.5], K, [0, 1.5, 0], q, 1.5, room, 2,
    ...                  image_size=(100, 120))
    0.0
    >>> round(door_foot_offset([40, 0, 60, 110.5], K, [0, 1.5, 0], q, 1.5, room, 2,
    ...                        image_size=(100, 120)), 3)  # at row 110: 2.5 m away, 0.5 m short
    -0.5
    >>> door_foot_offset([40, 0, 60, 40.5], K, [0, 1.5, 0], q, 1.5, room, 2,
    ...                  image_size=(100, 120))  # above the horizon: never meets the floor
    inf
    """
    if float(box[3]) >= image_size[1] - cut_margin:
        return None
    u0, _, u1, v1 = (float(x) - 0.5 for x in box)  # pixel edges -> centre coordinates
    poly = np.asarray(polygon, dtype=np.float64)
    a, b = poly[side], poly[(side + 1) % len(poly)]
    d = (b - a) / np.linalg.norm(b - a)
    outward = np.array([d[1], -d[0]])  # right of a -> b: outside a counter-clockwise room
    t = np.asarray(translation, dtype=np.float64)
    xy, ok = intersect_floor(np.array([[u0, v1], [u1, v1]]), K, t, rotation,
                             float(t[1]) - camera_height)
    if not ok.all():
        return float("inf")  # a row end at or above the horizon: not a foot on the floor
    lo, hi = sorted(float(x) for x in (xy - a) @ outward)  # linear along the row: ends bound
    return 0.0 if lo <= 0.0 <= hi else round(lo if lo > 0 else hi, 9)


def place_door_ratio(
    box: ArrayLike, K: ArrayLike, translation: ArrayLike, rotation: ArrayLike,
    polygon: ArrayLike, *, height: float, frame: str = "",
    image_size: tuple[int, int] | None = None,
) -> DoorEstimate | None:
    """The paper's Ratio_D door placement.

    The wall is the side of ``polygon`` hit by the ray through the box centre. Its two corners,
    taken at world height ``height``, are projected into the photo; ``Ratio_D`` is the box
    centre's ``u`` distance from the first corner over the corners' ``u`` distance, and the door
    centre is that fraction of the way along the wall in the plan. A corner behind the camera is
    replaced by the wall point where the wall leaves the view (a 0.1 m margin before the camera
    plane).

    Args:
        box: ``[u0, v0, u1, v1]`` pixels.
        K: (3, 3) intrinsics.
        translation: (3,) camera centre (world, metres).
        rotation: (4,) camera-to-world quaternion.
        polygon: (N, 2) room polygon, plan metres.
        height: world Y (metres) at which the corners are projected (about the door's centre).
        frame: frame id recorded in the estimate.
        image_size: ``(width, height)`` to flag boxes cut by the image border.

    Returns:
        The :class:`DoorEstimate` (``width`` from the box edges' ratios), or None when the ray
        misses the walls.
    """
    (u0, v0, u1, v1), poly, o, side = _facing_wall(box, K, translation, rotation, polygon)
    if side is None:
        return None
    a, b = poly[side].copy(), poly[(side + 1) % len(poly)].copy()
    # clip the wall to the part in front of the camera
    _, Za = world_to_pixel(plan_to_world(a, height), K, translation, rotation)
    _, Zb = world_to_pixel(plan_to_world(b, height), K, translation, rotation)
    Za, Zb = float(Za), float(Zb)
    if Za <= 0.1 and Zb <= 0.1:
        return None
    if Za <= 0.1:
        a = a + (0.1 - Za) / (Zb - Za) * (b - a)
    elif Zb <= 0.1:
        b = b + (0.1 - Zb) / (Za - Zb) * (a - b)
    (ua, _), _ = world_to_pixel(plan_to_world(a, height), K, translation, rotation)
    (ub, _), _ = world_to_pixel(plan_to_world(b, height), K, translation, rotation)
    if abs(ub - ua) < 1e-6:
        return None

    def along(u: float) -> NDArray[np.float64]:
        ratio = (u - ua) / (ub - ua)
        return a + ratio * (b - a)

    center = along(0.5 * (u0 + u1))
    width = float(np.linalg.norm(along(u1) - along(u0)))
    cut = _box_cut(box, image_size[0]) if image_size else (False, False)
    return DoorEstimate(center, width, side, frame, any(cut))


def snap_to_boundary(polygon: ArrayLike, point: ArrayLike) -> NDArray[np.float64]:
    """(2,) nearest point of the polygon's boundary to ``point`` (plan metres)."""
    from shapely.geometry import Point, Polygon

    ring = Polygon(np.asarray(polygon, dtype=np.float64)).exterior
    q = ring.interpolate(ring.project(Point(*np.asarray(point, dtype=np.float64))))
    return np.array([q.x, q.y])


def merge_doors(
    estimates: list[DoorEstimate], polygon: ArrayLike, *, radius: float = 0.5,
    default_width: float = 0.9, min_width: float = 0.6, max_width: float = 1.4,
) -> list[DoorEstimate]:
    """Merge the estimates of a room's doors into one estimate per door.

    Doors seen whole (box inside the image) on the same side with centres within ``radius``
    metres are one door: the mean centre and the median width. A box cut by the image border
    shows at most one jamb; such views are dropped when their jamb lies on a door seen whole;
    two views of opposite jambs ``min_width``..``max_width`` apart, each pointing at the other,
    make a door between them; a lone jamb gives a door of ``default_width`` next to it
    (width unknown: None). Views cut on both sides are used only for a door nothing else shows.
    Every door is snapped onto the polygon boundary.
    """
    groups: list[list[DoorEstimate]] = []
    for e in [e for e in estimates if not e.truncated]:
        for g in groups:
            if g[0].side == e.side and np.linalg.norm(g[0].center - e.center) < radius:
                g.append(e)
                break
        else:
            groups.append([e])
    out = []
    spans = []
    for g in groups:
        c = np.mean([e.center for e in g], axis=0)
        widths = [e.width for e in g if e.width is not None]
        w = float(np.median(widths)) if widths else None
        spans.append((g[0].side, c, w or default_width))
        out.append(DoorEstimate(snap_to_boundary(polygon, c), w, g[0].side,
                                ",".join(e.frame for e in g)))

    def on_known_door(e: DoorEstimate, point) -> bool:
        return any(side == e.side and np.linalg.norm(point - c) <= w / 2 + 0.15
                   for side, c, w in spans)

    jambs = [e for e in estimates if e.truncated and e.jamb is not None
             and not on_known_door(e, e.jamb)]
    used = [False] * len(jambs)
    for i, a in enumerate(jambs):
        if used[i]:
            continue
        for j in range(i + 1, len(jambs)):
            b = jambs[j]
            if used[j] or b.side != a.side:
                continue
            gap = b.jamb - a.jamb
            dist = float(np.linalg.norm(gap))
            if min_width <= dist <= max_width and gap @ a.toward > 0 and -gap @ b.toward > 0:
                used[i] = used[j] = True
                c = 0.5 * (a.jamb + b.jamb)
                out.append(DoorEstimate(snap_to_boundary(polygon, c), dist, a.side,
                                        f"{a.frame},{b.frame}"))
                spans.append((a.side, c, dist))
                break
    lone: list[list[DoorEstimate]] = []
    for i, a in enumerate(jambs):
        if used[i]:
            continue
        for g in lone:
            if (g[0].side == a.side and np.linalg.norm(g[0].jamb - a.jamb) < 0.15
                    and g[0].toward @ a.toward > 0.5):
                g.append(a)
                break
        else:
            lone.append([a])
    for g in lone:
        jamb = np.mean([e.jamb for e in g], axis=0)
        c = jamb + g[0].toward * default_width / 2
        if on_known_door(g[0], c):
            continue
        out.append(DoorEstimate(snap_to_boundary(polygon, c), None, g[0].side,
                                ",".join(e.frame for e in g), truncated=True))
        spans.append((g[0].side, c, default_width))
    for e in estimates:  # cut on both sides: the door fills the view
        if e.truncated and e.jamb is None and not on_known_door(e, e.center):
            out.append(DoorEstimate(snap_to_boundary(polygon, e.center), None, e.side, e.frame,
                                    truncated=True))
            spans.append((e.side, e.center, default_width))
    return out
