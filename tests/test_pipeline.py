"""The pipeline on hand-made fixture captures with exact answers (griha.geometry.fixtures)."""

import json
import shutil

import numpy as np
import pytest

from griha.geometry.fixtures import (
    FixtureRoom,
    degenerate_room,
    l_building,
    square_room,
    write_fixture_capture,
)
from griha.io import CaptureError, read_capture, read_plan
from griha.metrics.plan import score_plan
from griha.pipeline import PipelineError, PlanOptions, make_plan, needs_depth

SMALL = {"width": 160, "height": 120, "focal": 131.25}


@pytest.fixture(scope="module")
def square(tmp_path_factory):
    return write_fixture_capture(tmp_path_factory.mktemp("sq") / "cap", square_room(), **SMALL)


@pytest.fixture(scope="module")
def lshape(tmp_path_factory):
    return write_fixture_capture(tmp_path_factory.mktemp("l") / "cap", l_building(), **SMALL,
                                 world_yaw=0.6, world_shift=(2.0, -1.0))


def _score(result, root):
    return score_plan(result.plan, read_plan(root / "ground_truth.json"))


@pytest.mark.parametrize("method", ["floorplane", "paper"])
def test_square_room_exact(square, method):
    result = make_plan(read_capture(square), method=method)
    room = result.plan.room("room")
    assert room.area == pytest.approx(12.0, rel=0.005)
    s = _score(result, square)
    assert s.area_mape < 0.5 and s.aspect_mape < 0.5
    door = result.plan.doors[0]
    assert np.linalg.norm(door.center - [2.0, 0.0]) < 0.05
    rep = result.rooms[0]
    assert rep.frames == ["f0000", "f0001", "f0002", "f0003"]
    assert rep.to_dict()["sides"] == pytest.approx([4, 3, 4, 3], abs=0.03)


@pytest.mark.parametrize("method", ["floorplane", "paper"])
def test_l_building_in_a_yawed_session_frame(lshape, method):
    result = make_plan(read_capture(lshape), method=method)
    s = _score(result, lshape)
    assert s.missing == []
    assert s.area_mape < 0.5 and s.aspect_mape < 0.5
    assert np.degrees(result.theta) % 90 == pytest.approx(np.degrees(-0.6) % 90, abs=0.1)
    gt = read_plan(lshape / "ground_truth.json")
    for g in gt.doors:
        err = min(np.linalg.norm(d.center - g.center) for d in result.plan.doors
                  if d.room == g.room)
        assert err < (0.05 if method == "floorplane" else 0.5)


def test_resplit_walls_take_the_building_angle_from_their_runs(lshape):
    # re-split walls with the angle from the boundaries (the path of learned layouts whose
    # photos have too few straight edges): the runs' lines give the angle the labels give
    cap = read_capture(lshape)
    labels = make_plan(cap, options=PlanOptions(shared_walls=False))
    runs = make_plan(cap, options=PlanOptions(resplit_walls=True, manhattan="boundary",
                                              shared_walls=False))
    true = np.degrees(-0.6) % 90
    assert np.degrees(runs.theta) % 90 == pytest.approx(true, abs=0.1)
    assert abs(np.degrees(runs.theta - labels.theta) + 45) % 90 - 45 == pytest.approx(
        0.0, abs=0.05)
    assert _score(runs, lshape).area_mape < 0.5


def _stepped_boundary(phi, cam=(1.0, 1.0), look=(8.0, 6.0), room=(8.0, 6.0), h=1.4,
                      width=320, f=233.0):
    """A level photo's floor boundary in the plan as a label map gives it: each column's
    wall foot (the room's far walls x = 8, y = 6 in a frame turned by ``phi``) rounded to
    the pixel edge above the first floor pixel, then intersected with the floor."""
    from griha.pipeline import _point_sigma

    c = np.asarray(cam, float)
    yaw = np.arctan2(look[1] - c[1], look[0] - c[0])
    fwd, right = np.array([np.cos(yaw), np.sin(yaw)]), np.array([np.sin(yaw), -np.cos(yaw)])
    pts = []
    for u in range(width):
        az = yaw - np.arctan((u - width / 2) / f)
        d = np.array([np.cos(az), np.sin(az)])
        t = min((room[0] - c[0]) / d[0] if d[0] > 0 else np.inf,
                (room[1] - c[1]) / d[1] if d[1] > 0 else np.inf)
        v = np.ceil(h * f / (t * np.cos(az - yaw)) + 0.5) - 0.5  # rows below the centre
        z = h * f / v
        pts.append(c + z * fwd + (u - width / 2) * z / f * right)
    rot = np.array([[np.cos(phi), -np.sin(phi)], [np.sin(phi), np.cos(phi)]])
    xy, cw = np.array(pts) @ rot.T, rot @ c
    return xy, _point_sigma(xy, cw), cw


def test_the_runs_angle_is_not_biased_by_the_boundary_pixel_steps():
    from griha.pipeline import _runs_angle, _tangent_angle

    phi = np.radians(20.0)
    polys = {"a": _stepped_boundary(phi), "b": _stepped_boundary(phi, (0.5, 2.0), (8.0, 4.0))}
    chords = _tangent_angle(list(polys.values()))
    assert abs(np.degrees(chords - phi)) > 3.0  # short chords follow the pixel steps
    assert np.degrees(_runs_angle(polys, chords, PlanOptions())) == pytest.approx(20.0,
                                                                                abs=0.05)


def test_floorplane_with_known_floor_reads_no_depth(square, tmp_path):
    cap_dir = shutil.copytree(square, tmp_path / "nodepth")
    shutil.rmtree(cap_dir / "depth")
    data = json.loads((cap_dir / "capture.json").read_text())
    for f in data["frames"]:
        del f["depth"]
    (cap_dir / "capture.json").write_text(json.dumps(data))
    capture = read_capture(cap_dir)
    assert not needs_depth("floorplane", capture.floor_y)
    result = make_plan(capture, method="floorplane", depth="model")  # never asked for
    assert result.inputs.depths == {} and result.inputs.sources["depth"] == "unused"
    assert result.plan.room("room").area == pytest.approx(12.0, rel=0.005)
    with pytest.raises(CaptureError, match=r"frames\[0\]\.depth"):
        make_plan(capture, method="paper")


def test_unknown_floor_is_estimated_from_depth(tmp_path):
    root = write_fixture_capture(tmp_path / "cap", square_room(), **SMALL, known_floor=False)
    result = make_plan(read_capture(root))
    assert result.inputs.floor_y == pytest.approx(-1.5, abs=0.005)
    assert any("floor_y unknown" in w for w in result.warnings)
    assert result.plan.room("room").area == pytest.approx(12.0, rel=0.01)


def test_per_room_floor_from_depth_removes_a_height_error(tmp_path):
    root = write_fixture_capture(tmp_path / "cap", square_room(), **SMALL)
    data = json.loads((root / "capture.json").read_text())
    data["floor_y"] = -1.45  # 5 cm off: the camera seems 1.45 m high instead of 1.5 m
    (root / "capture.json").write_text(json.dumps(data))
    capture = read_capture(root)
    plain = make_plan(capture, options=PlanOptions(floor_depth_sigma=0)).plan.room("room").area
    fixed = make_plan(capture, options=PlanOptions(floor="depth")).plan.room("room").area
    assert plain < 11.5  # every photo's boundary shrinks towards its camera by 1.45 / 1.5
    assert fixed == pytest.approx(12.0, rel=0.005)
    # by default the capture's depth files (a sensor's) measure the floor too
    sensor = make_plan(capture).plan.room("room").area
    assert plain < sensor, (plain, sensor)


@pytest.mark.parametrize("method", ["floorplane", "paper"])
def test_three_corner_photos_still_give_a_rectangle(square, tmp_path, method):
    cap_dir = shutil.copytree(square, tmp_path / "three")
    data = json.loads((cap_dir / "capture.json").read_text())
    data["frames"] = [f for f in data["frames"] if f["id"] != "f0002"]
    (cap_dir / "capture.json").write_text(json.dumps(data))
    result = make_plan(read_capture(cap_dir), method=method)
    assert result.plan.room("room").area == pytest.approx(12.0, rel=0.01)
    assert len(result.plan.room("room").polygon) == 4


def test_photo_without_boundary_is_skipped_with_a_warning(square):
    result = make_plan(read_capture(square))
    # the door photo looks at the wall from 1.5 m: its floor-wall line is out of view
    assert any("f0004" in w and "no wall-floor boundary" in w for w in result.warnings)


def test_unsolvable_room_is_reported_not_invented(tmp_path):
    rooms = degenerate_room() + [FixtureRoom("ok", square_room()[0].polygon + [0.0, 1.0])]
    root = write_fixture_capture(tmp_path / "cap", rooms, **SMALL)
    result = make_plan(read_capture(root))
    by_id = {r.id: r for r in result.rooms}
    assert not by_id["sliver"].solved and "no wall found" in by_id["sliver"].error
    assert by_id["ok"].solved and result.plan.room_ids == ["ok"]
    assert any("not solved" in w for w in result.warnings)


def test_true_layouts_with_one_wall_foot_unseen_still_solve_the_room(square, tmp_path):
    """A 16:9 crop can cut off a wall's foot in every photo that sees it: with true layouts
    (no re-split) that side has no segment; the room is filled in on it, not lost."""
    from PIL import Image

    cap_dir = shutil.copytree(square, tmp_path / "footless")
    for path in sorted((cap_dir / "layout").glob("*.png")):
        lab = np.array(Image.open(path))
        for u in range(lab.shape[1]):  # wall 3 (the y = 0 side) reaches the image bottom
            rows = np.nonzero(lab[:, u] == 3)[0]
            if len(rows):
                lab[rows[0]:, u] = np.where(lab[rows[0]:, u] == 1, 3, lab[rows[0]:, u])
        Image.fromarray(lab).save(path)
    res = make_plan(read_capture(cap_dir), options=PlanOptions(ceiling_fill="off"))
    room = res.rooms[0]
    assert room.solved, room.error
    assert any("no wall found on the bottom" in w and "filled in" in w for w in room.warnings)
    # the bottom side is placed where the photos' corner rays (exact here) meet the side walls
    assert res.plan.room("room").area == pytest.approx(12.0, rel=0.01)
    # the fit's own messages name the room (the report lists every room's warnings together)
    assert any(w.startswith("room 'room': bottom side: no wall segment; placed where")
               for w in room.warnings)


def test_ablation_switches_change_the_steps(lshape):
    capture = read_capture(lshape)
    base = make_plan(capture, method="paper")
    assert base.options.boundary is True and base.options.shared_walls is False
    loose = make_plan(capture, method="paper",
                      options=PlanOptions(local=False, global_=False, boundary=False))
    assert loose.options.boundary is False
    ours = make_plan(capture)
    assert ours.options.boundary is False and ours.options.shared_walls is True


def test_paper_floor_check_drops_boundary_points_on_furniture(square, tmp_path):
    """A cabinet in front of a wall: the layout still shows the empty room, but the depth of
    the floor pixels under its boundary is the cabinet's front. Algorithm 1 then puts the
    wall there; the floor check leaves those points out."""
    from griha.geometry.runs import floor_upper_boundary
    from griha.io import read_depth_png, write_depth_png

    root = tmp_path / "cap"
    shutil.copytree(square, root)
    capture = read_capture(root)
    frame = capture.frames[0]
    lab = capture.load_layout(frame)
    depth = read_depth_png(root / frame.depth)
    # the cabinet covers the floor pixels under the outer half of the boundary of the
    # frame's left wall, for 12 rows below it: the wall's foot at depth Z seen at 0.6 Z
    pts = floor_upper_boundary(lab)
    left = pts[pts[:, 0] < pts[np.argmin(pts[:, 1]), 0] - 4]
    for u, v in left[: len(left) // 2].astype(int):
        r = int(v + 0.5)
        depth[r:r + 12, u] = 0.6 * depth[r, u]
    write_depth_png(root / frame.depth, depth)
    capture = read_capture(root)
    plain = _score(make_plan(capture, method="paper"), root)
    checked = make_plan(capture, method="paper", options=PlanOptions(paper_floor_check=0.07))
    assert plain.area_mape > 4.0  # 6.0 % here
    assert _score(checked, root).area_mape < 0.5
    with pytest.raises(ValueError, match="paper_floor_check"):
        make_plan(capture, method="paper", options=PlanOptions(paper_floor_check=-0.1))


def test_reused_inputs_give_the_same_plan_and_are_checked(lshape, monkeypatch):
    """Ablations of the later stages reuse stage 1 (no file read again); inputs made with
    options that stage 1 reads differently are refused."""
    capture = read_capture(lshape)
    first = make_plan(capture)
    no_depth = make_plan(capture, options=PlanOptions(floor_depth_sigma=0))
    import griha.pipeline as pipeline

    def no_reading(*args, **kwargs):
        raise AssertionError("stage 1 ran again")

    monkeypatch.setattr(pipeline, "load_inputs", no_reading)
    again = make_plan(capture, inputs=first.inputs)
    assert _score(again, lshape).area_mape == _score(first, lshape).area_mape
    other = make_plan(capture, options=PlanOptions(floor="capture"), inputs=first.inputs)
    assert other.options.floor == "capture"  # needs no depth, which first read (sensor)
    assert first.inputs.depths and first.options.floor_depth_sigma == 0.02
    with pytest.raises(PipelineError, match="not reusable"):  # would need the depth files
        make_plan(capture, inputs=no_depth.inputs)
    with pytest.raises(PipelineError, match="not reusable"):
        make_plan(capture, options=PlanOptions(use_door_photos=False), inputs=first.inputs)


def test_no_model_available_is_a_clear_error(square, monkeypatch):
    """A network without weights (faked, so bundled weights do not matter) is a clear error."""
    import sys
    import types

    from griha.models import ModelUnavailableError

    class NoWeights:
        @classmethod
        def from_weights(cls, path=None):
            raise ModelUnavailableError("no bundled weights")

    monkeypatch.setitem(sys.modules, "griha.models.layout_infer",
                        types.SimpleNamespace(LayoutPredictor=NoWeights))
    capture = read_capture(square)
    with pytest.raises(PipelineError, match="no layout model available"):
        make_plan(capture, layout="model")
    with pytest.raises(PipelineError, match="unknown method"):
        make_plan(capture, method="magic")


def test_missing_oracle_layout_names_the_frame(square, tmp_path):
    cap_dir = shutil.copytree(square, tmp_path / "nolayout")
    data = json.loads((cap_dir / "capture.json").read_text())
    del data["frames"][1]["layout"]
    (cap_dir / "capture.json").write_text(json.dumps(data))
    with pytest.raises(CaptureError, match=r"frames\[1\]\.layout.*f0001"):
        make_plan(read_capture(cap_dir))


def test_model_inputs_are_batched(square, monkeypatch):
    """The networks get all photos in one call each (fake wrappers return the oracle data)."""
    import sys
    import types

    capture = read_capture(square)
    calls = []

    class FakeLayout:
        @classmethod
        def from_weights(cls, path=None):
            return cls()

        def predict(self, images):
            calls.append(("layout", len(images)))
            return [capture.load_layout(f) for f in capture.frames]

    class FakeDoors(FakeLayout):
        def predict(self, images, **kwargs):
            calls.append(("doors", len(images)))
            return [[{"box": list(b), "score": 0.9, "class": "door"} for b in f.doors]
                    + [{"box": [0, 0, 5, 5], "score": 0.1, "class": "door"}]
                    for f in capture.frames]

    monkeypatch.setitem(sys.modules, "griha.models.layout_infer",
                        types.SimpleNamespace(LayoutPredictor=FakeLayout))
    monkeypatch.setitem(sys.modules, "griha.models.door_infer",
                        types.SimpleNamespace(DoorPredictor=FakeDoors))
    result = make_plan(capture, layout="model", doors="model")
    n = len(capture.frames)
    assert calls == [("layout", n), ("doors", n)]
    assert result.plan.room("room").area == pytest.approx(12.0, rel=0.005)
    assert len(result.plan.doors) == 1  # the low-score box is ignored


def test_a_depth_input_layout_network_gets_the_depth_networks_maps_once(square, monkeypatch):
    """A depth-input layout network is fed the depth network's maps, which the depth stage
    reuses instead of running the depth network a second time; with --depth oracle, the
    frames' depth files."""
    import griha.pipeline as pipeline

    capture = read_capture(square)
    calls = []

    class FakeLayout:
        depth_input = True

        def predict(self, images, depths):
            calls.append(("layout", len(images), [float(d.mean()) for d in depths]))
            return [capture.load_layout(f) for f in capture.frames]

    class FakeDepth:
        def predict(self, images, focal=None):
            calls.append(("depth", len(images)))
            return [capture.load_depth(f) for f in capture.frames]

    fakes = {"layout": FakeLayout(), "depth": FakeDepth()}
    monkeypatch.setattr(pipeline, "_predictor", lambda kind, path=None: fakes[kind])
    result = make_plan(capture, layout="model", depth="model", doors="none")
    n = len(capture.frames)
    means = [float(capture.load_depth(f).mean()) for f in capture.frames]
    assert [c[:2] for c in calls] == [("depth", n), ("layout", n)]
    assert calls[1][2] == pytest.approx(means)
    assert result.plan.room("room").area == pytest.approx(12.0, rel=0.01)
    calls.clear()  # with --depth oracle it takes the frames' depth files; no depth network
    make_plan(capture, layout="model", depth="oracle", doors="none")
    assert [c[:2] for c in calls] == [("layout", n)] and calls[0][2] == pytest.approx(means)


def test_layout_support_is_each_photos_wall_floor_ridge_and_votes_in_the_wall_choice(
        square, monkeypatch):
    """A predictor with maps (``predict_full``) gives each photo's support: a sharp ridge of
    0.9 on the fitted wall-floor line gives 0.9, a smear of 0.2 over every row of the map
    (30 rows; the line mid-map, its 6-row window holding a fifth of it) 0.2 * 6 / 30 = 0.04.
    Those
    are the photos' votes with ``wall_vote="support"`` (the default), none with
    ``"photos"``; a photo without a wall-floor line votes 1. The square room (true
    layouts) is solved."""
    import types

    import griha.pipeline as pipeline

    capture = read_capture(square)
    smeared = capture.frames[1].id

    def prediction(f):
        lab = capture.load_layout(f)
        h, w = 30, 40
        small = lab[(np.arange(h) * lab.shape[0] // h)[:, None], np.arange(w) * lab.shape[1] // w]
        b = np.zeros((3, h, w))
        if f.id == smeared:  # its fitted line between rows 14 and 15, a smear around it
            small = np.where(np.arange(h)[:, None] < 15, 3, 1).repeat(w, 1)
            b[1] = 0.2
        else:
            edge = (small[:-1] >= 3) & (small[1:] == 1)
            for c in np.nonzero(edge.any(0))[0]:
                b[1, edge[:, c].argmax(), c] = 0.9
        return types.SimpleNamespace(labels=lab, boundary=b,
                                     layout=types.SimpleNamespace(label_map=lambda: small))

    class Layouts:
        def predict_full(self, images):
            return [prediction(f) for f in capture.frames]

    monkeypatch.setattr(pipeline, "_predictor", lambda kind, path=None: Layouts())
    inputs = pipeline.load_inputs(capture, layout="model", doors="none")
    sup = inputs.layout_support
    assert sup[smeared] == pytest.approx(0.04)
    lined = [fid for fid, v in sup.items() if np.isfinite(v)]
    assert len(lined) == len(capture.frames) - 1  # the door photo shows no wall foot
    assert all(sup[fid] == pytest.approx(0.9) for fid in lined if fid != smeared)
    votes = pipeline._wall_votes(inputs, PlanOptions())
    assert votes == pytest.approx({fid: sup[fid] if fid in lined else 1.0 for fid in sup})
    assert pipeline._wall_votes(inputs, PlanOptions(wall_vote="photos")) is None
    with pytest.raises(ValueError, match="wall_vote: expected 'photos' or 'support'"):
        pipeline._wall_votes(inputs, PlanOptions(wall_vote="both"))
    result = make_plan(capture, layout="model", doors="none")
    assert result.inputs.layout_support == pytest.approx(sup, nan_ok=True)
    assert result.plan.room("room").area == pytest.approx(12.0, rel=0.01)


def test_manhattan_angle_from_straight_edges_on_the_bundled_sample():
    """Edges read as horizontal world lines give the building's axes without any layout."""
    from pathlib import Path

    from griha.pipeline import line_manhattan_angle

    cap = read_capture(Path(__file__).resolve().parents[1] / "data" / "samples" / "offices")
    theta, n = line_manhattan_angle(cap)
    assert n >= 100
    exact = make_plan(cap, doors="none").theta  # true layouts: the boundaries' own directions
    diff = np.degrees(np.angle(np.exp(4j * (theta - exact)))) / 4  # modulo 90 degrees
    assert abs(diff) < 1.0
    res = make_plan(cap, doors="none", options=PlanOptions(manhattan="lines"))
    assert res.theta == pytest.approx(theta)
    assert _score(res, cap.root).area_mape < 5.0


def test_too_few_edges_fall_back_to_the_boundaries(square):
    """The fixture's flat-shaded photos have no edges: a warning, and the boundaries' angle."""
    res = make_plan(read_capture(square), options=PlanOptions(manhattan="lines"))
    assert res.warnings[0].startswith("only 0 straight edges in the photos")
    assert res.plan.room("room").area == pytest.approx(12.0, rel=0.005)


def _bench_capture(tmp_path, start: float):
    """The square room photographed level (floor and ceiling in view), with a bench that
    hides the wall's foot (8 rows of floor labelled wall) right of ``start`` (a fraction of
    the width) in every corner photo. Returns the capture folder."""
    from griha.geometry.runs import floor_upper_boundary
    from griha.io import read_layout_png, write_layout_png

    wide = {"width": 160, "height": 120, "focal": 80.0}
    root = write_fixture_capture(tmp_path / "cap", square_room(), **wide, pitch=0.0)
    for f in read_capture(root).frames:
        if f.kind == "corner":
            lab = read_layout_png(root / f.layout)
            for u, v in floor_upper_boundary(lab, border=0).astype(int):
                if u > start * lab.shape[1]:
                    lab[v + 1: v + 9, u] = lab[v, u]
            write_layout_png(root / f.layout, lab)
    return root


def test_ceiling_rescues_a_wall_floor_boundary_hidden_by_furniture(tmp_path):
    """A bench hides the foot of the right-hand wall in every corner photo (8 rows of floor
    labelled wall): the rescue moves those points out to the wall the ceiling shows."""
    root = _bench_capture(tmp_path, 0.5)
    capture = read_capture(root)
    runs = {on: make_plan(capture, options=PlanOptions(resplit_walls=True, ceiling_rescue=on,
                                                       wall_support="consensus"))
            for on in (False, True)}
    assert _score(runs[False], root).area_mape > 5.0  # measured: 10.1 %
    assert _score(runs[True], root).area_mape < 1.0  # measured: 0.54 %
    room = runs[True].rooms[0].to_dict()
    assert room["ceiling_height"] == pytest.approx(2.8, abs=0.01)
    assert 0.1 < room["hidden_floor_share"] < 0.4
    assert "ceiling_height" not in runs[False].rooms[0].to_dict()


def test_depth_keeps_feet_hidden_by_furniture_out_of_the_ceiling_height(tmp_path):
    """A bench hides the wall's foot in most columns of every corner photo, so most
    floor/ceiling pairs measure the ceiling too low and their mode follows them; the depth
    files show the bench's front nearer than the wall above it, and with
    ``ceiling_depth_check`` only the seen feet measure the height."""
    from griha.geometry.runs import floor_upper_boundary
    from griha.io import read_depth_png, read_layout_png, write_depth_png, write_layout_png

    wide = {"width": 160, "height": 120, "focal": 80.0}  # level photos see floor and ceiling
    root = write_fixture_capture(tmp_path / "cap", square_room(), **wide, pitch=0.0)
    for f in read_capture(root).frames:
        if f.kind == "corner":
            lab = read_layout_png(root / f.layout)
            depth = read_depth_png(root / f.depth)
            for u, v in floor_upper_boundary(lab, border=0).astype(int):
                if u > 0.3 * lab.shape[1]:
                    lab[v + 1: v + 9, u] = lab[v, u]
                    depth[v - 8: v + 9, u] = 0.75 * depth[v - 9, u]  # the bench's front
            write_layout_png(root / f.layout, lab)
            write_depth_png(root / f.depth, depth)
    capture = read_capture(root)
    base = {"resplit_walls": True, "ceiling_rescue": True, "wall_support": "consensus",
            "floor_depth_sigma": 0.0}  # the check alone: depth does not measure the floor
    runs = {on: make_plan(capture, options=PlanOptions(**base, ceiling_depth_check=on))
            for on in (False, True)}
    assert runs[False].inputs.sources["depth"] == "unused"
    assert runs[True].inputs.sources["depth"] == "oracle"
    low = runs[False].rooms[0].ceiling_height
    checked = runs[True].rooms[0].ceiling_height
    assert low < 2.7  # measured: 2.60 m; the true ceiling is 2.8 m above the floor
    assert checked == pytest.approx(2.8, abs=0.02)
    assert _score(runs[False], root).area_mape > 20.0  # measured: 34.4 %
    assert _score(runs[True], root).area_mape < 1.0  # measured: 0.05 %
    # off by default (no gain on balance with the layout network); stage 1's key resolves
    # the options before comparing
    assert PlanOptions().resolved("floorplane", "model").ceiling_depth_check is False
    from griha.pipeline import stage1_key

    for layout in ("model", "oracle"):
        assert (stage1_key("floorplane", "model", layout, "none", PlanOptions())
                == stage1_key("floorplane", "model", layout, "none",
                              PlanOptions().resolved("floorplane", layout)))
    for bad in (0.0, 1.0, "0.1", -0.2):
        with pytest.raises(ValueError, match="PlanOptions.ceiling_depth_tolerance"):
            PlanOptions(ceiling_depth_tolerance=bad).resolved("floorplane", "model")


def test_a_known_ceiling_height_replaces_the_measured_one(tmp_path):
    """The bench of the test above hides most wall feet, so the pairs measure the ceiling
    too low (2.60 m); told the true 2.8 m (``ceiling_height``), the rescue puts every hidden
    foot back on its wall."""
    root = _bench_capture(tmp_path, 0.3)
    capture = read_capture(root)
    base = {"resplit_walls": True, "ceiling_rescue": True, "wall_support": "consensus"}
    measured = make_plan(capture, options=PlanOptions(**base))
    known = make_plan(capture, options=PlanOptions(**base, ceiling_height=2.8))
    assert measured.rooms[0].ceiling_height < 2.7
    assert known.rooms[0].ceiling_height == 2.8
    assert _score(measured, root).area_mape > 20.0
    assert _score(known, root).area_mape < 1.0
    for bad in (0.0, -2.5, float("nan"), True, "2.8"):
        with pytest.raises(ValueError, match="PlanOptions.ceiling_height"):
            PlanOptions(ceiling_height=bad).resolved("floorplane", "model")


def test_depth_check_without_a_depth_model_is_skipped_with_a_warning(square, monkeypatch):
    """Learned layouts with the depth network missing: the plan is made, the check skipped."""
    import griha.pipeline as pipeline

    real = pipeline._predictor

    def no_depth(kind, path=None):
        if kind == "depth":
            raise PipelineError("no depth model available (test)")
        return real(kind, path)

    monkeypatch.setattr(pipeline, "_predictor", no_depth)
    capture = read_capture(square)
    res = make_plan(capture, layout="oracle", depth="model", doors="none",
                    options=PlanOptions(ceiling_depth_check=True, ceiling_rescue=True,
                                        resplit_walls=True))
    assert res.inputs.sources["depth"] == "unused"
    assert any("depth checks (ceiling depth check, floor heights from depth) skipped" in w
               for w in res.warnings)
    assert len(res.plan.rooms) == 1


def test_ceiling_out_of_view_is_a_warning_not_a_correction(square):
    """The fixture's photos look down: no wall-ceiling boundary, so nothing is moved."""
    res = make_plan(read_capture(square), options=PlanOptions(resplit_walls=True,
                                                              ceiling_rescue=True))
    assert any("to measure the ceiling height" in w for w in res.warnings)
    assert res.plan.room("room").area == pytest.approx(12.0, rel=0.005)


def _room_scaled_depth(monkeypatch, capture, scale: dict[str, float]):
    """Make the pipeline's depth network the capture's depth files, scaled per room."""
    import griha.pipeline as pipeline

    class RoomDepth:
        def predict(self, images, focal=None):
            assert len(images) == len(capture.frames)
            return [scale.get(f.room, 1.0) * capture.load_depth(f) for f in capture.frames]

    real = pipeline._predictor
    monkeypatch.setattr(pipeline, "_predictor", lambda kind, path=None: (
        RoomDepth() if kind == "depth" else real(kind, path)))


def test_floor_from_mis_scaled_model_depth_is_self_calibrated(tmp_path, monkeypatch):
    """Without floor_y, a depth network 8 % too far puts every camera 8 % too high; the
    photos then disagree about the walls, and the floor calibration (with the wide prior of
    an estimated floor) takes most of it out."""
    root = write_fixture_capture(tmp_path / "cap", square_room(), **SMALL, known_floor=False,
                                 stand_jitter=0.4, seed=3)
    capture = read_capture(root)
    _room_scaled_depth(monkeypatch, capture, {"room": 1.08})  # a network whose scale is off
    kept = make_plan(capture, depth="model", options=PlanOptions(floor="capture"))
    calibrated = make_plan(capture, depth="model")
    gt = read_plan(root / "ground_truth.json")
    err_kept = score_plan(kept.plan, gt).area_mape
    err_cal = score_plan(calibrated.plan, gt).area_mape
    assert err_kept > 10            # (1.08)^2: 17 % too large
    assert err_cal < 2.0, (err_kept, err_cal)  # measured: 20.0 % -> 0.09 %


def _first_photo_without_floor(tmp_path, start: float):
    """The level square-room fixture whose first photo lost its floor right of ``start``
    (a fraction of the width): each column's floor takes the label of the wall above it."""
    from griha.geometry.boundary import FLOOR
    from griha.io import read_layout_png, write_layout_png

    wide = {"width": 160, "height": 120, "focal": 80.0}
    root = write_fixture_capture(tmp_path / "cap", square_room(), **wide, pitch=0.0)
    first = read_capture(root).frames[0]
    lab = read_layout_png(root / first.layout)
    for u in range(int(start * lab.shape[1]), lab.shape[1]):
        col = lab[:, u]
        floor = np.flatnonzero(col == FLOOR)
        if len(floor):
            col[floor] = col[floor[0] - 1]
    write_layout_png(root / first.layout, lab)
    return root, first, read_capture(root)


@pytest.mark.parametrize("path", [dict(resplit_walls=True, ceiling_rescue=True),
                                  dict(resplit_walls=False)], ids=["resplit", "labels"])
def test_a_photo_that_shows_no_floor_gets_its_walls_from_the_ceiling(tmp_path, path):
    """One corner photo's floor is cut off (labelled as the walls above it, as in a wide
    photo): with ``ceiling_fill="photos"`` (the default) its walls come from its wall-ceiling
    boundary at the ceiling height the other photos measure; without, it is skipped."""
    root, first, capture = _first_photo_without_floor(tmp_path, 0.0)
    runs = {on: make_plan(capture, options=PlanOptions(**path,
                                                       ceiling_fill="photos" if on else "off"))
            for on in (False, True)}
    assert runs[False].observations[first.id].segments == []
    assert any(f"{first.id}: no wall-floor boundary visible; photo skipped" in w
               for w in runs[False].warnings)
    o = runs[True].observations[first.id]
    assert o.segments and o.ceiling_only > 100
    assert any(f"{first.id}: no wall-floor boundary visible; walls from its wall-ceiling "
               "boundary" in w for w in runs[True].warnings)
    assert first.id in runs[True].rooms[0].frames
    assert _score(runs[True], root).area_mape < 1.0


def test_ceiling_refine_keeps_exact_inputs_exact(square, tmp_path):
    """The second pass (walls from the ceiling at calibrated heights) changes nothing where
    floor and ceiling boundaries are both exact, and it only runs with the calibration."""
    wide = {"width": 160, "height": 120, "focal": 80.0}
    root = write_fixture_capture(tmp_path / "cap", square_room(), **wide, pitch=0.0)
    capture = read_capture(root)
    base = dict(resplit_walls=True, ceiling_rescue=True, wall_support="consensus")
    runs = {on: make_plan(capture, options=PlanOptions(**base, ceiling_refine=on,
                                                       ceiling_fill="columns"))
            for on in (False, True)}
    for res in runs.values():
        assert _score(res, root).area_mape < 1.0
    a = runs[True].plan.room("room").polygon
    b = runs[False].plan.room("room").polygon
    assert np.abs(a - b).max() < 0.03
    model = PlanOptions().resolved("floorplane", "model")
    assert model.ceiling_refine is True and model.ceiling_fill == "columns"
    oracle = PlanOptions().resolved("floorplane", "oracle")
    assert oracle.ceiling_refine is False and oracle.ceiling_fill == "photos"


def test_column_fill_on_trusted_labels_adds_ceiling_points_on_the_walls(tmp_path):
    """``ceiling_fill="columns"`` with per-label segments: a photo whose right half lost its
    floor keeps its floor segments and gains ceiling points there; the room stays exact."""
    root, first, capture = _first_photo_without_floor(tmp_path, 0.5)
    res = make_plan(capture, options=PlanOptions(resplit_walls=False, ceiling_fill="columns"))
    o = res.observations[first.id]
    assert o.ceiling_only > 30 and o.ceiling_height == pytest.approx(2.8, abs=0.05)
    assert not any(first.id in w and "wall-ceiling" in w for w in res.warnings)
    assert _score(res, root).area_mape < 1.0
    base = make_plan(capture, options=PlanOptions(resplit_walls=False, ceiling_fill="photos"))
    assert base.observations[first.id].ceiling_only == 0  # it has floor segments: untouched


def test_blank_and_very_dark_photos_before_the_networks(tmp_path, monkeypatch):
    """A black photo is not shown to the networks (its layout is all unknown, the photo is
    skipped, said in the warnings); a very dark one is stretched before they see it."""
    from PIL import Image

    import griha.pipeline as pipeline
    from griha.geometry.fixtures import square_room, write_fixture_capture

    root = write_fixture_capture(tmp_path / "cap", square_room(), width=160, height=120,
                                 focal=131.25)
    capture = read_capture(root)
    black, dark = capture.frames[0], capture.frames[1]
    for f in capture.frames[2:]:  # fixture photos are uniform grey: give them contrast
        Image.fromarray(np.linspace(0, 200, 160, dtype=np.uint8)[None, :, None].repeat(
            120, 0).repeat(3, 2)).save(root / f.image)
    Image.new("RGB", (160, 120)).save(root / black.image)
    ramp = np.linspace(0, 20, 160)[None, :, None].repeat(120, 0).repeat(3, 2)  # 0..20 grey
    Image.fromarray(np.rint(ramp).astype(np.uint8)).save(root / dark.image)
    seen = []

    class Layouts:  # stands in for the network: the true layouts, photos in capture order
        def predict(self, images):
            seen.extend(images)
            return [capture.load_layout(f) for f in capture.frames]

    monkeypatch.setattr(pipeline, "_predictor", lambda kind, path=None: Layouts())
    inputs = pipeline.load_inputs(read_capture(root), layout="model", doors="none")
    assert not inputs.layouts[black.id].any()
    assert (inputs.layouts[dark.id] == capture.load_layout(dark)).all()
    assert seen[1].max() == 255 and seen[1].min() == 0  # stretched
    assert any(f"{black.id}: the photo is blank" in w for w in inputs.warnings)
    assert any(f"{dark.id}: very low contrast" in w for w in inputs.warnings)
    result = make_plan(read_capture(root), layout="model", doors="none")
    assert any(f"{black.id}: the photo is blank" in w for w in result.warnings)


def test_shared_image_files_are_warned_and_all_blank_photos_refused(tmp_path, monkeypatch):
    import griha.pipeline as pipeline
    from griha.geometry.fixtures import square_room, write_fixture_capture

    root = write_fixture_capture(tmp_path / "cap", square_room(), width=160, height=120,
                                 focal=131.25)
    data = json.loads((root / "capture.json").read_text())
    data["frames"][1]["image"] = data["frames"][0]["image"]
    (root / "capture.json").write_text(json.dumps(data))
    capture = read_capture(root)
    result = make_plan(capture)
    assert any("f0000, f0001: frames name the same image file" in w for w in result.warnings)

    class Layouts:  # whatever it says is dropped: every photo is black
        def predict(self, images):
            return [np.full(im.shape[:2], 3, np.uint8) for im in images]

    from PIL import Image

    for f in capture.frames:
        Image.new("RGB", (160, 120)).save(root / f.image)
    monkeypatch.setattr(pipeline, "_predictor", lambda kind, path=None: Layouts())
    with pytest.raises(PipelineError, match="no photo has any layout label.*the photo is blank"):
        make_plan(read_capture(root), layout="model", doors="none")


def test_label_map_extractions_are_kept_per_map_and_returned_as_copies():
    from griha.pipeline import Inputs, _from_layout

    lab = np.ones((4, 6), np.uint8)
    inputs = Inputs({"f0": lab}, {}, {}, None, "capture", {})
    calls = []

    def extract(m):
        calls.append(m)
        return {"a": np.arange(3.0)}

    first = _from_layout(inputs, "f0", "x", extract)
    first["a"][0] = 99.0  # the caller's copy, not the kept value
    assert _from_layout(inputs, "f0", "x", extract)["a"].tolist() == [0.0, 1.0, 2.0]
    assert len(calls) == 1
    inputs.layouts["f0"] = lab.copy()  # another map under the same frame: extracted again
    _from_layout(inputs, "f0", "x", extract)
    assert len(calls) == 2


@pytest.mark.parametrize("name", ["wall_range_power", "floor_range_power"])
def test_range_powers_are_checked_by_name(name):
    assert getattr(PlanOptions(**{name: 2.0}).resolved("floorplane", "model"), name) == 2.0
    for bad in (-1.0, float("nan"), "4"):
        with pytest.raises(ValueError, match=f"PlanOptions.{name}"):
            PlanOptions(**{name: bad}).resolved("floorplane", "model")


@pytest.mark.parametrize("name", ["layout_type_fit", "layout_floor_anchor",
                                  "layout_ceiling_anchor", "layout_floor_huber_low",
                                  "layout_map_offset", "layout_edge_snap",
                                  "layout_edge_snap_ceiling"])
def test_layout_post_options_are_checked_and_reach_the_predictor(name, tmp_path, monkeypatch):
    import griha.pipeline as pipeline
    from griha.geometry.fixtures import square_room, write_fixture_capture
    from griha.models.layout_infer import LayoutPredictor

    for bad in (-1.0, float("nan"), "4"):
        with pytest.raises(ValueError, match=f"PlanOptions.{name}"):
            PlanOptions(**{name: bad}).resolved("floorplane", "model")
    attr = pipeline._LAYOUT_POST[name]
    import inspect

    assert attr in inspect.signature(LayoutPredictor).parameters  # a real predictor setting
    root = write_fixture_capture(tmp_path / "cap", square_room(), width=160, height=120,
                                 focal=131.25)
    capture = read_capture(root)
    seen = []

    class Layouts:  # stands in for the network; records the post-processing it was given
        type_fit_weight = floor_anchor = ceiling_anchor = floor_huber_low = map_offset = -1.0
        edge_snap = edge_snap_ceiling = -1.0

        def predict(self, images):
            seen.append({a: getattr(self, a) for a in pipeline._LAYOUT_POST.values()})
            return [capture.load_layout(f) for f in capture.frames]

    monkeypatch.setattr(pipeline, "_predictor", lambda kind, path=None: Layouts())
    pipeline.load_inputs(capture, layout="model", doors="none",
                         options=PlanOptions(**{name: 3.0}))
    assert seen[-1][attr] == 3.0  # the option set it
    assert all(v == -1.0 for a, v in seen[-1].items() if a != attr)  # None: left alone
    key = pipeline.stage1_key("floorplane", "oracle", "model", "none", PlanOptions())
    assert key != pipeline.stage1_key("floorplane", "oracle", "model", "none",
                                      PlanOptions(**{name: 3.0}))


def test_refine_guard_keeps_a_room_that_would_lose_its_cameras(tmp_path):
    import griha.pipeline as pipeline
    from griha.geometry.camera import world_to_plan
    from griha.geometry.fixtures import square_room, write_fixture_capture

    capture = read_capture(write_fixture_capture(tmp_path / "cap", square_room(), width=160,
                                                 height=120, focal=131.25))
    cams = np.array([world_to_plan(f.pose.t) for f in capture.frames])
    assert cams[:, 0].min() > 0.1 and cams[:, 0].max() < 3.9  # all inside the 4 x 3 m room
    square = np.array([[0, 0], [4, 0], [4, 3], [0, 3]], float)
    before = pipeline.RoomReport("room", square, [])
    # a refinement that moves the right wall to x = 2: some cameras are outside now
    cut = pipeline.RoomReport("room", np.array([[0, 0], [2, 0], [2, 3], [0, 3]], float), [])
    n_out = int((cams[:, 0] >= 2.0 - 0.1).sum())
    assert n_out > 0
    for bad in (-0.1, float("nan"), "0.1"):
        with pytest.raises(ValueError, match="PlanOptions.ceiling_refine_guard"):
            PlanOptions(ceiling_refine_guard=bad).resolved("floorplane", "model")
    kept = pipeline._guard_refined_rooms(capture, [before], [cut], 0.1)
    assert kept[0] is before
    assert any(f"left {n_out} of its own cameras outside" in w for w in before.warnings)
    # a refinement that keeps the cameras inside stands
    grown = pipeline.RoomReport("room", square * 1.05, [])
    assert pipeline._guard_refined_rooms(capture, [before], [grown], 0.1)[0] is grown
    # a first pass that already failed the test is no better: the refinement stands
    bad = pipeline.RoomReport("room", np.array([[0, 0], [1, 0], [1, 3], [0, 3]], float), [])
    assert pipeline._guard_refined_rooms(capture, [bad], [cut], 0.1)[0] is cut


def test_floor_heights_from_depth_correct_a_wrong_floor(tmp_path):
    """The capture's floor_y 12 cm too high (as after vertical drift): every camera seems
    12 cm lower above the floor and the room shrinks by (1.38 / 1.5)^2, which one room's
    photos alone cannot tell; the depth files show the true heights, and with
    ``floor_depth_sigma`` the room's floor offset moves towards the depth's, all the way when
    the depth is trusted, part of it against the prior that floor_y is right at the start."""
    root = write_fixture_capture(tmp_path / "cap", square_room(), **SMALL)
    meta = json.loads((root / "capture.json").read_text())
    meta["floor_y"] = -1.38  # the cameras are 1.5 m above the true floor
    (root / "capture.json").write_text(json.dumps(meta))
    capture = read_capture(root)

    def run(sigma):
        return make_plan(capture, depth="oracle", options=PlanOptions(floor_depth_sigma=sigma))

    off = run(0.0)
    assert off.inputs.sources["depth"] == "unused"
    assert off.plan.room("room").area < 10.2  # measured: 9.72 m²; the calibration keeps floor_y
    cal = off.rooms[0].floor
    assert cal.offset == 0.0 and np.isfinite(cal.std)
    tight = run(1e-4)  # the depth trusted: the room's offset is the depth's
    assert tight.inputs.sources["depth"] == "oracle"
    heights = [o.depth_height for o in tight.observations.values()
               if o.depth_height is not None]
    assert heights and np.allclose(heights, 1.5, atol=0.01)
    assert tight.rooms[0].floor.offset == pytest.approx(-0.12, abs=0.01)
    assert tight.plan.room("room").area == pytest.approx(12.0, rel=0.01)  # measured: 12.00
    # the room report's message quotes the offset applied, not the calibration's alone
    assert any("with the depth maps' drift trend" in w for w in tight.rooms[0].warnings)
    loose = run(0.05)  # one room's depth against the start prior (1.5 cm, true layouts)
    assert tight.rooms[0].floor.offset < loose.rooms[0].floor.offset < -0.001
    assert PlanOptions().resolved("floorplane", "model").floor_depth_sigma == 0.2
    assert PlanOptions().resolved("floorplane", "oracle").floor_depth_sigma == 0.0
    for bad in (-0.1, float("nan"), "0.4"):
        with pytest.raises(ValueError, match="PlanOptions.floor_depth_sigma"):
            PlanOptions(floor_depth_sigma=bad).resolved("floorplane", "model")
    for name in ("floor_depth_bias", "camera_margin"):
        for bad in (-0.1, float("nan"), "0.4"):
            with pytest.raises(ValueError, match=f"PlanOptions.{name}"):
                PlanOptions(**{name: bad}).resolved("floorplane", "model")


def test_unknown_floor_is_one_for_the_storey(tmp_path, monkeypatch):
    """Without floor_y, a depth network 8 % too far in one room of three (its camera seems
    1.62 m high) moves that room's own floor 12 cm; photographed with the symmetric protocol
    (each wall seen from one distance) the photos cannot see it. One floor for the storey,
    the median over all photos, is right: 8 of the 12 photos see their floor at scale."""
    root = write_fixture_capture(tmp_path / "cap", l_building(), **SMALL, known_floor=False)
    capture = read_capture(root)
    _room_scaled_depth(monkeypatch, capture, {"a": 1.08})
    gt = read_plan(root / "ground_truth.json")
    rooms = make_plan(capture, depth="model", doors="none",
                      options=PlanOptions(estimated_floor="rooms"))
    storey = make_plan(capture, depth="model", doors="none", inputs=rooms.inputs)
    assert rooms.inputs.room_floor_y["a"] == pytest.approx(-1.5 - 0.12, abs=0.01)
    assert rooms.inputs.room_floor_y["b"] == pytest.approx(-1.5, abs=0.005)
    err = {r.id: r.area_error for r in score_plan(rooms.plan, gt).rooms}
    assert err["a"] > 0.10  # 1.62 / 1.5 squared: 17 % too large
    assert any("one for the storey" in w for w in storey.warnings)
    assert storey.floor_y == pytest.approx(-1.5, abs=0.005)  # the storey's, before calibration
    assert rooms.floor_y == rooms.inputs.floor_y  # the median of the rooms' own
    s = score_plan(storey.plan, gt)
    assert s.area_mape < 1.0, s.rooms
    assert rooms.inputs.room_floor_y["a"] == pytest.approx(-1.62, abs=0.01)  # not changed
    for bad in ({"estimated_floor": "room"}, {"estimated_floor_start": 0.0},
                {"estimated_floor_start": float("nan")}):
        with pytest.raises(ValueError, match="PlanOptions.estimated_floor"):
            PlanOptions(**bad).resolved("floorplane", "model")


def test_shared_wall_resize_defaults_by_layout_source_and_checks_its_values(lshape,
                                                                          monkeypatch):
    """Learned layouts move rooms' sides at too-thin shared walls (0.03 m prior), true ones
    only move rooms; a bad value names its option."""
    import griha.pipeline as pipeline

    opts = PlanOptions()
    assert opts.resolved("floorplane", layout="model").shared_wall_resize == 0.03
    assert opts.resolved("floorplane", layout="oracle").shared_wall_resize == 0.0
    assert PlanOptions(shared_wall_resize=0.2).resolved(
        "floorplane", layout="oracle").shared_wall_resize == 0.2
    with pytest.raises(ValueError, match="PlanOptions.shared_wall_resize: expected metres >= 0"):
        PlanOptions(shared_wall_resize=-1.0).resolved("floorplane", layout="model")
    with pytest.raises(ValueError, match="PlanOptions.shared_wall_drift: expected metres > 0"):
        PlanOptions(shared_wall_drift=0.0).resolved("floorplane", layout="model")
    # a room whose area the step changes says so: the fixture's 0.1 m partitions pulled to
    # 0.6 m shrink rooms a and b by a few per cent
    capture = read_capture(lshape)
    wide = make_plan(capture, options=PlanOptions(shared_wall_resize=0.5, shared_wall_target=0.6))
    moved = [r.id for r in wide.rooms if any("sides moved where a shared wall" in w
                                             for w in r.warnings)]
    assert "a" in moved and wide.plan.room("a").area < 12.0 * 0.98
    # the room step hands the options to the geometry (and skips it at 0)
    calls = []

    def record(polys, theta, **kw):
        calls.append(kw)
        return polys, []

    monkeypatch.setattr(pipeline, "resize_at_shared_walls", record)
    a = make_plan(capture)
    assert calls == []
    make_plan(capture, options=PlanOptions(shared_wall_resize=0.2, shared_wall_drift=0.3,
                                           shared_wall_target=0.12, shared_wall_overlap=0.5),
              inputs=a.inputs)
    assert calls == [dict(side_sigma=0.2, drift_sigma=0.3, scale_sigma=0.0, thickness=0.12,
                          max_overlap=0.5)]


def test_door_box_selection_by_photo_kind_hand_worked():
    from griha.pipeline import select_door_boxes

    found = [{"box": [0, 0, 5, 5], "score": s} for s in (0.9, 0.55, 0.3)]
    scores = lambda kept: [b["score"] for b in kept]  # noqa: E731
    opts = PlanOptions()  # door_score 0.55 for every photo
    assert scores(select_door_boxes(found, False, opts)) == [0.9, 0.55]
    assert scores(select_door_boxes(found, True, opts)) == [0.9, 0.55]
    strict = PlanOptions(door_score=0.6)
    assert scores(select_door_boxes(found, False, strict)) == [0.9]
    corner = PlanOptions(door_corner_score=0.6)  # corner photos stricter, door photos as before
    assert scores(select_door_boxes(found, False, corner)) == [0.9]
    assert scores(select_door_boxes(found, True, corner)) == [0.9, 0.55]
    weak = found[2:]  # a door photo keeps its best box above door_photo_score, a corner none
    assert scores(select_door_boxes(weak, True, opts)) == [0.3]
    assert select_door_boxes(weak, False, opts) == []
    assert select_door_boxes(weak, True, PlanOptions(door_photo_score=0.35)) == []


def test_door_options_are_checked_and_keyed(square):
    from griha.pipeline import stage1_key

    with pytest.raises(ValueError, match="door_frames"):
        PlanOptions(door_frames="corner").resolved("floorplane")
    # the corner photos' score threshold is read by stage 1 (box selection), stage 4's not
    base = stage1_key("floorplane", "oracle", "model", "model", PlanOptions())
    assert stage1_key("floorplane", "oracle", "model", "model",
                      PlanOptions(door_corner_score=0.7)) != base
    assert stage1_key("floorplane", "oracle", "model", "model",
                      PlanOptions(door_merge_radius=1.0, door_frames="door",
                                  door_corner_cut=False)) == base


def test_door_photo_boxes_alone_or_strict_corner_photos_keep_the_door(square, monkeypatch):
    """Fake detector: every photo's true boxes at 0.9, plus a false box only corner photos get."""
    capture = read_capture(square)
    _fake_door_detector(monkeypatch, capture, lambda f: (
        [{"box": list(b), "score": 0.9, "class": "door"} for b in f.doors]
        + ([{"box": [60, 30, 80, 90], "score": 0.6, "class": "door"}]
           if f.kind == "corner" else [])))
    gt = read_plan(square / "ground_truth.json")

    def doors(**opts):
        res = make_plan(capture, doors="model", options=PlanOptions(**opts))
        return res, sorted(tuple(np.round(d.center, 1)) for d in res.plan.doors)

    base, all_doors = doors()
    assert len(all_doors) > len(gt.doors)  # the false corner-photo boxes add doors
    for opts in ({"door_frames": "door"}, {"door_corner_score": 0.7}):
        res, kept = doors(**opts)
        assert len(kept) == len(gt.doors)
        assert np.linalg.norm(res.plan.doors[0].center - gt.doors[0].center) < 0.05
        assert res.plan.room("room").area == base.plan.room("room").area  # rooms first


def test_door_defaults_measured_on_the_selection_set_and_the_old_ones_reachable(square,
                                                                              monkeypatch):
    """A 0.52 box (a cabinet, say) places a door with the old threshold, not the new one."""
    assert (PlanOptions().door_score, PlanOptions().door_cut_margin) == (0.55, 0.01)
    capture = read_capture(square)
    corner = next(f for f in capture.frames if f.kind == "corner")
    _fake_door_detector(monkeypatch, capture, lambda f: (
        [{"box": list(b), "score": 0.9, "class": "door"} for b in f.doors]
        + ([{"box": [60, 30, 80, 90], "score": 0.52, "class": "door"}]
           if f.id == corner.id else [])))
    new = make_plan(capture, doors="model")
    old = make_plan(capture, doors="model",
                    options=PlanOptions(door_score=0.5, door_cut_margin=0.0))
    gt = read_plan(square / "ground_truth.json")
    assert len(new.plan.doors) == len(gt.doors) and len(old.plan.doors) > len(gt.doors)


def test_door_boxes_whose_foot_is_off_the_floor_place_no_door(square, monkeypatch):
    """A corner photo's box high on the wall (a window, a picture: its bottom edge above the
    horizon, rows < 12 at this pitch) places a door unless the foot checks are on (default);
    the true doors' boxes stand on their walls and stay."""
    capture = read_capture(square)
    _fake_door_detector(monkeypatch, capture, lambda f: (
        [{"box": list(b), "score": 0.9, "class": "door"} for b in f.doors]
        + ([{"box": [60, 2, 80, 10], "score": 0.9, "class": "door"}]
           if f.kind == "corner" else [])))
    gt = read_plan(square / "ground_truth.json")
    assert (PlanOptions().door_foot_in, PlanOptions().door_foot_out) == (0.3, 0.6)
    loose = make_plan(capture, doors="model",
                      options=PlanOptions(door_foot_in=None, door_foot_out=None))
    assert len(loose.plan.doors) > len(gt.doors)
    for opts in ({}, {"door_foot_in": None}, {"door_foot_frames": "corner"}):
        res = make_plan(capture, doors="model", options=PlanOptions(**opts),
                        inputs=loose.inputs)
        assert len(res.plan.doors) == len(gt.doors)
        assert np.linalg.norm(res.plan.doors[0].center - gt.doors[0].center) < 0.05
        assert any("foot is off its wall [60, 2, 80, 10]" in w for w in res.warnings)
        assert res.plan.room("room").area == loose.plan.room("room").area
    # a capture's own boxes (doors="oracle") are doors: not checked
    from dataclasses import replace

    from griha.pipeline import place_doors

    own = replace(loose.inputs, sources={**loose.inputs.sources, "doors": "oracle"})
    kept = place_doors(capture, own, loose.rooms, loose.method, loose.observations, loose.theta,
                       PlanOptions())
    assert len(kept) == len(loose.plan.doors)
    with pytest.raises(ValueError, match="door_foot_frames"):
        PlanOptions(door_foot_frames="door").resolved("floorplane")
    with pytest.raises(ValueError, match="door_foot_in"):
        PlanOptions(door_foot_in=-0.1).resolved("floorplane")


def test_the_detector_runs_at_the_lowest_door_threshold(square, monkeypatch):
    """A door photo's weak best box (0.1) reaches the fallback: the detector is asked for it."""
    capture = read_capture(square)
    asked = _fake_door_detector(monkeypatch, capture, lambda f: [
        {"box": list(b), "score": 0.1, "class": "door"} for b in f.doors])
    assert not make_plan(capture, doors="model").plan.doors  # 0.1 < door_photo_score 0.25
    assert asked == [0.25]  # min(door_score 0.55, door_photo_score 0.25)
    res = make_plan(capture, doors="model", options=PlanOptions(door_photo_score=0.05))
    assert asked[-1] == 0.05
    assert res.plan.doors  # the door photo's 0.1 box placed its door
    make_plan(capture, doors="model", options=PlanOptions(door_photo_score=0.6,
                                                          door_corner_score=0.3))
    assert asked[-1] == 0.3


def _fake_door_detector(monkeypatch, capture, detections):
    """Stand in for the door network: ``detections(frame)`` gives each photo's boxes.

    Returns the list of the score thresholds the pipeline asked the detector for.
    """
    import sys
    import types

    asked: list[float] = []

    class FakeDoors:
        @classmethod
        def from_weights(cls, path=None):
            return cls()

        def predict(self, images, score_threshold=0.25):
            asked.append(score_threshold)
            return [[d for d in detections(f) if d["score"] >= score_threshold]
                    for f in capture.frames]

    monkeypatch.setitem(sys.modules, "griha.models.door_infer",
                        types.SimpleNamespace(DoorPredictor=FakeDoors))
    return asked
