#!/bin/sh
# Fig. 2 deeper into the tail at alpha = 0.2, 0.5, 0.8: the campaign of
# fig2-campaign.sh (cut compensated, gcut = 0.05, split flows, histogram over
# the later half) with longer runs and more particles.
# - The tail at c fills on the noise's diffusion time ~c^2/(4D), so the fill
#   front moves as the square root of the run length; alpha = 0.8 has half
#   the D of alpha = 0.5 and needs the longest runs.
# - A long run needs a large N: at nu = -2 the temperature of a finite gas
#   does a random walk with no restoring drift, Var(dT) = kappa T dt / N
#   (kappa = 0.14, 0.11, 0.045 for alpha = 0.2, 0.5, 0.8, doc/results.md
#   section 4), and a replica collapses to T -> 0, where a unit of time costs
#   ~1/T, with probability exp(-2 N T0 / (kappa t)).  At N = 4000 and 20000
#   time units that was ~20 % per replica for alpha = 0.2 and 0.5 (one
#   alpha = 0.5 replica went from T = 0.45 to 0.017), ~5 % for alpha = 0.8
#   at 30000 (and one replica went to T = 0.023), so alpha = 0.2 runs at
#   N = 8000 and 12000 time units (~0.8 %), and alpha = 0.5, whose fit
#   window c = 5-12 needs the tail filled beyond c ~ 13 (20000 time units;
#   at 12000 it reached only the edge of the filled tail), at N = 12000 and
#   20000 (~0.3 %).  alpha = 0.8 keeps 24000 time units (its fill front) and
#   takes its statistics from many replicas: N = 8000 from the rule
#   N >~ kappa t ln(1/P) / (2 T0) (P = 5e-4 per replica); 4 replicas at
#   N = 6000 gave a 4.3 % error over c = 5-12.  20 replicas were planned;
#   the campaign was stopped on the clock (a rule fixed before it ran) with
#   9 finished, and the tracked set is those 9 (a rerun reuses them).
#   alpha 0.2: N = 8000, 12000 time units, 4 replicas
#   alpha 0.5: N = 12000, 20000 time units, 6 replicas
#   alpha 0.8: N = 8000, 24000 time units, 9 replicas
# About 77 CPU minutes (the cpu_s of set deep in doc/results/fig2-exponents.tsv);
# the three ensembles run side by side.  Resumable like every `dsmc ensemble`.
# Usage: examples/figures/fig2-deep.sh DSMC WORKDIR
set -e
DSMC=${1:?usage: fig2-deep.sh path/to/dsmc workdir}
W=${2:?usage: fig2-deep.sh path/to/dsmc workdir}
C=$(dirname "$0")/fig2-campaign.sh
sh "$C" "$DSMC" "$W" 4 12000 8000 0.05 0.2 & p1=$!
sh "$C" "$DSMC" "$W" 6 20000 12000 0.05 0.5 & p2=$!
sh "$C" "$DSMC" "$W" 9 24000 8000 0.05 0.8 & p3=$!
s=0
for p in $p1 $p2 $p3; do wait "$p" || s=1; done
exit $s
