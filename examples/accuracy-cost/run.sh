#!/bin/sh
# Accuracy vs cost for the stationary R = <c^4>/<c^2>^2 of white-noise-driven
# 3D Maxwell molecules (exact 1.788124157).  Three knobs, one at a time:
#   N   (particles) at fixed N*T = 1e7 particle-time, dt = 0.5
#   dt  (splitting step) at N = 1e4, T = 1000
#   T   (run length) at N = 1e4, dt = 0.5
# Writes out/accuracy-cost/accuracy-cost.tsv (CPU seconds from GNU time), or
# RESULTSDIR/accuracy-cost.tsv, or the tracked doc/results/accuracy-cost.tsv
# when given --doc (`make figures` passes its own folders).
# Usage: examples/accuracy-cost/run.sh DSMC_BINARY [WORKDIR [RESULTSDIR]] [--doc]
#   WORKDIR: where the runs go (default: out/accuracy-cost/runs in the source tree)
#   about 35 CPU seconds (the sum of cpu_s in doc/results/accuracy-cost.tsv)
# Needs GNU time (/usr/bin/time) and bc; ./quickstart installs both.
set -e
DSMC=${1:?usage: run.sh path/to/dsmc [workdir] [--doc]}
HERE=$(cd "$(dirname "$0")" && pwd)
TOP=$(cd "$HERE/../.." && pwd)
W=$TOP/out/accuracy-cost/runs
RES=$TOP/out/accuracy-cost
shift
npos=0
for a in "$@"; do
  case $a in
    --doc) RES=$TOP/doc/results ;;
    *) npos=$((npos + 1)); if [ $npos -eq 1 ]; then W=$a; else RES=$a; fi ;;
  esac
done
[ -x /usr/bin/time ] || { echo "run.sh: needs GNU time as /usr/bin/time (apt-get install time)" >&2; exit 1; }
command -v bc >/dev/null || { echo "run.sh: needs bc (apt-get install bc)" >&2; exit 1; }
SC=$HERE/wn-maxwell-3d.ini
REX=1.788124157
T0=80                    # discard the transient (R relaxes at rate ~ lambda_2 = 0.125)
mkdir -p "$W" "$RES"
OUT=$RES/accuracy-cost.tsv
printf 'knob\tN\tdt\tT\tcpu_s\tR\tR_err\tR_minus_exact\tsplit_bias\n' > "$OUT"
one() { # knob N dt T seed
  d=$W/$1-N$2-dt$3-T$4-s$5
  every=1; [ "$(echo "$3 > 1" | bc)" = 1 ] && every=$3
  cpu=$( { /usr/bin/time -f '%U %S' "$DSMC" run "$SC" -o "$d" run.flows=split system.particles=$2 \
           run.dt=$3 run.duration=$(echo "$4 + $T0" | bc) observe.every=$every \
           system.seed=$5 >/dev/null; } 2>&1 | tail -1 | awk '{print $1+$2}')
  set -- "$@" "$cpu" $(python3 "$HERE/analyze.py" "$d/timeseries.tsv" $T0)
  sb=$(python3 "$HERE/splitmap.py" 3 0 0.5 0.03125 $3 | tail -1 | cut -f4)
  printf '%s\t%s\t%s\t%s\t%s\t%s\t%s\t%.6f\t%s\n' $1 $2 $3 $4 $6 $7 $8 \
    "$(echo "$7 - $REX" | bc -l)" $sb >> "$OUT"
}
for N in 30 100 300 1000 3000; do one N $N 0.5 $((10000000 / N)) 1; done
for N in 1000 3000; do for s in 7 8; do one N $N 0.5 $((10000000 / N)) $s; done; done
for dt in 0.25 1 2 4 8; do one dt 10000 $dt 1000 2; done
for T in 30 100 300; do for s in 3 4 5 6; do one T 10000 0.5 $T $s; done; done
for T in 1000 3000; do one T 10000 0.5 $T 3; done
cat "$OUT"
