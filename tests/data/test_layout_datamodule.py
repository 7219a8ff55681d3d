"""LayoutDataModule's training-capture filter by the synthetic world's clutter level."""

import json

import numpy as np
import pytest
import torch

from griha.data.layout import LayoutDataModule, synth_clutter
from griha.data.layout_box import write_box_capture


def _capture(path, clutter, seed):
    write_box_capture(path, n_frames=3, size=(24, 32), seed=seed)
    if clutter is not None:
        (path / "synth.json").write_text(json.dumps({"options": {"clutter": clutter}}))
    return path


def test_train_clutter_keeps_the_named_levels_in_training_only(tmp_path):
    root = tmp_path / "synth" / "offices"
    for i, clutter in enumerate(("none", "light", "heavy")):
        _capture(root / "train" / f"f{i}", clutter, i)
        _capture(root / "val" / f"f{i}", clutter, 10 + i)
    kw = dict(roots=[str(tmp_path / "synth" / "*")], input_size=(24, 32), cache=False)
    dm = LayoutDataModule(train_clutter=["light", "heavy"], **kw)
    train, val = dm._dataset("train", None), dm._dataset("val", None)
    assert {cap.root.name for cap, _ in train.items} == {"f1", "f2"}
    assert len(train) == 6 and len(val) == 9  # 3 frames per capture; val keeps every level
    assert len(LayoutDataModule(**kw)._dataset("train", None)) == 9
    with pytest.raises(FileNotFoundError, match=r"\['tidy'\] \(data.train_clutter\)"):
        LayoutDataModule(train_clutter=["tidy"], **kw)._dataset("train", None)
    assert synth_clutter(root / "train" / "f1") == "light"


def test_synth_clutter_names_the_file_it_lacks(tmp_path):
    cap = _capture(tmp_path / "c", None, 0)
    with pytest.raises(ValueError, match=r"c/synth.json: missing"):
        synth_clutter(cap)
    (cap / "synth.json").write_text(json.dumps({"generator": "x"}))
    with pytest.raises(ValueError, match=r"c/synth.json: no options.clutter"):
        synth_clutter(cap)


def test_depth_input_adds_the_depth_networks_channel(tmp_path):
    from griha.data.layout import LayoutDataset, find_captures

    _capture(tmp_path / "offices" / "train" / "f0", None, 0)
    caps = find_captures([str(tmp_path / "offices")], "train")
    rgb = LayoutDataset(caps, input_size=(24, 32))[0]
    rgbd = LayoutDataset(caps, input_size=(24, 32), depth_input="model")[0]
    assert rgb["image"].shape == (3, 24, 32) and rgbd["image"].shape == (4, 24, 32)
    assert torch.equal(rgbd["image"][:3], rgb["image"])
    assert rgbd["image"][3].abs().max() > 0  # the depth network sees the box's geometry
    with pytest.raises(ValueError, match=r"capture.json: frame '.*' has no depth file"):
        LayoutDataset(caps, input_size=(24, 32), depth_input="capture")[0]
    with pytest.raises(ValueError, match="data.depth_input"):
        LayoutDataset(caps, depth_input="lidar")


def test_depth_input_capture_reads_the_frames_depth_files(tmp_path):
    from PIL import Image

    from griha.data.layout import LayoutDataset, depth_channel, find_captures

    cap = _capture(tmp_path / "offices" / "train" / "f0", None, 0)
    data = json.loads((cap / "capture.json").read_text())
    (cap / "depth").mkdir()
    mm = np.tile(np.linspace(1000, 4000, 32).astype(np.uint16), (24, 1))  # 1 .. 4 m, rightwards
    for f in data["frames"]:
        f["depth"] = f"depth/{f['id']}.png"
        Image.fromarray(mm).save(cap / f["depth"])
    (cap / "capture.json").write_text(json.dumps(data))
    item = LayoutDataset(find_captures([str(tmp_path / "offices")], "train"),
                         input_size=(24, 32), depth_input="capture")[0]
    np.testing.assert_allclose(item["image"][3].numpy(), depth_channel(mm / 1000.0), atol=1e-3)

