/* The weighted store and the split targets to a snapshot and back.  The
 * store keeps its count, velocities, weights, the tracked sums (W, e2),
 * scale and speed bound; the selection tree is rebuilt from the weights,
 * which gives the very tree the sim holds between steps (it rebuilds it at
 * the end of each step, sim/weighted-step.c).  The targets are recomputed
 * at the start of every batch, and saved all the same so that a restored
 * sim is the saved one field for field. */
#include "weights.h"

#include "core/binio.h"
#include "dsmc.h"

void dsmc__wstore_save(FILE *fp, const dsmc_wstore *s, const dsmc_wtarget *t) {
  put_u64(fp, s->n);
  put_f64(fp, s->W);
  put_f64(fp, s->log_scale);
  put_f64(fp, s->e2);
  put_f64(fp, s->vmax);
  put(fp, s->v, s->n * (size_t)s->d * sizeof *s->v);
  put(fp, s->w, s->n * sizeof *s->w);
  put_u64(fp, t->nbins);
  put(fp, t->mass, t->nbins * sizeof *t->mass);
}

int dsmc__wstore_restore(struct reader *r, dsmc_wstore *s, dsmc_wtarget *t, char *err,
                         const char *path) {
  uint64_t n = get_u64(r);
  /* a pass needs two particles; the arrays are sized by the scene */
  if (n < 2 || n > s->alloc)
    return dsmc__fail(err, DSMC_EIO,
                      "%s: corrupt: %llu weighted particles, its scene holds 2 to %zu", path,
                      (unsigned long long)n, s->alloc);
  s->n = (size_t)n;
  s->W = get_f64(r);
  s->log_scale = get_f64(r);
  s->e2 = get_f64(r);
  s->vmax = get_f64(r);
  get(r, s->v, s->n * (size_t)s->d * sizeof *s->v);
  get(r, s->w, s->n * sizeof *s->w);
  uint64_t nbins = get_u64(r);
  if (nbins != t->nbins)
    return dsmc__fail(err, DSMC_EIO, "%s: corrupt: %llu split-target bins, its scene has %zu",
                      path, (unsigned long long)nbins, t->nbins);
  get(r, t->mass, t->nbins * sizeof *t->mass);
  if (r->short_read)
    return dsmc__fail(err, DSMC_EIO, "%s: corrupt: the weighted particles run past the end",
                      path);
  for (size_t i = 0; i < s->n; i++)
    if (!(s->w[i] > 0) || !isfinite(s->w[i]))
      return dsmc__fail(err, DSMC_EIO, "%s: corrupt: weighted particle %zu has weight %g", path,
                        i, s->w[i]);
  dsmc__fenwick_build(&s->fw, s->w, s->n);
  return 0;
}
