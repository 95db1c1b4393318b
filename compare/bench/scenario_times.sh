#!/usr/bin/env bash
# Whole-process wall time of each quick bundled scenario (release build, Rapier backend,
# default threads), as a user runs them; writes compare/bench/scenario_times.txt.
# `--silo` adds scenarios/silo.json (minutes).
set -euo pipefail
cd "$(dirname "$0")/../.."
cargo build --release --quiet
files=(settle impact incline clump_pile)
[[ "${1:-}" == "--silo" ]] && files+=(silo)
out=compare/bench/scenario_times.txt
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
{
  echo "# whole-process wall time of ./target/release/mixdem run scenarios/NAME.json --quiet"
  echo "# $(date -u +%Y-%m-%d) on $(nproc) cores; mixdem $(git rev-parse --short HEAD)"
  echo "scenario,wall_s"
  for f in "${files[@]}"; do
    s=$EPOCHREALTIME
    ./target/release/mixdem run "scenarios/$f.json" --quiet --out "$tmp/$f"
    awk -v f="$f" -v a="$s" -v b="$EPOCHREALTIME" 'BEGIN { printf "%s,%.2f\n", f, b - a }'
  done
} > "$out"
cat "$out"
