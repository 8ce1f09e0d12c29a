/* Test plugin: a valid kernel whose descriptor gives another name than its file. */
#include <dsmc-plugin.h>
static const dsmc_param_spec params[] = {DSMC_PARAM_END};
static int init(const dsmc_plugin_ctx *ctx, void **state) { (void)ctx; *state = NULL; return 0; }
static int collide(void *s, dsmc_collide_job *job) { (void)s; job->tau = job->tau_max; return 0; }
DSMC_PLUGIN(misnamed) = {DSMC_PLUGIN_HEADER, .kind = DSMC_PLUGIN_KERNEL, .name = "hard",
                         .summary = "claims to be hard", .params = params, .init = init,
                         .collide = collide};
