/* One sim on T threads: wall and CPU time of its collisions, and the
 * fraction of candidates its blocks deferred to the ordered wave (the
 * conflict rate); and that fraction for any T by simulating the schedule
 * alone (the pairs are uniform and independent of the velocities, so the
 * schedule of a block does not depend on the gas).
 *   bench-threads run KERNEL DIM N COLLISIONS_PER_PARTICLE T [key=value ...]
 *   bench-threads schedule N T [BLOCKS]
 * run prints: kernel dim N T wall_s cpu_s Mcoll/wall_s Mcoll/cpu_s deferred/candidates */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "collide/collide-block.h"
#include "core/core.h"
#include "sim/sim.h"

static double clock_of(clockid_t id) {
  struct timespec ts;
  clock_gettime(id, &ts);
  return ts.tv_sec + 1e-9 * ts.tv_nsec;
}

static int run(int argc, char **argv) {
  char section[64], num[64];
  dsmc_scene *sc;
  dsmc_sim *sim;
  if (dsmc_scene_new(&sc)) return 1;
  snprintf(section, sizeof section, "kernel %s", argv[2]);
  dsmc_scene_set(sc, "system", "dim", argv[3]);
  snprintf(num, sizeof num, "%.0f", atof(argv[4]));
  dsmc_scene_set(sc, "system", "particles", num);
  dsmc_scene_set(sc, "system", "threads", argv[6]);
  dsmc_scene_set(sc, section, "alpha", "1");
  for (int k = 7; k < argc; k++) {
    char key[32], val[32];
    if (sscanf(argv[k], "%31[^=]=%31s", key, val) != 2) return 2;
    dsmc_scene_set(sc, section, key, val);
  }
  if (dsmc_sim_create(sc, &sim)) {
    fprintf(stderr, "bench-threads: %s\n", dsmc_scene_errmsg(sc));
    return 1;
  }
  dsmc_scene_free(sc);
  dsmc_sim_step_collisions(sim, 0.5); /* warm-up: caches, scratch, thread pool */
  dsmc_state s0, s1;
  dsmc_sim_state(sim, &s0);
  uint64_t cand0 = sim->blocks.cand, def0 = sim->blocks.deferred;
  double w0 = clock_of(CLOCK_MONOTONIC), c0 = clock_of(CLOCK_PROCESS_CPUTIME_ID);
  int st = dsmc_sim_step_collisions(sim, atof(argv[5]));
  double wall = clock_of(CLOCK_MONOTONIC) - w0, cpu = clock_of(CLOCK_PROCESS_CPUTIME_ID) - c0;
  dsmc_sim_state(sim, &s1);
  double acc = s1.accepted - s0.accepted, cand = (double)(sim->blocks.cand - cand0);
  printf("%s\t%s\t%.3g\t%d\t%.4f\t%.4f\t%.4g\t%.4g\t%.4f\n", argv[2], argv[3], atof(argv[4]),
         dsmc_sim_threads(sim), wall, cpu, acc / wall / 1e6, acc / cpu / 1e6,
         cand > 0 ? (double)(sim->blocks.deferred - def0) / cand : 0);
  dsmc_sim_free(sim);
  return st ? 1 : 0;
}

/* The schedule of collide-blocks.c on uniform random pairs: the ranges of
 * dsmc__block_range; a candidate of range th > 0 on a particle an earlier
 * range touches, or a deferred candidate of its own range touched, is
 * deferred and marks both its particles.  mark[p]: the last block and
 * range (block * T + th + 1) that touched p, or that p is marked for
 * range th (owner[p] == th + 1, same block). */
static int schedule(size_t n, int T, int blocks) {
  gsl_rng *r = dsmc_rng_stream(7, 0);
  uint64_t B = dsmc__block_size(n, T), deferred = 0, total = 0, nq = B / DSMC_CHUNK;
  uint32_t *ci = malloc(B * sizeof *ci), *cj = malloc(B * sizeof *cj);
  uint64_t *seen = calloc(n, sizeof *seen); /* block + 1 in which an earlier range touched p */
  uint64_t *own = calloc(n, sizeof *own);   /* (block + 1) * T + th: p marked in range th */
  if (!r || !ci || !cj || !seen || !own) return 1;
  for (int b = 0; b < blocks; b++) {
    for (uint64_t c = 0; c < B; c++) {
      size_t i = dsmc_rng_index(r, n), j = dsmc_rng_index(r, n - 1);
      ci[c] = (uint32_t)i;
      cj[c] = (uint32_t)(j + (j >= i));
    }
    for (int th = 0; th < T; th++) {
      uint64_t lo, hi, tag = ((uint64_t)b + 1) * (uint64_t)T + (uint64_t)th;
      dsmc__block_range(nq, (uint64_t)T, (uint64_t)th, &lo, &hi);
      for (uint64_t c = lo * DSMC_CHUNK; c < hi * DSMC_CHUNK; c++) {
        uint32_t i = ci[c], j = cj[c];
        if (seen[i] == (uint64_t)b + 1 || seen[j] == (uint64_t)b + 1 || own[i] == tag ||
            own[j] == tag) {
          deferred++;
          own[i] = own[j] = tag;
        }
      }
      for (uint64_t c = lo * DSMC_CHUNK; c < hi * DSMC_CHUNK; c++) /* for the later ranges */
        seen[ci[c]] = seen[cj[c]] = (uint64_t)b + 1;
    }
    total += B;
  }
  printf("%.3g\t%d\t%llu\t%.4f\n", (double)n, T, (unsigned long long)B,
         (double)deferred / (double)total);
  free(ci);
  free(cj);
  free(seen);
  free(own);
  gsl_rng_free(r);
  return 0;
}

int main(int argc, char **argv) {
  if (argc >= 7 && !strcmp(argv[1], "run")) return run(argc, argv);
  if (argc >= 4 && !strcmp(argv[1], "schedule"))
    return schedule((size_t)atof(argv[2]), atoi(argv[3]), argc > 4 ? atoi(argv[4]) : 20);
  fprintf(stderr, "usage: bench-threads run KERNEL DIM N COLLISIONS_PER_PARTICLE T [key=value ...]\n"
                  "       bench-threads schedule N T [BLOCKS]\n");
  return 2;
}
