/* The energy identity of a forced run whose forcing flows exactly: after 30
 * collisions per particle, physical <v^2>(t) - <v^2>(0) = energy_injected -
 * energy_lost to rounding (1e-9 of the larger of the two), with some energy
 * injected and no forcing sub-step taken.  Shared by the exact-flow tests;
 * its two sides (tf_energy_sides) by every test of the identity. */
#ifndef DSMC_TEST_ENERGY_IDENTITY_H
#define DSMC_TEST_ENERGY_IDENTITY_H
#include <dsmc.h>
#include <math.h>

#include "tap.h"

/* The identity's two sides between states a and b of one sim (a at the
 * start: the energy totals count from there): the change of physical
 * <v^2>, injected - lost, and the larger of the two, the rounding scale. */
typedef struct tf_energy {
  double dE, bal, scale;
} tf_energy;

static inline tf_energy tf_energy_sides(const dsmc_state *a, const dsmc_state *b) {
  tf_energy e = {0.5 * b->dim * (exp(2 * b->log_v0) - exp(2 * a->log_v0)),
                 b->energy_injected - b->energy_lost, fmax(b->energy_injected, b->energy_lost)};
  return e;
}

/* 1 when the sides agree to rounding, 1e-9 of the scale. */
static inline int tf_energy_holds(tf_energy e) { return fabs(e.dE - e.bal) < 1e-9 * e.scale; }

/* Checks it on SIM (LABEL names the case in the TAP line) and returns the
 * sim's work counters for further checks. */
static inline dsmc_work tf_energy_identity(dsmc_sim *sim, const char *label) {
  dsmc_state a, b;
  dsmc_sim_state(sim, &a);
  int st = dsmc_sim_step_collisions(sim, 30);
  dsmc_sim_state(sim, &b);
  dsmc_work w;
  dsmc_sim_work(sim, &w);
  tf_energy e = tf_energy_sides(&a, &b);
  tap_ok(st == 0 && w.forcing_calls == 0 && b.energy_injected > 0 && tf_energy_holds(e),
         "%s: d<v^2> = %.12g, injected - lost = %.12g (injected %.6g), over_bound %llu", label,
         e.dE, e.bal, b.energy_injected, (unsigned long long)w.over_bound);
  return w;
}
#endif
