#!/usr/bin/env bash
# Cost of clumps: the tumbling mill with 4,096 spheres of 8 mm (scenarios/mill.json)
# against the same mill with 1,024 tetrahedral clumps of four 8 mm spheres
# (scenarios/mill_tetra.json), each run for its settling phase and 0.3 s of turning,
# ROUNDS interleaved rounds (default 3), Rapier backend, all cores. Prints µs per
# sphere-step (wall time over steps × spheres) of every run and the medians; results
# in compare/bench/clumps_vs_spheres.txt.
set -euo pipefail
cd "$(dirname "$0")/../.."
rounds=${ROUNDS:-3}
cargo build --release --quiet
out=$(mktemp -d)
for r in $(seq 1 "$rounds"); do
  for s in mill mill_tetra; do
    ./target/release/mixdem run "scenarios/$s.json" --duration 0.3 --quiet --out "$out/$s-$r"
    python3 - "$out/$s-$r/run.json" "$s" <<'PY'
import json, sys
j = json.load(open(sys.argv[1]))
def find(o, k):
    if isinstance(o, dict):
        if k in o: return o[k]
        for v in o.values():
            f = find(v, k)
            if f is not None: return f
    return None
steps, wall = find(j, "steps"), find(j, "wall_s")
print(f"{sys.argv[2]} {1e6 * wall / (steps * 4096):.4f} us/sphere-step ({steps} steps, {wall:.1f} s)")
PY
  done
done | tee "$out/lines.txt"
python3 - "$out/lines.txt" <<'PY'
import statistics, sys
v = {}
for line in open(sys.argv[1]):
    name, us = line.split()[:2]
    v.setdefault(name, []).append(float(us))
m = {k: statistics.median(x) for k, x in v.items()}
for k, x in m.items():
    print(f"median {k}: {x:.4f} us/sphere-step")
print(f"clumps / spheres: {m['mill_tetra'] / m['mill']:.2f}")
PY
rm -rf "$out"
