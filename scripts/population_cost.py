#!/usr/bin/env python3
"""Cost of a population against the impact tolerance of `auto`.

The shipped powder (`data/populations/zro2-20-60um.json`) at N particles, run by
`pipeline population` (all cores) at each impact tolerance below, from an empty output
directory each time, the subsample check off (it is a fixed cost, timed apart in the row
`check`). Per tolerance: the wall time of the particles (summary.json `wall_s`), the particles
each impact model took, the median ξ and how many particles ran outside a stated range. The
`check` row is the default tolerance's population again with the default subsample, its
`check` wall time and verdict.

Usage (from the repository root, after `cargo build --release`; binaries from
$CARGO_TARGET_DIR/release if set, else target/release):
  scripts/population_cost.py [N] [OUT.csv]      # default 2000, data/studies/population-cost.csv
"""
import json, os, shutil, subprocess, sys, tempfile

from studylib import table_lines, write_table

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
BIN = os.path.join(os.environ.get("CARGO_TARGET_DIR", os.path.join(ROOT, "target")), "release")
PIPELINE = os.path.join(BIN, "pipeline")
POWDER = os.path.join(ROOT, "data", "populations", "zro2-20-60um.json")
TOLERANCES = (0.01, 0.05, 0.1, 0.25, 0.5)
MODELS = ("madejski", "energy-balance", "fit", "decoupled", "fem-isothermal", "fem-thermal", "none")
COLUMNS = ["tolerance", "particles", "subsample", "wall_s", "wall_s_per_particle", "check_wall_s", "xi_p50",
           "outside_stated_range", "failed", "check"] + [f"n_{m}" for m in MODELS]


def run(n, tolerance, subsample, work):
    with open(POWDER) as f:
        pop = json.load(f)
    pop["particles"] = n
    pop["tolerance"]["impact"] = tolerance
    pop["check"]["subsample"] = subsample
    path = os.path.join(work, f"pop-{tolerance}-{subsample}.json")
    with open(path, "w") as f:
        json.dump(pop, f)
    out = os.path.join(work, f"out-{tolerance}-{subsample}")
    shutil.rmtree(out, ignore_errors=True)
    r = subprocess.run([PIPELINE, "population", path, "--out", out, "--quiet"], capture_output=True, text=True)
    if r.returncode not in (0, 3):
        sys.exit(f"pipeline population failed ({r.returncode}): {r.stderr}")
    with open(os.path.join(out, "summary.json")) as f:
        s = json.load(f)
    row = {"tolerance": tolerance, "particles": n, "subsample": subsample,
           "wall_s": s["wall_s"]["particles_this_run"],
           "wall_s_per_particle": s["wall_s"]["particles_this_run"] / n,
           "check_wall_s": s["wall_s"]["check"], "xi_p50": s["xi"]["values"].get("p50"),
           "outside_stated_range": s["models"]["outside_stated_range"], "failed": s["failures"]["count"],
           "check": (s["check"] or {}).get("message", "").replace(",", ";")}
    for m in MODELS:
        row[f"n_{m}"] = s["models"]["impact"].get(m, 0)
    print(f"tolerance {tolerance}: {row['wall_s']:.1f} s, {s['models']['impact']}", file=sys.stderr)
    return row


def main():
    n = int(sys.argv[1]) if len(sys.argv) > 1 else 2000
    out = sys.argv[2] if len(sys.argv) > 2 else os.path.join(ROOT, "data", "studies", "population-cost.csv")
    work = tempfile.mkdtemp(prefix="population-cost-")
    rows = [run(n, t, 0, work) for t in TOLERANCES]
    with open(POWDER) as f:
        default = json.load(f)
    rows.append(run(n, default["tolerance"]["impact"], default["check"]["subsample"], work))
    write_table(table_lines(COLUMNS, rows), out)
    shutil.rmtree(work, ignore_errors=True)


if __name__ == "__main__":
    main()
