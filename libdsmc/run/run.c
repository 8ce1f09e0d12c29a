/* Running a whole scene: the observation schedule of [run]/[observe], the
 * cost check before it starts, and the output folder.
 *
 * The folder holds one run's files or the previous run's, never a mix:
 * every file is written to its own mkstemp temporary in the folder (O_EXCL,
 * an unpredictable name), and only when all are complete are they renamed
 * over the old ones, run.tsv last; files of the previous run that this run
 * does not write (histogram.tsv) are then removed.  A failed run removes
 * its temporaries and leaves the previous files as they were; a stopped one
 * (the host's stop flag: SIGINT/SIGTERM in the driver) keeps the rows
 * complete so far and says so in run.tsv.
 *
 * With run.checkpoint_every = K the run also writes checkpoint.dsmc every K
 * observations (run-checkpoint.c), and dsmc_run_resume continues it from
 * there to the same files as the unbroken run. */
#include "run.h"

#include <errno.h>
#include <fcntl.h>
#include <inttypes.h>
#include <ltdl.h>
#include <stdarg.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <time.h>
#include <unistd.h>

/* ---- numbers from logarithms ---- */
/* |ln x| within long double's range (11356) with room for expl's rounding. */
#define LONG_DOUBLE_LOG_MAX 11000.0

const char *dsmc_log_format(double log_x, char *buf, size_t len) {
  if (!buf || !len) return buf;
  /* long double covers |ln x| < 11356: %.9Lg of x itself there; beyond it,
   * mantissa and exponent come from the logarithm */
  if (!(fabs(log_x) < LONG_DOUBLE_LOG_MAX) || log_x == -INFINITY) {
    if (log_x == -INFINITY) snprintf(buf, len, "0");
    else if (isnan(log_x)) snprintf(buf, len, "nan");
    else if (log_x == INFINITY) snprintf(buf, len, "inf");
    else {
      /* x = m 10^e from log10 x; 9 digits need the exponent to ~1e-11 */
      double l10 = log_x / M_LN10, e = floor(l10);
      double m = pow(10, l10 - e);
      char mant[32];
      snprintf(mant, sizeof mant, "%.9g", m);
      if (strtod(mant, NULL) >= 10) { /* 9.9999999996 printed as 10 */
        e += 1;
        snprintf(mant, sizeof mant, "%.9g", m / 10);
      }
      snprintf(buf, len, "%se%+.0f", mant, e);
    }
    return buf;
  }
  snprintf(buf, len, "%.9Lg", expl((long double)log_x));
  return buf;
}

static void print_log_value(FILE *fp, const char *sep, double log_x) {
  char b[48];
  fprintf(fp, "%s%s", sep, dsmc_log_format(log_x, b, sizeof b));
}

/* ---- the time series and the histogram ---- */
static void header(const dsmc_sim *sim, FILE *fp) {
  const dsmc_plan *pl = dsmc__sim_plan(sim);
  fprintf(fp, "t\tcollisions\tT\tlog_v0\tenergy_lost\tenergy_injected");
  if (pl->a2) fprintf(fp, "\ta2");
  for (size_t k = 0; k < pl->moments.n; k++) fprintf(fp, "\tc^%g", pl->moments.v[k]);
  for (size_t k = 0; k < pl->pair_moments.n; k++)
    fprintf(fp, "\tg^%g\tg^%g_err", pl->pair_moments.v[k], pl->pair_moments.v[k]);
  fputc('\n', fp);
}

/* One row; a2, the moments and (hist non-NULL) the histogram snapshot come
 * from one pass over the particles. */
static int observe_row(dsmc_sim *sim, FILE *fp, double *scratch, dsmc_hist *hist) {
  const dsmc_plan *pl = dsmc__sim_plan(sim);
  dsmc_state st;
  dsmc_sim_state(sim, &st);
  size_t na = pl->a2 ? 2 : 0, ns = na + pl->moments.n;
  double *s = scratch, *m = scratch + ns;
  s[0] = 2, s[1] = 4;
  for (size_t k = 0; k < pl->moments.n; k++) s[na + k] = pl->moments.v[k];
  if (ns || hist) dsmc__observe_pass(sim, s, ns, m, hist);
  scratch = m + ns;
  print_log_value(fp, "", st.log_time); /* exp(-inf) = 0 at t = 0 */
  fprintf(fp, "\t%.9g", st.collisions);
  print_log_value(fp, "\t", 2 * st.log_v0 - M_LN2);
  fprintf(fp, "\t%.9g\t%.9g\t%.9g", st.log_v0, st.energy_lost, st.energy_injected);
  if (pl->a2) fprintf(fp, "\t%.9g", sim->d / (sim->d + 2.0) * m[1] / (m[0] * m[0]) - 1);
  for (size_t k = 0; k < pl->moments.n; k++) fprintf(fp, "\t%.9g", m[na + k]);
  if (pl->pair_moments.n) {
    double *err = scratch + pl->pair_moments.n;
    int s = dsmc_sim_pair_moments(sim, pl->pair_moments.v, pl->pair_moments.n, pl->pairs, scratch, err);
    if (s) return s;
    for (size_t k = 0; k < pl->pair_moments.n; k++) fprintf(fp, "\t%.9g\t%.9g", scratch[k], err[k]);
  }
  fputc('\n', fp);
  return 0;
}

static void write_histogram(const dsmc_hist *h, FILE *fp) {
  fprintf(fp, "c_lo\tc_hi\tc\tf\tf_err\tcount\n");
  for (size_t k = 0; k < dsmc_hist_bins(h); k++) {
    double lo, hi, f, err, n;
    dsmc_hist_bin(h, k, &lo, &hi, &f, &err, &n);
    fprintf(fp, "%.9g\t%.9g\t%.9g\t%.9g\t%.9g\t%.0f\n", lo, hi, sqrt(lo * hi), f, err, n);
  }
}

void dsmc__put_scene_ini(const dsmc_sim *sim, FILE *fp) {
  fprintf(fp, "# the effective scene of this run (libdsmc %s)\n%s", dsmc_version_string(),
          sim->scene_text ? sim->scene_text : "");
}

/* ---- the run record ---- */
static double cpu_seconds(void) {
  struct timespec ts;
  if (clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts) != 0) return NAN;
  return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

static void utc_stamp(time_t t, char *buf, size_t len) {
  struct tm tm;
  if (!gmtime_r(&t, &tm) || !strftime(buf, len, "%Y-%m-%dT%H:%M:%SZ", &tm))
    snprintf(buf, len, "unknown");
}

/* Tabs and newlines would break the two-column table. */
static void put_field(FILE *fp, const char *key, const char *value) {
  fprintf(fp, "%s\t", key);
  for (const char *s = value ? value : ""; *s; s++) fputc(*s == '\t' || *s == '\n' ? ' ' : *s, fp);
  fputc('\n', fp);
}

/* A formatted line of any length (NULL when out of memory). */
__attribute__((format(printf, 1, 2))) static char *format_alloc(const char *fmt, ...) {
  va_list ap;
  va_start(ap, fmt);
  int n = vsnprintf(NULL, 0, fmt, ap);
  va_end(ap);
  char *line = n >= 0 ? malloc((size_t)n + 1) : NULL;
  if (!line) return NULL;
  va_start(ap, fmt);
  vsnprintf(line, (size_t)n + 1, fmt, ap);
  va_end(ap);
  return line;
}

static void put_plugin(FILE *fp, const char *role, const dsmc_loaded_plugin *lp) {
  const lt_dlinfo *info = lp->handle ? lt_dlgetinfo((lt_dlhandle)lp->handle) : NULL;
  char *line = format_alloc("%s (ABI %u, %s)", lp->desc->name, (unsigned)lp->desc->abi_version,
                            info && info->filename ? info->filename : "preloaded");
  put_field(fp, role, line ? line : lp->desc->name);
  free(line);
}

static void write_record(const dsmc_sim *sim, const run_record *r, const char *status, FILE *fp) {
  char b[256], host[256] = "unknown";
  fprintf(fp, "key\tvalue\n");
  put_field(fp, "status", status);
  snprintf(b, sizeof b, "libdsmc %s", dsmc_version_string());
  put_field(fp, "library", b);
  put_plugin(fp, "kernel", &sim->kernel_lp);
  for (size_t k = 0; k < sim->nforcings; k++) put_plugin(fp, "forcing", &sim->forcing_lp[k]);
  put_field(fp, "command", r->command ? r->command : "(library call)");
  if (gethostname(host, sizeof host) != 0) snprintf(host, sizeof host, "unknown");
  host[sizeof host - 1] = 0;
  put_field(fp, "host", host);
  utc_stamp(r->start, b, sizeof b);
  put_field(fp, "start", b);
  utc_stamp(time(NULL), b, sizeof b);
  put_field(fp, "end", b);
  snprintf(b, sizeof b, "%.3f", r->cpu_before + cpu_seconds() - r->cpu_start);
  put_field(fp, "cpu_seconds", b);
  snprintf(b, sizeof b, "%.3g", r->estimate);
  put_field(fp, "estimated_cpu_seconds", b);
  int threads = dsmc_sim_threads(sim), cores = dsmc__cores();
  if (threads > cores)
    snprintf(b, sizeof b, "%d (above the %d core%s this process may use)", threads, cores,
             cores > 1 ? "s" : "");
  else
    snprintf(b, sizeof b, "%d", threads);
  put_field(fp, "threads", b);
  char loop[256];
  dsmc__pairsel_describe(sim, loop, sizeof loop);
  put_field(fp, "pair_selection", loop);
  if (r->resumes) {
    char *line = format_alloc("%u time%s; last from observation %" PRIu64
                              " (estimated %.3g CPU seconds left) by %s",
                              (unsigned)r->resumes, r->resumes > 1 ? "s" : "", r->resumed_at,
                              r->estimate_left, r->resumed_by ? r->resumed_by : "(library call)");
    put_field(fp, "resumed", line ? line : "(out of memory)");
    free(line);
  }
  dsmc_state st;
  dsmc_sim_state(sim, &st);
  snprintf(b, sizeof b, "%.9g", st.collisions);
  put_field(fp, "collisions", b);
  put_field(fp, "scene", "scene.ini");
}

/* ---- the run ---- */
/* Refuses a run over the limits (the rest of one, when resumed). */
static int check_cost(dsmc_sim *sim, int force, const dsmc_run_cost *cost) {
  if (!(cost->rows <= DSMC_RUN_MAX_ROWS))
    return dsmc__fail(sim->err, DSMC_ERANGE,
                      "observe.every = %g over a run of %g gives %.3g observations, more than "
                      "can be counted (%.3g); make observe.every larger",
                      dsmc__sim_plan(sim)->every, dsmc__sim_plan(sim)->length, cost->rows, DSMC_RUN_MAX_ROWS);
  if (force || dsmc__sim_plan(sim)->force) return 0;
  double t_star = dsmc__collapse_time(sim);
  if (!dsmc__sim_plan(sim)->by_collisions && !(cost->collisions < INFINITY) && t_star < INFINITY)
    return dsmc__fail(sim->err, DSMC_ERANGE,
                      "refusing run.duration = %g: free cooling with nu = %g < 0 reaches T = 0, "
                      "with infinitely many collisions, after t = %.3g (the collision rate grows as "
                      "v0^nu while v0 falls); give a shorter duration or run.collisions instead "
                      "(run.force = yes runs it anyway, and it cannot end)",
                      dsmc__sim_plan(sim)->length, sim->kinfo.nu, t_star);
  if (cost->cpu_seconds > DSMC_RUN_MAX_CPU_SECONDS || cost->bytes > DSMC_RUN_MAX_BYTES ||
      cost->memory_bytes > DSMC_RUN_MAX_MEMORY) {
    char buf[DSMC_ERRLEN], hint[200] = "";
    dsmc_run_cost_format(cost, buf, sizeof buf);
    /* the cells' candidates grow as gcut^nu / N (run-cost.c: the pairs
     * stuck under the cut-off) */
    if (cost->pair_selection == DSMC_LOOP_CELLS)
      snprintf(hint, sizeof hint,
               "; the velocity cells' candidates grow as gcut^nu / N: a larger kernel.gcut "
               "(now %g) or more system.particles lowers them",
               sim->kinfo.gcut);
    return dsmc__fail(sim->err, DSMC_ERANGE,
                      "refusing a run over the limits (%.3g CPU hours, %.3g GB of output, %.3g "
                      "GB of weighted particles): estimated %s%s; set run.force = yes (dsmc run "
                      "--force) to run it anyway",
                      DSMC_RUN_MAX_CPU_SECONDS / 3600, DSMC_RUN_MAX_BYTES / 1e9,
                      DSMC_RUN_MAX_MEMORY / 1e9, buf, hint);
  }
  return 0;
}

/* Steps from row k to each later observation, with a checkpoint every
 * run.checkpoint_every rows; returns 0, DSMC_EINTERRUPTED (rows so far are
 * complete) or an error. */
static int observe_rest(run_ctx *c, double *scratch) {
  dsmc_sim *sim = c->sim;
  const dsmc_plan *pl = dsmc__sim_plan(sim);
  const dsmc_run_options *opt = &c->opt;
  int st = 0;
  while (c->k < c->nobs) {
    uint64_t k = c->k + 1;
    double target = dsmc__run_target(pl, k, c->nobs);
    dsmc_state now;
    dsmc_sim_state(sim, &now);
    /* a step that reached past this observation (a forcing's step, at
     * most one) leaves nothing to do: never a negative increment */
    if (pl->by_collisions)
      st = dsmc_sim_step_collisions(sim, fmax(0, c->s0_coll + target - now.collisions));
    else st = dsmc_sim_step(sim, fmax(0, target - (now.time - c->s0_time)));
    if (st) return st;
    dsmc_hist *h = c->hist && dsmc__run_in_histogram(pl, target) ? c->hist : NULL;
    if ((st = observe_row(sim, c->ts.fp, scratch, h))) return st;
    c->k = k;
    if (pl->checkpoint_every && k % pl->checkpoint_every == 0 && k < c->nobs &&
        (st = dsmc__checkpoint_write(c, c->rec.cpu_before + cpu_seconds() - c->rec.cpu_start)))
      return st;
    if (opt->progress) {
      dsmc_sim_state(sim, &now);
      opt->progress((double)k / (double)c->nobs, &now, opt->user_data);
    }
    if (opt->stop && *opt->stop && k < c->nobs) {
      dsmc_sim_state(sim, &now);
      return dsmc__fail(sim->err, DSMC_EINTERRUPTED,
                        "interrupted after %.6g collisions per particle", now.collisions);
    }
  }
  return 0;
}

/* Runs c from row c->k to the end and writes the folder's files. */
static int run_to_end(run_ctx *c) {
  dsmc_sim *sim = c->sim;
  const dsmc_plan *pl = dsmc__sim_plan(sim);
  const char *outdir = c->outdir;
  enum { HIST, SCENE, RECORD, NFILES };
  static const char *const names[NFILES] = {"histogram.tsv", "scene.ini", "run.tsv"};
  out_file of[NFILES];
  memset(of, 0, sizeof of);
  int st = 0;
  size_t nscratch = 2 * (pl->moments.n + 2) + 2 * pl->pair_moments.n + 1;
  double *scratch = malloc(nscratch * sizeof *scratch);
  if (!scratch) {
    st = dsmc__fail(sim->err, DSMC_ENOMEM, "out of memory");
    goto done;
  }
  /* a new run starts with row 0; a resumed one has its rows up to k */
  if (!c->rows_len && (st = observe_row(sim, c->ts.fp, scratch, NULL))) goto done;
  dsmc__sim_set_stop(sim, c->opt.stop);
  int run_st = observe_rest(c, scratch);
  dsmc__sim_set_stop(sim, NULL);
  char status[DSMC_ERRLEN + 128] = "complete";
  /* stopped by the host, or unable to go on (DSMC_ESTALLED): the rows so
   * far are kept and run.tsv says why the run ended there */
  const int kept = run_st == DSMC_EINTERRUPTED || run_st == DSMC_ESTALLED;
  if (kept) {
    snprintf(status, sizeof status, "%s; the rows so far are complete", sim->err);
    if (pl->checkpoint_every && c->rows_len) /* a checkpoint of this run is there */
      snprintf(status + strlen(status), sizeof status - strlen(status),
               "; it can be resumed from its checkpoint at observation %" PRIu64, c->rows_k);
  } else if (run_st) {
    st = run_st;
    goto done;
  }
  if ((st = dsmc__out_close(&c->ts, sim->err))) goto done;
  if (c->hist) {
    if ((st = dsmc__out_open(&of[HIST], outdir, names[HIST], sim->err))) goto done;
    write_histogram(c->hist, of[HIST].fp);
    if ((st = dsmc__out_close(&of[HIST], sim->err))) goto done;
  }
  if ((st = dsmc__out_open(&of[SCENE], outdir, names[SCENE], sim->err))) goto done;
  dsmc__put_scene_ini(sim, of[SCENE].fp);
  if ((st = dsmc__out_close(&of[SCENE], sim->err))) goto done;
  if ((st = dsmc__out_open(&of[RECORD], outdir, names[RECORD], sim->err))) goto done;
  write_record(sim, &c->rec, status, of[RECORD].fp);
  if ((st = dsmc__out_close(&of[RECORD], sim->err))) goto done;
  /* all complete: rename them over the old ones (run.tsv last), then drop
   * what the previous run wrote and this one does not */
  if ((st = dsmc__out_commit(&c->ts, sim->err))) goto done;
  for (int k = 0; k < NFILES && !st; k++)
    if (of[k].tmp[0]) st = dsmc__out_commit(&of[k], sim->err);
  if (st) goto done;
  for (int k = 0; k < NFILES; k++)
    if (!of[k].path[0]) {
      char stale[DSMC_RUN_PATH_MAX];
      if (!dsmc__run_path(stale, outdir, names[k], sim->err)) unlink(stale);
    }
  /* a finished run needs no checkpoint; a stopped one keeps its last (its
   * rows are now the start of timeseries.tsv) */
  if (!kept || !c->rows_len) dsmc__checkpoint_remove(outdir);
  if (kept) {
    st = run_st;
    dsmc__fail(sim->err, st, "%s", status);
  }
done:
  /* a failed run is over: its rows, and a checkpoint that needs them, go */
  if (st && st != DSMC_EINTERRUPTED && st != DSMC_ESTALLED && c->rows_len)
    dsmc__checkpoint_remove(outdir);
  if (c->old_rows[0]) unlink(c->old_rows);
  c->old_rows[0] = 0;
  dsmc__sim_set_stop(sim, NULL);
  dsmc__out_discard(&c->ts);
  for (int k = 0; k < NFILES; k++) dsmc__out_discard(&of[k]);
  free(scratch);
  return st;
}

const char *const dsmc__run_file_names[] = {"timeseries.tsv", "histogram.tsv", "scene.ini",
                                             "run.tsv", DSMC_CHECKPOINT_FILE, NULL};

/* Under the lock, a new run removes the temporaries dead runs left, but
 * the rows of a checkpoint still there (a run stopped or killed after it)
 * stay with it until this run ends and replaces it. */
static void clean_new_run(const char *outdir, const char *ckpt) {
  static const char *const all_but_rows[] = {"histogram.tsv", "scene.ini", "run.tsv",
                                             DSMC_CHECKPOINT_FILE, NULL};
  int has_checkpoint = access(ckpt, F_OK) == 0;
  dsmc_folder_clean(outdir, has_checkpoint ? all_but_rows : dsmc__run_file_names, NULL);
}

static void ctx_free(run_ctx *c) {
  dsmc__out_discard(&c->ts);
  free(c->rows);
  dsmc_hist_free(c->hist);
  free(c->rec.command);
  free(c->rec.resumed_by);
}

static void options_copy(dsmc_run_options *to, const dsmc_run_options *from) {
  memset(to, 0, sizeof *to);
  if (from)
    memcpy(to, from, from->struct_size < sizeof *to ? from->struct_size : sizeof *to);
}

int dsmc_sim_run_with(dsmc_sim *sim, const char *outdir, const dsmc_run_options *opt_in) {
  if (!sim || !outdir) return DSMC_EINVAL;
  int st = dsmc__run_check_outdir(outdir, sim->err);
  if (st) return st;
  run_ctx c;
  memset(&c, 0, sizeof c);
  dsmc_lock *lock = NULL;
  c.sim = sim;
  c.outdir = outdir;
  options_copy(&c.opt, opt_in);
  const dsmc_plan *pl = dsmc__sim_plan(sim);
  if (!pl->has_length)
    return dsmc__fail(sim->err, DSMC_ESCENE,
                      "dsmc_sim_run: the scene has no run length: set [run] collisions (per "
                      "particle) or duration (physical time); a sim stepped by hand needs neither");
  c.rec.start = time(NULL);
  c.rec.cpu_start = cpu_seconds();
  c.force = c.opt.force;
  dsmc_run_cost cost;
  st = dsmc_sim_run_cost(sim, &cost);
  if (!st) st = check_cost(sim, c.force, &cost);
  if (st) return st;
  c.rec.estimate = cost.cpu_seconds;
  if (c.opt.command && !(c.rec.command = strdup(c.opt.command)))
    return dsmc__fail(sim->err, DSMC_ENOMEM, "out of memory");
  if ((st = dsmc__make_dir(outdir, sim->err))) goto done;
  if ((st = dsmc_lock_take(outdir, &lock, sim->err, DSMC_ERRLEN))) goto done;
  if ((st = dsmc__run_path(c.ckpt, outdir, DSMC_CHECKPOINT_FILE, sim->err))) goto done;
  clean_new_run(outdir, c.ckpt);
  if (pl->histogram &&
      (st = dsmc_hist_new(sim->d, pl->hist_min, pl->hist_max, pl->hist_bins, &c.hist))) {
    dsmc__fail(sim->err, st, "histogram: bad range [%g, %g]", pl->hist_min, pl->hist_max);
    goto done;
  }
  c.nobs = dsmc__run_observations(pl);
  dsmc_state s0;
  dsmc_sim_state(sim, &s0);
  c.s0_coll = s0.collisions;
  c.s0_time = s0.time;
  if ((st = dsmc__out_open(&c.ts, outdir, "timeseries.tsv", sim->err))) goto done;
  header(sim, c.ts.fp);
  st = run_to_end(&c);
done:
  ctx_free(&c);
  dsmc_lock_release(lock);
  return st;
}

int dsmc_run_resume(const char *outdir, const dsmc_run_options *opt_in, dsmc_sim **out,
                    char *errbuf, size_t errlen) {
  if (!outdir || !out) return DSMC_EINVAL;
  *out = NULL;
  char err[DSMC_ERRLEN] = "";
  run_ctx c;
  memset(&c, 0, sizeof c);
  c.outdir = outdir;
  options_copy(&c.opt, opt_in);
  c.rec.cpu_start = cpu_seconds();
  int st = dsmc__run_check_outdir(outdir, err);
  dsmc_lock *lock = NULL;
  struct stat sb; /* a missing folder: the checkpoint's load says so */
  if (!st && stat(outdir, &sb) == 0 && S_ISDIR(sb.st_mode))
    st = dsmc_lock_take(outdir, &lock, err, sizeof err);
  if (!st) st = dsmc__checkpoint_load(&c, err);
  /* the rows are read (or in the temporary kept): the rest are leftovers */
  if (!st) dsmc_folder_clean(outdir, dsmc__run_file_names, c.old_rows[0] ? c.old_rows : NULL);
  dsmc_sim *sim = c.sim;
  if (!st) {
    /* the estimate and the limits for what is left */
    const dsmc_plan *pl = dsmc__sim_plan(sim);
    dsmc_state now;
    dsmc_sim_state(sim, &now);
    double done = pl->by_collisions ? now.collisions - c.s0_coll : now.time - c.s0_time;
    dsmc_run_cost cost;
    st = dsmc__run_cost_left(sim, fmax(0, pl->length - done), (double)(c.nobs - c.k), &cost);
    if (!st) st = check_cost(sim, c.force || c.opt.force, &cost);
    if (st) snprintf(err, sizeof err, "%s", sim->err);
    c.rec.estimate_left = cost.cpu_seconds;
  }
  if (!st) {
    c.rec.resumes++;
    c.rec.resumed_at = c.k;
    free(c.rec.resumed_by);
    c.rec.resumed_by = c.opt.command ? strdup(c.opt.command) : NULL;
    if (c.opt.command && !c.rec.resumed_by) st = dsmc__fail(err, DSMC_ENOMEM, "out of memory");
  }
  /* the rows so far into this part's own temporary: the folder is not
   * touched until the checks above have passed */
  if (!st && !(st = dsmc__out_open(&c.ts, outdir, "timeseries.tsv", err))) {
    fwrite(c.rows, 1, c.rows_len, c.ts.fp);
    free(c.rows);
    c.rows = NULL;
    if (fflush(c.ts.fp) != 0)
      st = dsmc__fail(err, DSMC_EIO, "%s: write failed: %s", c.ts.path, strerror(errno));
  }
  if (!st) {
    st = run_to_end(&c);
    snprintf(err, sizeof err, "%s", sim->err);
  }
  ctx_free(&c);
  dsmc_lock_release(lock);
  *out = sim;
  if (st && errbuf && errlen) snprintf(errbuf, errlen, "%s", err[0] ? err : dsmc_strerror(st));
  return st;
}

int dsmc_sim_run(dsmc_sim *sim, const char *outdir, dsmc_progress_fn progress, void *user_data) {
  dsmc_run_options opt = {
      .struct_size = sizeof opt, .progress = progress, .user_data = user_data};
  return dsmc_sim_run_with(sim, outdir, &opt);
}
