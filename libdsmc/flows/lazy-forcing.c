/* The lazy flows' state: set-up, the epoch's scale, flushes and sweeps
 * (lazy-forcing.h); the deviate buffers are in lazy-deviates.c. */
#include "lazy-forcing.h"

#include <stdlib.h>

/* The margin as a fraction of the speed bound: a larger one lowers the
 * acceptance (by 1 / (1 + f) for nu = 1), a smaller one sweeps more often
 * (the interval goes like f^2).  Measured on wn-hard-2d: see doc/results.md,
 * "Forced scenes". */
#define DSMC_LAZY_MARGIN 0.5
/* The radial flow's, likewise: its sweeps are cheaper (no deviate, no
 * square root for theta = 2) and its drift is deterministic.  nf-theta2-hard
 * (callgrind, 20 collisions per particle): 0.5, 0.25, 0.12, 0.06, 0.03 gave
 * 448, 401, 357, 353, 424 M instructions. */
#define DSMC_LAZY_RADIAL_MARGIN 0.1
/* The Brownian margin's floor (nu > 0): at most this many sweep intervals
 * per mean time between a particle's candidates (see noise_margin). */
#define DSMC_LAZY_SWEEPS_PER_CANDIDATE 64.0

int dsmc__lazy_init(dsmc_lazy *lz, size_t n, double D, gsl_rng *rng) {
  *lz = (dsmc_lazy){.active = 1, .D = D, .rng = rng, .sweep_every = INFINITY,
                    .next_sweep = INFINITY};
  lz->t_last = calloc(n ? n : 1, sizeof *lz->t_last);
  return lz->t_last ? 0 : DSMC_ENOMEM; /* buffers start empty */
}

int dsmc__lazy_init_radial(dsmc_lazy *lz, size_t n, double gamma, double theta, gsl_rng *rng) {
  int st = dsmc__lazy_init(lz, n, 0, rng); /* rng: the gaps between candidates */
  lz->radial = 1;
  lz->gamma = gamma;
  lz->theta = theta;
  return st;
}

/* q(r) = r^(1-theta) / (1-theta): the flow adds g per unit internal time. */
static double radial_q(double theta, double r) {
  return theta == 2 ? -1 / r : pow(r, 1 - theta) / (1 - theta);
}

/* Radial, nu > 0: the margin covers the growth of a particle at speed vmax
 * until the next sweep: q(vmax + margin) - q(vmax) = g sweep_every. */
static void radial_schedule(dsmc_lazy *lz, double vmax) {
  lz->margin = DSMC_LAZY_RADIAL_MARGIN * vmax;
  lz->sweep_every = vmax > 0 ? (radial_q(lz->theta, vmax + lz->margin) - radial_q(lz->theta, vmax)) / lz->g
                             : INFINITY;
}

void dsmc__lazy_free(dsmc_lazy *lz) {
  free(lz->t_last);
  lz->t_last = NULL;
}

/* nu < 0: an epoch of the Brownian flow ends (the next batch renormalises)
 * once the noise has added this variance per component, in units of the
 * v0^2 = 1 the pass at its start left (below). */
#define DSMC_LAZY_EPOCH_VARIANCE 16.0

/* The smallest Brownian margin m for which a sweep interval, m^2 / (z^2
 * kappa), is at least 1/K of a particle's mean time between candidates under
 * a majorant of speeds up to m, 1 / (beta (2 m)^nu):
 *     m = (z^2 kappa / (K beta 2^nu))^(1 / (2 + nu)).
 * A margin proportional to vmax alone makes the physical sweep interval go
 * like vmax_phys^2 / D: when the noise outruns the collisions, as it does
 * whenever the gas is cold for its D, batches shrink with the gas.  In a
 * large gas that never lasts, but the relative velocities of N particles in
 * d dimensions move as a Brownian motion of dimension (N - 1) d between
 * collisions, and for (N - 1) d <= 2 its radius comes arbitrarily close to
 * 0 (for N = 2, d = 1 it hits 0: g changes sign): with such a margin the
 * batches then shrink without bound, the run stalls or its physical time
 * stops below the rounding of t.  With the floor the physical sweep interval
 * is at least (2 z^2 D)^(-1/3) (2 K beta)^(-2/3) for hard spheres, whatever
 * the scale, and has a floor for every nu > 0.  0 when beta is unset. */
static double noise_margin(const dsmc_lazy *lz, double z, double nu) {
  if (!(lz->beta > 0)) return 0;
  return pow(z * z * lz->kappa / (DSMC_LAZY_SWEEPS_PER_CANDIDATE * lz->beta * exp2(nu)),
             1 / (2 + nu));
}

/* Internal variance per internal time: physical v = s u and physical time
 * t = tau s^-nu, so Var(du) = 2 D dt / s^2 = 2 D s^-(2+nu) dtau.
 * nu > 0: an untouched particle moves by |w|, |w|^2 ~ kappa lag chi^2_d;
 * a particle just touched, at speed <= vmax, stays below vmax + margin for
 * lag <= margin^2 / (z^2 kappa) but for P(chi_d > z): the sweep interval. */
void dsmc__lazy_set_scale(dsmc_lazy *lz, int d, double nu, double log_scale, double vmax) {
  if (lz->radial) {
    lz->g = lz->gamma * exp((lz->theta - 1 - nu) * log_scale);
    lz->kappa = lz->zk = 0;
    if (nu > 0) radial_schedule(lz, vmax);
    else lz->margin = 0, lz->sweep_every = INFINITY; /* the majorant needs no speed bound */
    lz->next_sweep = lz->sweep_every;
    return;
  }
  lz->kappa = 2 * lz->D * exp(-(2 + nu) * log_scale);
  lz->zk = dsmc__lazy_drift_sigmas(d) * sqrt(lz->kappa);
  if (nu > 0) {
    double z = dsmc__lazy_drift_sigmas(d);
    lz->margin = fmax(DSMC_LAZY_MARGIN * vmax, noise_margin(lz, z, nu));
    lz->sweep_every = lz->margin * lz->margin / (z * z * lz->kappa);
    lz->next_sweep = lz->sweep_every;
  } else {
    /* nu < 0: the majorant (gcut v0)^nu holds for any speeds, but the v0 it
     * was taken at goes stale as the noise heats the gas, and with it the
     * acceptance (by (v0'/v0)^nu): in a gas cold for its D (a few particles
     * whose relative speed came near 0), a batch that waits for its
     * collisions could heat by 10^7 and take 10^7 candidates.  Ending the
     * epoch after a variance 16 v0^2 (v0 grown by at most ~6, the
     * acceptance down by at most 6^|nu|) keeps it; the expected change of
     * ln g over such an epoch of noise alone is > 0 even for N = 2, d = 1
     * (E ln|1 + 4 Z| = 0.75), so the epochs cannot shrink without bound.  A
     * large steady gas gains far less than v0^2 per batch: never binding. */
    lz->margin = 0;
    lz->sweep_every = lz->next_sweep = nu < 0 ? DSMC_LAZY_EPOCH_VARIANCE / lz->kappa : INFINITY;
  }
}

/* The flush's pass, with d a compile-time constant (the row loops unroll). */
static inline DSMC_ALWAYS_INLINE_ void flush_rows(dsmc_lazy_hot *h, double *v, size_t n, int d,
                                                 double t) {
  if (h->lz->radial)
    for (size_t i = 0; i < n; i++) {
      dsmc__lazy_touch_radial(h, v + i * (size_t)d, i, d, t);
      h->t_last[i] = 0;
    }
  else
    for (size_t i = 0; i < n; i++) {
      dsmc__lazy_touch(h, v + i * (size_t)d, i, d, t);
      h->t_last[i] = 0;
    }
}

void dsmc__lazy_flush(dsmc_lazy *lz, dsmc_store *store, double t) {
  const int d = store->d;
  const size_t n = store->n;
  double *v = store->v;
  dsmc_lazy_hot h = dsmc__lazy_hot_load(lz);
  switch (d) {
  case 1: flush_rows(&h, v, n, 1, t); break;
  case 2: flush_rows(&h, v, n, 2, t); break;
  case 3: flush_rows(&h, v, n, 3, t); break;
  default: flush_rows(&h, v, n, d, t);
  }
  h.touches = 0; /* a flush is counted apart */
  dsmc__lazy_hot_store(lz, &h);
  lz->flushes++;
  lz->now = 0;
  lz->next_sweep = lz->sweep_every;
}

/* Particle i, at speed s at its last touch t_i, is below
 * B = vmax + margin at every time up to the next sweep T (but for
 * P(chi_d > z)) if s + z sqrt(kappa (T - t_i)) <= B.  Those that fail are
 * touched now: then s <= vmax and T - now = sweep_every, which the margin
 * covers.  Most particles pass the first, square-root free test: speed at
 * most B/2 and lag at most (B/2)^2 / (z^2 kappa). */
/* Radial: with B = vmax + margin and T = now + sweep_every, particle i
 * (speed s at its touch t_i) stays below B up to T exactly if
 * q(s) + g (T - t_i) <= q(B); those that fail are touched in this sweep.  A touched
 * speed above vmax raises vmax, and with it B (by 1 + f) and T (earlier):
 * every particle that passed still passes, and each touched one, at speed
 * <= the new vmax, reaches at most the new B by the new T. */
static void radial_sweep(dsmc_lazy *lz, dsmc_store *store, double *vmax) {
  const int d = store->d;
  const size_t n = store->n;
  double *v = store->v;
  const double now = lz->now, th = lz->theta, g = lz->g;
  const double T = now + lz->sweep_every, qB = radial_q(th, *vmax + lz->margin);
  double vm2 = *vmax * *vmax;
  dsmc_lazy_hot h = dsmc__lazy_hot_load(lz);
  const double inv_B = 1 / (*vmax + lz->margin);
  for (size_t i = 0; i < n; i++) {
    double *vi = v + i * (size_t)d, s2 = 0;
    for (int k = 0; k < d; k++) s2 += vi[k] * vi[k];
    if (th == 2) { /* q = -1/r: the test is s (1/B + g (T - t_i)) <= 1, squared */
      double c = inv_B + g * (T - h.t_last[i]);
      if (s2 * c * c <= 1) continue;
    } else if (!(s2 > 0) || radial_q(th, sqrt(s2)) + g * (T - h.t_last[i]) <= qB)
      continue;
    dsmc__lazy_touch_radial(&h, vi, i, d, now);
    double a2 = 0;
    for (int k = 0; k < d; k++) a2 += vi[k] * vi[k];
    if (a2 > vm2) vm2 = a2;
  }
  dsmc__lazy_hot_store(lz, &h);
  *vmax = sqrt(vm2);
  radial_schedule(lz, *vmax);
  lz->sweeps++;
  lz->next_sweep = now + lz->sweep_every;
}

void dsmc__lazy_sweep(dsmc_lazy *lz, dsmc_store *store, double *vmax) {
  if (lz->radial) {
    radial_sweep(lz, store, vmax);
    return;
  }
  const int d = store->d;
  const size_t n = store->n;
  double *v = store->v;
  const double now = lz->now, T = now + lz->sweep_every, B = *vmax + lz->margin;
  const double z = dsmc__lazy_drift_sigmas(d), c2 = z * z * lz->kappa;
  const double half2 = 0.25 * B * B, t_quick = T - half2 / c2;
  double vm2 = *vmax * *vmax;
  dsmc_lazy_hot h = dsmc__lazy_hot_load(lz);
  for (size_t i = 0; i < n; i++) {
    double *vi = v + i * (size_t)d, s2 = 0;
    for (int k = 0; k < d; k++) s2 += vi[k] * vi[k];
    double ti = h.t_last[i];
    if (s2 <= half2 && ti >= t_quick) continue;
    if (sqrt(s2) + sqrt(c2 * (T - ti)) <= B) continue;
    dsmc__lazy_touch(&h, vi, i, d, now);
    double a2 = 0;
    for (int k = 0; k < d; k++) a2 += vi[k] * vi[k];
    if (a2 > vm2) vm2 = a2;
  }
  dsmc__lazy_hot_store(lz, &h);
  *vmax = sqrt(vm2);
  lz->sweeps++;
  lz->next_sweep = T;
}
