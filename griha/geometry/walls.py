"""Floor-plane method: a room's walls fitted from the boundary points of all its photos.

Inputs are wall segments: the plan points (metres) of one wall label in one photo. All the
segments of a room are used together: each is assigned to a Manhattan axis, segments of the
same wall are grouped by their offset, and each wall's offset is a robust combination of its
segments (so one bad photo or an occluded stretch cannot pull a wall). The room is the
rectangle of its four walls, in the Manhattan frame ``theta`` (see
:mod:`griha.geometry.manhattan`).
"""

from __future__ import annotations

from dataclasses import dataclass, field, replace
from typing import Literal

import numpy as np
from numpy.typing import ArrayLike, NDArray

from griha.geometry.lines import Line, fit_line_robust, intersect_lines, rotation_2d
from griha.geometry.manhattan import axis_deviation, from_manhattan, to_manhattan

__all__ = [
    "WallSegment",
    "Wall",
    "RoomFit",
    "RoomFitError",
    "segment_from_points",
    "photo_yaw_correction",
    "correct_photo_yaw",
    "fit_room_rectangle",
    "adjust_to_corner_rays",
    "photo_offset",
]


class RoomFitError(ValueError):
    """A room cannot be solved from its segments (the message says why).

    Attributes:
        missing: the sides (``"bottom"``, ``"right"``, ``"top"``, ``"left"``) without a wall,
            when that is the reason; empty otherwise.
    """

    def __init__(self, message: str, missing: list[str] | None = None) -> None:
        super().__init__(message)
        self.missing = list(missing or [])


@dataclass
class WallSegment:
    """Boundary points of one wall label in one photo.

    Attributes:
        frame: the photo's frame id.
        label: the wall label in that photo's layout map.
        points: (N, 2) plan points, metres.
        camera: (2,) plan position of the photo's camera, metres.
        line: robust line fitted to the points.
        axis: 0 when the wall runs along the Manhattan x axis, 1 along y, -1 when neither
            (set by :func:`fit_room_rectangle`).
    """

    frame: str
    label: int
    points: NDArray[np.float64]
    camera: NDArray[np.float64]
    line: Line
    axis: int = -1

    @property
    def length(self) -> float:
        """Extent of the points along the line, metres."""
        s = (self.points - self.line.point) @ self.line.direction
        return float(s.max() - s.min())


@dataclass
class Wall:
    """A fitted wall of a room.

    ``axis`` (0: along x, 1: along y) and ``offset`` (metres) in the Manhattan frame, the
    segments that support it and the spread of their offsets.
    """

    axis: int
    offset: float
    segments: list[WallSegment]
    spread: float
    line: Line | None = None


@dataclass
class RoomFit:
    """The floor-plane fit of one room.

    Attributes:
        polygon: (4, 2) counter-clockwise plan polygon, metres.
        walls: bottom, right, top, left walls (Manhattan frame).
        frames: frame ids of the photos that contributed.
        warnings: problems found on the way.
    """

    polygon: NDArray[np.float64]
    walls: list[Wall]
    frames: list[str]
    warnings: list[str] = field(default_factory=list)


def segment_from_points(
    frame: str, label: int, points: NDArray[np.float64], camera: NDArray[np.float64],
    *, min_points: int = 8, min_length: float = 0.15,
) -> WallSegment | None:
    """A :class:`WallSegment`, or None when it has too few points or is too short (metres)."""
    p = np.asarray(points, dtype=np.float64)
    p = p[np.all(np.isfinite(p), axis=1)]
    if len(p) < min_points:
        return None
    seg = WallSegment(frame, int(label), p, np.asarray(camera, dtype=np.float64),
                      fit_line_robust(p))
    if seg.length < min_length:
        return None
    return seg


def photo_yaw_correction(
    segments: list[WallSegment], theta: float, *, max_deg: float = 8.0
) -> float:
    """A photo's yaw error (radians).

    The length-weighted mean deviation of its wall directions from the Manhattan axes
    (deviations beyond ``max_deg`` are ignored).

    Returns 0.0 when no segment qualifies.
    """
    if not segments:
        return 0.0
    dev = np.array([float(axis_deviation(s.line.angle, theta)) for s in segments])
    w = np.array([s.length * len(s.points) for s in segments])
    m = np.abs(dev) < np.radians(max_deg)
    if not m.any():
        return 0.0
    return float(np.sum(w[m] * dev[m]) / np.sum(w[m]))


def correct_photo_yaw(segments: list[WallSegment], angle: float) -> list[WallSegment]:
    """Turn a photo's segments about its camera by ``-angle`` radians (undo a yaw error)."""
    R = rotation_2d(-angle)
    out = []
    for s in segments:
        p = (s.points - s.camera) @ R.T + s.camera
        out.append(WallSegment(s.frame, s.label, p, s.camera, fit_line_robust(p)))
    return out


def _robust_offset(values: NDArray[np.float64], weights: NDArray[np.float64]) -> float:
    med = float(np.median(values))
    mad = float(np.median(np.abs(values - med)))
    keep = np.abs(values - med) <= max(3.0 * 1.4826 * mad, 0.03)
    return float(np.sum(weights[keep] * values[keep]) / np.sum(weights[keep]))


def _consensus_group(
    segs: list[WallSegment], offs: NDArray[np.float64], centre: float, side: int, ax: int,
    theta: float, frame_weights: dict[str, float] | None = None,
) -> list[int] | None:
    """Indices of the segments on one side of the room that most photos agree on.

    Every segment's offset is a candidate wall; a segment agrees with it when within
    ``0.15 + 0.03 r`` metres (``r``: the segment's distance from its camera, since a boundary
    pixel's footprint grows with distance). The candidate with the most distinct photos
    agreeing wins (with ``frame_weights``, the largest sum of the agreeing photos' weights,
    1 for a photo not listed), ties broken by the agreeing segments' points weighted by
    ``1 / (1 + r^2)`` (near segments are better measured). None when no segment lies on that
    side.
    """
    idx = [k for k in range(len(segs)) if (offs[k] - centre) * side > 0]
    if not idx:
        return None
    r = np.array([
        float(np.linalg.norm(np.median(segs[k].points, axis=0) - segs[k].camera)) for k in idx
    ])
    tol = 0.15 + 0.03 * r
    w = np.array([len(segs[k].points) for k in idx]) / (1.0 + r**2)
    o = offs[idx]
    frames = [segs[k].frame for k in idx]
    best, best_key = None, (-1.0, -1.0)
    for c in o:
        inl = np.abs(o - c) <= tol
        agree = {f for f, i in zip(frames, inl, strict=True) if i}
        votes = (float(len(agree)) if frame_weights is None
                 else float(sum(frame_weights.get(f, 1.0) for f in agree)))
        key = (votes, float(w[inl].sum()))
        if key > best_key:
            best, best_key = inl, key
    assert best is not None
    return [k for k, i in zip(idx, best, strict=True) if i]


def fit_room_rectangle(
    segments: list[WallSegment],
    theta: float,
    *,
    fixed_directions: bool = True,
    axis_tolerance_deg: float = 20.0,
    merge_distance: float = 0.3,
    fill_missing: bool = False,
    support: str = "points",
    corner_rays: list[tuple[NDArray[np.float64], NDArray[np.float64]]] | None = None,
    corner_adjust: bool = False,
    wall_sd: float = 0.05,
    ray_sd: float = 0.01,
    photo_offset: Literal["mean", "outer"] | float = "mean",
    range_power: float = 0.0,
    cameras: ArrayLike | None = None,
    camera_margin: float = 0.3,
    outer_gap: float | None = None,
    frame_weights: dict[str, float] | None = None,
) -> RoomFit:
    """Fit a rectangular room to all of its photos' wall segments together.

    Steps: each segment is assigned to the Manhattan axis nearest to its direction (segments
    more than ``axis_tolerance_deg`` off both axes are dropped with a warning); its offset is
    the median of its points' coordinate across the axis; offsets on each axis are grouped
    (single linkage, ``merge_distance`` metres); on each axis the best-supported group on
    either side of the cameras is a wall (or, with ``support="consensus"``, the offset most
    photos agree on), whose offset is the mean of its segments' offsets
    after rejecting outliers (3 MAD, each photo counting once: the mean of its segments in the
    group, or with ``photo_offset="outer"`` the one farthest out). The room is the rectangle of
    the four walls; with ``fixed_directions=False`` each wall is instead a free robust line
    through all its points and the polygon has the four lines' intersections as corners.

    Args:
        segments: the room's wall segments, plan metres.
        theta: Manhattan angle, radians.
        fixed_directions: walls along the Manhattan axes (local regularisation).
        axis_tolerance_deg: degrees.
        merge_distance: metres.
        support: ``"points"``: on each side the group (single linkage) with the most points is
            the wall; ``"consensus"``: the offset that most photos agree on (see
            :func:`_consensus_group`), robust to a photo whose learned boundary puts a wall
            far off.
        fill_missing: a side without a wall gets one at the 5th / 95th percentile of all the
            room's boundary points across that axis (for learned layouts, whose boundaries
            are often split into the wrong walls), with a warning; only with
            ``fixed_directions``.
        corner_rays: with ``fill_missing``, ``(camera, direction)`` plan rays (metres, unit
            vector) towards the room's vertical corner edges that photos show (where two walls
            meet in their layouts). A side without a wall is placed where such rays meet the
            neighbouring walls that were found, on its side of the cameras (the median), and
            only without such a ray at the percentile.
        corner_adjust: with ``corner_rays`` and ``fixed_directions``, adjust the four walls
            so that the rectangle's corners also lie on the rays (weighted least squares,
            Huber weights; see :func:`adjust_to_corner_rays`): camera positions and corner
            azimuths measure the room's shape independently of the floor boundary.
        wall_sd: metres, ``corner_adjust``: the standard deviation of a wall's offset from one
            photo (or the spread of its photos' offsets, if larger).
        ray_sd: radians, ``corner_adjust``: the standard deviation of a corner ray's azimuth.
        photo_offset: how a photo with several segments in a wall's group counts once:
            ``"mean"``, their offsets' mean; ``"outer"``, the offset farthest from the room's
            cameras. A wall's foot is the farthest boundary a photo sees on that side:
            furniture along the wall only adds runs in front of it (a learned boundary that
            stops at a desk), never behind. A number ``w`` in [0, 1]: the mean moved ``w`` of
            the way to the outer run (0 is ``"mean"``, 1 ``"outer"``).
        range_power: the photos' offsets are averaged with weights ``(1 + r^2)^(-p/2)``,
            ``r`` (metres) the distance from the photo's camera to its segment's points (the
            median point; with ``"mean"`` the mean over its segments): a boundary pixel's
            footprint on the floor grows as ``r^2``, so far views measure a wall less well.
            0: every photo weighs the same.
        cameras: (N, 2) plan metres or None, with ``fixed_directions``: where the room's own
            photos were taken from, inside the room. A wall with one of them outside it (a
            side placed from stray evidence: no wall segment, a corner ray that met the
            wrong wall) moves out to ``camera_margin`` metres beyond the farthest one, with
            a warning: the true wall lies at least there.
        camera_margin: metres, see ``cameras``.
        outer_gap: metres or None: a photo's outer run (``photo_offset``) is averaged with
            its runs that lie within this distance inside it (one wall foot seen in pieces,
            whose farthest piece is the farthest by noise), while runs farther in (the foot
            of furniture) are still passed over. None: the outer run alone.
        frame_weights: with ``support="consensus"``, each photo's vote (frame id -> weight;
            1 for a photo not listed; None: every photo votes 1), such as how firmly the
            layout network's maps support the photo's wall-floor line.

    Returns:
        The :class:`RoomFit`.

    Raises:
        RoomFitError: when a side of the room has no wall (the message names it).
    """
    if outer_gap is not None and not (isinstance(outer_gap, (int, float))
                                      and np.isfinite(outer_gap) and outer_gap >= 0):
        raise ValueError(f"outer_gap: expected metres >= 0 or None, got {outer_gap!r}")
    if isinstance(photo_offset, str):
        if photo_offset not in ("mean", "outer"):
            raise ValueError(f"photo_offset: expected 'mean', 'outer' or a number in [0, 1], "
                             f"got {photo_offset!r}")
        outer_share = 1.0 if photo_offset == "outer" else 0.0
    elif isinstance(photo_offset, (int, float)) and 0.0 <= photo_offset <= 1.0:
        outer_share = float(photo_offset)
    else:
        raise ValueError(f"photo_offset: expected 'mean', 'outer' or a number in [0, 1], "
                         f"got {photo_offset!r}")
    if not np.isfinite(range_power) or range_power < 0:
        raise ValueError(f"range_power: expected a number >= 0, got {range_power!r}")
    if not segments:
        raise RoomFitError("no wall-floor boundary seen in any photo")
    warnings: list[str] = []
    cams = np.stack([s.camera for s in segments])
    centre = to_manhattan(cams.mean(0), theta)
    used: list[WallSegment] = []
    askew: dict[str, list[tuple[int, float]]] = {}  # frame -> (label, degrees), one warning each
    for s in segments:
        dev = float(axis_deviation(s.line.angle, theta))
        if abs(dev) > np.radians(axis_tolerance_deg):
            askew.setdefault(s.frame, []).append((s.label, float(np.degrees(dev))))
            continue
        ang_m = s.line.angle - theta
        along_x = abs(np.cos(ang_m)) >= abs(np.sin(ang_m))
        s.axis = 0 if along_x else 1
        used.append(s)
    for frame, items in askew.items():
        if len(items) == 1:
            label, deg = items[0]
            warnings.append(f"{frame}: wall label {label} runs {deg:+.0f} deg off the "
                            "building's axes; ignored")
        else:
            degs = [d for _, d in items]
            warnings.append(f"{frame}: {len(items)} wall segments run {min(degs):+.0f} to "
                            f"{max(degs):+.0f} deg off the building's axes; ignored")
    walls: dict[tuple[int, int], Wall] = {}
    names = {(0, -1): "bottom", (1, 1): "right", (0, 1): "top", (1, -1): "left"}
    for ax in (0, 1):
        segs = [s for s in used if s.axis == ax]
        offs = np.array([np.median(to_manhattan(s.points, theta)[:, 1 - ax]) for s in segs])
        order = np.argsort(offs)
        groups: list[list[int]] = []
        for k in order:
            if groups and offs[k] - offs[groups[-1][-1]] <= merge_distance:
                groups[-1].append(int(k))
            else:
                groups.append([int(k)])
        for side in (-1, 1):
            if support == "consensus":
                g = _consensus_group(segs, offs, centre[1 - ax], side, ax, theta,
                                     frame_weights)
                if g is None:
                    continue
            else:
                cands = []
                for g in groups:
                    mean_off = float(np.mean(offs[g]))
                    if (mean_off - centre[1 - ax]) * side <= 0:
                        continue
                    sup = float(sum(len(segs[k].points) for k in g))
                    cands.append((sup, mean_off, g))
                if not cands:
                    continue
                if len(cands) > 1:
                    warnings.append(
                        f"{names[(ax, side)]} side: {len(cands)} candidate walls; the room is "
                        "not a rectangle or a photo is off; used the best supported"
                    )
                _, _, g = max(cands, key=lambda c: c[0])
            # each photo counts once: average per-frame offsets
            per_frame: dict[str, list[tuple[float, float]]] = {}
            for k in g:
                r_k = float(np.linalg.norm(np.median(segs[k].points, axis=0) - segs[k].camera))
                per_frame.setdefault(segs[k].frame, []).append((float(offs[k]), r_k))
            pick = [(max if side > 0 else min)(v, key=lambda t: t[0])
                    for v in per_frame.values()]
            if outer_gap is not None:  # the outer run with the runs just inside it
                pick = [tuple(np.mean([t for t in v if abs(t[0] - o[0]) <= outer_gap], axis=0))
                        for v, o in zip(per_frame.values(), pick, strict=True)]
            mean_vals = np.array([np.mean([t[0] for t in v]) for v in per_frame.values()])
            vals = (1.0 - outer_share) * mean_vals + outer_share * np.array([t[0] for t in pick])
            if outer_share == 1.0:
                ranges = np.array([t[1] for t in pick])
            else:
                ranges = np.array([np.mean([t[1] for t in v]) for v in per_frame.values()])
            off = _robust_offset(vals, (1.0 + ranges**2) ** (-0.5 * range_power))
            wsegs = [segs[k] for k in g]
            spread = float(vals.max() - vals.min()) if len(vals) > 1 else 0.0
            line = None
            if not fixed_directions:
                line = fit_line_robust(np.concatenate([s.points for s in wsegs]))
            walls[(ax, side)] = Wall(ax, off, wsegs, spread, line)
    missing = [names[k] for k in names if k not in walls]
    if missing and fill_missing and fixed_directions:
        allp = to_manhattan(np.concatenate([s.points for s in segments]), theta)
        for (ax, side), name in names.items():
            if (ax, side) in walls:
                continue
            cands = _corner_ray_offsets(corner_rays or [], walls, ax, side, centre, theta)
            if cands:
                off = float(np.median(cands))
                walls[(ax, side)] = Wall(ax, off, [], float("nan"))
                warnings.append(f"{name} side: no wall segment; placed where {len(cands)} "
                                "photo(s) see the room's corners on the neighbouring walls")
                continue
            c = allp[:, 1 - ax]
            beyond = c[(c - centre[1 - ax]) * side > 0]
            if len(beyond) < 8:
                continue
            off = float(np.percentile(c, 95 if side > 0 else 5))
            walls[(ax, side)] = Wall(ax, off, [], float("nan"))
            warnings.append(f"{name} side: no wall segment; placed at the boundary points' "
                            f"{'95th' if side > 0 else '5th'} percentile")
        missing = [names[k] for k in names if k not in walls]
    if missing:
        raise RoomFitError(
            f"no wall found on the {', '.join(missing)} side(s) of the room "
            f"({len(used)} usable wall segments)", missing
        )
    if corner_adjust and corner_rays and fixed_directions:
        n_used = adjust_to_corner_rays(walls, corner_rays, theta, wall_sd=wall_sd,
                                       ray_sd=ray_sd)
        if n_used:
            warnings.append(f"walls adjusted to {n_used} photo(s)' corner rays")
    if cameras is not None and len(cameras) and fixed_directions:
        cams_m = to_manhattan(np.asarray(cameras, dtype=np.float64).reshape(-1, 2), theta)
        warnings.extend(_contain_cameras(walls, cams_m, camera_margin, names))
    b, r, t, lf = walls[(0, -1)], walls[(1, 1)], walls[(0, 1)], walls[(1, -1)]
    if fixed_directions:
        rect_m = np.array(
            [[lf.offset, b.offset], [r.offset, b.offset], [r.offset, t.offset],
             [lf.offset, t.offset]]
        )  # fmt: skip
        polygon = from_manhattan(rect_m, theta)
    else:
        lines = [w.line for w in (b, r, t, lf)]
        assert all(ln is not None for ln in lines)
        polygon = np.stack(
            [intersect_lines(lines[i - 1], lines[i]) for i in range(4)]  # type: ignore[arg-type]
        )
    if not (r.offset > lf.offset and t.offset > b.offset):
        raise RoomFitError("walls cross: the fitted rectangle is empty")
    frames = sorted({s.frame for s in used})
    return RoomFit(polygon=polygon, walls=[b, r, t, lf], frames=frames, warnings=warnings)


def _contain_cameras(walls: dict[tuple[int, int], Wall], cams_m: NDArray[np.float64],
                     margin: float, names: dict[tuple[int, int], str]) -> list[str]:
    """Move each wall with a camera beyond it out to ``margin`` beyond the farthest camera.

    ``walls`` ((axis, side) -> :class:`Wall`, Manhattan frame) is updated in place;
    ``cams_m`` (N, 2) Manhattan-frame metres. Returns the warnings.
    """
    cams_m = cams_m[np.all(np.isfinite(cams_m), axis=1)]
    out: list[str] = []
    if not len(cams_m):
        return out
    for (ax, side), wall in walls.items():
        far = float((cams_m[:, 1 - ax] * side).max())  # the farthest camera towards the wall
        if far > wall.offset * side:
            new = side * (far + margin)
            n = int((cams_m[:, 1 - ax] * side > wall.offset * side).sum())
            out.append(f"{names[(ax, side)]} side: {n} of the room's own camera(s) stood "
                       f"outside it; moved out {abs(new - wall.offset):.2f} m to {margin:g} m "
                       "beyond them")
            walls[(ax, side)] = replace(wall, offset=new)
    return out


def adjust_to_corner_rays(
    walls: dict[tuple[int, int], Wall],
    rays: list[tuple[NDArray[np.float64], NDArray[np.float64]]],
    theta: float,
    *,
    wall_sd: float = 0.05,
    ray_sd: float = 0.01,
    max_angle_deg: float = 10.0,
    huber: float = 2.0,
) -> int:
    """Move a rectangle's four walls so that its corners also lie on the photos' corner rays.

    Unknowns: the offsets ``X0, X1`` (left, right) and ``Y0, Y1`` (bottom, top), Manhattan
    frame. Each wall's own offset is an observation with standard deviation ``max(wall_sd,
    spread / 2) / sqrt(photos)`` (1 m for a wall placed without segments). A ray from camera
    ``p`` along unit ``d`` (Manhattan frame) is assigned to the corner ``(X, Y)`` nearest to
    it in angle (within ``max_angle_deg``, in front of the camera); the corner's distance
    from the ray, ``d_x (Y - p_y) - d_y (X - p_x)``, is linear in two offsets, with standard
    deviation ``ray_sd`` times the corner's distance (at least 0.5 m). Solved by iteratively
    reweighted least squares (Huber at ``huber`` standard deviations). Changes ``walls`` in
    place.

    Returns:
        The number of rays used (0: nothing changed).
    """
    keys = [(1, -1), (1, 1), (0, -1), (0, 1)]  # X0, X1, Y0, Y1
    if any(k not in walls for k in keys):
        return 0
    o0 = np.array([walls[k].offset for k in keys])
    rows, rhs, sds = [], [], []
    for i, k in enumerate(keys):
        w = walls[k]
        n = len({sg.frame for sg in w.segments})
        sd = max(wall_sd, 0.5 * w.spread if np.isfinite(w.spread) else 0.0) / np.sqrt(n) \
            if n else 1.0
        row = np.zeros(4)
        row[i] = 1.0
        rows.append(row)
        rhs.append(o0[i])
        sds.append(sd)
    n_wall = len(rows)
    max_angle = np.radians(max_angle_deg)
    for cam, d in rays:
        p, dm = to_manhattan(cam, theta), to_manhattan(d, theta)
        best = None
        for ix in (0, 1):
            for iy in (2, 3):
                v = np.array([o0[ix], o0[iy]]) - p
                along = float(v @ dm)
                if along <= 0:
                    continue
                ang = float(np.arctan2(abs(dm[0] * v[1] - dm[1] * v[0]), along))
                if ang <= max_angle and (best is None or ang < best[0]):
                    best = (ang, ix, iy, float(np.linalg.norm(v)))
        if best is None:
            continue
        _, ix, iy, dist = best
        row = np.zeros(4)
        row[ix], row[iy] = -dm[1], dm[0]
        rows.append(row)
        rhs.append(dm[0] * p[1] - dm[1] * p[0])
        sds.append(ray_sd * max(dist, 0.5))
    if len(rows) == n_wall:
        return 0
    A, b, sd = np.array(rows), np.array(rhs), np.array(sds)
    w = np.ones(len(b))
    o = o0.copy()
    for _ in range(5):
        iv = w / sd**2
        o = np.linalg.solve((A * iv[:, None]).T @ A, (A * iv[:, None]).T @ b)
        z = np.abs(A @ o - b) / sd
        w = np.where(z <= huber, 1.0, huber / np.maximum(z, 1e-12))
    if not (o[1] > o[0] and o[3] > o[2]):
        return 0
    for i, k in enumerate(keys):
        walls[k].offset = float(o[i])
    return len(rows) - n_wall


def _corner_ray_offsets(
    rays: list[tuple[NDArray[np.float64], NDArray[np.float64]]], walls: dict, ax: int,
    side: int, centre: NDArray[np.float64], theta: float, *, min_angle_deg: float = 20.0,
) -> list[float]:
    """Offsets of a missing wall (axis ``ax``, ``side`` of the cameras) from corner rays.

    A corner of the missing wall lies on a neighbouring wall (the other axis, at its offset
    ``w``); a ray from camera ``p`` along ``d`` reaches that wall's line at ``t = (w - p) / d``
    (Manhattan coordinates along ``ax``), where the corner's coordinate across ``ax`` is the
    missing wall's offset. Rays that meet the line behind the camera, at less than
    ``min_angle_deg``, or on the other side of the cameras are not that corner's.
    """
    out = []
    sin_min = np.sin(np.radians(min_angle_deg))
    for side_n in (-1, 1):
        nb = walls.get((1 - ax, side_n))
        if nb is None:
            continue
        for cam, d in rays:
            p, dm = to_manhattan(cam, theta), to_manhattan(d, theta)
            if abs(dm[ax]) < sin_min:
                continue
            t = (nb.offset - p[ax]) / dm[ax]
            if t <= 0:
                continue
            off = float(p[1 - ax] + t * dm[1 - ax])
            if (off - centre[1 - ax]) * side > 0:
                out.append(off)
    return out


def photo_offset(
    segments: list[WallSegment], polygon: NDArray[np.float64], theta: float,
    *, max_residual: float = 0.3,
) -> NDArray[np.float64]:
    """The plan translation (2,) that moves one photo's wall segments onto its room's walls.

    A photo's own pose error shifts everything it sees; the room's walls, fitted from all its
    photos, show that shift. Each segment is compared with the nearest parallel side of the
    (rectilinear, Manhattan-frame) room polygon; the offset across each axis is the median
    residual of that axis's segments (0 for an axis the photo sees no wall along, or when the
    residuals exceed ``max_residual`` metres).

    Args:
        segments: one photo's (yaw-corrected) segments, plan metres.
        polygon: (N, 2) the room's final polygon, plan metres.
        theta: Manhattan angle, radians.
        max_residual: metres.

    Returns:
        (2,) plan translation in metres to add to the photo's camera position.
    """
    from griha.geometry.polygons import rectilinear_sides

    sides = rectilinear_sides(to_manhattan(polygon, theta))
    shift_m = np.zeros(2)
    if sides is None:
        return shift_m
    axes, offsets = sides
    for ax in (0, 1):
        res = []
        for s in segments:
            ang_m = s.line.angle - theta
            seg_ax = 0 if abs(np.cos(ang_m)) >= abs(np.sin(ang_m)) else 1
            if seg_ax != ax or not np.any(axes == ax):
                continue
            off = float(np.median(to_manhattan(s.points, theta)[:, 1 - ax]))
            cand = offsets[axes == ax]
            r = float(cand[np.argmin(np.abs(cand - off))] - off)
            if abs(r) <= max_residual:
                res.append(r)
        if res:
            shift_m[1 - ax] = float(np.median(res))
    return from_manhattan(shift_m, theta)
