/* Observables of a weighted sim: each particle counts with its weight
 * (sum w_i x / W); the histogram adds weights per bin and takes its errors
 * from batch means (whist.c); pair moments draw both partners by weight. */
#include "weighted.h"

#include <gsl/gsl_histogram.h>
#include <stdlib.h>


/* The bin of c in the histogram's ranges (bisection), or -1. */
static long find_bin(const gsl_histogram *g, double c) {
  if (!(c >= g->range[0]) || !(c < g->range[g->n])) return -1;
  size_t lo = 0, hi = g->n;
  while (hi - lo > 1) {
    size_t mid = (lo + hi) / 2;
    if (c >= g->range[mid]) lo = mid;
    else hi = mid;
  }
  return (long)lo;
}

static int hist_snapshot(dsmc_sim *sim, dsmc_hist *h, const double *c2s) {
  const dsmc_wstore *s = &sim->weights->st;
  gsl_histogram *g = dsmc__hist_gsl(h);
  dsmc_whist **x = dsmc__hist_weighted(h);
  if (!*x && dsmc__whist_new(g->n, x)) return DSMC_ENOMEM;
  double *wbin = calloc(2 * g->n, sizeof *wbin), *nbin = wbin + g->n;
  if (!wbin) return DSMC_ENOMEM;
  for (size_t i = 0; i < s->n; i++) {
    long b = find_bin(g, sqrt(c2s[i]));
    if (b < 0) continue;
    wbin[b] += s->w[i] / s->W;
    nbin[b] += 1;
  }
  for (size_t k = 0; k < g->n; k++) g->bin[k] += wbin[k];
  dsmc__whist_snapshot(*x, wbin, nbin);
  dsmc__hist_snapshot(h, 1);
  free(wbin);
  return 0;
}

int dsmc__weights_observe(dsmc_sim *sim, const double *s, size_t ns, double *out, dsmc_hist *h) {
  const dsmc_wstore *st = &sim->weights->st;
  const int d = st->d;
  double v0 = dsmc__wstore_v0(st), inv_v02 = 1 / (v0 * v0);
  double *c2s = h ? malloc(st->n * sizeof *c2s) : NULL;
  if (h && !c2s) return DSMC_ENOMEM;
  for (size_t k = 0; k < ns; k++) out[k] = 0;
  for (size_t i = 0; i < st->n; i++) {
    double c2 = 0;
    for (int k = 0; k < d; k++) c2 += st->v[i * d + k] * st->v[i * d + k];
    c2 *= inv_v02;
    for (size_t k = 0; k < ns; k++)
      out[k] += st->w[i] * (s[k] == 2 ? c2 : s[k] == 4 ? c2 * c2 : pow(c2, 0.5 * s[k]));
    if (c2s) c2s[i] = c2;
  }
  for (size_t k = 0; k < ns; k++) out[k] /= st->W;
  if (ns) sim->work.moment_evals++;
  int rc = 0;
  if (h) {
    rc = hist_snapshot(sim, h, c2s);
    sim->work.hist_evals++;
  }
  free(c2s);
  return rc;
}

static size_t by_weight(const dsmc_wstore *s, gsl_rng *r) {
  size_t i = dsmc__fenwick_find(&s->fw, dsmc_rng_u01(r) * dsmc__fenwick_total(&s->fw));
  return i < s->n ? i : s->n - 1;
}

int dsmc__weights_pair_moments(dsmc_sim *sim, const double *s, size_t n, size_t pairs,
                               double *out, double *err) {
  const dsmc_wstore *st = &sim->weights->st;
  const int d = st->d;
  double *sum = calloc(2 * n + 1, sizeof *sum), *sum2 = sum + n;
  if (!sum) return DSMC_ENOMEM;
  double v0 = dsmc__wstore_v0(st), inv_v02 = 1 / (v0 * v0);
  for (size_t m = 0; m < pairs;) {
    size_t i = by_weight(st, sim->obs_rng), j = by_weight(st, sim->obs_rng);
    if (i == j) continue; /* distinct particles, as for the plain gas */
    double g2 = 0;
    for (int c = 0; c < d; c++) {
      double g = st->v[i * d + c] - st->v[j * d + c];
      g2 += g * g;
    }
    for (size_t k = 0; k < n; k++) {
      double x = pow(g2 * inv_v02, 0.5 * s[k]);
      sum[k] += x;
      sum2[k] += x * x;
    }
    m++;
  }
  for (size_t k = 0; k < n; k++) {
    double mean = sum[k] / (double)pairs;
    out[k] = mean;
    if (err) err[k] = sqrt(fmax(sum2[k] / (double)pairs - mean * mean, 0) / (pairs - 1.0));
  }
  free(sum);
  sim->work.pair_evals++;
  return 0;
}

/* The message of a weighted-mode call on a plain sim (the getters take a
 * const sim; its message buffer is the one field they write). */
static int not_weighted(const dsmc_sim *sim, const char *what) {
  return dsmc__fail(((dsmc_sim *)sim)->err, DSMC_EINVAL,
                    "%s: the sim is not weighted (its scene has no [weights] section)", what);
}

int dsmc_sim_weights_info_sized(const dsmc_sim *sim, dsmc_weights_info *out, size_t size) {
  if (!sim) return DSMC_EINVAL;
  if (!sim->weights) return not_weighted(sim, "dsmc_sim_weights_info");
  const dsmc_weights *w = sim->weights;
  dsmc_weights_info info = {.particles = w->st.n, .cap = w->plan.cap, .most = w->most,
                            .total_weight = w->st.W, .collisions = w->accepted,
                            .splits = w->splits, .copies = w->copies,
                            .reductions = w->rstats.reductions,
                            .merge_groups = w->rstats.groups, .merged = w->rstats.merged,
                            .bytes = (double)w->st.alloc * dsmc__weights_bytes_per_particle(sim->d, sim->kinfo.nu)};
  return dsmc__copy_out(out, size, &info, sizeof info);
}

int dsmc_sim_weighted_particles(const dsmc_sim *sim, double *c, double *w, size_t max,
                                size_t *n) {
  if (!sim) return DSMC_EINVAL;
  if (!sim->weights) return not_weighted(sim, "dsmc_sim_weighted_particles");
  if (!n || (max && (!c || !w)))
    return dsmc__fail(((dsmc_sim *)sim)->err, DSMC_EINVAL,
                      "dsmc_sim_weighted_particles: no count pointer, or max > 0 without arrays");
  const dsmc_wstore *st = &sim->weights->st;
  double inv_v0 = 1 / dsmc__wstore_v0(st);
  *n = st->n;
  for (size_t i = 0; i < st->n && i < max; i++) {
    for (int k = 0; k < st->d; k++) c[i * st->d + k] = st->v[i * st->d + k] * inv_v0;
    w[i] = st->w[i] / st->W;
  }
  return 0;
}
