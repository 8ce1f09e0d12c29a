/* The weighted mode's step: collision batches on the weighted store, the
 * scale flows and the thermostat on its log_scale exactly (the plain
 * engine's formulas), white noise as Brownian increments at the half steps
 * of a Strang splitting of run.dt, a reduction whenever the count passes
 * the cap.  After each batch the sim's store carries the scale and the
 * energy, so state, monitor and run code read a weighted sim as any other. */
#include "weighted.h"


/* The physical energy per unit weight. */
static double phys_u2(const dsmc_wstore *s) { return dsmc__wstore_u2(s) * exp(2 * s->log_scale); }

static void publish(dsmc_sim *sim) {
  dsmc_weights *w = sim->weights;
  dsmc__store_set_scale(&sim->store, w->st.log_scale, dsmc__wstore_u2(&w->st));
  if (w->st.n > w->most) w->most = w->st.n;
}

/* Momentum to zero, energy to d/2, sums and the tree afresh; the
 * centre-of-mass energy it removes (noise, source events) is booked. */
static int recentre(dsmc_sim *sim) {
  dsmc_weights *w = sim->weights;
  double before = phys_u2(&w->st);
  if (dsmc__wstore_normalise(&w->st))
    return dsmc__fail(sim->err, DSMC_ENUMERIC,
                      "[weights]: non-finite or vanishing energy after %.6g collisions per "
                      "particle",
                      2 * sim->ncoll / sim->n);
  sim->energy_injected += phys_u2(&w->st) - before;
  return 0;
}

/* A pass: recentred, and the split targets from the particles. */
static int pass(dsmc_sim *sim) {
  int st = recentre(sim);
  if (!st) dsmc__wtarget_update(&sim->weights->tg, &sim->weights->st);
  return st;
}

/* Internal-time budget of a physical duration, and the physical time and
 * new scale of a batch of internal time tau (see sim.c, scale flows). */
static double budget(const dsmc_sim *sim, double dt, double ls0) {
  const double nu = sim->kinfo.nu;
  if (!isfinite(dt)) return INFINITY;
  if (sim->weights->scale.kind == DSMC_FLOW_SCALE && nu * sim->weights->scale.a != 0) {
    double x = nu * sim->weights->scale.a;
    return exp(nu * ls0) * expm1(x * dt) / x;
  }
  return dt * exp(nu * ls0);
}

static int batch_time(dsmc_sim *sim, double tau, double ls0, double *t, double *ls1) {
  const double nu = sim->kinfo.nu;
  const dsmc_wstore *s = &sim->weights->st;
  *ls1 = ls0;
  *t = tau * exp(-nu * ls0);
  if (sim->weights->scale.kind == DSMC_FLOW_SCALE) {
    double x = nu * sim->weights->scale.a;
    if (x != 0) {
      double y = x * tau * exp(-nu * ls0);
      if (!(y > -1))
        return dsmc__fail(sim->err, DSMC_EUNSTABLE,
                          "the friction cools the gas so fast that its collisions stop");
      *t = log1p(y) / x;
    }
    *ls1 = ls0 + sim->weights->scale.a * *t;
  } else if (sim->weights->scale.kind == DSMC_FLOW_THERMOSTAT) {
    *ls1 = sim->weights->scale.a - 0.5 * log(2 * dsmc__wstore_u2(s) / sim->d);
    *t = tau * exp(-0.5 * nu * (ls0 + *ls1));
  }
  return 0;
}

/* Energies and clock of a finished batch. */
static int book_batch(dsmc_sim *sim, const dsmc_wjob *job, double ls0, double dt_phys,
                      double *used) {
  dsmc_wstore *s = &sim->weights->st;
  double du2 = 2 * job->p * (1 - job->p) * job->gn2w / s->W;
  double t, ls1;
  int st = batch_time(sim, job->tau, ls0, &t, &ls1);
  if (st) return st;
  double src = job->source ? job->source->de2 / s->W : 0; /* the events' energy */
  double e0 = exp(2 * ls0) * (dsmc__wstore_u2(s) + du2 - src);
  double lost = du2 * 0.5 * (exp(2 * ls0) + exp(2 * ls1));
  s->log_scale = ls1;
  sim->energy_lost += lost;
  sim->energy_injected += exp(2 * ls1) * dsmc__wstore_u2(s) - e0 + lost;
  *used = job->tau >= job->tau_max && isfinite(dt_phys) ? dt_phys : t;
  sim->log_time = dsmc__log_add(sim->log_time, log(*used));
  sim->ncoll += job->ncoll;
  sim->ncand += job->ncand;
  sim->work.batches++;
  return 0;
}

static int batch(dsmc_sim *sim, double dt_phys, double max_coll, double *used) {
  dsmc_weights *w = sim->weights;
  dsmc_wstore *s = &w->st;
  if (sim->weights->scale.kind == DSMC_FLOW_THERMOSTAT && isnan(sim->weights->scale.a))
    sim->weights->scale.a = s->log_scale + log(dsmc__wstore_v0(s));
  int st = pass(sim);
  if (st) return st;
  const double ls0 = s->log_scale, v0 = dsmc__wstore_v0(s);
  dsmc_wjob job = {.d = sim->d, .p = sim->p, .nu = sim->kinfo.nu, .sigma = sim->kinfo.sigma,
                   .beta_sigma = sim->beta_sigma, .gcut = sim->kinfo.gcut * v0,
                   .tau_max = budget(sim, dt_phys, ls0), .max_coll = max_coll,
                   .unit = (double)sim->n / s->W, .rng = sim->kernel_rng, .stop = sim->stop,
                   .speed = w->speed.s ? &w->speed : NULL,
                   .stop_at = s->alloc - 2 * (size_t)w->plan.split_max - 8};
  if (w->source_rate > 0) {
    /* events per particle per unit internal time; the pass left the
     * centre of mass at rest */
    w->source.rate = w->source_rate * exp(-sim->kinfo.nu * ls0);
    for (int k = 0; k < DSMC_MAX_DIM; k++) w->source.P[k] = 0;
    w->source.de2 = 0;
    w->source.piece = w->plan.source_piece * s->W / (double)sim->n;
    job.source = &w->source;
  }
  job.err = sim->err;
  int failed = dsmc__wcollide(s, &w->tg, &job); /* an event past V: booked, then returned */
  w->splits += job.splits;
  w->copies += job.copies;
  w->accepted += job.accepted;
  if ((st = book_batch(sim, &job, ls0, dt_phys, used))) return st;
  if (failed) {
    publish(sim);
    return failed;
  }
  if (s->n > w->plan.cap &&
      (st = dsmc__wreduce_run(&w->red, s, &w->plan, sim->kernel_rng, &w->rstats, sim->err)))
    return st;
  publish(sim);
  if (s->e2 > 0) dsmc__monitor_record(sim, s->log_scale + log(dsmc__wstore_v0(s)));
  if (job.interrupted)
    return dsmc__fail(sim->err, DSMC_EINTERRUPTED, "interrupted after %.6g collisions per particle",
                      2 * sim->ncoll / sim->n);
  return 0;
}

/* Collisions for a physical duration or up to a count (collisions per
 * particle, absolute). */
static int collide_run(dsmc_sim *sim, double duration, double until_cpp) {
  double per_batch = 0.5 * (double)sim->n;
  if (sim->weights->scale.kind == DSMC_FLOW_THERMOSTAT && sim->kinfo.nu != 0) per_batch /= 16;
  for (;;) {
    double todo = isfinite(until_cpp) ? until_cpp * sim->n / 2 - sim->ncoll : INFINITY;
    if (todo < 0.5 || !(duration > 0)) return 0;
    if (sim->stop && *sim->stop)
      return dsmc__fail(sim->err, DSMC_EINTERRUPTED,
                        "interrupted after %.6g collisions per particle", 2 * sim->ncoll / sim->n);
    double used = 0;
    int st = batch(sim, duration, fmin(todo, per_batch), &used);
    if (st) return st;
    if (isfinite(duration)) duration -= used;
  }
}

/* Independent Brownian increments over physical time h, in internal units. */
static void noise(dsmc_sim *sim, double h) {
  dsmc_weights *w = sim->weights;
  dsmc_wstore *s = &w->st;
  const int d = s->d;
  double amp = sqrt(2 * w->noise_D * h) * exp(-s->log_scale), de2 = 0;
  for (size_t i = 0; i < s->n; i++)
    for (int k = 0; k < d; k++) {
      double *x = s->v + i * d + k, y = *x + amp * dsmc_rng_gaussian(w->noise_rng);
      de2 += s->w[i] * (y * y - *x * *x);
      *x = y;
    }
  s->e2 += de2;
  sim->energy_injected += de2 / s->W * exp(2 * s->log_scale);
  sim->work.forcing_calls++;
}

/* White noise: F(dt/2) C(dt) F(dt/2), the last step shortened to land on
 * the duration; a run in collisions ends its last step at the count. */
static int strang(dsmc_sim *sim, double duration, double until_cpp) {
  const double dt = sim->dt > 0 ? sim->dt : sim->dt_collisions / dsmc__collision_rate(sim, dsmc__store_log_v0(&sim->store));
  while (duration > 0 && !(isfinite(until_cpp) && until_cpp * sim->n / 2 - sim->ncoll < 0.5)) {
    double h = fmin(dt, duration);
    if (duration - h < 1e-9 * dt) h = duration;
    noise(sim, 0.5 * h);
    double t0 = exp(sim->log_time);
    int st = collide_run(sim, h, until_cpp);
    double used = isfinite(until_cpp) ? fmin(h, exp(sim->log_time) - t0) : h;
    noise(sim, 0.5 * used);
    publish(sim);
    if (st) return st;
    duration -= used;
  }
  return 0;
}

int dsmc__weights_advance(dsmc_sim *sim, double duration, double until_cpp) {
  dsmc_weights *w = sim->weights;
  int st = w->noise_D > 0 ? strang(sim, duration, until_cpp) : collide_run(sim, duration, until_cpp);
  /* observations see the centre of mass at rest, as the plain source's */
  if (!st && w->source.events) st = recentre(sim);
  w->source.events = 0;
  publish(sim);
  /* between steps the selection tree is the one built from the weights,
   * so a snapshot's restore (which builds it) continues with the same draws */
  dsmc__fenwick_build(&w->st.fw, w->st.w, w->st.n);
  return st;
}
