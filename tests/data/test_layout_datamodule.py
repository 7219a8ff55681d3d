"""LayoutDataModule's training-capture filter by the synthetic world's clutter level."""

import json

import numpy as np
import pytest
import torch

from griha.data.layout import (
    AspectBatchSampler,
    LayoutDataModule,
    crop_to_aspect,
    synth_clutter,
)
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



def test_crop_to_aspect_takes_the_largest_window_hand_worked():
    """A 12 x 16 photo: an upright 3:4 window is 9 px wide (full height), centred at columns
    3..11 without ``rng``; a 16:9 one is 9 px high (full width); at another size the window is
    resized (labels nearest, centre-aligned)."""
    image = np.zeros((12, 16, 3), np.uint8)
    image[..., 0] = np.arange(16, dtype=np.uint8)[None]  # red = column, green = row
    image[..., 1] = np.arange(12, dtype=np.uint8)[:, None]
    labels = (image[..., 0] * 16 + image[..., 1]).astype(np.uint8)
    depth = labels.astype(np.float32) / 10
    im, lab, d = crop_to_aspect(image, labels, (12, 9), depth=depth)
    assert im.shape == (12, 9, 3) and lab.shape == (12, 9) and d.shape == (12, 9)
    np.testing.assert_array_equal(im[0, :, 0], np.arange(3, 12))
    np.testing.assert_array_equal(lab, labels[:, 3:12])
    np.testing.assert_array_equal(d, depth[:, 3:12])
    im, lab = crop_to_aspect(image, labels, (9, 16))
    np.testing.assert_array_equal(im[:, 0, 1], np.arange(1, 10))  # rows 1..9 of 12
    im, lab = crop_to_aspect(image, labels, (6, 8))  # the 12 x 16 photo itself, halved:
    rows, cols = [0, 3, 4, 7, 8, 11], [0, 3, 4, 7, 8, 11, 12, 15]  # ties alternate
    np.testing.assert_array_equal(lab, labels[rows][:, cols])
    rng = np.random.default_rng(0)
    starts = {int(crop_to_aspect(image, labels, (12, 9), rng)[0][0, 0, 0]) for _ in range(200)}
    assert starts == set(range(8))  # every offset 0..7 drawn


def test_aspect_batch_sampler_batches_one_size_each():
    sizes = [(12, 16), (12, 9), (9, 16)]
    sampler = AspectBatchSampler(10, 4, sizes, [0.5, 0.25, 0.25], seed=3)
    first = list(sampler)
    assert len(sampler) == 3 and [len(b) for b in first] == [4, 4, 2]
    assert sorted(i for b in first for i, _ in b) == list(range(10))  # each item once
    assert all(len({s for _, s in b}) == 1 and b[0][1] in sizes for b in first)
    second = list(sampler)
    assert second != first  # each pass draws anew...
    again = AspectBatchSampler(10, 4, sizes, [0.5, 0.25, 0.25], seed=3)
    assert list(again) == first and list(again) == second  # ...reproducibly
    again.sampler.set_epoch(1)  # as Lightning does (batch_sampler.sampler), also on resuming
    assert list(again) == second
    many = AspectBatchSampler(4000, 1, sizes, [0.5, 0.25, 0.25], seed=0)
    share = np.mean([b[0][1] == (12, 16) for b in many])
    assert abs(share - 0.5) < 0.04
    with pytest.raises(ValueError, match="data.aspect_weights"):
        AspectBatchSampler(10, 4, sizes, [1.0, -1.0, 1.0])
    with pytest.raises(ValueError, match="data.aspect_sizes"):
        AspectBatchSampler(10, 4, [(4, 16)])


def test_datamodule_trains_at_the_aspect_sizes(tmp_path):
    root = tmp_path / "synth" / "offices"
    for split in ("train", "val"):
        _capture(root / split / "f0", None, 0)
    dm = LayoutDataModule(roots=[str(tmp_path / "synth" / "*")], input_size=(24, 32),
                          augment={}, batch_size=2, aspect_sizes=[[24, 18], [18, 32]])
    loader = dm.train_dataloader()
    shapes = {tuple(b["image"].shape[-2:]) for _ in range(8) for b in loader}  # 8 epochs
    assert shapes == {(24, 18), (18, 32)}
    for b in loader:
        h, w = b["image"].shape[-2:]
        assert b["boundary"].shape[-2:] == (h, w) == b["labels"].shape[-2:]
        assert b["corner"].shape[-2:] == (h, w) and b["rgb"].shape[-2:] == (h, w)
    assert {tuple(b["image"].shape[-2:]) for b in dm.val_dataloader()} == {(24, 32)}
