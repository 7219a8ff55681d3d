"""Which photo broke a room? The layout network's error, photo by photo.

    python eval/photo_blame.py --bench data/generated/heldout30/320x240
        [--presets classrooms offices labs] [--limit 30] [--min-error 5]
        [--out results/photo_blame]

For every room whose area error with the layout network's layouts exceeds ``--min-error``
%, each of its photos in turn is given its true layout (the capture's layout file) while the
others keep the network's ("fixed"), and is left alone with the network's layout among true
ones ("alone"; a photo without a layout file, such as an optional door photo's, keeps the
network's). The depth is the depth network's, as in ``eval/model_plans.py``; doors are
off. A room is "one photo's" when fixing a single photo brings its error under half of what
it was: the room's error then comes from one photo's layout, not from the many small
boundary errors of all of them. Writes ``<out>.csv`` (one row per room and photo) and
``<out>.md`` (per preset: rooms over the threshold, how many are one photo's, their share of
the preset's summed room error, and the worst photos, to look at with ``griha plan --dump``).
"""

from __future__ import annotations

import argparse
import sys
import time
import warnings
from dataclasses import replace
from pathlib import Path

import numpy as np

PRESETS = ["classrooms", "offices", "labs"]


def room_errors(result, truth_areas: dict[str, float]) -> dict[str, float]:
    """Signed area error (%) of each solved room of a :class:`griha.pipeline.PlanResult`."""
    from griha.metrics.plan import polygon_area

    return {r.id: 100.0 * (polygon_area(r.polygon) / truth_areas[r.id] - 1.0)
            for r in result.rooms if r.polygon is not None and r.id in truth_areas}


def replan(capture, learned, given: dict, truth_areas: dict[str, float], options):
    """:func:`room_errors` of ``capture`` planned from ``learned``'s inputs, the photos in
    ``given`` (frame id -> label map) with those layouts instead of the network's.

    A photo given another layout has no network support (votes 1, as the capture's own
    layouts do).
    """
    from griha.pipeline import make_plan

    support = {fid: (np.nan if fid in given else v)
               for fid, v in learned.inputs.layout_support.items()}
    inputs = replace(learned.inputs, layouts={**learned.inputs.layouts, **given}, derived={},
                     layout_support=support)
    return room_errors(make_plan(capture, layout="model", depth="model", doors="none",
                                 options=options, inputs=inputs), truth_areas)


def write_gallery(path: Path, items: list[tuple], width: int = 320) -> Path:
    """A PNG of photos, two a row, each ``(image RGB, true labels, learned labels, caption)``
    with the true layout's lines in red and the learned one's in green."""
    import cv2

    from griha.render.figure import layout_edges

    tiles = []
    for image, true, learned, caption in items:
        img = layout_edges(layout_edges(image, true, (230, 40, 40)), learned, (40, 220, 40))
        h = int(round(img.shape[0] * width / img.shape[1]))
        img = cv2.resize(img, (width, h), interpolation=cv2.INTER_AREA)
        bar = np.full((18, width, 3), 255, np.uint8)
        cv2.putText(bar, caption[:64], (3, 13), cv2.FONT_HERSHEY_SIMPLEX, 0.36, (0, 0, 0), 1,
                    cv2.LINE_AA)
        tiles.append(np.concatenate([bar, img], 0))
    if len(tiles) % 2:
        tiles.append(np.full_like(tiles[-1], 255))
    h = max(t.shape[0] for t in tiles)
    tiles = [np.pad(t, ((0, h - t.shape[0]), (0, 0), (0, 0)), constant_values=255) for t in tiles]
    sheet = np.concatenate([np.concatenate(tiles[i:i + 2], 1) for i in range(0, len(tiles), 2)])
    cv2.imwrite(str(path), sheet[..., ::-1])
    return path


def main(argv: list[str] | None = None) -> int:
    from tqdm import tqdm

    from griha.io import read_capture
    from griha.metrics.plan import polygon_area
    from griha.pipeline import PlanOptions, load_inputs, make_plan, planning_view
    from griha.runrecord import git_commit, write_rows_csv
    from griha.synth.provenance import describe

    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--bench", type=Path, required=True,
                    help="a folder of synthetic captures (<preset>_<seed>_..., as eval/tables.py "
                         "caches them)")
    ap.add_argument("--presets", nargs="+", default=PRESETS)
    ap.add_argument("--limit", type=int, default=30, help="captures per preset")
    ap.add_argument("--min-error", type=float, default=5.0,
                    help="rooms with a larger absolute area error (%%) are examined")
    ap.add_argument("--gallery", type=int, default=8,
                    help="photos in <out>.png: those whose true layout helps their room most, "
                         "each with its true (red) and learned (green) layout lines; 0: none")
    ap.add_argument("--out", type=Path, default=Path("results/photo_blame"))
    args = ap.parse_args(argv)
    t0 = time.time()
    options = PlanOptions()
    rows: list[dict] = []
    # (capture, photo) -> (upright capture, true, learned label map), for the gallery
    pictures: dict[tuple[str, str], tuple] = {}
    folders: list[Path] = []
    summary: dict[str, dict] = {}
    for preset in args.presets:
        caps = sorted(c for c in args.bench.glob(f"{preset}_*") if (c / "capture.json").is_file())
        caps = caps[:args.limit]
        if not caps:
            print(f"eval/photo_blame.py: no {preset} captures in {args.bench}", file=sys.stderr)
            return 2
        folders += caps
        total_err, n_rooms, bad, single, single_err = 0.0, 0, 0, 0, 0.0
        for cap_dir in tqdm(caps, desc=preset):
            capture = read_capture(cap_dir, check_files=False)
            if capture.ground_truth is None:
                raise SystemExit(f"{cap_dir}: no ground_truth.json to score rooms against")
            areas = {r.id: polygon_area(np.asarray(r.polygon))
                     for r in capture.ground_truth.rooms}
            with warnings.catch_warnings():
                warnings.simplefilter("ignore")
                learned = make_plan(capture, layout="model", depth="model", doors="none",
                                    options=options)
                base = room_errors(learned, areas)
                total_err += sum(abs(e) for e in base.values())
                n_rooms += len(base)
                examined = {room: e for room, e in base.items() if abs(e) > args.min_error}
                if not examined:
                    continue  # no true layouts to read
                # the true layouts of the photos as make_plan sees them (upright, downscaled)
                upright = planning_view(capture, options)
                true = load_inputs(upright, layout="oracle", doors="none",
                                   options=options).layouts
                for room, err in examined.items():
                    bad += 1
                    best = abs(err)
                    for f in capture.frames_of(room):
                        if f.id not in true or f.id not in learned.inputs.layouts:
                            continue
                        fixed = {f.id: true[f.id]}
                        alone = {fid: lab for fid, lab in true.items() if fid != f.id}
                        e_fixed = replan(capture, learned, fixed, areas, options).get(room, np.nan)
                        e_alone = replan(capture, learned, alone, areas, options).get(room, np.nan)
                        sup = learned.inputs.layout_support.get(f.id, np.nan)
                        rows.append({"preset": preset, "capture": str(cap_dir), "room": room,
                                     "photo": f.id, "kind": f.kind, "room_error": err,
                                     "fixed_error": e_fixed, "alone_error": e_alone,
                                     "support": sup})
                        if np.isfinite(e_fixed):
                            best = min(best, abs(e_fixed))
                        if args.gallery:
                            pictures[(str(cap_dir), f.id)] = (
                                upright, true[f.id], learned.inputs.layouts[f.id])
                    if best < 0.5 * abs(err):
                        single += 1
                        single_err += abs(err)
        summary[preset] = {"captures": len(caps), "rooms": n_rooms, "bad": bad,
                           "single": single, "share": single_err / total_err if total_err else 0}
    if not rows:
        raise SystemExit(f"eval/photo_blame.py: no room over {args.min_error} % area error")
    args.out.parent.mkdir(parents=True, exist_ok=True)
    write_rows_csv(args.out.with_suffix(".csv"), rows)
    lines = [
        "# Which photo broke a room (the layout network's layouts, photo by photo)", "",
        f"Command: `python eval/photo_blame.py {' '.join(sys.argv[1:] if argv is None else argv)}`"
        "  ",
        f"Commit: `{git_commit()}`; {time.time() - t0:.0f} s. Rooms with more than "
        f"{args.min_error:g} % area error with the network's layouts (depth network, no "
        "doors, default options); each photo given its true layout in turn (fixed) and alone "
        "with the network's among true ones (alone). " + describe(folders), "",
        "A room is one photo's when fixing a single photo brings its error under half of what "
        "it was; share: those rooms' part of the preset's summed absolute room error.", "",
        "| preset | captures | rooms | rooms over the threshold | one photo's | share of the "
        "error |",
        "| --- | ---: | ---: | ---: | ---: | ---: |",
    ]
    for preset, s in summary.items():
        lines.append(f"| {preset} | {s['captures']} | {s['rooms']} | {s['bad']} | {s['single']} "
                     f"| {100 * s['share']:.0f} % |")
    worst = sorted((r for r in rows if np.isfinite(r["fixed_error"])),
                   key=lambda r: abs(r["fixed_error"]) - abs(r["room_error"]))[:15]
    lines += ["", "The photos whose true layout helps their room most:", "",
              "| capture | room | photo | kind | room error % | that photo fixed % | "
              "it alone learned % | support |",
              "| --- | --- | --- | --- | ---: | ---: | ---: | ---: |"]
    for r in worst:
        lines.append(f"| {Path(r['capture']).name} | {r['room']} | {r['photo']} | {r['kind']} "
                     f"| {r['room_error']:+.1f} | {r['fixed_error']:+.1f} | "
                     f"{r['alone_error']:+.1f} | {r['support']:.2f} |")
    if args.gallery:
        shown = worst[:args.gallery]
        items = []
        for r in shown:  # only the photos shown are read
            cap_up, true_lab, learned_lab = pictures[(r["capture"], r["photo"])]
            name = Path(r["capture"]).name.replace("_seeded_noise_default", "")
            items.append((cap_up.load_image(cap_up.frame(r["photo"])), true_lab, learned_lab,
                          f"{name} {r['room']} {r['photo']}: {r['room_error']:+.0f} -> "
                          f"{r['fixed_error']:+.0f} %, support {r['support']:.2f}"))
        write_gallery(args.out.with_suffix(".png"), items)
        lines += ["", f"`{args.out.with_suffix('.png').name}`: the first {len(shown)} of these "
                  "photos, true layout lines red, the network's green."]
    args.out.with_suffix(".md").write_text("\n".join(lines) + "\n")
    print("\n".join(lines))
    return 0


if __name__ == "__main__":
    sys.exit(main())
