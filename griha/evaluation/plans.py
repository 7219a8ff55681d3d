"""Plan benchmark: synthetic test floors -> ``make_plan`` -> contract scores, per setting.

Benchmark floors are synthesised on demand and cached; their seeds start at
:data:`BENCH_SEED_BASE`, far from the seeds of the training sets (``data/make_synthetic.py``),
so no benchmark floor is ever trained on.
"""

from __future__ import annotations

import ast
import json
import os
import shutil
import time
from dataclasses import asdict, dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

__all__ = [
    "BENCH_SEED_BASE",
    "PlanSetting",
    "bench_capture",
    "door_placement_errors",
    "door_scores",
    "parse_variant",
    "run_plan_setting",
    "setting_tag",
]

#: First seed of the benchmark floors (training floors use seeds below this).
BENCH_SEED_BASE = 900_000


@dataclass(frozen=True)
class PlanSetting:
    """One row of the plan table.

    Attributes:
        preset: ``classrooms``, ``offices`` or ``labs``.
        method: ``paper`` or ``floorplane``.
        inputs: ``oracle`` (the capture's depth / layout / door boxes) or ``model`` (networks).
        device: device profile name, or None for the seed's own draw.
        pose_noise: ARCore-like pose drift on (default) or off.
        clutter: clutter level or None for the preset's default.
        floors: number of benchmark floors.
        seed: first seed (floor ``i`` uses ``seed + i``).
        width, height: image size of the synthetic photos.
        doors: door boxes from ``oracle``, ``model`` or ``none``; None: as ``inputs`` (set it to
            measure the detector's door placement with true layouts).
        l_shaped: probability that a room is L-shaped (six corners); None: the preset's
            (none). Such floors are cached under their own names and tagged ``L<percent>``.
    """

    preset: str = "offices"
    method: str = "floorplane"
    inputs: str = "oracle"
    device: str | None = None
    pose_noise: bool = True
    clutter: str | None = None
    floors: int = 5
    seed: int = BENCH_SEED_BASE
    width: int = 640
    height: int = 480
    options: dict[str, Any] = field(default_factory=dict)
    doors: str | None = None
    l_shaped: float | None = None


def parse_variant(text: str) -> tuple[str, dict]:
    """``"NAME:KEY=VALUE,..."`` -> ``(NAME, {KEY: value})``, KEYs :class:`PlanOptions` fields.

    Values are Python literals (``true`` / ``false`` / ``none`` in any case too), else plain
    strings. Raises ValueError naming the item that is not ``KEY=VALUE`` of a known field.

    >>> parse_variant("no-rescue:ceiling_rescue=false,ceiling_tolerance=0.1")
    ('no-rescue', {'ceiling_rescue': False, 'ceiling_tolerance': 0.1})
    >>> parse_variant("default")
    ('default', {})
    """
    from dataclasses import fields

    from griha.pipeline import PlanOptions

    name, _, spec = text.partition(":")
    known = {f.name for f in fields(PlanOptions)}
    out: dict = {}
    for item in filter(None, spec.split(",")):
        key, eq, value = item.partition("=")
        key = key.strip()
        if not eq or key not in known:
            raise ValueError(f"{text!r}: {item!r} is not KEY=VALUE with KEY one of "
                             f"PlanOptions' fields ({', '.join(sorted(known))})")
        lit = {"true": "True", "false": "False", "none": "None"}.get(value.strip().lower(),
                                                                     value.strip())
        try:
            out[key] = ast.literal_eval(lit)
        except (ValueError, SyntaxError):
            out[key] = value.strip()  # a plain string such as floor=capture
    return name, out


def setting_tag(s: PlanSetting) -> str:
    """A file-name-safe identifier of a setting."""
    dev = (s.device or "seeded").replace(" ", "-")
    parts = [s.preset, s.method, s.inputs, dev, "noise" if s.pose_noise else "exact",
             s.clutter or "defaultclutter", f"{s.width}x{s.height}", f"n{s.floors}",
             f"s{s.seed}"]
    if s.doors is not None and s.doors != s.inputs:
        parts.append(f"doors-{s.doors}")
    if s.l_shaped is not None:
        parts.append(f"L{round(100 * s.l_shaped)}")
    parts += [f"{k}-{v}" for k, v in sorted(s.options.items())]
    return "__".join(parts)


def bench_capture(cache_dir: str | Path, preset: str, seed: int, *, device: str | None,
                  pose_noise: bool, clutter: str | None, width: int, height: int,
                  l_shaped: float | None = None) -> Path:
    """Path of a cached benchmark capture, synthesised when missing or stale.

    Stale: drawn by an earlier renderer (:mod:`griha.synth.provenance`). ``l_shaped``: the
    probability of L-shaped rooms (None: the preset's); such floors get their own names.
    """
    from griha.synth.capture import SynthOptions, synthesize_capture
    from griha.synth.poses import PoseNoise
    from griha.synth.provenance import is_current

    dev = (device or "seeded").replace(" ", "-")
    name = f"{preset}_{seed}_{dev}_{'noise' if pose_noise else 'exact'}_{clutter or 'default'}"
    if l_shaped is not None:
        name += f"_L{round(100 * l_shaped)}"
    root = Path(cache_dir) / f"{width}x{height}" / name
    if not (root / "capture.json").is_file() or not is_current(root):
        # (an earlier renderer's floor is drawn again: numbers compare only within a renderer)
        # Parallel sweep jobs may ask for the same floor: each renders into its own folder and
        # the first to finish renames it into place (a rename is atomic on one file system).
        tmp = root.with_name(f"{root.name}.tmp-{os.getpid()}")
        shutil.rmtree(tmp, ignore_errors=True)
        synthesize_capture(
            tmp,
            SynthOptions(preset=preset, seed=seed, clutter=clutter, device=device, width=width,
                         height=height, pose_noise=PoseNoise(enabled=pose_noise),
                         l_shaped=l_shaped),
            overwrite=True,
        )  # fmt: skip
        try:
            tmp.rename(root)
        except OSError:  # another job won the race (or a stale folder is in the way)
            if not (root / "capture.json").is_file() or not is_current(root):
                shutil.rmtree(root, ignore_errors=True)
                tmp.rename(root)
        shutil.rmtree(tmp, ignore_errors=True)
    return root


def run_plan_setting(setting: PlanSetting, cache_dir: str | Path, progress: bool = True
                     ) -> dict[str, Any]:
    """Make and score the plans of one setting's benchmark floors.

    Returns:
        JSON-ready dict: the setting, per-floor scores, mean ``area_mape`` / ``aspect_mape``
        (percent, over floors), ``ms_per_room`` (geometry only), door placement errors, and
        the rooms with more than four true corners (``l_rooms``) with their mean area error
        (``l_room_area_mape``, percent over those rooms; None without such rooms). Doors
        (see :func:`door_scores`): recall ``doors_within_15cm`` / ``doors_within_30cm`` (share
        of true doors), precision ``door_precision_30cm`` (share of placed doors) and the
        counts ``doors_true`` / ``doors_placed``, pooled over the floors' doors here and per
        floor in ``floors``.
    """
    from tqdm import tqdm

    from griha.io import read_capture
    from griha.metrics.plan import score_plan
    from griha.pipeline import PlanOptions, make_plan

    options = PlanOptions(**setting.options)
    floors = []
    seeds = range(setting.seed, setting.seed + setting.floors)
    for seed in tqdm(seeds, desc=setting_tag(setting)[:60], disable=not progress):
        root = bench_capture(cache_dir, setting.preset, seed, device=setting.device,
                             pose_noise=setting.pose_noise, clutter=setting.clutter,
                             width=setting.width, height=setting.height,
                             l_shaped=setting.l_shaped)  # fmt: skip
        capture = read_capture(root)
        gt = capture.ground_truth
        t0 = time.perf_counter()
        result = make_plan(capture, method=setting.method, depth=setting.inputs,
                           layout=setting.inputs, doors=setting.doors or setting.inputs,
                           options=options)
        seconds = time.perf_counter() - t0
        score = score_plan(result.plan, gt)
        door_errors, placed_errors = door_placement_errors(result.plan, gt)
        corners = {r.id: len(r.polygon) for r in gt.rooms}
        l_errors = [100.0 * rs.area_error for rs in score.rooms if corners.get(rs.id, 4) > 4]
        floors.append({
            "seed": seed, "capture": str(root), "rooms": len(gt.rooms),
            "area_mape": score.area_mape, "aspect_mape": score.aspect_mape,
            "missing": score.missing, "ms_per_room": result.ms_per_room,
            "seconds": seconds, "stage_seconds": result.seconds,
            "door_errors_m": door_errors, "door_placed_errors_m": placed_errors,
            "doors_true": len(door_errors), "doors_placed": len(placed_errors),
            "doors_within_30cm": _frac(door_errors, 0.30),
            "door_precision_30cm": _frac(placed_errors, 0.30),
            "warnings": len(result.warnings), "l_room_area_errors": l_errors,
        })  # fmt: skip
    door_all = [e for f in floors for e in f["door_errors_m"]]
    placed_all = [e for f in floors for e in f["door_placed_errors_m"]]
    return {
        "setting": asdict(setting),
        "tag": setting_tag(setting),
        "area_mape": float(np.mean([f["area_mape"] for f in floors])),
        "aspect_mape": float(np.mean([f["aspect_mape"] for f in floors])),
        "ms_per_room": float(np.mean([f["ms_per_room"] for f in floors])),
        "rooms": int(sum(f["rooms"] for f in floors)),
        "missing_rooms": int(sum(len(f["missing"]) for f in floors)),
        "doors_within_15cm": _frac(door_all, 0.15),
        "doors_within_30cm": _frac(door_all, 0.30),
        "door_precision_30cm": _frac(placed_all, 0.30),
        "doors_true": len(door_all),
        "doors_placed": len(placed_all),
        "l_rooms": int(sum(len(f["l_room_area_errors"]) for f in floors)),
        "l_room_area_mape": (float(np.mean([e for f in floors for e in f["l_room_area_errors"]]))
                             if any(f["l_room_area_errors"] for f in floors) else None),
        "floors": floors,
    }


def _frac(errors: list[float | None], limit: float) -> float | None:
    if not errors:
        return None
    return float(np.mean([e is not None and e <= limit for e in errors]))


def _room_shifts(estimate, truth) -> dict[str, np.ndarray]:
    """Per room in both plans, the (2,) shift (m) moving the estimated centroid onto the true.

    The room frame in which doors are compared.
    """
    from shapely.geometry import Polygon

    true_ids = set(truth.room_ids)
    return {r.id: (np.asarray(Polygon(truth.room(r.id).polygon).centroid.coords[0])
                   - np.asarray(Polygon(r.polygon).centroid.coords[0]))
            for r in estimate.rooms if r.id in true_ids}


def _nearest(point, shift, candidates) -> float:
    return float(min(np.linalg.norm(np.asarray(point) + shift - np.asarray(c))
                     for c in candidates))


def _nearest_doors(doors, others, shifts, sign: float) -> list[float | None]:
    """Per door of ``doors``, the distance (m) to the nearest of ``others`` in the same room.

    ``sign * shifts[room]`` is added to the door's centre first (+1: an estimated door moved
    into the true room's frame; -1: a true door moved into the estimated room's). None when
    the room is not in ``shifts`` or ``others`` has no door in it.
    """
    out: list[float | None] = []
    for door in doors:
        cands = [d.center for d in others if d.room == door.room]
        if door.room not in shifts or not cands:
            out.append(None)
            continue
        out.append(_nearest(door.center, sign * shifts[door.room], cands))
    return out


def _door_errors(estimate, truth) -> list[float | None]:
    """Per true door, the distance (m) to the nearest estimated door of the same room.

    Measured in the room's frame: the estimated room (and its doors) is moved so that its
    centroid lies on the true room's, so a whole room's drift (an ARCore pose error that area
    and aspect do not see either) does not count; placement along and across the wall does.
    None when the room or its doors are missing.
    """
    # the estimated doors move with their room: -shift moves the true door instead
    return _nearest_doors(truth.doors, estimate.doors, _room_shifts(estimate, truth), -1.0)


def _placed_door_errors(estimate, truth) -> list[float | None]:
    """Per estimated door, the distance (m) to the nearest true door of the same room.

    The same room frame as :func:`_door_errors`. None (unmatched) when the door's room is not
    in the truth or has no true door.
    """
    return _nearest_doors(estimate.doors, truth.doors, _room_shifts(estimate, truth), 1.0)


def door_placement_errors(estimate, truth) -> tuple[list[float | None], list[float | None]]:
    """Door distances both ways, in each room's frame, metres.

    A door belongs to the room given by its ``room`` field: a door in a wall between two
    rooms is one door per room in the ground truth (the synthetic world lists it from each
    side) and in the estimate (each room's doors come from its own photos), so it is matched
    on each side on its own, never across rooms.

    Args:
        estimate: the estimated :class:`griha.io.Plan`.
        truth: the ground-truth :class:`griha.io.Plan` (same room ids).

    Returns:
        ``(recall_errors, precision_errors)``: per true door (in ``truth.doors`` order) the
        distance to the nearest estimated door of its room, and per estimated door (in
        ``estimate.doors`` order) the distance to the nearest true door of its room; None
        where there is nothing to match (:func:`_door_errors`, :func:`_placed_door_errors`).
    """
    return _door_errors(estimate, truth), _placed_door_errors(estimate, truth)


def door_scores(estimate, truth, limit: float = 0.30) -> dict[str, Any]:
    """Door recall and precision of one plan.

    Args:
        estimate: the estimated plan.
        truth: the ground-truth plan.
        limit: metres, the distance within which a door counts as found (placed right).

    Returns:
        ``doors_true``, ``doors_placed`` (counts), ``door_recall`` (share of true doors with
        an estimated door of their room within ``limit``) and ``door_precision`` (share of
        estimated doors with a true door of their room within ``limit``); a share is None
        when there is no door to take it over.

    >>> from griha.io.plan import Door, Plan, Room
    >>> room = Room("a", np.array([[0.0, 0.0], [4.0, 0.0], [4.0, 3.0], [0.0, 3.0]]))
    >>> truth = Plan([room], [Door("a", np.array([1.0, 0.0]))])
    >>> est = Plan([room], [Door("a", np.array([1.1, 0.0])), Door("a", np.array([3.0, 0.0]))])
    >>> door_scores(est, truth)
    {'doors_true': 1, 'doors_placed': 2, 'door_recall': 1.0, 'door_precision': 0.5}
    """
    recall, precision = door_placement_errors(estimate, truth)
    return {"doors_true": len(recall), "doors_placed": len(precision),
            "door_recall": _frac(recall, limit), "door_precision": _frac(precision, limit)}


def write_json(path: str | Path, payload: dict[str, Any]) -> Path:
    """Write ``payload`` as indented JSON (parents created)."""
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text(json.dumps(payload, indent=1, default=str) + "\n")
    return path
