"""eval/ceiling_height.py: one run on the bundled offices sample."""

import csv
import importlib.util
import shutil

from _helpers import REPO_ROOT


def test_ceiling_heights_are_compared_per_room_and_variant(tmp_path):
    spec = importlib.util.spec_from_file_location("ceiling_height",
                                                  REPO_ROOT / "eval" / "ceiling_height.py")
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    shutil.copytree(REPO_ROOT / "data" / "samples" / "offices",
                    tmp_path / "roots" / "offices" / "test" / "offices-test-0000")
    out = tmp_path / "out" / "ceiling"
    assert module.main(["--roots", str(tmp_path / "roots"), "--splits", "test", "--presets",
                        "offices", "--out", str(out)]) == 0
    rows = list(csv.DictReader(open(out.with_suffix(".csv"))))
    assert {r["variant"] for r in rows} == {"capture heights", "calibrated heights"}
    for r in rows:  # offices ceilings are 2.6-3.0 m high; measured ones within a metre
        assert 2.5 < float(r["true_m"]) < 3.1
        assert abs(float(r["measured_m"]) - float(r["true_m"])) < 1.0
        assert float(r["error_m"]) == float(r["measured_m"]) - float(r["true_m"])
    assert "| offices | capture heights |" in out.with_suffix(".md").read_text()
