/* Test plugin: a forcing that does nothing but count, in the environment
 * (visible to the test program in the same process), how often it is
 * loaded and called. */
#include <dsmc-plugin.h>
#include <stdio.h>
#include <stdlib.h>

static void bump(const char *var) {
  const char *v = getenv(var);
  char buf[32];
  snprintf(buf, sizeof buf, "%ld", (v ? atol(v) : 0) + 1);
  setenv(var, buf, 1);
}

__attribute__((constructor)) static void loaded(void) { bump("DSMC_COUNTING_LOADED"); }

static const dsmc_param_spec params[] = {
    {"unused", 0.0, -1.0, 1.0, "ignored"}, DSMC_PARAM_END};
static int init(const dsmc_plugin_ctx *ctx, void **state) { (void)ctx; *state = NULL; return 0; }
static int advance(void *s, dsmc_forcing_job *job) {
  (void)s;
  job->dv2 = 0;
  bump("DSMC_COUNTING_CALLS");
  return 0;
}
DSMC_PLUGIN(counting) = {DSMC_PLUGIN_HEADER, .kind = DSMC_PLUGIN_FORCING, .name = "counting",
                         .summary = "test forcing that counts its calls", .params = params,
                         .init = init, .advance = advance};
