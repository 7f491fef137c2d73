#!/usr/bin/env python3
"""Reduced models against the thermal solver on the particles the shipped jet produces.

Particles: zirconia of 20 / 30 / 40 / 50 / 60 µm flown through the default jet
(`flight --diameter-m D --offset-m X`) on paths from the axis to where they arrive barely melted
(the offsets below, picked from a scan `flight --diameter-m D --offset-m 0,0.002,...,0.008` so that
each size spans melted fraction 1 → ~0, with quarter-mm paths where the melted fraction falls
fastest; a path on which the particle arrives solid is left out: nothing spreads), each impact
under both mushy laws (`--mushy-viscosity paper` and `krieger-dougherty`). For each: ξ of
`impact --model fem-thermal --mesh-size-over-d 0.0625` (d/16, as the model grid), and of every
reduced model (`--model madejski | energy-balance | fit | decoupled`, each evaluated even outside
its stated range, which the row records as `*_valid`), with the relative error against the
solver. A few points also run on finer meshes (paper law, MESH_CHECK): the default d/24 to state
the mesh error, and where the d/16 run fails (40 µm at 0 and 2 mm, 60 µm at 2 mm: the remeshed
outline crosses itself under a fragmenting rim); 40 µm at 2 mm also at d/20, its d/16 and d/24
runs disagreeing. The row records the particle's state (melted, liquid and mushy volume
fractions, surface and centre temperature, the volume-mean temperatures of the material above
the solidus and above the liquidus) and Re with the viscosity at each of these temperatures
(`reynolds_surface`, `reynolds_melt`, `reynolds_liquid`; the viscosity evaluated by `impact`
itself, on a uniform particle at that temperature, under the row's law), besides `reynolds`, the
one the result line reports; and whether the solver flagged fragmentation, with the splashed
volume fraction. A solver run is stopped after WALL_LIMIT_S (status `stopped: wall limit`; none
was); none of the particles here is beyond the solver's range Re <= 1500 (the largest, 60 µm on
axis, Re 1090).

Pure Python over the `flight` and `impact` binaries, two solver runs at a time (101 rows in
704 s on two cores shared with other work; the d/24 and d/20 runs of the fragmenting particles
take 110-155 s each, the partly melted ones 1-3 s). `--reduced-only FROM.csv` keeps the solver's
columns of an earlier table and reruns the cheap rest (flight, the reduced models, the Re
variants: about a minute), for when a reduced model's definition or range changed but the solver
did not.

Usage (from the repository root, after `cargo build --release`; binaries from
$CARGO_TARGET_DIR/release if set, else target/release):
  scripts/impact_flight_fed_bounds.py [OUT.csv] [--reduced-only FROM.csv]
      # default data/studies/impact-flight-fed.csv
"""
import json, os, subprocess, sys, time

from studylib import run_pairwise, table_lines, write_table

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
BIN = os.path.join(os.environ.get("CARGO_TARGET_DIR", os.path.join(ROOT, "target")), "release")
FLIGHT, IMPACT = os.path.join(BIN, "flight"), os.path.join(BIN, "impact")
REDUCED = ["madejski", "energy-balance", "fit", "decoupled"]
LAWS = ("paper", "krieger-dougherty")
FINE, DEFAULT_MESH = "0.0625", "0.041667"
WALL_LIMIT_S = 300.0
# path offsets (mm) per diameter (µm): axis → barely melted, from the scan; the quarter-mm paths
# fill the partly melted band between the half-mm ones (melted fraction 0.09-0.3 and 0.55-0.69)
OFFSETS_MM = {
    20: (0.0, 5.0, 6.0, 6.5, 7.0, 7.25, 7.5, 7.75, 8.0),
    30: (0.0, 3.0, 5.0, 6.5, 7.0, 7.25, 7.5, 7.75),
    40: (0.0, 2.0, 3.0, 4.0, 5.0, 6.0, 6.5, 6.75, 7.0, 7.25, 7.5),
    50: (0.0, 2.0, 3.0, 4.0, 5.0, 6.0, 6.25, 6.5, 6.75, 7.0),
    60: (0.0, 2.0, 3.0, 4.0, 5.0, 5.5, 6.0, 6.25),
}
# the points also run on other meshes (paper law): (diameter, offset, mesh size / d); the
# default d/24 for the mesh error, where the d/16 run fails (40 µm at 0 and 2 mm, 60 µm at
# 2 mm: the outline crosses itself under the fragmenting rim) and where the reduced models'
# error is the largest (50 µm at 3 mm); d/20 at 40 µm at 2 mm, whose d/24 run splashes a fifth
# of its volume
MESH_CHECK = ((30, 0.0, DEFAULT_MESH), (40, 5.0, DEFAULT_MESH), (40, 6.5, DEFAULT_MESH), (60, 5.5, DEFAULT_MESH),
              (40, 0.0, DEFAULT_MESH), (40, 2.0, DEFAULT_MESH), (40, 2.0, "0.05"), (60, 2.0, DEFAULT_MESH),
              (50, 3.0, DEFAULT_MESH))

COLUMNS = ["diameter_um", "offset_mm", "law", "mesh_size_over_d", "impact_velocity_m_s", "melted_fraction",
           "liquid_fraction", "mushy_fraction", "surface_K", "centre_K", "melt_mean_K", "liquid_mean_K", "reynolds",
           "reynolds_surface", "reynolds_melt", "reynolds_liquid", "weber", "xi", "xi_bulk", "fragmentation",
           "splashed_volume_fraction", "status", "wall_s"] + [
    f"{m}_{k}" for m in REDUCED for k in ("xi", "error", "valid")]


def last_line(cmd, stdin=None, timeout=None):
    try:
        out = subprocess.run(cmd, input=stdin, capture_output=True, text=True, timeout=timeout)
    except subprocess.TimeoutExpired:
        return {"failed": f"stopped: wall limit {WALL_LIMIT_S:.0f} s"}
    lines = out.stdout.strip().splitlines()
    return json.loads(lines[-1]) if lines else {"failed": out.stderr.strip()}


def profile(d_um, x_mm):
    out = subprocess.run([FLIGHT, "--diameter-m", f"{d_um}e-6", "--offset-m", repr(x_mm * 1e-3)],
                         capture_output=True, text=True, check=True)
    return out.stdout.strip().splitlines()[0]


def volume_means(p):
    """Volume-mean temperatures (K) of the material at or above the solidus and the liquidus
    (midpoint rule over 4000 shells, the profile linear between its nodes, as `impact` reads it)."""
    r, t = p["radius_m"], p["temperature_K"]
    mat = p["material"]
    ts, tl = mat["solidus_K"], mat["liquidus_K"]
    outer, n = 0.5 * p["diameter_m"], 4000
    sums = {"melt": [0.0, 0.0], "liquid": [0.0, 0.0]}
    j = 1
    for k in range(n):
        a, b = k / n, (k + 1) / n
        x = 0.5 * (a + b) * outer
        while j < len(r) - 1 and r[j] <= x:
            j += 1
        w = (x - r[j - 1]) / (r[j] - r[j - 1])
        temp = t[j - 1] + w * (t[j] - t[j - 1])
        dv = b ** 3 - a ** 3
        for key, edge in (("melt", ts), ("liquid", tl)):
            if temp >= edge:
                sums[key][0] += dv * temp
                sums[key][1] += dv
    return tuple(s[0] / s[1] if s[1] > 0 else None for s in (sums["melt"], sums["liquid"]))


def reynolds_at(temp, p, law):
    """Re of this particle with the viscosity `impact` gives at `temp` under `law`."""
    if temp is None:
        return None
    r = last_line([IMPACT, "--uniform-temperature-K", repr(temp), "--diameter-m", repr(p["diameter_m"]),
                   "--velocity-m-s", repr(p["impact_velocity_m_s"]), "--mushy-viscosity", law, "--model", "fit"])
    return r.get("model_reason", {}).get("regime", {}).get("reynolds")


def run(job, fem_rows=None):
    d_um, x_mm, law, mesh = job
    line = profile(d_um, x_mm)
    p = json.loads(line)
    melt_mean, liquid_mean = volume_means(p)
    base = [IMPACT, "--mushy-viscosity", law]
    row = {"diameter_um": d_um, "offset_mm": x_mm, "law": law, "mesh_size_over_d": float(mesh),
           "impact_velocity_m_s": p["impact_velocity_m_s"], "surface_K": p["surface_temperature_K"],
           "centre_K": p["temperature_K"][0], "melt_mean_K": melt_mean, "liquid_mean_K": liquid_mean,
           "reynolds_surface": reynolds_at(p["surface_temperature_K"], p, law),
           "reynolds_melt": reynolds_at(melt_mean, p, law), "reynolds_liquid": reynolds_at(liquid_mean, p, law)}
    if fem_rows is not None:
        fem = fem_rows[(d_um, x_mm, law, float(mesh))]
        row.update({k: fem[k] for k in ("xi", "xi_bulk", "fragmentation", "splashed_volume_fraction", "status",
                                        "wall_s")})
    else:
        started = time.time()
        fem = last_line([*base, "--model", "fem-thermal", "--mesh-size-over-d", mesh], stdin=line, timeout=WALL_LIMIT_S)
        row.update({"xi": fem.get("xi"), "xi_bulk": fem.get("xi_bulk"),
                    "fragmentation": (fem.get("fragmentation") or {}).get("flagged"),
                    "splashed_volume_fraction": (fem.get("splash") or {}).get("volume_fraction"),
                    "status": fem.get("status", "failed: " + str(fem.get("failed", ""))[:120].replace(",", ";")),
                    "wall_s": fem.get("wall_s", round(time.time() - started, 2))})
    xi = float(row["xi"]) if row["xi"] not in (None, "") else None
    for m in REDUCED:
        r = last_line([*base, "--model", m], stdin=line)
        reg = r.get("model_reason", {}).get("regime", {})
        row.setdefault("reynolds", reg.get("reynolds"))
        row.setdefault("weber", reg.get("weber"))
        row.setdefault("melted_fraction", reg.get("melted_fraction"))
        row.setdefault("liquid_fraction", reg.get("liquid_fraction"))
        mx = r.get("xi")
        row[f"{m}_xi"] = mx
        row[f"{m}_error"] = (mx / xi - 1.0) if (mx and xi) else None
        row[f"{m}_valid"] = r.get("model_reason", {}).get("valid")
    row["mushy_fraction"] = row["melted_fraction"] - row["liquid_fraction"]
    print(f"{d_um} um {x_mm} mm {law} d/{1 / float(mesh):.0f}: melted {row['melted_fraction']:.2f} liquid "
          f"{row['liquid_fraction']:.2f} xi {row['xi']} ({row['status']}, {row['wall_s']} s)", file=sys.stderr)
    return row


def jobs():
    """Every point, the likely slowest (fully liquid, large) first so that the workers finish
    together; solid arrivals left out."""
    out = []
    for d_um, offsets in OFFSETS_MM.items():
        for x_mm in offsets:
            p = json.loads(profile(d_um, x_mm))
            if p["melted_fraction"] <= 0.0:
                continue
            for law in LAWS:
                out.append(((d_um, x_mm, law, FINE), p["volume_fraction_above_liquidus"] * d_um))
            for mesh in (m for d, x, m in MESH_CHECK if (d, x) == (d_um, x_mm)):
                # a finer mesh costs about (d/16 / mesh)^2.5 the d/16 run
                cost = (float(FINE) / float(mesh)) ** 2.5
                out.append(((d_um, x_mm, "paper", mesh), p["volume_fraction_above_liquidus"] * d_um * cost))
    out.sort(key=lambda j: -j[1])
    return [j for j, _ in out]


def read_rows(path):
    with open(path) as f:
        lines = [l.strip() for l in f if l.strip() and not l.startswith("#")]
    head = lines[0].split(",")
    rows = [dict(zip(head, l.split(","))) for l in lines[1:]]
    return {(int(r["diameter_um"]), float(r["offset_mm"]), r["law"], float(r["mesh_size_over_d"])): r for r in rows}


def main():
    argv = sys.argv[1:]
    fem_rows = None
    if "--reduced-only" in argv:
        i = argv.index("--reduced-only")
        fem_rows = read_rows(argv[i + 1])
        del argv[i:i + 2]
    out = argv[0] if argv else os.path.join(ROOT, "data", "studies", "impact-flight-fed.csv")
    started = time.time()
    rows = run_pairwise(lambda j: run(j, fem_rows), jobs())
    rows.sort(key=lambda r: (r["diameter_um"], r["offset_mm"], r["law"], -r["mesh_size_over_d"]))
    write_table(table_lines(COLUMNS, rows), out)
    print(f"{len(rows)} rows in {time.time() - started:.0f} s", file=sys.stderr)


if __name__ == "__main__":
    main()
