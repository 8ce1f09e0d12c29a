/* The energy source at infinity in the weighted mode with hard disks
 * (d = 2, alpha = 0.5, rate = 4e-4 per particle per unit time, V = 50
 * physical, N = 1000 at the start, cap 12 N, tail_from = 0.1, split_to =
 * 60, source_piece = 0.01 by default: no event moves more than m = 1e-5 of
 * the total weight).  After 100 time units, 300 steps of one time unit:
 * - the energy identity physical <v^2>(t) - <v^2>(0) = energy_injected -
 *   energy_lost to 1e-9 of the larger;
 * - the injection's mean per unit time, rate (V^2 - <v^2>) (each event
 *   replaces a particle's v^2 by V^2 on the same mass rate), within 4
 *   standard errors of the 300 steps: the events' clock in physical time
 *   for nu = 1;
 * - its variance per unit time, rate V^4 sum_i w_i min(w_i, m) (compound
 *   Poisson: a particle i > m sends pieces m at rate rate w_i / m, a
 *   lighter one jumps wholly at rate), from the weights at each step's
 *   start, against the 300 steps' sample variance within 4 of its
 *   standard errors sqrt(2 / 299).  Events that move whole heavy particles
 *   (picked by count) give sum w_i^2 there, about 800 times more, which
 *   makes the cascade that of a plain gas of about N / 8 particles;
 * - the cascade exponent: f(c) ~ c^-a between bulk and V with a = s* + d +
 *   nu = 4.3112 (dsmc_theory_root_source), the slope of ln f over c in
 *   [5, 15] fitted on each of 10 blocks of 30 steps, their mean within 4
 *   standard errors of -a and that error below 1 % (whole-particle events
 *   give 7-10 % steeper). */
#include <dsmc-theory.h>
#include <stdlib.h>

#include "energy-identity.h"
#include "tap.h"
#include "test-forcing-util.h"
#include "testutil.h"

#define RATE 4e-4
#define V 50.0
#define N 1000
#define PIECE 0.01
#define BLOCKS 10
#define STEPS 30

/* sum_i w_i min(w_i, m): the events' variance of moved weight per unit
 * rate, from the particles as they are. */
static double moved_weight_sq(const dsmc_sim *sim, double m) {
  size_t n;
  dsmc_sim_weighted_particles(sim, NULL, NULL, 0, &n);
  double *c = malloc(2 * n * sizeof *c), *w = malloc(n * sizeof *w), sum = 0;
  dsmc_sim_weighted_particles(sim, c, w, n, &n);
  for (size_t i = 0; i < n; i++) sum += w[i] * fmin(w[i], m);
  free(c);
  free(w);
  return sum;
}

/* The steps' injection: energy per step, its predicted mean and variance. */
typedef struct injection {
  tf_series de, mean, var;
} injection;

static int step(dsmc_sim *sim, injection *inj) {
  dsmc_state a, b;
  dsmc_sim_state(sim, &a);
  double q = moved_weight_sq(sim, PIECE / N);
  int st = dsmc_sim_step(sim, 1);
  dsmc_sim_state(sim, &b);
  tf_push(&inj->de, b.energy_injected - a.energy_injected);
  tf_push(&inj->mean, RATE * (V * V - a.dim * a.temperature));
  tf_push(&inj->var, RATE * pow(V, 4) * q);
  return st;
}

int main(void) {
  char text[512];
  snprintf(text, sizeof text,
           "[system]\ndim = 2\nparticles = %d\nseed = 17\n[kernel hard]\nalpha = 0.5\n"
           "[forcing source]\nrate = %g\nV = %g\n[run]\nduration = 1\ndt = 0.05\n"
           "[weights]\nparticles = %d\ntail_from = 0.1\nsplit_to = 60\n",
           N, RATE, V, 12 * N);
  dsmc_sim *sim = test_sim(text);
  dsmc_state a, b;
  dsmc_sim_state(sim, &a);
  int st = dsmc_sim_step(sim, 100);
  injection inj = {0};
  tf_series slopes = {0};
  for (int blk = 0; !st && blk < BLOCKS; blk++) {
    dsmc_hist *h;
    dsmc_hist_new(2, 0.01, 1000, 10, &h);
    for (int m = 0; !st && m < STEPS; m++) {
      st = step(sim, &inj);
      dsmc_hist_accumulate(h, sim);
    }
    tf_push(&slopes, tf_hist_slope(h, 5, 15));
    dsmc_hist_free(h);
  }
  dsmc_sim_state(sim, &b);
  dsmc_weights_info wi;
  dsmc_sim_weights_info(sim, &wi);
  tap_ok(st == 0 && wi.splits > 0 && wi.reductions > 0,
         "run: %s; %llu splits, %llu reductions, %zu particles", st ? dsmc_sim_errmsg(sim) : "ok",
         (unsigned long long)wi.splits, (unsigned long long)wi.reductions, wi.particles);
  tf_energy e = tf_energy_sides(&a, &b);
  tap_ok(tf_energy_holds(e), "energy: d<v^2> = %.12g, injected - lost = %.12g (injected %.6g)",
         e.dE, e.bal, b.energy_injected);

  double se, m = tf_mean_se(&inj.de, &se), want = tf_mean(&inj.mean);
  tap_ok(inj.de.n == BLOCKS * STEPS && fabs(m - want) < 4 * se,
         "injection per unit time %.5f +- %.5f, rate (V^2 - <v^2>) = %.5f", m, se, want);
  double var = se * se * (double)inj.de.n, pred = tf_mean(&inj.var);
  double r = var / pred, r_se = sqrt(2.0 / (double)(inj.de.n - 1));
  tap_ok(fabs(r - 1) < 4 * r_se,
         "its variance per unit time %.5g, rate V^4 sum w min(w, m) = %.5g: ratio %.3f +- %.3f "
         "(sum w^2 would give %.3g)",
         var, pred, r, r_se, RATE * pow(V, 4) * moved_weight_sq(sim, 1));

  dsmc_theory_root root;
  int tst = dsmc_theory_root_source(2, 1, 0.5, 1, &root);
  m = tf_mean_se(&slopes, &se);
  tap_ok(!tst && fabs(m + root.a) < 4 * se && se < 0.01 * root.a,
         "f(c) ~ c^%.4f +- %.4f over c in [5, 15] (%d blocks), theory -a = -%.6g (%+.2f %%)", m,
         se, BLOCKS, root.a, 100 * (-m / root.a - 1));
  tf_free(&slopes);
  tf_free(&inj.de);
  tf_free(&inj.mean);
  tf_free(&inj.var);
  dsmc_sim_free(sim);
  return tap_done();
}
