/* The step: collision batches up to a physical duration or a collision
 * count, and the public step functions. */
#include "sim.h"

/* A target in collisions per particle is met to the nearest collision. */
int dsmc__count_reached(const dsmc_sim *sim, double until_cpp) {
  return until_cpp * sim->n / 2 - sim->ncoll < 0.5;
}

/* Collisions only: the exact jump process for a physical duration or up to
 * a collision count (collisions per particle, absolute); *elapsed (may be
 * NULL) gets the physical time it took.  A free-cooling or exact-flow sim
 * checks the host's stop flag between batches (a split one between Strang
 * steps). */
int dsmc__collide_run(dsmc_sim *sim, double duration, double until_cpp, double *elapsed) {
  /* batches of about one collision per particle keep the majorant fresh;
   * the thermostat's clock for nu != 0 wants short ones (see
   * flows/scale-flow.c) */
  uint64_t batch = sim->n / 2 > 0 ? sim->n / 2 : 1;
  if (sim->scale.kind == DSMC_FLOW_THERMOSTAT && sim->kinfo.nu != 0)
    batch = sim->n / 32 > 0 ? sim->n / 32 : 1;
  if (elapsed) *elapsed = 0;
  for (;;) {
    double todo_coll = isfinite(until_cpp) ? until_cpp * sim->n / 2 - sim->ncoll : INFINITY;
    if (dsmc__count_reached(sim, until_cpp) || !(duration > 0)) return 0;
    if (sim->advance != dsmc__strang_for && sim->stop && *sim->stop)
      return dsmc__fail(sim->err, DSMC_EINTERRUPTED, "interrupted after %.6g collisions per particle",
                        2 * sim->ncoll / sim->n);
    uint64_t m = todo_coll < (double)batch ? (uint64_t)(todo_coll + 0.5) : batch;
    double used = 0;
    int st = dsmc__collide_batch(sim, duration, m, &used);
    if (st) return st;
    if (elapsed) *elapsed += used;
    /* an unbounded duration stays unbounded: when physical time overflows
     * (free cooling, ~1e4 collisions per particle at alpha = 0) a batch's
     * `used` is +Inf and Inf - Inf would end the step early */
    if (isfinite(duration)) duration -= used;
    if (!isfinite(until_cpp) && duration <= 0) return 0;
  }
}

int dsmc__collide_for(dsmc_sim *sim, double duration, double until_cpp) {
  return dsmc__collide_run(sim, duration, until_cpp, NULL);
}

/* Forcings with closed-form flows: the exact jump process with the flows
 * folded into the batches; a step ends with everybody up to date. */
int dsmc__exact_for(dsmc_sim *sim, double duration, double until_cpp) {
  int st = dsmc__collide_run(sim, duration, until_cpp, NULL);
  dsmc__flows_sync(sim);
  return st;
}

int dsmc_sim_step(dsmc_sim *sim, double duration) {
  if (!sim) return DSMC_EINVAL;
  if (!(duration >= 0) || !isfinite(duration))
    return dsmc__fail(sim->err, DSMC_EINVAL, "step: duration %g must be finite and >= 0",
                      duration);
  /* the pair-selection tables carry over from the last step while they
   * describe the velocities (pairsel.h says what invalidates them); a
   * snapshot carries them too, so a split run continues as the unsplit one */
  return sim->advance(sim, duration, INFINITY);
}

int dsmc_sim_step_collisions(dsmc_sim *sim, double per_particle) {
  if (!sim) return DSMC_EINVAL;
  if (!(per_particle >= 0) || !isfinite(per_particle))
    return dsmc__fail(sim->err, DSMC_EINVAL,
                      "step: collisions per particle %g must be finite and >= 0", per_particle);
  double target = 2 * sim->ncoll / sim->n + per_particle;
  return sim->advance(sim, INFINITY, target);
}
