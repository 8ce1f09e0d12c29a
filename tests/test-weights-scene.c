/* The [weights] section as a scene sees it: every malformed or
 * out-of-range key is refused with its file:line and the key's name; each
 * combination the mode does not serve is refused with one line that says
 * why; the calls that read N velocities refuse a weighted sim with a
 * message; the effective scene carries the section (and reads back to the
 * same text), and a scene without it carries none. */
#include <dsmc.h>
#include <string.h>

#include "tap.h"
#include "testutil.h"

#define HEAD "[system]\ndim = 1\nparticles = 100\n[kernel maxwell]\nalpha = 0.5\n"
#define RUN "[run]\nduration = 1\n"
#define GAUSS "[forcing gaussian]\n[run]\nduration = 1\ndt = 0.5\n"

/* the scene fails with status st and a message holding each of the words */
static void refused(const char *text, int st, const char *w1, const char *w2, const char *what) {
  char msg[1024];
  int got = test_scene_error(text, msg, sizeof msg);
  int one_line = strchr(msg, '\n') == NULL;
  tap_ok(got == st && strstr(msg, w1) && (!w2 || strstr(msg, w2)) && one_line,
         "%s: status %d (want %d): %s", what, got, st, msg);
}

static void keys(void) {
  refused(HEAD RUN "[weights]\nper_ln_c = abc\n", DSMC_ESCENE, "test:9", "per_ln_c",
          "a value that is not a number");
  refused(HEAD RUN "[weights]\nper_ln_c = 0\n", DSMC_ERANGE, "test:9", "per_ln_c",
          "per_ln_c below its range");
  refused(HEAD RUN "[weights]\ngroup = 3.5\n", DSMC_ERANGE, "test:9", "integer",
          "group not an integer");
  refused(HEAD RUN "[weights]\ngroup = 2\n", DSMC_ERANGE, "test:9", "group", "group of 2");
  refused(HEAD RUN "[weights]\nparticles = 150\n", DSMC_ERANGE, "test:9", "twice",
          "a cap below 2 N");
  refused(HEAD RUN "[weights]\ntail_from = 5\nsplit_to = 4\n", DSMC_ERANGE, "test:10", "split_to",
          "split_to below tail_from");
  refused(HEAD RUN "[weights]\nper_ln_c = 200\n", DSMC_ERANGE, "test:9", "the tail wants",
          "a tail that leaves the bulk no room");
  refused(HEAD RUN "[weights]\nper_ln_c = 5e400\n", DSMC_ESCENE, "test:9", "per_ln_c",
          "an overflowing value");
  refused(HEAD RUN "[weights]\nsplit_too = 5\n", DSMC_ESCENE, "test:9", "split_to",
          "a misspelt key (with its hint)");
  refused(HEAD RUN "[weight]\n", DSMC_ESCENE, "test:8", "weights", "a misspelt section");
}

static void combinations(void) {
  refused("[system]\ndim = 4\nparticles = 100\n[kernel maxwell]\n" RUN "[weights]\n",
          DSMC_ESCENE, "d = 4", NULL, "d = 4");
  refused(HEAD "[forcing nf]\ngamma = 0.1\ntheta = 2\n[run]\nduration = 1\ndt = 0.5\n[weights]\n",
          DSMC_ESCENE, "'nf'", "serves", "nf with theta = 2");
  refused(HEAD "[forcing gaussian]\n[forcing wn]\nD = 0.1\n[run]\nduration = 1\ndt = 0.5\n"
               "[weights]\n",
          DSMC_ESCENE, "one forcing", NULL, "two forcings");
  refused(HEAD "[forcing gaussian]\n[run]\nduration = 1\ndt = 0.5\nflows = split\n[weights]\n",
          DSMC_ESCENE, "flows = split", NULL, "run.flows = split");
}

static void calls(void) {
  dsmc_sim *sim = test_sim(HEAD GAUSS "[weights]\n");
  double v[200], log_scale;
  int st = dsmc_sim_velocities(sim, v, 200);
  tap_ok(st == DSMC_EINVAL && strstr(dsmc_sim_errmsg(sim), "dsmc_sim_weighted_particles"),
         "dsmc_sim_velocities refuses a weighted sim: %s", dsmc_sim_errmsg(sim));
  st = dsmc_sim_velocities_internal(sim, v, 200, &log_scale);
  tap_ok(st == DSMC_EINVAL, "dsmc_sim_velocities_internal refuses it");
  st = dsmc_sim_set_velocities(sim, v, 100);
  tap_ok(st == DSMC_EINVAL, "dsmc_sim_set_velocities refuses it");
  dsmc_weights_info wi;
  size_t n = 0;
  double c[100], w[100], sum = 0;
  st = dsmc_sim_weights_info(sim, &wi) || dsmc_sim_weighted_particles(sim, c, w, 100, &n);
  for (size_t i = 0; i < n && i < 100; i++) sum += w[i];
  tap_ok(!st && wi.particles == 100 && wi.cap == 400 && n == 100 && fabs(sum - 1) < 1e-12,
         "an empty [weights] turns the mode on: %zu particles, cap %zu (default 4 N), weights "
         "sum to %.15g",
         wi.particles, wi.cap, sum);
  dsmc_sim_free(sim);
  sim = test_sim(HEAD GAUSS);
  tap_ok(dsmc_sim_weights_info(sim, &wi) == DSMC_EINVAL, "a plain sim has no weights info");
  dsmc_sim_free(sim);
}

static void effective_scene(void) {
  dsmc_scene *sc;
  char *text = NULL, *again = NULL;
  dsmc_scene_new(&sc);
  int st = dsmc_scene_load_string(sc, HEAD GAUSS "[weights]\nparticles = 4000\nper_ln_c = 250\n", "test");
  if (!st) st = dsmc_scene_set_override(sc, "weights.split_to=300");
  if (!st) st = dsmc_scene_validate(sc);
  if (!st) st = dsmc_scene_format(sc, &text);
  dsmc_scene_free(sc);
  dsmc_scene_new(&sc);
  if (!st) st = dsmc_scene_load_string(sc, text, "effective");
  if (!st) st = dsmc_scene_validate(sc);
  if (!st) st = dsmc_scene_format(sc, &again);
  tap_ok(!st && strstr(text, "[weights]\nparticles = 4000\nper_ln_c = 250\n") &&
             strstr(text, "split_to = 300\n") && !strcmp(text, again),
         "the effective scene carries [weights] with the override and reads back the same");
  dsmc_scene_free(sc);
  free(text);
  free(again);
  dsmc_scene_new(&sc);
  st = dsmc_scene_load_string(sc, HEAD GAUSS, "test");
  if (!st) st = dsmc_scene_validate(sc);
  if (!st) st = dsmc_scene_format(sc, &text);
  tap_ok(!st && !strstr(text, "weights"), "a scene without [weights] formats without it");
  dsmc_scene_free(sc);
  free(text);
}

int main(void) {
  keys();
  combinations();
  calls();
  effective_scene();
  return tap_done();
}
