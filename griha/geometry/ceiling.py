"""Floor-plane method: the wall-ceiling boundary rescues wall-floor boundary hidden by furniture.

Benches, cupboards and desks along a wall hide its wall-floor boundary. A layout network then
puts the boundary at the furniture's foot, closer to the camera than the wall, and the room
comes out too small (on the synthetic labs floors, 10 % too small in area on average). The
wall-ceiling boundary is rarely hidden, and a learned one is several times more precise (on the
benchmark's labs photos, 0.8 px mean error against 5.8 px for the wall-floor boundary).

A ray through the wall-ceiling boundary meets the plane 1 m above the camera at plan distance
``d_c``; the wall is then at distance ``(T - h) d_c``, with ``h`` the camera's height above the
floor and ``T`` the room's ceiling height above the floor. A ray through the wall-floor boundary
at the same azimuth (a vertical wall line projects to one plan point, whatever its height) gives
``d_f`` from the floor alone, so each such pair measures ``T = h + d_f / d_c``. Hidden stretches
give too small a ``d_f``, and so too small a ``T``; the room's ``T`` is the mode of its pairs
(:func:`room_ceiling_height`), which the unhidden stretches share. Where the ceiling puts the
wall more than ``tolerance`` farther than the floor does, the floor point is moved out along
its ray to the ceiling's distance (:func:`rescue_hidden_floor`).

Where a photo shows a wall's top edge but not its foot (a wide photo, or one taken close to a
wall), :func:`fill_from_ceiling` takes the wall from the ceiling boundary alone, at the room's
``T`` (``PlanOptions.ceiling_fill``). ``PlanOptions.ceiling_refine`` (on by default for learned
layouts since 2026-12-17) runs passes after the floor calibration in which every column that
shows the ceiling boundary takes its wall from it; it depends on ``T``, which the pairs measure
too low where furniture hides most of a room's wall feet (on the synthetic labs, 0.1-0.3 m
before the calibration, and so walls 5-15 % too close).

Vertical drift of the poses shifts each camera's ``h``; ``T`` measured from the same drifted
heights absorbs it, so a rescued point is scaled by drift like a floor point is (to first order,
when the room's photos drift alike), and the floor calibration (:mod:`griha.geometry.floorcal`)
treats both alike.

Frames follow :mod:`griha.geometry.camera`: pixels ``(u, v)``; world metres, Y up; plan
``(x, y) = (X_world, -Z_world)``.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike, NDArray

from griha.geometry.boundary import CEILING, check_layout
from griha.geometry.camera import (
    pixel_rays_world,
    pixel_to_world,
    plan_to_world,
    world_to_pixel,
    world_to_plan,
)
from griha.geometry.projection import MIN_RAY_DOWN
from griha.geometry.runs import region_top_edge

__all__ = [
    "ceiling_lower_boundary",
    "intersect_unit_ceiling",
    "pair_by_azimuth",
    "room_ceiling_height",
    "storey_ceiling_heights",
    "photo_ceiling_height",
    "rescue_hidden_floor",
    "feet_seen_in_depth",
    "fill_from_ceiling",
]


def ceiling_lower_boundary(
    labels: NDArray[np.integer], *, border: int = 2
) -> NDArray[np.float64]:
    """The ceiling region's lower boundary against walls: one point per image column.

    In each column, the bottom-most ceiling pixel whose lower neighbour carries a wall label;
    the point is the pixel edge between them (``v + 0.5``). Columns within ``border`` pixels of
    the left or right image border are dropped.

    Args:
        labels: (H, W) contract label map.
        border: pixels dropped at the left and right image borders.

    Returns:
        (N, 2) float64 ``(u, v)`` pixel coordinates, sorted by ``u``.

    >>> lab = np.array([[2, 2, 2, 2], [3, 2, 4, 2], [3, 3, 4, 1]], np.uint8)
    >>> ceiling_lower_boundary(lab, border=0).tolist()
    [[0.0, 0.5], [1.0, 1.5], [2.0, 0.5]]
    """
    lab = check_layout(labels)
    uv = region_top_edge(lab[::-1], CEILING, border=border)  # the bottom-most, seen flipped
    uv[:, 1] = lab.shape[0] - 1 - uv[:, 1]
    return uv


def intersect_unit_ceiling(
    uv: ArrayLike, K: ArrayLike, translation: ArrayLike, rotation: ArrayLike,
) -> tuple[NDArray[np.float64], NDArray[np.bool_]]:
    """Plan points where the rays through pixels meet the plane 1 m above the camera.

    Args:
        uv: (N, 2) pixels ``(u, v)``.
        K: (3, 3) intrinsics.
        translation: (3,) camera centre (world, metres).
        rotation: (4,) camera-to-world quaternion ``[qx, qy, qz, qw]``.

    Returns:
        ``(xy, valid)``: (N, 2) plan points in metres (NaN where invalid) and the (N,) mask of
        rays that point up by more than :data:`~griha.geometry.projection.MIN_RAY_DOWN`.

    >>> K = np.array([[100.0, 0, 50], [0, 100, 50], [0, 0, 1]])
    >>> xy, ok = intersect_unit_ceiling([[50.0, 40.0]], K, [0, 1.5, 0], [0, 0, 0, 1])
    >>> np.round(xy, 6).tolist(), ok.tolist()   # 10 px above the horizon at f = 100: 10 m
    ([[0.0, 10.0]], [True])
    """
    uv = np.asarray(uv, dtype=np.float64).reshape(-1, 2)
    t = np.asarray(translation, dtype=np.float64)
    d = pixel_rays_world(uv, K, rotation)
    up = d[:, 1] / np.linalg.norm(d, axis=-1)
    valid = up > MIN_RAY_DOWN
    with np.errstate(divide="ignore", invalid="ignore"):
        s = np.where(valid, 1.0 / d[:, 1], 0.0)
    xy = world_to_plan(t + s[:, None] * d)
    xy[~valid] = np.nan
    return xy, valid


def pair_by_azimuth(
    camera: ArrayLike, floor_xy: ArrayLike, ceiling_xy: ArrayLike, *, max_gap_deg: float = 1.0,
) -> NDArray[np.float64]:
    """For each floor point, the unit-ceiling distance at its azimuth from the camera.

    The ceiling points' distances are interpolated linearly in azimuth; floor points outside
    the ceiling points' azimuth span, or between two ceiling points more than ``max_gap_deg``
    apart, get NaN.

    Args:
        camera: (2,) the camera's plan position, metres.
        floor_xy: (N, 2) plan points of the wall-floor boundary, metres.
        ceiling_xy: (M, 2) plan points of the wall-ceiling boundary on the unit plane
            (:func:`intersect_unit_ceiling`), metres.
        max_gap_deg: the widest azimuth gap interpolated over, degrees.

    Returns:
        (N,) unit-ceiling distances in metres (NaN where unpaired).

    >>> ceiling = [[-0.1, 2], [0.1, 2], [3, 2.9]]   # at azimuths 92.9, 87.1 and 44.0 degrees
    >>> pair_by_azimuth([0, 0], [[0, 3], [3, 3], [9, 0]], ceiling, max_gap_deg=50).round(3)
    array([2.002, 4.124,   nan])
    >>> pair_by_azimuth([0, 0], [[0, 3]], ceiling).tolist()   # a 5.7 degree gap: unpaired
    [nan]
    """
    cam = np.asarray(camera, dtype=np.float64).reshape(2)
    fl = np.asarray(floor_xy, dtype=np.float64).reshape(-1, 2) - cam
    ce = np.asarray(ceiling_xy, dtype=np.float64).reshape(-1, 2) - cam
    out = np.full(len(fl), np.nan)
    if len(ce) < 2 or len(fl) == 0:
        return out
    ref = np.arctan2(ce[:, 1].mean(), ce[:, 0].mean())  # azimuths about the view direction
    ac = np.angle(np.exp(1j * (np.arctan2(ce[:, 1], ce[:, 0]) - ref)))
    af = np.angle(np.exp(1j * (np.arctan2(fl[:, 1], fl[:, 0]) - ref)))
    order = np.argsort(ac)
    ac, dc = ac[order], np.linalg.norm(ce[order], axis=1)
    j = np.clip(np.searchsorted(ac, af), 1, len(ac) - 1)
    ok = (af >= ac[0]) & (af <= ac[-1]) & (ac[j] - ac[j - 1] <= np.radians(max_gap_deg))
    out[ok] = np.interp(af[ok], ac, dc)
    return out


def room_ceiling_height(
    heights: ArrayLike, *, bin_m: float = 0.02, smooth: int = 5, min_pairs: int = 20,
    quantile: float | None = None,
) -> float | None:
    """The room's ceiling height above its floor: the mode of its floor/ceiling pairs.

    The peak of the smoothed histogram, refined to the mean of the estimates within half the
    smoothing window of it; or, with ``quantile``, that quantile of the estimates (hidden
    stretches of wall foot pull estimates down, never up, so an upper quantile offsets them).

    Args:
        heights: (N,) per-pair estimates ``h + d_f / d_c``, metres.
        bin_m: histogram bin, metres.
        smooth: the histogram is smoothed by a box of this many bins.
        min_pairs: fewer finite estimates give None.
        quantile: in (0, 1): this quantile instead of the mode; None: the mode.

    Returns:
        Metres, or None when there are too few pairs.

    >>> room_ceiling_height([2.5] * 30 + [3.0] * 50 + [3.3] * 10)
    3.0
    """
    if quantile is not None and not 0.0 < quantile < 1.0:
        raise ValueError(f"quantile must lie in (0, 1), got {quantile}")
    h = np.asarray(heights, dtype=np.float64).ravel()
    h = h[np.isfinite(h) & (h > 0)]
    if len(h) < min_pairs:
        return None
    if quantile is not None:
        return round(float(np.quantile(h, quantile)), 6)
    lo, hi = np.percentile(h, [1, 99])
    edges = np.arange(lo - smooth * bin_m, hi + (smooth + 1) * bin_m, bin_m)
    hist, edges = np.histogram(h, bins=edges)
    sm = np.convolve(hist, np.ones(smooth) / smooth, mode="same")
    k = int(np.argmax(sm))
    centre = 0.5 * (edges[k] + edges[k + 1])
    near = np.abs(h - centre) <= 0.5 * smooth * bin_m  # the mode's window, refined by its mean
    return round(float(h[near].mean()), 6)


def storey_ceiling_heights(
    heights: dict[str, float | None], drop: float, *, min_rooms: int = 3,
) -> dict[str, float | None]:
    """Rooms that measure their ceiling far below the storey's take the storey's height.

    Furniture that hides most of a room's wall feet makes its floor/ceiling pairs measure the
    ceiling too low (:func:`room_ceiling_height`), never too high, and the rooms of one storey
    mostly share one ceiling height. A room measured more than ``drop`` below the median of the
    measured rooms is given that median; rooms measured higher keep theirs (a higher ceiling is
    as likely real as an error). Fewer than ``min_rooms`` measured rooms: unchanged.

    Args:
        heights: room -> ceiling height above its floor (metres; None: not measured).
        drop: metres below the storey's median beyond which a room takes the median.
        min_rooms: measured rooms needed for a storey median.

    Returns:
        room -> ceiling height (metres; None stays None).

    >>> storey_ceiling_heights({"a": 3.0, "b": 3.02, "c": 2.7, "d": 3.3, "e": None}, 0.1)
    {'a': 3.0, 'b': 3.02, 'c': 3.01, 'd': 3.3, 'e': None}
    """
    measured = [h for h in heights.values() if h is not None]
    if len(measured) < min_rooms:
        return dict(heights)
    median = float(np.median(measured))
    return {room: (median if h is not None and median - h > drop else h)
            for room, h in heights.items()}


def _band_range(
    depth: NDArray[np.floating], u: NDArray[np.float64], edge: NDArray[np.float64], sign: int,
    band: tuple[int, int], K: ArrayLike, translation: ArrayLike, rotation: ArrayLike,
    image_size: tuple[int, int],
) -> NDArray[np.float64]:
    """Median plan distance from the camera of the depth pixels in a short band of a column.

    ``edge`` is a row position between pixel rows (a region boundary, ``v +- 0.5``); the band
    is the pixel rows ``band[0]`` to ``band[1]`` beyond the first pixel above it (``sign``
    -1) or below it (+1), in the image column nearest ``u``. Pixels are taken by their
    centres, so a position that is an edge or a column up to rounding error always gives the
    same pixels. An image of ``image_size = (width, height)``; the depth map may be smaller,
    its pixels are mapped by the ratio of sizes. NaN where the band leaves the image or has
    no depth.
    """
    H, W = depth.shape
    sx, sy = W / image_size[0], H / image_size[1]
    first = np.rint(edge + 0.5 * sign)                     # the first pixel row beyond the edge
    offs = np.arange(band[0], band[1] + 1, dtype=np.float64) * sign
    vv = first[:, None] + offs[None, :]                    # (N, B) image rows (pixel centres)
    uu = np.broadcast_to(np.rint(u)[:, None], vv.shape)
    inside = (vv >= 0) & (vv <= image_size[1] - 1) & (uu >= 0) & (uu <= image_size[0] - 1)
    di = np.clip(np.floor((vv + 0.5) * sy).astype(np.int64), 0, H - 1)
    dj = np.clip(np.floor((uu + 0.5) * sx).astype(np.int64), 0, W - 1)
    Z = np.where(inside, depth[di, dj].astype(np.float64), np.nan)
    Z[~(Z > 0)] = np.nan
    world = pixel_to_world(np.stack([uu, vv], axis=-1), np.nan_to_num(Z, nan=1.0), K,
                           translation, rotation)
    cam = world_to_plan(np.asarray(translation, dtype=np.float64))
    r = np.linalg.norm(world_to_plan(world) - cam, axis=-1)
    r[~np.isfinite(Z)] = np.nan
    out = np.full(len(r), np.nan)
    some = np.isfinite(r).any(axis=1)  # an all-NaN band stays NaN (nanmedian would warn)
    out[some] = np.nanmedian(r[some], axis=1)
    return out


def feet_seen_in_depth(
    floor_xy: ArrayLike, floor_y: float, ceiling_uv: ArrayLike, depth: NDArray[np.floating],
    K: ArrayLike, translation: ArrayLike, rotation: ArrayLike, image_size: tuple[int, int], *,
    tolerance: float = 0.1, band: tuple[int, int] = (2, 6), max_gap_px: float = 2.0,
) -> NDArray[np.bool_]:
    """Which wall-floor boundary points the depth map shows on the wall, not on furniture.

    Where furniture hides a wall's foot, a layout network puts the boundary at the
    furniture's foot: the pixels just above that boundary show the furniture, nearer than the
    wall, while the pixels just below the wall-ceiling boundary of the same image column show
    the wall. An image column of an upright photo is a vertical plane, so on a bare wall both
    lie at the same plan distance from the camera. A point is hidden where the median plan
    distance of the depth pixels ``band`` rows above its pixel is below ``1 - tolerance``
    times that of the pixels ``band`` rows below the wall-ceiling boundary in its column. Only
    the ratio of two depths of one photo enters: a depth map with the wrong scale (a
    network's) judges as a true one does.

    Args:
        floor_xy: (N, 2) plan points of the wall-floor boundary on the floor plane, metres.
        floor_y: world Y of the floor plane they lie on, metres.
        ceiling_uv: (M, 2) the photo's wall-ceiling boundary pixels, one per column
            (:func:`ceiling_lower_boundary`), sorted by ``u``.
        depth: (h, w) Z depth in metres (0 or NaN: unknown); any size, mapped to the image.
        K: (3, 3) intrinsics of the image.
        translation: (3,) camera centre (world, metres).
        rotation: (4,) camera-to-world quaternion ``[qx, qy, qz, qw]``.
        image_size: the image's ``(width, height)`` in pixels.
        tolerance: relative range by which the foot's band must be nearer to count as hidden.
        band: rows ``(first, last)`` from each boundary into the wall that are sampled.
        max_gap_px: a floor point farther than this from every ceiling column is not judged.

    Returns:
        (N,) True where the foot is seen (or cannot be judged: no ceiling boundary in its
        column, no depth), False where the depth map shows it hidden.

    >>> K = np.array([[100.0, 0, 50], [0, 100, 50], [0, 0, 1]])
    >>> depth = np.full((100, 100), 4.0); depth[60:, :50] = 3.0   # a box before the left half
    >>> ceiling = np.stack([np.arange(100.0), np.full(100, 20.0)], -1)
    >>> feet = [[-0.5, 4.0], [0.5, 4.0]]    # plan points 4 m ahead, left and right of centre
    >>> feet_seen_in_depth(feet, 0.0, ceiling, depth, K, [0, 1, 0], [0, 0, 0, 1],
    ...                    (100, 100)).tolist()
    [False, True]
    """
    fl = np.asarray(floor_xy, dtype=np.float64).reshape(-1, 2)
    ref = np.asarray(ceiling_uv, dtype=np.float64).reshape(-1, 2)
    seen = np.ones(len(fl), dtype=bool)
    if len(fl) == 0 or len(ref) < 2:
        return seen
    uv, Z = world_to_pixel(plan_to_world(fl, floor_y), K, translation, rotation)
    u = uv[:, 0]
    j = np.clip(np.searchsorted(ref[:, 0], u), 1, len(ref) - 1)
    near = np.minimum(np.abs(ref[j, 0] - u), np.abs(ref[j - 1, 0] - u)) <= max_gap_px
    ok = (Z > 0) & near & (u >= ref[0, 0] - 0.5) & (u <= ref[-1, 0] + 0.5)
    if not ok.any():
        return seen
    v_ref = np.interp(u[ok], ref[:, 0], ref[:, 1])
    r_foot = _band_range(depth, u[ok], uv[ok, 1], -1, band, K, translation, rotation,
                         image_size)
    r_wall = _band_range(depth, u[ok], v_ref, +1, band, K, translation, rotation, image_size)
    with np.errstate(invalid="ignore"):
        seen[ok] = ~(r_foot < (1.0 - tolerance) * r_wall)  # NaN: not judged, seen
    return seen


def rescue_hidden_floor(
    camera: ArrayLike, floor_xy: ArrayLike, unit_ceiling_dist: ArrayLike, camera_height: float,
    ceiling_height: float, *, tolerance: float = 0.05, pull_in: float | None = None,
) -> tuple[NDArray[np.float64], NDArray[np.bool_]]:
    """Move floor points the ceiling shows to be hidden out to the wall.

    A floor point at distance ``d_f`` whose ceiling pair puts the wall at
    ``d = (ceiling_height - camera_height) d_c > (1 + tolerance) d_f`` is moved along its ray
    to ``d``; other points are kept.

    Args:
        camera: (2,) the camera's plan position, metres.
        floor_xy: (N, 2) plan points of the wall-floor boundary, metres.
        unit_ceiling_dist: (N,) :func:`pair_by_azimuth` distances (NaN: unpaired, kept).
        camera_height: the camera's height above the floor, metres.
        ceiling_height: the room's ceiling height above the floor, metres.
        tolerance: relative distance by which the ceiling must put the wall farther.
        pull_in: also move points that lie beyond the wall the ceiling shows by more than this
            relative distance back onto it (a wall's foot cannot be behind the wall); None:
            never.

    Returns:
        ``(xy, rescued)``: (N, 2) plan points and the (N,) mask of moved points.

    >>> xy, moved = rescue_hidden_floor([0, 0], [[0, 3], [0, 4]], [2.5, 2.05], 1.5, 3.1)
    >>> xy.round(3).tolist(), moved.tolist()   # 1.6 m of ceiling above: walls at 4 and 3.28 m
    ([[0.0, 4.0], [0.0, 4.0]], [True, False])
    """
    cam = np.asarray(camera, dtype=np.float64).reshape(2)
    xy = np.asarray(floor_xy, dtype=np.float64).reshape(-1, 2).copy()
    dc = np.asarray(unit_ceiling_dist, dtype=np.float64).reshape(-1)
    if len(dc) != len(xy):
        raise ValueError(f"{len(xy)} floor points but {len(dc)} ceiling distances")
    above = ceiling_height - camera_height
    df = np.linalg.norm(xy - cam, axis=1)
    with np.errstate(invalid="ignore"):
        wall = above * dc
        paired = np.isfinite(wall) & (above > 0)
        rescued = paired & (df > 0) & (wall > (1 + tolerance) * df)
        if pull_in is not None:
            rescued |= paired & (wall > 0) & (df > (1 + pull_in) * wall)
    xy[rescued] = cam + (xy[rescued] - cam) * (wall[rescued] / df[rescued])[:, None]
    return xy, rescued


def fill_from_ceiling(
    camera: ArrayLike, floor_xy: ArrayLike, ceiling_xy: ArrayLike, above: float, *,
    max_gap_deg: float = 1.0,
) -> tuple[NDArray[np.float64], NDArray[np.bool_]]:
    """Wall points from the wall-ceiling boundary where a photo shows no wall-floor boundary.

    A photo cropped wide, or taken close to a wall, may show a wall's top edge but not its
    foot. At azimuths (from the camera) farther than ``max_gap_deg`` from every floor point, a
    unit-ceiling point at distance ``d_c`` puts the wall at ``above * d_c``. The result keeps
    the floor points and adds those, all ordered from the left of the photo to its right
    (decreasing plan azimuth, as the image columns of an upright photo run).

    Args:
        camera: (2,) the camera's plan position, metres.
        floor_xy: (N, 2) plan points of the wall-floor boundary, metres, left to right.
        ceiling_xy: (M, 2) plan points of the wall-ceiling boundary on the plane 1 m above
            the camera (:func:`intersect_unit_ceiling`), metres.
        above: the ceiling's height above the camera, metres (the room's ceiling height less
            the camera's height above the floor).
        max_gap_deg: a ceiling point within this azimuth of a floor point is not used.

    Returns:
        ``(xy, from_ceiling)``: (N + K, 2) plan points and the (N + K,) mask of the K added.

    >>> floor = [[0.5, 3], [1, 3]]          # the right half of a wall 3 m ahead
    >>> xy, new = fill_from_ceiling([0, 0], floor, [[-1, 2], [0.7, 2.1]], 1.5)
    >>> xy.round(3).tolist(), new.tolist()  # the left one is added; the right one is covered
    ([[-1.5, 3.0], [0.5, 3.0], [1.0, 3.0]], [True, False, False])
    """
    cam = np.asarray(camera, dtype=np.float64).reshape(2)
    fl = np.asarray(floor_xy, dtype=np.float64).reshape(-1, 2)
    ce = np.asarray(ceiling_xy, dtype=np.float64).reshape(-1, 2) - cam
    ce = ce[np.isfinite(ce).all(axis=1)]
    if len(ce) == 0 or not above > 0:
        return fl.copy(), np.zeros(len(fl), dtype=bool)
    both = np.concatenate([fl - cam, ce])
    unit = both / np.maximum(np.linalg.norm(both, axis=1, keepdims=True), 1e-12)
    ref = np.arctan2(unit[:, 1].sum(), unit[:, 0].sum())  # azimuths about the view direction
    az = np.angle(np.exp(1j * (np.arctan2(both[:, 1], both[:, 0]) - ref)))
    af, ac = az[:len(fl)], az[len(fl):]
    if len(fl):
        gap = np.abs(ac[:, None] - af[None, :]).min(axis=1)
        keep = gap > np.radians(max_gap_deg)
    else:
        keep = np.ones(len(ce), dtype=bool)
    if not keep.any():
        return fl.copy(), np.zeros(len(fl), dtype=bool)
    xy = np.concatenate([fl, cam + above * ce[keep]])
    new = np.concatenate([np.zeros(len(fl), dtype=bool), np.ones(int(keep.sum()), dtype=bool)])
    order = np.argsort(-np.concatenate([af, ac[keep]]), kind="stable")
    return xy[order], new[order]


def photo_ceiling_height(
    camera: ArrayLike, floor_xy: ArrayLike, unit: ArrayLike, height: float, *,
    window: float = 0.05, min_pairs: int = 20,
) -> tuple[float, float, float] | None:
    """One photo's ceiling height above the floor and its sensitivity to the photo's tilt.

    Each floor point paired with a wall-ceiling point at the same azimuth measures
    ``T = h + d_f / d_c`` (module docstring); the photo's ``T`` is the mode of its pairs
    (:func:`room_ceiling_height`). Pitching a ray down by ``e`` radians in its vertical plane
    moves its floor point in by ``(D**2 + h**2) / h * e`` and its unit-ceiling distance out
    by ``(1 + d_c**2) * e``, so

        dT/de = -(T - h) / D * ((D**2 + h**2) / h + (D**2 + (T - h)**2) / (T - h))

    at plan distance ``D``. A tilt ``(t_1, t_2)`` about the plan's axes pitches the ray in
    direction ``v`` by ``e = (-v_y t_1 + v_x t_2) / |v|``; the derivatives are the mean over
    the pairs within ``window`` of the mode.

    Args:
        camera: (2,) the camera's plan position, metres.
        floor_xy: (N, 2) the photo's floor boundary points, plan metres.
        unit: (N,) each point's paired unit-ceiling distance (NaN: unpaired), metres.
        height: the camera's height above the floor used for ``floor_xy``, metres.
        window: metres; pairs this close to the mode give the derivatives.
        min_pairs: fewer pairs give None.

    Returns:
        ``(T, dT/dt_1, dT/dt_2)`` (metres, metres per radian), or None.

    >>> t, j1, j2 = photo_ceiling_height([0, 0], [[0, 4.0]] * 30, [2.0] * 30, 1.5)
    >>> round(t, 3), round(j1, 2), abs(j2)  # -(2 / 4) * (18.25 / 1.5 + 20 / 2) * -1
    (3.5, 11.08, 0.0)
    """
    cam = np.asarray(camera, dtype=np.float64).reshape(2)
    v = np.asarray(floor_xy, dtype=np.float64).reshape(-1, 2) - cam
    u = np.asarray(unit, dtype=np.float64).ravel()
    d = np.linalg.norm(v, axis=1)
    with np.errstate(invalid="ignore", divide="ignore"):
        t_col = height + d / u
    t = room_ceiling_height(t_col, min_pairs=min_pairs)
    if t is None or t <= height:
        return None
    near = np.isfinite(t_col) & (np.abs(t_col - t) <= window) & (d > 1e-6)
    if not near.any():
        return None
    dn, vn, c = d[near], v[near], t - height
    de = -c / dn * ((dn**2 + height**2) / height + (dn**2 + c**2) / c)
    return float(t), float(np.mean(de * -vn[:, 1] / dn)), float(np.mean(de * vn[:, 0] / dn))
