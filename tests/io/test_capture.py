import hashlib
import json

import numpy as np
import pytest
from PIL import Image

from griha.io import (
    CaptureError,
    read_capture,
    read_depth_png,
    validate_capture,
    write_capture,
    write_depth_png,
)


def _tree_digest(root):
    h = hashlib.sha256()
    for p in sorted(root.rglob("*")):
        if p.is_file():
            h.update(str(p.relative_to(root)).encode())
            h.update(p.read_bytes())
    return h.hexdigest()


def test_valid_capture_reads(capture_dir):
    cap = read_capture(capture_dir)
    assert cap.rooms == ["r1", "r2"]
    assert len(cap.frames_of("r1", "corner")) == 4
    assert len(cap.frames_of("r1", "door")) == 1
    assert cap.device_model == "Pixel 2 XL"
    assert cap.floor_y == pytest.approx(-1.4)
    assert cap.intrinsics.width == 64
    np.testing.assert_allclose(np.linalg.norm(cap.frames[0].pose.q), 1.0)
    assert cap.frames[-1].doors == ()
    assert cap.frame("f0004").doors == ((10.0, 5.0, 30.0, 45.0),)
    depth = cap.load_depth(cap.frames[0])
    assert depth.dtype == np.float32 and depth.shape == (48, 64)
    assert depth[0, 0] == pytest.approx(2.0)
    assert cap.load_layout(cap.frames[0]).max() == 3
    assert cap.load_image(cap.frames[0]).shape == (48, 64, 3)


def test_reading_never_writes(capture_dir):
    before = _tree_digest(capture_dir)
    read_capture(capture_dir)
    validate_capture(capture_dir)
    assert _tree_digest(capture_dir) == before


def test_round_trip(capture_dir, tmp_path):
    cap = read_capture(capture_dir)
    write_capture(cap, capture_dir)  # rewrite in place from the parsed object
    again = read_capture(capture_dir)
    assert again.frames == cap.frames
    assert again.intrinsics == cap.intrinsics
    assert again.floor_y == cap.floor_y


def test_quaternions_are_normalised(broken_capture):
    def mutate(data, root):
        data["frames"][0]["pose"]["rotation"] = [0.0, 0.0, 0.0, 1.0005]

    cap = read_capture(broken_capture(mutate))
    assert np.linalg.norm(cap.frames[0].pose.q) == pytest.approx(1.0)


def _problems(root):
    with pytest.raises(CaptureError) as info:
        read_capture(root)
    return info.value.problems


@pytest.mark.parametrize(
    "mutate, expected",
    [
        (lambda d, r: d["frames"][3]["pose"].__setitem__("rotation", [0, 0, 1]),
         "capture.json: frames[3].pose.rotation: expected 4 numbers, got 3"),
        (lambda d, r: d["frames"][0]["pose"].__setitem__("rotation", [0, 0, 0, 1.1]),
         "frames[0].pose.rotation: expected a unit quaternion"),
        (lambda d, r: d["frames"][1]["pose"].__setitem__("translation", [0, "a", 0]),
         "frames[1].pose.translation: expected 3 finite numbers"),
        (lambda d, r: (r / d["frames"][2]["image"]).unlink(),
         "frames[2].image: file 'images/f0002.png' does not exist"),
        (lambda d, r: Image.new("RGB", (32, 48)).save(r / d["frames"][2]["image"]),
         "frames[2].image: expected image size 64x48 (intrinsics), got 32x48"),
        (lambda d, r: d["frames"][5].__setitem__("id", "f0000"),
         "frames[5].id: duplicate frame id 'f0000' (also frames[0])"),
        (lambda d, r: d["frames"][1].__setitem__("kind", "window"),
         "frames[1].kind: expected one of ['corner', 'door'], got 'window'"),
        (lambda d, r: [d["frames"][i].__setitem__("room", "r9") for i in (0, 1)],
         "room 'r9': expected at least 3 'corner' frames, got 2"),
        (lambda d, r: d.__setitem__("format", "other"),
         "format: expected 'griha-capture', got 'other'"),
        (lambda d, r: d.__setitem__("version", 2), "version: expected 1, got 2"),
        (lambda d, r: d["intrinsics"].pop("fx"), "intrinsics.fx: required field is missing"),
        (lambda d, r: d["intrinsics"].__setitem__("fy", -1), "intrinsics.fy: expected a positive"),
        (lambda d, r: d["frames"][0].pop("pose"), "frames[0].pose: required field is missing"),
        (lambda d, r: d["frames"][0].__setitem__("doors", [[30, 5, 10, 45]]),
         "frames[0].doors[0]: expected u0 < u1"),
        (lambda d, r: d["frames"][0].__setitem__("doors", [[0, 0, 10]]),
         "frames[0].doors[0]: expected 4 numbers, got 3"),
        (lambda d, r: d["frames"][0].__setitem__("image", "/etc/passwd"),
         "frames[0].image: expected a path relative to the capture folder"),
        (lambda d, r: d["frames"][0].__setitem__("image", "../x.png"),
         "frames[0].image: expected a path inside the capture folder"),
        (lambda d, r: d.__setitem__("floor_y", "low"), "floor_y: expected a finite number"),
        (lambda d, r: d.__setitem__("frames", []), "frames: expected at least one frame"),
    ],
    ids=["quat-len", "quat-norm", "translation", "missing-image", "image-size", "dup-id",
         "kind", "room-2-corners", "format", "version", "intrinsics-missing",
         "intrinsics-negative", "pose-missing", "door-order", "door-len", "abs-path",
         "escape-path", "floor-y", "no-frames"],
)
def test_broken_variants(broken_capture, mutate, expected):
    problems = _problems(broken_capture(mutate))
    assert any(expected in p for p in problems), problems


def test_depth_and_layout_types(broken_capture):
    import cv2

    def mutate(data, root):
        cv2.imwrite(str(root / data["frames"][0]["depth"]), np.zeros((48, 64), np.uint8))
        cv2.imwrite(str(root / data["frames"][1]["layout"]), np.zeros((48, 64), np.uint16))
        cv2.imwrite(str(root / data["frames"][2]["depth"]), np.zeros((10, 64), np.uint16))

    problems = _problems(broken_capture(mutate))
    assert any("frames[0].depth: expected a single-channel uint16 PNG" in p for p in problems)
    assert any("frames[1].layout: expected a single-channel uint8 PNG" in p for p in problems)
    assert any("frames[2].depth: expected size 64x48 (intrinsics) or a depth map of the same "
               "aspect ratio, got 64x10" in p for p in problems)


def test_a_depth_map_at_a_lower_resolution_is_read_at_the_image_size(broken_capture):
    """A 16x12 depth file for a 64x48 photo (a phone's depth API's resolution): valid; read
    as 64x48, bilinear inside and between valued pixels (a ramp stays a ramp), holes (0) kept
    and never blended into their neighbours."""
    ramp = np.tile(np.linspace(1.0, 4.0, 16, dtype=np.float32), (12, 1))
    ramp[6:, 12:] = 0.0  # no value there

    def mutate(data, root):
        write_depth_png(root / data["frames"][0]["depth"], ramp)

    cap = read_capture(broken_capture(mutate))
    depth = cap.load_depth(cap.frames[0])
    assert depth.shape == (48, 64)
    assert depth[2, 30] == pytest.approx((depth[2, 29] + depth[2, 31]) / 2, abs=1e-3)  # linear
    assert depth[:, :40].min() == pytest.approx(1.0) and depth[0, 40:].max() <= 4.0 + 1e-3
    hole = depth[30:, 52:]  # nearest to the 0 pixels: 0, never between 0 and a value
    assert np.all((hole == 0) | (hole >= 3.0))
    # the hole covers exactly the photo pixels whose centres lie in it (4x: rows 24-47,
    # columns 48-63), no fewer and no more
    assert (depth[24:, 48:] == 0).all()
    assert (depth[:24] > 0).all() and (depth[:, :48] > 0).all()


def test_all_problems_reported_at_once(broken_capture):
    def mutate(data, root):
        data["frames"][0]["kind"] = "bogus"
        data["frames"][1]["pose"]["rotation"] = [1, 2]

    problems = _problems(broken_capture(mutate))
    assert len(problems) >= 2


def test_frame_intrinsics_override(broken_capture):
    def mutate(data, root):
        data["frames"][0]["intrinsics"] = {"width": 32, "height": 24, "fx": 25.0, "fy": 25.0,
                                           "cx": 15.5, "cy": 11.5}
        Image.new("RGB", (32, 24)).save(root / data["frames"][0]["image"])
        del data["frames"][0]["depth"], data["frames"][0]["layout"]

    cap = read_capture(broken_capture(mutate))
    assert cap.frames[0].intrinsics.width == 32
    assert cap.frames[1].intrinsics.width == 64
    assert cap.frames[0].depth is None
    with pytest.raises(CaptureError, match=r"frames\[0\]\.depth: frame 'f0000' has no depth"):
        cap.load_depth(cap.frames[0])


def test_invalid_json(tmp_path):
    (tmp_path / "capture.json").write_text("{not json")
    with pytest.raises(CaptureError, match="invalid JSON at line 1"):
        read_capture(tmp_path)


def test_missing_folder(tmp_path):
    with pytest.raises(CaptureError, match="no such capture folder"):
        read_capture(tmp_path / "nope")


def test_ground_truth_is_validated(capture_dir):
    (capture_dir / "ground_truth.json").write_text(json.dumps({"format": "griha-plan"}))
    problems = validate_capture(capture_dir)
    assert any("ground_truth.json: version: required field is missing" in p for p in problems)


def test_depth_png_round_trip(tmp_path):
    depth = np.array([[0.0, 1.2345], [np.nan, 70.0]], np.float32)
    write_depth_png(tmp_path / "d.png", depth)
    back = read_depth_png(tmp_path / "d.png")
    np.testing.assert_allclose(back, [[0.0, 1.2345], [0.0, 65.535]], atol=6e-4)


def test_image_null_is_a_missing_required_file(broken_capture):
    problems = _problems(broken_capture(lambda d, r: d["frames"][0].__setitem__("image", None)))
    assert any("frames[0].image: expected a relative path to the photo, got null" in p
               for p in problems), problems


def test_non_utf8_json_names_the_file(tmp_path):
    (tmp_path / "capture.json").write_bytes('{"format": "caf\xe9"}'.encode("latin-1"))
    with pytest.raises(CaptureError,
                       match=r"capture\.json: expected UTF-8 JSON, but byte 15 is not UTF-8"):
        read_capture(tmp_path)


def test_a_truncated_photo_fails_when_decoded_naming_frame_and_file(capture_dir):
    cap = read_capture(capture_dir)
    f = cap.frames[2]
    path = capture_dir / f.image
    data = path.read_bytes()
    path.write_bytes(data[:data.index(b"IDAT") + 8])  # the header (size) survives, the pixels not
    with pytest.raises(CaptureError, match=r"frames\[2\]\.image: .*f0002.png cannot be decoded"):
        read_capture(capture_dir).load_image(f)


def test_palette_png_layouts_are_read_as_their_indices(capture_dir):
    """Segmentation tools write label maps as indexed PNGs: the labels are the indices."""
    cap = read_capture(capture_dir)
    f = cap.frames[1]
    labels = cap.load_layout(f)
    im = Image.fromarray(labels, mode="P")
    im.putpalette([c for k in range(256) for c in ((k * 37) % 256, (k * 91) % 256, k)])
    im.save(capture_dir / f.layout)
    back = read_capture(capture_dir)  # validation accepts it
    np.testing.assert_array_equal(back.load_layout(back.frames[1]), labels)


def test_sixteen_bit_grey_photos_are_scaled_not_clipped(capture_dir):
    """Pillow's RGB conversion of 16-bit grey clips every value above 255 to white."""
    cap = read_capture(capture_dir)
    f = cap.frames[0]
    grey = (np.arange(48 * 64).reshape(48, 64) * 21).astype(np.uint16)  # 0 .. 64491
    Image.fromarray(grey).save(capture_dir / f.image)
    rgb = read_capture(capture_dir).load_image(f)
    assert rgb.shape == (48, 64, 3) and rgb.dtype == np.uint8
    np.testing.assert_array_equal(rgb[..., 0], np.rint(grey * (255 / 65535)).astype(np.uint8))
