/* Steady-state energy balance, every forcing x every kernel.
 *
 * In a steady state the forcing's injection rate I (sum of the dv2 it
 * reports, per unit time) balances the collisional loss, which for any
 * state is (doc/theory.md)
 *     L = (lambda_2 / 2) <<g^(nu+2)>>,   lambda_2 = 2 p q beta_(sigma+2),
 * with <<.>> over distinct pairs of physical relative speeds.  L is measured
 * independently of the engine's loss bookkeeping: from random pairs
 * (dsmc_sim_pair_moments, scaled, times v0^(nu+2)) at regular snapshots.
 * Both I (per-interval injections) and L are averaged over many snapshots of
 * one run; errors come from 10 batch means.  The engine's own loss rate
 * (energy_lost) is checked against L too.  Tolerance: 4 combined standard
 * errors plus the O(dt^2) splitting bias bound of 0.3% (dt is 1/50 of a
 * collision time or less; the Gaussian thermostat's bias is first order in
 * dt, (nu+2)/4 L dt / <v^2>, and is corrected for exactly).
 * Forcing strengths are chosen so the steady v0 is about 1 (a Maxwellian
 * estimate of <<g^(nu+2)>>). */
#include "tap.h"
#include "test-forcing-util.h"
#include "testutil.h"

#include <string.h>

typedef struct kcase {
  const char *name; /* plugin */
  const char *params;
  int d;
  double alpha, nu, sigma;
} kcase;

/* <g^s> and <v^s> of the Maxwellian with v0 = 1 */
static double maxw_g(int d, double s) { return pow(2, 0.5 * s) * exp(lgamma(0.5 * (d + s)) - lgamma(0.5 * d)); }
static double maxw_v(int d, double s) { return exp(lgamma(0.5 * (d + s)) - lgamma(0.5 * d)); }

static void run_case(const kcase *k, const char *forcing) {
  const int d = k->d;
  const double lam2 = tf_lambda2(d, k->alpha, k->sigma);
  const double L0 = 0.5 * lam2 * maxw_g(d, k->nu + 2);
  /* collision time at v0 = 1 */
  const double tc = 1 / (tf_beta(d, k->sigma) * maxw_g(d, k->nu));
  double dt = tc / 50, theta = 0;
  char fsec[256];
  if (!strcmp(forcing, "wn")) snprintf(fsec, sizeof fsec, "[forcing wn]\nD = %.10g\n", L0 / (2 * d));
  else if (!strcmp(forcing, "nf")) {
    theta = k->nu == 0 ? 0.0 : k->nu; /* b = 1 + nu - theta = 1 (maxwell: theta = 0) */
    snprintf(fsec, sizeof fsec, "[forcing nf]\ngamma = %.10g\ntheta = %g\n",
             L0 / (2 * maxw_v(d, theta + 1)), theta);
  } else if (!strcmp(forcing, "gaussian")) {
    snprintf(fsec, sizeof fsec, "[forcing gaussian]\n");
    dt = tc / 100;
  } else {
    double V = 5;
    snprintf(fsec, sizeof fsec, "[forcing source]\nrate = %.10g\nV = %g\n", L0 / (V * V - 0.5 * d), V);
  }
  char scene[1024];
  snprintf(scene, sizeof scene,
           "[system]\ndim = %d\nparticles = 2000\nseed = 7\n[kernel %s]\nalpha = %g\n%s\n%s"
           "[run]\nduration = 1\ndt = %.10g\n",
           d, k->name, k->alpha, k->params, fsec, dt);
  dsmc_sim *sim = test_sim(scene);
  const double s = k->nu + 2;
  int st = dsmc_sim_step(sim, 30 * tc); /* relax */
  tf_series I = {0}, L = {0}, E = {0};
  dsmc_state a, b;
  dsmc_sim_state(sim, &a);
  const int nsnap = 400;
  for (int m = 0; !st && m < nsnap; m++) {
    st = dsmc_sim_step(sim, 0.5 * tc);
    dsmc_sim_state(sim, &b);
    double h = b.time - a.time;
    tf_push(&I, (b.energy_injected - a.energy_injected) / h);
    tf_push(&E, (b.energy_lost - a.energy_lost) / h);
    double g, ge;
    dsmc_sim_pair_moments(sim, &s, 1, 4000, &g, &ge);
    double Lm = 0.5 * lam2 * g * exp(s * b.log_v0);
    if (!strcmp(forcing, "gaussian")) /* time average over the collision phase */
      Lm *= 1 - 0.25 * s * Lm * dt / (0.5 * d * exp(2 * b.log_v0));
    tf_push(&L, Lm);
    a = b;
  }
  if (!tap_ok(st == 0, "%s + %s: run", k->name, forcing)) tap_diag("%s", dsmc_sim_errmsg(sim));
  double mi = tf_mean(&I), ei = tf_batch_err(&I, 10);
  double ml = tf_mean(&L), el = tf_batch_err(&L, 10);
  double me = tf_mean(&E), ee = tf_batch_err(&E, 10);
  double tol = 4 * sqrt(ei * ei + el * el) + 0.003 * ml;
  tap_diag("%s d=%d alpha=%g + %s: injection %.5g +- %.2g, (lambda2/2)<<g^%g>> %.5g +- %.2g, "
           "engine loss %.5g +- %.2g",
           k->name, d, k->alpha, forcing, mi, ei, s, ml, el, me, ee);
  tap_near(mi, ml, tol, "  injection = pair-moment loss");
  tap_near(me, ml, 4 * sqrt(ee * ee + el * el) + 0.003 * ml, "  engine loss = pair-moment loss");
  tf_free(&I);
  tf_free(&L);
  tf_free(&E);
  dsmc_sim_free(sim);
}

int main(void) {
  const kcase kernels[] = {
      {"maxwell", "sigma = 1\n", 2, 0.5, 0, 1},
      {"hard", "", 3, 0.6, 1, 1},
      {"soft", "nu = 0.5\n", 2, 0.8, 0.5, 0.5},
      {"custom", "nu = 1.5\nsigma = 0\n", 3, 0.3, 1.5, 0},
  };
  const char *forcings[] = {"wn", "nf", "gaussian", "source"};
  for (size_t i = 0; i < sizeof kernels / sizeof *kernels; i++)
    for (size_t j = 0; j < 4; j++) run_case(&kernels[i], forcings[j]);
  return tap_done();
}
