"""Contract-format variants of a capture, as other phones and capture apps would write it.

The pipeline is judged on captures it never saw, written by other means. These writers turn
one capture folder into another that is equally valid under ``shared/capture-format.md`` but
stored differently, so that ``eval/capture_variants.py`` can measure what each difference
costs:

- ``sideways``: each photo as the sensor stores it when the phone is held in portrait (the
  image turned a quarter clockwise, the pose rolled to match, see
  :mod:`griha.geometry.upright`);
- ``portrait``: an upright 3:4 photo (the centre of the width kept, a narrower horizontal
  field of view);
- ``wide``: an upright 16:9 photo (the centre of the height kept);
- ``double``: twice the resolution (bicubic), intrinsics scaled;
- ``phone``: a phone camera's resolution, about 4000 px wide (the integer factor nearest
  ``4000 / width``, at least 1; bicubic), intrinsics scaled: 12 MP photos of 320 x 240 ones;
- ``jpeg``: the photos compressed harder, as JPEG of quality 70 (``images/<name>.jpg``;
  capture apps choose their own; the synthetic world's phones write 78-95);
- ``no_floor_y``: ``floor_y`` unknown (no ARCore plane);
- ``depth_quarter``: ``floor_y`` unknown and the depth files at a quarter of the photos'
  width and height (the pixel nearest each 4x4 block's centre), as a phone's depth API
  writes them: the floor then comes from that depth;
- ``frame_intrinsics``: the intrinsics written per frame instead of once;
- ``depth_noisy``: the depth files as a phone's depth API might measure them (an assumed
  error model, not a measured one): each frame's depth scaled by ``1 + N(0, 2 %)`` and each
  pixel by ``1 + N(0, 2 % per metre of its depth)`` (a ranging error that grows with the
  square of the distance), seeded by the frame's place in the capture; ``floor_y`` kept.

Photos, depth and layout maps are transformed alike (depth and layout by nearest
neighbour), door boxes are turned, cropped (boxes left with no width dropped) or scaled.
Photos are written as PNG (lossless, ``images/<name>.png``; ``jpeg`` excepted), so that a
variant differs from its source only by what it is meant to change: re-encoding the JPEG
photos alone moved the mean area error of the same 6 captures by 1.8 points (which the
``jpeg`` variant now measures on purpose). The source folder is only read;
``ground_truth.json`` is copied.
"""

from __future__ import annotations

import shutil
from collections.abc import Callable
from dataclasses import replace
from pathlib import Path

import numpy as np
from numpy.typing import NDArray

from griha.data.resample import resize_nearest
from griha.geometry.upright import turn_raster
from griha.io.capture import (
    Capture,
    Frame,
    Intrinsics,
    read_capture,
    read_layout_png,
    write_capture,
    write_depth_png,
    write_layout_png,
)
from griha.io.upright import turn_frame

__all__ = ["VARIANTS", "noisy_depth", "write_variant"]

VARIANTS = ("sideways", "portrait", "wide", "double", "phone", "jpeg", "no_floor_y",
            "depth_quarter", "frame_intrinsics", "depth_noisy")
NOISE_FRAME, NOISE_PIXEL = 0.02, 0.02  # ``depth_noisy``: per frame; per pixel and metre
DEPTH_STEP = 4  # ``depth_quarter``: a quarter of the rows and columns (centre-aligned nearest)
JPEG_QUALITY = 70  # the ``jpeg`` variant's

Raster = Callable[[NDArray, bool], NDArray]  # (array, is_label_or_depth) -> array


def _crop(K: Intrinsics, width: int, height: int):
    """A centred crop to ``width`` x ``height``: new intrinsics, raster and box maps."""
    left, top = (K.width - width) // 2, (K.height - height) // 2
    K2 = Intrinsics(width, height, K.fx, K.fy, K.cx - left, K.cy - top)

    def raster(a: NDArray, nearest: bool) -> NDArray:
        return np.ascontiguousarray(a[top:top + height, left:left + width])

    def box(b):
        u0, v0 = max(0.0, b[0] - left), max(0.0, b[1] - top)
        u1, v1 = min(float(width), b[2] - left), min(float(height), b[3] - top)
        return (u0, v0, u1, v1) if u1 > u0 and v1 > v0 else None

    return K2, raster, box


def _scale(K: Intrinsics, s: int):
    import cv2

    K2 = K.scaled(K.width * s, K.height * s)

    def raster(a: NDArray, nearest: bool) -> NDArray:
        mode = cv2.INTER_NEAREST if nearest else cv2.INTER_CUBIC
        return cv2.resize(a, (K2.width, K2.height), interpolation=mode)

    return K2, raster, lambda b: tuple(float(v) * s for v in b)


def write_variant(src: str | Path, dst: str | Path, variant: str) -> Path:
    """Write ``variant`` (one of :data:`VARIANTS`) of the capture ``src`` into ``dst``.

    Args:
        src: a capture folder (read only).
        dst: a new folder (must not exist).
        variant: which storage difference.

    Returns:
        ``dst``.

    Raises:
        ValueError: unknown variant.
        FileExistsError: ``dst`` exists.
    """
    if variant not in VARIANTS:
        raise ValueError(f"variant: expected one of {VARIANTS}, got {variant!r}")
    src, dst = Path(src), Path(dst)
    if dst.exists():
        raise FileExistsError(f"{dst}: exists; variants are written into new folders")
    cap = read_capture(src)
    dst.mkdir(parents=True)
    if cap.ground_truth_path is not None:
        shutil.copy(cap.ground_truth_path, dst / cap.ground_truth_path.name)
    frames, K0 = [], cap.intrinsics
    for i, f in enumerate(cap.frames):
        K = f.intrinsics
        if variant == "sideways":  # one clockwise turn: three counter-clockwise
            image = _write_rasters(cap, f, dst, lambda a, nearest: turn_raster(a, 3))
            frames.append(replace(turn_frame(f, 3), image=image))
            continue
        if variant == "portrait":
            K2, raster, box = _crop(K, min(K.width, int(round(K.height * 3 / 4))), K.height)
        elif variant == "wide":
            K2, raster, box = _crop(K, K.width, min(K.height, int(round(K.width * 9 / 16))))
        elif variant == "double":
            K2, raster, box = _scale(K, 2)
        elif variant == "phone":
            K2, raster, box = _scale(K, max(1, round(4000 / K.width)))
        else:
            K2, raster, box = K, (lambda a, nearest: a), (lambda b: tuple(b))
        image = _write_rasters(
            cap, f, dst, raster, jpeg=variant == "jpeg",
            depth_raster=_depth_raster(variant, i))
        doors = None if f.doors is None else tuple(
            b2 for b2 in (box(b) for b in f.doors) if b2 is not None)
        frames.append(replace(f, image=image, intrinsics=K2, doors=doors,
                              own_intrinsics=f.own_intrinsics or variant == "frame_intrinsics"))
    first = frames[0].intrinsics if frames else K0
    new = Capture(root=dst, intrinsics=first if variant != "frame_intrinsics" else K0,
                  frames=frames,
                  floor_y=None if variant in ("no_floor_y", "depth_quarter") else cap.floor_y,
                  device_model=cap.device_model, extra=dict(cap.extra))
    write_capture(new, dst)
    return dst


def _depth_raster(variant: str, index: int) -> Callable[[NDArray], NDArray] | None:
    """What ``variant`` does to frame ``index``'s depth file after its raster (None: nothing)."""
    if variant == "depth_quarter":
        return lambda a: resize_nearest(a, (a.shape[0] // DEPTH_STEP, a.shape[1] // DEPTH_STEP))
    if variant == "depth_noisy":
        return lambda a: noisy_depth(a, index)
    return None


def noisy_depth(depth: NDArray[np.floating], seed: int) -> NDArray[np.float32]:
    """``depth`` (H, W) metres, 0 unknown, with the ``depth_noisy`` variant's errors.

    One scale for the frame, ``1 + N(0, NOISE_FRAME)``, and per pixel ``1 + N(0,
    NOISE_PIXEL * Z)`` (``Z`` in metres); unknown pixels stay 0, and no pixel becomes
    negative (at most a 50 % shortfall).
    """
    rng = np.random.default_rng(seed)
    d = np.asarray(depth, np.float64)
    scale = 1.0 + NOISE_FRAME * rng.standard_normal()
    factor = 1.0 + NOISE_PIXEL * d * rng.standard_normal(d.shape)
    return np.where(d > 0, d * scale * np.maximum(factor, 0.5), 0.0).astype(np.float32)


def _write_rasters(cap: Capture, f: Frame, dst: Path, raster: Raster, jpeg: bool = False,
                   depth_raster: Callable[[NDArray], NDArray] | None = None) -> str:
    """Write the frame's photo (PNG, or JPEG of :data:`JPEG_QUALITY`), depth and layout.

    ``depth_raster``, when given, is applied to the depth after ``raster``.

    Returns:
        The photo's path relative to ``dst``.
    """
    from PIL import Image

    def target(rel: str) -> Path:
        p = dst / rel
        p.parent.mkdir(parents=True, exist_ok=True)
        return p

    image = str(Path(f.image).with_suffix(".jpg" if jpeg else ".png"))
    Image.fromarray(raster(cap.load_image(f), False)).save(
        target(image), **({"quality": JPEG_QUALITY} if jpeg else {}))
    if f.depth is not None:
        depth = raster(cap.load_depth(f), True)
        write_depth_png(target(f.depth), depth if depth_raster is None else depth_raster(depth))
    if f.layout is not None:
        write_layout_png(target(f.layout), raster(read_layout_png(cap.path(f.layout)), True))
    return image
