"""Export a layout run's checkpoint as fp16 weights, for runs stopped before their own export.

    python train/export_layout.py RUN_DIR [--checkpoint best|last|latest|PATH] [--out PATH]

``RUN_DIR`` is a ``train/layout.py`` output folder (its ``config.yaml`` rebuilds the network;
``checkpoints/best-*.ckpt``, ``last.ckpt`` or ``latest.ckpt`` (the latest validation's,
best or not) holds the weights). Writes
``RUN_DIR/weights/layout.pt`` (the format of ``data/weights/layout.pt``) unless ``--out`` says
otherwise, and refuses to overwrite an existing file.
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path


def export_run(run_dir: Path, checkpoint: str = "best", out: Path | None = None) -> Path:
    """Export ``run_dir``'s checkpoint; returns the weights file written.

    Raises:
        SystemExit: a missing config, checkpoint, or an existing output (the message names it).
    """
    from hydra.utils import instantiate
    from omegaconf import OmegaConf

    from griha.models.layout_module import export_run_weights
    from griha.training import load_net_weights

    cfg_path = run_dir / "config.yaml"
    if not cfg_path.is_file():
        raise SystemExit(f"{cfg_path}: no such file (not a train/layout.py output folder?)")
    if checkpoint in ("best", "last", "latest"):
        pattern = "best-*.ckpt" if checkpoint == "best" else f"{checkpoint}.ckpt"
        found = sorted((run_dir / "checkpoints").glob(pattern))
        if not found:
            raise SystemExit(f"{run_dir / 'checkpoints'}: no {pattern}")
        ckpt = found[-1]
    else:
        ckpt = Path(checkpoint)
        if not ckpt.is_file():
            raise SystemExit(f"{ckpt}: no such checkpoint")
    out = out or run_dir / "weights" / "layout.pt"
    if out.exists():
        raise SystemExit(f"{out} exists; remove it or pass another --out")
    cfg = OmegaConf.load(cfg_path)
    net = instantiate(cfg.model.net)
    blob = load_net_weights(net, ckpt)
    return export_run_weights(net, cfg, out, best_checkpoint=str(ckpt),
                              epoch=blob.get("epoch"), global_step=blob.get("global_step"))


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("run_dir", type=Path)
    ap.add_argument("--checkpoint", default="best", help="best, last, latest or a .ckpt path")
    ap.add_argument("--out", type=Path, default=None)
    args = ap.parse_args(argv)
    print(export_run(args.run_dir, args.checkpoint, args.out))
    return 0


if __name__ == "__main__":
    sys.exit(main())
