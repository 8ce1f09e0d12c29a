/* Any power-law kernel g^nu |g_hat.n|^sigma, sigma > -1.  The kernel states
 * its law; the library checks it and runs the collision loop. */
#include <dsmc-plugin.h>

static const dsmc_param_spec params[] = {
    {"nu", 1.0, -10.0, 10.0, "rate exponent: a pair collides at rate ~ g^nu"},
    {"sigma", 1.0, -0.999999, 100.0, "angular exponent of |g_hat.n|^sigma (> -1)"},
    {"gcut", 0.05, 1e-6, 1.0, "nu < 0 only: collisions with g < gcut v0 are dropped"},
    DSMC_PARAM_END};

static int custom_init(const dsmc_plugin_ctx *ctx, void **state) {
  const double *p = ctx->params;
  *ctx->kinfo = (dsmc_kernel_info){.nu = p[0], .sigma = p[1], .gcut = p[2]};
  *state = NULL;
  return 0;
}

DSMC_PLUGIN(custom) = {DSMC_PLUGIN_HEADER,
                       .kind = DSMC_PLUGIN_KERNEL,
                       .name = "custom",
                       .summary = "any power law g^nu |g_hat.n|^sigma (sigma > -1)",
                       .params = params,
                       .init = custom_init};
