"""Plan error with the layout network on many synthetic captures, for back-end variants.

    python eval/model_plans.py [--roots data/generated/synth] [--splits test train]
        [--limit 8] [--bench data/generated/bench/320x240]
        [--variant default --variant "no-ceiling-rescue:ceiling_rescue=false"]
        [--poses capture] [--layout model] [--depth model] [--floor-y capture]
        [--out results/model_plans]

The benchmark's 5 floors per preset are few for comparing back-end choices with a learned
layout: a single room whose photos see almost no floor moves a preset's mean by several points.
This pools captures the layout network never saw in training (the synthetic world's test split,
its train split, which trains depth and doors but not layout, and optionally the benchmark
floors that ``eval/tables.py`` cached) and runs the pipeline in-process on each,
``layout="model"`` (``--layout oracle``: the capture's layout files) with the depth network's
depth where the back end reads depth (``ceiling_depth_check``; ``--depth oracle``: the
capture's depth files) and no doors (doors do
not move rooms), once per variant. A variant is ``NAME`` or ``NAME:KEY=VALUE,KEY=VALUE`` with
:class:`griha.pipeline.PlanOptions` fields (values parsed as Python literals, ``true`` /
``false`` / ``none`` accepted; ``ceiling_height=truth``: the mean true height of the
capture's rooms, from its ground truth). ``--poses true`` replaces every photo's pose by the
true pose that the capture's ``synth.json`` records: the error left is what the layout network
alone costs (with ``floor=capture`` nothing is calibrated), the difference to ``--poses
capture`` what the pose drift adds after the back end's corrections. ``--floor-y unknown``
plans each capture as if it had no ``floor_y`` (no ARCore floor plane: the floor comes from the
depth network, ``PlanOptions.estimated_floor``). Writes ``<out>.csv``
(one row per capture and variant) and ``<out>.md`` (mean, median and 90th percentile per
preset and variant).
"""

from __future__ import annotations

import argparse
import sys
import time
import warnings
from dataclasses import replace
from pathlib import Path

import numpy as np

PRESETS = ["classrooms", "offices", "labs"]


def parse_variant(text: str) -> tuple[str, dict]:
    """:func:`griha.evaluation.plans.parse_variant`; a bad one stops with its message."""
    from griha.evaluation.plans import parse_variant as parse

    try:
        return parse(text)
    except ValueError as exc:
        raise SystemExit(f"--variant {exc}") from None


def collect(roots: Path, splits: list[str], limit: int | None, bench: Path | None,
            preset: str) -> list[tuple[str, Path]]:
    """``(source, capture folder)`` pairs of one preset."""
    from griha.data.layout import find_captures

    caps = []
    for split in splits:
        found = find_captures([str(roots / preset)], split)
        caps += [(split, c) for c in (found[:limit] if limit else found)]
    if bench is not None:
        caps += [("bench", c) for c in sorted(bench.glob(f"{preset}_9*_seeded_noise_default"))
                 if (c / "capture.json").is_file()]
    return caps


def _height_drift(capture, truth) -> dict[str, float]:
    """Per room, the mean vertical drift (metres) of its photos' poses against ``truth``'s
    (the same capture with its true poses; None: no drift known)."""
    if truth is None:
        return {}
    true_y = {f.id: f.pose.t[1] for f in truth.frames}
    return {room: float(np.mean([f.pose.t[1] - true_y[f.id] for f in capture.frames_of(room)]))
            for room in capture.rooms}


def _true_ceiling(capture, cap_dir) -> float:
    """The mean true ceiling height (metres) of the capture's rooms, from its ground truth
    (the synthetic world writes each room's ``height``), for ``ceiling_height=truth``."""
    gt = capture.ground_truth
    heights = [r.extra.get("height") for r in gt.rooms] if gt is not None else []
    if not heights or any(not isinstance(h, (int, float)) for h in heights):
        raise SystemExit(f"{cap_dir}/ground_truth.json: ceiling_height=truth needs a numeric "
                         "'height' for every room")
    return float(np.mean(heights))


def main(argv: list[str] | None = None) -> int:
    from tqdm import tqdm

    from griha.io import read_capture
    from griha.metrics.plan import score_plan
    from griha.pipeline import PlanOptions, make_plan, stage1_key
    from griha.runrecord import git_commit, write_rows_csv
    from griha.synth.capture import with_true_poses
    from griha.synth.provenance import describe

    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--roots", type=Path, default=Path("data/generated/synth"))
    ap.add_argument("--splits", nargs="+", default=["test", "train"])
    ap.add_argument("--limit", type=int, default=8, help="captures per preset and split")
    ap.add_argument("--bench", type=Path, default=None,
                    help="also the benchmark floors cached by eval/tables.py (a folder)")
    ap.add_argument("--presets", nargs="+", default=PRESETS)
    ap.add_argument("--variant", action="append", default=None)
    ap.add_argument("--layout-weights", type=Path, default=None,
                    help="layout weights file (default: the bundled data/weights/layout.pt)")
    ap.add_argument("--layout", choices=["model", "oracle"], default="model",
                    help="the layout network's layouts, or the capture's layout files (the "
                         "geometry's own error on the same captures)")
    ap.add_argument("--depth", choices=["oracle", "model"], default="model",
                    help="depth where the back end reads it (ceiling_depth_check): the "
                         "bundled depth network or the capture's depth files")
    ap.add_argument("--poses", choices=["capture", "true"], default="capture",
                    help="the capture's (drifting) poses, or the true ones from synth.json")
    ap.add_argument("--floor-y", choices=["capture", "unknown"], default="capture",
                    help="the capture's floor_y, or none (as a capture without an ARCore "
                         "floor plane: the floor comes from the depth network)")
    ap.add_argument("--out", type=Path, default=Path("results/model_plans"))
    args = ap.parse_args(argv)
    variants = [parse_variant(v) for v in (args.variant or
                                           ["default", "no-ceiling-rescue:ceiling_rescue=false"])]
    t0 = time.time()
    weights = {"layout": args.layout_weights} if args.layout_weights else None
    rows = []
    folders: list[Path] = []
    for preset in args.presets:
        caps = collect(args.roots, args.splits, args.limit, args.bench, preset)
        if not caps:
            print(f"eval/model_plans.py: no captures for {preset} under {args.roots}",
                  file=sys.stderr)
            return 2
        folders += [c for _, c in caps]
        for source, cap_dir in tqdm(caps, desc=preset):
            capture = read_capture(cap_dir, check_files=False)
            truth = (with_true_poses(capture) if args.poses == "true"
                     or (Path(cap_dir) / "synth.json").is_file() else None)
            drift = _height_drift(capture, truth)
            if args.poses == "true":
                capture = truth
                drift = {room: 0.0 for room in drift}
            if args.floor_y == "unknown":  # offsets are then from an estimated floor
                capture, drift = replace(capture, floor_y=None), {}
            done: dict = {}  # stage 1's inputs (the network's layouts) by what it reads
            for name, opts in variants:
                if opts.get("ceiling_height") == "truth":
                    opts = {**opts, "ceiling_height": _true_ceiling(capture, cap_dir)}
                with warnings.catch_warnings():
                    warnings.simplefilter("ignore")
                    options = PlanOptions(**opts)
                    key = stage1_key("floorplane", args.depth, args.layout, "none", options,
                                     weights)
                    res = make_plan(capture, layout=args.layout, depth=args.depth, doors="none",
                                    options=options, weights=weights, inputs=done.get(key))
                    done[key] = res.inputs
                s = score_plan(res.plan, capture.ground_truth)
                # the floor calibration's height error per room: its offset minus the drift
                herr = [(r.floor.offset if r.floor else 0.0) - drift[r.id] for r in res.rooms
                        if r.id in drift]
                rows.append({"preset": preset, "variant": name, "source": source,
                             "poses": args.poses,
                             "capture": str(cap_dir), "area_mape": s.area_mape,
                             "aspect_mape": s.aspect_mape, "area_bias": s.area_bias,
                             "missing_rooms": len(s.missing),
                             "height_err_cm": 100 * float(np.mean(herr)) if herr else np.nan,
                             "height_abs_cm": 100 * float(np.mean(np.abs(herr)))
                             if herr else np.nan})
    args.out.parent.mkdir(parents=True, exist_ok=True)
    write_rows_csv(args.out.with_suffix(".csv"), rows)
    lines = [
        "# Plan error with the layout network, pooled synthetic captures",
        "",
        f"Command: `python eval/model_plans.py {' '.join(sys.argv[1:] if argv is None else argv)}`"
        "  ",
        f"Commit: `{git_commit()}`; {time.time() - t0:.0f} s. Per capture: `make_plan(layout="
        f"'{args.layout}', depth='{args.depth}', doors='none')` (layout weights "
        f"`{args.layout_weights or 'data/weights/layout.pt'}`), "
        + ("**true poses** (from `synth.json`), " if args.poses == "true" else "")
        + ("**without `floor_y`** (the floor from the depth network; no floor height "
           "errors), " if args.floor_y == "unknown" else "")
        + "area and aspect MAPE by the contract's metric (`griha score`). Captures: splits "
        f"{', '.join(args.splits)} (at most {args.limit} each)"
        + (" and the cached benchmark floors" if args.bench else "") + ". "
        + describe(folders),
        "",
        "Floor height error: per room, the floor calibration's offset minus the mean vertical "
        "drift of its photos' poses (from `synth.json`; positive: rooms shrunk), mean over "
        "rooms and captures (signed / absolute, cm).",
        "",
        "Area bias: the mean signed area error of the solved rooms (negative: too small), "
        "mean over captures.",
        "",
        "| preset | variant | options | captures | area MAPE % | median | 90th pct. "
        "| area bias % | aspect MAPE % | height error cm |",
        "| --- | --- | --- | ---: | ---: | ---: | ---: | ---: | ---: | ---: |",
    ]
    for preset in args.presets:
        for name, opts in variants:
            sel = [r for r in rows if r["preset"] == preset and r["variant"] == name]
            a = np.array([r["area_mape"] for r in sel])
            b = np.array([r["aspect_mape"] for r in sel])
            spec = ", ".join(f"{k}={v}" for k, v in opts.items()) or "defaults"
            he = [r["height_err_cm"] for r in sel if np.isfinite(r["height_err_cm"])]
            ha = [r["height_abs_cm"] for r in sel if np.isfinite(r["height_abs_cm"])]
            bias = np.nanmean([r["area_bias"] for r in sel])
            height = f"{np.mean(he):+.1f} / {np.mean(ha):.1f}" if he else "—"
            lines.append(f"| {preset} | {name} | {spec} | {len(sel)} | {a.mean():.2f} | "
                         f"{np.median(a):.2f} | {np.percentile(a, 90):.2f} | {bias:+.2f} | "
                         f"{b.mean():.2f} | {height} |")
    sources = sorted({r["source"] for r in rows})
    if len(sources) > 1:  # the same, per source (a split or the benchmark floors)
        lines += ["", "Per source:", "",
                  "| preset | source | variant | captures | area MAPE % | aspect MAPE % |",
                  "| --- | --- | --- | ---: | ---: | ---: |"]
        for preset in args.presets:
            for source in sources:
                for name, _ in variants:
                    sel = [r for r in rows if r["preset"] == preset and r["variant"] == name
                           and r["source"] == source]
                    if sel:
                        a = np.mean([r["area_mape"] for r in sel])
                        b = np.mean([r["aspect_mape"] for r in sel])
                        lines.append(f"| {preset} | {source} | {name} | {len(sel)} | {a:.2f} | "
                                     f"{b:.2f} |")
    args.out.with_suffix(".md").write_text("\n".join(lines) + "\n")
    print("\n".join(lines))
    return 0


if __name__ == "__main__":
    sys.exit(main())
