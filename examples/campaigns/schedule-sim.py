#!/usr/bin/env python3
"""Simulates the dsmc ensemble scheduler (examples/ensemble-schedule.c) on a
cluster: rank 0 computes too and answers requests only between two
observations of its own job (or every 1 ms once the queue is empty); a rank
asks for its next job when it finishes one.  Prints the makespan against
the ideal total/P and the lower bound max(total/P, longest job).

usage: schedule-sim.py [POINTS REPLICAS RANKS MEAN_JOB_S SPREAD OBS_PER_JOB SEED]
SPREAD is the sigma of a log-normal spread of the points' costs (points
differ in cost: alpha, N, d); the replicas of a point cost the same."""
import heapq
import math
import random
import sys

def simulate(points, replicas, ranks, mean, spread, nobs, seed, latency=50e-6, poll=1e-3):
    rng = random.Random(seed)
    mu = math.log(mean) - spread**2 / 2  # log-normal with the given mean
    cost = [rng.lognormvariate(mu, spread) for _ in range(points)]
    jobs = [cost[k] for k in range(points) for _ in range(replicas)]
    queue = list(range(len(jobs)))[::-1]  # pop() hands out job 0 first, like the code
    busy = []  # (time the worker asks again, rank)
    # rank 0 starts its first job; the others ask at t = 0
    t0_start, t0_cost = 0.0, jobs[queue.pop()]
    for r in range(1, ranks):
        heapq.heappush(busy, (0.0, r))
    end = 0.0
    while busy:
        t, r = heapq.heappop(busy)
        # when does rank 0 answer a request sent at t?
        while t0_cost is not None and t0_start + t0_cost <= t:
            # rank 0 finished its job before t: it serves, then takes another
            t0_done = t0_start + t0_cost
            end = max(end, t0_done)
            if queue:
                t0_start, t0_cost = max(t0_done, 0.0), jobs[queue.pop()]
            else:
                t0_cost = None
        if t0_cost is not None:
            step = t0_cost / nobs
            served = t0_start + math.ceil((t - t0_start) / step) * step
        else:
            served = t + poll / 2
        served += latency
        if queue:
            c = jobs[queue.pop()]
            heapq.heappush(busy, (served + c, r))
            end = max(end, served + c)
        # else: the rank is told to stop
    if t0_cost is not None:
        end = max(end, t0_start + t0_cost)
        while queue:  # only if there is a single rank
            end += jobs[queue.pop()]
    total = sum(jobs)
    return end, total / ranks, max(total / ranks, max(jobs)), total

if __name__ == "__main__":
    defaults = ["1000", "4", "2048", "600", "0.5", "100", "1"]
    a = sys.argv[1:] + defaults[len(sys.argv) - 1:]
    points, replicas, ranks = int(a[0]), int(a[1]), int(a[2])
    mean, spread, nobs, seed = float(a[3]), float(a[4]), int(a[5]), int(a[6])
    span, ideal, bound, total = simulate(points, replicas, ranks, mean, spread, nobs, seed)
    print(f"points\treplicas\tranks\tmean_job_s\tspread\tcpu_h\tmakespan_h\tideal_h\t"
          f"bound_h\tefficiency")
    print(f"{points}\t{replicas}\t{ranks}\t{mean:g}\t{spread:g}\t{total/3600:.1f}\t"
          f"{span/3600:.3f}\t{ideal/3600:.3f}\t{bound/3600:.3f}\t{ideal/span:.3f}")
