"""Write the model card of a bundled depth weights file from its own record and result tables.

    python eval/depth_card.py --weights data/weights/depth.pt --run outputs/depth/RUN \
        --eval results/depth_mixed_cpu.md \
        --section "Stage 1 alone (synthetic only)=results/depth_synth_cpu.md" \
        --bench results/depth_bench_cpu_1thread.md --notes NOTES.md --out data/weights/depth.md

Everything in the card comes from files written by the repo's commands: the weights' embedded
metadata (task, seed, config, in-training metrics), the run's ``run.json`` (command line,
commit), and the evaluation / benchmark markdown tables.
"""

from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path

import torch


def _section(path: Path | None, title: str) -> list[str]:
    if path is None or not path.is_file():
        return []
    body = path.read_text().splitlines()
    body = [line for line in body if not line.startswith("# ")]
    return [f"## {title}", f"(from `{path}`)", *body, ""]


def _datasets(node, repeat=None) -> str:
    """One line per training / validation dataset of a (resolved) data config node
    (``repeat``: ``data.train_repeat``, times each is listed)."""
    items = node if isinstance(node, list) else [node]
    if repeat is not None:
        items = [d for d, n in zip(items, repeat, strict=True) for _ in range(int(n))]
    parts: list[str] = []
    for d in items:
        kind = str(d.get("_target_", "?")).rsplit(".", 1)[-1]
        what = (f"synthetic world `{d.get('root')}` {d.get('presets')}" if kind ==
                "CaptureDepthDataset" else f"RGB-D folder `{d.get('root')}`")
        cap = d.get("max_frames")
        desc = f"{what}, {d.get('split')} split" + (f" (max {cap} frames)" if cap else "")
        parts.append(desc)
    counted = {p: parts.count(p) for p in dict.fromkeys(parts)}
    return "; ".join(p if n == 1 else f"{p}, listed {n} times" for p, n in counted.items())


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description="depth model card")
    ap.add_argument("--weights", type=Path, required=True)
    ap.add_argument("--run", type=Path, required=True, help="the training run's output folder")
    ap.add_argument("--eval", type=Path, default=None)
    ap.add_argument("--section", action="append", default=[], metavar="TITLE=PATH",
                    help="another evaluation table to include, under TITLE (repeatable)")
    ap.add_argument("--bench", type=Path, default=None)
    ap.add_argument("--notes", type=Path, default=None, help="markdown appended verbatim")
    ap.add_argument("--out", type=Path, required=True)
    args = ap.parse_args(argv)

    blob = torch.load(args.weights, map_location="cpu", weights_only=True)
    record = json.loads((args.run / "run.json").read_text())
    cfg = blob["meta"].get("config", {})
    params = sum(v.numel() for v in blob["state_dict"].values())
    data = cfg.get("data", {})
    lines = [
        "# Depth model card: `data/weights/depth.pt`",
        "",
        f"- Network: DenseDepth decoder on a `{blob['net']['encoder']}` encoder "
        f"(decoder width {blob['net']['decoder_width']:.3f} of the encoder channels), "
        f"{params / 1e6:.2f} M parameters stored in float16 "
        f"({args.weights.stat().st_size / 1e6:.1f} MB); encoder trained from scratch "
        "(no ImageNet weights).",
        f"- Input {blob['image_size'][0]}x{blob['image_size'][1]} RGB (any photo is resized to "
        "it; the depth is resized back), output Z depth in metres, normalisation "
        f"`{blob['normalisation']}`"
        + (f"; learned for one focal length, fx / width = {blob['focal_norm']}: each photo's "
           "depth is multiplied by its own vertical focal length in input pixels over that "
           "one's (`DepthPredictor.predict`'s `focal`; at 4:3 its own fx / width over "
           f"{blob['focal_norm']}; a photo of another aspect ratio is stretched to the input, "
           "and its vertical focal length sets the depth scale)."
           if blob.get("focal_norm") is not None else "."),
        f"- Training command: `python {' '.join(record.get('argv', []))}`",
        f"- Task `{blob['meta'].get('task')}`, seed {blob['meta'].get('seed')}, commit "
        f"`{record.get('commit')}`, torch {record.get('torch')}, finished "
        f"{record.get('time')}, {int(blob['meta'].get('metrics', {}).get('global_step', 0))} "
        "optimisation steps.",
        f"- Training data: {_datasets(data.get('train', {}), data.get('train_repeat'))}. "
        "Validation / checkpoint "
        f"selection (val/abs_rel): {_datasets(data.get('val', {}))}.",
        "- Loss: (1 - SSIM)/2 + image-gradient L1 + 0.1 L1 on max_depth/depth (the paper's); "
        "augmentation: horizontal flip, channel permutation, mild colour jitter.",
        "- Resolved config: `config.yaml` and `run.json` in the run folder; embedded in the "
        "weights file under `meta.config`.",
        "",
        "In-training metrics at the training resolution: `val/*` from the run's last "
        "validation, `test/*` from the best checkpoint (these weights) on the run's test subset:",
        "",
        "| key | value |",
        "|---|---|",
    ]
    for key, value in sorted(blob["meta"].get("metrics", {}).items()):
        if key.startswith(("val/", "test/")) and not key.endswith("_loss"):
            lines.append(f"| {key} | {value:.4f} |")
    lines.append("")
    lines += _section(args.eval, "Evaluation (synthetic test split per preset, 7-Scenes)")
    for item in args.section:
        title, _, path = item.rpartition("=")
        lines += _section(Path(path), title or Path(path).stem)
    lines += _section(args.bench, "CPU benchmark")
    if args.notes and args.notes.is_file():
        lines += [args.notes.read_text()]
    args.out.write_text("\n".join(lines) + "\n")
    print(args.out)
    return 0


if __name__ == "__main__":
    sys.exit(main())
