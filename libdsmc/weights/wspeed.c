/* Speed-biased candidates for nu > 0.  With s_i = |v_i|^nu the triangle
 * inequality g <= |v_i| + |v_j| gives g^nu <= K (s_i + s_j), K = 1 for
 * nu <= 1 (x^nu is subadditive) and 2^(nu - 1) above (convexity).  With
 * max(w_i, w_j) <= w_i + w_j the pair's rate c max(w_i, w_j) g^nu
 * (c = beta_sigma n / (W (n - 1))) is at most
 *   c K (w_i + w_j)(s_i + s_j) = c K [(w_i s_j + w_j s_i) + (w_i s_i + w_j s_j)],
 * a sum of two proposal streams that a tree each can sample:
 *   A: i by weight, j by s (ordered pairs, rate c K w_i s_j; i = j is
 *      discarded), total c K W S;
 *   B: i by w s, j uniform among the others (rate c K w_i s_i), total
 *      c K (n - 1) sum w s.
 * An unordered pair comes up at c K (w_i + w_j)(s_i + s_j) and is accepted
 * with max(w_i, w_j) g^nu / (K (w_i + w_j)(s_i + s_j)) <= 1: thinning of a
 * dominating Poisson process, so the collisions keep the exact law.  The
 * bound is per particle, so a tail particle at c ~ 15 no longer sets the
 * acceptance of every bulk pair, as the global (2 vmax)^nu did.  The trees
 * are built at the start of each batch and follow every particle a
 * collision or a split changes. */
#include "weights.h"

#include <stdlib.h>

#include "dsmc.h"

int dsmc__wspeed_init(dsmc_wspeed *p, size_t alloc, double nu) {
  *p = (dsmc_wspeed){.nu = nu, .K = nu <= 1 ? 1 : pow(2, nu - 1)};
  p->s = malloc(alloc * sizeof *p->s);
  p->ws = malloc(alloc * sizeof *p->ws);
  if (!p->s || !p->ws || dsmc__fenwick_init(&p->st, alloc) || dsmc__fenwick_init(&p->wst, alloc)) {
    dsmc__wspeed_free(p);
    return DSMC_ENOMEM;
  }
  return 0;
}

void dsmc__wspeed_free(dsmc_wspeed *p) {
  free(p->s);
  free(p->ws);
  dsmc__fenwick_free(&p->st);
  dsmc__fenwick_free(&p->wst);
  p->s = p->ws = NULL;
}

static double speed_nu(const dsmc_wspeed *p, const double *v, int d) {
  double c2 = 0;
  for (int k = 0; k < d; k++) c2 += v[k] * v[k];
  return p->nu == 1 ? sqrt(c2) : pow(c2, 0.5 * p->nu);
}

void dsmc__wspeed_build(dsmc_wspeed *p, const dsmc_wstore *s) {
  for (size_t i = 0; i < s->n; i++) {
    p->s[i] = speed_nu(p, s->v + i * s->d, s->d);
    p->ws[i] = s->w[i] * p->s[i];
  }
  dsmc__fenwick_build(&p->st, p->s, s->n);
  dsmc__fenwick_build(&p->wst, p->ws, s->n);
}

/* Particle i as it is now (new particles start from zero in the trees:
 * their slots past n are zero since the last build or were zeroed when a
 * reduction removed them, which rebuilds). */
void dsmc__wspeed_refresh(dsmc_wspeed *p, const dsmc_wstore *s, size_t i, int is_new) {
  double si = speed_nu(p, s->v + i * s->d, s->d), wsi = s->w[i] * si;
  double old_s = is_new ? 0 : p->s[i], old_ws = is_new ? 0 : p->ws[i];
  dsmc__fenwick_add(&p->st, i, si - old_s);
  dsmc__fenwick_add(&p->wst, i, wsi - old_ws);
  p->s[i] = si;
  p->ws[i] = wsi;
}

/* A candidate pair from the two streams; returns 0 for a discarded i = j. */
int dsmc__wspeed_pick(const dsmc_wspeed *p, const dsmc_wstore *s, gsl_rng *rng, size_t *i,
                      size_t *j) {
  const double S = dsmc__fenwick_total(&p->st), WS = dsmc__fenwick_total(&p->wst);
  const double a = S / (double)(s->n - 1), b = WS / s->W;
  if (dsmc_rng_u01(rng) * (a + b) < a) {
    *i = dsmc__fenwick_find(&s->fw, dsmc_rng_u01(rng) * dsmc__fenwick_total(&s->fw));
    *j = dsmc__fenwick_find(&p->st, dsmc_rng_u01(rng) * S);
    if (*i >= s->n) *i = s->n - 1;
    if (*j >= s->n) *j = s->n - 1;
    return *i != *j;
  }
  *i = dsmc__fenwick_find(&p->wst, dsmc_rng_u01(rng) * WS);
  if (*i >= s->n) *i = s->n - 1;
  *j = dsmc_rng_index(rng, s->n - 1);
  *j += *j >= *i;
  return 1;
}

/* max(w_i, w_j) g^nu / (K (w_i + w_j)(s_i + s_j)), g^nu given. */
double dsmc__wspeed_accept(const dsmc_wspeed *p, const dsmc_wstore *s, size_t i, size_t j,
                           double gnu) {
  double wi = s->w[i], wj = s->w[j];
  return (wi > wj ? wi : wj) / (wi + wj) * (gnu / (p->K * (p->s[i] + p->s[j])));
}

/* The candidate rate over beta_sigma: K n (S / (n - 1) + sum w s / W). */
double dsmc__wspeed_rate(const dsmc_wspeed *p, const dsmc_wstore *s) {
  double S = dsmc__fenwick_total(&p->st), WS = dsmc__fenwick_total(&p->wst);
  return p->K * (double)s->n * (S / (double)(s->n - 1) + WS / s->W);
}
