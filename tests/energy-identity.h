/* The energy identity of a forced run whose forcing flows exactly: after 30
 * collisions per particle, physical <v^2>(t) - <v^2>(0) = energy_injected -
 * energy_lost to rounding (1e-9 of the larger of the two), with some energy
 * injected and no forcing sub-step taken.  Shared by the exact-flow tests. */
#ifndef DSMC_TEST_ENERGY_IDENTITY_H
#define DSMC_TEST_ENERGY_IDENTITY_H
#include <dsmc.h>
#include <math.h>

#include "tap.h"

/* Checks it on SIM (LABEL names the case in the TAP line) and returns the
 * sim's work counters for further checks. */
static inline dsmc_work tf_energy_identity(dsmc_sim *sim, const char *label) {
  dsmc_state a, b;
  dsmc_sim_state(sim, &a);
  int st = dsmc_sim_step_collisions(sim, 30);
  dsmc_sim_state(sim, &b);
  dsmc_work w;
  dsmc_sim_work(sim, &w);
  double dE = 0.5 * b.dim * (exp(2 * b.log_v0) - exp(2 * a.log_v0));
  double bal = b.energy_injected - b.energy_lost;
  double scale = fmax(b.energy_injected, b.energy_lost);
  tap_ok(st == 0 && w.forcing_calls == 0 && b.energy_injected > 0 &&
             fabs(dE - bal) < 1e-9 * scale,
         "%s: d<v^2> = %.12g, injected - lost = %.12g (injected %.6g), over_bound %llu", label,
         dE, bal, b.energy_injected, (unsigned long long)w.over_bound);
  return w;
}
#endif
