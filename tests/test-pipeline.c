/* The step pipeline is assembled from what the scene names, and nothing
 * else runs:
 * - a scene without [forcing counting] never loads the counting test plugin
 *   (its constructor would set DSMC_COUNTING_LOADED) and does no forcing
 *   sub-step; with it, Strang splitting calls it once per step plus once
 *   per dsmc_sim_step call (consecutive half steps are merged, F(h) F(h) =
 *   F(2h), and the last one is applied before the call returns);
 * - a run that asks for no observable evaluates none (dsmc_work counters);
 *   asked for, each is evaluated exactly as often as the schedule says;
 * - free cooling has no time step (run.dt is rejected without a forcing). */
#include <dsmc.h>
#include <string.h>
#include <unistd.h>

#include "tap.h"
#include "testutil.h"

static long env_count(const char *var) {
  const char *v = getenv(var);
  return v ? atol(v) : -1;
}

int main(void) {
  char base[] = "/tmp/dsmc-test-pipe-XXXXXX";
  if (!mkdtemp(base)) {
    printf("Bail out! mkdtemp\n");
    return 1;
  }
  char dir[4200];
  snprintf(dir, sizeof dir, "%s/out", base);

  /* ---- no forcing, no observables ---- */
  {
    dsmc_sim *sim = test_sim("[system]\ndim = 3\nparticles = 1000\n[kernel hard]\nalpha = 0.9\n"
                             "[run]\ncollisions = 5\n");
    int st = dsmc_sim_run(sim, dir, NULL, NULL);
    dsmc_work w;
    dsmc_sim_work(sim, &w);
    tap_ok(st == 0 && w.batches > 0 && w.forcing_calls == 0,
           "free cooling: %llu collision batches, %llu forcing calls", (unsigned long long)w.batches,
           (unsigned long long)w.forcing_calls);
    tap_ok(w.moment_evals == 0 && w.pair_evals == 0 && w.hist_evals == 0,
           "no observable asked for: moment_evals %llu, pair_evals %llu, hist_evals %llu",
           (unsigned long long)w.moment_evals, (unsigned long long)w.pair_evals,
           (unsigned long long)w.hist_evals);
    char p[4300];
    snprintf(p, sizeof p, "%s/histogram.tsv", dir);
    tap_ok(access(p, F_OK) != 0, "no histogram file without observe.histogram");
    tap_ok(getenv("DSMC_COUNTING_LOADED") == NULL && getenv("DSMC_COUNTING_CALLS") == NULL,
           "the counting plugin was never loaded (DSMC_COUNTING_LOADED unset)");
    dsmc_sim_free(sim);
    test_rm_run(dir);
  }
  /* ---- free cooling has no dt ---- */
  {
    char msg[512];
    int st = test_scene_error("[system]\ndim = 2\nparticles = 10\n[kernel hard]\n[run]\n"
                              "duration = 1\ndt = 0.01\n",
                              msg, sizeof msg);
    tap_ok(st == DSMC_ESCENE && strstr(msg, "dt"), "run.dt without forcing is rejected: %s", msg);
    tap_ok(getenv("DSMC_COUNTING_LOADED") == NULL, "still not loaded");
  }
  /* ---- observables asked for: exact counts ---- */
  {
    dsmc_sim *sim = test_sim("[system]\ndim = 2\nparticles = 1000\n[kernel maxwell]\nalpha = 0.5\n"
                             "[run]\ncollisions = 10\n[observe]\nevery = 1\na2 = yes\n"
                             "moments = 1 3\npair_moments = 1 2 3\npairs = 1000\n"
                             "histogram = yes\nhist_from = 5\n");
    int st = dsmc_sim_run(sim, dir, NULL, NULL);
    dsmc_work w;
    dsmc_sim_work(sim, &w);
    /* 11 rows (t = 0 and 10 observations); per row one pass for a2 and the
     * moments together (the histogram snapshot rides on it), one
     * pair-moment estimate for all s; histogram snapshots at collisions 5..10 */
    tap_ok(st == 0 && w.moment_evals == 11 && w.pair_evals == 11 && w.hist_evals == 6,
           "observables asked for: moment_evals %llu (want 11), pair_evals %llu (want 11), "
           "hist_evals %llu (want 6)",
           (unsigned long long)w.moment_evals, (unsigned long long)w.pair_evals,
           (unsigned long long)w.hist_evals);
    dsmc_sim_free(sim);
    test_rm_run(dir);
    /* only a2: moments evaluated, nothing else */
    sim = test_sim("[system]\ndim = 2\nparticles = 1000\n[kernel maxwell]\n[run]\n"
                   "duration = 2\n[observe]\nevery = 0.5\na2 = yes\n");
    st = dsmc_sim_run(sim, dir, NULL, NULL);
    dsmc_sim_work(sim, &w);
    tap_ok(st == 0 && w.moment_evals == 5 && w.pair_evals == 0 && w.hist_evals == 0,
           "only a2 (duration run, 4 observations): moment_evals %llu (want 5), pair_evals %llu, "
           "hist_evals %llu",
           (unsigned long long)w.moment_evals, (unsigned long long)w.pair_evals,
           (unsigned long long)w.hist_evals);
    dsmc_state s;
    dsmc_sim_state(sim, &s);
    tap_ok(fabs(s.time - 2) < 1e-12, "duration run ends at t = %.15g (want 2)", s.time);
    dsmc_sim_free(sim);
    test_rm_run(dir);
  }
  /* ---- with the counting forcing: n Strang steps in one call, n + 1 calls ---- */
  {
    dsmc_sim *sim = test_sim("[system]\ndim = 3\nparticles = 200\n[kernel hard]\nalpha = 0.9\n"
                             "[forcing counting]\n[run]\nduration = 1\ndt = 0.125\n");
    tap_ok(env_count("DSMC_COUNTING_LOADED") >= 1, "a scene naming the plugin loads it");
    dsmc_sim_step(sim, 1.0); /* 8 steps of 0.125 */
    dsmc_work w;
    dsmc_sim_work(sim, &w);
    long calls = env_count("DSMC_COUNTING_CALLS");
    tap_ok(w.forcing_calls == 9 && calls == 9,
           "8 Strang steps: forcing_calls %llu, plugin saw %ld calls (want 9)",
           (unsigned long long)w.forcing_calls, calls);
    dsmc_sim_step(sim, 0.3); /* 0.125 + 0.125 + 0.05 */
    dsmc_sim_work(sim, &w);
    calls = env_count("DSMC_COUNTING_CALLS");
    tap_ok(w.forcing_calls == 13 && calls == 13,
           "a step of 0.3 = 2 full + 1 shortened Strang steps: forcing_calls %llu, plugin %ld "
           "(want 9 + 4)",
           (unsigned long long)w.forcing_calls, calls);
    dsmc_state s;
    dsmc_sim_state(sim, &s);
    tap_ok(fabs(s.time - 1.3) < 1e-12, "time %.15g (want 1.3)", s.time);
    dsmc_sim_free(sim);
    /* dt = 0.1 over duration 1: ten steps, not an eleventh sliver from rounding */
    sim = test_sim("[system]\ndim = 3\nparticles = 200\n[kernel hard]\n"
                   "[forcing counting]\n[run]\nduration = 1\ndt = 0.1\n");
    dsmc_sim_step(sim, 1.0);
    dsmc_sim_work(sim, &w);
    tap_ok(w.forcing_calls == 11, "dt = 0.1 over t = 1: forcing_calls %llu (want 11)",
           (unsigned long long)w.forcing_calls);
    dsmc_sim_free(sim);
  }
  rmdir(base);
  return tap_done();
}
