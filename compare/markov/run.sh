#!/usr/bin/env bash
# The Markov mixing model against long DEM runs (docs/markov.md): the drum and the
# V-blender (the source paper's mixers, turning vessels) and the flat-blade mixer (a
# fixed vessel with an impeller), each run well past its mixing time with
# "measures": {"markov": {}}, then refitted with `mixdem markov`:
#   full   the default fit (the whole run after the reference time);
#   third  a fit window no longer than a third of the DEM's own time to reach M = 0.8
#          on the same cells (from the reference time), starting at the reference time.
# Writes compare/markov/results.txt (or $OUT) and each fit's markov.json and markov.csv
# under compare/markov/fits/.
#
# Variables: RUNS (run folders; default /tmp/mixdem_markov_runs: reused when a run's
# run.json says "completed"), THREADS (per run, default 2), CASES (default
# "drum v_blender flat_blade"), MIXDEM (default: cargo build --release, then
# ./target/release/mixdem).
# Usage: compare/markov/run.sh   (the DEM runs take about 6, 15 and 25 minutes here on
# one thread each; the refits seconds)
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
root=$(cd "$here/../.." && pwd)
runs=${RUNS:-/tmp/mixdem_markov_runs}
threads=${THREADS:-2}
cases=${CASES:-drum v_blender flat_blade}
out=${OUT:-$here/results.txt}
if [ -z "${MIXDEM:-}" ]; then
  (cd "$root" && cargo build --release --quiet)
  MIXDEM=$root/target/release/mixdem
fi
mkdir -p "$runs" "$here/fits"
# each case's default frame (tests/markov_run.rs checks them), given explicitly so that a
# run recorded by an earlier binary is refitted in the frame the scenario now gets
declare -A frame=([drum]=lab [v_blender]=vessel [flat_blade]=lab)
status() { python3 -c "import json,sys; print(json.load(open(sys.argv[1])).get('status',''))" "$1" 2>/dev/null || true; }
for c in $cases; do
  dir=$runs/${c}_long
  if [ "$(status "$dir/run.json")" != completed ]; then
    echo "running $c (compare/markov/${c}_long.json) ..."
    "$MIXDEM" run "$here/${c}_long.json" --out "$dir" --threads "$threads" --quiet
  fi
  "$MIXDEM" markov "$dir" --frame "${frame[$c]}" --out "$here/fits/${c}_full" > /dev/null 2>&1 || true
  # the cost of predicting an hour of mixing (report.markov.timing.predict_s)
  "$MIXDEM" markov "$dir" --frame "${frame[$c]}" --until 3600 --out "$here/fits/${c}_hour" > /dev/null 2>&1 || true
  # the window: a third of the DEM's own time to M = 0.8 on the full fit's cells
  fit=$(python3 - "$here/fits/${c}_full/markov.json" "$dir/run.json" <<'PY'
import json, sys
m = json.load(open(sys.argv[1]))
t0 = m["fit_window_s"][0]
t = m["mixing_time_dem_s"]
print(f"{t0},{t0 + (t - t0) / 3:.4f}" if t else "")
PY
)
  if [ -n "$fit" ]; then
    "$MIXDEM" markov "$dir" --frame "${frame[$c]}" --fit "$fit" --out "$here/fits/${c}_third" > /dev/null 2>&1 || true
    # a vessel frame needs a window of at least one period: the lab frame on the same window
    if python3 -c "import json,sys; sys.exit(0 if json.load(open(sys.argv[1]))['frame']=='vessel' else 1)" "$here/fits/${c}_full/markov.json"; then
      "$MIXDEM" markov "$dir" --fit "$fit" --frame lab --out "$here/fits/${c}_third_lab" > /dev/null 2>&1 || true
    fi
  fi
done
# keep each fit's report and curve (the cells, transitions and plot are rewritten by any
# refit, and a flat blade's transitions alone are 12 MB)
find "$here/fits" -type f ! -name markov.json ! -name markov.csv -delete
find "$here/fits" -type d -empty -delete
python3 - "$here/fits" "$out" $cases <<'PY'
import json, os, sys
fits, out, cases = sys.argv[1], sys.argv[2], sys.argv[3:]
rows = []
for c in cases:
    for kind in ("full", "third", "third_lab", "hour"):
        p = os.path.join(fits, f"{c}_{kind}", "markov.json")
        if not os.path.exists(p):
            if kind == "third":
                rows.append(f"{c:11s} {kind:9s} no fit (see the fit's error)")
            continue
        m = json.load(open(p))
        if kind == "hour":
            t = m["timing"]
            rows.append(f"{c:11s} {kind:9s} predicting to 3600 s: {t['predict_s']:.3f} s "
                        f"(fit {t['fit_s']:.2f} s, bootstrap {t['bootstrap_s']:.2f} s, checks {t['checks_s']:.2f} s; wall clock)")
            continue
        t0 = m["fit_window_s"][0]
        tp, td = m["mixing_time_predicted_s"], m["mixing_time_dem_s"]
        err = f"{100 * ((tp - t0) / (td - t0) - 1):+6.1f}%" if tp and td else "   n/a"
        ck = "pass" if m["checks"]["chapman_kolmogorov"] and all(x["pass"] for x in m["checks"]["chapman_kolmogorov"]) else ("fail" if m["checks"]["chapman_kolmogorov"] else "n/a")
        f = lambda v: f"{v:7.3f}" if v is not None else "    n/a"
        rows.append(f"{c:11s} {kind:9s} {m['frame']:6s} {m['tau_s']:6.3f} {m['fit_window_s'][0]:5.2f}-{m['fit_window_s'][1]:5.2f} {m['cells']:5d} {f(tp)} {f(td)} {err} {f(m['rms_vs_dem'])} {ck:4s} {len(m['warnings'])}")
head = [
    "# The Markov mixing model against long DEM runs (compare/markov/run.sh)",
    "# t_pred, t_dem: simulated times (s) at which the predicted index and the DEM's index on the same cells reach 0.8;",
    "# error: (t_pred - t_ref)/(t_dem - t_ref) - 1, t_ref the window's start; rms: predicted - DEM over the run;",
    "# ck: Chapman-Kolmogorov test (k = 2..4); warn: warnings in the fit's report",
    f"{'case':11s} {'fit':9s} {'frame':6s} {'tau_s':>6s} {'window_s':>11s} {'cells':>5s} {'t_pred':>7s} {'t_dem':>7s} {'error':>7s} {'rms':>7s} ck   warn",
]
open(out, "w").write("\n".join(head + rows) + "\n")
print("\n".join(head + rows))
PY
