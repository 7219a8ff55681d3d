"""Centre-aligned nearest-neighbour resizing of label and depth maps.

OpenCV's ``INTER_NEAREST`` (and torch's ``mode="nearest"``) take source pixel
``floor(i * scale)`` for output pixel ``i``: the first pixel of each block. A map resized so
shows every edge lower and to the right of the photo that was resized by area: by
``(scale - 1) / 2`` source pixels at an integer factor (half a pixel at 2x, 1.5 at 4x), by
about ``scale / 2`` at another (0.88 photo pixels from 240 to 128 rows; stretching a crop of
70-90 % back up, 0.3-0.45 output pixels), and a network trained on such targets learns the
shift. Here each output pixel takes the source pixel nearest its centre, so edges
stay where the photo's content is; values are never blended (labels stay labels, a depth
hole stays a hole).
"""

from __future__ import annotations

import numpy as np
from numpy.typing import NDArray

__all__ = ["ASPECTS", "RESIZES", "check_resize", "fit_size", "nearest_indices", "resize_map",
           "resize_nearest"]

#: How a predictor feeds a photo of another aspect ratio than its input: ``"stretch"``
#: (resized to the input size) or ``"fit"`` (:func:`fit_size`, at its own aspect ratio).
ASPECTS = ("stretch", "fit")

#: How a training target map is brought to the network's size: ``"centre"``
#: (:func:`resize_nearest`) or ``"opencv"`` (OpenCV's ``INTER_NEAREST``, the first pixel of each
#: block, as the bundled weights were trained).
RESIZES = ("centre", "opencv")


def nearest_indices(n_src: int, n_dst: int) -> NDArray[np.int64]:
    """Source index of each output pixel of a centre-aligned nearest resize along one axis.

    Output pixel ``i`` is centred at source coordinate ``(i + 0.5) n_src / n_dst - 0.5``
    (pixel centres at integers) and takes the nearest source pixel. Where that centre lies
    exactly between two (an even scale factor: every pixel), even outputs take the one before
    and odd outputs the one after, so that edges move by half a source pixel either way and
    by none on average.

    Args:
        n_src: source length, pixels (>= 1).
        n_dst: output length, pixels (>= 1).

    Returns:
        (n_dst,) int64 source indices in ``[0, n_src)``.

    >>> nearest_indices(8, 4).tolist(), nearest_indices(4, 8).tolist()
    ([0, 3, 4, 7], [0, 0, 1, 1, 2, 2, 3, 3])
    >>> nearest_indices(6, 4).tolist(), nearest_indices(640, 160)[:3].tolist()
    ([0, 2, 3, 5], [1, 6, 9])
    """
    if n_src < 1 or n_dst < 1:
        raise ValueError(f"expected lengths >= 1, got {n_src} -> {n_dst}")
    x = (np.arange(n_dst) + 0.5) * (n_src / n_dst) - 0.5
    lo = np.floor(x)
    frac = x - lo
    idx = np.where(frac > 0.5, lo + 1, lo)
    idx = np.where(np.abs(frac - 0.5) < 1e-9, lo + np.arange(n_dst) % 2, idx)
    return np.clip(idx, 0, n_src - 1).astype(np.int64)


def resize_nearest(a: NDArray, size: tuple[int, int]) -> NDArray:
    """An (H0, W0, ...) array resized to ``size`` = (H, W) by centre-aligned nearest sampling.

    Args:
        a: (H0, W0) or (H0, W0, C) array of any dtype (values are copied, never blended).
        size: (H, W) of the output, pixels.

    Returns:
        (H, W, ...) array of ``a``'s dtype.

    >>> d = np.array([[1.0, 1.0, 0.0, 0.0], [2.0, 2.0, 3.0, 3.0]], np.float32)
    >>> resize_nearest(d, (1, 2)).tolist()   # ties at 2x: row 0; columns 0 and 3
    [[1.0, 0.0]]
    """
    arr = np.asarray(a)
    if arr.ndim < 2:
        raise ValueError(f"expected an (H, W, ...) array, got shape {arr.shape}")
    h, w = int(size[0]), int(size[1])
    if h < 1 or w < 1:
        raise ValueError(f"size: expected (H, W) >= 1, got {tuple(size)!r}")
    return arr[nearest_indices(arr.shape[0], h)][:, nearest_indices(arr.shape[1], w)]


def check_resize(how: str, name: str) -> str:
    """``how`` if it is one of :data:`RESIZES`, else a ValueError naming the option ``name``."""
    if how not in RESIZES:
        raise ValueError(f"{name}: expected one of {RESIZES}, got {how!r}")
    return how


def resize_map(a: NDArray, size: tuple[int, int], how: str = "centre") -> NDArray:
    """A label or depth map resized to ``size`` = (H, W) as ``how`` (:data:`RESIZES`) says.

    ``"centre"``: :func:`resize_nearest`; ``"opencv"``: OpenCV's ``INTER_NEAREST`` (edges
    ``(scale - 1) / 2`` source pixels down and right at an integer factor).
    """
    if check_resize(how, "resize") == "centre":
        return resize_nearest(a, size)
    import cv2

    return cv2.resize(np.ascontiguousarray(a), (int(size[1]), int(size[0])),
                      interpolation=cv2.INTER_NEAREST)


def fit_size(shape: tuple[int, ...], box: tuple[int, int], tolerance: float = 0.02,
             minimum: int = 8) -> tuple[int, int]:
    """(h, w) of a photo of ``shape`` (H, W, ...) fitted inside ``box`` = (H, W).

    At the photo's own aspect ratio: the full height for a narrower photo, the full width for
    a wider one. A photo within ``tolerance`` (relative) of the box's aspect ratio gets the
    box itself; neither side is under ``minimum`` pixels.

    >>> fit_size((240, 180), (120, 160)), fit_size((180, 320), (120, 160))
    ((120, 90), (90, 160))
    >>> fit_size((3000, 4000, 3), (120, 160)), fit_size((241, 320), (120, 160))
    ((120, 160), (120, 160))
    """
    H, W = int(box[0]), int(box[1])
    h, w = int(shape[0]), int(shape[1])
    if abs(np.log((w / h) / (W / H))) <= tolerance:
        return H, W
    if w / h < W / H:
        return H, max(minimum, int(round(H * w / h)))
    return max(minimum, int(round(W * h / w))), W
