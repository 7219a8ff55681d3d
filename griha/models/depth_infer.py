"""Depth inference: RGB photos -> metric Z depth maps, from a compact fp16 weights file.

The weights file (``data/weights/depth.pt`` by default) is a ``torch.save`` dict::

    {"format": "griha-depth-weights", "version": 1,
     "net": {"encoder": "densenet121", "decoder_width": 0.125},
     "normalisation": {"kind": "inverse", "min_depth": 0.1, "max_depth": 10.0},
     "image_size": [W, H],            # the network input size used in training
     "state_dict": {...},             # DenseDepth parameters in float16
     "meta": {...}}                   # command, commit, metrics (free form)

:func:`export_weights` writes it from a trained :class:`~griha.models.depth_module.DepthModule`.
"""

from __future__ import annotations

from collections.abc import Sequence
from pathlib import Path
from typing import Any

import numpy as np
import torch
from numpy.typing import NDArray

from griha.data.resample import ASPECTS, fit_size
from griha.models import ModelUnavailableError, batches_by_size, default_weights

__all__ = ["WEIGHTS_FORMAT", "WEIGHTS_NAME", "DepthPredictor", "export_weights"]

WEIGHTS_FORMAT = "griha-depth-weights"
WEIGHTS_NAME = "depth.pt"


def export_weights(
    net: torch.nn.Module,
    path: str | Path,
    *,
    normalisation: Any,
    image_size: Sequence[int],
    meta: dict[str, Any] | None = None,
    focal_norm: float | None = None,
) -> Path:
    """Write a DenseDepth network as an fp16 weights file (format in the module docstring).

    Args:
        net: a :class:`~griha.models.nets.densedepth.DenseDepth`.
        path: output file.
        normalisation: the loss's :class:`~griha.models.losses.depth.DepthNormalisation`.
        image_size: (W, H) network input size.
        focal_norm: the focal length over image width the training depth was expressed for
            (``data.focal_norm``), stored for :class:`DepthPredictor`; None: none.
        meta: anything worth recording (command, commit, metrics).
    """
    width = net.bottleneck.out_channels / net.bottleneck.in_channels
    blob = {
        "format": WEIGHTS_FORMAT,
        "version": 1,
        "net": {"encoder": net.encoder_name, "decoder_width": float(width)},
        "normalisation": {
            "kind": normalisation.kind,
            "min_depth": float(normalisation.min_depth),
            "max_depth": float(normalisation.max_depth),
        },
        "image_size": [int(image_size[0]), int(image_size[1])],
        **({"focal_norm": float(focal_norm)} if focal_norm is not None else {}),
        "state_dict": {
            k: (v.detach().cpu().half() if v.is_floating_point() else v.detach().cpu())
            for k, v in net.state_dict().items()
        },
        "meta": meta or {},
    }
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    torch.save(blob, path)
    return path


class DepthPredictor:
    """Runs a trained DenseDepth network on photos.

    Args:
        net: the network (float32, eval mode is set here).
        normalisation: maps network output to metres.
        image_size: (W, H) the network input size; photos are resized to it and the depth is
            resized back to each photo's own size.
        batch_size: photos per forward pass.
        device: torch device.
        focal_norm: the focal length over image width the network's depth is expressed for
            (trained with ``data.focal_norm``); each photo's depth is scaled by its own
            ``(fx / W) / focal_norm`` when :meth:`predict` is given it. None: as predicted.
        flip_tta: also run the mirrored photo and average the two outputs (the mirrored one
            mirrored back) in the network's output space, before conversion to metres (as
            DenseDepth's own evaluation does).
        aspect: how a photo whose aspect ratio differs from ``image_size``'s is fed:
            ``"stretch"``, resized to ``image_size``; ``"fit"``, resized alike in both
            directions to the largest size inside ``image_size`` (an upright 3:4 photo at
            90 x 120 for a 160 x 120 input; the network is fully convolutional), so that its
            focal length is one number in input pixels. With ``focal_norm`` the depth is
            scaled by the photo's vertical focal length in input pixels over the training
            one, ``(fx / W) * (W / H) * h_in / (focal_norm * image_size[0])`` (square
            pixels): what sets a stretched photo's depth scale is the vertical one (the
            floor's rows), not the horizontal one (upright 3:4 photos stretched to 4:3 came
            out 1.7-1.85 times too far with the horizontal one,
            ``results/depth_aspect_horizontal_focal.md``). At the input's aspect ratio every
            rule gives ``(fx / W) / focal_norm``.
    """

    def __init__(
        self,
        net: torch.nn.Module,
        normalisation: Any,
        image_size: Sequence[int],
        batch_size: int = 8,
        device: str | torch.device = "cpu",
        focal_norm: float | None = None,
        flip_tta: bool = False,
        aspect: str = "stretch",
    ) -> None:
        if aspect not in ASPECTS:
            raise ValueError(f"aspect must be one of {ASPECTS}, got {aspect!r}")
        self.aspect = aspect
        self.flip_tta = bool(flip_tta)
        self.focal_norm = focal_norm
        self.net = net.to(device).eval()
        self.norm = normalisation
        self.image_size = (int(image_size[0]), int(image_size[1]))
        self.batch_size = int(batch_size)
        self.device = torch.device(device)

    @classmethod
    def from_weights(
        cls, path: str | Path | None = None, *, batch_size: int = 8, device: str = "cpu",
        **kwargs: Any,
    ) -> DepthPredictor:
        """Load a weights file (default: the bundled ``data/weights/depth.pt``).

        Raises:
            ModelUnavailableError: when the file does not exist or is not a depth weights file.
        """
        from griha.models.losses.depth import DepthNormalisation
        from griha.models.nets.densedepth import DenseDepth

        if path is None:
            path = default_weights(WEIGHTS_NAME)
        path = Path(path)
        if not path.is_file():
            raise ModelUnavailableError(f"depth weights {path} do not exist")
        try:
            blob = torch.load(path, map_location="cpu", weights_only=True)
        except Exception as exc:  # noqa: BLE001 - any unreadable file is the same user error
            raise ModelUnavailableError(
                f"{path}: cannot be read as a weights file ({exc})"
            ) from exc
        if not isinstance(blob, dict) or blob.get("format") != WEIGHTS_FORMAT:
            raise ModelUnavailableError(
                f"{path}: format: expected {WEIGHTS_FORMAT!r} (written by "
                f"griha.models.depth_infer.export_weights)"
            )
        net = DenseDepth(blob["net"]["encoder"], blob["net"]["decoder_width"])
        net.load_state_dict({k: v.float() for k, v in blob["state_dict"].items()})
        norm = DepthNormalisation(**blob["normalisation"])
        return cls(net, norm, blob["image_size"], batch_size=batch_size, device=device,
                   focal_norm=blob.get("focal_norm"), **kwargs)

    def input_size_for(self, shape: Sequence[int]) -> tuple[int, int]:
        """(W, H) network input of a photo of ``shape`` (H, W, ...).

        ``image_size``, or with ``aspect="fit"`` the photo's aspect ratio inside it (within
        2 % of its aspect ratio: ``image_size``).
        """
        if self.aspect == "stretch":
            return self.image_size
        h, w = fit_size(shape, self.image_size[::-1])
        return w, h

    @torch.no_grad()
    def predict(self, images: Sequence[NDArray[np.uint8]],
                focal: Sequence[float] | None = None) -> list[NDArray[np.float32]]:
        """Z depth of each photo.

        Args:
            images: (H, W, 3) uint8 RGB photos (sizes may differ).
            focal: each photo's focal length over its width (``fx / W``), for weights with a
                ``focal_norm``; None: the depth as predicted (for the normalised focal length).

        Returns:
            One (H, W) float32 depth map in metres per photo, at the photo's own size.
        """
        import cv2

        if focal is not None and len(focal) != len(images):
            raise ValueError(f"focal: expected {len(images)} values (one per photo), got "
                             f"{len(focal)}")
        images = [np.asarray(img) for img in images]
        for i, img in enumerate(images):
            if img.ndim != 3 or img.shape[2] != 3 or img.dtype != np.uint8:
                raise ValueError(
                    f"images[{i}]: expected an (H, W, 3) uint8 RGB array, got "
                    f"{img.dtype} {img.shape}"
                )
        out: list[NDArray[np.float32] | None] = [None] * len(images)
        sizes = [self.input_size_for(img.shape) for img in images]
        for (w, h), idx in batches_by_size(sizes, self.batch_size):
            chunk = np.stack([cv2.resize(images[i], (w, h), interpolation=cv2.INTER_AREA)
                              for i in idx])
            x = torch.from_numpy(chunk).to(self.device).permute(0, 3, 1, 2).float() / 255.0
            y = self.net(x)
            if self.flip_tta:
                y = 0.5 * (y + torch.flip(self.net(torch.flip(x, dims=[3])), dims=[3]))
            y = torch.nn.functional.interpolate(y, size=(h, w), mode="bilinear",
                                                align_corners=False)
            depth = self.norm.to_metres(y)[:, 0].float().cpu().numpy()
            for i, d in zip(idx, depth, strict=True):
                src = images[i]
                if self.focal_norm is not None and focal is not None:
                    # the photo's vertical focal length in input pixels over the training one
                    # (square pixels: fy / H = (fx / W) * W / H)
                    fy_in = focal[i] * src.shape[1] / src.shape[0] * h
                    d = d * np.float32(fy_in / (self.focal_norm * self.image_size[0]))
                out[i] = cv2.resize(d, (src.shape[1], src.shape[0]),
                                    interpolation=cv2.INTER_LINEAR).astype(np.float32)
        return out  # type: ignore[return-value]
