/* Lazy Brownian forcing: white noise applied to a particle only when it is
 * touched, exactly.  Brownian increments over disjoint intervals are
 * independent Gaussians whose variances add, so a particle last brought up
 * to date at internal time t_i is at time t in law
 *     v_i(t) = v_i(t_i) + sqrt(kappa (t - t_i)) N(0, 1)   (per component)
 * whatever happened to the others in between.  The collision loop touches
 * both rows of every candidate before it reads them; observations,
 * renormalisations and snapshots flush everybody.
 *
 * Times are internal (the collision loop's clock) since the last flush, the
 * epoch: the scale log_scale is constant between flushes, so kappa is too.
 *
 * nu > 0: the majorant bounds the speeds by vmax + margin, and an untouched
 * particle drifts.  Sweeps (cheap passes that read every particle and touch
 * only those whose drift could reach the bound before the next sweep) keep
 * the bound; see dsmc__lazy_sweep.
 * nu < 0: the majorant gcut^nu needs no margin, and a per-pair bound from
 * stale rows (dsmc__lazy_pair_g_below) spares most candidates their touch.
 *
 * The same machinery carries the radial flow of nonlinear friction,
 * dv/dt = gamma |v|^(theta-1) v (`radial`, theta != 1, nu >= 0): in
 * internal units dr/dtau = g r^theta, g = gamma s^(theta-1-nu), so
 * q(r) = r^(1-theta) / (1-theta) grows by g per unit time: the flow is a
 * translation of q and a touch is exact (dsmc__lazy_touch_radial).  The drift is
 * deterministic and grows with r, so its sweeps bound every speed outright
 * (no tail probability), see dsmc__lazy_sweep.  Not installed. */
#ifndef DSMC_LAZY_FORCING_H
#define DSMC_LAZY_FORCING_H

#include "dsmc-sdk.h"
#include "core/store.h"

/* Deviates per refill: a multiple of d for d = 1-6 and 8 (otherwise a
 * touch that finds fewer than d left drops them). */
#define DSMC_LAZY_BUF 240

typedef struct dsmc_lazy {
  int active;       /* a Brownian flow is applied lazily */
  double D;         /* physical noise strength: variance 2 D per unit physical time */
  double kappa;     /* internal variance per component per unit internal time */
  double zk;        /* nu > 0: z sqrt(kappa), z the drift bound in standard deviations */
  double beta;      /* the kernel's rate prefactor: pair rate beta g^nu (0: unset) */
  double *t_last;   /* per particle: internal time of its last update since the epoch */
  double now;       /* internal time since the epoch at the start of the batch */
  double margin;    /* nu > 0: the majorant uses vmax + margin (untouched particles) */
  double sweep_every; /* nu > 0: internal time between sweeps (INFINITY: none);
                       * nu < 0: the epoch's length (Brownian) */
  double next_sweep;  /* nu > 0: internal time of the next sweep; nu < 0: of the epoch's end */
  double dE;        /* sum of |v|^2 changes by increments since its last reading (internal) */
  uint64_t touches; /* particles brought up to date by the loop and by sweeps */
  uint64_t flushes; /* passes that brought everyone up to date */
  uint64_t sweeps;  /* nu > 0: passes that kept the margin */
  uint64_t over_bound; /* nu != 0: candidates whose rate exceeded their bound */
  gsl_rng *rng;     /* the forcing's own stream */
  int radial;       /* the flow is nonlinear friction's, not Brownian */
  double theta, gamma; /* radial: dv/dt = gamma |v|^(theta-1) v (physical) */
  double g;         /* radial: the internal rate of q(r) */
  int blowup;       /* radial, theta > 1: a touched particle's flow blew up */
  double gauss[DSMC_LAZY_BUF]; /* N(0, 1) deviates, used from the top */
  double expo[DSMC_LAZY_BUF];  /* Exp(1) deviates, likewise */
  unsigned ngauss, nexpo;      /* how many are left (0 after every step: snapshots) */
} dsmc_lazy;

/* The drift bound in standard deviations (zk = z sqrt(kappa)) in d
 * dimensions: P(chi_d > 7 + sqrt(d)) < 1e-11 for every d. */
static inline double dsmc__lazy_drift_sigmas(int d) { return 7 + sqrt((double)d); }

/* Allocates t_last (zeroed); returns 0 or DSMC_ENOMEM. */
int dsmc__lazy_init(dsmc_lazy *lz, size_t n, double D, gsl_rng *rng);
/* The same for the radial flow dv/dt = gamma |v|^(theta-1) v. */
int dsmc__lazy_init_radial(dsmc_lazy *lz, size_t n, double gamma, double theta, gsl_rng *rng);
void dsmc__lazy_free(dsmc_lazy *lz);

/* Sets kappa, margin and the sweep interval for the current scale and speed
 * bound (at a new epoch, after a flush). */
void dsmc__lazy_set_scale(dsmc_lazy *lz, int d, double nu, double log_scale, double vmax);

/* Brings every particle up to internal time `t` (since the epoch) and starts
 * a new epoch.  One pass.  The energy change waits in dE for the caller. */
void dsmc__lazy_flush(dsmc_lazy *lz, dsmc_store *store, double t);

/* nu > 0, at internal time lz->now: touches each particle that could drift
 * past vmax + margin before the next sweep; raises *vmax to the touched
 * speeds and schedules the next sweep. */
void dsmc__lazy_sweep(dsmc_lazy *lz, dsmc_store *store, double *vmax);

/* ---- the hot path ----
 * Gaussians and the exponential gaps between candidates come from buffers
 * that tight loops refill (dsmc__lazy_fill_*, out of line): the collision
 * loop then does one load per deviate, and its own code stays small.  The
 * deviates are i.i.d. whatever order they are used in.  The loop keeps the
 * counts and constants in a dsmc_lazy_hot of locals and writes them back at
 * its end (through lz, every store to a velocity could alias them). */
void dsmc__lazy_fill_gauss(dsmc_lazy *lz);
void dsmc__lazy_fill_expo(dsmc_lazy *lz);

typedef struct dsmc_lazy_hot {
  dsmc_lazy *lz;
  double *t_last;
  double kappa;
  double zk;   /* z sqrt(kappa): the drift bound per square root of lag */
  double dE;
  uint64_t touches;
  unsigned ngauss, nexpo; /* deviates left in the buffers */
  double g, theta; /* radial */
  int blowup;
} dsmc_lazy_hot;

static inline DSMC_ALWAYS_INLINE_ dsmc_lazy_hot dsmc__lazy_hot_load(dsmc_lazy *lz) {
  return (dsmc_lazy_hot){lz, lz->t_last, lz->kappa, lz->zk, 0, 0, lz->ngauss, lz->nexpo,
                         lz->g, lz->theta, 0};
}

/* Writes the counters back. */
static inline DSMC_ALWAYS_INLINE_ void dsmc__lazy_hot_store(dsmc_lazy *lz, const dsmc_lazy_hot *h) {
  lz->dE += h->dE;
  lz->touches += h->touches;
  lz->ngauss = h->ngauss;
  lz->nexpo = h->nexpo;
  lz->blowup |= h->blowup;
}

/* A standard exponential deviate (the gap between candidates, in units of
 * the mean gap). */
static inline DSMC_ALWAYS_INLINE_ double dsmc__lazy_expo(dsmc_lazy_hot *h) {
  if (!h->nexpo) {
    dsmc__lazy_fill_expo(h->lz);
    h->nexpo = DSMC_LAZY_BUF;
  }
  return h->lz->expo[--h->nexpo];
}

/* |v1 - v2|^2, the squared relative speed of a pair as its rows stand. */
static inline DSMC_ALWAYS_INLINE_ double dsmc__pair_g2(const double *v1, const double *v2, int d) {
  double g2 = 0;
  for (int k = 0; k < d; k++) {
    double x = v1[k] - v2[k];
    g2 += x * x;
  }
  return g2;
}

/* nu > 0: a bound of the rate g^nu of the pair (i, j) at time t, from its
 * rows as they are (not brought up to date): the increments since the two
 * touches are w_i - w_j ~ N(0, kappa (lag_i + lag_j)) per component, so
 * |g(t)| <= |g| + z sqrt(kappa (lag_i + lag_j)) but for P(chi_d > z), as
 * for the margin.  A candidate thinned against it and rejected needs no
 * touch: the decision did not look at the increments. */
static inline DSMC_ALWAYS_INLINE_ double dsmc__lazy_pair_bound(const dsmc_lazy_hot *h,
                                                               const double *v1, const double *v2,
                                                               size_t i, size_t j, int d, double t,
                                                               double nu) {
  double g2 = dsmc__pair_g2(v1, v2, d);
  double lag = (t - h->t_last[i]) + (t - h->t_last[j]);
  double gb = sqrt(g2) + h->zk * sqrt(lag);
  if (nu == 1) return gb;
  if (nu == 2) return gb * gb;
  return pow(gb, nu);
}

/* The drift part of that bound, z sqrt(kappa (lag_i + lag_j)). */
static inline DSMC_ALWAYS_INLINE_ double dsmc__lazy_pair_drift(const dsmc_lazy_hot *h, size_t i,
                                                               size_t j, double t) {
  return h->zk * sqrt((t - h->t_last[i]) + (t - h->t_last[j]));
}

/* nu < 0: a lower bound of |g(t)| of the pair (i, j) at time t from its
 * stale rows.  The same increments give |g(t)| >= |g| -
 * z sqrt(kappa (lag_i + lag_j)) but for P(chi_d > z), so the pair's rate
 * g^nu 1[g >= gcut] is at most max(gcut, that)^nu.  The lags stay short
 * with no sweep: at small gcut a particle is a candidate so often that the
 * few candidates that are touched keep them so (doc/design.md). */
static inline DSMC_ALWAYS_INLINE_ double dsmc__lazy_pair_g_below(const dsmc_lazy_hot *h,
                                                                 const double *v1,
                                                                 const double *v2, size_t i,
                                                                 size_t j, int d, double t) {
  double g2 = dsmc__pair_g2(v1, v2, d);
  double lag = (t - h->t_last[i]) + (t - h->t_last[j]);
  return sqrt(g2) - h->zk * sqrt(lag);
}

/* Brings row i (vi = v + i d) up to internal time t since the epoch. */
static inline DSMC_ALWAYS_INLINE_ void dsmc__lazy_touch(dsmc_lazy_hot *h, double *vi, size_t i,
                                                        int d, double t) {
  double lag = t - h->t_last[i];
  if (!(lag > 0)) return;
  if (h->ngauss < (unsigned)d) {
    dsmc__lazy_fill_gauss(h->lz);
    h->ngauss = DSMC_LAZY_BUF;
  }
  const double *z = h->lz->gauss + (h->ngauss -= (unsigned)d);
  double a = sqrt(h->kappa * lag), e = 0;
#pragma GCC unroll 8
  for (int k = 0; k < d; k++) {
    double x = vi[k], y = x + a * z[k];
    e += y * y - x * x;
    vi[k] = y;
  }
  h->dE += e;
  h->t_last[i] = t;
  h->touches++;
}

/* Radial flow: ln(r(tau) / r) for a particle at speed r = sqrt(s2) after
 * internal time tau, gl = g tau; +INFINITY when theta > 1 and it blows up
 * within tau.  From q(r(tau)) = q(r) + gl:
 *   theta > 1:  r(tau) = r (1 - x)^(-1/(theta-1)),  x = (theta-1) gl r^(theta-1)
 *   theta < 1:  r(tau) = r (1 + y)^(1/(1-theta)),   y = (1-theta) gl r^(theta-1)
 * (theta = 2: x = gl r, no pow). */
static inline DSMC_ALWAYS_INLINE_ double dsmc__radial_log_factor(double theta, double gl,
                                                                 double s2) {
  if (theta == 2) {
    double x = gl * sqrt(s2);
    return x < 1 ? -log1p(-x) : INFINITY;
  }
  double rp = pow(s2, 0.5 * (theta - 1)); /* r^(theta-1) */
  if (theta > 1) {
    double x = (theta - 1) * gl * rp;
    return x < 1 ? -log1p(-x) / (theta - 1) : INFINITY;
  }
  return log1p((1 - theta) * gl * rp) / (1 - theta);
}

/* Radial flow: brings row i up to internal time t (exact).  A particle at
 * rest stays at rest (for theta < 1 the solution leaving 0 is not unique:
 * the one kept, as nf's sub-steps do). */
static inline DSMC_ALWAYS_INLINE_ void dsmc__lazy_touch_radial(dsmc_lazy_hot *h, double *vi,
                                                               size_t i, int d, double t) {
  double lag = t - h->t_last[i];
  if (!(lag > 0)) return;
  h->t_last[i] = t;
  h->touches++;
  double s2 = 0;
#pragma GCC unroll 8
  for (int k = 0; k < d; k++) s2 += vi[k] * vi[k];
  if (!(s2 > 0)) return;
  double fm1;
  if (h->theta == 2) { /* f = 1 / (1 - x): no transcendental call */
    double x = h->g * lag * sqrt(s2);
    fm1 = x < 1 ? x / (1 - x) : INFINITY;
  } else
    fm1 = expm1(dsmc__radial_log_factor(h->theta, h->g * lag, s2));
  if (!(fm1 < INFINITY)) {
    h->blowup = 1; /* reported by the sim after the batch */
    return;
  }
  double f = 1 + fm1;
#pragma GCC unroll 8
  for (int k = 0; k < d; k++) vi[k] *= f;
  h->dE += s2 * fm1 * (2 + fm1); /* |v|^2 (f^2 - 1), no cancellation */
}

/* Radial flow, theta = 2, nu > 0: a bound of the rate g^nu of the pair
 * (i, j) at time t from its stale rows.  A speed grows faster the larger it
 * is, and every stale speed is at most vmax, so a particle's growth over a
 * lag l is at most that of vmax, F(vmax, l) - vmax = g l vmax^2 / (1 - g l
 * vmax); |g(t)| is at most |g| plus both growths.  INFINITY when the lags
 * are too long for it. */
static inline DSMC_ALWAYS_INLINE_ double dsmc__radial_pair_bound(const dsmc_lazy_hot *h,
                                                                 const double *v1,
                                                                 const double *v2, size_t i,
                                                                 size_t j, int d, double t,
                                                                 double vmax, double nu) {
  double li = t - h->t_last[i], lj = t - h->t_last[j], a = h->g * vmax;
  double ei = 1 - a * li, ej = 1 - a * lj;
  if (!(ei > 0 && ej > 0)) return INFINITY;
  double g2 = dsmc__pair_g2(v1, v2, d);
  double gb = sqrt(g2) + a * vmax * (li * ej + lj * ei) / (ei * ej);
  if (nu == 1) return gb;
  if (nu == 2) return gb * gb;
  return pow(gb, nu);
}

/* Radial flow: the speed a particle at speed r reaches after internal time
 * tau (gl = g tau); +INFINITY if it blows up. */
static inline double dsmc__radial_speed(double theta, double gl, double r) {
  if (!(r > 0)) return r;
  return r * exp(dsmc__radial_log_factor(theta, gl, r * r));
}

#endif
