"""How well the back end measures each room's ceiling height from learned layouts.

    python eval/ceiling_height.py [--roots data/generated/synth] [--splits test train]
        [--limit 8] [--presets classrooms offices labs] [--out results/ceiling_height]

The floor-plane method's ceiling rescue (and the optional ``ceiling_refine`` /
``ceiling_fill``) needs each room's ceiling height above its floor, ``T``, which it measures
as the mode of its photos' floor/ceiling pairs ``h + d_f / d_c`` (:mod:`griha.geometry.ceiling`).
Per room, this compares ``T`` measured from the layout network's maps (``make_plan`` with
``layout="model"``, the capture's depth, no doors) against ``T`` measured the same way from the
true layouts and the true poses of ``synth.json`` (exact up to pixel edges), for:

- ``capture heights``: ``ceiling_refine=False``, pairs made with the capture's (drifting)
  camera heights, before the floor calibration;
- ``calibrated heights``: ``ceiling_refine=True, ceiling_passes=2`` (the default for learned
  layouts since 2026-12-17), where the second pass measures ``T`` again with the heights the
  floor calibration fixed.

A ``T`` too low by ``e`` puts walls taken from the ceiling ``e / (T - h)`` too close (with
1.7 m of ceiling above the camera, 0.1 m is 6 %). Writes ``<out>.csv`` (one row per room and
variant) and ``<out>.md`` (per preset and variant: rooms, mean signed and mean absolute error,
share of rooms more than 10 cm off).
"""

from __future__ import annotations

import argparse
import sys
import time
import warnings
from pathlib import Path

import numpy as np

VARIANTS = {
    "capture heights": {"ceiling_refine": False},  # explicit: refine is on by default
    "calibrated heights": {"ceiling_refine": True, "ceiling_passes": 2},
}


def main(argv: list[str] | None = None) -> int:
    from tqdm import tqdm

    from griha.data.layout import find_captures
    from griha.io import read_capture
    from griha.pipeline import PlanOptions, make_plan
    from griha.runrecord import git_commit, write_rows_csv
    from griha.synth.capture import with_true_poses

    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--roots", type=Path, default=Path("data/generated/synth"))
    ap.add_argument("--splits", nargs="+", default=["test", "train"])
    ap.add_argument("--limit", type=int, default=8, help="captures per preset and split")
    ap.add_argument("--presets", nargs="+", default=["classrooms", "offices", "labs"])
    ap.add_argument("--out", type=Path, default=Path("results/ceiling_height"))
    args = ap.parse_args(argv)
    t0 = time.time()
    shown = " ".join(sys.argv[1:] if argv is None else argv)
    rows = []
    for preset in args.presets:
        caps = [c for split in args.splits
                for c in find_captures([str(args.roots / preset)], split)[: args.limit]]
        if not caps:
            print(f"eval/ceiling_height.py: no captures for {preset} under {args.roots}",
                  file=sys.stderr)
            return 2
        for cap_dir in tqdm(caps, desc=preset):
            capture = read_capture(cap_dir, check_files=False)
            with warnings.catch_warnings():
                warnings.simplefilter("ignore")
                ref = make_plan(with_true_poses(capture), layout="oracle", depth="oracle",
                                doors="none",
                                options=PlanOptions(resplit_walls=True, ceiling_rescue=True))
                truth = {r.id: r.ceiling_height for r in ref.rooms}
                for name, opts in VARIANTS.items():
                    res = make_plan(capture, layout="model", depth="oracle", doors="none",
                                    options=PlanOptions(**opts))
                    for r in res.rooms:
                        if truth.get(r.id) is None or r.ceiling_height is None:
                            continue
                        rows.append({"preset": preset, "capture": cap_dir.name, "room": r.id,
                                     "variant": name, "true_m": truth[r.id],
                                     "measured_m": r.ceiling_height,
                                     "error_m": r.ceiling_height - truth[r.id]})
    if not rows:
        print("eval/ceiling_height.py: no room had a ceiling height", file=sys.stderr)
        return 2
    args.out.parent.mkdir(parents=True, exist_ok=True)
    write_rows_csv(args.out.with_suffix(".csv"), rows)
    lines = [
        "# Ceiling height per room from learned layouts vs true layouts and poses",
        "",
        f"Command: `python eval/ceiling_height.py {shown}`  ",
        f"Commit: `{git_commit()}`; {time.time() - t0:.0f} s. Captures: splits "
        f"{', '.join(args.splits)} (at most {args.limit} each) of `{args.roots}`. Truth: the same "
        "measurement on the true layouts with the true poses of `synth.json`.",
        "",
        "| preset | heights used | rooms | mean signed error m | mean absolute error m "
        "| rooms > 10 cm off % |",
        "| --- | --- | ---: | ---: | ---: | ---: |",
    ]
    for preset in args.presets:
        for name in VARIANTS:
            e = np.array([r["error_m"] for r in rows
                          if r["preset"] == preset and r["variant"] == name])
            if len(e):
                lines.append(f"| {preset} | {name} | {len(e)} | {e.mean():+.3f} | "
                             f"{np.abs(e).mean():.3f} | {100 * (np.abs(e) > 0.1).mean():.0f} |")
    args.out.with_suffix(".md").write_text("\n".join(lines) + "\n")
    print(args.out.with_suffix(".md").read_text())
    return 0


if __name__ == "__main__":
    sys.exit(main())
