#!/usr/bin/env bash
# Silo discharge sweeps (validation.md §7, seed-scenes.md): writes compare/silo.csv and
# compare/silo.png through `mixdem beverloo`.
#   compare/silo/run.sh peer    μ_s = μ_d = μ ∈ {0.05, 0.1, 0.5}, mixdem (kernel and Rapier)
#                               and LIGGGHTS 3.8 (`mixdem export liggghts`) side by side
#   compare/silo/run.sh paper   the source paper's (μ_d, μ_s) pairs, kernel
#   compare/silo/run.sh sens    μ = 0.1 with e = 0.9 (SENS_E) and with E = 2.16e7 Pa (SENS_YOUNG):
#                               which grain parameter moves k, kernel
#   compare/silo/run.sh table   only the table and plot, from the runs already made
# Each case: the three orifices D0 = 0.10, 0.12, 0.14 m (ORIFICES, radii in m, sets others).
# One run takes 2–5 min on one core (Rapier: up to 9); JOBS (default 2) run at once. Run from the repository
# root after `cargo build --release`.
set -euo pipefail
cd "$(dirname "$0")/../.."
bin=${MIXDEM:-./target/release/mixdem}
dir=compare/silo
jobs=${JOBS:-2}
mkdir -p "$dir/cases" "$dir/runs"

case_file() { # name mu_s mu_d orifice_radius [restitution [young_pa]]
  sed -e "s/MU_S/$2/g; s/MU_D/$3/g; s/R0/$4/" \
      -e "s/\"restitution\": 0.5/\"restitution\": ${5:-0.5}/g" \
      -e "s/\"young_pa\": 2.16e6/\"young_pa\": ${6:-2.16e6}/g" \
      "$dir/silo_template.json" > "$dir/cases/$1.json"
}

one() { # backend name
  local b=$1 n=$2 sc="$dir/cases/$2.json" out="$dir/runs/$2.$1"
  if grep -qs '"status": "completed"\|"backend": "liggghts"' "$out/run.json"; then return; fi
  if [ "$b" = liggghts ]; then
    local tmp; tmp=$(mktemp -d)
    "$bin" export liggghts "$sc" --out "$tmp" > /dev/null
    sed -i '/^dump/d' "$tmp/in.mixdem"   # the thermo lines count the grains left
    (cd "$tmp" && liggghts -in in.mixdem > log.txt)
    local dt; dt=$(sed -n 's/^timestep //p' "$tmp/in.mixdem")
    python3 "$dir/liggghts_summary.py" "$tmp/log.txt" "$sc" "$dt" "$out"
    rm -rf "$tmp"
  else
    "$bin" run "$sc" --backend "$b" --threads 1 --quiet --out "$out"
    rm -f "$out/checkpoint.bin"
  fi
  echo "done $b $n"
}
export -f one
export bin dir

list=()
what=${1:-peer}
if [ "$what" = peer ]; then
  for mu in 0.05 0.1 0.5; do
    for r0 in ${ORIFICES:-0.05 0.06 0.07}; do
      n="peer_mu${mu}_D$(printf '%.2f' "$(echo "2*$r0" | bc -l)")"
      case_file "$n" "$mu" "$mu" "$r0"
      for b in kernel liggghts; do list+=("$b $n"); done
      # the Rapier backend takes 2–3× the kernel's time here (RAPIER_MU: the μ it runs)
      if [[ " ${RAPIER_MU:-0.05 0.1 0.5} " == *" $mu "* ]]; then list+=("rapier $n"); fi
    done
  done
elif [ "$what" = paper ]; then
  for pair in 0.05,0.2 0.04,0.4 0.05,0.5 0.08,0.4 0.1,0.4 0.05,0.8 0.05,1.0 0.1,1.0 0.15,1.5; do
    mu_d=${pair%,*}; mu_s=${pair#*,}
    for r0 in ${ORIFICES:-0.05 0.06 0.07}; do
      n="paper_d${mu_d}_s${mu_s}_D$(printf '%.2f' "$(echo "2*$r0" | bc -l)")"
      case_file "$n" "$mu_s" "$mu_d" "$r0"
      list+=("kernel $n")
    done
  done
elif [ "$what" = sens ]; then
  for r0 in ${ORIFICES:-0.05 0.06 0.07}; do
    d0=$(printf '%.2f' "$(echo "2*$r0" | bc -l)")
    for e in ${SENS_E:-0.9}; do
      case_file "sens_e${e}_mu0.1_D$d0" 0.1 0.1 "$r0" "$e"
      list+=("kernel sens_e${e}_mu0.1_D$d0")
    done
    for y in ${SENS_YOUNG:-2.16e7}; do
      case_file "sens_E${y}_mu0.1_D$d0" 0.1 0.1 "$r0" 0.5 "$y"
      list+=("kernel sens_E${y}_mu0.1_D$d0")
    done
  done
fi
if [ ${#list[@]} -gt 0 ]; then
  printf '%s\n' "${list[@]}" | xargs -P "$jobs" -L 1 bash -c 'one $0 $1'
fi
"$bin" beverloo "$dir"/runs/* --csv compare/silo.csv --png compare/silo.png
