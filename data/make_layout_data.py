"""Render the layout network's training captures with the synthetic world (``griha synth``).

    python data/make_layout_data.py [--captures 20] [--out data/generated/layout_train] [--depth]
        [--first 0] [--presets classrooms labs offices]

Writes ``<out>/<preset>/<split>/s<seed>/`` for the presets classrooms, labs and offices:
``--captures`` training, ``--val`` validation and ``--test`` test captures per preset, 160x120,
2 views per corner, clutter cycling none/light/heavy, device from the seed, 30 % L-shaped
rooms, without depth maps (``--depth``: with them, for the hidden-boundary weights of
``data.hidden_weight``, see :class:`griha.data.layout.LayoutDataset`). Seeds start at
7_000_000 (train), 7_100_000 (val) and 7_200_000 (test), away from the synthetic benchmark's,
so the benchmark's test split stays unseen. ``--first K`` draws the training captures
``K .. K + captures - 1`` of each preset (seeds ``7_000_000 + 1000 p + i``): other scenes for
a later stage than the ones an earlier stage trained on. A capture already there is kept when
this checkout's renderer drew it (``griha.synth.provenance``), else drawn again.
"""

from __future__ import annotations

import argparse
import subprocess
import sys
from pathlib import Path

PRESETS = ("classrooms", "labs", "offices")
CLUTTER = ("none", "light", "heavy")


def main() -> int:
    from griha.synth.provenance import is_current

    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--out", type=Path, default=Path("data/generated/layout_train"))
    parser.add_argument("--captures", type=int, default=20, help="training captures per preset")
    parser.add_argument("--val", type=int, default=3, help="validation captures per preset")
    parser.add_argument("--test", type=int, default=3, help="test captures per preset")
    parser.add_argument("--size", type=int, nargs=2, default=(160, 120), metavar=("W", "H"))
    parser.add_argument("--depth", action="store_true", help="also write depth maps")
    parser.add_argument("--first", type=int, default=0,
                        help="index of the first training capture per preset")
    parser.add_argument("--presets", nargs="+", default=list(PRESETS), choices=PRESETS)
    args = parser.parse_args()
    griha = [sys.executable, "-m", "griha.cli", "synth"]
    splits = (("train", 7_000_000, args.first, args.captures), ("val", 7_100_000, 0, args.val),
              ("test", 7_200_000, 0, args.test))  # fmt: skip
    for split, base, first, n in splits:
        for p, preset in enumerate(PRESETS):
            if preset not in args.presets:
                continue
            for i in range(first, first + n):
                seed = base + 1000 * p + i
                out = args.out / preset / split / f"s{seed}"
                if (out / "capture.json").is_file() and is_current(out):
                    continue  # kept: complete and drawn by this checkout's renderer
                cmd = griha + [str(out), "--preset", preset, "--seed", str(seed),
                               "--clutter", CLUTTER[i % 3], "--width", str(args.size[0]),
                               "--height", str(args.size[1]), "--views-per-corner", "2",
                               "--l-shaped", "0.3"] + ([] if args.depth else ["--no-depth"])
                subprocess.run(cmd, check=True)
    return 0


if __name__ == "__main__":
    sys.exit(main())
