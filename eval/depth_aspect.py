"""The depth network on photos of another aspect ratio: stretched against fed at their own.

    python eval/depth_aspect.py [--bench data/generated/upright15/240x320
        data/generated/upright15/320x240] [--weights data/weights/depth.pt] [--limit 15]
        [--out results/depth_aspect]

For each folder of capture folders (``--bench``, as ``eval/model_plans.py`` reads them; the
first ``--limit`` per preset), every photo with a depth file is predicted by
:class:`griha.models.depth_infer.DepthPredictor` twice, ``aspect="stretch"`` (resized to the
network's input size) and ``aspect="fit"`` (its own aspect ratio inside it), with each photo's
focal length as the pipeline passes it, and scored against its depth file
(:func:`griha.metrics.depth.depth_metrics`, raw and median-scaled). Writes ``<out>.csv`` (one
row per folder, preset, aspect and scale) and ``<out>.md``.
"""

from __future__ import annotations

import argparse
import sys
import time
from pathlib import Path

PRESETS = ("classrooms", "offices", "labs")


def main(argv: list[str] | None = None) -> int:
    from tqdm import tqdm

    from griha.io import read_capture
    from griha.metrics.depth import depth_metrics, mean_metrics
    from griha.models.depth_infer import DepthPredictor
    from griha.runrecord import git_commit, write_rows_csv
    from griha.synth.provenance import describe

    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--bench", type=Path, nargs="+",
                    default=[Path("data/generated/upright15/240x320"),
                             Path("data/generated/upright15/320x240")])
    ap.add_argument("--weights", type=Path, default=None)
    ap.add_argument("--limit", type=int, default=15, help="captures per preset and folder")
    ap.add_argument("--out", type=Path, default=Path("results/depth_aspect"))
    args = ap.parse_args(argv)
    t0 = time.time()
    predictors = {a: DepthPredictor.from_weights(args.weights, aspect=a)
                  for a in ("stretch", "fit")}
    rows, folders = [], []
    for bench in args.bench:
        for preset in PRESETS:
            caps = sorted(bench.glob(f"{preset}_*"))[:args.limit]
            if not caps:
                print(f"eval/depth_aspect.py: no {preset}_* captures in {bench}", file=sys.stderr)
                return 2
            folders += caps
            scores: dict[tuple[str, bool], list[dict]] = {}
            size = None
            for cap_dir in tqdm(caps, desc=f"{bench.name} {preset}"):
                cap = read_capture(cap_dir)
                frames = [f for f in cap.frames if f.depth is not None]
                images = [cap.load_image(f) for f in frames]
                size = f"{images[0].shape[1]}x{images[0].shape[0]}" if images else size
                focal = [f.intrinsics.fx / f.intrinsics.width for f in frames]
                for aspect, pred in predictors.items():
                    for d, f in zip(pred.predict(images, focal=focal), frames, strict=True):
                        gt = cap.load_depth(f)
                        for med in (False, True):
                            scores.setdefault((aspect, med), []).append(
                                depth_metrics(d, gt, median_scaling=med))
            for (aspect, med), rs in scores.items():
                m = mean_metrics(rs)
                rows.append({"bench": str(bench), "size": size, "preset": preset,
                             "aspect": aspect, "scale": "median" if med else "raw", **m})
    args.out.parent.mkdir(parents=True, exist_ok=True)
    write_rows_csv(args.out.with_suffix(".csv"), rows)
    lines = [
        "# The depth network on photos of another aspect ratio",
        "",
        f"Command: `python eval/depth_aspect.py {' '.join(sys.argv[1:] if argv is None else argv)}`"
        "  ",
        f"Commit: `{git_commit()}`; {time.time() - t0:.0f} s. Weights "
        f"`{args.weights or 'data/weights/depth.pt'}`; every photo with a depth file, "
        "`stretch`: resized to the network's input size, `fit`: its own aspect ratio inside "
        "it; each photo's focal length passed as the pipeline does. Mean over photos, valid "
        f"pixels. Renders: {describe(folders)}",
        "",
        "| photos | preset | aspect | scale | images | δ1 | AbsRel | RMSE m |",
        "| --- | --- | --- | --- | ---: | ---: | ---: | ---: |",
    ]
    for r in rows:
        lines.append(f"| {r['size']} | {r['preset']} | {r['aspect']} | {r['scale']} | "
                     f"{r['images']} | {r['delta1']:.3f} | {r['abs_rel']:.3f} | {r['rmse']:.3f} |")
    args.out.with_suffix(".md").write_text("\n".join(lines) + "\n", encoding="utf-8")
    print("\n".join(lines))
    return 0


if __name__ == "__main__":
    sys.exit(main())
