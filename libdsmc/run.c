/* Running a whole scene: the observation schedule of [run]/[observe] and
 * the TSV files.  Only the observables the scene asks for are computed.
 * Files are written under a temporary name and renamed at the end, so a run
 * that fails leaves no half-written file. */
#include "internal.h"

#include <errno.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

typedef struct out_file {
  char path[4096], tmp[4096];
  FILE *fp;
} out_file;

static int out_open(out_file *o, const char *dir, const char *name, char *err) {
  snprintf(o->path, sizeof o->path, "%s/%s", dir, name);
  snprintf(o->tmp, sizeof o->tmp, "%s/.%s.tmp%ld", dir, name, (long)getpid());
  o->fp = fopen(o->tmp, "w");
  if (!o->fp) return dsmc__fail(err, DSMC_EIO, "%s: cannot write: %s", o->tmp, strerror(errno));
  return 0;
}

static int out_commit(out_file *o, char *err) {
  int bad = ferror(o->fp);
  if (fclose(o->fp) != 0) bad = 1;
  o->fp = NULL;
  if (bad || rename(o->tmp, o->path) != 0) {
    unlink(o->tmp);
    return dsmc__fail(err, DSMC_EIO, "%s: write failed", o->path);
  }
  return 0;
}

static void out_abandon(out_file *o) {
  if (o->fp) {
    fclose(o->fp);
    o->fp = NULL;
    unlink(o->tmp);
  }
}

/* mkdir -p */
static int make_dir(const char *dir, char *err) {
  char path[4096];
  snprintf(path, sizeof path, "%s", dir);
  for (char *s = path + 1; *s; s++)
    if (*s == '/') {
      *s = 0;
      mkdir(path, 0777);
      *s = '/';
    }
  if (mkdir(path, 0777) == 0 || errno == EEXIST) {
    struct stat sb;
    if (stat(dir, &sb) == 0 && S_ISDIR(sb.st_mode)) return 0;
  }
  return dsmc__fail(err, DSMC_EIO, "%s: cannot create output folder: %s", dir, strerror(errno));
}

/* Long double keeps physical t and T printable far beyond a double's range. */
static void print_log_value(FILE *fp, const char *sep, double log_x) {
  fprintf(fp, "%s%.9Lg", sep, expl((long double)log_x));
}

static void header(const dsmc_sim *sim, FILE *fp) {
  const dsmc_plan *pl = &sim->plan;
  fprintf(fp, "t\tcollisions\tT\tlog_v0\tenergy_lost\tenergy_injected");
  if (pl->a2) fprintf(fp, "\ta2");
  for (size_t k = 0; k < pl->nmoments; k++) fprintf(fp, "\tc^%g", pl->moments[k]);
  for (size_t k = 0; k < pl->npair_moments; k++)
    fprintf(fp, "\tg^%g\tg^%g_err", pl->pair_moments[k], pl->pair_moments[k]);
  fputc('\n', fp);
}

/* One row; a2, the moments and (hist non-NULL) the histogram snapshot come
 * from one pass over the particles. */
static int observe_row(dsmc_sim *sim, FILE *fp, double *scratch, dsmc_hist *hist) {
  const dsmc_plan *pl = &sim->plan;
  dsmc_state st;
  dsmc_sim_state(sim, &st);
  size_t na = pl->a2 ? 2 : 0, ns = na + pl->nmoments;
  double *s = scratch, *m = scratch + ns;
  s[0] = 2, s[1] = 4;
  for (size_t k = 0; k < pl->nmoments; k++) s[na + k] = pl->moments[k];
  if (ns || hist) dsmc__observe_pass(sim, s, ns, m, hist);
  scratch = m + ns;
  print_log_value(fp, "", st.log_time); /* exp(-inf) = 0 at t = 0 */
  fprintf(fp, "\t%.9g", st.collisions);
  print_log_value(fp, "\t", 2 * st.log_v0 - M_LN2);
  fprintf(fp, "\t%.9g\t%.9g\t%.9g", st.log_v0, st.energy_lost, st.energy_injected);
  if (pl->a2) fprintf(fp, "\t%.9g", sim->d / (sim->d + 2.0) * m[1] / (m[0] * m[0]) - 1);
  for (size_t k = 0; k < pl->nmoments; k++) fprintf(fp, "\t%.9g", m[na + k]);
  if (pl->npair_moments) {
    double *err = scratch + pl->npair_moments;
    int s = dsmc_sim_pair_moments(sim, pl->pair_moments, pl->npair_moments, pl->pairs, scratch, err);
    if (s) return s;
    for (size_t k = 0; k < pl->npair_moments; k++) fprintf(fp, "\t%.9g\t%.9g", scratch[k], err[k]);
  }
  fputc('\n', fp);
  return 0;
}

static int write_histogram(const dsmc_hist *h, FILE *fp) {
  fprintf(fp, "c_lo\tc_hi\tc\tf\tf_err\tcount\n");
  for (size_t k = 0; k < dsmc_hist_bins(h); k++) {
    double lo, hi, f, err, n;
    dsmc_hist_bin(h, k, &lo, &hi, &f, &err, &n);
    fprintf(fp, "%.9g\t%.9g\t%.9g\t%.9g\t%.9g\t%.0f\n", lo, hi, sqrt(lo * hi), f, err, n);
  }
  return 0;
}

int dsmc_sim_run(dsmc_sim *sim, const char *outdir, dsmc_progress_fn progress, void *user_data) {
  if (!sim || !outdir) return DSMC_EINVAL;
  const dsmc_plan *pl = &sim->plan;
  int st = make_dir(outdir, sim->err);
  if (st) return st;
  out_file ts = {0}, hf = {0};
  dsmc_hist *hist = NULL;
  size_t nscratch = 2 * (pl->nmoments + 2) + 2 * pl->npair_moments + 1;
  double *scratch = malloc(nscratch * sizeof *scratch);
  if (!scratch) return DSMC_ENOMEM;
  if (pl->histogram &&
      (st = dsmc_hist_new(sim->d, pl->hist_min, pl->hist_max, pl->hist_bins, &hist))) {
    dsmc__fail(sim->err, st, "histogram: bad range [%g, %g]", pl->hist_min, pl->hist_max);
    goto done;
  }
  if ((st = out_open(&ts, outdir, "timeseries.tsv", sim->err))) goto done;
  header(sim, ts.fp);
  if ((st = observe_row(sim, ts.fp, scratch, NULL))) goto done;
  long nobs = (long)ceil(pl->length / pl->every - 1e-9);
  dsmc_state s0;
  dsmc_sim_state(sim, &s0);
  for (long k = 1; k <= nobs; k++) {
    double target = k == nobs ? pl->length : k * pl->every;
    dsmc_state now;
    dsmc_sim_state(sim, &now);
    if (pl->by_collisions) st = dsmc_sim_step_collisions(sim, s0.collisions + target - now.collisions);
    else st = dsmc_sim_step(sim, target - (now.time - s0.time));
    if (st) goto done;
    if ((st = observe_row(sim, ts.fp, scratch, hist && target >= pl->hist_from ? hist : NULL)))
      goto done;
    if (progress) {
      dsmc_sim_state(sim, &now);
      progress((double)k / nobs, &now, user_data);
    }
  }
  if ((st = out_commit(&ts, sim->err))) goto done;
  if (hist) {
    if ((st = out_open(&hf, outdir, "histogram.tsv", sim->err))) goto done;
    write_histogram(hist, hf.fp);
    st = out_commit(&hf, sim->err);
  }
done:
  out_abandon(&ts);
  out_abandon(&hf);
  dsmc_hist_free(hist);
  free(scratch);
  return st;
}
