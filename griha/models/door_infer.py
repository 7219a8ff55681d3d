"""Door detector inference: bundled weights -> boxes in pixels of the input photos.

Weights file (``torch.save`` of a dict, fp16 tensors)::

    {"format": "griha-door-weights", "version": 1, "net": "YoloAF" | "YOLOv1",
     "net_kwargs": {...}, "img_size": 320, "class_names": [...], "state_dict": {...},
     "meta": {...}}

Used by the plan pipeline (``DoorPredictor.from_weights().predict(images)``, class "door").
"""

from __future__ import annotations

from collections.abc import Sequence
from pathlib import Path
from typing import Any

import numpy as np
import torch
from numpy.typing import NDArray
from torch import nn

from griha.data.doors import CLASS_NAMES, letterbox
from griha.models import ModelUnavailableError, default_weights
from griha.models.nets.yolo import YoloAF, YOLOv1, decode_detections

__all__ = ["DoorPredictor", "export_weights", "WEIGHTS_FORMAT", "DEFAULT_WEIGHTS_NAME"]

WEIGHTS_FORMAT = "griha-door-weights"
DEFAULT_WEIGHTS_NAME = "door.pt"
_NETS: dict[str, type[nn.Module]] = {"YoloAF": YoloAF, "YOLOv1": YOLOv1}


def export_weights(
    net: nn.Module,
    path: str | Path,
    net_kwargs: dict[str, Any],
    img_size: int,
    class_names: Sequence[str] = CLASS_NAMES,
    meta: dict[str, Any] | None = None,
) -> Path:
    """Save ``net`` as an fp16 weights file that :meth:`DoorPredictor.from_weights` reads.

    Args:
        net: a :class:`YoloAF` or :class:`YOLOv1`.
        path: output file.
        net_kwargs: the constructor arguments of ``net``.
        img_size: inference input side.
        class_names: class names by id.
        meta: anything to record (commit, config, metrics).
    """
    name = type(net).__name__
    if name not in _NETS:
        raise ValueError(f"cannot export {name}; known nets: {sorted(_NETS)}")
    state = {k: (v.detach().half() if v.dtype.is_floating_point else v.detach()).cpu()
             for k, v in net.state_dict().items()}  # fmt: skip
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    torch.save({
        "format": WEIGHTS_FORMAT, "version": 1, "net": name, "net_kwargs": dict(net_kwargs),
        "img_size": int(img_size), "class_names": list(class_names), "state_dict": state,
        "meta": dict(meta or {}),
    }, path)  # fmt: skip
    return path


class DoorPredictor:
    """Batched door detection on RGB photos of any size.

    Args:
        net: the detector (eval mode is set here).
        img_size: letterbox side the net runs at.
        class_names: class names by id.
        batch_size: images per forward pass.
        nms_iou: class-wise NMS IoU.
        flip: test-time augmentation: also run each photo mirrored left-right and take the
            class-wise NMS over both runs' dense predictions together (the mirrored boxes
            mirrored back). Doubles the network's work.
    """

    def __init__(self, net: nn.Module, img_size: int, class_names: Sequence[str] = CLASS_NAMES,
                 batch_size: int = 8, nms_iou: float = 0.6,
                 device: str | torch.device = "cpu", flip: bool = False):  # fmt: skip
        self.device = torch.device(device)
        self.net = net.eval().float().to(self.device)
        self.img_size, self.class_names = int(img_size), list(class_names)
        if self.img_size <= 0 or (isinstance(net, YoloAF) and self.img_size % 32):
            raise ValueError(f"door detector input side must be a positive multiple of 32 for "
                             f"{type(net).__name__}, got {img_size}")  # fmt: skip
        if isinstance(net, YOLOv1) and self.img_size != net.img_size:
            raise ValueError(f"YOLOv1 runs at its own input side {net.img_size} only, "
                             f"got {img_size}")  # fmt: skip
        if flip and not hasattr(net, "boxes_scores"):
            raise ValueError(f"flip needs a net with dense outputs (boxes_scores); "
                             f"{type(net).__name__} has none")  # fmt: skip
        self.batch_size, self.nms_iou, self.flip = batch_size, nms_iou, bool(flip)
        self.meta: dict[str, Any] = {}

    @classmethod
    def from_weights(cls, path: str | Path | None = None, img_size: int | None = None,
                     **kwargs: Any) -> DoorPredictor:  # fmt: skip
        """Load a weights file (default: the bundled ``data/weights/door.pt``).

        Args:
            path: weights file.
            img_size: letterbox side to run at instead of the file's (a multiple of 32; the
                anchor-free net runs at any such side).
            kwargs: the constructor's other arguments (``flip``, ``batch_size``, ...).

        Raises:
            ModelUnavailableError: when the file is missing or is not a door weights file.
        """
        path = default_weights(DEFAULT_WEIGHTS_NAME) if path is None else Path(path)
        if not path.is_file():
            raise ModelUnavailableError(f"door weights {path} not found")
        try:
            data = torch.load(path, map_location="cpu", weights_only=True)
        except Exception as exc:  # torch raises several types for a corrupt file
            raise ModelUnavailableError(f"{path}: cannot read door weights ({exc})") from exc
        if not isinstance(data, dict) or data.get("format") != WEIGHTS_FORMAT:
            raise ModelUnavailableError(f"{path}: not a {WEIGHTS_FORMAT} file")
        if data.get("net") not in _NETS:
            raise ModelUnavailableError(f"{path}: unknown net {data.get('net')!r}")
        net = _NETS[data["net"]](**data["net_kwargs"])
        net.load_state_dict({k: v.float() if v.dtype.is_floating_point else v
                             for k, v in data["state_dict"].items()})  # fmt: skip
        side = data["img_size"] if img_size is None else img_size
        pred = cls(net, side, data.get("class_names", CLASS_NAMES), **kwargs)
        pred.meta = data.get("meta", {})
        return pred

    @torch.no_grad()
    def predict(
        self,
        images: Sequence[NDArray[np.uint8]],
        score_threshold: float = 0.25,
        classes: Sequence[str] | None = None,
        max_det: int = 100,
    ) -> list[list[dict[str, Any]]]:
        """Detect doors (and the other classes) in RGB photos.

        Args:
            images: (H, W, 3) uint8 RGB arrays, any sizes.
            score_threshold: keep detections with at least this score.
            classes: keep only these class names (default: all).
            max_det: most detections per image.

        Returns:
            Per image, detections by decreasing score: ``{"box": [u0, v0, u1, v1]`` pixels of
            that image, ``"score": float, "class": str}``.

        Raises:
            ValueError: naming the index of an image that is not (H, W, 3) uint8.
        """
        wanted = None if classes is None else set(classes)
        results: list[list[dict[str, Any]]] = []
        for start in range(0, len(images), self.batch_size):
            chunk = images[start : start + self.batch_size]
            tensors, params = [], []
            for k, img in enumerate(chunk):
                img = np.asarray(img)
                if img.ndim != 3 or img.shape[2] != 3 or img.dtype != np.uint8:
                    raise ValueError(f"image {start + k}: expected (H, W, 3) uint8 RGB, got "
                                     f"{img.shape} {img.dtype}")  # fmt: skip
                boxed, lb = letterbox(img, self.img_size)
                tensors.append(torch.from_numpy(boxed).permute(2, 0, 1).float() / 255.0)
                params.append((lb, img.shape[1], img.shape[0]))
            dets = self._detect(torch.stack(tensors).to(self.device), score_threshold, max_det)
            for det, ((scale, px, py), w, h) in zip(dets, params, strict=True):
                boxes = (det["boxes"].cpu().numpy().astype(np.float64) - [px, py, px, py]) / scale
                boxes = np.clip(boxes, 0, [w, h, w, h])
                out = []
                for box, score, lab in zip(boxes, det["scores"].tolist(),
                                           det["labels"].tolist(), strict=True):  # fmt: skip
                    name = self.class_names[lab]
                    if wanted is not None and name not in wanted:
                        continue
                    out.append({"box": [float(v) for v in box], "score": float(score),
                                "class": name})  # fmt: skip
                results.append(out)
        return results

    def _detect(self, x: torch.Tensor, score_threshold: float, max_det: int) -> list[dict]:
        """Decoded detections of a batch, with the mirrored run when ``flip`` is on."""
        if not self.flip:
            return self.net.decode(self.net(x), score_threshold, self.nms_iou, max_det)
        boxes, scores = self.net.boxes_scores(self.net(x))
        fboxes, fscores = self.net.boxes_scores(self.net(torch.flip(x, dims=[-1])))
        side = float(x.shape[-1])
        fboxes = torch.stack([side - fboxes[..., 2], fboxes[..., 1],
                              side - fboxes[..., 0], fboxes[..., 3]], -1)  # fmt: skip
        # two runs' candidates: twice decode_detections' default pre-NMS budget of 1000
        return decode_detections(torch.cat([boxes, fboxes], 1), torch.cat([scores, fscores], 1),
                                 score_threshold, self.nms_iou, max_det, pre_nms=2000,
                                 img_size=side)  # fmt: skip
