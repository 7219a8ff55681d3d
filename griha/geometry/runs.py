"""Wall segments of a photo by geometry: its floor boundary split into axis-aligned runs.

A learned layout network finds the wall-floor boundary well but often splits it into walls
badly (two walls under one label, corners tens of pixels off). Here the labels are ignored:
the floor region's upper boundary (one point per image column, see
:func:`floor_upper_boundary`) is intersected with the floor plane, rotated into the building's
Manhattan frame and split into runs along which either ``x`` or ``y`` is constant (a corner is
where one kind of run ends and the other begins) by an exact 1-D dynamic programme
(:func:`split_axis_runs`). Gaps between consecutive points (occlusions, image borders) always
end a run.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import NDArray

from griha.geometry.boundary import FIRST_WALL, FLOOR, check_layout

__all__ = ["floor_upper_boundary", "region_top_edge", "split_axis_runs"]


def floor_upper_boundary(
    labels: NDArray[np.integer], *, border: int = 2
) -> NDArray[np.float64]:
    """The floor region's upper boundary against walls: one point per image column.

    In each column, the topmost floor pixel whose upper neighbour carries a wall label; the
    point is the pixel edge between them (``v - 0.5``). Columns within ``border`` pixels of the
    left or right image border, and columns whose boundary touches the top row, are dropped.

    Args:
        labels: (H, W) contract label map.
        border: pixels dropped at the left and right image borders.

    Returns:
        (N, 2) float64 ``(u, v)`` pixel coordinates, sorted by ``u``.

    >>> lab = np.array([[3, 3, 4, 4], [3, 1, 4, 1], [1, 1, 1, 1]], np.uint8)
    >>> floor_upper_boundary(lab, border=0).tolist()
    [[0.0, 1.5], [1.0, 0.5], [2.0, 1.5], [3.0, 0.5]]
    """
    return region_top_edge(labels, FLOOR, border=border)


def region_top_edge(
    labels: NDArray[np.integer], region: int, *, border: int = 2
) -> NDArray[np.float64]:
    """Per image column, the edge above the topmost ``region`` pixel that has a wall above it.

    The shared search of :func:`floor_upper_boundary` and (on the vertically flipped map)
    :func:`griha.geometry.ceiling.ceiling_lower_boundary`.

    Args:
        labels: (H, W) contract label map.
        region: the label searched for (``FLOOR``, ``CEILING``).
        border: pixels dropped at the left and right image borders.

    Returns:
        (N, 2) float64 ``(u, v - 0.5)`` for the columns that have such a pixel, sorted by ``u``.
    """
    lab = check_layout(labels)
    hit = (lab[1:, :] == region) & (lab[:-1, :] >= FIRST_WALL)
    has = hit.any(axis=0)
    if hit.shape[0] == 0:  # a single row has no edge inside it
        return np.zeros((0, 2), np.float64)
    # first (topmost) boundary pixel per column: a min down the rows (row-major, vectorised
    # across the columns) instead of argmax along axis 0, which is slow on megapixel maps
    rows = np.arange(hit.shape[0], dtype=np.min_scalar_type(hit.shape[0]))[:, None]
    v = np.where(hit, rows, rows.dtype.type(hit.shape[0])).min(axis=0).astype(np.int64) + 1
    u = np.arange(lab.shape[1])
    keep = has & (u >= border) & (u < lab.shape[1] - border)
    return np.stack([u[keep], v[keep] - 0.5], axis=-1).astype(np.float64)


def split_axis_runs(
    points: NDArray[np.float64],
    theta: float,
    *,
    sigma: NDArray[np.float64] | float = 0.02,
    penalty: float = 30.0,
    max_gap: float = 0.25,
    min_points: int = 8,
) -> list[tuple[int, NDArray[np.int64]]]:
    """Split an ordered polyline of plan points into runs of constant Manhattan ``x`` or ``y``.

    Minimises, over all partitions of each gap-free piece into consecutive runs and a choice of
    axis per run, the sum of each run's weighted squared residuals of its constant coordinate
    (``((c - mean) / sigma)²``) plus ``penalty`` per run. Exact (O(N²) per piece).

    Args:
        points: (N, 2) plan points (metres) in boundary order (e.g. by image column).
        theta: the Manhattan frame's angle (radians): frame axes are plan axes turned by
            ``theta``.
        sigma: (N,) or scalar noise of each point across its wall, metres.
        penalty: cost of one more run (in units of squared sigma).
        max_gap: metres, scalar or (N - 1,) per consecutive pair; points farther apart start
            a new piece (an occlusion or a jump).
        min_points: runs with fewer points are dropped from the result.

    Returns:
        ``(axis, indices)`` per run in order: ``axis`` 0 when the run lies along the frame's
        x axis (constant y), 1 along y (constant x); ``indices`` into ``points``.
    """
    p = np.asarray(points, dtype=np.float64)
    n = len(p)
    if n == 0:
        return []
    c, s = np.cos(theta), np.sin(theta)
    m = p @ np.array([[c, -s], [s, c]])  # rows: (x, y) in the Manhattan frame
    w = 1.0 / np.broadcast_to(np.asarray(sigma, dtype=np.float64), (n,)) ** 2
    gaps = np.linalg.norm(np.diff(p, axis=0), axis=1) > max_gap
    starts = np.concatenate([[0], np.nonzero(gaps)[0] + 1, [n]])
    out: list[tuple[int, NDArray[np.int64]]] = []
    for a, b in zip(starts[:-1], starts[1:], strict=True):
        for axis, idx in _dp_runs(m[a:b], w[a:b], penalty):
            if len(idx) >= min_points:
                out.append((axis, idx + a))
    return out


def _dp_runs(m: NDArray[np.float64], w: NDArray[np.float64], penalty: float):
    """Optimal runs of one gap-free piece: list of ``(axis, indices)``."""
    n = len(m)
    # run along x (axis 0) keeps y constant: residuals of column 1; along y: column 0
    cum = []
    for col in (1, 0):
        z = m[:, col]
        cum.append((np.concatenate([[0], np.cumsum(w)]),
                    np.concatenate([[0], np.cumsum(w * z)]),
                    np.concatenate([[0], np.cumsum(w * z * z)])))
    # every run's cost at once: [axis, j, i] for the run of points i..j-1 (used where i < j)
    costs = []
    with np.errstate(divide="ignore", invalid="ignore"):
        for W0, W1, W2 in cum:
            sw = W0[:, None] - W0[None, :]
            sz = W1[:, None] - W1[None, :]
            costs.append(np.maximum((W2[:, None] - W2[None, :]) - sz * sz / sw, 0.0))
    cost = np.stack(costs)  # (2, n + 1, n + 1)
    best = np.full(n + 1, np.inf)
    best[0] = 0.0
    arg = np.zeros((n + 1, 2), dtype=np.int64)  # (start, axis) of the last run ending at j
    for j in range(1, n + 1):
        cand = best[:j] + cost[:, j, :j] + penalty  # (2, j)
        k = int(np.argmin(cand))
        axis, start = divmod(k, j)
        best[j] = cand[axis, start]
        arg[j] = (start, axis)
    runs = []
    j = n
    while j > 0:
        i, axis = arg[j]
        runs.append((int(axis), np.arange(i, j)))
        j = int(i)
    return runs[::-1]
