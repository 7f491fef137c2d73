#!/usr/bin/env python3
"""The Table III scenes beside the paper's values: thermal (heat conduction, solidification:
n = 1-10, with the solidification times t_ss, t_es) or isothermal (n = 1-6 and 10), with the fit
xi = M Re^0.2 over n = 1-6 (the paper: M = 0.925) and the least-squares exponent of xi against
Re. Pure Python, calls the `impact` binary (two runs at a time). Re is the one simulated:
rho V d / mu(T_0) with the scene's T_0 and A.

Usage (from the repository root, after `cargo build --release`):
  scripts/impact_table3.py [OUT.csv]                 # thermal, default data/studies/impact-table3-thermal.csv
  scripts/impact_table3.py --isothermal [OUT.csv]    # default data/studies/impact-table3-isothermal.csv
"""
import json, math, os, subprocess, sys

from studylib import run_pairwise, table_lines, write_table

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
BIN = os.environ.get("IMPACT_BIN", os.path.join(ROOT, "target", "release", "impact"))
ISOTHERMAL = "--isothermal" in sys.argv
CASES = [1, 2, 3, 4, 5, 6, 10] if ISOTHERMAL else [1, 2, 3, 4, 5, 6, 7, 8, 9, 10]
COLUMNS = ["n", "d_um", "V_m_s", "T0_K", "A_mPa_s", "Re", "status", "xi", "xi_paper", "xi_rel_diff",
           "t_spread_us", "t_s_paper_us", "t_ss_first_node_us", "t_ss_us", "t_ss_paper_us", "t_es_us", "t_es_paper_us",
           "volume_rel_error", "energy_closure", "heat_closure", "steps", "remeshes", "min_angle_deg", "max_solve_error_estimate", "warnings", "wall_s", "note"]


def run(n):
    scene = os.path.join(ROOT, "data", "scenes", f"impact-table3-n{n}.json")
    spec = json.load(open(scene))
    p = subprocess.run([BIN, "--scene", scene] + (["--isothermal"] if ISOTHERMAL else []),
                       capture_output=True, text=True)
    doc = json.loads(p.stdout.splitlines()[-1])
    ref = spec.get("reference", {})
    xi = doc.get("xi")
    xi_paper = ref.get("xi")
    sheet = doc.get("sheet")
    note = doc.get("failed") or (f"sheet at t = {sheet['t_s']:.3g} s" if sheet else "")
    return {
        "n": n,
        "d_um": spec["diameter_m"] * 1e6,
        "V_m_s": spec["velocity_m_s"],
        "T0_K": spec["uniform_temperature_K"],
        "A_mPa_s": spec.get("viscosity_A_mPa_s", 9.70),
        "Re": doc.get("reynolds"),
        "status": doc.get("status", "failed"),
        "xi": xi,
        "xi_paper": xi_paper,
        "xi_rel_diff": (xi / xi_paper - 1) if xi and xi_paper else None,
        "t_spread_us": doc["t_spread_s"] * 1e6 if doc.get("t_spread_s") else None,
        "t_s_paper_us": ref.get("t_s_us"),
        # the paper's t_ss ("instant of first appearance of solidification": the first node below
        # the solidus) beside the mass-based one (the solid mass grew by 1e-3 of the droplet's)
        "t_ss_first_node_us": doc["t_first_node_solid_s"] * 1e6 if doc.get("t_first_node_solid_s") else None,
        "t_ss_us": doc["t_solid_start_s"] * 1e6 if doc.get("t_solid_start_s") else None,
        "t_ss_paper_us": ref.get("t_ss_us"),
        "t_es_us": doc["t_solid_end_s"] * 1e6 if doc.get("t_solid_end_s") else None,
        "t_es_paper_us": ref.get("t_es_us"),
        "heat_closure": doc.get("heat_budget_closure_rel_error"),
        "volume_rel_error": doc.get("volume_rel_error"),
        "energy_closure": doc.get("energy_budget_closure_rel_error"),
        "steps": doc.get("steps"),
        "remeshes": doc.get("remeshes"),
        "min_angle_deg": doc.get("min_angle_deg"),
        "max_solve_error_estimate": doc.get("max_solve_error_estimate"),
        "warnings": len(doc.get("warnings") or []),
        "wall_s": doc.get("wall_s"),
        "note": note.replace(",", ";"),
    }




def main():
    args = [a for a in sys.argv[1:] if a != "--isothermal"]
    name = "impact-table3-isothermal.csv" if ISOTHERMAL else "impact-table3-thermal.csv"
    out = args[0] if args else os.path.join(ROOT, "data", "studies", name)
    rows = run_pairwise(run, CASES)
    write_table(table_lines(COLUMNS, rows) + fit_lines(rows), out)


def fit_lines(rows):
    """The comment line with the fit ξ = M Re^0.2 over n = 1-6 and the free exponent."""
    fit = [r for r in rows if r["n"] <= 6 and r["xi"] and r["Re"]]
    lines = []
    if len(fit) >= 2:
        m = sum(r["xi"] / r["Re"] ** 0.2 for r in fit) / len(fit)
        x = [math.log(r["Re"]) for r in fit]
        y = [math.log(r["xi"]) for r in fit]
        xm, ym = sum(x) / len(x), sum(y) / len(y)
        slope = sum((a - xm) * (b - ym) for a, b in zip(x, y)) / sum((a - xm) ** 2 for a in x)
        lines.append(f"# fit over n = 1-6: xi = M Re^0.2 with M = {m:.4f} (paper 0.925); "
                     f"least-squares exponent {slope:.3f}")
    return lines


if __name__ == "__main__":
    main()
