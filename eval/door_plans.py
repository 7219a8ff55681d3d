"""Door recall and precision with the door detector on synthetic captures, for door options.

    python eval/door_plans.py --bench data/generated/select20/320x240
        [--presets classrooms offices labs] [--limit N]
        [--variant default --variant "s0.6:door_score=0.6" --variant "doorphotos:door_frames=door"]
        [--classify default] [--check 1] [--layout oracle] [--door-weights W]
        [--out results/door_precision_select20]

Each capture is planned once the way the benchmark plans it with the networks
(``make_plan(layout="model", depth="model", doors="model")``), keeping every box the detector
reports down to a score of 0.05 (a variant's thresholds may not be lower); each variant then
only redoes what doors read: the boxes kept (:func:`griha.pipeline.select_door_boxes`) and stage 4
(:func:`griha.pipeline.place_doors`), on the same rooms (doors are placed after the rooms, so
area and aspect are the same in every variant). A variant is ``NAME`` or
``NAME:KEY=VALUE,...`` with door fields of :class:`griha.pipeline.PlanOptions`
(``door_score``, ``door_photo_score``, ``door_corner_score``, ``door_corner_cut``,
``door_cut_margin``, ``door_frames``, ``door_merge_radius``, ``register_doors``).
``--check N`` plans the first N captures per preset again in full with each variant's options
and stops if their doors or area differ from the shortcut's.

Scores (:func:`griha.evaluation.plans.door_placement_errors`): per true door the distance to
the nearest placed door of its room, per placed door the distance to the nearest true door of
its room, both in the room's frame; recall@30cm and precision@30cm pooled over a preset's
doors. ``--classify VARIANT`` lists that variant's false doors (placed doors with no true door
of their room within 0.30 m) with the boxes that made them: each box is placed alone and the
one that lands nearest to the false door is blamed; its IoU with the capture's true door boxes
of that photo says whether the detector saw a real door. Writes ``<out>.csv`` (one row per
capture and variant), ``<out>_false.csv`` (the false doors) and ``<out>.md``.
"""

from __future__ import annotations

import argparse
import sys
import time
import warnings
from dataclasses import fields, replace
from pathlib import Path

import numpy as np

PRESETS = ["classrooms", "offices", "labs"]
#: PlanOptions fields a variant may set: those read by door box selection and stage 4 only.
DOOR_FIELDS = ("door_score", "door_photo_score", "door_corner_score", "door_corner_cut",
               "door_cut_margin", "door_frames", "door_merge_radius", "register_doors",
               "door_foot_in", "door_foot_out", "door_foot_frames")
#: Stage 1 of the one plan per capture keeps every box down to 0.05 (the detector runs at the
#: lowest of these, see ``griha.pipeline.load_inputs``); a variant's thresholds must not be
#: lower.
ALL_BOXES = {"door_score": 0.05, "door_photo_score": 0.05, "door_corner_score": None}


def parse_variant(text: str) -> tuple[str, dict]:
    """``NAME:KEY=VALUE,...`` with door fields of PlanOptions; a bad one stops with a message."""
    from griha.evaluation.plans import parse_variant as parse

    try:
        name, opts = parse(text)
    except ValueError as exc:
        raise SystemExit(f"--variant {exc}") from None
    other = sorted(set(opts) - set(DOOR_FIELDS))
    if other:
        raise SystemExit(f"--variant {text!r}: {', '.join(other)} move rooms or stage 1's "
                         f"layouts; only door fields are reusable here ({', '.join(DOOR_FIELDS)})")
    low = [k for k in ("door_score", "door_photo_score", "door_corner_score")
           if opts.get(k) is not None and opts[k] < ALL_BOXES["door_score"]]
    if low:
        raise SystemExit(f"--variant {text!r}: {', '.join(low)} under "
                         f"{ALL_BOXES['door_score']}, the floor stage 1 keeps boxes down to")
    return name, opts


def box_iou(a, b) -> float:
    """IoU of two ``[u0, v0, u1, v1]`` boxes.

    >>> box_iou([0, 0, 2, 2], [1, 0, 3, 2])
    0.3333333333333333
    """
    w = max(0.0, min(a[2], b[2]) - max(a[0], b[0]))
    h = max(0.0, min(a[3], b[3]) - max(a[1], b[1]))
    inter = w * h
    union = (a[2] - a[0]) * (a[3] - a[1]) + (b[2] - b[0]) * (b[3] - b[1]) - inter
    return float(inter / union) if union > 0 else 0.0


def door_plan(capture, base, raw_boxes: dict, options):
    """The plan of ``base`` (a :class:`griha.pipeline.PlanResult` whose stage 1 kept every
    detector box, ``raw_boxes``) with its doors placed again under ``options``.

    Returns:
        ``(plan, door estimates, inputs)``: rooms as ``base``'s, doors as :func:`make_plan`
        would place them with ``options``.
    """
    from griha.io.plan import Door, Plan
    from griha.pipeline import place_doors, select_door_boxes

    kinds = {f.id: f.kind for f in capture.frames}
    inputs = replace(base.inputs, doors={
        fid: select_door_boxes(boxes, kinds.get(fid) == "door", options)
        for fid, boxes in raw_boxes.items()})
    ests = place_doors(capture, inputs, base.rooms, base.method, base.observations, base.theta,
                       options)
    doors = [Door(room=e.room, center=e.center, width=e.width,  # type: ignore[attr-defined]
                  extra={"frames": e.frame.split(",")}) for e in ests]
    return Plan(rooms=base.plan.rooms, doors=doors, extra=dict(base.plan.extra)), ests, inputs


def blame_boxes(capture, base, inputs, door, options) -> list[dict]:
    """The boxes behind one placed door: per contributing frame, the box that placed alone
    lands nearest to ``door`` (with its score and IoU with that photo's true door boxes)."""
    from griha.pipeline import place_doors

    frames = {f.id: f for f in capture.frames}
    every_box = replace(options, door_frames="all", door_corner_cut=True)  # each box on its own
    out = []
    for fid in door.extra["frames"]:
        best = None
        for box in inputs.doors.get(fid, []):
            alone = replace(inputs, doors={fid: [box]})
            ests = place_doors(capture, alone, [r for r in base.rooms if r.id == door.room],
                               base.method, base.observations, base.theta, every_box)
            if not ests:
                continue
            d = min(float(np.linalg.norm(e.center - door.center)) for e in ests)
            if best is None or d < best[0]:
                best = (d, box)
        f = frames[fid]
        truth_boxes = list(f.doors or [])
        if best is None:
            out.append({"frame": fid, "kind": f.kind, "score": None, "iou": None, "box": None})
            continue
        box = best[1]
        iou = max((box_iou(box["box"], t) for t in truth_boxes), default=0.0)
        out.append({"frame": fid, "kind": f.kind, "score": box["score"], "iou": iou,
                    "box": [round(x) for x in box["box"]]})
    return out


def false_door_kind(door_error: float | None, index: int, truth_doors: list, shift,
                    placed_centers: list) -> str:
    """What a false door (placed, no true door of its room within 0.30 m) is near.

    Args:
        door_error: its distance to the nearest true door of its room (None: none).
        index: its index in ``placed_centers``.
        truth_doors: (2,) centres of its room's true doors.
        shift: (2,) the room-frame shift of its room (added to placed centres).
        placed_centers: (2,) centres of all placed doors of its room.


    ``no door in room``: its room has no true door (or is not in the truth);
    ``duplicate``: the true door nearest to it is within 1 m and another placed door of the
    room is within 0.30 m of that true door; ``misplaced``: a true door within 1 m that no
    placed door found; ``no door within 1 m`` otherwise.
    """
    if door_error is None:
        return "no door in room"
    if door_error > 1.0:
        return "no door within 1 m"
    nearest = min(truth_doors, key=lambda t: np.linalg.norm(placed_centers[index] + shift - t))
    for j, c in enumerate(placed_centers):
        if j != index and np.linalg.norm(c + shift - nearest) <= 0.30:
            return "duplicate"
    return "misplaced"


def main(argv: list[str] | None = None) -> int:
    from tqdm import tqdm

    from griha.evaluation.plans import _room_shifts, door_placement_errors
    from griha.io import read_capture
    from griha.metrics.plan import score_plan
    from griha.pipeline import PlanOptions, make_plan
    from griha.runrecord import git_commit, write_rows_csv
    from griha.synth.provenance import describe

    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--bench", type=Path, default=Path("data/generated/select20/320x240"),
                    help="folder of captures named <preset>_<seed>_seeded_noise_default")
    ap.add_argument("--presets", nargs="+", default=PRESETS)
    ap.add_argument("--limit", type=int, default=None, help="captures per preset")
    ap.add_argument("--variant", action="append", default=None)
    ap.add_argument("--classify", default=None,
                    help="the variant whose false doors are listed (default: the first)")
    ap.add_argument("--check", type=int, default=0,
                    help="captures per preset also planned in full per variant, to compare")
    ap.add_argument("--layout", choices=["model", "oracle"], default="model",
                    help="the rooms' layouts: the network's (as the benchmark) or the capture's "
                         "true ones (separates the layout's share of misplaced doors)")
    ap.add_argument("--door-weights", type=Path, default=None,
                    help="door detector weights (default: the bundled data/weights/door.pt)")
    ap.add_argument("--out", type=Path, default=Path("results/door_plans"))
    args = ap.parse_args(argv)
    weights = {"doors": str(args.door_weights)} if args.door_weights else None
    if args.door_weights and not args.door_weights.is_file():
        raise SystemExit(f"--door-weights {args.door_weights}: not a file")
    variants = [parse_variant(v) for v in (args.variant or ["default"])]
    classify = args.classify or variants[0][0]
    if classify not in [n for n, _ in variants]:
        raise SystemExit(f"--classify {classify!r}: not one of the variants")
    known = {f.name for f in fields(PlanOptions)}
    assert set(DOOR_FIELDS) <= known
    t0 = time.time()
    rows, false_rows, folders, checked = [], [], [], 0
    for preset in args.presets:
        caps = sorted(c for c in args.bench.glob(f"{preset}_*_seeded_noise_default")
                      if (c / "capture.json").is_file())[:args.limit]
        if not caps:
            print(f"eval/door_plans.py: no {preset} captures under {args.bench}", file=sys.stderr)
            return 2
        folders += caps
        for n_cap, cap_dir in enumerate(tqdm(caps, desc=preset)):
            capture = read_capture(cap_dir, check_files=False)
            truth = capture.ground_truth
            with warnings.catch_warnings():
                warnings.simplefilter("ignore")
                base = make_plan(capture, layout=args.layout, depth="model", doors="model",
                                 options=PlanOptions(**ALL_BOXES), weights=weights)
            if base.turns:
                raise SystemExit(f"{cap_dir}: photos turned upright; not handled here")
            raw = {fid: list(b) for fid, b in base.inputs.doors.items()}
            score = score_plan(base.plan, truth)
            for name, opts in variants:
                options = PlanOptions(**opts)
                plan, _, inputs = door_plan(capture, base, raw, options)
                if n_cap < args.check:
                    with warnings.catch_warnings():
                        warnings.simplefilter("ignore")
                        full = make_plan(capture, layout=args.layout, depth="model",
                                         doors="model", options=options, weights=weights)
                    same = (len(full.plan.doors) == len(plan.doors) and all(
                        a.room == b.room and np.allclose(a.center, b.center, atol=1e-9)
                        for a, b in zip(full.plan.doors, plan.doors, strict=True)))
                    s_full = score_plan(full.plan, truth)
                    if not same or abs(s_full.area_mape - score.area_mape) > 1e-9 or abs(
                            s_full.aspect_mape - score.aspect_mape) > 1e-9:
                        raise SystemExit(f"{cap_dir} {name}: the full plan differs "
                                         f"(area {s_full.area_mape} vs {score.area_mape})")
                    checked += 1
                recall, placed = door_placement_errors(plan, truth)
                rows.append({
                    "preset": preset, "variant": name, "capture": str(cap_dir),
                    "doors_true": len(recall), "doors_placed": len(placed),
                    "found_15cm": sum(e is not None and e <= 0.15 for e in recall),
                    "found_30cm": sum(e is not None and e <= 0.30 for e in recall),
                    "placed_right_30cm": sum(e is not None and e <= 0.30 for e in placed),
                    "area_mape": score.area_mape, "aspect_mape": score.aspect_mape,
                })  # fmt: skip
                if name != classify:
                    continue
                shifts = _room_shifts(plan, truth)
                for door, err in zip(plan.doors, placed, strict=True):
                    if err is not None and err <= 0.30:
                        continue
                    same_room = [d for d in plan.doors if d.room == door.room]
                    kind = false_door_kind(
                        err, next(j for j, d in enumerate(same_room) if d is door),
                        [np.asarray(t.center) for t in truth.doors if t.room == door.room],
                        shifts.get(door.room, np.zeros(2)),
                        [np.asarray(d.center) for d in same_room])
                    boxes = blame_boxes(capture, base, inputs, door, options)
                    false_rows.append({
                        "preset": preset, "capture": cap_dir.name, "room": door.room,
                        "error_m": None if err is None else round(err, 3), "kind": kind,
                        "frames": " ".join(b["frame"] for b in boxes),
                        "frame_kinds": " ".join(b["kind"] for b in boxes),
                        "scores": " ".join("-" if b["score"] is None else f"{b['score']:.2f}"
                                           for b in boxes),
                        "iou_true_box": " ".join("-" if b["iou"] is None else f"{b['iou']:.2f}"
                                                 for b in boxes),
                        "boxes": " ".join(str(b["box"]).replace(" ", "") for b in boxes),
                    })  # fmt: skip
    args.out.parent.mkdir(parents=True, exist_ok=True)
    write_rows_csv(args.out.with_suffix(".csv"), rows)
    if false_rows:
        write_rows_csv(args.out.with_name(args.out.name + "_false.csv"), false_rows)
    cmd = " ".join(sys.argv[1:] if argv is None else argv)
    lines = [
        "# Door recall and precision with the door detector",
        "",
        f"Command: `python eval/door_plans.py {cmd}`  ",
        f"Commit: `{git_commit()}`; {time.time() - t0:.0f} s. Per capture: `make_plan(layout="
        f"'{args.layout}', depth='model', doors='model')` with the bundled networks"
        + (f" (door weights `{args.door_weights}`)" if args.door_weights else "")
        + ", once; each variant "
        "re-selects the detector's boxes and re-places the doors on the same rooms"
        + (f" (checked against full plans on {checked} capture-variants)" if checked else "")
        + ". " + describe(folders),
        "",
        "Recall@d: share of true doors with a placed door of their room within d (room frame); "
        "precision@30cm: share of placed doors with a true door of their room within 0.30 m.",
        "",
        "| preset | variant | options | captures | doors true | placed | recall@15cm | "
        "recall@30cm | precision@30cm | area MAPE % |",
        "| --- | --- | --- | ---: | ---: | ---: | ---: | ---: | ---: | ---: |",
    ]
    for preset in args.presets:
        for name, opts in variants:
            sel = [r for r in rows if r["preset"] == preset and r["variant"] == name]
            true_n = sum(r["doors_true"] for r in sel)
            placed_n = sum(r["doors_placed"] for r in sel)
            spec = ", ".join(f"{k}={v}" for k, v in opts.items()) or "defaults"
            rec15 = sum(r["found_15cm"] for r in sel) / max(true_n, 1)
            rec30 = sum(r["found_30cm"] for r in sel) / max(true_n, 1)
            prec = sum(r["placed_right_30cm"] for r in sel) / placed_n if placed_n else np.nan
            area = np.mean([r["area_mape"] for r in sel])
            lines.append(f"| {preset} | {name} | {spec} | {len(sel)} | {true_n} | {placed_n} | "
                         f"{100 * rec15:.1f} | {100 * rec30:.1f} | {100 * prec:.1f} | "
                         f"{area:.2f} |")
    if false_rows:
        lines += ["", f"False doors of `{classify}` ({len(false_rows)}), by what they are near "
                  "and whether the blamed boxes lie on a true door box (IoU >= 0.3 with one "
                  "of the photo's true boxes; corner / door photo):", "",
                  "| preset | kind | false doors | all boxes on true doors | "
                  "from a door photo |", "| --- | --- | ---: | ---: | ---: |"]
        for preset in args.presets:
            sel = [r for r in false_rows if r["preset"] == preset]
            for kind in sorted({r["kind"] for r in sel}):
                k = [r for r in sel if r["kind"] == kind]
                on_true = sum(all(x != "-" and float(x) >= 0.3
                                  for x in r["iou_true_box"].split()) for r in k)
                door_photo = sum("door" in r["frame_kinds"].split() for r in k)
                lines.append(f"| {preset} | {kind} | {len(k)} | {on_true} | {door_photo} |")
    args.out.with_suffix(".md").write_text("\n".join(lines) + "\n")
    print("\n".join(lines))
    return 0


if __name__ == "__main__":
    sys.exit(main())
