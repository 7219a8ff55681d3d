"""Measure the pose error of synthetic captures: written (ARCore-like) against true poses.

    python eval/synth_drift.py [--root data/generated/synth] [--split test] [--tag v1]

For every capture ``<root>/<preset>/<split>/*/`` the written poses (``capture.json``) are
compared with the true ones recorded in ``synth.json``: the position error and the yaw error
of the last photo of the floor, relative to the path walked, and the median per-photo
position error. Writes ``results/synth_drift_<tag>.csv`` and ``.md``.
"""

from __future__ import annotations

import argparse
from pathlib import Path

import numpy as np

from griha.geometry.camera import quat_to_matrix
from griha.io import read_capture
from griha.runrecord import git_commit, write_rows_csv
from griha.synth.capture import read_true_poses

REPO = Path(__file__).resolve().parents[1]


def capture_drift(folder: Path) -> dict:
    """Drift figures of one capture (metres, percent of the path, degrees)."""
    cap = read_capture(folder, check_files=False)
    true = read_true_poses(folder)
    path = float(sum(p["walked_m"] for p in true.values()))
    errors = [float(np.linalg.norm(f.pose.t - np.asarray(true[f.id]["translation"])))
              for f in cap.frames]  # fmt: skip
    last = cap.frames[-1]
    dR = last.pose.R @ quat_to_matrix(true[last.id]["rotation"]).T
    yaw = float(np.degrees(np.arctan2(dR[0, 2], dR[0, 0])))
    return {"path_m": path, "final_err_m": errors[-1], "final_err_pct": 100 * errors[-1] / path,
            "median_err_m": float(np.median(errors)), "final_yaw_deg": abs(yaw)}


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description="pose drift of synthetic captures")
    ap.add_argument("--root", type=Path, default=REPO / "data/generated/synth")
    ap.add_argument("--split", default="test")
    ap.add_argument("--tag", default="synth")
    ap.add_argument("--out", type=Path, default=REPO / "results")
    args = ap.parse_args(argv)
    rows = []
    for preset_dir in sorted(p for p in args.root.iterdir() if p.is_dir()):
        folders = sorted(p.parent for p in (preset_dir / args.split).glob("*/synth.json"))
        if not folders:
            continue
        stats = [capture_drift(f) for f in folders]
        row = {"preset": preset_dir.name, "captures": len(stats)}
        for key in stats[0]:
            row[f"mean_{key}"] = round(float(np.mean([s[key] for s in stats])), 3)
        rows.append(row)
        print(row)
    if not rows:
        raise SystemExit(f"no captures with synth.json under {args.root}/*/{args.split}")
    args.out.mkdir(parents=True, exist_ok=True)
    stem = args.out / f"synth_drift_{args.tag}"
    write_rows_csv(stem.with_suffix(".csv"), rows)
    lines = [f"# Pose drift of synthetic captures ({args.tag})", "",
             f"- command: `python eval/synth_drift.py --root {args.root} --split {args.split} "
             f"--tag {args.tag}`", f"- commit: {git_commit(REPO)}",
             "- written pose (ARCore-like model) vs true pose; `final`: last photo of the floor",
             "", "| " + " | ".join(rows[0]) + " |", "|" + "---|" * len(rows[0])]  # fmt: skip
    lines += ["| " + " | ".join(str(v) for v in r.values()) + " |" for r in rows]
    stem.with_suffix(".md").write_text("\n".join(lines) + "\n")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
