/* Test plugin: a valid kernel whose descriptor gives another name than its file. */
#include <dsmc-plugin.h>
static const dsmc_param_spec params[] = {DSMC_PARAM_END};
static int init(const dsmc_plugin_ctx *ctx, void **state) {
  *ctx->kinfo = (dsmc_kernel_info){.nu = 1, .sigma = 1, .gcut = 0};
  *state = NULL;
  return 0;
}
DSMC_PLUGIN(misnamed) = {DSMC_PLUGIN_HEADER, .kind = DSMC_PLUGIN_KERNEL, .name = "hard",
                         .summary = "claims to be hard", .params = params, .init = init};
