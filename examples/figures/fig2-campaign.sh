#!/bin/sh
# Seed Fig. 2 with replicas: WN at the stability threshold (d = 2, nu = -2,
# sigma = 1) at six values of alpha, one `dsmc ensemble` per alpha (D depends
# on alpha, so alpha cannot be a sweep), two ensembles at a time.
# The cut-off drops the dissipation of pairs with g < gcut v0, a fraction
# eps = pi gcut^2 int f^2 d^2c of lambda_2/2; D = (1 - eps) lambda_2 / (4d)
# puts it back, so v0 does not drift.  eps at gcut = 0.05 per alpha is the
# one local.py measured from the histograms of a first campaign that used
# 1.05 gcut^2 for every alpha (doc/results.md, section 4); it scales as gcut^2.
# The compensated steady state has the TE root with lambda_2 (1 - eps): a
# relative shift of +0.7 eps (+0.1 to +0.4 % here).
# Usage: examples/figures/fig2-campaign.sh DSMC WORKDIR [REPLICAS [DURATION [N [GCUT [ALPHAS]]]]]
#   defaults: 4 replicas, 5000 time units (histogram over the later half),
#   N = 2000, gcut = 0.05, alphas 0.1 0.2 0.35 0.5 0.65 0.8: about 7 CPU minutes.
set -e
DSMC=${1:?usage: fig2-campaign.sh path/to/dsmc workdir [replicas [duration [N [gcut [alphas]]]]]}
W=${2:?usage: fig2-campaign.sh path/to/dsmc workdir [replicas [duration [N [gcut [alphas]]]]]}
R=${3:-4}; T=${4:-5000}; N=${5:-2000}; G=${6:-0.05}
ALPHAS=${7:-0.1 0.2 0.35 0.5 0.65 0.8}
HERE=$(cd "$(dirname "$0")" && pwd)
SC=$HERE/fig2-wn-threshold-2d.ini
command -v bc >/dev/null || { echo "fig2-campaign.sh: needs bc" >&2; exit 1; }
mkdir -p "$W"
one() { # alpha
  case $1 in      # eps measured at gcut = 0.05 (fig2-exponents.tsv, eps_cut)
    0.1) e5=0.00529 ;; 0.2) e5=0.00427 ;; 0.35) e5=0.00375 ;; 0.5) e5=0.00304 ;;
    0.65) e5=0.00227 ;; 0.8) e5=0.00170 ;; *) e5=0.00262 ;;
  esac
  eps=$(echo "$e5 * ($G / 0.05)^2" | bc -l)
  l2=$("$DSMC" theory "$SC" kernel.alpha=$1 |
       sed -n 's/.*lambda_2 = 2 p q beta_(sigma+2) = \([0-9.e+-]*\).*/\1/p')
  D=$(echo "(1 - $eps) * $l2 / 8" | bc -l)
  "$DSMC" ensemble "$SC" -o "$W/fig2-a$1-N$N-g$G-T$T" --replicas "$R" kernel.alpha=$1 kernel.gcut=$G \
      wn.D=$D system.particles=$N run.duration=$T run.flows=split observe.every=2 \
      observe.hist_from=$(echo "$T / 2" | bc -l) --average-from $(echo "$T / 2" | bc -l) \
      > "$W/fig2-a$1-N$N-g$G-T$T.log" 2>&1 || { echo "alpha $1: failed, see $W/fig2-a$1-N$N-g$G-T$T.log" >&2; return 1; }
  echo "alpha $1 (D = $D): $(tail -1 "$W/fig2-a$1-N$N-g$G-T$T/summary.tsv" | awk -F'\t' '{print "cpu_s", $(NF-1)}')"
}
pids=""
for a in $ALPHAS; do
  one "$a" & pids="$pids $!"
  set -- $pids
  if [ $# -ge 2 ]; then wait "$1"; shift; pids="$*"; fi
done
wait
