"""Average exported weights files of one network into one ("model soup").

    python train/average_weights.py OUT W1 W2 [W3 ...]

Writes the uniform average of the weights files (``griha.models.soup.average_weights``) to
``OUT`` in the same format, which the predictors load like any other; refuses to overwrite.
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path


def main(argv: list[str] | None = None) -> int:
    import torch

    from griha.models.soup import average_weights

    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("out", type=Path)
    ap.add_argument("weights", type=Path, nargs="+")
    args = ap.parse_args(argv)
    if args.out.exists():
        print(f"{args.out} exists; remove it or choose another path", file=sys.stderr)
        return 2
    try:
        blob = average_weights(args.weights)
    except (ValueError, FileNotFoundError) as exc:
        print(f"train/average_weights.py: {exc}", file=sys.stderr)
        return 2
    args.out.parent.mkdir(parents=True, exist_ok=True)
    torch.save(blob, args.out)
    print(args.out)
    return 0


if __name__ == "__main__":
    sys.exit(main())
