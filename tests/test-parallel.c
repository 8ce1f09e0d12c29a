/* One sim on several threads: [system] threads and dsmc_sim_set_threads.
 * - A bad count in a scene (negative, a fraction, a word) is a scene error
 *   naming test:LINE; 0 means every core, which is at least 1; a count is
 *   read back; dsmc_sim_set_threads refuses -1 with a message; the
 *   effective scene has no threads line (scene.ini does not depend on it). */
#include <dsmc.h>
#include <string.h>

#include "tap.h"
#include "testutil.h"

#define HEAD "[system]\ndim = 3\nparticles = 2000\nseed = 5\n"

static void scene_errors(void) {
  static const char *const bad[] = {"-1", "1.5", "two"};
  for (int k = 0; k < 3; k++) {
    char text[256], msg[512];
    snprintf(text, sizeof text, HEAD "threads = %s\n[kernel hard]\nalpha = 0.9\n", bad[k]);
    int st = test_scene_error(text, msg, sizeof msg);
    tap_ok(st != 0 && strstr(msg, "test:5") && strstr(msg, "threads"),
           "threads = %s: a scene error at test:5 (%d: %s)", bad[k], st, msg);
  }
}

static void counts(void) {
  dsmc_sim *sim = test_sim(HEAD "threads = 0\n[kernel hard]\nalpha = 0.9\n");
  int all = dsmc_sim_threads(sim);
  tap_ok(all >= 1, "threads = 0: every core (%d)", all);
  tap_ok(dsmc_sim_set_threads(sim, 3) == 0 && dsmc_sim_threads(sim) == 3,
         "set_threads(3) reads back 3 (above the cores is allowed)");
  int st = dsmc_sim_set_threads(sim, -1);
  tap_ok(st == DSMC_EINVAL && strstr(dsmc_sim_errmsg(sim), "threads = -1") &&
             dsmc_sim_threads(sim) == 3,
         "set_threads(-1): DSMC_EINVAL, the count kept (%s)", dsmc_sim_errmsg(sim));
  dsmc_sim_free(sim);
  dsmc_scene *sc;
  char *text = NULL;
  dsmc_scene_new(&sc);
  dsmc_scene_load_string(sc, HEAD "threads = 2\n[kernel hard]\nalpha = 0.9\n", "test");
  st = dsmc_scene_validate(sc);
  if (!st) st = dsmc_scene_format(sc, &text);
  tap_ok(!st && text && !strstr(text, "threads"), "the effective scene has no threads line");
  free(text);
  dsmc_scene_free(sc);
}

int main(void) {
  scene_errors();
  counts();
  return tap_done();
}
