#!/usr/bin/env python3
"""Turn a LIGGGHTS silo log into a run folder `mixdem beverloo` reads.

usage: liggghts_summary.py LOG SCENARIO DT_S OUT_DIR

The thermo lines (step atoms ke c_rke) give the grains left; the grains dropped below the
box's bottom (the sink) are N0 - atoms, each of the scenario's mono grain mass. Writes
OUT_DIR/summary.csv (t_s, removed, removed_kg) and OUT_DIR/run.json (scenario, backend).
"""
import json, math, os, re, sys

log, scenario, dt, out = sys.argv[1], sys.argv[2], float(sys.argv[3]), sys.argv[4]
sc = json.load(open(scenario))
src = sc["grains"][0]
d = src["size"]["mono"]["diameter_m"]
rho = next(m for m in sc["materials"] if m["name"] == src["material"])["density_kg_m3"]
mass = rho * math.pi / 6.0 * d ** 3
rows, n0 = [], None
for line in open(log):
    m = re.match(r"^\s*(\d+)\s+(\d+)\s+\S+\s+\S+\s*$", line)
    if not m:
        continue
    step, atoms = int(m.group(1)), int(m.group(2))
    n0 = atoms if n0 is None else n0
    rows.append((step * dt, n0 - atoms))
os.makedirs(out, exist_ok=True)
with open(os.path.join(out, "summary.csv"), "w") as f:
    f.write("t_s,removed,removed_kg\n")
    seen = set()
    for t, r in rows:
        if t in seen:  # a run's first line repeats the previous run's last
            continue
        seen.add(t)
        f.write(f"{t:.9e},{r},{r * mass:.9e}\n")
json.dump({"scenario": scenario, "backend": "liggghts"},
          open(os.path.join(out, "run.json"), "w"))
