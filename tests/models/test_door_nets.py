"""Door detector nets and losses: layer counts, shapes, hand-worked loss values, assignment."""

from __future__ import annotations

import pytest
import torch
from torch import nn

from griha.models.losses.yolo import AnchorFreeLoss, YOLOv1Loss
from griha.models.nets.yolo import YoloAF, YOLOv1, decode_detections


def test_yolov1_is_the_paper_network():
    with torch.device("meta"):
        net = YOLOv1()
    convs = [m for m in net.modules() if isinstance(m, nn.Conv2d)]
    fcs = [m for m in net.modules() if isinstance(m, nn.Linear)]
    assert len(convs) == 24 and len(fcs) == 2
    assert net.img_size == 448
    assert fcs[0].in_features == 7 * 7 * 1024 and fcs[0].out_features == 4096
    assert fcs[1].out_features == 7 * 7 * (2 * 5 + 4)
    assert convs[0].kernel_size == (7, 7) and convs[0].stride == (2, 2)


def test_yolov1_small_forward_decode():
    net = YOLOv1(num_classes=4, grid=2, width=1 / 16, fc_hidden=32, batch_norm=True).eval()
    out = net(torch.rand(2, 3, 128, 128))
    assert out.shape == (2, 2, 2, 14)
    dets = net.decode(out, score_threshold=0.0)
    assert dets[0]["boxes"].shape[1] == 4 and dets[0]["boxes"].max() <= 128
    with pytest.raises(ValueError, match="128px"):
        net(torch.rand(1, 3, 96, 96))


def test_yolov1_loss_hand_worked():
    # S=2 at 128 px, all-zero output, one 64x64 object in cell (0, 0) of class 0:
    # x, y targets 0.5, sqrt(w), sqrt(h) targets sqrt(0.5): coord = 5 (0.25+0.25+0.5+0.5) = 7.5;
    # predicted boxes have zero size -> IoU 0 -> obj = (0 - 0)^2 = 0; cls = (0 - 1)^2 = 1;
    # no-object confidences are all 0 -> 0. Total 8.5.
    loss = YOLOv1Loss(grid=2, boxes_per_cell=2, num_classes=2, img_size=128)
    out = torch.zeros(1, 2, 2, 12, requires_grad=True)
    terms = loss(out, [torch.tensor([[0.0, 0.0, 64.0, 64.0]])], [torch.tensor([0])])
    assert terms["coord"].item() == pytest.approx(7.5)
    assert terms["obj"].item() == pytest.approx(0.0)
    assert terms["cls"].item() == pytest.approx(1.0)
    assert terms["loss"].item() == pytest.approx(8.5)
    terms["loss"].backward()
    assert out.grad.abs().sum() > 0
    # the no-object term: confidence 1 everywhere except the responsible predictor -> 7 * 0.5
    out2 = torch.zeros(1, 2, 2, 12)
    out2[..., 4] = 1.0
    out2[..., 9] = 1.0
    t2 = loss(out2, [torch.tensor([[0.0, 0.0, 64.0, 64.0]])], [torch.tensor([0])])
    assert t2["noobj"].item() == pytest.approx(0.5 * 7)


def test_yolo_af_shapes_and_points():
    net = YoloAF(num_classes=4, width=0.25, img_size=64)
    out = net(torch.rand(2, 3, 64, 64))
    n = 8 * 8 + 4 * 4 + 2 * 2
    assert out["cls"].shape == (2, n, 4) and out["reg"].shape == (2, n, 4)
    assert out["points"][0].tolist() == [4.0, 4.0] and out["strides"][-1] == 32
    assert (out["reg"] > 0).all()
    with pytest.raises(ValueError, match="divisible by 32"):
        net(torch.rand(1, 3, 70, 70))


def test_anchor_free_assignment_hand_worked():
    net = YoloAF(width=0.25, img_size=64)
    out = net(torch.zeros(1, 3, 64, 64))
    loss = AnchorFreeLoss(radius=2.5)
    # 24 px box: level 0 (reach <= 64); stride-8 points at 4, 12, 20 lie inside it and within
    # 20 px of its centre (12, 12): 3 x 3 = 9 positives. A 2 px box takes the nearest point.
    owner = loss.assign(out["points"], out["strides"],
                        torch.tensor([[0.0, 0.0, 24.0, 24.0], [41.0, 41.0, 43.0, 43.0]]))
    pos0 = out["points"][owner == 0]
    assert len(pos0) == 9 and set(pos0[:, 0].tolist()) == {4.0, 12.0, 20.0}
    pos1 = out["points"][owner == 1]
    assert pos1.tolist() == [[44.0, 44.0]]
    assert (owner >= 0).sum() == 10
    # min_positives=4: the 2 px box (centre 42, 42) also takes the next nearest stride-8 points
    # (36, 44) and (44, 36) (40 px^2 away) and (36, 36) (72 px^2); the 24 px box keeps its 9
    owner4 = AnchorFreeLoss(radius=2.5, min_positives=4).assign(
        out["points"], out["strides"],
        torch.tensor([[0.0, 0.0, 24.0, 24.0], [41.0, 41.0, 43.0, 43.0]]))
    assert sorted(out["points"][owner4 == 1].tolist()) == [[36.0, 36.0], [36.0, 44.0],
                                                           [44.0, 36.0], [44.0, 44.0]]
    assert (owner4 == 0).sum() == 9
    with pytest.raises(ValueError, match="min_positives must be at least 1"):
        AnchorFreeLoss(min_positives=0)


def test_anchor_free_loss_trains_down():
    torch.manual_seed(0)
    net = YoloAF(num_classes=2, width=0.25, img_size=64)
    loss = AnchorFreeLoss(num_classes=2)
    x = torch.rand(2, 3, 64, 64)
    boxes = [torch.tensor([[8.0, 8.0, 40.0, 56.0]]), torch.tensor([[30.0, 10.0, 60.0, 30.0]])]
    labels = [torch.tensor([0]), torch.tensor([1])]
    opt = torch.optim.Adam(net.parameters(), 3e-3)
    first = None
    for _ in range(25):
        t = loss(net(x), boxes, labels)
        opt.zero_grad()
        t["loss"].backward()
        opt.step()
        first = first if first is not None else t["loss"].item()
    assert t["loss"].item() < 0.7 * first


def test_decode_classwise_nms():
    boxes = torch.tensor([[[0.0, 0, 10, 10], [1, 0, 11, 10], [50, 50, 60, 60]]])
    scores = torch.tensor([[[0.9, 0.0], [0.8, 0.7], [0.01, 0.3]]])
    det = decode_detections(boxes, scores, score_threshold=0.05, iou_threshold=0.5)[0]
    # class 0: box 0 suppresses box 1; class 1: box 1 and box 2 (no overlap); 0.01 dropped
    got = sorted(zip(det["labels"].tolist(), det["scores"].tolist(), strict=True))
    assert got == [(0, pytest.approx(0.9)), (1, pytest.approx(0.3)), (1, pytest.approx(0.7))]


def test_yolo_af_fine_level_points_and_assignment_hand_worked():
    net = YoloAF(width=0.25, img_size=64, fine_level=True)
    assert net.strides == (4, 8, 16, 32) and YoloAF().strides == (8, 16, 32)
    out = net(torch.zeros(1, 3, 64, 64))
    n4 = 16 * 16
    assert out["cls"].shape == (1, n4 + 8 * 8 + 4 * 4 + 2 * 2, 4)
    # finest level first: stride-4 centres at 2, 6, 10, ...
    assert out["points"][:2].tolist() == [[2.0, 2.0], [6.0, 2.0]]
    assert (out["strides"][:n4] == 4).all() and out["strides"][n4] == 8
    loss = AnchorFreeLoss(strides=(4, 8, 16, 32),
                          size_ranges=((0, 16), (0, 64), (64, 128), (128, 1e8)))
    # an 8 x 10 px handle at (40, 40)-(48, 50): stride-4 points 42 and 46 in x and y lie
    # inside (50 is on its edge), reach <= 8 px; the stride-8 point (44, 44) too (reach 6)
    owner = loss.assign(out["points"], out["strides"], torch.tensor([[40.0, 40.0, 48.0, 50.0]]))
    pos = out["points"][owner == 0]
    assert sorted(pos[out["strides"][owner == 0] == 4].tolist()) == [
        [42.0, 42.0], [42.0, 46.0], [46.0, 42.0], [46.0, 46.0]]
    assert pos[out["strides"][owner == 0] == 8].tolist() == [[44.0, 44.0]]


def test_yolo_af_fine_level_grafts_onto_trained_weights(tmp_path):
    from griha.training import load_net_weights

    torch.manual_seed(0)
    old = YoloAF(width=0.25, img_size=64).eval()
    for p in old.parameters():  # "trained": anything but the initialisation
        p.data.add_(0.01 * torch.randn_like(p))
    path = tmp_path / "old.pt"
    torch.save(old.state_dict(), path)
    torch.manual_seed(1)
    new = YoloAF(width=0.25, img_size=64, fine_level=True)
    fine_before = {k: v.clone() for k, v in new.state_dict().items() if k.startswith("fine.")}
    with pytest.raises(ValueError, match="does not fit"):
        load_net_weights(new, path)
    load_net_weights(new, path, missing_ok=("fine.",))
    new.eval()
    x = torch.rand(1, 3, 64, 64)
    a, b = old(x), new(x)
    n4 = 16 * 16  # the stride-8/16/32 levels are the old net's, the fine level its own init
    assert torch.allclose(a["cls"], b["cls"][:, n4:]) and torch.allclose(a["reg"], b["reg"][:, n4:])
    assert all(torch.equal(new.state_dict()[k], v) for k, v in fine_before.items())
    # a file with only part of the grafted modules is refused, naming them
    part = {**old.state_dict(), **{k: v for k, v in fine_before.items() if "lateral" in k}}
    torch.save(part, path)
    with pytest.raises(ValueError, match="only some of the keys"):
        load_net_weights(new, path, missing_ok=("fine.",))


def test_door_module_refuses_loss_strides_unlike_the_nets():
    from griha.models.door_module import DoorDetectionModule

    with pytest.raises(ValueError, match=r"model.loss.strides \[8, 16, 32\] do not match"):
        DoorDetectionModule(YoloAF(width=0.25, img_size=64, fine_level=True), AnchorFreeLoss(),
                            torch.optim.AdamW)
