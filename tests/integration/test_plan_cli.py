"""``griha plan`` end to end: a tiny synthetic capture, outputs, refusals, bad input."""

import json
import shutil

import pytest

from griha.cli import main
from griha.geometry.fixtures import square_room, write_fixture_capture
from griha.io import read_layout_png, read_plan


@pytest.fixture(scope="module")
def synth_capture(tmp_path_factory):
    synth = pytest.importorskip("griha.synth")
    out = tmp_path_factory.mktemp("synth") / "offices"
    synth.synthesize_capture(out, synth.SynthOptions(
        preset="offices", seed=3, width=160, height=120, clutter="light",
        pose_noise=synth.PoseNoise(enabled=False)))
    return out


ORACLE = ["--depth", "oracle", "--layout", "oracle", "--doors", "oracle"]


def test_plan_tiny_synthetic_capture(synth_capture, tmp_path, capsys):
    out = tmp_path / "out"
    before = sorted(p.name for p in synth_capture.rglob("*"))
    assert main(["plan", str(synth_capture), "--out", str(out), *ORACLE, "--dump"]) == 0
    printed = capsys.readouterr().out
    assert "area MAPE" in printed and "| room |" in printed
    for name in ("plan.json", "plan.svg", "plan.png", "plan.dxf", "report.md", "report.json",
                 "dump/doors.json"):
        assert (out / name).is_file(), name
    plan = read_plan(out / "plan.json")
    truth = read_plan(synth_capture / "ground_truth.json")
    assert plan.room_ids == truth.room_ids
    report = json.loads((out / "report.json").read_text())
    assert report["score"]["area_mape"] < 1.0  # exact poses, oracle inputs, 160x120 photos
    assert report["score"]["aspect_mape"] < 1.0
    assert report["inputs"]["depth"] == "oracle"  # the depth files measure the floors too
    assert report["options"]["floor_depth_sigma"] == 0.02
    frame_ids = [r["frames"] for r in report["rooms"]]
    assert all(len(f) >= 3 for f in frame_ids)
    layout = read_layout_png(out / "dump" / "layout" / "f0000.png")
    assert layout.shape == (120, 160)
    assert (out / "dump" / "boundary" / "f0000.png").is_file()
    assert (out / "dump" / "depth").is_dir()
    # the capture folder is untouched
    assert sorted(p.name for p in synth_capture.rglob("*")) == before
    import ezdxf

    layers = {layer.dxf.name for layer in ezdxf.readfile(out / "plan.dxf").layers}
    assert {"WALLS", "DOORS", "DIMENSIONS"} <= layers


def test_back_end_switches_reach_the_pipeline(synth_capture, tmp_path):
    out = tmp_path / "out"
    assert main(["plan", str(synth_capture), "--out", str(out), *ORACLE, "--manhattan", "lines",
                 "--wall-support", "consensus", "--ceiling-rescue", "--ceiling-refine",
                 "--no-layout-post", "--ceiling-depth-check", "--no-notches",
                 "--no-corner-notches", "--floor-depth-sigma", "0.1",
                 "--camera-margin", "0.5", "--unknown-floor", "rooms"]) == 0
    report = json.loads((out / "report.json").read_text())
    assert report["options"]["estimated_floor"] == "rooms"
    assert report["options"]["ceiling_depth_check"] is True
    assert report["options"]["floor_depth_sigma"] == 0.1
    assert report["options"]["camera_margin"] == 0.5
    assert report["options"]["notches"] is False
    assert report["options"]["notch_corners"] is False
    assert report["inputs"]["depth"] == "oracle"  # read for the check
    assert report["options"]["layout_type_fit"] == 0.0
    assert report["options"]["layout_floor_anchor"] == 0.0
    assert report["options"]["manhattan"] == "lines"
    assert report["options"]["wall_support"] == "consensus"
    assert report["options"]["ceiling_rescue"] is True
    assert report["options"]["ceiling_refine"] is True
    assert report["score"]["area_mape"] < 2.0


def test_refuses_non_empty_out_and_capture_folder(synth_capture, tmp_path, capsys):
    out = tmp_path / "out"
    out.mkdir()
    (out / "keep.txt").write_text("mine")
    assert main(["plan", str(synth_capture), "--out", str(out), *ORACLE]) == 1
    assert "not empty" in capsys.readouterr().err
    assert main(["plan", str(synth_capture), "--out", str(out), *ORACLE, "--force"]) == 0
    assert (out / "keep.txt").read_text() == "mine" and (out / "plan.json").is_file()
    assert main(["plan", str(synth_capture), "--out", str(synth_capture / "plan"), *ORACLE]) == 1
    assert "inside the capture folder" in capsys.readouterr().err


def test_folder_of_captures_in_parallel(tmp_path, capsys):
    root = tmp_path / "captures"
    for name in ("a", "b"):
        write_fixture_capture(root / name, square_room(), width=160, height=120, focal=131.25)
    out = tmp_path / "out"
    assert main(["plan", str(root), "--out", str(out), *ORACLE, "--method", "paper",
                 "--workers", "2"]) == 0
    for name in ("a", "b"):
        assert read_plan(out / name / "plan.json").room("room").area == pytest.approx(12, rel=0.01)
    # the folder of captures itself as OUT would put each plan inside its capture: refused,
    # also with --force
    assert main(["plan", str(root), "--out", str(root), *ORACLE, "--force"]) == 1
    assert "is inside the capture folder" in capsys.readouterr().err
    assert not (root / "a" / "plan.json").exists()


def test_no_model_and_bad_input_messages(tmp_path, capsys, monkeypatch):
    import sys
    import types

    from griha.models import ModelUnavailableError

    class NoWeights:  # a layout network without weights, whatever is bundled
        @classmethod
        def from_weights(cls, path=None):
            raise ModelUnavailableError("no bundled weights")

    monkeypatch.setitem(sys.modules, "griha.models.layout_infer",
                        types.SimpleNamespace(LayoutPredictor=NoWeights))
    cap = write_fixture_capture(tmp_path / "cap", square_room(), width=160, height=120,
                                focal=131.25)
    assert main(["plan", str(cap), "--out", str(tmp_path / "o1")]) == 1
    assert "no layout model available" in capsys.readouterr().err
    assert main(["plan", str(tmp_path / "missing"), "--out", str(tmp_path / "o2")]) == 1
    assert "no such capture folder" in capsys.readouterr().err
    broken = shutil.copytree(cap, tmp_path / "broken")
    data = json.loads((broken / "capture.json").read_text())
    data["frames"][2]["pose"]["rotation"] = [0, 0, 1]
    (broken / "capture.json").write_text(json.dumps(data))
    assert main(["plan", str(broken), "--out", str(tmp_path / "o3"), *ORACLE]) == 1
    err = capsys.readouterr().err
    assert "frames[2].pose.rotation" in err


def test_a_missing_weights_file_is_named(synth_capture, tmp_path, capsys):
    out = tmp_path / "out"
    missing = tmp_path / "nope.pt"
    assert main(["plan", str(synth_capture), "--out", str(out), "--layout", "model",
                 "--depth", "oracle", "--doors", "none", "--layout-weights", str(missing)]) == 1
    err = capsys.readouterr().err
    assert "no layout model available" in err and str(missing) in err


def test_a_bad_ground_truth_does_not_stop_the_plan(tmp_path, capsys):
    """Planning needs no ground truth: a broken ground_truth.json is reported and ignored."""
    root = write_fixture_capture(tmp_path / "cap", square_room(), width=160, height=120,
                                 focal=131.25)
    (root / "ground_truth.json").write_text(json.dumps({"format": "griha-plan"}))
    assert main(["validate", str(root)]) == 1  # validation still reports it
    out = tmp_path / "out"
    assert main(["plan", str(root), "--out", str(out), *ORACLE]) == 0
    rep = json.loads((out / "report.json").read_text())
    assert any("ground truth ignored" in w and "version" in w for w in rep["warnings"])
    assert not rep.get("score")  # nothing to score against


def test_unknown_floor_y_with_a_door_photo_without_depth(tmp_path):
    """Depth is optional per frame: without floor_y, the floor comes from the frames that
    have depth; a door photo with a layout but no depth file is not an error."""
    root = write_fixture_capture(tmp_path / "cap", square_room(), width=160, height=120,
                                 focal=131.25, known_floor=False)
    data = json.loads((root / "capture.json").read_text())
    door = next(f for f in data["frames"] if f["kind"] == "door")
    assert door.get("layout")
    (root / door.pop("depth")).unlink()
    (root / "capture.json").write_text(json.dumps(data))
    out = tmp_path / "out"
    assert main(["plan", str(root), "--out", str(out), *ORACLE]) == 0
    rep = json.loads((out / "report.json").read_text())
    assert rep["score"]["area_mape"] < 1.0


def test_floor_y_above_the_cameras_is_named(tmp_path, capsys):
    root = write_fixture_capture(tmp_path / "cap", square_room(), width=160, height=120,
                                 focal=131.25)
    data = json.loads((root / "capture.json").read_text())
    data["floor_y"] = max(f["pose"]["translation"][1] for f in data["frames"]) + 1.0
    (root / "capture.json").write_text(json.dumps(data))
    assert main(["plan", str(root), "--out", str(tmp_path / "out"), *ORACLE]) == 1
    err = capsys.readouterr()
    assert "capture.json: floor_y:" in err.out + err.err
    assert "is not below any camera" in err.out + err.err
