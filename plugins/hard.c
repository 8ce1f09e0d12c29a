/* Inelastic hard spheres: rate ~ g, impact direction ~ |g_hat.n| (nu = sigma = 1). */
#include <dsmc-plugin.h>

static const dsmc_param_spec params[] = {DSMC_PARAM_END};

static int hard_init(const dsmc_plugin_ctx *ctx, void **state) {
  return dsmc_powerlaw_init(ctx, 1.0, 1.0, 0.0, state);
}

DSMC_PLUGIN(hard) = {DSMC_PLUGIN_HEADER,
                     .kind = DSMC_PLUGIN_KERNEL,
                     .name = "hard",
                     .summary = "inelastic hard spheres (nu = sigma = 1)",
                     .params = params,
                     .init = hard_init,
                     .destroy = dsmc_powerlaw_destroy,
                     .collide = dsmc_powerlaw_collide};
