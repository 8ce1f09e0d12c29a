/* A kernel with its own collide (tests/plugins/damped.c, rate
 * k(G) = G exp(-G / g1), sigma = 1) runs through the batch callback and is
 * right: in an elastic gas the velocities stay Maxwellian, so the collision
 * frequency per particle is exactly beta_1 <<k(G)>> with the relative speed
 * G Maxwellian (each component of variance v0^2 for <v^2> = (d/2) v0^2).
 * Checked at v0 = 1 and, after the host rescales the gas, at v0 = 2 (the
 * kernel must use the physical speed, through job->log_scale).  Tolerance:
 * 4 standard errors of the collision count (Poisson, sqrt(C)). */
#include <dsmc.h>
#include <gsl/gsl_integration.h>
#include <math.h>
#include <string.h>

#include "tap.h"
#include "testutil.h"

static const double G1 = 1.5;

typedef struct law { double w; int damped; } law; /* w: physical v0 */

/* g^2 e^{-g^2 / 2w^2} times k(g) (or 1) */
static double integrand_k(double g, void *p) {
  const law *l = p;
  double k = l->damped ? g * exp(-g / G1) : g;
  return k * g * g * exp(-0.5 * g * g / (l->w * l->w));
}
static double integrand_1(double g, void *p) {
  const law *l = p;
  return g * g * exp(-0.5 * g * g / (l->w * l->w));
}

/* <<k>> over the Maxwellian relative speed in d = 3 */
static double mean_rate(double w, int damped) {
  law l = {w, damped};
  gsl_integration_workspace *ws = gsl_integration_workspace_alloc(200);
  gsl_function fk = {integrand_k, &l}, f1 = {integrand_1, &l};
  double a, b, e;
  gsl_integration_qagiu(&fk, 0, 0, 1e-12, 200, ws, &a, &e);
  gsl_integration_qagiu(&f1, 0, 0, 1e-12, 200, ws, &b, &e);
  gsl_integration_workspace_free(ws);
  return a / b;
}

/* Collisions per particle per unit time over a step of `duration`. */
static void frequency(dsmc_sim *sim, double duration, double w, const char *what) {
  dsmc_state s0, s1;
  dsmc_sim_state(sim, &s0);
  int st = dsmc_sim_step(sim, duration);
  dsmc_sim_state(sim, &s1);
  tap_ok(st == 0, "%s: step: %s", what, st ? dsmc_sim_errmsg(sim) : "ok");
  double coll = s1.accepted - s0.accepted;
  double nu = (s1.collisions - s0.collisions) / (s1.time - s0.time);
  double want = 0.5 * mean_rate(w, 1); /* beta_1 = 1/2 in d = 3 */
  double sig = nu / sqrt(coll);
  tap_ok(fabs(nu - want) < 4 * sig, "%s: frequency %.6f, exact %.6f, |diff| = %.2f sigma (%.0f "
         "collisions)", what, nu, want, fabs(nu - want) / sig, coll);
  double hard = 0.5 * mean_rate(w, 0);
  tap_ok(fabs(nu - hard) > 20 * sig, "%s: and far from the undamped g law (%.6f): %.0f sigma",
         what, hard, fabs(nu - hard) / sig);
  tap_ok(fabs(s1.temperature / s0.temperature - 1) < 1e-9,
         "%s: elastic: temperature kept, %.15g -> %.15g", what, s0.temperature, s1.temperature);
  tap_ok(s1.candidates > s1.accepted, "%s: candidates %.0f > accepted %.0f", what, s1.candidates,
         s1.accepted);
}

int main(void) {
  dsmc_sim *sim = test_sim("[system]\ndim = 3\nparticles = 20000\nseed = 71\n"
                           "[kernel damped]\nalpha = 1\ng1 = 1.5\n[run]\ncollisions = 1\n");
  frequency(sim, 150, 1.0, "v0 = 1");
  /* the same gas at twice the speed: physical v = 2 c */
  size_t len = 20000 * 3;
  double *c = malloc(len * sizeof *c);
  dsmc_sim_velocities(sim, c, len);
  for (size_t i = 0; i < len; i++) c[i] *= 2;
  tap_ok(dsmc_sim_set_velocities(sim, c, len) == 0, "set velocities at v0 = 2");
  free(c);
  frequency(sim, 100, 2.0, "v0 = 2");
  dsmc_sim_free(sim);
  return tap_done();
}
