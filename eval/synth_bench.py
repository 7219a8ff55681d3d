"""Benchmark the synthetic world's renderer on one CPU core: seconds per photo and peak memory.

    python eval/synth_bench.py [--width 640 --height 480] [--seeds 0 1] [--tag cpu]

For every preset (and clutter level: the preset's default and ``heavy``) and seed, a whole
floor is rendered with ``griha.synth.synthesize_capture`` into a temporary folder, on one
thread (OMP/BLAS threads are pinned to 1 before numpy loads). Per photo the seconds of ray
casting + shading (``render``), the photo pipeline (``develop``) and file writing (``write``)
are recorded (``time.perf_counter``); the table gives their mean, median and 95th percentile.
``cpu_s_per_photo_incl_setup`` is the process CPU time of the whole floor (layout,
furnishing, textures, rendering, writing, validation) per photo. Peak memory: the process's
maximum resident set size (``ru_maxrss``) after each row (monotone over the run). Writes
``results/synth_bench_<tag>.csv`` and ``.md`` with the commit and the settings; the contact
sheets (RGB | depth | layout) of the benchmarked floors go to ``results/synth_preview_*.png``
with ``--previews``.
"""

from __future__ import annotations

import os

for _var in ("OMP_NUM_THREADS", "OPENBLAS_NUM_THREADS", "MKL_NUM_THREADS"):
    os.environ.setdefault(_var, "1")

import argparse  # noqa: E402
import platform  # noqa: E402
import resource  # noqa: E402
import tempfile  # noqa: E402
import time  # noqa: E402
from pathlib import Path  # noqa: E402

import numpy as np  # noqa: E402

from griha.runrecord import git_commit, write_rows_csv  # noqa: E402
from griha.synth import SynthOptions, synthesize_capture  # noqa: E402
from griha.synth.presets import PRESETS  # noqa: E402
from griha.synth.preview import write_contact_sheet  # noqa: E402

REPO = Path(__file__).resolve().parents[1]


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description="synthetic renderer CPU benchmark")
    ap.add_argument("--width", type=int, default=640)
    ap.add_argument("--height", type=int, default=480)
    ap.add_argument("--seeds", type=int, nargs="+", default=[0])
    ap.add_argument("--presets", nargs="+", default=sorted(PRESETS))
    ap.add_argument("--clutter", nargs="+", default=["default", "heavy"])
    ap.add_argument("--tag", default="cpu")
    ap.add_argument("--previews", action="store_true", help="write results/synth_preview_*.png")
    ap.add_argument("--out", type=Path, default=REPO / "results")
    args = ap.parse_args(argv)
    args.out.mkdir(parents=True, exist_ok=True)
    rows = []
    tmp = Path(tempfile.mkdtemp(prefix="synth_bench_"))
    for preset in args.presets:
        for clutter in dict.fromkeys(args.clutter):
            clutter_value = None if clutter == "default" else clutter
            if clutter_value == PRESETS[preset].clutter:
                continue  # the default already is that level
            timings: list[dict] = []
            n_floors = 0
            cpu = 0.0
            for seed in args.seeds:
                folder = tmp / f"{preset}-{clutter}-{seed}"
                t = time.process_time()
                capture = synthesize_capture(folder, SynthOptions(
                    preset=preset, seed=seed, clutter=clutter_value, width=args.width,
                    height=args.height), timings=timings)  # fmt: skip
                cpu += time.process_time() - t
                n_floors += 1
                if args.previews and clutter == "default" and seed == args.seeds[0]:
                    write_contact_sheet(capture, args.out / f"synth_preview_{preset}.png",
                                        max_rows=6, max_width=600)
            render = np.array([t["render"] for t in timings])
            total = np.array([t["render"] + t["develop"] + t["write"] for t in timings])
            develop = np.array([t["develop"] for t in timings])
            rows.append({
                "preset": preset, "clutter": clutter_value or PRESETS[preset].clutter,
                "floors": n_floors, "photos": len(timings),
                "render_s_mean": round(float(render.mean()), 4),
                "render_s_p95": round(float(np.percentile(render, 95)), 4),
                "develop_s_mean": round(float(develop.mean()), 4),
                "total_s_mean": round(float(total.mean()), 4),
                "total_s_median": round(float(np.median(total)), 4),
                "total_s_p95": round(float(np.percentile(total, 95)), 4),
                "cpu_s_per_photo_incl_setup": round(cpu / len(timings), 4),
                "max_rss_mb": round(resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024, 1),
            })  # fmt: skip
            print(rows[-1], flush=True)
    rss = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024.0
    commit = git_commit(REPO)
    stem = args.out / f"synth_bench_{args.tag}"
    write_rows_csv(stem.with_suffix(".csv"), rows)
    lines = [
        f"# Synthetic renderer benchmark ({args.tag})",
        "",
        f"- command: `python eval/synth_bench.py --width {args.width} --height {args.height} "
        f"--seeds {' '.join(map(str, args.seeds))} --tag {args.tag}`",
        f"- commit: {commit}",
        f"- image size: {args.width}x{args.height}; one thread; CPU: "
        f"{platform.processor() or platform.machine()} ({os.cpu_count()} cores, shared with other"
        " jobs: per-stage wall times are noisy, the CPU time per photo less so)",
        f"- peak resident memory of the benchmark process: {rss:.0f} MB",
        "- load average (1, 5, 15 min) at the end: "
        + ", ".join(f"{v:.1f}" for v in os.getloadavg()),
        "- per-photo seconds (perf_counter): `render` = ray casting + shading, `develop` = photo"
        " pipeline, `total` adds writing the JPEG/PNG files",
        "",
        "| " + " | ".join(rows[0]) + " |",
        "|" + "---|" * len(rows[0]),
    ]
    lines += ["| " + " | ".join(str(v) for v in r.values()) + " |" for r in rows]
    stem.with_suffix(".md").write_text("\n".join(lines) + "\n")
    print(stem.with_suffix(".md").read_text())
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
