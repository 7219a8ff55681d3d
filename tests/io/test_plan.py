import json

import numpy as np
import pytest

from griha.io import PlanError, plan_from_dict, read_plan, write_plan
from griha.io.plan import signed_area

from _helpers import square_plan_dict


def test_valid_plan_round_trip(tmp_path):
    plan = plan_from_dict(square_plan_dict())
    assert plan.room_ids == ["r1", "r2"]
    assert plan.room("r1").area == pytest.approx(12.0)
    path = write_plan(plan, tmp_path / "plan.json")
    again = read_plan(path)
    np.testing.assert_allclose(again.room("r1").polygon, plan.room("r1").polygon)
    assert again.doors[0].width == pytest.approx(0.9)


def test_clockwise_is_reordered():
    rooms = [{"id": "a", "polygon": [[0, 0], [0, 3], [4, 3], [4, 0]]}]
    plan = plan_from_dict(square_plan_dict(rooms=rooms, doors=[]))
    assert signed_area(plan.room("a").polygon) == pytest.approx(12.0)


def test_extra_fields_are_kept_and_ignored():
    d = square_plan_dict()
    d["rooms"][0]["confidence"] = 0.7
    d["generator"] = "test"
    plan = plan_from_dict(d)
    assert plan.room("r1").extra == {"confidence": 0.7}


@pytest.mark.parametrize(
    "rooms, doors, expected",
    [
        ([{"id": "a", "polygon": [[0, 0], [2, 2], [2, 0], [0, 2]]}], [],
         "rooms[0].polygon: expected a simple polygon"),
        ([{"id": "a", "polygon": [[0, 0], [2, 0], [2, 2], [0, 0]]}], [],
         "rooms[0].polygon: expected no repeated last point"),
        ([{"id": "a", "polygon": [[0, 0], [1, 1], [2, 2]]}], [],
         "rooms[0].polygon: expected a polygon with non-zero area"),
        ([{"id": "a", "polygon": [[0, 0], [1, 0]]}], [],
         "rooms[0].polygon: expected at least 3 [x, y] points, got 2"),
        ([{"id": "a", "polygon": [[0, 0], [1, 0, 5], [1, 1]]}], [],
         "rooms[0].polygon[1]: expected 2 numbers, got 3"),
        ([{"id": "a", "polygon": [[0, 0], [1, 0], [1, 1]]},
          {"id": "a", "polygon": [[0, 0], [1, 0], [1, 1]]}], [],
         "rooms[1].id: duplicate room id 'a'"),
        (None, [{"room": "zz", "center": [0, 0]}],
         "doors[0].room: expected the id of a room of this plan, got 'zz'"),
        (None, [{"room": "r1", "center": [2.0, 1.0]}],
         "doors[0].center: expected a point on the boundary of room 'r1'"),
        (None, [{"room": "r1", "center": [2.0, 0.0], "width": -1}],
         "doors[0].width: expected a positive number"),
    ],
    ids=["self-crossing", "repeated-last", "collinear", "two-points", "bad-point", "dup-id",
         "door-room", "door-off-boundary", "door-width"],
)
def test_invalid_plans(rooms, doors, expected):
    with pytest.raises(PlanError) as info:
        plan_from_dict(square_plan_dict(rooms=rooms, doors=doors), filename="plan.json")
    assert any(expected in p for p in info.value.problems), info.value.problems
    assert all(p.startswith("plan.json: ") for p in info.value.problems)


def test_header_fields():
    d = square_plan_dict()
    d["units"] = "ft"
    d["format"] = "x"
    with pytest.raises(PlanError) as info:
        plan_from_dict(d)
    text = "\n".join(info.value.problems)
    assert "units: expected 'm', got 'ft'" in text
    assert "format: expected 'griha-plan', got 'x'" in text


def test_read_plan_errors(tmp_path):
    with pytest.raises(PlanError, match="file not found"):
        read_plan(tmp_path / "none.json")
    (tmp_path / "bad.json").write_text("[1, 2")
    with pytest.raises(PlanError, match="invalid JSON"):
        read_plan(tmp_path / "bad.json")
    (tmp_path / "list.json").write_text(json.dumps([1]))
    with pytest.raises(PlanError, match="expected a JSON object"):
        read_plan(tmp_path / "list.json")


def test_write_refuses_overwrite(tmp_path):
    plan = plan_from_dict(square_plan_dict())
    write_plan(plan, tmp_path / "p.json")
    with pytest.raises(FileExistsError):
        write_plan(plan, tmp_path / "p.json", overwrite=False)


def test_non_utf8_plan_names_the_file(tmp_path):
    path = tmp_path / "plan.json"
    path.write_bytes('{"format": "caf\xe9"}'.encode("latin-1"))
    with pytest.raises(PlanError, match=r"plan\.json: expected UTF-8 JSON"):
        read_plan(path)


def test_a_closing_point_is_judged_in_metres_far_from_the_origin():
    """1 mm between the first and last point at 1 km is a real edge, not a repeated point."""
    far = [[1000.0, 1000.0], [1004.0, 1000.0], [1004.0, 1003.0], [1000.0, 1000.001]]
    plan = plan_from_dict({"format": "griha-plan", "version": 1, "units": "m",
                           "rooms": [{"id": "a", "polygon": far}]})
    assert len(plan.rooms[0].polygon) == 4
    with pytest.raises(PlanError, match="expected no repeated last point"):
        plan_from_dict({"format": "griha-plan", "version": 1, "units": "m",
                        "rooms": [{"id": "a", "polygon": far[:3] + [far[0]]}]})
