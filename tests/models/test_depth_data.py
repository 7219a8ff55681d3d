import numpy as np
import pytest
import torch
from PIL import Image

from griha.data.depth import (
    SEVEN_SCENES_SPLIT,
    CaptureDepthDataset,
    DepthAugment,
    DepthDataModule,
    RGBDFolderDataset,
)
from griha.models.depth_module import downsample_depth

from _helpers import make_capture_dict, write_capture_folder


def write_rgbd_folder(root, frames=(0, 2, 398, 400, 402, 480, 482), size=(64, 48)):
    """A tiny folder in the 7-Scenes layout; depth 1.5 m with a 65535 hole and a 0 hole."""
    import cv2

    root.mkdir(parents=True, exist_ok=True)
    w, h = size
    np.savetxt(root / "camera-intrinsics.txt", [[58.5, 0, 32], [0, 58.5, 24], [0, 0, 1]])
    rng = np.random.default_rng(0)
    for n in frames:
        Image.fromarray(rng.integers(0, 255, (h, w, 3), dtype=np.uint8)).save(
            root / f"frame-{n:06d}.color.jpg")
        depth = np.full((h, w), 1500, np.uint16)
        depth[0, 0] = 65535
        depth[1, 1] = 0
        cv2.imwrite(str(root / f"frame-{n:06d}.depth.png"), depth)
        pose = np.eye(4)
        pose[0, 3] = n
        np.savetxt(root / f"frame-{n:06d}.pose.txt", pose)
    return root


def write_synth_tree(root, presets=("classrooms", "labs"), splits=("train", "val", "test")):
    """<root>/<preset>/<split>/floor-000/ contract captures with depth (2 m)."""
    for preset in presets:
        for split in splits:
            write_capture_folder(root / preset / split / "floor-000",
                                 make_capture_dict({"r1": 3}, door_rooms=()))
    return root


def test_capture_dataset_finds_frames_and_resizes(tmp_path):
    root = write_synth_tree(tmp_path / "synth")
    ds = CaptureDepthDataset(root, presets=["classrooms", "labs"], split="train",
                             image_size=(32, 24))
    assert len(ds) == 6
    item = ds[0]
    assert item["image"].shape == (3, 24, 32) and item["image"].dtype == torch.float32
    assert item["depth"].shape == (1, 24, 32)
    assert torch.allclose(item["depth"], torch.full_like(item["depth"], 2.0))
    assert bool(item["mask"].all())
    assert ds.sample_name(0).startswith("classrooms/train/floor-000/")


def test_capture_dataset_errors_name_the_folder(tmp_path):
    with pytest.raises(FileNotFoundError, match="does not exist"):
        CaptureDepthDataset(tmp_path, presets=["offices"], split="train")
    (tmp_path / "empty").mkdir()
    with pytest.raises(FileNotFoundError, match="no capture frame with depth"):
        CaptureDepthDataset(tmp_path / "empty")


def test_rgbd_folder_split_poses_and_holes(tmp_path):
    root = write_rgbd_folder(tmp_path / "kitchen")
    train = RGBDFolderDataset(root, "train")
    val = RGBDFolderDataset(root, "val")
    test = RGBDFolderDataset(root, "test")
    assert [n for n, _ in train.frames] == [0, 2, 398]
    assert [n for n, _ in val.frames] == [400, 402]
    assert [n for n, _ in test.frames] == [480, 482]
    assert SEVEN_SCENES_SPLIT["test"][0] == 480
    assert train.intrinsics == (58.5, 58.5, 32.0, 24.0)
    assert train.pose(2)[0, 3] == 398
    item = train[0]
    mask = item["mask"][0]
    assert not mask[0, 0] and not mask[1, 1] and mask[2, 2]  # 65535 and 0 are holes
    assert float(item["depth"][0, 2, 2]) == pytest.approx(1.5)
    assert float(item["depth"][0, 0, 0]) == 0.0
    with pytest.raises(ValueError, match="split"):
        RGBDFolderDataset(root, "holdout")
    with pytest.raises(FileNotFoundError, match="no frame"):
        RGBDFolderDataset(root, (1000, 2000))


def test_rgbd_depth_is_resized_centre_aligned_or_as_opencv_did(tmp_path):
    import cv2

    root = write_rgbd_folder(tmp_path / "kitchen", frames=(0,))
    depth = np.full((48, 64), 1000, np.uint16)
    depth[:, 33:] = 3000  # photo columns 33.. far: output column 8 (photo 32-35) mostly far
    cv2.imwrite(str(root / "frame-000000.depth.png"), depth)
    # at 4x output column j is centred on photo column 4j + 1.5 and takes 4j + 1 (even j) or
    # 4j + 2 (odd j); OpenCV takes 4j, the block's first pixel: column 8 is 33 (far) or 32
    for how, first_far in (("centre", 8), ("opencv", 9)):
        ds = RGBDFolderDataset(root, "train", image_size=(16, 12), depth_resize=how)
        row = ds[0]["depth"][0, 5].numpy()
        assert int(np.argmax(row > 2.0)) == first_far, how
        assert set(np.round(row, 3).tolist()) == {1.0, 3.0}  # values copied, never blended
    with pytest.raises(ValueError, match="depth_resize"):
        RGBDFolderDataset(root, "train", depth_resize="linear")


def test_augment_flip_and_channel_permutation():
    image = np.zeros((2, 3, 3), np.uint8)
    image[..., 0] = [[1, 2, 3], [4, 5, 6]]
    depth = np.array([[1.0, 2.0, 3.0], [4.0, 5.0, 6.0]], np.float32)
    img, dep = DepthAugment(flip=1.0, channel_swap=0.0)(image, depth, np.random.default_rng(0))
    assert dep.tolist() == [[3.0, 2.0, 1.0], [6.0, 5.0, 4.0]]
    assert img[..., 0].tolist() == [[3, 2, 1], [6, 5, 4]]
    img, dep = DepthAugment(flip=0.0, channel_swap=1.0)(image, depth, np.random.default_rng(3))
    assert dep.tolist() == depth.tolist()
    assert sorted(img.reshape(-1, 3).sum(0).tolist()) == [0, 0, 21]  # channels permuted


def test_datamodule_batches(tmp_path):
    root = write_rgbd_folder(tmp_path / "kitchen")
    dm = DepthDataModule(RGBDFolderDataset(root, "train", augment=True),
                         RGBDFolderDataset(root, "val"), batch_size=2, image_size=[64, 48])
    batch = next(iter(dm.train_dataloader()))
    assert batch["image"].shape == (2, 3, 48, 64)
    assert len(dm.test_set) == 2  # no test set given: the val set


def test_downsample_depth_averages_valid_pixels_only():
    depth = torch.tensor([[[[1.0, 3.0], [0.0, 0.0]]]])
    mask = depth > 0
    d, m = downsample_depth(depth, mask, (1, 1))
    assert float(d) == pytest.approx(2.0) and bool(m)
    d, m = downsample_depth(torch.zeros(1, 1, 2, 2), torch.zeros(1, 1, 2, 2, dtype=torch.bool),
                            (1, 1))
    assert not bool(m)


def test_downsample_depth_non_integer_factor_takes_the_pixel_nearest_each_centre():
    # 6 -> 4 rows (1.5x): output centres at source rows 0.25, 1.75, 3.25, 4.75 -> 0, 2, 3, 5
    # (torch's "nearest" takes floor(1.5 i) = 0, 1, 3, 4: every edge a quarter pixel low).
    depth = torch.arange(1.0, 7.0).reshape(1, 1, 6, 1)
    mask = depth != 3.0
    d, m = downsample_depth(depth, mask, (4, 1))
    assert d.flatten().tolist() == [1.0, 3.0, 4.0, 6.0]
    assert m.flatten().tolist() == [True, False, True, True]


def test_capture_dataset_refresh_picks_up_new_captures(tmp_path):
    root = write_synth_tree(tmp_path / "synth", presets=("offices",), splits=("train",))
    ds = CaptureDepthDataset(root, presets=["offices", "labs"], split="train", missing_ok=True,
                             cache=True)
    assert len(ds) == 3
    ds.load_resized(0)
    write_synth_tree(tmp_path / "synth", presets=("labs",), splits=("train",))
    assert ds.refresh() == 6
    assert ds.sample_name(0).startswith("offices/") and ds.sample_name(5).startswith("labs/")
    dm = DepthDataModule(ds, ds, batch_size=2)
    assert len(dm.train_dataloader().dataset) == 6


def test_focal_norm_expresses_depth_for_one_focal_length(tmp_path):
    """Hand-worked: the kitchen folder's fx is 58.5 px at 64 px width (fx / W = 0.914); for
    fx / W = 0.75 its 1.5 m become 1.5 * 0.75 / 0.914 = 1.2308 m (also after resizing, which
    keeps fx / W). A capture's frames use their own intrinsics."""
    kitchen = write_rgbd_folder(tmp_path / "kitchen")
    plain = RGBDFolderDataset(kitchen, split="train", image_size=(32, 24))
    norm = RGBDFolderDataset(kitchen, split="train", image_size=(32, 24), focal_norm=0.75)
    d0, d1 = plain[0]["depth"], norm[0]["depth"]
    valid = plain[0]["mask"]
    assert torch.equal(valid, norm[0]["mask"])
    assert d1[valid].numpy() == pytest.approx(1.5 * 0.75 / (58.5 / 64), rel=1e-5)
    assert d0[valid].numpy() == pytest.approx(1.5, rel=1e-5)
    root = write_synth_tree(tmp_path / "synth", presets=("labs",))
    caps = CaptureDepthDataset(root, presets=["labs"], split="train")
    capn = CaptureDepthDataset(root, presets=["labs"], split="train", focal_norm=0.75)
    k = caps.items[0][1].intrinsics
    ratio = capn[0]["depth"][capn[0]["mask"]] / caps[0]["depth"][caps[0]["mask"]]
    assert ratio.numpy() == pytest.approx(0.75 * k.width / k.fx, rel=1e-5)
    (kitchen / "camera-intrinsics.txt").unlink()
    with pytest.raises(ValueError, match="camera-intrinsics.txt: missing"):
        RGBDFolderDataset(kitchen, split="train", focal_norm=0.75)[0]
