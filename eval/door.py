"""COCO evaluation of door weights on the DoorDetect val split or any folder in the same layout.

    python eval/door.py                                   # bundled weights, DoorDetect val
    python eval/door.py --folder DIR --split all --name mydata
    python eval/door.py --captures data/generated/synth/<preset>/test --name synth_test

Writes results/door_<name>.csv and .md (AP@[.5:.95], AP50, AP75, AP50 per class, with the
commit, weights and data), and optionally the COCO ground truth and detections as JSON.
"""

from __future__ import annotations

import argparse
import csv
import json
import math
import sys
import time
from pathlib import Path

import numpy as np
import torch
from PIL import Image

from griha.data.doors import (
    CLASS_NAMES,
    default_doordetect_root,
    load_capture_doors,
    load_folder,
    to_coco,
)
from griha.metrics.detection import coco_evaluate, detections_to_coco
from griha.models.door_infer import DoorPredictor
from griha.runrecord import git_commit

REPO = Path(__file__).resolve().parents[1]


def top_door_hit(dets: list[dict], sample, iou: float = 0.5) -> bool:
    """Whether the highest-scoring "door" detection overlaps a true door by >= ``iou``."""
    doors = [d for d in dets if d["class"] == "door"]
    truth = sample.boxes[sample.labels == 0] * np.array([sample.width, sample.height] * 2)
    if not doors or not len(truth):
        return False
    u0, v0, u1, v1 = doors[0]["box"]
    ix = np.clip(np.minimum(u1, truth[:, 2]) - np.maximum(u0, truth[:, 0]), 0, None)
    iy = np.clip(np.minimum(v1, truth[:, 3]) - np.maximum(v0, truth[:, 1]), 0, None)
    inter = ix * iy
    union = (u1 - u0) * (v1 - v0) + (truth[:, 2] - truth[:, 0]) * (truth[:, 3] - truth[:, 1])
    return bool((inter / np.maximum(union - inter, 1e-9)).max() >= iou)


def evaluate(predictor: DoorPredictor, samples, batch: int = 16) -> tuple[dict, list, dict]:
    """COCO metrics of ``predictor`` on ``samples`` (boxes in original image pixels).

    For capture frames of kind "door" (the photo the pipeline places a door from), also
    ``top1_door_hit``: the fraction whose best "door" detection has IoU >= 0.5 with a true door.
    """
    gt = to_coco(samples, predictor.class_names)
    dets = []
    hits = []
    for start in range(0, len(samples), batch):
        chunk = samples[start : start + batch]
        images = []
        for s in chunk:
            with Image.open(s.image) as im:
                images.append(np.asarray(im.convert("RGB")))
        preds = predictor.predict(images, score_threshold=0.001, max_det=100)
        for k, p in enumerate(preds):
            s = chunk[k]
            if s.meta.get("kind") == "door" and (s.labels == 0).any():
                hits.append(top_door_hit(p, s))
            ids = [predictor.class_names.index(d["class"]) for d in p]
            dets += detections_to_coco(start + k, [d["box"] for d in p],
                                       [d["score"] for d in p], ids)  # fmt: skip
    metrics = coco_evaluate(gt, dets, predictor.class_names)
    if hits:
        metrics["top1_door_hit"] = float(np.mean(hits))
        metrics["door_photos"] = len(hits)
    return metrics, dets, gt


def write_tables(metrics: dict, info: dict, name: str, out_dir: Path) -> tuple[Path, Path]:
    """results/door_<name>.csv (one row) and .md."""
    out_dir.mkdir(parents=True, exist_ok=True)
    keys = ["AP", "AP50", "AP75", *[f"AP50/{c}" for c in CLASS_NAMES if f"AP50/{c}" in metrics]]
    if "top1_door_hit" in metrics:
        keys.append("top1_door_hit")
        info = {**info, "door_photos": metrics["door_photos"]}
    csv_path, md_path = out_dir / f"door_{name}.csv", out_dir / f"door_{name}.md"
    with csv_path.open("w", newline="") as f:
        w = csv.writer(f)
        w.writerow([*info, *keys])
        w.writerow([*info.values(), *(f"{metrics[k]:.4f}" for k in keys)])

    def pct(v: float) -> str:
        return "n/a" if math.isnan(v) else f"{100 * v:.1f}"

    lines = [f"# Door detector: {name}", ""]
    lines += [f"- {k}: `{v}`" for k, v in info.items()]
    lines += ["", "| metric | % |", "| --- | --- |"]
    lines += [f"| {k} | {pct(metrics[k])} |" for k in keys]
    lines += ["", "AP = COCO AP@[.5:.95] (pycocotools COCOeval, area all, 100 detections), "
              "AP50/AP75 at IoU 0.5/0.75, averaged over the classes with ground truth. "
              "The paper (DoorDetect, YOLO) reports 45 % mAP. top1_door_hit: share of door "
              "photos (capture frames of kind door) whose best door box has IoU >= 0.5 "
              "with a true door (score threshold 0.001).", ""]  # fmt: skip
    md_path.write_text("\n".join(lines))
    return csv_path, md_path


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--weights", type=Path, default=None, help="default: data/weights/door.pt")
    ap.add_argument("--folder", type=Path, default=None,
                    help="images/ + labels/ folder (default: ../shared/datasets/doordetect)")
    ap.add_argument("--split", default="val", choices=["train", "val", "all"])
    ap.add_argument("--val-fraction", type=float, default=0.15)
    ap.add_argument("--captures", type=Path, default=None,
                    help="evaluate on the frames[].doors of capture folders under this path")
    ap.add_argument("--name", default=None, help="table name (results/door_<name>.*)")
    ap.add_argument("--out", type=Path, default=REPO / "results")
    ap.add_argument("--save-json", type=Path, default=None,
                    help="folder for the COCO ground truth and detections JSON")
    ap.add_argument("--threads", type=int, default=1)
    ap.add_argument("--img-size", type=int, default=None,
                    help="letterbox side to run at (a multiple of 32; default: the weights')")
    ap.add_argument("--flip", action="store_true",
                    help="test-time augmentation: also the mirrored photo, NMS over both")
    args = ap.parse_args(argv)
    torch.set_num_threads(args.threads)

    try:
        predictor = DoorPredictor.from_weights(args.weights, img_size=args.img_size,
                                               flip=args.flip)  # fmt: skip
    except ValueError as exc:
        ap.error(str(exc))
    if args.captures is not None:
        samples = load_capture_doors(args.captures, args.split, args.val_fraction)
        data = f"captures {args.captures} ({args.split})"
        name = args.name or "captures"
    else:
        folder = args.folder or default_doordetect_root()
        samples = load_folder(folder, args.split, args.val_fraction)
        data = f"{folder} ({args.split}, sha1 split, val_fraction {args.val_fraction})"
        name = args.name or f"{folder.name}_{args.split}"
    if not samples:
        print(f"eval/door.py: no samples in {data}", file=sys.stderr)
        return 2
    t0 = time.time()
    metrics, dets, gt = evaluate(predictor, samples)
    info = {
        "commit": git_commit(), "weights": str(args.weights or "data/weights/door.pt"),
        "weights_commit": predictor.meta.get("commit", "unknown"), "data": data,
        "images": len(samples), "boxes": len(gt["annotations"]),
        "door_boxes": sum(a["category_id"] == 1 for a in gt["annotations"]),
        "img_size": predictor.img_size, "flip": predictor.flip,
        "seconds": round(time.time() - t0, 1),
    }  # fmt: skip
    csv_path, md_path = write_tables(metrics, info, name, args.out)
    if args.save_json:
        args.save_json.mkdir(parents=True, exist_ok=True)
        (args.save_json / f"{name}_gt.json").write_text(json.dumps(gt))
        (args.save_json / f"{name}_dets.json").write_text(json.dumps(dets))
    print(md_path.read_text())
    return 0


if __name__ == "__main__":
    sys.exit(main())
