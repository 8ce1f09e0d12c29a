/* Speed of the collision kernels: accepted collisions per second and ns per
 * candidate, for each kernel, d = 2 and 3, N = 1e3 ... 1e7 (one core).
 *   usage: bench-kernels [max_N] [alpha] [kernel]   (run with `make bench`)
 * Elastic by default, so the state is stationary (Maxwellian) throughout. */
#include <dsmc.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

static double now(void) {
  struct timespec ts;
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return ts.tv_sec + 1e-9 * ts.tv_nsec;
}

static int bench(const char *kernel, const char *params, int d, double n, double alpha) {
  dsmc_scene *sc;
  dsmc_sim *sim;
  char section[64], buf[64];
  dsmc_scene_new(&sc);
  snprintf(section, sizeof section, "kernel %s", kernel);
  snprintf(buf, sizeof buf, "%d", d);
  dsmc_scene_set(sc, "system", "dim", buf);
  snprintf(buf, sizeof buf, "%.0f", n);
  dsmc_scene_set(sc, "system", "particles", buf);
  snprintf(buf, sizeof buf, "%g", alpha);
  dsmc_scene_set(sc, section, "alpha", buf);
  if (params[0]) {
    char key[32], val[32];
    sscanf(params, "%31[^=]=%31s", key, val);
    dsmc_scene_set(sc, section, key, val);
  }
  dsmc_scene_set(sc, "run", "collisions", "1");
  if (dsmc_sim_create(sc, &sim)) {
    fprintf(stderr, "bench: %s\n", dsmc_scene_errmsg(sc));
    dsmc_scene_free(sc);
    return 1;
  }
  dsmc_scene_free(sc);
  dsmc_sim_step_collisions(sim, 0.5); /* warm up caches and the majorant */
  /* about 2e7 collisions, at least 2 per particle */
  double cpp = 4e7 / n;
  if (cpp < 2) cpp = 2;
  dsmc_state s0, s1;
  dsmc_sim_state(sim, &s0);
  double t0 = now();
  int st = dsmc_sim_step_collisions(sim, cpp);
  double el = now() - t0;
  dsmc_sim_state(sim, &s1);
  double acc = s1.accepted - s0.accepted, cand = s1.candidates - s0.candidates;
  if (st) fprintf(stderr, "bench: %s\n", dsmc_sim_errmsg(sim));
  printf("%-8s\t%s\t%d\t%.0e\t%.3g\t%.2f\t%.3f\t%.1f\n", kernel, params[0] ? params : "-", d, n,
         acc / el / 1e6, cand / el / 1e6 > 0 ? 1e9 * el / cand : 0, acc / cand, el);
  fflush(stdout);
  dsmc_sim_free(sim);
  return st;
}

int main(int argc, char **argv) {
  double max_n = argc > 1 ? atof(argv[1]) : 1e7;
  double alpha = argc > 2 ? atof(argv[2]) : 1.0;
  const char *only = argc > 3 ? argv[3] : NULL;
  printf("kernel\tparams\td\tN\tMcoll_per_s\tns_per_candidate\tacceptance\tseconds\n");
  const char *kernels[][2] = {{"hard", ""}, {"maxwell", ""}, {"maxwell", "sigma=1"},
                              {"soft", "nu=0.5"}, {"custom", "nu=2"}};
  for (size_t k = 0; k < sizeof kernels / sizeof *kernels; k++)
    for (int d = 2; d <= 3; d++) {
      if (only && strcmp(only, kernels[k][0]) != 0) continue;
      for (double n = 1e3; n <= max_n * 1.01; n *= 10)
        bench(kernels[k][0], kernels[k][1], d, n, alpha);
    }
  return 0;
}
