"""Plane-sweep stereo of one wall: where the room's photos agree on the wall's texture.

A room side is a vertical plane, the Manhattan-frame line ``m[axis] = f`` of the plan. For a
candidate offset ``f``, a pixel of photo A that sees the wall is lifted onto that plane along
its ray and projected into photo B (both with their poses); at the right ``f`` the two photos
show the same grey values there. The score of ``f`` is the normalised cross-correlation of
A's pixels with B's at the transferred places, averaged over every ordered pair of photos.
It needs no layout beyond which pixels are wall or ceiling (the mask) and no heights: the
texture of the wall (posters, sockets, frames, the wall-ceiling edge itself) does the work,
not the wall's foot, which furniture hides.

What it is worth (``python eval/wall_errors.py --bench data/generated/heldout30/320x240
--stereo [--poses true]``, 10 held-out floors per preset, ``results/wall_errors_heldout30*``):
with the synthetic world's exact poses the sides it can score come out within 1.7 / 1.4 /
1.9 cm (median, classrooms / offices / labs) against 4.7 / 2.8 / 7.5 cm for the plan's walls
from the layout network, but 10 / 9 / 19 % of them more than 0.3 m off; with the written
ARCore-like poses (a room's photos a couple of centimetres and a few tenths of a degree apart
from each other) 15.1 / 6.9 / 16.7 cm against 8.8 / 4.5 / 6.1 cm. It is a measurement,
not a step of the pipeline: it would need the photos' relative poses refined first.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike, NDArray

from griha.geometry.boundary import CEILING, FIRST_WALL
from griha.geometry.camera import pixel_rays_world, world_to_pixel, world_to_plan
from griha.geometry.manhattan import to_manhattan

__all__ = ["wall_sweep", "sweep_offset"]


def _grey(image: NDArray, blur: float) -> NDArray[np.float32]:
    import cv2

    im = np.asarray(image)
    g = cv2.cvtColor(im, cv2.COLOR_RGB2GRAY) if im.ndim == 3 else im
    g = g.astype(np.float32)
    return cv2.GaussianBlur(g, (0, 0), blur) if blur > 0 else g


def _ncc(a: NDArray, b: NDArray) -> float:
    a = a - a.mean()
    b = b - b.mean()
    den = float(np.sqrt((a * a).sum() * (b * b).sum()))
    return float((a * b).sum() / den) if den > 0 else np.nan


def wall_sweep(
    images: list[NDArray],
    labels: list[NDArray],
    Ks: list[ArrayLike],
    translations: list[ArrayLike],
    rotations: list[ArrayLike],
    *,
    theta: float,
    axis: int,
    offsets: ArrayLike,
    reference: float,
    span: tuple[float, float],
    floor_y: float | None = None,
    min_height: float = 1.0,
    step: int = 2,
    blur: float = 1.2,
    edge: int = 3,
    min_pixels: int = 150,
) -> tuple[NDArray[np.float64], int]:
    """Photo-consistency score of each candidate offset of one wall.

    Args:
        images: the room's photos, each (H, W, 3) uint8 RGB or (H, W) grey.
        labels: their (H, W) contract layout label maps: wall pixels (any wall label) and
            ceiling pixels within ``edge`` rows of one (the wall-ceiling edge lies on the
            wall's plane) are compared; floor and unknown pixels never are.
        Ks: their (3, 3) intrinsics.
        translations: their (3,) camera centres, world metres.
        rotations: their (4,) camera-to-world quaternions.
        theta: the building's Manhattan angle, radians.
        axis: 0 or 1, the Manhattan coordinate that is constant on the wall.
        offsets: (M,) candidate offsets of the wall, metres (Manhattan frame).
        reference: the offset at which each photo's wall pixels are chosen (those whose ray
            meets the wall there within ``span``), metres; the same pixels are scored at every
            candidate.
        span: (low, high) metres, the wall's extent along the other Manhattan coordinate.
        floor_y: world height of the floor; with it only points at least ``min_height``
            above it are compared (the furniture stands below). None: no height limit.
        min_height: metres.
        step: every ``step``-th pixel in both directions is a reference pixel.
        blur: Gaussian sigma in pixels applied to every photo first (sensor noise).
        edge: rows of ceiling above a wall pixel that are compared too.
        min_pixels: fewest pixels a photo must show of the wall, and a pair must share at an
            offset, to be scored.

    Returns:
        ``(scores, pairs)``: (M,) the mean NCC over the scored ordered pairs (NaN where no
        pair was scored at that offset; a pair scored at fewer than half of the offsets is
        left out) and the number of pairs scored.

    Raises:
        ValueError: when the lists differ in length, a label map is not its photo's size or
            ``axis`` is not 0 or 1.
    """
    n = len(images)
    if not (len(labels) == len(Ks) == len(translations) == len(rotations) == n):
        raise ValueError("wall_sweep: images, labels, Ks, translations and rotations must be "
                         f"lists of one length, got {len(images)}, {len(labels)}, {len(Ks)}, "
                         f"{len(translations)}, {len(rotations)}")
    if axis not in (0, 1):
        raise ValueError(f"wall_sweep: axis must be 0 or 1, got {axis!r}")
    for i, (im, lab) in enumerate(zip(images, labels, strict=True)):
        if np.shape(im)[:2] != np.shape(lab):
            raise ValueError(f"wall_sweep: photo {i} is {np.shape(im)[:2]} but its label map "
                             f"{np.shape(lab)}")
    import cv2

    offsets = np.asarray(offsets, dtype=np.float64).reshape(-1)
    greys = [_grey(im, blur) for im in images]
    masks = []
    for lab in labels:
        lab = np.asarray(lab)
        wall = lab >= FIRST_WALL
        near = wall.copy()
        for k in range(1, edge + 1):  # ceiling rows just above a wall pixel
            near[:-k] |= wall[k:]
        masks.append(near & (lab >= CEILING))
    views = []  # per photo: its reference pixels' rays and grey values, its offset term
    for g, mask, K, t, q in zip(greys, masks, Ks, translations, rotations, strict=True):
        h, w = mask.shape
        vv, uu = np.mgrid[1:h - 1:step, 1:w - 1:step]
        uv = np.stack([uu.ravel(), vv.ravel()], axis=1).astype(np.float64)
        t = np.asarray(t, dtype=np.float64)
        dirs = pixel_rays_world(uv, K, q)  # Z depth 1
        o_m = to_manhattan(world_to_plan(t[None]), theta)[0]
        d_m = to_manhattan(world_to_plan(dirs), theta)
        with np.errstate(divide="ignore", invalid="ignore"):
            z = (reference - o_m[axis]) / d_m[:, axis]
        pts = t[None] + z[:, None] * dirs
        along = to_manhattan(world_to_plan(pts), theta)[:, 1 - axis]
        ok = (z > 0.3) & (along > span[0]) & (along < span[1]) \
            & mask[uv[:, 1].astype(int), uv[:, 0].astype(int)]
        if floor_y is not None:
            ok &= pts[:, 1] > floor_y + min_height
        views.append((dirs[ok], g[uv[ok, 1].astype(int), uv[ok, 0].astype(int)],
                      o_m[axis], d_m[ok, axis]))
    total = np.zeros(len(offsets))
    count = np.zeros(len(offsets))
    pairs = 0
    for a in range(n):
        dirs_a, val_a, o_a, d_a = views[a]
        if len(val_a) < min_pixels:
            continue
        t_a = np.asarray(translations[a], dtype=np.float64)
        # A's reference pixels lifted onto every candidate plane, (M, N, 3): once per photo
        pts_a = t_a + ((offsets[:, None] - o_a) / d_a)[..., None] * dirs_a
        for b in range(n):
            if b == a or len(views[b][1]) < min_pixels:
                continue
            mask_b = masks[b]
            h, w = mask_b.shape
            uv_all, z_all = world_to_pixel(pts_a, Ks[b], translations[b], rotations[b])
            sc = np.full(len(offsets), np.nan)
            for i in range(len(offsets)):
                uv_b, z_b = uv_all[i], z_all[i]
                ok = ((z_b > 0.3) & (uv_b[:, 0] > 0) & (uv_b[:, 0] < w - 1)
                      & (uv_b[:, 1] > 0) & (uv_b[:, 1] < h - 1))  # fmt: skip
                if ok.sum() < min_pixels:
                    continue
                ok[ok] = mask_b[np.rint(uv_b[ok, 1]).astype(int),
                                np.rint(uv_b[ok, 0]).astype(int)]
                if ok.sum() < min_pixels:
                    continue
                src = uv_b[ok].astype(np.float32)
                val_b = cv2.remap(greys[b], src[:, :1].copy(), src[:, 1:].copy(),
                                  cv2.INTER_LINEAR).ravel()
                sc[i] = _ncc(val_a[ok].astype(np.float64), val_b.astype(np.float64))
            good = np.isfinite(sc)
            if good.sum() < len(offsets) / 2:
                continue
            total[good] += sc[good]
            count[good] += 1
            pairs += 1
    with np.errstate(invalid="ignore"):
        return np.where(count > 0, total / np.maximum(count, 1), np.nan), pairs


def sweep_offset(scores: ArrayLike, offsets: ArrayLike) -> tuple[float, float]:
    """The best offset of a :func:`wall_sweep` and its margin over the median score.

    Returns:
        ``(offset, margin)``: metres and NCC; ``(nan, nan)`` when no offset was scored.

    >>> sweep_offset([0.1, 0.5, 0.9, 0.4, float("nan")], [1.0, 1.1, 1.2, 1.3, 1.4])
    (1.2, 0.45)
    """
    s = np.asarray(scores, dtype=np.float64)
    o = np.asarray(offsets, dtype=np.float64)
    if s.shape != o.shape:
        raise ValueError(f"sweep_offset: {s.shape} scores for {o.shape} offsets")
    if not np.isfinite(s).any():
        return float("nan"), float("nan")
    i = int(np.nanargmax(s))
    return float(o[i]), float(round(s[i] - np.nanmedian(s), 12))
