#!/usr/bin/env python3
"""Effect of the substrate's tangential condition on the reference impact (n = 1 of Table III,
isothermal at 3400 K, default numerics): Coulomb coefficients c_f of the paper's range and beyond,
and the no-slip default. Pure Python, calls the `impact` binary (two runs at a time).

Usage (from the repository root, after `cargo build --release`):
  scripts/impact_friction_scan.py [OUT.csv]      # default data/studies/impact-friction.csv
Each row: wall condition, status (spread | lamella-sheet | failed), xi at the end of spreading,
the sheet's time, root and tip (2 r / d), its tip speed against the Taylor-Culick speed, volume
error, energy-budget closure, friction work (fraction of the initial kinetic energy), steps,
remeshes, wall time (s), and the failure message if any.
"""
import json, os, subprocess, sys

from studylib import run_pairwise, table_lines, write_table

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
BIN = os.environ.get("IMPACT_BIN", os.path.join(ROOT, "target", "release", "impact"))
WALLS = ["0", "0.2", "0.4", "1", "3", "10", "no-slip"]
COLUMNS = ["wall", "status", "xi", "sheet_t_s", "sheet_xi_root", "sheet_xi_tip", "sheet_tip_speed_m_s",
           "taylor_culick_m_s", "volume_rel_error", "energy_closure", "friction_rel", "steps", "remeshes",
           "wall_s", "failure"]


def run(wall):
    cmd = [BIN, "--uniform-temperature-K", "3400", "--isothermal", "--friction", wall]
    p = subprocess.run(cmd, capture_output=True, text=True, timeout=1800)
    doc = json.loads(p.stdout.splitlines()[-1])
    sheet = doc.get("sheet") or {}
    budget = doc.get("energy_budget") or {}
    row = {
        "wall": wall,
        "status": doc.get("status", "failed"),
        "xi": doc.get("xi"),
        "sheet_t_s": sheet.get("t_s"),
        "sheet_xi_root": sheet.get("xi_root"),
        "sheet_xi_tip": sheet.get("xi_tip"),
        "sheet_tip_speed_m_s": sheet.get("tip_speed_m_s"),
        "taylor_culick_m_s": sheet.get("taylor_culick_m_s"),
        "volume_rel_error": doc.get("volume_rel_error"),
        "energy_closure": doc.get("energy_budget_closure_rel_error"),
        "friction_rel": budget["friction_J"] / budget["initial_kinetic_J"] if budget else None,
        "steps": doc.get("steps"),
        "remeshes": doc.get("remeshes"),
        "wall_s": doc.get("wall_s"),
        "failure": (doc.get("failed") or "").replace(",", ";"),
    }
    return row




def main():
    out = sys.argv[1] if len(sys.argv) > 1 else os.path.join(ROOT, "data", "studies", "impact-friction.csv")
    rows = run_pairwise(run, WALLS)
    lines = table_lines(COLUMNS, rows)
    write_table(lines, out)


if __name__ == "__main__":
    main()
