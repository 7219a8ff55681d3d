"""The layout network's input: a photo resized and normalised, with line maps and depth.

Kept apart from :mod:`griha.data.layout` (the training data, which imports Lightning), so
that inference (:class:`griha.models.layout_infer.LayoutPredictor`) does not pay for it.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import NDArray

from griha.data.resample import resize_map

__all__ = ["IMAGE_MEAN", "IMAGE_STD", "DEPTH_CLIP", "depth_channel", "prepare_input"]

IMAGE_MEAN = np.array([0.485, 0.456, 0.406], np.float32)
IMAGE_STD = np.array([0.229, 0.224, 0.225], np.float32)
#: the depth channel's range: natural-log depth about its median, clipped to +- this
DEPTH_CLIP = 2.0


def depth_channel(depth: NDArray[np.floating]) -> NDArray[np.float32]:
    """The layout network's depth input: log depth about its median, scale-free.

    ``log(Z) - median(log Z)`` over the valid pixels (finite, > 0), clipped to
    ``+-DEPTH_CLIP``; invalid pixels are 0. A depth map known only up to scale (a monocular
    network's, whatever focal length it assumed) gives the same channel.

    Args:
        depth: (H, W) Z depth, metres (any unit: only ratios count).

    Returns:
        (H, W) float32.
    """
    d = np.asarray(depth, dtype=np.float32)
    valid = np.isfinite(d) & (d > 0)
    out = np.zeros(d.shape, np.float32)
    if valid.any():
        logd = np.log(d[valid])
        out[valid] = np.clip(logd - np.median(logd), -DEPTH_CLIP, DEPTH_CLIP)
    return out


def prepare_input(
    image: NDArray[np.uint8],
    size: tuple[int, int],
    lines: bool,
    depth: NDArray[np.floating] | None = None,
) -> NDArray[np.float32]:
    """Network input of an RGB photo: resized, normalised, optionally with line maps and depth.

    Args:
        image: (H, W, 3) uint8 RGB, any size.
        size: (H, W) of the network input.
        lines: append the 3 Manhattan line-segment maps.
        depth: (H', W') Z depth of the photo (any size; metres, only ratios count), appended
            last as :func:`depth_channel` at the input size; None: no depth channel.

    Returns:
        (3, 4, 6 or 7, h, w) float32: RGB, line maps, depth.
    """
    import cv2

    img = np.ascontiguousarray(image)
    if img.shape[:2] != tuple(size):
        img = cv2.resize(img, (size[1], size[0]), interpolation=cv2.INTER_AREA)
    x = ((img.astype(np.float32) / 255.0 - IMAGE_MEAN) / IMAGE_STD).transpose(2, 0, 1)
    if lines:
        from griha.models.layout_lines import manhattan_line_maps

        x = np.concatenate([x, manhattan_line_maps(img)], 0)
    if depth is not None:
        d = np.asarray(depth, dtype=np.float32)
        if d.ndim != 2:
            raise ValueError(f"depth: expected an (H, W) map, got shape {d.shape}")
        if d.shape != tuple(size):
            d = resize_map(d, tuple(size), "centre")  # no blend across depth edges
        x = np.concatenate([x, depth_channel(d)[None]], 0)
    return np.ascontiguousarray(x, dtype=np.float32)
