/* The stability monitor and runs that must not blow up.
 *  - nf, theta = 2, hard disks (nu = 1): b = 1 + nu - theta = 0, marginal.
 *    The scaled state is stationary and v0 changes at a constant rate per
 *    collision for ever (here gamma = 0.05: cooling, d ln v0 / dC ~ -0.1).
 *    10^3 collisions per particle must end with finite state and the monitor
 *    must report cooling (or heating) at a constant rate (runaway = 0).
 *    dt is left to the forcing's stability limit (scene dt = 1e300): a fixed
 *    physical dt would cover ever fewer collisions as the gas cools.
 *  - nf, theta = 3 (b = -1 < 0), gamma = 1: heating runaway (v0 blows up in
 *    finite time and after finitely many collisions).  The step must fail
 *    cleanly with DSMC_EUNSTABLE before any Inf/NaN, and the monitor must
 *    report heating with runaway = 1.
 *  - controls: WN with hard disks is steady; free cooling is cooling at a
 *    constant rate; the Gaussian thermostat is steady; a fresh sim is
 *    undetermined. */
#include "tap.h"
#include "testutil.h"

#include <string.h>

static int finite_state(dsmc_sim *sim) {
  dsmc_state s;
  dsmc_sim_state(sim, &s);
  size_t n = s.particles * (size_t)s.dim;
  double *c = malloc(n * sizeof *c);
  int ok = isfinite(s.log_v0) && !isnan(s.log_time) && isfinite(s.collisions) &&
           !dsmc_sim_scaled_velocities(sim, c, n);
  for (size_t i = 0; ok && i < n; i++) ok = isfinite(c[i]);
  free(c);
  return ok;
}

static dsmc_stability report(dsmc_sim *sim, const char *what) {
  dsmc_stability sb;
  char buf[256];
  dsmc_sim_stability(sim, &sb);
  tap_diag("%s: %s", what, dsmc_stability_format(&sb, buf, sizeof buf));
  return sb;
}

int main(void) {
  const char *sys = "[system]\ndim = 2\nparticles = 2000\nseed = 9\n[kernel hard]\nalpha = 0.5\n";
  char sc[512];
  dsmc_sim *sim;
  dsmc_stability sb;

  snprintf(sc, sizeof sc, "%s[forcing nf]\ngamma = 0.05\ntheta = 2\n[run]\nduration = 1\ndt = 1e300\n", sys);
  sim = test_sim(sc);
  sb = report(sim, "nf theta=2 at start");
  tap_ok(sb.verdict == DSMC_STABILITY_UNDETERMINED, "fresh sim: undetermined");
  int st = dsmc_sim_step_collisions(sim, 1000);
  tap_ok(st == 0, "nf theta=2 (b = 0): 1000 collisions per particle (%s)", st ? dsmc_sim_errmsg(sim) : "ok");
  tap_ok(finite_state(sim), "  state and velocities finite");
  sb = report(sim, "nf theta=2");
  tap_ok((sb.verdict == DSMC_STABILITY_COOLING || sb.verdict == DSMC_STABILITY_HEATING) && !sb.runaway,
         "  monitor: marginal (constant-rate cooling/heating, no runaway)");
  tap_ok(fabs(sb.rate_late - sb.rate_early) < 0.2 * fabs(sb.rate), "  rate per collision constant (%.4g, %.4g)",
         sb.rate_early, sb.rate_late);
  dsmc_sim_free(sim);

  snprintf(sc, sizeof sc, "%s[forcing nf]\ngamma = 1\ntheta = 3\n[run]\nduration = 1\ndt = 1e300\n", sys);
  sim = test_sim(sc);
  st = dsmc_sim_step_collisions(sim, 1000);
  tap_ok(st == DSMC_EUNSTABLE, "nf theta=3 (b < 0): step fails with DSMC_EUNSTABLE (got %d: %s)", st,
         dsmc_sim_errmsg(sim));
  tap_ok(finite_state(sim), "  state and velocities finite");
  sb = report(sim, "nf theta=3");
  tap_ok(sb.verdict == DSMC_STABILITY_HEATING && sb.runaway, "  monitor: heating without bound, runaway");
  dsmc_sim_free(sim);

  snprintf(sc, sizeof sc, "%s[forcing wn]\nD = 0.05\n[run]\nduration = 1\ndt = 0.05\n", sys);
  sim = test_sim(sc);
  st = dsmc_sim_step_collisions(sim, 200);
  sb = report(sim, "wn");
  tap_ok(st == 0 && sb.verdict == DSMC_STABILITY_STEADY, "wn: steady");
  dsmc_sim_free(sim);

  snprintf(sc, sizeof sc, "%s[forcing gaussian]\n[run]\nduration = 1\ndt = 0.5\n", sys);
  sim = test_sim(sc);
  st = dsmc_sim_step_collisions(sim, 100);
  sb = report(sim, "gaussian");
  tap_ok(st == 0 && sb.verdict == DSMC_STABILITY_STEADY, "gaussian: steady");
  dsmc_sim_free(sim);

  snprintf(sc, sizeof sc, "%s[run]\ncollisions = 1\n", sys);
  sim = test_sim(sc);
  st = dsmc_sim_step_collisions(sim, 200);
  sb = report(sim, "free cooling");
  tap_ok(st == 0 && sb.verdict == DSMC_STABILITY_COOLING && !sb.runaway,
         "free cooling: cooling without bound at a constant rate");
  dsmc_sim_free(sim);
  return tap_done();
}
