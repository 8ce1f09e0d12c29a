#!/usr/bin/python3
"""Energy source at infinity in d = 2, 3: tail exponent against N and epsilon.

Usage: source-finite-n.py DSMC WORKDIR [RESULTSDIR]   (default RESULTSDIR: doc/results)

Reads the campaigns of source-finite-n.sh (WORKDIR/source-CASE/point-K/rI/).
For every replica: epsilon = V^2 / (N <v^2>), the energy one injection brings
in units of the gas's energy (<v^2> = d T, T averaged over t >= T_FROM), and
the local exponent a(c) = -d ln f / d ln c in sliding windows of WIDTH bins.
Means and errors are over the independent replicas (their spread / sqrt R).
The fitted exponent is the replicas' mean of a weighted least-squares slope of
ln f on ln c over each of the WINDOWS; the prediction s* + d + nu comes
from `dsmc theory` on the same scene.

Writes source-local.tsv (local exponents against c) and source-exponent.tsv
(fits against N and epsilon) and source-epsilon-fit.tsv (the relative bias
against epsilon as a straight line b0 + k epsilon), and prints the last two."""
import glob, math, os, re, subprocess, sys
import numpy as np

from slopes import local_curve, loglog, slope

DSMC, W = sys.argv[1], sys.argv[2]
HERE = os.path.dirname(os.path.abspath(__file__))
R = sys.argv[3] if len(sys.argv) > 3 else os.path.join(HERE, "..", "..", "doc", "results")
os.makedirs(R, exist_ok=True)
WIDTH = 5            # bins per local window (a quarter decade at 20 bins per decade)
MINCOUNT = 20        # bins with fewer counts are not used
T_FROM = 100         # start of the steady window (physical time)
WINDOWS = ((3.0, 12.0), (5.0, 15.0), (7.0, 20.0))   # fit windows in c: above the bulk, below V / v0
V = 50.0             # the scenes' injection speed
CASES = ("maxwell-2d", "hard-2d", "maxwell-3d", "hard-3d")


def num(x):
    try: return float(x)
    except ValueError: return float("nan")      # text columns (stability, message)


def read_tsv(path):
    with open(path) as f:
        head = f.readline().rstrip("\n").split("\t")
        data = np.array([[num(x) for x in l.split("\t")] for l in f if l.strip()])
    return head, data


def histogram(run):
    h, d = read_tsv(os.path.join(run, "histogram.tsv"))
    c, f, fe, n = (d[:, h.index(k)] for k in ("c", "f", "f_err", "count"))
    keep = (n >= MINCOUNT) & (f > 0)
    return c[keep], f[keep], fe[keep]


def theory(scene):
    out = subprocess.run([DSMC, "theory", scene], capture_output=True, text=True, check=True).stdout
    return float(re.search(r"h\(c\) ~ c\^-([0-9.]+)", out).group(1))


loc_rows, fit_rows = [], []
for case in CASES:
    camp = os.path.join(W, "source-" + case)
    if not os.path.isdir(camp): continue
    kernel, d = case.split("-")[0], int(case[-2])
    a_th = theory(os.path.join(HERE, f"source-{case}.ini"))
    for pt in sorted(glob.glob(os.path.join(camp, "point-*"))):
        h, row = read_tsv(os.path.join(pt, "point.tsv"))
        N = int(row[0, h.index("system.particles")])
        h, rep = read_tsv(os.path.join(pt, "replicas.tsv"))
        cpu = rep[:, h.index("cpu_s")].sum()
        runs = sorted(glob.glob(os.path.join(pt, "r[0-9]*")))
        eps, fits, curves = [], {wd: [] for wd in WINDOWS}, {}
        for r in runs:
            ht, ts = read_tsv(os.path.join(r, "timeseries.tsv"))
            T = ts[ts[:, ht.index("t")] >= T_FROM, ht.index("T")]
            eps.append(V * V / (N * d * T.mean()))
            c, f, fe = histogram(r)
            x, y = loglog(c, f)
            w = (f / fe) ** 2
            for lo, hi in WINDOWS:
                m = (c >= lo) & (c <= hi)
                fits[lo, hi].append(-slope(x[m], y[m], w[m])[0])
            for cc, a, _ in local_curve(c, f, fe, loglog, WIDTH):
                curves.setdefault(round(cc, 6), []).append(a)
        k = len(runs)
        se = lambda v: np.std(v, ddof=1) / math.sqrt(len(v))
        for cc in sorted(curves):
            v = curves[cc]
            if len(v) == k and cc >= 1:
                loc_rows.append([case, N, np.mean(eps), cc, np.mean(v), se(v), k, a_th])
        for lo, hi in WINDOWS:
            a, ae = np.mean(fits[lo, hi]), se(fits[lo, hi])
            fit_rows.append([case, kernel, d, N, np.mean(eps), se(eps), lo, hi, a, ae, a_th,
                             a / a_th - 1, ae / a_th, k, cpu])


def fmt(x):
    return x if isinstance(x, str) else f"{x:.6g}"


def write(fname, header, rows):
    with open(os.path.join(R, fname), "w") as f:
        f.write("\t".join(header) + "\n")
        for r in rows: f.write("\t".join(fmt(x) for x in r) + "\n")
    print(f"== {fname}")
    if not fname.endswith("local.tsv"):
        print("\t".join(header))
        for r in rows: print("\t".join(fmt(x) for x in r))


# Bias against epsilon: weighted straight line rel_bias = b0 + k epsilon per
# case (b0: what the fit window leaves at epsilon -> 0, the approach of the
# local exponent from the bulk side; k: the finite-N effect).
lin_rows = []
for case, (lo, hi) in ((cs, wd) for cs in CASES for wd in WINDOWS):
    pts = [r for r in fit_rows if r[0] == case and r[6] == lo]
    if len(pts) < 3: continue
    e = np.array([r[4] for r in pts]); b = np.array([r[11] for r in pts])
    w = 1 / np.array([r[12] for r in pts]) ** 2
    A = np.vstack([np.ones_like(e), e]).T
    cov = np.linalg.inv(A.T @ (A * w[:, None]))
    b0, k = cov @ (A.T @ (w * b))
    chi2 = (w * (b - b0 - k * e) ** 2).sum()
    lin_rows.append([case, lo, hi, b0, math.sqrt(cov[0, 0]), k, math.sqrt(cov[1, 1]), chi2, len(pts) - 2])

write("source-local.tsv", ["case", "N", "epsilon", "c", "local", "err_replicas", "replicas",
                           "theory"], loc_rows)
write("source-exponent.tsv", ["case", "kernel", "d", "N", "epsilon", "epsilon_se", "fit_cmin",
                              "fit_cmax", "exponent", "err_replicas", "theory", "rel_bias",
                              "rel_bias_err", "replicas", "cpu_s"], fit_rows)
write("source-epsilon-fit.tsv", ["case", "fit_cmin", "fit_cmax", "b0", "b0_err", "k", "k_err", "chi2", "dof"], lin_rows)
