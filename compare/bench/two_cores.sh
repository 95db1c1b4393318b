#!/usr/bin/env bash
# How much two cores of this machine give with no synchronisation at all, the ceiling for
# any two-thread speed-up: the one-thread kernel bed bench alone, then two copies of it at
# once (two processes, nothing shared); and LIGGGHTS in.bed on one and on two MPI
# processes. ROUNDS rounds (default 3), alternating; prints each round and the medians.
# Usage: compare/bench/two_cores.sh > compare/bench/two_cores.txt
set -euo pipefail
cd "$(dirname "$0")/../.."
cargo build --release --locked -q
rounds=${ROUNDS:-3}
work=${TMPDIR:-/tmp}/mixdem-two-cores
mkdir -p "$work"
bench() { # out-dir -> µs per particle-step of a one-thread kernel run
  ./target/release/mixdem bench speed --backend kernel --threads 1 --no-liggghts --out "$1" 2>/dev/null |
    sed -n 's/.*us_per_particle_step=\([0-9.]*\).*/\1/p'
}
loop_time() { # log -> loop time of the timed (second) run, s
  grep '^Loop time' "$1" | sed -n 2p | awk '{print $4}'
}
median() { printf '%s\n' "$@" | sort -g | awk '{v[NR]=$1} END {print (NR%2) ? v[(NR+1)/2] : (v[NR/2]+v[NR/2+1])/2}'; }
cp ../shared/bench/liggghts/in.bed "$work/in.bed" 2>/dev/null || true
have_liggghts=0
if command -v liggghts >/dev/null && command -v mpirun >/dev/null && [ -f "$work/in.bed" ]; then
  have_liggghts=1
fi
mpi=(mpirun -np 2)
[ "$(id -u)" = 0 ] && mpi=(mpirun --allow-run-as-root -np 2)
ratios=(); lratios=()
for r in $(seq "$rounds"); do
  alone=$(bench "$work/a")
  bench "$work/b" > "$work/b.txt" &
  c=$(bench "$work/c")
  wait
  b=$(cat "$work/b.txt")
  ratio=$(echo "$alone / $b + $alone / $c" | bc -l)
  ratios+=("$ratio")
  printf 'round %d: kernel 1 thread alone %.4f us/particle-step; two copies at once %.4f and %.4f; throughput of two cores %.2fx one\n' \
    "$r" "$alone" "$b" "$c" "$ratio"
  if [ "$have_liggghts" = 1 ]; then
    (cd "$work" && liggghts -in in.bed -log l1.log >/dev/null && "${mpi[@]}" liggghts -in in.bed -log l2.log >/dev/null)
    t1=$(loop_time "$work/l1.log"); t2=$(loop_time "$work/l2.log")
    lr=$(echo "$t1 / $t2" | bc -l)
    lratios+=("$lr")
    printf 'round %d: LIGGGHTS in.bed timed run %.2f s on 1 process, %.2f s on 2 MPI processes: %.2fx\n' "$r" "$t1" "$t2" "$lr"
  fi
done
printf 'median: two independent copies give %.2fx the throughput of one\n' "$(median "${ratios[@]}")"
if [ "$have_liggghts" = 1 ]; then
  printf 'median: LIGGGHTS on 2 MPI processes is %.2fx faster than on 1\n' "$(median "${lratios[@]}")"
fi
