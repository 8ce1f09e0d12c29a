/* Closed-form flows: which forcings the library applies exactly instead of
 * splitting, and the bookkeeping of the lazy Brownian one.  The flows
 * themselves act inside the collision batches (sim.c: collide_batch). */
#include "internal.h"

#include <string.h>

/* Asks each forcing for its flow; exact flows are used when there is exactly
 * one forcing, it states a Brownian or a scale flow, and the kernel runs in
 * the library's loop (a kernel's own collide has no lazy hook).  Two flows
 * together would need their joint flow (Brownian plus friction is an
 * Ornstein-Uhlenbeck process): not done, they are split. */
int dsmc__flows_choose(dsmc_sim *sim, const dsmc_scene *sc) {
  (void)sc;
  if (sim->plan.split_flows || sim->nforcings != 1) return 0;
  dsmc_forcing_inst *f = &sim->forcings[0];
  if (!f->desc->flow) return 0;
  dsmc_flow_info info = {.struct_size = sizeof info, .kind = DSMC_FLOW_NONE, .a = NAN};
  if (f->desc->flow(f->state, &info)) return 0;
  switch (info.kind) {
  case DSMC_FLOW_BROWNIAN:
    if (sim->kernel->collide || !(info.a > 0) || !isfinite(info.a)) return 0;
    if (dsmc__lazy_init(&sim->lazy, sim->n, info.a, f->rng)) return -1;
    dsmc__lazy_set_scale(&sim->lazy, sim->d, sim->kinfo.nu, sim->store.log_scale,
                         sim->store.vmax);
    return 1;
  case DSMC_FLOW_SCALE:
    if (!isfinite(info.a)) return 0;
    sim->scale_kind = DSMC_FLOW_SCALE;
    sim->scale_a = info.a;
    return 1;
  case DSMC_FLOW_THERMOSTAT:
    if (isinf(info.a)) return 0;
    sim->scale_kind = DSMC_FLOW_THERMOSTAT;
    sim->scale_a = info.a; /* NAN: fixed at the first step */
    return 1;
  default: return 0;
  }
}

/* The energy the increments added since it was last booked: into the
 * tracked internal <v^2> and, in physical units, into energy_injected. */
void dsmc__flows_book(dsmc_sim *sim) {
  dsmc_lazy *lz = &sim->lazy;
  double du2 = lz->dE / (double)sim->n;
  sim->store.u2 += du2;
  sim->energy_injected += du2 * exp(2 * sim->store.log_scale);
  lz->dE = 0;
}

void dsmc__flows_sync(dsmc_sim *sim) {
  dsmc_lazy *lz = &sim->lazy;
  if (!lz->active) return;
  dsmc__lazy_flush(lz, &sim->store, lz->now);
  dsmc__flows_book(sim);
  /* nothing pending between steps: a snapshot then holds the whole state */
  lz->ngauss = lz->nexpo = 0;
  /* the flushed speeds may exceed the old bound by up to the margin */
  if (sim->kinfo.nu > 0) sim->store.dirty = 1;
}

