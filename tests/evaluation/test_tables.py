import json
import shutil
from pathlib import Path

import pytest

from griha.evaluation.plans import PlanSetting, run_plan_setting, setting_tag
from griha.evaluation.tables import PAPER_TABLE3, render_all

FIXTURES = Path(__file__).resolve().parents[1] / "data" / "results"


def test_render_from_committed_files(tmp_path):
    results = tmp_path / "results"
    shutil.copytree(FIXTURES, results)
    text = render_all(results, commit="abc123")
    assert "commit abc123" in text
    # Table 3 rows come from the run file, the quoted rows from the paper constants.
    assert "| offices | floorplane | oracle | on | default | 2 | 9 | 1.25 | 0.50 |" in text
    for preset, (area, aspect) in PAPER_TABLE3.items():
        assert f"| {preset} | GRIHA (paper, *quoted*) |" in text
        assert f"{area:.2f} | {aspect:.2f}" in text
    # Table 1 comes straight from the committed CSV (its run-record comment line skipped).
    assert ("| bundled `depth.pt` (stage 4, one focal length) | synth-classrooms-test | raw | 90 | "
            "0.91 | 0.05 |") in text
    assert (results / "tables.md").read_text() == text
    assert (results / "table3_plans.csv").is_file()


def test_tiny_plan_setting(tmp_path):
    setting = PlanSetting(preset="offices", floors=1, width=160, height=120, pose_noise=False,
                          clutter="none")
    out = run_plan_setting(setting, tmp_path / "cache", progress=False)
    assert out["tag"] == setting_tag(setting)
    assert out["rooms"] >= 3 and len(out["floors"]) == 1
    # Oracle inputs, exact poses, no clutter: the plan is close to the truth.
    assert out["area_mape"] < 10.0
    # true door boxes and exact poses: every true door found, every placed door right
    assert out["doors_within_30cm"] == 1.0 and out["door_precision_30cm"] == 1.0
    json.dumps(out)  # JSON-ready


def test_door_source_override_is_its_own_setting(tmp_path):
    base = PlanSetting(preset="offices", floors=1, width=160, height=120, pose_noise=False,
                       clutter="none")
    no_doors = PlanSetting(**{**base.__dict__, "doors": "none"})
    assert setting_tag(no_doors) == setting_tag(base) + "__doors-none"
    assert setting_tag(PlanSetting(**{**base.__dict__, "doors": "oracle"})) == setting_tag(base)
    out = run_plan_setting(no_doors, tmp_path / "cache", progress=False)
    assert out["doors_within_30cm"] == 0.0  # true doors exist, none was placed
    assert out["doors_placed"] == 0 and out["doors_true"] > 0
    assert out["door_precision_30cm"] is None  # no placed door to take a share over
    from griha.evaluation.tables import plan_rows, table3

    assert plan_rows([out])[0]["inputs"] == "oracle, doors none"
    # the precision column shows "—" where there is no share, the found column 0.00
    assert "| oracle, doors none | off | none | 1 |" in table3([out])
    assert table3([out]).splitlines()[2].endswith("| 0.00 | — |")


def test_unknown_stage_is_an_error():
    import importlib.util

    from omegaconf import OmegaConf

    path = Path(__file__).resolve().parents[2] / "eval" / "tables.py"
    spec = importlib.util.spec_from_file_location("eval_tables", path)
    tables_entry = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(tables_entry)

    with pytest.raises(ValueError, match="stage: expected 'plans' or 'render'"):
        tables_entry.run(OmegaConf.create({"stage": "bogus", "results_dir": "results"}))


def test_l_shaped_floors_are_their_own_setting_and_table(tmp_path):
    base = PlanSetting(preset="offices", floors=1, width=160, height=120, pose_noise=False,
                       clutter="none")
    lsh = PlanSetting(**{**base.__dict__, "l_shaped": 1.0, "seed": 900002})  # with L rooms
    assert setting_tag(lsh) == setting_tag(base).replace("s900000", "s900002") + "__L100"
    out = run_plan_setting(lsh, tmp_path / "cache", progress=False)
    assert (tmp_path / "cache" / "160x120" / "offices_900002_seeded_exact_none_L100").is_dir()
    rect = run_plan_setting(PlanSetting(**{**lsh.__dict__, "options": {
        "notches": False, "notch_corners": False}}),
                            tmp_path / "cache", progress=False)
    # True layouts: cutting the L rooms' notches beats their bounding rectangles.
    assert out["area_mape"] < rect["area_mape"] - 3.0
    assert out["l_rooms"] == rect["l_rooms"] >= 2  # (how many: the shapes the world draws from)
    assert out["l_room_area_mape"] < rect["l_room_area_mape"] - 3.0
    # Without the inner-wall search, the corner photos' corners alone find one of the two
    # (its ends are 0.6-1.0 m apart, below the default gap that guards learned layouts).
    corners = run_plan_setting(PlanSetting(**{**lsh.__dict__, "options": {
        "notches": False, "notch_corner_gap": 0.6}}), tmp_path / "cache", progress=False)
    assert corners["l_room_area_mape"] < rect["l_room_area_mape"] - 3.0
    results = tmp_path / "results"
    shutil.copytree(FIXTURES, results)
    (results / "runs" / "plans" / f"{out['tag']}.json").write_text(json.dumps(out))
    text = render_all(results, commit="abc123")
    table3, rest = text.split("### Floors with L-shaped rooms")
    assert f"{out['area_mape']:.2f}" in rest.split("###")[0]
    assert "| oracle | defaults | 1.00 | 900002 | 1 |" in rest
    assert "| offices | floorplane | oracle | on | default | 2 | 9 | 1.25 | 0.50 |" in table3


def test_real_layout_table_comes_from_its_file(tmp_path):
    results = tmp_path / "results"
    shutil.copytree(FIXTURES, results)
    assert "A real floor layout" not in render_all(results, commit="abc123")
    (results / "real_layout_structured3d.md").write_text(
        "# header\n\nCommand: ...\n\n| variant | rooms |\n| --- | --- |\n| oracle | all |\n")
    text = render_all(results, commit="abc123")
    section = text.split("### A real floor layout")[1].split("###")[0]
    assert "| oracle | all |" in section and "# header" not in section


def test_table2_also_scores_the_lsun_type_photos_alone(tmp_path):
    from griha.evaluation.tables import table2

    cols = "capture,frame,kind,true_room_type,pred_room_type,pixel_error,corner_error,model,preset"
    rows = ["c,f0,corner,4,4,0.02,0.01,rgb,labs",  # hand-worked means below
            "c,f1,corner,5,4,0.04,0.05,rgb,labs",
            "c,f2,door,-1,10,0.06,0.333333,rgb,labs",  # four walls: no LSUN type
            "c,f3,corner,4,4,0.5,0.5,lines,labs"]  # another model: not in the table
    (tmp_path / "layout_synth.csv").write_text("\n".join([cols, *rows]) + "\n")
    text = table2(tmp_path)
    assert "LSUN-type photos" in text.splitlines()[0]
    # all 3 rgb photos: corner (1 + 5 + 33.33) / 3, pixel (2 + 4 + 6) / 3; type accuracy 1 of
    # the 2 typed photos; the typed ones alone: corner (1 + 5) / 2, pixel (2 + 4) / 2
    assert "| labs | 3 | 13.11 | 4.00 | 50.00 | 2 | 3.00 | 3.00 |" in text
