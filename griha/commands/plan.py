"""``griha plan CAPTURE_DIR --out OUT_DIR``: a floor plan from a capture (or a folder of them).

Writes ``plan.json`` (contract plan format), ``plan.svg``/``plan.png``, ``plan.dxf``,
``report.md``/``report.json`` and with ``--dump`` the depth, layout and door boxes used plus
per-photo boundary overlays. Never writes inside the capture folder; refuses a non-empty
``OUT_DIR`` unless ``--force``. A folder whose subfolders hold ``capture.json`` files is
processed capture by capture (``--workers N`` in parallel) into ``OUT_DIR/<capture name>/``.
"""

from __future__ import annotations

import argparse
import dataclasses
import json
import sys
from pathlib import Path
from typing import Any

import numpy as np

HELP = "make a floor plan from a capture"



def _photo_side(text: str) -> int:
    """``--max-photo-side``: 0 (off) or at least 16 pixels."""
    try:
        v = int(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"expected whole pixels, got {text!r}") from None
    if v != 0 and v < 16:
        raise argparse.ArgumentTypeError(f"expected 0 (off) or at least 16 pixels, got {v}")
    return v

def configure(parser: argparse.ArgumentParser) -> None:
    """Add the command's arguments."""
    parser.add_argument("capture", type=Path,
                        help="capture folder (with capture.json), or a folder of captures")
    parser.add_argument("--out", type=Path, required=True, help="output folder")
    parser.add_argument("--method", choices=["paper", "floorplane"], default="floorplane",
                        help="back end: the paper's Algorithms 1-3 or ours (default)")
    parser.add_argument("--depth", choices=["model", "oracle"], default="model",
                        help="depth source (only used when the method needs depth)")
    parser.add_argument("--layout", choices=["model", "oracle"], default="model",
                        help="layout source")
    parser.add_argument("--doors", choices=["model", "oracle", "none"], default="model",
                        help="door boxes source")
    for kind, flag in (("depth", "--depth-weights"), ("layout", "--layout-weights"),
                       ("doors", "--door-weights")):
        parser.add_argument(flag, type=Path, default=None, metavar="FILE",
                            help=f"{kind} weights for --{kind} model (default: data/weights/)")
    parser.add_argument("--dump", action="store_true",
                        help="also write the depth, layout, door boxes and boundary overlays used")
    parser.add_argument("--force", action="store_true", help="write into a non-empty OUT_DIR")
    parser.add_argument("--workers", type=int, default=1,
                        help="parallel workers for a folder of captures")
    parser.add_argument("--floor", choices=["calibrate", "capture", "depth"],
                        default="calibrate",
                        help="floorplane: rays meet the capture's floor_y and each room's floor "
                        "height is self-calibrated from its photos (no depth; default), "
                        "floor_y as it is, or a floor re-estimated per room from depth")
    parser.add_argument("--unknown-floor", choices=["storey", "rooms"], default="storey",
                        help="a capture without floor_y, with --depth model: one floor for the "
                        "storey from all photos' depth, then calibrated (default), or each "
                        "room's own floor from its photos' depth")
    g = parser.add_argument_group("back-end steps (for ablations)")
    g.add_argument("--local", action=argparse.BooleanOptionalAction, default=True,
                   help="per-photo regularisation")
    g.add_argument("--global", dest="global_", action=argparse.BooleanOptionalAction,
                   default=True, help="global regularisation (Manhattan, collinear sides)")
    g.add_argument("--boundary-alignment", dest="boundary",
                   action=argparse.BooleanOptionalAction, default=None,
                   help="Algorithms 2-3 (default: on for paper, off for floorplane)")
    g.add_argument("--shared-walls", action=argparse.BooleanOptionalAction, default=None,
                   help="common thickness of shared walls (default: on for floorplane)")
    g.add_argument("--manhattan", choices=["boundary", "lines"], default=None,
                   help="building direction from the wall-floor boundaries or from the photos' "
                        "straight edges (default: lines for floorplane with model layouts)")
    g.add_argument("--wall-support", choices=["points", "consensus"], default=None,
                   help="floorplane: a side's wall is the group with most points or the offset "
                        "most photos agree on (default: consensus for model layouts)")
    g.add_argument("--wall-vote", choices=["photos", "support"], default="support",
                   help="floorplane, consensus: a photo agreeing with a candidate wall counts "
                        "one, or how firmly the layout network's maps support its wall-floor "
                        "line (default: support; no effect with true layouts)")
    g.add_argument("--ceiling-rescue", action=argparse.BooleanOptionalAction, default=None,
                   help="floorplane: move wall-floor boundary hidden by furniture out to the "
                        "wall the wall-ceiling boundary shows (default: on for model layouts)")
    g.add_argument("--ceiling-refine", action=argparse.BooleanOptionalAction, default=None,
                   help="floorplane with --ceiling-rescue: after the floor calibration, take "
                        "every wall the wall-ceiling boundary shows from it and calibrate again "
                        "(default: on for model layouts)")
    g.add_argument("--ceiling-depth-check", action=argparse.BooleanOptionalAction, default=None,
                   help="floorplane: floor/ceiling pairs whose wall foot the depth map shows "
                        "on furniture do not measure the ceiling height (reads --depth; "
                        "default: off)")
    g.add_argument("--floor-depth-sigma", type=float, default=None, metavar="METRES",
                   help="floorplane with --floor calibrate: each room's floor offset is also "
                        "measured from the depth of its photos' floor pixels (reads --depth), "
                        "trusted to this many metres against the calibration's own error; 0: "
                        "off (default: 0.02 with --depth oracle, the capture's depth files, "
                        "else 0.2 for model layouts and off for oracle layouts)")
    g.add_argument("--camera-margin", type=float, default=0.3, metavar="METRES",
                   help="floorplane: a wall with any of its room's own corner-photo cameras "
                        "outside it moves out to this many metres beyond them, with a "
                        "warning (a photo is taken from inside its room); 0: off "
                        "(default: 0.3)")
    g.add_argument("--notches", action=argparse.BooleanOptionalAction, default=None,
                   help="floorplane: a room whose photos show an inner wall and an empty "
                        "corner is L-shaped, its rectangle with that corner cut away "
                        "(default: on for oracle layouts, off for model layouts)")
    g.add_argument("--corner-notches", action=argparse.BooleanOptionalAction, default=True,
                   help="floorplane: where --notches cut nothing, a room whose corner photos "
                        "show two corners of one kind in staircase order (or one corner well "
                        "inside the room's side) is L-shaped (default: on)")
    g.add_argument("--layout-post", action=argparse.BooleanOptionalAction, default=True,
                   help="with --layout model: the template the boundary maps support and the "
                        "lines through the corner maps' peaks (LayoutPredictor's defaults); "
                        "--no-layout-post: the room-type head's template fitted to the "
                        "boundary maps alone (default: on)")
    g.add_argument("--upright", action=argparse.BooleanOptionalAction, default=True,
                   help="turn photos stored sideways or upside down upright by their poses' "
                        "gravity before anything looks at them (default: on)")
    g.add_argument("--max-photo-side", type=_photo_side, default=1024, metavar="PIXELS",
                   help="photos whose longer side is larger are planned downscaled to it "
                        "(a phone's 12 MP photos: 1024 x 768); dumped layout maps and door "
                        "boxes come back at the photos' size; 0: every photo at its own size "
                        "(default: 1024)")


# ----------------------------------------------------------------------------- outputs


def _cameras(result) -> list:
    from griha.geometry.camera import pixel_rays_world

    cams = []
    for f in result.inputs_frames:
        K = f.intrinsics.K
        d = pixel_rays_world(np.array([K[0, 2], K[1, 2]]), K, f.pose.q)
        h = np.array([d[0], -d[2]])
        n = np.linalg.norm(h)
        cams.append((np.array([f.pose.t[0], -f.pose.t[2]]), h / n if n > 0 else h, f.id,
                     f.kind))
    return cams


def door_errors(plan, ground_truth) -> list[dict[str, Any]]:
    """Per ground-truth door: the distance (metres) to its matching estimated door.

    Doors are matched one to one within each room, nearest pairs first (greedy); a
    ground-truth door left without a match is missing (errors None). ``error_m`` is measured in
    the room's own frame: the estimated room is first moved so that its centroid meets the true
    room's (pose drift displaces whole rooms, which the area and aspect metrics ignore too);
    ``error_abs_m`` is the distance in the capture's world frame.
    """
    est_rooms = {r.id: r for r in plan.rooms}
    gt_rooms = {r.id: r for r in ground_truth.rooms}
    out: list[dict[str, Any]] = [
        {"room": g.room, "center": [float(v) for v in g.center], "error_m": None,
         "error_abs_m": None}
        for g in ground_truth.doors
    ]
    for room in {g.room for g in ground_truth.doors}:
        gt_idx = [i for i, g in enumerate(ground_truth.doors) if g.room == room]
        est = [d.center for d in plan.doors if d.room == room]
        shift = np.zeros(2)
        if room in est_rooms and room in gt_rooms:
            shift = gt_rooms[room].polygon.mean(0) - est_rooms[room].polygon.mean(0)
        pairs = sorted(
            (float(np.linalg.norm(e + shift - ground_truth.doors[i].center)), i, j)
            for i in gt_idx for j, e in enumerate(est)
        )
        taken_gt, taken_est = set(), set()
        for dist, i, j in pairs:
            if i in taken_gt or j in taken_est:
                continue
            taken_gt.add(i)
            taken_est.add(j)
            out[i]["error_m"] = dist
            out[i]["error_abs_m"] = float(np.linalg.norm(est[j] - ground_truth.doors[i].center))
    return out


def build_report(result, capture, ground_truth=None) -> dict[str, Any]:
    """The ``report.json`` object of a :class:`griha.pipeline.PlanResult`."""
    from griha.metrics.plan import score_plan

    rep: dict[str, Any] = {
        "capture": str(capture.root),
        "method": result.method,
        "inputs": result.inputs.sources,
        "floor_y": result.floor_y,
        "floor_y_source": result.inputs.floor_y_source,
        "manhattan_deg": float(np.degrees(result.theta)),
        "options": dataclasses.asdict(result.options),  # resolved back-end options
        "rooms": [r.to_dict() for r in result.rooms],
        "doors": [{"room": d.room, "center": [float(v) for v in d.center], "width": d.width,
                   "frames": d.extra.get("frames", [])} for d in result.plan.doors],
        "warnings": result.warnings,
        "seconds": result.seconds,
        "ms_per_room": result.ms_per_room,
    }
    if result.sizes:  # photos planned downscaled (PlanOptions.max_photo_side)
        rep["planned_sizes"] = {fid: list(wh) for fid, wh in result.sizes.items()}
    if result.inputs.layout_support:  # how firmly the layout network placed each wall foot
        rep["layout_support"] = {fid: (float(v) if np.isfinite(v) else None)
                                 for fid, v in result.inputs.layout_support.items()}
    if ground_truth is not None:
        score = score_plan(result.plan, ground_truth)
        rep["score"] = score.to_dict()
        derr = door_errors(result.plan, ground_truth)
        rep["door_errors"] = derr
        found = [d["error_m"] for d in derr if d["error_m"] is not None]
        rep["door_mean_error_m"] = float(np.mean(found)) if found else None
    return rep


def _planned_size_note(rep: dict[str, Any]) -> str:
    sizes = rep.get("planned_sizes") or {}
    if not sizes:
        return ""
    shown = sorted({f"{w}x{h}" for w, h in sizes.values()})
    return (f"; {len(sizes)} photo(s) planned downscaled to {', '.join(shown)} px "
            f"(max_photo_side {rep['options'].get('max_photo_side')})")


def format_report(rep: dict[str, Any]) -> str:
    """Markdown per-room report (areas, sides, aspect ratios, photos, warnings, errors)."""
    lines = [f"# Plan of {rep['capture']}", "",
             f"method `{rep['method']}`, inputs {rep['inputs']}, floor_y "
             f"{rep['floor_y']:.3f} m ({rep['floor_y_source']}), Manhattan angle "
             f"{rep['manhattan_deg']:.2f} deg, {rep['ms_per_room']:.1f} ms per room"
             + _planned_size_note(rep), "",
             "| room | area m² | sides m | aspect | photos | area err % | aspect err % |",
             "| --- | ---: | --- | ---: | --- | ---: | ---: |"]
    scores = {r["id"]: r for r in rep.get("score", {}).get("rooms", [])}
    for r in rep["rooms"]:
        s = scores.get(r["id"])
        ae = f"{100 * s['area_error']:.2f}" if s else ""
        re_ = f"{100 * s['aspect_error']:.2f}" if s else ""
        if r["solved"]:
            sides = " ".join(f"{x:.2f}" for x in r["sides"])
            lines.append(f"| {r['id']} | {r['area']:.2f} | {sides} | {r['aspect']:.3f} | "
                         f"{', '.join(r['frames'])} | {ae} | {re_} |")
        else:
            lines.append(f"| {r['id']} | not solved | {r['error']} | | | {ae} | {re_} |")
    rescued = [r for r in rep["rooms"] if r.get("ceiling_height") is not None]
    if rescued:
        lines += ["", "Boundary points placed by the wall-ceiling boundary (where furniture "
                      "hides the wall's foot; after the floor calibration, with the ceiling "
                      "refinement, wherever the ceiling boundary is seen): " + ", ".join(
                          f"{r['id']} {100 * r['hidden_floor_share']:.0f} % of its points "
                          f"(ceiling {r['ceiling_height']:.2f} m above the floor)"
                          for r in rescued)]
    if "score" in rep:
        lines += ["", f"**area MAPE {rep['score']['area_mape']:.2f} %, aspect MAPE "
                      f"{rep['score']['aspect_mape']:.2f} %** (ground_truth.json)"]
        if rep.get("door_mean_error_m") is not None:
            lines.append(f"doors: mean centre error {100 * rep['door_mean_error_m']:.1f} cm over "
                         f"{sum(d['error_m'] is not None for d in rep['door_errors'])} of "
                         f"{len(rep['door_errors'])} ground-truth doors")
    lines += ["", f"{len(rep['doors'])} doors placed.", ""]
    if rep["warnings"]:
        lines += ["## Warnings", ""] + [f"- {w}" for w in rep["warnings"]] + [""]
    return "\n".join(lines)


def write_outputs(result, capture, out_dir: Path, *, dump: bool = False) -> dict[str, Any]:
    """Write every output of one capture into ``out_dir``; returns the report object."""
    from griha.io import PlanError, write_depth_png, write_layout_png, write_plan
    from griha.render import write_boundary_overlay, write_plan_dxf, write_plan_images

    out_dir.mkdir(parents=True, exist_ok=True)
    write_plan(result.plan, out_dir / "plan.json")
    gt = None
    if capture.ground_truth_path is not None:
        try:
            gt = capture.ground_truth
        except PlanError as exc:
            result.warnings.append(f"ground truth ignored: {exc}")
    result.inputs_frames = list(capture.frames)
    cams = _cameras(result)
    write_plan_images(result.plan, out_dir, cameras=cams, ground_truth=gt,
                      title=f"{capture.root.name} ({result.method})")
    write_plan_dxf(result.plan, out_dir / "plan.dxf")
    rep = build_report(result, capture, gt)
    (out_dir / "report.json").write_text(json.dumps(rep, indent=1, default=float) + "\n")
    (out_dir / "report.md").write_text(format_report(rep))
    if dump:
        import cv2

        from griha.geometry.upright import turn_box, turn_raster

        d = out_dir / "dump"
        back = {fid: -k % 4 for fid, k in result.turns.items()}  # to the photos as stored

        def upright_size(fid: str) -> tuple[int, int]:
            """The photo's size as stored, turned upright as it was planned."""
            K = capture.frame(fid).intrinsics
            return (K.height, K.width) if back.get(fid, 0) % 2 else (K.width, K.height)

        for fid, lab in result.inputs.layouts.items():
            if fid in result.sizes:  # layout maps have the photo's size (the contract)
                lab = cv2.resize(lab, upright_size(fid), interpolation=cv2.INTER_NEAREST)
            write_layout_png(d / "layout" / f"{fid}.png", turn_raster(lab, back.get(fid, 0)))
        for fid, dep in result.inputs.depths.items():  # any size of the photo's aspect ratio
            write_depth_png(d / "depth" / f"{fid}.png", turn_raster(dep, back.get(fid, 0)))
        doors = {}
        for fid, dets in result.inputs.doors.items():
            w, h = upright_size(fid)
            if fid in result.sizes:
                sx, sy = w / result.sizes[fid][0], h / result.sizes[fid][1]
                dets = [{**det, "box": [det["box"][0] * sx, det["box"][1] * sy,
                                        det["box"][2] * sx, det["box"][3] * sy]}
                        for det in dets]
            if back.get(fid):
                dets = [{**det, "box": list(turn_box(det["box"], w, h, back[fid]))}
                        for det in dets]
            doors[fid] = dets
        (d / "doors.json").parent.mkdir(parents=True, exist_ok=True)
        (d / "doors.json").write_text(json.dumps(doors, indent=1) + "\n")
        polys = {r.id: r.polygon for r in result.rooms}
        cam_by_id = {c[2]: c for c in cams}
        (d / "boundary").mkdir(parents=True, exist_ok=True)
        for fid, o in result.observations.items():
            poly = polys.get(o.frame.room)
            after = _regularised_points(o, poly)
            write_boundary_overlay(d / "boundary" / f"{fid}.png", o.points, after, poly,
                                   cam_by_id.get(fid), f"{fid} ({o.frame.room})")
    return rep


def _regularised_points(obs, polygon) -> np.ndarray:
    """A photo's boundary points after regularisation: projected onto its room's sides."""
    if polygon is None or len(obs.points) == 0:
        return np.zeros((0, 2))
    from shapely import line_interpolate_point, line_locate_point, points
    from shapely.geometry import LinearRing

    ring = LinearRing(polygon)
    pts = points(obs.points)
    proj = line_interpolate_point(ring, line_locate_point(ring, pts))
    return np.array([[p.x, p.y] for p in proj])


# ----------------------------------------------------------------------------- running


def _is_inside(path: Path, folder: Path) -> bool:
    try:
        path.resolve().relative_to(folder.resolve())
        return True
    except ValueError:
        return False


def _check_out_dir(out: Path, captures: list[Path], force: bool,
                   outs: list[Path] | None = None) -> str | None:
    for c in captures:
        for o in [out, *(outs or [])]:  # the folder given, and each capture's own in it
            if _is_inside(o, c):
                return (f"{o}: is inside the capture folder {c}; choose an output folder "
                        "elsewhere")
    if out.exists() and not out.is_dir():
        return f"{out}: exists and is not a folder"
    if out.is_dir() and any(out.iterdir()) and not force:
        return f"{out}: is not empty; use --force to write into it"
    return None


def _options(args: argparse.Namespace):
    from griha.pipeline import PlanOptions

    return PlanOptions(local=args.local, global_=args.global_, boundary=args.boundary,
                       shared_walls=args.shared_walls, floor=args.floor,
                       manhattan=args.manhattan, wall_support=args.wall_support,
                       wall_vote=args.wall_vote,
                       ceiling_rescue=args.ceiling_rescue, ceiling_refine=args.ceiling_refine,
                       ceiling_depth_check=args.ceiling_depth_check, upright=args.upright,
                       max_photo_side=args.max_photo_side or None,
                       notches=args.notches, notch_corners=args.corner_notches,
                       floor_depth_sigma=args.floor_depth_sigma,
                       camera_margin=args.camera_margin,
                       estimated_floor=args.unknown_floor,
                       **({} if args.layout_post else {"layout_type_fit": 0.0,
                                                       "layout_floor_anchor": 0.0,
                                                       "layout_ceiling_anchor": 0.0}))


def plan_one(capture_dir: Path, out_dir: Path, method: str, depth: str, layout: str,
             doors: str, options, dump: bool, weights: dict | None = None) -> tuple[int, str]:
    """Plan one capture into ``out_dir``: ``(exit code, printed text)`` (worker-safe)."""
    from griha.io import CaptureError, read_capture
    from griha.pipeline import PipelineError, make_plan

    try:
        capture = read_capture(capture_dir, check_ground_truth=False)  # only scores need it
        result = make_plan(capture, method=method, depth=depth, layout=layout, doors=doors,
                           options=options, weights=weights)
        rep = write_outputs(result, capture, out_dir, dump=dump)
    except (CaptureError, PipelineError) as exc:
        return 1, f"griha plan: {exc}"
    text = format_report(rep) + f"\noutputs in {out_dir}\n"
    solved = sum(r["solved"] for r in rep["rooms"])
    return (0 if solved else 1), text


def _plan_one_star(a):
    return plan_one(*a)


def run(args: argparse.Namespace) -> int:
    """Plan one capture or a folder of captures; exit 1 on any error."""
    src: Path = args.capture
    if (src / "capture.json").is_file() or src.suffix == ".json":
        captures = [src if src.is_dir() else src.parent]
        outs = [args.out]
    elif src.is_dir():
        captures = sorted(p.parent for p in src.glob("*/capture.json"))
        if not captures:
            print(f"griha plan: {src}: no capture.json in it or in its subfolders",
                  file=sys.stderr)
            return 1
        outs = [args.out / c.name for c in captures]
    else:
        print(f"griha plan: {src}: no such capture folder", file=sys.stderr)
        return 1
    problem = _check_out_dir(args.out, captures, args.force, outs)
    if problem:
        print(f"griha plan: {problem}", file=sys.stderr)
        return 1
    if args.workers < 1:
        print("griha plan: --workers must be at least 1", file=sys.stderr)
        return 1
    opts = _options(args)
    weights = {k: v for k, v in (("depth", args.depth_weights), ("layout", args.layout_weights),
                                 ("doors", args.door_weights)) if v is not None}
    jobs = [(c, o, args.method, args.depth, args.layout, args.doors, opts, args.dump, weights)
            for c, o in zip(captures, outs, strict=True)]
    if len(jobs) == 1 or args.workers == 1:
        results = [_plan_one_star(j) for j in jobs]
    else:
        from concurrent.futures import ProcessPoolExecutor

        with ProcessPoolExecutor(max_workers=args.workers) as pool:
            results = list(pool.map(_plan_one_star, jobs))
    code = 0
    for rc, text in results:
        print(text, file=sys.stderr if rc else sys.stdout)
        code = max(code, rc)
    return code
