#!/bin/sh
# The seed's open tail predictions in the weighted mode.  Each case runs in
# blocks of 8 replicas; a block is a `dsmc ensemble` campaign of its own
# (system.stream = 8 x block) in CAMPAIGNS/CASE/bNN, so rerunning resumes
# it and raising BLOCKS adds replicas without touching the finished ones.
# Usage: run.sh BUILD CAMPAIGNS RESULTS FIGURES [BLOCKS]   (BLOCKS default 2)
# Cases: fig1l (Fig. 1 left, chi of the sub-leading series): about 40 CPU s
# per replica, 5.5 CPU minutes per block; fig1l-late (the same, histogram
# from t = 200 to 600): about 55 CPU s per replica, 7.5 CPU minutes per
# block; source (the energy source's exponent, four scenes, one block of 8
# each): about 12 CPU minutes.
set -e
B=${1:?usage: run.sh BUILD CAMPAIGNS RESULTS FIGURES [BLOCKS]}
C=${2:?campaigns folder}; R=${3:?results folder}; F=${4:?figures folder}; NB=${5:-2}
HERE=$(cd "$(dirname "$0")" && pwd)
B=$(cd "$B" && pwd)
DSMC=$B/examples/dsmc/dsmc
# the analysis uses the theory module through the source tree's package
export PYTHONPATH="$HERE/../../python${PYTHONPATH:+:$PYTHONPATH}"
export DSMC_LIBRARY="$B/libdsmc/.libs/libdsmc.so"
PY=/usr/bin/python3
[ -x "$PY" ] || PY=python3
mkdir -p "$R" "$F"

# fig1l_blocks CASE STREAM0 [SED_EXPRESSION ...]: NB blocks of 8 replicas of
# the Fig. 1 left scene, edited by the sed expressions, in $C/CASE/bNN, block
# b on system.stream STREAM0 + 8 b; leaves their points in $points.  A
# block's scene is written once, so a resumed campaign finds the same text.
fig1l_blocks() {
  kind=$1 stream0=$2
  shift 2
  mkdir -p "$C/$kind"
  points=
  b=0
  while [ $b -lt "$NB" ]; do
    name=$(printf b%02d $b)
    scene=$C/$kind/scene-$name.ini
    [ -f "$scene" ] || sed -e "s/^seed = 3$/seed = 3\nstream = $((stream0 + 8 * b))/" "$@" \
      "$HERE/fig1l-weighted-2d.ini" > "$scene"
    (cd "$C/$kind" && "$DSMC" ensemble "scene-$name.ini" -o "$name" --replicas 8 >/dev/null)
    points="$points $C/$kind/$name/point-0000"
    b=$((b + 1))
  done
}

fig1l_blocks fig1l 0
"$PY" "$HERE/fig1l-series.py" "$R/fig1l-series.tsv" $points
gnuplot -e "res='$R'; out='$F'" "$HERE/fig1l-series.gp"

# the same case with the histogram from t = 200 to 600 (a check on the
# start-up: results.md 12a), its own streams
fig1l_blocks fig1l-late 800 -e "s/^duration = 400$/duration = 600/" \
  -e "s/^hist_from = 60$/hist_from = 200/"
"$PY" "$HERE/fig1l-series.py" "$R/fig1l-series-late.tsv" $points

# the energy source's cascade tail, d = 2, 3, Maxwell molecules and hard
# disks and spheres: section 8's scenes at N = 5000 with a [weights]
# section (events of at most 1 % of a starting particle's weight)
cases=
for case in maxwell-2d maxwell-3d hard-2d hard-3d; do
  mkdir -p "$C/source-$case"
  scene=$C/source-$case/scene-b00.ini
  [ -f "$scene" ] || { sed "s/^particles = 20000$/particles = 5000/" \
      "$HERE/../figures/source-$case.ini"; cat "$HERE/source-weights.ini"; } > "$scene"
  (cd "$C/source-$case" && "$DSMC" ensemble scene-b00.ini -o b00 --replicas 8 >/dev/null)
  cases="$cases $case:$C/source-$case/b00/point-0000"
done
"$PY" "$HERE/source-series.py" "$R/source-weighted.tsv" $cases
