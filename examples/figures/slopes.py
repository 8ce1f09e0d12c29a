"""Weighted least-squares slopes of binned tails, for the figure scripts
(local.py, source-finite-n.py): one straight-line fit, and the local
exponent in sliding windows of adjacent histogram bins."""
import math

import numpy as np


def slope(x, y, w):
    """weighted least-squares slope of y on x and its error (weights 1/var y)"""
    sw = w.sum(); xm = (w * x).sum() / sw; ym = (w * y).sum() / sw
    sxx = (w * (x - xm) ** 2).sum()
    return (w * (x - xm) * (y - ym)).sum() / sxx, 1 / math.sqrt(sxx)


def local_curve(c, f, fe, transform, width):
    """(c_centre, local exponent, Poisson error) over sliding windows of
    `width` bins; transform(c, f) -> (x, y) with exponent = -dy/dx, and
    c_centre the geometric mean of the window's c."""
    x, y = transform(c, f)
    w = (f / fe) ** 2                      # 1 / var(ln f)
    out = []
    for i in range(len(c) - width + 1):
        s, e = slope(x[i:i + width], y[i:i + width], w[i:i + width])
        out.append((math.exp(np.log(c[i:i + width]).mean()), -s, e))
    return out


def loglog(c, f):
    """the power-law transform: exponent a of f ~ c^-a"""
    return np.log(c), np.log(f)
