/* Bad forcing parameters are clear errors that name the parameter:
 * range-checked from the plugins' tables (engine) or in init (plugin).
 * Also: each forcing's help lists its parameters, a forcing scene without
 * dt is refused, and the source fails cleanly when the bulk overtakes V. */
#include "tap.h"
#include "testutil.h"

#include <string.h>

static void expect(const char *forcing, const char *params, int want, const char *needle) {
  char scene[512], msg[1024];
  snprintf(scene, sizeof scene,
           "[system]\ndim = 2\nparticles = 100\n[kernel maxwell]\nalpha = 0.5\n"
           "[forcing %s]\n%s\n[run]\nduration = 1\ndt = 0.1\n",
           forcing, params);
  int st = test_scene_error(scene, msg, sizeof msg);
  int ok = want ? st == want : st < 0;
  tap_ok(ok && strstr(msg, needle) != NULL, "%s with '%s' -> %s (status %d): %s", forcing, params,
         needle, st, msg);
}

int main(void) {
  expect("wn", "D = -1", DSMC_ERANGE, "D");
  expect("wn", "D = 0", DSMC_ERANGE, "D");
  expect("nf", "theta = -0.5", DSMC_ERANGE, "theta");
  expect("nf", "gamma = -1", DSMC_ERANGE, "gamma");
  expect("nf", "gamma = 0", DSMC_ERANGE, "gamma");
  expect("nf", "safety = 1.5", DSMC_ERANGE, "safety");
  expect("gaussian", "v0 = -1", DSMC_ERANGE, "v0");
  expect("source", "V = 0.5", DSMC_ERANGE, "V");
  expect("source", "V = 1", DSMC_ERANGE, "not above the bulk");
  expect("source", "rate = -1", DSMC_ERANGE, "rate");
  expect("source", "relative = 0.5", DSMC_ERANGE, "relative");
  expect("wn", "sigma = 1", 0, "sigma"); /* unknown key */

  char msg[1024];
  int st = test_scene_error("[system]\ndim = 2\nparticles = 100\n[kernel maxwell]\nalpha = 0.5\n"
                            "[forcing wn]\n[run]\nduration = 1\n", msg, sizeof msg);
  tap_ok(st < 0 && strstr(msg, "dt"), "forcing without run.dt refused: %s", msg);

  const char *names[] = {"wn", "nf", "gaussian", "source"};
  for (int k = 0; k < 4; k++) {
    char buf[4096] = "", err[256];
    FILE *fp = fmemopen(buf, sizeof buf, "w");
    int s = dsmc_plugin_help(names[k], fp, err, sizeof err);
    fclose(fp);
    tap_ok(s == 0 && strlen(buf) > 20, "help %s", names[k]);
  }

  /* the bulk overtakes the source: a clean error, not a silent wrong state */
  dsmc_sim *sim = test_sim("[system]\ndim = 2\nparticles = 500\nseed = 2\n[kernel maxwell]\n"
                           "alpha = 0.5\n[forcing wn]\nD = 10\n[forcing source]\nV = 2\n"
                           "[run]\nduration = 1\ndt = 0.1\n");
  st = dsmc_sim_step(sim, 20);
  tap_ok(st == DSMC_EINVAL && strstr(dsmc_sim_errmsg(sim), "source"),
         "source: bulk above V is an error naming the forcing (%d: %s)", st, dsmc_sim_errmsg(sim));
  dsmc_sim_free(sim);
  return tap_done();
}
