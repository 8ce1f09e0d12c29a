#!/bin/sh
# Reproduces the seed's figures (and the chi_WN measurement) with libdsmc.
# Usage: examples/figures/run.sh DSMC_BINARY [WORKDIR] [STAGE ...]
#   WORKDIR: where the runs go (default: out/figures/runs in the source tree)
#   stages: fig1r fig1l fig2 chi chilong source (default: all; about 4 CPU minutes
#   in total: fig2 114 s, chi 14 s, chilong 56 s, fig1r 25 s, fig1l 20 s, source 6 s,
#   the cpu_s recorded in doc/results on the 2-core development machine)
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
STAGES=${*:-fig1r fig1l fig2 chi chilong source}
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
fig2)  # D = lambda_2/(4d) = lambda_2/8 per alpha (lambda_2 from dsmc theory)
       for a in 0.2 0.5 0.8; do
         l2=$("$DSMC" theory "$HERE/fig2-wn-threshold-2d.ini" kernel.alpha=$a |
              sed -n 's/.*lambda_2 = 2 p q beta_(sigma+2) = \([0-9.e+-]*\).*/\1/p')
         run fig2-alpha$a fig2-wn-threshold-2d.ini kernel.alpha=$a wn.D=$(echo "$l2/8" | bc -l) \
             system.particles=10000 run.duration=2000
       done
       # cut-off check at alpha = 0.5 (smaller N)
       for gc in 0.1 0.025; do
         run fig2-alpha0.5-gcut$gc fig2-wn-threshold-2d.ini wn.D=0.0198943679 kernel.gcut=$gc
       done ;;
chi)   run chi-hard-2d chi-wn-hard-2d.ini ;;
chilong) # 4x the statistics of 'chi', to reach further into the tail
       run chi-hard-2d-long chi-wn-hard-2d.ini system.particles=40000 run.duration=1200 system.seed=15 ;;
source) run source-1d source-1d.ini ;;
esac; done
