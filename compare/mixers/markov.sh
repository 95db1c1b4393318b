#!/usr/bin/env bash
# The Markov model's predicted mixing time for shipped mixers: each scenario run as
# shipped plus "measures": {"markov": {}} into $RUNS/NAME (default
# /tmp/mixdem_mixers_markov; a run whose run.json says "completed" is reused), then
# compare/mixers/summarize.py over them writes compare/mixers/summary_markov.csv (the
# summary's columns and the model's: predicted mixing time, its band, the DEM's on the
# same cells, the checks).
# Usage: compare/mixers/markov.sh [NAME ...]   (default: all seven; THREADS=2)
set -euo pipefail
cd "$(dirname "$0")/../.."
cargo build --release --quiet
runs=${RUNS:-/tmp/mixdem_mixers_markov}
mkdir -p "$runs"
names=("$@")
[ ${#names[@]} -gt 0 ] || names=(drum mill mill_tetra ribbon flat_blade v_blender double_cone)
for f in "${names[@]}"; do
  dir=$runs/$f
  if python3 -c "import json,sys; sys.exit(0 if json.load(open(sys.argv[1]))['status']=='completed' else 1)" "$dir/run.json" 2>/dev/null; then
    continue
  fi
  python3 -c "
import json, sys
s = json.load(open('scenarios/$f.json'))
s.setdefault('measures', {})['markov'] = {}
json.dump(s, open('$runs/$f.json', 'w'), indent=1)"
  ./target/release/mixdem run "$runs/$f.json" --out "$dir" --quiet --threads "${THREADS:-2}"
done
# refit from each run's track with this binary (markov.json beside run.json), so that runs
# made by an earlier build are reported as the model now fits them
for f in "${names[@]}"; do
  ./target/release/mixdem markov "$runs/$f" > /dev/null 2>&1 || true
done
python3 compare/mixers/summarize.py "${names[@]/#/$runs/}" > compare/mixers/summary_markov.csv
cat compare/mixers/summary_markov.csv
