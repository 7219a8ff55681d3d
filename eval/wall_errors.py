"""How far is each planned wall from the true one, once pose drift is taken out?

    python eval/wall_errors.py --bench data/generated/heldout30/320x240
        [--presets classrooms offices labs] [--limit 10] [--layout model] [--depth model]
        [--poses capture]
        [--stereo] [--options KEY=VALUE,...] [--out results/wall_errors]

Plans every synthetic capture of ``--bench`` (the depth network, no doors, default options;
``--layout oracle`` for the capture's layouts, ``--depth oracle`` for its depth files;
``--poses true`` for the true poses of ``synth.json`` instead of the written ARCore-like ones,
``true-rotations`` or ``true-centres`` for the written poses with only their rotations or
camera centres true)
and compares each side of every rectangular room with the true room carried into the frame
of the room's own photos (:mod:`griha.evaluation.walls`), so that the drift that moves a
whole room drops out and what is left is the wall's own error, outward positive. With
``--stereo`` each side is also placed by plane-sweep stereo over the room's photos
(:func:`griha.geometry.planesweep.wall_sweep`, 1 m either side of the planned wall, the
network's label maps as masks), with the same poses, and scored the same way.
``--options`` changes :class:`griha.pipeline.PlanOptions` fields (``eval/model_plans.py``'s
variant syntax without the name).

Writes ``<out>.csv`` (one row per side) and ``<out>.md`` (per preset: the widths' errors,
which do not depend on where a room stands, the rooms' area errors and the share of the
summed room error that rooms over 10 % carry, and how far the floor calibration raised the
rooms' floors (with the true poses any offset is an error: a raised floor shrinks a room);
the sides' outward errors, in which a room's position error left over counts too, and how
many are off by more than 15 cm inward and outward; with ``--stereo`` the sweep's errors on
the sides and widths it could score, against the plan's on the same ones).
"""

from __future__ import annotations

import argparse
import sys
import time
import warnings
from pathlib import Path

import numpy as np
from numpy.typing import NDArray

PRESETS = ["classrooms", "offices", "labs"]
#: ``--poses`` choice -> (true centres, true rotations)
POSES = {"capture": (False, False), "true": (True, True), "true-rotations": (False, True),
         "true-centres": (True, False)}


def mixed_poses(capture, true_capture, which: str):
    """``capture`` with the true camera centres and / or rotations of ``true_capture``."""
    from dataclasses import replace

    from griha.io.capture import Pose

    centres, rotations = POSES[which]
    if not (centres or rotations):
        return capture
    true = {f.id: f.pose for f in true_capture.frames}
    frames = [replace(f, pose=Pose(true[f.id].translation if centres else f.pose.translation,
                                   true[f.id].rotation if rotations else f.pose.rotation))
              for f in capture.frames]
    return replace(capture, frames=frames)


def stereo_sides(upright, result, room: str, polygon, floor_y, *, reach: float = 1.0,
                 step: float = 0.02) -> dict[tuple[int, int], tuple[float, float, int]]:
    """Plane-sweep offset, margin and scored pairs of each side of ``room``'s box."""
    from griha.geometry.manhattan import to_manhattan
    from griha.geometry.planesweep import sweep_offset, wall_sweep

    frames = [f for f in upright.frames_of(room) if f.id in result.inputs.layouts]
    if len(frames) < 2:
        return {}
    images = [upright.load_image(f) for f in frames]
    labels = [result.inputs.layouts[f.id] for f in frames]
    pm = to_manhattan(np.asarray(polygon), result.theta)
    lo, hi = pm.min(0), pm.max(0)
    out = {}
    for k in (0, 1):
        span = (lo[1 - k] - 0.2, hi[1 - k] + 0.2)
        for s, f0 in ((0, lo[k]), (1, hi[k])):
            offsets = f0 + np.arange(-reach, reach + 1e-9, step)
            scores, pairs = wall_sweep(
                images, labels, [f.intrinsics.K for f in frames], [f.pose.t for f in frames],
                [np.asarray(f.pose.rotation) for f in frames], theta=result.theta, axis=k,
                offsets=offsets, reference=f0, span=span, floor_y=floor_y)
            best, margin = sweep_offset(scores, offsets)
            out[(k, s)] = (best, margin, pairs)
    return out


def width_errors(rows: list[dict]) -> tuple[NDArray, NDArray]:
    """Per room and axis with both sides: the planned width's error and the sweep's (metres).

    A width is the sum of its two sides' outward errors, so it does not depend on where the
    room stands (drift the frame did not take out, or a move by the shared-wall step).
    """
    sides: dict[tuple, dict[int, dict]] = {}
    for r in rows:
        sides.setdefault((r["capture"], r["room"], r["axis"]), {})[r["side"]] = r
    plan, sweep = [], []
    for pair in sides.values():
        if 0 in pair and 1 in pair:
            plan.append(pair[0]["outward_error_m"] + pair[1]["outward_error_m"])
            sweep.append(pair[0]["stereo_error_m"] + pair[1]["stereo_error_m"])
    return np.array(plan), np.array(sweep)


def _tables(presets, rows, rooms, stereo: bool) -> list[str]:
    """The markdown tables of :func:`main`: widths and rooms, sides, the sweep."""
    out = ["Widths (translation-free) and rooms:", "",
           "| preset | rooms | widths | width error mean m | median abs m | rms m | % over 0.2 m "
           "| area error median / mean % | share of the room error in rooms over 10 % | floor "
           "raised by the calibration, mean / rms cm |",
           "| --- |" + " ---: |" * 9]
    side_t = ["", "Sides, in the frame of the room's photos (outward positive; a room's "
              "position error counts here):", "",
              "| preset | sides | mean m | median m | median abs m | 5th / 95th percentile m | "
              "% over 0.15 m inward / outward |", "| --- |" + " ---: |" * 6]
    sweep_t = ["", "Plane-sweep stereo, on the sides and widths it could score:", "",
               "| preset | sides swept | median abs error m, plan / sweep | % over 0.3 m, plan "
               "/ sweep | widths swept | width median abs error m, plan / sweep |",
               "| --- |" + " ---: |" * 5]
    for preset in presets:
        pr = [r for r in rows if r["preset"] == preset]
        rm = [r for r in rooms if r["preset"] == preset]
        if not (pr and rm):
            continue
        a = np.abs(np.array([r["area_error_pct"] for r in rm]))
        big = a[a > 10].sum() / a.sum() if a.sum() > 0 else 0.0
        w, ws = width_errors(pr)
        fl = 100 * np.array([r["floor_offset_m"] for r in rm], dtype=np.float64)
        fl = fl[np.isfinite(fl)]
        floor = f"{fl.mean():+.2f} / {np.sqrt(np.mean(fl ** 2)):.2f}" if len(fl) else ""
        out.append(f"| {preset} | {len(rm)} | {len(w)} | {w.mean():+.3f} | "
                   f"{np.median(np.abs(w)):.3f} | {np.sqrt(np.mean(w ** 2)):.3f} | "
                   f"{100 * np.mean(np.abs(w) > 0.2):.0f} | {np.median(a):.2f} / {a.mean():.2f} | "
                   f"{100 * big:.0f} % | {floor} |")
        e = np.array([r["outward_error_m"] for r in pr])
        side_t.append(f"| {preset} | {len(e)} | {e.mean():+.3f} | {np.median(e):+.3f} | "
                      f"{np.median(np.abs(e)):.3f} | {np.percentile(e, 5):+.3f} / "
                      f"{np.percentile(e, 95):+.3f} | {100 * np.mean(e < -0.15):.0f} / "
                      f"{100 * np.mean(e > 0.15):.0f} |")
        if stereo:
            st = np.array([r["stereo_error_m"] for r in pr])
            m, mw = np.isfinite(st), np.isfinite(ws)
            if m.any():
                sweep_t.append(
                    f"| {preset} | {m.sum()} | {np.median(np.abs(e[m])):.3f} / "
                    f"{np.median(np.abs(st[m])):.3f} | {100 * np.mean(np.abs(e[m]) > 0.3):.0f} / "
                    f"{100 * np.mean(np.abs(st[m]) > 0.3):.0f} | {mw.sum()} | "
                    + (f"{np.median(np.abs(w[mw])):.3f} / {np.median(np.abs(ws[mw])):.3f} |"
                       if mw.any() else " |"))
    return out + side_t + (sweep_t if stereo else [])


def main(argv: list[str] | None = None) -> int:
    from tqdm import tqdm

    from griha.evaluation.plans import parse_variant
    from griha.evaluation.walls import pose_frame_error, side_errors, truth_in_pose_frame
    from griha.io import read_capture
    from griha.metrics.plan import polygon_area
    from griha.pipeline import PlanOptions, make_plan, planning_view
    from griha.runrecord import git_commit, write_rows_csv
    from griha.synth.capture import with_true_poses
    from griha.synth.provenance import describe

    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--bench", type=Path, required=True,
                    help="a folder of synthetic captures (<preset>_<seed>_..., with synth.json)")
    ap.add_argument("--presets", nargs="+", default=PRESETS)
    ap.add_argument("--limit", type=int, default=10, help="captures per preset")
    ap.add_argument("--layout", choices=["model", "oracle"], default="model")
    ap.add_argument("--depth", choices=["model", "oracle"], default="model",
                    help="the depth network's maps or the capture's depth files")
    ap.add_argument("--poses", choices=list(POSES), default="capture",
                    help="plan with the written poses, the true ones of synth.json, or the "
                         "written ones with the true rotations (or true camera centres) only")
    ap.add_argument("--stereo", action="store_true",
                    help="also place each side by plane-sweep stereo over the room's photos")
    ap.add_argument("--options", default="",
                    help="PlanOptions fields to change, KEY=VALUE,... (default: none)")
    ap.add_argument("--out", type=Path, default=Path("results/wall_errors"))
    args = ap.parse_args(argv)
    t0 = time.time()
    try:
        changed = parse_variant(f"options:{args.options}")[1]
    except ValueError as exc:
        raise SystemExit(f"--options {exc}") from None
    options = PlanOptions(**changed)
    rows: list[dict] = []
    rooms: list[dict] = []
    folders: list[Path] = []
    for preset in args.presets:
        caps = sorted(c for c in args.bench.glob(f"{preset}_*")
                      if (c / "capture.json").is_file())[:args.limit]
        if not caps:
            print(f"eval/wall_errors.py: no {preset} captures in {args.bench}", file=sys.stderr)
            return 2
        folders += caps
        for cap_dir in tqdm(caps, desc=preset):
            capture = read_capture(cap_dir, check_files=False)
            if capture.ground_truth is None:
                raise SystemExit(f"{cap_dir}: no ground_truth.json to score walls against")
            true_cap = with_true_poses(capture)
            capture = mixed_poses(capture, true_cap, args.poses)
            truth = {r.id: np.asarray(r.polygon, dtype=np.float64)
                     for r in capture.ground_truth.rooms}
            with warnings.catch_warnings():
                warnings.simplefilter("ignore")
                result = make_plan(capture, layout=args.layout, depth=args.depth, doors="none",
                                   options=options)
            upright = planning_view(capture, options) if args.stereo else capture
            true_frames = {f.id: f for f in true_cap.frames}
            for room in result.rooms:
                if room.polygon is None or room.id not in truth:
                    continue
                est = np.asarray(room.polygon, dtype=np.float64)
                frames = capture.frames_of(room.id)
                yaw, shift = pose_frame_error(
                    [f.pose.t for f in frames], [f.pose.rotation for f in frames],
                    [true_frames[f.id].pose.t for f in frames],
                    [true_frames[f.id].pose.rotation for f in frames])
                gt = truth_in_pose_frame(truth[room.id], yaw, shift)
                area = 100.0 * (polygon_area(est) / polygon_area(truth[room.id]) - 1.0)
                floor = room.floor.offset if room.floor is not None else np.nan
                rooms.append({"preset": preset, "capture": str(cap_dir), "room": room.id,
                              "area_error_pct": area, "corners": len(est),
                              "floor_offset_m": floor})
                if len(est) != 4 or len(gt) != 4:
                    continue  # an L room's sides are not its box's
                sides = side_errors(est, gt, result.theta)
                sweep = (stereo_sides(upright, result, room.id, est, capture.floor_y)
                         if args.stereo else {})
                for (k, s), (err, _planned, true_off) in sides.items():
                    st = sweep.get((k, s), (np.nan, np.nan, 0))
                    sign = 1.0 if s == 1 else -1.0
                    rows.append({"preset": preset, "capture": str(cap_dir), "room": room.id,
                                 "axis": k, "side": s, "outward_error_m": err,
                                 "stereo_error_m": sign * (st[0] - true_off),
                                 "stereo_margin": st[1], "stereo_pairs": st[2]})
    args.out.parent.mkdir(parents=True, exist_ok=True)
    write_rows_csv(args.out.with_suffix(".csv"), rows)
    lines = [
        "# Each wall's error, pose drift taken out", "",
        f"Command: `python eval/wall_errors.py {' '.join(sys.argv[1:] if argv is None else argv)}`"
        "  ",
        f"Commit: `{git_commit()}`; {time.time() - t0:.0f} s. Layouts: {args.layout}; depth: "
        f"{args.depth}; poses: {args.poses}; no doors, options "
        f"{changed or 'default'}. Each rectangular room's sides against the true room carried "
        "into the frame of the room's own photos (their mean yaw and shift error) and turned "
        "onto the plan's Manhattan frame; a width is the sum of its two sides' outward errors. "
        + describe(folders), "",
        *_tables(args.presets, rows, rooms, args.stereo),
    ]
    args.out.with_suffix(".md").write_text("\n".join(lines) + "\n")
    print("\n".join(lines))
    return 0


if __name__ == "__main__":
    sys.exit(main())
