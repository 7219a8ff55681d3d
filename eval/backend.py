"""Benchmark of the geometric back end on synthetic captures with oracle inputs.

For every preset and condition (``clean``: exact poses, no clutter; ``noisy``: the default
ARCore-like pose noise and heavy clutter) it renders ``--captures`` synthetic captures with
:mod:`griha.synth` (cached under ``data/generated/backend/``), makes a plan with each back-end
variant from the captures' own depth, layout and door boxes, and scores it against
``ground_truth.json``:

- ``paper``: the paper's method (Algorithm 1 per photo, global regularisation, Algorithms 2-3);
- ``paper-noalign``: the same without Algorithms 2-3;
- ``floorplane``: ours with the capture's ``floor_y`` and the floor height self-calibrated per
  photo from the photos' disagreement about the walls and about the storey's ceiling height,
  each photo's own tilt, yaw and position errors modelled and removed (no depth read at all;
  the default);
- ``floorplane-notilt``: the same without the per-photo error terms (``floor_tilt=False``);
- ``floorplane-noceiling``: the same from the walls alone (``ceiling_level=False``);
- ``floorplane-stop7``: the defaults before the per-photo terms and the tighter prior on
  ``floor_y`` at the path's start (``floor_tilt=False, floor_start_prior=0.03``);
- ``floorplane-nocal``: the same with ``floor_y`` as it is (no calibration; an ablation);
- ``floorplane-depthfloor``: ours with the floor re-estimated per room from depth;
- ``floorplane-depthfloor-nolocal``: the same without local regularisation (free wall lines,
  no yaw correction; an ablation).

Writes ``results/backend.csv`` (one row per capture and variant) and ``results/backend.md``
(means per preset, condition and variant; the issue's targets checked against them), with the
commit and the configuration. Default run: about 10 minutes on one core.

    python eval/backend.py [--captures 10] [--presets offices labs] [--width 320 --height 240]
"""

from __future__ import annotations

import os

for _var in ("OMP_NUM_THREADS", "OPENBLAS_NUM_THREADS", "MKL_NUM_THREADS"):
    os.environ.setdefault(_var, "1")

import argparse  # noqa: E402
import csv  # noqa: E402
import sys  # noqa: E402
import time  # noqa: E402
from pathlib import Path  # noqa: E402

import numpy as np  # noqa: E402

REPO = Path(__file__).resolve().parents[1]

VARIANTS = {
    "paper": ("paper", {}),
    "paper-noalign": ("paper", {"boundary": False}),
    "floorplane": ("floorplane", {}),
    "floorplane-notilt": ("floorplane", {"floor_tilt": False}),
    "floorplane-noceiling": ("floorplane", {"ceiling_level": False}),
    "floorplane-stop7": ("floorplane", {"floor_tilt": False, "floor_start_prior": 0.03}),
    "floorplane-nocal": ("floorplane", {"floor": "capture"}),
    "floorplane-depthfloor": ("floorplane", {"floor": "depth"}),
    "floorplane-depthfloor-nolocal": ("floorplane", {"floor": "depth", "local": False}),
}
CONDITIONS = {
    "clean": {"pose_noise": False, "clutter": "none"},
    "noisy": {"pose_noise": True, "clutter": "heavy"},
}
FIELDS = [
    "preset", "condition", "seed", "variant", "rooms", "rooms_solved", "area_mape",
    "aspect_mape", "doors_gt", "doors_missing", "doors_within_15cm", "door_median_cm",
    "ms_per_room",
    "ms_per_room_cpu", "warnings",
]


def make_capture(cache: Path, preset: str, condition: str, seed: int, width: int,
                 height: int) -> Path:
    """Render (or reuse) one synthetic capture; returns its folder."""
    from griha.synth import PoseNoise, SynthOptions, synthesize_capture

    out = cache / f"{preset}-{condition}-s{seed}-{width}x{height}"
    if (out / "capture.json").is_file() and (out / "ground_truth.json").is_file():
        return out
    cond = CONDITIONS[condition]
    opts = SynthOptions(preset=preset, seed=seed, clutter=cond["clutter"], width=width,
                        height=height, pose_noise=PoseNoise(enabled=cond["pose_noise"]))
    synthesize_capture(out, opts, overwrite=True)
    return out


def evaluate(capture_dir: Path, variant: str) -> dict:
    """Plan one capture with one variant (oracle inputs) and score it."""
    from griha.commands.plan import door_errors
    from griha.io import read_capture, read_plan
    from griha.metrics.plan import score_plan
    from griha.pipeline import PlanOptions, make_plan

    method, kw = VARIANTS[variant]
    capture = read_capture(capture_dir)
    gt = read_plan(capture_dir / "ground_truth.json")
    result = make_plan(capture, method=method, depth="oracle", layout="oracle", doors="oracle",
                       options=PlanOptions(**kw))
    score = score_plan(result.plan, gt)
    derr = [d["error_m"] for d in door_errors(result.plan, gt)]
    found = [e for e in derr if e is not None]
    n_rooms = len(result.rooms)
    return {
        "rooms": n_rooms,
        "rooms_solved": sum(r.solved for r in result.rooms),
        "area_mape": score.area_mape,
        "aspect_mape": score.aspect_mape,
        "doors_gt": len(derr),
        "doors_missing": sum(e is None for e in derr),
        "doors_within_15cm": sum(e is not None and e <= 0.15 for e in derr),
        "door_median_cm": 100 * float(np.median(found)) if found else float("nan"),
        "ms_per_room": 1000 * result.seconds["geometry"] / max(n_rooms, 1),
        "ms_per_room_cpu": 1000 * result.seconds["geometry_cpu"] / max(n_rooms, 1),
        "warnings": len(result.warnings),
    }


def summarise(rows: list[dict]) -> list[dict]:
    """Means per (condition, preset, variant)."""
    keys = sorted({(r["condition"], r["preset"], r["variant"]) for r in rows},
                  key=lambda k: (list(CONDITIONS).index(k[0]), k[1], list(VARIANTS).index(k[2])))
    out = []
    for cond, preset, variant in keys:
        rs = [r for r in rows if (r["condition"], r["preset"], r["variant"]) == (cond, preset,
                                                                                variant)]
        dgt = sum(r["doors_gt"] for r in rs)
        out.append({
            "condition": cond, "preset": preset, "variant": variant, "captures": len(rs),
            "rooms": sum(r["rooms"] for r in rs),
            "unsolved": sum(r["rooms"] - r["rooms_solved"] for r in rs),
            "area_mape": float(np.mean([r["area_mape"] for r in rs])),
            "aspect_mape": float(np.mean([r["aspect_mape"] for r in rs])),
            "doors_15cm_pct": 100.0 * sum(r["doors_within_15cm"] for r in rs) / dgt if dgt
            else float("nan"),
            "doors_missing_pct": 100.0 * sum(r["doors_missing"] for r in rs) / dgt if dgt
            else float("nan"),
            "door_median_cm": float(np.nanmedian([r["door_median_cm"] for r in rs])),
            "ms_per_room_cpu": float(np.median([r["ms_per_room_cpu"] for r in rs])),
            "ms_per_room": float(np.median([r["ms_per_room"] for r in rs])),
        })
    return out


def check_targets(summary: list[dict]) -> list[str]:
    """The issue's targets, checked against the measured means."""
    by = {(s["condition"], s["preset"], s["variant"]): s for s in summary}
    presets = sorted({s["preset"] for s in summary})
    lines = []

    def mark(ok: bool) -> str:
        return "PASS" if ok else "FAIL"

    for variant in ("paper", "floorplane"):
        vals = [by[("clean", p, variant)] for p in presets if ("clean", p, variant) in by]
        if vals:
            ok = all(v["area_mape"] < 0.5 and v["aspect_mape"] < 0.5 for v in vals)
            worst = max(max(v["area_mape"], v["aspect_mape"]) for v in vals)
            lines.append(f"- {mark(ok)} clean, `{variant}`: area and aspect MAPE < 0.5 % on "
                         f"every preset (worst {worst:.2f} %)")
    for variant in ("floorplane", "floorplane-depthfloor"):
        vals = [(p, by.get(("noisy", p, variant)), by.get(("noisy", p, "paper")))
                for p in presets]
        vals = [v for v in vals if v[1] is not None and v[2] is not None]
        if vals:
            ok = all(f["area_mape"] < 2 and f["aspect_mape"] < 1.5 and
                     f["area_mape"] < pp["area_mape"] and f["aspect_mape"] < pp["aspect_mape"]
                     for _, f, pp in vals)
            worst_a = max(f["area_mape"] for _, f, _ in vals)
            worst_r = max(f["aspect_mape"] for _, f, _ in vals)
            lines.append(f"- {mark(ok)} noisy, `{variant}`: area < 2 %, aspect < 1.5 % and "
                         f"better than `paper` on every preset (worst area {worst_a:.2f} %, "
                         f"aspect {worst_r:.2f} %)")
    ms = max((s["ms_per_room_cpu"] for s in summary if s["variant"] in ("paper", "floorplane")),
             default=float("nan"))
    ms_all = max((s["ms_per_room_cpu"] for s in summary), default=float("nan"))
    lines.append(f"- {mark(ms < 50)} under 50 ms per room on one core (worst median "
                 f"{ms:.1f} ms CPU time of the default `paper` and `floorplane`; "
                 f"{ms_all:.1f} ms over all variants)")
    for cond in CONDITIONS:
        for variant in ("floorplane", "floorplane-depthfloor", "paper"):
            ds = [s for s in summary if s["variant"] == variant and s["condition"] == cond]
            if ds:
                # doors that no photo of their room shows cannot be placed: judged on the rest
                pct = min(s["doors_15cm_pct"] / max(1e-9, 100.0 - s["doors_missing_pct"])
                          * 100.0 for s in ds)
                lines.append(f"- {mark(pct >= 100.0 - 1e-9)} {cond}, `{variant}`: doors within "
                             f"15 cm (worst preset: {pct:.0f} % of the ground-truth doors that "
                             "a photo of their room shows)")
    return lines


def write_markdown(path: Path, summary: list[dict], args: argparse.Namespace, commit: str,
                   seconds: float) -> None:
    """``results/backend.md``."""
    lines = [
        "# Geometric back end on synthetic captures (oracle depth, layout, doors)", "",
        f"Made by `python eval/backend.py {' '.join(sys.argv[1:])}` at commit `{commit}` on "
        f"{time.strftime('%Y-%m-%d %H:%M UTC', time.gmtime())} in {seconds / 60:.1f} min.",
        f"Config: {args.captures} captures per preset and condition (seeds {args.seed}..."
        f"{args.seed + args.captures - 1}), {args.width}x{args.height} photos, presets "
        f"{', '.join(args.presets)}; conditions: " + "; ".join(
            f"`{k}` = pose noise {'default' if v['pose_noise'] else 'off'}, clutter "
            f"{v['clutter']}" for k, v in CONDITIONS.items()) + ".",
        "Area / aspect MAPE: the contract's metric, mean over captures (%). Doors: share of "
        "ground-truth doors matched (one to one, nearest first) by an estimated door of the "
        "same room within 15 cm, the share with no estimate at all (never in any photo of "
        "its room, or not placed), and the median error of the matched doors, in the room's "
        "frame (the estimated room moved onto the true room's centroid, so a room's drift does "
        "not count). Time: median over captures of the back end's (stages 2-4, networks and "
        "file reading excluded) CPU time per room, single thread.",
        "",
        "| condition | preset | variant | captures | rooms (unsolved) | area MAPE % | "
        "aspect MAPE % | doors ≤ 15 cm % | doors missing % | door median cm | ms/room |",
        "| --- | --- | --- | ---: | ---: | ---: | ---: | ---: | ---: | ---: | ---: |",
    ]
    for s in summary:
        lines.append(
            f"| {s['condition']} | {s['preset']} | {s['variant']} | {s['captures']} | "
            f"{s['rooms']} ({s['unsolved']}) | {s['area_mape']:.2f} | {s['aspect_mape']:.2f} | "
            f"{s['doors_15cm_pct']:.0f} | {s['doors_missing_pct']:.0f} | "
            f"{s['door_median_cm']:.1f} | "
            f"{s['ms_per_room_cpu']:.1f} |"
        )
    lines += ["", "## Targets of the issue", ""] + check_targets(summary) + [""]
    path.write_text("\n".join(lines))


def main(argv: list[str] | None = None) -> int:
    """Run the benchmark; returns the exit code."""
    p = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    p.add_argument("--captures", type=int, default=10, help="captures per preset and condition")
    p.add_argument("--seed", type=int, default=1000, help="first seed")
    p.add_argument("--presets", nargs="+", default=["classrooms", "offices", "labs"])
    p.add_argument("--conditions", nargs="+", default=list(CONDITIONS), choices=list(CONDITIONS))
    p.add_argument("--variants", nargs="+", default=list(VARIANTS), choices=list(VARIANTS))
    p.add_argument("--width", type=int, default=320)
    p.add_argument("--height", type=int, default=240)
    p.add_argument("--cache", type=Path, default=REPO / "data" / "generated" / "backend")
    p.add_argument("--out", type=Path, default=REPO / "results")
    args = p.parse_args(argv)

    from griha.runrecord import git_commit

    t0 = time.time()
    args.cache.mkdir(parents=True, exist_ok=True)
    args.out.mkdir(parents=True, exist_ok=True)
    rows = []
    warmed = False
    for cond in args.conditions:
        for preset in args.presets:
            for i in range(args.captures):
                seed = args.seed + i
                t1 = time.time()
                cap = make_capture(args.cache, preset, cond, seed, args.width, args.height)
                t_render = time.time() - t1
                if not warmed:  # imports and first-call costs are not the back end's time
                    for variant in args.variants:
                        evaluate(cap, variant)
                    warmed = True
                for variant in args.variants:
                    row = {"preset": preset, "condition": cond, "seed": seed, "variant": variant}
                    row.update(evaluate(cap, variant))
                    rows.append(row)
                    print(f"{cond:6s} {preset:10s} seed {seed} {variant:22s} area "
                          f"{row['area_mape']:6.2f} % aspect {row['aspect_mape']:6.2f} % doors "
                          f"{row['doors_within_15cm']}/{row['doors_gt']} "
                          f"{row['ms_per_room_cpu']:5.1f} ms/room (render {t_render:.0f} s)",
                          flush=True)
    commit = git_commit(REPO)
    with open(args.out / "backend.csv", "w", newline="") as fh:
        w = csv.DictWriter(fh, fieldnames=FIELDS)
        w.writeheader()
        for r in rows:
            w.writerow({k: (f"{v:.4f}" if isinstance(v, float) else v) for k, v in r.items()})
    summary = summarise(rows)
    write_markdown(args.out / "backend.md", summary, args, commit, time.time() - t0)
    print((args.out / "backend.md").read_text())
    return 0


if __name__ == "__main__":
    sys.exit(main())
