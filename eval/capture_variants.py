"""What storing a capture differently costs: plan error on contract-format variants.

    python eval/capture_variants.py [--roots data/generated/synth] [--split test] [--limit 2]
        [--variants sideways portrait ...] [--out results/capture_variants]

Each capture (the first ``--limit`` of each preset's split) is rewritten as every variant of
:mod:`griha.io.variants` (sideways sensor images, upright 3:4 and 16:9 crops, double
resolution, 12 MP phone resolution (about 3 minutes per capture: writing its PNGs and
planning them), the photos JPEG-compressed at quality 70, no ``floor_y``, no ``floor_y``
with depth files at a quarter of the resolution, per-frame intrinsics) into a temporary
folder, and planned with the bundled models (``make_plan`` defaults: layout, doors and depth
from the networks) and with oracle layout and depth (the geometry alone), as well as unchanged
(``as_stored``). Writes per-capture rows to ``<out>.csv`` and the mean area and aspect MAPE
per variant and input to ``<out>.md``.
"""

from __future__ import annotations

import argparse
import sys
import tempfile
import time
import warnings
from pathlib import Path

import numpy as np


def main(argv: list[str] | None = None) -> int:
    from tqdm import tqdm

    from griha.data.layout import find_captures
    from griha.io import read_capture
    from griha.io.variants import VARIANTS, write_variant
    from griha.metrics.plan import score_plan
    from griha.pipeline import make_plan
    from griha.runrecord import git_commit, write_rows_csv
    from griha.synth.provenance import describe

    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--roots", type=Path, default=Path("data/generated/synth"))
    ap.add_argument("--presets", nargs="+", default=["classrooms", "labs", "offices"])
    ap.add_argument("--split", default="test")
    ap.add_argument("--limit", type=int, default=2, help="captures per preset")
    ap.add_argument("--variants", nargs="+", default=list(VARIANTS), choices=VARIANTS)
    ap.add_argument("--layout-weights", type=Path, default=None,
                    help="layout weights for the model rows (default: the bundled ones)")
    ap.add_argument("--depth-weights", type=Path, default=None,
                    help="depth weights for the model rows (default: the bundled ones)")
    ap.add_argument("--out", type=Path, default=Path("results/capture_variants"))
    args = ap.parse_args(argv)
    t0 = time.time()
    inputs = {"model": dict(layout="model", depth="model", doors="model"),
              "oracle": dict(layout="oracle", depth="oracle", doors="oracle")}
    model_weights = {k: v for k, v in (("layout", args.layout_weights),
                                       ("depth", args.depth_weights)) if v} or None
    rows = []
    with tempfile.TemporaryDirectory() as tmp:
        jobs = []
        for preset in args.presets:
            caps = find_captures([str(args.roots / preset)], args.split)[: args.limit]
            if not caps:
                print(f"eval/capture_variants.py: no captures under {args.roots / preset}/"
                      f"{args.split}", file=sys.stderr)
                return 2
            jobs += [(preset, Path(c), v) for c in caps for v in ["as_stored", *args.variants]]
        for preset, cap_dir, variant in tqdm(jobs, desc="variants"):
            folder = cap_dir if variant == "as_stored" else write_variant(
                cap_dir, Path(tmp) / f"{cap_dir.name}_{variant}", variant)
            cap = read_capture(folder)
            for name, src in inputs.items():
                with warnings.catch_warnings():
                    warnings.simplefilter("ignore")
                    res = make_plan(cap, **src, weights=model_weights if name == "model"
                                    else None)
                s = score_plan(res.plan, cap.ground_truth)
                rows.append({"preset": preset, "capture": cap_dir.name, "variant": variant,
                             "inputs": name, "width": cap.intrinsics.width,
                             "height": cap.intrinsics.height, "area_mape": s.area_mape,
                             "aspect_mape": s.aspect_mape, "missing_rooms": len(s.missing),
                             "turned_photos": len(res.turns)})
    args.out.parent.mkdir(parents=True, exist_ok=True)
    write_rows_csv(args.out.with_suffix(".csv"), rows)
    variants = ["as_stored", *args.variants]
    which = "".join(f"{k} weights {v} and the " for k, v in (model_weights or {}).items())
    lines = [
        "# Plan error on contract-format variants of the same captures",
        "",
        f"Command: `python eval/capture_variants.py {' '.join(argv or sys.argv[1:])}`  ",
        f"Commit: `{git_commit()}`; {time.time() - t0:.0f} s. Captures: the first "
        f"{args.limit} of `{args.roots}/<preset>/{args.split}` per preset "
        f"({', '.join(args.presets)}), each rewritten by `griha.io.variants`. `model`: "
        f"`make_plan` with the {which}bundled networks (layout, doors, depth); `oracle`: the "
        "capture's layout and depth files (turned or cropped with the photos). Mean over "
        "captures of the contract's area and aspect MAPE (%). "
        + describe(sorted({str(j[1]) for j in jobs})),
        "",
        "| variant | image size | inputs | captures | area MAPE % | aspect MAPE % | "
        "missing rooms |",
        "| --- | --- | --- | ---: | ---: | ---: | ---: |",
    ]
    for v in variants:
        for name in inputs:
            sel = [r for r in rows if r["variant"] == v and r["inputs"] == name]
            sizes = sorted({f"{r['width']}x{r['height']}" for r in sel})
            lines.append(
                f"| {v} | {', '.join(sizes)} | {name} | {len(sel)} | "
                f"{np.mean([r['area_mape'] for r in sel]):.2f} | "
                f"{np.mean([r['aspect_mape'] for r in sel]):.2f} | "
                f"{sum(r['missing_rooms'] for r in sel)} |")
    args.out.with_suffix(".md").write_text("\n".join(lines) + "\n")
    print("\n".join(lines))
    return 0


if __name__ == "__main__":
    sys.exit(main())
