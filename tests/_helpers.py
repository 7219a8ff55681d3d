"""Test helpers: hand-made captures and plans in the contract format (imported by tests)."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
from PIL import Image

from griha.geometry.camera import quat_from_yaw_pitch_roll

REPO_ROOT = Path(__file__).resolve().parents[1]
SHARED_DATASETS = REPO_ROOT.parent / "shared" / "datasets"

WIDTH, HEIGHT = 64, 48


def load_script(relative: str):
    """The module of a repository script (``"eval/model_plans.py"``), loaded by its path."""
    import importlib.util

    path = REPO_ROOT / relative
    spec = importlib.util.spec_from_file_location(path.stem, path)
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def make_capture_dict(rooms: dict[str, int] | None = None, door_rooms=("r1",)) -> dict:
    """A capture.json object with ``rooms`` (room id -> number of corner frames)."""
    rooms = rooms or {"r1": 4, "r2": 4}
    frames = []
    k = 0
    for room, n in rooms.items():
        for i in range(n):
            q = quat_from_yaw_pitch_roll(np.pi / 4 + i * np.pi / 2, -0.1, 0.0)
            frames.append(
                {
                    "id": f"f{k:04d}",
                    "image": f"images/f{k:04d}.png",
                    "room": room,
                    "kind": "corner",
                    "pose": {"translation": [float(i), 0.0, -float(k)], "rotation": list(q)},
                    "timestamp_ns": 1_700_000_000_000 + k,
                    "depth": f"depth/f{k:04d}.png",
                    "layout": f"layout/f{k:04d}.png",
                    "doors": [],
                }
            )
            k += 1
        if room in door_rooms:
            frames.append(
                {
                    "id": f"f{k:04d}",
                    "image": f"images/f{k:04d}.png",
                    "room": room,
                    "kind": "door",
                    "pose": {"translation": [0.0, 0.0, 0.0], "rotation": [0.0, 0.0, 0.0, 1.0]},
                    "doors": [[10.0, 5.0, 30.0, 45.0]],
                }
            )
            k += 1
    return {
        "format": "griha-capture",
        "version": 1,
        "device": {"model": "Pixel 2 XL"},
        "intrinsics": {"width": WIDTH, "height": HEIGHT, "fx": 50.0, "fy": 50.0, "cx": 31.5,
                       "cy": 23.5},
        "floor_y": -1.4,
        "frames": frames,
    }


def write_capture_folder(root: Path, data: dict) -> Path:
    """Write ``data`` as capture.json plus images, depth and layout files it names."""
    import cv2

    root.mkdir(parents=True, exist_ok=True)
    for frame in data["frames"]:
        K = frame.get("intrinsics", data["intrinsics"])
        w, h = K["width"], K["height"]
        img = root / frame["image"]
        img.parent.mkdir(parents=True, exist_ok=True)
        Image.fromarray(np.full((h, w, 3), 128, np.uint8)).save(img)
        if "depth" in frame:
            (root / frame["depth"]).parent.mkdir(parents=True, exist_ok=True)
            cv2.imwrite(str(root / frame["depth"]), np.full((h, w), 2000, np.uint16))
        if "layout" in frame:
            (root / frame["layout"]).parent.mkdir(parents=True, exist_ok=True)
            lab = np.ones((h, w), np.uint8)
            lab[: h // 2] = 3
            cv2.imwrite(str(root / frame["layout"]), lab)
    (root / "capture.json").write_text(json.dumps(data, indent=1))
    return root


def square_plan_dict(rooms=None, doors=None) -> dict:
    rooms = rooms if rooms is not None else [
        {"id": "r1", "type": "office", "polygon": [[0, 0], [4, 0], [4, 3], [0, 3]]},
        {"id": "r2", "type": "office", "polygon": [[4, 0], [6, 0], [6, 3], [4, 3]]},
    ]
    doors = doors if doors is not None else [{"room": "r1", "center": [2.0, 0.0], "width": 0.9}]
    return {"format": "griha-plan", "version": 1, "units": "m", "rooms": rooms, "doors": doors}


def write_start_weights(net_cfg, path: Path) -> Path:
    """Save freshly initialised weights of the network ``net_cfg`` describes (a Hydra node).

    For smoke tests of continued-training experiments: their ``init_weights`` names a bundled
    file that fits only the full-size network, not the tiny one the tests train.
    """
    import torch
    from hydra.utils import instantiate

    torch.save({"state_dict": instantiate(net_cfg).state_dict()}, path)
    return path
