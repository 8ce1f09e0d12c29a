#!/bin/sh
# The reduction's bias on a2 in the cooling state of hard spheres (d = 3,
# alpha = 0.5): the weighted mode (N = 20000 at the start, default
# [weights]) against plain DSMC given about the same CPU time (N = 2e5,
# more collisions per particle).  Each run's a2 is the mean of its rows
# from 20 collisions per particle on, with the standard error from 10
# batch means; the script prints both, their difference in combined
# standard errors, and each run's CPU seconds.
#   [SEED=7] sh tests/bench/weights-a2-bias.sh BUILD OUTDIR [weighted collisions] [plain collisions]
set -eu
build=$1 out=$2 wc=${3:-400} pc=${4:-3000} seed=${SEED:-7}
dsmc=$build/examples/dsmc/dsmc
mkdir -p "$out"
scene=$out/hs-cooling.ini
printf '[system]\ndim = 3\nparticles = 20000\nseed = %s\n[kernel hard]\nalpha = 0.5\n[run]\ncollisions = %s\n[observe]\nevery = 1\na2 = yes\n' "$seed" "$wc" >"$scene"
cp "$scene" "$out/hs-weighted.ini"
printf '[weights]\n' >>"$out/hs-weighted.ini"
"$dsmc" run "$out/hs-weighted.ini" -o "$out/weighted" >/dev/null
"$dsmc" run "$scene" -o "$out/plain" system.particles=200000 run.collisions="$pc" >/dev/null
stats() { # folder: mean, SE (10 batch means) of a2 from 20 collisions per particle on
  awk -F'\t' 'NR == 1 { for (k = 1; k <= NF; k++) if ($k == "a2") c = k; next }
    $2 >= 20 { x[n++] = $c }
    END { b = int(n / 10); for (k = 0; k < 10; k++) { s = 0; for (i = 0; i < b; i++) s += x[k * b + i]; m[k] = s / b; t += m[k] }
          t /= 10; for (k = 0; k < 10; k++) v += (m[k] - t)^2; printf "%.6f %.6f %d\n", t, sqrt(v / 9 / 10), n }' "$1/timeseries.tsv"
}
set -- $(stats "$out/weighted") $(stats "$out/plain")
cw=$(sed -n 's/^cpu_seconds	//p' "$out/weighted/run.tsv")
cp=$(sed -n 's/^cpu_seconds	//p' "$out/plain/run.tsv")
printf 'mode\ta2\tse\trows\tcpu_seconds\n'
printf 'weighted\t%s\t%s\t%s\t%s\n' "$1" "$2" "$3" "$cw"
printf 'plain\t%s\t%s\t%s\t%s\n' "$4" "$5" "$6" "$cp"
awk -v a="$1" -v sa="$2" -v b="$4" -v sb="$5" 'BEGIN { printf "difference\t%.6f\t%.6f\t%.2f combined SE\n", a - b, sqrt(sa^2 + sb^2), (a - b) / sqrt(sa^2 + sb^2) }'
