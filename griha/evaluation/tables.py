"""Render the paper's tables from the result files that the runs wrote (never typed in).

Sources (all under ``results/``):

- Table 1 (depth): ``depth_focal_cpu_ema.csv`` (bundled model), ``depth_focal_cpu_ema_rerender.csv``
  (its continuation on today's renders, not bundled), ``depth_mixed_cpu_ema.csv``
  and ``depth_mixed_cpu.csv`` (its third and second stages), ``depth_synth_cpu.csv`` (its
  first, synthetic-only stage) and ``depth_finetune_7scenes.csv`` (the 7-Scenes fine-tuned
  model), written by ``eval/depth.py``.
- Table 2 (layout): ``layout_synth.csv`` (per photo) written by ``eval/layout.py``.
- Table 3 (plans): ``runs/plans/*.json`` written by ``eval/tables.py`` jobs.
- Cross-device figure: the Table 3 runs with a device profile set.
- Door AP: ``door_doordetect_val.csv`` written by ``eval/door.py``.
- The real floor layout: ``real_layout_structured3d.md`` written by ``eval/real_layout.py``.
- Runtime per stage: ``bench.csv`` written by ``eval/bench.py``.

Only the rows marked *quoted* come from the paper (Goyal et al. 2021), as reference.
"""

from __future__ import annotations

import csv
import json
from pathlib import Path
from typing import Any

__all__ = ["PAPER_TABLE3", "PAPER_TABLE1", "load_plan_runs", "plan_rows", "render_all",
           "table_l_shaped"]

#: Quoted from the paper (GRIHA's own rows, as cited in this repository's issues): area and
#: aspect-ratio mean absolute % error per dataset.
PAPER_TABLE3 = {
    "classrooms": (3.12, 2.21),
    "offices": (3.25, 2.65),
    "labs": (5.59, 3.07),
}
#: Quoted from the paper: depth SSIM / PSNR (dB) per dataset.
PAPER_TABLE1 = {"classrooms": (0.84, 22.5), "labs": (0.75, 17.6), "offices": (0.82, 20.8)}
PRESETS = ("classrooms", "offices", "labs")


def load_plan_runs(results_dir: str | Path) -> list[dict[str, Any]]:
    """Every plan run JSON under ``results/runs/plans/``."""
    runs = []
    for p in sorted((Path(results_dir) / "runs" / "plans").glob("*.json")):
        runs.append(json.loads(p.read_text()))
    return runs


def plan_rows(runs: list[dict[str, Any]], *, device_rows: bool = False,
              l_shaped: bool = False) -> list[dict[str, Any]]:
    """Flatten runs to table rows (one per setting).

    ``device_rows``: the runs with a device profile set (else those without);
    ``l_shaped``: the runs on floors with L-shaped rooms (else those without).
    """
    rows = []
    for r in runs:
        s = r["setting"]
        if bool(s.get("device")) != device_rows or (s.get("l_shaped") is not None) != l_shaped:
            continue
        inputs = s["inputs"]
        if s.get("doors") and s["doors"] != inputs:
            inputs = f"{inputs}, doors {s['doors']}"
        rows.append({
            "preset": s["preset"], "method": s["method"], "inputs": inputs,
            "device": s.get("device") or "", "pose_noise": s["pose_noise"],
            "clutter": s.get("clutter") or "default", "floors": s["floors"],
            "l_shaped": s.get("l_shaped"), "seed": s.get("seed"),
            "options": s.get("options") or {},
            "l_rooms": r.get("l_rooms"), "l_room_area_mape": r.get("l_room_area_mape"),
            "rooms": r["rooms"], "area_mape": r["area_mape"], "aspect_mape": r["aspect_mape"],
            "ms_per_room": r["ms_per_room"], "missing_rooms": r["missing_rooms"],
            "doors_within_30cm": r.get("doors_within_30cm"),
            "door_precision_30cm": r.get("door_precision_30cm"),
            "commit": r.get("commit", ""),
        })  # fmt: skip
    rows.sort(key=lambda x: (PRESETS.index(x["preset"]) if x["preset"] in PRESETS else 9,
                             x["method"], x["inputs"], x["device"], not x["pose_noise"],
                             x["l_shaped"] or 0.0, sorted(x["options"].items())))
    return rows


def _fmt(v: Any, nd: int = 2) -> str:
    if v is None or v == "":
        return "—"
    if isinstance(v, float):
        return f"{v:.{nd}f}"
    return str(v)


def _md_table(header: list[str], rows: list[list[Any]]) -> str:
    out = ["| " + " | ".join(header) + " |", "|" + "---|" * len(header)]
    out += ["| " + " | ".join(_fmt(c) for c in row) + " |" for row in rows]
    return "\n".join(out)


def _read_csv(path: Path) -> list[dict[str, str]]:
    """Rows of a CSV file; ``#`` comment lines (run records) are skipped."""
    if not path.is_file():
        return []
    with path.open() as f:
        return list(csv.DictReader(line for line in f if not line.startswith("#")))


def _csv_comment(path: Path) -> str:
    """The first ``#`` line of a CSV (its run record), without the ``#``."""
    if not path.is_file():
        return ""
    first = path.open().readline()
    return first[1:].strip() if first.startswith("#") else ""


def table1(results: Path) -> str | None:
    """Table 1, depth: per synthetic preset and on 7-Scenes.

    Rows: the bundled model, its third, second and synthetic-only first stages, and the first stage
    fine-tuned on 7-Scenes alone (on 7-Scenes).
    """
    cols = ["delta1", "abs_rel", "rmse", "ssim", "psnr"]
    body = []
    for name, label, only_7scenes in (
        ("depth_focal_cpu_ema.csv", "bundled `depth.pt` (stage 4, one focal length)", False),
        ("depth_focal_cpu_ema_rerender.csv", "stage 4 continued on today's renders "
         "(not bundled)", False),
        ("depth_mixed_cpu_ema.csv", "stage 3 (weight average) [earlier renders]", False),
        ("depth_mixed_cpu.csv", "stage 2 (synthetic + 7-Scenes) [earlier renders]", False),
        ("depth_synth_cpu.csv", "stage 1 alone (synthetic only) [earlier renders]", False),
        ("depth_finetune_7scenes.csv", "stage 1 fine-tuned on 7-Scenes alone", True),
    ):
        for r in _read_csv(results / name):
            if only_7scenes and not r["dataset"].startswith("7scenes"):
                continue
            body.append([label, r["dataset"], r["protocol"], r.get("images", "")]
                        + [float(r[c]) for c in cols])
    if not body:
        return None
    return _md_table(["model", "test set", "scale", "images", "δ1", "AbsRel", "RMSE m", "SSIM",
                      "PSNR dB"], body)


def table2(results: Path) -> str | None:
    """Layout: mean LSUN corner / pixel error and room-type accuracy per preset (RGB model).

    Also the errors over the photos whose true layout is one of LSUN's 11 room types (a
    door photo that shows four walls is not): the toolkit's corner error charges such a
    photo a third of the diagonal per keypoint that no template can place.
    """
    rows = [r for r in _read_csv(results / "layout_synth.csv") if r.get("model", "rgb") == "rgb"]
    if not rows:
        return None
    mean = lambda key, rs: 100.0 * sum(float(r[key]) for r in rs) / max(len(rs), 1)  # noqa: E731
    body = []
    for preset in PRESETS:
        sub = [r for r in rows if r["preset"] == preset]
        if not sub:
            continue
        typed = [r for r in sub if int(r["true_room_type"]) >= 0]
        acc = 100.0 * sum(r["true_room_type"] == r["pred_room_type"] for r in typed) / max(
            len(typed), 1)
        body.append([preset, len(sub), mean("corner_error", sub), mean("pixel_error", sub), acc,
                     len(typed), mean("corner_error", typed), mean("pixel_error", typed)])
    return _md_table(["preset", "photos", "corner error %", "pixel error %", "room type acc. %",
                      "LSUN-type photos", "their corner error %", "their pixel error %"], body)


def _csv_table(path: Path, columns: list[str] | None = None) -> str | None:
    rows = _read_csv(path)
    if not rows:
        return None
    cols = columns or list(rows[0])
    cols = [c for c in cols if c in rows[0]]
    body = []
    for r in rows:
        line = []
        for c in cols:
            v = r.get(c, "")
            try:
                fv = float(v)
                line.append(f"{fv:.4g}" if abs(fv) < 1000 else f"{fv:.0f}")
            except ValueError:
                line.append(v)
        body.append(line)
    return _md_table(cols, body)


def table3(runs: list[dict[str, Any]]) -> str:
    """Markdown Table 3: plan area / aspect MAPE per preset, method and input source."""
    rows = plan_rows(runs)
    body = [[r["preset"], r["method"], r["inputs"], "on" if r["pose_noise"] else "off",
             r["clutter"], r["floors"], r["rooms"], r["area_mape"], r["aspect_mape"],
             r["ms_per_room"], r["doors_within_30cm"], r["door_precision_30cm"]]
            for r in rows]  # fmt: skip
    for preset, (a, s) in PAPER_TABLE3.items():
        body.append([preset, "GRIHA (paper, *quoted*)", "phone photos", "real", "real", "—",
                     "—", a, s, "—", "—", "—"])  # fmt: skip
    header = ["preset", "method", "inputs", "pose noise", "clutter", "floors", "rooms",
              "area MAPE %", "aspect MAPE %", "ms / room (geometry)",
              "doors found ≤ 30 cm (room frame)", "placed doors right ≤ 30 cm"]
    return _md_table(header, body)


def table_l_shaped(runs: list[dict[str, Any]]) -> str | None:
    """Markdown table of the plan runs on floors with L-shaped rooms (None: no such run)."""
    rows = plan_rows(runs, l_shaped=True)
    if not rows:
        return None
    body = [[r["preset"], r["method"], r["inputs"],
             ", ".join(f"{k}={v}" for k, v in sorted(r["options"].items())) or "defaults",
             r["l_shaped"], r["seed"], r["floors"], r["rooms"], r["l_rooms"], r["area_mape"],
             r["aspect_mape"], r["l_room_area_mape"], r["missing_rooms"]]
            for r in rows]  # fmt: skip
    header = ["preset", "method", "inputs", "options", "P(L room)", "first seed", "floors",
              "rooms", "L rooms", "area MAPE %", "aspect MAPE %", "L rooms' area error %",
              "rooms missing"]
    return _md_table(header, body)


def device_figure(runs: list[dict[str, Any]], out_png: Path) -> str | None:
    """Bar charts of area / aspect MAPE per device profile; returns a markdown table."""
    rows = plan_rows(runs, device_rows=True)
    if not rows:
        return None
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    labels = [f"{r['preset']}\n{r['device']}\n{r['method']}/{r['inputs']}" for r in rows]
    fig, axes = plt.subplots(1, 2, figsize=(max(6, 1.2 * len(rows)), 4), sharey=False)
    for ax, key, title in zip(axes, ("area_mape", "aspect_mape"),
                              ("area MAPE (%)", "aspect MAPE (%)"), strict=True):
        ax.bar(range(len(rows)), [r[key] for r in rows], color="#4c72b0")
        ax.set_xticks(range(len(rows)), labels, fontsize=7)
        ax.set_title(title)
        ax.grid(axis="y", alpha=0.3)
    fig.tight_layout()
    out_png.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(out_png, dpi=120)
    plt.close(fig)
    body = [[r["preset"], r["device"], r["method"], r["inputs"], r["area_mape"],
             r["aspect_mape"]] for r in rows]  # fmt: skip
    return _md_table(["preset", "device", "method", "inputs", "area MAPE %", "aspect MAPE %"],
                     body)


def render_all(results_dir: str | Path, commit: str) -> str:
    """Write ``results/tables.md`` (+ ``table3_plans.csv``, ``devices.png``); return the text."""
    results = Path(results_dir)
    runs = load_plan_runs(results)
    parts = [f"<!-- generated by `python eval/tables.py stage=render` at commit {commit} -->"]

    t1 = table1(results)
    parts.append("### Table 1 — depth (synthetic test split, 7-Scenes)\n")
    parts.append("Command: `python eval/depth.py --weights data/weights/depth.pt --tag "
                 "focal_cpu_ema` (the stage-3, stage-2, stage-1 and fine-tuned rows: the same "
                 "command on their weights, tags `mixed_cpu_ema`, `mixed_cpu`, `synth_cpu` and "
                 "`finetune_7scenes`; see "
                 "`data/weights/depth.md`); 7-Scenes "
                 "test = frames 480–598 of the same kitchen sequence, not used for training; "
                 "`median`: after per-image median scaling. SSIM and "
                 "PSNR on depth clipped to [0, 10] m and scaled to [0, 1] (data range 1), valid "
                 "pixels only. Rows marked [earlier renders] were measured on the test split "
                 "as an earlier version of the synthetic world's renderer drew it (their "
                 "7-Scenes rows are comparable, their synthetic rows are not; the bundled "
                 "model's own earlier rows are in the history of "
                 "`results/depth_focal_cpu_ema.md`); their weights are not in the repository "
                 "to measure again.\n")
    parts.append(t1 or "_not run yet_")
    parts.append("\nQuoted from the paper (its own photos, not run here): "
                 + ", ".join(f"{k} SSIM {v[0]} / PSNR {v[1]} dB" for k, v in PAPER_TABLE1.items()))

    t2 = table2(results)
    parts.append("\n### Table 2 — layout (synthetic test split)\n")
    parts.append("Command: `python eval/layout.py --weights rgb=data/weights/layout.pt --out "
                 "results/layout_synth` (per-photo `results/layout_synth.csv`), on the test "
                 "split as today's renderer draws it; the RGB + line-map ablation and the bundled "
                 "network's rows on the earlier renders are in "
                 "`results/layout_synth_earlier_renders.md`. LSUN pixel error and corner error "
                 "(% of the image diagonal), means over photos; the last three columns again "
                 "over the photos whose true layout is one of LSUN's room types (a door photo "
                 "that shows four walls is not: the toolkit's corner error charges it a third "
                 "of the diagonal per keypoint that no template places).\n")
    parts.append(t2 or "_not run yet_")
    parts.append("\nQuoted from the paper: pixel error 3.38–4.15 %, corner error 1.04–1.30 %.")

    parts.append("\n### Table 3 — floor plans (synthetic benchmark floors)\n")
    parts.append("Command: `python eval/tables.py -m dataset=classrooms,offices,labs "
                 "method=paper,floorplane inputs=oracle,model`, the rows `oracle, doors model` "
                 "(true layouts, the detector's doors) by `python eval/tables.py -m "
                 "dataset=classrooms,offices,labs inputs=oracle doors=model`, the rows of 15 "
                 "floors (seeds 900000-900014, the first five are the 5-floor rows' floors) by "
                 "`python eval/tables.py -m dataset=classrooms,offices,labs method=floorplane "
                 "inputs=model,oracle floors=15`, then "
                 "`python eval/tables.py stage=render`. Area and aspect-ratio mean absolute % "
                 "error per the contract; mean over floors. Doors, pooled over the floors, "
                 "each room's plan moved onto the true room's centroid (a whole room's drift "
                 "does not count): the share of true doors with a placed door of their room "
                 "within 30 cm, and the share of placed doors with a true door of their room "
                 "within 30 cm (— where the run predates that count).\n")
    parts.append(table3(runs) if runs else "_not run yet_")
    parts.append("\nThe paper's comparison rows for MagicPlan, Tape Measure, Measure and "
                 "ARplan 3D are not transcribed here: this repository could not read the paper's "
                 "table; see Goyal et al. 2021, Table 3.")
    rows = plan_rows(runs)
    if rows:
        with (results / "table3_plans.csv").open("w", newline="") as f:
            w = csv.DictWriter(f, fieldnames=list(rows[0]))
            w.writeheader()
            w.writerows(rows)

    tl = table_l_shaped(runs)
    if tl:
        parts.append("\n### Floors with L-shaped rooms (synthetic)\n")
        parts.append("Command: `python eval/tables.py -m dataset=classrooms,offices,labs "
                     "inputs=oracle,model l_shaped=0.5,1.0 cache_dir=data/generated/lshaped` "
                     "(the same benchmark seeds, each room L-shaped with probability P where "
                     "it is large enough; four corner photos per room as in the paper; the "
                     "rectangle rows add `+options.notches=false +options.notch_corners=false`, "
                     "the model rows with the inner-wall search `inputs=model "
                     "+options.notches=true`; the defaults find notches from the corner "
                     "photos' corners where the inner-wall search, on for true layouts only, "
                     "finds none), then "
                     "`python eval/tables.py stage=render`.\n")
        parts.append(tl)

    real = results / "real_layout_structured3d.md"
    if real.is_file():  # written by eval/real_layout.py: its header, then its table
        text_real = real.read_text().splitlines()
        table = [line for line in text_real if line.startswith("|")]
        parts.append("\n### A real floor layout (Structured3D scene, photographed synthetically)\n")
        parts.append("Command: `python eval/real_layout.py` (writes "
                     "`results/real_layout_structured3d.md`, per room in its CSV): the rooms "
                     "and doors of one real apartment (Zheng et al. 2020), photographed by the "
                     "synthetic world in 5 sessions; mean per-room area and aspect errors.\n")
        parts.append("\n".join(table))

    dev = device_figure(runs, results / "devices.png")
    parts.append("\n### Cross-device (synthetic device profiles)\n")
    parts.append("Command: `python eval/tables.py -m dataset=offices device='Pixel 2 XL',"
                 "'Samsung Galaxy A50' inputs=model`; figure `results/devices.png`.\n")
    parts.append(dev or "_not run yet_")

    t4 = _csv_table(results / "door_doordetect_val.csv",
                    ["images", "boxes", "door_boxes", "img_size", "flip", "AP", "AP50", "AP75",
                     "AP50/door", "AP50/handle", "AP50/cabinet door", "AP50/refrigerator door"])
    parts.append("\n### Door detection (DoorDetect val split)\n")
    parts.append("Command: `python eval/door.py --name doordetect_val` (writes "
                 "`results/door_doordetect_val.csv`); COCO AP (fractions) with pycocotools. The "
                 "paper reports 45 % mAP (quoted).\n")
    parts.append(t4 or "_not run yet_")

    t5 = _csv_table(results / "bench.csv")
    parts.append("\n### Runtime per stage (CPU)\n")
    parts.append("Command: `python eval/bench.py` (writes `results/bench.csv`).\n")
    parts.append(t5 or "_not run yet_")

    text = "\n".join(parts) + "\n"
    (results / "tables.md").write_text(text)
    return text
