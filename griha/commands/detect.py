"""``griha detect IMAGE... --out DIR``: door boxes as JSON (one file per image) and drawn PNGs.

Each ``DIR/<stem>.json`` is ``{"image": path, "width": W, "height": H, "weights": path,
"boxes": [{"box": [u0, v0, u1, v1], "class": "door", "score": s}, ...]}`` with boxes in
pixels of the input image; ``DIR/<stem>.png`` is the photo with the boxes drawn.
"""

from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path

HELP = "detect doors in photos"
IMAGE_SUFFIXES = (".jpg", ".jpeg", ".png", ".bmp")


def configure(parser: argparse.ArgumentParser) -> None:
    """Add the command's arguments."""
    parser.add_argument("images", nargs="+", type=Path,
                        help="photos (JPEG/PNG), or folders of photos")  # fmt: skip
    parser.add_argument("--out", type=Path, required=True, help="output folder")
    parser.add_argument("--weights", type=Path, default=None,
                        help="door weights file (default: the bundled data/weights/door.pt)")
    parser.add_argument("--score-threshold", type=float, default=0.25,
                        help="keep boxes with at least this score (default 0.25)")
    parser.add_argument("--classes", default="door",
                        help="comma-separated class names to keep, or 'all' (default: door)")
    parser.add_argument("--batch-size", type=int, default=8, help="images per forward pass")
    parser.add_argument("--flip", action="store_true",
                        help="test-time augmentation: also detect in the mirrored photo and "
                             "keep the NMS of both (twice the network's work)")  # fmt: skip


def _expand(paths: list[Path]) -> list[Path]:
    out = []
    for p in paths:
        if p.is_dir():
            out += sorted(q for q in p.iterdir() if q.suffix.lower() in IMAGE_SUFFIXES)
        else:
            out.append(p)
    return out


def run(args: argparse.Namespace) -> int:
    """Detect, write JSON and PNGs; returns the exit code (2 on bad input or no weights)."""
    import numpy as np
    from PIL import Image

    from griha.models import ModelUnavailableError
    from griha.models.door_infer import DoorPredictor
    from griha.models.door_module import draw_detections

    images = _expand(args.images)
    missing = [str(p) for p in images if not p.is_file()]
    if missing or not images:
        print(f"griha detect: no such image: {', '.join(missing) or 'none given'}",
              file=sys.stderr)  # fmt: skip
        return 2
    stems = [p.stem for p in images]
    if len(set(stems)) != len(stems):
        print("griha detect: two images share a file stem; outputs would collide",
              file=sys.stderr)  # fmt: skip
        return 2
    out = args.out
    inputs = {p.resolve() for p in images}
    for stem in stems:
        for suffix in (".json", ".png"):
            if (out / f"{stem}{suffix}").resolve() in inputs:
                print(f"griha detect: {out / (stem + suffix)} is an input; choose another --out",
                      file=sys.stderr)  # fmt: skip
                return 2
    try:
        predictor = DoorPredictor.from_weights(args.weights, batch_size=args.batch_size,
                                               flip=args.flip)  # fmt: skip
    except ModelUnavailableError as exc:
        print(f"griha detect: {exc}", file=sys.stderr)
        return 2
    classes = None if args.classes == "all" else [c.strip() for c in args.classes.split(",")]
    unknown = [c for c in classes or [] if c not in predictor.class_names]
    if unknown:
        print(f"griha detect: unknown class {unknown}; known: {predictor.class_names}",
              file=sys.stderr)  # fmt: skip
        return 2
    arrays = []
    for p in images:
        try:
            with Image.open(p) as im:
                arrays.append(np.asarray(im.convert("RGB")))
        except OSError as exc:
            print(f"griha detect: {p}: cannot read image ({exc})", file=sys.stderr)
            return 2
    results = predictor.predict(arrays, score_threshold=args.score_threshold, classes=classes)
    out.mkdir(parents=True, exist_ok=True)
    weights = str(args.weights) if args.weights else "bundled data/weights/door.pt"
    for path, img, dets in zip(images, arrays, results, strict=True):
        record = {
            "image": str(path), "width": int(img.shape[1]), "height": int(img.shape[0]),
            "weights": weights,
            "boxes": [{"box": [round(v, 2) for v in d["box"]], "class": d["class"],
                       "score": round(d["score"], 4)} for d in dets],
        }  # fmt: skip
        (out / f"{path.stem}.json").write_text(json.dumps(record, indent=1) + "\n")
        ids = [predictor.class_names.index(d["class"]) for d in dets]
        drawn = draw_detections(img, np.array([d["box"] for d in dets]).reshape(-1, 4),
                                np.array(ids, int), np.array([d["score"] for d in dets]),
                                predictor.class_names)  # fmt: skip
        Image.fromarray(drawn).save(out / f"{path.stem}.png")
        print(f"{path}: {len(dets)} boxes")
    return 0
