/* Test plugin: built against an older dsmc-plugin.h, simulated by a
 * descriptor truncated after max_dt (the first sized layout) with
 * struct_size = DSMC_PLUGIN_V1_SIZE.  It declares the hard-sphere law, so
 * it must run exactly as [kernel hard]. */
#include <dsmc-plugin.h>

typedef struct dsmc_plugin_v1 { /* dsmc_plugin up to and including max_dt */
  uint32_t abi_version, struct_size;
  int kind;
  const char *name, *summary;
  const dsmc_param_spec *params;
  int (*init)(const dsmc_plugin_ctx *ctx, void **state);
  void (*destroy)(void *state);
  int (*collide)(void *state, dsmc_collide_job *job);
  int (*advance)(void *state, dsmc_forcing_job *job);
  double (*max_dt)(void *state, const dsmc_forcing_job *job);
} dsmc_plugin_v1;
_Static_assert(sizeof(dsmc_plugin_v1) == DSMC_PLUGIN_V1_SIZE, "v1 layout");

static const dsmc_param_spec params[] = {DSMC_PARAM_END};
static int init(const dsmc_plugin_ctx *ctx, void **state) {
  *ctx->kinfo = (dsmc_kernel_info){.nu = 1, .sigma = 1, .gcut = 0};
  *state = NULL;
  return 0;
}
extern const dsmc_plugin_v1 olddesc_LTX_dsmc_plugin;
const dsmc_plugin_v1 olddesc_LTX_dsmc_plugin = {
    .abi_version = DSMC_ABI_VERSION, .struct_size = sizeof(dsmc_plugin_v1),
    .kind = DSMC_PLUGIN_KERNEL, .name = "olddesc", .summary = "v1-sized descriptor (hard law)",
    .params = params, .init = init};
