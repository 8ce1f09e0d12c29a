/* nf with theta = 1 (dv/dt = gamma v, a uniform rescaling) and the Gaussian
 * thermostat sample the same scaled distribution: the homogeneous cooling
 * state (doc/theory.md).  Inelastic hard disks, d = 2, alpha = 0.7 (b = 1 for
 * nf: the temperature is steady; the thermostat holds it fixed).  Two runs
 * with different seeds; <c^4> and <c^6> averaged over snapshots one
 * collision per particle apart, errors from 10 batch means; the difference
 * must be within 4 combined standard errors.  A free-cooling run must give
 * the same state too (scaled dynamics is invariant under rescaling). */
#include "tap.h"
#include "test-forcing-util.h"
#include "testutil.h"

static void measure(const char *scene, double *m, double *e) {
  dsmc_sim *sim = test_sim(scene);
  int st = dsmc_sim_step_collisions(sim, 30);
  tf_series s4 = {0}, s6 = {0};
  const double s[2] = {4, 6};
  for (int k = 0; !st && k < 1000; k++) {
    st = dsmc_sim_step_collisions(sim, 1);
    double c[2];
    dsmc_sim_moments(sim, s, 2, c);
    tf_push(&s4, c[0]);
    tf_push(&s6, c[1]);
  }
  tap_ok(st == 0, "run (%s)", st ? dsmc_sim_errmsg(sim) : "ok");
  m[0] = tf_mean(&s4), e[0] = tf_batch_err(&s4, 10);
  m[1] = tf_mean(&s6), e[1] = tf_batch_err(&s6, 10);
  tf_free(&s4);
  tf_free(&s6);
  dsmc_sim_free(sim);
}

int main(void) {
  const char *base = "[system]\ndim = 2\nparticles = 10000\nseed = %d\n[kernel hard]\nalpha = 0.7\n%s";
  char a[512], b[512], c[512];
  /* gamma: balance 2 gamma <v^2> = (lambda_2/2) <<g^3>> for a Maxwellian at v0 = 1 */
  double lam2 = tf_lambda2(2, 0.7, 1), g3 = 3 * sqrt(M_PI / 2);
  char nf[128];
  snprintf(nf, sizeof nf, "[forcing nf]\ngamma = %.10g\ntheta = 1\n[run]\nduration = 1\ndt = 0.5\n",
           0.5 * lam2 * g3 / 2);
  snprintf(a, sizeof a, base, 5, nf);
  snprintf(b, sizeof b, base, 6, "[forcing gaussian]\n[run]\nduration = 1\ndt = 0.5\n");
  snprintf(c, sizeof c, base, 7, "[run]\ncollisions = 1\n");
  double mn[2], en[2], mg[2], eg[2], mf[2], ef[2];
  measure(a, mn, en);
  measure(b, mg, eg);
  measure(c, mf, ef);
  const char *nm[2] = {"<c^4>", "<c^6>"};
  for (int k = 0; k < 2; k++) {
    tap_diag("%s: nf theta=1 %.5f +- %.2g, gaussian %.5f +- %.2g, free cooling %.5f +- %.2g", nm[k],
             mn[k], en[k], mg[k], eg[k], mf[k], ef[k]);
    char name[64];
    snprintf(name, sizeof name, "%s nf(theta=1) = gaussian", nm[k]);
    tap_near(mn[k], mg[k], 4 * hypot(en[k], eg[k]), name);
    snprintf(name, sizeof name, "%s free cooling = gaussian", nm[k]);
    tap_near(mf[k], mg[k], 4 * hypot(ef[k], eg[k]), name);
  }
  return tap_done();
}
