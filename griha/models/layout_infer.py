"""Inference wrapper of the layout network: RGB photos -> contract layout label maps.

>>> # predictor = LayoutPredictor.from_weights()       # data/weights/layout.pt
>>> # maps = predictor.predict([rgb_uint8_hxwx3, ...])  # list of (H, W) uint8
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

import numpy as np
import torch
from numpy.typing import NDArray

from griha.data.resample import ASPECTS, fit_size
from griha.models import ModelUnavailableError, batches_by_size, default_weights
from griha.models.layout_post import FittedLayout, fit_layout, select_layout, snap_to_edges

__all__ = ["LayoutPredictor", "LayoutPrediction"]


@dataclass
class LayoutPrediction:
    """Everything predicted for one photo (maps at the network's input size).

    Attributes:
        labels: (H, W) uint8 contract label map at the photo's size.
        boundary: (3, h, w) boundary probabilities.
        corner: (K, h, w) corner heat maps.
        room_type_probs: (11,) softmax of the room-type head.
        layout: the fitted LSUN template.
    """

    labels: NDArray[np.uint8]
    boundary: NDArray[np.float32]
    corner: NDArray[np.float32]
    room_type_probs: NDArray[np.float32]
    layout: FittedLayout


class LayoutPredictor:
    """Predicts layouts with a trained :class:`LayoutNet`.

    Args:
        net: the network (eval mode is set here).
        input_size: (H, W) of the network input.
        lines: whether the network takes the Manhattan line maps.
        use_room_type_head: fit the head's room type (else judge it from the maps).
        batch_size: photos per forward pass.
        device: torch device.
        flip_tta: also run the mirrored photo and average (maps mirrored back, room-type
            probabilities averaged: LSUN room types are mirror-symmetric).
        type_fit_weight: with the head, fit its likeliest room types and keep the best of
            ``log p + type_fit_weight * IoU`` with the boundary maps
            (:func:`griha.models.layout_post.select_layout`); 0: the head's argmax. The
            defaults of the three post-processing weights (20, 0.25, 0.5) were chosen on the
            val split's layout errors and the plans of 35 train + val captures per preset
            (``results/layout_post_val.md``, ``results/model_plans_layout_post_*.md``).
        floor_anchor: refit each wall's floor line with the corner maps' floor junction and
            edge-end peaks near it, weighing this much against the line's columns
            (:func:`griha.models.layout_post.fit_layout`); 0: boundary maps alone.
        ceiling_anchor: the same for the ceiling lines.
        floor_huber_low: the floor lines' Huber threshold (pixels) for columns whose boundary
            lies below the line (``fit_layout``'s); 0: 2 px on both sides, as before.
        anchor_radius: pixels; corner peaks farther from a line's first fit are not anchors.
        anchor_min: corner peaks below this value are not anchors.
        map_offset: the network's maps' pixels by which its lines lie below (and, without
            ``flip_tta``, to the right of) the photo's content; the label maps are drawn with
            the lines moved back by it (:meth:`FittedLayout.label_map`).
        edge_snap: map pixels; each wall's fitted floor line is moved onto the photo's own
            edge within this distance of it, where the photo shows one
            (:func:`griha.models.layout_post.snap_to_edges`); 0: off. On the synthetic test
            split (``python eval/layout.py --post f25:edge_snap=2.5 ...``,
            ``results/layout_edge_snap.md``) 2.5 for both lines took the corner error from
            1.93 / 4.59 / 4.16 to 1.77 / 4.49 / 4.03 % (classrooms / labs / offices), but
            the plans did not gain (``PlanOptions.layout_edge_snap``), so it is off.
        edge_snap_ceiling: the same for the ceiling lines.
        depth_input: the network's last input channel is depth
            (:func:`griha.data.layout.depth_channel`): :meth:`predict_full` takes each photo's
            depth map, or runs the depth network on the photos where none is given.
        depth_weights: that depth network's weights (None: the bundled ``depth.pt``).
        aspect: how a photo whose aspect ratio differs from the input's is fed:
            ``"stretch"``, resized to ``input_size`` (what networks trained on 4:3 photos
            alone read best, their crops stretched back); ``"fit"``, at its own aspect ratio,
            the largest size that fits inside ``input_size`` (an upright 3:4 photo at 90 x 120
            for a 160 x 120 input, a 16:9 one at 160 x 90), which keeps the scale of a crop
            of the input: for networks trained on such crops (``data.aspect_sizes``). The
            default is the weights file's ``meta.aspect`` (``"stretch"`` without it).
    """

    def __init__(
        self,
        net: torch.nn.Module,
        input_size: tuple[int, int],
        lines: bool = False,
        use_room_type_head: bool = True,
        batch_size: int = 8,
        device: str | torch.device = "cpu",
        flip_tta: bool = True,
        type_fit_weight: float = 20.0,
        floor_anchor: float = 0.25,
        ceiling_anchor: float = 0.5,
        floor_huber_low: float = 0.0,
        anchor_radius: float = 12.0,
        anchor_min: float = 0.3,
        map_offset: float = 0.0,
        edge_snap: float = 0.0,
        edge_snap_ceiling: float = 0.0,
        depth_input: bool = False,
        depth_weights: str | Path | None = None,
        aspect: str = "stretch",
    ) -> None:
        if aspect not in ASPECTS:
            raise ValueError(f"aspect must be one of {ASPECTS}, got {aspect!r}")
        for name, value in (("type_fit_weight", type_fit_weight), ("floor_anchor", floor_anchor),
                            ("ceiling_anchor", ceiling_anchor),
                            ("floor_huber_low", floor_huber_low),
                            ("anchor_radius", anchor_radius),
                            ("anchor_min", anchor_min),
                            ("map_offset", map_offset),
                            ("edge_snap", edge_snap),
                            ("edge_snap_ceiling", edge_snap_ceiling)):  # fmt: skip
            if not (isinstance(value, int | float) and np.isfinite(value) and value >= 0):
                raise ValueError(f"{name} must be a number >= 0, got {value!r}")
        self.type_fit_weight = float(type_fit_weight)
        self.floor_anchor = float(floor_anchor)
        self.ceiling_anchor = float(ceiling_anchor)
        self.floor_huber_low = float(floor_huber_low)
        self.anchor_radius = float(anchor_radius)
        self.anchor_min = float(anchor_min)
        self.map_offset = float(map_offset)
        self.edge_snap = float(edge_snap)
        self.edge_snap_ceiling = float(edge_snap_ceiling)
        self.flip_tta = flip_tta
        self.net = net.to(device).eval()
        self.input_size = (int(input_size[0]), int(input_size[1]))
        self.lines = lines
        self.use_room_type_head = use_room_type_head
        self.batch_size = batch_size
        self.device = torch.device(device)
        self.depth_input = bool(depth_input)
        self.depth_weights = depth_weights
        self._depth_predictor = None
        self.aspect = aspect

    def input_size_for(self, shape: tuple[int, ...]) -> tuple[int, int]:
        """(H, W) network input for a photo of ``shape`` (H, W, ...).

        ``aspect="stretch"``, or a photo within 2 % of the input's aspect ratio:
        ``input_size``. ``"fit"``: the photo's aspect ratio inside the input's box, the
        full height for a narrower photo, the full width for a wider one (at least 8 px).
        """
        return self.input_size if self.aspect == "stretch" else fit_size(shape, self.input_size)

    @classmethod
    def from_weights(
        cls, path: str | Path | None = None, device: str | torch.device = "cpu", **kwargs
    ) -> LayoutPredictor:
        """Load exported weights (default: the bundled ``data/weights/layout.pt``).

        Raises:
            ModelUnavailableError: when the file does not exist or is not layout weights.
        """
        from griha.models.nets.layoutnet import LayoutNet

        path = default_weights("layout.pt") if path is None else Path(path)
        if not path.is_file():
            raise ModelUnavailableError(f"{path}: no such layout weights file")
        try:
            blob = torch.load(path, map_location="cpu", weights_only=False)
        except Exception as exc:  # a truncated or foreign file: say which one
            raise ModelUnavailableError(f"{path}: not readable as layout weights ({exc})") from exc
        if not isinstance(blob, dict) or blob.get("format") != "griha-layoutnet":
            raise ModelUnavailableError(f"{path}: not a griha layout weights file")
        net = LayoutNet(**blob["net"])
        net.load_state_dict({k: v.float() for k, v in blob["state_dict"].items()})
        meta = blob.get("meta", {})
        kwargs.setdefault("use_room_type_head", meta.get("use_room_type_head", True))
        kwargs.setdefault("depth_input", bool(blob.get("depth_input", False)))
        kwargs.setdefault("aspect", meta.get("aspect", "stretch"))
        return cls(net, blob["input_size"], blob["lines"], device=device, **kwargs)

    def _depths(self, images: list[NDArray[np.uint8]],
                depths: list[NDArray[np.floating]] | None) -> list | None:
        """Each photo's depth map for a depth-input network (None for an RGB one)."""
        if not self.depth_input:
            return None
        if depths is None:
            if self._depth_predictor is None:
                from griha.models.depth_infer import DepthPredictor

                self._depth_predictor = DepthPredictor.from_weights(self.depth_weights,
                                                                    device=str(self.device))
            return self._depth_predictor.predict(images)
        if len(depths) != len(images):
            raise ValueError(f"depths: expected {len(images)} maps (one per photo), got "
                             f"{len(depths)}")
        return list(depths)

    @torch.no_grad()
    def predict_full(self, images: list[NDArray[np.uint8]],
                     depths: list[NDArray[np.floating]] | None = None) -> list[LayoutPrediction]:
        """Maps, room type, fitted layout and label map of each photo.

        Args:
            images: RGB photos, each (H, W, 3) uint8 (sizes may differ).
            depths: for a ``depth_input`` network, each photo's (H', W') Z depth (any size
                and scale); None: the depth network's. Ignored by an RGB network.
        """
        for i, im in enumerate(images):
            if not (isinstance(im, np.ndarray) and im.ndim == 3 and im.shape[2] == 3
                    and im.dtype == np.uint8):  # fmt: skip
                shape = getattr(im, "shape", None)
                raise ValueError(f"images[{i}]: expected (H, W, 3) uint8 RGB, got {shape}")
        depths = self._depths(images, depths)
        out: list[LayoutPrediction | None] = [None] * len(images)
        sizes = [self.input_size_for(im.shape) for im in images]
        for size, idx in batches_by_size(sizes, self.batch_size):
            preds = self._predict_batch([images[i] for i in idx], size,
                                        [None if depths is None else depths[i] for i in idx])
            for i, p in zip(idx, preds, strict=True):
                out[i] = p
        return out  # type: ignore[return-value]

    def _predict_batch(self, chunk: list[NDArray[np.uint8]], size: tuple[int, int],
                       dchunk: list) -> list[LayoutPrediction]:
        """:meth:`predict_full` of photos that share the network input ``size``."""
        from griha.data.layout_input import prepare_input

        x = torch.from_numpy(np.stack([prepare_input(im, size, self.lines, d)
                                       for im, d in zip(chunk, dchunk, strict=True)])
                             ).to(self.device)  # fmt: skip
        res = self.net(x)
        boundary = torch.sigmoid(res["boundary"].float())
        corner = torch.sigmoid(res["corner"].float())
        probs = torch.softmax(res["room_type"].float(), 1)
        if self.flip_tta:
            # The line maps of a mirrored photo are the mirrored line maps.
            res_f = self.net(torch.flip(x, dims=[3]))
            boundary = 0.5 * (boundary + torch.flip(torch.sigmoid(res_f["boundary"].float()),
                                                    dims=[3]))  # fmt: skip
            corner = 0.5 * (corner + torch.flip(torch.sigmoid(res_f["corner"].float()),
                                                dims=[3]))  # fmt: skip
            probs = 0.5 * (probs + torch.softmax(res_f["room_type"].float(), 1))
        boundary = boundary.cpu().numpy()
        corner = corner.cpu().numpy()
        probs = probs.cpu().numpy()
        # mirrored and averaged maps lie as far left as right of the content
        offset = (0.0 if self.flip_tta else self.map_offset, self.map_offset)
        out: list[LayoutPrediction] = []
        for k, im in enumerate(chunk):
            anchor = {"corner": corner[k], "floor_anchor": self.floor_anchor,
                      "ceiling_anchor": self.ceiling_anchor,
                      "floor_huber_low": self.floor_huber_low or None,
                      "anchor_radius": self.anchor_radius, "anchor_min": self.anchor_min}
            if self.use_room_type_head:
                fitted = select_layout(boundary[k], probs[k], self.type_fit_weight, **anchor)
            else:
                fitted = fit_layout(boundary[k], None, **anchor)
            if self.edge_snap > 0 or self.edge_snap_ceiling > 0:
                fitted = snap_to_edges(fitted, im, {"floor": self.edge_snap,
                                                    "ceiling": self.edge_snap_ceiling},
                                       offset=offset, sides=True)
            out.append(LayoutPrediction(fitted.label_map(im.shape[:2], offset), boundary[k],
                                        corner[k], probs[k], fitted))  # fmt: skip
        return out

    def predict(self, images: list[NDArray[np.uint8]],
                depths: list[NDArray[np.floating]] | None = None) -> list[NDArray[np.uint8]]:
        """Contract layout label maps (1 floor, 2 ceiling, 3.. walls) at each photo's size.

        Args:
            images: RGB photos, each (H, W, 3) uint8.
            depths: see :meth:`predict_full`.

        Returns:
            One (H, W) uint8 label map per photo.
        """
        return [p.labels for p in self.predict_full(images, depths)]
