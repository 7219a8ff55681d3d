"""Door detectors: the paper's YOLOv1 and a CPU-sized anchor-free YOLO-style detector.

Both take a batch of letterboxed RGB images ``(B, 3, S, S)`` in [0, 1] and return raw head
outputs that their loss (``griha.models.losses.yolo``) trains and their :meth:`decode` turns
into boxes: per image a dict with ``boxes`` (K, 4) xyxy in input pixels, ``scores`` (K,) and
``labels`` (K,), after a confidence threshold and class-wise NMS
(:func:`torchvision.ops.batched_nms`).

- :class:`YOLOv1` (Redmon et al. 2016): 24 conv layers + 2 fully connected layers, 448x448
  input, S x S grid (7), B boxes per cell (2), C classes; output ``(B, S, S, 5B + C)``.
- :class:`YoloAF`: a small conv backbone (5 stride-2 stages, residual blocks, BN + SiLU), an FPN
  over strides 8/16/32 and an anchor-free head per level (class logits + distances to the four
  box sides, FCOS/YOLOX style). Every feature-map point inside the centre of an object is a
  positive, so each object trains many predictions per step; from scratch on ~900 images this
  converges much faster than YOLOv1's one-cell-per-object rule, and the stride-8 level keeps
  small objects (handles) that a 7x7 grid cannot separate. ``fine_level=True`` adds a stride-4
  level for objects under the stride-8 grid.
"""

from __future__ import annotations

import math

import torch
import torch.nn.functional as F
from torch import Tensor, nn
from torchvision.ops import batched_nms

__all__ = ["YOLOv1", "YoloAF", "decode_detections", "YOLOV1_LAYERS"]

#: YOLOv1's conv layers (Redmon et al. 2016, Fig. 3): (kernel, out channels, stride) or "M"
#: for a 2x2 max-pool. 24 conv entries.
YOLOV1_LAYERS: tuple = (
    (7, 64, 2), "M",
    (3, 192, 1), "M",
    (1, 128, 1), (3, 256, 1), (1, 256, 1), (3, 512, 1), "M",
    *[(1, 256, 1), (3, 512, 1)] * 4, (1, 512, 1), (3, 1024, 1), "M",
    *[(1, 512, 1), (3, 1024, 1)] * 2, (3, 1024, 1), (3, 1024, 2),
    (3, 1024, 1), (3, 1024, 1),
)  # fmt: skip


def _nms(boxes, scores, labels, iou_threshold, max_det):
    keep = batched_nms(boxes, scores, labels, iou_threshold)[:max_det]
    return {"boxes": boxes[keep], "scores": scores[keep], "labels": labels[keep]}


def decode_detections(
    boxes: Tensor,
    scores: Tensor,
    score_threshold: float = 0.05,
    iou_threshold: float = 0.6,
    max_det: int = 100,
    pre_nms: int = 1000,
    img_size: float | None = None,
) -> list[dict[str, Tensor]]:
    """Threshold, class-wise NMS and top-k over dense predictions.

    Args:
        boxes: (B, N, 4) xyxy input pixels, one box per prediction, shared by all classes.
        scores: (B, N, C) class scores in [0, 1].
        score_threshold: drop (prediction, class) pairs below this score.
        iou_threshold: NMS IoU, applied per class.
        max_det: most detections per image.
        pre_nms: most candidates per image entering NMS (highest scores).
        img_size: clip boxes to ``[0, img_size]`` when given.

    Returns:
        Per image ``{"boxes": (K, 4), "scores": (K,), "labels": (K,) int64}``, by score.
    """
    out = []
    num_classes = scores.shape[-1]
    for b in range(boxes.shape[0]):
        flat = scores[b].reshape(-1)
        cand = torch.nonzero(flat > score_threshold).squeeze(1)
        if cand.numel() > pre_nms:
            cand = cand[flat[cand].topk(pre_nms).indices]
        idx, labels = cand // num_classes, cand % num_classes
        bx = boxes[b, idx]
        if img_size is not None:
            bx = bx.clamp(0, img_size)
        out.append(_nms(bx.float(), flat[cand].float(), labels, iou_threshold, max_det))
    return out


class _ConvBN(nn.Sequential):
    def __init__(self, cin, cout, k=3, s=1, act="silu", bn=True):
        layers = [nn.Conv2d(cin, cout, k, s, k // 2, bias=not bn)]
        if bn:
            layers.append(nn.BatchNorm2d(cout))
        layers.append(nn.SiLU(inplace=True) if act == "silu" else nn.LeakyReLU(0.1, inplace=True))
        super().__init__(*layers)


class YOLOv1(nn.Module):
    """YOLOv1 (Redmon et al. 2016): 24 conv + 2 FC layers.

    Args:
        num_classes: C (4 for DoorDetect).
        grid: S, the output grid; the input side must be ``64 * S`` (448 for S = 7).
        boxes_per_cell: B.
        width: channel multiplier (1.0 = the paper; smaller only for tests).
        fc_hidden: units of the first FC layer (4096 in the paper).
        batch_norm: BN after each conv. The paper has none but pretrains the first 20 layers on
            ImageNet; without pretrained weights BN is what makes from-scratch training work.
        dropout: dropout after the first FC layer (0.5 in the paper).

    Output of :meth:`forward`: (B, S, S, 5 * boxes_per_cell + C); per cell ``B`` boxes as
    ``(x, y, sqrt(w), sqrt(h), confidence)`` (x, y in the cell, w, h relative to the image),
    then C class probabilities, all linear as in the paper.
    """

    def __init__(
        self,
        num_classes: int = 4,
        grid: int = 7,
        boxes_per_cell: int = 2,
        width: float = 1.0,
        fc_hidden: int = 4096,
        batch_norm: bool = False,
        dropout: float = 0.5,
    ):
        super().__init__()
        self.num_classes, self.grid, self.boxes_per_cell = num_classes, grid, boxes_per_cell
        self.img_size = 64 * grid
        layers, cin = [], 3
        for spec in YOLOV1_LAYERS:
            if spec == "M":
                layers.append(nn.MaxPool2d(2, 2))
                continue
            k, c, s = spec
            cout = max(8, int(round(c * width)))
            layers.append(_ConvBN(cin, cout, k, s, act="leaky", bn=batch_norm))
            cin = cout
        self.features = nn.Sequential(*layers)
        self.head = nn.Sequential(
            nn.Flatten(),
            nn.Linear(cin * grid * grid, fc_hidden),
            nn.LeakyReLU(0.1, inplace=True),
            nn.Dropout(dropout),
            nn.Linear(fc_hidden, grid * grid * (5 * boxes_per_cell + num_classes)),
        )

    def forward(self, x: Tensor) -> Tensor:
        """(B, 3, 64S, 64S) -> (B, S, S, 5B + C)."""
        if x.shape[-1] != self.img_size or x.shape[-2] != self.img_size:
            raise ValueError(f"YOLOv1 with S={self.grid} needs {self.img_size}px input, "
                             f"got {tuple(x.shape[-2:])}")  # fmt: skip
        s = self.grid
        return self.head(self.features(x)).view(x.shape[0], s, s, -1)

    def boxes_scores(self, out: Tensor) -> tuple[Tensor, Tensor]:
        """Dense boxes (B, S*S*Bb, 4) xyxy pixels and class scores (B, S*S*Bb, C).

        The class-specific score is ``confidence * class probability`` (paper, Sec. 2).
        """
        n, s, nb = out.shape[0], self.grid, self.boxes_per_cell
        box = out[..., : 5 * nb].reshape(n, s, s, nb, 5)
        cls = out[..., 5 * nb :].clamp(0, 1)
        ys, xs = torch.meshgrid(torch.arange(s, device=out.device),
                                torch.arange(s, device=out.device), indexing="ij")  # fmt: skip
        cx = (xs[..., None] + box[..., 0]) / s * self.img_size
        cy = (ys[..., None] + box[..., 1]) / s * self.img_size
        w = box[..., 2].clamp(min=0) ** 2 * self.img_size
        h = box[..., 3].clamp(min=0) ** 2 * self.img_size
        xyxy = torch.stack([cx - w / 2, cy - h / 2, cx + w / 2, cy + h / 2], -1)
        scores = box[..., 4].clamp(0, 1)[..., None] * cls[..., None, :]
        return xyxy.reshape(n, -1, 4), scores.reshape(n, -1, self.num_classes)

    def decode(self, out: Tensor, score_threshold=0.05, iou_threshold=0.5, max_det=100):
        """Boxes per image, see :func:`decode_detections`."""
        boxes, scores = self.boxes_scores(out)
        return decode_detections(boxes, scores, score_threshold, iou_threshold, max_det,
                                 img_size=self.img_size)  # fmt: skip


class _Res(nn.Module):
    def __init__(self, c):
        super().__init__()
        self.block = nn.Sequential(_ConvBN(c, c // 2, 1), _ConvBN(c // 2, c, 3))

    def forward(self, x):
        return x + self.block(x)


class YoloAF(nn.Module):
    """CPU-sized anchor-free YOLO-style detector (strides 8, 16, 32; optionally 4 too).

    Args:
        num_classes: C.
        width: channel multiplier of ``(16, 32, 64, 128, 256)`` backbone stages.
        neck_channels: FPN and head channels (before ``width``).
        depth: residual blocks per stage for the last four stages.
        img_size: the training/inference input side (any multiple of 32 works).
        fine_level: add a stride-4 level (strides 4, 8, 16, 32) for objects under the stride-8
            grid (DoorDetect's handles are ~8 px at 320 px). Its modules live under ``fine``
            so that a file without them loads into the other levels
            (:func:`griha.training.load_net_weights` with ``missing_ok=("fine.",)``).
        fine_channels: channels of the stride-4 level's neck and head (before ``width``).

    Output of :meth:`forward`: dict ``cls`` (B, N, C) logits, ``reg`` (B, N, 4) distances in
    pixels from each point to the box's left, top, right, bottom; ``points`` (N, 2) pixel
    centres and ``strides`` (N,) of the N = sum over levels of (S/stride)^2 points.
    """

    strides = (8, 16, 32)

    def __init__(
        self,
        num_classes: int = 4,
        width: float = 1.0,
        neck_channels: int = 64,
        depth: tuple[int, ...] = (1, 2, 2, 1),
        img_size: int = 320,
        prior_prob: float = 0.01,
        fine_level: bool = False,
        fine_channels: int = 32,
    ):
        super().__init__()
        self.num_classes, self.img_size = num_classes, img_size
        self.strides = (4, *YoloAF.strides) if fine_level else YoloAF.strides
        ch = [max(8, int(round(c * width))) for c in (16, 32, 64, 128, 256)]
        nc = max(8, int(round(neck_channels * width)))
        self.stem = _ConvBN(3, ch[0], 3, 2)
        stages = []
        for i in range(4):
            stages.append(nn.Sequential(_ConvBN(ch[i], ch[i + 1], 3, 2),
                                        *[_Res(ch[i + 1]) for _ in range(depth[i])]))  # fmt: skip
        self.stages = nn.ModuleList(stages)
        self.lateral = nn.ModuleList([_ConvBN(c, nc, 1) for c in ch[2:]])
        self.smooth = nn.ModuleList([_ConvBN(nc, nc, 3) for _ in ch[2:]])
        self.heads = nn.ModuleList([self._head(nc, num_classes) for _ in YoloAF.strides])
        heads = list(self.heads)
        if fine_level:  # stride 4: stage 0's map plus the stride-8 map, top-down
            nf = max(8, int(round(fine_channels * width)))
            self.fine = nn.ModuleDict({
                "lateral": _ConvBN(ch[1], nf, 1), "reduce": _ConvBN(nc, nf, 1),
                "smooth": _ConvBN(nf, nf, 3), "head": self._head(nf, num_classes),
            })  # fmt: skip
            heads.append(self.fine["head"])
        bias = -math.log((1 - prior_prob) / prior_prob)
        for h in heads:
            nn.init.constant_(h["cls"].bias, bias)
            nn.init.zeros_(h["reg"].weight)
            nn.init.constant_(h["reg"].bias, math.log(2.0))
        self._grid_cache: dict = {}

    @staticmethod
    def _head(c: int, num_classes: int) -> nn.ModuleDict:
        tower = nn.Sequential(_ConvBN(c, c, 3), _ConvBN(c, c, 3))
        return nn.ModuleDict({"tower": tower, "cls": nn.Conv2d(c, num_classes, 1),
                              "reg": nn.Conv2d(c, 4, 1)})  # fmt: skip

    def _points(self, shapes, device):
        key = (tuple(shapes), str(device))
        if key not in self._grid_cache:
            pts, strides = [], []
            for (h, w), s in zip(shapes, self.strides, strict=True):
                ys, xs = torch.meshgrid(torch.arange(h, device=device),
                                        torch.arange(w, device=device), indexing="ij")  # fmt: skip
                p = torch.stack([xs, ys], -1).reshape(-1, 2).float() * s + s / 2
                pts.append(p)
                strides.append(torch.full((h * w,), float(s), device=device))
            self._grid_cache[key] = (torch.cat(pts), torch.cat(strides))
        return self._grid_cache[key]

    def forward(self, x: Tensor) -> dict[str, Tensor]:
        """(B, 3, S, S) -> dict of dense head outputs (see class docstring)."""
        if x.shape[-1] % 32 or x.shape[-2] % 32:
            raise ValueError(f"YoloAF needs an input side divisible by 32, got {tuple(x.shape)}")
        feats = []
        y = self.stem(x)
        for stage in self.stages:
            y = stage(y)
            feats.append(y)
        lat = [lat(f) for lat, f in zip(self.lateral, feats[1:], strict=True)]
        for i in (1, 0):  # top-down pathway
            lat[i] = lat[i] + F.interpolate(lat[i + 1], size=lat[i].shape[-2:], mode="nearest")
        pyramid = [sm(p) for sm, p in zip(self.smooth, lat, strict=True)]
        heads = list(self.heads)
        if hasattr(self, "fine"):  # finest level first, as ``strides``
            f = self.fine
            p4 = f["lateral"](feats[0])
            p4 = p4 + F.interpolate(f["reduce"](lat[0]), size=p4.shape[-2:], mode="nearest")
            pyramid.insert(0, f["smooth"](p4))
            heads.insert(0, f["head"])
        cls_out, reg_out, shapes = [], [], []
        for head, p, s in zip(heads, pyramid, self.strides, strict=True):
            t = head["tower"](p)
            cls_out.append(head["cls"](t).flatten(2).transpose(1, 2))
            reg = head["reg"](t).flatten(2).transpose(1, 2)
            reg_out.append(torch.exp(reg.clamp(max=8.0)) * s)
            shapes.append(p.shape[-2:])
        points, strides = self._points(shapes, x.device)
        return {"cls": torch.cat(cls_out, 1), "reg": torch.cat(reg_out, 1),
                "points": points, "strides": strides, "img_size": x.shape[-1]}  # fmt: skip

    @staticmethod
    def boxes_from(out: dict[str, Tensor]) -> Tensor:
        """(B, N, 4) xyxy pixels of the dense predictions."""
        p, d = out["points"][None], out["reg"]
        return torch.cat([p - d[..., :2], p + d[..., 2:]], -1)

    def boxes_scores(self, out: dict[str, Tensor]) -> tuple[Tensor, Tensor]:
        """Dense boxes (B, N, 4) xyxy input pixels and class scores (B, N, C) in [0, 1]."""
        return self.boxes_from(out), out["cls"].sigmoid()

    def decode(self, out, score_threshold=0.05, iou_threshold=0.6, max_det=100):
        """Boxes per image, see :func:`decode_detections`."""
        return decode_detections(*self.boxes_scores(out), score_threshold, iou_threshold,
                                 max_det, img_size=out["img_size"])  # fmt: skip
