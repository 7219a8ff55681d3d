"""A capture seen at a working resolution: photos larger than a size are downscaled as they load.

A phone writes 12 MP photos (4032 x 3024); the networks read 160-320 px inputs and the
geometry needs no more than about a thousand pixels across (on the synthetic benchmark floor
written at 3840 x 2880, 640 x 480 photos gave the same area error, ``results/FINDINGS.md``),
while label maps, depth maps and the boundary scans of full-size photos cost seconds and
gigabytes. :func:`scaled_capture` returns a view of a capture in which every photo whose longer
side exceeds ``max_side`` pixels is resized (aspect ratio kept): its intrinsics
(:meth:`griha.io.capture.Intrinsics.scaled`) and door boxes are scaled in memory, its image is
resized by pixel area, its depth map resampled without blending in missing values
(:func:`griha.io.capture.resample_depth`), its layout map by the nearest pixel. Nothing is
written; poses and metric quantities are unchanged, so plans are in metres as before.
"""

from __future__ import annotations

from dataclasses import dataclass, field, fields, replace

import numpy as np
from numpy.typing import NDArray

from griha.io.capture import Capture, Frame, resample_depth

__all__ = ["ScaledCapture", "scaled_capture", "working_size"]


def working_size(width: int, height: int, max_side: int) -> tuple[int, int]:
    """``(width, height)`` with the longer side at most ``max_side`` pixels, aspect kept.

    >>> working_size(4032, 3024, 1024), working_size(320, 240, 1024), working_size(3024, 4032, 1000)
    ((1024, 768), (320, 240), (750, 1000))
    """
    if max_side < 16:
        raise ValueError(f"max_side: expected at least 16 pixels, got {max_side}")
    s = max_side / max(width, height)
    if s >= 1.0:
        return width, height
    return max(1, round(width * s)), max(1, round(height * s))


@dataclass
class ScaledCapture(Capture):
    """A :class:`Capture` whose large photos (and their rasters) are downscaled as they load.

    Attributes:
        source: the capture as stored (its frames at their stored sizes).
    """

    source: Capture | None = field(default=None, repr=False, compare=False)

    def _source_frame(self, frame: Frame) -> Frame:
        assert self.source is not None
        return next(f for f in self.source.frames if f.id == frame.id)

    def _resized(self, a: NDArray, frame: Frame, nearest: bool) -> NDArray:
        import cv2

        size = (frame.intrinsics.width, frame.intrinsics.height)
        if a.shape[1::-1] == size:
            return a
        return cv2.resize(a, size, interpolation=cv2.INTER_NEAREST if nearest
                          else cv2.INTER_AREA)

    def load_image(self, frame: Frame, *, draft: tuple[int, int] | None = None
                   ) -> NDArray[np.uint8]:
        """(H, W, 3) RGB uint8 image of ``frame`` at the working size.

        ``draft`` is ignored: the image is no larger than the working size already.

        A JPEG is decoded at a reduced size no smaller than the working size
        (:meth:`Capture.load_image`'s ``draft``), then resized by pixel area.
        """
        assert self.source is not None
        size = (frame.intrinsics.width, frame.intrinsics.height)
        image = self.source.load_image(self._source_frame(frame), draft=size)
        return self._resized(image, frame, False)

    def load_depth(self, frame: Frame) -> NDArray[np.float32]:
        """(H, W) Z depth of ``frame`` in metres at the working size (0 where unknown)."""
        assert self.source is not None
        depth = self.source.load_depth(self._source_frame(frame))
        return resample_depth(depth, (frame.intrinsics.width, frame.intrinsics.height))

    def load_layout(self, frame: Frame) -> NDArray[np.uint8]:
        """(H, W) layout label map of ``frame`` at the working size (nearest label)."""
        assert self.source is not None
        return self._resized(self.source.load_layout(self._source_frame(frame)), frame, True)


def _scaled_frame(frame: Frame, max_side: int) -> Frame:
    K = frame.intrinsics
    w, h = working_size(K.width, K.height, max_side)
    if (w, h) == (K.width, K.height):
        return frame
    sx, sy = w / K.width, h / K.height
    doors = (None if frame.doors is None else
             tuple((b[0] * sx, b[1] * sy, b[2] * sx, b[3] * sy) for b in frame.doors))
    return replace(frame, intrinsics=K.scaled(w, h), doors=doors)


def scaled_capture(capture: Capture, max_side: int | None) -> Capture:
    """The capture with every photo whose longer side exceeds ``max_side`` downscaled.

    Returns ``capture`` itself when ``max_side`` is None or no photo is larger; otherwise a
    :class:`ScaledCapture` over it (which may itself be a view, such as
    :func:`griha.io.upright.upright_capture`'s).
    """
    if max_side is None:
        return capture
    frames = [_scaled_frame(f, int(max_side)) for f in capture.frames]
    if all(a is b for a, b in zip(frames, capture.frames, strict=True)):
        return capture
    base = {f.name: getattr(capture, f.name) for f in fields(Capture) if f.init}
    base["frames"] = frames
    K = capture.intrinsics
    base["intrinsics"] = K.scaled(*working_size(K.width, K.height, int(max_side)))
    return ScaledCapture(**base, source=capture)
