"""dsmc.plugins() lists what the loader finds, with parameter tables that
agree with the scenes the library accepts; a plugin found only through
$DSMC_PLUGIN_PATH (the test plugin 'counting') works from Python as from C."""
import ctypes
import os
import unittest

import dsmc

libc = ctypes.CDLL(None)
libc.getenv.restype = ctypes.c_char_p
libc.getenv.argtypes = [ctypes.c_char_p]


def c_getenv(name):
    """The C environment: the counting plugin writes it with setenv(), which
    os.environ (a copy taken at start-up) does not see."""
    v = libc.getenv(name.encode())
    return int(v) if v else 0


class Listing(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.found = {p.name: p for p in dsmc.plugins()}

    def test_built_in_plugins_and_kinds(self):
        for name in ("hard", "maxwell", "soft", "custom"):
            self.assertEqual(self.found[name].kind, "kernel", name)
        for name in ("wn", "nf", "gaussian", "source"):
            self.assertEqual(self.found[name].kind, "forcing", name)
        # broken test plugins are not listed
        self.assertNotIn("badabi", self.found)

    def test_parameter_tables(self):
        alpha = self.found["hard"].param("alpha")
        self.assertEqual((alpha.default, alpha.min, alpha.max), (1.0, 0.0, 1.0))
        self.assertTrue(alpha.help)
        sigma = self.found["maxwell"].param("sigma")
        self.assertGreater(sigma.max, sigma.min)
        with self.assertRaises(KeyError):
            self.found["hard"].param("nope")
        self.assertEqual(dsmc.plugin("maxwell"), self.found["maxwell"])

    def test_ranges_are_the_ones_the_scene_enforces(self):
        # every numeric parameter: max accepted, just beyond max rejected
        for p in self.found["maxwell"].params:
            if p.name == "alpha" or p.max == float("inf"):
                continue
            sc = dsmc.Scene({"kernel maxwell": {p.name: p.max}})
            self.assertEqual(sc.param("kernel", p.name), p.max)
            with self.assertRaises(dsmc.RangeError):
                dsmc.Scene({"kernel maxwell": {p.name: p.max + 1}})

    def test_scene_default_is_the_listed_default(self):
        sc = dsmc.Scene({"kernel maxwell": {}})
        for p in self.found["maxwell"].params:
            if p.default is not None:
                self.assertEqual(sc.param("kernel", p.name), p.default, p.name)


class PluginPath(unittest.TestCase):
    SCENE = {"system": {"dim": 2, "particles": 100, "seed": 1}, "kernel hard": {"alpha": 0.9},
             "forcing counting": {"unused": 0.5}, "run": {"duration": 1, "dt": 0.1}}

    def test_plugin_from_the_path_is_loaded_and_called(self):
        self.assertIn("tests/plugins", os.environ.get("DSMC_PLUGIN_PATH", ""))
        self.assertIn("counting", {p.name for p in dsmc.plugins()})
        before = c_getenv("DSMC_COUNTING_CALLS")
        with dsmc.Sim(self.SCENE) as sim:
            self.assertEqual(sim.state.particles, 100)
            sim.step(0.5)
            w = sim.work
        self.assertGreater(w.forcing_calls, 0)
        self.assertEqual(c_getenv("DSMC_COUNTING_CALLS") - before, w.forcing_calls)
        self.assertGreaterEqual(c_getenv("DSMC_COUNTING_LOADED"), 1)

    def test_without_the_path_it_is_not_found(self):
        saved = os.environ["DSMC_PLUGIN_PATH"]
        try:
            # the library reads the variable at each lookup
            os.environ["DSMC_PLUGIN_PATH"] = ":".join(
                d for d in saved.split(":") if not d.endswith("tests/plugins"))
            with self.assertRaises(dsmc.PluginError) as cm:
                dsmc.Sim(self.SCENE)
            self.assertIn("plugin 'counting' not found", str(cm.exception))
            self.assertNotIn("counting", {p.name for p in dsmc.plugins()})
        finally:
            os.environ["DSMC_PLUGIN_PATH"] = saved


if __name__ == "__main__":
    unittest.main()
