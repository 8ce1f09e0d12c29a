/* Energy bookkeeping of the weighted mode.  A collision of weights w_i, w_j
 * moves gamma = min(w_i, w_j) of each to its post-collision velocity, so
 * sum w v^2 drops by exactly gamma 2 p q (g.n)^2: momentum and that loss
 * are what the plain process has, per unit weight.  Checked:
 * - the identity physical <v^2>(t) - <v^2>(0) = energy_injected -
 *   energy_lost to rounding (1e-9 of the larger) after 30 collisions per
 *   particle, with splits and reductions running, for free cooling (no
 *   injection), the Gaussian thermostat, friction nf (theta = 1, the scale
 *   flow), white noise and the energy source (its events inside the loop,
 *   whole jumps and pieces), in d = 1, 2, 3 and for Maxwell, hard and soft
 *   (nu = -0.5, gcut 0.1) kernels;
 * - the thermostat holds T at its start to rounding;
 * - the collisional loss rate: d<v^2>/dt|coll = -(lambda_2 / 2) <<g^2>> =
 *   -lambda_2 <v^2> for Maxwell molecules at zero momentum, seen in the
 *   decay of <v^2> in free cooling with unequal weights (below). */
#include <dsmc.h>
#include <string.h>

#include "cooling-windows.h"
#include "energy-identity.h"
#include "tap.h"
#include "testutil.h"

#define W "[weights]\nparticles = 12000\nper_ln_c = 300\ntail_from = 1.5\nsplit_to = 100\n"

static void identity(const char *label, const char *body) {
  char text[1024];
  snprintf(text, sizeof text, "[system]\nparticles = 3000\nseed = 5\n%s" W, body);
  dsmc_sim *sim = test_sim(text);
  dsmc_state a, b;
  dsmc_sim_state(sim, &a);
  int st = dsmc_sim_step_collisions(sim, 30);
  dsmc_sim_state(sim, &b);
  dsmc_weights_info wi;
  dsmc_sim_weights_info(sim, &wi);
  tf_energy e = tf_energy_sides(&a, &b);
  tap_ok(st == 0 && wi.splits > 0 && wi.reductions > 0 && tf_energy_holds(e) &&
             fabs(b.collisions - 30) < 0.01,
         "%s: d<v^2> = %.12g, injected - lost = %.12g (lost %.6g), %llu splits, %llu "
         "reductions, %.4g collisions per particle %s",
         label, e.dE, e.bal, b.energy_lost, (unsigned long long)wi.splits,
         (unsigned long long)wi.reductions, b.collisions, st ? dsmc_sim_errmsg(sim) : "");
  if (strstr(body, "gaussian"))
    tap_ok(fabs(b.temperature / a.temperature - 1) < 1e-12, "%s: T held at %.15g (start %.15g)",
           label, b.temperature, a.temperature);
  dsmc_sim_free(sim);
}

/* Free cooling of Maxwell molecules with unequal weights: E[<v^2>(t+T) |
 * t] = <v^2>(t) exp(-lambda_2 (1 + 1/n) T) whatever the weights (the
 * weighted pair sum of g^2 is W^2 <v^2> at zero momentum; splits and
 * merges keep the energy), so the rate from martingale-difference windows
 * matches lambda_2 within 4.5 standard errors (1/n ~ 3e-4 is far below
 * them). */
static void cooling_rate(void) {
  const double p = 0.75, q = 0.25, lam2 = 2 * p * q / 3; /* d = 3, sigma = 0: beta_2 = 1/3 */
  double T = 0.5 / lam2, lam, se;
  cw_windows w = {0};
  uint64_t splits = 0, reductions = 0;
  for (int seed = 0; seed < 2; seed++) {
    char text[512];
    snprintf(text, sizeof text,
             "[system]\ndim = 3\nparticles = 1000\nseed = %d\n[kernel maxwell]\nalpha = 0.5\n"
             "[weights]\nparticles = 4000\nper_ln_c = 200\ntail_from = 1.5\nsplit_to = 100\n",
             21 + seed);
    dsmc_sim *sim = test_sim(text);
    cw_add(&w, sim, T, 200);
    dsmc_weights_info wi;
    dsmc_sim_weights_info(sim, &wi);
    splits += wi.splits;
    reductions += wi.reductions;
    dsmc_sim_free(sim);
  }
  cw_rate(&w, T, &lam, &se);
  long n = w.n;
  tap_ok(n == 400 && fabs(lam - lam2) < 4.5 * se && splits > 1000 && reductions > 100,
         "free cooling with unequal weights, d = 3 Maxwell: rate %.6f +- %.6f, lambda_2 = "
         "%.6f (z = %.2f); %llu splits, %llu reductions",
         lam, se, lam2, (lam - lam2) / se, (unsigned long long)splits,
         (unsigned long long)reductions);
}

int main(void) {
  identity("free cooling, d = 3 Maxwell",
           "dim = 3\n[kernel maxwell]\nalpha = 0.5\n[run]\ncollisions = 30\n");
  identity("free cooling, d = 2 hard disks",
           "dim = 2\n[kernel hard]\nalpha = 0.3\n[run]\ncollisions = 30\n");
  identity("free cooling, d = 3 soft nu = -0.5",
           "dim = 3\n[kernel soft]\nalpha = 0.6\nnu = -0.5\ngcut = 0.1\n[run]\ncollisions = 30\n");
  identity("thermostat, d = 1 Maxwell",
           "dim = 1\n[kernel maxwell]\nalpha = 0.5\n[forcing gaussian]\n[run]\ncollisions = 30\n"
           "dt = 1\n");
  identity("thermostat, d = 3 hard spheres",
           "dim = 3\n[kernel hard]\nalpha = 0.5\n[forcing gaussian]\n[run]\ncollisions = 30\n"
           "dt = 1\n");
  identity("friction nf theta = 1, d = 2 Maxwell",
           "dim = 2\n[kernel maxwell]\nalpha = 0.7\n[forcing nf]\ngamma = 0.05\ntheta = 1\n"
           "[run]\ncollisions = 30\ndt = 1\n");
  identity("white noise, d = 2 hard disks",
           "dim = 2\n[kernel hard]\nalpha = 0.7\n[forcing wn]\nD = 0.05\n[run]\ncollisions = 30\n"
           "dt = 0.05\n");
  identity("energy source, d = 2 Maxwell",
           "dim = 2\n[kernel maxwell]\nalpha = 0.5\n[forcing source]\nrate = 1e-3\nV = 20\n"
           "[run]\ncollisions = 30\ndt = 0.1\n");
  identity("energy source, d = 2 hard disks",
           "dim = 2\n[kernel hard]\nalpha = 0.5\n[forcing source]\nrate = 1e-3\nV = 20\n"
           "[run]\ncollisions = 30\ndt = 0.1\n");
  identity("energy source, d = 3 hard spheres, pieces of 1 / N",
           "dim = 3\n[kernel hard]\nalpha = 0.5\n[forcing source]\nrate = 1e-3\nV = 20\n"
           "[run]\ncollisions = 30\ndt = 0.1\n[weights]\nsource_piece = 1\n");
  identity("energy source, d = 3 Maxwell",
           "dim = 3\n[kernel maxwell]\nalpha = 0.5\n[forcing source]\nrate = 1e-3\nV = 20\n"
           "[run]\ncollisions = 30\ndt = 0.1\n");
  cooling_rate();
  return tap_done();
}
