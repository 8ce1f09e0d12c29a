/* dsmc_sim_step_collisions with forcings (Strang splitting) ends on the
 * count, not at the end of the splitting step that passes it.
 * - Hard disks driven by white noise, dt = 0.5 (about 0.4 collisions per
 *   particle per step): 30 unit calls reach exactly 30 collisions per
 *   particle (to the nearest collision: N = 1000, so within 1e-3), and a
 *   call of 0.05 (well inside one step) advances by 0.05.
 * - Forcing time equals collision time in the shortened last step: elastic
 *   hard disks (collisions conserve energy exactly) under the linear
 *   negative friction nf (theta = 1: v -> v e^(gamma dt), a pure rescaling)
 *   have ln v0 = gamma t exactly; each call advances by its increment to
 *   the nearest collision (2/N), whatever the steps; checked to 1e-9 after
 *   steps by collisions of 1, 0.37 and 0.01 per particle.
 * - The same holds with dt_collisions (steps in mean free times). */
#include <dsmc.h>

#include "tap.h"
#include "testutil.h"

int main(void) {
  dsmc_sim *sim = test_sim("[system]\ndim=2\nparticles=1000\nseed=3\n[kernel hard]\nalpha=0.5\n"
                           "[forcing wn]\nD=0.07\n[run]\ncollisions=1\ndt=0.5\n");
  int st = 0;
  for (int k = 0; k < 30 && !st; k++) st = dsmc_sim_step_collisions(sim, 1);
  dsmc_state s;
  dsmc_sim_state(sim, &s);
  tap_ok(st == 0, "30 unit steps by collisions with wn, dt = 0.5: status %d", st);
  tap_near(s.collisions, 30, 1e-3, "they end at 30 collisions per particle");
  double before = s.collisions;
  st = dsmc_sim_step_collisions(sim, 0.05);
  dsmc_sim_state(sim, &s);
  tap_near(s.collisions - before, 0.05, 1e-3, "a step of 0.05 (an eighth of a dt) advances by 0.05");
  dsmc_sim_free(sim);

  const char *scenes[2] = {
      "[system]\ndim=2\nparticles=500\n[kernel hard]\nalpha=1\n[forcing nf]\ngamma=0.3\n"
      "[run]\ncollisions=1\ndt=0.2\n",
      "[system]\ndim=2\nparticles=500\n[kernel hard]\nalpha=1\n[forcing nf]\ngamma=0.3\n"
      "[run]\ncollisions=1\ndt_collisions=0.15\n"};
  const char *names[2] = {"dt = 0.2", "dt_collisions = 0.15"};
  for (int j = 0; j < 2; j++) {
    sim = test_sim(scenes[j]);
    const double incr[3] = {1, 0.37, 0.01};
    double prev = 0;
    int exact_count = 1, exact_time = 1;
    st = 0;
    for (int k = 0; k < 12 && !st; k++) {
      st = dsmc_sim_step_collisions(sim, incr[k % 3]);
      dsmc_sim_state(sim, &s);
      /* one collision is 2/N = 0.004 collisions per particle */
      if (fabs(s.collisions - prev - incr[k % 3]) > 2.0 / 500) {
        tap_diag("advanced by %.9g, asked for %.9g", s.collisions - prev, incr[k % 3]);
        exact_count = 0;
      }
      prev = s.collisions;
      if (fabs(s.log_v0 - 0.3 * s.time) > 1e-9 * fmax(1, 0.3 * s.time)) {
        tap_diag("ln v0 = %.12g, gamma t = %.12g", s.log_v0, 0.3 * s.time);
        exact_time = 0;
      }
    }
    tap_ok(!st && exact_count, "elastic + nf, %s: each step ends on its count", names[j]);
    tap_ok(!st && exact_time, "elastic + nf, %s: ln v0 = gamma t exactly (forcing time = collision time)",
           names[j]);
    dsmc_sim_free(sim);
  }
  return tap_done();
}
