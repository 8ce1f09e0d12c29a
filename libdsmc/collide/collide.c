/* The library's collision loops for power-law kernels (rate ~ g^nu, impact
 * direction ~ |g_hat.n|^sigma), one per algorithm: the uniform loop, the
 * loop under the lazy Brownian flow and the loop under the radial flow.
 * Each is specialised at compile time for the common (d, nu, sigma), with
 * no indirect call per collision.  Kernels only state nu, sigma, gcut.
 *
 * All three are the candidate loop of the Kac/Bird process, exact in
 * continuous time.  Candidates form a Poisson process of rate N M / 2 (M = a
 * majorant of g^nu); each is a uniform distinct pair, accepted with
 * g^nu / M.  Time advances in windows of about N/2 candidates; when a loop
 * stops inside a window (collision budget reached, or a collision raised
 * vmax and so the majorant), the process restarts from the stopping
 * candidate's time (strong Markov property). */
#include "collide-candidate.h"
#include "collide.h"
#include "core/random.h"
#include "flows/lazy-forcing.h"

/* A true majorant of g^nu over all pairs.  nu > 0: g <= 2 vmax (momentum is
 * zero in internal units, but the bound |v_i| + |v_j| <= 2 vmax needs no such
 * assumption); nu = 0: 1; nu < 0: the rate is cut to zero below gcut, so
 * gcut^nu bounds it. */
static inline double majorant(double nu, double vmax, double gcut) {
  if (nu == 0) return 1;
  if (nu > 0) return pow(2 * vmax, nu);
  return pow(gcut, nu);
}

/* Candidate pairs are drawn DSMC_PREFETCH ahead and their rows prefetched,
 * so that the cache misses of large N overlap; pairs are uniform and
 * independent of the state, so drawing them early changes nothing. */
enum { DSMC_PREFETCH = 32 };
static inline DSMC_ALWAYS_INLINE_ void ring_fill(size_t *ring_i, size_t *ring_j, gsl_rng *r,
                                                 const double *v, size_t n, int d) {
  for (int k = 0; k < DSMC_PREFETCH; k++) {
    size_t i = dsmc_rng_index(r, n), j = dsmc_rng_index(r, n - 1);
    ring_i[k] = i;
    ring_j[k] = j + (j >= i);
    dsmc__prefetch_row(v + ring_i[k] * (size_t)d, d);
    dsmc__prefetch_row(v + ring_j[k] * (size_t)d, d);
  }
}

/* The relative velocity g = v1 - v2 into g[]; returns |g|^2. */
static inline DSMC_ALWAYS_INLINE_ double relative_velocity(const double *v1, const double *v2,
                                                           int d, double *g) {
  double g2 = 0;
  for (int c = 0; c < d; c++) {
    g[c] = v1[c] - v2[c];
    g2 += g[c] * g[c];
  }
  return g2;
}

/* The thinning of a candidate with |g|^2 = g2 against its bound Mc: 1 if
 * accepted.  nu = 1: u Mc < g iff (u Mc)^2 < g^2, no sqrt on rejection.
 * With `count` (the lazy loops) a pair over its bound is counted in *over. */
static inline DSMC_ALWAYS_INLINE_ int accept_pair(gsl_rng *r, double nu, double g2, double Mc,
                                                  double gcut2, const int count, uint64_t *over) {
  if (nu == 1) {
    double uM = dsmc_rng_u01(r) * Mc;
    if (uM * uM >= g2) return 0;
    if (count) *over += g2 > Mc * Mc; /* the margin or the pair's bound fell short */
  } else if (nu == 2) {
    if (dsmc_rng_u01(r) * Mc >= g2) return 0;
    if (count) *over += g2 > Mc;
  } else if (nu != 0) {
    if (nu < 0 && g2 < gcut2) return 0;
    if (!dsmc__cand_accept(dsmc_rng_u01(r), dsmc__pow_g(g2, nu), Mc, over)) return 0;
  }
  return 1;
}

/* The width of the next window of a loop at `rate` candidates per unit
 * time: about n/2 candidates, or the rest of the budget (*last set). */
static inline DSMC_ALWAYS_INLINE_ double window_width(size_t n, double rate, double remaining,
                                                      int *last) {
  double w = 0.5 * (double)n / rate;
  *last = w >= remaining;
  return *last ? remaining : w;
}

/* Nu > 0 under a flow: vmax stays a bound of the up-to-date speeds of the
 * pair just touched; 1 when it grew (the window's majorant is then stale;
 * this candidate, drawn with the old one, is still valid). */
static inline DSMC_ALWAYS_INLINE_ int track_vmax(const double *v1, const double *v2, int d,
                                                 dsmc_cand_tally *t) {
  double a2 = 0, b2 = 0;
  for (int c = 0; c < d; c++) {
    a2 += v1[c] * v1[c];
    b2 += v2[c] * v2[c];
  }
  double m2 = a2 > b2 ? a2 : b2;
  if (!(m2 > t->vmax * t->vmax)) return 0;
  t->vmax = sqrt(m2);
  return 1;
}

/* The lazy loops' next candidate time tw in a window of width w (one
 * exponential gap after the other): 1 when the window ends here, because
 * the host's stop flag or the batch's cap is due (*halt, *stop set), a
 * touch raised vmax on a rejected candidate (*stop), or the gap passes w. */
static inline DSMC_ALWAYS_INLINE_ int next_time(const dsmc_collide_job *job, uint32_t *poll,
                                                uint64_t ncand, int *halt, int *stop,
                                                dsmc_lazy_hot *h, double *tw, double gap,
                                                double w) {
  if ((*halt = dsmc__cand_due(job, poll, ncand))) {
    *stop = 1;
    return 1;
  }
  if (*stop) return 1;
  *tw += dsmc__lazy_expo(h) * gap;
  return *tw >= w;
}

/* The loop's totals back into the job. */
static inline DSMC_ALWAYS_INLINE_ void job_done(dsmc_collide_job *job, double tau,
                                                const dsmc_cand_tally *t, uint64_t ncand) {
  job->tau = tau;
  job->ncoll = t->ncoll;
  job->ncand += ncand;
  job->gn2_sum += t->gn2_sum;
  job->vmax = t->vmax;
}

/* The uniform loop: the number of candidates in a window is Poisson, and a
 * stopping candidate's time is drawn from its conditional law
 * (dsmc__time_of_kth), so no exponential deviate is needed per candidate.
 * nu, sigma are meant to be compile-time constants. */
static inline DSMC_ALWAYS_INLINE_ int collide_uniform(dsmc_collide_job *job, const int d,
                                                      const double nu, const double sigma,
                                                      const double gcut, const double beta_sigma) {
  gsl_rng *const shared = job->rng;
  DSMC_RNG_LOCAL(r, shared);
  double *restrict v = job->v;
  const size_t n = job->n;
  const double p = job->p, tau_max = job->tau_max;
  const double gcut_v = gcut * job->v0, gcut2 = gcut_v * gcut_v; /* gcut: in units of v0 */
  const uint64_t max_coll = job->max_coll;
  double tau = job->tau; /* counters in locals: stores through job would alias v */
  dsmc_cand_tally t = {.ncoll = job->ncoll, .gn2_sum = 0, .vmax = job->vmax};
  uint64_t ncand = 0, over = 0;
  uint32_t poll = DSMC_POLL_EVERY;
  int halt = 0; /* DSMC_EINTERRUPTED or DSMC_ESTALLED (dsmc__cand_poll) */
  size_t ring_i[DSMC_PREFETCH], ring_j[DSMC_PREFETCH];
  unsigned slot = 0;
  ring_fill(ring_i, ring_j, r, v, n, d);
  while (tau < tau_max && t.ncoll < max_coll) {
    double M = majorant(nu, t.vmax, gcut_v);
    double rate = 0.5 * (double)n * beta_sigma * M; /* candidates per unit tau */
    double remaining = tau_max - tau;
    if (!(rate > 0)) { /* frozen gas (all v = 0): nothing can happen */
      if (isinf(remaining)) {
        dsmc__rng_give(shared, r);
        return DSMC_ENUMERIC;
      }
      tau = tau_max;
      break;
    }
    double w = 0.5 * (double)n / rate; /* about n/2 candidates, or the rest of the budget */
    int last_window = 0, stop = 0;
    if (w >= remaining) {
      w = remaining;
      last_window = 1;
    }
    dsmc__rng_give(shared, r);
    uint64_t K = gsl_ran_poisson(shared, rate * w);
    dsmc__rng_take(shared, r);
    uint64_t k = 0;
    while (k < K) {
      if ((halt = dsmc__cand_due(job, &poll, ncand + k))) {
        stop = 1;
        break;
      }
      k++;
      size_t i = ring_i[slot], j = ring_j[slot];
      { /* a fresh pair takes its place (inline: behind a helper it costs more) */
        size_t ni = dsmc_rng_index(r, n), nj = dsmc_rng_index(r, n - 1);
        nj += (nj >= ni);
        ring_i[slot] = ni;
        ring_j[slot] = nj;
        dsmc__prefetch_row(v + ni * (size_t)d, d);
        dsmc__prefetch_row(v + nj * (size_t)d, d);
        slot = (slot + 1) % DSMC_PREFETCH;
      }
      double *v1 = v + i * (size_t)d, *v2 = v + j * (size_t)d;
      double g[DSMC_MAX_DIM], g2 = relative_velocity(v1, v2, d, g);
      if (!accept_pair(r, nu, g2, M, gcut2, 0, &over)) continue;
      double a2, b2;
      if (dsmc__cand_collide(r, d, sigma, p, g, g2, v1, v2, &t, nu > 0, &a2, &b2)) stop = 1;
      if (t.ncoll >= max_coll) stop = 1;
      if (stop) break;
    }
    ncand += k;
    if (stop) {
      dsmc__rng_give(shared, r);
      tau += dsmc__time_of_kth(shared, k, K, w);
      dsmc__rng_take(shared, r);
    } else {
      tau += w;
      if (last_window) tau = tau_max;
    }
    if (halt) break;
  }
  dsmc__rng_give(shared, r);
  job_done(job, tau, &t, ncand);
  return halt;
}

/* The lazy Brownian flow's thinning before the touch (nu != 0): a
 * candidate is first thinned against a bound B of its own rate from its
 * stale rows (dsmc__lazy_pair_bound; nu < 0: dsmc__lazy_pair_g_below);
 * accepted with B / M, it is then touched and tested against B (*Mc), so its
 * acceptance is g^nu / M as it must be, and most rejections need no touch.
 * Returns 1 if rejected. */
static inline DSMC_ALWAYS_INLINE_ int brownian_thin(const dsmc_lazy_hot *h, gsl_rng *r,
                                                    const double *v1, const double *v2, size_t i,
                                                    size_t j, int d, double now, double nu,
                                                    double M, double gcut_v, double *Mc) {
  if (nu == 1) { /* the same test with one square root: uM >= |g| + a iff uM - a >= 0 and
                  * (uM - a)^2 >= g^2 (the uniform is drawn also when B >= M, and then
                  * cannot reject) */
    double g2s = dsmc__pair_g2(v1, v2, d), a = dsmc__lazy_pair_drift(h, i, j, now);
    double x = dsmc_rng_u01(r) * M - a;
    if (x >= 0 && x * x >= g2s) return 1;
    double B = sqrt(g2s) + a;
    if (B < M) *Mc = B;
  } else if (nu > 0) {
    double B = dsmc__lazy_pair_bound(h, v1, v2, i, j, d, now, nu);
    if (B < M) {
      if (dsmc_rng_u01(r) * M >= B) return 1;
      *Mc = B;
    }
  } else if (nu < 0) { /* B = gl^nu unless the drift may reach the cut */
    double gl = dsmc__lazy_pair_g_below(h, v1, v2, i, j, d, now);
    if (gl > gcut_v) {
      double uM = dsmc_rng_u01(r) * M; /* reject if uM >= gl^nu (no division for nu = -2) */
      if (nu == -2 ? uM * gl * gl >= 1 : uM >= pow(gl, nu)) return 1;
      *Mc = dsmc__pow_g(gl * gl, nu);
    }
  }
  return 0;
}

/* The loop under the lazy Brownian flow (lazy-forcing.h): each candidate
 * needs its own time, so the window's candidates come one exponential gap
 * after the other instead of as a Poisson count, and both rows are brought
 * up to that time before they are read.  For nu > 0 the majorant covers
 * vmax + margin, the drift an untouched particle may have had since its
 * last touch (kept by sweeps). */
static inline DSMC_ALWAYS_INLINE_ int collide_brownian(dsmc_collide_job *job, const int d,
                                                       const double nu, const double sigma,
                                                       const double gcut, const double beta_sigma,
                                                       dsmc_lazy *lz) {
  gsl_rng *const shared = job->rng;
  DSMC_RNG_LOCAL(r, shared); /* the refills draw from the forcing's stream */
  double *restrict v = job->v;
  const size_t n = job->n;
  const double p = job->p, tau_max = job->tau_max;
  const double gcut_v = gcut * job->v0, gcut2 = gcut_v * gcut_v;
  const uint64_t max_coll = job->max_coll;
  double tau = job->tau;
  dsmc_cand_tally t = {.ncoll = job->ncoll, .gn2_sum = 0, .vmax = job->vmax};
  uint64_t ncand = 0, over = 0;
  uint32_t poll = DSMC_POLL_EVERY;
  int halt = 0;
  size_t ring_i[DSMC_PREFETCH], ring_j[DSMC_PREFETCH];
  unsigned slot = 0;
  ring_fill(ring_i, ring_j, r, v, n, d);
  dsmc_lazy_hot h = dsmc__lazy_hot_load(lz); /* the counts and constants in locals */
  const double lz_now = lz->now, margin = lz->margin;
  while (tau < tau_max && t.ncoll < max_coll) {
    double M = majorant(nu, nu > 0 ? t.vmax + margin : t.vmax, gcut_v);
    double rate = 0.5 * (double)n * beta_sigma * M, remaining = tau_max - tau;
    if (!(rate > 0)) { /* frozen gas (all v = 0): nothing can happen */
      if (isinf(remaining)) {
        dsmc__lazy_hot_store(lz, &h);
        dsmc__rng_give(shared, r);
        return DSMC_ENUMERIC;
      }
      tau = tau_max;
      break;
    }
    int last_window, stop = 0;
    double w = window_width(n, rate, remaining, &last_window);
    uint64_t k = 0;
    double tw = 0, gap = 1 / rate; /* the current candidate's time in the window */
    for (;;) {
      if (next_time(job, &poll, ncand + k, &halt, &stop, &h, &tw, gap, w)) break;
      k++;
      size_t i = ring_i[slot], j = ring_j[slot];
      { /* a fresh pair takes its place (inline: behind a helper it costs more) */
        size_t ni = dsmc_rng_index(r, n), nj = dsmc_rng_index(r, n - 1);
        nj += (nj >= ni);
        ring_i[slot] = ni;
        ring_j[slot] = nj;
        dsmc__prefetch_row(v + ni * (size_t)d, d);
        dsmc__prefetch_row(v + nj * (size_t)d, d);
        slot = (slot + 1) % DSMC_PREFETCH;
      }
      double *v1 = v + i * (size_t)d, *v2 = v + j * (size_t)d;
      double now = lz_now + tau + tw, Mc = M; /* Mc: the bound it is thinned against */
      if (brownian_thin(&h, r, v1, v2, i, j, d, now, nu, M, gcut_v, &Mc)) continue;
      dsmc__lazy_touch(&h, v1, i, d, now);
      dsmc__lazy_touch(&h, v2, j, d, now);
      if (nu > 0 && track_vmax(v1, v2, d, &t)) stop = 1;
      double g[DSMC_MAX_DIM], g2 = relative_velocity(v1, v2, d, g);
      if (!accept_pair(r, nu, g2, Mc, gcut2, 1, &over)) continue;
      double a2, b2;
      if (dsmc__cand_collide(r, d, sigma, p, g, g2, v1, v2, &t, nu > 0, &a2, &b2)) stop = 1;
      if (t.ncoll >= max_coll) stop = 1;
      if (stop) break;
    }
    ncand += k;
    tau = stop ? tau + tw : last_window ? tau_max : tau + w;
    if (halt) break;
  }
  dsmc__lazy_hot_store(lz, &h);
  dsmc__rng_give(shared, r);
  job_done(job, tau, &t, ncand);
  lz->over_bound += over;
  return halt;
}

/* The radial flow's thinning before the touch (theta = 2, nu > 0), against
 * the bound from the stale rows, as brownian_thin.  Returns 1 if rejected. */
static inline DSMC_ALWAYS_INLINE_ int radial_thin(const dsmc_lazy_hot *h, gsl_rng *r,
                                                  const double *v1, const double *v2, size_t i,
                                                  size_t j, int d, double now, double vmax,
                                                  double nu, double M, double *Mc) {
  double B = dsmc__radial_pair_bound(h, v1, v2, i, j, d, now, vmax, nu);
  if (!(B < M)) return 0;
  if (dsmc_rng_u01(r) * M >= B) return 1;
  *Mc = B;
  return 0;
}

/* The loop under the radial flow of nonlinear friction (nu >= 0): as the
 * Brownian one, but a touch is cheap (no deviate), so both rows are always
 * touched (for theta = 2, nu > 0 after a thinning against the stale rows'
 * bound dsmc__radial_pair_bound); for nu > 0 the window's majorant covers
 * every speed up to the next sweep: at most vmax + margin for the rows
 * untouched since it, and for those touched after it (at most t.vmax then)
 * the flow of t.vmax over a whole sweep interval, which is the larger. */
static inline DSMC_ALWAYS_INLINE_ int collide_radial_flow(dsmc_collide_job *job, const int d,
                                                          const double nu, const double sigma,
                                                          const double beta_sigma, dsmc_lazy *lz) {
  gsl_rng *const shared = job->rng;
  DSMC_RNG_LOCAL(r, shared);
  double *restrict v = job->v;
  const size_t n = job->n;
  const double p = job->p, tau_max = job->tau_max;
  const uint64_t max_coll = job->max_coll;
  double tau = job->tau;
  dsmc_cand_tally t = {.ncoll = job->ncoll, .gn2_sum = 0, .vmax = job->vmax};
  uint64_t ncand = 0, over = 0;
  uint32_t poll = DSMC_POLL_EVERY;
  int halt = 0;
  size_t ring_i[DSMC_PREFETCH], ring_j[DSMC_PREFETCH];
  unsigned slot = 0;
  ring_fill(ring_i, ring_j, r, v, n, d);
  dsmc_lazy_hot h = dsmc__lazy_hot_load(lz);
  const double lz_now = lz->now, g_sweep = lz->g * lz->sweep_every;
  while (tau < tau_max && t.ncoll < max_coll) {
    double bound = t.vmax; /* of every speed over the window */
    if (nu > 0) {
      bound = dsmc__radial_speed(h.theta, g_sweep, t.vmax);
      if (!(bound < INFINITY)) { /* a fast collision: sweep first, with the new vmax */
        lz->next_sweep = lz_now + tau;
        break;
      }
    }
    double M = majorant(nu, bound, 0), rate = 0.5 * (double)n * beta_sigma * M;
    if (!(rate > 0)) { /* frozen gas (all v = 0): nothing can happen */
      if (isinf(tau_max - tau)) {
        dsmc__lazy_hot_store(lz, &h);
        dsmc__rng_give(shared, r);
        return DSMC_ENUMERIC;
      }
      tau = tau_max;
      break;
    }
    int last_window, stop = 0;
    double w = window_width(n, rate, tau_max - tau, &last_window), tw = 0, gap = 1 / rate;
    uint64_t k = 0;
    for (;;) {
      if (next_time(job, &poll, ncand + k, &halt, &stop, &h, &tw, gap, w)) break;
      k++;
      size_t i = ring_i[slot], j = ring_j[slot];
      { /* a fresh pair takes its place (inline: behind a helper it costs more) */
        size_t ni = dsmc_rng_index(r, n), nj = dsmc_rng_index(r, n - 1);
        nj += (nj >= ni);
        ring_i[slot] = ni;
        ring_j[slot] = nj;
        dsmc__prefetch_row(v + ni * (size_t)d, d);
        dsmc__prefetch_row(v + nj * (size_t)d, d);
        slot = (slot + 1) % DSMC_PREFETCH;
      }
      double *v1 = v + i * (size_t)d, *v2 = v + j * (size_t)d;
      double now = lz_now + tau + tw, Mc = M;
      if (nu > 0 && h.theta == 2 && radial_thin(&h, r, v1, v2, i, j, d, now, t.vmax, nu, M, &Mc))
        continue;
      dsmc__lazy_touch_radial(&h, v1, i, d, now);
      dsmc__lazy_touch_radial(&h, v2, j, d, now);
      if (nu > 0 && track_vmax(v1, v2, d, &t)) stop = 1;
      double g[DSMC_MAX_DIM], g2 = relative_velocity(v1, v2, d, g), a2, b2;
      if (!accept_pair(r, nu, g2, Mc, 0, 1, &over)) continue;
      if (dsmc__cand_collide(r, d, sigma, p, g, g2, v1, v2, &t, nu > 0, &a2, &b2)) stop = 1;
      if (t.ncoll >= max_coll) stop = 1;
      if (stop) break;
    }
    ncand += k;
    tau = stop ? tau + tw : last_window ? tau_max : tau + w;
    if (halt) break;
  }
  dsmc__lazy_hot_store(lz, &h);
  dsmc__rng_give(shared, r);
  job_done(job, tau, &t, ncand);
  lz->over_bound += over;
  return halt;
}

/* The loop with the radial flow (nu >= 0), one instance per common (d, nu, sigma). */
static __attribute__((noinline)) int collide_radial(dsmc_collide_job *job,
                                                    const dsmc_kernel_info *k, double beta_sigma,
                                                    dsmc_lazy *lz) {
  const double nu = k->nu, sigma = k->sigma;
#define DSMC_RADIAL_(D, NU, SIG) \
  if (job->dim == D && nu == NU && sigma == SIG) \
    return collide_radial_flow(job, D, NU, SIG, beta_sigma, lz);
  DSMC_RADIAL_(2, 1.0, 1.0) DSMC_RADIAL_(3, 1.0, 1.0)
#undef DSMC_RADIAL_
  if (job->dim == 1) return collide_radial_flow(job, 1, nu, 0.0, beta_sigma, lz);
  return collide_radial_flow(job, job->dim, nu, sigma, beta_sigma, lz);
}

/* The loop with the lazy Brownian flow, likewise. */
static __attribute__((noinline)) int collide_lazy(dsmc_collide_job *job, const dsmc_kernel_info *k,
                                                  double beta_sigma, dsmc_lazy *lz) {
  const double nu = k->nu, sigma = k->sigma, gcut = k->gcut;
  if (lz->radial) return collide_radial(job, k, beta_sigma, lz);
#define DSMC_LAZY_(D, NU, SIG) \
  if (job->dim == D && nu == NU && sigma == SIG) \
    return collide_brownian(job, D, NU, SIG, gcut, beta_sigma, lz);
  DSMC_LAZY_(3, 0.0, 0.0) DSMC_LAZY_(2, 0.0, 0.0) DSMC_LAZY_(1, 0.0, 0.0)
  DSMC_LAZY_(3, 1.0, 1.0) DSMC_LAZY_(2, 1.0, 1.0)
  DSMC_LAZY_(2, -2.0, 1.0) /* white noise at its threshold, nu = -2 in d = 2 */
#undef DSMC_LAZY_
  if (job->dim == 1) return collide_brownian(job, 1, nu, 0.0, gcut, beta_sigma, lz);
  return collide_brownian(job, job->dim, nu, sigma, gcut, beta_sigma, lz);
}

int dsmc__collide_powerlaw(dsmc_collide_job *job, const dsmc_kernel_info *k, double beta_sigma,
                           dsmc_lazy *lz) {
  const double nu = k->nu, sigma = k->sigma, gcut = k->gcut;
  if (job->n < 2) { /* no pair: the budget passes */
    job->tau += job->tau_max;
    return 0;
  }
  if (lz && lz->active) return collide_lazy(job, k, beta_sigma, lz);
#define DSMC_CASE_(D, NU, SIG) \
  if (job->dim == D && nu == NU && sigma == SIG) \
    return collide_uniform(job, D, NU, SIG, gcut, beta_sigma);
  DSMC_CASE_(3, 1.0, 1.0) DSMC_CASE_(2, 1.0, 1.0) DSMC_CASE_(1, 1.0, 1.0)
  DSMC_CASE_(3, 0.0, 0.0) DSMC_CASE_(2, 0.0, 0.0) DSMC_CASE_(1, 0.0, 0.0)
  DSMC_CASE_(3, 0.0, 1.0) DSMC_CASE_(2, 0.0, 1.0)
#undef DSMC_CASE_
  if (job->dim == 1) return collide_uniform(job, 1, nu, 0.0, gcut, beta_sigma);
  if (job->dim == 2) return collide_uniform(job, 2, nu, sigma, gcut, beta_sigma);
  if (job->dim == 3) return collide_uniform(job, 3, nu, sigma, gcut, beta_sigma);
  return collide_uniform(job, job->dim, nu, sigma, gcut, beta_sigma);
}
