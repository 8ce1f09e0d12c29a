/* Closed-form flows: which forcing the library applies exactly instead of
 * splitting, and by which flow kind (flows/flows.h); the flows act inside
 * the collision batches (batch.c: dsmc__collide_batch). */
#include "sim.h"


static int use(dsmc_sim *sim, const dsmc_flow_ops *ops, void *state) {
  sim->flow = ops;
  sim->flow_state = state;
  return 1;
}

/* Asks each forcing for its flow; exact flows are used when there is exactly
 * one forcing, it states a Brownian or a scale flow, and the kernel runs in
 * the library's loop (a kernel's own collide has no lazy hook).  Two flows
 * together would need their joint flow (Brownian plus friction is an
 * Ornstein-Uhlenbeck process): not done, they are split. */
int dsmc__flows_choose(dsmc_sim *sim) {
  if (sim->run_plan.split_flows || sim->nforcings != 1) return 0;
  dsmc_forcing_inst *f = &sim->forcings[0];
  if (!f->desc->flow) return 0;
  dsmc_flow_info info = {.struct_size = sizeof info, .kind = DSMC_FLOW_NONE, .a = NAN,
                         .b = NAN, .c = NAN};
  if (f->desc->flow(f->state, &info)) return 0;
  switch (info.kind) {
  case DSMC_FLOW_BROWNIAN:
    if (sim->kernel->collide || !(info.a > 0) || !isfinite(info.a)) return 0;
    if (dsmc__lazy_init(&sim->lazy, sim->n, info.a, f->rng)) return -1;
    sim->lazy.beta = sim->beta_sigma;
    dsmc__lazy_set_scale(&sim->lazy, sim->d, sim->kinfo.nu, sim->store.log_scale,
                         sim->store.vmax);
    return use(sim, &dsmc__flow_lazy_ops, &sim->lazy);
  case DSMC_FLOW_SCALE:
    if (!isfinite(info.a)) return 0;
    sim->scale = (dsmc_scale_flow){.kind = DSMC_FLOW_SCALE, .a = info.a};
    return use(sim, &dsmc__flow_scale_ops, &sim->scale);
  case DSMC_FLOW_THERMOSTAT:
    if (isinf(info.a)) return 0;
    /* a = NAN: fixed at the first step */
    sim->scale = (dsmc_scale_flow){.kind = DSMC_FLOW_THERMOSTAT, .a = info.a};
    return use(sim, &dsmc__flow_scale_ops, &sim->scale);
  case DSMC_FLOW_RADIAL:
    /* nu < 0 would need a stale-row bound for it: split there */
    if (sim->kernel->collide || sim->kinfo.nu < 0 || !(info.a > 0) || !isfinite(info.a) ||
        !(info.b >= 0) || !isfinite(info.b) || info.b == 1)
      return 0;
    if (dsmc__lazy_init_radial(&sim->lazy, sim->n, info.a, info.b, f->rng)) return -1;
    dsmc__lazy_set_scale(&sim->lazy, sim->d, sim->kinfo.nu, sim->store.log_scale,
                         sim->store.vmax);
    return use(sim, &dsmc__flow_lazy_ops, &sim->lazy);
  case DSMC_FLOW_SOURCE:
    if (!(info.a > 0) || !isfinite(info.a) || !(info.b > 1) || !isfinite(info.b) ||
        (info.c != 0 && info.c != 1))
      return 0;
    sim->source = (dsmc_source_flow){.active = 1, .rate = info.a, .V = info.b,
                                     .relative = info.c == 1, .rng = f->rng};
    return use(sim, &dsmc__flow_source_ops, &sim->source);
  default: return 0;
  }
}

dsmc_flow_ctx dsmc__flow_ctx(dsmc_sim *sim) {
  return (dsmc_flow_ctx){.store = &sim->store, .d = sim->d, .n = sim->n, .nu = sim->kinfo.nu,
                         .energy_injected = &sim->energy_injected,
                         .energy_lost = &sim->energy_lost, .cpp = 2 * sim->ncoll / sim->n,
                         .err = sim->err};
}

void dsmc__flows_sync(dsmc_sim *sim) {
  if (!sim->flow || !sim->flow->sync) return;
  dsmc_flow_ctx c = dsmc__flow_ctx(sim);
  sim->flow->sync(sim->flow_state, &c);
}
