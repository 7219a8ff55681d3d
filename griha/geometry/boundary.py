"""Wall-floor boundary pixels from contract layout label maps.

Label maps are (H, W) uint8: ``0`` unknown, ``1`` floor, ``2`` ceiling, ``3..`` one label per
wall plane. Pixel coordinates are ``(u, v)``: ``u`` right, ``v`` down, pixel centres at integers.
"""

from __future__ import annotations

from typing import Literal

import numpy as np
from numpy.typing import NDArray

__all__ = [
    "FLOOR",
    "CEILING",
    "FIRST_WALL",
    "wall_labels",
    "floor_boundary_edges",
    "floor_boundary_pixels",
    "wall_side_boundary_pixels",
    "wall_wall_edges",
    "check_layout",
    "close_unknown_gaps",
]

FLOOR = 1
CEILING = 2
FIRST_WALL = 3

Adjacency = Literal["vertical", "4"]


def check_layout(labels: NDArray[np.integer], name: str = "layout") -> NDArray[np.uint8]:
    """Return ``labels`` as (H, W) uint8, or raise a ValueError naming ``name``."""
    arr = np.asarray(labels)
    if arr.ndim != 2:
        raise ValueError(f"{name}: expected an (H, W) label map, got shape {arr.shape}")
    if arr.dtype != np.uint8:
        if arr.size and (arr.min() < 0 or arr.max() > 255):
            raise ValueError(f"{name}: layout labels must lie in 0..255")
        arr = arr.astype(np.uint8)
    return arr


def _close_gaps_along_rows(lab: NDArray[np.uint8], max_gap: int) -> NDArray[np.uint8]:
    """:func:`close_unknown_gaps` down each column of ``lab`` (a new array)."""
    H = lab.shape[0]
    rows = np.arange(H)[:, None]
    known = lab != 0
    # per pixel, the nearest labelled row above (-1: none) and below (H: none)
    above = np.maximum.accumulate(np.where(known, rows, -1), axis=0)
    below = np.minimum.accumulate(np.where(known, rows, H)[::-1], axis=0)[::-1]
    gap = below - above - 1
    fill = ~known & (above >= 0) & (below < H) & (gap <= max_gap)
    cols = np.broadcast_to(np.arange(lab.shape[1]), lab.shape)
    upper = rows - above <= gap // 2  # the upper half takes the label above, the rest below
    src = np.where(upper, above, below)
    out = lab.copy()
    out[fill] = lab[src[fill], cols[fill]]
    return out


def close_unknown_gaps(labels: NDArray[np.integer], max_gap: int) -> NDArray[np.uint8]:
    """Close thin bands of unknown (``0``) pixels between labelled regions of a layout map.

    Annotation and rendering tools may leave an unlabelled line of a pixel or two where two
    regions meet; the boundaries of this package need the regions to touch (a floor pixel
    directly below a wall pixel). Each run of unknown pixels down a column with labels on
    both ends and at most ``max_gap`` pixels long is split at its middle (upper half: the
    label above; lower half: the label below), then the same along each row; wider unknown
    areas (clutter, image borders) stay unknown, and a map without unknown pixels is
    returned unchanged.

    Args:
        labels: (H, W) contract label map.
        max_gap: pixels, the longest run closed.

    Returns:
        (H, W) uint8, a new array.

    >>> close_unknown_gaps(np.array([[3], [0], [0], [1]], np.uint8), 2).ravel().tolist()
    [3, 3, 1, 1]
    >>> close_unknown_gaps(np.array([[3], [0], [0], [0], [1]], np.uint8), 2).ravel().tolist()
    [3, 0, 0, 0, 1]
    """
    lab = check_layout(labels)
    if max_gap < 1 or lab.size == 0 or lab.all():
        return lab.copy()
    out = _close_gaps_along_rows(lab, max_gap)
    return np.ascontiguousarray(_close_gaps_along_rows(out.T, max_gap).T)


def wall_labels(labels: NDArray[np.integer]) -> list[int]:
    """Sorted wall labels (``>= 3``) present in an (H, W) label map.

    >>> wall_labels(np.array([[3, 4], [1, 1]], np.uint8))
    [3, 4]
    """
    present = np.unique(np.asarray(labels))
    return [int(x) for x in present if x >= FIRST_WALL]


def _pairs(labels: NDArray[np.uint8], adjacency: Adjacency):
    """Yield (floor mask, wall-label array, offset (du, dv) from floor pixel to wall pixel)."""
    lab = labels
    # wall directly above a floor pixel: floor at (v, u), wall at (v - 1, u)
    floor = lab[1:, :] == FLOOR
    yield floor, lab[:-1, :], (0.0, -1.0), (slice(1, None), slice(None))
    if adjacency == "4":
        yield lab[:-1, :] == FLOOR, lab[1:, :], (0.0, 1.0), (slice(None, -1), slice(None))
        yield lab[:, 1:] == FLOOR, lab[:, :-1], (-1.0, 0.0), (slice(None), slice(1, None))
        yield lab[:, :-1] == FLOOR, lab[:, 1:], (1.0, 0.0), (slice(None), slice(None, -1))


def floor_boundary_edges(
    labels: NDArray[np.integer], adjacency: Adjacency = "vertical"
) -> dict[int, tuple[NDArray[np.int64], NDArray[np.float64]]]:
    """Wall-floor boundary of each wall label: floor pixels and the pixel edges they share.

    A boundary pixel is a floor pixel with a neighbour carrying a wall label; its edge point is
    the midpoint between the floor pixel's centre and its wall neighbour's centre (the pixel
    edge where the label changes).

    Args:
        labels: (H, W) contract label map.
        adjacency: ``"vertical"``: only a wall pixel directly above the floor pixel (the
            contact line of a wall with the floor; excludes the vertical occluding edges of
            walls); ``"4"``: any of the four neighbours (a floor pixel adjacent to two wall
            labels counts for both).

    Returns:
        Wall label -> ``(floor_uv, edge_uv)``: (N, 2) int64 floor pixels ``(u, v)`` and (N, 2)
        float64 edge points, sorted by ``u`` then ``v``; labels without boundary are absent.

    >>> lab = np.array([[3, 3, 4], [1, 1, 1]], np.uint8)
    >>> floor_boundary_edges(lab)[4][1].tolist()
    [[2.0, 0.5]]
    """
    lab = check_layout(labels)
    if adjacency not in ("vertical", "4"):
        raise ValueError(f"adjacency must be 'vertical' or '4', got {adjacency!r}")
    out: dict[int, list[tuple[NDArray[np.int64], NDArray[np.float64]]]] = {}
    for floor, neighbour, (du, dv), (sv, su) in _pairs(lab, adjacency):
        hit = floor & (neighbour >= FIRST_WALL)
        rows, cols = np.nonzero(hit)  # row-major, in the slices' frame
        if len(rows) == 0:
            continue
        floor_uv = np.stack([cols + (su.start or 0), rows + (sv.start or 0)],
                            axis=-1).astype(np.int64)
        edge_uv = floor_uv + 0.5 * np.array([du, dv])
        wl = neighbour[hit]
        for label in np.unique(wl):
            m = wl == label
            out.setdefault(int(label), []).append((floor_uv[m], edge_uv[m]))
    result: dict[int, tuple[NDArray[np.int64], NDArray[np.float64]]] = {}
    for label, parts in sorted(out.items()):
        f = np.concatenate([p[0] for p in parts])
        e = np.concatenate([p[1] for p in parts])
        order = np.lexsort((e[:, 1], e[:, 0]))
        result[label] = (f[order], e[order])
    return result


def floor_boundary_pixels(
    labels: NDArray[np.integer], adjacency: Adjacency = "vertical", *, subpixel: bool = True
) -> dict[int, NDArray[np.float64]]:
    """Wall-floor boundary points of each wall label.

    With ``subpixel`` the points are the pixel edges between each boundary floor pixel and its
    wall neighbour (see :func:`floor_boundary_edges`), which removes the half-pixel bias of
    taking floor pixel centres; otherwise they are the floor pixels' centres.

    Args:
        labels: (H, W) contract label map.
        adjacency: ``"vertical"`` or ``"4"`` (see :func:`floor_boundary_edges`).
        subpixel: return pixel-edge midpoints instead of floor pixel centres.

    Returns:
        Wall label -> (N, 2) float64 pixel coordinates ``(u, v)``, sorted by ``u`` then ``v``.

    >>> lab = np.array([[3, 3, 4], [1, 1, 1]], np.uint8)
    >>> {k: v.tolist() for k, v in floor_boundary_pixels(lab).items()}
    {3: [[0.0, 0.5], [1.0, 0.5]], 4: [[2.0, 0.5]]}
    """
    return {
        label: (edge if subpixel else floor.astype(np.float64))
        for label, (floor, edge) in floor_boundary_edges(labels, adjacency).items()
    }


def wall_side_boundary_pixels(
    labels: NDArray[np.integer], adjacency: Adjacency = "4"
) -> dict[int, NDArray[np.int64]]:
    """Wall pixels next to the floor, per wall label (the wall side of the boundary).

    Back-projected with their depth and dropped onto the floor plane, these pixels lie on
    their wall's line in the plan (a floor pixel's point lies in front of the wall instead),
    so the depth-based paper method uses them.

    Args:
        labels: (H, W) contract label map.
        adjacency: ``"vertical"`` (floor directly below) or ``"4"`` (any 4-neighbour is floor).

    Returns:
        Wall label -> (N, 2) int64 pixel coordinates ``(u, v)`` of the wall pixels, unique,
        sorted by ``u`` then ``v``.

    >>> lab = np.array([[3, 3, 4], [1, 1, 1]], np.uint8)
    >>> {k: v.tolist() for k, v in wall_side_boundary_pixels(lab).items()}
    {3: [[0, 0], [1, 0]], 4: [[2, 0]]}
    """
    lab = check_layout(labels)
    is_floor = lab == FLOOR
    near = np.zeros_like(is_floor)
    near[:-1, :] |= is_floor[1:, :]  # floor below
    if adjacency == "4":
        near[1:, :] |= is_floor[:-1, :]
        near[:, :-1] |= is_floor[:, 1:]
        near[:, 1:] |= is_floor[:, :-1]
    elif adjacency != "vertical":
        raise ValueError(f"adjacency must be 'vertical' or '4', got {adjacency!r}")
    hit = near & (lab >= FIRST_WALL)
    v, u = np.nonzero(hit)
    wl = lab[v, u]
    result: dict[int, NDArray[np.int64]] = {}
    for label in np.unique(wl):
        m = wl == label
        pts = np.stack([u[m], v[m]], axis=-1).astype(np.int64)
        order = np.lexsort((pts[:, 1], pts[:, 0]))
        result[int(label)] = pts[order]
    return result


def wall_wall_edges(
    labels: NDArray[np.integer], min_rows: int = 10
) -> dict[tuple[int, int], NDArray[np.float64]]:
    """Where two walls meet side by side: the image of the room's vertical corner edge.

    Args:
        labels: (H, W) contract label map.
        min_rows: pairs of walls that meet in fewer image rows are left out.

    Returns:
        ``(left label, right label)`` -> (N, 2) float64 points ``(u, v)`` on the edge, one per
        row where the two walls are horizontal neighbours, at the pixel border between them
        (``u + 0.5``), sorted by ``v``.

    >>> lab = np.array([[3, 3, 4], [3, 4, 4], [1, 1, 1]], np.uint8)
    >>> {k: v.tolist() for k, v in wall_wall_edges(lab, min_rows=2).items()}
    {(3, 4): [[1.5, 0.0], [0.5, 1.0]]}
    """
    lab = check_layout(labels)
    a, b = lab[:, :-1], lab[:, 1:]
    hit = (a >= FIRST_WALL) & (b >= FIRST_WALL) & (a != b)
    v, u = np.nonzero(hit)
    result: dict[tuple[int, int], NDArray[np.float64]] = {}
    pairs = a[v, u].astype(np.int64) * 256 + b[v, u]
    for key in np.unique(pairs):
        m = pairs == key
        if len(np.unique(v[m])) < min_rows:
            continue
        pts = np.stack([u[m] + 0.5, v[m]], axis=-1).astype(np.float64)
        result[(int(key) // 256, int(key) % 256)] = pts[np.argsort(pts[:, 1], kind="stable")]
    return result
