#!/bin/sh
# Throughput of dsmc ensemble on 1 and 2 ranks (doc/campaigns.md, "Scale"):
# an 8-point sweep, one replica each, run interleaved 1 2 1 2; each rank's
# CPU time from /usr/bin/time.  Prints one line per run.
# usage: examples/campaigns/scale.sh DSMC [WORKDIR]       (~100 CPU seconds)
DSMC=${1:?usage: scale.sh path/to/dsmc [workdir]}
W=${2:-/tmp/campaign-scale}
HERE=$(cd "$(dirname "$0")" && pwd)
S=$HERE/../scenes/wn-hard-2d.ini
args="--replicas 1 --sweep kernel.alpha=0.1:0.8:0.1 system.particles=20000 run.collisions=100 observe.pair_moments= observe.histogram=no"
mkdir -p "$W"
for rep in 1 2; do
  for k in 1 2; do
    rm -rf "$W/o$k-$rep"
    start=$(date +%s.%N)
    mpirun -np $k /usr/bin/time -f "rank-cpu %U %S" "$DSMC" ensemble "$S" -o "$W/o$k-$rep" $args >"$W/log$k-$rep" 2>&1
    end=$(date +%s.%N)
    echo "k=$k rep=$rep wall=$(echo "$end - $start" | bc) $(grep rank-cpu "$W/log$k-$rep" | tr '\n' ' ') load=$(cut -d' ' -f1 /proc/loadavg)"
  done
done
