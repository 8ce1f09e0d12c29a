/* Energy source at infinity (after Ben-Naim and Machta; seed, last part).
 *
 * Exact rule: events form a Poisson process of rate `rate` per particle per
 * unit physical time (total rate rate x N).  Over a sub-step dt the number
 * of events is drawn exactly, K ~ Poisson(rate N dt); each event picks a
 * particle uniformly and replaces its velocity by V e, e a uniform random
 * direction (d = 1: e = +-1).  The momentum this creates (V e - v_old) is
 * then removed from all particles equally (centre of mass reset to zero),
 * and dv2 reports the realised change of physical <v^2>, on average
 * rate (V^2 - <v^2>) dt.
 *
 * V is in physical units (the engine's unit is the initial thermal speed,
 * v0 = 1 at t = 0), so the gas reaches a true steady state in which the
 * injection balances the collisional loss: for Maxwell molecules
 * <v^2> -> rate V^2 / (rate + lambda_2 N/(N-1)).  V must stay above the bulk:
 * init rejects V <= 1, and a sub-step fails with DSMC_EINVAL if the thermal
 * speed has grown past V.
 * relative = 1 instead takes V in units of the current v0: the dynamics is
 * then scale free and the temperature grows or decays exponentially unless
 * the injection happens to balance the loss; that drift acts like a
 * friction on the scaled tail and shifts its exponent, so the absolute mode
 * is the one that gives the seed's h ~ c^-(s*+d+nu). */
#include <dsmc-sdk.h>

static const dsmc_param_spec params[] = {
    {"rate", 1e-3, 1e-300, 1e300, "events per particle per unit physical time (> 0)"},
    {"V", 30.0, 1.0, 1e150, "speed given at an event: physical (relative = 0) or in units of v0"},
    {"relative", 0.0, 0.0, 1.0, "0: V physical (steady state); 1: V in units of the current v0"},
    DSMC_PARAM_END};

typedef struct source_state {
  double rate, V;
  int relative;
} source_state;

static int source_init(const dsmc_plugin_ctx *ctx, void **state) {
  double rate = ctx->params[0], V = ctx->params[1], rel = ctx->params[2];
  if (!(rate > 0) || !isfinite(rate)) {
    snprintf(ctx->err, ctx->errlen, "rate = %g must be finite and > 0", rate);
    return DSMC_ERANGE;
  }
  if (!(V > 1) || !isfinite(V)) {
    snprintf(ctx->err, ctx->errlen,
             "V = %g is not above the bulk: the injection speed must exceed the thermal speed "
             "(v0 = 1 at t = 0%s), and a source at infinity wants V >> 1",
             V, rel != 0 ? ", and V is in units of v0" : "");
    return DSMC_ERANGE;
  }
  if (rel != 0 && rel != 1) {
    snprintf(ctx->err, ctx->errlen, "relative = %g must be 0 or 1", rel);
    return DSMC_ERANGE;
  }
  source_state *s = malloc(sizeof *s);
  if (!s) return DSMC_ENOMEM;
  *s = (source_state){rate, V, rel != 0};
  *state = s;
  return 0;
}

/* Events between two looks at the host's stop flag (~10 ms). */
#define SOURCE_EVENTS_PER_LOOK (1u << 20)
/* gsl_ran_poisson returns an unsigned int (and converts 7/8 of its mean to
 * one): a larger mean is drawn as a sum of independent Poisson(2^30) parts,
 * exactly Poisson.  More than 2^53 events (CPU months) cannot be counted. */
#define SOURCE_POISSON_PART 1073741824.0
#define SOURCE_MAX_EVENTS 9007199254740992.0

static int stopped(const dsmc_forcing_job *job) {
  return DSMC_HAS_FIELD(job, dsmc_forcing_job, stop) && job->stop && *job->stop;
}

static int draw_events(const source_state *s, dsmc_forcing_job *job, uint64_t *K) {
  double mu = s->rate * (double)job->n * job->dt;
  if (!(mu <= SOURCE_MAX_EVENTS)) {
    snprintf(job->err, job->errlen,
             "rate x N x dt = %g events in one sub-step (dt = %g): more than can be counted; "
             "make rate or run.dt smaller",
             mu, job->dt);
    return DSMC_ERANGE;
  }
  *K = 0;
  for (; mu > SOURCE_POISSON_PART; mu -= SOURCE_POISSON_PART) {
    *K += gsl_ran_poisson(job->rng, SOURCE_POISSON_PART);
    if (stopped(job)) return DSMC_EINTERRUPTED; /* nothing changed yet */
  }
  *K += gsl_ran_poisson(job->rng, mu);
  return 0;
}

/* Expected particle updates of a sub-step (the cost estimate's unit): the
 * events, and when there is one (probability 1 - exp(-mu)) the passes for
 * <v^2> and the momentum and the engine's renormalisation after them, about
 * half an update per particle (measured: 16 ns an event, 8 ns a particle). */
static double source_cost(void *state, const dsmc_forcing_job *job) {
  const source_state *s = state;
  double mu = s->rate * (double)job->n * job->dt;
  return mu - expm1(-mu) * (double)job->n / 2;
}

static int source_advance(void *state, dsmc_forcing_job *job) {
  const source_state *s = state;
  const int d = job->dim;
  const size_t n = job->n;
  double *v = job->v;
  uint64_t K;
  int st = draw_events(s, job, &K);
  if (st == DSMC_EINTERRUPTED) {
    job->dv2 = 0;
    if (DSMC_HAS_FIELD(job, dsmc_forcing_job, changed)) job->changed = 0;
  }
  if (st) return st;
  if (K == 0) { /* most sub-steps: no event, no pass over v */
    job->dv2 = 0;
    if (DSMC_HAS_FIELD(job, dsmc_forcing_job, changed)) job->changed = 0;
    return 0;
  }
  double before = dsmc_mean_v2(v, n, d);
  /* internal thermal speed and V in internal units */
  double u0 = sqrt(2 * before / d);
  double Vi = s->relative ? s->V * u0 : s->V * exp(-job->log_scale);
  if (!(Vi > u0)) { /* the bulk has overtaken the source */
    snprintf(job->err, job->errlen,
             "the bulk thermal speed (%g) has reached the source speed V = %g: the energy "
             "source is no longer 'at infinity'",
             u0 * exp(job->log_scale), Vi * exp(job->log_scale));
    return DSMC_EINVAL;
  }
  for (uint64_t e = 0; e < K; e++) {
    /* a long sub-step ends early, with the events so far, when the host
     * asks to stop */
    if (e % SOURCE_EVENTS_PER_LOOK == SOURCE_EVENTS_PER_LOOK - 1 && stopped(job)) {
      st = DSMC_EINTERRUPTED;
      break;
    }
    size_t i = dsmc_rng_index(job->rng, n);
    double dir[DSMC_MAX_DIM];
    if (d == 1) dir[0] = (dsmc_rng_u64(job->rng) >> 63) ? 1.0 : -1.0;
    else dsmc_unit(job->rng, d, dir);
    for (int k = 0; k < d; k++) v[i * d + k] = Vi * dir[k];
  }
  double after = dsmc_remove_momentum(v, n, d);
  job->dv2 = (after - before) * exp(2 * job->log_scale);
  return isfinite(job->dv2) ? st : DSMC_ENUMERIC;
}

/* The events are the exact flow (a jump process independent of the
 * collisions): the library applies each at its own time, between collision
 * batches, with the same rule, and advance serves only scenes that ask for
 * splitting.  A library without the fields b, c gets no flow (splitting). */
static int source_flow(void *state, dsmc_flow_info *out) {
  const source_state *s = state;
  if (!DSMC_HAS_FIELD(out, dsmc_flow_info, c)) return 0;
  out->kind = DSMC_FLOW_SOURCE;
  out->a = s->rate;
  out->b = s->V;
  out->c = s->relative;
  return 0;
}

DSMC_PLUGIN(source) = {DSMC_PLUGIN_HEADER,
                       .kind = DSMC_PLUGIN_FORCING,
                       .name = "source",
                       .summary = "energy source at infinity: Poisson events set a particle's speed to V",
                       .params = params,
                       .init = source_init,
                       .destroy = free,
                       .advance = source_advance,
                       .cost = source_cost,
                       .flow = source_flow};
