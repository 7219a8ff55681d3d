"""eval/compare_plans.py and griha.metrics.plan.paired_difference on hand-worked values."""

import csv
import math

import pytest

from griha.metrics.plan import paired_difference

from _helpers import load_script


def _module():
    return load_script("eval/compare_plans.py")


def _write(path, rows):
    with open(path, "w", newline="") as fh:
        w = csv.DictWriter(fh, fieldnames=["preset", "variant", "source", "capture",
                                           "area_mape"])
        w.writeheader()
        w.writerows(rows)


def _row(preset, capture, value, variant="default"):
    return {"preset": preset, "variant": variant, "source": "bench", "capture": capture,
            "area_mape": value}


def test_paired_difference_hand_worked():
    # differences 1, 0, 2, 1: mean 1, sample sd sqrt(2/3), se sqrt(2/3)/2; t(0.975, 3) = 3.1824
    d = paired_difference([4.0, 5.0, 3.0, 2.0], [5.0, 5.0, 5.0, 3.0])
    assert d.n == 4 and d.base_mean == 3.5 and d.cand_mean == 4.5 and d.diff_mean == 1.0
    assert d.base_sd == pytest.approx(math.sqrt(5 / 3))  # 4, 5, 3, 2 about 3.5
    assert d.diff_se == pytest.approx(math.sqrt(2 / 3) / 2)
    assert d.ci95[1] - 1.0 == pytest.approx(3.182446 * math.sqrt(2 / 3) / 2, rel=1e-5)
    assert (d.better, d.worse) == (0, 3)
    one = paired_difference([2.0], [1.0])
    assert one.diff_mean == -1.0 and math.isnan(one.diff_se) and math.isnan(one.base_sd)
    assert one.better == 1
    with pytest.raises(ValueError, match="differ in length"):
        paired_difference([1.0, 2.0], [1.0])
    with pytest.raises(ValueError, match="non-finite"):
        paired_difference([1.0, float("nan")], [1.0, 2.0])


def test_compare_pairs_by_capture_and_names_bad_files(tmp_path):
    cp = _module()
    base, cand = tmp_path / "base.csv", tmp_path / "cand.csv"
    _write(base, [_row("labs", "a", "4"), _row("labs", "b", "6"),
                  _row("labs", "a", "99", variant="other"), _row("offices", "c", "1")])
    # in another order, one capture missing, one extra
    _write(cand, [_row("labs", "b", "3"), _row("labs", "a", "5"), _row("labs", "z", "7")])
    out = tmp_path / "res" / "cmp"
    assert cp.main([str(base), str(cand), "--out", str(out)]) == 0
    rows = list(csv.DictReader(open(out.with_suffix(".csv"))))
    assert [r["preset"] for r in rows] == ["labs"]  # offices has no pair
    r = rows[0]
    # pairs a: 4 -> 5, b: 6 -> 3; differences +1, -3: mean -1, se 2
    assert (int(r["captures"]), float(r["diff"]), float(r["se"])) == (2, -1.0, 2.0)
    assert float(r["base_sd"]) == pytest.approx(2**0.5)  # 4 and 6
    assert (int(r["better"]), int(r["worse"])) == (1, 1)
    assert "2 captures in only one file" in out.with_suffix(".md").read_text()
    with pytest.raises(SystemExit, match="exists"):
        cp.main([str(base), str(cand), "--out", str(out)])
    with pytest.raises(SystemExit, match="no rows of variant 'nope'"):
        cp.main([str(base), str(cand), "--variant", "nope", "--out", str(tmp_path / "x")])
    with pytest.raises(SystemExit, match="missing column"):
        cp.main([str(base), str(cand), "--metric", "aspect_mape", "--out", str(tmp_path / "y")])
    bad = tmp_path / "bad.csv"
    _write(bad, [_row("labs", "a", "n/a")])
    with pytest.raises(SystemExit, match=r"bad.csv, line 2: area_mape 'n/a' is not a number"):
        cp.main([str(bad), str(cand), "--out", str(tmp_path / "w")])


def test_write_rows_csv_round_trips_and_refuses_nothing(tmp_path):
    import csv

    from griha.runrecord import write_rows_csv

    rows = [{"preset": "labs", "area_mape": 1.5}, {"preset": "offices", "area_mape": 2.0}]
    path = write_rows_csv(tmp_path / "r.csv", rows)
    with open(path, newline="") as fh:
        assert list(csv.DictReader(fh)) == [{"preset": "labs", "area_mape": "1.5"},
                                             {"preset": "offices", "area_mape": "2.0"}]
    with pytest.raises(ValueError, match="r2.csv: no rows"):
        write_rows_csv(tmp_path / "r2.csv", [])
