"""The energy source's cascade tail h(c) ~ c^-a in the weighted mode: for
each window of c, a fitted to every replica's histogram (weights from its
own f_err), reported as the replica mean with its standard error against
a = s* + d + nu of the theory module (lambda_(s*) = 0).

usage: source-series.py OUT.tsv CASE:POINT_FOLDER[,POINT_FOLDER...] ...
CASE is maxwell-2d, maxwell-3d, hard-2d or hard-3d (alpha = 1/2)."""
import glob
import os
import sys

import numpy as np

from dsmc import theory
from tailfit import ln_c_slope, mean_se, usable_bins, window

WINDOWS = ((3, 12), (5, 15), (7, 20), (5, 30), (10, 30))
KERNELS = {"maxwell": (0.0, 0.0), "hard": (1.0, 1.0)}   # (sigma, nu)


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
        bins = [usable_bins(r) for r in reps]   # each histogram read once
        for lo, hi in WINDOWS:
            # the exponent is -d ln f / d ln c
            a = [-ln_c_slope(c[sel], np.log(f[sel]), e[sel]) for c, f, e in bins
                 for sel in [window(c, lo, hi)] if sel is not None]
            if len(a) < max(2, 0.75 * len(reps)):
                continue
            m, se = mean_se(a)
            print("%s\t%.5f\t%g\t%g\t%d\t%.5f\t%.5f\t%+.3f\t%.3f"
                  % (case, a_th, lo, hi, len(a), m, se, 100 * (m / a_th - 1), 100 * se / a_th),
                  file=out)


if __name__ == "__main__":
    main()
