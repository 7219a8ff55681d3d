"""The post-processing's ceiling: fit the LSUN template to the *true* boundary maps.

    python eval/layout_fit_ceiling.py [--roots data/generated/synth] [--split test]
        [--size 120 160] [--out results/layout_fit_ceiling]

For every frame: the true label map is resized to the network input ``--size`` (H W), its
boundary maps (sigma 1.5 px) and true room type go through ``fit_layout``, and the fitted
layout, rasterised at the photo's size, is scored against the true map (LSUN pixel and
corner error). Any error here is the template fit's, not the network's.
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

import numpy as np


def main() -> int:
    from griha.data.layout import find_captures
    from griha.data.layout_targets import layout_corners, layout_targets, resize_labels
    from griha.io import read_capture
    from griha.metrics.layout import lsun_corner_error, lsun_pixel_error
    from griha.models.layout_post import fit_layout
    from griha.runrecord import git_commit

    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--roots", default="data/generated/synth")
    parser.add_argument("--presets", nargs="+", default=["classrooms", "labs", "offices"])
    parser.add_argument("--split", default="test")
    parser.add_argument("--size", type=int, nargs=2, default=(120, 160), metavar=("H", "W"))
    parser.add_argument("--out", type=Path, default=Path("results/layout_fit_ceiling"))
    args = parser.parse_args()
    lines = [f"# Template fit on true boundary maps (`{args.roots}`, {args.split}, "
             f"maps at {args.size[0]}x{args.size[1]})", "",
             f"Command: `python eval/layout_fit_ceiling.py {' '.join(sys.argv[1:])}`  ",
             f"Commit: `{git_commit()}`", "",
             "| preset | frames | corner error % | pixel error % |", "| --- | ---: | ---: | ---: |"]
    for preset in args.presets:
        errs = []
        for cap_dir in find_captures([str(Path(args.roots) / preset)], args.split):
            cap = read_capture(cap_dir, check_files=False)
            for frame in cap.frames:
                if frame.layout is None:
                    continue
                true = cap.load_layout(frame)
                small = resize_labels(true, (args.size[0], args.size[1]))
                t = layout_targets(small, boundary_sigma=1.5)
                fitted = fit_layout(t.boundaries, t.room_type if t.room_type >= 0 else None)
                pred = fitted.label_map(true.shape)
                errs.append((lsun_corner_error(layout_corners(pred).points,
                                               layout_corners(true).points, true.shape),
                             lsun_pixel_error(pred, true)))
        if errs:
            c, p = 100 * np.mean(errs, 0)
            lines.append(f"| {preset} | {len(errs)} | {c:.2f} | {p:.2f} |")
            print(lines[-1], flush=True)
    args.out.parent.mkdir(parents=True, exist_ok=True)
    args.out.with_suffix(".md").write_text("\n".join(lines) + "\n")
    return 0


if __name__ == "__main__":
    sys.exit(main())
