"""Lightning module and datamodule of the door detector (DoorDetect + optional synthetic doors).

The module receives its net, loss and a partial optimizer (Hydra ``_partial_``); it keeps an
exponential moving average (EMA) of the weights, which is what validation, testing and the
exported weights use. Validation decodes at a low score threshold, maps boxes back to the
original image pixels and scores them with pycocotools (``griha.metrics.detection``).
"""

from __future__ import annotations

import copy
import csv
import math
import time
from collections.abc import Callable, Sequence
from pathlib import Path
from typing import Any

import lightning as L
import numpy as np
import torch
from torch import nn
from torch.utils.data import DataLoader

from griha.data.doors import (
    CLASS_NAMES,
    AugmentConfig,
    DoorDataset,
    build_cache,
    collate,
    default_doordetect_root,
    load_capture_doors,
    load_folder,
    to_coco,
)
from griha.metrics.detection import coco_evaluate, detections_to_coco
from griha.training import load_net_weights

__all__ = ["DoorDataModule", "DoorDetectionModule", "LOG_KEYS", "draw_detections"]

#: Logged metric names.
LOG_KEYS = {
    "train_loss": "train/loss",
    "val_ap": "val/AP",
    "val_ap50": "val/AP50",
    "val_ap75": "val/AP75",
    "val_ap50_door": "val/AP50_door",
    "test_ap": "test/AP",
    "test_ap50": "test/AP50",
    "test_ap75": "test/AP75",
    "test_ap50_door": "test/AP50_door",
}


class DoorDataModule(L.LightningDataModule):
    """Train/val loaders of a detection folder (DoorDetect layout), split by ``split_of``.

    Args:
        root: detection folder (``images/``, ``labels/``); None = ``<repo>/../shared/datasets/
            doordetect``.
        img_size: network input side.
        val_fraction: the split rule's fraction of images in val.
        cache_dir: when set with ``cache_size``, images are read from a resized copy there.
        cache_size: longer side of the cached images.
        batch_size, num_workers: loader settings.
        augment: :class:`~griha.data.doors.AugmentConfig` fields for training.
        capture_roots: folders of contract captures whose ``frames[].doors`` are all added to
            the training set (class "door"), e.g. the synthetic world's train split (already
            split by floor, so no frame of it is held out here).
        limit_train, limit_val: keep only the first images of each split (quick runs).
        seed: augmentation seed.
    """

    def __init__(
        self,
        root: str | None = None,
        img_size: int = 320,
        val_fraction: float = 0.15,
        cache_dir: str | None = None,
        cache_size: int | None = None,
        batch_size: int = 16,
        num_workers: int = 0,
        augment: dict | None = None,
        capture_roots: Sequence[str] = (),
        limit_train: int | None = None,
        limit_val: int | None = None,
        seed: int = 0,
    ):
        super().__init__()
        self.root = Path(root) if root else default_doordetect_root()
        self.img_size, self.val_fraction = img_size, val_fraction
        self.cache_dir, self.cache_size = cache_dir, cache_size
        self.batch_size, self.num_workers = batch_size, num_workers
        self.augment = AugmentConfig(**(augment or {}))
        self.capture_roots = list(capture_roots or [])
        self.limit_train, self.limit_val, self.seed = limit_train, limit_val, seed
        self.train_set: DoorDataset | None = None
        self.val_set: DoorDataset | None = None
        self.val_coco: dict | None = None

    def setup(self, stage: str | None = None) -> None:
        """Read the split (and build the image cache once)."""
        if self.val_set is not None:
            return
        root = self.root
        if self.cache_dir and self.cache_size:
            root = build_cache(root, self.cache_dir, self.cache_size)
        train = load_folder(root, "train", self.val_fraction, read_sizes=False,
                            limit=self.limit_train)  # fmt: skip
        for cap_root in self.capture_roots:
            train += load_capture_doors(cap_root, "all")
        val = load_folder(root, "val", self.val_fraction, read_sizes=True, limit=self.limit_val)
        self.train_set = DoorDataset(train, self.img_size, self.augment, seed=self.seed)
        self.val_set = DoorDataset(val, self.img_size, None)
        self.val_coco = to_coco(val)

    def set_epoch(self, epoch: int) -> None:
        """Fresh augmentations each epoch (deterministic in seed, epoch and index)."""
        if self.train_set is not None:
            self.train_set.set_epoch(epoch)

    def train_dataloader(self) -> DataLoader:
        """Shuffled, augmented training batches."""
        g = torch.Generator().manual_seed(self.seed)
        drop_last = len(self.train_set) > self.batch_size
        return DataLoader(self.train_set, self.batch_size, shuffle=True, drop_last=drop_last,
                          num_workers=self.num_workers, collate_fn=collate, generator=g)

    def val_dataloader(self) -> DataLoader:
        """Letterboxed val batches in file order."""
        return DataLoader(self.val_set, self.batch_size, shuffle=False,
                          num_workers=self.num_workers, collate_fn=collate)  # fmt: skip

    def test_dataloader(self) -> DataLoader:
        """The val split (DoorDetect has no official test split here)."""
        return self.val_dataloader()


def draw_detections(
    image: np.ndarray, boxes: np.ndarray, labels: np.ndarray, scores: np.ndarray | None = None,
    class_names: Sequence[str] = CLASS_NAMES,
) -> np.ndarray:  # fmt: skip
    """Draw boxes on a copy of an (H, W, 3) uint8 RGB image (one colour per class)."""
    import cv2

    colours = [(255, 64, 64), (64, 200, 64), (64, 128, 255), (255, 200, 0)]
    out = np.ascontiguousarray(image.copy())
    for k, (box, lab) in enumerate(zip(np.asarray(boxes), np.asarray(labels), strict=True)):
        x0, y0, x1, y1 = (int(round(v)) for v in box)
        c = colours[int(lab) % len(colours)]
        cv2.rectangle(out, (x0, y0), (x1, y1), c, 2)
        text = class_names[int(lab)] if int(lab) < len(class_names) else str(int(lab))
        if scores is not None:
            text += f" {float(scores[k]):.2f}"
        cv2.putText(out, text, (x0 + 2, max(y0 - 3, 10)), cv2.FONT_HERSHEY_SIMPLEX, 0.4, c, 1)
    return out


class DoorDetectionModule(L.LightningModule):
    """Train a door detector; validate/test with COCO AP on the val split.

    Args:
        net: :class:`~griha.models.nets.yolo.YoloAF` or :class:`~griha.models.nets.yolo.YOLOv1`.
        loss: the matching loss module (called ``loss(out, boxes, labels) -> dict``).
        optimizer: partial optimizer (takes the parameters).
        warmup_steps: linear learning-rate warmup; then cosine decay to ``min_lr_ratio``.
        ema_decay: EMA decay (0 disables the EMA); ramped up as ``d (1 - exp(-step / 200))``.
        eval_score_threshold: score threshold of the decoder during evaluation.
        nms_iou: class-wise NMS IoU.
        class_names: names of the classes.
        log_images: how many validation images to draw into TensorBoard each epoch.
        curve_csv: when set, a CSV of per-epoch validation metrics is appended there.
        time_budget_s: when set, the cosine schedule runs over ``max(step / total_steps,
            elapsed / time_budget_s)``, so a run cut by the trainer's ``max_time`` still ends
            annealed (on a shared machine the step rate is unknown in advance). This makes the
            schedule depend on wall time, so such runs are not bit-reproducible.
        init_weights: a checkpoint or exported weights file (``data/weights/door.pt``) to
            start from (continued training, fine-tuning).
        init_missing_ok: key prefixes the ``init_weights`` file may lack (modules grafted onto
            it keep their initialisation; ``["fine."]`` for YoloAF's stride-4 level).
    """

    def __init__(
        self,
        net: nn.Module,
        loss: nn.Module,
        optimizer: Callable[..., torch.optim.Optimizer],
        warmup_steps: int = 100,
        min_lr_ratio: float = 0.05,
        ema_decay: float = 0.999,
        eval_score_threshold: float = 0.001,
        nms_iou: float = 0.6,
        class_names: Sequence[str] = CLASS_NAMES,
        log_images: int = 4,
        curve_csv: str | None = None,
        time_budget_s: float | None = None,
        init_weights: str | None = None,
        init_missing_ok: Sequence[str] = (),
    ):
        super().__init__()
        self.save_hyperparameters(ignore=["net", "loss", "optimizer"])
        self.net, self.loss, self.optimizer_factory = net, loss, optimizer
        net_strides = tuple(getattr(net, "strides", ()))
        loss_strides = tuple(getattr(loss, "strides", net_strides))
        if net_strides and net_strides != loss_strides:
            raise ValueError(f"model.loss.strides {list(loss_strides)} do not match the net's "
                             f"levels {list(net_strides)} (model.net.fine_level adds stride 4; "
                             "give the loss one size range per stride)")  # fmt: skip
        if init_weights:  # continued training / fine-tuning (before the EMA copy is made)
            load_net_weights(self.net, init_weights, missing_ok=tuple(init_missing_ok))
        self.ema_net = copy.deepcopy(net).eval() if ema_decay > 0 else None
        if self.ema_net is not None:
            for p in self.ema_net.parameters():
                p.requires_grad_(False)
        self.class_names = list(class_names)
        self._dets: list[dict] = []
        self._ema_updates = 0

    @property
    def eval_net(self) -> nn.Module:
        """The network used for evaluation and export (the EMA when enabled)."""
        return self.ema_net if self.ema_net is not None else self.net

    def forward(self, images: torch.Tensor):
        """Raw head outputs of the evaluation net for (B, 3, S, S) images."""
        return self.eval_net(images)

    def configure_optimizers(self):
        """The partial optimizer (no decay on norms/biases), warmup + cosine per step."""
        decay, no_decay = [], []
        for p in self.net.parameters():
            (no_decay if p.ndim <= 1 else decay).append(p)
        groups = [{"params": decay}, {"params": no_decay, "weight_decay": 0.0}]
        opt = self.optimizer_factory(groups)
        total = max(int(self.trainer.estimated_stepping_batches), 1)
        warm = min(self.hparams.warmup_steps, max(total // 5, 1))
        floor = self.hparams.min_lr_ratio
        budget = self.hparams.time_budget_s
        start = time.monotonic()

        def factor(step: int) -> float:
            if step < warm:
                return (step + 1) / warm
            t = (step - warm) / max(total - warm, 1)
            if budget:
                t = max(t, (time.monotonic() - start) / budget)
            t = min(t, 1.0)
            return floor + (1 - floor) * 0.5 * (1 + math.cos(math.pi * t))

        sched = torch.optim.lr_scheduler.LambdaLR(opt, factor)
        return {"optimizer": opt, "lr_scheduler": {"scheduler": sched, "interval": "step"}}

    def on_train_epoch_start(self) -> None:
        """Advance the augmentation stream."""
        dm = getattr(self.trainer, "datamodule", None)
        if dm is not None and hasattr(dm, "set_epoch"):
            dm.set_epoch(self.current_epoch)

    def training_step(self, batch: dict[str, Any], batch_idx: int) -> torch.Tensor:
        """Loss of one batch; logs its terms."""
        out = self.net(batch["image"])
        terms = self.loss(out, batch["boxes"], batch["labels"])
        n = batch["image"].shape[0]
        self.log(LOG_KEYS["train_loss"], terms["loss"], prog_bar=True, batch_size=n)
        for k, v in terms.items():
            if k != "loss":
                self.log(f"train/{k}", v, batch_size=n)
        return terms["loss"]

    @torch.no_grad()
    def on_train_batch_end(self, outputs, batch, batch_idx) -> None:
        """Update the EMA weights."""
        if self.ema_net is None:
            return
        self._ema_updates += 1
        d = self.hparams.ema_decay * (1 - math.exp(-self._ema_updates / 200))
        for e, p in zip(self.ema_net.state_dict().values(), self.net.state_dict().values(),
                        strict=True):  # fmt: skip
            if e.dtype.is_floating_point:
                e.mul_(d).add_(p.detach(), alpha=1 - d)
            else:
                e.copy_(p)

    def _eval_step(self, batch: dict[str, Any], batch_idx: int, stage: str) -> None:
        net = self.eval_net
        net.eval()
        dets = net.decode(net(batch["image"]), self.hparams.eval_score_threshold,
                          self.hparams.nms_iou)  # fmt: skip
        for k, det in enumerate(dets):
            scale, px, py = (float(v) for v in batch["letterbox"][k])
            boxes = det["boxes"].cpu().numpy().astype(np.float64)
            boxes = (boxes - np.array([px, py, px, py])) / scale
            self._dets += detections_to_coco(int(batch["index"][k]), boxes,
                                             det["scores"].cpu().numpy(),
                                             det["labels"].cpu().numpy())  # fmt: skip
        if batch_idx == 0 and self.hparams.log_images and stage == "val":
            self._log_drawn(batch, dets)

    def _log_drawn(self, batch, dets) -> None:
        from lightning.pytorch.loggers import TensorBoardLogger

        loggers = [lg for lg in self.loggers if isinstance(lg, TensorBoardLogger)]
        if not loggers:
            return
        for k in range(min(self.hparams.log_images, len(dets))):
            img = (batch["image"][k].permute(1, 2, 0).cpu().numpy() * 255).astype(np.uint8)
            keep = dets[k]["scores"] >= 0.3
            drawn = draw_detections(img, dets[k]["boxes"][keep].cpu().numpy(),
                                    dets[k]["labels"][keep].cpu().numpy(),
                                    dets[k]["scores"][keep].cpu().numpy(), self.class_names)
            loggers[0].experiment.add_image(f"val/detections_{k}", drawn, self.global_step,
                                            dataformats="HWC")  # fmt: skip

    def validation_step(self, batch, batch_idx):
        """Collect detections of one val batch."""
        self._eval_step(batch, batch_idx, "val")

    def test_step(self, batch, batch_idx):
        """Collect detections of one test batch."""
        self._eval_step(batch, batch_idx, "test")

    def on_validation_epoch_start(self) -> None:
        """Reset the collected detections."""
        self._dets = []

    on_test_epoch_start = on_validation_epoch_start

    def _finish(self, stage: str) -> dict[str, float]:
        dm = self.trainer.datamodule
        metrics = coco_evaluate(dm.val_coco, self._dets, self.class_names)
        self._dets = []
        logged = {
            f"{stage}/AP": metrics["AP"], f"{stage}/AP50": metrics["AP50"],
            f"{stage}/AP75": metrics["AP75"],
        }  # fmt: skip
        for name in self.class_names:
            logged[f"{stage}/AP50_{name.replace(' ', '_')}"] = metrics[f"AP50/{name}"]
        self.log_dict({k: torch.tensor(v if not math.isnan(v) else 0.0) for k, v in logged.items()})
        return logged

    def on_validation_epoch_end(self) -> None:
        """COCO metrics of the epoch; append them to ``curve_csv``."""
        if self.trainer.sanity_checking:
            self._dets = []
            return
        logged = self._finish("val")
        path = self.hparams.curve_csv
        if path and self.trainer.is_global_zero:
            path = Path(path)
            path.parent.mkdir(parents=True, exist_ok=True)
            new = not path.is_file()
            with path.open("a", newline="") as f:
                w = csv.writer(f)
                if new:
                    w.writerow(["epoch", "step", *logged])
                w.writerow([self.current_epoch, self.global_step,
                            *(f"{v:.4f}" for v in logged.values())])  # fmt: skip

    def on_test_epoch_end(self) -> None:
        """COCO metrics of the test run."""
        self._finish("test")
