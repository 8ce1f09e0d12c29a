/* drag: linear friction, an out-of-tree forcing plugin for libdsmc.
 *
 * Every particle follows dv/dt = -gamma v.  The flow is exact for any dt:
 *     v(t + dt) = v(t) exp(-gamma dt),
 * the same factor for every particle, so the internal velocities are not
 * touched at all: only the scale changes, log_scale -= gamma dt.  Momentum
 * stays zero and the scaled state c = v / v0 is unchanged.  The physical
 * <v^2> changes by <v^2> (exp(-2 gamma dt) - 1), which is reported in dv2
 * (negative: energy removed).
 *
 * With white noise ([forcing wn], strength D) this is the Ornstein-Uhlenbeck
 * thermostat: for Maxwell molecules (nu = 0) the steady state has
 *     2 d D (1 - 1/N) = (2 gamma + lambda_2 N/(N-1)) <v^2>,
 * an exact check (see README.md).
 *
 * Build: see Makefile.  The file name (drag.so) and the DSMC_PLUGIN()
 * argument must both be the name used in the scene, [forcing drag]. */
#include <dsmc-plugin.h>

/* {name, default, min, max, help}: the engine checks scene values against
 * [min, max] before init and prints this table in `dsmc help drag`. */
static const dsmc_param_spec params[] = {
    {"gamma", 1.0, 0.0, 1e300, "friction rate (1/time): dv/dt = -gamma v (>= 0)"},
    DSMC_PARAM_END};

typedef struct drag_state {
  double gamma;
} drag_state;

static int drag_init(const dsmc_plugin_ctx *ctx, void **state) {
  /* ctx->params[k] is the k-th entry of params[], default filled in and
   * range checked; further checks that depend on several parameters or on
   * ctx->dim / ctx->particles belong here, with a message in ctx->err. */
  double gamma = ctx->params[0];
  if (!isfinite(gamma) || gamma < 0) {
    snprintf(ctx->err, ctx->errlen, "gamma = %g must be finite and >= 0", gamma);
    return DSMC_ERANGE;
  }
  drag_state *s = malloc(sizeof *s);
  if (!s) {
    snprintf(ctx->err, ctx->errlen, "out of memory");
    return DSMC_ENOMEM;
  }
  s->gamma = gamma;
  *state = s;
  return 0;
}

static void drag_destroy(void *state) { free(state); }

/* One sub-step of physical length job->dt over all particles.  Velocities
 * are internal: physical v = exp(job->log_scale) job->v. */
static int drag_advance(void *state, dsmc_forcing_job *job) {
  const drag_state *s = state;
  const size_t nd = job->n * (size_t)job->dim;
  double u2 = 0; /* internal <v^2> */
  for (size_t i = 0; i < nd; i++) u2 += job->v[i] * job->v[i];
  u2 /= (double)job->n;
  double x = -s->gamma * job->dt;
  /* physical <v^2> before, times (e^(2x) - 1); expm1 keeps small steps exact */
  job->dv2 = exp(2 * job->log_scale) * u2 * expm1(2 * x);
  job->log_scale += x;
  if (!isfinite(job->dv2)) {
    /* a failing advance returns a negative DSMC_E* status and may explain
     * itself in job->err; the engine adds the plugin name, t and collisions */
    snprintf(job->err, job->errlen, "energy change not finite (<v^2> internal %g, dt = %g)", u2,
             job->dt);
    return DSMC_ENUMERIC;
  }
  return 0;
}

/* No max_dt: the flow is exact and stable for any dt (the field may be
 * left out; the engine then imposes no limit). */
DSMC_PLUGIN(drag) = {DSMC_PLUGIN_HEADER,
                     .kind = DSMC_PLUGIN_FORCING,
                     .name = "drag",
                     .summary = "linear friction dv/dt = -gamma v, exact flow (rescaling)",
                     .params = params,
                     .init = drag_init,
                     .destroy = drag_destroy,
                     .advance = drag_advance};
