"""Whole synthetic datasets: many floors per preset, split by floor, with detector exports.

Layout on disk (``root`` is ``data/generated/synth`` by default)::

    <root>/<preset>/<split>/<floor_id>/        one capture folder per floor (griha synth)
        capture.json images/ depth/ layout/ ground_truth.json synth.json
        preview.png                            contact sheet (RGB | depth | layout)
        labels/fNNNN.txt                       YOLO door labels of images/fNNNN.jpg
    <root>/<preset>/<split>/doors_coco.json    COCO door boxes of the split
    <root>/<preset>/<split>/yolo.txt           YOLO image list of the split (absolute paths)
    <root>/<preset>/<split>/index.csv          one row per photo: floor, frame, room, kind,
                                               image, depth, layout, number of door boxes
    <root>/<preset>/doors_yolo.yaml            YOLO dataset file (train/val/test lists)
    <root>/<preset>/manifest.json              options, seeds, floors and counts per split

Depth training pairs are the captures themselves: every frame's ``image`` and ``depth``
(exact Z depth, uint16 mm) — see ``index.csv``. Layout targets (boundary and corner maps, LSUN
room type) are derived from the exact ``layout/`` label maps by ``griha.data.layout_targets``.

Splits are by floor: a floor belongs to exactly one split. A floor's seed is drawn from
``(seed, preset, split, index)``, so every floor is reproducible on its own and adding floors to
one split leaves the others unchanged. An existing complete floor is kept (resumable runs)
unless ``overwrite`` is set or an earlier renderer drew it (:mod:`griha.synth.provenance`).
"""

from __future__ import annotations

import csv
import json
import shutil
import zlib
from collections.abc import Callable
from dataclasses import dataclass, field, replace
from pathlib import Path

import numpy as np

from griha.io import CaptureError, read_capture
from griha.synth.capture import SynthOptions, synthesize_capture
from griha.synth.poses import PoseNoise
from griha.synth.presets import PRESETS
from griha.synth.provenance import is_current

__all__ = ["DatasetSpec", "floor_seed", "make_dataset", "export_yolo", "export_coco"]

SPLIT_IDS = {"train": 0, "val": 1, "test": 2}


@dataclass
class DatasetSpec:
    """What :func:`make_dataset` writes for one preset.

    Attributes:
        preset: preset name.
        root: dataset root (the preset folder is created below it).
        seed: master seed.
        floors: floors per split, e.g. ``{"train": 20, "val": 4, "test": 4}``.
        views_per_corner: corner photos per corner per split (more for training sets).
        width, height: image size.
        clutter: clutter level or None (the preset's default).
        l_shaped: probability of L-shaped rooms or None (the preset's).
        pose_noise: apply the ARCore-like drift model.
        device: device profile or None (drawn per floor).
        preset_overrides: fields of :class:`~griha.synth.presets.Preset` to replace.
        overwrite: regenerate floors that already exist.
        preview: write ``preview.png`` (contact sheet RGB | depth | layout of the first
            photos) into every capture folder.
    """

    preset: str
    root: Path
    seed: int = 0
    floors: dict[str, int] = field(default_factory=lambda: {"train": 20, "val": 4, "test": 4})
    views_per_corner: dict[str, int] = field(default_factory=lambda: {"train": 1})
    width: int = 320
    height: int = 240
    clutter: str | None = None
    l_shaped: float | None = None
    pose_noise: bool = True
    device: str | None = None
    preset_overrides: dict = field(default_factory=dict)
    overwrite: bool = False
    preview: bool = True


def floor_seed(seed: int, preset: str, split: str, index: int) -> int:
    """The seed of one floor, from the master seed, preset, split and index (63 bits)."""
    names = sorted(PRESETS)
    pid = names.index(preset) if preset in names else zlib.crc32(preset.encode()) % 1000 + 10
    sid = SPLIT_IDS.get(split, 3)
    state = np.random.SeedSequence([int(seed), pid, sid, int(index)]).generate_state(2, np.uint32)
    return int((int(state[0]) << 31) ^ int(state[1])) & ((1 << 63) - 1)


def _complete(folder: Path) -> bool:
    try:
        read_capture(folder, check_files=False)
    except CaptureError:
        return False
    return (folder / "labels").is_dir()


def export_yolo(capture_dir: Path) -> int:
    """Write ``labels/<image stem>.txt`` (class 0 door, normalised ``cx cy w h``) per frame.

    Returns:
        The number of boxes written.
    """
    cap = read_capture(capture_dir, check_files=False)
    labels = Path(capture_dir) / "labels"
    labels.mkdir(exist_ok=True)
    n = 0
    for f in cap.frames:
        K = f.intrinsics
        lines = []
        for u0, v0, u1, v1 in f.doors or ():
            lines.append(f"0 {(u0 + u1) / 2 / K.width:.6f} {(v0 + v1) / 2 / K.height:.6f} "
                         f"{(u1 - u0) / K.width:.6f} {(v1 - v0) / K.height:.6f}")
            n += 1
        (labels / (Path(f.image).stem + ".txt")).write_text("".join(s + "\n" for s in lines))
    return n


def export_coco(split_dir: Path, capture_dirs: list[Path]) -> dict:
    """Write ``doors_coco.json`` for the captures of one split (file names relative to it).

    Returns:
        The COCO dictionary (``images``, ``annotations``, ``categories``).
    """
    images, annotations = [], []
    for capture_dir in capture_dirs:
        cap = read_capture(capture_dir, check_files=False)
        for f in cap.frames:
            image_id = len(images) + 1
            rel = (Path(capture_dir).relative_to(split_dir) / f.image).as_posix()
            images.append({"id": image_id, "file_name": rel, "width": f.intrinsics.width,
                           "height": f.intrinsics.height, "room": f.room, "kind": f.kind})
            for u0, v0, u1, v1 in f.doors or ():
                w, h = u1 - u0, v1 - v0
                annotations.append({"id": len(annotations) + 1, "image_id": image_id,
                                    "category_id": 1, "bbox": [u0, v0, w, h], "area": w * h,
                                    "iscrowd": 0})  # fmt: skip
    coco = {"info": {"description": "griha synthetic doors"}, "images": images,
            "annotations": annotations, "categories": [{"id": 1, "name": "door"}]}
    (split_dir / "doors_coco.json").write_text(json.dumps(coco) + "\n", encoding="utf-8")
    return coco


def _index_rows(split_dir: Path, capture_dir: Path) -> list[list]:
    cap = read_capture(capture_dir, check_files=False)
    base = capture_dir.relative_to(split_dir).as_posix()
    return [[capture_dir.name, f.id, f.room, f.kind, f"{base}/{f.image}",
             f"{base}/{f.depth}" if f.depth else "", f"{base}/{f.layout}" if f.layout else "",
             len(f.doors or ())] for f in cap.frames]  # fmt: skip


def make_dataset(spec: DatasetSpec, progress: Callable | None = None) -> dict:
    """Write the floors of every split of one preset, then the exports.

    Args:
        spec: what to write.
        progress: optional ``progress(split, floor_index, n_floors, floor_id, skipped)``.

    Returns:
        The manifest (also written as ``manifest.json``).
    """
    from griha.synth.presets import get_preset

    preset = get_preset(spec.preset)
    if spec.preset_overrides:
        preset = replace(preset, **{k: tuple(v) if isinstance(v, list) else v
                                    for k, v in spec.preset_overrides.items()})  # fmt: skip
    preset_dir = Path(spec.root) / spec.preset
    manifest = {"preset": spec.preset, "seed": spec.seed, "width": spec.width,
                "height": spec.height, "splits": {}}  # fmt: skip
    for split, n_floors in spec.floors.items():
        split_dir = preset_dir / split
        split_dir.mkdir(parents=True, exist_ok=True)
        dirs = []
        vpc = int(spec.views_per_corner.get(split, 1))
        for i in range(int(n_floors)):
            fid = f"{spec.preset}-{split}-{i:04d}"
            folder = split_dir / fid
            seed_i = floor_seed(spec.seed, spec.preset, split, i)
            # kept only when complete and drawn by this checkout's renderer
            skipped = (folder.is_dir() and _complete(folder) and is_current(folder)
                       and not spec.overwrite)
            if not skipped:
                if folder.exists():
                    shutil.rmtree(folder)
                options = SynthOptions(
                    preset=preset, seed=seed_i, clutter=spec.clutter, device=spec.device,
                    width=spec.width, height=spec.height,
                    pose_noise=PoseNoise(enabled=spec.pose_noise), views_per_corner=vpc,
                    l_shaped=spec.l_shaped,
                )  # fmt: skip
                capture = synthesize_capture(folder, options)
                export_yolo(folder)
                if spec.preview:
                    from griha.synth.preview import write_contact_sheet

                    write_contact_sheet(capture, folder / "preview.png", max_rows=6,
                                        max_width=480)
            dirs.append(folder)
            if progress is not None:
                progress(split, i + 1, int(n_floors), fid, skipped)
        coco = export_coco(split_dir, dirs)
        rows = []
        for folder in dirs:
            rows += _index_rows(split_dir, folder)
        with open(split_dir / "index.csv", "w", newline="", encoding="utf-8") as fh:
            w = csv.writer(fh)
            w.writerow(["floor", "frame", "room", "kind", "image", "depth", "layout", "doors"])
            w.writerows(rows)
        (split_dir / "yolo.txt").write_text(
            "".join(f"{(split_dir / r[4]).resolve()}\n" for r in rows), encoding="utf-8")
        manifest["splits"][split] = {
            "floors": [d.name for d in dirs], "floor_seeds": [floor_seed(spec.seed, spec.preset,
                                                                         split, i)
                                                              for i in range(len(dirs))],
            "frames": len(rows), "door_boxes": len(coco["annotations"]),
            "views_per_corner": vpc,
        }  # fmt: skip
    yaml_lines = [f"path: {preset_dir.resolve()}"]
    for split in spec.floors:
        yaml_lines.append(f"{split}: {split}/yolo.txt")
    yaml_lines += ["names:", "  0: door"]
    (preset_dir / "doors_yolo.yaml").write_text("\n".join(yaml_lines) + "\n", encoding="utf-8")
    (preset_dir / "manifest.json").write_text(json.dumps(manifest, indent=1) + "\n",
                                              encoding="utf-8")
    return manifest
