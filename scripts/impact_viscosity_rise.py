#!/usr/bin/env python3
"""Size of the viscosity rise between the liquidus and the solidus (the solid value mu_S reached
at T_S, `impact --solid-viscosity-Pa-s`), thermal runs of: Table III n = 1 (uniform 3400 K, fully
molten) and the 36 %-melted 7 mm flight profile of Table IV (its shell, 2880-2931 K, lies inside
the mushy band). Pure Python, calls the `flight` and `impact` binaries (two runs at a time).

Usage (from the repository root, after `cargo build --release`):
  scripts/impact_viscosity_rise.py [OUT.csv]      # default data/studies/impact-viscosity-rise.csv
"""
import json, os, subprocess, sys

from studylib import run_pairwise, table_lines, write_table

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
BIN = os.path.join(ROOT, "target", "release")
SOLID = [0.1, 1.0, 10.0, 100.0, 1000.0, 10000.0]
COLUMNS = ["case", "solid_viscosity_Pa_s", "status", "xi", "xi_paper", "t_spread_us", "t_es_us", "wall_s", "note"]


def run(job):
    case, mu, profile = job
    cmd = [os.path.join(BIN, "impact"), "--solid-viscosity-Pa-s", str(mu)]
    if profile is None:
        cmd += ["--uniform-temperature-K", "3400"]
    p = subprocess.run(cmd, input=profile, capture_output=True, text=True)
    doc = json.loads(p.stdout.splitlines()[-1])
    us = lambda k: doc[k] * 1e6 if doc.get(k) else None
    return {"case": case, "solid_viscosity_Pa_s": mu, "status": doc.get("status", "failed"), "xi": doc.get("xi"),
            "xi_paper": 3.24 if profile is None else 2.7, "t_spread_us": us("t_spread_s"), "t_es_us": us("t_solid_end_s"),
            "wall_s": doc.get("wall_s"), "note": (doc.get("failed") or "").replace(",", ";")}




def main():
    out = sys.argv[1] if len(sys.argv) > 1 else os.path.join(ROOT, "data", "studies", "impact-viscosity-rise.csv")
    scene = os.path.join(ROOT, "data", "scenes", "flight-offset-7mm.json")
    profile = subprocess.run([os.path.join(BIN, "flight"), "--scene", scene], capture_output=True, text=True, check=True).stdout
    jobs = [("table3-n1", mu, None) for mu in SOLID] + [("table4-offset-7mm", mu, profile) for mu in SOLID]
    rows = run_pairwise(run, jobs)
    lines = table_lines(COLUMNS, rows)
    write_table(lines, out)


if __name__ == "__main__":
    main()
