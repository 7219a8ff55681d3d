"""Render the same synthetic floors photographed landscape (4:3) and upright (3:4).

    python data/make_upright_floors.py [--floors 15] [--seed 900700]
        [--out data/generated/upright15] [--size 320 240]

Writes ``<out>/<W>x<H>/<preset>_<seed>_seeded_noise_default/`` (the benchmark's folder names,
so that ``python eval/model_plans.py --splits none --bench <out>/<W>x<H>`` plans them) for the
presets classrooms, offices and labs, seeds ``seed .. seed + floors - 1``, once at ``--size``
(landscape) and once at the transposed size: the phone held upright, whose photos have the
landscape's horizontal field of view as their vertical one (``griha synth`` with a 3:4 size).
Floor, furniture and device are the same in both (one seed); the corner views are planned
for each camera's field of view, so the views and their drift differ. Seeds 900700 on are
apart from the benchmark's (900000), the held-out sets' (900300) and the selection set's
(900500). A capture already there is kept when this checkout's renderer drew it.
"""

from __future__ import annotations

import argparse
import subprocess
import sys
from pathlib import Path

PRESETS = ("classrooms", "offices", "labs")


def main() -> int:
    from tqdm import tqdm

    from griha.synth.provenance import is_current

    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--floors", type=int, default=15, help="floors per preset")
    ap.add_argument("--seed", type=int, default=900700, help="first floor's seed")
    ap.add_argument("--out", type=Path, default=Path("data/generated/upright15"))
    ap.add_argument("--size", type=int, nargs=2, default=(320, 240), metavar=("W", "H"),
                    help="the landscape size (the upright photos are H x W)")
    args = ap.parse_args()
    w, h = sorted(args.size, reverse=True)
    jobs = [(preset, args.seed + i, size) for size in ((w, h), (h, w)) for preset in PRESETS
            for i in range(args.floors)]
    for preset, seed, (sw, sh) in tqdm(jobs, desc="floors"):
        out = args.out / f"{sw}x{sh}" / f"{preset}_{seed}_seeded_noise_default"
        if (out / "capture.json").is_file() and is_current(out):
            continue
        subprocess.run([sys.executable, "-m", "griha.cli", "synth", str(out), "--preset", preset,
                        "--seed", str(seed), "--width", str(sw), "--height", str(sh),
                        "--overwrite"], check=True, stdout=subprocess.DEVNULL)
    return 0


if __name__ == "__main__":
    sys.exit(main())
