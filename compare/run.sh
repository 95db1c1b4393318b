#!/usr/bin/env bash
# Rerun every comparison case and refresh the committed results.
set -euo pipefail
cd "$(dirname "$0")/.."
cargo build --release --locked
./target/release/mixdem compare scenarios/settle.json --out compare/settle
