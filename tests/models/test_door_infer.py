"""DoorPredictor: weights round trip, letterbox inverse, errors; the `griha detect` command."""

from __future__ import annotations

import json

import numpy as np
import pytest
import torch
from PIL import Image
from torch import nn

from griha.cli import main as cli_main
from griha.models import ModelUnavailableError
from griha.models.door_infer import DoorPredictor, export_weights
from griha.models.nets.yolo import YoloAF, decode_detections


class FixedBoxNet(nn.Module):
    """Predicts one box [0, 8, 32, 40] (input pixels) of class 0 with score 0.9."""

    def forward(self, x):
        n = x.shape[0]
        return torch.tensor([[0.0, 8.0, 32.0, 40.0]]).expand(n, 1, 4), torch.tensor(
            [[[0.9, 0.0]]]).expand(n, 1, 2)

    def decode(self, out, score_threshold, iou_threshold, max_det):
        return decode_detections(*out, score_threshold, iou_threshold, max_det)


def test_boxes_map_back_to_the_input_image():
    pred = DoorPredictor(FixedBoxNet(), img_size=64, class_names=["door", "handle"])
    # 80x60 photo -> scale 0.8, pad (0, 8): input [0, 8, 32, 40] -> photo [0, 0, 40, 40]
    out = pred.predict([np.zeros((60, 80, 3), np.uint8)] * 3, score_threshold=0.5)
    assert len(out) == 3
    assert out[0][0]["box"] == pytest.approx([0.0, 0.0, 40.0, 40.0])
    assert out[0][0]["class"] == "door" and out[0][0]["score"] == pytest.approx(0.9)
    assert pred.predict([np.zeros((60, 80, 3), np.uint8)], score_threshold=0.95) == [[]]
    assert pred.predict([np.zeros((60, 80, 3), np.uint8)], classes=["handle"]) == [[]]
    with pytest.raises(ValueError, match="image 0"):
        pred.predict([np.zeros((60, 80), np.uint8)])


class DenseFixedNet(FixedBoxNet):
    """FixedBoxNet with dense outputs, whatever the input: the mirrored run sees the same box."""

    def boxes_scores(self, out):
        return out


def test_flip_adds_the_mirrored_runs_boxes():
    pred = DoorPredictor(DenseFixedNet(), img_size=64, class_names=["door", "handle"], flip=True)
    # the mirrored run's [0, 8, 32, 40] is [32, 8, 64, 40] of the input (IoU 0 with the first),
    # which is [40, 0, 80, 40] of the 80x60 photo (scale 0.8, pad (0, 8))
    out = pred.predict([np.zeros((60, 80, 3), np.uint8)], score_threshold=0.5)[0]
    assert sorted(d["box"] for d in out) == [pytest.approx([0.0, 0.0, 40.0, 40.0]),
                                             pytest.approx([40.0, 0.0, 80.0, 40.0])]
    with pytest.raises(ValueError, match="FixedBoxNet has none"):
        DoorPredictor(FixedBoxNet(), img_size=64, flip=True)


def test_flip_is_symmetric_and_sizes_are_checked(weights):
    pred = DoorPredictor.from_weights(weights, flip=True)
    img = np.random.default_rng(0).integers(0, 255, (64, 64, 3), dtype=np.uint8)
    a = pred.predict([img], score_threshold=0.0, max_det=20)[0]
    b = pred.predict([img[:, ::-1].copy()], score_threshold=0.0, max_det=20)[0]
    mirrored = sorted([64.0 - d["box"][2], d["box"][1], 64.0 - d["box"][0], d["box"][3]]
                      for d in b)
    assert len(a) == len(b) == 20
    np.testing.assert_allclose(sorted(d["box"] for d in a), mirrored, atol=1e-3)
    assert DoorPredictor.from_weights(weights, img_size=96).img_size == 96
    with pytest.raises(ValueError, match="multiple of 32 for YoloAF, got 100"):
        DoorPredictor.from_weights(weights, img_size=100)


@pytest.fixture
def weights(tmp_path):
    torch.manual_seed(0)
    kwargs = {"num_classes": 4, "width": 0.25, "img_size": 64}
    return export_weights(YoloAF(**kwargs).eval(), tmp_path / "door.pt", kwargs, 64,
                          meta={"seed": 0})


def test_weights_round_trip_fp16(weights):
    data = torch.load(weights, weights_only=True)
    assert all(v.dtype == torch.float16 for v in data["state_dict"].values()
               if v.dtype.is_floating_point)
    pred = DoorPredictor.from_weights(weights)
    assert pred.img_size == 64 and pred.meta == {"seed": 0}
    ref = YoloAF(num_classes=4, width=0.25, img_size=64)
    ref.load_state_dict({k: v.float() for k, v in data["state_dict"].items()})
    x = torch.rand(1, 3, 64, 64)
    torch.testing.assert_close(pred.net(x)["cls"], ref.eval()(x)["cls"])


def test_fine_level_weights_round_trip(tmp_path):
    torch.manual_seed(0)
    kwargs = {"num_classes": 4, "width": 0.25, "img_size": 64, "fine_level": True}
    path = export_weights(YoloAF(**kwargs).eval(), tmp_path / "door.pt", kwargs, 64)
    pred = DoorPredictor.from_weights(path)
    assert pred.net.strides == (4, 8, 16, 32)
    dets = pred.predict([np.zeros((48, 64, 3), np.uint8)], score_threshold=0.0)
    assert len(dets) == 1


def test_missing_or_bad_weights(tmp_path):
    with pytest.raises(ModelUnavailableError, match="not found"):
        DoorPredictor.from_weights(tmp_path / "nope.pt")
    torch.save({"format": "something-else"}, tmp_path / "bad.pt")
    with pytest.raises(ModelUnavailableError, match="not a griha-door-weights"):
        DoorPredictor.from_weights(tmp_path / "bad.pt")


def test_detect_command(tmp_path, weights):
    img = tmp_path / "in" / "photo.png"
    img.parent.mkdir()
    Image.fromarray(np.full((48, 64, 3), 128, np.uint8)).save(img)
    out = tmp_path / "out"
    rc = cli_main(["detect", str(img), "--out", str(out), "--weights", str(weights),
                   "--score-threshold", "0.0", "--classes", "all"])
    assert rc == 0
    record = json.loads((out / "photo.json").read_text())
    assert record["image"] == str(img) and (record["width"], record["height"]) == (64, 48)
    for b in record["boxes"]:
        assert set(b) == {"box", "class", "score"} and len(b["box"]) == 4
    assert Image.open(out / "photo.png").size == (64, 48)
    flipped = tmp_path / "flipped"
    assert cli_main(["detect", str(img), "--out", str(flipped), "--weights", str(weights),
                     "--score-threshold", "0.0", "--classes", "all", "--flip"]) == 0
    boxes = json.loads((flipped / "photo.json").read_text())["boxes"]
    assert boxes and all(len(b["box"]) == 4 for b in boxes)  # the mirroring: tests above
    assert cli_main(["detect", str(tmp_path / "missing.png"), "--out", str(out),
                     "--weights", str(weights)]) == 2
    assert cli_main(["detect", str(img), "--out", str(out),
                     "--weights", str(tmp_path / "none.pt")]) == 2
    assert cli_main(["detect", str(img), "--out", str(out), "--weights", str(weights),
                     "--classes", "window"]) == 2
