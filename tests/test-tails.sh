#!/bin/sh
# examples/tails/fig1l-series.py on a synthetic campaign whose answer is
# exact: replica histograms are ln f = C - beta c^b + sum_j beta_j c^(b_j)
# + chi_r ln c with the theory module's own terms (at the replicas' mean
# <<g^1.5>>) and chi_r = chi0 +- delta, so every window's fit returns chi_r
# to rounding, the replica mean chi0 and its standard error delta.  Also
# the script's refusal of a campaign with one replica, and
# examples/tails/source-series.py on two exact power laws around the
# theory's source exponent.
# Run by `make check` from the top build directory.
top=$(cd "$(dirname "$0")/.." && pwd)
py=/usr/bin/python3
tmp=${TMPDIR:-/tmp}/dsmc-tails-$$
. "$(dirname "$0")/tap.sh"
if ! "$py" -c 'import numpy' 2>/dev/null; then
  echo "1..0 # SKIP $py with numpy not found"; exit 0
fi
lib=$(ls "$PWD"/libdsmc/.libs/libdsmc.so 2>/dev/null)
if [ -z "$lib" ] || nm -D "$lib" 2>/dev/null | grep -q __asan_init; then
  echo "1..0 # SKIP no loadable libdsmc.so (sanitizer build or not built)"; exit 0
fi
export DSMC_LIBRARY="$lib" PYTHONPATH="$top/python" PYTHONDONTWRITEBYTECODE=1
mkdir -p "$tmp"
trap '[ -n "$KEEP" ] || rm -rf "$tmp"' EXIT

"$py" - "$tmp" <<'PYEOF'
import math, os, sys
from dsmc import theory
tmp = sys.argv[1]
gms = (1.52, 1.54)                       # the replicas' <<g^1.5>>, mean 1.53
terms = theory.tail_terms(2, -0.5, 0.5, -0.5, sum(gms) / 2)
for i, (gm, chi) in enumerate(zip(gms, (-0.30, -0.40))):   # chi0 -0.35, delta 0.05
    r = os.path.join(tmp, "camp", "point-0000", "r%02d" % i)
    os.makedirs(r)
    with open(os.path.join(r, "scene.ini"), "w") as f:   # <<g^1.5>> from hist_from on
        f.write("[system]\ndim = 2\n\n[observe]\nhist_from = 60\n")
    with open(os.path.join(r, "timeseries.tsv"), "w") as f:
        f.write("t\tg^1.5\n")
        for t in (0, 50, 60, 100, 400):
            f.write("%g\t%.17g\n" % (t, gm if t >= 60 else 9.0))   # before t = 60 ignored
    with open(os.path.join(r, "histogram.tsv"), "w") as f:
        f.write("c_lo\tc_hi\tc\tf\tf_err\tcount\n")
        for k in range(-20, 32):          # 20 bins a decade, c = 0.1 ... 37
            c = 10 ** ((k + 0.5) / 20)
            lnf = 1.0 - terms["beta"] * c ** terms["b"] + chi * math.log(c)
            lnf += sum(bj * c ** b for b, bj in zip(terms["b_j"], terms["beta_j"]))
            f.write("%g\t%g\t%.17g\t%.17g\t%.17g\t1\n"
                    % (10 ** (k / 20), 10 ** ((k + 1) / 20), c, math.exp(lnf),
                       0.01 * (1 + c) * math.exp(lnf)))
PYEOF
"$py" "$top/examples/tails/fig1l-series.py" "$tmp/out.tsv" "$tmp/camp/point-0000" 2>"$tmp/err"
rc=$?
check "fig1l-series.py runs on a two-replica campaign (rc 0)" "[ $rc -eq 0 ]"
check "every window: replica mean chi = -0.35 and SE = 0.05 to 1e-9, beside the series' chi" \
  "awk -F'\t' 'NR > 2 { n++; if (\$3 != 2 || (\$4 + 0.35)^2 > 1e-18 || (\$5 - 0.05)^2 > 1e-18 ||
     (\$6 + 0.3141)^2 > 1e-8) bad++ } END { exit !(n >= 10 && !bad) }' '$tmp/out.tsv'"
check "the header names the replicas and the mean <<g^1.5>> = 1.53" \
  "head -1 '$tmp/out.tsv' | grep -q '^# 2 replicas; <<g^1.5>> = 1.53000'"
rm -rf "$tmp/camp/point-0000/r01"
"$py" "$top/examples/tails/fig1l-series.py" "$tmp/one.tsv" "$tmp/camp/point-0000" 2>"$tmp/err1"
rc=$?
check "one replica: refused (rc != 0) with a message naming the folder" \
  "[ $rc -ne 0 ] && grep -q 'need at least two replica folders' '$tmp/err1'"

# source-series.py: two replicas with h = c^-(a -+ 0.02), a = the theory's
# s* + d + nu for hard spheres in d = 3: mean a and SE 0.02 in every window
"$py" - "$tmp" <<'PYEOF'
import math, os, sys
from dsmc import theory
tmp = sys.argv[1]
a = float(theory.root_source(3, 1.0, 0.5, 1.0).a)
for i, ai in enumerate((a - 0.02, a + 0.02)):
    r = os.path.join(tmp, "src", "point-0000", "r%02d" % i)
    os.makedirs(r)
    with open(os.path.join(r, "histogram.tsv"), "w") as f:
        f.write("c_lo\tc_hi\tc\tf\tf_err\tcount\n")
        for k in range(-20, 36):          # 20 bins a decade, c = 0.1 ... 60
            c = 10 ** ((k + 0.5) / 20)
            h = c ** -ai
            f.write("%g\t%g\t%.17g\t%.17g\t%.17g\t1\n"
                    % (10 ** (k / 20), 10 ** ((k + 1) / 20), c, h, 0.02 * h * (1 + c / 10)))
open(os.path.join(tmp, "a"), "w").write("%.5f\n" % a)
PYEOF
"$py" "$top/examples/tails/source-series.py" "$tmp/src.tsv" "hard-3d:$tmp/src/point-0000" \
  2>"$tmp/err2"
rc=$?
check "source-series.py runs on a two-replica campaign (rc 0)" "[ $rc -eq 0 ]"
check "every window: mean a = s* + d + nu of hard spheres d = 3 (5.4377), SE 0.02" \
  "awk -F'\t' -v a=\$(cat '$tmp/a') 'NR > 1 { n++; if (\$2 != a || (\$6 - a)^2 > 1e-9 ||
     (\$7 - 0.02)^2 > 1e-9 || \$8^2 > 1e-4) bad++ } END { exit !(n == 5 && !bad && a > 5.43 && a < 5.44) }' '$tmp/src.tsv'"
echo "1..$n"
