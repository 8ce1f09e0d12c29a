#!/bin/sh
# A/B timing of the pair-selection cases, CPU time, runs interleaved A B A B.
#   usage: pairsel-ab.sh BENCH_A PLUGINS_A BENCH_B PLUGINS_B [reps [case-regex]]
# BENCH_* are bench-pairsel programs built against each library, PLUGINS_*
# their plugin directories.  Prints TSV (header first) on stdout.
set -eu
a=$1 pa=$2 b=$3 pb=$4 reps=${5:-2} only=${6:-.}
cases="hard 3 1e3 4000
hard 3 1e4 400
hard 3 1e5 40
hard 3 1e6 6
hard 3 1e7 1
custom 3 1e6 3 nu=2
maxwell 2 1e4 400
custom 2 1e4 20:0.5 nu=-2 gcut=0.1
custom 2 1e4 10:0.5 nu=-2 gcut=0.03
custom 2 1e4 10:0.2 nu=-2 gcut=0.01
custom 2 1e4 5:0.05 nu=-2 gcut=0.003
custom 2 1e4 5:0.01 nu=-2 gcut=0.001"
printf 'build\trep\tkernel\tparams\td\tN\tMcoll_per_cpu_s\tcpu_ns_per_coll\tacceptance\tcpu_s\tcpu_s_per_unit_time\n'
rep=1
while [ "$rep" -le "$reps" ]; do
  echo "$cases" | grep -E -- "$only" | while read -r kernel d n cpp p1 p2; do
    # "new:old" collisions per particle: the old loop is far slower at small gcut
    cb=${cpp%%:*} ca=${cpp#*:}
    for side in A B; do
      if [ "$side" = A ]; then prog=$a plug=$pa c=$ca; else prog=$b plug=$pb c=$cb; fi
      printf '%s\t%s\t' "$side" "$rep"
      DSMC_PLUGIN_PATH=$plug "$prog" "$kernel" "$d" "$n" "$c" ${p1:-} ${p2:-}
    done
  done
  rep=$((rep + 1))
done
