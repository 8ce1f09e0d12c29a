#!/bin/sh
# The example sweep of doc/campaigns.md: a2 against alpha for 3D Maxwell
# molecules under white noise, 9 points x 4 replicas, beside the exact a2
# from the theory module (`dsmc theory`).  Writes
#   doc/results/campaign-a2-maxwell-3d.tsv         the merged summary.tsv
#   doc/results/campaign-a2-maxwell-3d-exact.tsv   the exact curve
#   doc/figures/campaign-a2-maxwell-3d.png
# usage (from the source tree top): examples/campaigns/run.sh DSMC [WORKDIR] [RANKS]
# About 30 CPU seconds; RANKS > 1 runs it under mpirun.
set -e
DSMC=${1:?usage: run.sh path/to/dsmc [workdir] [ranks]}
W=${2:-/tmp/campaign-a2}
K=${3:-1}
HERE=$(cd "$(dirname "$0")" && pwd)
TOP=$(cd "$HERE/../.." && pwd)
SC=$HERE/a2-maxwell-3d.ini
run="$DSMC"
[ "$K" -gt 1 ] && run="mpirun -np $K $DSMC"
$run ensemble "$SC" -o "$W" --replicas 4 --sweep kernel.alpha=0.1:0.9:0.1 --average-from 100
mkdir -p "$TOP/doc/results" "$TOP/doc/figures"
cp "$W/summary.tsv" "$TOP/doc/results/campaign-a2-maxwell-3d.tsv"
EX=$TOP/doc/results/campaign-a2-maxwell-3d-exact.tsv
printf 'alpha\ta2_exact\n' > "$EX"
for i in $(seq 0 50); do
  a=$(printf "%.2f" "$(echo "$i / 50" | bc -l)")
  a2=$("$DSMC" theory "$SC" kernel.alpha="$a" | sed -n 's/.*exact <c^4>\/<c^2>^2 = [0-9.]*, a2 = \([-0-9.e]*\).*/\1/p')
  [ -n "$a2" ] && printf '%s\t%s\n' "$a" "$a2" >> "$EX"
done
gnuplot -e "res='$TOP/doc/results'; out='$TOP/doc/figures'" "$HERE/plot.gp"
echo "run.sh: $TOP/doc/figures/campaign-a2-maxwell-3d.png"
