"""eval/door_plans.py: door variants re-placed on one plan's rooms (the offices sample)."""

import csv
import shutil

import pytest

from _helpers import REPO_ROOT, load_script


def test_variants_re_place_doors_as_full_plans_do(tmp_path):
    dp = load_script("eval/door_plans.py")
    bench = tmp_path / "bench"
    shutil.copytree(REPO_ROOT / "data" / "samples" / "offices",
                    bench / "offices_1_seeded_noise_default")
    out = tmp_path / "out" / "doors"
    # --check 1: every variant is also planned in full and must give the same doors
    assert dp.main(["--bench", str(bench), "--presets", "offices", "--check", "1",
                    "--door-weights", str(REPO_ROOT / "data" / "weights" / "door.pt"),
                    "--variant", "default", "--variant", "strict:door_score=0.95",
                    "--out", str(out)]) == 0
    rows = {r["variant"]: r for r in csv.DictReader(open(out.with_suffix(".csv")))}
    assert set(rows) == {"default", "strict"}
    assert int(rows["strict"]["doors_placed"]) <= int(rows["default"]["doors_placed"])
    assert rows["strict"]["doors_true"] == rows["default"]["doors_true"] != "0"
    text = out.with_suffix(".md").read_text()
    assert "door weights" in text and "| offices | strict |" in text
    # the capture's true layouts instead of the network's: the run says so
    assert dp.main(["--bench", str(bench), "--presets", "offices", "--layout", "oracle",
                    "--out", str(out)]) == 0
    assert "make_plan(layout='oracle'" in out.with_suffix(".md").read_text()
    with pytest.raises(SystemExit, match="not a file"):
        dp.main(["--bench", str(bench), "--door-weights", str(tmp_path / "none.pt")])
