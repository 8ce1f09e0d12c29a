#!/usr/bin/python3
"""The Fig. 2 tables of doc/results.md (sections 4 and 9b), printed as
Markdown from fig2-exponents.tsv (written by local.py), so that every number
there comes from the tracked TSV by one command.

Usage: fig2-tables.py [RESULTSDIR]   (default: doc/results)

Values are "x +- err (ratio to the TE root)"; errors are the standard error
of the mean over the replicas; "-" where the counts do not reach that c."""
import csv, math, os, sys

HERE = os.path.dirname(os.path.abspath(__file__))
R = sys.argv[1] if len(sys.argv) > 1 else os.path.join(HERE, "..", "..", "doc", "results")
with open(os.path.join(R, "fig2-exponents.tsv")) as f:
    ROWS = list(csv.DictReader(f, delimiter="\t"))


def num(r, k):
    return float(r[k]) if r.get(k) not in (None, "", "nan") else float("nan")


def cell(r, value, err):
    v, e, te = num(r, value), num(r, err), num(r, "a_TE")
    if math.isnan(v): return "-"
    es = "" if math.isnan(e) else f" +- {e:.3f}"
    return f"{v:.3f}{es} ({v / te:.3f})"


def local(r, c): return cell(r, f"local_c{c}", f"local_err_c{c}")
def fit(r, w): return cell(r, f"fit_{w}", f"fit_err_{w}")


def table(title, head, rows):
    print(title + "\n")
    print("| " + " | ".join(head) + " |")
    print("|" + "---|" * len(head))
    for r in rows: print("| " + " | ".join(r) + " |")
    print()


def common(r):
    return [f"{num(r, 'eps_cut'):.4f}", f"{num(r, 'dlnv0_dt'):.1e} +- {num(r, 'dlnv0_dt_err'):.1e}",
            f"{num(r, 'kappa'):.3f} +- {num(r, 'kappa_err'):.3f}",
            f"{num(r, 'T_end_min'):.2f}-{num(r, 'T_end_max'):.2f}", r["replicas"], f"{num(r, 'cpu_s'):.0f}"]


COMMON = ["eps (cut)", "d ln v0/dt", "kappa", "T at the end (from 0.5)", "replicas", "CPU s (all replicas)"]


main = [r for r in ROWS if r["set"] == "main" and r["N"] == "2000" and r["gcut"] == "0.05"
        and num(r, "duration") == 5000]
table("Set main (fig2-campaign.sh: N = 2000, gcut = 0.05 compensated, 5000 time units):",
      ["alpha", "TE root a", "local c = 2.8", "local c = 3.5", "local c = 4.5", "local c = 5.6",
       "local c = 7.1", "fit c = 3-8", "fit c = 4-11"] + COMMON,
      [[r["alpha"], f"{num(r, 'a_TE'):.3f}", local(r, 2.8), local(r, 3.5), local(r, 4.5), local(r, 5.6),
        local(r, 7.1), fit(r, "3_8"), fit(r, "4_11")] + common(r) for r in main])

deep = [r for r in ROWS if r["set"] == "deep"]
table("Set deep (fig2-deep.sh), local slopes:",
      ["alpha", "TE root a", "N", "run length", "local c = 3.5", "local c = 4.5", "local c = 5.6",
       "local c = 7.1", "local c = 8.9", "local c = 11.2", "local c = 14.1"],
      [[r["alpha"], f"{num(r, 'a_TE'):.3f}", r["N"], f"{num(r, 'duration'):.0f}", local(r, 3.5),
        local(r, 4.5), local(r, 5.6), local(r, 7.1), local(r, 8.9), local(r, 11.2), local(r, 14.1)]
       for r in deep])
table("Set deep, fits over a window (c = 5-12 is the primary one, fixed before the runs; "
      "fit_cmax in brackets where the counts end before the window does):",
      ["alpha", "TE root a", "fit c = 3-8", "fit c = 4-11", "**fit c = 5-12**", "fit c = 8-20"] + COMMON,
      [[r["alpha"], f"{num(r, 'a_TE'):.3f}", fit(r, "3_8"), fit(r, "4_11"), "**" + fit(r, "5_12") + "**",
        fit(r, "8_20") + ("" if num(r, "fit_cmax_8_20") >= 20 else f" [to {num(r, 'fit_cmax_8_20'):.1f}]")]
       + common(r) for r in deep])

cost = [r for r in ROWS if r["set"] == "cost"] + [r for r in main if r["alpha"] == "0.5"]
table("Knobs at alpha = 0.5 (set cost, and the main campaign's point last):",
      ["alpha", "N", "gcut", "run length", "replicas", "CPU s (all replicas)",
       "CPU s per replica and unit time", "eps (cut)", "eps / gcut^2", "local c = 2.8", "local c = 3.5",
       "local c = 4.5", "fit c = 3-8"],
      [[r["alpha"], r["N"], r["gcut"], f"{num(r, 'duration'):.0f}", r["replicas"], f"{num(r, 'cpu_s'):.1f}",
        f"{num(r, 'cpu_s') / int(r['replicas']) / num(r, 'duration'):.3g}", f"{num(r, 'eps_cut'):.2e}",
        f"{num(r, 'eps_cut') / num(r, 'gcut') ** 2:.2f}", local(r, 2.8), local(r, 3.5), local(r, 4.5),
        fit(r, "3_8")] for r in cost])
