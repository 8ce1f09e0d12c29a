"""The same scene and seed give the same numbers from Python as from C:
the dsmc driver's TSV files, the embedding host program, and a C program
that prints the struct layouts and theory values (tests/python/oracle.c)."""
import ctypes
import math
import os
import signal
import tempfile
import time
import unittest

import numpy as np

import common
import dsmc
from dsmc import _capi


class StructLayout(unittest.TestCase):
    def test_every_mirrored_struct_matches_the_header(self):
        out = common.run([common.ORACLE, "layout"], check=True).stdout
        seen = set()
        for line in out.splitlines():
            name, size, *fields = line.split()
            cls = getattr(_capi, name)
            self.assertEqual(ctypes.sizeof(cls), int(size), name + " size")
            c_fields = dict(f.split("=") for f in fields)
            py_fields = {f[0]: getattr(cls, f[0]) for f in cls._fields_}
            self.assertEqual(set(c_fields), set(py_fields), name + " field names")
            for f, where in c_fields.items():
                off, size = map(int, where.split(":"))
                self.assertEqual(py_fields[f].offset, off, "%s.%s offset" % (name, f))
                self.assertEqual(py_fields[f].size, size, "%s.%s size" % (name, f))
            seen.add(name)
        # dsmc_model only in headers that have the kernel info
        self.assertLessEqual({"dsmc_state", "dsmc_work", "dsmc_stability", "dsmc_theory_tail",
                              "dsmc_theory_root", "dsmc_theory_maxwell", "dsmc_run_options",
                              "dsmc_run_cost", "dsmc_theory_cooling"},
                             seen)
        self.assertEqual("dsmc_model" in seen, _capi.has("dsmc_sim_kernel_info_sized"))
        self.assertEqual("dsmc_weights_info" in seen, _capi.has("dsmc_sim_weights_info_sized"))


class StatusCodes(unittest.TestCase):
    def test_every_status_python_names_is_the_headers(self):
        out = common.run([common.ORACLE, "status"], check=True).stdout
        codes = dict(line.split() for line in out.splitlines())
        self.assertIn("ESTALLED", codes)
        for name, value in codes.items():
            self.assertEqual(getattr(_capi, name), int(value), name)
            self.assertEqual(getattr(dsmc, name), int(value), name)


class SizedOutStructs(unittest.TestCase):
    def test_library_writes_no_more_than_the_callers_size(self):
        # what lets the mirrors lag behind a library whose structs have grown
        with dsmc.Sim({"system": {"dim": 3, "particles": 50}, "kernel hard": {},
                       "run": {"collisions": 1}}) as sim:
            for name, cls in (("dsmc_sim_state_sized", _capi.dsmc_state),
                              ("dsmc_sim_work_sized", _capi.dsmc_work),
                              ("dsmc_sim_stability_sized", _capi.dsmc_stability)):
                size = ctypes.sizeof(cls)
                buf = (ctypes.c_ubyte * (size + 64))(*([0xAB] * (size + 64)))
                part = 8
                st = getattr(_capi.lib, name)(sim._handle(), ctypes.cast(buf, ctypes.POINTER(cls)),
                                              part)
                self.assertEqual(st, 0, name)
                self.assertEqual(bytes(buf[part:]), b"\xab" * (size + 64 - part), name)
            state = _capi.dsmc_state()
            _capi.sim_state(sim._handle(), ctypes.byref(state))
            self.assertEqual((state.dim, state.particles), (3, 50))


class DriverAgreement(unittest.TestCase):
    """Python stepping the sim itself, observable by observable, reproduces
    the C driver's timeseries.tsv to its 9 printed digits; Sim.run() writes
    the same files as the driver, digit for digit."""

    @classmethod
    def setUpClass(cls):
        cls.tmp = tempfile.TemporaryDirectory()
        cls.scene = common.write(os.path.join(cls.tmp.name, "small.ini"), common.SMALL_HCS)
        cls.c_out = os.path.join(cls.tmp.name, "c")
        r = common.run([common.DRIVER, "run", cls.scene, "-o", cls.c_out])
        if r.returncode:
            raise AssertionError("dsmc run failed: " + r.stderr)
        cls.header, cls.rows = common.read_tsv(os.path.join(cls.c_out, "timeseries.tsv"))

    @classmethod
    def tearDownClass(cls):
        cls.tmp.cleanup()

    def col(self, row, name):
        return float(row[self.header.index(name)])

    def assertPrinted(self, printed, value, what):
        # %.9g rounds to 9 significant digits: |error| <= 5e-9 relative
        self.assertLessEqual(abs(value - printed), 5.01e-9 * abs(printed) + 1e-300,
                             "%s: C printed %r, Python has %r" % (what, printed, value))

    def test_python_loop_reproduces_driver_rows(self):
        self.assertEqual(len(self.rows), 5)  # t = 0 and 4 observations
        with dsmc.Sim(dsmc.Scene.from_file(self.scene)) as sim:
            for k, row in enumerate(self.rows):
                if k:
                    sim.step_collisions(k - sim.state.collisions)
                st = sim.state
                self.assertPrinted(self.col(row, "collisions"), st.collisions, "collisions")
                self.assertPrinted(self.col(row, "t"), st.time, "t")
                self.assertPrinted(self.col(row, "T"), st.temperature, "T")
                self.assertPrinted(self.col(row, "log_v0"), st.log_v0, "log_v0")
                self.assertPrinted(self.col(row, "energy_lost"), st.energy_lost, "energy_lost")
                self.assertPrinted(self.col(row, "a2"), sim.a2(), "a2")
                m = sim.moments([1, 3, 4.5])
                for s, v in zip(("1", "3", "4.5"), m):
                    self.assertPrinted(self.col(row, "c^" + s), v, "c^" + s)
                g, e = sim.pair_moments([1, 3], pairs=5000)
                for s, v, ev in zip(("1", "3"), g, e):
                    self.assertPrinted(self.col(row, "g^" + s), v, "g^" + s)
                    self.assertPrinted(self.col(row, "g^%s_err" % s), ev, "g^%s_err" % s)

    def test_sim_run_writes_the_driver_files(self):
        out = os.path.join(self.tmp.name, "py")
        fractions = []
        with dsmc.Sim(dsmc.Scene.from_file(self.scene)) as sim:
            final = sim.run(out, progress=lambda f, st: fractions.append((f, st.collisions)))
        self.assertEqual([f for f, _ in fractions], [0.25, 0.5, 0.75, 1.0])
        self.assertEqual([round(c, 9) for _, c in fractions], [1.0, 2.0, 3.0, 4.0])
        self.assertGreaterEqual(final.collisions, 4)
        quiet = os.path.join(self.tmp.name, "py-quiet")  # no callback: a NULL pointer to C
        with dsmc.Sim(dsmc.Scene.from_file(self.scene)) as sim:
            sim.run(quiet)
        for name in ("timeseries.tsv", "histogram.tsv"):
            self.assertEqual(common.read_tsv(os.path.join(out, name)),
                             common.read_tsv(os.path.join(quiet, name)))
            ch, crows = common.read_tsv(os.path.join(self.c_out, name))
            ph, prows = common.read_tsv(os.path.join(out, name))
            for col in ph:  # the driver may add columns of its own
                self.assertIn(col, ch)
                self.assertEqual([r[ch.index(col)] for r in crows],
                                 [r[ph.index(col)] for r in prows], name + " column " + col)

    def interrupted_run(self, name, raise_at):
        """Sim.run whose progress callback raises at observation raise_at
        (1-based): returns (the exception, rows written, run.tsv)."""
        out = os.path.join(self.tmp.name, name)
        seen = []

        def progress(fraction, st):
            seen.append(fraction)
            if len(seen) == raise_at:
                if name == "sigint":  # Ctrl-C: Python's handler raises in the callback
                    os.kill(os.getpid(), signal.SIGINT)
                    time.sleep(1)  # the handler runs here at the latest
                raise ValueError("stop here")

        with dsmc.Sim(dsmc.Scene.from_file(self.scene)) as sim:
            try:
                sim.run(out, progress=progress)
                caught = None
            except BaseException as e:  # KeyboardInterrupt included
                caught = e
        _, rows = common.read_tsv(os.path.join(out, "timeseries.tsv"))
        with open(os.path.join(out, "run.tsv")) as fh:
            record = dict(line.rstrip("\n").split("\t", 1) for line in fh if "\t" in line)
        return caught, seen, rows, record

    def test_an_exception_in_progress_stops_the_run(self):
        if not _capi.has("dsmc_sim_run_with"):
            self.skipTest("libdsmc without dsmc_sim_run_with")
        caught, seen, rows, record = self.interrupted_run("raises", 2)
        self.assertIsInstance(caught, ValueError)
        self.assertEqual(seen, [0.25, 0.5])  # no callback after the one that raised
        self.assertLess(len(rows), 5)  # the full run has t = 0 and 4 observations
        self.assertTrue(record.get("status", "").startswith("interrupted after"), record)
        left = [f for f in os.listdir(os.path.join(self.tmp.name, "raises")) if f[0] == "."]
        self.assertEqual(left, [])  # no temporary left

    def test_ctrl_c_in_a_run_stops_it(self):
        if not _capi.has("dsmc_sim_run_with"):
            self.skipTest("libdsmc without dsmc_sim_run_with")
        caught, seen, rows, record = self.interrupted_run("sigint", 1)
        self.assertIsInstance(caught, KeyboardInterrupt)
        self.assertEqual(seen, [0.25])
        self.assertLess(len(rows), 5)
        self.assertTrue(record.get("status", "").startswith("interrupted after"), record)

    def test_histogram_object_reproduces_driver_histogram(self):
        _, crows = common.read_tsv(os.path.join(self.c_out, "histogram.tsv"))
        h = dsmc.Histogram(2, 0.05, 5, bins_per_decade=5)  # the scene's hist_bins
        with dsmc.Sim(dsmc.Scene.from_file(self.scene)) as sim:
            for k in range(4):  # hist_from = 0: every observation after t = 0
                sim.step_collisions(k + 1 - sim.state.collisions)
                sim.pair_moments([1, 3], pairs=5000)  # as the run: same RNG use
                h.accumulate(sim)
        a = h.arrays()
        self.assertEqual(h.snapshots, 4)
        self.assertEqual(len(a["f"]), len(crows))
        for k, row in enumerate(crows):
            self.assertPrinted(float(row[3]), a["f"][k], "f bin %d" % k)
            self.assertEqual(float(row[5]), a["count"][k])


class HostAgreement(unittest.TestCase):
    """examples/host (C, scene key by key) against the same steps in Python."""

    def test_host_rows(self):
        r = common.run([common.HOST, "system.particles=3000"])
        self.assertEqual(r.returncode, 0, r.stderr)
        rows = [line.split("\t") for line in r.stdout.splitlines() if not line.startswith(("#", "decay"))]
        self.assertEqual(len(rows), 11)
        scene = dsmc.Scene({"system": {"dim": 3, "particles": 3000, "seed": 7},
                            "kernel": {"maxwell": {"alpha": 0.5, "sigma": 0}},
                            "run": {"collisions": 10}})
        with dsmc.Sim(scene) as sim:
            for k, row in enumerate(rows):
                if k:
                    sim.step_collisions(1.0)
                st = sim.state
                c = sim.scaled_velocities()
                speed = np.sqrt((c ** 2).sum(axis=1))
                self.assertEqual(float(row[0]), round(st.collisions, 4))
                self.assertAlmostEqual(float(row[3]), sim.a2(), places=5)
                # <c^1> from the numpy copy of the velocities, as the host prints it
                self.assertEqual(row[4], "%.6f" % speed.mean())
                self.assertEqual(row[5], "%.6f" % (speed ** 4).mean())
                self.assertEqual(float(row[2]), float("%.6g" % st.temperature))


class TheoryAgreement(unittest.TestCase):
    """Each theory function, called on arrays, equals the C function on the
    same grid bit for bit (the oracle prints exact %a doubles)."""

    @classmethod
    def setUpClass(cls):
        out = common.run([common.ORACLE, "theory"], check=True).stdout
        cls.lines = [line.split() for line in out.splitlines()]

    def rows(self, name):
        return [r[1:] for r in self.lines if r[0] == name]

    @staticmethod
    def num(x):
        return float.fromhex(x) if "0x" in x or x in ("inf", "-inf", "nan", "-nan") else int(x)

    def grid(self, name, n_in):
        rows = [[self.num(x) for x in r] for r in self.rows(name)]
        self.assertTrue(rows, name)
        status = np.array([r[0] for r in rows])
        ins = [np.array([r[1 + k] for r in rows]) for k in range(n_in)]
        outs = [np.array([r[k] for r in rows], dtype=float) for k in range(1 + n_in, len(rows[0]))]
        return status, ins, outs

    def assertSame(self, expect, got, what):
        expect, got = np.asarray(expect, dtype=float), np.asarray(got, dtype=float)
        same = (expect == got) | (np.isnan(expect) & np.isnan(got))
        self.assertTrue(same.all(), "%s differs at %s: C %s, Python %s" % (
            what, np.nonzero(~same)[0], expect[~same], got[~same]))

    def test_lambda_family(self):
        for name, fn, n_in in (("lambda2", dsmc.theory.lambda2, 3),
                               ("lambda_s", dsmc.theory.lambda_s, 4),
                               ("te_wn", dsmc.theory.te_wn, 4),
                               ("beta_s", dsmc.theory.beta_s, 2)):
            status, ins, outs = self.grid(name, n_in)
            self.assertTrue((status == 0).all(), name)
            self.assertSame(outs[0], fn(*ins), name)

    def test_two_argument_functions(self):
        # grid over (d, alpha); nu = 1, sigma = 0.5 and beta_b = 1.5 as in the oracle.  Where C
        # fails (d = 1 at alpha = 1, for instance) Python must fail too (NaN with errors="nan").
        th = dsmc.theory
        for name, fn in (("sonine_a2_cooling", th.sonine_a2_cooling),
                         ("sonine_a2_wn", th.sonine_a2_wn),
                         ("chi_wn", lambda d, a, **kw: th.chi_wn(d, a, 1.0, **kw)),
                         ("chi_wn_seed", lambda d, a, **kw: th.chi_wn_seed(d, a, 1.0, **kw)),
                         ("k_sigma", lambda d, a, **kw: th.k_sigma(d, 0.5, a, 1.5, **kw))):
            status, ins, outs = self.grid(name, 2)
            ok = status == 0
            got = np.asarray(fn(*ins, errors="nan"))
            self.assertSame(outs[0][ok], got[ok], name)
            self.assertTrue(np.isnan(got[~ok]).all(), name + " failures")

    def test_roots(self):
        for name, fn, extra in (("root_wn", dsmc.theory.root_wn, ()),
                                ("root_source", dsmc.theory.root_source, (0.5,))):
            status, ins, outs = self.grid(name, 3)
            r = fn(*ins, *extra)
            self.assertTrue((r.status == status).all(), name + " status")
            self.assertSame(outs[0], r.s, name + " s")
            self.assertSame(outs[1], r.a, name + " a")
            self.assertSame(outs[2], r.evaluations, name + " evaluations")
            self.assertSame(outs[3], r.why, name + " why")
            self.assertIn(dsmc.theory.ROOT_FOUND, r.why)
            self.assertIn(dsmc.theory.ROOT_ELASTIC, r.why)  # alpha = 1 is on the grid

    def test_maxwell_and_tails(self):
        status, ins, outs = self.grid("maxwell", 3)
        ok = status == 0
        m = dsmc.theory.maxwell_moments(*ins, errors="nan")
        self.assertTrue(((m.status == 0) == ok).all())
        self.assertFalse(ok.all())  # d = 1, alpha = 1 fails in C and is NaN here
        for k, f in enumerate(("A", "B", "a2_wn", "hcs_finite", "a2_hcs")):
            self.assertSame(outs[k][ok], np.asarray(getattr(m, f), dtype=float)[ok], f)
        self.assertTrue(np.isnan(m.A[~ok]).all())
        status, ins, outs = self.grid("tail_wn", 3)
        t = dsmc.theory.tail_wn(*ins, 1.0, 2.5)
        self.assertTrue((t.status == status).all(), "tail_wn status")
        for k, f in enumerate(("b", "stability", "regime", "beta", "chi", "chi_seed")):
            good = status == 0
            self.assertSame(outs[k][good], np.asarray(getattr(t, f), dtype=float)[good], f)
        self.assertSame(outs[0], t.b, "b")  # set even when the state has no such tail

    def test_scalar_calls_give_python_floats(self):
        x = dsmc.theory.lambda_s(2, 1.0, 0.8, 4)
        self.assertIsInstance(x, float)
        y = ctypes.c_double()
        _capi.lib.dsmc_theory_lambda(2, 1.0, 0.8, 4.0, ctypes.byref(y))
        self.assertEqual(x, y.value)
        self.assertTrue(math.isfinite(x))


if __name__ == "__main__":
    unittest.main()
