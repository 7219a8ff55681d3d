"""eval/model_plans.py: variant parsing and one pooled run on the bundled offices sample."""

import csv
import shutil

import pytest

from _helpers import REPO_ROOT, load_script


def _module():
    return load_script("eval/model_plans.py")


def test_variants_name_plan_options_and_reject_unknown_keys():
    mp = _module()
    assert mp.parse_variant("cap:floor=capture,ceiling_rescue=none") == (
        "cap", {"floor": "capture", "ceiling_rescue": None})
    with pytest.raises(SystemExit, match="not KEY=VALUE"):
        mp.parse_variant("bad:no_such_option=1")


def test_pooled_run_scores_every_capture_once_per_variant(tmp_path):
    mp = _module()
    shutil.copytree(REPO_ROOT / "data" / "samples" / "offices",
                    tmp_path / "roots" / "offices" / "test" / "offices-test-0000")
    out = tmp_path / "out" / "plans"
    assert mp.main(["--roots", str(tmp_path / "roots"), "--splits", "test", "--presets",
                    "offices", "--variant", "default", "--variant",
                    "off:ceiling_rescue=false", "--out", str(out)]) == 0
    rows = list(csv.DictReader(open(out.with_suffix(".csv"))))
    assert [r["variant"] for r in rows] == ["default", "off"]
    assert all(0.0 <= float(r["area_mape"]) < 100.0 for r in rows)
    # the signed mean can be no larger than the mean of the absolute errors
    assert all(abs(float(r["area_bias"])) <= float(r["area_mape"]) + 1e-9 for r in rows
               if r["missing_rooms"] == "0")
    text = out.with_suffix(".md").read_text()
    assert "| offices | off | ceiling_rescue=False | 1 |" in text


def test_true_poses_run_is_marked_and_needs_synth_json(tmp_path):
    mp = _module()
    cap = tmp_path / "roots" / "offices" / "test" / "offices-test-0000"
    shutil.copytree(REPO_ROOT / "data" / "samples" / "offices", cap)
    out = tmp_path / "out" / "plans"
    args = ["--roots", str(tmp_path / "roots"), "--splits", "test", "--presets", "offices",
            "--variant", "cap:floor=capture", "--poses", "true", "--out", str(out)]
    assert mp.main(args) == 0
    rows = list(csv.DictReader(open(out.with_suffix(".csv"))))
    assert [r["poses"] for r in rows] == ["true"]
    assert "**true poses**" in out.with_suffix(".md").read_text()
    (cap / "synth.json").unlink()
    from griha.io import CaptureError

    with pytest.raises(CaptureError, match="synth.json"):
        mp.main(args)


def test_true_ceiling_is_the_mean_of_the_ground_truth_rooms_heights(tmp_path):
    """``ceiling_height=truth``: the mean ``height`` of the ground truth's rooms; a ground
    truth without them is an error that names the file."""
    from types import SimpleNamespace

    mp = _module()

    def capture(*heights):
        rooms = [SimpleNamespace(extra={} if h is None else {"height": h}) for h in heights]
        return SimpleNamespace(ground_truth=SimpleNamespace(rooms=rooms))

    assert mp._true_ceiling(capture(2.8, 3.0), tmp_path) == pytest.approx(2.9)
    for bad in (capture(2.8, None), SimpleNamespace(ground_truth=None), capture()):
        with pytest.raises(SystemExit, match="ground_truth.json: ceiling_height=truth"):
            mp._true_ceiling(bad, tmp_path)


def test_unknown_floor_run_plans_without_floor_y(tmp_path):
    """``--floor-y unknown``: the floor comes from the depth network (the plan's warning says
    so), the variants of ``estimated_floor`` differ, and the table says how it was run."""
    mp = _module()
    cap = tmp_path / "roots" / "offices" / "test" / "offices-test-0000"
    shutil.copytree(REPO_ROOT / "data" / "samples" / "offices", cap)
    out = tmp_path / "out" / "plans"
    assert mp.main(["--roots", str(tmp_path / "roots"), "--splits", "test", "--presets",
                    "offices", "--variant", "default", "--variant",
                    "rooms:estimated_floor=rooms", "--floor-y", "unknown",
                    "--out", str(out)]) == 0
    rows = list(csv.DictReader(open(out.with_suffix(".csv"))))
    assert [r["variant"] for r in rows] == ["default", "rooms"]
    assert all(r["height_err_cm"] == "nan" for r in rows)
    assert rows[0]["area_mape"] != rows[1]["area_mape"]
    assert "**without `floor_y`**" in out.with_suffix(".md").read_text()
