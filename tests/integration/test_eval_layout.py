"""eval/layout.py and eval/layout_bench.py on a box-room capture with tiny weights."""

import csv
import runpy
import sys

import pytest
import torch

from griha.data.layout_box import write_box_capture
from griha.models.layout_module import export_layout_weights
from griha.models.nets.layoutnet import LayoutNet

from _helpers import REPO_ROOT


@pytest.fixture
def tiny_weights(tmp_path):
    torch.manual_seed(0)
    cfg = {"in_channels": 3, "width_mult": 1 / 32, "head_hidden": 8}
    return export_layout_weights(LayoutNet(**cfg), cfg, {"input_size": [32, 48], "lines": False},
                                 tmp_path / "layout.pt")


def _run(script, argv, monkeypatch):
    monkeypatch.setattr(sys, "argv", [script, *argv])
    with pytest.raises(SystemExit) as exc:
        runpy.run_path(str(REPO_ROOT / "eval" / script), run_name="__main__")
    return exc.value.code


def test_eval_layout_tables(tmp_path, tiny_weights, monkeypatch):
    write_box_capture(tmp_path / "synth" / "offices" / "test" / "f0", n_frames=3, size=(48, 64))
    out = tmp_path / "res" / "layout_x"
    code = _run("layout.py", ["--weights", f"tiny={tiny_weights}", "--roots",
                              str(tmp_path / "synth"), "--presets", "offices", "--out", str(out)],
                monkeypatch)
    assert code == 0
    rows = list(csv.DictReader(open(out.with_suffix(".csv"))))
    assert len(rows) == 3 and all(0 <= float(r["pixel_error"]) <= 1 for r in rows)
    assert "| tiny | offices | 3 |" in out.with_suffix(".md").read_text()
    assert _run("layout.py", ["--weights", f"tiny={tiny_weights}", "--roots",
                              str(tmp_path / "none"), "--out", str(out)], monkeypatch) == 2


def test_layout_bench(tmp_path, tiny_weights, monkeypatch):
    out = tmp_path / "bench"
    code = _run("layout_bench.py", ["--weights", str(tiny_weights), "--size", "48", "64",
                                    "--batch", "1", "2", "--repeats", "1", "--out", str(out)],
                monkeypatch)
    assert code == 0
    rows = list(csv.DictReader(open(out.with_suffix(".csv"))))
    assert [r["batch"] for r in rows] == ["1", "2"] and float(rows[0]["ms_per_image"]) > 0


def test_eval_layout_feeds_a_depth_input_network_what_depth_says(tmp_path, monkeypatch):
    """--depth capture: the frames' depth files (a frame without one is named); --depth flat:
    a constant map, whose depth channel is all zeros."""
    torch.manual_seed(0)
    cfg = {"in_channels": 4, "width_mult": 1 / 32, "head_hidden": 8}
    weights = export_layout_weights(LayoutNet(**cfg), cfg, {"input_size": [32, 48],
                                    "lines": False, "depth_input": True}, tmp_path / "rgbd.pt")
    write_box_capture(tmp_path / "synth" / "offices" / "test" / "f0", n_frames=3, size=(48, 64))
    argv = ["--weights", f"rgbd={weights}", "--roots", str(tmp_path / "synth"), "--presets",
            "offices", "--out", str(tmp_path / "res" / "x")]
    assert _run("layout.py", [*argv, "--depth", "flat"], monkeypatch) == 0
    assert len(list(csv.DictReader(open(tmp_path / "res" / "x.csv")))) == 3
    code = _run("layout.py", [*argv, "--depth", "capture"], monkeypatch)
    assert "f0/capture.json: frames ['f000', 'f001', 'f002'] have no depth file" in code
