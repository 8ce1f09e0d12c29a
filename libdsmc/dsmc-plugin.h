/* libdsmc plugin ABI, version DSMC_ABI_VERSION.
 *
 * A plugin is a libtool module that exports one descriptor,
 *     DSMC_PLUGIN(myname) = { DSMC_PLUGIN_HEADER, .kind = ..., ... };
 * which defines the symbol myname_LTX_dsmc_plugin (so that dlopen and
 * dlpreopen/static builds both find it).  The module's file name must be
 * myname.la / myname.so.
 *
 * Callbacks work on whole arrays: a kernel performs a batch of collision
 * candidates, a forcing advances all particles over dt.  The building blocks
 * below (random numbers, direction sampling, the collision rule, the
 * power-law rate with its majorant, the whole candidate loop) are static
 * inline, so a kernel that calls them with constant exponents gets a loop
 * specialised by the compiler, with no indirect call per collision.
 *
 * Stability rules: new descriptor fields only ever go at the end; the loader
 * accepts any struct_size >= the size of version 1 and the same abi_version. */
#ifndef DSMC_PLUGIN_H
#define DSMC_PLUGIN_H

#include <gsl/gsl_randist.h>
#include <gsl/gsl_rng.h>
#include <math.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>

#include "dsmc.h" /* status codes */

#ifdef __cplusplus
extern "C" {
#endif

#define DSMC_ABI_VERSION 1u
/* Largest dimension the inline building blocks handle (stack arrays). */
#define DSMC_MAX_DIM 16

typedef enum { DSMC_PLUGIN_KERNEL = 1, DSMC_PLUGIN_FORCING = 2 } dsmc_plugin_kind;

/* One numeric parameter.  def = DSMC_PARAM_UNSET means "no default: the
 * plugin decides from the other parameters" (e.g. soft: a or nu).  Values are
 * checked against [min, max] by the engine before init is called. */
typedef struct dsmc_param_spec {
  const char *name;
  double def;
  double min;
  double max;
  const char *help; /* unit and meaning, one line */
} dsmc_param_spec;
#define DSMC_PARAM_UNSET NAN
#define DSMC_PARAM_END {NULL, 0, 0, 0, NULL}

/* What a kernel tells the engine about itself at init. */
typedef struct dsmc_kernel_info {
  double nu;    /* rate ~ g^nu: the engine converts internal to physical time with it */
  double sigma; /* angular exponent, for reports and theory */
  double gcut;  /* relative-speed cut-off in units of v0 (0: none) */
} dsmc_kernel_info;

/* Passed to init.  params[k] is the value of the descriptor's k-th parameter
 * (default filled in, range checked).  On failure init writes a message to
 * err and returns a negative DSMC_E* status. */
typedef struct dsmc_plugin_ctx {
  int dim;
  size_t particles;
  const double *params;
  double alpha;            /* kernels: restitution coefficient */
  dsmc_kernel_info *kinfo; /* kernels: to be filled by init */
  char *err;
  size_t errlen;
} dsmc_plugin_ctx;

/* ---- collision batches --------------------------------------------------
 * Velocities are kept in internal units, O(1): physical v = exp(log_scale) v.
 * The engine rescales to <v^2> = d/2 (v0 = 1) and zero total momentum
 * whenever the energy has drifted (not before every batch: job->v0 is the
 * current internal thermal speed, within a few per cent of 1; job->vmax a
 * valid upper bound of the speeds).  Internal time tau runs
 * with the internal rates: a pair collides at rate beta_sigma g^nu / (N-1)
 * with g the internal relative speed. */
typedef struct dsmc_collide_job {
  /* in */
  double *v;         /* n x dim, row-major */
  size_t n;
  int dim;
  double p;          /* (1 + alpha) / 2 */
  double tau_max;    /* internal-time budget of this batch */
  uint64_t max_coll; /* stop after this many accepted collisions */
  double vmax;       /* upper bound of max_i |v_i| (engine computes it; kernels
                      * raise it when a collision exceeds it) */
  double v0;         /* current internal thermal speed sqrt(2<v^2>/d), close to 1:
                      * the unit of the cut-off gcut */
  gsl_rng *rng;      /* the kernel's own stream (dsmc's xoshiro256++ type) */
  /* out (the kernel adds to them) */
  double tau;        /* internal time elapsed */
  uint64_t ncand;    /* candidate pairs tried */
  uint64_t ncoll;    /* collisions performed */
  double gn2_sum;    /* sum of (g.n)^2 over collisions: energy loss / (2pq) */
} dsmc_collide_job;

/* ---- forcing steps ------------------------------------------------------ */
typedef struct dsmc_forcing_job {
  double *v;         /* n x dim internal velocities, may be modified */
  size_t n;
  int dim;
  double log_scale;  /* in/out: physical v = exp(log_scale) * v */
  double dt;         /* physical duration of this sub-step */
  gsl_rng *rng;      /* the forcing's own stream */
  double dv2;        /* out: change of physical <v^2> this sub-step */
  char *err;         /* on failure: a message for the user (may stay empty) */
  size_t errlen;
} dsmc_forcing_job;

typedef struct dsmc_plugin {
  uint32_t abi_version; /* DSMC_ABI_VERSION */
  uint32_t struct_size; /* sizeof(dsmc_plugin) as compiled */
  int kind;             /* dsmc_plugin_kind */
  const char *name;
  const char *summary;  /* one line */
  const dsmc_param_spec *params; /* terminated by DSMC_PARAM_END */
  int (*init)(const dsmc_plugin_ctx *ctx, void **state);
  void (*destroy)(void *state);
  /* kernels (required for DSMC_PLUGIN_KERNEL) */
  int (*collide)(void *state, dsmc_collide_job *job);
  /* forcings (advance required for DSMC_PLUGIN_FORCING) */
  int (*advance)(void *state, dsmc_forcing_job *job);
  /* optional: largest stable physical dt for the current velocities
   * (job->dt unused); return INFINITY when there is no limit. */
  double (*max_dt)(void *state, const dsmc_forcing_job *job);
} dsmc_plugin;

#define DSMC_PLUGIN_HEADER .abi_version = DSMC_ABI_VERSION, .struct_size = sizeof(dsmc_plugin)
#define DSMC_PLUGIN(name) \
  extern const dsmc_plugin name##_LTX_dsmc_plugin; \
  const dsmc_plugin name##_LTX_dsmc_plugin

/* ---- random numbers ---------------------------------------------------------
 * Every gsl_rng handed to a plugin is of dsmc's xoshiro256++ type; these
 * read its state directly (no indirect call), and gsl_ran_* works on the
 * same generator for everything else. */
typedef struct dsmc_xoshiro_state { uint64_t s[4]; } dsmc_xoshiro_state;

/* Host side (exported by libdsmc, for tests and hosts that drive the
 * building blocks themselves): the generator type, and stream k of a seed. */
const gsl_rng_type *dsmc_rng_type(void);
gsl_rng *dsmc_rng_stream(uint64_t seed, unsigned stream);
/* Stream k of replica block `replica` (system.stream): block b starts b long
 * jumps (2^192 steps each) after the seed's state, stream k a further k jumps
 * (2^128 each), so no two (replica, stream) sequences overlap.  Replica 0 is
 * dsmc_rng_stream(); reaching block b costs b long jumps (about 1 us each). */
gsl_rng *dsmc_rng_replica_stream(uint64_t seed, uint64_t replica, unsigned stream);

static inline uint64_t dsmc_rotl64_(uint64_t x, int k) { return (x << k) | (x >> (64 - k)); }

static inline uint64_t dsmc_rng_u64(gsl_rng *r) {
  uint64_t *s = ((dsmc_xoshiro_state *)r->state)->s;
  uint64_t result = dsmc_rotl64_(s[0] + s[3], 23) + s[0];
  uint64_t t = s[1] << 17;
  s[2] ^= s[0];
  s[3] ^= s[1];
  s[1] ^= s[2];
  s[0] ^= s[3];
  s[2] ^= t;
  s[3] = dsmc_rotl64_(s[3], 45);
  return result;
}
/* Uniform on [0, 1), 53 bits. */
static inline double dsmc_rng_u01(gsl_rng *r) { return (double)(dsmc_rng_u64(r) >> 11) * 0x1.0p-53; }
/* Uniform on (0, 1]: safe for log(). */
static inline double dsmc_rng_u01_pos(gsl_rng *r) {
  return ((double)(dsmc_rng_u64(r) >> 11) + 1.0) * 0x1.0p-53;
}
/* Uniform integer in [0, n), by the multiply-high method (bias < n / 2^64). */
static inline size_t dsmc_rng_index(gsl_rng *r, size_t n) {
  return (size_t)(((unsigned __int128)dsmc_rng_u64(r) * n) >> 64);
}

/* ---- directions ------------------------------------------------------------- */
/* Uniform point on the unit circle / sphere (Marsaglia), no trig. */
static inline void dsmc_unit2(gsl_rng *r, double *e) {
  double x, y, s;
  do {
    x = 2 * dsmc_rng_u01(r) - 1;
    y = 2 * dsmc_rng_u01(r) - 1;
    s = x * x + y * y;
  } while (s >= 1 || s == 0);
  e[0] = (x * x - y * y) / s;
  e[1] = 2 * x * y / s;
}
static inline void dsmc_unit3(gsl_rng *r, double *e) {
  double x, y, s;
  do {
    x = 2 * dsmc_rng_u01(r) - 1;
    y = 2 * dsmc_rng_u01(r) - 1;
    s = x * x + y * y;
  } while (s >= 1);
  double f = 2 * sqrt(1 - s);
  e[0] = x * f;
  e[1] = y * f;
  e[2] = 1 - 2 * s;
}
/* Uniform unit vector in any dimension (normalised Gaussian). */
static inline void dsmc_unit_any(gsl_rng *r, int d, double *e) {
  double s;
  do {
    s = 0;
    for (int k = 0; k < d; k++) {
      e[k] = gsl_ran_gaussian_ziggurat(r, 1.0);
      s += e[k] * e[k];
    }
  } while (s == 0);
  s = 1 / sqrt(s);
  for (int k = 0; k < d; k++) e[k] *= s;
}
static inline void dsmc_unit(gsl_rng *r, int d, double *e) {
  if (d == 1) e[0] = 1;
  else if (d == 2) dsmc_unit2(r, e);
  else if (d == 3) dsmc_unit3(r, e);
  else dsmc_unit_any(r, d, e);
}

/* u = |g_hat . n| for n drawn with weight |g_hat . n|^sigma on the sphere:
 * u^2 ~ Beta((sigma+1)/2, (d-1)/2) (d >= 2).  Closed forms where they exist:
 * d = 3: u = U^(1/(sigma+1)); d = 2, sigma = 1: u = sqrt(1 - U^2);
 * d = 2, sigma = 0: u = |cos(pi U)|. */
static inline double dsmc_sample_u(gsl_rng *r, int d, double sigma) {
  if (d == 3) {
    double U = dsmc_rng_u01_pos(r);
    if (sigma == 0) return U;
    if (sigma == 1) return sqrt(U);
    return pow(U, 1 / (sigma + 1));
  }
  if (d == 2 && sigma == 1) {
    double U = dsmc_rng_u01(r);
    return sqrt(1 - U * U);
  }
  if (d == 2 && sigma == 0) {
    double e[2];
    dsmc_unit2(r, e);
    return fabs(e[0]);
  }
  double x = gsl_ran_beta(r, 0.5 * (sigma + 1), 0.5 * (d - 1));
  return sqrt(x);
}

/* The collision rule: with n the impact direction and gn = g.n,
 * v1 -= p gn n, v2 += p gn n.  Momentum is conserved and v1^2 + v2^2 drops
 * by 2 p q gn^2. */
static inline void dsmc_apply_kick(double *v1, double *v2, const double *dv, int d) {
  for (int k = 0; k < d; k++) {
    v1[k] -= dv[k];
    v2[k] += dv[k];
  }
}

/* Computes dv = p (g.n) n for the pair's relative velocity g (|g|^2 = g2),
 * with n drawn from the |g_hat.n|^sigma law.  Returns (g.n)^2.
 * Fast exact paths: d = 1 (n = 1); sigma = 0 (n isotropic, independent of g);
 * d = 3, sigma = 1 (hard spheres: elastic post-collision relative velocity is
 * isotropic, so (g.n) n = (g - |g| w) / 2 with w uniform on the sphere). */
static inline double dsmc_sample_kick(gsl_rng *r, int d, double sigma, double p,
                                      const double *g, double g2, double *dv) {
  if (d == 1) {
    dv[0] = p * g[0];
    return g2;
  }
  if (sigma == 0) {
    double nn[DSMC_MAX_DIM], gn = 0;
    dsmc_unit(r, d, nn);
    for (int k = 0; k < d; k++) gn += g[k] * nn[k];
    for (int k = 0; k < d; k++) dv[k] = p * gn * nn[k];
    return gn * gn;
  }
  double gabs = sqrt(g2);
  if (gabs == 0) {
    for (int k = 0; k < d; k++) dv[k] = 0;
    return 0;
  }
  if (d == 3 && sigma == 1) {
    double w[3], gn2 = 0;
    dsmc_unit3(r, w);
    for (int k = 0; k < 3; k++) {
      double h = 0.5 * (g[k] - gabs * w[k]); /* = (g.n) n */
      dv[k] = p * h;
      gn2 += h * h;
    }
    return gn2;
  }
  double u = dsmc_sample_u(r, d, sigma);
  double s = sqrt(fmax(0.0, 1 - u * u));
  if (d == 2) {
    /* n = u g_hat + s e, e = +-(perpendicular of g_hat); (g.n) n = u(u g + s g_perp) */
    double sign = (dsmc_rng_u64(r) >> 63) ? 1.0 : -1.0;
    double gp0 = -sign * g[1], gp1 = sign * g[0];
    dv[0] = p * u * (u * g[0] + s * gp0);
    dv[1] = p * u * (u * g[1] + s * gp1);
    return u * u * g2;
  }
  /* any d: e uniform on the sphere orthogonal to g_hat (projected Gaussian) */
  double e[DSMC_MAX_DIM], eg, en;
  do {
    double w[DSMC_MAX_DIM];
    dsmc_unit_any(r, d, w);
    eg = 0;
    for (int k = 0; k < d; k++) eg += w[k] * g[k];
    eg /= g2;
    en = 0;
    for (int k = 0; k < d; k++) {
      e[k] = w[k] - eg * g[k];
      en += e[k] * e[k];
    }
  } while (en < 1e-20);
  en = 1 / sqrt(en);
  for (int k = 0; k < d; k++) dv[k] = p * gabs * u * (u * g[k] / gabs + s * e[k] * en);
  return u * u * g2;
}

/* g^nu from g^2, with the cheap cases spelled out for constant nu. */
static inline double dsmc_pow_g(double g2, double nu) {
  if (nu == 0) return 1;
  if (nu == 1) return sqrt(g2);
  if (nu == 2) return g2;
  if (nu == -1) return 1 / sqrt(g2);
  if (nu == -2) return 1 / g2;
  return pow(g2, 0.5 * nu);
}

/* A true majorant of g^nu over all pairs.  nu > 0: g <= 2 vmax (momentum is
 * zero in internal units, but the bound |v_i| + |v_j| <= 2 vmax needs no such
 * assumption); nu = 0: 1; nu < 0: the rate is cut to zero below gcut, so
 * gcut^nu bounds it. */
static inline double dsmc_majorant(double nu, double vmax, double gcut) {
  if (nu == 0) return 1;
  if (nu > 0) return pow(2 * vmax, nu);
  return pow(gcut, nu);
}

/* Draws the number of candidates of a Poisson process of rate `rate` over a
 * window `w`, and when the loop stops at candidate k of K (k <= K), the exact
 * time of that candidate (k-th order statistic of K uniforms).  This must be
 * drawn also for k == K: restarting from the stopping candidate's time is
 * exact only if the rest of the window is always discarded; jumping to the
 * window's end when k == K would keep the knowledge "no further candidate
 * in this window" only in that case and bias the clock (time runs ~1% slow
 * per stop at batches of N/2 collisions, measured by test-maxwell-cooling). */
static inline double dsmc_time_of_kth_(gsl_rng *r, uint64_t k, uint64_t K, double w) {
  if (k > K || K == 0) return w;
  return w * gsl_ran_beta(r, (double)k, (double)(K - k + 1));
}

/* A row of d doubles may straddle two cache lines: fetch both ends. */
static inline void dsmc_prefetch_row_(const double *row, int d) {
  __builtin_prefetch(row, 1);
  __builtin_prefetch(row + d - 1, 1);
}

/* The candidate loop of the Kac/Bird process, exact in continuous time.
 * Candidates form a Poisson process of rate N M / 2 (M = majorant of
 * g^nu); each is a uniform distinct pair, accepted with g^nu / M.  Time is
 * advanced in windows: the number of candidates in a window is Poisson, and
 * when the loop stops inside a window (collision budget reached, or a
 * collision raised vmax and so the majorant), the stopping candidate's time
 * is drawn from its conditional law and the process restarts from there
 * (strong Markov property), so no exponential deviate is needed per
 * candidate.  nu, sigma are meant to be compile-time constants. */
static inline __attribute__((always_inline)) int
dsmc_collide_powerlaw(dsmc_collide_job *job, const int d, const double nu,
                      const double sigma, const double gcut, const double beta_sigma) {
  gsl_rng *r = job->rng;
  double *restrict v = job->v;
  const size_t n = job->n;
  const double p = job->p;
  double vmax = job->vmax;
  const double gcut_v = gcut * job->v0; /* gcut is in units of the current v0 */
  const double gcut2 = gcut_v * gcut_v;
  /* counters in locals: stores through job would alias v */
  double tau = job->tau, gn2_sum = 0;
  uint64_t ncoll = job->ncoll, ncand = 0;
  const uint64_t max_coll = job->max_coll;
  const double tau_max = job->tau_max;
  /* candidate pairs are drawn DSMC_PREFETCH ahead and their rows prefetched,
   * so that the cache misses of large N overlap; pairs are uniform and
   * independent of the state, so drawing them early changes nothing */
  enum { DSMC_PREFETCH = 32 };
  size_t ring_i[DSMC_PREFETCH], ring_j[DSMC_PREFETCH];
  if (n < 2) {
    job->tau += job->tau_max;
    return 0;
  }
  for (int k = 0; k < DSMC_PREFETCH; k++) {
    size_t i = dsmc_rng_index(r, n), j = dsmc_rng_index(r, n - 1);
    ring_i[k] = i;
    ring_j[k] = j + (j >= i);
    dsmc_prefetch_row_(v + ring_i[k] * (size_t)d, d);
    dsmc_prefetch_row_(v + ring_j[k] * (size_t)d, d);
  }
  unsigned slot = 0;
  while (tau < tau_max && ncoll < max_coll) {
    double M = dsmc_majorant(nu, vmax, gcut_v);
    double rate = 0.5 * (double)n * beta_sigma * M; /* candidates per unit tau */
    double remaining = tau_max - tau;
    if (!(rate > 0)) { /* frozen gas (all v = 0): nothing can happen */
      if (isinf(remaining)) return DSMC_ENUMERIC;
      tau = tau_max;
      break;
    }
    /* window: about n/2 candidates, or the rest of the budget */
    double w = 0.5 * (double)n / rate;
    int last_window = 0;
    if (w >= remaining) {
      w = remaining;
      last_window = 1;
    }
    uint64_t K = gsl_ran_poisson(r, rate * w);
    uint64_t k = 0;
    int stop = 0;
    while (k < K) {
      k++;
      size_t i = ring_i[slot], j = ring_j[slot];
      {
        size_t ni = dsmc_rng_index(r, n), nj = dsmc_rng_index(r, n - 1);
        nj += (nj >= ni);
        ring_i[slot] = ni;
        ring_j[slot] = nj;
        dsmc_prefetch_row_(v + ni * (size_t)d, d);
        dsmc_prefetch_row_(v + nj * (size_t)d, d);
        slot = (slot + 1) % DSMC_PREFETCH;
      }
      double *v1 = v + i * (size_t)d, *v2 = v + j * (size_t)d;
      double g[DSMC_MAX_DIM], g2 = 0;
      for (int c = 0; c < d; c++) {
        g[c] = v1[c] - v2[c];
        g2 += g[c] * g[c];
      }
      if (nu == 1) { /* accept if u M < g, i.e. (u M)^2 < g^2: no sqrt on rejection */
        double uM = dsmc_rng_u01(r) * M;
        if (uM * uM >= g2) continue;
      } else if (nu == 2) {
        if (dsmc_rng_u01(r) * M >= g2) continue;
      } else if (nu != 0) {
        if (nu < 0 && g2 < gcut2) continue;
        double acc = dsmc_pow_g(g2, nu) / M;
        if (dsmc_rng_u01(r) >= acc) continue;
      }
      double dv[DSMC_MAX_DIM];
      gn2_sum += dsmc_sample_kick(r, d, sigma, p, g, g2, dv);
      dsmc_apply_kick(v1, v2, dv, d);
      ncoll++;
      if (nu > 0) {
        double a2 = 0, b2 = 0;
        for (int c = 0; c < d; c++) {
          a2 += v1[c] * v1[c];
          b2 += v2[c] * v2[c];
        }
        double m2 = a2 > b2 ? a2 : b2;
        if (m2 > vmax * vmax) {
          vmax = sqrt(m2);
          stop = 1; /* majorant must grow: restart the window */
        }
      }
      if (ncoll >= max_coll) stop = 1;
      if (stop) break;
    }
    ncand += k;
    if (stop) { /* also for k == K: see dsmc_time_of_kth_ (clock bias otherwise) */
      tau += dsmc_time_of_kth_(r, k, K, w);
    } else {
      tau += w;
      if (last_window) tau = tau_max; /* exact end, no rounding drift */
    }
  }
  job->tau = tau;
  job->ncoll = ncoll;
  job->ncand += ncand;
  job->gn2_sum += gn2_sum;
  job->vmax = vmax;
  return 0;
}

/* ---- forcing building blocks ---- */
/* <v^2> over the particles (units of v). */
static inline double dsmc_mean_v2(const double *v, size_t n, int d) {
  double s = 0;
  for (size_t i = 0; i < n * (size_t)d; i++) s += v[i] * v[i];
  return s / (double)n;
}

/* Removes the centre-of-mass velocity (a forcing that acts on particles one
 * by one creates some at finite N) and returns the new <v^2>. */
static inline double dsmc_remove_momentum(double *v, size_t n, int d) {
  double mean[DSMC_MAX_DIM] = {0};
  for (size_t i = 0; i < n; i++)
    for (int k = 0; k < d; k++) mean[k] += v[i * (size_t)d + k];
  for (int k = 0; k < d; k++) mean[k] /= (double)n;
  double s = 0;
  for (size_t i = 0; i < n; i++)
    for (int k = 0; k < d; k++) {
      double x = v[i * (size_t)d + k] -= mean[k];
      s += x * x;
    }
  return s / (double)n;
}

/* beta_s = <|a_hat.n|^s> over the d-sphere (physics.md); 1 in d = 1. */
static inline double dsmc_beta_s(int d, double s) {
  if (d == 1) return 1;
  return exp(lgamma(0.5 * d) + lgamma(0.5 * (s + 1)) - 0.5 * log(M_PI) - lgamma(0.5 * (s + d)));
}

/* The usual kernel body: picks a loop specialised at compile time for the
 * common (d, nu, sigma), otherwise the general one.  A kernel's collide
 * callback can be just this call. */
static inline int dsmc_collide_dispatch(dsmc_collide_job *job, double nu, double sigma,
                                        double gcut, double beta_sigma) {
#define DSMC_CASE_(D, NU, SIG) \
  if (job->dim == D && nu == NU && sigma == SIG) \
    return dsmc_collide_powerlaw(job, D, NU, SIG, gcut, beta_sigma);
  DSMC_CASE_(3, 1.0, 1.0) DSMC_CASE_(2, 1.0, 1.0) DSMC_CASE_(1, 1.0, 1.0)
  DSMC_CASE_(3, 0.0, 0.0) DSMC_CASE_(2, 0.0, 0.0) DSMC_CASE_(1, 0.0, 0.0)
  DSMC_CASE_(3, 0.0, 1.0) DSMC_CASE_(2, 0.0, 1.0)
#undef DSMC_CASE_
  if (job->dim == 1) return dsmc_collide_powerlaw(job, 1, nu, 0.0, gcut, beta_sigma);
  if (job->dim == 2) return dsmc_collide_powerlaw(job, 2, nu, sigma, gcut, beta_sigma);
  if (job->dim == 3) return dsmc_collide_powerlaw(job, 3, nu, sigma, gcut, beta_sigma);
  return dsmc_collide_powerlaw(job, job->dim, nu, sigma, gcut, beta_sigma);
}

/* State of a power-law kernel; the built-ins all use it. */
typedef struct dsmc_powerlaw_kernel {
  double nu, sigma, gcut, beta_sigma;
} dsmc_powerlaw_kernel;

/* Checks (nu, sigma, gcut), fills the state and the engine's kernel info.
 * Returns 0, or a negative status with a message in ctx->err. */
static inline int dsmc_powerlaw_init(const dsmc_plugin_ctx *ctx, double nu, double sigma,
                                     double gcut, void **state) {
  char *err = ctx->err;
  size_t len = ctx->errlen;
  if (ctx->dim < 1 || ctx->dim > DSMC_MAX_DIM) {
    snprintf(err, len, "dimension %d outside 1..%d", ctx->dim, DSMC_MAX_DIM);
    return DSMC_EINVAL;
  }
  if (!(sigma > -1) || !isfinite(sigma)) {
    snprintf(err, len, "sigma = %g: the angular law |g.n|^sigma is normalisable only for "
             "sigma > -1", sigma);
    return DSMC_ERANGE;
  }
  if (!isfinite(nu)) {
    snprintf(err, len, "nu = %g is not finite", nu);
    return DSMC_ERANGE;
  }
  if (nu < 0 && !(gcut > 0)) {
    snprintf(err, len, "nu = %g < 0: g^nu has no bound as g -> 0; set the cut-off gcut > 0 "
             "(collisions with g < gcut v0 are dropped)", nu);
    return DSMC_ERANGE;
  }
  dsmc_powerlaw_kernel *k = (dsmc_powerlaw_kernel *)malloc(sizeof *k);
  if (!k) {
    snprintf(err, len, "out of memory");
    return DSMC_ENOMEM;
  }
  k->nu = nu;
  k->sigma = ctx->dim == 1 ? 0.0 : sigma; /* d = 1: n = +-1, the angle has no meaning */
  k->gcut = nu < 0 ? gcut : 0;
  k->beta_sigma = dsmc_beta_s(ctx->dim, k->sigma);
  if (ctx->kinfo) {
    ctx->kinfo->nu = nu;
    ctx->kinfo->sigma = sigma;
    ctx->kinfo->gcut = k->gcut;
  }
  *state = k;
  return 0;
}

static inline int dsmc_powerlaw_collide(void *state, dsmc_collide_job *job) {
  const dsmc_powerlaw_kernel *k = (const dsmc_powerlaw_kernel *)state;
  return dsmc_collide_dispatch(job, k->nu, k->sigma, k->gcut, k->beta_sigma);
}

static inline void dsmc_powerlaw_destroy(void *state) { free(state); }

#ifdef __cplusplus
}
#endif
#endif
