"""Depth training data: RGB photos with metric Z depth.

Two sources:

- :class:`CaptureDepthDataset`: every frame with a ``depth`` file in contract capture folders
  (the synthetic world writes ``<root>/<preset>/<split>/<floor>/capture.json``).
- :class:`RGBDFolderDataset`: a folder of ``frame-NNNNNN.color.jpg`` /
  ``frame-NNNNNN.depth.png`` (uint16 millimetres, 0 or 65535 = no value) /
  ``frame-NNNNNN.pose.txt`` (4x4 camera-to-world, OpenCV axes) with
  ``camera-intrinsics.txt``; this is the layout of ``shared/datasets/7scenes-redkitchen``.
  Its split is fixed by frame number (:data:`SEVEN_SCENES_SPLIT`): consecutive frames are
  near duplicates, so the held-out frames are a contiguous later part of the sequence.

Samples are dicts of tensors: ``image`` (3, H, W) float RGB in [0, 1], ``depth`` (1, H, W)
float metres (0 where unknown), ``mask`` (1, H, W) bool (valid depth). Images are resized
with area interpolation, depth with centre-aligned nearest neighbour (so holes stay holes,
:func:`griha.data.resample.resize_nearest`; ``depth_resize="opencv"``: OpenCV's
``INTER_NEAREST``, which put the depth 1.5 photo pixels below and right of the photo at 4x, as
the bundled depth weights trained). Training
augmentation follows the DenseDepth reference: horizontal flip (p = 0.5) and a random
permutation of the colour channels (p = 0.25); an optional mild photometric jitter
(brightness, contrast, gamma) helps the transfer from rendered to real photos.
"""

from __future__ import annotations

import re
from collections.abc import Sequence
from pathlib import Path
from typing import Any

import numpy as np
import torch
from numpy.typing import NDArray
from torch.utils.data import ConcatDataset, DataLoader, Dataset

from griha.data.resample import check_resize, resize_map

try:  # lightning is a dependency, but keep the datasets importable without it
    from lightning.pytorch import LightningDataModule
except ImportError:  # pragma: no cover
    LightningDataModule = object  # type: ignore[misc,assignment]

__all__ = [
    "SEVEN_SCENES_SPLIT",
    "CaptureDepthDataset",
    "DepthAugment",
    "DepthDataModule",
    "RGBDFolderDataset",
    "find_captures",
    "resize_pair",
]

#: The written-down 7-Scenes redkitchen split by frame number (the folder holds every second
#: frame of 0..598): train 0-399, val 400-479, test 480-599 (200 / 40 / 60 frames).
SEVEN_SCENES_SPLIT: dict[str, tuple[int, int]] = {
    "train": (0, 400),
    "val": (400, 480),
    "test": (480, 10**9),
    "all": (0, 10**9),
}

_FRAME_RE = re.compile(r"frame-(\d+)\.color\.(jpg|png)$")


def resize_pair(
    image: NDArray[np.uint8], depth: NDArray[np.float32] | None, size: Sequence[int] | None,
    depth_resize: str = "centre",
) -> tuple[NDArray[np.uint8], NDArray[np.float32] | None]:
    """Resize an (H, W, 3) image (area) and its (H', W') depth (nearest) to ``size`` = (W, H).

    ``size`` None keeps the image's size (depth is then brought to the image's size).
    ``depth_resize`` (:data:`griha.data.resample.RESIZES`): ``"centre"``, centre-aligned
    nearest neighbour; ``"opencv"``, OpenCV's ``INTER_NEAREST`` (the first source pixel of each
    block: the depth ``(scale - 1) / 2`` source pixels below and right of the area-resized
    photo at an integer factor; how the bundled depth weights trained: 7-Scenes' 640x480
    frames at 160x120 1.5 px off, the synthetic world's 320x240 captures 0.5 px, its 160x120
    ones not resized).

    >>> img = np.zeros((8, 8, 3), np.uint8)
    >>> dep = np.repeat(np.array([1, 1, 1, 0, 0, 2, 2, 2], np.float32)[None], 8, axis=0)
    >>> resize_pair(img, dep, (2, 2))[1][0].tolist()             # the source pixels 1 and 6
    [1.0, 2.0]
    >>> resize_pair(img, dep, (2, 2), "opencv")[1][0].tolist()   # 0 and 4: the hole
    [1.0, 0.0]
    """
    import cv2

    check_resize(depth_resize, "depth_resize")
    w, h = (image.shape[1], image.shape[0]) if size is None else (int(size[0]), int(size[1]))
    if image.shape[:2] != (h, w):
        image = cv2.resize(image, (w, h), interpolation=cv2.INTER_AREA)
    if depth is not None and depth.shape != (h, w):
        depth = resize_map(depth, (h, w), depth_resize)
    return image, depth


class DepthAugment:
    """DenseDepth training augmentation on numpy arrays (see the module docstring).

    Args:
        flip: probability of a horizontal flip.
        channel_swap: probability of a random permutation of the RGB channels.
        color_jitter: strength of brightness / contrast / gamma jitter (0 = off).
    """

    def __init__(self, flip: float = 0.5, channel_swap: float = 0.25, color_jitter: float = 0.0):
        self.flip, self.channel_swap, self.color_jitter = flip, channel_swap, color_jitter

    def __call__(
        self, image: NDArray[np.uint8], depth: NDArray[np.float32], rng: np.random.Generator
    ) -> tuple[NDArray[np.uint8], NDArray[np.float32]]:
        """Augmented copies of an (H, W, 3) image and its (H, W) depth."""
        if rng.random() < self.flip:
            image, depth = image[:, ::-1], depth[:, ::-1]
        if rng.random() < self.channel_swap:
            image = image[..., rng.permutation(3)]
        if self.color_jitter > 0:
            s = self.color_jitter
            x = image.astype(np.float32) / 255.0
            x = x ** np.exp(rng.uniform(-s, s))  # gamma
            x = (x - x.mean()) * (1.0 + rng.uniform(-s, s)) + x.mean()  # contrast
            x = x * (1.0 + rng.uniform(-s, s))  # brightness
            image = np.clip(x * 255.0 + 0.5, 0, 255).astype(np.uint8)
        return np.ascontiguousarray(image), np.ascontiguousarray(depth)


class _DepthBase(Dataset):
    """Shared loading, resizing, augmentation and in-memory caching.

    ``focal_norm`` (focal length over image width): when given, every depth map is expressed
    for that focal length, ``Z * focal_norm / (fx / W)`` (a photo taken with a longer lens
    shows the scene as a shorter one would from nearer), so that a network need not guess
    the camera's focal length from the photo; the predictor scales back with each photo's own.
    ``depth_resize``: see :func:`resize_pair`.
    """

    def __init__(
        self,
        image_size: Sequence[int] | None,
        augment: DepthAugment | bool | None,
        cache: bool,
        max_depth: float,
        focal_norm: float | None = None,
        depth_resize: str = "centre",
    ) -> None:
        self.depth_resize = check_resize(depth_resize, "depth_resize")
        self.focal_norm = None if focal_norm is None else float(focal_norm)
        self.image_size = None if image_size is None else (int(image_size[0]), int(image_size[1]))
        if augment is True:
            augment = DepthAugment()
        self.augment = augment or None
        self.cache = cache
        self.max_depth = float(max_depth)
        self._cache: dict[str, tuple[NDArray[np.uint8], NDArray[np.float32]]] = {}

    def _load(self, index: int) -> tuple[NDArray[np.uint8], NDArray[np.float32]]:
        raise NotImplementedError

    def focal_px(self, index: int) -> float:
        """The focal length ``fx`` of sample ``index``'s stored image, pixels."""
        raise NotImplementedError

    def sample_name(self, index: int) -> str:  # pragma: no cover - overridden
        """A readable name of sample ``index`` (for tables)."""
        return str(index)

    def load_resized(self, index: int) -> tuple[NDArray[np.uint8], NDArray[np.float32]]:
        """(H, W, 3) uint8 image and (H, W) depth in metres at ``image_size``."""
        key = self.sample_name(index)
        if key in self._cache:
            return self._cache[key]
        image, depth = self._load(index)
        if self.focal_norm is not None:
            depth = depth * np.float32(self.focal_norm * image.shape[1] / self.focal_px(index))
        image, depth = resize_pair(image, depth, self.image_size, self.depth_resize)
        if self.cache:
            self._cache[key] = (image, depth)
        return image, depth

    def __getitem__(self, index: int) -> dict[str, Any]:
        image, depth = self.load_resized(index)
        if self.augment is not None:
            # torch's per-worker seed (set by seed_everything(workers=True)) drives numpy here,
            # so augmentation is reproducible and differs between workers and epochs.
            rng = np.random.default_rng(int(torch.randint(0, 2**31 - 1, (1,)).item()))
            image, depth = self.augment(image, depth, rng)
        mask = np.isfinite(depth) & (depth > 0) & (depth <= self.max_depth)
        depth = np.where(mask, depth, 0.0).astype(np.float32)
        return {
            "image": torch.from_numpy(np.array(image)).permute(2, 0, 1).float() / 255.0,
            "depth": torch.from_numpy(depth)[None],
            "mask": torch.from_numpy(mask)[None],
            "index": index,
        }


def find_captures(root: str | Path) -> list[Path]:
    """Capture folders (those holding ``capture.json``) at or below ``root``, sorted."""
    root = Path(root)
    if (root / "capture.json").is_file():
        return [root]
    return sorted(p.parent for p in root.rglob("capture.json"))


class CaptureDepthDataset(_DepthBase):
    """Frames with depth from contract capture folders.

    Args:
        root: a capture folder, or a folder searched recursively for captures.
        presets: when given, search ``root/<preset>/<split>`` for each preset.
        split: the split folder name (``train``, ``val``, ``test``): ``root/<preset>/<split>``
            with presets, ``root/<split>`` without them; None searches the folders whole.
        image_size: (W, H) to resize to, or None to keep the stored size.
        augment: a :class:`DepthAugment`, True for the reference one, or None.
        cache: keep resized samples in memory (small images, many epochs).
        max_depth: depths beyond it (metres) are masked out.
        max_frames: use at most this many frames (evenly spread), for quick runs.
        missing_ok: skip search folders that do not exist yet (a dataset still being
            written); :meth:`refresh` picks up what appeared since.
        focal_norm: express depth for this focal length over image width (see
            :class:`_DepthBase`); None: as stored.
        depth_resize: ``"centre"`` or ``"opencv"``, see :func:`resize_pair`.

    Raises:
        FileNotFoundError: when no capture with depth is found.
    """

    def __init__(
        self,
        root: str | Path,
        presets: Sequence[str] | None = None,
        split: str | None = None,
        image_size: Sequence[int] | None = None,
        augment: DepthAugment | bool | None = None,
        cache: bool = False,
        max_depth: float = 10.0,
        max_frames: int | None = None,
        missing_ok: bool = False,
        focal_norm: float | None = None,
        depth_resize: str = "centre",
    ) -> None:
        super().__init__(image_size, augment, cache, max_depth, focal_norm, depth_resize)
        self.root = Path(root)
        if presets:
            self.search = [self.root / p / split if split else self.root / p for p in presets]
        else:
            self.search = [self.root / split if split else self.root]
        self.max_frames = max_frames
        self.missing_ok = missing_ok
        self.items: list[tuple[Any, Any, str]] = []
        self._captures: dict[Path, Any] = {}
        self.refresh()
        if not self.items:
            raise FileNotFoundError(
                f"depth data: no capture frame with depth under {[str(p) for p in self.search]}"
            )

    def refresh(self) -> int:
        """Re-scan the search folders for captures (new ones are added); returns the size."""
        from griha.io import CaptureError, read_capture

        items = []
        for folder in self.search:
            if not folder.exists():
                if self.missing_ok:
                    continue
                raise FileNotFoundError(f"depth data: folder {folder} does not exist")
            for cap_dir in find_captures(folder):
                capture = self._captures.get(cap_dir)
                if capture is None:
                    try:
                        capture = read_capture(cap_dir, check_files=False)
                    except CaptureError:
                        if self.missing_ok:  # still being written: next refresh
                            continue
                        raise
                    self._captures[cap_dir] = capture
                for frame in capture.frames:
                    if frame.depth is not None:
                        name = f"{cap_dir.relative_to(self.root)}/{frame.id}"
                        items.append((capture, frame, name))
        if self.max_frames is not None and len(items) > self.max_frames:
            keep = np.linspace(0, len(items) - 1, self.max_frames).round().astype(int)
            items = [items[i] for i in keep]
        self.items = items
        return len(items)

    def __len__(self) -> int:
        return len(self.items)

    def sample_name(self, index: int) -> str:
        """``<capture folder relative to root>/<frame id>``."""
        return self.items[index][2]

    def _load(self, index: int) -> tuple[NDArray[np.uint8], NDArray[np.float32]]:
        capture, frame, _ = self.items[index]
        return capture.load_image(frame), capture.load_depth(frame)

    def focal_px(self, index: int) -> float:
        """The frame's ``fx`` (pixels of its stored image)."""
        return float(self.items[index][1].intrinsics.fx)


class RGBDFolderDataset(_DepthBase):
    """RGB + uint16-millimetre depth + pose folders (the 7-Scenes layout).

    Args:
        root: the folder with ``frame-NNNNNN.{color.jpg,depth.png,pose.txt}``.
        split: a key of :data:`SEVEN_SCENES_SPLIT` or a (first, end) frame-number range.
        image_size, augment, cache, max_depth, max_frames, focal_norm, depth_resize: as
            :class:`CaptureDepthDataset`.

    Attributes:
        frames: (frame number, colour path) of the selected frames, in order.
        intrinsics: (fx, fy, cx, cy) of the stored images, from ``camera-intrinsics.txt``.
    """

    def __init__(
        self,
        root: str | Path,
        split: str | Sequence[int] = "all",
        image_size: Sequence[int] | None = None,
        augment: DepthAugment | bool | None = None,
        cache: bool = False,
        max_depth: float = 10.0,
        max_frames: int | None = None,
        focal_norm: float | None = None,
        depth_resize: str = "centre",
    ) -> None:
        super().__init__(image_size, augment, cache, max_depth, focal_norm, depth_resize)
        self.root = Path(root)
        if not self.root.is_dir():
            raise FileNotFoundError(f"RGB-D folder {self.root} does not exist")
        if isinstance(split, str):
            if split not in SEVEN_SCENES_SPLIT:
                raise ValueError(
                    f"split: expected one of {sorted(SEVEN_SCENES_SPLIT)} or a frame range, "
                    f"got {split!r}"
                )
            first, end = SEVEN_SCENES_SPLIT[split]
        else:
            first, end = int(split[0]), int(split[1])
        frames = []
        for path in sorted(self.root.iterdir()):
            m = _FRAME_RE.match(path.name)
            if m and first <= int(m.group(1)) < end:
                frames.append((int(m.group(1)), path))
        if not frames:
            raise FileNotFoundError(
                f"{self.root}: no frame-NNNNNN.color.jpg with frame number in [{first}, {end})"
            )
        if max_frames is not None and len(frames) > max_frames:
            keep = np.linspace(0, len(frames) - 1, max_frames).round().astype(int)
            frames = [frames[i] for i in keep]
        self.frames = frames
        self.intrinsics = self._read_intrinsics()

    def _read_intrinsics(self) -> tuple[float, float, float, float] | None:
        path = self.root / "camera-intrinsics.txt"
        if not path.is_file():
            return None
        try:
            k = np.loadtxt(path, dtype=np.float64).reshape(3, 3)
        except ValueError as exc:
            raise ValueError(f"{path}: expected a 3x3 camera matrix ({exc})") from exc
        return float(k[0, 0]), float(k[1, 1]), float(k[0, 2]), float(k[1, 2])

    def __len__(self) -> int:
        return len(self.frames)

    def focal_px(self, index: int) -> float:
        """``fx`` of ``camera-intrinsics.txt`` (pixels of the stored images).

        Raises:
            ValueError: when the folder has no ``camera-intrinsics.txt`` (needed with
                ``focal_norm``).
        """
        if self.intrinsics is None:
            raise ValueError(f"{self.root / 'camera-intrinsics.txt'}: missing; focal_norm needs "
                             "the camera's focal length")
        return self.intrinsics[0]

    def sample_name(self, index: int) -> str:
        """``frame-NNNNNN``."""
        return f"frame-{self.frames[index][0]:06d}"

    def pose(self, index: int) -> NDArray[np.float64]:
        """(4, 4) camera-to-world matrix of a frame (OpenCV camera axes)."""
        path = self.frames[index][1].with_name(f"{self.sample_name(index)}.pose.txt")
        try:
            return np.loadtxt(path, dtype=np.float64).reshape(4, 4)
        except (OSError, ValueError) as exc:
            raise ValueError(f"{path}: expected a 4x4 camera-to-world matrix ({exc})") from exc

    def _load(self, index: int) -> tuple[NDArray[np.uint8], NDArray[np.float32]]:
        import cv2
        from PIL import Image

        colour = self.frames[index][1]
        with Image.open(colour) as im:
            image = np.asarray(im.convert("RGB"))
        depth_path = colour.with_name(f"{self.sample_name(index)}.depth.png")
        raw = cv2.imread(str(depth_path), cv2.IMREAD_UNCHANGED)
        if raw is None or raw.dtype != np.uint16 or raw.ndim != 2:
            raise ValueError(f"{depth_path}: expected a single-channel uint16 PNG (millimetres)")
        depth = np.where(raw == 65535, 0, raw).astype(np.float32) / 1000.0
        return image, depth


class DepthDataModule(LightningDataModule):
    """Train / val / test depth datasets and their loaders.

    Args:
        train, val, test: datasets (test may be None: the val set is then used).
        batch_size: training batch size (evaluation uses the same).
        num_workers: loader worker processes (0 on a shared CPU).
        image_size: (W, H) network input size the datasets resize to (recorded for export).
        train_repeat: times each training dataset is listed, in ``train``'s order (a mixture's
            proportions); None: once each.
        **shared: other values the dataset configs share by interpolation (``root``,
            ``presets``, ``cache``, ``max_frames``, ``depth_resize``); recorded, not used here.
    """

    def __init__(
        self,
        train: Dataset | Sequence[Dataset],
        val: Dataset | Sequence[Dataset],
        test: Dataset | Sequence[Dataset] | None = None,
        batch_size: int = 8,
        num_workers: int = 0,
        image_size: Sequence[int] | None = None,
        train_repeat: Sequence[int] | None = None,
        **shared: Any,
    ) -> None:
        super().__init__()
        self.image_size = None if image_size is None else [int(v) for v in image_size]
        self.shared = shared
        if train_repeat is not None:
            sets = [train] if isinstance(train, Dataset) else list(train)
            if len(train_repeat) != len(sets) or any(int(n) < 1 for n in train_repeat):
                raise ValueError(f"data.train_repeat: expected {len(sets)} counts >= 1 (one per "
                                 f"training dataset), got {list(train_repeat)}")
            train = [d for d, n in zip(sets, train_repeat, strict=True) for _ in range(int(n))]
        self.train_set = _concat(train)
        self.val_set = _concat(val)
        self.test_set = _concat(test) if test is not None else self.val_set
        self.batch_size = int(batch_size)
        self.num_workers = int(num_workers)

    def _loader(self, dataset: Dataset, shuffle: bool) -> DataLoader:
        return DataLoader(
            dataset,
            batch_size=self.batch_size,
            shuffle=shuffle,
            num_workers=self.num_workers,
            drop_last=shuffle and len(dataset) >= self.batch_size,  # type: ignore[arg-type]
            persistent_workers=self.num_workers > 0,
        )

    def train_dataloader(self) -> DataLoader:
        """Shuffled training batches (datasets with ``refresh`` re-scan their folders first)."""
        for ds in getattr(self.train_set, "datasets", [self.train_set]):
            if hasattr(ds, "refresh"):
                ds.refresh()
        return self._loader(self.train_set, shuffle=True)

    def val_dataloader(self) -> DataLoader:
        """Validation batches in order."""
        return self._loader(self.val_set, shuffle=False)

    def test_dataloader(self) -> DataLoader:
        """Test batches in order."""
        return self._loader(self.test_set, shuffle=False)


def _concat(datasets: Dataset | Sequence[Dataset]) -> Dataset:
    if isinstance(datasets, Dataset):
        return datasets
    datasets = list(datasets)
    return datasets[0] if len(datasets) == 1 else ConcatDataset(datasets)
