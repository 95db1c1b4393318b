#!/usr/bin/env bash
# Whole-process wall time of scenes without cohesion, before cohesion existed (mixdem built
# at REV, default e62bfbd) and now: the bench of compare/bodies/speed.sh (the small blade
# mixer and the small drum, 16000 steps on two threads, the two binaries alternated RUNS
# times, default 7; medians and their ratio) against that revision.
# Usage: compare/cohesion/speed.sh [REV] [RUNS] > compare/cohesion/speed.txt
set -euo pipefail
exec "$(dirname "$0")/../bodies/speed.sh" "${1:-e62bfbd}" "${2:-7}"
