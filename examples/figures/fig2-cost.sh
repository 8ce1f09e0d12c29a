#!/bin/sh
# Accuracy against cost at nu = -2 (Fig. 2, alpha = 0.5): the knobs one at a
# time around the campaign's point (N = 2000, gcut = 0.05, 5000 time units),
# each a `dsmc ensemble` of fig2-campaign.sh:
#   run length 1250, 2500 (5000 is the campaign's), 4 replicas
#   N 500, 1000 (2000 is the campaign's), 4 replicas
#   gcut 0.05, 0.01, 0.003, 0.001 at N = 500 and 20 time units, 2 replicas:
#     the cut's share eps and the CPU time per unit time (the cost of a small
#     gcut) from short runs; the tail has no time to fill in 20 time units.
# examples/figures/local.py reads them (fig2-exponents.tsv, one row each).
# Usage: examples/figures/fig2-cost.sh DSMC WORKDIR   (about 2 CPU minutes)
set -e
DSMC=${1:?usage: fig2-cost.sh path/to/dsmc workdir}
W=${2:?usage: fig2-cost.sh path/to/dsmc workdir}
C=$(dirname "$0")/fig2-campaign.sh
for G in 0.05 0.01 0.003 0.001; do sh "$C" "$DSMC" "$W" 2 20 500 $G 0.5; done
for T in 1250 2500; do sh "$C" "$DSMC" "$W" 4 $T 2000 0.05 0.5; done
for N in 500 1000; do sh "$C" "$DSMC" "$W" 4 5000 $N 0.05 0.5; done
