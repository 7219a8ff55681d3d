"""Speed benchmark of the whole pipeline: per-stage ms per photo, whole-floor seconds, memory.

    python eval/bench.py                      # CPU, a 5-room office floor (25 photos)
    python eval/bench.py --device cuda        # the same on a GPU when one is lent
    python eval/bench.py --variant phone --out results/bench_phone   # 12 MP photos
    python eval/bench.py --variant phone --max-photo-side 0 --out results/bench_phone_full

Writes ``results/bench.csv`` and ``results/bench.md`` (with commit and settings). Peak memory
is the process's maximum resident set size (``ru_maxrss``), so it covers everything loaded.
"""

from __future__ import annotations

import argparse
import csv
import json
import resource
import sys
import time
from pathlib import Path

import numpy as np

REPO = Path(__file__).resolve().parents[1]


def five_room_seed(preset: str, start: int, rooms: int) -> int:
    """The first benchmark seed >= ``start`` whose floor has ``rooms`` rooms."""
    from griha.synth.capture import _rng
    from griha.synth.floorplan import generate_floor
    from griha.synth.presets import get_preset

    for seed in range(start, start + 500):
        if len(generate_floor(get_preset(preset), _rng(seed, "floor")).rooms) == rooms:
            return seed
    raise RuntimeError(f"no {preset} floor with {rooms} rooms among seeds {start}..{start + 499}")


def _time_predictor(name: str, images: list[np.ndarray], device: str, batch: int):
    import importlib

    from griha.models import ModelUnavailableError

    module = {"depth": "griha.models.depth_infer", "layout": "griha.models.layout_infer",
              "doors": "griha.models.door_infer"}[name]
    cls = {"depth": "DepthPredictor", "layout": "LayoutPredictor", "doors": "DoorPredictor"}[name]
    try:
        predictor = getattr(importlib.import_module(module), cls).from_weights(device=device)
    except (ImportError, ModelUnavailableError, AttributeError) as exc:
        return None, f"unavailable: {exc}"
    predictor.predict(images[:1])  # warm-up (lazy init, allocator)
    t0 = time.perf_counter()
    for i in range(0, len(images), batch):
        predictor.predict(images[i:i + batch])
    return 1000.0 * (time.perf_counter() - t0) / len(images), ""


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--preset", default="offices")
    ap.add_argument("--rooms", type=int, default=5)
    ap.add_argument("--seed", type=int, default=900_000)
    ap.add_argument("--device", default="cpu", help="cpu or cuda")
    ap.add_argument("--batch", type=int, default=8)
    ap.add_argument("--threads", type=int, default=0, help="torch threads (0: torch default)")
    ap.add_argument("--cache-dir", type=Path, default=REPO / "data" / "generated" / "bench")
    ap.add_argument("--variant", default=None,
                    help="benchmark a contract-format variant of the floor instead "
                         "(griha.io.variants, e.g. phone: 12 MP photos)")
    ap.add_argument("--max-photo-side", type=int, default=None, metavar="PIXELS",
                    help="PlanOptions.max_photo_side for the floor runs (default: the "
                         "pipeline's; 0: every photo at its own size)")
    ap.add_argument("--out", type=Path, default=REPO / "results")
    args = ap.parse_args(argv)

    import torch

    if args.threads:
        torch.set_num_threads(args.threads)
    from griha.evaluation.plans import bench_capture
    from griha.io import read_capture
    from griha.metrics.plan import score_plan
    from griha.pipeline import PlanOptions, make_plan
    from griha.runrecord import git_commit

    options = (PlanOptions() if args.max_photo_side is None
               else PlanOptions(max_photo_side=args.max_photo_side or None))

    seed = five_room_seed(args.preset, args.seed, args.rooms)
    root = bench_capture(args.cache_dir, args.preset, seed, device=None, pose_noise=True,
                         clutter=None, width=640, height=480)
    if args.variant:
        from griha.io.variants import write_variant

        var_root = root.parent / f"{root.name}_{args.variant}"
        if not (var_root / "capture.json").is_file():
            write_variant(root, var_root, args.variant)
        root = var_root
    capture = read_capture(root)
    images = [capture.load_image(f) for f in capture.frames]
    rows = []
    for stage in ("depth", "layout", "doors"):
        ms, note = _time_predictor(stage, images, args.device, args.batch)
        rows.append({"stage": stage, "ms_per_photo": ms, "seconds_floor": None, "note": note})

    floor_runs = {}
    for method, inputs in (("floorplane", "model"), ("paper", "model"), ("floorplane", "oracle")):
        t0 = time.perf_counter()
        try:
            result = make_plan(capture, method=method, depth=inputs, layout=inputs, doors=inputs,
                               options=options)
        except Exception as exc:  # noqa: BLE001 - a missing model is reported, not fatal
            rows.append({"stage": f"floor {method}/{inputs}", "ms_per_photo": None,
                         "seconds_floor": None, "note": f"failed: {exc}"})
            continue
        seconds = time.perf_counter() - t0
        score = score_plan(result.plan, capture.ground_truth)
        floor_runs[f"{method}/{inputs}"] = result
        rows.append({
            "stage": f"floor {method}/{inputs}",
            "ms_per_photo": 1000.0 * seconds / len(capture.frames),
            "seconds_floor": seconds,
            "note": f"area MAPE {score.area_mape:.2f} %, aspect MAPE {score.aspect_mape:.2f} %; "
                    f"back end {result.ms_per_room:.1f} ms/room",
        })  # fmt: skip
    if "floorplane/oracle" in floor_runs:
        r = floor_runs["floorplane/oracle"]
        rows.append({"stage": "back end (floorplane)",
                     "ms_per_photo": 1000.0 * r.seconds["geometry"] / len(capture.frames),
                     "seconds_floor": r.seconds["geometry"], "note": "geometry only"})
    peak_mb = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024.0
    meta = {"commit": git_commit(), "device": args.device, "threads": torch.get_num_threads(),
            "preset": args.preset, "seed": seed, "rooms": len(capture.rooms),
            "photos": len(capture.frames), "batch": args.batch, "peak_rss_mb": peak_mb,
            "variant": args.variant,
            "photo_size": [capture.intrinsics.width, capture.intrinsics.height],
            "max_photo_side": options.max_photo_side,
            "torch": torch.__version__, "python": sys.version.split()[0]}
    args.out.mkdir(parents=True, exist_ok=True)
    suffix = "" if args.device == "cpu" else f"_{args.device}"
    with (args.out / f"bench{suffix}.csv").open("w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=["stage", "ms_per_photo", "seconds_floor", "note"])
        w.writeheader()
        for r in rows:
            w.writerow({k: (f"{v:.1f}" if isinstance(v, float) else ("" if v is None else v))
                        for k, v in r.items()})
    lines = [f"# Pipeline speed ({args.device})", "", "```json", json.dumps(meta, indent=1),
             "```", "", "| stage | ms / photo | s / floor | note |", "|---|---|---|---|"]
    for r in rows:
        ms = "—" if r["ms_per_photo"] is None else f"{r['ms_per_photo']:.1f}"
        sf = "—" if r["seconds_floor"] is None else f"{r['seconds_floor']:.2f}"
        lines.append(f"| {r['stage']} | {ms} | {sf} | {r['note']} |")
    lines.append(f"\nPeak memory (max RSS of the process): {peak_mb:.0f} MB")
    (args.out / f"bench{suffix}.md").write_text("\n".join(lines) + "\n")
    print("\n".join(lines))
    return 0


if __name__ == "__main__":
    sys.exit(main())
