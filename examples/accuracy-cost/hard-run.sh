#!/bin/sh
# Accuracy vs cost for the stationary a2 of white-noise-driven hard spheres
# (wn-hard-3d.ini: d = 3, alpha = 0.5), three `dsmc ensemble` campaigns:
#   reference  exact flows, N = 5000, 4 replicas of 1050 time units
#              (about one collision per particle per unit time)
#   dt         split flows, dt_collisions = 0.25 ... 4 mean free times,
#              N = 5000, 4 replicas, observed every 4 (a step never spans
#              an observation)
#   N          exact flows, N = 50, 200, 1000, 16 replicas
# The run-length knob comes from the reference's replicas (hard-analyze.py
# averages each over windows of 30 ... 1000 time units).  All runs average
# from t = 50 on (a2 relaxes within a few mean free times).  The runs are
# in physical time: run in collisions per particle, a split run comes out
# 5-13 % too hot (doc/results.md, section 9).
# Usage: examples/accuracy-cost/hard-run.sh DSMC WORKDIR   (about 1.5 CPU minutes)
set -e
DSMC=${1:?usage: hard-run.sh path/to/dsmc workdir}
W=${2:?usage: hard-run.sh path/to/dsmc workdir}
SC=$(cd "$(dirname "$0")" && pwd)/wn-hard-3d.ini
mkdir -p "$W"
ens() { # name args...
  n=$1; shift
  "$DSMC" ensemble "$SC" -o "$W/$n" --average-from 50 "$@" > "$W/$n.log" 2>&1 ||
    { echo "hard-run.sh: $n failed, see $W/$n.log" >&2; exit 1; }
  echo "$n: done"
}
ens reference --replicas 4 run.duration=1050
ens dt --replicas 4 run.duration=1050 run.flows=split observe.every=4 --sweep run.dt_collisions=0.25,0.5,1,2,4
ens N --replicas 16 run.duration=1050 --sweep system.particles=50,200,1000
