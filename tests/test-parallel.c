/* One sim on several threads: [system] threads and dsmc_sim_set_threads.
 * - Same bytes for any count: hard spheres (d = 3), Maxwell molecules
 *   (sigma = 0 and 1), power laws nu = 0.5 (d = 2), nu = -1 (d = 3, the
 *   uniform loop) and nu = 1, sigma = 2 in d = 4, N = 20000, stepped 3
 *   collisions per particle in three steps on T = 1, 2, 3 and 8 threads:
 *   internal velocities, log scale, state and work counters identical to
 *   T = 1's; for T > 1 the blocks ran (candidates in blocks > 0) and some
 *   candidates were deferred to the ordered wave.
 * - A run with moments, a2, pair moments (1e5 pairs: two drawn sets), the
 *   histogram and checkpoints: timeseries.tsv, histogram.tsv, scene.ini and
 *   a snapshot after it are the same bytes for T = 1, 2, 3, 8 (the
 *   observation passes sum fixed blocks in a fixed order).
 * - A bad count in a scene (negative, a fraction, a word) is a scene error
 *   naming test:LINE; 0 means every core, which is at least 1; a count is
 *   read back; dsmc_sim_set_threads refuses -1 with a message; the
 *   effective scene has no threads line (scene.ini does not depend on it)
 *   and says numbers = counter, which threads selects; a sim on sequential
 *   numbers refuses two threads and runs a different sample path. */
#include <dsmc.h>
#include <string.h>

#include "sim/sim.h"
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
  tap_ok(!st && text && !strstr(text, "threads") && strstr(text, "numbers = counter"),
         "the effective scene has no threads line, and numbers = counter");
  free(text);
  dsmc_scene_free(sc);
  sim = test_sim(HEAD "[kernel hard]\nalpha = 0.9\n");
  st = dsmc_sim_set_threads(sim, 2);
  tap_ok(st == DSMC_EINVAL && strstr(dsmc_sim_errmsg(sim), "numbers = sequential") &&
             dsmc_sim_threads(sim) == 1 && dsmc_sim_set_threads(sim, 1) == 0,
         "sequential numbers: set_threads(2) refused, 1 kept (%s)", dsmc_sim_errmsg(sim));
  dsmc_sim_free(sim);
}

/* The key selects the loop: the same seed on sequential and on counter
 * numbers gives two different (equally exact) sample paths. */
static void numbers_select_the_loop(void) {
  double *u[2];
  for (int k = 0; k < 2; k++) {
    dsmc_sim *sim = test_sim(k ? HEAD "numbers = counter\n[kernel hard]\nalpha = 0.9\n"
                               : HEAD "numbers = sequential\n[kernel hard]\nalpha = 0.9\n");
    u[k] = calloc(3 * 2000, sizeof(double));
    double ls;
    dsmc_sim_step_collisions(sim, 1);
    dsmc_sim_velocities_internal(sim, u[k], 3 * 2000, &ls);
    dsmc_sim_free(sim);
  }
  tap_ok(memcmp(u[0], u[1], 3 * 2000 * sizeof(double)) != 0,
         "numbers = sequential and counter: different sample paths of one seed");
  free(u[0]);
  free(u[1]);
}

static const char *const scenes[] = {
    "[kernel hard]\nalpha = 0.8\n",
    "[kernel maxwell]\nalpha = 0.5\n",
    "[kernel maxwell]\nalpha = 0.7\nsigma = 1\n",
    "[kernel custom]\nalpha = 0.9\nnu = 0.5\nsigma = 0\n",
    "[kernel custom]\nalpha = 0.9\nnu = -1\nsigma = 1\ngcut = 0.2\n",
    "[kernel custom]\nalpha = 0.6\nnu = 1\nsigma = 2\n"};
static const int dims[] = {3, 3, 2, 2, 3, 4};
#define NSCENES 6
#define NP 20000

typedef struct outcome {
  double *u, log_scale;
  dsmc_state st;
  dsmc_work w;
  uint64_t cand, deferred;
} outcome;

static outcome step_on(int scene, int threads) {
  char text[512];
  snprintf(text, sizeof text, "[system]\ndim = %d\nparticles = %d\nseed = 11\nnumbers = counter\n%s",
           dims[scene],
           NP, scenes[scene]);
  dsmc_sim *sim = test_sim(text);
  outcome o = {.u = calloc((size_t)NP * dims[scene], sizeof(double))};
  if (dsmc_sim_set_threads(sim, threads)) printf("# %s\n", dsmc_sim_errmsg(sim));
  for (int k = 0; k < 3; k++) dsmc_sim_step_collisions(sim, 1);
  dsmc_sim_velocities_internal(sim, o.u, (size_t)NP * dims[scene], &o.log_scale);
  dsmc_sim_state(sim, &o.st);
  dsmc_sim_work(sim, &o.w);
  o.cand = sim->blocks.cand;
  o.deferred = sim->blocks.deferred;
  dsmc_sim_free(sim);
  return o;
}

static void same_steps(void) {
  static const int counts[] = {2, 3, 8};
  for (int s = 0; s < NSCENES; s++) {
    outcome one = step_on(s, 1);
    for (int k = 0; k < 3; k++) {
      outcome o = step_on(s, counts[k]);
      size_t len = (size_t)NP * dims[s] * sizeof(double);
      tap_ok(!memcmp(o.u, one.u, len) && o.log_scale == one.log_scale &&
                 !memcmp(&o.st, &one.st, sizeof o.st) && !memcmp(&o.w, &one.w, sizeof o.w),
             "scene %d, T = %d: velocities, state, work the bytes of T = 1 (%.6g collisions)", s,
             counts[k], one.st.collisions);
      tap_ok(o.cand > 0 && o.deferred > 0 && one.cand == 0,
             "scene %d, T = %d: %llu candidates in blocks, %llu deferred", s, counts[k],
             (unsigned long long)o.cand, (unsigned long long)o.deferred);
      free(o.u);
    }
    free(one.u);
  }
}

/* The bytes of a file (malloc'd, *len), or NULL. */
static char *slurp(const char *path, size_t *len) {
  FILE *f = fopen(path, "rb");
  if (!f) return NULL;
  char *buf = malloc(1 << 24);
  *len = buf ? fread(buf, 1, 1 << 24, f) : 0;
  fclose(f);
  return buf;
}

static void same_runs(void) {
  static const char *const files[] = {"timeseries.tsv", "histogram.tsv", "scene.ini",
                                      "snapshot.dsmc"};
  static const int counts[] = {1, 2, 3, 8};
  char dir[4][64], path[4400];
  for (int k = 0; k < 4; k++) {
    snprintf(dir[k], sizeof dir[k], "test-parallel-run-%d-%d", counts[k], (int)getpid());
    dsmc_sim *sim = test_sim("[system]\ndim = 3\nparticles = 20000\nseed = 8\nnumbers = counter\n"
                             "[kernel hard]\nalpha = 0.8\n[run]\ncollisions = 4\n"
                             "checkpoint_every = 2\n[observe]\nevery = 1\na2 = yes\n"
                             "moments = 1 3\npair_moments = 1 3\npairs = 100000\n"
                             "histogram = yes\n");
    dsmc_sim_set_threads(sim, counts[k]);
    if (dsmc_sim_run(sim, dir[k], NULL, NULL)) printf("# %s\n", dsmc_sim_errmsg(sim));
    snprintf(path, sizeof path, "%s/snapshot.dsmc", dir[k]);
    if (dsmc_sim_snapshot(sim, path)) printf("# %s\n", dsmc_sim_errmsg(sim));
    dsmc_sim_free(sim);
  }
  for (int f = 0; f < 4; f++) {
    size_t len1 = 0, len = 0;
    snprintf(path, sizeof path, "%s/%s", dir[0], files[f]);
    char *one = slurp(path, &len1);
    for (int k = 1; k < 4; k++) {
      snprintf(path, sizeof path, "%s/%s", dir[k], files[f]);
      char *other = slurp(path, &len);
      tap_ok(one && other && len1 > 0 && len == len1 && !memcmp(one, other, len),
             "a run on %d threads: %s the bytes of T = 1's (%zu bytes)", counts[k], files[f],
             len1);
      free(other);
    }
    free(one);
  }
  for (int k = 0; k < 4; k++) {
    snprintf(path, sizeof path, "%s/snapshot.dsmc", dir[k]);
    unlink(path);
    test_rm_run(dir[k]);
  }
}

int main(void) {
  same_steps();
  same_runs();
  scene_errors();
  counts();
  numbers_select_the_loop();
  return tap_done();
}
