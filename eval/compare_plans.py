"""Compare two runs of ``eval/model_plans.py`` capture by capture: paired differences per preset.

    python eval/compare_plans.py BASE.csv CAND.csv [--metric area_mape] [--variant default]
        [--cand-variant NAME] [--out results/compare_plans]

Pairs the rows of the two CSV files (``eval/model_plans.py``'s ``<out>.csv``) by preset and
capture for one variant of each, and writes per preset the two means, the mean difference
(candidate - baseline) with its standard error and 95 % t interval, and how many captures
got better or worse (:func:`griha.metrics.plan.paired_difference`). A difference whose interval
holds 0 is not one that these captures can tell from a rerun. Writes ``<out>.csv`` and
``<out>.md`` and prints the table; refuses to overwrite either file.
"""

from __future__ import annotations

import argparse
import csv
import sys
from pathlib import Path

PRESETS = ("classrooms", "offices", "labs")
COLUMNS = ("preset", "captures", "base", "base_sd", "cand", "diff", "se", "ci95_low",
           "ci95_high", "better", "worse")


def load_rows(path: Path, variant: str, metric: str) -> dict[tuple[str, str], float]:
    """``{(preset, capture): value}`` of one variant's rows of a model_plans CSV.

    Raises:
        SystemExit: with a message naming the file and the field, when the file is missing, a
            column is missing, a value is not a number, a capture repeats, or no row has the
            variant.
    """
    if not path.is_file():
        raise SystemExit(f"{path}: no such file")
    with open(path, newline="") as fh:
        reader = csv.DictReader(fh)
        missing = [c for c in ("preset", "variant", "capture", metric)
                   if c not in (reader.fieldnames or [])]
        if missing:
            raise SystemExit(f"{path}: missing column(s) {', '.join(missing)}")
        out: dict[tuple[str, str], float] = {}
        for line, row in enumerate(reader, start=2):
            if row["variant"] != variant:
                continue
            key = (row["preset"], row["capture"])
            if key in out:
                raise SystemExit(f"{path}, line {line}: capture {key[1]!r} of {key[0]} twice "
                                 f"for variant {variant!r}")
            try:
                out[key] = float(row[metric])
            except ValueError:
                raise SystemExit(f"{path}, line {line}: {metric} {row[metric]!r} is not a "
                                 "number") from None
    if not out:
        raise SystemExit(f"{path}: no rows of variant {variant!r}")
    return out


def compare(base: dict, cand: dict) -> list[dict]:
    """One row (:data:`COLUMNS`) per preset present in both, in :data:`PRESETS` order first."""
    from griha.metrics.plan import paired_difference

    presets = sorted({p for p, _ in base} & {p for p, _ in cand},
                     key=lambda p: (PRESETS.index(p) if p in PRESETS else len(PRESETS), p))
    rows = []
    for preset in presets:
        keys = sorted(k for k in base if k[0] == preset and k in cand)
        if not keys:
            continue
        d = paired_difference([base[k] for k in keys], [cand[k] for k in keys])
        rows.append({"preset": preset, "captures": d.n, "base": d.base_mean,
                     "base_sd": d.base_sd, "cand": d.cand_mean, "diff": d.diff_mean,
                     "se": d.diff_se,
                     "ci95_low": d.ci95[0], "ci95_high": d.ci95[1], "better": d.better,
                     "worse": d.worse})
    return rows


def _markdown(rows: list[dict], args: argparse.Namespace, unpaired: int) -> str:
    cand_variant = args.cand_variant or args.variant
    lines = [
        "# Paired comparison of two plan runs",
        "",
        f"Command: `python eval/compare_plans.py {args.base} {args.cand} --metric {args.metric} "
        f"--variant {args.variant}"
        + (f" --cand-variant {args.cand_variant}" if args.cand_variant else "")
        + f" --out {args.out}`  ",
        f"Baseline: `{args.base}` (variant `{args.variant}`); candidate: `{args.cand}` (variant "
        f"`{cand_variant}`); metric `{args.metric}`, per capture, paired by preset and capture "
        f"({unpaired} captures in only one file left out).",
        "",
        "baseline s.d.: the baseline's sample standard deviation over the captures (how much "
        "they differ among themselves); diff: candidate - baseline, mean over the paired "
        "captures, with its standard error and 95 % t interval; better / worse: captures where "
        "the candidate's value is lower / higher.",
        "",
        "| preset | captures | baseline | baseline s.d. | candidate | diff | s.e. | 95 % interval "
        "| better | worse |",
        "| --- | ---: | ---: | ---: | ---: | ---: | ---: | --- | ---: | ---: |",
    ]
    for r in rows:
        lines.append(f"| {r['preset']} | {r['captures']} | {r['base']:.2f} | "
                     f"{r['base_sd']:.2f} | {r['cand']:.2f} | "
                     f"{r['diff']:+.2f} | {r['se']:.2f} | {r['ci95_low']:+.2f} .. "
                     f"{r['ci95_high']:+.2f} | {r['better']} | {r['worse']} |")
    return "\n".join(lines) + "\n"


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("base", type=Path, help="baseline model_plans CSV")
    ap.add_argument("cand", type=Path, help="candidate model_plans CSV")
    ap.add_argument("--metric", default="area_mape", help="column to compare")
    ap.add_argument("--variant", default="default", help="variant of the baseline's rows")
    ap.add_argument("--cand-variant", default=None,
                    help="variant of the candidate's rows (default: --variant)")
    ap.add_argument("--out", type=Path, default=Path("results/compare_plans"))
    args = ap.parse_args(argv)
    base = load_rows(args.base, args.variant, args.metric)
    cand = load_rows(args.cand, args.cand_variant or args.variant, args.metric)
    rows = compare(base, cand)
    if not rows:
        raise SystemExit(f"{args.base} and {args.cand}: no capture in both")
    unpaired = len(set(base) ^ set(cand))
    csv_path, md_path = args.out.with_suffix(".csv"), args.out.with_suffix(".md")
    for p in (csv_path, md_path):
        if p.exists():
            raise SystemExit(f"{p} exists; remove it or choose another --out")
    args.out.parent.mkdir(parents=True, exist_ok=True)
    with open(csv_path, "w", newline="") as fh:
        w = csv.DictWriter(fh, fieldnames=COLUMNS)
        w.writeheader()
        w.writerows(rows)
    md = _markdown(rows, args, unpaired)
    md_path.write_text(md)
    print(md, end="")
    print(f"wrote {csv_path} and {md_path}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
