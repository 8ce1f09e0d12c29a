/* Test plugin: claims an ABI version libdsmc does not have. */
#include <dsmc-plugin.h>
static const dsmc_param_spec params[] = {DSMC_PARAM_END};
static int init(const dsmc_plugin_ctx *ctx, void **state) { (void)ctx; *state = NULL; return 0; }
DSMC_PLUGIN(badabi) = {.abi_version = DSMC_ABI_VERSION + 41, .struct_size = sizeof(dsmc_plugin),
                       .kind = DSMC_PLUGIN_KERNEL, .name = "badabi", .summary = "wrong ABI",
                       .params = params, .init = init};
