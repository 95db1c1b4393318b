#!/usr/bin/env bash
# Rerun every comparison case and refresh the committed results.
set -euo pipefail
cd "$(dirname "$0")/.."
cargo build --release --locked
./target/release/mixdem compare scenarios/settle.json --out compare/settle
if command -v liggghts >/dev/null; then
  ./target/release/mixdem compare compare/settle_liggghts/settle_equal_friction.json --liggghts --out compare/settle_liggghts
  ./target/release/mixdem compare scenarios/settle.json --liggghts --out compare/settle_liggghts_mu_d || true  # μ_d is not expressible: disagreement expected
else
  echo "liggghts not installed (apt-get install -y liggghts): LIGGGHTS cases skipped"
fi
