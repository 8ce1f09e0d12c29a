/* Inelastic hard spheres: rate ~ g, impact direction ~ |g_hat.n| (nu = sigma = 1).
 * The kernel states its law; the library runs the collision loop. */
#include <dsmc-plugin.h>

static const dsmc_param_spec params[] = {DSMC_PARAM_END};

static int hard_init(const dsmc_plugin_ctx *ctx, void **state) {
  *ctx->kinfo = (dsmc_kernel_info){.nu = 1, .sigma = 1, .gcut = 0};
  *state = NULL;
  return 0;
}

DSMC_PLUGIN(hard) = {DSMC_PLUGIN_HEADER,
                     .kind = DSMC_PLUGIN_KERNEL,
                     .name = "hard",
                     .summary = "inelastic hard spheres (nu = sigma = 1)",
                     .params = params,
                     .init = hard_init};
