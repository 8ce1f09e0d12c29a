#!/usr/bin/python3
"""Local exponents of the tail figures against c, with error bands.

Usage: local.py WORKDIR [RESULTSDIR]   (default RESULTSDIR: doc/results)

A single fit of a tail over a window mixes the approach to the asymptote with
the asymptote itself.  Here the exponent is measured locally, in a sliding
window of WIDTH adjacent histogram bins:
  stretched exponential  f ~ c^chi exp(-beta c^b), b and chi known:
      local beta(c) = -d [ln f - chi ln c] / d(c^b)
  power law  f ~ c^-a:
      local a(c)    = -d ln f / d ln c
each a weighted least-squares slope over the window (weights from the
binned counts).  Error bands: the standard error of the mean over
independent replicas (examples/figures/replicas.sh, WORKDIR/rep/NAME-rI/),
which includes the correlation of snapshots within a run; for runs without
replicas (fig. 2) the Poisson error of the binned counts, which ignores that
correlation and is optimistic, and is labelled so.
Window fits c >= c_min use the replicas' pooled histogram; their error is
the replica spread of the per-replica fits.

Writes local-exponents.tsv (one row per study, parameter and window centre)
and local-fits.tsv (fits with their window), and prints both."""
import glob, math, os, sys
import numpy as np

from slopes import local_curve, loglog, slope

W = sys.argv[1]
HERE = os.path.dirname(os.path.abspath(__file__))
R = sys.argv[2] if len(sys.argv) > 2 else os.path.join(HERE, "..", "..", "doc", "results")
os.makedirs(R, exist_ok=True)
WIDTH = 5          # bins per local window
MINCOUNT = 20      # bins with fewer counts are not used


def read_tsv(path):
    with open(path) as f:
        head = f.readline().rstrip("\n").split("\t")
        data = np.array([[float(x) for x in l.split("\t")] for l in f if l.strip()])
    return head, data


CURVES = {}   # pseudo-runs read from a curves TSV of analyze.py: name -> (c, f, f_err)


def histogram(run):
    """c, f, f_err, count of one run (bins with count >= MINCOUNT)."""
    if run in CURVES:
        c, f, fe = CURVES[run]
        n = (f / fe) ** 2               # Poisson: f_err / f = 1/sqrt(count)
        keep = n >= MINCOUNT
        return c[keep], f[keep], fe[keep], n[keep]
    h, d = read_tsv(os.path.join(run, "histogram.tsv"))
    c, f, fe, n = (d[:, h.index(k)] for k in ("c", "f", "f_err", "count"))
    keep = (n >= MINCOUNT) & (f > 0)
    return c[keep], f[keep], fe[keep], n[keep]


def time_mean(run, col, t0):
    h, d = read_tsv(os.path.join(run, "timeseries.tsv"))
    return d[d[:, h.index("t")] >= t0, h.index(col)].mean()


def replicas(pattern):
    return sorted(d for d in glob.glob(os.path.join(W, "rep", pattern)) if
                  os.path.exists(os.path.join(d, "histogram.tsv")))


def study(name, param, runs, transform, fits, theory):
    """Local exponents over replicas; rows for the two output tables."""
    curves = {}
    for r in runs:
        c, f, fe, n = histogram(r)
        for cc, v, e in local_curve(c, f, fe, transform, WIDTH):
            curves.setdefault(round(cc, 6), []).append((v, e))
    rows = []
    for cc in sorted(curves):
        vals = np.array([v for v, _ in curves[cc]])
        k = len(vals)
        if k == len(runs) and k >= 2:     # every replica reaches this c
            rows.append([name, param, cc, vals.mean(), vals.std(ddof=1) / math.sqrt(k),
                         math.sqrt(sum(e * e for _, e in curves[cc])) / k, k, theory])
        elif len(runs) == 1:
            rows.append([name, param, cc, vals[0], float("nan"), curves[cc][0][1], 1, theory])
    frows = []
    for cmin, cmax in fits:
        per = []
        for r in runs:
            c, f, fe, n = histogram(r)
            m = (c >= cmin) & (c <= cmax)
            if m.sum() < 3: continue
            x, y = transform(c[m], f[m])
            per.append(-slope(x, y, (f[m] / fe[m]) ** 2)[0])
        if not per: continue
        per = np.array(per)
        err = per.std(ddof=1) / math.sqrt(len(per)) if len(per) > 1 else float("nan")
        hi = max(histogram(r)[0].max() for r in runs)
        frows.append([name, param, cmin, min(cmax, hi), per.mean(), err, len(per), theory,
                      per.mean() / theory])
    return rows, frows


def fmt(x):
    return x if isinstance(x, str) else f"{x:.6g}"


def write(fname, header, rows):
    with open(os.path.join(R, fname), "w") as f:
        f.write("\t".join(header) + "\n")
        for r in rows: f.write("\t".join(fmt(x) for x in r) + "\n")
    print(f"== {fname}")
    print("\t".join(header))
    for r in rows: print("\t".join(fmt(x) for x in r))


rows, frows = [], []
BIG = 1e9

# Fig. 1 right: NF, d = 1, alpha = 0, nu = 1/2; chi_NF = -theta (no q-term in
# d = 1); beta from (beta b)_NF = (d+1) <c^(theta+1)> / (pq <<g^(nu+2)>>)
# with the replicas' mean moments.
for th in (0.0, 0.5, 1.0):
    runs = replicas(f"fig1r-theta{th:g}-r*")
    if not runs: continue
    b = 1.5 - th
    cm = np.mean([time_mean(r, f"c^{th + 1:g}", 50) for r in runs])
    gm = np.mean([time_mean(r, "g^2.5", 50) for r in runs])
    beta = 2 * cm / (0.25 * gm) / b
    tr = lambda c, f, b=b, th=th: (c ** b, np.log(f) + th * np.log(c))
    r1, f1 = study("fig1r_beta", th, runs, tr, [(1.7, BIG), (3, BIG), (5, BIG)], beta)
    rows += r1; frows += f1

# chi_WN runs (hard disks d = 2 and hard spheres d = 3, alpha = 0, WN):
# local beta with the predicted chi = -1/4 + (d-1)/6 and with the seed's
# -1/4 - (d-1)/6; local chi with beta at its theory value
# (beta b)_WN = sqrt(d(d+1)/(pq <<g^3>>)), pq = 1/4.
for d, pattern, prefix in ((2, "chi-hard-2d-r*", "chi"), (3, "chi-hard-3d-r*", "chi3d")):
    runs = replicas(pattern)
    if not runs: continue
    gm = np.mean([time_mean(r, "g^3", 60) for r in runs])
    beta = math.sqrt(d * (d + 1) / (0.25 * gm)) / 1.5
    pred, seed = -0.25 + (d - 1) / 6, -0.25 - (d - 1) / 6
    for chi, label in ((pred, "_beta_pred"), (seed, "_beta_seed")):
        tr = lambda c, f, chi=chi: (c ** 1.5, np.log(f) - chi * np.log(c))
        r1, f1 = study(prefix + label, chi, runs, tr, [(2, BIG), (2.5, BIG), (3, BIG)], beta)
        rows += r1; frows += f1
    tr = lambda c, f, beta=beta: (np.log(c), -(np.log(f) + beta * c ** 1.5))
    r1, f1 = study(prefix + "_local", beta, runs, tr, [(2, BIG), (2.5, BIG), (3, BIG), (2, 4)], pred)
    rows += r1; frows += f1

# Energy source, d = 1: h ~ c^-2 between bulk and source.
runs = replicas("source-1d-r*")
if runs:
    r1, f1 = study("source_a", 0, runs, loglog, [(0.3, 10), (1, 10), (0.3, 3)], 2.0)
    rows += r1; frows += f1

# Fig. 2 (WN at nu = -2, d = 2, gcut = 0.05): replicas if made, else the
# single run of run.sh, else the tracked doc/results/fig2-curves.tsv (both
# with Poisson errors only).
TE = {"0.2": 4.148901946, "0.5": 4.646183825, "0.8": 6.557762121}
tracked = os.path.join(HERE, "..", "..", "doc", "results", "fig2-curves.tsv")
if os.path.exists(tracked):
    h, d = read_tsv(tracked)
    for a in TE:
        m = (np.abs(d[:, 0] - float(a)) < 1e-9) & (np.abs(d[:, 1] - 0.05) < 1e-9) & (d[:, 3] > 0)
        if m.any(): CURVES["tracked-fig2-" + a] = (d[m, 2], d[m, 3], d[m, 4])
for a in ("0.2", "0.5", "0.8"):
    runs = replicas(f"fig2-alpha{a}-r*") or \
        [d for d in [os.path.join(W, f"fig2-alpha{a}")] if os.path.exists(os.path.join(d, "histogram.tsv"))] or \
        [k for k in ["tracked-fig2-" + a] if k in CURVES]
    if not runs: continue
    r1, f1 = study("fig2_a", float(a), runs, loglog, [(3, BIG), (5, BIG), (2, 7)], TE[a])
    rows += r1; frows += f1

write("local-exponents.tsv", ["study", "param", "c", "local", "err_replicas", "err_poisson",
                              "replicas", "theory"], rows)
write("local-fits.tsv", ["study", "param", "fit_cmin", "fit_cmax", "exponent", "err_replicas",
                         "replicas", "theory", "ratio"], frows)
