#!/usr/bin/env bash
# SJKR cohesion against LIGGGHTS 3.8 (apt-get install -y liggghts), from the repository root:
#   bash compare/settle_sjkr/run.sh
# 1. three two-body cases (a head-on pair, a grain on a floor, a sliding pair; heavy grains,
#    e = 1), mixdem's velocities against LIGGGHTS' at every 0.001 s: the largest relative
#    difference of each velocity component → pairs.txt;
# 2. the settled bed: `mixdem compare --liggghts` → compare.json, compare.csv.
set -euo pipefail
here=compare/settle_sjkr
bin=${MIXDEM:-target/release/mixdem}
tmp=$(mktemp -d)
: > "$here/pairs.txt"
for case in pair wall slide; do
  "$bin" export liggghts "$here/$case.json" --out "$tmp/$case-lig" > /dev/null
  (cd "$tmp/$case-lig" && liggghts -in in.mixdem > log.txt 2>&1)
  "$bin" run "$here/$case.json" --out "$tmp/$case-mx" > /dev/null
  python3 - "$tmp/$case-lig/dump" "$tmp/$case-mx/particles" "$case" >> "$here/pairs.txt" <<'PY'
import csv, glob, os, sys
lig, mx, case = sys.argv[1:4]
worst = 0.0
rows = 0
for f in sorted(glob.glob(os.path.join(mx, '*.csv'))):
    k = int(os.path.basename(f)[:-4])
    dump = os.path.join(lig, f'dump.{k * 100}.txt')
    if not os.path.exists(dump):
        continue
    atoms = [l.split() for l in open(dump).read().split('ITEM: ATOMS')[1].splitlines()[1:] if l.strip()]
    for a, m in zip(sorted(atoms, key=lambda a: int(a[0])), csv.DictReader(open(f))):
        for c, name in ((6, 'vx_m_s'), (7, 'vy_m_s'), (8, 'vz_m_s')):
            x, y = float(a[c]), float(m[name])
            if max(abs(x), abs(y)) > 0:
                worst = max(worst, abs(x - y) / max(abs(x), abs(y)))
        rows += 1
print(f'{case}: {rows} grain samples, largest relative velocity difference {worst:.2e}')
PY
done
"$bin" compare "$here/settle_sjkr.json" --liggghts --out "$here" | tail -6
cat "$here/pairs.txt"
rm -rf "$tmp"
