#!/bin/sh
# The Fig. 2 analysis of `make figures` (examples/figures/local.py and its
# gnuplot scripts) on a synthetic campaign whose answer is exact: two
# replicas whose histograms are the power laws c^-(a+d) and c^-(a-d) with
# Poisson-like errors, so every local slope and every window fit is a+d and
# a-d to rounding, their replica mean a and its standard error d exactly.
# Also the drift and cut-share columns against their closed forms, the
# replicas' mean f(c), and the scripts' errors on bad use.
# Run by `make check` from the top build directory.
top=$(cd "$(dirname "$0")/.." && pwd)
py=/usr/bin/python3
tmp=${TMPDIR:-/tmp}/dsmc-figures-$$
. "$(dirname "$0")/tap.sh"
if ! "$py" -c 'import numpy' 2>/dev/null; then
  echo "1..0 # SKIP $py with numpy not found (local.py needs it)"; exit 0
fi
mkdir -p "$tmp/res"
trap '[ -n "$KEEP" ] || rm -rf "$tmp"' EXIT

# ---- a synthetic deep campaign at alpha = 0.5: a = 4.5 (the TE root the
# results folder's fig2-inset.tsv gives), d = 0.1; gcut = 0.05; log_v0 = r t
# with r = 2e-5; injected 2 t, lost 1.9 t (net heating 0.05)
"$py" - "$tmp" <<'EOF'
import math, os, sys
tmp = sys.argv[1]
with open(os.path.join(tmp, "res", "fig2-inset.tsv"), "w") as f:
    f.write("alpha\ts_star\ta\n0.5\t4.5\t4.5\n")
base = os.path.join(tmp, "w", "fig2", "deep", "fig2-a0.5-test", "point-0000")
for i, a in enumerate((4.6, 4.4)):
    r = os.path.join(base, f"r{i:02d}")
    os.makedirs(r)
    open(os.path.join(r, "replica.tsv"), "w").write("replica\tstatus\n%d\tok\n" % i)
    open(os.path.join(r, "run.tsv"), "w").write("key\tvalue\ncpu_seconds\t%g\n" % (10 + i))
    open(os.path.join(r, "scene.ini"), "w").write(
        "[system]\ndim = 2\nparticles = 4000\n[kernel custom]\nalpha = 0.5\nnu = -2\n"
        "gcut = 0.05\n[forcing wn]\nD = 0.0198\n[run]\nduration = 1000\n")
    with open(os.path.join(r, "histogram.tsv"), "w") as f:
        f.write("c_lo\tc_hi\tc\tf\tf_err\tcount\n")
        for k in range(-20, 15):          # 10 bins a decade, c = 0.01 ... 31.6
            lo, hi = 10 ** (k / 10), 10 ** ((k + 1) / 10)
            c = math.sqrt(lo * hi); fc = 0.3 * c ** -a
            count = 1000 if c < 25 else 5     # the last bins have too few counts
            f.write(f"{lo!r}\t{hi!r}\t{c!r}\t{fc!r}\t{fc / math.sqrt(count)!r}\t{count}\n")
    with open(os.path.join(r, "timeseries.tsv"), "w") as f:
        f.write("t\tT\tenergy_injected\tenergy_lost\tlog_v0\n")
        for t in range(0, 1001, 10):          # T = 1 + 1e-4 t: a closed-form kappa
            f.write(f"{t}\t{1 + 1e-4 * t!r}\t{2.0 * t!r}\t{1.9 * t!r}\t{2e-5 * t!r}\n")
EOF
"$py" "$top/examples/figures/local.py" "$tmp/w" "$tmp/res" >"$tmp/out" 2>&1
rc=$?
show "$tmp/out" | tail -5
check "local.py runs on a two-replica campaign (rc 0)" "[ $rc -eq 0 ]"

# the numbers against the exact answer
"$py" - "$tmp/res" >"$tmp/checks" 2>&1 <<'EOF'
import csv, math, os, sys
R = sys.argv[1]
def rows(name):
    with open(os.path.join(R, name)) as f:
        return list(csv.DictReader(f, delimiter="\t"))
def close(x, y, tol=1e-9): return abs(float(x) - y) <= tol * max(1, abs(y))
out = []
loc = [r for r in rows("local-exponents.tsv") if r["study"] == "fig2deep_a"]
out.append(("local slopes of set deep: 5-bin windows from c = 0.01 to 25, every one a = 4.5, replica error 0.1",
            len(loc) == 30 and all(close(r["local"], 4.5) and close(r["err_replicas"], 0.1)
                                   and r["replicas"] == "2" and close(r["theory"], 4.5) for r in loc)))
fits = {r["fit_cmin"]: r for r in rows("local-fits.tsv") if r["study"] == "fig2deep_a"}
out.append(("window fits 3-8, 4-11, 5-12, 8-20: exponent 4.5, error 0.1, ratio 1",
            sorted(fits) == ["3", "4", "5", "8"] and
            all(close(r["exponent"], 4.5) and close(r["err_replicas"], 0.1) and close(r["ratio"], 1)
                for r in fits.values())))
out.append(("fit_cmax is the window's end where the counts reach it (12, 20)",
            close(fits["5"]["fit_cmax"], 12) and close(fits["8"]["fit_cmax"], 20)))
e = rows("fig2-exponents.tsv")
out.append(("fig2-exponents.tsv: one row, set deep, N 4000, 2 replicas, cpu_s 21",
            len(e) == 1 and e[0]["set"] == "deep" and e[0]["N"] == "4000" and e[0]["replicas"] == "2"
            and close(e[0]["cpu_s"], 21)))
e = e[0]
out.append(("and its fit columns: fit_5_12 = 4.5 +- 0.1, local_c5.6 = 4.5",
            close(e["fit_5_12"], 4.5) and close(e["fit_err_5_12"], 0.1) and close(e["local_c5.6"], 4.5)))
out.append(("d ln v0/dt = 2e-5 and net heating 1 - 1.9/2 = 0.05, both with zero spread",
            close(e["dlnv0_dt"], 2e-5) and close(e["net_heating"], 0.05) and close(e["dlnv0_dt_err"], 0, 1e-12)))
# kappa = N <dT^2 / (T dt)> over increments of 50 time units, T = 1 + 1e-4 t
kap = 4000 * sum((1e-4 * 50) ** 2 / ((1 + 1e-4 * t0) * 50) for t0 in range(0, 1000, 50)) / 20
out.append(("kappa = N <dT^2/(T dt)> = %.6g (lag 50), T at the end 1.1" % kap,
            close(e["kappa"], kap, 1e-5) and close(e["T_end_min"], 1.1) and close(e["T_end_max"], 1.1)))
# eps = pi gcut^2 sum_bins f^2 pi (hi^2 - lo^2), averaged over the two replicas
eps = []
for a in (4.6, 4.4):
    s = 0
    for k in range(-20, 15):
        lo, hi = 10 ** (k / 10), 10 ** ((k + 1) / 10); c = math.sqrt(lo * hi)
        s += (0.3 * c ** -a) ** 2 * math.pi * (hi * hi - lo * lo)
    eps.append(math.pi * 0.05 ** 2 * s)
out.append(("eps_cut = pi gcut^2 int f^2 d^2c from the histograms (%.6g)" % (sum(eps) / 2),
            close(e["eps_cut"], sum(eps) / 2, 1e-5)))
cur = [r for r in rows("fig2-curves.tsv") if r["set"] == "deep"]
def want(c):
    f1, f2 = 0.3 * c ** -4.6, 0.3 * c ** -4.4
    return (f1 + f2) / 2, abs(f1 - f2) / 2
out.append(("fig2-curves.tsv: the replicas' mean f and its standard error in the 34 bins both fill",
            len(cur) == 34 and all(close(r["f"], want(float(r["c"]))[0], 1e-5) and
                                   close(r["f_err"], want(float(r["c"]))[1], 1e-5) for r in cur)))
for name, good in out: print(("ok" if good else "FAIL") + "\t" + name)
EOF
while IFS="$(printf '\t')" read -r verdict name; do
  case $verdict in ok) ok "$name" ;; FAIL) notok "$name" ;; *) notok "checker: $verdict $name" ;; esac
done <"$tmp/checks"

# the plots of the local stage, from these results
if command -v gnuplot >/dev/null; then
  for gp in local fig2-inset fig2; do
    gnuplot -e "res='$tmp/res'; out='$tmp/res'" "$top/examples/figures/$gp.gp" >"$tmp/gp.out" 2>&1
    rc=$?
    png=$tmp/res/$gp.png
    [ $gp = local ] && png=$tmp/res/local-exponents.png
    [ $gp = fig2 ] && png=$tmp/res/fig2-wn-threshold.png
    check "gnuplot $gp.gp draws $(basename "$png") (rc 0, a PNG)" \
      "[ $rc -eq 0 ] && head -c 4 '$png' | grep -q PNG"
  done
else
  for gp in local fig2-inset fig2; do skip "gnuplot $gp.gp: gnuplot not installed"; done
fi

# ---- bad use: clear errors, nothing written
sh "$top/examples/figures/regenerate.sh" . "$tmp/regen" nosuchstage >"$tmp/out" 2>&1
rc=$?
check "regenerate.sh with an unknown stage fails (rc 2), names it and makes no folder" \
  "[ $rc -eq 2 ] && grep -q \"unknown stage 'nosuchstage'\" '$tmp/out' && [ ! -e '$tmp/regen' ]"
sh "$top/examples/figures/fig2-deep.sh" >"$tmp/out" 2>&1
rc=$?
check "fig2-deep.sh without arguments prints its usage (rc != 0)" \
  "[ $rc -ne 0 ] && grep -q 'usage: fig2-deep.sh' '$tmp/out'"
"$py" "$top/examples/figures/local.py" "$tmp/empty" "$tmp/res2" >"$tmp/out" 2>&1
check "local.py on a folder without runs writes no Fig. 2 tables" \
  "[ ! -e '$tmp/res2/fig2-exponents.tsv' ] && [ ! -e '$tmp/res2/fig2-curves.tsv' ]"
echo "1..$n"
