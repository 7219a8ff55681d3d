"""Widen exported layout weights into a wider network that starts where they stopped.

    python train/widen_layout.py IN OUT [--factor 2] [--noise 0.01] [--seed 0]

Reads a layout weights file (the format of ``data/weights/layout.pt``), makes every encoder
and decoder layer ``--factor`` times wider by copying channels (``griha.models.widen``,
Net2Net: the wider network computes what the file's does, up to ``--noise``) and writes it in
the same format to ``OUT``, which ``train/layout.py`` takes as ``model.init_weights`` (with
``model.net.width_mult`` set to the wider width). Refuses to overwrite ``OUT``.
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path


def main(argv: list[str] | None = None) -> int:
    from griha.models import ModelUnavailableError
    from griha.models.layout_infer import LayoutPredictor
    from griha.models.layout_module import export_layout_weights
    from griha.models.widen import widen_layoutnet

    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("weights", type=Path)
    ap.add_argument("out", type=Path)
    ap.add_argument("--factor", type=int, default=2)
    ap.add_argument("--noise", type=float, default=0.01,
                    help="noise on the copied weights, relative to each layer's spread")
    ap.add_argument("--seed", type=int, default=0)
    args = ap.parse_args(argv)
    if args.out.exists():
        print(f"{args.out} exists; remove it or choose another path", file=sys.stderr)
        return 2
    try:
        pred = LayoutPredictor.from_weights(args.weights)
        wide = widen_layoutnet(pred.net, args.factor, args.noise, args.seed)
    except (ModelUnavailableError, ValueError) as exc:
        print(f"train/widen_layout.py: {exc}", file=sys.stderr)
        return 2
    export_layout_weights(wide, wide.config, {"input_size": list(pred.input_size),
                                              "lines": pred.lines}, args.out,
                          widened_from=str(args.weights), factor=args.factor, noise=args.noise,
                          seed=args.seed, use_room_type_head=pred.use_room_type_head)
    print(args.out)
    return 0


if __name__ == "__main__":
    sys.exit(main())
