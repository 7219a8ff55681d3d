"""Door recall and precision of plans (griha/evaluation/plans.py), on hand-made plans."""

from types import SimpleNamespace

import numpy as np
import pytest

from griha.evaluation import plans as ev
from griha.io.plan import Door, Plan, Room

# Room a: 4 x 3 m at the origin; room b: 3 x 3 m beyond a 0.1 m wall at x = 4.
ROOM_A = np.array([[0.0, 0.0], [4.0, 0.0], [4.0, 3.0], [0.0, 3.0]])
ROOM_B = np.array([[4.1, 0.0], [7.1, 0.0], [7.1, 3.0], [4.1, 3.0]])
# a door to the outside in a's bottom wall, and one in the shared wall, listed once per room
# (each room's face), as the synthetic world's ground truth lists it
TRUTH = Plan(rooms=[Room("a", ROOM_A), Room("b", ROOM_B)],
             doors=[Door("a", np.array([1.0, 0.0])), Door("a", np.array([4.0, 1.5])),
                    Door("b", np.array([4.1, 1.5]))])
DRIFT = np.array([0.5, 0.0])  # a whole-room pose error: the room frame removes it


def _estimate(doors: list[Door], rooms=("a", "b")) -> Plan:
    polys = {"a": ROOM_A + DRIFT, "b": ROOM_B, "c": ROOM_B + [3.1, 0.0]}
    return Plan(rooms=[Room(r, polys[r]) for r in rooms], doors=doors)


def test_two_true_doors_three_placed_hand_worked():
    est = _estimate([
        Door("a", np.array([1.1, 0.0]) + DRIFT),   # 0.10 m from (1, 0)
        Door("a", np.array([4.0, 1.7]) + DRIFT),   # 0.20 m from (4, 1.5)
        Door("a", np.array([2.5, 3.0]) + DRIFT),   # false: hypot(1.5, 1.5) from (4, 1.5)
    ], rooms=("a",))
    truth = Plan(rooms=TRUTH.rooms[:1], doors=TRUTH.doors[:2])
    recall, precision = ev.door_placement_errors(est, truth)
    assert recall == pytest.approx([0.1, 0.2])
    assert precision == pytest.approx([0.1, 0.2, np.hypot(1.5, 1.5)])
    assert ev.door_scores(est, truth) == {"doors_true": 2, "doors_placed": 3,
                                          "door_recall": 1.0,
                                          "door_precision": pytest.approx(2 / 3)}
    # at 0.15 m only the first door counts, both ways
    assert ev.door_scores(est, truth, limit=0.15) == {
        "doors_true": 2, "doors_placed": 3, "door_recall": 0.5,
        "door_precision": pytest.approx(1 / 3)}


def test_a_shared_wall_door_is_matched_per_room_never_across():
    # the shared door placed from a's photos only, on a's face: a's listing is found, b's not
    est = _estimate([Door("a", np.array([1.0, 0.0]) + DRIFT),
                     Door("a", np.array([4.0, 1.5]) + DRIFT)])
    recall, precision = ev.door_placement_errors(est, TRUTH)
    assert recall[:2] == pytest.approx([0.0, 0.0]) and recall[2] is None
    assert precision == pytest.approx([0.0, 0.0])
    # placed in b on a's face (0.1 m from b's face): b's door, found within 0.30 m; a's
    # listing of the same door is not found by it (0.30 m limit, other room), only by a's own
    est = _estimate([Door("a", np.array([1.0, 0.0]) + DRIFT), Door("b", np.array([4.0, 1.5]))])
    recall, precision = ev.door_placement_errors(est, TRUTH)
    assert recall[1] == pytest.approx(np.hypot(3.0, 1.5))  # a's shared door: only (1, 0)
    assert recall[2] == pytest.approx(0.1)
    assert precision == pytest.approx([0.0, 0.1])


def test_doors_in_rooms_without_true_doors_or_unknown_rooms_are_unmatched():
    truth = Plan(rooms=TRUTH.rooms, doors=TRUTH.doors[:2])  # b has no door in this truth
    est = _estimate([Door("b", np.array([4.1, 1.5])), Door("c", np.array([7.2, 1.5]))],
                    rooms=("a", "b", "c"))
    recall, precision = ev.door_placement_errors(est, truth)
    assert recall == [None, None]  # a has no placed door
    assert precision == [None, None]
    assert ev.door_scores(est, truth) == {"doors_true": 2, "doors_placed": 2,
                                          "door_recall": 0.0, "door_precision": 0.0}
    nothing = ev.door_scores(_estimate([]), truth)
    assert nothing == {"doors_true": 2, "doors_placed": 0, "door_recall": 0.0,
                       "door_precision": None}


def test_plan_setting_reports_precision_and_counts_per_floor_and_pooled(monkeypatch, tmp_path):
    import griha.io
    import griha.pipeline

    placed = {  # per floor: the estimate's doors
        900_000: [Door("a", np.array([1.0, 0.0])), Door("a", np.array([2.5, 3.0]))],
        900_001: [Door("a", np.array([1.0, 0.2])), Door("a", np.array([4.0, 1.4])),
                  Door("b", np.array([4.1, 1.5]))],
    }
    monkeypatch.setattr(ev, "bench_capture", lambda cache, preset, seed, **kw: tmp_path / str(seed))
    monkeypatch.setattr(griha.io, "read_capture",
                        lambda root: SimpleNamespace(ground_truth=TRUTH, seed=int(root.name)))

    def fake_plan(capture, **kwargs):
        plan = Plan(rooms=TRUTH.rooms, doors=placed[capture.seed])
        return SimpleNamespace(plan=plan, ms_per_room=1.0, seconds={}, warnings=[])

    monkeypatch.setattr(griha.pipeline, "make_plan", fake_plan)
    out = ev.run_plan_setting(ev.PlanSetting(floors=2), tmp_path, progress=False)
    first, second = out["floors"]
    assert (first["doors_true"], first["doors_placed"]) == (3, 2)
    assert first["door_precision_30cm"] == 0.5
    assert first["doors_within_30cm"] == pytest.approx(1 / 3)
    assert (second["doors_true"], second["doors_placed"]) == (3, 3)
    assert second["door_precision_30cm"] == 1.0 and second["doors_within_30cm"] == 1.0
    assert (out["doors_true"], out["doors_placed"]) == (6, 5)
    assert out["door_precision_30cm"] == pytest.approx(4 / 5)
    assert out["doors_within_30cm"] == pytest.approx(4 / 6)  # the existing key, unchanged
    assert out["doors_within_15cm"] == pytest.approx(3 / 6)


def test_door_plans_script_takes_door_options_only():
    from _helpers import load_script

    dp = load_script("eval/door_plans.py")
    assert dp.parse_variant("s:door_score=0.6,door_cut_margin=0.01") == (
        "s", {"door_score": 0.6, "door_cut_margin": 0.01})
    with pytest.raises(SystemExit, match="only door fields"):
        dp.parse_variant("rooms:ceiling_rescue=false")
    with pytest.raises(SystemExit, match="door_photo_score under 0.05"):
        dp.parse_variant("low:door_photo_score=0.01")
    assert dp.box_iou([0, 0, 2, 2], [0, 0, 2, 2]) == 1.0
    # a second door 0.2 m beside the first one's true door is a duplicate, 0.6 m a misplaced one
    truth = [np.array([1.0, 0.0])]
    assert dp.false_door_kind(0.4, 1, truth, np.zeros(2),
                              [np.array([1.1, 0.0]), np.array([1.4, 0.0])]) == "duplicate"
    assert dp.false_door_kind(0.6, 0, truth, np.zeros(2), [np.array([1.6, 0.0])]) == "misplaced"
    assert dp.false_door_kind(None, 0, [], np.zeros(2), [np.array([1.6, 0.0])]) == (
        "no door in room")
