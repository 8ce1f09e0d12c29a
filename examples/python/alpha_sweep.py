#!/usr/bin/env python3
"""A short sweep over the restitution coefficient: the stationary Sonine
coefficient a2 of 3D Maxwell molecules driven by white noise, measured by
DSMC, against the exact a2 from the closed moment equations
(dsmc.theory.maxwell_moments).

    alpha_sweep.py [-o OUTDIR] [--alphas 0.1,0.3,...] [--particles N]
                   [--duration T] [--seed S]

For each alpha the noise strength is D = lambda_2 / 4, which makes the
steady state v0 = 1.  a2 is averaged over the second half of the run, its
standard error from 10 batch means.  Writes OUTDIR/alpha-sweep.tsv and
OUTDIR/alpha-sweep.png (matplotlib, Agg backend)."""
import argparse
import os
import sys

import matplotlib
matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

import dsmc  # noqa: E402

D, SIGMA = 3, 0.0


def measure(alpha, particles, duration, seed, dt=0.02, every=0.5):
    """(mean a2, standard error) over the second half of a run."""
    lam2 = dsmc.theory.lambda2(D, SIGMA, alpha)
    scene = dsmc.Scene({"system": {"dim": D, "particles": particles, "seed": seed},
                        "kernel maxwell": {"alpha": alpha, "sigma": SIGMA},
                        "forcing wn": {"D": lam2 / 4},
                        "run": {"duration": duration, "dt": dt}})
    samples = []
    with dsmc.Sim(scene) as sim:
        n = int(round(duration / every))
        for k in range(1, n + 1):
            sim.step(every)
            if k > n // 2:
                samples.append(sim.a2())
    blocks = np.array_split(np.array(samples), 10)
    means = np.array([b.mean() for b in blocks])
    return means.mean(), means.std(ddof=1) / np.sqrt(len(means))


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("-o", "--out", default="out/python-sweep")
    ap.add_argument("--alphas", default="0.1,0.3,0.5,0.7,0.9")
    ap.add_argument("--particles", type=int, default=10000)
    ap.add_argument("--duration", type=float, default=200.0)
    ap.add_argument("--seed", type=int, default=1)
    args = ap.parse_args(argv)
    alphas = np.array([float(a) for a in args.alphas.split(",")])
    os.makedirs(args.out, exist_ok=True)

    exact = dsmc.theory.maxwell_moments(D, SIGMA, alphas).a2_wn  # one call, broadcast
    rows = []
    for alpha, a2_exact in zip(alphas, exact):
        a2, err = measure(alpha, args.particles, args.duration, args.seed)
        rows.append((alpha, a2, err, a2_exact, (a2 - a2_exact) / err))
        print("alpha = %.3f: a2 = %.5f +- %.5f, exact %.5f (%+.1f sigma)" % rows[-1])

    tsv = os.path.join(args.out, "alpha-sweep.tsv")
    with open(tsv, "w") as f:
        f.write("alpha\ta2\ta2_err\ta2_exact\tz\n")
        for r in rows:
            f.write("%.6g\t%.9g\t%.3g\t%.9g\t%.3g\n" % r)

    fine = np.linspace(0, 1, 201)
    m = dsmc.theory.maxwell_moments(D, SIGMA, fine, errors="nan")
    fig, ax = plt.subplots(figsize=(7, 5))
    ax.plot(fine, m.a2_wn, color="#2c3e50", label="exact (closed moment equations)")
    r = np.array(rows)
    ax.errorbar(r[:, 0], r[:, 1], yerr=r[:, 2], fmt="o", color="#c0392b",
                label="DSMC, N = %d, t = %g" % (args.particles, args.duration))
    ax.axhline(0, color="#999999", lw=0.8)
    ax.set_xlabel(r"restitution coefficient $\alpha$")
    ax.set_ylabel(r"$a_2$")
    ax.set_title("White-noise driven Maxwell molecules, d = 3")
    ax.legend()
    fig.tight_layout()
    png = os.path.join(args.out, "alpha-sweep.png")
    fig.savefig(png, dpi=100)
    print("alpha_sweep: %s, %s" % (tsv, png))
    return 0


if __name__ == "__main__":
    sys.exit(main())
