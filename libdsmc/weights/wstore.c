/* The weighted particle store: internal velocities, weights, their total,
 * the tracked weighted energy and the selection tree.  Like the plain store
 * it keeps velocities near v0 = 1 with the physical scale in log_scale, so
 * free cooling neither under- nor overflows. */
#include "weights.h"

#include <stdlib.h>

#include "dsmc.h"

int dsmc__wstore_init(dsmc_wstore *s, int d, size_t cap, size_t alloc) {
  *s = (dsmc_wstore){.d = d, .cap = cap, .alloc = alloc};
  s->v = malloc(alloc * (size_t)d * sizeof *s->v);
  s->w = malloc(alloc * sizeof *s->w);
  if (!s->v || !s->w || dsmc__fenwick_init(&s->fw, alloc)) {
    dsmc__wstore_free(s);
    return DSMC_ENOMEM;
  }
  return 0;
}

void dsmc__wstore_free(dsmc_wstore *s) {
  free(s->v);
  free(s->w);
  dsmc__fenwick_free(&s->fw);
  s->v = s->w = NULL;
}

double dsmc__wstore_v0(const dsmc_wstore *s) {
  double u2 = dsmc__wstore_u2(s);
  return u2 > 0 ? sqrt(2 * u2 / s->d) : 0;
}

/* Two passes: weighted sums, then shift, scale and the new bound. */
int dsmc__wstore_normalise(dsmc_wstore *s) {
  const int d = s->d;
  double W = 0, P[DSMC_MAX_DIM] = {0}, e2 = 0;
  for (size_t i = 0; i < s->n; i++) {
    const double *vi = s->v + i * d;
    W += s->w[i];
    for (int k = 0; k < d; k++) {
      P[k] += s->w[i] * vi[k];
      e2 += s->w[i] * vi[k] * vi[k];
    }
  }
  double mean2 = 0;
  for (int k = 0; k < d; k++) {
    P[k] /= W;
    mean2 += P[k] * P[k];
  }
  double u2 = e2 / W - mean2;
  if (!(u2 > 0) || !isfinite(u2)) return DSMC_ENUMERIC;
  double f = sqrt(0.5 * d / u2), vmax2 = 0;
  for (size_t i = 0; i < s->n; i++) {
    double *vi = s->v + i * d, c2 = 0;
    for (int k = 0; k < d; k++) {
      vi[k] = (vi[k] - P[k]) * f;
      c2 += vi[k] * vi[k];
    }
    vmax2 = c2 > vmax2 ? c2 : vmax2;
  }
  s->W = W;
  s->e2 = 0.5 * d * W;
  s->log_scale -= log(f);
  s->vmax = sqrt(vmax2);
  dsmc__fenwick_build(&s->fw, s->w, s->n);
  return 0;
}

size_t dsmc__wstore_append(dsmc_wstore *s, const double *v, double w) {
  size_t i = s->n++;
  for (int k = 0; k < s->d; k++) s->v[i * s->d + k] = v[k];
  s->w[i] = w;
  dsmc__fenwick_add(&s->fw, i, w);
  return i;
}

/* v (d doubles), w, the tree (up to 2 doubles: its size is the next power
 * of two), the reduction's keys and indices and their scratch (4 x 8); for
 * nu > 0 the speed-biased candidates' s and w s with their trees (2 x 24) */
double dsmc__weights_bytes_per_particle(int d, double nu) {
  return 8.0 * d + 8 + 16 + 32 + (nu > 0 ? 48 : 0);
}
