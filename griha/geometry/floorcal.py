"""Floor-plane method: self-calibration of the floor height per room, without depth.

Rays are intersected with the floor ``h`` metres below each camera, ``h = t_y - floor_y``.
Vertical pose drift makes the cameras' ``t_y`` wrong by a few centimetres per room against the
capture's single ``floor_y``; a height error scales everything a photo sees on the floor
radially about the camera's foot point by ``h' / h``, so rooms shrink or grow while their shapes
stay right.

Within a room the photos see the same walls from different standpoints and heights. Raising the
floor under photo ``k`` by ``delta_k`` metres (its camera ``delta_k`` lower above it) moves the
offset of one of its wall segments (the median coordinate of its points across the wall, in the
Manhattan frame) from ``o`` to

    o(delta) = o - delta * a,    a = (o - c) / h

with ``c`` the camera's coordinate across the wall and ``h`` its height. Photos that see a wall
from different distance-to-height ratios ``a`` disagree about it unless ``delta`` is right, so
the joint wall-fit residual ``sum_k rho(o_k - delta_k a_k - w_wall(k))`` measures ``delta``. The
residual is linear in ``delta`` and the wall offsets ``w``, so it is minimised exactly
(iteratively reweighted least squares, Huber weights, each photo counting once per wall; the
wall offsets are eliminated by centring within each wall) instead of searched.

Vertical drift grows with the path walked, so the offsets of all rooms are modelled together:
``delta_k = a + b s_k + u_room`` with ``s_k`` the path length (from the poses, in capture order)
up to photo ``k``, and Gaussian priors ``a ~ N(0, prior_offset)`` (``floor_y`` is right where
tracking started), ``b ~ N(0, prior_rate)`` per metre and ``u`` with a Cauchy-like prior of
scale ``prior_room`` (drift that is not linear in the path; a room far off the trend, as after
a jump of the tracking, is let go). Within each room, the photos' horizontal positions may
also slide with the path walked (one rate per room and axis, prior ``prior_slide``), which
would otherwise read as a height error. A room whose own photos give little evidence follows
the capture's trend, and so does a room whose walls cannot be grouped into four sides (its
own photos give no rows at all); a capture with little evidence at all keeps ``floor_y``
(``delta = 0``).
With one room (or ``path`` None) the model is one offset per room. After each solve, the walls
are regrouped with the corrected heights (:func:`~griha.geometry.walls.fit_room_rectangle`) and
solved again.

The ceiling levels the photos too (``ceilings``, optional). A photo that shows a wall's foot and
its top edge at the same azimuth measures the ceiling's height above the floor as ``T_k``
(:mod:`griha.geometry.ceiling`) with its own camera height ``h``; with the floor raised by
``delta`` that becomes ``T_k (h - delta) / h``, so

    T_k = T + delta_k * b,    b = T_k / h

with ``T`` the storey's ceiling height, one unknown eliminated like a wall offset. The walls
only tell photos apart that see the same wall from different distance-to-height ratios; the
ceiling ties every room to the same plane, so the drift between rooms is measured instead of
following the trend's prior. Each room gives one row, the mean of its photos' (within a room
the photos' heights differ only by the drift over a few metres of path, which their rows
would measure as a drift rate, badly), and the ceiling is used only when two rooms or more
measure it. It assumes one ceiling height for the storey
(rooms that differ are down-weighted by the Huber weights). A learned boundary that stops at
furniture measures ``T_k`` too low, but alike in most photos, which ``T`` absorbs.

Each photo's own pose errors may be modelled too (``prior_tilt``, ``prior_shift``): gravity a
fraction of a degree off tilts its rays, which moves a wall ``D`` metres away by about
``(D**2 + h**2) / h`` times the tilt (centimetres at 5 m for 0.3 degrees), plus its own yaw
and position jitter. These terms enter the same linear model (rows binned along each wall so
a tilt's bend is seen), and :func:`correct_photo_errors` removes what they found from the
photo's points before the room is fitted. Two tilts can mimic any pair of wall shifts of a
corner photo, so a height error that all of a room's photos share (an offset without a trend,
a jump of the tracking) would be spread into their tilts if the room's prior held it near the
trend: the walls-only solve runs first, and the joint solve takes each such room's prior from
it (its own estimate and standard error); which rooms are let go, and whether a room's own
evidence suffices, is judged without the per-photo terms.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike, NDArray

from griha.geometry.lines import Line, fit_line_robust
from griha.geometry.manhattan import from_manhattan, to_manhattan
from griha.geometry.walls import RoomFitError, WallSegment, fit_room_rectangle

__all__ = ["FloorCalibration", "scale_segments", "correct_photo_errors", "calibrate_floors",
           "offset_trend"]


@dataclass
class FloorCalibration:
    """The floor calibration of one room.

    Attributes:
        offset: metres the room's floor is raised (its cameras' heights ``h - offset``): the
            mean over its photos of the per-photo offsets applied (0.0 when not applied).
        std: standard error of ``offset`` (metres; NaN when not estimated).
        own: the room's own estimate from its photos alone, offset regression only (metres;
            NaN when none).
        own_std: the standard error of the room's own estimate (metres; NaN or inf when
            none); with the ceiling, of its departure from the trend given its own photos
            (the other rooms' terms marginalised, the per-photo error terms left out).
        walls: walls of the room seen by at least two photos.
        applied: whether the offsets were applied.
        warning: a problem found (weak evidence, refused estimate), or None.
        sigma: metres, the robust residual scale of the capture's wall fit (the photos'
            disagreement left after the calibration).
        photo_errors: with per-photo error terms, per frame id of the room its estimated
            ``(yaw, tilt_1, tilt_2, shift_x, shift_y)`` (radians; metres along the Manhattan
            axes), which :func:`correct_photo_errors` removes; None without them.
        departure: metres, the room's departure from the trend (its offset without a trend)
            where its own photos measure it and it was let go from the trend (None otherwise).
    """

    offset: float
    std: float
    own: float
    own_std: float
    walls: int
    applied: bool
    warning: str | None = None
    sigma: float = float("nan")
    photo_errors: dict[str, tuple[float, float, float, float, float]] | None = None
    departure: float | None = None


def scale_segments(
    segments: list[WallSegment], heights: dict[str, float], offset: float | dict[str, float]
) -> list[WallSegment]:
    """Segments as seen with the floor raised by ``offset`` metres (one, or per frame id).

    Each photo's points move radially about its camera by ``(h - offset) / h``, exactly what
    intersecting its rays with the raised floor gives.

    Args:
        segments: wall segments (plan metres).
        heights: per frame id, the camera height above the floor used for its rays (metres).
        offset: metres, for all segments or per frame id (missing frames: 0).

    Returns:
        New segments (their lines scaled alike); the inputs are unchanged.
    """
    out = []
    for s in segments:
        d = offset.get(s.frame, 0.0) if isinstance(offset, dict) else offset
        if d == 0.0:
            out.append(s)
            continue
        f = (heights[s.frame] - d) / heights[s.frame]
        p = s.camera + (s.points - s.camera) * f
        # a scaling about the camera keeps directions: the line scales with its points
        line = Line(s.camera + (s.line.point - s.camera) * f, s.line.direction)
        out.append(WallSegment(s.frame, s.label, p, s.camera, line, s.axis))
    return out


def photo_error_shift(
    rel: NDArray, h: float, errors: tuple[float, float, float, float, float]
) -> NDArray:
    """How a photo's own pose errors move its floor points (linearised).

    Args:
        rel: (N, 2) points minus the camera's foot point, Manhattan frame, metres.
        h: the camera's height above the floor, metres.
        errors: ``(yaw, tilt_1, tilt_2, shift_x, shift_y)``: radians about the vertical and
            about two horizontal axes, metres along the Manhattan axes (the parameters of
            :func:`calibrate_floors` with per-photo terms).

    Returns:
        (N, 2) displacement of each point, metres: the yaw turns it about the camera, a tilt
        moves it radially by ``-(D**2 + h**2) / h`` times the tilt's component about the axis
        across its direction (``D`` its distance), a shift moves it alike.
    """
    yaw, t1, t2, sx, sy = errors
    dist = np.maximum(np.linalg.norm(rel, axis=1), 1e-6)
    perp = np.stack([-rel[:, 1], rel[:, 0]], 1)
    radial = -(dist**2 + h**2) / h * (t1 * -rel[:, 1] + t2 * rel[:, 0]) / dist
    return yaw * perp + rel / dist[:, None] * radial[:, None] + np.array([sx, sy])


def correct_photo_errors(
    segments: list[WallSegment], heights: dict[str, float], theta: float,
    errors: dict[str, tuple[float, float, float, float, float]],
) -> list[WallSegment]:
    """Segments with each photo's estimated own pose errors removed (:func:`photo_error_shift`).

    Args:
        segments: wall segments (plan metres), as the calibration saw them (before
            :func:`scale_segments`).
        heights: per frame id, the camera height above the floor (metres).
        theta: Manhattan angle of the calibration, radians.
        errors: per frame id ``(yaw, tilt_1, tilt_2, shift_x, shift_y)``; frames absent are
            left as they are.

    Returns:
        New segments (lines refitted, cameras moved by the shift); the inputs are unchanged.
    """
    out = []
    for s in segments:
        e = errors.get(s.frame)
        if e is None:
            out.append(s)
            continue
        pm, cm = to_manhattan(s.points, theta), to_manhattan(s.camera, theta)
        pm = pm - photo_error_shift(pm - cm, heights[s.frame], e)
        cam = from_manhattan(cm - np.array(e[3:]), theta)
        p = from_manhattan(pm, theta)
        out.append(WallSegment(s.frame, s.label, p, cam, fit_line_robust(p), s.axis))
    return out


def _rows(segments: list[WallSegment], scaled: list[WallSegment], heights: dict[str, float],
          theta: float, bins: int = 1, support: str = "points",
          cache: dict | None = None, range_power: float = 0.0,
          frame_weights: dict[str, float] | None = None) -> list[tuple]:
    """Rows ``(wall, frame, o, a, weight, j_yaw, j_tilt_1, j_tilt_2)`` at delta 0.

    One row per bin of each photo's segment on each wall seen by two photos or more (``bins``
    stretches along the wall; the weights make each photo count once per wall): the bin's
    offset ``o``, the height ratio ``a`` and the offset's derivatives for the photo's yaw and
    tilt errors (radians). ``cache``: a dict kept between calls on the same segments and
    heights (a segment's rows depend on its wall's axis only, not on the grouping).
    ``range_power``: each photo's rows also weigh ``(1 + a^2)^(-p/2)`` (a boundary pixel's
    footprint across the wall grows as ``h (1 + a^2)``); 0: not at all.
    """
    fit = fit_room_rectangle(scaled, theta, support=support, frame_weights=frame_weights)
    src = {(s.frame, s.label): s for s in segments}
    rows = []
    for w, wall in enumerate(fit.walls):
        ax = wall.axis
        per_frame: dict[str, list[tuple]] = {}
        for s in wall.segments:
            key = (s.frame, s.label, ax, bins)
            if cache is not None and key in cache:
                per_frame.setdefault(s.frame, []).extend(cache[key])
                continue
            s0 = src[(s.frame, s.label)]
            pm = to_manhattan(s0.points, theta)
            cm = to_manhattan(s0.camera, theta)
            h = heights[s.frame]
            o_all = float(np.median(pm[:, 1 - ax]))
            a = (o_all - cm[1 - ax]) / h
            nb = max(1, min(bins, len(pm) // 4))
            order = np.argsort(pm[:, ax])
            vals = []
            for chunk in np.array_split(order, nb):
                q = pm[chunk]
                o = float(np.median(q[:, 1 - ax])) if nb > 1 else o_all
                v = np.median(q, axis=0) - cm
                v[1 - ax] = o - cm[1 - ax]
                dist = max(float(np.linalg.norm(v)), 1e-6)
                rot = np.array([-v[1], v[0]])
                radial = -(dist**2 + h**2) / h * (v[1 - ax] / dist)
                vals.append((o, a, float(rot[1 - ax]), radial * -v[1] / dist,
                             radial * v[0] / dist))
            if cache is not None:
                cache[key] = vals
            per_frame.setdefault(s.frame, []).extend(vals)
        if len(per_frame) < 2:
            continue
        for fid, vals in per_frame.items():  # each photo once per wall
            for v in vals:
                wt = (1.0 + v[1] ** 2) ** (-0.5 * range_power) / len(vals)
                rows.append((w, fid, v[0], v[1], wt, v[2], v[3], v[4]))
    return rows


def _centre(x: NDArray, g: NDArray, w: NDArray, n: int) -> NDArray:
    """``x`` minus its weighted mean within each group ``g`` (columns of a 2-D ``x``)."""
    sw = np.maximum(np.bincount(g, w, n), 1e-12)
    if x.ndim == 1:
        return x - (np.bincount(g, w * x, n) / sw)[g]
    one_hot = np.zeros((len(g), n))
    one_hot[np.arange(len(g)), g] = 1.0
    return x - ((one_hot.T @ (w[:, None] * x)) / sw[:, None])[g]


def calibrate_floors(
    rooms: dict[str, list[WallSegment]],
    heights: dict[str, float],
    theta: float,
    *,
    path: dict[str, float] | None = None,
    prior_offset: float = 0.03,
    prior_rate: float = 0.01,
    prior_room: float = 0.01,
    prior_slide: float = 0.01,
    max_std: float = 0.04,
    release_std: float = 0.01,
    prior_tilt: float = 0.0,
    prior_shift: float = 0.0,
    tilt_bins: int = 6,
    max_offset: float = 0.4,
    huber: float = 0.03,
    min_sigma: float = 0.005,
    rounds: int = 3,
    support: str = "points",
    ceilings: dict[str, tuple[float, float, float]] | None = None,
    ceiling_sigma: float = 0.015,
    ceiling_tilt: float = 0.005,
    ceiling_photo_sigma: float = 0.0,
    room_prior: dict[str, tuple[float, float]] | None = None,
    row_cache: dict | None = None,
    start: dict[str, float] | None = None,
    range_power: float = 0.0,
    frame_weights: dict[str, float] | None = None,
) -> tuple[dict[str, float], dict[str, FloorCalibration]]:
    """Estimate per-photo floor offsets from the photos' disagreement about their rooms' walls.

    Args:
        rooms: per room id, its (yaw-corrected) wall segments from all its photos, plan metres.
        heights: per frame id, the camera height above the floor used for its rays (metres).
        theta: Manhattan angle, radians.
        path: per frame id, the path length (metres) from the capture's first photo; None: one
            offset per room (no trend).
        prior_offset: metres, prior standard deviation of the offset at the path's start.
        prior_rate: prior standard deviation of the drift rate (metres per metre of path).
        prior_room: metres, prior standard deviation of a room's departure from the trend.
        prior_slide: metres per metre of path: prior standard deviation of the horizontal
            drift within a room (its photos' positions sliding with the path walked, one rate
            per room and axis); 0: not modelled.
        max_std: metres; rooms whose own estimate has a larger standard error are reported
            (they follow the trend of the other rooms).
        release_std: metres; only rooms whose own estimate has a standard error below this
            may leave the trend by more than about ``prior_room``.
        prior_tilt: radians, prior standard deviation of each photo's own yaw and tilt errors
            (a tilt moves a wall ``D`` metres away by about ``(D**2 + h**2) / h`` times it,
            bending its boundary); 0: not modelled.
        tilt_bins: with ``prior_tilt``, stretches per segment along its wall.
        prior_shift: metres, prior standard deviation of each photo's own position error
            (pose jitter); 0: not modelled.
        max_offset: metres; offsets beyond this are refused (the room keeps ``floor_y``).
        huber: metres, residual scale of the Huber weights.
        min_sigma: metres, smallest residual scale trusted (pose jitter).
        rounds: regroup-and-solve rounds.
        support: how each side's wall is chosen among the segments when the walls are
            grouped (``fit_room_rectangle``'s ``support``): use the rule of the final room
            fit, ``"consensus"`` for learned layouts.
        frame_weights: the photos' votes in that grouping (``fit_room_rectangle``'s
            ``frame_weights``; None: one each).
        ceilings: per frame id ``(T, dT/dt_1, dT/dt_2)``: the ceiling's height above the
            floor that the photo measures with its height in ``heights`` (metres; see the
            module docstring) and its derivatives for the photo's tilt about two orthogonal
            horizontal axes (metres per radian; only their magnitude is used, for the row's
            variance, so any such pair of axes will do); None or frames absent: the
            walls alone. Frames of rooms without wall rows are not used, nor the ceiling at all
            unless photos of two rooms or more measure it.
        ceiling_sigma: metres, the scatter of the rooms' ceiling heights about the storey's
            (rooms' ceilings differing by a centimetre or two; it does not average over a
            room's photos); each room row's Huber scale is twice its standard deviation.
        ceiling_tilt: radians, the pose's tilt jitter, which moves a photo's ceiling height
            by its derivatives times it (in quadrature, averaging over a room's photos; the
            room rows carry no per-photo tilt terms, also with ``prior_tilt``).
        ceiling_photo_sigma: metres, each photo's own error of its ceiling height beyond the
            tilt's (learned boundaries that stop at furniture); averages over a room's photos.
        room_prior: per room, a Gaussian prior ``(mean, standard deviation)`` (metres) of its
            departure from the trend (its offset without a trend) instead of the usual; None:
            with per-photo terms, from a walls-only solve first (see the module docstring).
        row_cache: the segments' rows, kept between calls on the same segments and heights.
        start: per frame id, the offsets the walls are first grouped with (metres).
        range_power: a photo's rows weigh ``(1 + a^2)^(-p/2)`` by its distance-to-height ratio
            ``a`` to the wall (0: equally), see :func:`_rows`.

    Returns:
        ``(offsets, calibrations)``: per frame id the floor offset to apply (metres; frames of
        rooms without evidence absent), and per room its :class:`FloorCalibration`.
    """
    args = dict(locals())  # the arguments, for the solves below
    if (prior_tilt > 0 or prior_shift > 0) and room_prior is None:
        # the per-photo terms mimic a height error that a room's photos agree on (a jump of
        # the tracking, or any offset without a trend) well enough to take it up: a walls-only
        # solve gives such a room's prior, its departure and own standard error (the other
        # rooms keep their prior about the trend, so the joint solve still corrects what the
        # photos' own errors made of the walls-only solution); one round, the walls grouped
        # with the walls-only offsets
        cache = {} if row_cache is None else row_cache
        first, cals = calibrate_floors(**{**args, "prior_tilt": 0.0, "prior_shift": 0.0,
                                          "row_cache": cache})
        priors = {r: (c.departure, c.own_std) for r, c in cals.items()
                  if c.departure is not None}
        return calibrate_floors(**{**args, "room_prior": priors, "row_cache": cache,
                                   "start": first, "rounds": 1})
    names = list(rooms)
    row_cache = {} if row_cache is None else row_cache
    trend = path is not None and len(names) > 1
    offsets: dict[str, float] = dict(start or {})
    cals: dict[str, FloorCalibration] = {}
    failed: dict[str, str] = {}
    own_strong = np.zeros(len(names), bool)  # rooms that may leave the trend (last round)
    # the trend (a, b) of the last solve and its covariance, which rooms without walls follow
    trend_hat: NDArray[np.float64] | None = None
    trend_cov = np.full((2, 2), np.nan)
    for _ in range(rounds):
        rows: list[tuple[int, int, str, float, float, int]] = []  # wall, room, frame, o, a, ax
        n_walls = 0
        for r, room in enumerate(names):
            if room in failed:
                continue
            segs = rooms[room]
            try:
                rr = _rows(segs, scale_segments(segs, heights, offsets), heights, theta,
                           bins=tilt_bins if prior_tilt > 0 else 1, support=support,
                           cache=row_cache, range_power=range_power,
                           frame_weights=frame_weights)
            except RoomFitError as exc:
                failed[room] = f"floor calibration skipped: {exc}"
                continue
            for w, fid, o, a, wt, jy, j1, j2 in rr:
                rows.append((n_walls + w, r, fid, o, a, 1 - w % 2, wt, jy, j1, j2))
            n_walls += 4
        if not rows:
            break
        n_wall_rows = len(rows)
        row_path = path or {}
        ceil_var: list[float] = []
        if ceilings:
            # one row per room (its photos' mean; within a room their heights differ by the
            # drift over a few metres of path, which would only measure the drift rate, badly)
            # in one group: the storey's ceiling height, eliminated like a wall offset
            with_rows = {x[1] for x in rows}
            row_path = dict(row_path)
            for r, room in enumerate(names):
                if r not in with_rows:
                    continue
                meas = [(fid, *ceilings[fid]) for fid in sorted({sg.frame for sg in rooms[room]})
                        if fid in ceilings and np.isfinite(ceilings[fid][0])
                        and heights.get(fid, 0.0) > 0]
                if not meas:
                    continue
                t_k = np.array([m[1] for m in meas])
                b_k = t_k / np.array([heights[m[0]] for m in meas])
                jj = np.array([m[2] ** 2 + m[3] ** 2 for m in meas])
                pseudo = f"{room}\x00ceiling"
                row_path[pseudo] = float(np.mean([(path or {}).get(m[0], 0.0) for m in meas]))
                rows.append((n_walls, r, pseudo, float(t_k.mean()), float(b_k.mean()), 0, 1.0,
                             0.0, 0.0, 0.0))
                tilt_var = ceiling_tilt**2 * float(jj.mean())
                ceil_var.append(ceiling_sigma**2 + (tilt_var + ceiling_photo_sigma**2) / len(meas))
            if len(ceil_var) >= 2:  # the ceiling ties rooms together: two at least
                n_walls += 1
            else:
                del rows[n_wall_rows:]
                ceil_var = []
        is_ceil = np.arange(len(rows)) >= n_wall_rows
        wall = ~is_ceil
        # with the ceiling, a room's own evidence is what the data tell about its departure
        # from the trend with the other rooms' terms marginalised (not the per-photo terms)
        marginal = bool(is_ceil.any())
        g = np.array([x[0] for x in rows])
        room_of = np.array([x[1] for x in rows])
        o = np.array([x[3] for x in rows])
        a = np.array([x[4] for x in rows])
        s = np.array([row_path.get(x[2], 0.0) if trend else 0.0 for x in rows])
        n_r = len(names)
        # columns: a (offset at path 0), b (rate), u_room...; delta_k = a + b s_k + u_r
        slide = prior_slide > 0 and path is not None
        X = np.zeros((len(rows), 2 + n_r + (2 * n_r if slide else 0)))
        X[:, 0] = a
        X[:, 1] = s * a
        X[np.arange(len(rows)), 2 + room_of] = a
        prior = np.array([prior_offset, prior_rate] + [prior_room] * n_r) if trend else \
            np.array([1e-6, 1e-6] + [1.0] * n_r)  # one free offset per room
        if slide:  # horizontal slides move walls, not the ceiling's height
            sp_all = np.array([row_path.get(x[2], 0.0) for x in rows])
            s_mean = np.bincount(room_of, sp_all, n_r) / np.maximum(np.bincount(room_of, None,
                                                                                 n_r), 1)
            coord = np.array([x[5] for x in rows])
            X[np.arange(len(rows)), 2 + n_r + 2 * room_of + coord] = np.where(
                is_ceil, 0.0, sp_all - s_mean[room_of])
            prior = np.concatenate([prior, np.full(2 * n_r, prior_slide)])
        n_core = X.shape[1]  # the per-photo terms' columns follow
        base = np.array([x[6] for x in rows])
        photos = sorted({x[2] for x in rows[:n_wall_rows]})  # the ceiling rows are rooms'
        col = {f: k for k, f in enumerate(photos)}
        tilt_at = shift_at = None  # where each kind of per-photo column starts
        if prior_tilt > 0:  # per photo: yaw and tilt errors (radians)
            tilt_at = X.shape[1]
            J = np.zeros((len(rows), 3 * len(photos)))
            for i, x in enumerate(rows[:n_wall_rows]):
                J[i, 3 * col[x[2]]:3 * col[x[2]] + 3] = x[7:10]
            X = np.concatenate([X, J], 1)
            prior = np.concatenate([prior, np.full(3 * len(photos), prior_tilt)])
        if prior_shift > 0:  # per photo: its own position error across each axis (metres)
            shift_at = X.shape[1]
            T = np.zeros((len(rows), 2 * len(photos)))
            for i, x in enumerate(rows[:n_wall_rows]):
                T[i, 2 * col[x[2]] + x[5]] = 1.0
            X = np.concatenate([X, T], 1)
            prior = np.concatenate([prior, np.full(2 * len(photos), prior_shift)])
        n_per = X.shape[1] - n_core
        # the ceiling rows' variance: the storey's ceiling, plus the photos' tilt jitter and
        # own errors averaged over the room's photos
        c_var = np.concatenate([np.ones(n_wall_rows), ceil_var])
        wts = base.copy()
        sigma = min_sigma
        pr = prior.copy()
        mu = np.zeros(len(pr))  # the prior's centre
        pinned = np.array([room in (room_prior or {}) for room in names])
        for r in np.flatnonzero(pinned):
            mu[2 + r], pr[2 + r] = room_prior[names[r]]  # type: ignore[index]
        for _ in range(10):
            Xc, oc = _centre(X, g, wts, n_walls), _centre(o, g, wts, n_walls)
            iv = wts / np.where(is_ceil, c_var, sigma**2)  # inverse variances
            H = (Xc * iv[:, None]).T @ Xc + np.diag(1.0 / pr**2)
            theta_hat = np.linalg.solve(H, (Xc * iv[:, None]).T @ oc + mu / pr**2)
            res = oc - Xc @ theta_hat
            if trend:
                # a room far off the trend (a jump of the tracking) is let go (Cauchy), if its
                # own photos measure its offset well
                u = theta_hat[2:2 + n_r]
                strong = own_strong
                if not marginal:  # own standard errors, as below
                    sxx = np.array([np.sum(wts[mr] * _centre(a[mr], g[mr], wts[mr], n_walls) ** 2)
                                    for mr in (wall & (room_of == r) for r in range(n_r))])
                    strong = sigma / np.sqrt(np.maximum(sxx, 1e-12)) <= release_std
                pr[2:2 + n_r] = np.where(
                    pinned, pr[2:2 + n_r], np.where(
                        strong, prior_room * np.sqrt(1.0 + (u / (2.0 * prior_room)) ** 2),
                        prior_room))
            hub = np.where(is_ceil, 2.0 * np.sqrt(c_var), huber)
            wts = base * np.where(np.abs(res) <= hub, 1.0, hub / np.maximum(np.abs(res), 1e-12))
            dof = max(float(base[wall].sum()) - len(set(g[wall].tolist())) - 1, 1.0)
            sigma = max(float(np.sqrt(np.sum(wts[wall] * res[wall]**2) / dof)), min_sigma)
        cov = np.linalg.inv(H)
        trend_hat, trend_cov = theta_hat[:2], cov[:2, :2]
        # a room's own evidence is judged without the per-photo terms: they refine the
        # estimate, but mimic a room-wide height error closely enough that, marginalised, a
        # room's own photos would no longer measure one (a height error moves a wall D metres
        # away by D / h, a tilt by (D**2 + h**2) / h)
        cov_core = np.linalg.inv(H[:n_core, :n_core]) if n_per else cov
        new: dict[str, float] = {}
        for r, room in enumerate(names):
            if room in failed:
                continue
            m = (room_of == r) & ~is_ceil  # the room's own estimate: its walls alone
            fids = sorted({x[2] for x, k in zip(rows, m, strict=True) if k})
            fids = sorted({seg.frame for seg in rooms[room]} | set(fids))
            walls = len(set(g[m].tolist()))
            sp = np.array([path.get(f, 0.0) if trend else 0.0 for f in fids])  # type: ignore[union-attr]
            c = np.zeros(H.shape[0])
            c[0], c[1], c[2 + r] = 1.0, float(sp.mean()), 1.0
            std = float(np.sqrt(c @ cov @ c))
            # the room's own estimate: its rows alone, offset regression only; its standard
            # error from the residual scale, or, with the ceiling rows, what the data tell about
            # the room's departure from the trend with the other terms of the walls-and-ceiling
            # model marginalised and its prior left out
            if m.any():
                da = _centre(a[m], g[m], wts[m], n_walls)
                do = _centre(o[m], g[m], wts[m], n_walls)
                sxx = float(np.sum(wts[m] * da * da))
                own = float(np.sum(wts[m] * da * do) / sxx) if sxx > 1e-12 else np.nan
                if marginal:
                    info = 1.0 / cov_core[2 + r, 2 + r] - 1.0 / pr[2 + r] ** 2
                    own_std = 1.0 / np.sqrt(info) if info > 1e-9 and sxx > 1e-12 else np.inf
                else:
                    own_std = sigma / np.sqrt(sxx) if sxx > 1e-12 else np.inf
            else:
                own, own_std = np.nan, np.inf
            own_strong[r] = own_std <= release_std
            d = {f: float(theta_hat[0] + theta_hat[1] * sf + theta_hat[2 + r])
                 for f, sf in zip(fids, sp, strict=True)}
            mean = float(np.mean(list(d.values())))
            warning = None
            if not own_std <= max_std:
                warning = (f"floor calibration: too little multi-view evidence in this room "
                           f"(own estimate {100 * own:+.1f} cm, standard error "
                           f"{100 * own_std:.1f} cm); floor offset {100 * mean:+.1f} cm from "
                           "the capture's other rooms" if trend else
                           f"floor calibration not applied: too little multi-view evidence "
                           f"(estimate {100 * own:+.1f} cm, standard error "
                           f"{100 * own_std:.1f} cm)")
                if not trend:
                    d = {}
            if abs(mean) > max_offset:
                warning = (f"floor calibration not applied: offset {100 * mean:+.1f} cm is "
                           f"beyond +-{100 * max_offset:.0f} cm")
                d = {}
            new.update(d)
            # the departure a later solve may centre the room's prior on: rooms let go from
            # the trend (all without one) whose own photos measure them
            departure = (float(theta_hat[2 + r]) if (not trend or own_strong[r])
                         and np.isfinite(own_std) and d else None)
            errs = None
            if n_per and d:  # the photos' own errors, where the offsets are applied
                errs = {}
                for f in fids:
                    e = np.zeros(5)
                    if f in col and tilt_at is not None:
                        e[:3] = theta_hat[tilt_at + 3 * col[f]:tilt_at + 3 * col[f] + 3]
                    if f in col and shift_at is not None:
                        e[3:] = theta_hat[shift_at + 2 * col[f]:shift_at + 2 * col[f] + 2]
                    errs[f] = tuple(float(v) for v in e)
            cals[room] = FloorCalibration(float(np.mean(list(d.values()))) if d else 0.0,
                                          std, own, float(own_std), walls, bool(d), warning,
                                          sigma, errs, departure)
        done = all(abs(new.get(f, 0.0) - offsets.get(f, 0.0)) < 1e-4
                   for f in set(new) | set(offsets))
        offsets = new
        if done:
            break
    for room in names:
        if room in failed and trend and trend_hat is not None:
            # no walls of its own to measure: the room follows the capture's trend, like a
            # room whose own photos measure too little
            fids = sorted({seg.frame for seg in rooms[room]})
            sp = np.array([path.get(f, 0.0) for f in fids])  # type: ignore[union-attr]
            d = {f: float(trend_hat[0] + trend_hat[1] * sf) for f, sf in zip(fids, sp,
                                                                             strict=True)}
            mean = float(np.mean(list(d.values()))) if d else 0.0
            if d and abs(mean) <= max_offset:
                offsets.update(d)
                c = np.array([1.0, float(sp.mean())])
                cals[room] = FloorCalibration(
                    mean, float(np.sqrt(c @ trend_cov @ c)), np.nan, np.inf, 0, True,
                    f"{failed[room]}; floor offset {100 * mean:+.1f} cm from the capture's "
                    "trend")
                continue
        if room in failed:
            cals[room] = FloorCalibration(0.0, np.nan, np.nan, np.nan, 0, False, failed[room])
        elif room not in cals:
            cals[room] = FloorCalibration(0.0, np.nan, np.nan, np.nan, 0, False,
                                          "floor calibration skipped: no wall is seen by two "
                                          "photos")
    return offsets, cals


def offset_trend(
    offsets: ArrayLike, paths: ArrayLike, sigma: float, *, prior_offset: float = 0.03,
    prior_rate: float = 0.003, bias_prior: float | None = None, huber: float = 2.0,
    rounds: int = 5,
) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    """The drift trend ``delta(s) = a + b s`` through rooms' floor offsets measured on their own.

    Each room's offset measured independently of the others (from the depth of its floor, say)
    is ``delta(s_r) + e_r`` with ``e_r`` of standard deviation ``sigma`` at the room's path
    length ``s_r``; Gaussian priors ``a ~ N(0, prior_offset)`` (the floor is right where
    tracking started) and ``b ~ N(0, prior_rate)`` (per metre walked), as in
    :func:`calibrate_floors`; a room's residual beyond ``huber * sigma`` is down-weighted
    (iteratively reweighted least squares). Averaging over the rooms of a floor is what one
    room's noisy measurement lacks.

    Args:
        offsets: (R,) metres, the rooms' measured floor offsets.
        paths: (R,) metres, each room's path length from the capture's first photo.
        sigma: metres, the error of one room's measurement (> 0).
        prior_offset: metres, prior standard deviation of ``a``.
        prior_rate: metres per metre, prior standard deviation of ``b``.
        bias_prior: metres, or None (no bias). The measurements share one unknown bias
            ``c ~ N(0, bias_prior)`` (a depth network's scale error on one capture's photos
            lifts every room's floor alike): ``offsets[r] = a + b s_r + c + e_r``; the result
            is the trend ``(a, b)`` without it. Only the prior on ``a`` tells ``a`` from
            ``c``, so with a wide ``bias_prior`` the measurements give the drift rate ``b``
            and the offset at the start stays near ``a``'s prior.
        huber: residuals beyond this many ``sigma`` weigh less.
        rounds: reweighting rounds.

    Returns:
        ``(theta, cov)``: (2,) ``(a, b)`` and their (2, 2) posterior covariance; the trend at
        path ``s`` is ``theta @ [1, s]`` with variance ``[1, s] @ cov @ [1, s]``.

    >>> theta, cov = offset_trend([-0.05, -0.1, -0.15], [25.0, 50.0, 75.0], 1e-4)
    >>> [round(float(v), 4) + 0.0 for v in theta]  # exact measurements: the line through them
    [0.0, -0.002]
    >>> theta, cov = offset_trend([0.1], [0.0], 0.03, prior_offset=0.03)
    >>> round(float(theta[0]), 3), round(float(np.sqrt(cov[0, 0])), 4)  # half-way to the prior
    (0.05, 0.0212)
    >>> theta, cov = offset_trend([0.1, 0.05, 0.0], [0.0, 25.0, 50.0], 1e-4, bias_prior=1.0)
    >>> [round(float(v), 3) + 0.0 for v in theta]  # a common +0.1 is the bias; the rate stays
    [0.0, -0.002]
    """
    y = np.asarray(offsets, dtype=np.float64).ravel()
    s = np.asarray(paths, dtype=np.float64).ravel()
    if y.shape != s.shape:
        raise ValueError(f"offsets and paths differ in length: {y.shape} and {s.shape}")
    if not sigma > 0:
        raise ValueError(f"sigma must be > 0, got {sigma}")
    if bias_prior is not None and not bias_prior > 0:
        raise ValueError(f"bias_prior must be > 0 or None, got {bias_prior}")
    cols = [np.ones_like(s), s] + ([np.ones_like(s)] if bias_prior is not None else [])
    X = np.stack(cols, axis=1)
    var = [prior_offset**2, prior_rate**2] + ([bias_prior**2] if bias_prior is not None else [])
    prior = np.diag(1.0 / np.asarray(var))
    w = np.ones_like(y)
    for _ in range(max(1, rounds)):
        H = (X * (w / sigma**2)[:, None]).T @ X + prior
        theta = np.linalg.solve(H, X.T @ (w * y) / sigma**2)
        r = np.abs(y - X @ theta)
        w = np.where(r <= huber * sigma, 1.0, huber * sigma / np.maximum(r, 1e-12))
    return theta[:2], np.linalg.inv(H)[:2, :2]
