"""Evaluate layout weights on capture folders: LSUN pixel and corner error per preset.

    python eval/layout.py --weights rgb=data/weights/layout.pt \
        --roots data/generated/synth --presets classrooms labs offices --split test \
        --out results/layout_synth

For each weights file and preset, every frame with a ground-truth layout is predicted at the
photo's size and scored (griha.metrics.layout): LSUN pixel error, LSUN corner error, room-type
accuracy (frames whose true layout LSUN can express), and the boundary-map pixel error at
the network's input size. Writes ``<out>.csv`` (one row per frame), ``<out>.md`` (the table
per model and preset, the paper's Table 2 columns) and ``<out>.json`` (commit, arguments).
"""

from __future__ import annotations

import argparse
import csv
import json
import sys
import time
from pathlib import Path

import numpy as np


def _parse_weights(items: list[str]) -> list[tuple[str, Path | None]]:
    out = []
    for item in items:
        name, _, path = item.rpartition("=")
        out.append((name or Path(path).stem, Path(path) if path != "default" else None))
    return out


def _parse_post(text: str) -> tuple[str, dict[str, float]]:
    """``"NAME:KEY=VALUE,..."`` -> ``(NAME, {KEY: float})`` for LayoutPredictor's post-processing.

    >>> _parse_post("anchor:ceiling_anchor=0.5")
    ('anchor', {'ceiling_anchor': 0.5})
    """
    known = ("type_fit_weight", "floor_anchor", "ceiling_anchor", "floor_huber_low",
             "anchor_radius", "anchor_min", "edge_snap", "edge_snap_ceiling")
    name, _, spec = text.partition(":")
    out = {}
    for item in filter(None, spec.split(",")):
        key, eq, value = item.partition("=")
        try:
            if not eq or key.strip() not in known:
                raise ValueError
            out[key.strip()] = float(value)
        except ValueError:
            raise SystemExit(f"--post {text!r}: {item!r} is not KEY=NUMBER with KEY one of "
                             f"{', '.join(known)}") from None
    return name, out


def evaluate(predictor, captures, limit: int | None = None, depth: str = "model") -> list[dict]:
    """Per-frame scores of one predictor over capture folders.

    ``depth``: what a depth-input network is fed, ``"model"`` (the depth network's maps),
    ``"capture"`` (the frames' depth files; a frame without one is an error naming it) or
    ``"flat"`` (a constant map: its depth channel is all zeros, the ablation of what the
    network takes from depth).
    """
    from griha.data.layout_targets import (
        boundary_maps,
        layout_corners,
        resize_labels,
        room_type,
    )
    from griha.io import read_capture
    from griha.metrics.layout import (
        boundary_pixel_error,
        boundary_row_error,
        lsun_corner_error,
        lsun_pixel_error,
    )

    rows = []
    for cap_dir in captures:
        cap = read_capture(cap_dir, check_files=False)
        frames = [f for f in cap.frames if f.layout is not None]
        if limit is not None:
            frames = frames[: max(0, limit - len(rows))]
        if not frames:
            continue
        images = [cap.load_image(f) for f in frames]
        depths = None
        if depth == "flat":
            depths = [np.ones(im.shape[:2], np.float32) for im in images]
        elif depth == "capture" and getattr(predictor, "depth_input", False):
            missing = [f.id for f in frames if f.depth is None]
            if missing:
                raise SystemExit(f"{cap.root / 'capture.json'}: frames {missing} have no "
                                 "depth file (--depth capture)")
            depths = [cap.load_depth(f) for f in frames]
        preds = predictor.predict_full(images, depths)
        for frame, pred in zip(frames, preds, strict=True):
            true = cap.load_layout(frame)
            h, w = true.shape
            net_wh = pred.boundary.shape[:0:-1]
            true_small = resize_labels(true, net_wh[::-1])  # centre-aligned, as the photo
            t_type = room_type(true)
            floor = boundary_row_error(pred.labels, true, "floor")
            ceiling = boundary_row_error(pred.labels, true, "ceiling")
            rows.append({
                "capture": str(cap_dir), "frame": frame.id, "kind": frame.kind,
                "true_room_type": t_type, "pred_room_type": pred.layout.room_type,
                "pixel_error": lsun_pixel_error(pred.labels, true),
                "corner_error": lsun_corner_error(layout_corners(pred.labels).points,
                                                  layout_corners(true).points, (h, w)),
                "boundary_pixel_error": boundary_pixel_error(
                    pred.boundary, boundary_maps(true_small, sigma=1.0)),
                "floor_columns": floor["columns"], "floor_abs_px": floor["mean_abs_px"],
                "floor_median_px": floor["median_px"], "ceiling_median_px": ceiling["median_px"],
                "floor_below_share": floor["below_share"],
                "ceiling_columns": ceiling["columns"], "ceiling_abs_px": ceiling["mean_abs_px"],
            })  # fmt: skip
        if limit is not None and len(rows) >= limit:
            break
    return rows


def summarise(rows: list[dict]) -> dict[str, float]:
    """Mean errors (percent) and room-type accuracy (percent) of per-frame rows."""
    typed = [r for r in rows if r["true_room_type"] >= 0]
    mean = lambda key, rs=rows: 100 * float(np.mean([r[key] for r in rs]))  # noqa: E731
    return {
        "frames": len(rows),
        "pixel_error_pct": mean("pixel_error"),
        "corner_error_pct": mean("corner_error"),
        "room_type_acc_pct": (
            100 * float(np.mean([r["pred_room_type"] == r["true_room_type"] for r in typed]))
            if typed else float("nan")
        ),
        "boundary_pixel_error_pct": mean("boundary_pixel_error"),
        "typed_frames": len(typed),
        "typed_corner_error_pct": mean("corner_error", typed) if typed else float("nan"),
        "floor_abs_px": _column_mean(rows, "floor_abs_px", "floor_columns"),
        "floor_below_pct": 100 * _column_mean(rows, "floor_below_share", "floor_columns"),
        "ceiling_abs_px": _column_mean(rows, "ceiling_abs_px", "ceiling_columns"),
        "floor_shift_px": _column_mean(rows, "floor_median_px", "floor_columns"),
        "ceiling_shift_px": _column_mean(rows, "ceiling_median_px", "ceiling_columns"),
    }  # fmt: skip


def _column_mean(rows: list[dict], key: str, columns: str) -> float:
    """Mean of a per-photo boundary statistic, weighted by the photos' compared columns."""
    w = np.array([r[columns] for r in rows], dtype=float)
    v = np.array([r[key] for r in rows], dtype=float)
    ok = w > 0
    return float(np.average(v[ok], weights=w[ok])) if ok.any() else float("nan")


def main() -> int:
    from griha.data.layout import find_captures
    from griha.models.layout_infer import LayoutPredictor
    from griha.runrecord import git_commit
    from griha.synth.provenance import describe

    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--weights", nargs="+", default=["rgb=default"],
                        help="NAME=PATH of each model (PATH 'default': data/weights/layout.pt)")
    parser.add_argument("--roots", default="data/generated/synth")
    parser.add_argument("--presets", nargs="+", default=["classrooms", "labs", "offices"])
    parser.add_argument("--split", default="test")
    parser.add_argument("--limit", type=int, default=None, help="frames per preset at most")
    parser.add_argument("--out", type=Path, default=Path("results/layout_synth"))
    parser.add_argument("--input-size", type=int, nargs=2, default=None, metavar=("H", "W"),
                        help="run the networks at this input size instead of their own")
    parser.add_argument("--type-source", nargs="+", default=["head"], choices=["head", "maps"],
                        help="LSUN template from the room-type head, or judged from the maps")
    parser.add_argument("--post", action="append", default=None, metavar="NAME:KEY=VALUE,...",
                        help="post-processing variant: LayoutPredictor's type_fit_weight, "
                             "floor_anchor, ceiling_anchor, floor_huber_low, anchor_radius, "
                             "anchor_min, edge_snap, edge_snap_ceiling (repeat for several; "
                             "default: the predictor's own)")
    parser.add_argument("--depth", choices=["model", "capture", "flat"], default="model",
                        help="what a depth-input network is fed: the depth network's maps, "
                             "the frames' depth files, or a constant map (its depth channel "
                             "all zeros)")
    args = parser.parse_args()
    posts = [_parse_post(text) for text in (args.post or [""])]

    all_rows, table = [], []
    runs = []
    for name, path in _parse_weights(args.weights):
        for src in args.type_source:
            label = name if src == "head" else f"{name} (type from maps)"
            for post, kw in posts:
                runs.append((f"{label}, {post}" if post else label, path, src, kw))
    folders: set[str] = set()
    for name, path, src, kw in runs:
        predictor = LayoutPredictor.from_weights(path, use_room_type_head=src == "head", **kw)
        if args.input_size:
            predictor.input_size = (args.input_size[0], args.input_size[1])
        for preset in args.presets:
            caps = find_captures([str(Path(args.roots) / preset)], args.split)
            if not caps:
                print(f"eval/layout.py: no captures under {args.roots}/{preset}/{args.split}",
                      file=sys.stderr)
                return 2
            t0 = time.time()
            rows = evaluate(predictor, caps, args.limit, args.depth)
            folders.update(str(c) for c in caps)
            for r in rows:
                r.update(model=name, preset=preset)
            all_rows += rows
            s = summarise(rows)
            table.append({"model": name, "preset": preset, **s})
            print(name, preset, {k: round(v, 3) for k, v in s.items()},
                  f"{time.time() - t0:.0f}s", flush=True)
    args.out.parent.mkdir(parents=True, exist_ok=True)
    with open(args.out.with_suffix(".csv"), "w", newline="") as fh:
        writer = csv.DictWriter(fh, fieldnames=list(all_rows[0]))
        writer.writeheader()
        writer.writerows(all_rows)
    commit = git_commit()
    lines = [
        f"# Layout network on `{args.roots}/<preset>/{args.split}`",
        "",
        f"Command: `python eval/layout.py {' '.join(sys.argv[1:])}`  ",
        f"Commit: `{commit}`. {describe(sorted(folders))}",
        "",
        "Errors in percent (LSUN toolkit definitions, `griha.metrics.layout`); room-type "
        "accuracy, and the corner error once more, over the frames whose true layout LSUN "
        "can express (the toolkit charges a frame showing four walls a third of the "
        "diagonal per keypoint that no template places).",
        "",
        "| model | preset | frames | corner error % | pixel error % | room-type acc. % "
        "| boundary pixel error % | LSUN-type frames | their corner error % |",
        "| --- | --- | ---: | ---: | ---: | ---: | ---: | ---: | ---: |",
    ]
    for r in table:
        lines.append(f"| {r['model']} | {r['preset']} | {r['frames']} "
                     f"| {r['corner_error_pct']:.2f} | {r['pixel_error_pct']:.2f} "
                     f"| {r['room_type_acc_pct']:.1f} "
                     f"| {r['boundary_pixel_error_pct']:.2f} | {r['typed_frames']} "
                     f"| {r['typed_corner_error_pct']:.2f} |")  # fmt: skip
    lines += [
        "",
        "Wall-floor and wall-ceiling boundaries per image column at the photo's size "
        "(`griha.metrics.layout.boundary_row_error`), over all columns where both the "
        "predicted and the true layout have one: mean absolute error in pixels, and the share "
        "of columns whose predicted floor boundary is more than 2 px below the true one "
        "(the wall put too close, as where furniture hides its foot); and the shift, each "
        "photo's signed median of predicted minus true row averaged over the photos by their "
        "columns (positive: the predicted boundary lower in the image; a network's systematic "
        "offset, which a few columns bent by furniture do not move).",
        "",
        "| model | preset | floor boundary px | floor > 2 px low % | floor shift px "
        "| ceiling boundary px | ceiling shift px |",
        "| --- | --- | ---: | ---: | ---: | ---: | ---: |",
    ] + [f"| {r['model']} | {r['preset']} | {r['floor_abs_px']:.2f} | "
         f"{r['floor_below_pct']:.1f} | {r['floor_shift_px']:+.2f} | {r['ceiling_abs_px']:.2f} "
         f"| {r['ceiling_shift_px']:+.2f} |" for r in table]
    args.out.with_suffix(".md").write_text("\n".join(lines) + "\n")
    args.out.with_suffix(".json").write_text(json.dumps(
        {"commit": commit, "argv": sys.argv, "weights": args.weights, "table": table},
        indent=1) + "\n")  # fmt: skip
    print(f"wrote {args.out}.csv/.md/.json")
    return 0


if __name__ == "__main__":
    sys.exit(main())
