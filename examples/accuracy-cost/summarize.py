#!/usr/bin/env python3
"""Summary of accuracy-cost.tsv: per-knob aggregates, written beside it as
accuracy-cost-summary.tsv and printed.  Usage: summarize.py [TSV]
(default TSV: out/accuracy-cost/accuracy-cost.tsv, what run.sh writes; give
doc/results/accuracy-cost.tsv to refresh the tracked summary)"""
import math, os, sys
HERE = os.path.dirname(os.path.abspath(__file__))
path = sys.argv[1] if len(sys.argv) > 1 else os.path.join(HERE, "..", "..", "out", "accuracy-cost", "accuracy-cost.tsv")
rows = []
with open(path) as f:
    h = f.readline().rstrip("\n").split("\t")
    for l in f:
        v = l.rstrip("\n").split("\t")
        rows.append(dict(zip(h, [v[0]] + [float(x) for x in v[1:]])))
REX = 1.788124157
out = []
def group(knob, key):
    g = {}
    for r in rows:
        if r["knob"] == knob: g.setdefault(r[key], []).append(r)
    return g
# N and T: average over seeds; empirical scatter where there are several seeds
for knob, key in (("N", "N"), ("dt", "dt"), ("T", "T")):
    for k, rs in sorted(group(knob, key).items()):
        n = len(rs)
        m = sum(r["R"] for r in rs) / n
        est = math.sqrt(sum(r["R_err"]**2 for r in rs)) / n          # batch-means error of the mean
        rms = math.sqrt(sum((r["R"] - REX)**2 for r in rs) / n)       # rms deviation of one run
        cpu = sum(r["cpu_s"] for r in rs) / n
        out.append([knob, rs[0]["N"], rs[0]["dt"], rs[0]["T"], n, cpu, m, est, m - REX,
                    rs[0]["split_bias"], rms, sum(r["R_err"] for r in rs) / n,
                    (m - REX) * rs[0]["N"]])
hdr = ["knob", "N", "dt", "T", "runs", "cpu_s_per_run", "R_mean", "R_mean_err", "R_minus_exact",
       "split_bias_exact", "rms_dev_one_run", "batch_err_one_run", "N_times_dev"]
op = os.path.join(os.path.dirname(path), "accuracy-cost-summary.tsv")
with open(op, "w") as f:
    f.write("\t".join(hdr) + "\n")
    for r in out: f.write("\t".join(x if isinstance(x, str) else f"{x:.6g}" for x in r) + "\n")
print("\t".join(hdr))
for r in out: print("\t".join(x if isinstance(x, str) else f"{x:.4g}" for x in r))
# cost model: cpu = N T (a + b/dt) from the dt scan (N = 1e4, T = 1000 + 80 transient)
dts = [r for r in rows if r["knob"] == "dt"] + [r for r in rows if r["knob"] == "T" and r["T"] == 1000]
X = [(1.0, 1.0 / r["dt"]) for r in dts]; y = [r["cpu_s"] / (r["N"] * (r["T"] + 80)) * 1e6 for r in dts]
sxx = sum(1 for _ in X); sx = sum(x[1] for x in X); sxx2 = sum(x[1]**2 for x in X)
sy = sum(y); sxy = sum(x[1] * yy for x, yy in zip(X, y))
b = (sxx * sxy - sx * sy) / (sxx * sxx2 - sx * sx); a = (sy - b * sx) / sxx
print(f"cost model: CPU = N (T+80) [{a:.3f} + {b:.3f}/dt] microseconds (collisions + noise steps)")
