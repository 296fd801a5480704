#!/usr/bin/env bash
# `facemap experiment NAME --quick`: the files each experiment promises, with the thesis's
# columns, and (GUI builds) PNG charts of the right size.
# Usage: experiment_quick.sh FACEMAP WORK_DIR NAME WITH_PLOTS(0|1)
set -euo pipefail
facemap=$1
work=$2
name=$3
plots=$4
rm -rf "$work"
fail() { echo "FAIL: $*" >&2; exit 1; }
"$facemap" experiment "$name" --quick -o "$work" >"$work.log" 2>&1 || { cat "$work.log"; fail "exit code"; }
md="$work/$name.md"
[ -s "$md" ] || fail "no $md"
grep -q "Run time [0-9.]* s" "$md" || fail "no run time in $md"
has() { grep -qF -- "$2" "$1" || fail "$1 lacks: $2"; }
rows() { tail -n +2 "$1" | wc -l; }
# A real image: a PNG that ImageMagick decodes, at least MIN_W x MIN_H pixels, with more than
# a handful of colours (a blank or failed render has one or two) and not almost empty bytes.
png() {
  [ "$plots" = 1 ] || return 0
  local image="$work/$1" min_w=${2:-800} min_h=${3:-400}
  [ -s "$image" ] || fail "no chart $1"
  file "$image" | grep -q "PNG image data" || fail "$1 is not a PNG"
  local info
  info=$(identify -format "%m %w %h %k" "$image" 2>&1) || fail "$1 does not decode: $info"
  read -r format width height colours <<<"$info"
  [ "$format" = PNG ] || fail "$1: format $format"
  [ "$width" -ge "$min_w" ] && [ "$height" -ge "$min_h" ] || fail "$1: ${width}x${height} too small"
  [ "$colours" -ge 16 ] || fail "$1: only $colours colours, blank?"
  [ "$(stat -c %s "$image")" -ge 10000 ] || fail "$1: under 10 kB, nearly empty"
  has "$md" "]($1)"
}
case "$name" in
eq16)
  has "$md" "| constrained |"
  has "$md" "| original |"
  [ "$(rows "$work/eq16.csv")" -eq 60 ] || fail "eq16.csv: expected 2 x 30 iterations"
  png eq16.png
  png eq16-original-positions.png
  ;;
table5)
  has "$md" "| # of Particles | # of Iterations to Desired Result | # of Mapping Runs |"
  has "$work/table5.csv" "particles,swarms,reached,iterations,mapping_runs"
  [ "$(rows "$work/table5.csv")" -eq 2 ] || fail "table5.csv: expected 2 swarm sizes"
  png table5.png
  ;;
fig30 | fig31)
  has "$md" "| PSO | particles | iterations |"
  # Equal budgets: 200 runs per swarm, 10 and 20 particles -> 20 and 10 iterations.
  grep -q "^constrained-10,constrained,10,20,200," "$work/$name.csv" || fail "budget of 10"
  grep -q "^constrained-20,constrained,20,10,200," "$work/$name.csv" || fail "budget of 20"
  png "$name.png"
  ;;
fig26)
  has "$md" "| figure | particles | iteration | median distance |"
  has "$work/fig26.csv" "figure,particles,iteration,swarm,particle,distance_to_swarm_mean,speed"
  # 3 swarms x (10 + 50 + 10) particles.
  [ "$(rows "$work/fig26.csv")" -eq 210 ] || fail "fig26.csv: expected 210 particles"
  png fig26.png
  png fig27.png
  png fig29.png
  ;;
table6)
  has "$md" "| Region | Mean Error Per Vertex | Standard Deviation of Error | Perfectly Restored Mappings | Unique Mappings |"
  for region in mouth jaw left_eyebrow right_eyebrow; do
    grep -q "^$region," "$work/table6.csv" || fail "table6.csv lacks $region"
    [ -s "$work/table6-$region/best-parameters.json" ] || fail "no best parameters for $region"
    [ -s "$work/table6-$region/mapping-table.json" ] || fail "no mapping table for $region"
  done
  for region in mouth jaw left_eyebrow right_eyebrow; do
    grep -q "^$region,forward," "$work/table6-mapping-table.csv" || fail "combined table lacks $region"
  done
  grep -q '"format": "facemap.mapping-table"' "$work/table6-mapping-table.json" || fail "table format"
  png fig32.png
  for region in mouth jaw left_eyebrow right_eyebrow; do
    png "table6-$region.png" 800 400  # source | target pairs, rendered offscreen
  done
  ;;
*)
  fail "unknown experiment $name"
  ;;
esac
echo "ok: $name"
