/* The lazy flows (Brownian white noise, and the radial flow of nonlinear
 * friction) as a flow kind of the batch pipeline: the epoch's scale and
 * the sweeps before a batch, the sweep as a cap of its budget, the clock
 * and the energy the touches added after it, and the flush between steps.
 * The touches themselves happen inside the collision loop (collide.c). */
#include "flows.h"
#include "lazy-forcing.h"

/* The radial flow's failures, as nf's sub-steps report them: a particle
 * whose flow blows up before its next touch (theta > 1), and a thermal speed
 * heating past e^300 (no steady state). */
#define DSMC_RADIAL_LOG_V0_MAX 300.0

/* The energy the increments added since the last booking: into the
 * tracked internal <v^2> and, in physical units, into energy_injected. */
static void book(dsmc_lazy *lz, const dsmc_flow_ctx *c) {
  double du2 = lz->dE / (double)c->n;
  c->store->u2 += du2;
  *c->energy_injected += du2 * exp(2 * c->store->log_scale);
  lz->dE = 0;
}

/* Everybody up to date and their energy booked; nothing pending, so that a
 * snapshot then holds the whole state. */
static void lazy_flush(dsmc_lazy *lz, const dsmc_flow_ctx *c) {
  dsmc__lazy_flush(lz, c->store, lz->now);
  book(lz, c);
  lz->ngauss = lz->nexpo = 0;
}

/* Everybody up to date first; the centre-of-mass energy the flow gave (the
 * noise's random walk of variance 2 D t / N per component; the radial
 * flow's unequal speed-ups) is removed by the pass, and booked. */
static double lazy_normalise(void *flow, const dsmc_flow_ctx *c) {
  dsmc_store *store = c->store;
  lazy_flush(flow, c);
  double before = store->u2 * exp(2 * store->log_scale);
  double vmax = dsmc__store_normalise(store);
  *c->energy_injected += store->u2 * exp(2 * store->log_scale) - before;
  return vmax;
}

/* Between steps: observations and snapshots see the centre of mass at rest,
 * as the forcings' own sub-steps leave it.  The noise's centre of mass holds
 * 1/N of the energy it gave since the last pass: at N = 2 as much as the
 * relative motion got, so left in, it doubles what T reads.  (Collisions see
 * only relative velocities: for the noise, when the pass removes it changes
 * nothing else; for nu > 0 the flush makes vmax stale, and a pass would
 * follow it at the next batch anyway.) */
static void lazy_sync(void *flow, const dsmc_flow_ctx *c) { (void)lazy_normalise(flow, c); }

static void lazy_begin(void *flow, const dsmc_flow_ctx *c, double *vmax) {
  dsmc_lazy *lz = flow;
  /* a new epoch (after a flush: every step starts with one) takes the
   * scale as it is now, also after the host set the velocities */
  if (lz->now == 0) dsmc__lazy_set_scale(lz, c->d, c->nu, c->store->log_scale, *vmax);
  /* nu > 0: the majorant's margin for the untouched particles' drift */
  if (c->nu > 0 && lz->now >= lz->next_sweep) {
    dsmc__lazy_sweep(lz, c->store, vmax);
    c->store->vmax = *vmax;
  }
}

/* The next sweep, not dt_phys, may end the batch. */
static int lazy_budget(void *flow, const dsmc_flow_ctx *c, dsmc_flow_batch *b) {
  dsmc_lazy *lz = flow;
  (void)c;
  if (lz->next_sweep - lz->now < b->tau_max) {
    b->tau_max = lz->next_sweep - lz->now;
    b->capped = 1;
  }
  return 0;
}

static int radial_guard(const dsmc_lazy *lz, const dsmc_flow_ctx *c) {
  if (lz->blowup)
    return dsmc__fail(c->err, DSMC_EUNSTABLE,
                      "forcing: the flow dv/dt = gamma |v|^(theta-1) v (theta = %g > 1) blew up "
                      "for a particle before its next collision, after %.6g collisions per "
                      "particle: no steady state (b = 1 + nu - theta < 0)",
                      lz->theta, c->cpp);
  double lv0 = dsmc__store_log_v0(c->store);
  if (lv0 > DSMC_RADIAL_LOG_V0_MAX)
    return dsmc__fail(c->err, DSMC_EUNSTABLE,
                      "forcing: heating without bound: ln v0 = %g exceeds %g (b = 1 + nu - theta "
                      "< 0 has no steady state)",
                      lv0, DSMC_RADIAL_LOG_V0_MAX);
  return 0;
}

static int lazy_end(void *flow, const dsmc_flow_ctx *c, dsmc_flow_batch *b) {
  dsmc_lazy *lz = flow;
  lz->now += b->tau;
  book(lz, c);
  /* nu < 0: the epoch is over: the next batch's pass starts a new one */
  if (c->nu < 0 && lz->now >= lz->next_sweep) c->store->dirty = 1;
  return lz->radial ? radial_guard(lz, c) : 0;
}

const dsmc_flow_ops dsmc__flow_lazy_ops = {.name = "lazy",
                                           .normalise = lazy_normalise,
                                           .begin = lazy_begin,
                                           .budget = lazy_budget,
                                           .end = lazy_end,
                                           .sync = lazy_sync};
