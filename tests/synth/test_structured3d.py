import json

import numpy as np
import pytest
from shapely.geometry import Polygon

from griha.synth.capture import SynthOptions, synthesize_capture
from griha.synth.poses import PoseNoise
from griha.synth.structured3d import floor_from_structured3d

from .conftest import SMALL


def _annotation(rooms, doors):
    """A minimal Structured3D ``annotation_3d.json``: rooms as (type, [x0, y0, x1, y1]) boxes
    with a floor and a ceiling plane (2.8 m), doors as floor footprints (millimetres)."""
    junctions, lines, planes, semantics, plane_lines, line_junctions = [], [], [], [], [], []

    def loop(corners_mm, z, kind):
        ids = []
        for x, y in corners_mm:
            junctions.append({"ID": len(junctions), "coordinate": [x, y, z]})
            ids.append(len(junctions) - 1)
        pid = len(planes)
        planes.append({"ID": pid, "type": kind, "normal": [0, 0, 1], "offset": -z})
        for k in range(len(ids)):
            lines.append({"ID": len(lines), "point": [0, 0, 0], "direction": [1, 0, 0]})
            line_junctions.append((len(lines) - 1, ids[k]))
            line_junctions.append((len(lines) - 1, ids[(k + 1) % len(ids)]))
            plane_lines.append((pid, len(lines) - 1))
        return pid

    def box(b):
        x0, y0, x1, y1 = (1000 * v for v in b)
        return [(x0, y0), (x1, y0), (x1, y1), (x0, y1)]

    for k, (kind, b) in enumerate(rooms):
        semantics.append({"ID": k, "type": kind,
                          "planeID": [loop(box(b), 0.0, "floor"), loop(box(b), 2800.0, "ceiling")]})
    for b in doors:
        semantics.append({"ID": len(semantics), "type": "door",
                          "planeID": [loop(box(b), 0.0, "floor")]})
    pl = np.zeros((len(planes), len(lines)), int)
    for p, line in plane_lines:
        pl[p, line] = 1
    lj = np.zeros((len(lines), len(junctions)), int)
    for line, j in line_junctions:
        lj[line, j] = 1
    return {"junctions": junctions, "lines": lines, "planes": planes, "semantics": semantics,
            "planeLineMatrix": pl.tolist(), "lineJunctionMatrix": lj.tolist()}


TWO_ROOMS = (
    [("living room", [0.0, 0.0, 4.0, 3.0]), ("bedroom", [4.2, 0.0, 7.2, 3.0])],
    [[4.0, 1.0, 4.2, 1.9], [1.0, -0.2, 1.9, 0.0]],  # between the rooms; the entrance
)


def test_rooms_doors_and_heights(tmp_path):
    path = tmp_path / "annotation_3d.json"
    path.write_text(json.dumps(_annotation(*TWO_ROOMS)))
    floor = floor_from_structured3d(path)
    assert [r.id for r in floor.rooms] == ["living-room-1", "bedroom-1"]
    for room, area in zip(floor.rooms, (12.0, 9.0), strict=True):
        shape = Polygon(room.polygon)
        assert shape.exterior.is_ccw and shape.area == pytest.approx(area)
        assert room.height == pytest.approx(2.8)
    living, bed = floor.rooms
    assert sorted(d.to for d in living.doors) == ["bedroom-1", "outside"]
    assert [d.to for d in bed.doors] == ["living-room-1"]
    door = next(d for d in living.doors if d.to == "bedroom-1")
    assert door.width == pytest.approx(0.9)
    # the door sits on the living room's wall x = 4, 1.45 m from its lower corner
    start = living.polygon[door.wall]
    end = living.polygon[(door.wall + 1) % len(living.polygon)]
    assert start[0] == pytest.approx(4.0) and end[0] == pytest.approx(4.0)
    assert abs(start[1] + np.sign(end[1] - start[1]) * door.s_center - 1.45) < 1e-9


def test_a_real_layout_is_photographed_and_planned(tmp_path):
    from griha.pipeline import make_plan

    path = tmp_path / "annotation_3d.json"
    path.write_text(json.dumps(_annotation(*TWO_ROOMS)))
    floor = floor_from_structured3d(path)
    cap = synthesize_capture(tmp_path / "cap", SynthOptions(
        seed=3, clutter="none", pose_noise=PoseNoise(False), **SMALL), floor=floor)
    assert sorted(cap.rooms) == ["bedroom-1", "living-room-1"]
    gt = {r.id: Polygon(r.polygon).area for r in cap.ground_truth.rooms}
    assert gt == pytest.approx({"living-room-1": 12.0, "bedroom-1": 9.0})
    assert floor.rooms[0].boxes == []  # the given floor is not changed by furnishing
    plan = make_plan(cap, layout="oracle", doors="none").plan
    assert {r.id for r in plan.rooms} == set(gt)


def test_bad_annotations_are_named(tmp_path):
    path = tmp_path / "annotation_3d.json"
    path.write_text("{not json")
    with pytest.raises(ValueError, match="annotation_3d.json: not JSON"):
        floor_from_structured3d(path)
    path.write_text(json.dumps({"junctions": []}))
    with pytest.raises(ValueError, match="not a Structured3D annotation"):
        floor_from_structured3d(path)
    rooms, _ = TWO_ROOMS
    path.write_text(json.dumps(_annotation(rooms, [[1.0, -0.2, 1.9, 0.0]])))
    with pytest.raises(ValueError, match="room 'bedroom-1' has no door"):
        floor_from_structured3d(path)


def test_synth_command_takes_a_structured3d_floor(tmp_path, capsys):
    from griha.cli import main

    path = tmp_path / "annotation_3d.json"
    path.write_text(json.dumps(_annotation(*TWO_ROOMS)))
    out = tmp_path / "cap"
    assert main(["synth", str(out), "--structured3d", str(path), "--width", "96", "--height",
                 "72", "--clutter", "none"]) == 0
    assert "of 2 rooms" in capsys.readouterr().out
    assert main(["synth", str(tmp_path / "b"), "--structured3d", str(tmp_path / "no.json")]) == 2
    assert "no.json" in capsys.readouterr().err
