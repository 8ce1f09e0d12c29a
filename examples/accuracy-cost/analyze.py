#!/usr/bin/env python3
"""Stationary R = <c^4>/<c^2>^2 from a timeseries.tsv: mean over t >= t0,
standard error from batch means (20 batches).  Usage: analyze.py TS t0"""
import sys, math
def load(path):
    with open(path) as f:
        h = f.readline().rstrip("\n").split("\t")
        rows = [l.rstrip("\n").split("\t") for l in f if l.strip()]
    return h, rows
def batch_mean(x, nb=20):
    n = len(x) // nb
    if n < 1: raise SystemExit("too few samples")
    bm = [sum(x[k*n:(k+1)*n]) / n for k in range(nb)]
    m = sum(bm) / nb
    var = sum((b - m) ** 2 for b in bm) / (nb - 1)
    return m, math.sqrt(var / nb)
if __name__ == "__main__":
    h, rows = load(sys.argv[1]); t0 = float(sys.argv[2])
    it, ic = h.index("t"), h.index("c^4")
    x = [float(r[ic]) / 2.25 for r in rows if float(r[it]) >= t0]
    m, e = batch_mean(x)
    print(f"{m:.6f}\t{e:.6f}\t{len(x)}")
