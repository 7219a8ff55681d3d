"""``griha synth OUT_DIR --preset P --seed N``: render one synthetic capture (a whole floor).

Examples::

    griha synth out/offices-0 --preset offices --seed 0
    griha synth out/lab-3 --preset labs --seed 3 --no-pose-noise --clutter none \
        --device "Pixel 2 XL" --width 160 --height 120
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

HELP = "render a synthetic capture"


def configure(parser: argparse.ArgumentParser) -> None:
    """Add the command's arguments."""
    from griha.synth.devices import DEVICES
    from griha.synth.presets import CLUTTER_LEVELS, PRESETS

    parser.add_argument("out_dir", type=Path, help="capture folder to write")
    parser.add_argument("--preset", choices=sorted(PRESETS), default="offices")
    parser.add_argument("--seed", type=int, default=0)
    parser.add_argument("--no-pose-noise", action="store_true",
                        help="write the exact poses (no ARCore-like drift and jitter)")
    parser.add_argument("--clutter", choices=CLUTTER_LEVELS, default=None,
                        help="furniture level (default: the preset's)")
    parser.add_argument("--device", default=None,
                        help=f"camera profile, one of {sorted(DEVICES)} (default: from the seed)")
    parser.add_argument("--width", type=int, default=640,
                        help="image width (4:3 with --height, or 3:4: a phone held upright)")
    parser.add_argument("--height", type=int, default=480, help="image height")
    parser.add_argument("--views-per-corner", type=int, default=1,
                        help="corner photos per corner (training sets may take more)")
    parser.add_argument("--l-shaped", type=float, default=None, metavar="P",
                        help="probability that a room is L-shaped (default 0)")
    parser.add_argument("--structured3d", type=Path, default=None, metavar="JSON",
                        help="photograph the rooms and doors of a Structured3D annotation_3d.json "
                             "(a real floor layout) instead of a generated floor")
    parser.add_argument("--no-floor-y", action="store_true", help="write floor_y as unknown")
    parser.add_argument("--no-depth", action="store_true", help="do not write depth maps")
    parser.add_argument("--no-layout", action="store_true", help="do not write layout maps")
    parser.add_argument("--overwrite", action="store_true",
                        help="replace an existing capture in OUT_DIR")
    parser.add_argument("--preview", action="store_true",
                        help="also write preview.png (RGB | depth | layout per photo)")


def run(args: argparse.Namespace) -> int:
    """Render the capture; exit 2 on bad arguments or when OUT_DIR holds a capture."""
    from griha.synth.capture import SynthOptions, synthesize_capture
    from griha.synth.poses import PoseNoise

    options = SynthOptions(
        preset=args.preset, seed=args.seed, clutter=args.clutter, device=args.device,
        width=args.width, height=args.height, pose_noise=PoseNoise(enabled=not args.no_pose_noise),
        views_per_corner=args.views_per_corner, write_floor_y=not args.no_floor_y,
        l_shaped=args.l_shaped, write_depth=not args.no_depth, write_layout=not args.no_layout,
    )  # fmt: skip
    try:
        floor = None
        if getattr(args, "structured3d", None) is not None:
            from griha.synth.structured3d import floor_from_structured3d

            floor = floor_from_structured3d(args.structured3d)
        capture = synthesize_capture(args.out_dir, options, overwrite=args.overwrite, floor=floor)
    except (FileExistsError, FileNotFoundError, ValueError) as exc:
        print(f"griha synth: {exc}", file=sys.stderr)
        return 2
    if getattr(args, "preview", False):
        from griha.synth.preview import write_contact_sheet

        write_contact_sheet(capture, args.out_dir / "preview.png")
    print(f"{args.out_dir}: {len(capture.frames)} photos of {len(capture.rooms)} rooms "
          f"({capture.device_model}, {capture.intrinsics.width}x{capture.intrinsics.height})")
    return 0
