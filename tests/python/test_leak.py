"""No memory leak over 10^4 create/free cycles of scene, sim and histogram
(with a step, observables, an error path and theory calls in each cycle).
Measured as resident-set growth after a warm-up: a leak of 100 bytes per
cycle would add 1 MB, the bound; the allocator's own noise is ~100 kB."""
import os
import unittest

import numpy as np

import dsmc

CYCLES = 10000
BOUND_KB = 1024
SCENE = "[system]\ndim = 2\nparticles = 16\nseed = 4\n[kernel hard]\nalpha = 0.8\n" \
        "[run]\ncollisions = 1\n"


def rss_kb():
    with open("/proc/self/statm") as f:
        return int(f.read().split()[1]) * os.sysconf("SC_PAGE_SIZE") // 1024


def cycle(k, out):
    with dsmc.Scene.from_string(SCENE) as sc:
        sc.set("system", "seed", k)
        with dsmc.Sim(sc) as sim:
            sim.step_collisions(0.5)
            sim.velocities(out=out)
            sim.moments([1.0, 3.0])
            sim.pair_moments([1.0], pairs=8)
            with sim.histogram(0.1, 10, 2) as h:
                h.arrays()
            try:
                sim.step(-1.0)
            except dsmc.InvalidArgument:
                pass
    try:
        dsmc.Scene.from_string("[system]\nbogus = 1\n")
    except dsmc.SceneError:
        pass
    dsmc.theory.lambda_s(2, 1.0, 0.5, [2.0, 4.0])


class Leak(unittest.TestCase):
    def test_create_free_cycles(self):
        out = np.empty((16, 2))
        for k in range(300):  # warm-up: caches, ltdl handles, numpy pools
            cycle(k, out)
        before = rss_kb()
        for k in range(CYCLES):
            cycle(k, out)
        growth = rss_kb() - before
        print("# RSS growth over %d cycles: %d kB (bound %d kB)" % (CYCLES, growth, BOUND_KB))
        self.assertLess(growth, BOUND_KB)


if __name__ == "__main__":
    unittest.main()
