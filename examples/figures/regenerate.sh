#!/bin/sh
# Regenerates every number and plot of doc/results.md into OUTDIR (results/
# for the TSVs, figures/ for the PNGs, work/ for the raw runs), never over the
# tracked doc/ unless OUTDIR is the doc folder itself (then the raw runs go to
# BUILD_DIR/figures/work).  `make figures` runs it
# with OUTDIR = BUILD/figures.  About 145 CPU minutes (measured, doc/results.md
# "CPU used"): fig2 90 (its deep campaign 77 of them; FIG2_DEEP=no in the
# environment skips it), tails 36, weights 8, replicas 4, source 3, others about 3.  The
# `dsmc ensemble` campaigns (fig2, hard, source) resume: rerun into the same
# OUTDIR, finished ones cost nothing, so a stage cut off is continued by
# running it again.
# Usage: examples/figures/regenerate.sh BUILD_DIR OUTDIR [STAGE ...]
#   stages: demo accuracy hard figures inset replicas fig2 local source weights tails campaign
#   (default: all, in this order; local reads what replicas and fig2 made)
set -e
B=${1:?usage: regenerate.sh build_dir outdir [stage ...]}
O=${2:?usage: regenerate.sh build_dir outdir [stage ...]}
shift 2
HERE=$(cd "$(dirname "$0")" && pwd)
TOP=$(cd "$HERE/../.." && pwd)
B=$(cd "$B" && pwd)
DSMC=$B/examples/dsmc/dsmc
PY=/usr/bin/python3              # Debian's, which has numpy
[ -x "$PY" ] || PY=python3
[ -x "$DSMC" ] || { echo "regenerate.sh: $DSMC not found: build first" >&2; exit 1; }
STAGES=${*:-demo accuracy hard figures inset replicas fig2 local source weights tails campaign}
for st in $STAGES; do        # all known before anything is written
  case $st in demo|accuracy|hard|figures|inset|replicas|fig2|local|source|weights|campaign) ;;
  *) echo "regenerate.sh: unknown stage '$st' (stages: demo accuracy hard figures inset replicas fig2 local source weights tails campaign)" >&2
     exit 2 ;;
  esac
done
mkdir -p "$O/results" "$O/figures"
O=$(cd "$O" && pwd)
# the raw runs: OUTDIR/work, but never inside the source tree's doc/ (they
# are hundreds of MB): with OUTDIR = doc they go to BUILD_DIR/figures/work,
# where a `make figures` before has left them, so its campaigns resume
WK=$O/work
[ "$O" = "$TOP/doc" ] && WK=$B/figures/work
mkdir -p "$WK"
cd "$TOP"
for st in $STAGES; do
  echo "== $st"
  case $st in
  demo)     "$DSMC" run examples/scenes/demo-hcs-disks.ini -o "$WK/demo" >"$WK/demo.log"
            gnuplot -e "outdir='$WK/demo'" examples/plot-demo.gp
            cp "$WK/demo/demo.png" "$O/figures/demo.png" ;;
  accuracy) sh examples/accuracy-cost/run.sh "$DSMC" "$WK/accuracy-cost" "$O/results" >/dev/null
            python3 examples/accuracy-cost/summarize.py "$O/results/accuracy-cost.tsv"
            gnuplot -e "res='$O/results'; out='$O/figures'" examples/accuracy-cost/plot.gp ;;
  hard)     sh examples/accuracy-cost/hard-run.sh "$DSMC" "$WK/accuracy-cost-hard"
            "$PY" examples/accuracy-cost/hard-analyze.py "$WK/accuracy-cost-hard" "$O/results"
            gnuplot -e "res='$O/results'; out='$O/figures'" examples/accuracy-cost/hard-plot.gp ;;
  figures)  sh examples/figures/run.sh "$DSMC" "$WK/figures"
            python3 examples/figures/analyze.py "$WK/figures" "$O/results"
            gnuplot -e "res='$O/results'; out='$O/figures'" examples/figures/plots.gp ;;
  inset)    sh examples/figures/fig2-inset.sh "$B" "$O/results/fig2-inset.tsv" ;;
  replicas) sh examples/figures/replicas.sh "$DSMC" "$WK/figures" 4 ;;
  weights)  sh examples/weights/run.sh "$B" "$WK/weights" "$O/results" "$O/figures" ;;
  tails)    # the tracked campaigns live in doc/campaigns (small files), so
            # that later runs add blocks of replicas to them
            CA=$WK/campaigns; [ "$O" = "$TOP/doc" ] && CA=$TOP/doc/campaigns
            sh examples/tails/run.sh "$B" "$CA" "$O/results" "$O/figures" "${TAILS_BLOCKS:-2}" ;;
  fig2)     sh examples/figures/fig2-campaign.sh "$DSMC" "$WK/figures/fig2/main"
            [ "${FIG2_DEEP:-yes}" = no ] || sh examples/figures/fig2-deep.sh "$DSMC" "$WK/figures/fig2/deep"
            sh examples/figures/fig2-cost.sh "$DSMC" "$WK/figures/fig2/cost" ;;
  local)    "$PY" examples/figures/local.py "$WK/figures" "$O/results"
            gnuplot -e "res='$O/results'; out='$O/figures'" examples/figures/local.gp
            gnuplot -e "res='$O/results'; out='$O/figures'" examples/figures/fig2-inset.gp
            gnuplot -e "res='$O/results'; out='$O/figures'" examples/figures/fig2.gp
            "$PY" examples/figures/fig2-tables.py "$O/results" ;;   # results.md's Fig. 2 tables
  source)   sh examples/figures/source-finite-n.sh "$DSMC" "$WK/source" 4
            "$PY" examples/figures/source-finite-n.py "$DSMC" "$WK/source" "$O/results"
            gnuplot -e "res='$O/results'; out='$O/figures'" examples/figures/source-finite-n.gp ;;
  campaign) sh examples/campaigns/run.sh "$DSMC" "$O" >"$WK/campaign.log" ;;   # doc/campaigns.md
  esac
done
echo "regenerate.sh: results in $O/results, plots in $O/figures"
