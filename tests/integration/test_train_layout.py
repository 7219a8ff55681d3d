"""Smoke tests of train/layout.py (fast_dev_run per experiment) and determinism."""

import importlib.util

import pytest
import torch
from hydra import compose, initialize_config_dir

from griha.data.layout_box import write_box_capture

from _helpers import REPO_ROOT, write_start_weights

CONFIGS = REPO_ROOT / "configs"
EXPERIMENTS = sorted(p.stem for p in (CONFIGS / "exp").glob("layout_*.yaml"))
TINY = ["data.input_size=[32,48]", "data.batch_size=2", "data.num_workers=0",
        "model.net.width_mult=0.03125", "model.net.head_hidden=16",
        "trainer.accelerator=cpu", "trainer.devices=1", "trainer.precision=32-true",
        "++trainer.max_time=null"]


def _train_module():
    spec = importlib.util.spec_from_file_location("train_layout", REPO_ROOT / "train" / "layout.py")
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


@pytest.fixture(scope="module")
def synth_root(tmp_path_factory):
    base = tmp_path_factory.mktemp("layoutdata") / "synth"
    for i, split in enumerate(("train", "val", "test")):
        write_box_capture(base / "offices" / split / "floor-000", n_frames=4, size=(48, 64),
                          seed=i)
    return base


def _cfg(tmp_path, synth_root, overrides):
    with initialize_config_dir(config_dir=str(CONFIGS), version_base="1.3"):
        return compose("train_layout", overrides=[
            f"paths.root_dir={REPO_ROOT}", f"paths.output_dir={tmp_path / 'run'}",
            f"data.roots=[{synth_root}/*]", *overrides])


@pytest.mark.parametrize("exp", [None, *EXPERIMENTS])
def test_fast_dev_run(tmp_path, synth_root, exp):
    overrides = ([f"+exp={exp}"] if exp else []) + TINY + ["trainer.fast_dev_run=true"]
    cfg = _cfg(tmp_path, synth_root, overrides)
    if cfg.data.get("train_clutter"):
        # the box captures are not the synthetic world's (no synth.json clutter level); the
        # filter itself: tests/data/test_layout_datamodule.py
        overrides = [*overrides, "data.train_clutter=null"]
        cfg = _cfg(tmp_path, synth_root, overrides)
    if cfg.data.get("depth_input") == "capture":
        # the box captures have no depth files; the depth network's maps take their place
        # (reading the files: tests/data/test_layout_datamodule.py)
        overrides = [*overrides, "data.depth_input=model"]
        cfg = _cfg(tmp_path, synth_root, overrides)
    if cfg.model.get("init_weights"):
        # continued training: start from the tiny network's own weights (also exercises the
        # loading path)
        start = write_start_weights(cfg.model.net, tmp_path / "start.pt")
        cfg = _cfg(tmp_path, synth_root, [*overrides, f"model.init_weights={start}"])
    metrics = _train_module().run(cfg)
    assert "test/pixel_error" in metrics and 0.0 <= metrics["test/pixel_error"] <= 1.0
    weights = tmp_path / "run" / "weights" / "layout.pt"
    state = torch.load(weights, map_location="cpu", weights_only=False)
    assert all(v.dtype == torch.float16 for v in state["state_dict"].values())
    assert (tmp_path / "run" / "run.json").is_file()


def test_init_weights_must_fit_the_network(tmp_path, synth_root):
    from hydra.utils import instantiate

    cfg = _cfg(tmp_path, synth_root, TINY)
    other = instantiate(cfg.model.net, width_mult=0.0625)
    torch.save({"state_dict": other.state_dict()}, tmp_path / "other.pt")
    cfg = _cfg(tmp_path, synth_root, [*TINY, f"model.init_weights={tmp_path / 'other.pt'}"])
    with pytest.raises(Exception, match="does not fit this network"):  # Hydra wraps the ValueError
        instantiate(cfg.model)


def test_rgb_weights_start_a_depth_input_network(tmp_path, synth_root):
    """init_weights of an RGB network into a 4-channel one: the depth channel starts at 0."""
    from hydra.utils import instantiate

    cfg = _cfg(tmp_path, synth_root, TINY)
    rgb = instantiate(cfg.model.net)
    torch.save({"state_dict": rgb.state_dict()}, tmp_path / "rgb.pt")
    cfg = _cfg(tmp_path, synth_root, [*TINY, "model.net.in_channels=4",
                                      f"model.init_weights={tmp_path / 'rgb.pt'}"])
    w = instantiate(cfg.model).net.encoder[0][0].weight
    assert w.shape[1] == 4 and not w[:, 3].any()
    assert torch.equal(w[:, :3], rgb.encoder[0][0].weight)


def test_two_step_runs_are_deterministic(tmp_path, synth_root):
    overrides = TINY + ["trainer.max_steps=2", "trainer.max_epochs=1",
                        "trainer.limit_val_batches=0", "test=false", "callbacks=none",
                        "export_weights=false"]
    losses = []
    for k in range(2):
        m = _train_module().run(_cfg(tmp_path / str(k), synth_root, overrides))
        losses.append(m["train/loss"])
    assert losses[0] == losses[1]


def test_export_of_a_run_stopped_before_its_own_export(tmp_path, synth_root):
    """train/export_layout.py rebuilds the network from the run's config.yaml and writes the
    checkpoint's weights in the bundled format; it never overwrites a file."""
    overrides = TINY + ["trainer.max_steps=2", "trainer.max_epochs=1", "test=false",
                        "export_weights=false"]
    _train_module().run(_cfg(tmp_path, synth_root, overrides))
    run = tmp_path / "run"
    assert not (run / "weights" / "layout.pt").exists()
    spec = importlib.util.spec_from_file_location("export_layout",
                                                  REPO_ROOT / "train" / "export_layout.py")
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    out = module.export_run(run, "last")
    blob = torch.load(out, map_location="cpu", weights_only=False)
    ckpt = torch.load(run / "checkpoints" / "last.ckpt", map_location="cpu", weights_only=False)
    for k, v in blob["state_dict"].items():
        assert v.dtype == torch.float16
        assert torch.equal(v, ckpt["state_dict"][f"net.{k}"].to(torch.float16))
    assert blob["input_size"] == [32, 48] and blob["meta"]["global_step"] == 2
    from griha.models.layout_infer import LayoutPredictor

    assert LayoutPredictor.from_weights(out).input_size == (32, 48)
    with pytest.raises(SystemExit, match="exists"):
        module.export_run(run, "last")
    # latest.ckpt: the latest validation's weights, kept whether or not they were the best
    latest = module.export_run(run, "latest", tmp_path / "latest.pt")
    assert torch.load(latest, weights_only=False)["meta"]["global_step"] == 2


def test_a_run_resumes_from_its_own_checkpoint(tmp_path, synth_root):
    """``ckpt_path=`` continues a run: its checkpoints hold the Hydra config, which torch's
    default ``weights_only`` loading refused."""
    overrides = TINY + ["trainer.max_epochs=1", "test=false", "export_weights=false"]
    _train_module().run(_cfg(tmp_path / "a", synth_root, [*overrides, "trainer.max_steps=2"]))
    last = tmp_path / "a" / "run" / "checkpoints" / "last.ckpt"
    assert torch.load(last, map_location="cpu", weights_only=False)["global_step"] == 2
    _train_module().run(_cfg(tmp_path / "b", synth_root, [*overrides, "trainer.max_steps=4",
                                                          "trainer.max_epochs=3",
                                                          f"ckpt_path={last}"]))
    resumed = tmp_path / "b" / "run" / "checkpoints" / "last.ckpt"
    assert torch.load(resumed, map_location="cpu", weights_only=False)["global_step"] == 4
