#!/usr/bin/env bash
# Time scenarios/settle.json on the Rapier backend with the build before the fast Rapier
# backend (commit 1e1c50f, Rapier's PhysicsPipeline with a hook) and with this checkout,
# alternately, 3 runs each; prints the median wall times and their ratio.
# Usage: compare/bench/settle_before_after.sh [BEFORE_COMMIT]
set -euo pipefail
cd "$(dirname "$0")/../.."
before=${1:-1e1c50f}
work=${TMPDIR:-/tmp}/mixdem-before-$before
if [ ! -x "$work/target/release/mixdem" ]; then
  git worktree add -f "$work" "$before" >/dev/null 2>&1 || true
  (cd "$work" && CARGO_TARGET_DIR="$work/target" cargo build --release --locked -q)
fi
cargo build --release --locked -q
old="$work/target/release/mixdem"
new=./target/release/mixdem
out=${TMPDIR:-/tmp}/mixdem-settle-timing
time_one() { # binary -> seconds
  local t0 t1
  t0=$(date +%s.%N)
  "$1" run scenarios/settle.json --backend rapier --quiet --out "$out" >/dev/null
  t1=$(date +%s.%N)
  echo "$t1 - $t0" | bc -l
}
median() { printf '%s\n' "$@" | sort -g | sed -n 2p; }
a=(); b=()
for k in 1 2 3; do
  a+=("$(time_one "$old")")
  b+=("$(time_one "$new")")
done
ma=$(median "${a[@]}"); mb=$(median "${b[@]}")
printf 'before (%s): %s s  (runs: %s)\n' "$before" "$ma" "${a[*]}"
printf 'now:          %s s  (runs: %s)\n' "$mb" "${b[*]}"
printf 'speed-up:     %.2fx\n' "$(echo "$ma / $mb" | bc -l)"
