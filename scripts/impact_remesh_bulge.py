#!/usr/bin/env python3
"""The remeshing threshold on a boundary edge's bulge (`Numerics::remesh_bulge`, flag
`--remesh-bulge`): the distance of its midside node from the chord's midpoint, over the chord.

The angle criterion cannot see a P2 edge whose midside node runs away along the substrate at the
contact line (the vertices stay put, the element's vertex angles stay fine): on stiff, partly
mushy particles it folds until the remesher's outline intersects itself, or the solve loses its
conditioning. This study runs, at each threshold (off = 1e9, 5, 4, 3, 2):
- fluid runs, which must not change (Table III n = 1 and n = 6 isothermal, n = 1 thermal,
  n = 10 isothermal: the highest Re, a detached sheet);
- the stiff 7 mm flight particle (melted 0.358, all of it mushy) under the Krieger-Dougherty law
  at d/24 and d/20, and under the paper's law at the impact speed x 0.995 (off and 3 only: a
  run of ~8 min).
A default would be the largest threshold at which every stiff run finishes and no fluid run
changes. None does (data/studies/impact-remesh-bulge.csv): 3-5 change nothing at all (the K-D
runs still fail: the outline at the contact line crosses itself, or the ill-conditioning guard),
2 lets both K-D runs finish but changes n = 6 by +0.02 % and stops n = 10 (an inverted
element). So the criterion ships off (`Numerics::remesh_bulge = None`).

Usage (from the repository root, after `cargo build --release`; ~30 min on two cores; SPLAT_BIN
=DIR takes the binaries from DIR, e.g. a copy while the tree is rebuilt):
  scripts/impact_remesh_bulge.py [OUT.csv]    # default data/studies/impact-remesh-bulge.csv
"""
import json, os, subprocess, sys

from studylib import run_pairwise, table_lines, write_table

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
BIN = os.environ.get("SPLAT_BIN", os.path.join(ROOT, "target", "release"))
SCENES = os.path.join(ROOT, "data", "scenes")
THRESHOLDS = ["1e9", "5", "4", "3", "2"]
COLUMNS = ["case", "remesh_bulge", "status", "xi", "xi_bulk", "remeshes", "steps", "max_boundary_bulge",
           "min_angle_deg", "wall_s", "failure"]
SEVEN_MM = subprocess.run([os.path.join(BIN, "flight"), "--scene", os.path.join(SCENES, "flight-offset-7mm.json")],
                          capture_output=True, text=True, check=True).stdout
SEVEN_MM_SPEED = json.loads(SEVEN_MM)["impact_velocity_m_s"]
CASES = [
    ("n1 isothermal", None, ["--scene", os.path.join(SCENES, "impact-table3-n1.json"), "--isothermal"]),
    ("n6 isothermal", None, ["--scene", os.path.join(SCENES, "impact-table3-n6.json"), "--isothermal"]),
    ("n1 thermal", None, ["--scene", os.path.join(SCENES, "impact-table3-n1.json")]),
    ("n10 isothermal", None, ["--scene", os.path.join(SCENES, "impact-table3-n10.json"), "--isothermal"]),
    ("7 mm K-D d/24", SEVEN_MM, ["--mushy-viscosity", "krieger-dougherty"]),
    ("7 mm K-D d/20", SEVEN_MM, ["--mushy-viscosity", "krieger-dougherty", "--mesh-size-over-d", repr(1 / 20)]),
    ("7 mm paper V x 0.995", SEVEN_MM, ["--velocity-m-s", repr(SEVEN_MM_SPEED * 0.995)]),
]


def job(item):
    (name, stdin, args), threshold = item
    p = subprocess.run([os.path.join(BIN, "impact")] + args + ["--remesh-bulge", threshold],
                       input=stdin, capture_output=True, text=True)
    doc = json.loads(p.stdout.splitlines()[-1])
    failed = doc.get("failed") or ""
    return {"case": name, "remesh_bulge": threshold, "status": doc.get("status") or "failed",
            "xi": doc.get("xi"), "xi_bulk": doc.get("xi_bulk"), "remeshes": doc.get("remeshes"),
            "steps": doc.get("steps"), "max_boundary_bulge": doc.get("max_boundary_bulge"),
            "min_angle_deg": doc.get("min_angle_deg"), "wall_s": doc.get("wall_s"),
            "failure": str(failed)[:120].replace(",", ";")}


def main():
    rest = [a for a in sys.argv[1:] if not a.startswith("--")]
    out = rest[0] if rest else os.path.join(ROOT, "data", "studies", "impact-remesh-bulge.csv")
    # the long runs first, so that the two workers finish together
    items = [(CASES[-1], t) for t in ("1e9", "3")] + [(case, t) for case in CASES[:-1] for t in THRESHOLDS]
    write_table(table_lines(COLUMNS, run_pairwise(job, items)), out)


if __name__ == "__main__":
    main()
