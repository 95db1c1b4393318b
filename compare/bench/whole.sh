#!/usr/bin/env bash
# Whole-process speed of mixdem against LIGGGHTS 3.8, as a user runs them: `mixdem run
# SCENARIO` and `liggghts -in INPUT`, each its own process, timed from outside by
# /usr/bin/time -v (wall clock and "Maximum resident set size"), setup, outputs and exit
# included. Per round and case: LIGGGHTS (1 process), then mixdem on each backend and
# thread count, then two `--threads 1` mixdem processes at once (what two cores give two
# independent runs: the ceiling of any two-thread speed-up); ROUNDS rounds, one after the
# other, so slow spells of the shared machine fall on both codes. Prints each run, then per
# case the median wall time (min–max over the rounds), mixdem/LIGGGHTS (the ratio of the
# medians, and the range of the per-round ratios), the whole-process cost per particle-step
# and the peak RSS per grain; writes the same to OUT.
#
# Cases (inputs in compare/bench/whole/, made by make_inputs.sh; see compare/bench/README.md):
#   ordered   in.bed: 14,079 grains on a lattice, 4000 + 4000 steps of 5e-5 s
#             (mixdem: bed_ordered.json, the grains in create_atoms's order; LIGGGHTS: in.bed)
#   shuffled  the same bed with the grains listed in a shuffled order (bed_shuffled.json;
#             LIGGGHTS: in.bed_shuffled, reading them from bed_shuffled.data in that order)
#   silo      9,294 grains of 16 mm, mu = 0.1, D0 = 0.10 m, dt = 1e-4 s, 41,000 steps: poured,
#             settled, the orifice opened at 1 s (silo.json; LIGGGHTS: silo_liggghts/in.mixdem,
#             its `mixdem export liggghts` without the dumps)
#
# Variables:
#   ROUNDS=3                 rounds
#   CASES="ordered shuffled silo"
#   BACKENDS="kernel rapier" mixdem --backend values
#   THREADS="1 2"            mixdem --threads values
#   PAIR=kernel              backend of the two one-thread processes at once ("" for none)
#   STEPS_SCALE=1            every step count times this (LIGGGHTS's `run` lines scaled in a
#                            temporary copy, mixdem given --steps): a shortened test run
#   SMOKE=1                  the same as STEPS_SCALE=0.01 ROUNDS=1 (about 15 s)
#   OUT                      report file: compare/bench/whole.txt at full length, else
#                            ${TMPDIR:-/tmp}/whole_scaled.txt (a shortened run is no result)
#   MIXDEM                   the mixdem binary (default: cargo build --release, then
#                            ./target/release/mixdem)
# Usage, from anywhere in the repository (full, three rounds: about 1 h on a 2-core machine,
# a round ~19 min: the silo ~15, each bed ~2; CASES="ordered shuffled" alone ~12 min;
# SMOKE=1 ~15 s):
#   compare/bench/whole.sh
#   SMOKE=1 compare/bench/whole.sh
set -euo pipefail
cd "$(dirname "$0")/../.."
root=$(pwd)
inputs=$root/compare/bench/whole

if [ "${SMOKE:-0}" = 1 ]; then
  STEPS_SCALE=${STEPS_SCALE:-0.01}
  ROUNDS=${ROUNDS:-1}
fi
rounds=${ROUNDS:-3}
cases=${CASES:-ordered shuffled silo}
backends=${BACKENDS-kernel rapier}
threads=${THREADS:-1 2}
pair=${PAIR-kernel}
scale=${STEPS_SCALE:-1}
full=$(awk -v s="$scale" 'BEGIN {print (s == 1) ? 1 : 0}')
if [ "$full" = 1 ]; then
  out=${OUT:-$root/compare/bench/whole.txt}
else
  out=${OUT:-${TMPDIR:-/tmp}/whole_scaled.txt}
fi

die() { echo "error: $*" >&2; exit 2; }
[[ $rounds =~ ^[1-9][0-9]*$ ]] || die "ROUNDS=$rounds: give a whole number of at least 1"
awk -v s="$scale" 'BEGIN {exit !(s > 0 && s <= 1)}' ||
  die "STEPS_SCALE=$scale: give a number in (0, 1]"
for c in $cases; do
  case $c in ordered | shuffled | silo) ;; *) die "CASES: unknown case $c (ordered, shuffled, silo)" ;; esac
done
for b in $backends $pair; do
  case $b in kernel | rapier) ;; *) die "BACKENDS/PAIR: unknown backend $b (kernel, rapier)" ;; esac
done
for t in $threads; do [[ $t =~ ^[1-9][0-9]*$ ]] || die "THREADS: $t is not a thread count"; done
command -v liggghts > /dev/null ||
  die "liggghts is not on PATH; install LIGGGHTS 3.8 with: apt-get update && apt-get install -y liggghts"
[ -x /usr/bin/time ] ||
  die "/usr/bin/time (GNU time) is missing; install it with: apt-get update && apt-get install -y time"
if [ -n "${MIXDEM:-}" ]; then
  bin=$MIXDEM
else
  cargo build --release --locked -q
  bin=$root/target/release/mixdem
fi
[ -x "$bin" ] || die "no mixdem binary at $bin"

work=$(mktemp -d "${TMPDIR:-/tmp}/mixdem-whole.XXXXXX")
trap 'rm -rf "$work"' EXIT
results=$work/results.txt # case run round wall_s rss_kib
: > "$results"
log=$work/log.txt
: > "$log"
say() { printf '%s\n' "$*" | tee -a "$log"; }

# case -> "scenario liggghts-folder liggghts-input grains"
case_inputs() {
  case $1 in
    ordered) echo "bed_ordered.json . in.bed 14079" ;;
    shuffled) echo "bed_shuffled.json . in.bed_shuffled 14079" ;;
    silo) echo "silo.json silo_liggghts in.mixdem 9294" ;;
  esac
}

# A copy of each case's LIGGGHTS folder, its `run` lines scaled; the mixdem step count is
# the sum of the scaled lines, so both codes run the same steps.
declare -A steps lig_dir lig_in scen grains
for c in $cases; do
  read -r s d i n <<< "$(case_inputs "$c")"
  scen[$c]=$inputs/$s
  lig_in[$c]=$i
  grains[$c]=$n
  lig_dir[$c]=$work/lig_$c
  mkdir -p "${lig_dir[$c]}"
  if [ "$d" = . ]; then
    cp "$inputs/$i" "${lig_dir[$c]}/"
    if [ "$c" = shuffled ]; then cp "$inputs/bed_shuffled.data" "${lig_dir[$c]}/"; fi
  else
    cp "$inputs/$d"/* "${lig_dir[$c]}/"
  fi
  awk -v s="$scale" '$1 == "run" && NF == 2 {n = int($2 * s + 0.5); if (n < 1) n = 1; $2 = n} {print}' \
    "${lig_dir[$c]}/$i" > "$work/scaled" && mv "$work/scaled" "${lig_dir[$c]}/$i"
  steps[$c]=$(awk '$1 == "run" && NF == 2 {t += $2} END {print t}' "${lig_dir[$c]}/$i")
done

# timed CASE RUN ROUND DIR COMMAND...: run COMMAND in DIR under /usr/bin/time -v and add its
# wall time and peak RSS to the results; stop the script with the log's end if it fails.
timed() {
  local c=$1 run=$2 round=$3 dir=$4 tf=$work/time_$2
  shift 4
  if ! (cd "$dir" && /usr/bin/time -v -o "$tf" "$@" > "$tf.log" 2>&1); then
    echo "error: $c $run (round $round) failed: $*" >&2
    tail -n 20 "$tf.log" >&2
    grep -h 'exited with\|terminated by' "$tf" >&2 || true
    exit 1
  fi
  local wall rss
  wall=$(awk -F': ' '/Elapsed \(wall clock\) time/ {n = split($2, a, ":"); s = 0; for (i = 1; i <= n; i++) s = s * 60 + a[i]; print s}' "$tf")
  rss=$(awk -F': ' '/Maximum resident set size/ {print $2}' "$tf")
  echo "$c $run $round $wall $rss" >> "$results"
}

# mixdem CASE RUN ROUND BACKEND THREADS: one `mixdem run`, its output folder removed after.
mixdem_run() {
  local c=$1 run=$2 round=$3 o=$work/out_$2
  local extra=()
  [ "$full" = 1 ] || extra=(--steps "${steps[$c]}")
  timed "$c" "$run" "$round" "$work" "$bin" run "${scen[$c]}" --backend "$4" --threads "$5" \
    --quiet --out "$o" ${extra[@]+"${extra[@]}"}
  rm -rf "$o"
}

last() { # case run -> "wall rss" of its latest result
  awk -v c="$1" -v r="$2" '$1 == c && $2 == r {w = $4; m = $5} END {print w, m}' "$results"
}

started=$(date +%s)
for round in $(seq "$rounds"); do
  for c in $cases; do
    timed "$c" liggghts "$round" "${lig_dir[$c]}" liggghts -in "${lig_in[$c]}" -log log.txt
    read -r w m <<< "$(last "$c" liggghts)"
    say "round $round: $c: liggghts: $w s, peak RSS $m KiB"
    for b in $backends; do
      for t in $threads; do
        mixdem_run "$c" "$b-t$t" "$round" "$b" "$t"
        read -r w m <<< "$(last "$c" "$b-t$t")"
        say "round $round: $c: mixdem $b --threads $t: $w s, peak RSS $m KiB"
      done
    done
    if [ -n "$pair" ]; then
      mixdem_run "$c" "pair-a" "$round" "$pair" 1 &
      p=$!
      mixdem_run "$c" "pair-b" "$round" "$pair" 1
      wait "$p"
      read -r wa _ <<< "$(last "$c" pair-a)"
      read -r wb _ <<< "$(last "$c" pair-b)"
      say "round $round: $c: two mixdem $pair --threads 1 at once: $wa s and $wb s"
    fi
  done
done
elapsed=$(($(date +%s) - started))

median() { sort -g | awk '{v[NR] = $1} END {if (NR) print (NR % 2) ? v[(NR + 1) / 2] : (v[NR / 2] + v[NR / 2 + 1]) / 2}'; }
column_of() { awk -v c="$1" -v r="$2" -v k="$3" '$1 == c && $2 == r {print $k}' "$results"; }
# statistics of one run of one case over the rounds: "wall_median wall_min wall_max rss_median"
stats() {
  local w
  w=$(column_of "$1" "$2" 4 | sort -g)
  [ -n "$w" ] || return 0
  echo "$(median <<< "$w") $(head -n 1 <<< "$w") $(tail -n 1 <<< "$w") $(column_of "$1" "$2" 5 | median)"
}

# per-round ratios of run A over run B: "min max"
ratio_range() {
  awk -v c="$1" -v a="$2" -v b="$3" '$1 == c && $2 == a {x[$3] = $4} $1 == c && $2 == b {y[$3] = $4}
    END {lo = ""; for (k in x) if (k in y && y[k] > 0) {q = x[k] / y[k]; if (lo == "" || q < lo) lo = q; if (hi == "" || q > hi) hi = q}
         if (lo != "") printf "%.2f-%.2f", lo, hi}' "$results"
}

header=$work/header.txt summary=$work/summary.txt
{
  echo "# Whole-process wall time and peak RSS, mixdem against LIGGGHTS 3.8 (compare/bench/whole.sh)"
  echo "# $(date -u '+%Y-%m-%d %H:%M UTC'); mixdem $(git rev-parse --short HEAD)$(git diff --quiet HEAD -- src Cargo.toml Cargo.lock || echo ' (with local changes)')" \
    "($("$bin" --version 2>/dev/null || echo mixdem)); LIGGGHTS $(dpkg-query -W -f '${Version}' liggghts 2>/dev/null || echo '?')"
  echo "# machine: $(nproc) cores, $(awk -F': ' '/^model name/ {print $2; exit}' /proc/cpuinfo), $(uname -sr)"
  echo "# rounds $rounds, cases: $cases; STEPS_SCALE $scale$([ "$full" = 1 ] || echo ' (a shortened run: not a result)'); took $((elapsed / 60)) min $((elapsed % 60)) s"
  echo "# wall: median (min-max) over the rounds, s; vs LIGGGHTS: ratio of the medians (per-round range);"
  echo "# us/p-step: whole-process wall / (steps x grains); RSS: median peak resident set size"
} > "$header"
{
  for c in $cases; do
    echo
    printf '%s: %s grains, %s steps (mixdem %s, LIGGGHTS %s)\n' "$c" "${grains[$c]}" "${steps[$c]}" \
      "compare/bench/whole/$(basename "${scen[$c]}")" \
      "compare/bench/whole/$([ "$c" = silo ] && echo silo_liggghts/)${lig_in[$c]}"
    printf '  %-26s %9s %17s %8s %11s %10s %12s\n' run "wall s" "(min-max)" "vs LIG" "(range)" "us/p-step" "RSS KiB/gr"
    read -r lmed _ _ _ <<< "$(stats "$c" liggghts)"
    runs=(liggghts)
    for b in $backends; do for t in $threads; do runs+=("$b-t$t"); done; done
    for r in "${runs[@]}"; do
      read -r med lo hi rss <<< "$(stats "$c" "$r")"
      case $r in
        liggghts) label="liggghts (1 process)" ;;
        *) label="mixdem ${r%-t*} --threads ${r##*-t}" ;;
      esac
      printf '  %-26s %9.2f %17s %8.2f %11s %10.3f %12.2f\n' "$label" "$med" "$(printf '(%.2f-%.2f)' "$lo" "$hi")" \
        "$(echo "$med / $lmed" | bc -l)" "($(ratio_range "$c" "$r" liggghts))" \
        "$(echo "$med * 1000000 / (${steps[$c]} * ${grains[$c]})" | bc -l)" \
        "$(echo "$rss / ${grains[$c]}" | bc -l)"
    done
    if [ -n "$pair" ]; then
      read -r amed alo ahi _ <<< "$(stats "$c" pair-a)"
      read -r bmed blo bhi _ <<< "$(stats "$c" pair-b)"
      read -r one _ _ _ <<< "$(stats "$c" "$pair-t1")"
      line=$(printf '  two mixdem %s --threads 1 processes at once: %.2f s (%.2f-%.2f) and %.2f s (%.2f-%.2f)' \
        "$pair" "$amed" "$alo" "$ahi" "$bmed" "$blo" "$bhi")
      if [ -n "$one" ]; then
        line+=$(printf '; two cores give %.2fx the throughput of one' "$(echo "$one / $amed + $one / $bmed" | bc -l)")
        read -r two _ _ _ <<< "$(stats "$c" "$pair-t2")"
        [ -n "$two" ] && line+=$(printf '; --threads 2 gives %.2fx the speed of --threads 1' "$(echo "$one / $two" | bc -l)")
      fi
      echo "$line"
    fi
  done
} > "$summary"
echo
cat "$header" "$summary"
mkdir -p "$(dirname "$out")"
{ cat "$header"; echo; cat "$log" "$summary"; } > "$out"
echo "wrote $out"
