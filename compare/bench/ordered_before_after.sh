#!/usr/bin/env bash
# The ordered bed (compare/bench/whole/bed_ordered.json, 14,079 grains, 8,000 steps) as a
# whole `mixdem run` on the kernel, one thread, by two binaries back to back, ROUNDS times
# (default 3): what the spatial order costs a bed whose listing is already a good order.
# Usage: compare/bench/ordered_before_after.sh OLD_BINARY NEW_BINARY
# (an old binary: `git worktree add /tmp/old 681f283 && cargo build --release` there).
# About 25 s a pair. Latest result: ordered_before_after.txt.
set -euo pipefail
cd "$(dirname "$0")/../.."
[ $# -eq 2 ] || { echo "usage: $0 OLD_BINARY NEW_BINARY" >&2; exit 2; }
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
for r in $(seq "${ROUNDS:-3}"); do
  for bin in "$1" "$2"; do
    /usr/bin/time -f "round $r: $bin: %e s" "$bin" run compare/bench/whole/bed_ordered.json \
      --backend kernel --threads 1 --quiet --out "$out/run" > /dev/null 2> "$out/time"
    tail -1 "$out/time"
  done
done
