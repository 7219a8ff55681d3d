"""Benchmark layout inference on the CPU: ms per image and peak memory.

    python eval/layout_bench.py [--weights data/weights/layout.pt] [--size 480 640]
        [--batch 1 8] [--threads 1] [--out results/layout_bench]

Times ``LayoutPredictor.predict`` (network, template fitting and label map at the photo's
size) on random photos, after a warm-up, and records the peak resident memory of the
process (``ru_maxrss``) and the network's parameter count. Writes ``<out>.csv`` and ``.md``.
"""

from __future__ import annotations

import argparse
import platform
import resource
import sys
import time
from pathlib import Path

import numpy as np
import torch


def main() -> int:
    from griha.models.layout_infer import LayoutPredictor
    from griha.runrecord import git_commit, write_rows_csv

    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--weights", type=Path, default=None)
    parser.add_argument("--size", type=int, nargs=2, default=(480, 640), metavar=("H", "W"))
    parser.add_argument("--batch", type=int, nargs="+", default=[1, 8])
    parser.add_argument("--repeats", type=int, default=5)
    parser.add_argument("--threads", type=int, default=1)
    parser.add_argument("--out", type=Path, default=Path("results/layout_bench"))
    args = parser.parse_args()
    torch.set_num_threads(args.threads)
    rng = np.random.default_rng(0)
    rows = []
    for batch in args.batch:
        pred = LayoutPredictor.from_weights(args.weights, batch_size=batch)
        images = [rng.integers(0, 255, (*args.size, 3), dtype=np.uint8) for _ in range(batch)]
        pred.predict(images)  # warm-up
        t0 = time.perf_counter()
        for _ in range(args.repeats):
            pred.predict(images)
        ms = 1000 * (time.perf_counter() - t0) / (args.repeats * batch)
        rows.append({
            "batch": batch, "image_hw": f"{args.size[0]}x{args.size[1]}",
            "input_hw": f"{pred.input_size[0]}x{pred.input_size[1]}", "lines": pred.lines,
            "threads": args.threads, "ms_per_image": round(ms, 2),
            "peak_rss_mib": round(resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024, 1),
            "params": sum(p.numel() for p in pred.net.parameters()),
        })  # fmt: skip
        print(rows[-1], flush=True)
    args.out.parent.mkdir(parents=True, exist_ok=True)
    write_rows_csv(args.out.with_suffix(".csv"), rows)
    lines = [
        "# Layout inference benchmark (CPU)", "",
        f"Command: `python eval/layout_bench.py {' '.join(sys.argv[1:])}`  ",
        f"Commit: `{git_commit()}`; machine: {platform.processor() or platform.machine()}, "
        f"torch {torch.__version__}, {args.threads} thread(s); shared with other jobs, so "
        "times are upper bounds.", "",
        "| batch | photo | net input | lines | ms / image | peak RSS MiB | params |",
        "| ---: | --- | --- | --- | ---: | ---: | ---: |",
    ]  # fmt: skip
    for r in rows:
        lines.append(f"| {r['batch']} | {r['image_hw']} | {r['input_hw']} | {r['lines']} "
                     f"| {r['ms_per_image']} | {r['peak_rss_mib']} | {r['params']} |")
    args.out.with_suffix(".md").write_text("\n".join(lines) + "\n")
    return 0


if __name__ == "__main__":
    sys.exit(main())
