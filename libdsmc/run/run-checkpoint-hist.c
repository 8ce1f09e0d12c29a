/* The run's histogram in a checkpoint: its counts before the sim's
 * snapshot (run-checkpoint.c's layout) and, for a weighted run, its
 * batch-means error blocks after it.  The plain run's checkpoint has no
 * bytes after the snapshot. */
#include "core/binio.h"
#include "run.h"
#include "sim/weighted.h"

#include <inttypes.h>

void dsmc__checkpoint_put_hist(FILE *fp, dsmc_hist *h) {
  if (!h) {
    put_u64(fp, 0);
    return;
  }
  size_t bins;
  double *snapshots, *samples, *count = dsmc__hist_accumulators(h, &bins, &snapshots, &samples);
  put_u64(fp, bins);
  put_f64(fp, *snapshots);
  put_f64(fp, *samples);
  put(fp, count, bins * sizeof *count);
}

int dsmc__checkpoint_skip_hist(struct reader *r, const char *path, char *err) {
  uint64_t bins = get_u64(r);
  if (bins > r->left / sizeof(double))
    return dsmc__fail(err, DSMC_EIO, "%s: corrupt: %" PRIu64 " histogram bins", path, bins);
  if (bins) {
    size_t skip = 16 + bins * sizeof(double);
    r->p += skip < r->left ? skip : r->left;
    r->left -= skip < r->left ? skip : r->left;
  }
  return 0;
}

int dsmc__checkpoint_get_hist(run_ctx *c, struct reader *r, const char *path, char *err) {
  const dsmc_plan *pl = dsmc__sim_plan(c->sim);
  uint64_t bins = get_u64(r);
  if (!pl->histogram)
    return bins ? dsmc__fail(err, DSMC_EIO, "%s: corrupt: a histogram its scene does not ask for",
                             path)
                : 0;
  int st = dsmc_hist_new(c->sim->d, pl->hist_min, pl->hist_max, pl->hist_bins, &c->hist);
  if (st) return dsmc__fail(err, st, "%s: its histogram: %s", path, dsmc_strerror(st));
  size_t n;
  double *snapshots, *samples, *count = dsmc__hist_accumulators(c->hist, &n, &snapshots, &samples);
  if (bins != n || bins * sizeof *count > r->left)
    return dsmc__fail(err, DSMC_EIO, "%s: corrupt: %" PRIu64 " histogram bins, its scene has %zu",
                      path, bins, n);
  *snapshots = get_f64(r);
  *samples = get_f64(r);
  get(r, count, n * sizeof *count);
  return 0;
}

void dsmc__checkpoint_put_hist_errors(FILE *fp, dsmc_hist *h) {
  dsmc__whist_save(fp, h ? *dsmc__hist_weighted(h) : NULL);
}

/* After the snapshot: a weighted run's histogram errors, then the end. */
int dsmc__checkpoint_get_hist_errors(run_ctx *c, struct reader *r, const char *path,
                                     char *err) {
  int st = 0;
  if (c->sim->weights) {
    dsmc_whist *x = NULL;
    st = dsmc__whist_restore(r, c->hist ? dsmc_hist_bins(c->hist) : 0, &x);
    if (st == DSMC_ENOMEM) return dsmc__fail(err, st, "%s: out of memory", path);
    if (c->hist) *dsmc__hist_weighted(c->hist) = x;
  }
  if (st || r->left)
    return dsmc__fail(err, DSMC_EIO, "%s: corrupt: %s after its snapshot", path,
                      st ? "bad histogram errors" : "unexpected bytes");
  return 0;
}
