/* Soft spheres, potential U ~ r^-a: nu = 1 - 2(d-1)/a and sigma = nu
 * (seed, after Eq. 1).  Give either a or nu.  The kernel states its law;
 * the library runs the collision loop. */
#include <dsmc-plugin.h>
#include <stdio.h>

static const dsmc_param_spec params[] = {
    {"a", DSMC_PARAM_UNSET, 1e-3, 1e9, "potential exponent, U ~ r^-a (give a or nu)"},
    {"nu", DSMC_PARAM_UNSET, -0.999999, 10.0, "rate exponent nu = sigma (give a or nu)"},
    {"gcut", 0.05, 1e-6, 1.0, "nu < 0 only: collisions with g < gcut v0 are dropped"},
    DSMC_PARAM_END};

static int soft_init(const dsmc_plugin_ctx *ctx, void **state) {
  double a = ctx->params[0], nu = ctx->params[1];
  if (isnan(a) == isnan(nu)) {
    snprintf(ctx->err, ctx->errlen, "give exactly one of a (potential exponent) or nu%s",
             isnan(a) ? "" : " (both are set)");
    return DSMC_EINVAL;
  }
  if (!isnan(a)) nu = 1 - 2.0 * (ctx->dim - 1) / a;
  if (!(nu > -1)) {
    snprintf(ctx->err, ctx->errlen,
             "a = %g in d = %d gives nu = sigma = %g <= -1: not a valid model (need a > %g)", a,
             ctx->dim, nu, (ctx->dim - 1.0));
    return DSMC_ERANGE;
  }
  *ctx->kinfo = (dsmc_kernel_info){.nu = nu, .sigma = nu, .gcut = ctx->params[2]};
  *state = NULL;
  return 0;
}

DSMC_PLUGIN(soft) = {DSMC_PLUGIN_HEADER,
                     .kind = DSMC_PLUGIN_KERNEL,
                     .name = "soft",
                     .summary = "soft spheres U ~ r^-a: nu = sigma = 1 - 2(d-1)/a",
                     .params = params,
                     .init = soft_init};
