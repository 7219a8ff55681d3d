"""Does the layout network serve the back end? Plan area/aspect error, model vs oracle layout.

    python eval/layout_plan_check.py [--roots data/generated/synth] [--split test]
        [--out results/layout_plan_check]

Runs ``griha plan CAPTURE --layout {model,oracle} --depth oracle --doors oracle`` on every
capture of each preset's split, scores each plan with ``griha score`` and writes the mean
area and aspect MAPE per preset and layout source to ``<out>.csv`` and ``<out>.md``. The
model run uses the bundled weights data/weights/layout.pt (the pipeline's default).
"""

from __future__ import annotations

import argparse
import json
import subprocess
import sys
import tempfile
from pathlib import Path

import numpy as np


def main() -> int:
    from griha.data.layout import find_captures
    from griha.runrecord import git_commit, write_rows_csv
    from griha.synth.provenance import describe

    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--roots", default="data/generated/synth")
    parser.add_argument("--presets", nargs="+", default=["classrooms", "labs", "offices"])
    parser.add_argument("--split", default="test")
    parser.add_argument("--out", type=Path, default=Path("results/layout_plan_check"))
    args = parser.parse_args()
    griha = [sys.executable, "-m", "griha.cli"]
    rows = []
    folders = []
    with tempfile.TemporaryDirectory() as tmp:
        for preset in args.presets:
            for cap in find_captures([str(Path(args.roots) / preset)], args.split):
                folders.append(cap)
                for source in ("oracle", "model"):
                    out = Path(tmp) / preset / cap.name / source
                    subprocess.run(griha + ["plan", str(cap), "--out", str(out), "--layout", source,
                                            "--depth", "oracle", "--doors", "oracle", "--force"],
                                   check=True, capture_output=True)  # fmt: skip
                    res = subprocess.run(griha + ["score", "--json", str(out / "plan.json"),
                                                  str(cap / "ground_truth.json")],
                                         check=True, capture_output=True, text=True)  # fmt: skip
                    score = json.loads(res.stdout)
                    rows.append({"preset": preset, "capture": cap.name, "layout": source,
                                 "area_mape": score["area_mape"],
                                 "aspect_mape": score["aspect_mape"]})  # fmt: skip
                    print(rows[-1], flush=True)
    args.out.parent.mkdir(parents=True, exist_ok=True)
    write_rows_csv(args.out.with_suffix(".csv"), rows)
    lines = [
        f"# Plan error with the layout network vs oracle layouts (`{args.roots}`, {args.split})",
        "", f"Command: `python eval/layout_plan_check.py {' '.join(sys.argv[1:])}`  ",
        f"Commit: `{git_commit()}`; `griha plan --depth oracle --doors oracle`, default method. "
        f"{describe(folders)}",
        "", "| preset | captures | area MAPE % (oracle layout) | area MAPE % (model layout) "
        "| aspect MAPE % (oracle) | aspect MAPE % (model) |",
        "| --- | ---: | ---: | ---: | ---: | ---: |",
    ]  # fmt: skip
    for preset in args.presets:
        sel = {s: [r for r in rows if r["preset"] == preset and r["layout"] == s]
               for s in ("oracle", "model")}  # fmt: skip
        if not sel["oracle"]:
            continue
        m = {s: (np.mean([r["area_mape"] for r in v]), np.mean([r["aspect_mape"] for r in v]))
             for s, v in sel.items()}  # fmt: skip
        lines.append(f"| {preset} | {len(sel['oracle'])} | {m['oracle'][0]:.2f} | "
                     f"{m['model'][0]:.2f} | {m['oracle'][1]:.2f} | {m['model'][1]:.2f} |")
    args.out.with_suffix(".md").write_text("\n".join(lines) + "\n")
    return 0


if __name__ == "__main__":
    sys.exit(main())
