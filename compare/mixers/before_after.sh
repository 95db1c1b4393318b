#!/usr/bin/env bash
# The double cone, mill and flat blade with default settings, as whole `mixdem run`
# processes, by a new binary and then an old one, one run at a time: what a change of the
# engine gives the mixers on the same machine in the same hour.
# Usage: compare/mixers/before_after.sh NEW_BINARY OLD_BINARY  (about 25 min on 2 cores)
# Latest result: before_after.txt.
set -euo pipefail
cd "$(dirname "$0")/../.."
[ $# -eq 2 ] || { echo "usage: $0 NEW_BINARY OLD_BINARY" >&2; exit 2; }
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
for bin in "$1" "$2"; do
  for f in double_cone mill flat_blade; do
    /usr/bin/time -f "$bin $f %e s %M KB" "$bin" run "scenarios/$f.json" --out "$out/$f" \
      --quiet > /dev/null 2> "$out/time"
    tail -1 "$out/time"
    rm -rf "${out:?}/$f"
  done
done
