"""The energy source's cascade tail h(c) ~ c^-a in the weighted mode: for
each window of c, a fitted to every replica's histogram (weights from its
own f_err), reported as the replica mean with its standard error against
a = s* + d + nu of the theory module (lambda_(s*) = 0).

usage: source-series.py OUT.tsv CASE:POINT_FOLDER[,POINT_FOLDER...] ...
CASE is maxwell-2d, maxwell-3d, hard-2d or hard-3d (alpha = 1/2)."""
import glob
import math
import os
import sys

import numpy as np

from dsmc import theory

WINDOWS = ((3, 12), (5, 15), (7, 20), (5, 30), (10, 30))
KERNELS = {"maxwell": (0.0, 0.0), "hard": (1.0, 1.0)}   # (sigma, nu)


def table(path):
    rows = [l.rstrip("\n").split("\t") for l in open(path) if not l.startswith("#")]
    head = rows[0]
    return head, np.array([[float(x) for x in r] for r in rows[1:] if len(r) == len(head)])


def slope(folder, lo, hi):
    """-d ln f / d ln c over [lo, hi] by weighted least squares, or None."""
    head, h = table(os.path.join(folder, "histogram.tsv"))
    c, f, fe = (h[:, head.index(k)] for k in ("c", "f", "f_err"))
    s = (c >= lo) & (c <= hi) & (f > 0) & (fe > 0) & (fe < 0.5 * f)
    if s.sum() < 4 or c[s].max() < hi / 1.15:
        return None
    X = np.column_stack([np.ones(s.sum()), np.log(c[s])])
    w = (f[s] / fe[s]) ** 2
    return -np.linalg.solve(X.T @ (X * w[:, None]), X.T @ (w * np.log(f[s])))[1]


def main():
    out = open(sys.argv[1], "w")
    print("case\ta_theory\tc_lo\tc_hi\treplicas\ta\ta_se\trel_pct\trel_se_pct", file=out)
    for arg in sys.argv[2:]:
        case, folders = arg.split(":", 1)
        kernel, dim = case.split("-")
        sigma, nu = KERNELS[kernel]
        d = int(dim[0])
        root = theory.root_source(d, sigma, 0.5, nu)
        a_th = float(root.a)
        reps = sorted(r for p in folders.split(",") for r in glob.glob(os.path.join(p, "r[0-9]*")))
        if len(reps) < 2:
            sys.exit("source-series.py: %s: need at least two replica folders" % case)
        for lo, hi in WINDOWS:
            a = [x for x in (slope(r, lo, hi) for r in reps) if x is not None]
            if len(a) < max(2, 0.75 * len(reps)):
                continue
            m, se = np.mean(a), np.std(a, ddof=1) / math.sqrt(len(a))
            print("%s\t%.5f\t%g\t%g\t%d\t%.5f\t%.5f\t%+.3f\t%.3f"
                  % (case, a_th, lo, hi, len(a), m, se, 100 * (m / a_th - 1), 100 * se / a_th),
                  file=out)


if __name__ == "__main__":
    main()
