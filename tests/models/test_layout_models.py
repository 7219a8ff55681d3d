"""Layout network, loss, line maps, template fitting, inference wrapper and `griha layout`."""

import json

import numpy as np
import pytest
import torch
from PIL import Image

from griha.cli import main as griha_main
from griha.data.layout_box import box_room_labels
from griha.data.layout_targets import layout_targets
from griha.metrics.layout import boundary_row_error, lsun_corner_error, lsun_pixel_error
from griha.models import ModelUnavailableError
from griha.models.layout_infer import LayoutPredictor
from griha.models.layout_lines import manhattan_line_maps
from griha.models.layout_module import export_layout_weights
from griha.models.layout_post import (
    corner_peaks,
    fit_layout,
    fit_score,
    floor_line_support,
    select_layout,
    snap_to_edges,
)
from griha.models.losses.layout import (
    LayoutLoss,
    column_boundary_loss,
    column_boundary_rows,
    weighted_bce,
)
from griha.models.nets.layoutnet import LayoutNet
from griha.pipeline import PlanOptions

H, W = 96, 128
K = np.array([[0.8 * W, 0, (W - 1) / 2], [0, 0.8 * W, (H - 1) / 2], [0, 0, 1.0]])


def box_view(yaw=np.pi / 4, pitch=0.0, room=(4.0, 5.0, 2.6)):
    pos = (room[0] / 2 + 1.2 * np.sin(yaw), 1.4, -room[1] / 2 + 1.2 * np.cos(yaw))
    return box_room_labels(K, (H, W), room, pos, yaw, pitch)


def test_net_shapes_and_bad_input():
    net = LayoutNet(in_channels=6, width_mult=1 / 32, head_hidden=8)
    out = net(torch.zeros(2, 6, 40, 56))
    assert out["boundary"].shape == (2, 3, 40, 56)
    assert out["corner"].shape == (2, 6, 40, 56)
    assert out["room_type"].shape == (2, 11)
    assert net.widths == [1, 2, 4, 8, 16, 32, 64]
    with pytest.raises(ValueError, match="expects"):
        net(torch.zeros(1, 3, 32, 32))


def test_loss_values_and_gradcheck():
    logits = torch.zeros(1, 1, 1, 2, dtype=torch.float64)
    target = torch.tensor([[[[1.0, 0.0]]]], dtype=torch.float64)
    # BCE at p=0.5 is log 2 per pixel; weights 4 and 1, mean over 2 pixels.
    assert float(weighted_bce(logits, target, 4.0)) == pytest.approx(2.5 * np.log(2))
    loss = LayoutLoss(type_weight=0.5)
    out = {"boundary": torch.randn(2, 3, 4, 5, dtype=torch.float64, requires_grad=True),
           "corner": torch.randn(2, 6, 4, 5, dtype=torch.float64, requires_grad=True),
           "room_type": torch.randn(2, 11, dtype=torch.float64, requires_grad=True)}
    batch = {"boundary": torch.rand(2, 3, 4, 5, dtype=torch.float64),
             "corner": torch.rand(2, 6, 4, 5, dtype=torch.float64),
             "room_type": torch.tensor([5, -1])}
    terms = loss(out, batch)
    assert float(terms["room_type"]) == pytest.approx(
        float(torch.nn.functional.cross_entropy(out["room_type"][:1], batch["room_type"][:1])))

    def f(b, c, t):
        return loss({"boundary": b, "corner": c, "room_type": t}, batch)["loss"]

    assert torch.autograd.gradcheck(f, (out["boundary"], out["corner"], out["room_type"]))


def test_column_boundary_rows_and_loss_hand_worked():
    # rows 0-1 ceiling, then a wall down to row 3 (column 0) or row 2 (column 1), then floor;
    # column 2 is all wall (neither boundary)
    labels = torch.tensor([[[2, 2, 3], [2, 2, 3], [3, 3, 3], [3, 1, 3], [1, 1, 3], [1, 1, 3]]])
    rows, valid = column_boundary_rows(labels)
    assert rows[0, 0, :2].tolist() == [3.5, 2.5]  # between the last wall and first floor row
    assert rows[0, 1, :2].tolist() == [1.5, 1.5]
    assert valid[0].tolist() == [[True, True, False], [True, True, False]]
    # logits peaked on the two pixels of each line (where boundary_lines draws it): loss 0
    logits = torch.full((1, 2, 6, 3), -30.0, dtype=torch.float64)
    logits[0, 0, 3:5, 0] = logits[0, 0, 2:4, 1] = logits[0, 1, 1:3, :2] = 30.0
    assert float(column_boundary_loss(logits, rows, valid)) == pytest.approx(0.0, abs=1e-9)
    # the wall-floor peak of column 1 two rows too low: 2 rows / 6 rows over 4 valid columns
    logits[0, 0, :, 1] = -30.0
    logits[0, 0, 4:6, 1] = 30.0
    assert float(column_boundary_loss(logits, rows, valid)) == pytest.approx(2 / 6 / 4)
    lg = torch.randn(1, 2, 6, 3, dtype=torch.float64, requires_grad=True)
    assert torch.autograd.gradcheck(lambda x: column_boundary_loss(x, rows, valid), (lg,))
    with pytest.raises(ValueError, match="labels"):
        column_boundary_rows(labels[0])
    loss = LayoutLoss(column_weight=2.0)
    out = {"boundary": torch.zeros(1, 3, 6, 3), "corner": torch.zeros(1, 6, 6, 3),
           "room_type": torch.zeros(1, 11)}
    batch = {"boundary": torch.zeros(1, 3, 6, 3), "corner": torch.zeros(1, 6, 6, 3),
             "room_type": torch.tensor([-1])}
    with pytest.raises(KeyError, match="labels"):
        loss(out, batch)
    terms = loss(out, {**batch, "labels": labels})
    # uniform logits: the soft-argmax of every column is row 2.5
    assert float(terms["column"]) == pytest.approx((1 + 0 + 1 + 1) / 6 / 4)
    assert float(terms["loss"]) == pytest.approx(
        float(terms["boundary"] + terms["corner"] + 2.0 * terms["column"]))


@pytest.mark.parametrize(("yaw", "pitch"), [(np.pi / 4, 0.0), (0.0, 0.1), (1.1, 0.0),
                                            (np.pi / 4, 0.25)])
def test_fit_layout_recovers_true_layout(yaw, pitch):
    lab = box_view(yaw, pitch)
    t = layout_targets(lab, boundary_sigma=1.5)
    for rt in (t.room_type, None):  # the head's type, or judged from the maps
        fitted = fit_layout(t.boundaries, rt)
        assert fitted.room_type == t.room_type
        assert lsun_pixel_error(fitted.label_map(), lab) < 0.01
        assert lsun_corner_error(fitted.corners().points, t.corners.points, (H, W)) < 0.012
    big = fitted.label_map((2 * H, 2 * W))  # rasterised at another size
    assert lsun_pixel_error(big, np.kron(lab, np.ones((2, 2), np.uint8))) < 0.012
    with pytest.raises(ValueError, match=r"\(3, H, W\)"):
        fit_layout(t.boundaries[:2])


def test_corner_peaks_and_anchored_lines():
    lab = box_view(np.pi / 4, 0.0)
    t = layout_targets(lab, boundary_sigma=1.0, corner_sigma=2.0)
    peaks = corner_peaks(t.corner_maps)
    # one peak per keypoint, at the keypoint (a Gaussian between pixels is a 2x2 plateau;
    # one cut by the image border pulls its centroid inwards by half a pixel)
    for k in range(6):
        true = t.corners.points[t.corners.kinds == k]
        assert len(peaks[k]) == len(true)
        for u, v in true:
            assert np.hypot(*(peaks[k][:, :2] - [u, v]).T).min() < 0.6
    # furniture-like error in the left 55 columns: the floor boundary 4 px low, the
    # ceiling boundary 4 px high; the lines' ends at the border are then off
    b = t.boundaries.copy()
    b[1][:, :55] = np.roll(b[1][:, :55], 4, axis=0)
    b[2][:, :55] = np.roll(b[2][:, :55], -4, axis=0)
    errors = []
    for weight in (0.0, 1.0, 2.0):
        fitted = fit_layout(b, t.room_type, corner=t.corner_maps, floor_anchor=weight,
                            ceiling_anchor=weight)
        errors.append(lsun_corner_error(fitted.corners().points, t.corners.points, (H, W)))
    assert errors[0] > 0.02 and errors[1] < 0.5 * errors[0] and errors[2] < errors[1]
    # without corner maps, or with weight 0, the fit is the boundary maps' alone
    plain = fit_layout(b, t.room_type)
    assert fit_layout(b, t.room_type, corner=t.corner_maps).floor_lines == plain.floor_lines
    with pytest.raises(ValueError, match="corner maps"):
        fit_layout(b, t.room_type, corner=t.corner_maps[:3], floor_anchor=1.0)


def test_floor_huber_low_resists_a_hidden_foot():
    lab = box_view(np.pi / 4, 0.0)
    t = layout_targets(lab, boundary_sigma=1.0)
    ref = fit_layout(t.boundaries, t.room_type)
    b = t.boundaries.copy()
    # a desk hides 25 of the right wall's ~56 columns: its floor boundary there 6 px lower
    b[1][:, 80:105] = np.roll(b[1][:, 80:105], 6, axis=0)
    uu = np.arange(72, W)

    def off(line):
        return np.abs((line[0] * uu + line[1]) - (ref.floor_lines[1][0] * uu
                                                  + ref.floor_lines[1][1])).max()

    symmetric = off(fit_layout(b, t.room_type).floor_lines[1])
    asymmetric = off(fit_layout(b, t.room_type, floor_huber_low=0.5).floor_lines[1])
    assert symmetric > 4.0 and asymmetric < 2.0
    # the ceiling lines and an uncorrupted wall do not move
    fit = fit_layout(b, t.room_type, floor_huber_low=0.5)
    assert fit.ceiling_lines == fit_layout(b, t.room_type).ceiling_lines
    assert off(fit_layout(t.boundaries, t.room_type, floor_huber_low=0.5).floor_lines[1]) < 0.5


def test_snap_to_edges_puts_a_shifted_floor_line_back_on_the_photo_edge():
    # the photo at twice the maps' size, one flat colour per surface
    K2 = K.copy()
    K2[:2] *= 2
    K2[:2, 2] = [(2 * W - 1) / 2, (2 * H - 1) / 2]
    big = box_room_labels(K2, (2 * H, 2 * W), (4.0, 5.0, 2.6), (2.0 + 1.2 * np.sin(np.pi / 4),
                          1.4, -2.5 + 1.2 * np.cos(np.pi / 4)), np.pi / 4, 0.0)  # fmt: skip
    colours = {1: (90, 80, 70), 2: (235, 235, 235), 3: (200, 180, 150), 4: (170, 160, 190)}
    photo = np.zeros((2 * H, 2 * W, 3), np.uint8)
    for label, rgb in colours.items():
        photo[big == label] = rgb
    t = layout_targets(box_view(np.pi / 4, 0.0), boundary_sigma=1.0)
    ref = fit_layout(t.boundaries, t.room_type)
    moved = fit_layout(t.boundaries, t.room_type)
    moved.floor_lines = [(m, c + 1.0) for m, c in moved.floor_lines]  # one map pixel low

    def err(lay):  # photo pixels, the foot against the photo's own
        return boundary_row_error(lay.label_map((2 * H, 2 * W)), big)["mean_abs_px"]

    snapped = snap_to_edges(moved, photo, 1.5)
    assert [s[:2] for s in snapped.extra["snapped"]] == [("floor", 0), ("floor", 1)]
    assert err(moved) > 1.5 and err(snapped) < 0.5 and err(ref) < 0.5
    assert snapped.ceiling_lines == moved.ceiling_lines and snapped.wall_lines == moved.wall_lines
    # no edge in a flat photo: nothing moves; radius 0 is off
    flat = snap_to_edges(moved, np.full_like(photo, 128), 1.5)
    assert flat.floor_lines == moved.floor_lines and flat.extra["snapped"] == []
    assert snap_to_edges(moved, photo, 0.0) is moved
    with pytest.raises(ValueError, match="surfaces"):
        snap_to_edges(moved, photo, 1.0, ("walls",))
    with pytest.raises(ValueError, match="layout_edge_snap"):
        PlanOptions(layout_edge_snap=-1.0).resolved("floorplane", "model")


def test_select_layout_keeps_the_type_the_maps_show():
    lab = box_view(np.pi / 4, 0.0)  # two walls, floor and ceiling: LSUN type 5
    t = layout_targets(lab, boundary_sigma=1.0)
    assert t.room_type == 5
    true_fit = fit_layout(t.boundaries, 5)
    no_ceiling = fit_layout(t.boundaries, 4)
    # the maps' ceiling line is unexplained by type 4's template: a lower soft IoU
    assert fit_score(true_fit, t.boundaries) > fit_score(no_ceiling, t.boundaries) + 0.2
    probs = np.full(11, 1e-4)
    probs[4], probs[5] = 0.6, 0.4  # the head prefers the wrong type
    assert select_layout(t.boundaries, probs, fit_weight=0.0).room_type == 4
    chosen = select_layout(t.boundaries, probs, fit_weight=5.0)
    assert chosen.room_type == 5
    assert lsun_pixel_error(chosen.label_map(), lab) < 0.01
    logp, iou = chosen.extra["type_scores"][5]
    assert logp == pytest.approx(np.log(0.4)) and iou == pytest.approx(fit_score(true_fit,
                                                                                 t.boundaries))
    assert set(chosen.extra["type_scores"]) == {4, 5}  # the rest is below min_prob
    assert select_layout(t.boundaries, probs, fit_weight=5.0, top_k=1).room_type == 4
    with pytest.raises(ValueError, match="11 finite"):
        select_layout(t.boundaries, probs[:5], fit_weight=1.0)
    with pytest.raises(ValueError, match="fit_weight"):
        select_layout(t.boundaries, probs, fit_weight=-1.0)
    with pytest.raises(ValueError, match="differ in size"):
        fit_score(true_fit, t.boundaries[:, :-1])


def test_manhattan_line_maps_groups():
    img = np.full((120, 160, 3), 200, np.uint8)
    import cv2

    for x in (30, 80, 130):  # vertical edges
        cv2.line(img, (x, 10), (x, 110), (20, 20, 20), 2)
    for y0 in (20, 60, 100):  # lines converging to a vanishing point at (400, 60)
        cv2.line(img, (5, y0), (150, round(60 + (y0 - 60) * (400 - 150) / 395)), (20, 20, 20), 2)
    maps = manhattan_line_maps(img)
    assert maps.shape == (3, 120, 160)
    assert maps[0, 40:80, 78:83].max() > 0.5  # a vertical line in the vertical group
    assert maps[0, 25:40, 90:120].max() == 0  # the converging lines are not in it...
    assert maps[1:, 25:40, 90:120].max() > 0.5  # ...but in a horizontal group
    assert maps[1].sum() > maps[2].sum()  # the converging family is the strongest direction


@pytest.fixture
def weights(tmp_path):
    torch.manual_seed(0)
    cfg = {"in_channels": 3, "width_mult": 1 / 32, "head_hidden": 8}
    net = LayoutNet(**cfg)
    return export_layout_weights(net, cfg, {"input_size": [32, 48], "lines": False},
                                 tmp_path / "layout.pt")


def test_predictor_sizes_batches_and_errors(weights, tmp_path):
    pred = LayoutPredictor.from_weights(weights, batch_size=2)
    images = [np.zeros((48, 64, 3), np.uint8), np.full((30, 40, 3), 90, np.uint8),
              np.full((48, 64, 3), 200, np.uint8)]
    maps = pred.predict(images)
    assert [m.shape for m in maps] == [(48, 64), (30, 40), (48, 64)]
    assert all(m.dtype == np.uint8 and m.min() >= 1 for m in maps)
    with pytest.raises(ValueError, match=r"images\[0\]"):
        pred.predict([np.zeros((4, 4), np.uint8)])
    with pytest.raises(ModelUnavailableError):
        LayoutPredictor.from_weights(tmp_path / "missing.pt")
    (tmp_path / "junk.pt").write_bytes(b"junk")
    with pytest.raises(ModelUnavailableError, match="junk.pt"):
        LayoutPredictor.from_weights(tmp_path / "junk.pt")


def test_fit_aspect_feeds_each_photo_at_its_own_shape(weights, tmp_path):
    """``aspect="fit"``: a photo within 2 % of the input's aspect ratio at the input's size,
    a narrower one at the full input height, a wider one at the full width (hand-worked for
    the 32 x 48 input); photos are batched by input size and come back in order, at their
    own sizes. The weights file's ``meta.aspect`` is the default."""
    stretch = LayoutPredictor.from_weights(weights)
    fit = LayoutPredictor.from_weights(weights, aspect="fit")
    assert stretch.aspect == "stretch" and stretch.input_size_for((64, 48, 3)) == (32, 48)
    assert fit.input_size_for((64, 96, 3)) == (32, 48)
    assert fit.input_size_for((65, 96, 3)) == (32, 48)  # within 2 %
    assert fit.input_size_for((64, 48, 3)) == (32, 24)  # 3:4: 32 * 48 / 64
    assert fit.input_size_for((36, 64, 3)) == (27, 48)  # 16:9: 48 * 36 / 64
    assert fit.input_size_for((64, 4, 3)) == (32, 8)  # at least 8 px
    images = [np.full((64, 48, 3), 90, np.uint8), np.full((64, 96, 3), 90, np.uint8),
              np.full((64, 48, 3), 30, np.uint8)]
    maps = fit.predict_full(images)
    assert [m.labels.shape for m in maps] == [(64, 48), (64, 96), (64, 48)]
    assert maps[0].boundary.shape[-2:] == (32, 24) and maps[1].boundary.shape[-2:] == (32, 48)
    np.testing.assert_array_equal(maps[1].boundary, stretch.predict_full(images[1:2])[0].boundary)
    np.testing.assert_array_equal(maps[2].boundary, fit.predict_full(images[2:])[0].boundary)
    with pytest.raises(ValueError, match="aspect"):
        LayoutPredictor.from_weights(weights, aspect="keep")
    blob = torch.load(weights, weights_only=False)
    blob["meta"]["aspect"] = "fit"
    torch.save(blob, tmp_path / "fit.pt")
    assert LayoutPredictor.from_weights(tmp_path / "fit.pt").aspect == "fit"


def test_griha_layout_command(weights, tmp_path):
    img = tmp_path / "photo.png"
    Image.fromarray(np.full((48, 64, 3), 120, np.uint8)).save(img)
    out = tmp_path / "out"
    assert griha_main(["layout", str(img), "--out", str(out), "--weights", str(weights)]) == 0
    assert np.asarray(Image.open(out / "photo.png")).shape == (48, 64)
    assert (out / "photo_overlay.jpg").is_file()
    assert "photo.png" in json.loads((out / "layouts.json").read_text())
    assert griha_main(["layout", str(tmp_path / "nope.png"), "--out", str(out),
                       "--weights", str(weights)]) == 2


def test_flip_tta_is_mirror_consistent(tmp_path):
    torch.manual_seed(0)
    cfg = {"in_channels": 3, "width_mult": 1 / 4, "head_hidden": 8, "norm": "batch"}
    path = export_layout_weights(LayoutNet(**cfg), cfg, {"input_size": [32, 48], "lines": False},
                                 tmp_path / "w.pt")
    img = np.random.default_rng(0).integers(0, 255, (48, 64, 3), dtype=np.uint8)
    pair = [img, np.ascontiguousarray(img[:, ::-1])]
    a, b = LayoutPredictor.from_weights(path, flip_tta=True).predict_full(pair)
    # Averaging a photo with its mirror makes the maps of mirrored photos mirror images.
    np.testing.assert_allclose(a.boundary, b.boundary[:, :, ::-1], atol=1e-5)
    np.testing.assert_allclose(a.room_type_probs, b.room_type_probs, atol=1e-6)
    p, q = LayoutPredictor.from_weights(path, flip_tta=False).predict_full(pair)
    assert not np.allclose(p.boundary, q.boundary[:, :, ::-1], atol=1e-5)  # not by itself


def test_depth_input_network_starts_as_the_rgb_one_and_takes_depth_maps(tmp_path):
    from griha.models.nets.layoutnet import pad_input_channels

    torch.manual_seed(0)
    cfg = {"in_channels": 3, "width_mult": 1 / 4, "head_hidden": 8, "norm": "batch"}
    rgb = LayoutNet(**cfg).eval()
    rgbd = LayoutNet(**{**cfg, "in_channels": 4}).eval()
    rgbd.load_state_dict(pad_input_channels(rgb.state_dict(), rgbd))
    x = torch.rand(2, 4, 32, 48)
    # zero weights on the new channel: whatever the depth, the RGB network's output
    np.testing.assert_allclose(rgbd(x)["boundary"].detach(), rgb(x[:, :3])["boundary"].detach(),
                               atol=1e-6)
    assert pad_input_channels(rgbd.state_dict(), rgbd) is not None
    with pytest.raises(ValueError, match="take 4 input channels, the network 3"):
        pad_input_channels(rgbd.state_dict(), rgb)

    path = export_layout_weights(rgbd, {**cfg, "in_channels": 4},
                                 {"input_size": [32, 48], "lines": False, "depth_input": True},
                                 tmp_path / "w.pt")
    pred = LayoutPredictor.from_weights(path, flip_tta=False)
    assert pred.depth_input
    img = np.random.default_rng(0).integers(0, 255, (48, 64, 3), dtype=np.uint8)
    near, far = np.full((48, 64), 2.0), np.full((24, 32), 6.0)
    a, b = pred.predict_full([img, img], depths=[near, far])
    # a constant depth is the same channel at any scale and size: the same maps
    np.testing.assert_allclose(a.boundary, b.boundary, atol=1e-6)
    with pytest.raises(ValueError, match="expected 2 maps"):
        pred.predict_full([img, img], depths=[near])
    # without depth maps it runs the (bundled) depth network itself
    assert pred.predict([img])[0].shape == (48, 64)


def test_floor_line_support_hand_worked():
    """A 10-row, 4-column map with the fitted wall-floor edge between rows 4 and 5 (wall above,
    floor below) in columns 0-2; column 3 is all wall (no line) and is not counted.

    Column 0: a sharp ridge of 0.9 on row 4 and nothing else: 0.9 * 1 = 0.9.
    Column 1: 0.5 on row 4 and 0.5 on row 9 (outside the 3-row window, rows 2-7): the peak
    0.5 times the share 0.5 / 1.0 = 0.25.
    Column 2: a smear of 0.2 on every row: the peak 0.2 times the share 6 * 0.2 / 2.0 = 0.12.
    Mean (0.9 + 0.25 + 0.12) / 3."""
    b = np.zeros((3, 10, 4))
    b[1, 4, 0] = 0.9
    b[1, 4, 1] = b[1, 9, 1] = 0.5
    b[1, :, 2] = 0.2
    lab = np.full((10, 4), 3)
    lab[5:, :3] = 1
    assert floor_line_support(b, lab) == pytest.approx((0.9 + 0.25 + 0.12) / 3)
    assert np.isnan(floor_line_support(b, np.full((10, 4), 3)))  # no wall-floor line
    with pytest.raises(ValueError, match="boundary"):
        floor_line_support(b[:2], lab)
