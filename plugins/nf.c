/* Nonlinear negative friction (seed Eq. 2, NF): every particle follows
 *     dv/dt = gamma |v|^(theta-1) v,
 * integrated exactly over the sub-step (the direction of v is fixed):
 *   theta != 1: |v(t)|^(1-theta) = |v|^(1-theta) + (1-theta) gamma t,
 *   theta  = 1: |v(t)| = |v| e^(gamma t)  (a pure rescaling: log_scale only).
 * theta > 1 blows up at t* = |v|^(1-theta) / ((theta-1) gamma); max_dt
 * returns `safety` x t* of the fastest particle, so a sub-step of dt/2 stays
 * below t* / 4 (default safety 0.5) even if collisions raise the top speed.
 * theta < 1: a particle at exactly v = 0 stays at rest (the flow out of 0
 * is not unique there; we keep the solution v = 0).
 * The radial flow does not conserve momentum; the centre-of-mass velocity it
 * creates is removed here and counted in dv2 (the realised change of
 * physical <v^2>; on average 2 gamma <|v|^(theta+1)> dt).
 * Runaway guard: if the physical thermal speed passes e^300 (b < 0, or the
 * marginal b = 0 heating for ever) advance returns DSMC_EUNSTABLE instead of
 * letting the physical energies overflow. */
#include <dsmc-sdk.h>

static const dsmc_param_spec params[] = {
    {"gamma", 1.0, 1e-300, 1e300, "friction strength (> 0): dv/dt = gamma |v|^(theta-1) v"},
    {"theta", 1.0, 0.0, 100.0, "exponent theta >= 0 (1: linear, the Gaussian-thermostat flow)"},
    {"safety", 0.5, 1e-6, 0.9, "theta > 1: max dt as a fraction of the fastest particle's blow-up time"},
    DSMC_PARAM_END};

#define NF_LOG_V0_MAX 300.0

typedef struct nf_state {
  double gamma, theta, safety;
} nf_state;

static int nf_init(const dsmc_plugin_ctx *ctx, void **state) {
  double gamma = ctx->params[0], theta = ctx->params[1], safety = ctx->params[2];
  if (!(gamma > 0) || !isfinite(gamma)) {
    snprintf(ctx->err, ctx->errlen, "gamma = %g must be finite and > 0", gamma);
    return DSMC_ERANGE;
  }
  if (!(theta >= 0) || !isfinite(theta)) {
    snprintf(ctx->err, ctx->errlen, "theta = %g must be finite and >= 0", theta);
    return DSMC_ERANGE;
  }
  if (!(safety > 0 && safety < 1)) {
    snprintf(ctx->err, ctx->errlen, "safety = %g must lie in (0, 1)", safety);
    return DSMC_ERANGE;
  }
  nf_state *s = malloc(sizeof *s);
  if (!s) return DSMC_ENOMEM;
  *s = (nf_state){gamma, theta, safety};
  *state = s;
  return 0;
}

static double max_u2(const dsmc_forcing_job *job) {
  const int d = job->dim;
  double m = 0;
  for (size_t i = 0; i < job->n; i++) {
    double s = 0;
    for (int k = 0; k < d; k++) s += job->v[i * d + k] * job->v[i * d + k];
    if (s > m) m = s;
  }
  return m;
}

static int nf_advance(void *state, dsmc_forcing_job *job) {
  const nf_state *s = state;
  const int d = job->dim;
  const size_t n = job->n;
  double *v = job->v;
  const double th = s->theta, ls = job->log_scale;
  double before = dsmc_mean_v2(v, n, d);
  if (th == 1) { /* exact rescaling, momentum stays zero */
    job->log_scale += s->gamma * job->dt;
    job->dv2 = exp(2 * ls) * before * expm1(2 * s->gamma * job->dt);
    if (DSMC_HAS_FIELD(job, dsmc_forcing_job, changed)) job->changed = 0; /* only the scale */
    goto guard;
  }
  /* log of (|1-theta| gamma dt) */
  const double lgdt = log(fabs(1 - th) * s->gamma * job->dt);
  for (size_t i = 0; i < n; i++) {
    double *vi = v + i * (size_t)d, u2 = 0;
    for (int k = 0; k < d; k++) u2 += vi[k] * vi[k];
    if (u2 == 0) continue; /* stays at rest (theta < 1) or cannot move (theta > 1) */
    double lw = ls + 0.5 * log(u2); /* ln of the physical speed */
    double lratio;                  /* ln(|v(t)| / |v|) */
    if (th < 1) {
      /* ln|v(t)| = ln(w^(1-th) + (1-th) gamma dt) / (1-th), by log-add */
      double a = (1 - th) * lw, b = lgdt, m = a > b ? a : b;
      lratio = (m + log1p(exp(-fabs(a - b)))) / (1 - th) - lw;
    } else {
      double x = exp(lgdt + (th - 1) * lw); /* (th-1) gamma dt w^(th-1) */
      if (!(x < 1)) { /* blow-up inside the sub-step */
        snprintf(job->err, job->errlen,
                 "the flow dv/dt = gamma |v|^(theta-1) v blows up within dt = %g for a particle "
                 "at speed %g (theta = %g > 1): no steady state (b < 0) or dt too large",
                 job->dt, exp(lw), th);
        return DSMC_EUNSTABLE;
      }
      lratio = -log1p(-x) / (th - 1);
    }
    double f = exp(lratio);
    for (int k = 0; k < d; k++) vi[k] *= f;
  }
  double after = dsmc_remove_momentum(v, n, d);
  if (!isfinite(after)) return DSMC_ENUMERIC;
  job->dv2 = (after - before) * exp(2 * ls);
guard:;
  /* physical ln v0 after the sub-step */
  double lv0 = job->log_scale + 0.5 * log(2 * dsmc_mean_v2(v, n, d) / d);
  if (lv0 > NF_LOG_V0_MAX || !isfinite(job->dv2)) {
    snprintf(job->err, job->errlen,
             "heating without bound: ln v0 = %g exceeds %g (b = 1 + nu - theta < 0 has no "
             "steady state)",
             lv0, (double)NF_LOG_V0_MAX);
    return DSMC_EUNSTABLE;
  }
  return 0;
}

/* theta = 1 is a pure rescaling, which the library applies to the scale
 * exactly; other theta are the radial flow, which the library applies to
 * each particle when it is touched (a library without the field b: the
 * sub-steps, and theta > 1 needs max_dt there). */
static int nf_flow(void *state, dsmc_flow_info *out) {
  const nf_state *s = state;
  out->kind = s->theta == 1                            ? DSMC_FLOW_SCALE
              : DSMC_HAS_FIELD(out, dsmc_flow_info, b) ? DSMC_FLOW_RADIAL
                                                       : DSMC_FLOW_NONE;
  out->a = s->gamma;
  if (out->kind == DSMC_FLOW_RADIAL) out->b = s->theta;
  return 0;
}

static double nf_max_dt(void *state, const dsmc_forcing_job *job) {
  const nf_state *s = state;
  if (s->theta <= 1) return INFINITY;
  double m = max_u2(job);
  if (!(m > 0)) return INFINITY;
  /* t* = w^(1-th) / ((th-1) gamma) with w = exp(ls) sqrt(m) */
  double lw = job->log_scale + 0.5 * log(m);
  return s->safety * exp((1 - s->theta) * lw - log((s->theta - 1) * s->gamma));
}

DSMC_PLUGIN(nf) = {DSMC_PLUGIN_HEADER,
                   .kind = DSMC_PLUGIN_FORCING,
                   .name = "nf",
                   .summary = "nonlinear negative friction dv/dt = gamma |v|^(theta-1) v, exact flow",
                   .params = params,
                   .init = nf_init,
                   .destroy = free,
                   .advance = nf_advance,
                   .max_dt = nf_max_dt,
                   .flow = nf_flow};
