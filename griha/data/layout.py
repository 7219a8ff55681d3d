"""Dataset and datamodule of the layout network over contract capture folders.

Every frame with a ``layout`` file is a sample. Photo and label map are resized to the
network's input size, augmented jointly (layout-preserving: horizontal flip, small rotation
with a zoom that keeps the borders covered, gamma and colour jitter on the photo only), and
the targets (:mod:`griha.data.layout_targets`) are derived from the augmented label map, so a
flip needs no channel bookkeeping: walls are renumbered left to right and the corner
channels are by kind.
"""

from __future__ import annotations

import glob
from dataclasses import dataclass
from pathlib import Path

import lightning as L  # noqa: N812
import numpy as np
import torch
from numpy.typing import NDArray
from torch.utils.data import DataLoader, Dataset, Sampler

from griha.data.layout_input import (  # re-exported: the input is part of this API
    DEPTH_CLIP,
    IMAGE_MEAN,
    IMAGE_STD,
    depth_channel,
    prepare_input,
)
from griha.data.layout_targets import layout_targets
from griha.data.resample import check_resize, nearest_indices, resize_map

__all__ = [
    "IMAGE_MEAN",
    "IMAGE_STD",
    "Augment",
    "AspectBatchSampler",
    "EpochShuffle",
    "crop_to_aspect",
    "LayoutDataset",
    "LayoutDataModule",
    "find_captures",
    "synth_clutter",
    "prepare_input",
    "depth_channel",
    "DEPTH_CLIP",
    "DEPTH_INPUTS",
]

#: label-map bit that carries the hidden-boundary columns through the augmentation
HIDDEN_BIT = 128
#: where a depth input channel comes from in training (:class:`LayoutDataset`)
DEPTH_INPUTS = ("model", "capture")


def find_captures(roots: list[str] | str, split: str | None = None) -> list[Path]:
    """Capture folders (holding ``capture.json``) under ``<root>/<split>/``, sorted.

    Args:
        roots: folders or glob patterns (e.g. ``data/generated/synth/*``).
        split: subfolder (``train``, ``val``, ``test``); None searches the roots themselves.
    """
    roots = [roots] if isinstance(roots, str) else list(roots)
    found: set[Path] = set()
    for pattern in roots:
        for root in sorted(glob.glob(str(pattern))):
            base = Path(root) / split if split else Path(root)
            if (base / "capture.json").is_file():
                found.add(base)
            found.update(p.parent for p in base.rglob("capture.json"))
    return sorted(found)


def synth_clutter(capture_dir: Path | str) -> str:
    """The synthetic world's clutter level of a capture (``synth.json``'s ``options.clutter``).

    Raises:
        ValueError: naming the file, when the capture has no ``synth.json`` or it records no
            clutter level (a capture not drawn by the synthetic world).
    """
    import json

    path = Path(capture_dir) / "synth.json"
    try:
        clutter = json.loads(path.read_text())["options"]["clutter"]
    except FileNotFoundError:
        raise ValueError(f"{path}: missing; only synthetic captures have a clutter level "
                         "(data.train_clutter)") from None
    except (KeyError, TypeError, json.JSONDecodeError):
        raise ValueError(f"{path}: no options.clutter") from None
    return str(clutter)


@dataclass
class Augment:
    """Layout-preserving augmentation of a photo and its label map (same size).

    Attributes:
        flip: probability of a horizontal flip.
        rotate_deg: rotation uniform in ``[-rotate_deg, rotate_deg]`` (with a covering zoom).
        gamma: gamma uniform in ``[1 / gamma, gamma]``.
        jitter: brightness/contrast/per-channel gain spread.
        crop: probability of a crop to another aspect ratio, stretched back to the input
            size, as the predictor stretches any photo to it: a random window of the full
            height and a width fraction uniform in ``crop_width`` (an upright portrait 3:4
            photo of a 4:3 network input is 0.56), or of the full width and a height
            fraction uniform in ``crop_height`` (16:9: 0.75), either with equal chance.
        crop_width: (low, high) width fractions.
        crop_height: (low, high) height fractions.
        blur: probability of a Gaussian blur of sigma uniform in ``blur_sigma`` (pixels of the
            input size: a phone photo's optics and the resize to the input).
        blur_sigma: (low, high) of that sigma.
        noise: sensor noise: Gaussian, its standard deviation uniform in ``[0, noise]`` grey
            levels (0: none).
        jpeg: probability of a JPEG re-encoding at a quality uniform in ``jpeg_quality``
            (capture apps compress differently from the renderer of the training photos).
        jpeg_quality: (low, high) JPEG quality.
        label_resize: how a crop's label map is stretched back, ``"centre"`` or
            ``"opencv"`` (see :class:`LayoutDataset`).

    The last three (off by default) come after the colour changes, in the order a camera
    applies them: optics, sensor, compression.
    """

    flip: float = 0.5
    rotate_deg: float = 5.0
    gamma: float = 1.5
    jitter: float = 0.2
    crop: float = 0.0
    crop_width: tuple[float, float] = (0.5, 0.9)
    crop_height: tuple[float, float] = (0.7, 0.9)
    blur: float = 0.0
    blur_sigma: tuple[float, float] = (0.3, 1.0)
    noise: float = 0.0
    jpeg: float = 0.0
    jpeg_quality: tuple[int, int] = (30, 95)
    label_resize: str = "centre"

    def __call__(
        self,
        image: NDArray[np.uint8],
        labels: NDArray[np.uint8],
        rng: np.random.Generator,
        depth: NDArray[np.float32] | None = None,
    ) -> tuple[NDArray, ...]:
        """Augment (H, W, 3) RGB and (H, W) labels of the same size with ``rng``.

        ``depth``, an (H, W) float map of the same size, takes the geometric changes (flip,
        crop, rotation; nearest sampling, no blend across depth edges) and is returned third;
        it draws nothing from ``rng``, so the photo's augmentation is the same with or
        without it.
        """
        import cv2

        h, w = labels.shape
        if depth is not None and depth.shape != (h, w):
            raise ValueError(f"depth: shape {depth.shape} differs from the labels' {(h, w)}")
        if rng.random() < self.flip:
            image, labels = image[:, ::-1], labels[:, ::-1]
            depth = None if depth is None else depth[:, ::-1]
        if self.crop > 0 and rng.random() < self.crop:
            if rng.random() < 0.5:
                cw, ch = max(2, int(round(w * rng.uniform(*self.crop_width)))), h
            else:
                cw, ch = w, max(2, int(round(h * rng.uniform(*self.crop_height))))
            u0, v0 = int(rng.integers(0, w - cw + 1)), int(rng.integers(0, h - ch + 1))
            image = cv2.resize(np.ascontiguousarray(image[v0:v0 + ch, u0:u0 + cw]), (w, h),
                               interpolation=cv2.INTER_LINEAR)
            labels = resize_map(labels[v0:v0 + ch, u0:u0 + cw], (h, w), self.label_resize)
            if depth is not None:
                depth = resize_map(depth[v0:v0 + ch, u0:u0 + cw], (h, w), "centre")
        if self.rotate_deg > 0:
            angle = rng.uniform(-self.rotate_deg, self.rotate_deg)
            t = np.deg2rad(abs(angle))
            zoom = np.cos(t) + np.sin(t) * max(w / h, h / w)  # the rotated image covers all
            M = cv2.getRotationMatrix2D(((w - 1) / 2, (h - 1) / 2), angle, zoom)
            image = cv2.warpAffine(np.ascontiguousarray(image), M, (w, h),
                                   flags=cv2.INTER_LINEAR, borderMode=cv2.BORDER_REFLECT)
            labels = cv2.warpAffine(np.ascontiguousarray(labels), M, (w, h),
                                    flags=cv2.INTER_NEAREST, borderMode=cv2.BORDER_REPLICATE)
            if depth is not None:
                depth = cv2.warpAffine(np.ascontiguousarray(depth, dtype=np.float32), M, (w, h),
                                       flags=cv2.INTER_NEAREST, borderMode=cv2.BORDER_REFLECT)
        if self.gamma > 1:
            g = np.exp(rng.uniform(-np.log(self.gamma), np.log(self.gamma)))
            lut = np.round(255.0 * (np.arange(256) / 255.0) ** g).astype(np.uint8)
            image = cv2.LUT(np.ascontiguousarray(image), lut)
        img = image.astype(np.float32) * np.float32(1 / 255)
        if self.jitter > 0:
            gain = 1 + rng.uniform(-self.jitter, self.jitter, size=3)
            contrast = 1 + rng.uniform(-self.jitter, self.jitter)
            bias = rng.uniform(-self.jitter, self.jitter) * 0.5
            img = (img - 0.5) * contrast + 0.5 + bias
            img = img * gain
        if self.blur > 0 and rng.random() < self.blur:
            sigma = float(rng.uniform(*self.blur_sigma))
            img = cv2.GaussianBlur(np.ascontiguousarray(img), (0, 0), sigma)
        if self.noise > 0:
            std = float(rng.uniform(0.0, self.noise)) / 255.0
            img = img + rng.normal(0.0, std, img.shape).astype(np.float32)
        image = np.clip(img * 255.0 + 0.5, 0, 255).astype(np.uint8)
        if self.jpeg > 0 and rng.random() < self.jpeg:
            quality = int(rng.integers(self.jpeg_quality[0], self.jpeg_quality[1] + 1))
            ok, buf = cv2.imencode(".jpg", np.ascontiguousarray(image[..., ::-1]),
                                   [cv2.IMWRITE_JPEG_QUALITY, quality])
            if ok:
                image = cv2.imdecode(buf, cv2.IMREAD_COLOR)[..., ::-1]
        if depth is None:
            return np.ascontiguousarray(image), np.ascontiguousarray(labels)
        return (np.ascontiguousarray(image), np.ascontiguousarray(labels),
                np.ascontiguousarray(depth, dtype=np.float32))


def crop_to_aspect(
    image: NDArray[np.uint8],
    labels: NDArray[np.uint8],
    size: tuple[int, int],
    rng: np.random.Generator | None = None,
    depth: NDArray[np.float32] | None = None,
    label_resize: str = "centre",
) -> tuple[NDArray, ...]:
    """The largest window of ``size``'s aspect ratio in a photo, at ``size``.

    A narrower ``size`` takes the full height, a wider one the full width (an upright 3:4
    window of a 160 x 120 photo is 90 x 120: at ``size`` (120, 90) it is not resized, the
    scale at which :class:`~griha.models.layout_infer.LayoutPredictor` with ``aspect="fit"``
    feeds an upright 3:4 photo of the same camera).

    Args:
        image: (H, W, 3) uint8 photo.
        labels: (H, W) uint8 label map.
        size: (h, w) output size.
        rng: draws the window's offset uniformly; None: the centred window.
        depth: optional (H, W) depth map, cropped alike (nearest) and returned third.
        label_resize: how the label map is resized (:func:`resize_map`).

    Returns:
        The (h, w, 3) photo, (h, w) labels and, with ``depth``, (h, w) depth.
    """
    import cv2

    H, W = labels.shape
    h, w = int(size[0]), int(size[1])
    if w * H <= W * h:  # narrower than the photo: full height
        ch, cw = H, min(W, max(2, int(round(H * w / h))))
    else:
        ch, cw = min(H, max(2, int(round(W * h / w)))), W
    if rng is None:
        u0, v0 = (W - cw) // 2, (H - ch) // 2
    else:
        u0, v0 = int(rng.integers(0, W - cw + 1)), int(rng.integers(0, H - ch + 1))
    image = np.ascontiguousarray(image[v0:v0 + ch, u0:u0 + cw])
    labels = labels[v0:v0 + ch, u0:u0 + cw]
    if (ch, cw) != (h, w):
        image = cv2.resize(image, (w, h), interpolation=cv2.INTER_AREA)
    labels = resize_map(labels, (h, w), label_resize)
    if depth is None:
        return image, np.ascontiguousarray(labels)
    return image, np.ascontiguousarray(labels), resize_map(
        depth[v0:v0 + ch, u0:u0 + cw], (h, w), "centre").astype(np.float32)


class EpochShuffle(Sampler):
    """The indices ``0 .. n - 1`` in an order drawn from ``seed`` and the epoch.

    Each iteration is the next epoch unless :meth:`set_epoch` said which (Lightning calls it on
    a loader's ``batch_sampler.sampler``, so a resumed run goes on where it was).
    """

    def __init__(self, n: int, seed: int = 0) -> None:
        self.n, self.seed, self.epoch = int(n), int(seed), 0

    def __len__(self) -> int:
        return self.n

    def set_epoch(self, epoch: int) -> None:
        """Draw the next iteration as epoch ``epoch``."""
        self.epoch = int(epoch)

    def generator(self, stream: int) -> torch.Generator:
        """A generator of this epoch's draws, one stream per use (0: the order)."""
        return torch.Generator().manual_seed((self.seed * 1_000_003 + self.epoch) * 7 + stream)

    def __iter__(self):
        order = torch.randperm(self.n, generator=self.generator(0)).tolist()
        self.epoch += 1
        return iter(order)


class AspectBatchSampler(Sampler):
    """Shuffled batches of dataset indices, each batch at one input size of several.

    Yields lists of ``(index, (h, w))``: :class:`LayoutDataset` crops those items to that
    size's aspect ratio (:func:`crop_to_aspect`), so one network learns photos of several
    aspect ratios at their own shape while a batch stays one tensor.

    Args:
        n: dataset length.
        batch_size: items per batch (the last may be smaller).
        sizes: the (h, w) sizes.
        weights: each size's share of the batches (normalised).
        seed: seed of the order (:class:`EpochShuffle`, ``sampler``) and of the size draws,
            both drawn anew each epoch.
    """

    def __init__(self, n: int, batch_size: int, sizes: list[tuple[int, int]],
                 weights: list[float] | None = None, seed: int = 0) -> None:
        if n < 1 or batch_size < 1:
            raise ValueError(f"AspectBatchSampler: n and batch_size must be >= 1, got {n}, "
                             f"{batch_size}")
        self.sizes = [(int(h), int(w)) for h, w in sizes]
        if not self.sizes or any(h < 8 or w < 8 for h, w in self.sizes):
            raise ValueError(f"data.aspect_sizes: expected (h, w) pairs of at least 8 px, got "
                             f"{sizes!r}")
        w = np.ones(len(self.sizes)) if weights is None else np.asarray(weights, float)
        if w.shape != (len(self.sizes),) or not np.all(np.isfinite(w)) or np.any(w < 0) \
                or w.sum() <= 0:
            raise ValueError(f"data.aspect_weights: expected {len(self.sizes)} weights >= 0 "
                             f"with a positive sum, got {weights!r}")
        self.weights = torch.as_tensor(w / w.sum(), dtype=torch.float64)
        self.batch_size = int(batch_size)
        self.sampler = EpochShuffle(n, seed)

    def __len__(self) -> int:
        return -(-len(self.sampler) // self.batch_size)

    def __iter__(self):
        g = self.sampler.generator(1)  # this epoch's sizes
        order = list(self.sampler)
        for start in range(0, len(order), self.batch_size):
            k = int(torch.multinomial(self.weights, 1, generator=g))
            yield [(i, self.sizes[k]) for i in order[start:start + self.batch_size]]


class LayoutDataset(Dataset):
    """Frames with ground-truth layouts of contract captures.

    Args:
        captures: capture folders.
        input_size: (H, W) of the network input.
        lines: add the Manhattan line-segment maps to the input.
        augment: augmentation for training, or None.
        boundary_sigma: Gaussian widening of the boundary targets, pixels (input scale).
        corner_sigma: Gaussian of the corner heat maps, pixels (input scale).
        min_area: smallest visible surface fraction (room type, corners).
        max_items: keep at most this many frames (evenly spaced), None: all.
        cache: keep the resized photos and label maps in memory (uint8).
        seed: base seed of the augmentation (mixed with torch's generator, so per epoch).
        hidden_weight: > 0: in image columns whose wall-floor boundary furniture hides
            (:func:`~griha.data.layout_targets.hidden_floor_columns`, from the frame's depth
            map and, for synthetic captures, the true pose in ``synth.json``), the wall-floor
            channel's pixels weigh ``1 + hidden_weight`` in the loss (``boundary_weight`` of
            each item): the hidden boundary the empty-room target asks for, and the false
            edge at the furniture's foot. Frames without a depth map get weight 1.
        label_resize: how label maps are resized to ``input_size`` (and crops stretched back,
            :class:`Augment`): ``"centre"``, each pixel takes the label nearest its centre,
            so that boundaries stay where the photo (resized by area) shows them;
            ``"opencv"``, OpenCV's ``INTER_NEAREST``, which takes the first source pixel of
            each block and at 2x puts every boundary of the targets half a photo pixel (a
            quarter of an input pixel) below and right of the photo's (+0.50 px measured,
            ``tests/data/test_layout_targets.py``). Layout stages 1-11 were trained so, but
            their captures already had the input's size (160x120): only the crops of
            :class:`Augment` (from stage 6, 30 % of the photos) were resized, stretched
            back 0.3-0.45 input pixels low or right.
        depth_input: add a depth channel (:func:`depth_channel`) to the input: ``"model"``,
            the depth network's prediction for each photo (what the predictor feeds it at
            run time), ``"capture"``, the frame's depth file (a depth sensor's; the
            synthetic world's are exact); None: none. Depths are computed
            once per frame (a capture's photos in one batch) and kept in memory (float16).
        depth_weights: the depth network's weights for ``"model"`` (None: the bundled
            ``data/weights/depth.pt``).
    """

    def __init__(
        self,
        captures: list[Path],
        input_size: tuple[int, int] = (128, 160),
        lines: bool = False,
        augment: Augment | None = None,
        boundary_sigma: float = 1.0,
        corner_sigma: float = 2.0,
        min_area: float = 0.002,
        max_items: int | None = None,
        cache: bool = True,
        seed: int = 0,
        hidden_weight: float = 0.0,
        label_resize: str = "centre",
        depth_input: str | None = None,
        depth_weights: str | None = None,
    ) -> None:
        from griha.io import read_capture

        check_resize(label_resize, "label_resize")
        if depth_input is not None and depth_input not in DEPTH_INPUTS:
            raise ValueError(f"data.depth_input: expected one of {DEPTH_INPUTS} or null, "
                             f"got {depth_input!r}")
        self.depth_input = depth_input
        self.depth_weights = depth_weights
        self._depths: dict[int, NDArray[np.float16]] = {}
        self._depth_predictor = None
        self.items = []
        for cap_dir in captures:
            cap = read_capture(cap_dir, check_files=False)
            self.items += [(cap, f) for f in cap.frames if f.layout is not None]
        if max_items is not None and len(self.items) > max_items:
            keep = np.linspace(0, len(self.items) - 1, max_items).round().astype(int)
            self.items = [self.items[i] for i in keep]
        self.input_size = tuple(int(s) for s in input_size)
        self.lines = lines
        self.augment = augment
        self.boundary_sigma = boundary_sigma
        self.corner_sigma = corner_sigma
        self.min_area = min_area
        self.seed = seed
        self.hidden_weight = float(hidden_weight)
        self.label_resize = label_resize
        self._true_poses: dict[Path, dict] = {}
        self.cache: dict[int, tuple[NDArray[np.uint8], NDArray[np.uint8]]] | None = (
            {} if cache else None
        )

    def __len__(self) -> int:
        return len(self.items)

    def _load(self, index: int) -> tuple[NDArray[np.uint8], NDArray[np.uint8]]:
        import cv2

        if self.cache is not None and index in self.cache:
            return self.cache[index]
        cap, frame = self.items[index]
        image = cap.load_image(frame)
        labels = cap.load_layout(frame)
        if labels.shape != image.shape[:2]:
            raise ValueError(
                f"{cap.path(frame.layout)}: layout size {labels.shape} differs from the image "
                f"{image.shape[:2]} of frame {frame.id!r}"
            )
        h, w = self.input_size
        hidden = self._hidden_columns(cap, frame, labels) if self.hidden_weight > 0 else None
        image = cv2.resize(image, (w, h), interpolation=cv2.INTER_AREA)
        labels = resize_map(labels, (h, w), self.label_resize)
        if hidden is not None:
            # carried through the geometric augmentation in the label map's top bit
            cols = hidden[nearest_indices(len(hidden), w)]
            labels = labels.copy()
            labels[:, cols] |= HIDDEN_BIT
        if self.cache is not None:
            self.cache[index] = (image, labels)
        return image, labels

    def _depth(self, index: int) -> NDArray[np.float32]:
        """(H, W) depth of item ``index`` at the input size, metres (``depth_input``)."""
        if index not in self._depths:
            cap, frame = self.items[index]
            if self.depth_input == "capture":
                if frame.depth is None:
                    raise ValueError(
                        f"{cap.root / 'capture.json'}: frame {frame.id!r} has no depth file "
                        "(data.depth_input=capture needs depth maps: make_layout_data.py --depth)")
                self._depths[index] = resize_map(cap.load_depth(frame), self.input_size,
                                                 "centre").astype(np.float16)  # fmt: skip
            else:
                self._predict_depths(cap)
        return self._depths[index].astype(np.float32)

    def _predict_depths(self, cap) -> None:
        """The depth network's depths of every item of capture ``cap``, in one batch."""
        from griha.models.depth_infer import DepthPredictor

        if self._depth_predictor is None:
            self._depth_predictor = DepthPredictor.from_weights(self.depth_weights)
        todo = [i for i, (c, _) in enumerate(self.items) if c is cap and i not in self._depths]
        frames = [self.items[i][1] for i in todo]
        preds = self._depth_predictor.predict([cap.load_image(f) for f in frames])
        for i, d in zip(todo, preds, strict=True):
            self._depths[i] = resize_map(np.asarray(d, np.float32), self.input_size,
                                         "centre").astype(np.float16)  # fmt: skip

    def _hidden_columns(self, cap, frame, labels: NDArray[np.uint8]) -> NDArray[np.bool_] | None:
        """(W,) columns with hidden wall-floor boundary at the photo's size, or None."""
        from griha.data.layout_targets import hidden_floor_columns
        from griha.io import CaptureError
        from griha.synth.capture import read_true_poses

        if frame.depth is None or cap.floor_y is None:
            return None
        if cap.root not in self._true_poses:
            try:
                self._true_poses[cap.root] = read_true_poses(cap.root)
            except CaptureError:  # not synthetic: the capture's own poses
                self._true_poses[cap.root] = {}
        p = self._true_poses[cap.root].get(frame.id)
        t, q = (p["translation"], p["rotation"]) if p else (frame.pose.t, frame.pose.q)
        depth = cap.load_depth(frame)
        if depth.shape != labels.shape:
            return None
        return hidden_floor_columns(labels, depth, frame.intrinsics.K, np.asarray(q, float),
                                    np.asarray(t, float), cap.floor_y)

    def __getitem__(self, index: int | tuple[int, tuple[int, int]]) -> dict[str, torch.Tensor]:
        """Item ``index``, or ``(index, (h, w))`` at that size.

        The photo is cropped to that size's aspect ratio (:func:`crop_to_aspect`; a random
        window when augmenting, else the centred one), as :class:`AspectBatchSampler` asks.
        """
        index, size = index if isinstance(index, tuple) else (index, self.input_size)
        size = (int(size[0]), int(size[1]))
        image, labels = self._load(index)
        depth = self._depth(index) if self.depth_input is not None else None
        rng = None
        if self.augment is not None:
            # torch's generator differs per epoch and per worker, and seed_everything seeds it.
            draw = int(torch.randint(0, 2**31 - 1, ()).item())
            rng = np.random.default_rng([self.seed, index, draw])
        if size != self.input_size:
            image, labels, *rest = crop_to_aspect(image, labels, size, rng, depth,
                                                  self.label_resize)
            depth = rest[0] if rest else None
        if self.augment is not None:
            image, labels, *rest = self.augment(image, labels, rng, depth)
            depth = rest[0] if rest else None
        hidden = labels >= HIDDEN_BIT
        labels = labels & (HIDDEN_BIT - 1)
        t = layout_targets(labels, self.boundary_sigma, self.corner_sigma, self.min_area)
        x = prepare_input(image, size, self.lines, depth)
        weight = np.ones_like(t.boundaries)
        weight[1][hidden] += self.hidden_weight  # channel 1: wall-floor
        return {
            "boundary_weight": torch.from_numpy(weight),
            "image": torch.from_numpy(x),
            "rgb": torch.from_numpy(image.transpose(2, 0, 1).copy()),
            "boundary": torch.from_numpy(t.boundaries),
            "corner": torch.from_numpy(t.corner_maps),
            "room_type": torch.tensor(t.room_type, dtype=torch.int64),
            "labels": torch.from_numpy(t.labels.astype(np.int64)),
        }


class LayoutDataModule(L.LightningDataModule):
    """Train/val/test layout datasets from ``<root>/<split>/`` capture folders.

    Args:
        roots: folders or glob patterns of dataset roots (each with split subfolders).
        splits: names of the train, val and test subfolders.
        input_size: (H, W) of the network input.
        lines: add the Manhattan line-segment maps to the input.
        augment: :class:`Augment` keyword arguments for training, None for no augmentation.
        batch_size: batch size.
        num_workers: loader workers.
        max_train: frames kept for training (None: all); likewise ``max_val``, ``max_test``.
        boundary_sigma: see :class:`LayoutDataset`.
        corner_sigma: see :class:`LayoutDataset`.
        cache: see :class:`LayoutDataset`.
        seed: augmentation seed.
        hidden_weight: see :class:`LayoutDataset` (0: off).
        label_resize: see :class:`LayoutDataset` (also the augmentation's crops).
        depth_input: see :class:`LayoutDataset` (None: RGB only).
        depth_weights: see :class:`LayoutDataset`.
        aspect_sizes: (h, w) input sizes of the training batches (:class:`AspectBatchSampler`:
            each batch at one of them, its photos cropped to its aspect ratio); None: every
            batch at ``input_size``. Validation and test stay at ``input_size``.
        aspect_weights: each size's share of the training batches (None: equal).
        train_clutter: clutter levels of the synthetic world (``none``, ``light``,
            ``heavy``) whose training captures are kept, read from each capture's
            ``synth.json`` (``options.clutter``); None: every capture. Val and test keep all.
    """

    def __init__(
        self,
        roots: list[str],
        splits: tuple[str, str, str] = ("train", "val", "test"),
        input_size: tuple[int, int] = (128, 160),
        lines: bool = False,
        augment: dict | None = None,
        batch_size: int = 8,
        num_workers: int = 0,
        max_train: int | None = None,
        max_val: int | None = None,
        max_test: int | None = None,
        boundary_sigma: float = 1.0,
        corner_sigma: float = 2.0,
        cache: bool = True,
        seed: int = 0,
        hidden_weight: float = 0.0,
        label_resize: str = "centre",
        train_clutter: list[str] | None = None,
        depth_input: str | None = None,
        depth_weights: str | None = None,
        aspect_sizes: list[tuple[int, int]] | None = None,
        aspect_weights: list[float] | None = None,
    ) -> None:
        super().__init__()
        self.aspect_sizes = None if aspect_sizes is None else [tuple(s) for s in aspect_sizes]
        self.aspect_weights = None if aspect_weights is None else list(aspect_weights)
        self.roots = list(roots)
        self.train_clutter = None if train_clutter is None else tuple(train_clutter)
        self.splits = tuple(splits)
        self.kw = dict(input_size=tuple(input_size), lines=lines, boundary_sigma=boundary_sigma,
                       corner_sigma=corner_sigma, cache=cache, seed=seed,
                       hidden_weight=hidden_weight, label_resize=label_resize,
                       depth_input=depth_input, depth_weights=depth_weights)  # fmt: skip
        self.augment = (Augment(**{"label_resize": label_resize, **augment})
                        if augment is not None else None)
        self.batch_size = batch_size
        self.num_workers = num_workers
        self.max_items = dict(zip(self.splits, (max_train, max_val, max_test), strict=True))
        self.datasets: dict[str, LayoutDataset] = {}

    def _dataset(self, split: str, augment: Augment | None) -> LayoutDataset:
        if split not in self.datasets:
            caps = find_captures(self.roots, split)
            if not caps:
                raise FileNotFoundError(
                    f"no capture folders under {self.roots} / {split!r} (data.roots); make the "
                    f"synthetic dataset first or point data.roots at contract captures"
                )
            if split == self.splits[0] and self.train_clutter is not None:
                caps = [c for c in caps if synth_clutter(c) in self.train_clutter]
                if not caps:
                    raise FileNotFoundError(
                        f"no training capture under {self.roots} has a clutter level in "
                        f"{list(self.train_clutter)} (data.train_clutter)")
            ds = LayoutDataset(caps, augment=augment, max_items=self.max_items[split], **self.kw)
            if len(ds) == 0:
                raise FileNotFoundError(f"captures under {self.roots}/{split} have no layouts")
            self.datasets[split] = ds
        return self.datasets[split]

    def _loader(self, split: str, shuffle: bool, augment: Augment | None) -> DataLoader:
        return DataLoader(
            self._dataset(split, augment), batch_size=self.batch_size, shuffle=shuffle,
            num_workers=self.num_workers, persistent_workers=self.num_workers > 0,
            generator=torch.Generator().manual_seed(int(self.kw["seed"])) if shuffle else None,
        )  # fmt: skip

    def train_dataloader(self) -> DataLoader:
        """Shuffled, augmented training frames (batches of several sizes: ``aspect_sizes``)."""
        if self.aspect_sizes is None:
            return self._loader(self.splits[0], True, self.augment)
        ds = self._dataset(self.splits[0], self.augment)
        sampler = AspectBatchSampler(len(ds), self.batch_size, self.aspect_sizes,
                                     self.aspect_weights, int(self.kw["seed"]))
        return DataLoader(ds, batch_sampler=sampler, num_workers=self.num_workers,
                          persistent_workers=self.num_workers > 0)

    def val_dataloader(self) -> DataLoader:
        """Validation frames in order."""
        return self._loader(self.splits[1], False, None)

    def test_dataloader(self) -> DataLoader:
        """Test frames in order."""
        return self._loader(self.splits[2], False, None)
