/* One collision batch: its budget, the loop that runs it, its booking, and
 * the messages of a batch that stalled or the host stopped. */
#include "sim.h"

#include <inttypes.h>
#include <stdio.h>

/* A batch that cannot make progress (doc/design.md, "A run that cannot
 * end"): one that has tried 2^12 times the candidates this sim's loop
 * (path: 0 the uniform loop, the lazy flow's or the kernel's own; 1 the
 * speed classes or the cells) needed per collision so far, for its
 * collision budget, and at least 2^26.  No cap before 64 collisions of
 * history.  A batch of m collisions at acceptance a takes about m / a
 * candidates (sd sqrt(m) / a): the cap is thousands of sigmas out, so only a
 * gas whose acceptance fell thousands of times inside one batch meets it. */
#define DSMC_STALL_FACTOR 4096.0
#define DSMC_STALL_MIN 67108864.0
static uint64_t stall_cap(const dsmc_sim *sim, int path, uint64_t max_coll) {
  if (!(sim->path_coll[path] >= 64)) return 0;
  double cap = fmax(DSMC_STALL_MIN, DSMC_STALL_FACTOR * (double)max_coll * sim->path_cand[path] /
                                        sim->path_coll[path]);
  return cap < 1e19 ? (uint64_t)cap : 0;
}

/* The state a stalled batch names, and what to do about it. */
static int stalled(dsmc_sim *sim, const char *what) {
  return dsmc__fail(sim->err, DSMC_ESTALLED,
                    "no progress: %s at t = %.6g, T = %.3g, %.6g collisions per particle "
                    "(kernel '%s', nu = %g, gcut = %g)%s",
                    what, exp(sim->log_time), 0.5 * exp(2 * dsmc__store_log_v0(&sim->store)),
                    2 * sim->ncoll / sim->n, sim->kernel->name, sim->kinfo.nu, sim->kinfo.gcut,
                    sim->kinfo.nu < 0 && !sim->nforcings
                        ? "; free cooling with nu < 0 reaches T = 0 after a finite time, with "
                          "infinitely many collisions: give a shorter run.duration, or "
                          "run.collisions (dsmc check shows the collapse time)"
                        : "; the state at the stop is kept");
}

/* The message of a batch that ended early, after its booking. */
static int batch_halted(dsmc_sim *sim, const dsmc_collide_job *job, int halt) {
  if (halt == DSMC_EINTERRUPTED)
    return dsmc__fail(sim->err, halt, "interrupted after %.6g collisions per particle",
                      2 * sim->ncoll / sim->n);
  char what[256];
  if (job->max_cand && (double)job->ncand > (double)job->max_cand)
    snprintf(what, sizeof what,
             "a collision batch tried %.3g candidate pairs for %" PRIu64 " of its %" PRIu64
             " collisions, over %g times what this sim needed per collision so far (the "
             "acceptance fell inside the batch: nearly all pairs are under the cut-off)",
             (double)job->ncand, job->ncoll, job->max_coll, DSMC_STALL_FACTOR);
  else
    snprintf(what, sizeof what,
             "time stands still: %" PRIu64 " collisions took %.3g of physical time, "
             "below the rounding of t",
             job->ncoll, exp(log(job->tau) - sim->kinfo.nu * job->log_scale));
  return stalled(sim, what);
}

/* The batch's speed bound must be one a loop can run with. */
static int check_vmax(dsmc_sim *sim, double vmax) {
  if (!isfinite(vmax))
    return dsmc__fail(sim->err, DSMC_ENUMERIC,
                      "non-finite velocities after %.6g collisions per particle (kernel '%s')",
                      2 * sim->ncoll / sim->n, sim->kernel->name);
  if (vmax == 0)
    return dsmc__fail(sim->err, DSMC_ENUMERIC,
                      "all velocities are zero: the gas has stopped (alpha = %g), nothing can "
                      "collide",
                      sim->alpha);
  return 0;
}

/* The loop that runs the batch; *path: which stall yardstick it books to. */
static int run_loop(dsmc_sim *sim, dsmc_collide_job *job, uint64_t max_coll, int *path) {
  dsmc_store *store = &sim->store;
  *path = 0;
  if (sim->kernel->collide) return sim->kernel->collide(sim->kernel_state, job);
  if (sim->lazy.active)
    /* the exact lazy flows: the uniform loop, whose bounds hold for the
     * drifting rows (margin and sweeps; stale-row pair bounds).  The cells
     * and speed classes file particles by their stale rows, and their
     * bounds cannot follow the drift at a useful cost (doc/design.md, "Why
     * the cells and the speed classes are not used under a lazy flow") */
    return dsmc__collide_powerlaw(job, &sim->kinfo, sim->beta_sigma, &sim->lazy);
  /* the library's loop: the fastest exact pair selection for the kernel;
   * its state is stale after the store renormalises the velocities */
  int handled = 0;
  if (sim->pairsel.epoch != store->epoch) {
    dsmc__pairsel_invalidate(&sim->pairsel);
    sim->pairsel.epoch = store->epoch;
  }
  job->max_cand = stall_cap(sim, 1, max_coll);
  int st = dsmc__pairsel_collide(&sim->pairsel, job, sim->kinfo.nu, sim->kinfo.sigma,
                                 sim->kinfo.gcut, sim->beta_sigma, &handled);
  *path = handled;
  if (!st && !handled) {
    job->max_cand = stall_cap(sim, 0, max_coll);
    st = sim->counter_numbers
             ? dsmc__collide_uniform(job, &sim->kinfo, sim->beta_sigma, &sim->blocks)
             : dsmc__collide_powerlaw(job, &sim->kinfo, sim->beta_sigma, NULL);
  }
  return st;
}

/* The collisions of a finished batch into the sim's counters and the
 * store's tracked energy; returns the loss of internal <v^2>. */
static double book_collisions(dsmc_sim *sim, const dsmc_collide_job *job, int path) {
  dsmc_store *store = &sim->store;
  sim->path_coll[path] += (double)job->ncoll;
  sim->path_cand[path] += (double)job->ncand;
  store->vmax = job->vmax;
  dsmc__store_batch_done(store, job->ncoll);
  double du2 = 2 * sim->p * (1 - sim->p) * job->gn2_sum / (double)sim->n;
  store->u2 -= du2;
  sim->ncoll += (double)job->ncoll;
  sim->ncand += (double)job->ncand;
  return du2;
}

/* A batch time below e^-36.8 of t is under its rounding (2^-53 = e^-36.7). */
#define DSMC_LOG_TIME_ROUNDING 36.8

/* A batch's physical time from the clock of internal time (no flow runs
 * it), and its energy loss; may find that time stands still. */
static int book_time(dsmc_sim *sim, const dsmc_collide_job *job, const dsmc_flow_batch *b,
                     double log_rate_factor, int halt, double *used) {
  dsmc_store *store = &sim->store;
  sim->energy_lost += b->du2 * exp(2 * store->log_scale);
  if (job->tau >= job->tau_max && !b->capped) { /* the whole budget: exact, whatever the scale */
    *used = b->dt_phys;
    sim->log_time = dsmc__log_add(sim->log_time, log(b->dt_phys));
    return halt;
  }
  double log_used = log(job->tau) - log_rate_factor;
  /* time stands still: the collisions of this batch took less than a
   * rounding unit of t (a collapse: the rate grew without bound) */
  if (!halt && log_used < sim->log_time - DSMC_LOG_TIME_ROUNDING && job->ncoll)
    halt = DSMC_ESTALLED;
  *used = exp(log_used);
  sim->log_time = dsmc__log_add(sim->log_time, log_used);
  return halt;
}

int dsmc__collide_batch(dsmc_sim *sim, double dt_phys, uint64_t max_coll, double *used) {
  dsmc_store *store = &sim->store;
  const dsmc_flow_ops *fo = sim->flow;
  dsmc_flow_ctx fc = dsmc__flow_ctx(sim);
  if (fo && fo->prime) fo->prime(sim->flow_state, &fc);
  double vmax = dsmc__needs_normalise(sim) ? dsmc__normalise(sim) : store->vmax;
  if (fo && fo->begin) fo->begin(sim->flow_state, &fc, &vmax);
  int st = check_vmax(sim, vmax);
  if (st) return st;
  /* internal time runs faster by s^nu: a pair's physical rate is s^nu times
   * its internal rate */
  const double log_rate_factor = sim->kinfo.nu * store->log_scale;
  dsmc_flow_batch b = {.dt_phys = dt_phys, .ls0 = store->log_scale,
                       .tau_max = isfinite(dt_phys) ? exp(log(dt_phys) + log_rate_factor)
                                                    : INFINITY};
  if (fo && (st = fo->budget(sim->flow_state, &fc, &b))) return st;
  dsmc_collide_job job = {.struct_size = sizeof job, .v = store->v, .n = sim->n, .dim = sim->d,
                          .p = sim->p, .tau_max = b.tau_max, .max_coll = max_coll, .vmax = vmax,
                          .v0 = sqrt(2 * store->u2 / sim->d), .rng = sim->kernel_rng,
                          .log_scale = store->log_scale, .stop = sim->stop,
                          .max_cand = stall_cap(sim, 0, max_coll)};
  int path;
  st = run_loop(sim, &job, max_coll, &path);
  sim->work.batches++;
  /* stopped by the host or stalled: the batch is consistent up to where it
   * stopped, so it is booked like any other before the status is returned */
  int halt = st == DSMC_EINTERRUPTED || st == DSMC_ESTALLED ? st : 0;
  if (st && !halt)
    return dsmc__fail(sim->err, st < 0 ? st : DSMC_ENUMERIC, "kernel '%s' failed (status %d)",
                      sim->kernel->name, st);
  b.du2 = book_collisions(sim, &job, path);
  b.tau = job.tau;
  if (fo) {
    fc.cpp = 2 * sim->ncoll / sim->n;
    if ((st = fo->end(sim->flow_state, &fc, &b))) return st;
    if (b.moved) dsmc__pairsel_invalidate(&sim->pairsel);
  }
  if (b.clock) {
    *used = b.used;
    sim->log_time = dsmc__log_add(sim->log_time, log(*used));
  } else
    halt = book_time(sim, &job, &b, log_rate_factor, halt, used);
  /* one monitor sample per batch (a split sim takes one per step); the
   * internal <v^2> is tracked exactly through sum (g.n)^2, no extra pass */
  if ((b.clock || sim->advance != dsmc__strang_for) && store->u2 > 0)
    dsmc__monitor_record(sim, store->log_scale + 0.5 * log(2 * store->u2 / sim->d));
  return halt ? batch_halted(sim, &job, halt) : 0;
}
