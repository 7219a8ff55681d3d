"""Evaluate a depth weights file on the synthetic presets and on 7-Scenes.

    python eval/depth.py --weights data/weights/depth.pt --tag synth_cpu \
        [--synth-root data/generated/synth --presets classrooms labs offices --split test] \
        [--sevenscenes ../shared/datasets/7scenes-redkitchen --sevenscenes-split test]

Predictions come from :class:`griha.models.depth_infer.DepthPredictor` (the code path of
``griha depth``), at each photo's stored size; metrics from :mod:`griha.metrics.depth` on valid
pixels (ground truth in (0, 10] m), raw and after per-image median scaling. Writes
``results/depth_<tag>.csv`` (one row per dataset and protocol), ``results/depth_<tag>.md`` and
``results/depth_<tag>_images.csv`` (per image), with the commit and weights in the header.
"""

from __future__ import annotations

import argparse
import csv
import sys
import time
from pathlib import Path

import torch

from griha.data.depth import CaptureDepthDataset, RGBDFolderDataset
from griha.metrics.depth import DEPTH_METRICS, depth_metrics, mean_metrics
from griha.models.depth_infer import DepthPredictor
from griha.runrecord import git_commit
from griha.synth.provenance import describe

REPO = Path(__file__).resolve().parents[1]


def evaluate(predictor: DepthPredictor, dataset, name: str, batch: int = 16) -> list[dict]:
    """Per-image metric rows (raw and median-scaled) of one dataset at its stored size."""
    rows = []
    for start in range(0, len(dataset), batch):
        idx = list(range(start, min(start + batch, len(dataset))))
        pairs = [dataset._load(i) for i in idx]  # stored size, no resizing
        # weights trained for one focal length scale back by each photo's own
        focal = ([dataset.focal_px(i) / p[0].shape[1] for i, p in zip(idx, pairs, strict=True)]
                 if predictor.focal_norm is not None else None)
        preds = predictor.predict([p[0] for p in pairs], focal=focal)
        for i, (_, gt), pred in zip(idx, pairs, preds, strict=True):
            for protocol, scaled in (("raw", False), ("median", True)):
                try:
                    m = depth_metrics(pred, gt, median_scaling=scaled)
                except ValueError:
                    continue  # no valid ground-truth pixel
                rows.append({"dataset": name, "protocol": protocol,
                             "image": dataset.sample_name(i), **m})
    return rows


def summarise(rows: list[dict]) -> list[dict]:
    """Mean per (dataset, protocol), images weighing equally."""
    out = []
    keys = dict.fromkeys((r["dataset"], r["protocol"]) for r in rows)
    for dataset, protocol in keys:
        sel = [r for r in rows if r["dataset"] == dataset and r["protocol"] == protocol]
        out.append({"dataset": dataset, "protocol": protocol, **mean_metrics(sel)})
    return out


def write_tables(summary: list[dict], rows: list[dict], out: Path, tag: str, header: str) -> None:
    out.mkdir(parents=True, exist_ok=True)
    cols = ["dataset", "protocol", "images", *DEPTH_METRICS]
    with open(out / f"depth_{tag}.csv", "w", newline="") as f:
        f.write(f"# {header}\n")
        w = csv.DictWriter(f, fieldnames=cols, extrasaction="ignore")
        w.writeheader()
        for r in summary:
            w.writerow({k: (f"{v:.4f}" if isinstance(v, float) else v) for k, v in r.items()})
    with open(out / f"depth_{tag}_images.csv", "w", newline="") as f:
        f.write(f"# {header}\n")
        w = csv.DictWriter(f, fieldnames=["dataset", "protocol", "image", *DEPTH_METRICS, "valid"],
                           extrasaction="ignore")
        w.writeheader()
        for r in rows:
            w.writerow({k: (f"{v:.5f}" if isinstance(v, float) else v) for k, v in r.items()})
    lines = [f"# Depth evaluation: {tag}", "", header, "",
             "Valid pixels only (ground truth in (0, 10] m); SSIM/PSNR on depth clipped to "
             "[0, 10] m and scaled to [0, 1] (data range 1, scikit-image); `median`: each "
             "prediction scaled by median(gt)/median(pred) first.", "",
             "| dataset | protocol | images | δ1 | δ2 | δ3 | AbsRel | RMSE (m) | log10 | SSIM | "
             "PSNR (dB) |",
             "|---|---|---|---|---|---|---|---|---|---|---|"]
    for r in summary:
        lines.append(
            f"| {r['dataset']} | {r['protocol']} | {r['images']} | {r['delta1']:.3f} | "
            f"{r['delta2']:.3f} | {r['delta3']:.3f} | {r['abs_rel']:.3f} | {r['rmse']:.3f} | "
            f"{r['log10']:.3f} | {r['ssim']:.3f} | {r['psnr']:.2f} |")
    (out / f"depth_{tag}.md").write_text("\n".join(lines) + "\n")


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--weights", type=Path, default=None, help="default data/weights/depth.pt")
    ap.add_argument("--tag", required=True, help="results/depth_<tag>.{csv,md}")
    ap.add_argument("--synth-root", type=Path, default=REPO / "data" / "generated" / "synth")
    ap.add_argument("--presets", nargs="*", default=["classrooms", "labs", "offices"])
    ap.add_argument("--split", default="test")
    ap.add_argument("--max-frames", type=int, default=None, help="per preset, evenly spread")
    ap.add_argument("--sevenscenes", type=Path,
                    default=REPO.parent / "shared" / "datasets" / "7scenes-redkitchen")
    ap.add_argument("--sevenscenes-split", default="test")
    ap.add_argument("--no-sevenscenes", action="store_true")
    ap.add_argument("--out", type=Path, default=REPO / "results")
    ap.add_argument("--threads", type=int, default=1)
    ap.add_argument("--flip-tta", choices=["default", "on", "off"], default="default",
                    help="DepthPredictor.flip_tta (default: the predictor's own)")
    args = ap.parse_args(argv)
    torch.set_num_threads(args.threads)

    predictor = DepthPredictor.from_weights(
        args.weights, **({} if args.flip_tta == "default" else {"flip_tta": args.flip_tta == "on"}))
    rows: list[dict] = []
    t0 = time.time()
    folders = set()
    for preset in args.presets:
        ds = CaptureDepthDataset(args.synth_root, presets=[preset], split=args.split,
                                 max_frames=args.max_frames)
        folders |= {item[0].root for item in ds.items}
        rows += evaluate(predictor, ds, f"synth-{preset}-{args.split}")
        print(f"{preset}: {len(ds)} images", file=sys.stderr)
    if not args.no_sevenscenes:
        ds = RGBDFolderDataset(args.sevenscenes, args.sevenscenes_split)
        rows += evaluate(predictor, ds, f"7scenes-redkitchen-{args.sevenscenes_split}")
    summary = summarise(rows)
    weights = args.weights or (REPO / "data" / "weights" / "depth.pt")
    header = (f"commit {git_commit()}, weights {Path(weights).name} "
              f"(input {predictor.image_size[0]}x{predictor.image_size[1]}), "
              f"command: python eval/depth.py {' '.join(sys.argv[1:] if argv is None else argv)}, "
              f"{time.time() - t0:.0f} s. {describe(sorted(folders))}")
    write_tables(summary, rows, args.out, args.tag, header)
    for r in summary:
        print({k: (round(v, 4) if isinstance(v, float) else v) for k, v in r.items()})
    return 0


if __name__ == "__main__":
    sys.exit(main())
