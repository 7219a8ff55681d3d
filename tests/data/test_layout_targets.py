"""Layout targets from hand-drawn label maps."""

import json

import numpy as np
import pytest
import torch

from griha.data.layout_box import box_room_labels, write_box_capture
from griha.data.layout_targets import (
    CORNER_KINDS,
    boundary_lines,
    boundary_maps,
    corner_heatmaps,
    export_targets,
    layout_corners,
    layout_targets,
    relabel_walls_left_to_right,
    resize_labels,
    room_type,
)


def two_wall_room() -> np.ndarray:
    """10x12 map: ceiling rows 0-1, walls split at column 5|6, floor rows 7-9 (LSUN type 5)."""
    lab = np.zeros((10, 12), np.uint8)
    lab[:, :6] = 3
    lab[:, 6:] = 4
    lab[:2] = 2
    lab[7:] = 1
    return lab


def test_two_wall_corners_and_type():
    lab = two_wall_room()
    c = layout_corners(lab, min_area=0.0)
    got = {
        (CORNER_KINDS[k], float(u), float(v))
        for (u, v), k in zip(c.points, c.kinds, strict=True)
    }
    assert got == {
        ("ceiling_junction", 5.5, 1.5),
        ("floor_junction", 5.5, 6.5),
        ("ceiling_edge_end", 0.0, 1.5),
        ("ceiling_edge_end", 11.0, 1.5),
        ("floor_edge_end", 0.0, 6.5),
        ("floor_edge_end", 11.0, 6.5),
    }
    assert room_type(lab) == 5


def test_a_ceiling_sliver_leaves_the_wall_wall_line_its_top_end():
    # 40x40, walls split at column 19|20, floor rows 30-39; a ceiling sliver of 2 pixels
    # (0.125 % < min_area) at the top of the wall-wall line, as a rendered corner shows it.
    lab = np.zeros((40, 40), np.uint8)
    lab[:, :20] = 3
    lab[:, 20:] = 4
    lab[30:] = 1
    lab[0, 19:21] = 2
    assert room_type(lab) == 4  # two walls and the floor: 4 keypoints in LSUN's template
    c = layout_corners(lab)
    got = {(CORNER_KINDS[k], float(u), float(v))
           for (u, v), k in zip(c.points, c.kinds, strict=True)}
    # The sliver's pixels join the wall nearest to each (the wall-wall line runs through to
    # the top border, between columns 19 and 20), instead of leaving a hole that took the
    # line's top end away.
    assert got == {("floor_junction", 19.5, 29.5), ("floor_edge_end", 0.0, 29.5),
                   ("floor_edge_end", 39.0, 29.5), ("wall_edge_top", 19.5, 0.0)}


def test_boundary_lines_hand_made():
    lab = two_wall_room()
    lines = boundary_lines(lab)
    ww = np.zeros((10, 12), bool)
    ww[2:7, 5:7] = True
    np.testing.assert_array_equal(lines[0], ww)
    wf = np.zeros((10, 12), bool)
    wf[6:8, :] = True
    np.testing.assert_array_equal(lines[1], wf)
    wc = np.zeros((10, 12), bool)
    wc[1:3, :] = True
    np.testing.assert_array_equal(lines[2], wc)
    widened = boundary_maps(lab, sigma=1.0)
    assert widened[1, 5, 0] == pytest.approx(np.exp(-0.5))  # one pixel from the line
    assert widened[1, 6, 3] == 1.0


@pytest.mark.parametrize(
    ("walls", "floor", "ceiling", "expected", "n_keypoints"),
    [(3, True, True, 0, 8), (3, True, False, 1, 6), (2, True, False, 4, 4),
     (1, True, True, 6, 4), (2, False, False, 10, 2), (1, True, False, 9, 2),
     (4, True, True, -1, None)],
)
def test_room_types_of_drawn_maps(walls, floor, ceiling, expected, n_keypoints):
    h, w = 30, 40
    lab = np.zeros((h, w), np.uint8)
    for i in range(walls):
        lab[:, i * w // walls:(i + 1) * w // walls] = 3 + i
    if ceiling:
        lab[:5] = 2
    if floor:
        lab[24:] = 1
    assert room_type(lab) == expected
    if n_keypoints is not None:
        assert len(layout_corners(lab).points) == n_keypoints


def test_box_room_render_types_and_flip():
    h, w = 96, 128
    f = 0.8 * w
    K = np.array([[f, 0, (w - 1) / 2], [0, f, (h - 1) / 2], [0, 0, 1.0]])
    yaw = np.pi / 4
    pos = (2 + 1.2 * np.sin(yaw), 1.4, -2 + 1.2 * np.cos(yaw))
    lab = box_room_labels(K, (h, w), (4.0, 4.0, 2.6), pos, yaw)
    t = layout_targets(lab)
    assert t.room_type == 5 and len(t.corners.points) == 6
    # Symmetric view of a square room: the wall-wall junctions lie on the centre column.
    junctions = t.corners.points[t.corners.kinds < 2]
    np.testing.assert_allclose(junctions[:, 0], (w - 1) / 2, atol=1.0)
    # A horizontal flip mirrors the corners and keeps the room type.
    tf = layout_targets(lab[:, ::-1])
    assert tf.room_type == t.room_type
    mirrored = np.sort((w - 1) - t.corners.points[:, 0])
    np.testing.assert_allclose(np.sort(tf.corners.points[:, 0]), mirrored, atol=1e-9)
    np.testing.assert_allclose(tf.boundaries, t.boundaries[:, :, ::-1], atol=1e-9)


def test_heatmap_peak_and_relabel():
    c = layout_corners(two_wall_room(), min_area=0.0)
    maps = corner_heatmaps(c, (10, 12), sigma=1.0)
    assert maps.shape == (6, 10, 12)
    assert maps[3, 6, 0] == pytest.approx(np.exp(-0.125))  # 0.5 px from (0, 6.5)
    assert relabel_walls_left_to_right(np.array([[9, 9, 4]], np.uint8)).tolist() == [[3, 3, 4]]


def test_bad_input():
    with pytest.raises(ValueError, match="integer"):
        room_type(np.zeros((4, 4), np.float32))
    with pytest.raises(ValueError, match="non-empty"):
        layout_corners(np.zeros((3,), np.uint8))


def test_export_targets(tmp_path):
    cap = write_box_capture(tmp_path / "cap", n_frames=3, size=(48, 64))
    path = export_targets(cap, tmp_path / "targets")
    data = json.loads(path.read_text())
    assert set(data["frames"]) == {"f000", "f001", "f002"}
    assert (tmp_path / "targets" / "boundary" / "f000.png").is_file()
    with pytest.raises(ValueError, match="capture folder"):
        export_targets(cap, cap)


def test_crop_augmentation_stretches_a_window_back_to_the_input_size():
    from griha.data.layout import Augment

    h, w = 12, 16
    labels = np.zeros((h, w), np.uint8)
    labels[:, :8] = 3                         # left wall | right wall at u = 8
    labels[:, 8:] = 4
    image = np.repeat(labels[..., None] * 40, 3, axis=2).astype(np.uint8)
    aug = Augment(flip=0.0, rotate_deg=0.0, gamma=1.0, jitter=0.0, crop=1.0,
                  crop_width=(0.5, 0.5), crop_height=(0.5, 0.5))
    seen = set()
    for seed in range(20):
        img, lab = aug(image, labels, np.random.default_rng(seed))
        assert img.shape == (h, w, 3) and lab.shape == (h, w)
        assert set(np.unique(lab)) <= {3, 4}
        cols = np.flatnonzero((lab == 4).all(0))
        rows_kept = (lab == lab[:1]).all(1).all()
        assert rows_kept                      # every row the same: only a crop and stretch
        seen.add(int(cols[0]) if len(cols) else w)
        # the image moves with the labels (linear interpolation blurs the edge column only)
        assert np.mean(img[..., 0] == lab.astype(int) * 40) >= 0.85
    assert len(seen) > 3                      # the window moves: the wall edge lands anywhere
    off = Augment(flip=0.0, rotate_deg=0.0, gamma=1.0, jitter=0.0)
    np.testing.assert_array_equal(off(image, labels, np.random.default_rng(0))[1], labels)


def test_degradation_augmentations_blur_add_noise_and_compress_the_photo_only():
    from griha.data.layout import Augment

    h, w = 48, 64
    labels = np.full((h, w), 3, np.uint8)
    labels[30:] = 1
    checker = ((np.indices((h, w)).sum(0) % 2) * 200 + 28).astype(np.uint8)
    image = np.repeat(checker[..., None], 3, axis=2)
    plain = dict(flip=0.0, rotate_deg=0.0, gamma=1.0, jitter=0.0)
    rng = np.random.default_rng
    # off (the default): the photo as it was, and no random numbers drawn for them
    out, lab = Augment(**plain)(image, labels, rng(0))
    np.testing.assert_array_equal(out, image)
    np.testing.assert_array_equal(lab, labels)
    # a 1 px blur flattens a 1 px checkerboard: levels 28 / 228 -> within 40 of 128
    out, lab = Augment(**plain, blur=1.0, blur_sigma=(1.0, 1.0))(image, labels, rng(0))
    np.testing.assert_array_equal(lab, labels)
    assert np.abs(out[4:-4, 4:-4].astype(int) - 128).max() < 40
    # noise of at most 8 levels on a flat grey photo: mean kept, spread 0 < std <= 8
    flat = np.full((h, w, 3), 128, np.uint8)
    out, _ = Augment(**plain, noise=8.0)(flat, labels, rng(1))
    assert abs(out.mean() - 128) < 0.5 and 0 < out.std() <= 8
    # JPEG at quality 95 keeps a smooth photo within a few levels; at 5 it does not
    ramp = np.repeat(np.linspace(40, 200, w, dtype=np.float32)[None, :, None], h, 0)
    ramp = np.repeat(ramp, 3, 2).astype(np.uint8)
    hi, _ = Augment(**plain, jpeg=1.0, jpeg_quality=(95, 95))(ramp, labels, rng(0))
    lo, _ = Augment(**plain, jpeg=1.0, jpeg_quality=(5, 5))(checker[..., None].repeat(3, 2),
                                                            labels, rng(0))
    assert hi.dtype == np.uint8 and hi.shape == ramp.shape
    assert np.abs(hi.astype(int) - ramp).max() <= 4
    assert np.abs(lo.astype(int) - checker[..., None]).mean() > 10


def test_hidden_floor_columns_find_furniture_in_front_of_the_walls_foot():
    """A level camera 1.5 m above the floor facing a wall 4 m away; a box 1 m in front of the
    wall's foot in the right half of the photo (depth 3 m where the floor should be)."""
    from griha.data.layout_targets import hidden_floor_columns
    from griha.geometry.camera import quat_from_yaw_pitch_roll
    from griha.geometry.raycast import render_room

    K = np.array([[100.0, 0.0, 80.0], [0.0, 100.0, 60.0], [0.0, 0.0, 1.0]])
    room = np.array([[-3.0, -1.0], [3.0, -1.0], [3.0, 4.0], [-3.0, 4.0]])
    q = quat_from_yaw_pitch_roll(0.0, 0.0, 0.0)
    t = np.array([0.0, 1.5, 0.0])
    labels, depth = render_room(room, K, 160, 120, t, q, 0.0, 2.8)
    # the wall's foot 4 m ahead: v = 60 + 100 * 1.5 / 4 = 97.5, so the first floor row is 98
    assert (labels[97, 10:150] >= 3).all() and (labels[98, 10:150] == 1).all()
    none = hidden_floor_columns(labels, depth, K, q, t, floor_y=0.0)
    assert not none.any()                     # the empty room: nothing hidden
    cluttered = depth.copy()
    cluttered[90:, 100:] = np.minimum(cluttered[90:, 100:], 3.0)
    hidden = hidden_floor_columns(labels, cluttered, K, q, t, floor_y=0.0)
    np.testing.assert_array_equal(hidden, np.arange(160) >= 100)
    unknown = cluttered.copy()
    unknown[:, 120:] = 0.0                    # no depth: never hidden
    assert hidden_floor_columns(labels, unknown, K, q, t, 0.0).sum() == 20
    with pytest.raises(ValueError, match="differ in size"):
        hidden_floor_columns(labels, depth[:-1], K, q, t, 0.0)


def test_dataset_weighs_the_wall_floor_channel_where_the_boundary_is_hidden(tmp_path):
    from griha.data.layout import LayoutDataset
    from griha.geometry.fixtures import square_room, write_fixture_capture
    from griha.io import read_capture
    from griha.io.capture import write_depth_png

    root = write_fixture_capture(tmp_path / "cap", square_room(), width=64, height=48,
                                 focal=52.5)
    cap = read_capture(root)
    frame = cap.frames[0]
    depth = cap.load_depth(frame)
    depth[:, 40:] = np.minimum(depth[:, 40:], 0.5)  # something 0.5 m away in columns 40..63
    write_depth_png(cap.path(frame.depth), depth)
    plain = LayoutDataset([root], input_size=(48, 64))[0]
    assert torch.all(plain["boundary_weight"] == 1.0)
    item = LayoutDataset([root], input_size=(48, 64), hidden_weight=2.0)[0]
    w = item["boundary_weight"].numpy()
    assert (w[0] == 1).all() and (w[2] == 1).all()
    cols = np.flatnonzero((w[1] == 3.0).all(0))
    has_floor = (cap.load_layout(frame) == 1).any(0)
    np.testing.assert_array_equal(cols, np.flatnonzero(has_floor & (np.arange(64) >= 40)))
    assert (w[1][:, :40] == 1.0).all()
    assert int(item["labels"].max()) < 128     # the carrying bit is gone from the targets


def _edge_shift(resize, src_rows: int = 240, dst_rows: int = 120) -> float:
    """Mean signed shift (source pixels, + down) of a wall-floor edge after ``resize``,
    over every edge position: the output's first floor row ``r`` puts the edge at output
    coordinate ``r - 0.5``, i.e. source coordinate ``(r - 0.5 + 0.5) s - 0.5``."""
    s = src_rows / dst_rows
    shifts = []
    for first_floor in range(1, src_rows):
        lab = np.full((src_rows, 3), 3, np.uint8)
        lab[first_floor:] = 1
        small = resize(lab)[:, 1]
        r = int(np.argmax(small == 1)) if (small == 1).any() else dst_rows
        shifts.append(r * s - 0.5 - (first_floor - 0.5))
    return float(np.mean(shifts))


def test_resize_labels_keeps_edges_in_place_where_opencv_nearest_moves_them():
    import cv2

    # an even factor: the edge at source row E - 0.5 lands at output coordinate E/2 - 0.5, a
    # pixel edge for even E, a pixel centre for odd E (where either neighbour is half a pixel
    # off); OpenCV takes the first pixel of each block, always the lower one (+0.5 px)
    nearest = _edge_shift(lambda m: cv2.resize(m, (3, 120), interpolation=cv2.INTER_NEAREST))
    assert nearest == pytest.approx(0.5, abs=0.01)
    assert _edge_shift(lambda m: resize_labels(m, (120, 3))) == pytest.approx(0.0, abs=0.01)
    # a non-integer factor (a 16:9 crop stretched back): unbiased too, within a pixel
    shift = _edge_shift(lambda m: resize_labels(m, (90, 3)), src_rows=240, dst_rows=90)
    assert abs(shift) < 0.1
    # exact where the edge falls between output pixels: 4 wall rows of 8 -> 2 of 4
    lab = np.array([[3], [3], [3], [3], [1], [1], [1], [1]], np.uint8)
    assert resize_labels(lab, (4, 1))[:, 0].tolist() == [3, 3, 1, 1]
    assert resize_labels(lab, (8, 1)).tolist() == lab.tolist()  # identity at the same size
    assert resize_labels(lab, (16, 1))[:, 0].tolist() == [3] * 8 + [1] * 8
    with pytest.raises(ValueError, match="size"):
        resize_labels(lab, (0, 1))


def test_dataset_resizes_labels_centre_aligned_or_as_opencv_did(tmp_path):
    import cv2

    from griha.data.layout import LayoutDataset
    from griha.geometry.fixtures import square_room, write_fixture_capture
    from griha.io import read_capture

    root = write_fixture_capture(tmp_path / "cap", square_room(), width=64, height=48,
                                 focal=52.5)
    full = read_capture(root).load_layout(read_capture(root).frames[0])
    assert (resize_labels(full, (24, 32))
            != cv2.resize(full, (32, 24), interpolation=cv2.INTER_NEAREST)).any()
    for how, want in (("centre", resize_labels(full, (24, 32))),
                      ("opencv", cv2.resize(full, (32, 24), interpolation=cv2.INTER_NEAREST))):
        ds = LayoutDataset([root], input_size=(24, 32), label_resize=how)
        np.testing.assert_array_equal(ds._load(0)[1], want)
    with pytest.raises(ValueError, match="label_resize"):
        LayoutDataset([root], input_size=(24, 32), label_resize="linear")


def test_depth_channel_is_log_depth_about_its_median():
    from griha.data.layout import DEPTH_CLIP, depth_channel

    e = np.e
    d = np.array([[1.0, e, e**2], [0.0, np.nan, e**9]])
    # valid: 1, e, e^2, e^9 -> logs 0, 1, 2, 9, median 1.5
    np.testing.assert_allclose(depth_channel(d),
                               [[-1.5, -0.5, 0.5], [0.0, 0.0, DEPTH_CLIP]], atol=1e-6)
    np.testing.assert_allclose(depth_channel(3.7 * d), depth_channel(d), atol=1e-5)  # scale-free
    assert not depth_channel(np.zeros((2, 2))).any()


def test_augment_moves_a_depth_map_with_the_photo():
    from griha.data.layout import Augment, prepare_input

    rng = np.random.default_rng
    image = rng(0).integers(0, 255, (24, 32, 3), dtype=np.uint8)
    labels = np.ones((24, 32), np.uint8)
    depth = np.tile(np.arange(1, 33, dtype=np.float32), (24, 1))  # grows to the right
    aug = Augment(flip=1.0, rotate_deg=0.0, gamma=1.0, jitter=0.0)
    img2, _, dep2 = aug(image, labels, rng(5), depth)
    np.testing.assert_array_equal(img2, image[:, ::-1])
    np.testing.assert_array_equal(dep2, depth[:, ::-1])
    # the depth draws nothing: the photo's augmentation is the same without it
    full = Augment(crop=1.0)
    a = full(image, labels, rng(7), depth)
    b = full(image, labels, rng(7))
    np.testing.assert_array_equal(a[0], b[0])
    assert a[2].shape == (24, 32) and len(b) == 2
    x = prepare_input(image, (12, 16), False, depth)
    assert x.shape == (4, 12, 16)
    with pytest.raises(ValueError, match="differs from the labels"):
        aug(image, labels, rng(0), depth[:, :5])
