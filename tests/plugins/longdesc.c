/* Test plugin: built against a newer dsmc-plugin.h, simulated by a
 * descriptor with fields this libdsmc does not know, all zero (the plugin
 * uses none of them).  Hard-sphere law: it must run exactly as [kernel hard]. */
#include <dsmc-plugin.h>

typedef struct dsmc_plugin_future {
  dsmc_plugin now;
  double future[3]; /* appended later, zero: "not used" */
} dsmc_plugin_future;

static const dsmc_param_spec params[] = {DSMC_PARAM_END};
static int init(const dsmc_plugin_ctx *ctx, void **state) {
  *ctx->kinfo = (dsmc_kernel_info){.nu = 1, .sigma = 1, .gcut = 0};
  *state = NULL;
  return 0;
}
extern const dsmc_plugin_future longdesc_LTX_dsmc_plugin;
const dsmc_plugin_future longdesc_LTX_dsmc_plugin = {
    .now = {.abi_version = DSMC_ABI_VERSION, .struct_size = sizeof(dsmc_plugin_future),
            .kind = DSMC_PLUGIN_KERNEL, .name = "longdesc",
            .summary = "descriptor longer than this libdsmc's, extra fields zero",
            .params = params, .init = init}};
