/* When a batch renormalises the internal velocities, and by which pass. */
#include "sim.h"

/* A batch renormalises when the internal <v^2> has fallen below this
 * fraction of d/2 (v0 = 1, the value a pass leaves), by the sign of nu:
 * the loops' bounds for nu != 0 follow the speeds (the majorant of nu > 0,
 * the cut-off gcut v0 of nu < 0); for nu = 0 only underflow matters. */
#define DSMC_RENORMALISE_NU_POS 0.8
#define DSMC_RENORMALISE_NU_NEG 0.95
#define DSMC_RENORMALISE_NU_ZERO 1e-6

/* A full pass is needed only when the internal energy has drifted (the
 * majorant of nu > 0 goes stale as the gas cools; anything could underflow
 * far below), when a forcing changed the velocities, or every so often to
 * remove the rounding drift of the total momentum. */
int dsmc__needs_normalise(const dsmc_sim *sim) {
  /* the radial flow (nf) is not Galilean invariant: a centre-of-mass
   * velocity left in the gas grows under it (the particles moving with it
   * are sped up more), so it is removed after every N/2 collisions (nf's
   * sub-steps remove it at every step); left for 64 such batches, Maxwell
   * molecules with theta = 0 drift away from their steady state */
  if (sim->lazy.active && sim->lazy.radial &&
      (sim->store.dirty || dsmc__store_batches_since(&sim->store) >= 1))
    return 1;
  double low = sim->kinfo.nu > 0   ? DSMC_RENORMALISE_NU_POS
               : sim->kinfo.nu < 0 ? DSMC_RENORMALISE_NU_NEG
                                   : DSMC_RENORMALISE_NU_ZERO;
  /* the velocity cells' deepest bound holds while v0 >= 0.9 v0 at their
   * build (pairsel-cells.h: gcut_lo), i.e. down to 81 % of the energy, and
   * each renormalisation rebuilds them: renormalise at 82 % (doc/design.md).
   * Decided from the scene, not from the tables built so far, so that a
   * restored snapshot renormalises as the saved sim whatever it holds */
  if (!sim->kernel->collide && !sim->lazy.active && sim->pairsel.fallback != DSMC_CELLS_NO_MEMORY &&
      sim->pairsel.choice == DSMC_PAIRSEL_CELLS)
    low = DSMC_CELLS_RENORMALISE;
  /* nu > 0, uniform loop: vmax only grows between passes, and a stale record
   * lowers the acceptance; a pass every 8 batches of N/2 collisions costs ~2% and keeps it
   * fresh.  Speed classes need no vmax (and each pass costs a rebuild).
   * From the scheme the scene fixed, as above: the tables built so far are
   * not what decides it */
  const int classes = !sim->kernel->collide && !sim->lazy.active &&
                      sim->pairsel.choice == DSMC_PAIRSEL_SPEEDCLASS;
  int every = sim->kinfo.nu > 0 && !classes ? 8 : 64;
  const dsmc_store *st = &sim->store;
  return st->dirty || st->u2 < low * 0.5 * sim->d || dsmc__store_batches_since(st) >= every;
}

/* The pass under the sim's exact flow, if it has its own. */
double dsmc__normalise(dsmc_sim *sim) {
  if (sim->flow && sim->flow->normalise) {
    dsmc_flow_ctx c = dsmc__flow_ctx(sim);
    return sim->flow->normalise(sim->flow_state, &c);
  }
  return dsmc__store_normalise(&sim->store);
}
