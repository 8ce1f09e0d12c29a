/* White noise (seed Eq. 2, WN): every velocity component receives an
 * independent Gaussian kick of variance 2 D dt over a sub-step of physical
 * length dt (the exact solution of dv = sqrt(2D) dW), then the centre-of-mass
 * velocity that finite N creates (a random walk of variance 2 D t / N) is
 * removed.  In internal units (v = exp(log_scale) u) the kick on u is
 * sqrt(2 D dt) exp(-log_scale) N(0,1).  On average <v^2> grows by
 * 2 d D (1 - 1/N) dt; dv2 reports the realised change.
 * The flow is stated in closed form (wn_flow), so by default the library
 * applies the increments itself, to each particle only when it is touched,
 * and advance serves only scenes that ask for splitting. */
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

/* Used when the scene asks for splitting: two passes, the kicks (with the
 * sums the momentum removal needs) and the shift; Gaussians drawn inline. */
static int wn_advance(void *state, dsmc_forcing_job *job) {
  const wn_state *s = state;
  const int d = job->dim;
  const size_t n = job->n;
  double *v = job->v;
  double amp = sqrt(2 * s->D * job->dt) * exp(-job->log_scale);
  double before = 0, after = 0, mean[DSMC_MAX_DIM] = {0};
  for (size_t i = 0; i < n; i++)
    for (int k = 0; k < d; k++) {
      double x = v[i * (size_t)d + k], y = x + amp * dsmc_rng_gaussian(job->rng);
      before += x * x;
      after += y * y;
      mean[k] += y;
      v[i * (size_t)d + k] = y;
    }
  double m2 = 0;
  for (int k = 0; k < d; k++) {
    mean[k] /= (double)n;
    m2 += mean[k] * mean[k];
  }
  for (size_t i = 0; i < n; i++)
    for (int k = 0; k < d; k++) v[i * (size_t)d + k] -= mean[k];
  job->dv2 = ((after - before) / (double)n - m2) * exp(2 * job->log_scale);
  return isfinite(job->dv2) ? 0 : DSMC_ENUMERIC;
}

/* The exact flow between collisions: Brownian motion with D. */
static int wn_flow(void *state, dsmc_flow_info *out) {
  out->kind = DSMC_FLOW_BROWNIAN;
  out->a = ((const wn_state *)state)->D;
  return 0;
}

DSMC_PLUGIN(wn) = {DSMC_PLUGIN_HEADER,
                   .kind = DSMC_PLUGIN_FORCING,
                   .name = "wn",
                   .summary = "white noise: Gaussian kicks of variance 2 D dt, centre of mass removed",
                   .params = params,
                   .init = wn_init,
                   .destroy = free,
                   .advance = wn_advance,
                   .flow = wn_flow};
