"""Training targets of the layout network, derived from a contract layout label map.

The contract label map (``shared/capture-format.md``) is ``uint8`` with ``0`` unknown,
``1`` floor, ``2`` ceiling and ``3..`` one label per wall plane. From it this module derives

- **boundary maps** ``(3, H, W)``: wall-wall, wall-floor, wall-ceiling (LayoutNet's three
  edge channels), thin lines optionally widened by a Gaussian of the distance to the line;
- **layout corners** in pixels (the LSUN keypoints): interior junctions where two walls meet
  the floor or the ceiling, and the points where a surface boundary leaves the image;
- **corner heat maps** ``(6, H, W)``, one channel per keypoint kind (:data:`CORNER_KINDS`);
- the **LSUN room type** 0-10 (:data:`LSUN_ROOM_TYPES`).

Conventions (written down because the LSUN toolkit leaves them implicit):

- Pixel coordinates are ``(u, v)`` with ``u`` right, ``v`` down, pixel centres at integers.
- Walls are ordered left to right by the mean ``u`` of their pixels. A surface counts as
  visible when it covers at least ``min_area`` of the image (default 0.2 %).
- LSUN room types, as in the LSUN 2015 room-layout toolkit (``type(k).region``; region order
  floor, front, right, left, ceiling). With ``n`` visible walls, ``F`` floor and ``C`` ceiling:

  ====  =======  =====  =======  =========
  type  walls    floor  ceiling  keypoints
  ====  =======  =====  =======  =========
  0     3        yes    yes      8
  1     3        yes    no       6
  2     3        no     yes      6
  3     2        no     yes      4
  4     2        yes    no       4
  5     2        yes    yes      6
  6     1        yes    yes      4
  7     3        no     no       4
  8     1        no     yes      2
  9     1        yes    no       2
  10    2        no     no       2
  ====  =======  =====  =======  =========

  Layouts LSUN cannot express (more than three walls, or a single wall with neither floor
  nor ceiling) get room type ``-1`` (:data:`ROOM_TYPE_UNKNOWN`); the loss ignores it.
- Keypoints: a *junction* is the point where two walls and the floor (or ceiling) meet
  inside the image; an *edge end* is where a wall-floor, wall-ceiling or wall-wall boundary
  meets the image border. For a layout LSUN can express, their number equals the LSUN
  template's keypoint count (table above).
- Corner channels are by keypoint kind rather than by LSUN template slot, so that a
  horizontal flip needs no channel swap and one map serves all room types; the template
  slot order only matters to the LSUN corner error, which matches corners by the Hungarian
  method and so does not depend on the order.
"""

from __future__ import annotations

import json
from dataclasses import dataclass
from pathlib import Path

import numpy as np
from numpy.typing import NDArray
from scipy import ndimage

__all__ = [
    "FLOOR",
    "CEILING",
    "FIRST_WALL",
    "BOUNDARY_CHANNELS",
    "CORNER_KINDS",
    "LSUN_ROOM_TYPES",
    "ROOM_TYPE_UNKNOWN",
    "LayoutTargets",
    "boundary_lines",
    "boundary_maps",
    "layout_corners",
    "corner_heatmaps",
    "room_type",
    "room_type_from_surfaces",
    "visible_surfaces",
    "layout_targets",
    "hidden_floor_columns",
    "relabel_walls_left_to_right",
    "resize_labels",
    "export_targets",
]

UNKNOWN, FLOOR, CEILING, FIRST_WALL = 0, 1, 2, 3
BOUNDARY_CHANNELS = ("wall_wall", "wall_floor", "wall_ceiling")
CORNER_KINDS = (
    "ceiling_junction",  # two walls and the ceiling meet inside the image
    "floor_junction",  # two walls and the floor meet inside the image
    "ceiling_edge_end",  # a wall-ceiling boundary meets the image border
    "floor_edge_end",  # a wall-floor boundary meets the image border
    "wall_edge_top",  # a wall-wall boundary meets the border in the upper half
    "wall_edge_bottom",  # a wall-wall boundary meets the border in the lower half
)
ROOM_TYPE_UNKNOWN = -1

#: LSUN room type -> (number of walls, floor visible, ceiling visible, number of keypoints).
LSUN_ROOM_TYPES: dict[int, tuple[int, bool, bool, int]] = {
    0: (3, True, True, 8),
    1: (3, True, False, 6),
    2: (3, False, True, 6),
    3: (2, False, True, 4),
    4: (2, True, False, 4),
    5: (2, True, True, 6),
    6: (1, True, True, 4),
    7: (3, False, False, 4),
    8: (1, False, True, 2),
    9: (1, True, False, 2),
    10: (2, False, False, 2),
}
_TYPE_OF_SURFACES = {(n, f, c): t for t, (n, f, c, _) in LSUN_ROOM_TYPES.items()}


def _check_labels(labels: NDArray) -> NDArray[np.int32]:
    lab = np.asarray(labels)
    if lab.ndim != 2 or lab.size == 0:
        raise ValueError(f"layout label map must be a non-empty (H, W) array, got {lab.shape}")
    if not np.issubdtype(lab.dtype, np.integer):
        raise ValueError(f"layout label map must be an integer array, got {lab.dtype}")
    return lab.astype(np.int32)


def resize_labels(labels: NDArray[np.integer], size: tuple[int, int]) -> NDArray:
    """A label map resized to ``size`` = (H, W) by centre-aligned nearest sampling.

    OpenCV's ``INTER_NEAREST`` takes source pixel ``floor(i * scale)``, the first of each
    block: a 2x downsampled map shows every boundary half a source pixel lower and to the
    right of the image resized by area (on average; measured on the synthetic labels: +0.50
    px), other factors by about ``scale / 2`` (:mod:`griha.data.resample`). Networks trained
    on such targets learn the shift. Here each output pixel takes the
    source pixel nearest its centre (ties split evenly,
    :func:`griha.data.resample.nearest_indices`), so boundaries stay where the photo's
    content is, on average.

    Args:
        labels: (H0, W0) label map (any integer dtype; the bit pattern is kept).
        size: (H, W) of the output.

    Returns:
        (H, W) label map of ``labels``' dtype.

    >>> lab = np.repeat(np.array([3] * 4 + [1] * 4, np.uint8)[:, None], 2, axis=1)
    >>> resize_labels(lab, (4, 1))[:, 0].tolist()   # the wall-floor edge at source row 3.5
    [3, 3, 1, 1]
    """
    from griha.data.resample import resize_nearest

    lab = np.asarray(labels)
    if lab.ndim != 2:
        raise ValueError(f"labels: expected an (H, W) map, got shape {lab.shape}")
    return resize_nearest(lab, size)


def relabel_walls_left_to_right(labels: NDArray[np.integer]) -> NDArray[np.uint8]:
    """Renumber wall labels 3, 4, ... in order of the mean column of their pixels.

    Args:
        labels: (H, W) contract label map.

    Returns:
        (H, W) uint8 label map with the same surfaces, walls numbered left to right.

    >>> relabel_walls_left_to_right(np.array([[7, 7, 3, 3]], np.uint8)).tolist()
    [[3, 3, 4, 4]]
    """
    lab = _check_labels(labels)
    out = np.where(lab < FIRST_WALL, lab, 0).astype(np.uint8)
    walls = [w for w in np.unique(lab) if w >= FIRST_WALL]
    cols = np.broadcast_to(np.arange(lab.shape[1]), lab.shape)
    order = sorted(walls, key=lambda w: float(cols[lab == w].mean()))
    for new, w in enumerate(order):
        out[lab == w] = FIRST_WALL + new
    return out


def visible_surfaces(
    labels: NDArray[np.integer], min_area: float = 0.002
) -> tuple[list[int], bool, bool]:
    """The walls (left to right), and whether floor and ceiling are visible.

    Args:
        labels: (H, W) contract label map.
        min_area: smallest fraction of the image a surface must cover to count.

    Returns:
        (wall labels ordered by mean column, floor visible, ceiling visible).
    """
    lab = _check_labels(labels)
    counts = np.bincount(lab.ravel(), minlength=FIRST_WALL)
    need = min_area * lab.size
    cols = np.broadcast_to(np.arange(lab.shape[1]), lab.shape)
    walls = [w for w in range(FIRST_WALL, counts.size) if counts[w] >= max(need, 1)]
    walls.sort(key=lambda w: float(cols[lab == w].mean()))
    return walls, bool(counts[FLOOR] >= max(need, 1)), bool(counts[CEILING] >= max(need, 1))


def room_type_from_surfaces(n_walls: int, floor: bool, ceiling: bool) -> int:
    """LSUN room type of a view with ``n_walls`` walls; ``-1`` when LSUN has none.

    >>> room_type_from_surfaces(2, True, True)
    5
    >>> room_type_from_surfaces(4, True, True)
    -1
    """
    return _TYPE_OF_SURFACES.get((int(n_walls), bool(floor), bool(ceiling)), ROOM_TYPE_UNKNOWN)


def room_type(labels: NDArray[np.integer], min_area: float = 0.002) -> int:
    """LSUN room type (0-10, or -1 when not expressible) of a contract label map."""
    walls, floor, ceiling = visible_surfaces(labels, min_area)
    return room_type_from_surfaces(len(walls), floor, ceiling)


def _pair_kind(a: NDArray, b: NDArray) -> NDArray[np.int8]:
    """Boundary channel of neighbouring labels: 0 wall-wall, 1 wall-floor, 2 wall-ceiling, -1."""
    lo, hi = np.minimum(a, b), np.maximum(a, b)
    kind = np.full(a.shape, -1, np.int8)
    kind[(lo >= FIRST_WALL) & (hi != lo)] = 0
    kind[(lo == FLOOR) & (hi >= FIRST_WALL)] = 1
    kind[(lo == CEILING) & (hi >= FIRST_WALL)] = 2
    return kind


def boundary_lines(labels: NDArray[np.integer]) -> NDArray[np.bool_]:
    """Thin boundary lines: both pixels of every 4-neighbour pair whose surfaces differ.

    Args:
        labels: (H, W) contract label map.

    Returns:
        (3, H, W) bool, channels :data:`BOUNDARY_CHANNELS`. Lines are two pixels wide (one on
        each side), so a horizontal flip maps the lines of a map onto those of its mirror.
    """
    lab = _check_labels(labels)
    out = np.zeros((3, *lab.shape), bool)
    for a, b, sl_a, sl_b in (
        (lab[:, :-1], lab[:, 1:], np.s_[:, :-1], np.s_[:, 1:]),
        (lab[:-1, :], lab[1:, :], np.s_[:-1, :], np.s_[1:, :]),
    ):
        kind = _pair_kind(a, b)
        for c in range(3):
            m = kind == c
            out[c][sl_a] |= m
            out[c][sl_b] |= m
    return out


def _widen(mask: NDArray[np.bool_], sigma: float) -> NDArray[np.float32]:
    """exp(-d^2 / 2 sigma^2) of the distance d to the nearest True pixel (1 on the mask)."""
    if not mask.any():
        return np.zeros(mask.shape, np.float32)
    if sigma <= 0:
        return mask.astype(np.float32)
    import cv2

    # Exact Euclidean distance to the nearest mask pixel (OpenCV's precise transform).
    d = cv2.distanceTransform((~mask).astype(np.uint8), cv2.DIST_L2, cv2.DIST_MASK_PRECISE)
    return np.exp(-(d.astype(np.float32) ** 2) / np.float32(2.0 * sigma**2))


def boundary_maps(labels: NDArray[np.integer], sigma: float = 0.0) -> NDArray[np.float32]:
    """Boundary maps (wall-wall, wall-floor, wall-ceiling) of a contract label map.

    Args:
        labels: (H, W) contract label map.
        sigma: Gaussian widening in pixels (0: the thin two-pixel lines as 0/1).

    Returns:
        (3, H, W) float32 in [0, 1], 1 on the boundary lines.
    """
    lines = boundary_lines(labels)
    return np.stack([_widen(lines[c], sigma) for c in range(3)])


def _border_walk(shape: tuple[int, int]) -> tuple[NDArray[np.int64], NDArray[np.int64]]:
    """Rows and columns of the border pixels, clockwise from the top-left corner."""
    h, w = shape
    rows = np.concatenate(
        [np.zeros(w), np.arange(1, h), np.full(w - 1, h - 1), np.arange(h - 2, 0, -1)]
    ).astype(np.int64)
    cols = np.concatenate(
        [np.arange(w), np.full(h - 1, w - 1), np.arange(w - 2, -1, -1), np.zeros(h - 2)]
    ).astype(np.int64)
    return rows, cols


@dataclass(frozen=True)
class LayoutCorners:
    """Layout keypoints of one view.

    Attributes:
        points: (N, 2) float64 pixel coordinates ``(u, v)``.
        kinds: (N,) int index into :data:`CORNER_KINDS`.
    """

    points: NDArray[np.float64]
    kinds: NDArray[np.int64]


def _absorb_slivers(lab: NDArray[np.int32], min_area: float) -> NDArray[np.int32]:
    """The label map with every surface below ``min_area`` of the image given to its neighbours.

    Each pixel of such a sliver takes the label of the nearest pixel of a kept surface
    (unknown pixels are neither kept nor filled); a map of slivers alone is returned as is.

    >>> lab = np.array([[2, 3, 3, 3], [3, 3, 3, 3], [3, 3, 4, 4], [1, 1, 1, 1]], np.int32)
    >>> _absorb_slivers(lab, 0.1)
    array([[3, 3, 3, 3],
           [3, 3, 3, 3],
           [3, 3, 4, 4],
           [1, 1, 1, 1]], dtype=int32)
    """
    counts = np.bincount(lab.ravel())
    sliver = (counts > 0) & (counts < min_area * lab.size)
    sliver[UNKNOWN] = False
    drop = sliver[lab]
    keep = ~drop & (lab != UNKNOWN)
    if not drop.any() or not keep.any():
        return lab
    _, (rows, cols) = ndimage.distance_transform_edt(~keep, return_indices=True)
    out = lab.copy()
    out[drop] = lab[rows[drop], cols[drop]]
    return out


def layout_corners(
    labels: NDArray[np.integer], min_area: float = 0.002, merge_px: float = 3.0
) -> LayoutCorners:
    """LSUN keypoints of a contract label map: wall junctions and boundary ends at the border.

    Surfaces below ``min_area`` of the image are first given to the nearest surface that is
    kept (:func:`_absorb_slivers`), so a sliver adds no keypoints and takes none away: a
    ceiling sliver above a two-wall corner leaves the wall-wall line running to the top
    border, one keypoint, as LSUN's template of that room type has it. Junctions are the
    centroids of connected groups of 2x2 pixel windows that hold two different walls and the
    floor (or the ceiling). Edge ends are the label changes along the image border
    (clockwise walk), merged within ``merge_px``.

    Args:
        labels: (H, W) contract label map.
        min_area: smallest surface fraction kept.
        merge_px: border changes of the same surface pair closer than this merge into one.

    Returns:
        The keypoints, sorted by kind then ``u``.
    """
    lab = _absorb_slivers(_check_labels(labels), min_area)
    h, w = lab.shape
    pts: list[tuple[float, float]] = []
    kinds: list[int] = []

    # Interior junctions: 2x2 windows with two distinct walls plus floor or ceiling.
    win = np.stack([lab[:-1, :-1], lab[:-1, 1:], lab[1:, :-1], lab[1:, 1:]])
    wall_lab = np.where(win >= FIRST_WALL, win, 0)
    big = np.iinfo(np.int32).max
    two_walls = wall_lab.max(0) != np.where(wall_lab > 0, wall_lab, big).min(0)
    two_walls &= (wall_lab > 0).sum(0) >= 2
    for kind, surface in ((0, CEILING), (1, FLOOR)):
        mask = two_walls & (win == surface).any(0)
        groups, n = ndimage.label(mask, structure=np.ones((3, 3)))
        for g in range(1, n + 1):
            rr, cc = np.nonzero(groups == g)
            pts.append((cc.mean() + 0.5, rr.mean() + 0.5))
            kinds.append(kind)

    # Edge ends: label changes along the border.
    rows, cols = _border_walk((h, w))
    seq = lab[rows, cols]
    nxt = np.roll(np.arange(seq.size), -1)
    pair = _pair_kind(seq, seq[nxt])
    found: dict[tuple[int, int, int], list[tuple[float, float]]] = {}
    for i in np.nonzero(pair >= 0)[0]:
        j = nxt[i]
        u = 0.5 * (cols[i] + cols[j])
        v = 0.5 * (rows[i] + rows[j])
        c = int(pair[i])
        kind = {1: 3, 2: 2}.get(c, 4 if v < 0.5 * (h - 1) else 5)
        key = (kind, int(min(seq[i], seq[j])), int(max(seq[i], seq[j])))
        group = found.setdefault(key, [])
        group.append((float(u), float(v)))
    for (kind, _, _), group in found.items():
        # Merge nearby changes (aliasing of a boundary that grazes the border).
        clusters: list[list[tuple[float, float]]] = []
        for p in group:
            for cl in clusters:
                if np.hypot(p[0] - cl[-1][0], p[1] - cl[-1][1]) <= merge_px:
                    cl.append(p)
                    break
            else:
                clusters.append([p])
        for cl in clusters:
            arr = np.asarray(cl)
            pts.append((float(arr[:, 0].mean()), float(arr[:, 1].mean())))
            kinds.append(kind)

    points = np.asarray(pts, np.float64).reshape(-1, 2)
    kind_arr = np.asarray(kinds, np.int64)
    order = np.lexsort((points[:, 0], kind_arr)) if len(kinds) else np.zeros(0, np.int64)
    return LayoutCorners(points[order], kind_arr[order])


def corner_heatmaps(
    corners: LayoutCorners, shape: tuple[int, int], sigma: float = 2.0
) -> NDArray[np.float32]:
    """Gaussian corner heat maps, one channel per keypoint kind.

    Args:
        corners: keypoints in pixels.
        shape: (H, W) of the map.
        sigma: Gaussian standard deviation in pixels.

    Returns:
        (len(CORNER_KINDS), H, W) float32, the max over the kind's Gaussians (peak 1).
    """
    h, w = shape
    out = np.zeros((len(CORNER_KINDS), h, w), np.float32)
    s = max(sigma, 1e-3)
    r = int(np.ceil(4 * s))  # beyond 4 sigma the Gaussian is below 4e-4: left at 0
    for (u, v), k in zip(corners.points, corners.kinds, strict=True):
        u0, u1 = max(0, int(np.floor(u)) - r), min(w, int(np.ceil(u)) + r + 1)
        v0, v1 = max(0, int(np.floor(v)) - r), min(h, int(np.ceil(v)) + r + 1)
        if u0 >= u1 or v0 >= v1:
            continue
        du = (np.arange(u0, u1, dtype=np.float32) - u) ** 2
        dv = (np.arange(v0, v1, dtype=np.float32) - v) ** 2
        g = np.exp(-(dv[:, None] + du[None, :]) / np.float32(2.0 * s * s))
        np.maximum(out[k, v0:v1, u0:u1], g, out=out[k, v0:v1, u0:u1])
    return out


@dataclass(frozen=True)
class LayoutTargets:
    """All training targets of one view.

    Attributes:
        labels: (H, W) uint8 label map, walls renumbered left to right.
        boundaries: (3, H, W) float32 boundary maps.
        corners: keypoints.
        corner_maps: (6, H, W) float32 corner heat maps.
        room_type: LSUN room type, -1 when not expressible.
    """

    labels: NDArray[np.uint8]
    boundaries: NDArray[np.float32]
    corners: LayoutCorners
    corner_maps: NDArray[np.float32]
    room_type: int


def layout_targets(
    labels: NDArray[np.integer],
    boundary_sigma: float = 1.0,
    corner_sigma: float = 2.0,
    min_area: float = 0.002,
) -> LayoutTargets:
    """Boundary maps, corners, corner heat maps and LSUN room type of a contract label map.

    Args:
        labels: (H, W) contract label map.
        boundary_sigma: Gaussian widening of the boundary lines, pixels.
        corner_sigma: Gaussian of the corner heat maps, pixels.
        min_area: smallest visible surface fraction.
    """
    lab = relabel_walls_left_to_right(labels)
    corners = layout_corners(lab, min_area=min_area)
    return LayoutTargets(
        labels=lab,
        boundaries=boundary_maps(lab, boundary_sigma),
        corners=corners,
        corner_maps=corner_heatmaps(corners, lab.shape, corner_sigma),
        room_type=room_type(lab, min_area),
    )


def hidden_floor_columns(
    labels: NDArray[np.integer],
    depth: NDArray[np.floating],
    K: NDArray[np.floating],
    rotation: NDArray[np.floating],
    centre: NDArray[np.floating],
    floor_y: float,
    tolerance: float = 0.05,
) -> NDArray[np.bool_]:
    """Image columns whose wall-floor boundary is hidden (furniture in front of the wall's foot).

    The label map is the empty room's; the depth map is what the photo shows. In each column,
    the floor pixel just below the topmost wall-floor boundary is hidden when the photo's depth
    there is more than ``tolerance`` (relative) shorter than the floor plane's, the ray
    intersected with the floor at ``floor_y`` (world Y) through the pose.

    Args:
        labels: (H, W) contract label map (empty room).
        depth: (H, W) Z depth in metres of the same photo, 0 where unknown (never hidden).
        K: (3, 3) intrinsics.
        rotation: (4,) camera-to-world quaternion.
        centre: (3,) camera centre, world metres.
        floor_y: world Y of the floor, metres.
        tolerance: relative depth shortfall that counts as hidden.

    Returns:
        (W,) bool, True where the column's wall-floor boundary is hidden.
    """
    from griha.geometry.camera import pixel_rays_world

    lab = _check_labels(labels)
    h, w = lab.shape
    if np.shape(depth) != (h, w):
        raise ValueError(f"depth map {np.shape(depth)} and label map {(h, w)} differ in size")
    is_floor = lab == FLOOR
    below_wall = np.zeros_like(is_floor)
    below_wall[1:] = is_floor[1:] & (lab[:-1] >= FIRST_WALL)
    has = below_wall.any(axis=0)
    v = np.argmax(below_wall, axis=0)  # the topmost boundary floor pixel of each column
    u = np.arange(w)
    rays = pixel_rays_world(np.stack([u, v], 1).astype(np.float64), K, rotation)
    with np.errstate(divide="ignore", invalid="ignore"):
        z_floor = (floor_y - float(np.asarray(centre)[1])) / rays[:, 1]  # Z depth of the floor
    d = np.asarray(depth, dtype=np.float64)[v, u]
    ok = has & (d > 0) & np.isfinite(z_floor) & (z_floor > 0)
    return ok & (d < (1.0 - tolerance) * np.where(ok, z_floor, 0.0))


def export_targets(
    capture_dir: str | Path,
    out_dir: str | Path,
    boundary_sigma: float = 1.0,
    corner_sigma: float = 2.0,
) -> Path:
    """Write the layout targets of every frame with a layout file of one capture.

    Writes under ``out_dir``: ``boundary/<frame id>.png`` (RGB = wall-wall, wall-floor,
    wall-ceiling, 0-255), ``corners/<frame id>.png`` (the max over corner channels, 0-255)
    and ``targets.json`` (per frame: room type, keypoints ``[u, v]`` with their kinds). Never
    writes into the capture folder.

    Args:
        capture_dir: a contract capture folder.
        out_dir: output folder (created; must not be the capture folder).
        boundary_sigma: Gaussian widening of the boundary lines, pixels.
        corner_sigma: Gaussian of the corner heat maps, pixels.

    Returns:
        The path of ``targets.json``.
    """
    import cv2

    from griha.io import read_capture

    capture = read_capture(capture_dir)
    out = Path(out_dir)
    if out.resolve() == capture.root.resolve():
        raise ValueError(f"{out}: refusing to write layout targets into the capture folder")
    (out / "boundary").mkdir(parents=True, exist_ok=True)
    (out / "corners").mkdir(parents=True, exist_ok=True)
    frames = {}
    for frame in capture.frames:
        if frame.layout is None:
            continue
        t = layout_targets(capture.load_layout(frame), boundary_sigma, corner_sigma)
        rgb = np.round(255 * t.boundaries.transpose(1, 2, 0)).astype(np.uint8)
        cv2.imwrite(str(out / "boundary" / f"{frame.id}.png"), rgb[:, :, ::-1])
        cv2.imwrite(
            str(out / "corners" / f"{frame.id}.png"),
            np.round(255 * t.corner_maps.max(0)).astype(np.uint8),
        )
        frames[frame.id] = {
            "room_type": t.room_type,
            "corners": [[round(float(u), 2), round(float(v), 2)] for u, v in t.corners.points],
            "corner_kinds": [CORNER_KINDS[k] for k in t.corners.kinds],
        }
    path = out / "targets.json"
    path.write_text(
        json.dumps(
            {"capture": str(capture.root), "boundary_channels": list(BOUNDARY_CHANNELS),
             "boundary_sigma": boundary_sigma, "corner_sigma": corner_sigma, "frames": frames},
            indent=1,
        ) + "\n"
    )  # fmt: skip
    return path
