"""Dataset writer: splits by floor, YOLO and COCO exports, the Hydra entry point."""

from __future__ import annotations

import importlib.util
import json
from pathlib import Path

import numpy as np
from hydra import compose, initialize_config_dir

from griha.io import read_capture
from griha.synth.dataset import DatasetSpec, floor_seed, make_dataset

REPO = Path(__file__).resolve().parents[2]


def test_floor_seeds_are_stable_and_distinct():
    seeds = {floor_seed(0, p, s, i) for p in ("offices", "labs") for s in ("train", "val", "test")
             for i in range(5)}
    assert len(seeds) == 30
    assert floor_seed(0, "offices", "val", 3) == floor_seed(0, "offices", "val", 3)


def test_make_dataset_exports(tmp_path):
    spec = DatasetSpec(preset="offices", root=tmp_path, seed=1,
                       floors={"train": 1, "val": 1}, views_per_corner={"train": 2},
                       width=64, height=48, preset_overrides={"n_rooms": [3, 3]})
    manifest = make_dataset(spec)
    root = tmp_path / "offices"
    train = read_capture(root / "train" / "offices-train-0000")
    val = read_capture(root / "val" / "offices-val-0000")
    assert len(train.rooms) == 3 and len(val.rooms) == 3
    # Two photos per corner in train, one in val.
    assert len(train.frames_of(train.rooms[0], "corner")) == 8
    assert len(val.frames_of(val.rooms[0], "corner")) == 4
    assert manifest["splits"]["train"]["frames"] == len(train.frames)
    # YOLO: one label file per image, one line per door box, normalised.
    n_boxes = 0
    for f in train.frames:
        lines = (train.root / "labels" / f"{Path(f.image).stem}.txt").read_text().splitlines()
        assert len(lines) == len(f.doors)
        for line in lines:
            cls, *vals = line.split()
            assert cls == "0" and all(0.0 <= float(v) <= 1.0 for v in vals)
        n_boxes += len(lines)
    # COCO: loads with pycocotools, boxes match the capture.
    from pycocotools.coco import COCO

    coco = COCO(str(root / "train" / "doors_coco.json"))
    assert len(coco.getImgIds()) == len(train.frames)
    assert len(coco.getAnnIds()) == n_boxes == manifest["splits"]["train"]["door_boxes"]
    first = coco.loadImgs(1)[0]
    assert (root / "train" / first["file_name"]).is_file()
    yolo = (root / "train" / "yolo.txt").read_text().split()
    assert len(yolo) == len(train.frames) and all(Path(p).is_file() for p in yolo)
    assert "train: train/yolo.txt" in (root / "doors_yolo.yaml").read_text()
    # A second run keeps the floors (resumable) and gives the same manifest.
    before = (root / "train" / "offices-train-0000" / "capture.json").stat().st_mtime_ns
    assert make_dataset(spec) == manifest
    assert (root / "train" / "offices-train-0000" / "capture.json").stat().st_mtime_ns == before
    # A floor that an earlier renderer drew is drawn again (the kept one is left alone).
    from griha.synth.provenance import describe, is_current, renderer_fingerprint

    stale = root / "val" / "offices-val-0000"
    record = json.loads((stale / "synth.json").read_text())
    assert record["renderer"] == renderer_fingerprint() and is_current(stale)
    record["renderer"] = "0123456789ab"
    (stale / "synth.json").write_text(json.dumps(record))
    assert not is_current(stale)
    assert "1 of 2 captures are not by this checkout's renderer" in describe(
        [stale, root / "train" / "offices-train-0000"])
    assert make_dataset(spec) == manifest
    assert is_current(stale)
    assert (root / "train" / "offices-train-0000" / "capture.json").stat().st_mtime_ns == before


def test_hydra_entry_point(tmp_path):
    spec = importlib.util.spec_from_file_location("make_synthetic", REPO / "data/make_synthetic.py")
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    with initialize_config_dir(config_dir=str(REPO / "configs"), version_base="1.3"):
        cfg = compose("make_synthetic", overrides=[
            "+preset=offices", f"out_root={tmp_path}", "width=64", "height=48", "floors.train=1",
            "floors.val=0", "floors.test=1", "+preset.overrides.n_rooms=[2,2]", "clutter=none"])
    counts = module.run(cfg)
    assert counts["train/frames"] == 2 * (4 * 2 + 1) and counts["test/frames"] == 2 * 5
    manifest = json.loads((tmp_path / "offices" / "manifest.json").read_text())
    assert set(manifest["splits"]) == {"train", "val", "test"}
    assert np.isin(manifest["splits"]["test"]["floors"], ["offices-test-0000"]).all()
    assert (tmp_path / "offices" / "run.json").is_file()
