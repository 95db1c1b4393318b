#!/bin/bash
# Turn one perf recording into its case file here: mkcase.sh CASE PERF_DATA HEADER
# (run from the repository root; scratch files go to a temporary folder).
set -euo pipefail
c=$1; d=$(realpath "$2"); hdr=$3
here=$(cd "$(dirname "$0")" && pwd)
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
perf report -i "$d" --no-children --sort symbol --stdio --percent-limit 1.5 -g none 2>/dev/null > "$work/self.txt"
perf script -i "$d" -F comm,tid,ip,sym --no-inline 2>/dev/null > "$work/script.txt"
out="$here/$c.txt"
{
echo "$hdr"
echo
echo "== Self time, top symbols (perf report --no-children --sort symbol --percent-limit 1.5) =="
grep -E '^ +[0-9]' "$work/self.txt" | sed -E 's/ +- +- *$//; s/ +$//' | cut -c1-150 | head -32
grep -E '^# (Samples|Total Lost|Event count)' "$work/self.txt"
echo
echo "== Grouped breakdown =="
python3 "$here/classify.py" "$work/script.txt"
} > "$out"
wc -l "$out"
