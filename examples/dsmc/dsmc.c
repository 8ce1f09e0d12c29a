/* dsmc: the command-line driver.
 *   dsmc run SCENE [-o OUTDIR] [--force] [--progress[=S]] [SECTION.KEY=VALUE ...]
 *   dsmc resume OUTDIR [--force] [--progress[=S]]   continue a run from its checkpoint
 *   dsmc check SCENE [SECTION.KEY=VALUE ...]   parse and validate only
 *   dsmc theory SCENE [SECTION.KEY=VALUE ...]  the seed's predictions for it
 *   dsmc ensemble SCENE -o DIR [...]           replicas and sweeps (dsmc-ensemble.c)
 *   dsmc plot OUTDIR [-o FILE.png]             the plot of a run (dsmc-plot.c, Python)
 *   dsmc plugins                               list plugins and parameters
 *   dsmc help PLUGIN                           one plugin's parameters
 *   dsmc --help | --version
 * Errors are one line on stderr, "dsmc: ...", with the reason; rc 2 for a
 * bad command line or scene, 1 for a failed run, 128 + signal when SIGINT or
 * SIGTERM stopped a run (its complete rows are kept; also for a run that
 * could make no progress, rc 1: DSMC_ESTALLED).  The built-in plugins
 * are preloaded, so the driver works uninstalled. */
#include <dsmc.h>
#include <ltdl.h>
#include <math.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include <unistd.h>

#include "dsmc-ensemble-cmd.h"
#include "dsmc-plot-cmd.h"
#include "dsmc-theory-cmd.h"

static void usage(FILE *out) {
  fprintf(out,
          "Usage: dsmc run SCENE [-o OUTDIR] [--force] [--progress[=S]] [SECTION.KEY=VALUE ...]\n"
          "       dsmc resume OUTDIR [--force] [--progress[=S]]\n"
          "       dsmc check SCENE [SECTION.KEY=VALUE ...]\n"
          "       dsmc theory SCENE [SECTION.KEY=VALUE ...]\n"
          "       dsmc ensemble SCENE -o DIR [--replicas R] [--sweep KEY=LIST ...]\n"
          "       dsmc plot OUTDIR [-o FILE.png]\n"
          "       dsmc plugins\n"
          "       dsmc help PLUGIN\n"
          "       dsmc --help | --version\n"
          "\n"
          "  run      simulate the scene; write timeseries.tsv, histogram.tsv, scene.ini\n"
          "           and run.tsv into OUTDIR (default dsmc-out); with\n"
          "           run.checkpoint_every=K also a checkpoint every K observations\n"
          "  resume   continue the run in OUTDIR from its checkpoint to the same files\n"
          "  check    parse and validate the scene, print its cost estimate\n"
          "  theory   the predictions for the scene's kernel and forcings\n"
          "  ensemble replicas and parameter sweeps of the scene (dsmc ensemble --help)\n"
          "  plot     f(c) of a run beside the Maxwellian and the theory's tail, f/f_M,\n"
          "           the local exponent and the time series, into OUTDIR/plot.png\n"
          "           (Python with matplotlib)\n"
          "  plugins  list the plugins found and their parameters\n"
          "  help     one plugin's parameters\n"
          "\n"
          "  -o, --output=OUTDIR  output folder (created if missing)\n"
          "  --force              run even if the cost estimate is over the limits\n"
          "                       (same as run.force = yes in the scene)\n"
          "  --progress[=S]       progress lines on stderr at most every S seconds\n"
          "                       (default 5), for logs that are not a terminal\n"
          "\n"
          "Overrides set scene keys after the file is read, e.g. system.particles=1000\n"
          "kernel.alpha=0.5 wn.D=2.  Scene keys, output columns and exit status: man dsmc\n"
          "(in a source tree: man doc/dsmc.1, doc/scene.md).\n");
}

/* The one-line error for a bad command line, rc 2. */
static int usage_error(const char *fmt, const char *arg) {
  fprintf(stderr, "dsmc: ");
  fprintf(stderr, fmt, arg);
  fprintf(stderr, "; try 'dsmc --help'\n");
  return 2;
}

/* ---- progress ---- */
typedef struct progress_ctx {
  int tty;
  double every;             /* --progress: seconds between lines when not a tty (0: none) */
  unsigned long calls;      /* observations made */
  double start, last_print; /* monotonic seconds */
  double last_time, last_fraction, last_accepted;
  double rate, speed;       /* smoothed: fraction per second, collisions per second */
} progress_ctx;

static double monotonic(void) {
  struct timespec ts;
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

/* --progress off a terminal: one whole line per p->every seconds (at the
 * observations: the library reports after each), and one at the end. */
static void progress_line(progress_ctx *p, double fraction, const dsmc_state *st, double now) {
  if (fraction < 1 && now - p->last_print < p->every) return;
  p->last_print = now;
  char tb[48], Tb[48];
  dsmc_log_format(st->log_time, tb, sizeof tb);
  dsmc_log_format(2 * st->log_v0 - M_LN2, Tb, sizeof Tb); /* T = v0^2 / 2, any run length */
  fprintf(stderr, "dsmc: %5.1f%%  %.6g collisions per particle, t = %s, T = %s", 100 * fraction,
          st->collisions, tb, Tb);
  if (p->rate > 0 && fraction < 1)
    fprintf(stderr, ", %.3g collisions/s, about %.0f s left", p->speed,
            ceil((1 - fraction) / p->rate));
  fprintf(stderr, " (%.0f s)\n", now - p->start);
  fflush(stderr);
}

/* Percent, rate and time left on a terminal, at most twice a second.  The
 * rates are exponential averages over at least 0.5 s windows, so they
 * neither start at zero nor jump with each observation; none is shown
 * before the first window closes. */
static void progress(double fraction, const dsmc_state *st, void *user_data) {
  progress_ctx *p = user_data;
  p->calls++;
  if (!p->tty && !(p->every > 0)) return;
  double now = monotonic(), span = now - p->last_time;
  if (span >= 0.5) {
    double r = (fraction - p->last_fraction) / span, s = (st->accepted - p->last_accepted) / span;
    double w = p->rate > 0 ? 0.3 : 1; /* first window: take it as it is */
    p->rate = w * r + (1 - w) * p->rate;
    p->speed = w * s + (1 - w) * p->speed;
    p->last_time = now;
    p->last_fraction = fraction;
    p->last_accepted = st->accepted;
  }
  if (!p->tty) {
    progress_line(p, fraction, st, now);
    return;
  }
  if (fraction < 1 && now - p->last_print < 0.5) return;
  p->last_print = now;
  if (p->rate > 0 && fraction < 1)
    fprintf(stderr, "\r%5.1f%%  %.3g collisions/s  about %.0f s left   ", 100 * fraction,
            p->speed, ceil((1 - fraction) / p->rate));
  else fprintf(stderr, "\r%5.1f%%                                      ", 100 * fraction);
  if (fraction >= 1) fputc('\n', stderr);
  fflush(stderr);
}

/* ---- signals: the first SIGINT/SIGTERM ends the run cleanly ----
 * A copy arriving within STOP_REPEAT_WINDOW seconds of the first is the same
 * request (GNU timeout signals the child and then its process group); a
 * later one kills at once, for a run that does not stop. */
#define STOP_REPEAT_WINDOW 2.0
static volatile sig_atomic_t stop_signal = 0;
static double stop_time; /* written and read only in the handler, which masks both */

static void on_signal(int sig) {
  struct timespec ts;
  clock_gettime(CLOCK_MONOTONIC, &ts); /* async-signal-safe */
  double now = (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
  if (!stop_signal) {
    stop_time = now;
    stop_signal = sig;
  } else if (now - stop_time >= STOP_REPEAT_WINDOW) {
    signal(sig, SIG_DFL);
    raise(sig);
  }
}

static void catch_signals(void) {
  struct sigaction sa;
  memset(&sa, 0, sizeof sa);
  sa.sa_handler = on_signal;
  sigemptyset(&sa.sa_mask);
  sigaddset(&sa.sa_mask, SIGINT);
  sigaddset(&sa.sa_mask, SIGTERM);
  sigaction(SIGINT, &sa, NULL);
  sigaction(SIGTERM, &sa, NULL);
}

/* ---- arguments ---- */
typedef struct run_args {
  const char *outdir;
  int force;
  double progress_every; /* --progress[=S] */
} run_args;

/* --progress or --progress=S (S > 0 seconds); 1 if a is one, -1 if malformed. */
static int progress_option(const char *a, double *every) {
  if (!strcmp(a, "--progress")) {
    *every = 5;
    return 1;
  }
  if (strncmp(a, "--progress=", 11)) return 0;
  char *end;
  double s = strtod(a + 11, &end);
  if (end == a + 11 || *end || !(s > 0) || !isfinite(s)) return -1;
  *every = s;
  return 1;
}

/* Loads SCENE and applies the overrides and options (run_args may be NULL:
 * no options allowed); prints the error and returns NULL on failure. */
static dsmc_scene *load_scene(const char *path, int argc, char **argv, run_args *ra) {
  dsmc_scene *sc;
  if (dsmc_scene_new(&sc)) {
    fprintf(stderr, "dsmc: out of memory\n");
    return NULL;
  }
  int st = dsmc_scene_load_file(sc, path);
  for (int k = 0; !st && k < argc; k++) {
    const char *a = argv[k];
    if (ra && (!strcmp(a, "-o") || !strcmp(a, "--output"))) {
      if (k + 1 >= argc) {
        usage_error("%s needs a folder", a);
        goto fail;
      }
      ra->outdir = argv[++k];
    } else if (ra && !strncmp(a, "--output=", 9)) ra->outdir = a + 9;
    else if (ra && !strcmp(a, "--force")) ra->force = 1;
    else if (ra && progress_option(a, &ra->progress_every)) {
      if (progress_option(a, &ra->progress_every) < 0) {
        usage_error("%s: give the seconds between lines, e.g. --progress=10", a);
        goto fail;
      }
    } else if (a[0] == '-') {
      usage_error("unknown option '%s'", a);
      goto fail;
    } else st = dsmc_scene_set_override(sc, a);
  }
  if (!st) st = dsmc_scene_validate(sc);
  if (st) {
    fprintf(stderr, "dsmc: %s\n", dsmc_scene_errmsg(sc));
    goto fail;
  }
  return sc;
fail:
  dsmc_scene_free(sc);
  return NULL;
}

/* argv joined with spaces, arguments quoted where a shell would need it. */
static char *command_line(int argc, char **argv) {
  size_t len = 1;
  for (int k = 0; k < argc; k++) len += 4 * strlen(argv[k]) + 3;
  char *s = malloc(len), *w = s;
  if (!s) return NULL;
  for (int k = 0; k < argc; k++) {
    const char *a = argv[k];
    int plain = *a && strspn(a, "abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ0123456789"
                                "_-+=./:,@%^") == strlen(a);
    if (k) *w++ = ' ';
    if (plain) w += sprintf(w, "%s", a);
    else {
      *w++ = '\'';
      for (; *a; a++) w += *a == '\'' ? sprintf(w, "'\\''") : sprintf(w, "%c", *a);
      *w++ = '\'';
    }
  }
  *w = 0;
  return s;
}

/* A run's options in the driver: progress on a terminal, the signal flag,
 * the command line for run.tsv. */
static dsmc_run_options driver_options(progress_ctx *pc, int force, double every,
                                       const char *cmd) {
  double t0 = monotonic();
  *pc = (progress_ctx){
      .tty = isatty(2), .every = every, .start = t0, .last_time = t0, .last_print = t0};
  return (dsmc_run_options){.struct_size = sizeof(dsmc_run_options),
                            .progress = progress,
                            .user_data = pc,
                            .stop = &stop_signal,
                            .force = force,
                            .command = cmd};
}

/* One line on stderr when the library's loop cannot take the velocity
 * cells the kernel asks for (the run is exact either way, only slower). */
static void cells_notice(dsmc_sim *sim, int before) {
  dsmc_run_cost c;
  dsmc_work w;
  if (before && !dsmc_sim_run_cost(sim, &c) && c.pair_selection == DSMC_LOOP_UNIFORM &&
      c.cell_bytes > 0)
    fprintf(stderr,
            "dsmc: note: the velocity cells' tables would take about %.2g GB, over "
            "run.cell_memory: the uniform candidate loop runs instead (exact, slower)\n",
            c.cell_bytes / 1e9);
  if (before && !dsmc_sim_work(sim, &w) && w.cell_fallback == DSMC_CELLS_TOO_DEEP)
    fprintf(stderr, "dsmc: note: kernel.gcut needs more velocity-cell levels than their keys "
                    "hold: the uniform candidate loop runs instead (exact, slower)\n");
  if (!before && !dsmc_sim_work(sim, &w) && w.cell_fallback == DSMC_CELLS_NO_MEMORY)
    fprintf(stderr, "dsmc: note: the velocity cells' tables could not be allocated: the "
                    "uniform candidate loop ran instead (exact, slower)\n");
}

/* The run's last words and rc; frees sim. */
static int report(const char *what, const char *outdir, dsmc_sim *sim, int st, const char *msg,
                  const char *predicted) {
  dsmc_state s;
  dsmc_sim_state(sim, &s);
  char tb[48], Tb[48];
  dsmc_log_format(s.log_time, tb, sizeof tb);
  dsmc_log_format(2 * s.log_v0 - M_LN2, Tb, sizeof Tb);
  if (isatty(2) && st && s.accepted > 0) fputc('\n', stderr);
  if (st == DSMC_EINTERRUPTED || st == DSMC_ESTALLED) /* the rows so far are kept */
    fprintf(stderr, "dsmc: %s: %s; output in %s/\n", what, msg, outdir);
  else if (st) fprintf(stderr, "dsmc: %s: %s\n", what, msg);
  else
    printf("%s: %.6g collisions per particle, t = %s, T = %s, %.3g accepted of %.3g "
           "candidates; output in %s/\n",
           what, s.collisions, tb, Tb, s.accepted, s.candidates, outdir);
  /* the monitor keeps its history after a failed step: report it whenever
   * the run got going */
  dsmc_stability sb;
  char sbuf[256];
  FILE *out = st ? stderr : stdout;
  if (s.candidates > 0 && !dsmc_sim_stability(sim, &sb))
    fprintf(out, "stability: %s\n", dsmc_stability_format(&sb, sbuf, sizeof sbuf));
  if (s.candidates > 0 && predicted[0]) fprintf(out, "predicted: %s\n", predicted);
  dsmc_sim_free(sim);
  if (st == DSMC_EINTERRUPTED) return 128 + (int)stop_signal;
  return st ? 1 : 0;
}

static int cmd_run(const char *path, int argc, char **argv, int full_argc, char **full_argv) {
  catch_signals(); /* from the start: a signal during setup stops the run at its first check */
  run_args ra = {.outdir = "dsmc-out"};
  dsmc_scene *sc = load_scene(path, argc, argv, &ra);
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
  progress_ctx pc;
  char *cmd = command_line(full_argc, full_argv);
  dsmc_run_options opt = driver_options(&pc, ra.force, ra.progress_every, cmd);
  cells_notice(sim, 1);
  st = dsmc_sim_run_with(sim, ra.outdir, &opt);
  cells_notice(sim, 0);
  free(cmd);
  return report(path, ra.outdir, sim, st, dsmc_sim_errmsg(sim), predicted);
}

/* dsmc resume OUTDIR [--force] */
static int cmd_resume(const char *outdir, int argc, char **argv, int full_argc, char **full_argv) {
  catch_signals();
  int force = 0, pr;
  double every = 0;
  for (int k = 0; k < argc; k++) {
    if (!strcmp(argv[k], "--force")) force = 1;
    else if ((pr = progress_option(argv[k], &every)) < 0)
      return usage_error("%s: give the seconds between lines, e.g. --progress=10", argv[k]);
    else if (pr) continue;
    else return usage_error("resume: unexpected argument '%s' (the scene is the checkpoint's)",
                            argv[k]);
  }
  progress_ctx pc;
  char *cmd = command_line(full_argc, full_argv);
  dsmc_run_options opt = driver_options(&pc, force, every, cmd);
  dsmc_sim *sim = NULL;
  char err[1024];
  int st = dsmc_run_resume(outdir, &opt, &sim, err, sizeof err);
  free(cmd);
  if (!sim) {
    fprintf(stderr, "dsmc: %s\n", err);
    return 1;
  }
  /* a resume refused before it stepped (the cost limits) is one line too */
  if (st && st != DSMC_EINTERRUPTED && !pc.calls) {
    fprintf(stderr, "dsmc: %s: %s\n", outdir, err);
    dsmc_sim_free(sim);
    return 1;
  }
  return report(outdir, outdir, sim, st, err, "");
}

static int cmd_check(const char *path, int argc, char **argv, int theory) {
  dsmc_scene *sc = load_scene(path, argc, argv, NULL);
  if (!sc) return 2;
  int st = 0;
  if (theory) st = dsmc_theory_command(sc, stdout);
  else {
    /* the estimate needs a sim (the kernel's nu, the initial speeds); not
     * for a scene whose velocities alone take gigabytes */
    const char *np = dsmc_scene_get(sc, "system", "particles"), *dp = dsmc_scene_get(sc, "system", "dim");
    int huge = np && dp && atof(np) * atof(dp) > 5e7;
    dsmc_sim *sim = NULL;
    dsmc_run_cost c;
    char b[512];
    if (!huge && (st = dsmc_sim_create(sc, &sim)))
      fprintf(stderr, "dsmc: %s\n", dsmc_scene_errmsg(sc)); /* a plugin's init refused */
    else if (!huge && (st = dsmc_sim_run_cost(sim, &c)) == DSMC_ESCENE)
      /* valid for a host that steps by hand, but `dsmc run` would refuse it */
      fprintf(stderr,
              "dsmc: %s: the scene has no run length: set [run] collisions (per particle) or "
              "duration (physical time); dsmc run needs one\n",
              path);
    else {
      printf("%s: scene is valid\n", path);
      if (huge) printf("estimated cost: not computed here for N d > 5e7 (dsmc run computes it)\n");
      else if (!st) printf("estimated cost: %s\n", dsmc_run_cost_format(&c, b, sizeof b));
      st = 0;
    }
    dsmc_sim_free(sim);
  }
  dsmc_scene_free(sc);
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
  if (argc < 2) return usage_error("no command given%s", "");
  const char *cmd = argv[1];
  if (!strcmp(cmd, "-h") || !strcmp(cmd, "--help")) {
    usage(stdout);
    return 0;
  }
  if (!strcmp(cmd, "--version")) {
    printf("dsmc (libdsmc) %s\n", dsmc_version_string());
    return 0;
  }
  if (!strcmp(cmd, "ensemble")) return dsmc_ensemble_command(argc - 2, argv + 2);
  for (int k = 2; k < argc; k++)
    if (!strcmp(argv[k], "--help")) {
      usage(stdout);
      return 0;
    }
  if (!strcmp(cmd, "plot")) return dsmc_plot_command(argc - 2, argv + 2);
  if (!strcmp(cmd, "plugins")) return dsmc_plugins_list(stdout) ? 1 : 0;
  if (!strcmp(cmd, "help")) {
    char err[512];
    if (argc < 3) return usage_error("help: which plugin? (dsmc plugins lists them)%s", "");
    if (dsmc_plugin_help(argv[2], stdout, err, sizeof err)) {
      fprintf(stderr, "dsmc: %s\n", err);
      return 1;
    }
    return 0;
  }
  if (!strcmp(cmd, "resume")) {
    if (argc < 3 || argv[2][0] == '-') return usage_error("resume: no output folder given%s", "");
    return cmd_resume(argv[2], argc - 3, argv + 3, argc, argv);
  }
  int known = !strcmp(cmd, "run") || !strcmp(cmd, "check") || !strcmp(cmd, "theory");
  if (!known) return usage_error("unknown command '%s'", cmd);
  if (argc < 3 || argv[2][0] == '-') return usage_error("%s: no scene file given", cmd);
  if (!strcmp(cmd, "run")) return cmd_run(argv[2], argc - 3, argv + 3, argc, argv);
  return cmd_check(argv[2], argc - 3, argv + 3, !strcmp(cmd, "theory"));
}
