#!/usr/bin/env bash
# How the Markov model's error depends on the lag: each long run of compare/markov/run.sh
# refitted at several lags (tau_s), on the whole run and on a third of the DEM's own time
# to M = 0.8 (the windows of results.txt), with the default cells. Writes
# compare/markov/lags.txt (or $OUT). Needs the runs of run.sh in $RUNS (default
# /tmp/mixdem_markov_runs); seconds a refit (the flat blade's: half a minute).
# Usage: compare/markov/lags.sh
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
root=$(cd "$here/../.." && pwd)
runs=${RUNS:-/tmp/mixdem_markov_runs}
out=${OUT:-$here/lags.txt}
(cd "$root" && cargo build --release --quiet)
mixdem=$root/target/release/mixdem
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
{
  echo "# The Markov model's error against the lag (compare/markov/lags.sh); columns as in results.txt"
  printf '%-11s %-18s %7s %5s %7s %7s %8s %7s\n' case window_s tau_s cells t_pred t_dem error rms
  # case, frame, windows, lags
  while read -r c frame windows lags; do
    windows=${windows//|/ }
    for w in $windows; do
      for tau in $lags; do
        "$mixdem" markov "$runs/${c}_long" --frame "$frame" --fit "$w" --tau "$tau" --out "$tmp/f" > /dev/null 2>&1 || { printf '%-11s %-18s %7s  (no fit: the window holds no move of this lag)\n' "$c" "$w" "$tau"; continue; }
        python3 - "$tmp/f/markov.json" "$c" "$w" <<'PY'
import json, sys
m = json.load(open(sys.argv[1]))
t0 = m["fit_window_s"][0]
tp, td = m["mixing_time_predicted_s"], m["mixing_time_dem_s"]
err = f"{((tp - t0) / (td - t0) - 1) * 100:+.1f}%" if tp and td else "n/a"
rms = f"{m['rms_vs_dem']:.3f}" if m["rms_vs_dem"] is not None else "n/a"
f = lambda x: f"{x:.3f}" if x else "n/a"
print(f"{sys.argv[2]:<11} {sys.argv[3]:<18} {m['tau_s']:7.3f} {m['cells']:5d} {f(tp):>7} {f(td):>7} {err:>8} {rms:>7}")
PY
      done
    done
  done <<'CASES'
drum lab 0.5,6.5|0.5,1.31 0.16 0.32 0.64 1.28 2.0
flat_blade lab 0.3,4.3|0.3,1.15 0.16 0.5 1.0 2.0
CASES
} > "$out.tmp"
mv "$out.tmp" "$out"
cat "$out"
