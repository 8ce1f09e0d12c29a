"""The Python examples run (small sizes) and write their TSV and PNG files."""
import csv
import math
import os
import subprocess
import sys
import tempfile
import unittest

import common

EXAMPLES = os.path.join(common.SRCDIR, "examples", "python")

try:
    import matplotlib  # noqa: F401
    HAVE_MPL = True
except ImportError:
    HAVE_MPL = False


def run_example(name, *args):
    return subprocess.run([sys.executable, os.path.join(EXAMPLES, name), *args],
                          capture_output=True, text=True)


def is_png(path):
    with open(path, "rb") as f:
        return f.read(8) == b"\x89PNG\r\n\x1a\n"


@unittest.skipUnless(HAVE_MPL, "matplotlib is not installed")
class Examples(unittest.TestCase):
    def test_demo_fc(self):
        with tempfile.TemporaryDirectory() as out:
            r = run_example("demo_fc.py", "-o", out, "system.particles=2000",
                            "run.collisions=6", "observe.hist_from=2", "observe.hist_min=0.001")
            self.assertEqual(r.returncode, 0, r.stderr)
            self.assertTrue(is_png(os.path.join(out, "demo-fc.png")))
            with open(os.path.join(out, "demo-fc.tsv")) as f:
                rows = list(csv.DictReader(f, delimiter="\t"))
            # ceil(log10(hist_max / hist_min) hist_bins) bins, 0.001 .. 20
            self.assertEqual(len(rows), math.ceil(math.log10(20 / 0.001) * 25))
            # 5 snapshots (collisions 2..6) of 2000 particles, all inside [0.001, 20): in
            # d = 2, P(c < 0.001) = 1e-6 per sample (at 0.01 it is 1e-4, about one in 1e4)
            self.assertEqual(sum(float(r["count"]) for r in rows), 5 * 2000)

    def test_demo_fc_reports_a_bad_override(self):
        with tempfile.TemporaryDirectory() as out:
            r = run_example("demo_fc.py", "-o", out, "kernel.alpha=3")
            self.assertNotEqual(r.returncode, 0)
            self.assertIn("outside its range", r.stderr)

    def test_alpha_sweep(self):
        with tempfile.TemporaryDirectory() as out:
            r = run_example("alpha_sweep.py", "-o", out, "--alphas", "0.3,0.8",
                            "--particles", "500", "--duration", "10")
            self.assertEqual(r.returncode, 0, r.stderr)
            self.assertTrue(is_png(os.path.join(out, "alpha-sweep.png")))
            with open(os.path.join(out, "alpha-sweep.tsv")) as f:
                rows = list(csv.DictReader(f, delimiter="\t"))
            self.assertEqual([float(r["alpha"]) for r in rows], [0.3, 0.8])
            for r in rows:  # exact a2 of the closed moment equations, positive here
                self.assertGreater(float(r["a2_exact"]), 0)
                self.assertGreater(float(r["a2_err"]), 0)


if __name__ == "__main__":
    unittest.main()
