"""The weighted-particle mode's calls (dsmc-weights.h) from Python:
Sim.weights_info and Sim.weighted_particles on a weighted sim, against the
sim's own moments and a2 (sum w c^s, exact up to rounding) and against
run.tsv's line; the library writes no more of dsmc_weights_info than the
size it is given; a weighted sim's snapshot restored continues with
the same particles, bit for bit; a plain sim refuses both calls with a
message."""
import ctypes
import os
import tempfile
import unittest

import numpy as np

import dsmc
from dsmc import _capi

# d = 3 hard spheres under white noise with a small cap, so that the steps
# split, and reduce when the count passes it.
SCENE = {"system": {"dim": 3, "particles": 400, "seed": 21},
         "kernel hard": {"alpha": 0.6}, "forcing wn": {"D": 0.2},
         "run": {"collisions": 20, "dt": 0.05}, "weights": {"particles": 900}}


@unittest.skipUnless(_capi.has("dsmc_sim_weighted_particles"), "libdsmc has no weighted mode")
class Weighted(unittest.TestCase):
    def test_start_is_the_plain_start_with_equal_weights(self):
        with dsmc.Sim(SCENE) as sim:
            info = sim.weights_info
            self.assertEqual((info.particles, info.cap, info.most), (400, 900, 400))
            self.assertEqual((info.splits, info.reductions, info.collisions), (0, 0, 0))
            self.assertAlmostEqual(info.total_weight, 1.0, delta=1e-13)
            self.assertGreater(info.bytes, 900 * (8 * 3 + 56) - 1)  # 8 d + 56 bytes each
            c, w = sim.weighted_particles()
            self.assertEqual((c.shape, w.shape), ((400, 3), (400,)))
            self.assertTrue(np.all(w == w[0]))
            self.assertAlmostEqual(float(w.sum()), 1.0, delta=1e-13)

    def test_particles_give_the_sims_moments(self):
        with dsmc.Sim(SCENE) as sim:
            for _ in range(4):
                sim.step_collisions(5)
                info = sim.weights_info
                c, w = sim.weighted_particles()
                self.assertEqual(c.shape, (info.particles, 3))
                self.assertAlmostEqual(float(w.sum()), 1.0, delta=1e-12)
                self.assertTrue(np.all(w > 0))
                c2 = (c * c).sum(axis=1)
                s = np.array([1.0, 2.0, 4.0, 6.5])
                mine = np.array([(w * c2 ** (x / 2)).sum() for x in s])
                np.testing.assert_allclose(sim.moments(s), mine, rtol=1e-12)
                self.assertAlmostEqual(mine[1], 1.5, delta=1e-12)  # <c^2> = d/2
                a2 = 3 / 5 * mine[2] / mine[1] ** 2 - 1
                self.assertAlmostEqual(sim.a2(), a2, delta=1e-12)
            self.assertGreater(info.splits, 0)
            self.assertGreater(info.reductions, 0)
            self.assertLessEqual(info.particles, info.cap)
            self.assertGreaterEqual(info.most, info.particles)

    def test_info_is_what_run_tsv_reports(self):
        with tempfile.TemporaryDirectory() as tmp:
            with dsmc.Sim(SCENE) as sim:
                sim.run(os.path.join(tmp, "py"))
                info = sim.weights_info
            with open(os.path.join(tmp, "py", "run.tsv")) as f:
                line = [ln for ln in f if ln.startswith("pair_selection")][0]
            want = ("weighted particles: %d now (most %d, cap %d), %d splits, %d reductions"
                    % (info.particles, info.most, info.cap, info.splits, info.reductions))
            self.assertIn(want, line)

    @unittest.skipUnless(_capi.has("dsmc_sim_snapshot"), "libdsmc has no snapshots")
    def test_snapshot_continues_the_same_particles(self):
        with tempfile.TemporaryDirectory() as tmp:
            path = os.path.join(tmp, "w.snap")
            with dsmc.Sim(SCENE) as a:
                a.step_collisions(6)
                a.snapshot(path)
                with dsmc.Sim.restore(path) as b:
                    for sim in (a, b):
                        sim.step_collisions(6)
                    ca, wa = a.weighted_particles()
                    cb, wb = b.weighted_particles()
                    self.assertTrue(np.array_equal(ca, cb) and np.array_equal(wa, wb))
                    self.assertEqual(a.weights_info, b.weights_info)
                    self.assertGreater(a.weights_info.reductions, 0)

    def test_library_writes_no_more_than_the_callers_size(self):
        with dsmc.Sim(SCENE) as sim:
            size = ctypes.sizeof(_capi.dsmc_weights_info)
            buf = (ctypes.c_ubyte * (size + 64))(*([0xAB] * (size + 64)))
            st = _capi.lib.dsmc_sim_weights_info_sized(
                sim._handle(), ctypes.cast(buf, ctypes.POINTER(_capi.dsmc_weights_info)), 8)
            self.assertEqual(st, 0)
            self.assertEqual(bytes(buf[8:]), b"\xab" * (size + 56))
            self.assertEqual(int.from_bytes(bytes(buf[:8]), "little"), 400)

    def test_a_plain_sim_refuses_both(self):
        plain = {k: v for k, v in SCENE.items() if k != "weights"}
        with dsmc.Sim(plain) as sim:
            with self.assertRaises(dsmc.DsmcError) as e:
                sim.weights_info
            self.assertEqual(e.exception.status, dsmc.EINVAL)
            self.assertIn("no [weights] section", str(e.exception))
            with self.assertRaises(dsmc.DsmcError) as e:
                sim.weighted_particles()
            self.assertIn("dsmc_sim_weighted_particles", str(e.exception))


if __name__ == "__main__":
    unittest.main()
