#!/bin/sh
# Reproduces the seed's figures (and the chi_WN measurement) with libdsmc.
# Usage: examples/figures/run.sh DSMC_BINARY [WORKDIR] [STAGE ...]
#   WORKDIR: where the runs go (default: out/figures/runs in the source tree)
#   stages: fig1r fig1l chi chilong source (default: all; about 2 CPU minutes
#   in total: chi 14 s, chilong 56 s, fig1r 25 s, fig1l 20 s, source 6 s,
#   the cpu_s recorded in doc/results on the 2-core development machine).
#   Fig. 2 has its own campaign scripts (fig2-campaign.sh, fig2-deep.sh).
# Then, from the source tree top (results and plots go to out/figures, not doc/):
#   python3 examples/figures/analyze.py out/figures/runs    # TSVs into out/figures/results
#   gnuplot examples/figures/plots.gp                       # PNGs into out/figures
# To replace the tracked files in doc/ instead, say so:
#   python3 examples/figures/analyze.py out/figures/runs --doc
#   gnuplot -e "res='doc/results'; out='doc/figures'" examples/figures/plots.gp
# Needs GNU time (/usr/bin/time) and bc; ./quickstart installs both.
set -e
DSMC=${1:?usage: run.sh path/to/dsmc [workdir] [stage ...]}
HERE=$(cd "$(dirname "$0")" && pwd)
W=${2:-$HERE/../../out/figures/runs}
shift; [ $# -gt 0 ] && shift
[ -x /usr/bin/time ] || { echo "run.sh: needs GNU time as /usr/bin/time (apt-get install time)" >&2; exit 1; }
command -v bc >/dev/null || { echo "run.sh: needs bc (apt-get install bc)" >&2; exit 1; }
STAGES=${*:-fig1r fig1l chi chilong source}
mkdir -p "$W"
run() { # outdir scene overrides...
  o=$1; s=$2; shift 2
  /usr/bin/time -f "cpu %U %S" -o "$W/$o.time" "$DSMC" run "$HERE/$s" -o "$W/$o" "$@" > "$W/$o.log"
  echo "$o: $(cat "$W/$o.time") $(tail -1 "$W/$o.log")"
}
for st in $STAGES; do case $st in
fig1r) for th in 0 0.5 1; do
         run fig1r-theta$th fig1r-nf-1d.ini nf.theta=$th; done ;;
fig1l) for gc in 0.05 0.02; do
         run fig1l-gcut$gc fig1l-wn-soft-2d.ini kernel.gcut=$gc; done ;;
chi)   run chi-hard-2d chi-wn-hard-2d.ini ;;
chilong) # 4x the statistics of 'chi', to reach further into the tail
       run chi-hard-2d-long chi-wn-hard-2d.ini system.particles=40000 run.duration=1200 system.seed=15 ;;
source) run source-1d source-1d.ini ;;
esac; done
