"""eval/photo_blame.py: room errors by hand, and one run on the bundled offices sample."""

import csv
import shutil
import types

import numpy as np
import pytest

from _helpers import REPO_ROOT, load_script


def _module():
    return load_script("eval/photo_blame.py")


def test_room_errors_are_signed_percent_of_the_true_area():
    """A 2 x 4 m room against a true 6 m²: +33.3 %; a 2 x 2.7 m one: -10 %; an unsolved
    room and a room the truth does not have are left out."""
    pb = _module()
    rect = lambda w, h: np.array([[0, 0], [w, 0], [w, h], [0, h]], float)  # noqa: E731
    result = types.SimpleNamespace(rooms=[
        types.SimpleNamespace(id="a", polygon=rect(2, 4)),
        types.SimpleNamespace(id="b", polygon=rect(2, 2.7)),
        types.SimpleNamespace(id="c", polygon=None),
        types.SimpleNamespace(id="d", polygon=rect(1, 1)),
    ])
    errs = pb.room_errors(result, {"a": 6.0, "b": 6.0, "c": 6.0})
    assert errs == pytest.approx({"a": 100 / 3, "b": -10.0})


def test_gallery_has_two_photos_a_row_with_both_layouts_drawn(tmp_path):
    """Three 32 x 24 photos at 320 px wide (240 high, an 18 px caption bar): two rows of two
    tiles (the fourth blank), 2 x 258 by 640; the true layout's border red, the learned
    one's green (drawn last, so it wins where both lie)."""
    import cv2

    pb = _module()
    img = np.full((24, 32, 3), 128, np.uint8)
    true = np.where(np.arange(32)[None, :] < 16, 3, 4).repeat(24, 0)
    learned = np.where(np.arange(32)[None, :] < 20, 3, 4).repeat(24, 0)
    path = pb.write_gallery(tmp_path / "g.png", [(img, true, learned, "a")] * 3)
    sheet = cv2.imread(str(path))[..., ::-1]
    assert sheet.shape == (516, 640, 3)
    row = sheet[18 + 120]  # the first tile's middle row, columns scaled by 10
    assert row[155][0] > 150 and row[155][1] < 100  # the true border (column 15) red
    assert row[195][1] > 150 and row[195][0] < 100  # the learned border (column 19) green
    assert (sheet[258:, 320:] == 255).all()  # the blank fourth tile


@pytest.mark.slow
def test_sample_run_lists_each_photo_of_each_room_over_the_threshold(tmp_path):
    pb = _module()
    bench = tmp_path / "bench"
    shutil.copytree(REPO_ROOT / "data" / "samples" / "offices", bench / "offices_900000_s")
    out = tmp_path / "blame"
    assert pb.main(["--bench", str(bench), "--presets", "offices", "--min-error", "2",
                    "--out", str(out)]) == 0
    rows = list(csv.DictReader(open(out.with_suffix(".csv"))))
    from griha.io import read_capture

    cap = read_capture(bench / "offices_900000_s")
    rooms = {r["room"] for r in rows}
    assert rooms and all(abs(float(r["room_error"])) > 2 for r in rows)
    for room in rooms:  # every photo of an examined room once, and only its photos
        assert sorted(r["photo"] for r in rows if r["room"] == room) == sorted(
            f.id for f in cap.frames_of(room))
    text = out.with_suffix(".md").read_text()
    assert f"| offices | 1 | {len(cap.rooms)} | {len(rooms)} |" in text
    assert out.with_suffix(".png").is_file()
