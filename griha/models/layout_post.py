"""Post-processing of the layout network: maps and room type -> LSUN layout -> label map.

The LSUN room type fixes the template: how many walls (so how many wall-wall lines) and
whether the floor and the ceiling are seen. The template's lines are fitted to the boundary
maps:

1. wall-wall lines ``u = a v + b``: the strongest peaks of the column profile of the
   wall-wall map (one fewer than walls), each refined by weighted least squares on the
   map's pixels near it;
2. per wall, the wall-floor and wall-ceiling lines ``v = m u + c``: weighted least squares
   (with Huber reweighting) on the per-column maxima of the map within the wall's columns;
3. the label map: each pixel takes the wall between its wall-wall lines, then floor below
   that wall's floor line and ceiling above its ceiling line; walls are 3, 4, 5 left to right.

The layout corners (LSUN keypoints) are those of the fitted label map
(:func:`griha.data.layout_targets.layout_corners`). The back end consumes the label map.

Which template to fit (:func:`select_layout`): the room-type head's most probable types
are each fitted, and the one with the best ``log p(type) + fit_weight * IoU`` is kept, where
IoU is the soft intersection over union of the fitted layout's own boundary maps (widened as
the training targets are) with the network's boundary maps. A template whose lines the maps
do not show (a floor line where no wall-floor boundary was predicted) or that leaves a
predicted boundary unexplained (a wall-wall line the head's type has no room for) scores low.
``fit_weight`` 0 is the head's most probable type.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, field
from typing import Any

import numpy as np
from numpy.typing import NDArray
from scipy import ndimage

from griha.data.layout_targets import (
    CEILING,
    CORNER_KINDS,
    FIRST_WALL,
    FLOOR,
    LSUN_ROOM_TYPES,
    LayoutCorners,
    layout_corners,
)

__all__ = [
    "FittedLayout",
    "corner_peaks",
    "fit_layout",
    "fit_score",
    "floor_line_support",
    "select_layout",
    "snap_to_edges",
    "surfaces_from_maps",
]


@dataclass
class FittedLayout:
    """A layout fitted to network maps (line parameters in the maps' pixel coordinates).

    Attributes:
        room_type: the LSUN type whose template was fitted.
        wall_lines: per wall-wall line ``(a, b)`` with ``u = a v + b``, left to right.
        floor_lines: per wall ``(m, c)`` with ``v = m u + c``, or None where not seen.
        ceiling_lines: per wall, as ``floor_lines``.
        map_size: (H, W) of the maps the lines were fitted on.
    """

    room_type: int
    wall_lines: list[tuple[float, float]]
    floor_lines: list[tuple[float, float] | None]
    ceiling_lines: list[tuple[float, float] | None]
    map_size: tuple[int, int]
    extra: dict = field(default_factory=dict)

    def label_map(self, size: tuple[int, int] | None = None,
                  offset: tuple[float, float] = (0.0, 0.0)) -> NDArray[np.uint8]:
        """Rasterise as a contract label map (1 floor, 2 ceiling, 3.. walls left to right).

        Args:
            size: (H, W) of the output (default: the maps' size); the layout is scaled.
            offset: ``(du, dv)``, the maps' pixels by which the fitted lines lie to the right
                of and below the photo's content (a network's learned shift, see
                :attr:`griha.models.layout_infer.LayoutPredictor.map_offset`); the label map
                is drawn with the lines moved back by it.

        >>> fl = FittedLayout(5, [], [(0.0, 1.5)], [None], (4, 1))   # floor below v = 1.5
        >>> fl.label_map()[:, 0].tolist(), fl.label_map(offset=(0, 1))[:, 0].tolist()
        ([3, 3, 1, 1], [3, 1, 1, 1])
        """
        mh, mw = self.map_size
        h, w = size or self.map_size
        # Output pixel centres in the maps' pixel coordinates (moved by the maps' offset).
        # (H, 1) and (1, W), broadcast: a photo's full size is megapixels
        vv = ((np.arange(h) + 0.5) * (mh / h) - 0.5 + float(offset[1]))[:, None]
        uu = ((np.arange(w) + 0.5) * (mw / w) - 0.5 + float(offset[0]))[None, :]
        wall = np.zeros((h, w), np.uint8)
        for a, b in self.wall_lines:
            wall += uu > a * vv + b
        out = (FIRST_WALL + wall).astype(np.uint8)
        for lines, label, below in ((self.floor_lines, FLOOR, True),
                                    (self.ceiling_lines, CEILING, False)):  # fmt: skip
            for i, line in enumerate(lines):
                if line is None:
                    continue
                m, c = line
                edge = m * uu + c
                side = vv > edge if below else vv < edge
                out[(wall == i) & side] = label
        return out

    def corners(self, size: tuple[int, int] | None = None) -> LayoutCorners:
        """LSUN keypoints of the fitted layout, in pixels of ``size`` (default: map size)."""
        return layout_corners(self.label_map(size))


def _weighted_line(x: NDArray, y: NDArray, wgt: NDArray, huber: float | None = None,
                   huber_pos: float | None = None):
    """Weighted least-squares ``y = s x + t`` (optionally Huber-reweighted), or None.

    ``huber_pos``: the Huber threshold for points with ``y`` above the line (positive
    residuals) where it differs from ``huber`` (an asymmetric fit).
    """
    if wgt.sum() <= 0 or len(x) < 2 or np.ptp(x) < 1e-6:
        return None
    wk = wgt.astype(np.float64).copy()
    s = t = 0.0
    pos = huber if huber_pos is None else huber_pos
    for _ in range(1 if not huber else 5 if pos == huber else 10):
        sw = np.sqrt(wk)
        A = np.c_[x, np.ones_like(x)] * sw[:, None]
        (s, t), *_ = np.linalg.lstsq(A, y * sw, rcond=None)
        if huber:
            res = y - (s * x + t)
            k = np.where(res > 0, pos, huber)
            r = np.abs(res)
            wk = wgt * np.where(r <= k, 1.0, k / np.maximum(r, 1e-9))
    return float(s), float(t)


def _wall_wall_lines(ww: NDArray, n: int, threshold: float) -> list[tuple[float, float]]:
    h, w = ww.shape
    if n <= 0:
        return []
    profile = ndimage.gaussian_filter1d(ww.mean(0), 1.5)
    sep = max(4, int(0.06 * w))
    peaks = []
    prof = profile.copy()
    for _ in range(n):
        x = int(np.argmax(prof))
        peaks.append(x)
        prof[max(0, x - sep):x + sep + 1] = -np.inf
    lines = []
    vv, uu = np.mgrid[0:h, 0:w]
    for x0 in sorted(peaks):
        line = (0.0, float(x0))
        for band in (sep, 3):
            a, b = line
            near = (np.abs(uu - (a * vv + b)) <= band) & (ww > threshold)
            fit = _weighted_line(vv[near].astype(float), uu[near].astype(float), ww[near], 2.0)
            if fit is not None and abs(fit[0]) < 1.0:
                line = fit
        lines.append(line)
    return lines


def _horizontal_points(bmap: NDArray, cols: NDArray[np.bool_], threshold: float):
    """Per-column maxima ``(u, v, score)`` of ``bmap`` within ``cols`` (H, W) mask, or None."""
    score = np.where(cols, bmap, 0.0)
    h = score.shape[0]
    v_best = score.argmax(0)
    s_best = score.max(0)
    keep = s_best > threshold
    if keep.sum() < 2:
        return None
    # Sub-pixel row per column: the score-weighted centroid within 3 px of the maximum.
    rows = np.arange(h)[:, None]
    win = (np.abs(rows - v_best[None, :]) <= 3) * score
    v_sub = (win * rows).sum(0) / np.maximum(win.sum(0), 1e-9)
    u = np.nonzero(keep)[0].astype(float)
    return u, v_sub[keep], s_best[keep]


def _horizontal_line(bmap: NDArray, cols: NDArray[np.bool_], threshold: float):
    """Fit ``v = m u + c`` to the per-column maxima of ``bmap`` within ``cols`` (H, W) mask."""
    pts = _horizontal_points(bmap, cols, threshold)
    return None if pts is None else _weighted_line(*pts, huber=2.0)


def corner_peaks(corner: NDArray, min_value: float = 0.3) -> list[NDArray[np.float64]]:
    """Local maxima of each corner heat map, sub-pixel, as ``(u, v, value)`` rows per kind.

    Args:
        corner: (K, H, W) corner heat maps (:data:`CORNER_KINDS` channels).
        min_value: peaks below this are dropped.

    Returns:
        Per channel an (N, 3) array: for each connected plateau of 5x5 local maxima (a
        Gaussian centred between pixels has several equal ones), the value-weighted centroid
        of the plateau and its 8 neighbours, and the peak value.
    """
    out = []
    for m in np.asarray(corner, np.float64):
        peak = (m == ndimage.maximum_filter(m, 5, mode="constant", cval=-1.0)) & (m >= min_value)
        groups, n = ndimage.label(peak, structure=np.ones((3, 3)))
        rows = []
        for g in range(1, n + 1):
            near = ndimage.binary_dilation(groups == g, np.ones((3, 3), bool))
            vv, uu = np.nonzero(near)
            wgt = m[vv, uu]
            rows.append(((uu * wgt).sum() / wgt.sum(), (vv * wgt).sum() / wgt.sum(),
                         m[groups == g].max()))  # fmt: skip
        out.append(np.array(rows, np.float64).reshape(-1, 3))
    return out


def _anchored_line(pts, line, anchors: NDArray, weight: float, radius: float,
                   huber_pos: float | None = None):
    """Refit ``v = m u + c`` with the corner peaks within ``radius`` px of ``line`` added."""
    if line is None or weight <= 0 or len(anchors) == 0:
        return line
    m, c = line
    near = anchors[np.abs(anchors[:, 1] - (m * anchors[:, 0] + c)) <= radius]
    if len(near) == 0:
        return line
    u, v, s = pts
    # anchors count `weight` times the columns' total evidence, each by its peak value
    # (so a weak peak pulls less), shared where their values add up to more than 1
    a_w = weight * s.sum() * near[:, 2] / max(1.0, near[:, 2].sum())
    fit = _weighted_line(np.r_[u, near[:, 0]], np.r_[v, near[:, 1]], np.r_[s, a_w], huber=2.0,
                         huber_pos=huber_pos)
    return fit if fit is not None else line


def surfaces_from_maps(boundary: NDArray, threshold: float = 0.5) -> tuple[int, bool, bool]:
    """Walls, floor and ceiling seen, judged from boundary maps alone (no room-type head).

    Args:
        boundary: (3, H, W) boundary probabilities.
        threshold: probability of a boundary pixel.
    """
    _, h, w = boundary.shape
    profile = ndimage.gaussian_filter1d(boundary[0].mean(0), 1.5)
    sep = max(4, int(0.06 * w))
    n_lines = 0
    prof = profile.copy()
    while n_lines < 2:
        x = int(np.argmax(prof))
        if (boundary[0][:, max(0, x - 2):x + 3].max(1) > threshold).mean() < 0.15:
            break
        n_lines += 1
        prof[max(0, x - sep):x + sep + 1] = -np.inf
    floor = (boundary[1].max(0) > threshold).mean() > 0.3
    ceiling = (boundary[2].max(0) > threshold).mean() > 0.3
    return n_lines + 1, bool(floor), bool(ceiling)


def fit_layout(
    boundary: NDArray,
    room_type: int | None = None,
    threshold: float = 0.3,
    corner: NDArray | None = None,
    floor_anchor: float = 0.0,
    ceiling_anchor: float = 0.0,
    anchor_radius: float = 12.0,
    anchor_min: float = 0.3,
    floor_huber_low: float | None = None,
) -> FittedLayout:
    """Fit the LSUN template of ``room_type`` to boundary maps.

    Args:
        boundary: (3, H, W) boundary probabilities (wall-wall, wall-floor, wall-ceiling).
        room_type: LSUN type 0-10 (from the room-type head); None: judged from the maps.
        threshold: pixels below this probability do not vote in the line fits.
        corner: (6, H, W) corner heat maps; with ``floor_anchor`` > 0, each wall's floor
            line is refitted with the peaks of the floor junction and floor edge-end maps
            that lie in the wall's columns (3 px of slack) and within ``anchor_radius`` px of
            the first fit, weighing ``floor_anchor`` times the line's own columns times the
            peak's value (peaks whose values add up to more than 1 share that weight);
            ``ceiling_anchor`` the same for the ceiling lines. The corner maps see where a
            boundary leaves the image better than a line fitted to the columns and
            extrapolated to the border.
        floor_anchor: see ``corner``; 0: boundary maps alone.
        ceiling_anchor: see ``corner``; 0: boundary maps alone.
        anchor_radius: pixels.
        anchor_min: corner-map peaks below this value are not anchors.
        floor_huber_low: the Huber threshold (pixels) of the floor lines' fits for columns
            whose wall-floor boundary lies below the line, towards the camera (furniture along
            a wall only ever hides its foot behind a boundary nearer the camera); None: 2 px,
            as for the columns above it.

    Returns:
        The fitted layout.
    """
    return _prepare_fit(_check_boundary(boundary), threshold, corner, floor_anchor,
                        ceiling_anchor, anchor_radius, anchor_min, floor_huber_low)(room_type)


def _check_boundary(boundary: NDArray) -> NDArray[np.float64]:
    b = np.asarray(boundary, np.float64)
    if b.ndim != 3 or b.shape[0] != 3:
        raise ValueError(f"boundary maps must be (3, H, W), got {b.shape}")
    return b


def _prepare_fit(
    b: NDArray[np.float64],
    threshold: float = 0.3,
    corner: NDArray | None = None,
    floor_anchor: float = 0.0,
    ceiling_anchor: float = 0.0,
    anchor_radius: float = 12.0,
    anchor_min: float = 0.3,
    floor_huber_low: float | None = None,
) -> Callable[[int | None], FittedLayout]:
    """:func:`fit_layout` for any room type of one photo, its corner peaks found once."""
    _, h, w = b.shape
    anchors = {"floor": np.zeros((0, 3)), "ceiling": np.zeros((0, 3))}
    weights = {"floor": floor_anchor, "ceiling": ceiling_anchor}
    if corner is not None and max(weights.values()) > 0:
        c = np.asarray(corner)
        if c.shape != (len(CORNER_KINDS), h, w):
            raise ValueError(f"corner maps must be ({len(CORNER_KINDS)}, {h}, {w}), "
                             f"got {c.shape}")
        peaks = corner_peaks(c, anchor_min)
        kind = {k: i for i, k in enumerate(CORNER_KINDS)}
        anchors = {s: np.vstack([peaks[kind[f"{s}_junction"]], peaks[kind[f"{s}_edge_end"]]])
                   for s in ("floor", "ceiling")}  # fmt: skip
    vv, uu = np.mgrid[0:h, 0:w]

    def fit(room_type: int | None) -> FittedLayout:
        if room_type is None or room_type not in LSUN_ROOM_TYPES:
            n_walls, has_floor, has_ceiling = surfaces_from_maps(b)
            from griha.data.layout_targets import room_type_from_surfaces

            room_type = room_type_from_surfaces(n_walls, has_floor, has_ceiling)
        else:
            n_walls, has_floor, has_ceiling, _ = LSUN_ROOM_TYPES[int(room_type)]
        walls = _wall_wall_lines(b[0], n_walls - 1, threshold)
        wall_idx = np.zeros((h, w), np.int64)
        for a, c in walls:
            wall_idx += uu > a * vv + c
        # Keep the fits of each wall away from the blurred junction at the wall-wall lines.
        near_wall_line = np.zeros((h, w), bool)
        for a, c in walls:
            near_wall_line |= np.abs(uu - (a * vv + c)) <= 2
        floors: list[tuple[float, float] | None] = []
        ceilings: list[tuple[float, float] | None] = []
        for i in range(n_walls):
            cols = (wall_idx == i) & ~near_wall_line
            for seen, out, ch, rows, surface in (
                (has_floor, floors, 1, vv >= h * 0.2, "floor"),
                (has_ceiling, ceilings, 2, vv <= h * 0.8, "ceiling"),
            ):
                if not seen:
                    out.append(None)
                    continue
                pts = _horizontal_points(b[ch], cols & rows, threshold)
                low = floor_huber_low if surface == "floor" else None
                line = None if pts is None else _weighted_line(*pts, huber=2.0, huber_pos=low)
                a = anchors[surface]
                if line is not None and len(a):
                    # the wall's own columns, 3 px of slack: junctions sit on its wall-wall lines
                    left = walls[i - 1][0] * a[:, 1] + walls[i - 1][1] if i > 0 else -np.inf
                    right = walls[i][0] * a[:, 1] + walls[i][1] if i < len(walls) else np.inf
                    a = a[(a[:, 0] >= left - 3) & (a[:, 0] <= right + 3)]
                    line = _anchored_line(pts, line, a, weights[surface], anchor_radius, low)
                out.append(line)
        return FittedLayout(int(room_type), walls, floors, ceilings, (h, w))

    return fit


def fit_score(layout: FittedLayout, boundary: NDArray, sigma: float = 1.0) -> float:
    """Soft IoU of a fitted layout's boundary maps with the network's boundary maps.

    Args:
        layout: a fitted layout (its map size must be the maps').
        boundary: (3, H, W) boundary probabilities.
        sigma: Gaussian widening of the layout's lines, pixels (the training targets').

    Returns:
        ``sum(P R) / (sum(P) + sum(R) - sum(P R))`` over all three channels, in [0, 1];
        0 when both are empty.
    """
    from griha.data.layout_targets import boundary_maps

    b = np.asarray(boundary, np.float64)
    if b.shape[1:] != tuple(layout.map_size):
        raise ValueError(f"boundary maps {b.shape[1:]} and layout {layout.map_size} differ in size")
    r = boundary_maps(layout.label_map(), sigma).astype(np.float64)
    inter = float((b * r).sum())
    union = float(b.sum() + r.sum()) - inter
    return inter / union if union > 0 else 0.0


def floor_line_support(boundary: NDArray, labels: NDArray, window: int = 3) -> float:
    """How firmly the wall-floor map supports a fitted layout's wall-floor line, in [0, 1].

    In each column where the layout has a wall pixel right above a floor pixel, the
    wall-floor probability at the line (the largest within one row of it) times the share of
    the column's probability mass within ``window`` rows of it; the mean over those columns.
    A sharp, strong ridge on the line gives values near 1; a faint line, or a broad smear
    that the line only passes through (a foot the network could not place, typically behind
    furniture), gives values near 0.

    Args:
        boundary: (3, H, W) boundary probabilities (wall-wall, wall-floor, wall-ceiling).
        labels: (H, W) contract label map of the fitted layout at the maps' size (0 unknown,
            1 floor, 2 ceiling, 3.. walls).
        window: rows either side of the line counted as on it.

    Returns:
        The support, or NaN when no column has a wall-floor line.

    >>> b = np.zeros((3, 6, 2)); b[1, 2] = 0.8
    >>> lab = np.array([[3, 3], [3, 3], [3, 3], [1, 1], [1, 1], [1, 1]])
    >>> round(floor_line_support(b, lab), 3)
    0.8
    """
    b = np.asarray(boundary, np.float64)
    lab = np.asarray(labels)
    if b.ndim != 3 or b.shape[0] != 3 or b.shape[1:] != lab.shape:
        raise ValueError(f"boundary {b.shape} and labels {lab.shape}: expected (3, H, W) "
                         "and (H, W)")
    wf = b[1]
    edge = (lab[:-1] >= 3) & (lab[1:] == 1)  # (H-1, W): wall at row r, floor at r + 1
    cols = np.nonzero(edge.any(0))[0]
    if not len(cols):
        return float("nan")
    rows = edge[:, cols].argmax(0)  # the first such transition from the top
    h = wf.shape[0]
    # the peak within one row of the edge, which lies between rows r and r + 1
    peak = wf[np.clip(rows[None] + np.arange(-1, 3)[:, None], 0, h - 1), cols].max(0)
    cum = np.concatenate([np.zeros((1, wf.shape[1])), np.cumsum(wf, 0)])[:, cols]
    i = np.arange(len(cols))
    near = (cum[np.minimum(h, rows + window + 1), i] - cum[np.maximum(0, rows - window + 1), i])
    total = cum[h]
    share = np.divide(near, total, out=np.zeros_like(near), where=total > 0)
    return float(np.mean(peak * share))


def select_layout(
    boundary: NDArray,
    probs: NDArray,
    fit_weight: float = 0.0,
    top_k: int = 3,
    min_prob: float = 0.01,
    sigma: float = 1.0,
    **fit: Any,
) -> FittedLayout:
    """Fit the head's likeliest room types and keep the one the boundary maps support best.

    Each candidate type ``t`` (the ``top_k`` most probable with ``p(t) >= min_prob``; always
    at least the most probable) scores ``log p(t) + fit_weight * fit_score``; the best wins.

    Args:
        boundary: (3, H, W) boundary probabilities.
        probs: (11,) room-type probabilities (the head's softmax).
        fit_weight: weight of the fit's soft IoU against the log-probability (0: the head's
            argmax, fitted once).
        top_k: most candidates fitted.
        min_prob: candidates below this probability are not fitted.
        sigma: widening of the candidates' lines for the IoU, pixels.
        **fit: :func:`fit_layout`'s keywords (``threshold``, ``corner``, the anchors'),
            the same for every candidate (the corner peaks are found once).

    Returns:
        The chosen fitted layout; ``extra["type_scores"]`` maps each candidate to its
        ``(log p, IoU)``.
    """
    p = np.asarray(probs, np.float64).ravel()
    if p.shape != (len(LSUN_ROOM_TYPES),) or not np.all(np.isfinite(p)):
        raise ValueError(f"probs must be {len(LSUN_ROOM_TYPES)} finite room-type probabilities, "
                         f"got shape {p.shape}")
    if not np.isfinite(fit_weight) or fit_weight < 0:
        raise ValueError(f"fit_weight must be a finite number >= 0, got {fit_weight!r}")
    if top_k < 1:
        raise ValueError(f"top_k must be at least 1, got {top_k!r}")
    order = [int(t) for t in np.argsort(-p, kind="stable")[:top_k]]
    b = _check_boundary(boundary)
    fit_type = _prepare_fit(b, **fit)
    if fit_weight == 0:
        return fit_type(order[0])
    cands = [t for t in order if p[t] >= min_prob] or order[:1]
    best, best_score, scores = None, -np.inf, {}
    for t in cands:
        lay = fit_type(t)
        iou = fit_score(lay, b, sigma)
        logp = float(np.log(max(p[t], 1e-12)))
        scores[t] = (logp, iou)
        if logp + fit_weight * iou > best_score:
            best, best_score = lay, logp + fit_weight * iou
    best.extra["type_scores"] = scores
    return best


def _bilinear(a: NDArray, u: NDArray, v: NDArray) -> NDArray:
    """``a`` (H, W, C) sampled bilinearly at ``(u, v)`` (any equal shapes), clamped to the image."""
    return np.stack([ndimage.map_coordinates(a[..., ch], [v, u], order=1, mode="nearest",
                                             output=np.float64)
                     for ch in range(a.shape[2])], axis=-1)


def snap_to_edges(
    layout: FittedLayout,
    image: NDArray[np.uint8],
    radius: float | dict[str, float],
    surfaces: tuple[str, ...] = ("floor",),
    offset: tuple[float, float] = (0.0, 0.0),
    scale: int = 2,
    contrast: float = 2.0,
    step: float = 0.5,
    margin: float = 3.0,
    min_columns: int = 12,
    sides: bool = False,
) -> FittedLayout:
    """Move each wall's floor (and ceiling) line onto the photo's own edge near it.

    The network's maps are coarse (its input is a fraction of the photo), and a line fitted
    to them lies a pixel or two from the wall's foot in the photo. Where the foot is in
    view, the photo shows it as an edge between the wall's colour and the floor's, straight
    along the wall. For each wall, the line's two ends are shifted across it by up to
    ``radius`` map pixels (both ends independently, in steps of ``step`` photo pixels at the
    refinement size); each candidate scores the norm of the colour gradient across the line,
    averaged along it per channel first (so an edge keeps its sign along the wall, while
    furniture edges that cross the line, or change sign, average out). The best candidate is
    kept when it scores ``contrast`` times the median over all candidates (a distinct edge,
    not texture) and neither end is at the farthest shift (an edge that peaks inside the
    window, not one beyond it or a slope of shading); otherwise the line stays.

    The photo is read at ``scale`` times the maps' size (area-resampled, so photos of any
    size behave alike), blurred by one pixel there.

    Args:
        layout: a fitted layout (lines in the maps' pixel coordinates).
        image: (H, W, 3) uint8 RGB photo the maps were predicted from.
        radius: map pixels; the farthest either end of a line moves. A dict gives it per
            surface (``{"floor": 1.5, "ceiling": 2.5}``; its keys replace ``surfaces``), so
            that both kinds of line are moved with one reading of the photo; 0 leaves a
            surface's lines alone.
        surfaces: which lines to move: ``"floor"``, ``"ceiling"``.
        offset: ``(du, dv)`` map pixels by which the lines lie right of and below the
            photo's content (:meth:`FittedLayout.label_map`'s).
        scale: refinement size over map size.
        contrast: the best candidate's score over the median candidate's, at least.
        step: shift step, pixels at the refinement size.
        margin: refinement pixels left out at each end of a wall (the blurred junctions).
        min_columns: walls with fewer columns at the refinement size keep their lines.
        sides: choose the candidate by colour instead of by edge strength: the one whose
            near side (1.5 px towards the floor, or the ceiling) has the colour of the
            surface (the median of a band 6-14 px beyond the line) and whose far side differs
            most from it. A skirting board's top edge is as strong as the wall's foot below
            it, and a tiled floor's seams run parallel to the wall; by colour the foot is the
            edge between floor and not floor. The strength test still applies.

    Returns:
        A new layout with the moved lines (``extra["snapped"]`` lists ``(surface, wall,
        shift_left, shift_right)`` in map pixels for each moved line).
    """
    import cv2

    radii = dict(radius) if isinstance(radius, dict) else dict.fromkeys(surfaces, radius)
    for surface in radii:
        if surface not in ("floor", "ceiling"):
            raise ValueError(f"surfaces: expected 'floor' or 'ceiling', got {surface!r}")
    radii = {k: float(r) for k, r in radii.items() if r > 0}
    if not radii:
        return layout
    im = np.asarray(image)
    if im.ndim != 3 or im.shape[2] != 3:
        raise ValueError(f"image must be (H, W, 3), got {im.shape}")
    mh, mw = layout.map_size
    rh, rw = int(mh * scale), int(mw * scale)
    small = cv2.resize(im, (rw, rh), interpolation=cv2.INTER_AREA).astype(np.float32)
    small = cv2.GaussianBlur(small, (0, 0), 1.0)
    gu = cv2.Sobel(small, cv2.CV_32F, 1, 0, ksize=3) / 8.0
    gv = cv2.Sobel(small, cv2.CV_32F, 0, 1, ksize=3) / 8.0
    ou, ov = float(offset[0]), float(offset[1])

    def to_ref(u, v):  # map coordinates -> refinement pixels
        return (u - ou + 0.5) * scale - 0.5, (v - ov + 0.5) * scale - 0.5

    def to_map(u, v):
        return (u + 0.5) / scale - 0.5 + ou, (v + 0.5) / scale - 0.5 + ov

    walls = layout.wall_lines
    out = {"floor": list(layout.floor_lines), "ceiling": list(layout.ceiling_lines)}
    moved = []
    for surface, r in radii.items():
        shifts = np.arange(-r * scale, r * scale + 1e-9, step)
        dl, dr = np.meshgrid(shifts, shifts, indexing="ij")
        lines = out[surface]
        for i, line in enumerate(lines):
            if line is None:
                continue
            m, c = line
            # the wall's span along its line: between its wall-wall lines, inside the maps
            lo, hi = -0.5, mw - 0.5
            for j, side in ((i - 1, "left"), (i, "right")):
                if 0 <= j < len(walls):
                    a, b = walls[j]
                    # u = a v + b and v = m u + c meet at u = (a c + b) / (1 - a m)
                    if abs(1 - a * m) > 1e-9:
                        x = (a * c + b) / (1 - a * m)
                        lo, hi = (max(lo, x), hi) if side == "left" else (lo, min(hi, x))
            (u0, _), (u1, _) = to_ref(lo, 0.0), to_ref(hi, 0.0)
            u = np.arange(np.ceil(u0 + margin), np.floor(u1 - margin) + 1.0)
            vm = m * np.array(to_map(u, 0.0)[0]) + c
            v = to_ref(0.0, vm)[1]
            inside = (v >= 1) & (v <= rh - 2) & (u >= 1) & (u <= rw - 2)
            u, v = u[inside], v[inside]
            if len(u) < min_columns:
                continue
            t = (u - u[0]) / max(u[-1] - u[0], 1.0)
            slope = (v[-1] - v[0]) / max(u[-1] - u[0], 1.0)
            n = np.array([-slope, 1.0]) / np.hypot(slope, 1.0)
            vv = v[None, None, :] + dl[..., None] * (1 - t) + dr[..., None] * t  # (S, S, N)
            uu = np.broadcast_to(u, vv.shape)
            d = _bilinear(gu, uu, vv) * n[0] + _bilinear(gv, uu, vv) * n[1]  # (S, S, N, 3)
            score = np.linalg.norm(d.mean(2), axis=-1)
            pick = score
            if sides:
                # the surface's own colour, a band beyond the line on its side
                away = 1.0 if surface == "floor" else -1.0
                band = v[None, :] + away * np.arange(6.0, 15.0)[:, None]
                ref = np.median(_bilinear(small, np.broadcast_to(u, band.shape), band)
                                .reshape(-1, 3), axis=0)
                near = _bilinear(small, uu, vv + away * 1.5).mean(2)   # (S, S, 3)
                far = _bilinear(small, uu, vv - away * 1.5).mean(2)
                pick = (np.linalg.norm(far - ref, axis=-1)
                        - np.linalg.norm(near - ref, axis=-1))
            k = np.unravel_index(int(np.argmax(pick)), pick.shape)
            if (not score[k] > contrast * float(np.median(score))
                    or (dl[k] == 0 and dr[k] == 0)
                    or 0 in k or len(shifts) - 1 in k):  # a peak, not the window's edge
                continue
            va, vb = v[0] + dl[k], v[-1] + dr[k]
            (ma, na), (mb, nb) = to_map(u[0], va), to_map(u[-1], vb)
            m2 = (nb - na) / (mb - ma)
            lines[i] = (float(m2), float(na - m2 * ma))
            moved.append((surface, i, float(dl[k]) / scale, float(dr[k]) / scale))
    res = FittedLayout(layout.room_type, list(walls), out["floor"], out["ceiling"],
                       layout.map_size, dict(layout.extra))
    res.extra["snapped"] = moved
    return res
