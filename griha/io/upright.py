"""A capture seen with every photo upright (see :mod:`griha.geometry.upright`).

:func:`upright_capture` returns a view of a capture whose frames that were stored sideways or
upside down are turned upright by whole quarter turns: intrinsics, pose and door boxes are
turned in memory, and images, depth and layout maps are turned as they are loaded. Nothing is
written; frames that are already upright are unchanged, so for them the view is the capture.
"""

from __future__ import annotations

from dataclasses import dataclass, field, fields, replace

import numpy as np
from numpy.typing import NDArray

from griha.geometry.upright import (
    turn_box,
    turn_intrinsics,
    turn_quaternion,
    turn_raster,
    upright_turns,
)
from griha.io.capture import Capture, Frame, Intrinsics, Pose

__all__ = ["UprightCapture", "upright_capture", "turn_frame"]


@dataclass
class UprightCapture(Capture):
    """A :class:`Capture` whose rasters are turned as they load.

    Attributes:
        turns: frame id -> quarter turns counter-clockwise applied (frames absent: none).
    """

    turns: dict[str, int] = field(default_factory=dict)

    def load_image(self, frame: Frame, *, draft: tuple[int, int] | None = None
                   ) -> NDArray[np.uint8]:
        """(H, W, 3) RGB uint8 image of ``frame``, upright.

        ``draft``: the upright size a JPEG may be decoded down to (:meth:`Capture.load_image`).
        """
        k = self.turns.get(frame.id, 0)
        if draft is not None and k % 2:
            draft = (draft[1], draft[0])  # the file is stored turned
        return turn_raster(super().load_image(frame, draft=draft), k)

    def load_depth(self, frame: Frame) -> NDArray[np.float32]:
        """(H, W) Z depth in metres of ``frame``, upright (see :meth:`Capture.load_depth`)."""
        return turn_raster(super().load_depth(frame), self.turns.get(frame.id, 0))

    def _stored_size(self, frame: Frame) -> tuple[int, int]:
        """``(width, height)`` of ``frame``'s image as stored (before it was turned)."""
        w, h = frame.intrinsics.width, frame.intrinsics.height
        return (h, w) if self.turns.get(frame.id, 0) % 2 else (w, h)

    def load_layout(self, frame: Frame) -> NDArray[np.uint8]:
        """(H, W) layout label map of ``frame``, upright (see :meth:`Capture.load_layout`)."""
        return turn_raster(super().load_layout(frame), self.turns.get(frame.id, 0))


def turn_frame(frame: Frame, turns: int) -> Frame:
    """``frame`` with intrinsics, pose and door boxes turned ``turns`` quarter turns."""
    if turns % 4 == 0:
        return frame
    K = frame.intrinsics
    w, h, fx, fy, cx, cy = turn_intrinsics(K.width, K.height, K.fx, K.fy, K.cx, K.cy, turns)
    q = turn_quaternion(frame.pose.q, turns)
    doors = (None if frame.doors is None else
             tuple(turn_box(b, K.width, K.height, turns) for b in frame.doors))
    return replace(frame, intrinsics=Intrinsics(w, h, fx, fy, cx, cy),
                   pose=Pose(frame.pose.translation, tuple(float(v) for v in q)), doors=doors)


def upright_capture(capture: Capture) -> Capture:
    """The capture with every sideways or upside-down photo turned upright.

    Returns ``capture`` itself when every photo is upright already; otherwise an
    :class:`UprightCapture` whose ``turns`` records what was turned.
    """
    turns = {f.id: upright_turns(f.pose.q) for f in capture.frames}
    turns = {k: v for k, v in turns.items() if v}
    if not turns:
        return capture
    base = {f.name: getattr(capture, f.name) for f in fields(Capture) if f.init}
    base["frames"] = [turn_frame(f, turns.get(f.id, 0)) for f in capture.frames]
    return UprightCapture(**base, turns=turns)
