/* Test plugin: a forcing built against the header before the descriptor's
 * `cost` field, simulated by struct_size = offsetof(dsmc_plugin, cost).  Its
 * cost slot holds a callback anyway: the loader copies only struct_size
 * bytes, so it must read as NULL (the default of one pass per sub-step),
 * never as this absurd estimate.  The forcing itself does nothing. */
#include <dsmc-plugin.h>

static const dsmc_param_spec params[] = {DSMC_PARAM_END};
static int init(const dsmc_plugin_ctx *ctx, void **state) {
  (void)ctx;
  *state = NULL;
  return 0;
}
static int advance(void *state, dsmc_forcing_job *job) {
  (void)state;
  job->dv2 = 0;
  job->changed = 0;
  return 0;
}
static double absurd(void *state, const dsmc_forcing_job *job) {
  (void)state, (void)job;
  return 1e300;
}
DSMC_PLUGIN(precost) = {.abi_version = DSMC_ABI_VERSION,
                        .struct_size = offsetof(dsmc_plugin, cost),
                        .kind = DSMC_PLUGIN_FORCING,
                        .name = "precost",
                        .summary = "forcing with the descriptor before `cost` (does nothing)",
                        .params = params,
                        .init = init,
                        .advance = advance,
                        .cost = absurd};
