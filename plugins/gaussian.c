/* Gaussian thermostat: the kinetic energy is held fixed by rescaling every
 * velocity by one factor (the theta = 1 negative friction with gamma chosen
 * at each instant to cancel the collisional loss).  Its stationary state is
 * the scaling (homogeneous cooling) state of free cooling, with no time-step
 * error: the rescaling commutes with the collision dynamics in scaled
 * units.  The target is <v^2> = (d/2) v0^2 with v0 a parameter (physical
 * thermal speed, <v^2> = (d/2) v0^2); v0 = 0 (default) keeps the value at the
 * first sub-step.  Only log_scale changes; dv2 = the energy restored. */
#include <dsmc-sdk.h>
#include <string.h>

static const dsmc_param_spec params[] = {
    {"v0", 0.0, 0.0, 1e150,
     "thermal speed held fixed, <v^2> = (d/2) v0^2 (0: the value at the first step)"},
    DSMC_PARAM_END};

typedef struct gaussian_state {
  double log_v0; /* target ln v0; NAN until fixed */
} gaussian_state;

static int gaussian_init(const dsmc_plugin_ctx *ctx, void **state) {
  double v0 = ctx->params[0];
  if (!(v0 >= 0) || !isfinite(v0)) {
    snprintf(ctx->err, ctx->errlen, "v0 = %g must be >= 0 (0: keep the initial energy)", v0);
    return DSMC_ERANGE;
  }
  gaussian_state *s = malloc(sizeof *s);
  if (!s) return DSMC_ENOMEM;
  s->log_v0 = v0 > 0 ? log(v0) : NAN;
  *state = s;
  return 0;
}

static int gaussian_advance(void *state, dsmc_forcing_job *job) {
  gaussian_state *s = state;
  double u2 = dsmc_mean_v2(job->v, job->n, job->dim);
  if (!(u2 > 0) || !isfinite(u2)) return DSMC_ENUMERIC;
  /* current ln v0 from physical <v^2> = exp(2 ls) u2 = (d/2) v0^2 */
  double log_v0 = job->log_scale + 0.5 * log(2 * u2 / job->dim);
  if (isnan(s->log_v0)) s->log_v0 = log_v0;
  double shift = s->log_v0 - log_v0;
  /* physical <v^2> before: exp(2 ls) u2; after: (d/2) exp(2 target) */
  job->dv2 = exp(2 * job->log_scale) * u2 * expm1(2 * shift);
  job->log_scale += shift;
  if (DSMC_HAS_FIELD(job, dsmc_forcing_job, changed)) job->changed = 0; /* only the scale */
  return 0;
}

/* The library holds the energy itself, from its exactly tracked <v^2>. */
static int gaussian_flow(void *state, dsmc_flow_info *out) {
  out->kind = DSMC_FLOW_THERMOSTAT;
  out->a = ((const gaussian_state *)state)->log_v0;
  return 0;
}

/* The target is fixed at the first sub-step: a snapshot must carry it. */
static size_t gaussian_save(const void *state, void *buf, size_t cap) {
  const gaussian_state *s = state;
  if (buf && cap >= sizeof s->log_v0) memcpy(buf, &s->log_v0, sizeof s->log_v0);
  return sizeof s->log_v0;
}

static int gaussian_restore(void *state, const void *buf, size_t len) {
  gaussian_state *s = state;
  if (len != sizeof s->log_v0) return DSMC_EINVAL;
  memcpy(&s->log_v0, buf, sizeof s->log_v0);
  return 0;
}

DSMC_PLUGIN(gaussian) = {DSMC_PLUGIN_HEADER,
                         .kind = DSMC_PLUGIN_FORCING,
                         .name = "gaussian",
                         .summary = "Gaussian thermostat: kinetic energy held fixed by rescaling",
                         .params = params,
                         .init = gaussian_init,
                         .destroy = free,
                         .advance = gaussian_advance,
                         .save = gaussian_save,
                         .restore = gaussian_restore,
                         .flow = gaussian_flow};
