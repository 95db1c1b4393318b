#!/usr/bin/env bash
# The engine's cost before the energy ledger and the per-grain wall-triangle lists (commit
# 78363b8) and with this checkout: `bench speed` on the kernel backend, one thread, the
# bed (planes only) and the bed with a meshed blade, alternately, 3 rounds each; prints
# the medians in µs per particle-step and their ratio.
# Usage: compare/bench/ledger_before_after.sh [BEFORE_COMMIT]
set -euo pipefail
cd "$(dirname "$0")/../.."
before=${1:-78363b8}
work=${TMPDIR:-/tmp}/mixdem-before-$before
if [ ! -x "$work/target/release/mixdem" ]; then
  git worktree add -f "$work" "$before" >/dev/null 2>&1 || true
  (cd "$work" && CARGO_TARGET_DIR="$work/target" cargo build --release --locked -q)
fi
cargo build --release --locked -q
old="$work/target/release/mixdem"
new=./target/release/mixdem
out=${TMPDIR:-/tmp}/mixdem-ledger-timing
one() { # binary scene -> µs per particle-step
  "$1" bench speed --scene "$2" --threads 1 --backend kernel --no-liggghts --out "$out" >/dev/null
  awk -F, '$1 == "kernel" {print $3}' "$out/speed.csv"
}
median() { printf '%s\n' "$@" | sort -g | sed -n 2p; }
for scene in bed blade; do
  a=(); b=()
  for k in 1 2 3; do
    a+=("$(one "$old" "$scene")")
    b+=("$(one "$new" "$scene")")
  done
  ma=$(median "${a[@]}"); mb=$(median "${b[@]}")
  printf '%s: before (%s) %s us/particle-step (runs: %s); now %s (runs: %s); now/before %.3f\n' \
    "$scene" "$before" "$ma" "${a[*]}" "$mb" "${b[*]}" "$(echo "$mb / $ma" | bc -l)"
done
