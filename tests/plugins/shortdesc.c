/* Test plugin: a descriptor shorter than ABI version 1 requires. */
#include <dsmc-plugin.h>
static const dsmc_param_spec params[] = {DSMC_PARAM_END};
static int init(const dsmc_plugin_ctx *ctx, void **state) { (void)ctx; *state = NULL; return 0; }
DSMC_PLUGIN(shortdesc) = {.abi_version = DSMC_ABI_VERSION, .struct_size = 24,
                          .kind = DSMC_PLUGIN_KERNEL, .name = "shortdesc", .summary = "short",
                          .params = params, .init = init};
