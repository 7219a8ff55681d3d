"""Run records: every training or evaluation run writes its resolved config, seed and commit."""

from __future__ import annotations

import json
import platform
import subprocess
import sys
import time
from pathlib import Path
from typing import Any

__all__ = ["git_commit", "write_rows_csv", "write_run_record"]


def git_commit(repo_dir: str | Path | None = None) -> str:
    """The current git commit (with ``-dirty`` when the tree has changes), or ``unknown``."""
    cwd = Path(repo_dir) if repo_dir else Path(__file__).resolve().parents[1]
    try:
        sha = subprocess.run(
            ["git", "rev-parse", "HEAD"], cwd=cwd, capture_output=True, text=True, check=True
        ).stdout.strip()
        dirty = subprocess.run(
            ["git", "status", "--porcelain", "--untracked-files=no"],
            cwd=cwd, capture_output=True, text=True, check=True,
        ).stdout.strip()  # fmt: skip
    except (OSError, subprocess.CalledProcessError):
        return "unknown"
    return sha + ("-dirty" if dirty else "")


def write_run_record(
    out_dir: str | Path, config: Any = None, seed: int | None = None, **extra: Any
) -> Path:
    """Write ``run.json`` (and ``config.yaml`` for an OmegaConf config) into ``out_dir``.

    Args:
        out_dir: the run's output folder.
        config: the resolved config (OmegaConf ``DictConfig`` or a plain dict).
        seed: the seed the run used.
        **extra: anything else worth recording (metrics, data paths).

    Returns:
        The path of ``run.json``.
    """
    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    cfg_dict = config
    try:
        from omegaconf import DictConfig, OmegaConf

        if isinstance(config, DictConfig):
            (out / "config.yaml").write_text(OmegaConf.to_yaml(config, resolve=True))
            cfg_dict = OmegaConf.to_container(config, resolve=True)
    except ImportError:
        pass
    record = {
        "time": time.strftime("%Y-%m-%dT%H:%M:%S%z"),
        "commit": git_commit(),
        "seed": seed,
        "python": sys.version.split()[0],
        "platform": platform.platform(),
        "argv": sys.argv,
        "config": cfg_dict,
        **extra,
    }
    torch = sys.modules.get("torch")  # recorded when the run uses it; never imported here
    if torch is not None:
        record["torch"] = torch.__version__
    path = out / "run.json"
    path.write_text(json.dumps(record, indent=1, default=str) + "\n")
    return path


def write_rows_csv(path: str | Path, rows: list[dict]) -> Path:
    """Write ``rows`` (dicts with the keys of the first) as a CSV file with a header.

    Raises:
        ValueError: no rows (an evaluation that scored nothing).
    """
    import csv

    if not rows:
        raise ValueError(f"{path}: no rows to write")
    path = Path(path)
    with open(path, "w", newline="") as fh:
        writer = csv.DictWriter(fh, fieldnames=list(rows[0]))
        writer.writeheader()
        writer.writerows(rows)
    return path

