"""Write the ablation notebooks from the cell sources below (run once after editing).

    python notebooks/make_notebooks.py

The notebooks are committed without outputs; ``tests/test_notebooks.py`` (slow) executes them.
"""

from __future__ import annotations

from pathlib import Path

import nbformat
from nbformat.v4 import new_code_cell, new_markdown_cell, new_notebook

HERE = Path(__file__).resolve().parent

SETUP = '''\
from pathlib import Path
import numpy as np
import matplotlib.pyplot as plt
from griha.io import read_capture, read_plan
from griha.metrics.plan import score_plan
from griha.pipeline import PlanOptions, make_plan

REPO = next(p for p in [Path.cwd(), *Path.cwd().parents] if (p / "pyproject.toml").is_file())
SAMPLES = sorted(p.parent for p in (REPO / "data" / "samples").glob("*/capture.json"))
assert SAMPLES, "no bundled sample captures under data/samples/"
print([s.name for s in SAMPLES])
'''

NOTEBOOKS = {
    "01_regularisation_ablation.ipynb": [
        new_markdown_cell(
            "# Regularisation steps on and off\n\n"
            "Each step of the back end is switched off in turn — per-photo (local) "
            "regularisation, global regularisation, and the paper's convex-hull boundary "
            "alignment (Algorithms 2 and 3) — for both methods, on the bundled sample floors "
            "with their own (oracle) depth and layout. Errors are the contract's area and "
            "aspect-ratio mean absolute % errors against `ground_truth.json`."
        ),
        new_code_cell(SETUP),
        new_code_cell('''\
variants = {
    "all on": {},
    "no local": {"local": False},
    "no global": {"global_": False},
    "no boundary alignment": {"boundary": False},
    "boundary alignment on": {"boundary": True},
    "nothing": {"local": False, "global_": False, "boundary": False},
}
rows = []
for sample in SAMPLES:
    capture = read_capture(sample)
    gt = read_plan(sample / "ground_truth.json")
    for method in ("paper", "floorplane"):
        for name, opts in variants.items():
            result = make_plan(capture, method=method, depth="oracle", layout="oracle",
                               doors="oracle", options=PlanOptions(**opts))
            s = score_plan(result.plan, gt)
            rows.append((sample.name, method, name, s.area_mape, s.aspect_mape))
print(f"{'floor':<12}{'method':<12}{'variant':<24}{'area %':>8}{'aspect %':>10}")
for r in rows:
    print(f"{r[0]:<12}{r[1]:<12}{r[2]:<24}{r[3]:8.2f}{r[4]:10.2f}")
'''),
        new_code_cell('''\
fig, axes = plt.subplots(1, 2, figsize=(11, 3.5))
names = list(variants)
for ax, method in zip(axes, ("paper", "floorplane")):
    for k, sample in enumerate(SAMPLES):
        vals = [r[3] for r in rows if r[0] == sample.name and r[1] == method]
        ax.bar(np.arange(len(names)) + 0.8 * k / len(SAMPLES), vals, 0.8 / len(SAMPLES),
               label=sample.name)
    ax.set_xticks(np.arange(len(names)) + 0.3, names, rotation=30, ha="right", fontsize=8)
    ax.set_title(f"{method}: area MAPE (%)")
    ax.legend(fontsize=7)
fig.tight_layout()
'''),
    ],
    "02_pose_noise.ipynb": [
        new_markdown_cell(
            "# Pose noise and drift against plan error\n\n"
            "Small synthetic floors (160x120 photos, so this runs in about a minute) are "
            "photographed with the ARCore-like drift model scaled from 0 (exact poses) to 4x "
            "the default (1–2 % of the path walked, about 1° of yaw over a floor). Oracle "
            "layout; both methods."
        ),
        new_code_cell(SETUP),
        new_code_cell('''\
import tempfile
from dataclasses import replace
from griha.synth import SynthOptions, synthesize_capture
from griha.synth.poses import PoseNoise

base = PoseNoise()
scales = [0.0, 0.5, 1.0, 2.0, 4.0]
seeds = [910000, 910001, 910002]
work = Path(tempfile.mkdtemp(prefix="griha-pose-"))
results = {m: [] for m in ("paper", "floorplane")}
for k in scales:
    noise = PoseNoise(enabled=k > 0,
                      drift_rate=tuple(k * v for v in base.drift_rate),
                      yaw_drift_deg=tuple(k * v for v in base.yaw_drift_deg),
                      vertical_rate=k * base.vertical_rate, jitter_m=k * base.jitter_m,
                      jitter_deg=k * base.jitter_deg,
                      yaw_walk_deg_per_sqrt_m=k * base.yaw_walk_deg_per_sqrt_m)
    errs = {m: [] for m in results}
    for seed in seeds:
        root = work / f"k{k}_s{seed}"
        cap = synthesize_capture(root, SynthOptions(preset="offices", seed=seed, width=160,
                                                    height=120, clutter="light",
                                                    pose_noise=noise))
        gt = read_plan(root / "ground_truth.json")
        for m in results:
            s = score_plan(make_plan(cap, method=m, depth="oracle", layout="oracle",
                                     doors="none").plan, gt)
            errs[m].append((s.area_mape, s.aspect_mape))
    for m in results:
        results[m].append(np.mean(errs[m], axis=0))
    print(f"drift x{k}: " + ", ".join(
        f"{m} area {results[m][-1][0]:.2f} % aspect {results[m][-1][1]:.2f} %" for m in results))
'''),
        new_code_cell('''\
fig, axes = plt.subplots(1, 2, figsize=(10, 3.5))
for m, vals in results.items():
    vals = np.array(vals)
    axes[0].plot(scales, vals[:, 0], "o-", label=m)
    axes[1].plot(scales, vals[:, 1], "o-", label=m)
for ax, t in zip(axes, ("area MAPE (%)", "aspect MAPE (%)")):
    ax.set_xlabel("pose drift (x default)")
    ax.set_title(t)
    ax.legend()
fig.tight_layout()
'''),
    ],
    "03_depth_vs_floorplane_scale.ipynb": [
        new_markdown_cell(
            "# Depth-based scale (the paper) against floor-plane scale (ours)\n\n"
            "The paper takes metric scale from monocular depth; the floor-plane method "
            "intersects boundary rays with the known floor (`floor_y`), so its scale does not "
            "depend on depth at all. Here the oracle depth is multiplied by a global factor "
            "(as a monocular network's scale error would) and both methods are scored on the "
            "bundled sample floors; with the bundled depth network too when it is present."
        ),
        new_code_cell(SETUP),
        new_code_cell('''\
from griha.pipeline import load_inputs, observe_frames, solve_rooms

def plan_with_depth_scale(capture, method, factor):
    opts = PlanOptions().resolved(method)
    inputs = load_inputs(capture, method=method, depth="oracle", layout="oracle",
                         doors="none", options=opts)
    inputs.depths = {k: v * factor for k, v in inputs.depths.items()}
    obs = observe_frames(capture, inputs, method, opts)
    reports, _, _ = solve_rooms(capture, obs, method, opts)
    from griha.io import Plan, Room
    return Plan(rooms=[Room(id=r.id, polygon=r.polygon) for r in reports if r.solved])

factors = [0.8, 0.9, 1.0, 1.1, 1.2]
table = {}
for sample in SAMPLES:
    capture = read_capture(sample)
    gt = read_plan(sample / "ground_truth.json")
    for method in ("paper", "floorplane"):
        table[(sample.name, method)] = [score_plan(plan_with_depth_scale(capture, method, f), gt)
                                        .area_mape for f in factors]
for key, vals in table.items():
    print(key, " ".join(f"{v:6.2f}" for v in vals))
'''),
        new_code_cell('''\
fig, ax = plt.subplots(figsize=(6, 3.5))
for (name, method), vals in table.items():
    ax.plot(factors, vals, "o-" if method == "paper" else "s--", label=f"{name} / {method}")
ax.set_xlabel("depth scale factor")
ax.set_ylabel("area MAPE (%)")
ax.legend(fontsize=7)
fig.tight_layout()
'''),
        new_code_cell('''\
# With the bundled depth network (skipped when no weights are bundled).
from griha.models import ModelUnavailableError
from griha.pipeline import PipelineError
for sample in SAMPLES:
    capture = read_capture(sample)
    gt = read_plan(sample / "ground_truth.json")
    try:
        r = make_plan(capture, method="paper", depth="model", layout="oracle", doors="none")
    except (ModelUnavailableError, PipelineError) as exc:
        print("no depth model:", exc)
        break
    f = make_plan(capture, method="floorplane", depth="model", layout="oracle", doors="none")
    print(sample.name, "paper + model depth: area %.2f %%" % score_plan(r.plan, gt).area_mape,
          "| floorplane: area %.2f %%" % score_plan(f.plan, gt).area_mape)
'''),
    ],
    "04_l_shaped_rooms.ipynb": [
        new_markdown_cell(
            "# L-shaped rooms: the notch search on and off\n\n"
            "Small synthetic office floors (160x120 photos) whose rooms are L-shaped wherever "
            "they are large enough, photographed into four of their five inner corners as the "
            "paper's protocol does. With true layouts, the floor-plane method fits each room's "
            "rectangle and then looks for the corner that is cut away "
            "(`griha.geometry.notch.find_notch`: an inner wall, an empty corner that no line "
            "of sight crosses; where that finds nothing, two corner photos that show corners of "
            "one kind in staircase order, `griha.geometry.photo_corners`); `notches=False, "
            "notch_corners=False` keeps every room a rectangle. The per-room "
            "area errors of the L rooms and of the rectangular ones are printed apart."
        ),
        new_code_cell(SETUP),
        new_code_cell('''\
import tempfile
from griha.synth import SynthOptions, synthesize_capture
from griha.synth.poses import PoseNoise

work = Path(tempfile.mkdtemp(prefix="griha-lrooms-"))
floors = {}
for seed in (900002, 900003, 900004):
    root = work / f"offices_{seed}"
    floors[seed] = synthesize_capture(root, SynthOptions(
        preset="offices", seed=seed, width=160, height=120, clutter="light", l_shaped=1.0,
        pose_noise=PoseNoise()))
rows = []
plans = {}
for seed, cap in floors.items():
    gt = cap.ground_truth
    corners = {r.id: len(r.polygon) for r in gt.rooms}
    for name, opts in {"notches": {}, "rectangles": {"notches": False,
                                                     "notch_corners": False}}.items():
        result = make_plan(cap, layout="oracle", doors="none", options=PlanOptions(**opts))
        plans[(seed, name)] = result.plan
        for room in score_plan(result.plan, gt).rooms:
            rows.append((seed, name, room.id, corners[room.id], 100 * room.area_error))
for name in ("notches", "rectangles"):
    for kind, test in (("L rooms", lambda n: n > 4), ("rectangular rooms", lambda n: n == 4)):
        errs = [r[4] for r in rows if r[1] == name and test(r[3])]
        if errs:
            print(f"{name:<11} {kind:<18} {len(errs):3d} rooms, mean area error "
                  f"{np.mean(errs):6.2f} %")
'''),
        new_code_cell('''\
from griha.render.figure import draw_plan

seed = next(iter(floors))
for name in ("rectangles", "notches"):
    fig = draw_plan(plans[(seed, name)], ground_truth=floors[seed].ground_truth,
                    title=f"offices {seed}: {name} (dashed: ground truth)")
    fig.set_size_inches(5, 5)
'''),
    ],
}


def main() -> None:
    """Write every notebook of NOTEBOOKS next to this script."""
    for name, cells in NOTEBOOKS.items():
        nb = new_notebook(cells=cells)
        nb.metadata["kernelspec"] = {"name": "python3", "display_name": "Python 3",
                                     "language": "python"}
        nbformat.write(nb, HERE / name)
        print("wrote", HERE / name)


if __name__ == "__main__":
    main()
