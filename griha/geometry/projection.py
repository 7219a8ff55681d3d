"""Boundary pixels to plan points: floor-plane ray intersection and depth back-projection.

Frames follow :mod:`griha.geometry.camera`: pixels ``(u, v)``; world metres, Y up; plan
``(x, y) = (X_world, -Z_world)``. Poses are camera-to-world (translation (3,), quaternion
``[qx, qy, qz, qw]``).
"""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike, NDArray

from griha.geometry.camera import (
    camera_to_world,
    opencv_to_arcore,
    pixel_rays_world,
    pixel_to_opencv,
    world_to_plan,
)

__all__ = [
    "MIN_RAY_DOWN",
    "intersect_floor",
    "backproject_pixels_world",
    "backproject_to_plan",
    "backproject_floor_edges",
    "estimate_floor_y",
    "camera_height_from_depth",
    "horizontal_ray",
    "vertical_edge_direction",
]

#: Smallest downward component of a unit ray that is intersected with the floor; rays closer
#: to the horizon than this (about 1.1 degrees) give points too far away to be trusted.
MIN_RAY_DOWN = 0.02


def intersect_floor(
    uv: ArrayLike,
    K: ArrayLike,
    translation: ArrayLike,
    rotation: ArrayLike,
    floor_y: float,
    *,
    max_range: float = 30.0,
) -> tuple[NDArray[np.float64], NDArray[np.bool_]]:
    """Intersect the rays through pixels with the horizontal floor plane ``Y = floor_y``.

    Metric scale comes from the camera height above the floor only; no depth is used.

    Args:
        uv: (N, 2) pixels ``(u, v)``.
        K: (3, 3) intrinsics.
        translation: (3,) camera centre in the world frame, metres.
        rotation: (4,) camera-to-world quaternion ``[qx, qy, qz, qw]``.
        floor_y: world Y of the floor, metres.
        max_range: horizontal distances beyond this many metres are marked invalid.

    Returns:
        ``(xy, valid)``: (N, 2) plan points in metres (NaN where invalid) and an (N,) mask of
        rays that point down, hit the floor in front of the camera and within ``max_range``.

    >>> K = np.array([[100.0, 0, 50], [0, 100, 50], [0, 0, 1]])
    >>> q = [np.sin(-np.pi / 8), 0, 0, np.cos(-np.pi / 8)]   # pitched 45 degrees down
    >>> xy, ok = intersect_floor([[50.0, 50.0]], K, [0, 1.5, 0], q, 0.0)
    >>> np.round(xy, 6).tolist(), ok.tolist()
    ([[0.0, 1.5]], [True])
    """
    uv = np.asarray(uv, dtype=np.float64).reshape(-1, 2)
    t = np.asarray(translation, dtype=np.float64)
    d = pixel_rays_world(uv, K, rotation)  # (N, 3), Z depth 1
    norm = np.linalg.norm(d, axis=-1)
    down = -d[:, 1] / norm
    height = t[1] - floor_y
    with np.errstate(divide="ignore", invalid="ignore"):
        s = (floor_y - t[1]) / d[:, 1]
    valid = (down > MIN_RAY_DOWN) & (s > 0) & np.isfinite(s) & (height > 0)
    p = t + np.where(valid, s, 0.0)[:, None] * d
    xy = world_to_plan(p)
    horiz = np.linalg.norm(xy - world_to_plan(t), axis=-1)
    valid &= horiz < max_range
    xy[~valid] = np.nan
    return xy, valid


def backproject_pixels_world(
    uv: ArrayLike, depth: NDArray[np.floating], K: ArrayLike, translation: ArrayLike,
    rotation: ArrayLike,
) -> tuple[NDArray[np.float64], NDArray[np.bool_]]:
    """World points of integer pixels from a Z-depth map (``X = (u - cx) Z / fx``, ...).

    Args:
        uv: (N, 2) integer pixel coordinates ``(u, v)`` inside the image.
        depth: (H, W) Z depth in metres, 0 (or non-finite) where unknown.
        K: (3, 3) intrinsics.
        translation: (3,) camera centre (world, metres).
        rotation: (4,) camera-to-world quaternion.

    Returns:
        ``(points, valid)``: (N, 3) world points in metres (NaN where the depth is unknown) and
        the (N,) mask of pixels with a depth.
    """
    uv = np.asarray(uv).reshape(-1, 2)
    depth = np.asarray(depth)
    ui = np.clip(np.rint(uv[:, 0]).astype(np.int64), 0, depth.shape[1] - 1)
    vi = np.clip(np.rint(uv[:, 1]).astype(np.int64), 0, depth.shape[0] - 1)
    Z = depth[vi, ui].astype(np.float64)
    valid = np.isfinite(Z) & (Z > 0)
    cam = opencv_to_arcore(pixel_to_opencv(np.stack([ui, vi], -1).astype(np.float64), Z, K))
    world = camera_to_world(cam, translation, rotation)
    world[~valid] = np.nan
    return world, valid


def backproject_to_plan(
    uv: ArrayLike, depth: NDArray[np.floating], K: ArrayLike, translation: ArrayLike,
    rotation: ArrayLike,
) -> tuple[NDArray[np.float64], NDArray[np.bool_]]:
    """Plan points of pixels back-projected with their depth and projected onto the floor.

    The projection onto the (horizontal) floor plane drops the world Y coordinate.

    Returns:
        ``(xy, valid)``: (N, 2) plan points in metres (NaN where invalid) and the (N,) mask.
    """
    world, valid = backproject_pixels_world(uv, depth, K, translation, rotation)
    return world_to_plan(world), valid


def camera_height_from_depth(
    uv: ArrayLike, depth: NDArray[np.floating], K: ArrayLike, rotation: ArrayLike,
    *, min_points: int = 50, window: float = 0.02, estimator: str = "top",
) -> float | None:
    """Height of a camera above the floor from the depth of pixels labelled floor.

    Each pixel gives the camera's height above the surface it sees, ``-Z d_y`` (``d`` the
    pixel's world ray scaled to Z depth 1). Layout maps show the empty room, so furniture
    standing on the floor gives heights that are too small, never too large: the floor is the
    top of the distribution. ``estimator="top"``: the median of the heights within
    ``window`` metres of their 95th percentile. ``"mode"``: the peak of their histogram
    (5 mm bins smoothed over 2 cm) between 0.25 m below the 95th percentile and the 99.5th,
    then the median within ``window`` of it. The top of the distribution is the floor only
    for exact depth: ranging noise widens the visible floor's peak, and its 95th percentile
    lies about 1.6 noise standard deviations above the floor (depth files with 2 % per metre
    of per-pixel noise: cameras 10.5 cm too high on average over 412 selection-set photos
    with true layouts, 12.4 cm rms; the mode -1.4 cm, 6.0 cm rms; exact depth -0.4 / 3.9 cm
    and -0.4 / 4.4 cm). The window keeps furniture tops (0.3 m or more below the floor's
    height) out of the peak search.

    Args:
        uv: (N, 2) integer pixels labelled floor.
        depth: (H, W) Z depth in metres, 0 where unknown.
        K: (3, 3) intrinsics.
        rotation: (4,) camera-to-world quaternion (gravity-aligned world, Y up).
        min_points: fewer valid pixels give None.
        window: metres.
        estimator: ``"top"`` (a depth network's maps) or ``"mode"`` (a depth sensor's).

    Returns:
        The camera height above the floor in metres, or None without enough floor pixels.
    """
    if estimator not in ("top", "mode"):
        raise ValueError(f"estimator: expected 'top' or 'mode', got {estimator!r}")
    uv = np.asarray(uv).reshape(-1, 2)
    d = np.asarray(depth)
    Z = d[uv[:, 1].astype(np.int64), uv[:, 0].astype(np.int64)].astype(np.float64)
    ok = np.isfinite(Z) & (Z > 0)
    if ok.sum() < min_points:
        return None
    rays = pixel_rays_world(uv[ok].astype(np.float64), K, rotation)
    h = -Z[ok] * rays[:, 1]
    h = h[h > 0.05]
    if len(h) < min_points:
        return None
    top = float(np.percentile(h, 95))
    if estimator == "mode":
        from scipy.ndimage import gaussian_filter1d

        hi, step = float(np.percentile(h, 99.5)), 0.005
        edges = np.arange(top - 0.25, max(hi, top) + 2 * step, step)
        counts = gaussian_filter1d(np.histogram(h, edges)[0].astype(np.float64), 0.02 / step)
        top = float(0.5 * (edges[:-1] + edges[1:])[int(np.argmax(counts))])
    near = h[np.abs(h - top) <= window]
    return float(np.median(near)) if len(near) else top


def backproject_floor_edges(
    floor_uv: ArrayLike, edge_uv: ArrayLike, depth: NDArray[np.floating], K: ArrayLike,
    translation: ArrayLike, rotation: ArrayLike, *, camera_height: float | None = None,
    height_tolerance: float = 0.07,
) -> tuple[NDArray[np.float64], NDArray[np.bool_]]:
    """Plan points of wall-floor boundary edges from the depth of their floor pixels.

    The floor pixel's Z depth is carried half a pixel to the boundary edge along the floor
    plane through the floor pixel's 3-D point (on a horizontal floor the height ``-Z d_y``
    below the camera is the same at both), then the edge is back-projected with
    ``X = (u - cx) Z / fx, ...`` and projected onto the floor plane (world Y dropped). This
    removes the half-pixel bias of back-projecting the floor pixel itself, and the wall's own
    relief (posters, boards) never enters.

    Args:
        floor_uv: (N, 2) integer floor pixels.
        edge_uv: (N, 2) boundary edge points next to them (pixels).
        depth: (H, W) Z depth in metres, 0 where unknown.
        K: (3, 3) intrinsics.
        translation: (3,) camera centre (world, metres).
        rotation: (4,) camera-to-world quaternion.
        camera_height: metres above the floor (e.g. from the depth of the photo's floor
            pixels, :func:`camera_height_from_depth`); given, a floor pixel whose depth puts
            it more than ``height_tolerance * camera_height`` above the floor is invalid: the
            layout shows the empty room, so behind furniture its floor pixel sees the
            furniture's front, which would put the wall's foot there. None: no check (the
            paper).
        height_tolerance: relative to ``camera_height`` (the test is scale-free: a depth map
            off in scale moves the camera height and the pixel's height together).

    Returns:
        ``(xy, valid)``: (N, 2) plan points in metres (NaN where invalid) and the (N,) mask.

    >>> K = np.array([[100.0, 0, 50], [0, 100, 50], [0, 0, 1]])
    >>> q = (0.0, 0.0, 0.0, 1.0)            # looking along -Z (ARCore), level
    >>> fl, ed = np.array([[50, 80], [50, 80]]), np.array([[50.0, 79.5], [50.0, 79.5]])
    >>> depth = np.zeros((100, 100)); depth[80, 50] = 1.5 / 0.3   # the floor, 1.5 m below
    >>> backproject_floor_edges(fl[:1], ed[:1], depth, K, (0, 1.5, 0), q,
    ...                         camera_height=1.5)[1].tolist()
    [True]
    >>> depth[80, 50] = 3.0                  # a cabinet's front 0.6 m above the floor
    >>> backproject_floor_edges(fl[:1], ed[:1], depth, K, (0, 1.5, 0), q,
    ...                         camera_height=1.5)[1].tolist()
    [False]
    """
    f = np.asarray(floor_uv).reshape(-1, 2)
    e = np.asarray(edge_uv, dtype=np.float64).reshape(-1, 2)
    d = np.asarray(depth)
    Zf = d[f[:, 1].astype(np.int64), f[:, 0].astype(np.int64)].astype(np.float64)
    dy_f = pixel_rays_world(f.astype(np.float64), K, rotation)[:, 1]
    dy_e = pixel_rays_world(e, K, rotation)[:, 1]
    with np.errstate(divide="ignore", invalid="ignore"):
        Ze = Zf * dy_f / dy_e
    valid = np.isfinite(Ze) & (Zf > 0) & (Ze > 0) & (dy_e < 0)
    if camera_height is not None:
        valid &= -Zf * dy_f >= (1.0 - height_tolerance) * camera_height
    cam = opencv_to_arcore(pixel_to_opencv(e, np.where(valid, Ze, 1.0), K))
    xy = world_to_plan(camera_to_world(cam, translation, rotation))
    xy[~valid] = np.nan
    return xy, valid


def estimate_floor_y(samples: list[float | None]) -> float:
    """Robust world Y of the floor: the median of per-photo floor heights (metres).

    Args:
        samples: per photo, the floor's world Y (camera Y minus its height above the floor),
            or None for a photo without enough floor pixels.

    Raises:
        ValueError: when no photo gives a value.
    """
    vals = [float(v) for v in samples if v is not None and np.isfinite(v)]
    if not vals:
        raise ValueError(
            "cannot estimate the floor height: no photo has enough floor pixels with depth"
        )
    return float(np.median(vals))


def _plan_components(uv: NDArray[np.float64], K: ArrayLike, rotation: ArrayLike) -> NDArray:
    """(N, 2) plan components ``(X, -Z)`` of the world rays through pixels ``uv`` (N, 2)."""
    d = pixel_rays_world(uv, K, rotation)
    return np.stack([d[:, 0], -d[:, 2]], 1)


def horizontal_ray(
    u: float, v: float, K: ArrayLike, translation: ArrayLike, rotation: ArrayLike
) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    """The plan-view ray of a pixel: origin (2,) at the camera and unit direction (2,).

    Raises:
        ValueError: when the pixel looks straight up or down (no horizontal direction).
    """
    h = _plan_components(np.array([[u, v]], dtype=np.float64), K, rotation)[0]
    n = np.linalg.norm(h)
    if n < 1e-9:
        raise ValueError("pixel ray is vertical: it has no direction in the plan")
    t = np.asarray(translation, dtype=np.float64)
    return np.array([t[0], -t[2]]), h / n


def vertical_edge_direction(
    uv: ArrayLike, K: ArrayLike, rotation: ArrayLike
) -> NDArray[np.float64] | None:
    """The plan direction from the camera to a vertical 3-D line seen at pixels ``uv``.

    Every point of a vertical line has the same azimuth from the camera, whatever its height,
    so each pixel's ray gives it; the median over the pixels (relative to their mean
    direction) is robust to a few stray ones.

    Args:
        uv: (N, 2) pixels on the line's image.
        K: (3, 3) intrinsics.
        rotation: (4,) camera-to-world quaternion.

    Returns:
        (2,) unit plan direction, or None without pixels.

    >>> K = np.array([[100.0, 0, 50], [0, 100, 50], [0, 0, 1]])
    >>> d = vertical_edge_direction([[50, 10], [50, 90]], K, [0, 0, 0, 1])  # looking along -Z
    >>> np.round(d, 6).tolist()  # plan y = -Z: straight ahead is +y
    [0.0, 1.0]
    """
    uv = np.asarray(uv, dtype=np.float64).reshape(-1, 2)
    if len(uv) == 0:
        return None
    h = _plan_components(uv, K, rotation)
    mean = h.mean(0)
    base = float(np.arctan2(mean[1], mean[0]))
    ang = np.angle(np.exp(1j * (np.arctan2(h[:, 1], h[:, 0]) - base)))
    a = base + float(np.median(ang))
    return np.array([np.cos(a), np.sin(a)])
