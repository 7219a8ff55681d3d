"""Loss of the layout network: weighted BCE on boundary and corner maps, CE on room type."""

from __future__ import annotations

import torch
import torch.nn.functional as F  # noqa: N812
from torch import nn

__all__ = ["LayoutLoss", "weighted_bce"]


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


class LayoutLoss(nn.Module):
    """``boundary_weight * BCE_b + corner_weight * BCE_c + type_weight * CE_type``.

    Args:
        boundary_pos_weight: up-weighting of boundary pixels.
        corner_pos_weight: up-weighting of corner pixels.
        boundary_weight: weight of the boundary term.
        corner_weight: weight of the corner term.
        type_weight: weight of the room-type cross-entropy (targets ``-1`` are ignored).
    """

    def __init__(
        self,
        boundary_pos_weight: float = 4.0,
        corner_pos_weight: float = 4.0,
        boundary_weight: float = 1.0,
        corner_weight: float = 1.0,
        type_weight: float = 0.1,
    ) -> None:
        super().__init__()
        self.boundary_pos_weight = boundary_pos_weight
        self.corner_pos_weight = corner_pos_weight
        self.boundary_weight = boundary_weight
        self.corner_weight = corner_weight
        self.type_weight = type_weight

    def forward(
        self, out: dict[str, torch.Tensor], batch: dict[str, torch.Tensor]
    ) -> dict[str, torch.Tensor]:
        """Loss terms and their weighted sum (``loss``).

        Args:
            out: network outputs ``boundary`` (B, 3, H, W), ``corner`` (B, K, H, W),
                ``room_type`` (B, 11) logits.
            batch: targets ``boundary``, ``corner`` (same shapes, [0, 1]) and ``room_type``
                (B,) int64 (``-1`` ignored); optionally ``boundary_weight`` (B, 3, H, W)
                per-pixel weights of the boundary term.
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
        return {"loss": loss, "boundary": lb, "corner": lc, "room_type": lt}
