"""Room-layout metrics: LSUN pixel error, LSUN corner error, boundary-map pixel error.

- **LSUN pixel error** (LSUN 2015 room-layout toolkit): the predicted and true layouts are
  label maps of surfaces; their labels are paired by the best one-to-one matching (Hungarian,
  maximising the overlap), and the error is the fraction of pixels whose matched labels
  disagree. Pixels the ground truth marks unknown (``0``) are left out; a predicted ``0`` is
  a label like any other (it matches nothing in a true map without unknowns).
- **LSUN corner error** (toolkit ``cornerError.m``): predicted and true keypoints are matched
  by the Hungarian method on their Euclidean distance; the error is
  ``(sum(matched distance) / diagonal + |N_pred - N_true| / 3) / max(N_pred, N_true)``,
  i.e. every missing or extra keypoint costs a third of the image diagonal.
- **Boundary pixel error** (the GRIHA/LayoutNet paper's pixel error on boundary maps): the
  fraction of pixels where the thresholded predicted boundary map differs from the true one,
  over all three channels.

All errors are fractions in [0, 1] (multiply by 100 for percent).
"""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike
from scipy.optimize import linear_sum_assignment

__all__ = [
    "lsun_pixel_error",
    "lsun_corner_error",
    "boundary_pixel_error",
    "boundary_row_error",
    "room_type_accuracy",
]


def lsun_pixel_error(pred: ArrayLike, true: ArrayLike) -> float:
    """LSUN pixel error between two layout label maps.

    Args:
        pred: (H, W) integer predicted surface labels (any numbering).
        true: (H, W) integer true labels; ``0`` (unknown) pixels are ignored.

    Returns:
        Fraction of known pixels mislabelled under the best label matching.

    >>> a = np.array([[1, 1, 2, 2]]); b = np.array([[5, 5, 7, 7]])
    >>> lsun_pixel_error(b, a)
    0.0
    >>> lsun_pixel_error(np.array([[5, 5, 5, 7]]), a)
    0.25
    """
    p = np.asarray(pred)
    t = np.asarray(true)
    if p.shape != t.shape or p.ndim != 2:
        raise ValueError(f"pred and true must be (H, W) of one shape, got {p.shape} and {t.shape}")
    known = t != 0
    n = int(known.sum())
    if n == 0:
        raise ValueError("the true layout has no known pixel")
    pv = p[known].astype(np.int64)
    tv = t[known].astype(np.int64)
    _, pi = np.unique(pv, return_inverse=True)
    _, ti = np.unique(tv, return_inverse=True)
    overlap = np.zeros((pi.max() + 1, ti.max() + 1), np.int64)
    np.add.at(overlap, (pi, ti), 1)
    rows, cols = linear_sum_assignment(overlap, maximize=True)
    return float(1.0 - overlap[rows, cols].sum() / n)


def lsun_corner_error(pred: ArrayLike, true: ArrayLike, size: tuple[int, int]) -> float:
    """LSUN corner (keypoint) error.

    Args:
        pred: (N, 2) predicted keypoints ``(u, v)`` in pixels.
        true: (M, 2) true keypoints in pixels.
        size: (H, W) of the image (the diagonal normalises the distances).

    Returns:
        The toolkit's error: matched distances over the diagonal plus 1/3 per missing or extra
        keypoint, divided by ``max(N, M)``; 0 when both are empty.

    >>> lsun_corner_error([[3.0, 4.0]], [[0.0, 0.0]], (30, 40))
    0.1
    >>> lsun_corner_error([], [[0.0, 0.0]], (30, 40))  # one missing keypoint
    0.3333333333333333
    """
    p = np.asarray(pred, np.float64).reshape(-1, 2)
    t = np.asarray(true, np.float64).reshape(-1, 2)
    n = max(len(p), len(t))
    if n == 0:
        return 0.0
    diagonal = float(np.hypot(*size))
    matched = 0.0
    if len(p) and len(t):
        dist = np.linalg.norm(p[:, None, :] - t[None, :, :], axis=-1)
        rows, cols = linear_sum_assignment(dist)
        matched = float(dist[rows, cols].sum())
    return (matched / diagonal + abs(len(p) - len(t)) / 3.0) / n


def boundary_pixel_error(
    pred: ArrayLike, true: ArrayLike, threshold: float = 0.5
) -> float:
    """Pixel error of boundary maps: fraction of pixels where thresholded maps disagree.

    Args:
        pred: (C, H, W) predicted boundary probabilities.
        true: (C, H, W) true boundary maps (thin or widened), thresholded the same way.
        threshold: a pixel is on a boundary when its value exceeds this.

    >>> t = np.zeros((3, 2, 2)); p = t.copy(); p[0, 0, 0] = 0.9
    >>> boundary_pixel_error(p, t)
    0.08333333333333333
    """
    p = np.asarray(pred)
    t = np.asarray(true)
    if p.shape != t.shape:
        raise ValueError(f"pred and true boundary maps differ in shape: {p.shape} vs {t.shape}")
    return float(np.mean((p > threshold) != (t > threshold)))


def room_type_accuracy(pred: ArrayLike, true: ArrayLike) -> float:
    """Fraction of views whose predicted LSUN room type equals the true one (true -1 skipped)."""
    p = np.asarray(pred).ravel()
    t = np.asarray(true).ravel()
    keep = t >= 0
    if not keep.any():
        return float("nan")
    return float(np.mean(p[keep] == t[keep]))


def boundary_row_error(
    pred: ArrayLike, true: ArrayLike, region: str = "floor", *, threshold: float = 2.0,
) -> dict[str, float]:
    """Per image column, how far a predicted layout's floor or ceiling boundary is from the true.

    The floor's upper boundary against walls (``region="floor"``,
    :func:`griha.geometry.runs.floor_upper_boundary`) or the ceiling's lower boundary
    (``"ceiling"``, :func:`griha.geometry.ceiling.ceiling_lower_boundary`), compared in the
    columns where both label maps have one. For the floor, a boundary predicted *below* the
    true one (larger ``v``) puts the wall too close to the camera: what furniture along a wall
    does to a learned boundary.

    Args:
        pred: (H, W) predicted contract label map.
        true: (H, W) true label map.
        region: ``"floor"`` or ``"ceiling"``.
        threshold: pixels; the shares count columns off by more than this.

    Returns:
        ``{"columns", "mean_abs_px", "median_px", "below_share", "above_share"}``: the mean
        absolute difference, the signed median of predicted minus true row (positive: the
        predicted boundary lower in the image; a median so that a few columns bent by
        furniture do not hide a network's systematic shift), and the shares of columns off
        by more than ``threshold`` below / above (NaN errors when no column has both
        boundaries).

    >>> true = np.array([[2, 2, 2, 2], [3, 3, 4, 4], [3, 3, 4, 4], [1, 1, 1, 1], [1, 1, 1, 1]])
    >>> pred = true.copy(); pred[3, 2:] = 4      # the right wall's foot one row lower
    >>> boundary_row_error(pred, true, threshold=0.5)
    {'columns': 4, 'mean_abs_px': 0.5, 'median_px': 0.5, 'below_share': 0.5, 'above_share': 0.0}
    """
    from griha.geometry.ceiling import ceiling_lower_boundary
    from griha.geometry.runs import floor_upper_boundary

    extract = {"floor": floor_upper_boundary, "ceiling": ceiling_lower_boundary}.get(region)
    if extract is None:
        raise ValueError(f"region: expected 'floor' or 'ceiling', got {region!r}")
    p, t = np.asarray(pred), np.asarray(true)
    if p.shape != t.shape:
        raise ValueError(f"label maps differ in size: {p.shape} vs {t.shape}")

    def rows(lab):
        out = np.full(lab.shape[1], np.nan)
        uv = extract(lab.astype(np.uint8), border=0)
        out[uv[:, 0].astype(int)] = uv[:, 1]
        return out

    d = rows(p) - rows(t)
    d = d[np.isfinite(d)]
    if len(d) == 0:
        return {"columns": 0, "mean_abs_px": float("nan"), "median_px": float("nan"),
                "below_share": float("nan"), "above_share": float("nan")}
    return {"columns": len(d), "mean_abs_px": float(np.abs(d).mean()),
            "median_px": float(np.median(d)), "below_share": float((d > threshold).mean()),
            "above_share": float((d < -threshold).mean())}
