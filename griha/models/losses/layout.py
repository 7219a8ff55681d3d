"""Loss of the layout network: weighted BCE on boundary and corner maps, CE on room type.

Optionally a per-column term on the wall-floor and wall-ceiling maps
(:func:`column_boundary_rows`, :func:`column_boundary_loss`): the pixel BCE does not care how
far a wrong peak is from the true line, while the plan is made from each column's peak row, so
the column term penalises the distance (in rows) of each column's soft-argmax from the true
boundary, after HorizonNet's per-column boundary regression.
"""

from __future__ import annotations

import torch
import torch.nn.functional as F  # noqa: N812
from torch import nn

from griha.data.layout_targets import CEILING, FIRST_WALL, FLOOR

__all__ = ["LayoutLoss", "column_boundary_loss", "column_boundary_rows", "weighted_bce"]


def weighted_bce(
    logits: torch.Tensor, target: torch.Tensor, pos_weight: float,
    weight: torch.Tensor | None = None,
) -> torch.Tensor:
    """Binary cross-entropy with positive pixels up-weighted.

    The weight of a pixel is ``1 + (pos_weight - 1) * target``, so soft (Gaussian-widened)
    targets are weighted in proportion to how much they are a boundary; times ``weight``.

    Args:
        logits: (B, C, H, W) logits.
        target: (B, C, H, W) targets in [0, 1].
        pos_weight: weight of a pixel with target 1.
        weight: (B, C, H, W) further per-pixel weights, or None.

    Returns:
        Scalar mean loss.
    """
    w = 1.0 + (pos_weight - 1.0) * target
    if weight is not None:
        w = w * weight
    return F.binary_cross_entropy_with_logits(logits, target, weight=w)


def column_boundary_rows(labels: torch.Tensor) -> tuple[torch.Tensor, torch.Tensor]:
    """Row of the wall-floor and wall-ceiling boundary in every column of label maps.

    The wall-floor boundary of a column is its topmost wall-above-floor pixel pair, the
    wall-ceiling one its bottommost ceiling-above-wall pair; its row is halfway between the
    pair's pixel centres (where :func:`griha.data.layout_targets.boundary_lines` centres the
    two-pixel line), in pixel-centre coordinates (row 0 is the first pixel's centre).

    Args:
        labels: (B, H, W) integer contract label maps (1 floor, 2 ceiling, 3.. walls).

    Returns:
        rows (B, 2, W) float (channel 0 wall-floor, 1 wall-ceiling; 0 where absent) and
        valid (B, 2, W) bool.
    """
    if labels.dim() != 3:
        raise ValueError(f"labels: expected (B, H, W), got shape {tuple(labels.shape)}")
    wall = labels >= FIRST_WALL
    floor_pair = wall[:, :-1] & (labels[:, 1:] == FLOOR)  # (B, H-1, W): pixel i wall, i+1 floor
    ceil_pair = (labels[:, :-1] == CEILING) & wall[:, 1:]
    n = floor_pair.shape[1]
    idx = torch.arange(n, device=labels.device).view(1, n, 1)
    # topmost floor pair, bottommost ceiling pair (index n / -1 where there is none)
    first_floor = torch.where(floor_pair, idx, n).amin(1)
    last_ceil = torch.where(ceil_pair, idx, -1).amax(1)
    rows = torch.stack([first_floor, last_ceil], 1).to(torch.float32) + 0.5
    valid = torch.stack([first_floor < n, last_ceil >= 0], 1)
    return torch.where(valid, rows, torch.zeros_like(rows)), valid


def column_boundary_loss(
    logits: torch.Tensor, rows: torch.Tensor, valid: torch.Tensor
) -> torch.Tensor:
    """Mean absolute distance, in image heights, of each column's soft-argmax row from its target.

    Args:
        logits: (B, 2, H, W) logits of the wall-floor and wall-ceiling maps.
        rows: (B, 2, W) target rows in pixel-centre coordinates (:func:`column_boundary_rows`).
        valid: (B, 2, W) bool, columns that have the boundary.

    Returns:
        Scalar; 0 when no column is valid.
    """
    h = logits.shape[2]
    lg = logits if logits.dtype == torch.float64 else logits.float()  # half -> float32
    p = torch.softmax(lg, dim=2)
    r = torch.arange(h, device=logits.device, dtype=lg.dtype).view(1, 1, h, 1)
    expected = (p * r).sum(2)  # (B, 2, W)
    err = (expected - rows.to(lg.dtype)).abs() / h
    m = valid.to(err.dtype)
    return (err * m).sum() / m.sum().clamp(min=1.0)


class LayoutLoss(nn.Module):
    """``boundary_weight * BCE_b + corner_weight * BCE_c + type_weight * CE_type``.

    Args:
        boundary_pos_weight: up-weighting of boundary pixels.
        corner_pos_weight: up-weighting of corner pixels.
        boundary_weight: weight of the boundary term.
        corner_weight: weight of the corner term.
        type_weight: weight of the room-type cross-entropy (targets ``-1`` are ignored).
        column_weight: weight of :func:`column_boundary_loss` on the wall-floor and
            wall-ceiling maps (0: off, as in LayoutNet); needs ``labels`` in the batch.
    """

    def __init__(
        self,
        boundary_pos_weight: float = 4.0,
        corner_pos_weight: float = 4.0,
        boundary_weight: float = 1.0,
        corner_weight: float = 1.0,
        type_weight: float = 0.1,
        column_weight: float = 0.0,
    ) -> None:
        super().__init__()
        self.boundary_pos_weight = boundary_pos_weight
        self.corner_pos_weight = corner_pos_weight
        self.boundary_weight = boundary_weight
        self.corner_weight = corner_weight
        self.type_weight = type_weight
        self.column_weight = column_weight

    def forward(
        self, out: dict[str, torch.Tensor], batch: dict[str, torch.Tensor]
    ) -> dict[str, torch.Tensor]:
        """Loss terms and their weighted sum (``loss``).

        Args:
            out: network outputs ``boundary`` (B, 3, H, W), ``corner`` (B, K, H, W),
                ``room_type`` (B, 11) logits.
            batch: targets ``boundary``, ``corner`` (same shapes, [0, 1]) and ``room_type``
                (B,) int64 (``-1`` ignored); optionally ``boundary_weight`` (B, 3, H, W)
                per-pixel weights of the boundary term; ``labels`` (B, H, W) label maps
                when ``column_weight > 0``.
        """
        lb = weighted_bce(out["boundary"], batch["boundary"], self.boundary_pos_weight,
                          batch.get("boundary_weight"))
        lc = weighted_bce(out["corner"], batch["corner"], self.corner_pos_weight)
        rt = batch["room_type"]
        if (rt >= 0).any():
            lt = F.cross_entropy(out["room_type"], rt, ignore_index=-1)
        else:
            lt = out["room_type"].sum() * 0.0
        loss = self.boundary_weight * lb + self.corner_weight * lc + self.type_weight * lt
        terms = {"loss": loss, "boundary": lb, "corner": lc, "room_type": lt}
        if self.column_weight > 0:
            if "labels" not in batch:
                raise KeyError("LayoutLoss: column_weight > 0 needs the batch's 'labels' maps")
            rows, valid = column_boundary_rows(batch["labels"])
            lcol = column_boundary_loss(out["boundary"][:, 1:3], rows, valid)
            terms["column"] = lcol
            terms["loss"] = loss + self.column_weight * lcol
        return terms
