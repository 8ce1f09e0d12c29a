"""Parts of the C API that newer libdsmc versions add (the kernel info,
the effective scene as text): tested where the loaded library has them,
skipped where it predates them, and refused with NotImplementedError."""
import unittest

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


if __name__ == "__main__":
    unittest.main()
