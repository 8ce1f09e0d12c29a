/* Forced against free: accepted collisions per CPU second (user + sys of
 * this process, start-up and warm-up excluded) of a scene and of its
 * free-cooling twin (the same scene without its [forcing] sections and dt).
 *   usage: bench-forced SCENE [free] [collisions_per_particle] [observe_every]
 * Runs `observe_every` collisions per particle per step (default 1) and
 * reads <c^4> after each step, as `dsmc run` does once per observation.
 * Prints one TSV row: scene, mode, N, M collisions / CPU s, acceptance,
 * touches and flushes of the lazy flow per collision, CPU s. */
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

/* The scene's text, without its [forcing ...] sections when `free`. */
static char *scene_text(const char *path, int free_twin) {
  FILE *f = fopen(path, "r");
  if (!f) return NULL;
  size_t cap = 1 << 16, len = 0;
  char *out = malloc(cap), line[4096];
  int skip = 0;
  while (out && fgets(line, sizeof line, f)) {
    const char *p = line + strspn(line, " \t");
    if (*p == '[') skip = free_twin && strncmp(p, "[forcing", 8) == 0;
    /* free cooling takes no time step: drop run.dt too */
    if (skip || (free_twin && strncmp(p, "dt", 2) == 0 && strchr(" \t=", p[2]))) continue;
    size_t l = strlen(line);
    if (len + l + 1 > cap) break;
    memcpy(out + len, line, l + 1);
    len += l;
  }
  fclose(f);
  return out;
}

int main(int argc, char **argv) {
  if (argc < 2) {
    fprintf(stderr, "usage: bench-forced SCENE [free] [collisions_per_particle] [observe_every]\n");
    return 2;
  }
  int free_twin = argc > 2 && strcmp(argv[2], "free") == 0;
  double cpp = argc > 3 ? atof(argv[3]) : 100, every = argc > 4 ? atof(argv[4]) : 1;
  char *text = scene_text(argv[1], free_twin);
  dsmc_scene *sc;
  dsmc_sim *sim;
  dsmc_scene_new(&sc);
  if (!text || dsmc_scene_load_string(sc, text, argv[1]) || dsmc_sim_create(sc, &sim)) {
    fprintf(stderr, "bench-forced: %s: %s\n", argv[1], text ? dsmc_scene_errmsg(sc) : "unreadable");
    return 1;
  }
  free(text);
  dsmc_scene_free(sc);
  if (dsmc_sim_step_collisions(sim, 2)) { /* warm-up */
    fprintf(stderr, "bench-forced: %s\n", dsmc_sim_errmsg(sim));
    return 1;
  }
  dsmc_state s0, s1;
  dsmc_work w0, w1;
  dsmc_sim_state(sim, &s0);
  dsmc_sim_work(sim, &w0);
  double t0 = cpu_now(), c4 = 0, four = 4;
  for (double done = 0; done < cpp - 1e-9; done += every) {
    if (dsmc_sim_step_collisions(sim, every) || dsmc_sim_moments(sim, &four, 1, &c4)) {
      fprintf(stderr, "bench-forced: %s\n", dsmc_sim_errmsg(sim));
      return 1;
    }
  }
  double el = cpu_now() - t0;
  dsmc_sim_state(sim, &s1);
  dsmc_sim_work(sim, &w1);
  double acc = s1.accepted - s0.accepted, cand = s1.candidates - s0.candidates;
  const char *base = strrchr(argv[1], '/');
  printf("%s\t%s\t%zu\t%.3f\t%.4f\t%.3f\t%.4f\t%llu\t%.3f\n", base ? base + 1 : argv[1],
         free_twin ? "free" : "forced", s1.particles, acc / el / 1e6, acc / cand,
         (double)(w1.flow_touches - w0.flow_touches) / acc,
         (double)(w1.flow_flushes - w0.flow_flushes) * s1.particles / 2 / acc,
         (unsigned long long)(w1.over_bound - w0.over_bound), el);
  dsmc_sim_free(sim);
  return 0;
}
