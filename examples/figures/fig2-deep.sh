#!/bin/sh
# Fig. 2 deeper into the tail at alpha = 0.2, 0.5, 0.8: the campaign of
# fig2-campaign.sh (cut compensated, gcut = 0.05, split flows, histogram over
# the later half) with runs four to six times longer and twice the particles.
# The tail at c fills on the noise's diffusion time ~c^2/(4D), so the fill
# front moves as the square root of the run length; alpha = 0.8 has half the
# D of alpha = 0.5 and gets 30000 time units instead of 20000.
#   alpha 0.2, 0.5: N = 4000, 20000 time units, 6 replicas
#   alpha 0.8:      N = 4000, 30000 time units, 4 replicas
# About 45 CPU minutes (the cpu_s of set deep in doc/results/fig2-exponents.tsv);
# the three ensembles run side by side.  Resumable like every `dsmc ensemble`.
# Usage: examples/figures/fig2-deep.sh DSMC WORKDIR
set -e
DSMC=${1:?usage: fig2-deep.sh path/to/dsmc workdir}
W=${2:?usage: fig2-deep.sh path/to/dsmc workdir}
C=$(dirname "$0")/fig2-campaign.sh
sh "$C" "$DSMC" "$W" 6 20000 4000 0.05 0.2 & p1=$!
sh "$C" "$DSMC" "$W" 6 20000 4000 0.05 0.5 & p2=$!
sh "$C" "$DSMC" "$W" 4 30000 4000 0.05 0.8 & p3=$!
s=0
for p in $p1 $p2 $p3; do wait "$p" || s=1; done
exit $s
