#!/usr/bin/env python3
"""Table IV (partially melted particles): thermal runs of `impact` at the reference conditions,
under both mushy-viscosity laws, each repeated over the changes a result must not depend on.

Rows (the issue's six):
- `flight-inverse 0.83`, `flight-inverse 0.36`: `flight --scene flight-table4-A.json | impact`,
  the path offset searched so that the particle arrives with melted fraction A (inverse flight);
- `flight 3.5 mm`, `flight 7 mm`: the fixed paths of flight-offset-3.5mm.json / -7mm.json;
- `two-layer 0.83`, `two-layer 0.36`: the paper's structure without the flight stage (molten
  shell at 3400 K over a solid core at 2800 K, impact-table4-two-layer-A.json).

Laws: `paper` (exponential rise to 10^3 Pa s at the solidus) and `krieger-dougherty` (a
suspension of crystals, solid fraction from the enthalpy). Variants: the default mesh d/24, d/20,
d/28, and the impact speed x(1 - 0.005) and x(1 + 0.005). For each row and law the summary gives
the mean of xi and of xi_bulk (the footprint of 99 % of the volume) over the five runs and the
largest deviation from that mean (the issue's test: within +-3 %), with the melted and liquid
fractions, eq. (40) and the paper's values.

Usage (from the repository root, after `cargo build --release`):
  scripts/impact_table4.py [DIR]             # default data/studies: impact-table4.csv (every run)
                                             # and impact-table4-summary.csv (~7 min, 2 cores)
  scripts/impact_table4.py --quick [DIR]     # default variant only (~5 min)
  scripts/impact_table4.py --rows "flight 7 mm,flight-inverse 0.36" [DIR]
                                             # rerun these rows, replace them in DIR's tables
  scripts/impact_table4.py --impact-args "--remesh-bulge 2" [DIR]
                                             # every impact run with these arguments too
  SPLAT_BIN=DIR scripts/impact_table4.py ... # binaries from DIR (a copy, while rebuilding)
  scripts/impact_table4.py --sensitivity OUT # two-layer sensitivity to core / shell temperature
                                             # and the solid viscosity (~3 min)
  scripts/impact_table4.py --rim-jet OUT     # the 36 % particles' outer rim: two-layer under
                                             # Coulomb c_f 0 / 0.2 / 0.4 (Table II) and a 3800 K
                                             # shell; inverse flight at c_f 0.2, both laws (~7 min)
"""
import json, os, statistics, subprocess, sys

from studylib import run_pairwise, table_lines, write_table

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
BIN = os.environ.get("SPLAT_BIN", os.path.join(ROOT, "target", "release"))
SCENES = os.path.join(ROOT, "data", "scenes")
# Table IV: the paper's simulated xi and its decoupled model eq. (40)
PAPER = {1.0: (3.7, 3.7), 0.83: (3.5, 3.4), 0.36: (2.7, 2.5)}
ROWS = [
    ("flight-inverse 0.83", 0.83, "flight-table4-0.83.json", None),
    ("flight-inverse 0.36", 0.36, "flight-table4-0.36.json", None),
    ("flight 3.5 mm", 0.83, "flight-offset-3.5mm.json", None),
    ("flight 7 mm", 0.36, "flight-offset-7mm.json", None),
    ("two-layer 0.83", 0.83, None, "impact-table4-two-layer-0.83.json"),
    ("two-layer 0.36", 0.36, None, "impact-table4-two-layer-0.36.json"),
]
LAWS = ["paper", "krieger-dougherty"]
VARIANTS = [("d/24", []), ("d/20", ["--mesh-size-over-d", repr(1 / 20)]),
            ("d/28", ["--mesh-size-over-d", repr(1 / 28)]), ("V x 0.995", 0.995), ("V x 1.005", 1.005)]
RUN_COLUMNS = ["row", "law", "variant", "melted_fraction", "above_liquidus_fraction", "latent_fraction",
               "offset_mm", "xi", "xi_bulk", "xi_contact", "xi_decoupled", "xi_paper", "xi_decoupled_paper",
               "reynolds_surface", "fragmentation", "splashed_volume_fraction", "core_aspect",
               "t_first_node_solid_ns", "t_solid_start_ns", "t_spread_us", "t_es_us", "wall_s", "status"]
SUMMARY_COLUMNS = ["row", "law", "melted_fraction", "above_liquidus_fraction", "latent_fraction", "runs",
                   "xi_mean", "xi_spread_pct", "xi_bulk_mean", "xi_bulk_spread_pct", "xi_decoupled", "xi_paper",
                   "xi_decoupled_paper", "fragmentation"]

_profiles = {}
# more impact arguments for every run (`--impact-args "--remesh-bulge 2"`)
EXTRA = []


def profile(scene):
    """The flight profile line of a flight scene (one run per scene, reused)."""
    if scene not in _profiles:
        _profiles[scene] = subprocess.run([os.path.join(BIN, "flight"), "--scene", os.path.join(SCENES, scene)],
                                          capture_output=True, text=True, check=True).stdout
    return _profiles[scene]


def impact(flight_scene, impact_scene, args, speed_factor=None):
    """Runs impact on the row's particle with `args`; returns (result line, profile or None)."""
    cmd = [os.path.join(BIN, "impact")]
    stdin, prof = None, None
    if flight_scene:
        stdin = profile(flight_scene)
        prof = json.loads(stdin)
        if speed_factor:
            cmd += ["--velocity-m-s", repr(prof["impact_velocity_m_s"] * speed_factor)]
    else:
        cmd += ["--scene", os.path.join(SCENES, impact_scene)]
        if speed_factor:
            cmd += ["--velocity-m-s", repr(180.0 * speed_factor)]
    p = subprocess.run(cmd + args, input=stdin, capture_output=True, text=True)
    return json.loads(p.stdout.splitlines()[-1]), prof


def record(row, law, variant, paper_a, doc, prof):
    ns = lambda k: doc[k] * 1e9 if doc.get(k) else None
    us = lambda k: doc[k] * 1e6 if doc.get(k) else None
    dec = doc.get("decoupled_model") or {}
    core = doc.get("unmelted_core") or {}
    regime = (doc.get("model_reason") or {}).get("regime") or {}
    return {"row": row, "law": law, "variant": variant,
            "melted_fraction": doc.get("melted_fraction_initial"),
            "above_liquidus_fraction": prof["volume_fraction_above_liquidus"] if prof else regime.get("liquid_fraction"),
            "latent_fraction": prof["liquid_volume_fraction"] if prof else doc.get("melted_fraction_initial"),
            "offset_mm": prof["offset_m"] * 1e3 if prof and prof.get("offset_m") is not None else None,
            "xi": doc.get("xi"), "xi_bulk": doc.get("xi_bulk"), "xi_contact": doc.get("xi_contact"),
            "xi_decoupled": dec.get("xi"), "xi_paper": PAPER[paper_a][0], "xi_decoupled_paper": PAPER[paper_a][1],
            "reynolds_surface": regime.get("reynolds"),
            "fragmentation": (doc.get("fragmentation") or {}).get("flagged"),
            "splashed_volume_fraction": (doc.get("splash") or {}).get("volume_fraction"),
            "core_aspect": core.get("aspect"),
            "t_first_node_solid_ns": ns("t_first_node_solid_s"), "t_solid_start_ns": ns("t_solid_start_s"),
            "t_spread_us": us("t_spread_s"), "t_es_us": us("t_solid_end_s"), "wall_s": doc.get("wall_s"),
            "status": doc.get("status") or ("failed: " + str(doc.get("failed"))).replace(",", ";")}


def table4_job(job):
    row, paper_a, flight_scene, impact_scene, law, variant, extra = job
    args = ["--mushy-viscosity", law] + EXTRA
    speed = None
    if isinstance(extra, float):
        speed = extra
    else:
        args += extra
    doc, prof = impact(flight_scene, impact_scene, args, speed)
    return record(row, law, variant, paper_a, doc, prof)


def spread_pct(values):
    m = statistics.mean(values)
    return m, 100 * max(abs(v - m) for v in values) / m


def summary(rows):
    out = []
    for row, paper_a, _, _ in ROWS:
        for law in LAWS:
            runs = [r for r in rows if r["row"] == row and r["law"] == law]
            ok = [r for r in runs if r["status"] == "spread" and r["xi"] is not None]
            first = runs[0]
            s = {"row": row, "law": law, "melted_fraction": first["melted_fraction"],
                 "above_liquidus_fraction": first["above_liquidus_fraction"],
                 "latent_fraction": first["latent_fraction"], "runs": f"{len(ok)}/{len(runs)}",
                 "xi_decoupled": first["xi_decoupled"], "xi_paper": PAPER[paper_a][0],
                 "xi_decoupled_paper": PAPER[paper_a][1],
                 "fragmentation": any(r["fragmentation"] for r in runs),
                 "xi_mean": None, "xi_spread_pct": None, "xi_bulk_mean": None, "xi_bulk_spread_pct": None}
            if ok:
                s["xi_mean"], s["xi_spread_pct"] = spread_pct([r["xi"] for r in ok])
                s["xi_bulk_mean"], s["xi_bulk_spread_pct"] = spread_pct([r["xi_bulk"] for r in ok])
            out.append(s)
    return out


def sensitivity_job(job):
    a, variant, args = job
    doc, _ = impact(None, f"impact-table4-two-layer-{a}.json", args)
    return record(f"two-layer {a}", "paper", variant, float(a), doc, None)


def rim_jet_job(job):
    row, paper_a, flight_scene, impact_scene, law, variant, args = job
    doc, prof = impact(flight_scene, impact_scene, ["--mushy-viscosity", law] + args)
    return record(row, law, variant, paper_a, doc, prof)


def main():
    argv = sys.argv[1:]
    if "--sensitivity" in argv:
        out = [a for a in argv if not a.startswith("--")][0]
        jobs = []
        for a in ("0.83", "0.36"):
            for t in (2700, 2870):
                jobs.append((a, f"core {t} K", ["--core-temperature-K", str(t)]))
            for t in (3200, 3600):
                jobs.append((a, f"shell {t} K", ["--uniform-temperature-K", str(t)]))
            for mu in (10, 100, 10000):
                jobs.append((a, f"mu_S {mu} Pa s", ["--solid-viscosity-Pa-s", str(mu)]))
        write_table(table_lines(RUN_COLUMNS, run_pairwise(sensitivity_job, jobs)), out)
        return
    if "--rim-jet" in argv:
        out = [a for a in argv if not a.startswith("--")][0]
        # the two-layer 36 % particle over Table II's friction range and a hotter shell (paper
        # law), and the inverse-flight 36 % particle at the paper's c_f = 0.2 under both laws
        two = next(r for r in ROWS if r[0] == "two-layer 0.36")
        inv = next(r for r in ROWS if r[0] == "flight-inverse 0.36")
        jobs = [two + ("paper", f"c_f {cf}", ["--friction", cf]) for cf in ("0", "0.2", "0.4")]
        jobs.append(two + ("paper", "shell 3800 K; c_f 0.2", ["--friction", "0.2", "--uniform-temperature-K", "3800"]))
        jobs += [inv + (law, "c_f 0.2", ["--friction", "0.2"]) for law in LAWS]
        write_table(table_lines(RUN_COLUMNS, run_pairwise(rim_jet_job, jobs)), out)
        return
    quick = "--quick" in argv
    only = None
    if "--rows" in argv:
        # --rows "ROW,ROW": rerun these rows only and replace them in DIR's tables
        k = argv.index("--rows")
        only = argv[k + 1].split(",")
        argv = argv[:k] + argv[k + 2:]
    if "--impact-args" in argv:
        k = argv.index("--impact-args")
        EXTRA.extend(argv[k + 1].split())
        argv = argv[:k] + argv[k + 2:]
    rest = [a for a in argv if not a.startswith("--")]
    out_dir = rest[0] if rest else os.path.join(ROOT, "data", "studies")
    for _, _, fs, _ in ROWS:
        if fs:
            profile(fs)
    jobs = [(row, a, fs, isc, law, name, extra)
            for row, a, fs, isc in ROWS for law in LAWS
            for name, extra in (VARIANTS[:1] if quick else VARIANTS)
            if only is None or row in only]
    rows = run_pairwise(table4_job, jobs)
    suffix = "-quick" if quick else ""
    if only is not None:
        import csv
        old = list(csv.DictReader(open(os.path.join(out_dir, f"impact-table4{suffix}.csv"))))
        fresh = {(r["row"], r["law"], r["variant"]): r for r in rows}
        rows = [fresh.get((r["row"], r["law"], r["variant"]), r) for r in old]
        for r in rows:  # the kept rows come back as text: numbers again for the summary
            for c in ("xi", "xi_bulk"):
                r[c] = float(r[c]) if r[c] not in ("", None) and not isinstance(r[c], float) else (r[c] or None)
            r["fragmentation"] = r["fragmentation"] in (True, "True")
    write_table(table_lines(RUN_COLUMNS, rows), os.path.join(out_dir, f"impact-table4{suffix}.csv"))
    write_table(table_lines(SUMMARY_COLUMNS, summary(rows)), os.path.join(out_dir, f"impact-table4-summary{suffix}.csv"))


if __name__ == "__main__":
    main()
