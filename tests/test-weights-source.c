/* The energy source at infinity in the weighted mode, d = 1, Maxwell
 * molecules (alpha = 0.5), rate = 2e-4 per particle, V = 100 (physical),
 * N = 5000 at the start, split_to = 100 (V ~ 30 v0 in the steady state),
 * source_piece = 1: events of at most one starting particle's weight, the
 * plain gas's source law at N = 5000 (epsilon = V^2 / (N <v^2>) = 0.38).
 * (At epsilon -> 0 the d = 1 cascade carries a modulation of period ln 4 in
 * ln c from the factor q = 1/4 a fast particle keeps of its speed in a
 * collision, which the plain gas shows too: at N = 5e5 its local exponent
 * over octaves of c = 0.1-6.4 swings from 1.2 to 3.2.  Finite epsilon
 * smears it; the power law of this window is that smeared one.)
 * - the energy identity physical <v^2>(t) - <v^2>(0) = energy_injected -
 *   energy_lost to 1e-9 of the larger, over 450 time units of events,
 *   splits and reductions;
 * - the steady <v^2> = rate V^2 / (rate + lambda_2), the balance of
 *   injection and collisional loss (lambda_2 from the theory module; the
 *   Kac factor n / (n - 1) is below 1e-4 here), within 4 standard errors of
 *   10 block means;
 * - between the bulk and V, f(c) ~ c^-a with a = s* + d + nu the theory's
 *   root of lambda_s = 0 (dsmc_theory_root_source; 2 here): the slope of
 *   ln f over c in [0.1, 3.2] fitted on each of 10 blocks (each its own
 *   histogram), their mean within 4 standard errors of -a. */
#include <dsmc-theory.h>

#include "energy-identity.h"
#include "tap.h"
#include "test-forcing-util.h"
#include "testutil.h"

#define RATE 2e-4
#define V 100.0

int main(void) {
  dsmc_sim *sim = test_sim("[system]\ndim = 1\nparticles = 5000\nseed = 13\n"
                           "[kernel maxwell]\nalpha = 0.5\n"
                           "[forcing source]\nrate = 2e-4\nV = 100\n"
                           "[run]\nduration = 1\ndt = 0.1\n[weights]\ntail_from = 0.1\nsplit_to = 100\n"
                           "merge_cell = 0.002\nsource_piece = 1\n");
  dsmc_state a, b;
  dsmc_sim_state(sim, &a);
  int st = dsmc_sim_step(sim, 50);
  tf_series slopes = {0}, v2 = {0};
  for (int blk = 0; !st && blk < 10; blk++) {
    dsmc_hist *h;
    dsmc_hist_new(1, 0.001, 1000, 5, &h);
    double sum = 0;
    for (int m = 0; !st && m < 80; m++) {
      st = dsmc_sim_step(sim, 0.5);
      dsmc_hist_accumulate(h, sim);
      dsmc_state s;
      dsmc_sim_state(sim, &s);
      sum += s.temperature; /* <v^2> = d T, d = 1 */
    }
    tf_push(&v2, sum / 80);
    tf_push(&slopes, tf_hist_slope(h, 0.1, 3.2));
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

  dsmc_theory_maxwell mx;
  dsmc_theory_root root;
  int tst = dsmc_theory_maxwell_moments(1, 0, 0.5, &mx) || dsmc_theory_root_source(1, 0, 0.5, 0, &root);
  double se, m = tf_mean_se(&v2, &se), want = RATE * V * V / (RATE + mx.lambda2);
  tap_ok(!tst && fabs(m - want) < 4 * se,
         "steady <v^2> = %.4f +- %.4f, rate V^2 / (rate + lambda_2) = %.4f (lambda_2 = %.6g)", m,
         se, want, mx.lambda2);
  m = tf_mean_se(&slopes, &se);
  tap_ok(!tst && fabs(m + root.a) < 4 * se && se < 0.05,
         "f(c) ~ c^%.4f +- %.4f over c in [0.1, 3.2] (10 blocks), theory -a = -%.6g", m, se,
         root.a);
  tf_free(&slopes);
  tf_free(&v2);
  dsmc_sim_free(sim);
  return tap_done();
}
