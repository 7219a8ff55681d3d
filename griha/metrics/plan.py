"""Plan metrics of the GRIHA contract: area and aspect-ratio errors, matched by room id.

- Area error of a room: ``|A_est - A_gt| / A_gt``.
- Aspect ratio: long side / short side of the minimum-area bounding rectangle;
  aspect error ``|r_est - r_gt| / r_gt``.
- A capture's area (aspect) error is the mean over its ground-truth rooms, in percent; a room
  missing from the estimate counts as 100 %.
"""

from __future__ import annotations

from dataclasses import asdict, dataclass

import numpy as np
from numpy.typing import ArrayLike

from griha.io.plan import Plan, signed_area

__all__ = [
    "polygon_area",
    "min_area_rectangle_sides",
    "aspect_ratio",
    "relative_error",
    "RoomScore",
    "PlanScore",
    "score_plan",
    "PairedDifference",
    "paired_difference",
]


def polygon_area(polygon: ArrayLike) -> float:
    """Area in m² of an (N, 2) simple polygon in metres.

    >>> polygon_area([[0, 0], [4, 0], [4, 3], [0, 3]])
    12.0
    """
    return abs(signed_area(np.asarray(polygon, dtype=np.float64)))


def min_area_rectangle_sides(polygon: ArrayLike) -> tuple[float, float]:
    """(long, short) side lengths in metres of the minimum-area bounding rectangle.

    Uses shapely's ``minimum_rotated_rectangle`` (rotating calipers over the convex hull).

    >>> min_area_rectangle_sides([[0, 0], [4, 0], [4, 3], [0, 3]])
    (4.0, 3.0)
    """
    from shapely.geometry import Polygon

    rect = Polygon(np.asarray(polygon, dtype=np.float64)).minimum_rotated_rectangle
    xy = np.asarray(rect.exterior.coords)[:4]
    a = float(np.linalg.norm(xy[1] - xy[0]))
    b = float(np.linalg.norm(xy[2] - xy[1]))
    return (max(a, b), min(a, b))


def aspect_ratio(polygon: ArrayLike) -> float:
    """Long side / short side of the minimum-area bounding rectangle (>= 1).

    >>> aspect_ratio([[0, 0], [4, 0], [4, 2], [0, 2]])
    2.0
    """
    long_side, short_side = min_area_rectangle_sides(polygon)
    if short_side <= 0:
        raise ValueError("degenerate polygon: its bounding rectangle has zero width")
    return long_side / short_side


def relative_error(estimate: float, truth: float) -> float:
    """``|estimate - truth| / truth`` (a fraction, not percent)."""
    if truth == 0:
        raise ValueError("relative error against a zero ground truth is undefined")
    return abs(estimate - truth) / abs(truth)


@dataclass
class RoomScore:
    """Per-room comparison; errors are fractions (0.02 = 2 %); None fields when missing."""

    id: str
    area_gt: float
    aspect_gt: float
    area_est: float | None
    aspect_est: float | None
    area_error: float
    aspect_error: float
    missing: bool


@dataclass
class PlanScore:
    """A capture's score: mean absolute percentage errors over the ground-truth rooms."""

    area_mape: float
    aspect_mape: float
    missing: list[str]
    rooms: list[RoomScore]
    extra_rooms: list[str]

    @property
    def area_bias(self) -> float:
        """Mean signed area error of the solved rooms, percent (negative: rooms too small).

        NaN when no room is solved. Unlike ``area_mape`` it tells a scale bias from scatter.

        >>> r = [RoomScore("a", 10.0, 1.0, 9.0, 1.0, 0.1, 0.0, False),
        ...      RoomScore("b", 10.0, 1.0, 10.5, 1.0, 0.05, 0.0, False)]
        >>> round(PlanScore(7.5, 0.0, [], r, []).area_bias, 6)
        -2.5
        """
        solved = [r for r in self.rooms if not r.missing and r.area_est is not None]
        if not solved:
            return float("nan")
        return 100.0 * float(np.mean([r.area_est / r.area_gt - 1.0 for r in solved]))

    def to_dict(self) -> dict:
        """JSON-ready dict with keys ``area_mape``, ``aspect_mape``, ``missing``, ``rooms``."""
        return {
            "area_mape": self.area_mape,
            "aspect_mape": self.aspect_mape,
            "missing": list(self.missing),
            "rooms": [asdict(r) for r in self.rooms],
            "extra_rooms": list(self.extra_rooms),
        }


def score_plan(estimate: Plan, ground_truth: Plan) -> PlanScore:
    """Score an estimated plan against its ground truth, room by room (matched by id).

    Returns:
        A :class:`PlanScore` whose ``area_mape`` / ``aspect_mape`` are in percent; a room of
        the ground truth missing from the estimate counts as 100 % for both.

    Raises:
        ValueError: when the ground truth has no rooms.
    """
    if not ground_truth.rooms:
        raise ValueError("ground truth has no rooms: nothing to score")
    est_by_id = {r.id: r for r in estimate.rooms}
    rooms: list[RoomScore] = []
    for gt in ground_truth.rooms:
        a_gt, r_gt = polygon_area(gt.polygon), aspect_ratio(gt.polygon)
        est = est_by_id.get(gt.id)
        if est is None:
            rooms.append(RoomScore(gt.id, a_gt, r_gt, None, None, 1.0, 1.0, True))
            continue
        a_est, r_est = polygon_area(est.polygon), aspect_ratio(est.polygon)
        rooms.append(
            RoomScore(
                gt.id, a_gt, r_gt, a_est, r_est,
                relative_error(a_est, a_gt), relative_error(r_est, r_gt), False,
            )
        )  # fmt: skip
    gt_ids = {r.id for r in ground_truth.rooms}
    return PlanScore(
        area_mape=100.0 * float(np.mean([r.area_error for r in rooms])),
        aspect_mape=100.0 * float(np.mean([r.aspect_error for r in rooms])),
        missing=[r.id for r in rooms if r.missing],
        rooms=rooms,
        extra_rooms=[r.id for r in estimate.rooms if r.id not in gt_ids],
    )


@dataclass(frozen=True)
class PairedDifference:
    """Candidate minus baseline over the same captures (see :func:`paired_difference`).

    Attributes:
        n: captures paired.
        base_mean, cand_mean: the two means (the metric's unit, e.g. % area MAPE).
        base_sd: the baseline's sample standard deviation over the captures (nan for n < 2):
            how much the captures differ among themselves.
        diff_mean: mean of the per-capture differences (candidate - baseline).
        diff_se: its standard error, ``std(d, ddof=1) / sqrt(n)`` (nan for n < 2).
        ci95: (low, high) two-sided 95 % t interval of ``diff_mean`` (nan for n < 2).
        better, worse: captures where the candidate is lower / higher than the baseline.
    """

    n: int
    base_mean: float
    cand_mean: float
    base_sd: float
    diff_mean: float
    diff_se: float
    ci95: tuple[float, float]
    better: int
    worse: int


def paired_difference(base: ArrayLike, cand: ArrayLike) -> PairedDifference:
    """Mean paired difference of an error metric, with its standard error and 95 % t interval.

    Two layout candidates planned on the same floors differ by much less than the floors
    differ among themselves (a floor's area MAPE varies by 3-4 points, its difference between
    candidates by 2-3), so candidates are compared on their per-capture differences.

    Args:
        base: (N,) the baseline's error per capture.
        cand: (N,) the candidate's error on the same captures, in the same order.

    Returns:
        The :class:`PairedDifference`.

    Raises:
        ValueError: when the arrays differ in length, are empty or hold non-finite values.

    >>> d = paired_difference([1.0, 2.0, 3.0], [2.0, 2.0, 5.0])
    >>> d.diff_mean, round(d.diff_se, 4), d.better, d.worse
    (1.0, 0.5774, 0, 2)
    """
    from scipy import stats

    a = np.asarray(base, dtype=np.float64).reshape(-1)
    b = np.asarray(cand, dtype=np.float64).reshape(-1)
    if a.shape != b.shape:
        raise ValueError(f"base and cand differ in length: {a.size} and {b.size} captures")
    if a.size == 0:
        raise ValueError("no captures to pair")
    if not (np.isfinite(a).all() and np.isfinite(b).all()):
        raise ValueError("non-finite error values")
    d = b - a
    n = int(d.size)
    if n > 1:
        se = float(d.std(ddof=1) / np.sqrt(n))
        half = float(stats.t.ppf(0.975, n - 1)) * se
        sd = float(a.std(ddof=1))
    else:
        se = half = sd = float("nan")
    m = float(d.mean())
    return PairedDifference(n=n, base_mean=float(a.mean()), cand_mean=float(b.mean()),
                            base_sd=sd, diff_mean=m, diff_se=se, ci95=(m - half, m + half),
                            better=int((d < 0).sum()), worse=int((d > 0).sum()))
