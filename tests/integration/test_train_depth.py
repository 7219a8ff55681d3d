"""Smoke tests of train/depth.py (fast_dev_run per experiment), determinism, `griha depth`."""

import importlib.util
import json

import numpy as np
import pytest
import torch
from hydra import compose, initialize_config_dir
from omegaconf import open_dict
from PIL import Image

from _helpers import REPO_ROOT, make_capture_dict, write_capture_folder

CONFIGS = REPO_ROOT / "configs"
EXPERIMENTS = sorted(p.stem for p in (CONFIGS / "exp").glob("depth_*.yaml"))
TINY = ["data.image_size=[64,48]", "data.batch_size=2", "data.num_workers=0",
        "trainer.accelerator=cpu", "trainer.precision=32-true", "++trainer.max_time=null",
        "trainer.val_check_interval=1.0"]


def _train_module():
    spec = importlib.util.spec_from_file_location("train_depth", REPO_ROOT / "train" / "depth.py")
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


@pytest.fixture(scope="module")
def data_roots(tmp_path_factory):
    import cv2

    base = tmp_path_factory.mktemp("depthdata")
    synth = base / "synth"
    for preset in ("classrooms", "labs", "offices"):
        for split in ("train", "val", "test"):
            write_capture_folder(synth / preset / split / "floor-000",
                                 make_capture_dict({"r1": 3}, door_rooms=()))
    kitchen = base / "kitchen"
    kitchen.mkdir()
    rng = np.random.default_rng(0)
    for n in (0, 2, 4, 400, 402, 480, 482):
        Image.fromarray(rng.integers(0, 255, (48, 64, 3), dtype=np.uint8)).save(
            kitchen / f"frame-{n:06d}.color.jpg")
        cv2.imwrite(str(kitchen / f"frame-{n:06d}.depth.png"), np.full((48, 64), 1800, np.uint16))
        np.savetxt(kitchen / f"frame-{n:06d}.pose.txt", np.eye(4))
    np.savetxt(kitchen / "camera-intrinsics.txt", [[58.5, 0, 32], [0, 58.5, 24], [0, 0, 1]])
    return {"synth": synth, "kitchen": kitchen}


def _cfg(tmp_path, data_roots, overrides):
    with initialize_config_dir(config_dir=str(CONFIGS), version_base="1.3"):
        cfg = compose("train_depth", overrides=[
            f"paths.root_dir={REPO_ROOT}", f"paths.output_dir={tmp_path / 'run'}", *overrides])
    with open_dict(cfg):
        if "rgbd_root" in cfg.data:  # synthetic and real frames together
            cfg.data.root = str(data_roots["synth"])
            cfg.data.train_root = str(data_roots["synth"])
            cfg.data.rgbd_root = str(data_roots["kitchen"])
        else:
            kind = "kitchen" if "RGBDFolder" in cfg.data.train._target_ else "synth"
            cfg.data.root = str(data_roots[kind])
    return cfg


def _tiny_weights(path, encoder="mobilenet_v3_large", width=0.25):
    from griha.models.depth_infer import export_weights
    from griha.models.losses.depth import DepthNormalisation
    from griha.models.nets.densedepth import DenseDepth

    torch.manual_seed(1)
    return export_weights(DenseDepth(encoder, width), path,
                          normalisation=DepthNormalisation(), image_size=[64, 48])


def test_one_step_run_writes_record_logs_checkpoint_and_weights(tmp_path, data_roots):
    cfg = _cfg(tmp_path, data_roots, [
        "+exp=depth_synth_cpu", "trainer.max_epochs=1", "trainer.limit_train_batches=1",
        "trainer.limit_val_batches=1", "trainer.limit_test_batches=1", *TINY])
    metrics = _train_module().run(cfg)
    assert np.isfinite(metrics["train/loss"]) and "test/delta1" in metrics
    out = tmp_path / "run"
    record = json.loads((out / "run.json").read_text())
    assert record["seed"] == 42 and record["commit"] and "metrics" in record
    assert (out / "config.yaml").is_file()
    events = list((out / "tensorboard").rglob("events.out.tfevents.*"))
    assert events
    from tensorboard.backend.event_processing.event_accumulator import EventAccumulator

    acc = EventAccumulator(str(events[0].parent))
    acc.Reload()
    assert "val/rgb_gt_pred" in acc.Tags()["images"]
    assert "val/abs_rel" in acc.Tags()["scalars"]
    assert list((out / "checkpoints").glob("best-*.ckpt"))
    from griha.models.depth_infer import DepthPredictor

    pred = DepthPredictor.from_weights(out / "weights" / "depth.pt")
    assert pred.predict([np.zeros((48, 64, 3), np.uint8)])[0].shape == (48, 64)


@pytest.mark.parametrize("exp", [None, *EXPERIMENTS])
def test_every_experiment_fast_dev_run(tmp_path, data_roots, exp):
    extra = []
    if exp in ("depth_finetune_7scenes", "depth_mixed_cpu", "depth_mixed_cpu_ema",
               "depth_large_cpu_ema", "depth_large_cpu_ema_real", "depth_focal_cpu_ema"):
        # they start from weights
        extra += [f"model.init_weights={_tiny_weights(tmp_path / 'init.pt')}"]
    cfg = _cfg(tmp_path, data_roots, [
        *([f"+exp={exp}"] if exp else []), "trainer.fast_dev_run=true", "logger=none",
        "callbacks=none", "export_weights=false", *TINY, *extra])
    metrics = _train_module().run(cfg)
    assert np.isfinite(metrics["train/loss"])


def test_finetune_starts_from_the_given_weights(tmp_path, data_roots):
    from hydra.utils import instantiate

    init = _tiny_weights(tmp_path / "init.pt")
    cfg = _cfg(tmp_path, data_roots, ["+exp=depth_finetune_7scenes", f"model.init_weights={init}"])
    model = instantiate(cfg.model)
    blob = torch.load(init, weights_only=True)
    assert torch.equal(model.net.encoder[0][0].weight.half(),
                       blob["state_dict"]["encoder.0.0.weight"])


def test_two_runs_with_one_seed_give_the_same_loss(tmp_path, data_roots):
    common = ["+exp=depth_synth_cpu", "trainer.max_steps=2", "trainer.limit_val_batches=0",
              "test=false", "export_weights=false", "logger=none", "callbacks=none", *TINY]
    losses = []
    for i, seed in enumerate((7, 7, 8)):
        cfg = _cfg(tmp_path / str(i), data_roots, [*common, f"seed={seed}"])
        metrics = _train_module().run(cfg)
        assert metrics["global_step"] == 2
        losses.append(metrics["train/loss_step"])
    assert losses[0] == losses[1]
    assert losses[0] != losses[2]


def test_griha_depth_command_writes_contract_pngs(tmp_path):
    from griha.cli import main
    from griha.io import read_depth_png

    weights = _tiny_weights(tmp_path / "w.pt")
    images = []
    for name, size in (("a.jpg", (64, 48)), ("b.png", (40, 30))):
        Image.fromarray(np.full((size[1], size[0], 3), 90, np.uint8)).save(tmp_path / name)
        images.append(str(tmp_path / name))
    out = tmp_path / "out"
    assert main(["depth", *images, "--out", str(out), "--weights", str(weights)]) == 0
    depth = read_depth_png(out / "a.png")
    assert depth.shape == (48, 64) and 0.1 <= depth.min() <= depth.max() <= 10.0
    assert read_depth_png(out / "b.png").shape == (30, 40)
    assert np.asarray(Image.open(out / "a.preview.png")).shape == (48, 64, 3)
    # never overwrite an input: writing b.png's depth over b.png is refused
    assert main(["depth", str(tmp_path / "b.png"), "--out", str(tmp_path),
                 "--weights", str(weights)]) == 1
    assert main(["depth", str(tmp_path / "missing.jpg"), "--out", str(out),
                 "--weights", str(weights)]) == 1


def test_mixed_data_repeats_the_real_frames_next_to_the_synthetic_ones(tmp_path, data_roots):
    from hydra.utils import instantiate

    cfg = _cfg(tmp_path, data_roots, ["+exp=depth_mixed_cpu", *TINY])
    dm = instantiate(cfg.data)
    synth, *real = dm.train_set.datasets
    assert len(real) == 4 and all(type(d).__name__ == "RGBDFolderDataset" for d in real)
    assert len(real[0]) == 3  # the kitchen fixture's frames 0, 2, 4 (train: 0-399)
    assert len(dm.train_set) == len(synth) + 4 * 3
    assert [type(d).__name__ for d in dm.val_set.datasets] == ["CaptureDepthDataset",
                                                              "RGBDFolderDataset"]
    assert all(d is real[0] for d in real)  # one dataset listed four times: one cache
    more = instantiate(_cfg(tmp_path, data_roots, ["+exp=depth_large_cpu_ema_real", *TINY]).data)
    assert len(more.train_set) == len(synth) + 14 * 3
    from hydra.errors import InstantiationException

    with pytest.raises(InstantiationException, match="data.train_repeat: expected 2 counts"):
        instantiate(_cfg(tmp_path, data_roots, ["+exp=depth_mixed_cpu", "data.train_repeat=[4]",
                                                *TINY]).data)


def test_weight_average_run_exports_the_averaged_weights(tmp_path, data_roots):
    """callbacks=ema (depth_mixed_cpu_ema): two steps, then the exported weights are the
    average of the start and the steps (decay 0.998: nearly the start), not the last step."""
    init = tmp_path / "init.pt"
    _tiny_weights(init)
    cfg = _cfg(tmp_path, data_roots, [
        "+exp=depth_mixed_cpu_ema", f"model.init_weights={init}", "trainer.max_epochs=1",
        "trainer.limit_train_batches=2", "trainer.limit_val_batches=1",
        "trainer.limit_test_batches=1", "model.optimizer.lr=1e-2", "~callbacks.lr_monitor",
        "logger=none", *TINY])
    _train_module().run(cfg)
    start = torch.load(init, weights_only=False)["state_dict"]
    out = torch.load(tmp_path / "run" / "weights" / "depth.pt", weights_only=False)
    last = torch.load(tmp_path / "run" / "checkpoints" / "last.ckpt", weights_only=False)
    key = next(k for k in start if k.endswith("weight") and start[k].ndim == 4)
    exported = out["state_dict"][key].float()
    current = last["current_model_state"]["net." + key].float()
    assert (exported - start[key].float()).abs().max() < (current - start[key].float()).abs().max()
