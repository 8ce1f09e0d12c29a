/* Helpers shared by the test programs: build a scene from text, make a sim. */
#ifndef DSMC_TESTUTIL_H
#define DSMC_TESTUTIL_H
#include <dsmc.h>
#include <stdio.h>
#include <stdlib.h>
#include <unistd.h>

/* Scene from text; aborts the test program (not the library) on failure. */
static inline dsmc_sim *test_sim(const char *text) {
  dsmc_scene *sc;
  dsmc_sim *sim = NULL;
  if (dsmc_scene_new(&sc) || dsmc_scene_load_string(sc, text, "test") ||
      dsmc_sim_create(sc, &sim)) {
    printf("Bail out! scene failed: %s\n", dsmc_scene_errmsg(sc));
    exit(1);
  }
  dsmc_scene_free(sc);
  return sim;
}

/* Status and message of loading + validating + creating from text. */
static inline int test_scene_error(const char *text, char *msg, size_t len) {
  dsmc_scene *sc;
  dsmc_sim *sim = NULL;
  dsmc_scene_new(&sc);
  int st = dsmc_scene_load_string(sc, text, "test");
  if (!st) st = dsmc_scene_validate(sc);
  if (!st) st = dsmc_sim_create(sc, &sim);
  snprintf(msg, len, "%s", dsmc_scene_errmsg(sc));
  dsmc_sim_free(sim);
  dsmc_scene_free(sc);
  return st;
}
/* Removes the files dsmc_sim_run writes, then the folder. */
static inline void test_rm_run(const char *dir) {
  char p[4300];
  snprintf(p, sizeof p, "%s/timeseries.tsv", dir);
  unlink(p);
  snprintf(p, sizeof p, "%s/histogram.tsv", dir);
  unlink(p);
  snprintf(p, sizeof p, "%s/scene.ini", dir);
  unlink(p);
  snprintf(p, sizeof p, "%s/run.tsv", dir);
  unlink(p);
  rmdir(dir);
}
#endif
