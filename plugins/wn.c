/* White noise (seed Eq. 2, WN): every velocity component receives an
 * independent Gaussian kick of variance 2 D dt over a sub-step of physical
 * length dt (the exact solution of dv = sqrt(2D) dW), then the centre-of-mass
 * velocity that finite N creates (a random walk of variance 2 D t / N) is
 * removed.  In internal units (v = exp(log_scale) u) the kick on u is
 * sqrt(2 D dt) exp(-log_scale) N(0,1).  On average <v^2> grows by
 * 2 d D (1 - 1/N) dt; dv2 reports the realised change. */
#include <dsmc-sdk.h>

static const dsmc_param_spec params[] = {
    {"D", 1.0, 1e-300, 1e300, "noise strength: kicks of variance 2 D dt per component (> 0)"},
    DSMC_PARAM_END};

typedef struct wn_state {
  double D;
} wn_state;

static int wn_init(const dsmc_plugin_ctx *ctx, void **state) {
  double D = ctx->params[0];
  if (!(D > 0) || !isfinite(D)) {
    snprintf(ctx->err, ctx->errlen, "D = %g: the noise strength must be finite and > 0", D);
    return DSMC_ERANGE;
  }
  wn_state *s = malloc(sizeof *s);
  if (!s) return DSMC_ENOMEM;
  s->D = D;
  *state = s;
  return 0;
}

static int wn_advance(void *state, dsmc_forcing_job *job) {
  const wn_state *s = state;
  const int d = job->dim;
  const size_t n = job->n;
  double *v = job->v;
  double amp = sqrt(2 * s->D * job->dt) * exp(-job->log_scale);
  double before = dsmc_mean_v2(v, n, d);
  for (size_t i = 0; i < n * (size_t)d; i++) v[i] += amp * gsl_ran_gaussian_ziggurat(job->rng, 1.0);
  double after = dsmc_remove_momentum(v, n, d);
  job->dv2 = (after - before) * exp(2 * job->log_scale);
  return isfinite(job->dv2) ? 0 : DSMC_ENUMERIC;
}

DSMC_PLUGIN(wn) = {DSMC_PLUGIN_HEADER,
                   .kind = DSMC_PLUGIN_FORCING,
                   .name = "wn",
                   .summary = "white noise: Gaussian kicks of variance 2 D dt, centre of mass removed",
                   .params = params,
                   .init = wn_init,
                   .destroy = free,
                   .advance = wn_advance};
