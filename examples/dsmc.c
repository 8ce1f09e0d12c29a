/* dsmc: the command-line driver.
 *   dsmc run SCENE [-o OUTDIR] [SECTION.KEY=VALUE ...]
 *   dsmc check SCENE [SECTION.KEY=VALUE ...]   parse and validate only
 *   dsmc theory SCENE [SECTION.KEY=VALUE ...]  the seed's predictions for it
 *   dsmc ensemble SCENE -o DIR [...]           replicas and sweeps (dsmc-ensemble.c)
 *   dsmc plugins                               list plugins and parameters
 *   dsmc help PLUGIN                           one plugin's parameters
 * The built-in plugins are preloaded, so the driver works uninstalled. */
#include <dsmc.h>
#include <ltdl.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include <unistd.h>

#include "dsmc-ensemble-cmd.h"
#include "dsmc-theory-cmd.h"

static void usage(FILE *out) {
  fprintf(out,
          "usage: dsmc run SCENE [-o OUTDIR] [SECTION.KEY=VALUE ...]\n"
          "       dsmc check SCENE [SECTION.KEY=VALUE ...]\n"
          "       dsmc theory SCENE [SECTION.KEY=VALUE ...]\n"
          "       dsmc ensemble SCENE -o DIR [--replicas R] [--sweep KEY=LIST ...]\n"
          "       dsmc plugins\n"
          "       dsmc help PLUGIN\n"
          "Scene keys are documented in doc/scene.md; overrides use SECTION.KEY=VALUE,\n"
          "e.g. system.particles=1000 kernel.alpha=0.5 wn.D=2.\n");
}

typedef struct progress_ctx {
  int tty;
  time_t start;
} progress_ctx;

/* Percent, rate and time left on a terminal; nothing otherwise. */
static void progress(double fraction, const dsmc_state *st, void *user_data) {
  progress_ctx *p = user_data;
  if (!p->tty) return;
  double el = difftime(time(NULL), p->start);
  double left = fraction > 0 ? el * (1 - fraction) / fraction : 0;
  fprintf(stderr, "\r%5.1f%%  %.3g collisions/s  %.0f s left   ", 100 * fraction,
          el > 0 ? st->accepted / el : 0.0, left);
  if (fraction >= 1) fputc('\n', stderr);
  fflush(stderr);
}

/* Loads SCENE and applies the overrides; prints the error and returns NULL on failure. */
static dsmc_scene *load_scene(const char *path, int argc, char **argv, const char **outdir) {
  dsmc_scene *sc;
  if (dsmc_scene_new(&sc)) {
    fprintf(stderr, "dsmc: out of memory\n");
    return NULL;
  }
  int st = dsmc_scene_load_file(sc, path);
  for (int k = 0; !st && k < argc; k++) {
    if (!strcmp(argv[k], "-o") && outdir) {
      if (k + 1 >= argc) {
        fprintf(stderr, "dsmc: -o needs a folder\n");
        dsmc_scene_free(sc);
        return NULL;
      }
      *outdir = argv[++k];
    } else
      st = dsmc_scene_set_override(sc, argv[k]);
  }
  if (!st) st = dsmc_scene_validate(sc);
  if (st) {
    fprintf(stderr, "dsmc: %s\n", dsmc_scene_errmsg(sc));
    dsmc_scene_free(sc);
    return NULL;
  }
  return sc;
}

static int cmd_run(const char *path, int argc, char **argv) {
  const char *outdir = "dsmc-out";
  dsmc_scene *sc = load_scene(path, argc, argv, &outdir);
  if (!sc) return 2;
  dsmc_sim *sim;
  int st = dsmc_sim_create(sc, &sim);
  if (st) {
    fprintf(stderr, "dsmc: %s\n", dsmc_scene_errmsg(sc));
    dsmc_scene_free(sc);
    return 1;
  }
  char predicted[256];
  if (dsmc_theory_stability_line(sc, predicted, sizeof predicted)) predicted[0] = 0;
  dsmc_scene_free(sc);
  progress_ctx pc = {.tty = isatty(2), .start = time(NULL)};
  st = dsmc_sim_run(sim, outdir, progress, &pc);
  if (st) {
    if (pc.tty) fputc('\n', stderr);
    fprintf(stderr, "dsmc: %s: %s\n", path, dsmc_sim_errmsg(sim));
  } else {
    dsmc_state s;
    dsmc_sim_state(sim, &s);
    printf("%s: %.6g collisions per particle, t = %.6g, T = %.6g, %.3g accepted of %.3g "
           "candidates; output in %s/\n",
           path, s.collisions, s.time, s.temperature, s.accepted, s.candidates, outdir);
  }
  /* the monitor keeps its history after a failed step: report it either way */
  dsmc_stability sb;
  char sbuf[256];
  FILE *report = st ? stderr : stdout;
  if (!dsmc_sim_stability(sim, &sb))
    fprintf(report, "stability: %s\n", dsmc_stability_format(&sb, sbuf, sizeof sbuf));
  if (predicted[0]) fprintf(report, "predicted: %s\n", predicted);
  dsmc_sim_free(sim);
  return st ? 1 : 0;
}

int main(int argc, char **argv) {
  LTDL_SET_PRELOADED_SYMBOLS();
  dsmc_plugins_preload(lt_preloaded_symbols);
  if (dsmc_version_check() != 0) {
    fprintf(stderr, "dsmc: built for libdsmc %s but runs with %s\n", DSMC_VERSION_STRING,
            dsmc_version_string());
    return 2;
  }
  if (argc < 2 || !strcmp(argv[1], "-h") || !strcmp(argv[1], "--help")) {
    usage(argc < 2 ? stderr : stdout);
    return argc < 2 ? 2 : 0;
  }
  const char *cmd = argv[1];
  if (!strcmp(cmd, "ensemble")) return dsmc_ensemble_command(argc - 2, argv + 2);
  if (!strcmp(cmd, "plugins")) return dsmc_plugins_list(stdout) ? 1 : 0;
  if (!strcmp(cmd, "help")) {
    char err[512];
    if (argc < 3) {
      usage(stderr);
      return 2;
    }
    if (dsmc_plugin_help(argv[2], stdout, err, sizeof err)) {
      fprintf(stderr, "dsmc: %s\n", err);
      return 1;
    }
    return 0;
  }
  if (argc < 3) {
    usage(stderr);
    return 2;
  }
  if (!strcmp(cmd, "run")) return cmd_run(argv[2], argc - 3, argv + 3);
  if (!strcmp(cmd, "check") || !strcmp(cmd, "theory")) {
    dsmc_scene *sc = load_scene(argv[2], argc - 3, argv + 3, NULL);
    if (!sc) return 2;
    int st = 0;
    if (!strcmp(cmd, "theory")) st = dsmc_theory_command(sc, stdout);
    else printf("%s: scene is valid\n", argv[2]);
    dsmc_scene_free(sc);
    return st ? 1 : 0;
  }
  fprintf(stderr, "dsmc: unknown command '%s'\n", cmd);
  usage(stderr);
  return 2;
}
