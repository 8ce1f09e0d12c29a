"""The weighted loop's pair selection for nu > 0, measured: acceptance
(accepted / candidates) and CPU seconds per collision per particle and per
unit of time, weighted mode against plain DSMC at the same N, for hard
spheres d = 3, alpha = 0.5, in the cooling state (free cooling) and under
white noise.  Each sim first runs WARM collisions per particle (the tail
fills), then MEASURE more are timed (ten times more for plain DSMC, whose
CPU time is otherwise below the clock's resolution).
  PYTHONPATH=python DSMC_LIBRARY=build/libdsmc/.libs/libdsmc.so \\
  DSMC_PLUGIN_PATH=build/plugins /usr/bin/python3 tests/bench/weights-majorant.py [N]
Prints one tab-separated row per case."""
import os
import sys
import time

import dsmc

N = int(sys.argv[1]) if len(sys.argv) > 1 else 20000
WARM, MEASURE = 20.0, 20.0
BASE = {"system": {"dim": 3, "particles": N, "seed": 1}, "kernel hard": {"alpha": 0.5}}
CASES = {
    "cooling": {},
    "white noise": {"forcing wn": {"D": 0.1}, "run": {"dt": 0.05}},
}


def cpu():
    t = os.times()
    return t.user + t.system


def measure(name, extra, weighted):
    scene = dict(BASE, **extra)
    if weighted:
        scene["weights"] = {}
    with dsmc.Sim(scene) as sim:
        # accepted candidates: a weighted sim's state counts collisions in
        # moved weight (plain units), its weights_info counts them one by one
        accepted = (lambda: sim.weights_info.collisions) if weighted else \
            (lambda: sim.state.accepted)
        sim.step_collisions(WARM)
        a, acc_a = sim.state, accepted()
        t0 = cpu()
        sim.step_collisions(MEASURE if weighted else 10 * MEASURE)
        seconds = cpu() - t0
        b, acc_b = sim.state, accepted()
    acc = (acc_b - acc_a) / (b.candidates - a.candidates)
    print("%s\t%s\t%.4f\t%.4g\t%.4g\t%.4g" % (
        name, "weighted" if weighted else "plain", acc, seconds / (b.collisions - a.collisions),
        seconds / (b.time - a.time), b.time - a.time), flush=True)


print("case\tmode\tacceptance\tcpu_s_per_collision_per_particle\tcpu_s_per_time\ttime")
for name, extra in CASES.items():
    for weighted in (False, True):
        measure(name, extra, weighted)
