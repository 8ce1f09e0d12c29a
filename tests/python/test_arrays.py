"""numpy arrays from Sim have the right shape, dtype and units, and agree
with what numpy computes from the velocities themselves."""
import math
import unittest

import numpy as np

import dsmc

N = 4000


def scene(dim, kernel="hard", seed=2, **kernel_params):
    return dsmc.Scene({"system": {"dim": dim, "particles": N, "seed": seed},
                       "kernel " + kernel: kernel_params or {"alpha": 0.8},
                       "run": {"collisions": 1}})


class Velocities(unittest.TestCase):
    def test_shape_dtype_and_scaled_units(self):
        for dim in (1, 2, 3):
            with dsmc.Sim(scene(dim)) as sim:
                sim.step_collisions(1)
                c = sim.scaled_velocities()
                self.assertEqual(c.shape, (N, dim))
                self.assertEqual(c.dtype, np.float64)
                self.assertTrue(c.flags.c_contiguous and c.flags.owndata)
                # c = v / v0 with <v^2> = (d/2) v0^2: <c^2> = d/2 up to rounding
                self.assertAlmostEqual((c ** 2).sum(axis=1).mean(), dim / 2, delta=1e-12 * dim)
                # collisions conserve momentum and the initial draw removes it
                self.assertLess(np.abs(c.mean(axis=0)).max(), 1e-12)

    def test_copy_by_default_and_out(self):
        with dsmc.Sim(scene(2)) as sim:
            for get in (sim.velocities, sim.scaled_velocities):
                c = get()
                c[:] = 0  # a copy: the sim is untouched
                again = get()
                self.assertGreater(np.abs(again).sum(), 0)
                buf = np.empty((N, 2))
                self.assertIs(get(out=buf), buf)
                np.testing.assert_array_equal(buf, again)

    def test_physical_and_scaled_units(self):
        with dsmc.Sim(scene(3)) as sim:
            sim.step_collisions(2)  # cooled: v0 < 1
            st = sim.state
            v, c = sim.velocities(), sim.scaled_velocities()
            v0 = math.exp(st.log_v0)
            self.assertLess(v0, 0.9)
            np.testing.assert_allclose(v, c * v0, rtol=1e-13, atol=1e-15)
            # physical T = <v^2>/d
            self.assertAlmostEqual((v ** 2).sum(axis=1).mean() / 3, st.temperature,
                                   delta=1e-12 * st.temperature)
            # get then set (the same unit) changes nothing but rounding
            sim.set_velocities(v)
            self.assertAlmostEqual(sim.state.temperature, st.temperature,
                                   delta=1e-12 * st.temperature)
            np.testing.assert_allclose(sim.velocities(), v, rtol=1e-12, atol=1e-14)

    def test_set_velocities_in_physical_units(self):
        rng = np.random.default_rng(7)
        with dsmc.Sim(scene(3)) as sim:
            v = rng.normal(size=(N, 3)) * 3.0 + np.array([1.0, -2.0, 0.5])
            sim.set_velocities(v)
            v = v - v.mean(axis=0)  # the library removes the total momentum
            st = sim.state
            # T = <v^2>/d (physical) and v0^2 = 2 T
            self.assertAlmostEqual(st.temperature, (v ** 2).sum(axis=1).mean() / 3,
                                   delta=1e-12 * st.temperature)
            v0 = math.sqrt(2 * st.temperature)
            self.assertAlmostEqual(st.log_v0, math.log(v0), delta=1e-12)
            np.testing.assert_allclose(sim.scaled_velocities(), v / v0, rtol=1e-12, atol=1e-13)
            np.testing.assert_allclose(sim.velocities(), v, rtol=1e-12, atol=1e-12)
            # a 1D sim also takes a flat (N,) array
        with dsmc.Sim(scene(1)) as sim1:
            sim1.set_velocities(rng.normal(size=N))
            self.assertEqual(sim1.velocities().shape, (N, 1))

    def test_set_velocities_accepts_lists_and_other_dtypes(self):
        with dsmc.Sim(scene(2)) as sim:
            v = np.arange(2 * N, dtype=np.int32).reshape(N, 2) % 7
            sim.set_velocities(v)  # converted to float64
            w = v - v.mean(axis=0)
            np.testing.assert_allclose(sim.velocities(),
                                       w, rtol=1e-12, atol=1e-12)
            sim.set_velocities(w.tolist())


class Moments(unittest.TestCase):
    def test_moments_match_numpy_and_keep_the_shape(self):
        with dsmc.Sim(scene(2)) as sim:
            sim.step_collisions(2)
            c = np.sqrt((sim.scaled_velocities() ** 2).sum(axis=1))
            s = np.array([[0.5, 1.0], [3.0, 4.0], [-1.5, 6.0]])
            m = sim.moments(s)
            self.assertEqual(m.shape, s.shape)
            self.assertEqual(m.dtype, np.float64)
            expect = np.array([(c ** x).mean() for x in s.ravel()]).reshape(s.shape)
            np.testing.assert_allclose(m, expect, rtol=1e-12)
            self.assertIsInstance(sim.moments(2), float)
            self.assertAlmostEqual(sim.moments(2), 1.0, delta=1e-12)  # d/2
            self.assertAlmostEqual(sim.moments(0), 1.0, delta=1e-15)
            a2 = sim.a2()
            self.assertAlmostEqual(a2, 2 / 4 * (c ** 4).mean() / (c ** 2).mean() ** 2 - 1,
                                   delta=1e-12)
            self.assertEqual(sim.moments([]).shape, (0,))

    def test_pair_moments_values_errors_and_physics(self):
        # <<g^2>> = 2 <c^2> - 2 |<c>|^2 = d exactly for zero total momentum;
        # the estimate from P pairs must be within 4 standard errors of it.
        with dsmc.Sim(scene(3, "maxwell", alpha=0.5, sigma=0.0)) as sim:
            sim.step_collisions(1)
            g, e = sim.pair_moments([2.0, 1.0], pairs=200000)
            self.assertEqual(g.shape, (2,))
            self.assertEqual(e.shape, (2,))
            self.assertTrue((e > 0).all())
            self.assertLess(abs(g[0] - 3.0), 4 * e[0])
            # standard error ~ std / sqrt(P): about 1/sqrt(2e5) of <<g^2>>'s spread
            self.assertLess(e[0], 0.02)
            g1, e1 = sim.pair_moments(1.0, pairs=1000)
            self.assertIsInstance(g1, float)
            self.assertIsInstance(e1, float)
            work = sim.work
            self.assertEqual(work.pair_evals, 2)


class StateAndWork(unittest.TestCase):
    def test_fresh_and_stepped_state(self):
        with dsmc.Sim(scene(2)) as sim:
            st = sim.state
            self.assertIsInstance(st, dsmc.State)
            self.assertEqual((st.dim, st.particles), (2, N))
            self.assertEqual(st.time, 0.0)
            self.assertEqual(st.log_time, -math.inf)
            self.assertEqual(st.collisions, 0.0)
            st2 = sim.step_collisions(1.5)
            # collisions per particle = 2 accepted / N, stepped to at least the target
            self.assertGreaterEqual(st2.collisions, 1.5)
            self.assertLess(st2.collisions, 1.5 + 0.05)
            self.assertEqual(st2.collisions, 2 * st2.accepted / N)
            self.assertGreater(st2.candidates, st2.accepted)
            st3 = sim.step(0.25)
            self.assertAlmostEqual(st3.time - st2.time, 0.25, delta=1e-12)
            self.assertEqual(sim.state, st3)
            w = sim.work
            self.assertIsInstance(w, dsmc.Work)
            self.assertGreater(w.batches, 0)
            self.assertEqual(w.forcing_calls, 0)  # no forcing in the scene

    def test_energy_budget_of_free_cooling(self):
        # every collision loses energy: T(t) = T(0) - (energy lost per particle)/d
        with dsmc.Sim(scene(2)) as sim:
            t0 = sim.state.temperature
            st = sim.step_collisions(3)
            self.assertAlmostEqual(st.temperature, t0 - st.energy_lost / 2,
                                   delta=1e-9 * t0)

    def test_stability_dataclass(self):
        with dsmc.Sim(scene(2)) as sim:
            sim.step_collisions(3)
            s = sim.stability()
            self.assertIn(s.verdict, ("undetermined", "steady", "cooling", "heating"))
            self.assertIsInstance(s.summary, str)
            self.assertTrue(s.summary)


class Histograms(unittest.TestCase):
    def test_units_and_normalisation(self):
        dim = 2
        with dsmc.Sim(scene(dim)) as sim:
            sim.step_collisions(1)
            h = sim.histogram(cmin=0.01, cmax=10.0, bins_per_decade=4)
            a = h.arrays()
            self.assertEqual(set(a), {"c_lo", "c_hi", "c", "f", "f_err", "count"})
            n = len(h)
            self.assertEqual(n, 12)  # 3 decades x 4
            for v in a.values():
                self.assertEqual(v.shape, (n,))
                self.assertEqual(v.dtype, np.float64)
            np.testing.assert_allclose(a["c_hi"][:-1], a["c_lo"][1:], rtol=1e-12)
            self.assertAlmostEqual(a["c_lo"][0], 0.01, delta=1e-15)
            self.assertAlmostEqual(a["c_hi"][-1], 10.0, delta=1e-12)
            # every particle counted once (all speeds in [0.01, 10] here)
            c = np.sqrt((sim.scaled_velocities() ** 2).sum(axis=1))
            inside = ((c >= 0.01) & (c < 10)).sum()
            self.assertEqual(a["count"].sum(), inside)
            # f is a d-dimensional density: count / (N * shell volume), shell
            # volume in 2D = pi (hi^2 - lo^2)
            shell = math.pi * (a["c_hi"] ** 2 - a["c_lo"] ** 2)
            np.testing.assert_allclose(a["f"], a["count"] / (N * shell), rtol=1e-9)
            np.testing.assert_allclose(a["f_err"], np.sqrt(a["count"]) / (N * shell),
                                       rtol=1e-9)
            # and it integrates to the fraction of particles inside the range
            self.assertAlmostEqual((a["f"] * shell).sum(), inside / N, delta=1e-12)
            h.accumulate(sim)
            self.assertEqual(h.snapshots, 2)
            h.close()
            with self.assertRaises(ValueError):
                h.arrays()


if __name__ == "__main__":
    unittest.main()
