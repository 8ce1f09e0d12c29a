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
 * Not installed. */
#ifndef DSMC_LAZY_FORCING_H
#define DSMC_LAZY_FORCING_H

#include "dsmc-sdk.h"
#include "store.h"

/* Deviates per refill: a multiple of d for d = 1-6 and 8 (otherwise a
 * touch that finds fewer than d left drops them). */
#define DSMC_LAZY_BUF 240

typedef struct dsmc_lazy {
  int active;       /* a Brownian flow is applied lazily */
  double D;         /* physical noise strength: variance 2 D per unit physical time */
  double kappa;     /* internal variance per component per unit internal time */
  double zk;        /* nu > 0: z sqrt(kappa), z the drift bound in standard deviations */
  double *t_last;   /* per particle: internal time of its last update since the epoch */
  double now;       /* internal time since the epoch at the start of the batch */
  double margin;    /* nu > 0: the majorant uses vmax + margin (untouched particles) */
  double sweep_every; /* nu > 0: internal time between sweeps (INFINITY: none) */
  double next_sweep;  /* nu > 0: internal time of the next sweep */
  double dE;        /* sum of |v|^2 changes by increments since it was read (internal) */
  uint64_t touches; /* particles brought up to date by the loop and by sweeps */
  uint64_t flushes; /* passes that brought everyone up to date */
  uint64_t sweeps;  /* nu > 0: passes that kept the margin */
  uint64_t over_bound; /* nu != 0: candidates whose rate exceeded their bound */
  gsl_rng *rng;     /* the forcing's own stream */
  double gauss[DSMC_LAZY_BUF]; /* N(0, 1) deviates, used from the top */
  double expo[DSMC_LAZY_BUF];  /* Exp(1) deviates, likewise */
  unsigned ngauss, nexpo;      /* how many are left (0 after every step: snapshots) */
} dsmc_lazy;

/* Allocates t_last (zeroed); returns 0 or DSMC_ENOMEM. */
/* The drift bound in standard deviations (zk = z sqrt(kappa)) in d dimensions. */
static inline double dsmc__lazy_drift_sigmas(int d) { return 7 + sqrt((double)d); }

int dsmc__lazy_init(dsmc_lazy *lz, size_t n, double D, gsl_rng *rng);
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
} dsmc_lazy_hot;

static inline DSMC_ALWAYS_INLINE_ dsmc_lazy_hot dsmc__lazy_hot_load(dsmc_lazy *lz) {
  return (dsmc_lazy_hot){lz, lz->t_last, lz->kappa, lz->zk, 0, 0, lz->ngauss, lz->nexpo};
}

/* Writes the counters back. */
static inline DSMC_ALWAYS_INLINE_ void dsmc__lazy_hot_store(dsmc_lazy *lz, const dsmc_lazy_hot *h) {
  lz->dE += h->dE;
  lz->touches += h->touches;
  lz->ngauss = h->ngauss;
  lz->nexpo = h->nexpo;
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
  double g2 = 0;
  for (int k = 0; k < d; k++) {
    double x = v1[k] - v2[k];
    g2 += x * x;
  }
  double lag = (t - h->t_last[i]) + (t - h->t_last[j]);
  double gb = sqrt(g2) + h->zk * sqrt(lag);
  if (nu == 1) return gb;
  if (nu == 2) return gb * gb;
  return pow(gb, nu);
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
  double g2 = 0;
  for (int k = 0; k < d; k++) {
    double x = v1[k] - v2[k];
    g2 += x * x;
  }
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
  for (int k = 0; k < d; k++) {
    double x = vi[k], y = x + a * z[k];
    e += y * y - x * x;
    vi[k] = y;
  }
  h->dE += e;
  h->t_last[i] = t;
  h->touches++;
}

#endif
