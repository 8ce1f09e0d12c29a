/* The weighted pair loop.  A pair (i, j) collides at rate
 * max(w_i, w_j) beta_sigma g^nu / (W (1 - 1/n)), which for equal weights is
 * the plain Kac rate beta_sigma g^nu / (N - 1); a collision moves the
 * smaller weight gamma = min(w_i, w_j) of each particle to its
 * post-collision velocity, the rest stays.  Each pair then exchanges weight
 * at rate w_i w_j beta_sigma g^nu / W, the Boltzmann equation's; equal
 * weights are the plain process in law, unequal ones make one new particle.
 *
 * Candidates for nu <= 0: i with probability w_i / W (the tree), j uniform
 * among the others, so an unordered pair comes up in proportion to
 * w_i + w_j; with the majorant M >= g^nu the candidate rate is
 * n beta_sigma M, and a candidate is accepted with max / (w_i + w_j) x
 * g^nu / M.  For nu > 0 a global M = (2 vmax)^nu is set by the fastest
 * tail particle and accepts a few per cent; the candidates come instead
 * from per-particle bounds (wspeed.c). */
#include "weights.h"

#include "dsmc.h"

/* The global bound of g^nu: 1 (Maxwell), gcut^nu (nu < 0); (2 vmax)^nu
 * (nu > 0) only where no speed-biased streams are given. */
static double majorant(double nu, double vmax, double gcut) {
  if (nu == 0) return 1;
  return nu > 0 ? pow(2 * vmax, nu) : pow(gcut, nu);
}

static double speed2(const double *v, int d) {
  double s = 0;
  for (int k = 0; k < d; k++) s += v[k] * v[k];
  return s;
}

/* One accepted collision of i and j with kick dv; returns the particles
 * now at new velocities (2 or 3 of them) in moved[]. */
static int collide_pair(dsmc_wstore *s, size_t i, size_t j, const double *dv, size_t moved[3]) {
  const int d = s->d;
  double *vi = s->v + i * d, *vj = s->v + j * d;
  double wi = s->w[i], wj = s->w[j];
  if (wi == wj) {
    dsmc_apply_kick(vi, vj, dv, d);
    moved[0] = i;
    moved[1] = j;
    return 2;
  }
  /* the heavier one keeps its surplus at the old velocity */
  size_t heavy = wi > wj ? i : j, light = wi > wj ? j : i;
  double sign = heavy == i ? -1 : 1; /* v_i' = v_i - dv, v_j' = v_j + dv */
  double gamma = wi > wj ? wj : wi, vh[DSMC_MAX_DIM];
  double *vl = s->v + light * d, *vhv = s->v + heavy * d;
  for (int k = 0; k < d; k++) {
    vh[k] = vhv[k] + sign * dv[k];
    vl[k] -= sign * dv[k];
  }
  s->w[heavy] -= gamma;
  dsmc__fenwick_add(&s->fw, heavy, -gamma);
  moved[0] = light;
  moved[1] = dsmc__wstore_append(s, vh, gamma);
  return 2;
}

/* Splits and the speed bound for the particles a collision moved. */
static void after_collision(dsmc_wstore *s, const dsmc_wtarget *t, const size_t *moved, int nm,
                            double inv_v0, dsmc_wjob *job) {
  for (int k = 0; k < nm; k++) {
    double c = sqrt(speed2(s->v + moved[k] * s->d, s->d));
    if (c > s->vmax) s->vmax = c;
    if (t->nbins && s->alloc > s->n + 1) {
      size_t added = dsmc__wtarget_split(t, s, moved[k], inv_v0, s->alloc - s->n - 1);
      if (added) {
        job->splits++;
        job->copies += added;
      }
    }
  }
}

/* A candidate and its acceptance: i by weight and j uniform under the
 * global majorant M (nu <= 0), or the speed-biased streams (nu > 0,
 * wspeed.c).  Returns 0 for a candidate discarded before its draw. */
static int candidate(const dsmc_wstore *s, const dsmc_wjob *job, double M, size_t *i, size_t *j,
                     double *g, double *g2, double *acc) {
  const int d = job->d;
  const double nu = job->nu;
  if (job->speed) {
    if (!dsmc__wspeed_pick(job->speed, s, job->rng, i, j)) return 0;
  } else {
    *i = dsmc__fenwick_find(&s->fw, dsmc_rng_u01(job->rng) * dsmc__fenwick_total(&s->fw));
    if (*i >= s->n) *i = s->n - 1;
    *j = dsmc_rng_index(job->rng, s->n - 1);
    *j += *j >= *i;
  }
  double wi = s->w[*i], wj = s->w[*j];
  *g2 = 0;
  for (int k = 0; k < d; k++) {
    g[k] = s->v[*i * d + k] - s->v[*j * d + k];
    *g2 += g[k] * g[k];
  }
  if (nu < 0 && *g2 < job->gcut * job->gcut) return 0;
  double gnu = nu == 0 ? 1 : nu == 1 ? sqrt(*g2) : pow(*g2, 0.5 * nu);
  if (job->speed) {
    *acc = dsmc__wspeed_accept(job->speed, s, *i, *j, gnu);
    return 1;
  }
  *acc = (wi > wj ? wi : wj) / (wi + wj);
  if (nu != 0) *acc *= gnu / M;
  return 1;
}

static double candidate_rate(const dsmc_wstore *s, const dsmc_wjob *job, double M) {
  return job->beta_sigma * (job->speed ? dsmc__wspeed_rate(job->speed, s) : (double)s->n * M);
}

/* The speed-biased trees after particles changed: i and j, and those
 * appended from index n0 on. */
static void refresh(dsmc_wstore *s, dsmc_wjob *job, size_t i, size_t j, size_t n0) {
  if (!job->speed) return;
  dsmc__wspeed_refresh(job->speed, s, i, 0);
  if (j != i) dsmc__wspeed_refresh(job->speed, s, j, 0);
  for (size_t k = n0; k < s->n; k++) dsmc__wspeed_refresh(job->speed, s, k, 1);
}

/* An event of the energy source: the particle at V, its split, the trees. */
static int source_event(dsmc_wstore *s, const dsmc_wtarget *t, dsmc_wjob *job, double inv_v0) {
  size_t i, changed, n0 = s->n;
  int st = dsmc__wsource_event(job->source, s, &i, &changed, job->err);
  if (st || i == SIZE_MAX) return st;
  after_collision(s, t, &i, 1, inv_v0, job);
  refresh(s, job, changed, changed, n0);
  return 0;
}

int dsmc__wcollide(dsmc_wstore *s, const dsmc_wtarget *t, dsmc_wjob *job) {
  const double q = 1 - job->p;
  const double inv_v0 = 1 / dsmc__wstore_v0(s);
  double M = majorant(job->nu, s->vmax, job->gcut);
  double tau = 0;
  int st = 0;
  job->tau = job->ncoll = job->ncand = job->gn2w = 0;
  job->accepted = job->splits = job->copies = 0;
  job->interrupted = 0;
  if (job->speed) dsmc__wspeed_build(job->speed, s);
  for (;;) {
    if (((uint64_t)job->ncand & 0xffff) == 0 && job->stop && *job->stop) {
      job->interrupted = 1;
      break;
    }
    double rc = candidate_rate(s, job, M);
    double re = job->source ? dsmc__wsource_rate(job->source, s) : 0;
    tau += -log(dsmc_rng_u01_pos(job->rng)) / (rc + re);
    if (tau >= job->tau_max) {
      tau = job->tau_max;
      break;
    }
    if (re > 0 && dsmc_rng_u01(job->source->rng) * (rc + re) < re) {
      if ((st = source_event(s, t, job, inv_v0))) break;
      if (s->n >= job->stop_at) break;
      continue;
    }
    job->ncand++;
    size_t i, j, n0 = s->n;
    double g[DSMC_MAX_DIM], g2, acc;
    if (!candidate(s, job, M, &i, &j, g, &g2, &acc) || dsmc_rng_u01(job->rng) >= acc) continue;
    double wi = s->w[i], wj = s->w[j], dv[DSMC_MAX_DIM];
    double gn2 = dsmc_sample_kick(job->rng, job->d, job->sigma, job->p, g, g2, dv);
    double gamma = wi < wj ? wi : wj;
    size_t moved[3];
    int nm = collide_pair(s, i, j, dv, moved);
    s->e2 -= gamma * 2 * job->p * q * gn2;
    job->gn2w += gamma * gn2;
    job->ncoll += gamma * job->unit;
    job->accepted++;
    after_collision(s, t, moved, nm, inv_v0, job);
    refresh(s, job, i, j, n0);
    if (!job->speed && job->nu > 0) M = majorant(job->nu, s->vmax, job->gcut);
    if (job->ncoll >= job->max_coll || s->n >= job->stop_at) break;
  }
  job->tau = tau;
  return st;
}
