"""Seed Fig. 1 left (WN, d = 2, alpha = 1/2, sigma = nu = -1/2) against the
full sub-leading series of doc/theory.md.  With beta and the stretched terms
beta_j c^(b_j) from the theory module at the measured <<g^1.5>>,
    R(c) = ln f + beta c^b - sum_j beta_j c^(b_j)
must approach C + chi ln c.  For each window of c, C and chi are fitted to
every replica's histogram (weights from its own f_err) and chi is reported
as the mean over the replicas with its standard error, beside the
prediction and the seed's chi = 0.

usage: fig1l-series.py OUT.tsv POINT_FOLDER ...
Each POINT_FOLDER is a finished `dsmc ensemble` point (rNN/ replica folders
with histogram.tsv and timeseries.tsv); several campaigns (blocks) pool."""
import glob
import math
import os
import sys

import numpy as np

from dsmc import theory
from tailfit import ln_c_slope, mean_se, table, usable_bins, window

D, SIGMA, NU, ALPHA = 2, -0.5, -0.5, 0.5
# windows end where most replicas still have bins of 50 % error or better
WINDOWS = [(lo, hi) for lo in (2, 3, 4, 5, 6, 7) for hi in (8, 10, 12) if hi >= lo + 3]


def hist_from(folder):
    """The replica's observe.hist_from: <<g^1.5>> is averaged over the same times."""
    section = None
    with open(os.path.join(folder, "scene.ini")) as f:
        for line in f:
            line = line.split("#")[0].strip()
            if line.startswith("["):
                section = line.strip("[]").strip()
            elif section == "observe" and line.replace(" ", "").startswith("hist_from="):
                return float(line.split("=")[1])
    sys.exit("fig1l-series.py: %s/scene.ini has no observe.hist_from" % folder)


def g_moment(folder):
    head, ts = table(os.path.join(folder, "timeseries.tsv"))
    return ts[ts[:, head.index("t")] >= hist_from(folder), head.index("g^1.5")].mean()


def residual(folder, terms):
    """(c, R, err of R) over the bins with a usable estimate."""
    c, f, err = usable_bins(folder)
    R = np.log(f) + terms["beta"] * c ** terms["b"]
    for bj, betaj in zip(terms["b_j"], terms["beta_j"]):
        R -= betaj * c ** bj
    return c, R, err


def main():
    out = open(sys.argv[1], "w")
    reps = sorted(r for p in sys.argv[2:] for r in glob.glob(os.path.join(p, "r[0-9]*")))
    if len(reps) < 2:
        sys.exit("fig1l-series.py: need at least two replica folders under %s" % sys.argv[2:])
    gm = np.array([g_moment(r) for r in reps])
    terms = theory.tail_terms(D, SIGMA, ALPHA, NU, gm.mean())
    res = [residual(r, terms) for r in reps]
    print("# %d replicas; <<g^1.5>> = %.5f +- %.5f; beta = %.5f; b_j = %s; beta_j = %s; "
          "chi: %.4f (large-c series), 0 (seed)"
          % (len(reps), gm.mean(), gm.std(ddof=1) / math.sqrt(len(reps)), terms["beta"],
             ", ".join("%.4f" % x for x in terms["b_j"]),
             ", ".join("%.4f" % x for x in terms["beta_j"]), terms["chi"]), file=out)
    print("c_lo\tc_hi\treplicas\tchi\tchi_se\tchi_theory\tchi_seed", file=out)
    for lo, hi in WINDOWS:
        chis = [ln_c_slope(c[sel], R[sel], e[sel]) for c, R, e in res
                for sel in [window(c, lo, hi)] if sel is not None]
        if len(chis) >= max(2, 0.75 * len(res)):
            m, se = mean_se(chis)
            print("%g\t%g\t%d\t%.4f\t%.4f\t%.4f\t0" % (lo, hi, len(chis), m, se, terms["chi"]),
                  file=out)


if __name__ == "__main__":
    main()
