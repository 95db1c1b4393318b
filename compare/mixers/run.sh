#!/usr/bin/env bash
# Run the seven mixer scenarios with their default settings into compare/mixers/runs/NAME,
# summarise them (summary.csv) and put a small picture of each (the snapshot three quarters
# through the run, scaled to 320 px with Pillow) into docs/.
set -euo pipefail
cd "$(dirname "$0")/../.."
cargo build --release --quiet
for f in drum mill mill_tetra ribbon flat_blade v_blender double_cone; do
  ./target/release/mixdem run "scenarios/$f.json" --out "compare/mixers/runs/$f" --quiet
done
python3 compare/mixers/summarize.py compare/mixers/runs/* > compare/mixers/summary.csv
python3 compare/mixers/pictures.py compare/mixers/runs docs
