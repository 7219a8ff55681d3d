"""How the depth network's raw scale depends on the camera: per-image scale by device profile.

    python eval/depth_scale.py [--weights data/weights/depth.pt] [--split test] \
        [--out results/depth_scale_by_device]

For every photo of the synthetic world's captures (``<root>/<preset>/<split>``), the ratio
``median(pred / gt)`` over valid pixels (ground truth in (0, 10] m), grouped by preset and the
capture's device profile (``capture.json``'s ``device.model``) with that profile's focal length
over image width. A network that ignores the focal length predicts photos with a longer one
(objects look larger) as nearer. Writes ``<out>.csv`` (per image) and ``<out>.md``.
"""

from __future__ import annotations

import argparse
import sys
import time
import warnings
from pathlib import Path

import numpy as np

REPO = Path(__file__).resolve().parents[1]


def main(argv: list[str] | None = None) -> int:
    from tqdm import tqdm

    from griha.data.layout import find_captures
    from griha.io import read_capture
    from griha.models.depth_infer import DepthPredictor
    from griha.runrecord import git_commit, write_rows_csv

    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--weights", type=Path, default=None, help="default data/weights/depth.pt")
    ap.add_argument("--root", type=Path, default=REPO / "data" / "generated" / "synth")
    ap.add_argument("--presets", nargs="+", default=["classrooms", "labs", "offices"])
    ap.add_argument("--split", default="test")
    ap.add_argument("--out", type=Path, default=REPO / "results" / "depth_scale_by_device")
    args = ap.parse_args(argv)
    t0 = time.time()
    predictor = DepthPredictor.from_weights(args.weights)
    rows = []
    for preset in args.presets:
        caps = find_captures([str(args.root / preset)], args.split)
        if not caps:
            print(f"eval/depth_scale.py: no captures under {args.root / preset}/{args.split}",
                  file=sys.stderr)
            return 2
        for cap_dir in tqdm(caps, desc=preset):
            cap = read_capture(cap_dir, check_files=False)
            frames = [f for f in cap.frames if f.depth is not None]
            focal = [f.intrinsics.fx / f.intrinsics.width for f in frames]
            with warnings.catch_warnings():
                warnings.simplefilter("ignore")
                preds = predictor.predict([cap.load_image(f) for f in frames], focal=focal)
            for f, fw, pred in zip(frames, focal, preds, strict=True):
                gt = cap.load_depth(f)
                ok = (gt > 0) & (gt <= 10)
                if not ok.any():
                    continue
                rows.append({"preset": preset, "capture": cap_dir.name, "frame": f.id,
                             "device": cap.device_model or "unknown",
                             "fx_over_width": fw,
                             "scale": float(np.median(pred[ok] / gt[ok]))})
    args.out.parent.mkdir(parents=True, exist_ok=True)
    write_rows_csv(args.out.with_suffix(".csv"), rows)
    lines = ["# Depth network: raw scale per device profile", "",
             f"Command: `python eval/depth_scale.py {' '.join(argv or sys.argv[1:])}`  ",
             f"Commit: `{git_commit()}`; weights `{args.weights or 'data/weights/depth.pt'}`; "
             f"{time.time() - t0:.0f} s. Per photo of `{args.root}/<preset>/{args.split}`: "
             "`median(pred / gt)` over valid pixels (1.0: right scale).", "",
             "| preset | device | fx / width | photos | median scale | mean abs log scale |",
             "| --- | --- | ---: | ---: | ---: | ---: |"]
    for key in dict.fromkeys((r["preset"], r["device"]) for r in rows):
        sel = [r for r in rows if (r["preset"], r["device"]) == key]
        s = np.array([r["scale"] for r in sel])
        lines.append(f"| {key[0]} | {key[1]} | {np.mean([r['fx_over_width'] for r in sel]):.3f}"
                     f" | {len(sel)} | {np.median(s):.3f} | {np.mean(np.abs(np.log(s))):.3f} |")
    args.out.with_suffix(".md").write_text("\n".join(lines) + "\n")
    print("\n".join(lines))
    return 0


if __name__ == "__main__":
    sys.exit(main())
