/* One free-cooling case, timed in CPU time (user + sys of this process):
 * accepted collisions per CPU second, CPU ns per collision, acceptance, and
 * the cost per unit of physical time.  Only the public API, so the same
 * source builds against an older library for A/B comparisons.
 *   usage: bench-pairsel KERNEL DIM N COLLISIONS_PER_PARTICLE [key=value ...]
 * e.g. bench-pairsel custom 2 1e4 20 nu=-2 gcut=0.01 */
#include <dsmc.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

static double cpu_now(void) {
  struct timespec ts;
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
  return ts.tv_sec + 1e-9 * ts.tv_nsec;
}

int main(int argc, char **argv) {
  if (argc < 5) {
    fprintf(stderr, "usage: bench-pairsel KERNEL DIM N COLLISIONS_PER_PARTICLE [key=value ...]\n");
    return 2;
  }
  char section[64], num[64];
  dsmc_scene *sc;
  dsmc_sim *sim;
  if (dsmc_scene_new(&sc)) return 1;
  snprintf(section, sizeof section, "kernel %s", argv[1]);
  dsmc_scene_set(sc, "system", "dim", argv[2]);
  snprintf(num, sizeof num, "%.0f", atof(argv[3]));
  dsmc_scene_set(sc, "system", "particles", num);
  dsmc_scene_set(sc, section, "alpha", "1");
  for (int k = 5; k < argc; k++) {
    char key[32], val[32];
    if (sscanf(argv[k], "%31[^=]=%31s", key, val) != 2) {
      fprintf(stderr, "bench-pairsel: '%s' is not key=value\n", argv[k]);
      return 2;
    }
    dsmc_scene_set(sc, section, key, val);
  }
  dsmc_scene_set(sc, "run", "collisions", "1");
  if (dsmc_sim_create(sc, &sim)) {
    fprintf(stderr, "bench-pairsel: %s\n", dsmc_scene_errmsg(sc));
    return 1;
  }
  dsmc_scene_free(sc);
  dsmc_sim_step_collisions(sim, 0.5); /* warm-up: caches, structures */
  dsmc_state s0, s1;
  dsmc_sim_state(sim, &s0);
  double t0 = cpu_now();
  int st = dsmc_sim_step_collisions(sim, atof(argv[4]));
  double cpu = cpu_now() - t0;
  dsmc_sim_state(sim, &s1);
  if (st) fprintf(stderr, "bench-pairsel: %s\n", dsmc_sim_errmsg(sim));
  double acc = s1.accepted - s0.accepted, cand = s1.candidates - s0.candidates;
  /* cost per unit physical time, in units of the thermal time 1/v0 (elastic: v0 = 1) */
  double dt = s1.time - s0.time;
  printf("%s\t%s\t%s\t%.3g\t%.4g\t%.4g\t%.4g\t%.4f\t%.4g\n", argv[1], argc > 5 ? argv[5] : "-",
         argv[2], atof(argv[3]), acc / cpu / 1e6, 1e9 * cpu / acc, cand > 0 ? acc / cand : 0, cpu,
         dt > 0 ? cpu / dt : 0);
  dsmc_sim_free(sim);
  return st ? 1 : 0;
}
