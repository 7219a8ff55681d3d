"""Plan error on a real floor layout: the Structured3D scene photographed by the synthetic world.

    python eval/real_layout.py [--seeds 5] [--size 320 240]
        [--annotation ../shared/datasets/structured3d-scene/annotation_3d.json]
        [--out results/real_layout_structured3d]

The synthetic world's own floors are rectangles and L rooms along a corridor; this one is a
real apartment (Structured3D, Zheng et al. 2020; one scene, academic terms): a 36 m² living
room with ten corners, an L-shaped bedroom, five rectangular rooms, doors between rooms
rather than onto a corridor. Each seed photographs it anew (furniture, materials, camera
standpoints, device, ARCore-like pose drift; four corner photos and a door photo per room as
in the paper) into ``data/generated/structured3d/<W>x<H>/s<seed>`` (kept when this
checkout's renderer drew it), and plans it with true layouts (``oracle``: with the notch
search, with one corner cut at most, and as rectangles) and with the bundled networks
(``model``: with the corner photos' notches, and as rectangles). Writes per-room rows to
``<out>.csv`` and per-room-kind means to ``<out>.md``.
"""

from __future__ import annotations

import argparse
import csv
import os
import sys
import time
import warnings
from pathlib import Path

import numpy as np

REPO = Path(__file__).resolve().parents[1]
DEFAULT_ANNOTATION = (Path(os.environ.get("GRIHA_DATASETS", REPO.parent / "shared" / "datasets"))
                      / "structured3d-scene" / "annotation_3d.json")
VARIANTS = {  # name -> (inputs, PlanOptions overrides)
    "oracle": ("oracle", {}),
    "oracle, one corner at most": ("oracle", {"notch_max": 1}),
    "oracle, rectangles": ("oracle", {"notches": False, "notch_corners": False}),
    "model": ("model", {}),
    "model, rectangles": ("model", {"notch_corners": False}),
}


def main(argv: list[str] | None = None) -> int:
    from tqdm import tqdm

    from griha.io import read_capture
    from griha.metrics.plan import score_plan
    from griha.pipeline import PlanOptions, make_plan
    from griha.runrecord import git_commit
    from griha.synth.capture import SynthOptions, synthesize_capture
    from griha.synth.provenance import describe, is_current
    from griha.synth.structured3d import floor_from_structured3d

    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--annotation", type=Path, default=DEFAULT_ANNOTATION)
    ap.add_argument("--seeds", type=int, default=5, help="photo sessions (seeds 0 .. N-1)")
    ap.add_argument("--size", type=int, nargs=2, default=(320, 240), metavar=("W", "H"))
    ap.add_argument("--cache", type=Path, default=REPO / "data" / "generated" / "structured3d")
    ap.add_argument("--out", type=Path, default=REPO / "results" / "real_layout_structured3d")
    args = ap.parse_args(argv)
    if not args.annotation.is_file():
        print(f"eval/real_layout.py: {args.annotation}: no such file (the Structured3D scene "
              "of ../shared/datasets)", file=sys.stderr)
        return 2
    floor = floor_from_structured3d(args.annotation)
    t0 = time.time()
    rows = []
    folders = []
    for seed in tqdm(range(args.seeds), desc="sessions"):
        folder = args.cache / f"{args.size[0]}x{args.size[1]}" / f"s{seed}"
        if not ((folder / "capture.json").is_file() and is_current(folder)):
            synthesize_capture(folder, SynthOptions(preset="offices", seed=seed,
                                                    width=args.size[0], height=args.size[1]),
                               overwrite=True, floor=floor)
        folders.append(folder)
        capture = read_capture(folder)
        gt = capture.ground_truth
        corners = {r.id: len(r.polygon) for r in gt.rooms}
        inputs = {}
        for name, (source, opts) in VARIANTS.items():
            with warnings.catch_warnings():
                warnings.simplefilter("ignore")
                result = make_plan(capture, layout=source, depth=source, doors="none",
                                   options=PlanOptions(**opts), inputs=inputs.get(source))
            inputs[source] = result.inputs
            est = {r.id: len(r.polygon) for r in result.plan.rooms}
            for room in score_plan(result.plan, gt).rooms:
                rows.append({"seed": seed, "variant": name, "room": room.id,
                             "corners": corners[room.id], "est_corners": est.get(room.id, 0),
                             "area_error": 100 * room.area_error,
                             "aspect_error": 100 * room.aspect_error})
    args.out.parent.mkdir(parents=True, exist_ok=True)
    with open(args.out.with_suffix(".csv"), "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=list(rows[0]))
        w.writeheader()
        w.writerows(rows)
    cmd = "python eval/real_layout.py" + (f" --seeds {args.seeds}" if args.seeds != 5 else "")
    lines = [
        "# Plan error on a real floor layout (Structured3D scene, photographed synthetically)",
        "",
        f"Command: `{cmd}`  ",
        f"Commit: `{git_commit()}`; {time.time() - t0:.0f} s; {args.seeds} photo sessions at "
        f"{args.size[0]}x{args.size[1]}. {describe(folders)} Rooms: "
        + ", ".join(f"{r.id} ({len(r.polygon)} corners)" for r in floor.rooms) + ". "
        "Mean over sessions and rooms of the contract's per-room area and aspect errors (%); "
        "a room missing from the plan counts 100 %. `corners found`: the mean number of "
        "corners of the planned polygons. Doors are not scored here.",
        "",
        "| variant | rooms | room corners | area error % | aspect error % | corners found |",
        "| --- | --- | ---: | ---: | ---: | ---: |",
    ]
    groups = (("all", lambda n: True), ("rectangles", lambda n: n == 4),
              ("six corners", lambda n: n == 6), ("more", lambda n: n > 6))
    for name in VARIANTS:
        for label, test in groups:
            sel = [r for r in rows if r["variant"] == name and test(r["corners"])]
            if not sel:
                continue
            lines.append(
                f"| {name} | {label} | {np.mean([r['corners'] for r in sel]):.0f} | "
                f"{np.mean([r['area_error'] for r in sel]):.2f} | "
                f"{np.mean([r['aspect_error'] for r in sel]):.2f} | "
                f"{np.mean([r['est_corners'] for r in sel]):.1f} |")
    args.out.with_suffix(".md").write_text("\n".join(lines) + "\n")
    print("\n".join(lines))
    return 0


if __name__ == "__main__":
    sys.exit(main())
