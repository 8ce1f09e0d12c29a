/* Maxwell molecules: rate independent of g (nu = 0), so every candidate
 * collides; angular exponent sigma a parameter (0: isotropic n).  The
 * kernel states its law; the library runs the collision loop. */
#include <dsmc-plugin.h>

static const dsmc_param_spec params[] = {
    {"sigma", 0.0, -0.999999, 100.0, "angular exponent of |g_hat.n|^sigma (> -1)"},
    DSMC_PARAM_END};

static int maxwell_init(const dsmc_plugin_ctx *ctx, void **state) {
  *ctx->kinfo = (dsmc_kernel_info){.nu = 0, .sigma = ctx->params[0], .gcut = 0};
  *state = NULL;
  return 0;
}

DSMC_PLUGIN(maxwell) = {DSMC_PLUGIN_HEADER,
                        .kind = DSMC_PLUGIN_KERNEL,
                        .name = "maxwell",
                        .summary = "Maxwell molecules (nu = 0), angular exponent sigma",
                        .params = params,
                        .init = maxwell_init};
