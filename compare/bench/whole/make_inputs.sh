#!/usr/bin/env bash
# Writes the inputs of compare/bench/whole.sh (all committed; rerunning writes the same files):
# the beds through make_inputs.py (bed_ordered.json, bed_shuffled.json, bed_shuffled.data,
# in.bed_shuffled, from in.bed), and the silo's LIGGGHTS input silo_liggghts/ through
# `mixdem export liggghts silo.json` with its dump lines removed (the benchmark times the
# run, not the dumps).
# Usage, from the repository root after `cargo build --release`: compare/bench/whole/make_inputs.sh
set -euo pipefail
cd "$(dirname "$0")"
bin=${MIXDEM:-../../../target/release/mixdem}
python3 make_inputs.py
rm -rf silo_liggghts
"$bin" export liggghts silo.json --out silo_liggghts 2> /dev/null
rmdir silo_liggghts/dump
sed -i -e '/^dump/d' -e '1a # dump lines removed by compare/bench/whole/make_inputs.sh' silo_liggghts/in.mixdem
echo "wrote $(pwd)/{bed_ordered.json,bed_shuffled.json,bed_shuffled.data,in.bed_shuffled,silo_liggghts/}"
