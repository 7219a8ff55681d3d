"""LightningModule of the depth network: DenseDepth loss, metrics and TensorBoard image grids."""

from __future__ import annotations

from collections.abc import Callable
from typing import Any

import numpy as np
import torch
import torch.nn.functional as F  # noqa: N812
from lightning.pytorch import LightningModule
from torch import nn

from griha.data.resample import nearest_indices
from griha.models.losses.depth import DenseDepthLoss
from griha.training import load_net_weights

__all__ = ["DepthModule", "LOG_KEYS", "downsample_depth", "load_net_weights"]

#: Logged metric keys (``<stage>/<name>``; stage in train, val, test).
LOG_KEYS = ("loss", "ssim_loss", "grad_loss", "l1_loss", "delta1", "abs_rel", "rmse", "ssim",
            "psnr")


def downsample_depth(
    depth: torch.Tensor, mask: torch.Tensor, size: tuple[int, int]
) -> tuple[torch.Tensor, torch.Tensor]:
    """Bring (B, 1, H, W) metric depth and its mask to ``size`` = (h, w).

    For an integer factor each output pixel is the mean of the valid input pixels of its
    block (valid if any is); otherwise centre-aligned nearest neighbour
    (:func:`griha.data.resample.nearest_indices`; torch's ``mode="nearest"`` would take the
    first pixel of each block and shift the targets towards the bottom right).
    """
    h, w = size
    H, W = depth.shape[-2:]  # noqa: N806
    if (H, W) == (h, w):
        return depth, mask
    if H % h == 0 and W % w == 0 and H // h == W // w:
        k = H // h
        m = mask.to(depth.dtype)
        num = F.avg_pool2d(depth * m, k)
        den = F.avg_pool2d(m, k)
        return num / den.clamp_min(1e-6), den > 0
    rows = torch.from_numpy(nearest_indices(H, h)).to(depth.device)
    cols = torch.from_numpy(nearest_indices(W, w)).to(depth.device)
    return (depth.index_select(-2, rows).index_select(-1, cols),
            mask.index_select(-2, rows).index_select(-1, cols).bool())


def colourise(depth: np.ndarray, max_depth: float = 10.0, cmap: str = "magma_r") -> np.ndarray:
    """(H, W) metres -> (H, W, 3) uint8 RGB with a fixed scale [0, max_depth]; 0 -> black."""
    import matplotlib

    x = np.clip(np.nan_to_num(depth) / max_depth, 0.0, 1.0)
    rgb = (matplotlib.colormaps[cmap](x)[..., :3] * 255).astype(np.uint8)
    rgb[~(depth > 0)] = 0
    return rgb


class DepthModule(LightningModule):
    """Trains a depth network with the DenseDepth loss.

    Args:
        net: the network, (B, 3, H, W) RGB in [0, 1] -> (B, 1, h, w) normalised depth.
        loss: a :class:`DenseDepthLoss` (its normalisation maps metres to network units).
        optimizer: a partial ``torch.optim`` constructor taking the parameters.
        scheduler: optional partial LR scheduler constructor taking the optimizer.
        init_weights: optional checkpoint / exported weights to start from (fine-tuning).
        log_images: how many validation samples to show in the TensorBoard grid.
    """

    def __init__(
        self,
        net: nn.Module,
        loss: DenseDepthLoss | None = None,
        optimizer: Callable[..., torch.optim.Optimizer] | None = None,
        scheduler: Callable[..., Any] | None = None,
        init_weights: str | None = None,
        log_images: int = 4,
    ) -> None:
        super().__init__()
        # net, loss and the optimizer partials are config objects, recorded by the run record
        self.save_hyperparameters(ignore=["net", "loss", "optimizer", "scheduler"], logger=False)
        self.net = net
        self.loss = loss or DenseDepthLoss()
        self.optimizer_factory = optimizer
        self.scheduler_factory = scheduler
        self.log_images = log_images
        if init_weights:
            load_net_weights(self.net, init_weights)

    def forward(self, image: torch.Tensor) -> torch.Tensor:
        """(B, 3, H, W) RGB in [0, 1] -> (B, 1, H, W) depth in metres (upsampled output)."""
        out = self.net(image)
        out = F.interpolate(out, size=image.shape[-2:], mode="bilinear", align_corners=False)
        return self.loss.norm.to_metres(out)

    def _loss(self, batch: dict[str, torch.Tensor]) -> tuple[dict[str, torch.Tensor], torch.Tensor]:
        out = self.net(batch["image"])
        depth, mask = downsample_depth(batch["depth"], batch["mask"], tuple(out.shape[-2:]))
        return self.loss(out, depth, mask), out

    def _log_terms(self, stage: str, terms: dict[str, torch.Tensor], batch_size: int) -> None:
        on_step = stage == "train"
        self.log(f"{stage}/loss", terms["loss"], prog_bar=True, on_step=on_step, on_epoch=True,
                 batch_size=batch_size)
        for name in ("ssim", "grad", "l1"):
            self.log(f"{stage}/{name}_loss", terms[name], on_step=on_step, on_epoch=True,
                     batch_size=batch_size)

    def training_step(self, batch: dict[str, torch.Tensor], batch_idx: int) -> torch.Tensor:
        """One optimisation step; returns the loss."""
        terms, _ = self._loss(batch)
        self._log_terms("train", terms, batch["image"].shape[0])
        return terms["loss"]

    def _eval_step(self, stage: str, batch: dict[str, torch.Tensor], batch_idx: int) -> None:
        from griha.metrics.depth import depth_metrics

        terms, out = self._loss(batch)
        n = batch["image"].shape[0]
        self._log_terms(stage, terms, n)
        pred = F.interpolate(out, size=batch["image"].shape[-2:], mode="bilinear",
                             align_corners=False)
        pred_m = self.loss.norm.to_metres(pred).float().cpu().numpy()[:, 0]
        gt = batch["depth"].float().cpu().numpy()[:, 0]
        rows = []
        for p, g in zip(pred_m, gt, strict=True):
            try:
                rows.append(depth_metrics(p, g))
            except ValueError:  # an image without valid depth: nothing to score
                continue
        for key in ("delta1", "abs_rel", "rmse", "ssim", "psnr"):
            vals = [r[key] for r in rows if np.isfinite(r[key])]
            if vals:
                self.log(f"{stage}/{key}", float(np.mean(vals)), on_epoch=True,
                         batch_size=len(vals), prog_bar=key == "delta1")
        if stage == "val" and batch_idx == 0 and self.log_images > 0:
            self._log_grid(batch, pred_m)

    def _log_grid(self, batch: dict[str, torch.Tensor], pred_m: np.ndarray) -> None:
        """RGB | ground truth | prediction rows (fixed 0-10 m colour scale) to TensorBoard."""
        experiment = getattr(self.logger, "experiment", None)
        if experiment is None or not hasattr(experiment, "add_image"):
            return
        k = min(self.log_images, pred_m.shape[0])
        rows = []
        for i in range(k):
            rgb = (batch["image"][i].permute(1, 2, 0).cpu().numpy() * 255).astype(np.uint8)
            gt = colourise(batch["depth"][i, 0].cpu().numpy())
            pr = colourise(pred_m[i])
            rows.append(np.concatenate([rgb, gt, pr], axis=1))
        grid = np.concatenate(rows, axis=0)
        experiment.add_image("val/rgb_gt_pred", grid, self.global_step, dataformats="HWC")

    def validation_step(self, batch: dict[str, torch.Tensor], batch_idx: int) -> None:
        """Loss and metrics on a validation batch (+ the image grid for the first)."""
        self._eval_step("val", batch, batch_idx)

    def test_step(self, batch: dict[str, torch.Tensor], batch_idx: int) -> None:
        """Loss and metrics on a test batch."""
        self._eval_step("test", batch, batch_idx)

    def configure_optimizers(self) -> Any:
        """The configured optimizer (Adam 1e-4 when none) and optional scheduler."""
        factory = self.optimizer_factory or (lambda p: torch.optim.Adam(p, lr=1e-4))
        optimizer = factory(self.parameters())
        if self.scheduler_factory is None:
            return optimizer
        scheduler = self.scheduler_factory(optimizer)
        return {"optimizer": optimizer, "lr_scheduler": {"scheduler": scheduler,
                                                         "interval": "step"}}
