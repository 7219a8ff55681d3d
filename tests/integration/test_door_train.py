"""Smoke tests of train/door.py (fast_dev_run) for the base config and every configs/exp/door_*."""

from __future__ import annotations

import importlib.util
from pathlib import Path

import cv2
import numpy as np
import pytest
from hydra import compose, initialize_config_dir

from _helpers import write_start_weights

REPO = Path(__file__).resolve().parents[2]
EXPS = sorted(p.stem for p in (REPO / "configs" / "exp").glob("door_*.yaml"))


def _load_train():
    spec = importlib.util.spec_from_file_location("train_door", REPO / "train" / "door.py")
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def make_door_folder(root: Path, n: int = 12) -> Path:
    """Tiny DoorDetect-layout folder: one bright rectangle per image (class i % 4)."""
    (root / "images").mkdir(parents=True)
    (root / "labels").mkdir()
    rng = np.random.default_rng(0)
    for i in range(n):
        w, h = (96, 72) if i % 2 else (72, 96)
        img = rng.integers(0, 60, (h, w, 3), dtype=np.uint8)
        x0, y0 = int(rng.integers(0, w // 2)), int(rng.integers(0, h // 2))
        x1, y1 = x0 + w // 3, y0 + h // 3
        img[y0:y1, x0:x1] = 220
        cv2.imwrite(str(root / "images" / f"im{i:02d}.jpg"), img)
        cx, cy = (x0 + x1) / 2 / w, (y0 + y1) / 2 / h
        (root / "labels" / f"im{i:02d}.txt").write_text(
            f"{i % 4} {cx} {cy} {(x1 - x0) / w} {(y1 - y0) / h}\n")
    return root


def _cfg(tmp_path: Path, exp: str | None, extra=(), capture_root: Path | None = None):
    data = make_door_folder(tmp_path / "doors") if not (tmp_path / "doors").exists() \
        else tmp_path / "doors"
    overrides = [
        f"data.root={data}", f"data.cache_dir={tmp_path / 'cache'}", "data.cache_size=96",
        "data.img_size=64", "data.batch_size=2", "data.val_fraction=0.5",
        f"paths.output_dir={tmp_path / 'out'}", "trainer.fast_dev_run=1",
        "trainer.enable_progress_bar=false", "torch_threads=1",
    ]
    if exp is not None:
        overrides.insert(0, f"+exp={exp}")
    if exp == "door_paper":
        overrides += ["model.net.width=0.0625", "model.net.fc_hidden=16", "model.net.grid=1"]
    else:
        overrides += ["model.net.width=0.25"]
    if exp is not None and "synth" in exp:
        overrides += [f"data.capture_roots=[{capture_root}]"]
    with initialize_config_dir(config_dir=str(REPO / "configs"), version_base="1.3"):
        cfg = compose("train_door", overrides=[*overrides, *extra])
    if cfg.model.get("init_weights"):
        # continued training: start from the tiny network's own weights (also exercises the
        # loading path)
        start = write_start_weights(cfg.model.net, tmp_path / "start.pt")
        with initialize_config_dir(config_dir=str(REPO / "configs"), version_base="1.3"):
            cfg = compose("train_door", overrides=[*overrides, *extra,
                                                   f"model.init_weights={start}"])
    return cfg


@pytest.mark.parametrize("exp", [None, *EXPS])
def test_fast_dev_run(tmp_path, exp, capture_dir):
    metrics = _load_train().run(_cfg(tmp_path, exp, capture_root=capture_dir))
    assert {"test/AP", "test/AP50", "test/AP75", "test/AP50_door"} <= set(metrics)
    assert all(0.0 <= metrics[k] <= 1.0 for k in ("test/AP", "test/AP50"))
    assert (tmp_path / "out" / "run.json").is_file()
    assert (tmp_path / "out" / "curve.csv").is_file()


def test_exports_bundle_that_the_predictor_loads(tmp_path):
    from griha.models.door_infer import DoorPredictor

    _load_train().run(_cfg(tmp_path, "door_doordetect_cpu"))
    weights = tmp_path / "out" / "door.pt"
    pred = DoorPredictor.from_weights(weights)
    assert pred.img_size == 64 and pred.meta["seed"] == 0
    images = [np.zeros((50, 80, 3), np.uint8), np.full((120, 60, 3), 200, np.uint8)]
    out = pred.predict(images, score_threshold=0.0)
    assert len(out) == 2
    for dets, img in zip(out, images, strict=True):
        for d in dets:
            u0, v0, u1, v1 = d["box"]
            assert 0 <= u0 <= u1 <= img.shape[1] and 0 <= v0 <= v1 <= img.shape[0]
            assert d["class"] in ("door", "handle", "cabinet door", "refrigerator door")
            assert 0.0 <= d["score"] <= 1.0


def test_same_seed_same_loss(tmp_path):
    train = _load_train()
    losses = []
    for k in range(2):
        cfg = _cfg(tmp_path, None, [f"paths.output_dir={tmp_path / f'o{k}'}",
                                    "trainer.fast_dev_run=2", "logger=none",
                                    "callbacks=none"])
        losses.append(train.run(cfg)["train/loss"])
    assert losses[0] == losses[1]
