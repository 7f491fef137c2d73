#!/usr/bin/env python3
"""Table III (thermal, n = 1-10) and the six Table IV cases in one pool on the machine's two
cores, the longest runs first so that neither core idles at the end: the paper's reference
results in one command. Writes the two tables of `impact_table3.py` and `impact_table4.py
--cases` and prints the wall time.

Usage (from the repository root, after `cargo build --release`):
  scripts/impact_paper_tables.py [OUT_DIR]      # default data/studies (impact-table3-thermal.csv,
                                                 # impact-table4-cases.csv)
"""
import concurrent.futures, os, sys, time

import impact_table3 as t3
import impact_table4 as t4
from studylib import table_lines, write_table

# longest first: n = 10 (A = 0.97, ~75 s), then the particles whose cores take 150-280 µs to
# freeze, then the rest
FIRST = {("t3", 10), ("t4", "flight 3.5 mm"), ("t4", "flight-inverse 0.83"), ("t4", "two-layer 0.36"),
         ("t4", "two-layer 0.83"), ("t4", "flight 7 mm")}


def main():
    out = sys.argv[1] if len(sys.argv) > 1 else os.path.join(t3.ROOT, "data", "studies")
    # the six Table IV rows at the defaults (paper law, d/24)
    t4_jobs = [(row, a, fs, isc, "paper", "d/24", []) for row, a, fs, isc in t4.ROWS]
    jobs = [("t3", n, n) for n in t3.CASES] + [("t4", j[0], j) for j in t4_jobs]
    order = sorted(range(len(jobs)), key=lambda k: (jobs[k][0], jobs[k][1]) not in FIRST)
    start = time.monotonic()
    with concurrent.futures.ThreadPoolExecutor(max_workers=2) as pool:
        futures = {k: pool.submit(t3.run if jobs[k][0] == "t3" else t4.table4_job, jobs[k][2]) for k in order}
        results = [futures[k].result() for k in range(len(jobs))]
    wall = time.monotonic() - start
    rows3 = [r for (kind, _, _), r in zip(jobs, results) if kind == "t3"]
    rows4 = [r for (kind, _, _), r in zip(jobs, results) if kind == "t4"]
    write_table(table_lines(t3.COLUMNS, rows3) + t3.fit_lines(rows3),
                os.path.join(out, "impact-table3-thermal.csv"))
    write_table(table_lines(t4.RUN_COLUMNS, rows4), os.path.join(out, "impact-table4-cases.csv"))
    print(f"# Table III (n = 1-10) and Table IV (6 cases): {wall:.0f} s wall on two workers")


if __name__ == "__main__":
    main()
