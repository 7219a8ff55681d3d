"""LightningModule of the layout network: training, LSUN validation metrics, overlays."""

from __future__ import annotations

from collections.abc import Callable
from pathlib import Path
from typing import Any

import lightning as L  # noqa: N812
import numpy as np
import torch
from torch import nn

from griha.data.layout_targets import layout_corners
from griha.metrics.layout import boundary_pixel_error, lsun_corner_error, lsun_pixel_error
from griha.models.layout_post import fit_layout
from griha.models.nets.layoutnet import pad_input_channels
from griha.training import load_net_weights

__all__ = ["LayoutModule", "LOG_KEYS", "export_layout_weights", "overlay"]

#: Log keys (``<stage>/<key>``).
LOG_KEYS = ("loss", "loss_boundary", "loss_corner", "loss_room_type", "pixel_error",
            "corner_error", "room_type_accuracy", "boundary_pixel_error",
            "loss_column")  # fmt: skip


def overlay(rgb: np.ndarray, boundary: np.ndarray, corner: np.ndarray) -> np.ndarray:
    """Photo with boundaries (red wall-wall, green wall-floor, blue wall-ceiling) and corners.

    Args:
        rgb: (H, W, 3) uint8.
        boundary: (3, H, W) in [0, 1].
        corner: (K, H, W) in [0, 1].

    Returns:
        (H, W, 3) uint8.
    """
    img = rgb.astype(np.float32) * 0.5
    b = boundary.transpose(1, 2, 0)
    img = img * (1 - b.max(2, keepdims=True)) + 255.0 * b
    c = corner.max(0)[..., None]
    img = img * (1 - c) + 255.0 * c
    return np.clip(img, 0, 255).astype(np.uint8)


class LayoutModule(L.LightningModule):
    """Trains :class:`griha.models.nets.layoutnet.LayoutNet`.

    Args:
        net: the network.
        loss: :class:`griha.models.losses.layout.LayoutLoss`.
        optimizer: partial optimizer (``params -> Optimizer``).
        scheduler: partial LR scheduler (``optimizer -> scheduler``) or None.
        use_room_type_head: fit the template of the head's room type (else judge it from the
            boundary maps) in validation and test.
        n_overlays: overlays logged to TensorBoard per validation epoch.
        init_weights: optional Lightning checkpoint or exported weights file
            (``data/weights/layout.pt``) to start from (continued training, fine-tuning);
            a network with fewer input channels (RGB for a depth-input one) starts the new
            channels at zero weight (:func:`~griha.models.nets.layoutnet.pad_input_channels`).
        scheduler_interval: ``"epoch"`` (the scheduler steps once per epoch) or ``"step"``
            (once per optimisation step: an annealing within one long epoch).
    """

    def __init__(
        self,
        net: nn.Module,
        loss: nn.Module,
        optimizer: Callable[..., torch.optim.Optimizer],
        scheduler: Callable[..., Any] | None = None,
        use_room_type_head: bool = True,
        n_overlays: int = 4,
        init_weights: str | None = None,
        scheduler_interval: str = "epoch",
    ) -> None:
        super().__init__()
        if scheduler_interval not in ("epoch", "step"):
            raise ValueError(f"scheduler_interval: expected 'epoch' or 'step', got "
                             f"{scheduler_interval!r}")
        self.save_hyperparameters(ignore=["net", "loss"])
        self.net = net
        self.loss = loss
        self.optimizer_factory = optimizer
        self.scheduler_factory = scheduler
        self.scheduler_interval = scheduler_interval
        self.use_room_type_head = use_room_type_head
        self.n_overlays = n_overlays
        if init_weights:
            load_net_weights(self.net, init_weights, adapt=pad_input_channels)

    def forward(self, x: torch.Tensor) -> dict[str, torch.Tensor]:
        """Network logits (see :class:`LayoutNet`)."""
        return self.net(x)

    def _losses(self, batch: dict[str, torch.Tensor], stage: str):
        out = self.net(batch["image"])
        terms = self.loss(out, batch)
        bs = batch["image"].shape[0]
        self.log(f"{stage}/loss", terms["loss"], prog_bar=True, batch_size=bs)
        for k in ("boundary", "corner", "room_type", "column"):
            if k in terms:
                self.log(f"{stage}/loss_{k}", terms[k], batch_size=bs)
        return out, terms

    def training_step(self, batch: dict[str, torch.Tensor], batch_idx: int) -> torch.Tensor:
        """One training step."""
        return self._losses(batch, "train")[1]["loss"]

    def _evaluate(self, batch: dict[str, torch.Tensor], batch_idx: int, stage: str) -> None:
        out, _ = self._losses(batch, stage)
        boundary = torch.sigmoid(out["boundary"]).float().cpu().numpy()
        corner = torch.sigmoid(out["corner"]).float().cpu().numpy()
        types = out["room_type"].argmax(1).cpu().numpy()
        labels = batch["labels"].cpu().numpy()
        true_b = batch["boundary"].cpu().numpy()
        true_t = batch["room_type"].cpu().numpy()
        pe, ce, be, acc = [], [], [], []
        for i in range(len(labels)):
            fitted = fit_layout(boundary[i], int(types[i]) if self.use_room_type_head else None)
            pred = fitted.label_map()
            pe.append(lsun_pixel_error(pred, labels[i]))
            ce.append(lsun_corner_error(layout_corners(pred).points,
                                        layout_corners(labels[i]).points, labels[i].shape))
            be.append(boundary_pixel_error(boundary[i], true_b[i]))
            if true_t[i] >= 0:
                acc.append(float(fitted.room_type == true_t[i]))
        bs = len(labels)
        self.log(f"{stage}/pixel_error", float(np.mean(pe)), batch_size=bs, prog_bar=True)
        self.log(f"{stage}/corner_error", float(np.mean(ce)), batch_size=bs)
        self.log(f"{stage}/boundary_pixel_error", float(np.mean(be)), batch_size=bs)
        if acc:
            self.log(f"{stage}/room_type_accuracy", float(np.mean(acc)), batch_size=len(acc))
        if stage == "val" and batch_idx == 0:
            self._log_overlays(batch, boundary, corner)

    def _log_overlays(self, batch, boundary: np.ndarray, corner: np.ndarray) -> None:
        logger = self.logger
        if logger is None or not hasattr(getattr(logger, "experiment", None), "add_image"):
            return
        rgb = batch["rgb"].cpu().numpy().transpose(0, 2, 3, 1)
        for i in range(min(self.n_overlays, len(rgb))):
            pred = overlay(rgb[i], boundary[i], corner[i])
            true = overlay(rgb[i], batch["boundary"][i].cpu().numpy(),
                           batch["corner"][i].cpu().numpy())  # fmt: skip
            both = np.concatenate([pred, true], 1)
            logger.experiment.add_image(f"val/overlay_{i}", both, self.global_step,
                                        dataformats="HWC")  # fmt: skip

    def validation_step(self, batch: dict[str, torch.Tensor], batch_idx: int) -> None:
        """Loss and LSUN metrics of a validation batch."""
        self._evaluate(batch, batch_idx, "val")

    def test_step(self, batch: dict[str, torch.Tensor], batch_idx: int) -> None:
        """Loss and LSUN metrics of a test batch."""
        self._evaluate(batch, batch_idx, "test")

    def configure_optimizers(self):
        """The optimizer (and scheduler) from the partials."""
        opt = self.optimizer_factory(params=self.parameters())
        if self.scheduler_factory is None:
            return opt
        return {"optimizer": opt, "lr_scheduler": {"scheduler": self.scheduler_factory(opt),
                                                   "interval": self.scheduler_interval}}


def export_run_weights(net: nn.Module, cfg: Any, path: str | Path, **meta: Any) -> Path:
    """:func:`export_layout_weights` with its settings taken from a ``train_layout`` config.

    ``model.net`` (the constructor arguments), ``data.input_size`` / ``lines`` /
    ``depth_input``,
    ``model.use_room_type_head``, ``task``, ``seed``, ``data.label_resize`` (how the
    training targets were resized: a config without it predates the choice, ``"opencv"``)
    and ``aspect`` (``"fit"`` where ``data.aspect_sizes`` trained photos at their own aspect
    ratio, else ``"stretch"``: how the predictor feeds photos of other aspect ratios);
    ``meta`` adds to the metadata.
    """
    from omegaconf import OmegaConf

    net_cfg = OmegaConf.to_container(cfg.model.net, resolve=True)
    net_cfg.pop("_target_", None)
    return export_layout_weights(
        net, net_cfg, {"input_size": list(cfg.data.input_size), "lines": bool(cfg.data.lines),
                       "depth_input": cfg.data.get("depth_input") is not None},
        path, task=cfg.get("task"), seed=int(cfg.seed),
        use_room_type_head=bool(cfg.model.get("use_room_type_head", True)),
        label_resize=str(cfg.data.get("label_resize", "opencv")),
        aspect="fit" if cfg.data.get("aspect_sizes") else "stretch", **meta,
    )  # fmt: skip


def export_layout_weights(
    net: nn.Module, net_config: dict, data_config: dict, path: str | Path, **meta: Any
) -> Path:
    """Save the network in half precision with what inference needs to rebuild it.

    Args:
        net: the trained :class:`LayoutNet`.
        net_config: its constructor keyword arguments (without ``_target_``).
        data_config: ``input_size`` (H, W), ``lines`` (bool) and optionally ``depth_input``
            (bool: the input's last channel is depth, :func:`griha.data.layout.depth_channel`)
            of training.
        path: output ``.pt`` file.
        **meta: anything else to keep (commit, metrics).
    """
    state = {k: v.detach().to(torch.float16).cpu() for k, v in net.state_dict().items()}
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    torch.save({"format": "griha-layoutnet", "version": 1, "net": dict(net_config),
                "input_size": list(data_config["input_size"]), "lines": bool(data_config["lines"]),
                "depth_input": bool(data_config.get("depth_input", False)),
                "state_dict": state, "meta": meta}, path)  # fmt: skip
    return path
