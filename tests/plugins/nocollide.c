/* Test plugin: a kernel that neither states a law (kinfo) nor has collide. */
#include <dsmc-plugin.h>
static const dsmc_param_spec params[] = {DSMC_PARAM_END};
static int init(const dsmc_plugin_ctx *ctx, void **state) { (void)ctx; *state = NULL; return 0; }
DSMC_PLUGIN(nocollide) = {DSMC_PLUGIN_HEADER, .kind = DSMC_PLUGIN_KERNEL, .name = "nocollide",
                          .summary = "states no law", .params = params, .init = init};
