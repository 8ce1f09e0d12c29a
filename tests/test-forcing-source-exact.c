/* The energy source applied as its exact jump process (flows.c): each event
 * at its own time between collision batches, no sub-steps.
 *
 * 1. 1D Maxwell molecules (alpha = 0.5): the steady mean <v^2> = x solves
 *    the linear balance  rate [V^2 (1 - 1/N) - x (1 + 1/N)] = lambda_2
 *    N/(N-1) x  exactly (an event gives V^2 - v_old^2 minus the centre-of-
 *    mass energy |V e - v_old|^2 / N it creates; the loss rate of Maxwell
 *    molecules is lambda_2 <<g^2>> / 2 with <<g^2>> = 2 x N/(N-1)), so its
 *    time average equals that x: checked at 4 batch-mean standard errors.
 *    The run takes no forcing sub-step.
 * 2. The centre of mass is at rest after every step (to rounding).
 * 3. Energy identity, exact to rounding, absolute and relative modes on
 *    hard disks (nu = 1: an event may raise the speed bound):
 *    physical <v^2>(t) - <v^2>(0) = energy_injected - energy_lost.
 * 4. A bulk that has overtaken V is an error that says so. */
#include "energy-identity.h"
#include "tap.h"
#include "test-forcing-util.h"
#include "testutil.h"

#include <string.h>

static void steady_maxwell(void) {
  const int n = 4000;
  const double V = 5, alpha = 0.5, lam2 = tf_lambda2(1, alpha, 0), rate = 0.0075;
  char scene[512];
  snprintf(scene, sizeof scene,
           "[system]\ndim = 1\nparticles = %d\nseed = 11\n[kernel maxwell]\nalpha = %g\n"
           "[forcing source]\nrate = %g\nV = %g\n[run]\nduration = 1\ndt = 0.1\n",
           n, alpha, rate, V);
  dsmc_sim *sim = test_sim(scene);
  int st = dsmc_sim_step(sim, 40);
  tf_series x = {0};
  double worst_cm = 0;
  double *v = malloc(sizeof *v * n);
  for (int k = 0; !st && k < 3000; k++) {
    st = dsmc_sim_step(sim, 1);
    dsmc_state s;
    dsmc_sim_state(sim, &s);
    tf_push(&x, 0.5 * exp(2 * s.log_v0)); /* d = 1: <v^2> = v0^2 / 2 */
    if (k % 100 == 0 && !dsmc_sim_velocities(sim, v, n)) {
      double m = 0;
      for (int i = 0; i < n; i++) m += v[i];
      m = fabs(m / n) / exp(s.log_v0);
      if (m > worst_cm) worst_cm = m;
    }
  }
  free(v);
  dsmc_work w;
  dsmc_sim_work(sim, &w);
  tap_ok(st == 0 && w.forcing_calls == 0, "maxwell 1D + source: ran with no forcing sub-step (%s)",
         st ? dsmc_sim_errmsg(sim) : "ok");
  double want = rate * V * V * (1 - 1.0 / n) / (rate * (1 + 1.0 / n) + lam2 * n / (n - 1.0));
  double m = tf_mean(&x), se = tf_batch_err(&x, 10);
  tap_near(m, want, 4 * se, "steady <v^2> = rate V^2 (1-1/N) / (rate (1+1/N) + lambda_2 N/(N-1))");
  tap_ok(worst_cm < 1e-12, "centre of mass at rest after the steps: |<v>| / v0 <= %.3g",
         worst_cm);
  tf_free(&x);
  dsmc_sim_free(sim);
}

static void identity(int relative) {
  char scene[512];
  snprintf(scene, sizeof scene,
           "[system]\ndim = 2\nparticles = 3000\nseed = 4\n[kernel hard]\nalpha = 0.7\n"
           "[forcing source]\nrate = 0.01\nV = %g\nrelative = %d\n[run]\nduration = 1\n"
           "dt = 0.1\n",
           relative ? 6.0 : 8.0, relative);
  dsmc_sim *sim = test_sim(scene);
  dsmc_work w = tf_energy_identity(
      sim, relative ? "hard disks + source (relative)" : "hard disks + source (absolute)");
  tap_ok(w.over_bound == 0, "  no candidate exceeded its bound");
  dsmc_sim_free(sim);
}

static void overtaken(void) {
  /* rate >> lambda_2: the steady <v^2> -> V^2, so the thermal speed sqrt(2 <v^2>) of d = 1
   * passes V */
  dsmc_sim *sim = test_sim("[system]\ndim = 1\nparticles = 500\nseed = 2\n[kernel maxwell]\n"
                           "alpha = 0.5\n[forcing source]\nrate = 20\nV = 1.2\n[run]\n"
                           "duration = 1\ndt = 0.1\n");
  int st = dsmc_sim_step(sim, 20);
  const char *msg = dsmc_sim_errmsg(sim);
  tap_ok(st == DSMC_EINVAL && strstr(msg, "source speed"),
         "bulk past V: an error that names it (%d: %s)", st, msg);
  dsmc_sim_free(sim);
}

int main(void) {
  steady_maxwell();
  identity(0);
  identity(1);
  overtaken();
  return tap_done();
}
