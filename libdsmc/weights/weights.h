/* The weights stage: the engine of the weighted-particle mode (stochastic
 * weighted particle method): the particle store with weights, the pair
 * loop, splitting toward a target weight, the moment-preserving reduction,
 * the histogram's batch-means errors.  Uses core/ only; the sim stage runs
 * it (sim/weighted.c) when the scene has a [weights] section, and the plain
 * process never enters it.  Not installed (doc/design.md, "Weighted
 * particles"). */
#ifndef DSMC_WEIGHTS_H
#define DSMC_WEIGHTS_H

#include <signal.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>

#include "core/core.h"

/* ---- what the [weights] section asks (scene/scene-weights.c reads it) ---- */
typedef struct dsmc_wplan {
  int active;          /* the scene has a [weights] section */
  size_t cap;          /* weights.particles: most particles at once */
  double per_ln_c;     /* weights.per_ln_c: tail particles per unit of ln c */
  double tail_from;    /* weights.tail_from: c where splitting starts */
  double split_to;     /* weights.split_to: c beyond which nothing is split */
  double merge_cell;   /* weights.merge_cell: bulk merge cell side, units of v0 */
  double tail_cell;    /* weights.tail_cell: tail merge cell, in ln c and in direction */
  int group;           /* weights.group: particles merged into two at a time */
  double reduce_to;    /* weights.reduce_to: a reduction stops at this fraction of cap */
  int split_max;       /* weights.split_max: most copies one split makes */
  double source_piece; /* weights.source_piece: most weight an energy-source event moves, x N */
} dsmc_wplan;

/* Bytes one particle of the cap takes (velocities, weight, selection
 * tree, reduction scratch; the speed-biased trees for nu > 0). */
double dsmc__weights_bytes_per_particle(int d, double nu);

/* ---- weight-proportional selection (fenwick.c) ---- */
typedef struct dsmc_fenwick {
  size_t size; /* a power of two >= the capacity */
  double *t;
} dsmc_fenwick;
int dsmc__fenwick_init(dsmc_fenwick *f, size_t capacity);
void dsmc__fenwick_free(dsmc_fenwick *f);
void dsmc__fenwick_build(dsmc_fenwick *f, const double *w, size_t n);
void dsmc__fenwick_add(dsmc_fenwick *f, size_t i, double dw);
/* The index whose cumulative weight interval holds x (0 <= x < total). */
size_t dsmc__fenwick_find(const dsmc_fenwick *f, double x);
double dsmc__fenwick_total(const dsmc_fenwick *f);

/* ---- the weighted store (wstore.c) ---- */
typedef struct dsmc_wstore {
  int d;
  size_t n, cap, alloc; /* particles now, the user's cap, arrays' length */
  double *v;            /* internal velocities n x d */
  double *w;            /* weights; their sum is W */
  double W;
  double log_scale;     /* physical v = exp(log_scale) v */
  double e2;            /* sum w |v|^2 (internal), tracked exactly */
  double vmax;          /* bound of max |v| */
  dsmc_fenwick fw;
} dsmc_wstore;
int dsmc__wstore_init(dsmc_wstore *s, int d, size_t cap, size_t alloc);
void dsmc__wstore_free(dsmc_wstore *s);
/* Zero momentum, internal <v^2> = d/2 (the scale into log_scale); sums,
 * vmax and the selection tree from scratch. */
int dsmc__wstore_normalise(dsmc_wstore *s);
/* Appends a particle (room checked by the caller); returns its index. */
size_t dsmc__wstore_append(dsmc_wstore *s, const double *v, double w);
/* Internal <v^2> per unit weight and the internal thermal speed. */
static inline double dsmc__wstore_u2(const dsmc_wstore *s) { return s->e2 / s->W; }
double dsmc__wstore_v0(const dsmc_wstore *s);

/* ---- split targets (wsplit.c) ---- */
typedef struct dsmc_wtarget {
  double ln_from;   /* ln tail_from */
  double per_bin;   /* target particles per bin */
  size_t nbins;     /* bins of width 1/DSMC_WBINS_PER_LN in ln c up to split_to */
  double *mass;     /* weight per bin at the last pass (a fraction of W) */
  int split_max;
} dsmc_wtarget;
#define DSMC_WBINS_PER_LN 4
int dsmc__wtarget_init(dsmc_wtarget *t, const dsmc_wplan *wp);
void dsmc__wtarget_free(dsmc_wtarget *t);
/* The tail's weight per bin, from the particles as they are. */
void dsmc__wtarget_update(dsmc_wtarget *t, const dsmc_wstore *s);
/* Splits particle i into equal copies at its velocity when its weight
 * exceeds twice its bin's target; at most `room` new particles.  Returns
 * the copies added. */
size_t dsmc__wtarget_split(const dsmc_wtarget *t, dsmc_wstore *s, size_t i, double inv_v0,
                           size_t room);

/* ---- snapshots (wsave.c, whist.c) ---- */
struct reader;
/* The store (count, velocities, weights, sums, scale, bound) and the split
 * targets; restore rebuilds the selection tree.  DSMC_EIO with a message
 * naming path when the saved state does not fit the scene's arrays. */
void dsmc__wstore_save(FILE *fp, const dsmc_wstore *s, const dsmc_wtarget *t);
int dsmc__wstore_restore(struct reader *r, dsmc_wstore *s, dsmc_wtarget *t, char *err,
                         const char *path);

/* ---- the reduction (wmerge.c, wreduce.c) ---- */
/* Replaces the m >= 3 particles idx[0..m-1] by two at idx[0], idx[1], each
 * of half the group's weight, at u +- x (u the group's mean velocity): mass,
 * momentum and energy of the group are kept exactly (up to rounding), and
 * in d >= 2 also its mean |v|^4 where the geometry allows (wmerge.c); dir
 * (a unit vector) picks the free direction of x.  The other members get
 * weight 0. */
void dsmc__wmerge_group(int d, double *v, double *w, const size_t *idx, size_t m,
                        const double *dir);
typedef struct dsmc_wreduce_stats {
  uint64_t reductions, groups;
  double merged; /* particles removed */
} dsmc_wreduce_stats;
typedef struct dsmc_wreduce {
  uint64_t *key, *tmpkey; /* cell keys, radix-sorted with the indices */
  size_t *idx, *tmpidx;
  size_t alloc;
} dsmc_wreduce;
int dsmc__wreduce_init(dsmc_wreduce *r, size_t alloc);
void dsmc__wreduce_free(dsmc_wreduce *r);
/* Brings the count to about reduce_to x cap: tail cells over their share
 * first, then bulk cells at random.  DSMC_ERANGE (message in err) when the
 * tail alone holds more than the cap. */
int dsmc__wreduce_run(dsmc_wreduce *r, dsmc_wstore *s, const dsmc_wplan *wp, gsl_rng *rng,
                      dsmc_wreduce_stats *stats, char *err);

/* ---- speed-biased candidates for nu > 0 (wspeed.c) ---- */
typedef struct dsmc_wspeed {
  double nu, K;         /* g^nu <= K (s_i + s_j), s = |v|^nu */
  double *s, *ws;       /* per particle: s_i and w_i s_i, as the trees hold them */
  dsmc_fenwick st, wst; /* selection trees over s and w s */
} dsmc_wspeed;
int dsmc__wspeed_init(dsmc_wspeed *p, size_t alloc, double nu);
void dsmc__wspeed_free(dsmc_wspeed *p);
/* The trees from the particles as they are (at the start of a batch). */
void dsmc__wspeed_build(dsmc_wspeed *p, const dsmc_wstore *s);
/* Particle i after a change of its velocity or weight (is_new: appended
 * since the build). */
void dsmc__wspeed_refresh(dsmc_wspeed *p, const dsmc_wstore *s, size_t i, int is_new);
/* A candidate (i, j); 0 when it is to be discarded (i = j). */
int dsmc__wspeed_pick(const dsmc_wspeed *p, const dsmc_wstore *s, gsl_rng *rng, size_t *i,
                      size_t *j);
/* The candidate's acceptance, its g^nu given. */
double dsmc__wspeed_accept(const dsmc_wspeed *p, const dsmc_wstore *s, size_t i, size_t j,
                           double gnu);
/* The candidate rate over beta_sigma. */
double dsmc__wspeed_rate(const dsmc_wspeed *p, const dsmc_wstore *s);

/* ---- the energy source's events (wsource.c) ---- */
typedef struct dsmc_wsource {
  double rate;     /* events per particle per unit internal time (this batch) */
  double V;        /* the event speed: physical, or in units of v0 (relative) */
  int relative;
  gsl_rng *rng;    /* the forcing's stream */
  /* since the batch began (its pass left the centre of mass at rest) */
  double P[DSMC_MAX_DIM]; /* internal momentum the events added */
  double de2;      /* sum w dv^2 the events added (internal) */
  uint64_t events;
  double piece;    /* the most weight one event moves (> 0) */
} dsmc_wsource;
/* The events' candidate rate per unit internal time. */
double dsmc__wsource_rate(const dsmc_wsource *src, const dsmc_wstore *s);
/* One event candidate at the store's state: *moved gets the particle now
 * at V, *changed the one whose weight or velocity changed (the same for a
 * whole jump; both SIZE_MAX for a candidate thinned away).  DSMC_EINVAL
 * (message in err) once the bulk's thermal speed reaches V. */
int dsmc__wsource_event(dsmc_wsource *src, dsmc_wstore *s, size_t *moved, size_t *changed,
                        char *err);

/* ---- the pair loop (wcollide.c) ---- */
typedef struct dsmc_wjob {
  int d;
  double p, nu, sigma, beta_sigma;
  double gcut;     /* internal relative speed below which pairs do not collide (nu < 0) */
  double tau_max;  /* internal time budget */
  double max_coll; /* collision budget in units of W / N0 of transferred weight */
  double unit;     /* N0 / W: one plain collision's count per unit transferred weight */
  size_t stop_at;  /* the batch ends when the count reaches this */
  gsl_rng *rng;
  dsmc_wspeed *speed; /* nu > 0: the speed-biased candidates */
  dsmc_wsource *source; /* the energy source's events (NULL: none) */
  char *err;          /* the message of a failed event */
  const volatile sig_atomic_t *stop;
  /* out */
  double tau, ncoll, ncand, gn2w; /* gn2w: sum gamma (g.n)^2 */
  uint64_t accepted, splits, copies;
  int interrupted;
} dsmc_wjob;
int dsmc__wcollide(dsmc_wstore *s, const dsmc_wtarget *t, dsmc_wjob *job);

/* ---- histogram errors by batch means (whist.c) ---- */
typedef struct dsmc_whist dsmc_whist;
int dsmc__whist_new(size_t bins, dsmc_whist **out);
void dsmc__whist_free(dsmc_whist *x);
/* One snapshot's weight per bin (fractions of W) and particle counts. */
void dsmc__whist_snapshot(dsmc_whist *x, const double *wbin, const double *nbin);
/* Bin k: standard error of the mean weight per snapshot (batch means
 * over the snapshots) and the particles counted. */
void dsmc__whist_bin(const dsmc_whist *x, size_t k, double *se, double *count);
/* Its blocks and counts (x NULL: none yet); restore makes *out (NULL for
 * none) for a histogram of `bins` bins: DSMC_EIO when the record does not
 * fit, DSMC_ENOMEM. */
void dsmc__whist_save(FILE *fp, const dsmc_whist *x);
int dsmc__whist_restore(struct reader *r, size_t bins, dsmc_whist **out);

#endif
