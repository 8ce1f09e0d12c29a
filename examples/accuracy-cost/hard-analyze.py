#!/usr/bin/python3
"""Accuracy vs cost for the a2 of white-noise-driven hard spheres.

Usage: hard-analyze.py WORKDIR [RESULTSDIR]   (default RESULTSDIR: out/accuracy-cost)

Reads the three campaigns of hard-run.sh (WORKDIR/reference, dt, N) and
writes accuracy-cost-hard.tsv: one row per setting with the replicas' mean
a2 (time average from t = 50), its standard error over the replicas, the
deviation from the reference (exact flows, N = 5000) and the CPU seconds of
one replica.  The run-length rows reuse the reference replicas, each averaged
over a window of T time units from t = 50 on: their spread over the
replicas is the error of one run of that length."""
import glob, math, os, sys
import numpy as np

W = sys.argv[1]
HERE = os.path.dirname(os.path.abspath(__file__))
R = sys.argv[2] if len(sys.argv) > 2 else os.path.join(HERE, "..", "..", "out", "accuracy-cost")
os.makedirs(R, exist_ok=True)
T0 = 50


def read_tsv(path):
    with open(path) as f:
        head = f.readline().rstrip("\n").split("\t")
        rows = [l.rstrip("\n").split("\t") for l in f if l.strip()]
    return head, rows


def points(campaign):
    """[(sweep value or '', [replica rows as dicts], [replica folders])]"""
    out = []
    for p in sorted(glob.glob(os.path.join(W, campaign, "point-*"))):
        h, rows = read_tsv(os.path.join(p, "replicas.tsv"))
        reps = [dict(zip(h, r)) for r in rows if r[h.index("status")] == "ok"]
        ph, prow = read_tsv(os.path.join(p, "point.tsv"))
        value = prow[0][1] if ph[1] not in ("replicas_ok",) else ""
        out.append((value, reps, sorted(glob.glob(os.path.join(p, "r[0-9]*")))))
    return out


def mean_se(x):
    x = np.array(x, dtype=float)
    return x.mean(), x.std(ddof=1) / math.sqrt(len(x))


def window_a2(folder, t1):
    h, rows = read_tsv(os.path.join(folder, "timeseries.tsv"))
    d = np.array(rows, dtype=float)
    t, a2 = d[:, h.index("t")], d[:, h.index("a2")]
    return a2[(t >= T0) & (t <= t1)].mean()


(ref_value, ref_reps, ref_dirs), = points("reference")
ref, ref_se = mean_se([r["a2"] for r in ref_reps])
length = max(float(read_tsv(os.path.join(ref_dirs[0], "timeseries.tsv"))[1][-1][0]), T0)
rows = []


def row(knob, n, flows, dt, t, reps_a2, cpu):
    m, se = mean_se(reps_a2)
    rows.append([knob, n, flows, dt, t, len(reps_a2), cpu, m, se, m - ref, ref_se])


row("reference", 5000, "exact", "-", length - T0, [r["a2"] for r in ref_reps],
    np.mean([float(r["cpu_s"]) for r in ref_reps]))
for value, reps, _ in points("dt"):
    row("dt", 5000, "split", value, length - T0, [r["a2"] for r in reps],
        np.mean([float(r["cpu_s"]) for r in reps]))
for value, reps, _ in points("N"):
    row("N", int(value), "exact", "-", length - T0, [r["a2"] for r in reps],
        np.mean([float(r["cpu_s"]) for r in reps]))
cpu_ref = np.mean([float(r["cpu_s"]) for r in ref_reps])
for t in (30, 100, 300, 1000):
    if T0 + t > length + 1e-9: continue
    vals = [window_a2(d, T0 + t) for d in ref_dirs]
    m, se = mean_se(vals)
    # one run of length t: its error is the spread of the replicas' window means
    rows.append(["T", 5000, "exact", "-", t, len(vals), cpu_ref * (T0 + t) / length, m,
                 np.std(vals, ddof=1), m - ref, ref_se])

head = ["knob", "N", "flows", "dt_collisions", "T", "replicas", "cpu_s_per_run", "a2", "a2_err",
        "a2_minus_ref", "ref_err"]
with open(os.path.join(R, "accuracy-cost-hard.tsv"), "w") as f:
    f.write("\t".join(head) + "\n")
    for r in rows:
        f.write("\t".join(x if isinstance(x, str) else f"{x:.6g}" for x in r) + "\n")
print("\t".join(head))
for r in rows: print("\t".join(x if isinstance(x, str) else f"{x:.6g}" for x in r))
print("T rows: a2_err is the error of ONE run of that length (replica spread); others: of the mean")
