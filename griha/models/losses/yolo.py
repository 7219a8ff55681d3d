"""Losses of the door detectors in ``griha.models.nets.yolo``.

Targets are per image: ``boxes`` (M, 4) xyxy in network-input pixels and ``labels`` (M,).

- :class:`YOLOv1Loss`: the sum-squared loss of Redmon et al. 2016 (Eq. 3) with
  ``lambda_coord = 5`` and ``lambda_noobj = 0.5``, summed over the grid and averaged over the
  batch.
- :class:`AnchorFreeLoss`: for :class:`~griha.models.nets.yolo.YoloAF`. Points inside an object's
  centre region (``radius`` strides from its centre) on the pyramid level whose size range fits
  the object are positives (FCOS assignment; the smallest object wins a shared point; an object
  with no such point takes the nearest finest-level point). Classification: quality focal loss
  (Li et al. 2020, GFL) with the IoU of the predicted box as the positive's target;
  regression: GIoU loss on positives.
"""

from __future__ import annotations

import torch
import torch.nn.functional as F
from torch import Tensor, nn
from torchvision.ops import box_iou, generalized_box_iou_loss

__all__ = ["YOLOv1Loss", "AnchorFreeLoss"]


def _pairwise_iou_aligned(a: Tensor, b: Tensor) -> Tensor:
    """IoU of matching rows of (K, 4) xyxy boxes ``a`` and ``b`` -> (K,)."""
    lt = torch.maximum(a[:, :2], b[:, :2])
    rb = torch.minimum(a[:, 2:], b[:, 2:])
    inter = (rb - lt).clamp(min=0).prod(1)
    area_a = (a[:, 2:] - a[:, :2]).clamp(min=0).prod(1)
    area_b = (b[:, 2:] - b[:, :2]).clamp(min=0).prod(1)
    return inter / (area_a + area_b - inter).clamp(min=1e-9)


class YOLOv1Loss(nn.Module):
    """YOLOv1 loss (Redmon et al. 2016, Eq. 3).

    Args:
        grid: S. boxes_per_cell: B. num_classes: C.
        img_size: input side in pixels (targets are in input pixels).
        lambda_coord: weight of the box terms (5). lambda_noobj: of no-object confidences (0.5).

    The cell holding an object's centre is responsible for it (the largest object when two
    share a cell); of its B predictors the one with the highest IoU with the object is
    responsible, with confidence target that IoU.
    """

    def __init__(self, grid=7, boxes_per_cell=2, num_classes=4, img_size=448,
                 lambda_coord=5.0, lambda_noobj=0.5):  # fmt: skip
        super().__init__()
        self.s, self.b, self.c, self.img_size = grid, boxes_per_cell, num_classes, img_size
        self.lambda_coord, self.lambda_noobj = lambda_coord, lambda_noobj

    def forward(self, out: Tensor, boxes: list[Tensor], labels: list[Tensor]) -> dict[str, Tensor]:
        """Loss terms of a batch.

        Args:
            out: (N, S, S, 5B + C) network output.
            boxes: per image (M, 4) xyxy input pixels.
            labels: per image (M,) class ids.

        Returns:
            dict with ``loss`` (scalar, mean over images) and its terms ``coord``, ``obj``,
            ``noobj``, ``cls``.
        """
        n, s, nb, size = out.shape[0], self.s, self.b, float(self.img_size)
        pred = out[..., : 5 * nb].reshape(n, s, s, nb, 5)
        pred_cls = out[..., 5 * nb :]
        coord = obj = cls = out.new_zeros(())
        noobj_mask = torch.ones(n, s, s, nb, dtype=torch.bool, device=out.device)
        for i in range(n):
            bx, lb = boxes[i].to(out), labels[i].to(out.device)
            if bx.numel() == 0:
                continue
            # one object per cell: sort by area so that the largest one written last wins
            order = ((bx[:, 2] - bx[:, 0]) * (bx[:, 3] - bx[:, 1])).argsort()
            bx, lb = bx[order], lb[order]
            cxy = (bx[:, :2] + bx[:, 2:]) / 2
            wh = (bx[:, 2:] - bx[:, :2]).clamp(min=0)
            cell = (cxy / size * s).floor().clamp(0, s - 1).long()
            owner = {}
            for k in range(len(bx)):
                owner[(int(cell[k, 1]), int(cell[k, 0]))] = k
            for (r, c), k in owner.items():
                p = pred[i, r, c]  # (B, 5)
                pcx = (c + p[:, 0]) / s * size
                pcy = (r + p[:, 1]) / s * size
                pw = p[:, 2].clamp(min=0) ** 2 * size
                ph = p[:, 3].clamp(min=0) ** 2 * size
                pbox = torch.stack([pcx - pw / 2, pcy - ph / 2, pcx + pw / 2, pcy + ph / 2], 1)
                ious = box_iou(pbox.detach(), bx[k : k + 1]).squeeze(1)
                j = int(ious.argmax())
                cell_xy = torch.tensor([c, r], dtype=out.dtype, device=out.device)
                tx, ty = cxy[k] / size * s - cell_xy
                tw, th = (wh[k] / size).sqrt()
                coord = coord + (p[j, 0] - tx) ** 2 + (p[j, 1] - ty) ** 2 \
                    + (p[j, 2] - tw) ** 2 + (p[j, 3] - th) ** 2
                obj = obj + (p[j, 4] - ious[j]) ** 2
                onehot = F.one_hot(lb[k].long(), self.c).to(out)
                cls = cls + ((pred_cls[i, r, c] - onehot) ** 2).sum()
                noobj_mask[i, r, c, j] = False
        noobj = (pred[..., 4][noobj_mask] ** 2).sum()
        terms = {
            "coord": self.lambda_coord * coord / n, "obj": obj / n,
            "noobj": self.lambda_noobj * noobj / n, "cls": cls / n,
        }  # fmt: skip
        terms["loss"] = sum(terms.values())
        return terms


class AnchorFreeLoss(nn.Module):
    """Quality focal + GIoU loss with FCOS-style centre sampling (see module docstring).

    Args:
        num_classes: C.
        strides: pyramid strides of the net, finest first.
        size_ranges: per level, the range of an object's largest point-to-side distance
            (pixels) that the level is responsible for.
        radius: centre-sampling radius in strides.
        box_weight: weight of the GIoU term.
        beta: focusing exponent of the quality focal loss.
        min_positives: an object with fewer positives than this (one smaller than the finest
            grid gets one or none) also takes those of its ``min_positives`` nearest points of
            the finest level that no object owns, until it has this many, even outside its
            box (their boxes can only contain them, so the quality target of such a point
            stays below 1). 1: only an object with none takes its nearest point.
    """

    def __init__(
        self,
        num_classes: int = 4,
        strides: tuple[int, ...] = (8, 16, 32),
        size_ranges: tuple[tuple[float, float], ...] = ((0, 64), (64, 128), (128, 1e8)),
        radius: float = 2.5,
        box_weight: float = 2.0,
        beta: float = 2.0,
        min_positives: int = 1,
    ):
        super().__init__()
        if len(size_ranges) != len(strides):
            raise ValueError("size_ranges needs one (lo, hi) per stride")
        self.num_classes, self.strides = num_classes, tuple(strides)
        self.size_ranges = tuple(tuple(float(v) for v in r) for r in size_ranges)
        self.radius, self.box_weight, self.beta = radius, box_weight, beta
        if int(min_positives) < 1:
            raise ValueError(f"min_positives must be at least 1, got {min_positives}")
        self.min_positives = int(min_positives)

    @torch.no_grad()
    def assign(self, points: Tensor, strides: Tensor, boxes: Tensor) -> Tensor:
        """Index of the object each point is a positive of, or -1.

        Args:
            points: (N, 2) pixel centres.
            strides: (N,) stride of each point's level.
            boxes: (M, 4) xyxy pixels.

        Returns:
            (N,) int64.
        """
        n = points.shape[0]
        if boxes.numel() == 0:
            return torch.full((n,), -1, dtype=torch.long, device=points.device)
        x, y = points[:, 0:1], points[:, 1:2]
        ltrb = torch.stack([x - boxes[:, 0], y - boxes[:, 1], boxes[:, 2] - x, boxes[:, 3] - y], -1)
        inside = ltrb.min(-1).values > 0
        centre = (boxes[:, :2] + boxes[:, 2:]) / 2
        r = self.radius * strides[:, None]
        near = ((x - centre[:, 0]).abs() < r) & ((y - centre[:, 1]).abs() < r)
        lo = torch.zeros_like(strides)
        hi = torch.zeros_like(strides)
        for s, (a, b) in zip(self.strides, self.size_ranges, strict=True):
            lo[strides == s], hi[strides == s] = a, b
        reach = ltrb.max(-1).values
        fits = (reach >= lo[:, None]) & (reach <= hi[:, None])
        pos = inside & near & fits
        area = ((boxes[:, 2] - boxes[:, 0]) * (boxes[:, 3] - boxes[:, 1]))[None].expand(n, -1)
        area = torch.where(pos, area, torch.full_like(area, float("inf")))
        best_area, owner = area.min(1)
        owner[~torch.isfinite(best_area)] = -1
        # an object with too few positives (smaller than the grid) takes its nearest finest
        # points that no object owns, up to min_positives (1: only an object with none)
        count = torch.bincount(owner[owner >= 0], minlength=boxes.shape[0])
        finest = torch.nonzero(strides == self.strides[0]).squeeze(1)
        for k in torch.nonzero(count < self.min_positives).squeeze(1).tolist():
            d = ((points[finest] - centre[k]) ** 2).sum(1)
            for j in finest[d.argsort(stable=True)[: self.min_positives]].tolist():
                if count[k] >= self.min_positives:
                    break
                if owner[j] < 0:
                    owner[j] = k
                    count[k] += 1
        return owner

    def forward(self, out: dict[str, Tensor], boxes: list[Tensor], labels: list[Tensor]):
        """Loss terms of a batch.

        Args:
            out: :class:`~griha.models.nets.yolo.YoloAF` output.
            boxes: per image (M, 4) xyxy input pixels.
            labels: per image (M,) class ids.

        Returns:
            dict ``loss`` and its terms ``cls``, ``box``, plus ``num_pos`` (mean per image).
        """
        cls_logits, reg = out["cls"], out["reg"]
        points, strides = out["points"], out["strides"]
        n = cls_logits.shape[0]
        targets = torch.zeros_like(cls_logits)
        pred_pos, gt_pos = [], []
        for i in range(n):
            bx = boxes[i].to(reg)
            owner = self.assign(points, strides, bx)
            pos = torch.nonzero(owner >= 0).squeeze(1)
            if pos.numel() == 0:
                continue
            p = points[pos]
            d = reg[i, pos]
            pbox = torch.cat([p - d[:, :2], p + d[:, 2:]], 1)
            gbox = bx[owner[pos]]
            iou = _pairwise_iou_aligned(pbox.detach(), gbox).clamp(min=0)
            targets[i, pos, labels[i].to(reg.device)[owner[pos]].long()] = iou.to(targets)
            pred_pos.append(pbox)
            gt_pos.append(gbox)
        num_pos = max(sum(len(p) for p in pred_pos), 1)
        prob = cls_logits.sigmoid()
        qfl = F.binary_cross_entropy_with_logits(cls_logits, targets, reduction="none")
        qfl = (qfl * (prob - targets).abs().pow(self.beta)).sum() / num_pos
        if pred_pos:
            giou = generalized_box_iou_loss(torch.cat(pred_pos), torch.cat(gt_pos),
                                            reduction="mean")  # fmt: skip
        else:
            giou = reg.sum() * 0.0
        loss = qfl + self.box_weight * giou
        return {"loss": loss, "cls": qfl.detach(), "box": giou.detach(),
                "num_pos": torch.tensor(num_pos / n)}  # fmt: skip
