/* The candidate loop for nu < 0 on the cell hierarchy (pairsel-cells.h):
 * a level with probability R_l / R, a pair from it, accepted with
 * g^nu / W(depth).  The rates change only when a cell outgrows its level's
 * Cmax, so time advances in Poisson windows as in the uniform loop. */
#include "collide-candidate.h"
#include "pairsel.h"

static inline double pow_g(double g2, double nu) {
  if (nu == -1) return 1 / sqrt(g2);
  if (nu == -2) return 1 / g2;
  return pow(g2, 0.5 * nu);
}

static inline __attribute__((always_inline)) int
loop(dsmc_cells *c, dsmc_collide_job *job, const int d, const double nu, const double sigma,
     double beta_sigma, uint64_t *overbound) {
  gsl_rng *r = job->rng;
  double *restrict v = job->v;
  const size_t n = job->n;
  const double p = job->p;
  const double gcut_v = c->gcut * job->v0, gcut2 = gcut_v * gcut_v;
  const uint64_t max_coll = job->max_coll;
  const double tau_max = job->tau_max;
  const int three_d = d == 1 ? 3 : d == 2 ? 9 : 27;
  double tau = job->tau;
  dsmc_cand_tally t = {.ncoll = job->ncoll, .gn2_sum = 0, .vmax = job->vmax};
  uint64_t ncand = 0, over = 0;
  int st = 0;
  while (tau < tau_max && t.ncoll < max_coll && !st) {
    const double rate = beta_sigma * c->total;
    const double remaining = tau_max - tau;
    double w = 0.5 * (double)n / rate;
    int last_window = 0;
    if (w >= remaining) {
      w = remaining;
      last_window = 1;
    }
    uint64_t K = gsl_ran_poisson(r, rate * w), k = 0;
    int stop = 0;
    while (k < K) {
      k++;
      /* the level */
      double u = dsmc_rng_u01(r) * c->total;
      int idx = 0; /* rate[idx] is level idx - 1 */
      while (idx < c->levels && u >= c->rate[idx]) u -= c->rate[idx++];
      const int l = idx - 1;
      size_t i = dsmc_rng_index(r, n), j;
      double *v1 = v + i * d;
      if (l < 0) {
        j = dsmc_rng_index(r, n);
      } else {
        const dsmc_cell_level *lv = &c->lv[l];
        uint64_t key;
        if (dsmc__cells_key(c, l, v1, &key)) continue; /* cannot happen: i is filed */
        long s = dsmc__cells_find(c, l, dsmc__cells_neighbour(c, key, (int)dsmc_rng_index(r, three_d)));
        if (s < 0) continue;
        uint32_t slot = (uint32_t)dsmc_rng_index(r, lv->cmax);
        if (slot >= lv->cell[s].count) continue;
        j = lv->cell[s].member[slot];
      }
      if (j == i) continue;
      double *v2 = v + j * d;
      double g[DSMC_MAX_DIM], g2 = 0;
      for (int x = 0; x < d; x++) {
        g[x] = v1[x] - v2[x];
        g2 += g[x] * g[x];
      }
      if (g2 < gcut2) continue; /* below the cut-off: rate 0 */
      double W = c->prefix[dsmc__cells_depth(c, v1, v2) + 1];
      if (!dsmc__cand_accept(dsmc_rng_u01(r), pow_g(g2, nu), W, &over)) continue;
      double a2, b2;
      dsmc__cand_collide(r, d, sigma, p, g, g2, v1, v2, &t, 1, &a2, &b2);
      st = dsmc__cells_moved(c, (uint32_t)i, v1);
      if (!st) st = dsmc__cells_moved(c, (uint32_t)j, v2);
      if (st == DSMC_ERANGE) { /* a speed beyond the cell keys: rebuild */
        double gcut = c->gcut;
        dsmc__cells_free(c);
        st = dsmc__cells_init(c, v, n, d, nu, gcut, job->v0);
        stop = 1;
      }
      if (st) break;
      if (c->rates_changed) {
        dsmc__cells_rates(c);
        stop = 1;
      }
      if (t.ncoll >= max_coll) stop = 1;
      if (stop) break;
    }
    ncand += k;
    if (stop || st) {
      tau += dsmc__time_of_kth(r, k, K, w);
    } else {
      tau += w;
      if (last_window) tau = tau_max;
    }
  }
  job->tau = tau;
  job->ncoll = t.ncoll;
  job->ncand += ncand;
  job->gn2_sum += t.gn2_sum;
  job->vmax = t.vmax;
  *overbound += over;
  return st;
}

/* flatten: the kick inlines into each specialised loop */
__attribute__((flatten)) int dsmc__collide_cells(dsmc_cells *c, dsmc_collide_job *job, double nu,
                                                 double sigma, double beta_sigma,
                                                 uint64_t *overbound) {
#define CASE_(D, NU, SIG) \
  if (job->dim == D && nu == NU && sigma == SIG) \
    return loop(c, job, D, NU, SIG, beta_sigma, overbound);
  CASE_(2, -2.0, 1.0) CASE_(3, -2.0, 1.0) CASE_(2, -1.0, 1.0) CASE_(3, -1.0, 1.0)
#undef CASE_
  if (job->dim == 1) return loop(c, job, 1, nu, 0.0, beta_sigma, overbound);
  if (job->dim == 2) return loop(c, job, 2, nu, sigma, beta_sigma, overbound);
  return loop(c, job, 3, nu, sigma, beta_sigma, overbound);
}
