#!/usr/bin/env python3
"""Analysis of the runs made by examples/figures/run.sh.
Usage: analyze.py WORKDIR [RESULTSDIR | --doc]
  default RESULTSDIR: out/figures/results in the source tree; --doc writes the
  tracked doc/results instead.
Writes per-study TSVs (header line first) and prints a summary.
Fits are weighted least squares on ln f with Poisson weights; the quoted
error is the least-squares error scaled by sqrt(chi2/dof) when that exceeds 1
(histogram snapshots are correlated, so raw Poisson errors are optimistic),
and window-to-window spreads are listed separately."""
import math, os, sys

if len(sys.argv) < 2: sys.exit(__doc__)
W = sys.argv[1]
HERE = os.path.dirname(os.path.abspath(__file__))
TOP = os.path.join(HERE, "..", "..")
if len(sys.argv) > 2 and sys.argv[2] == "--doc": R = os.path.join(TOP, "doc", "results")
elif len(sys.argv) > 2: R = sys.argv[2]
else: R = os.path.join(TOP, "out", "figures", "results")
os.makedirs(R, exist_ok=True)

def table(path):
    with open(path) as f:
        h = f.readline().rstrip("\n").split("\t")
        rows = [[float(x) for x in l.split("\t")] for l in f if l.strip()]
    return h, rows

def tmean(run, col, t0):
    h, rows = table(os.path.join(W, run, "timeseries.tsv"))
    i, it = h.index(col), h.index("t")
    x = [r[i] for r in rows if r[it] >= t0]
    nb = 10; n = len(x) // nb
    bm = [sum(x[k*n:(k+1)*n]) / n for k in range(nb)]
    m = sum(bm) / nb
    return m, math.sqrt(sum((b-m)**2 for b in bm) / (nb*(nb-1)))

def hist(run, mincount=20):
    h, rows = table(os.path.join(W, run, "histogram.tsv"))
    return [r for r in rows if r[5] >= mincount and r[3] > 0]

def lsq(X, y, w):
    """weighted least squares, X rows of regressors; returns coef, err, chi2/dof"""
    k = len(X[0]); n = len(y)
    A = [[sum(w[i]*X[i][a]*X[i][b] for i in range(n)) for b in range(k)] for a in range(k)]
    v = [sum(w[i]*X[i][a]*y[i] for i in range(n)) for a in range(k)]
    # invert A (small, Gauss-Jordan)
    M = [A[a][:] + [1.0 if a == b else 0.0 for b in range(k)] for a in range(k)]
    for c in range(k):
        p = max(range(c, k), key=lambda r: abs(M[r][c])); M[c], M[p] = M[p], M[c]
        pv = M[c][c]; M[c] = [x / pv for x in M[c]]
        for r in range(k):
            if r != c:
                fct = M[r][c]; M[r] = [M[r][j] - fct*M[c][j] for j in range(2*k)]
    inv = [row[k:] for row in M]
    coef = [sum(inv[a][b]*v[b] for b in range(k)) for a in range(k)]
    res = [y[i] - sum(coef[a]*X[i][a] for a in range(k)) for i in range(n)]
    chi2 = sum(w[i]*res[i]**2 for i in range(n)); dof = max(1, n - k)
    scale = max(1.0, chi2 / dof)
    err = [math.sqrt(inv[a][a]*scale) for a in range(k)]
    return coef, err, chi2 / dof

def betaS(d, s):
    if d == 1: return 1.0
    return math.gamma(d/2)*math.gamma((s+1)/2)/(math.sqrt(math.pi)*math.gamma((s+d)/2))

def exists(run): return os.path.exists(os.path.join(W, run, "histogram.tsv"))
def cpu(run):
    try:
        s = open(os.path.join(W, run + ".time")).read().split()
        return float(s[1]) + float(s[2])
    except Exception: return float("nan")

def write(name, header, rows):
    with open(os.path.join(R, name), "w") as f:
        f.write("\t".join(header) + "\n")
        for r in rows: f.write("\t".join(x if isinstance(x, str) else f"{x:.6g}" for x in r) + "\n")
    print(f"== {name}"); print("\t".join(header))
    for r in rows: print("\t".join(x if isinstance(x, str) else f"{x:.5g}" for x in r))

def curve(name, header, rows):
    with open(os.path.join(R, name), "w") as f:
        f.write("\t".join(header) + "\n")
        for r in rows: f.write("\t".join(f"{x:.6g}" for x in r) + "\n")

# ---- Fig. 1 right: NF, d = 1, alpha = 0, nu = 1/2 ----------------------------
if exists("fig1r-theta0"):
    out = []; cur = []
    nu, pq, d = 0.5, 0.25, 1
    for th in (0, 0.5, 1):
        run = f"fig1r-theta{th:g}"
        if not exists(run): continue
        b = 1 + nu - th
        cm, cme = tmean(run, f"c^{th+1:g}", 50)
        gm, gme = tmean(run, "g^2.5", 50)
        bb = (d+1)*cm/(pq*gm); beta = bb/b
        bberr = bb*math.hypot(cme/cm, gme/gm)
        H = hist(run)
        # tail fit: ln f + theta ln c = C - beta c^b (seed chi_NF = -theta in 1D), c >= 1.5
        T = [r for r in H if r[2] >= 1.5]
        X = [[1.0, -r[2]**b] for r in T]; y = [math.log(r[3]) - (-th)*math.log(r[2]) for r in T]
        wts = [(r[3]/r[4])**2 for r in T]
        (C, bfit), (Ce, bfe), rc = lsq(X, y, wts)
        # chi free as well
        X3 = [[1.0, -r[2]**b, math.log(r[2])] for r in T]; y3 = [math.log(r[3]) for r in T]
        (C3, b3, chi3), (_, b3e, chi3e), rc3 = lsq(X3, y3, wts)
        out.append([th, b, cm, cme, gm, gme, bb, bberr, beta, bfit, bfe, chi3, chi3e, b3, b3e,
                    T[0][2], T[-1][2], cpu(run)])
        # amplitude for the theory curve: beta fixed at its theory value, C fitted in the tail
        Cth = sum(wts[i]*(y[i] + beta*T[i][2]**b) for i in range(len(T))) / sum(wts)
        for r in H: cur.append([th, r[2], r[2]**b, r[3], r[4], math.exp(Cth - beta*r[2]**b)*r[2]**(-th)])
    write("fig1r-nf-1d.tsv", ["theta", "b", "c_th1", "c_th1_err", "g_nu2", "g_nu2_err", "betab_theory",
          "betab_err", "beta_theory", "beta_fit_chi_seed", "beta_fit_err", "chi_free", "chi_free_err",
          "beta_free", "beta_free_err", "fit_cmin", "fit_cmax", "cpu_s"], out)
    curve("fig1r-curves.tsv", ["theta", "c", "c_b", "f", "f_err", "theory_scaled"], cur)

# ---- Fig. 1 left: WN, d = 2, alpha = 1/2, sigma = nu = -1/2 ------------------
if exists("fig1l-gcut0.05"):
    out = []; cur = []
    d, sig, nu, alpha = 2, -0.5, -0.5, 0.5
    p = (1+alpha)/2; q = 1-p; b = 1+nu/2; bp = b*(1-sig)/2
    for gc in ("0.05", "0.02"):
        run = f"fig1l-gcut{gc}"
        if not exists(run): continue
        gm, gme = tmean(run, "g^1.5", 60)
        c4, c4e = tmean(run, "c^4", 60)
        bb = math.sqrt(2*d*betaS(d, sig)/(p*q*betaS(d, sig+2)*gm)); beta = bb/b
        H = hist(run)
        T = [r for r in H if r[2] >= 2.0]
        wts = [(r[3]/r[4])**2 for r in T]
        # chi = 0 (seed): ln f + beta c^b = C + beta' c^b'
        (C, bpr), (Ce, bpre), rc = lsq([[1.0, r[2]**bp] for r in T],
                                        [math.log(r[3]) + beta*r[2]**b for r in T], wts)
        # free beta as well: ln f = C - beta c^b + beta' c^b' (b, b' fixed at the seed's values)
        (C3, b3, bp3), (_, b3e, bp3e), rc3 = lsq([[1.0, -r[2]**b, r[2]**bp] for r in T],
                                                  [math.log(r[3]) for r in T], wts)
        out.append([float(gc), gm, gme, c4, c4e, bb, beta, bpr, bpre, C, rc, b3, b3e, bp3, bp3e,
                    T[0][2], T[-1][2], cpu(run)])
        for r in H:
            x = beta*r[2]**b
            cur.append([float(gc), r[2], x, r[3]*math.exp(-C), math.exp(-bpr*r[2]**bp)*r[3]*math.exp(-C),
                        r[4]*math.exp(-C), math.exp(-x)])
    write("fig1l-wn-soft-2d.tsv", ["gcut", "g_1.5", "g_1.5_err", "c4", "c4_err", "betab_theory",
          "beta_theory", "beta_prime_fit", "beta_prime_err", "lnA_fit", "chi2_dof", "beta_free", "beta_free_err",
          "beta_prime_free", "beta_prime_free_err", "fit_cmin", "fit_cmax",
          "cpu_s"], out)
    curve("fig1l-curves.tsv", ["gcut", "c", "x", "f_over_A", "f_exp_mbpcbp_over_A", "f_err_over_A", "exp_mx"], cur)

# ---- chi_WN: hard disks, d = 2, alpha = 0 ------------------------------------
chi_runs = [r for r in ("chi-hard-2d", "chi-hard-2d-long") if exists(r)]
if chi_runs:
    d, q = 2, 0.5; pq = 0.25; b = 1.5
    out = []
    for run in chi_runs:
        gm, gme = tmean(run, "g^3", 60)
        bb = math.sqrt(d*(d+1)/(pq*gm)); beta = bb/b
        H = hist(run)
        for cmin, cmax in ((1.5, 99), (2.0, 99), (2.5, 99), (3.0, 99), (2.0, 4.0)):
            T = [r for r in H if cmin <= r[2] <= cmax]
            if len(T) < 4: continue
            wts = [(r[3]/r[4])**2 for r in T]
            (C, chi), (Ce, chie), rc = lsq([[1.0, math.log(r[2])] for r in T],
                                           [math.log(r[3]) + beta*r[2]**b for r in T], wts)
            # free beta too
            (C3, mb, chi3), (_, mbe, chi3e), rc3 = lsq([[1.0, -r[2]**b, math.log(r[2])] for r in T],
                                                        [math.log(r[3]) for r in T], wts)
            out.append([run, gm, gme, bb, beta, cmin, T[-1][2], chi, chie, rc, mb, mbe, chi3, chi3e, cpu(run)])
            if cmin == 2.0 and cmax == 99: Cref, Href, bref, chiref = C, H, beta, chi
    seed = -0.25 - q*q/(2*(1-q*q)); alt = -0.25 + q*q/(2*(1-q*q))
    write("chi-wn-hard-2d.tsv", ["run", "g3", "g3_err", "betab_theory", "beta_theory", "fit_cmin", "fit_cmax",
          "chi_fit", "chi_err", "chi2_dof", "beta_free", "beta_free_err", "chi_free", "chi_free_err", "cpu_s"], out)
    print(f"chi seed {seed:.4f}  alternative {alt:.4f}")
    # reference slopes drawn through the fit (c >= 2) at c0 = 3
    y0 = Cref + chiref*math.log(3.0)
    curve("chi-curves.tsv", ["c", "f", "f_err", "lnf_plus_betacb", "err", "fit_line", "seed_line", "alt_line"],
          [[r[2], r[3], r[4], math.log(r[3]) + bref*r[2]**b, r[4]/r[3], Cref + chiref*math.log(r[2]),
            y0 + seed*math.log(r[2]/3.0), y0 + alt*math.log(r[2]/3.0)] for r in Href])

# ---- energy source, d = 1 ----------------------------------------------------
def powfit(H, cmin, cmax):
    """a, its error, chi2/dof and ln A of f = A c^-a over cmin <= c <= cmax"""
    T = [r for r in H if cmin <= r[2] <= cmax]
    if len(T) < 3: return float("nan"), float("nan"), float("nan"), float("nan")
    (C, a), (Ce, ae), rc = lsq([[1.0, -math.log(r[2])] for r in T], [math.log(r[3]) for r in T],
                               [(r[3]/r[4])**2 for r in T])
    return a, ae, rc, C


if exists("source-1d"):
    H = hist("source-1d")
    out = []
    for cmin, cmax in ((0.3, 10), (1, 10), (0.3, 3)):
        a, ae, rc, C = powfit(H, cmin, cmax)
        out.append([cmin, cmax, a, ae, rc, cpu("source-1d")])
    write("source-1d.tsv", ["fit_cmin", "fit_cmax", "a_fit", "a_err", "chi2_dof", "cpu_s"], out)
    a, ae, rc, C = powfit(H, 0.3, 10)
    curve("source-curves.tsv", ["c", "f", "f_err", "theory_c_minus_2"],
          [[r[2], r[3], r[4], math.exp(C)*r[2]**-2] for r in H])
