#!/usr/bin/env python3
"""Cost of a population against the impact tolerance of `auto`, on one emulator grid.

The shipped powder (`data/populations/zro2-20-60um.json`) at N particles, the check off, run by
`pipeline population` (all cores) at each impact tolerance below into a fresh directory that
starts from GRID, the `emulator.json` of an earlier run of the same powder (any N, any
tolerance: the grid does not depend on them, `Population::grid_identity`). So each point times
what the tolerance changes: which cells are trusted and how many particles fall back to a
solver run. The grid's own cost (94 solver runs) is the earlier run's `wall_s.emulator_this_run`.
Per tolerance: wall time, cells trusted, particles per impact model, unpredicted.

Usage (from the repository root, after `cargo build --release`; binaries from
$CARGO_TARGET_DIR/release if set, else target/release):
  scripts/population_cost.py GRID [N] [OUT.csv]    # default 1000, data/studies/population-cost.csv
"""
import json, os, shutil, subprocess, sys, tempfile

from studylib import table_lines, write_table

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
BIN = os.path.join(os.environ.get("CARGO_TARGET_DIR", os.path.join(ROOT, "target")), "release")
PIPELINE = os.path.join(BIN, "pipeline")
POWDER = os.path.join(ROOT, "data", "populations", "zro2-20-60um.json")
TOLERANCES = (0.5, 0.25, 0.2, 0.15, 0.12, 0.1)
MODELS = ("emulator", "fem-thermal", "decoupled", "fit", "none")
COLUMNS = ["tolerance", "particles", "wall_s", "cells_trusted", "cells", "unpredicted", "xi_p50"] + [
    f"n_{m}" for m in MODELS]


def run(grid, n, tolerance, work):
    with open(POWDER) as f:
        pop = json.load(f)
    pop["particles"] = n
    pop["tolerance"]["impact"] = tolerance
    pop["check"]["subsample"] = 0
    path = os.path.join(work, f"pop-{tolerance}.json")
    with open(path, "w") as f:
        json.dump(pop, f)
    out = os.path.join(work, f"out-{tolerance}")
    os.makedirs(out)
    shutil.copy(grid, os.path.join(out, "emulator.json"))
    r = subprocess.run([PIPELINE, "population", path, "--out", out, "--quiet"], capture_output=True, text=True)
    if r.returncode not in (0, 3):
        sys.exit(f"pipeline population failed ({r.returncode}): {r.stderr}")
    with open(os.path.join(out, "summary.json")) as f:
        s = json.load(f)
    if s["emulator"]["solver_runs"] == 0:
        sys.exit(f"{grid} is not this powder's grid: {s['emulator']}")
    row = {"tolerance": tolerance, "particles": n, "wall_s": s["wall_s"]["particles_this_run"],
           "cells_trusted": s["emulator"]["cells_trusted"], "cells": s["emulator"]["cells"],
           "unpredicted": s["failures"]["count"], "xi_p50": s["xi"]["values"].get("p50")}
    for m in MODELS:
        row[f"n_{m}"] = s["models"]["impact"].get(m, 0)
    print(f"tolerance {tolerance}: {row['wall_s']:.1f} s, {s['models']['impact']}", file=sys.stderr)
    return row


def main():
    grid = sys.argv[1]
    n = int(sys.argv[2]) if len(sys.argv) > 2 else 1000
    out = sys.argv[3] if len(sys.argv) > 3 else os.path.join(ROOT, "data", "studies", "population-cost.csv")
    work = tempfile.mkdtemp(prefix="population-cost-")
    rows = []
    for t in TOLERANCES:
        rows.append(run(grid, n, t, work))
        write_table(table_lines(COLUMNS, rows), out)
    shutil.rmtree(work, ignore_errors=True)


if __name__ == "__main__":
    main()
