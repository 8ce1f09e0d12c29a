#!/bin/sh
# Forced scenes and their free-cooling twins through `dsmc run`, CPU time
# (user + sys) of two builds, interleaved A B A B.  Prints one TSV row per
# run: build, scene, round, cpu_s, collisions (accepted, total), rate (M/s).
# usage: bench-forcing.sh BEFORE_DSMC AFTER_DSMC ROUNDS SCENE...
set -eu
before=$1 after=$2 rounds=$3
shift 3
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
printf 'build\tscene\tround\tcpu_s\tcollisions\trate_M_per_s\n'
r=1
while [ "$r" -le "$rounds" ]; do
  for scene in "$@"; do
    for b in before after; do
      eval exe=\$$b
      /usr/bin/time -f '%U %S' -o "$tmp/time" "$exe" run "$scene" -o "$tmp/out" >/dev/null 2>&1
      cpu=$(awk '{print $1 + $2}' "$tmp/time")
      # accepted collisions = collisions per particle x N / 2, from the last row
      n=$(sed -n 's/^ *particles *= *\([0-9.e+]*\).*/\1/p' "$scene" | head -1)
      cpp=$(awk -F'\t' 'END {print $2}' "$tmp/out/timeseries.tsv")
      awk -v b=$b -v s="$(basename "$scene" .ini)" -v r=$r -v c="$cpu" -v n="$n" -v p="$cpp" \
        'BEGIN {k = p * n / 2; printf "%s\t%s\t%d\t%.3f\t%.6g\t%.3f\n", b, s, r, c, k, k / c / 1e6}'
    done
  done
  r=$((r + 1))
done
