/* What the cores of this machine give on the loop's memory pattern alone:
 * T threads each update random pairs of 3-double rows (read both, write
 * both, rows fetched 32 pairs ahead), either all in one array of N rows,
 * as one sim's threads do, or each in an array of its own.  Where the
 * shared array gives no speed-up, the cores' caches pass the rows between
 * them at the cost of the work saved, and no exact scheme over one
 * velocity array can do better (doc/results.md, "One sim on several
 * threads").
 *   bench-shared-rows N T shared|private [PAIRS]
 * prints: N T mode wall_ns_per_pair */
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#ifdef _OPENMP
#include <omp.h>
#endif

static double wall(void) {
  struct timespec ts;
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return ts.tv_sec + 1e-9 * ts.tv_nsec;
}

static uint64_t xorshift(uint64_t *s) {
  uint64_t x = *s;
  x ^= x << 13;
  x ^= x >> 7;
  x ^= x << 17;
  return *s = x;
}

/* `pairs` random pair updates on rows v[0 .. n) from the stream seeded s. */
static void update_pairs(double *v, size_t n, long pairs, uint64_t s) {
  enum { AHEAD = 32 };
  uint32_t ri[AHEAD], rj[AHEAD];
  for (int k = 0; k < AHEAD; k++) {
    ri[k] = (uint32_t)(xorshift(&s) % n);
    rj[k] = (uint32_t)(xorshift(&s) % n);
  }
  for (long c = 0; c < pairs; c++) {
    int slot = (int)(c % AHEAD);
    double *a = v + 3 * (size_t)ri[slot], *b = v + 3 * (size_t)rj[slot];
    ri[slot] = (uint32_t)(xorshift(&s) % n);
    rj[slot] = (uint32_t)(xorshift(&s) % n);
    __builtin_prefetch(v + 3 * (size_t)ri[slot], 1);
    __builtin_prefetch(v + 3 * (size_t)rj[slot], 1);
    for (int k = 0; k < 3; k++) {
      double d = 0.25 * (a[k] - b[k]);
      a[k] -= d;
      b[k] += d;
    }
  }
}

int main(int argc, char **argv) {
  if (argc < 4 || (strcmp(argv[3], "shared") && strcmp(argv[3], "private"))) {
    fprintf(stderr, "usage: bench-shared-rows N T shared|private [PAIRS]\n");
    return 2;
  }
  size_t n = (size_t)atof(argv[1]);
  int T = atoi(argv[2]), priv = !strcmp(argv[3], "private");
  long pairs = argc > 4 ? (long)atof(argv[4]) : 20000000L;
  if (n < 2 || T < 1 || pairs < 1) return 2;
  size_t arrays = priv ? (size_t)T : 1;
  double *v = malloc(3 * n * arrays * sizeof *v);
  if (!v) return 1;
  for (size_t i = 0; i < 3 * n * arrays; i++) v[i] = 1e-9 * (double)i;
  double t0 = wall();
#pragma omp parallel num_threads(T)
  {
    int th = 0;
#ifdef _OPENMP
    th = omp_get_thread_num();
#endif
    update_pairs(v + (priv ? 3 * n * (size_t)th : 0), n, pairs / T, 12345u + 777u * (uint64_t)th);
  }
  printf("%.3g\t%d\t%s\t%.2f\n", (double)n, T, argv[3], 1e9 * (wall() - t0) / (double)pairs);
  free(v);
  return 0;
}
