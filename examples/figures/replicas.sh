#!/bin/sh
# Independent replicas (different seeds) of the cheap tail figures, for the
# local-exponent analysis (examples/figures/local.py): the spread between
# replicas is the error band, which the correlated snapshots of one run
# cannot give.
# Usage: examples/figures/replicas.sh DSMC_BINARY WORKDIR [NREP] [STAGE ...]
#   stages: fig1r chi chi3d chi05 chi3d05 source (default: all; chi05 and
#   chi3d05 are the chi scenes at alpha = 0.5; ~2-15 CPU s per replica each).
#   Fig. 2's replicas are `dsmc ensemble` campaigns: fig2-campaign.sh.
set -e
DSMC=${1:?usage: replicas.sh path/to/dsmc workdir [nrep] [stage ...]}
W=${2:?usage: replicas.sh path/to/dsmc workdir [nrep] [stage ...]}
NREP=${3:-4}
shift 2; [ $# -gt 0 ] && shift
HERE=$(cd "$(dirname "$0")" && pwd)
STAGES=${*:-fig1r chi chi3d chi05 chi3d05 source}
mkdir -p "$W/rep"
run() { # outdir scene overrides...
  o=$1; s=$2; shift 2
  /usr/bin/time -f "cpu %U %S" -o "$W/rep/$o.time" "$DSMC" run "$HERE/$s" -o "$W/rep/$o" "$@" \
    > "$W/rep/$o.log"
  echo "$o: $(cat "$W/rep/$o.time")"
}
i=1
while [ "$i" -le "$NREP" ]; do
  seed=$((100 + i))
  for st in $STAGES; do case $st in
  fig1r)  for th in 0 0.5 1; do
            run fig1r-theta$th-r$i fig1r-nf-1d.ini nf.theta=$th system.seed=$seed; done ;;
  chi)    run chi-hard-2d-r$i chi-wn-hard-2d.ini system.seed=$seed ;;
  chi3d)  run chi-hard-3d-r$i chi-wn-hard-3d.ini system.seed=$seed ;;
  chi05)  run chi-hard-2d-a0.5-r$i chi-wn-hard-2d.ini kernel.alpha=0.5 system.seed=$seed ;;
  chi3d05) run chi-hard-3d-a0.5-r$i chi-wn-hard-3d.ini kernel.alpha=0.5 system.seed=$seed ;;
  source) run source-1d-r$i source-1d.ini system.seed=$seed ;;
  *) echo "replicas.sh: unknown stage '$st'" >&2; exit 2 ;;
  esac; done
  i=$((i + 1))
done
