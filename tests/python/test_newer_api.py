"""Parts of the C API that newer libdsmc versions add (the kernel info,
the effective scene as text, snapshots): tested where the loaded library has them,
skipped where it predates them, and refused with NotImplementedError."""
import os
import tempfile
import unittest

import numpy as np

import dsmc
from dsmc import _capi

SCENE = {"system": {"dim": 3, "particles": 500, "seed": 9},
         "kernel maxwell": {"alpha": 0.6, "sigma": 0.5},
         "forcing wn": {"D": 0.1}, "run": {"duration": 1, "dt": 0.05}}


class KernelInfo(unittest.TestCase):
    @unittest.skipUnless(_capi.has("dsmc_sim_kernel_info_sized"), "libdsmc has no kernel info")
    def test_model_of_sim_and_scene(self):
        sc = dsmc.Scene(SCENE).validate()
        m = sc.model
        self.assertEqual((m.dim, m.particles, m.kernel, m.forcings), (3, 500, "maxwell", 1))
        self.assertEqual((m.alpha, m.sigma, m.nu), (0.6, 0.5, 0.0))  # Maxwell molecules: nu = 0
        with dsmc.Sim(sc) as sim:
            self.assertEqual(sim.model, m)

    @unittest.skipIf(_capi.has("dsmc_sim_kernel_info_sized"), "libdsmc has the kernel info")
    def test_model_refused_by_an_older_library(self):
        with dsmc.Sim(SCENE) as sim:
            with self.assertRaises(NotImplementedError):
                sim.model


class SceneFormat(unittest.TestCase):
    @unittest.skipUnless(_capi.has("dsmc_scene_format"), "libdsmc has no dsmc_scene_format")
    def test_format_round_trips(self):
        sc = dsmc.Scene(SCENE).validate()
        text = sc.format()
        self.assertIn("[kernel maxwell]", text)
        again = dsmc.Scene.from_string(text, origin="formatted").validate()
        self.assertEqual(again.format(), text)
        with dsmc.Sim(sc) as a, dsmc.Sim(again) as b:
            a.step(0.5)
            b.step(0.5)
            self.assertEqual(a.state, b.state)

    @unittest.skipUnless(_capi.has("dsmc_scene_format"), "libdsmc has no dsmc_scene_format")
    def test_format_needs_a_valid_scene(self):
        with self.assertRaises(dsmc.DsmcError):
            dsmc.Scene({"system": {"dim": 2}}).format()

    @unittest.skipIf(_capi.has("dsmc_scene_format"), "libdsmc has dsmc_scene_format")
    def test_format_refused_by_an_older_library(self):
        with self.assertRaises(NotImplementedError):
            dsmc.Scene(SCENE).format()


class Snapshots(unittest.TestCase):
    @unittest.skipUnless(_capi.has("dsmc_sim_snapshot"), "libdsmc has no snapshots")
    def test_split_run_continues_bit_for_bit(self):
        with tempfile.TemporaryDirectory() as tmp:
            path = os.path.join(tmp, "snap.bin")
            with dsmc.Sim(SCENE) as sim:
                sim.step(0.4)
                sim.snapshot(path)
                sim.step(0.4)
                expect = sim.state, sim.velocities(), sim.pair_moments([1.0, 3.0], pairs=1000)
            with dsmc.Sim.restore(path) as again:
                self.assertEqual((again.dim, again.particles), (3, 500))
                again.step(0.4)
                self.assertEqual(again.state, expect[0])
                np.testing.assert_array_equal(again.velocities(), expect[1])
                g, e = again.pair_moments([1.0, 3.0], pairs=1000)
                np.testing.assert_array_equal(g, expect[2][0])
                np.testing.assert_array_equal(e, expect[2][1])

    @unittest.skipUnless(_capi.has("dsmc_sim_restore"), "libdsmc has no snapshots")
    def test_bad_files_raise_with_the_library_message(self):
        with tempfile.TemporaryDirectory() as tmp:
            missing = os.path.join(tmp, "missing.bin")
            with self.assertRaises(dsmc.DsmcError) as cm:
                dsmc.Sim.restore(missing)
            self.assertIn("missing.bin", str(cm.exception))
            junk = os.path.join(tmp, "junk.bin")
            with open(junk, "wb") as f:
                f.write(b"not a snapshot" * 10)
            with self.assertRaises(dsmc.DsmcError) as cm:
                dsmc.Sim.restore(junk)
            self.assertIn("junk.bin", str(cm.exception))
            with dsmc.Sim(SCENE) as sim:
                with self.assertRaises(dsmc.FileError):
                    sim.snapshot(os.path.join(tmp, "no", "such", "dir", "s.bin"))

    @unittest.skipIf(_capi.has("dsmc_sim_snapshot"), "libdsmc has snapshots")
    def test_snapshot_refused_by_an_older_library(self):
        with dsmc.Sim(SCENE) as sim:
            with self.assertRaises(NotImplementedError):
                sim.snapshot("x")
        with self.assertRaises(NotImplementedError):
            dsmc.Sim.restore("x")


if __name__ == "__main__":
    unittest.main()


class Threads(unittest.TestCase):
    @unittest.skipUnless(_capi.has("dsmc_sim_set_threads"), "libdsmc has no dsmc_sim_set_threads")
    def test_threads_change_nothing_computed(self):
        scene = {"system": {"dim": 3, "particles": 4000, "seed": 3, "numbers": "counter"},
                 "kernel hard": {"alpha": 0.8}}
        got = []
        for t in (1, 2, 3):
            with dsmc.Sim(scene) as sim:
                sim.threads = t
                self.assertEqual(sim.threads, t)
                sim.step_collisions(3)
                got.append((sim.velocities().tobytes(), sim.moments([2, 4]).tobytes()))
        self.assertEqual(got[0], got[1])
        self.assertEqual(got[0], got[2])
        with dsmc.Sim(scene) as sim:
            with self.assertRaises(dsmc.InvalidArgument):
                sim.threads = -1
            with self.assertRaises(TypeError):
                sim.threads = 1.5
        sequential = {"system": {"dim": 3, "particles": 4000, "seed": 3},
                      "kernel hard": {"alpha": 0.8}}
        with dsmc.Sim(sequential) as sim:
            with self.assertRaises(dsmc.InvalidArgument):
                sim.threads = 2
            self.assertEqual(sim.threads, 1)
