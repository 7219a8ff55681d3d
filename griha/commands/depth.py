"""``griha depth IMAGE... --out DIR``: metric depth maps of photos with the depth network.

For each photo ``NAME.ext`` it writes ``DIR/NAME.png`` (contract depth PNG: uint16
millimetres, Z depth) and ``DIR/NAME.preview.png`` (coloured, fixed 0-10 m scale). The default
weights are the bundled ``data/weights/depth.pt``; the pipeline's ``--depth model`` uses the
same :class:`griha.models.depth_infer.DepthPredictor`.
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

HELP = "predict depth maps for photos"


def configure(parser: argparse.ArgumentParser) -> None:
    """Add the command's arguments."""
    parser.add_argument("images", nargs="+", type=Path, help="RGB photos (JPEG or PNG)")
    parser.add_argument("--out", type=Path, required=True, help="output folder")
    parser.add_argument("--weights", type=Path, default=None,
                        help="depth weights file (default: data/weights/depth.pt)")
    parser.add_argument("--batch-size", type=int, default=8, help="photos per forward pass")
    parser.add_argument("--no-preview", action="store_true", help="skip the coloured previews")
    parser.add_argument("--focal", type=float, default=None,
                        help="the photos' focal length over image width (fx / W), for weights "
                             "trained for one focal length (data.focal_norm); default: theirs")


def run(args: argparse.Namespace) -> int:
    """Predict and write; exit 1 on a missing input, a name clash or missing weights."""
    import numpy as np
    from PIL import Image, UnidentifiedImageError

    from griha.io import write_depth_png
    from griha.models import ModelUnavailableError

    stems = [p.stem for p in args.images]
    if len(set(stems)) != len(stems):
        print("griha depth: two input photos share a file name stem; outputs would clash",
              file=sys.stderr)
        return 1
    if args.focal is not None and not args.focal > 0:
        print(f"griha depth: --focal: expected fx / width > 0, got {args.focal}", file=sys.stderr)
        return 1
    inputs = {p.resolve() for p in args.images}
    for p in args.images:
        for target in (args.out / f"{p.stem}.png", args.out / f"{p.stem}.preview.png"):
            if target.resolve() in inputs:
                print(f"griha depth: {target} is an input photo; choose another --out folder",
                      file=sys.stderr)
                return 1
    images = []
    for p in args.images:
        try:
            with Image.open(p) as im:
                images.append(np.asarray(im.convert("RGB")))
        except (FileNotFoundError, UnidentifiedImageError, OSError) as exc:
            print(f"griha depth: {p}: cannot be read as an image ({exc.__class__.__name__})",
                  file=sys.stderr)
            return 1
    from griha.models.depth_infer import DepthPredictor
    from griha.models.depth_module import colourise

    try:
        predictor = DepthPredictor.from_weights(args.weights, batch_size=args.batch_size)
    except ModelUnavailableError as exc:
        print(f"griha depth: {exc}", file=sys.stderr)
        return 1
    depths = predictor.predict(images, focal=None if args.focal is None
                               else [args.focal] * len(images))
    args.out.mkdir(parents=True, exist_ok=True)
    for p, depth in zip(args.images, depths, strict=True):
        write_depth_png(args.out / f"{p.stem}.png", depth)
        if not args.no_preview:
            Image.fromarray(colourise(depth)).save(args.out / f"{p.stem}.preview.png")
        print(f"{p} -> {args.out / (p.stem + '.png')}  "
              f"({depth.min():.2f}-{depth.max():.2f} m)")
    return 0
