"""What the tail analyses of examples/tails share: a replica's usable
histogram bins, the windows a replica fills, the weighted least-squares
slope against ln c, and the mean over replicas with its standard error."""
import math
import os

import numpy as np


def table(path):
    """(header, rows as a float array) of a TSV file, comment lines skipped."""
    rows = [l.rstrip("\n").split("\t") for l in open(path) if not l.startswith("#")]
    head = rows[0]
    return head, np.array([[float(x) for x in r] for r in rows[1:] if len(r) == len(head)])


def usable_bins(folder):
    """(c, f, relative error) of FOLDER/histogram.tsv's bins with an estimate
    of 50 % error or better."""
    head, h = table(os.path.join(folder, "histogram.tsv"))
    c, f, fe = (h[:, head.index(k)] for k in ("c", "f", "f_err"))
    ok = (f > 0) & (fe > 0) & (fe < 0.5 * f)
    return c[ok], f[ok], fe[ok] / f[ok]


def window(c, lo, hi):
    """The bins of [lo, hi], or None unless there are 4 and they reach hi
    (within one 20-per-decade bin): a replica counts only where it fills
    the window to its end."""
    sel = (c >= lo) & (c <= hi)
    return sel if sel.sum() >= 4 and c[sel].max() >= hi / 1.15 else None


def ln_c_slope(c, y, err):
    """s of y = C + s ln c by least squares weighted with 1 / err^2."""
    X = np.column_stack([np.ones_like(c), np.log(c)])
    w = 1 / err ** 2
    return np.linalg.solve(X.T @ (X * w[:, None]), X.T @ (w * y))[1]


def mean_se(values):
    """Mean and standard error of independent replicas' values."""
    return np.mean(values), np.std(values, ddof=1) / math.sqrt(len(values))
