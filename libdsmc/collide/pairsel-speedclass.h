/* Pair selection for nu > 0 by speed classes (not installed).
 *
 * Bound: g = |v_i - v_j| <= |v_i| + |v_j|, so
 *     g^nu <= c_nu (|v_i|^nu + |v_j|^nu),  c_nu = max(1, 2^(nu-1))
 * (subadditivity of x^nu for nu <= 1, convexity for nu >= 1).  Particle i
 * carries A_i >= |v_i|^nu: the upper edge of its speed class.  Classes are
 * read off the bits of v^2 (exponent and three mantissa bits: eight classes
 * per binade of v^2, at most a factor 1.125 in v^2 inside a class), so a
 * class is found with no log and its bound is a table entry.
 *
 * Proposals: class k with probability cap_k A_k / Z (Z = sum_k cap_k A_k,
 * Walker's alias table), a slot uniform in [0, cap_k) of its member array,
 * rejected when empty (slot >= count_k); so particle i is drawn with
 * probability A_i / Z.  Then j uniform in [0, N), rejected when j = i.  At
 * total rate R = beta c_nu Z N / (N - 1) the unordered pair {i, j} is
 * proposed with intensity beta c_nu (A_i + A_j) / (N - 1) >= its collision
 * rate beta g^nu / (N - 1); accepting with g^nu / (c_nu (A_i + A_j)) thins
 * it to exactly that rate.
 *
 * The capacities cap_k (count plus a slack of 8 + 1/32) change only
 * when a class outgrows them, so R is constant between such events: the candidate loop keeps
 * the Poisson windows of the uniform loop.  And a proposal (k, slot, j) is
 * drawn from constant weights, so it can be drawn ahead and its rows
 * prefetched; which particle sits in the slot is read when it is used. */
#ifndef DSMC_PAIRSEL_SPEEDCLASS_H
#define DSMC_PAIRSEL_SPEEDCLASS_H

#include <math.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <string.h>

#include "dsmc-sdk.h"

/* 64 binades of v^2 (a factor 2^32 in speed), eight classes each. */
#define DSMC_SC_CLASSES 512

typedef struct dsmc_sc_class {
  uint32_t *member; /* particle indices, unordered */
  uint32_t count;   /* members */
  uint32_t cap;     /* slots proposals are drawn from: count <= cap */
  uint32_t alloc;   /* entries allocated: cap <= alloc */
} dsmc_sc_class;

typedef struct dsmc_speedclass {
  size_t n;
  int d;
  double nu, c_nu;
  uint64_t key_lo;                /* class k has bit key key_lo + k (bits(v^2) >> 49) */
  double bound[DSMC_SC_CLASSES];  /* A_k >= |v|^nu for every v in class k */
  double z;                       /* Z = sum_k cap_k A_k */
  gsl_ran_discrete_t *alias;      /* class k with probability cap_k A_k / Z */
  int caps_changed;               /* Z changed since the alias table's build */
  uint32_t *pos;                  /* each particle's slot in its class's array */
  dsmc_sc_class c[DSMC_SC_CLASSES];
} dsmc_speedclass;

/* Builds the classes for the velocities v (n x d, 2 <= n < 2^32).
 * Returns 0, DSMC_ENOMEM, or DSMC_ERANGE for non-finite velocities. */
int dsmc__sc_init(dsmc_speedclass *s, const double *v, size_t n, int d, double nu);
/* Builds them again for new velocities in the memory they have (the same
 * n, d, nu): the loop does so at every step, so it must not fault in fresh
 * pages each time.  Returns 0, DSMC_ENOMEM or DSMC_ERANGE. */
int dsmc__sc_rebuild(dsmc_speedclass *s, const double *v);
void dsmc__sc_free(dsmc_speedclass *s);
/* Rebuilds the alias table after capacities changed.  Returns 0 or DSMC_ENOMEM. */
int dsmc__sc_reweigh(dsmc_speedclass *s);

struct reader;
/* Writes the classes to a snapshot: their place, counts, capacities and
 * members in order (so that a restored sim draws the same proposals). */
void dsmc__sc_save(FILE *fp, const dsmc_speedclass *s);
/* The bytes dsmc__sc_save writes. */
static inline size_t dsmc__sc_saved_bytes(const dsmc_speedclass *s) {
  return 8 + 8 * (size_t)DSMC_SC_CLASSES + 4 * s->n;
}
/* Builds s for the velocities v from what dsmc__sc_save wrote.  Returns 0,
 * DSMC_ENOMEM, or DSMC_ERANGE when the saved classes do not describe v
 * (a particle in a class its speed is not in, missing or twice). */
int dsmc__sc_restore(dsmc_speedclass *s, struct reader *r, const double *v, size_t n, int d,
                     double nu);

/* The raw class key of a squared speed. */
static inline uint64_t dsmc__sc_key(double v2) {
  uint64_t b;
  memcpy(&b, &v2, sizeof b);
  return b >> 49;
}

/* Class of a squared speed: -1 above the top class (the caller rebuilds). */
static inline int dsmc__sc_class_of(const dsmc_speedclass *s, double v2) {
  uint64_t key = dsmc__sc_key(v2);
  if (key < s->key_lo) return 0; /* slower than class 0's edge: class 0 bounds it */
  uint64_t k = key - s->key_lo;
  return k < DSMC_SC_CLASSES ? (int)k : -1;
}

/* Class k with probability cap_k A_k / Z from one uniform u: the lookup of
 * gsl_ran_discrete inlined (its table: F[c] is the cut-off for raw u in
 * cell c, A[c] the alias); test-pairsel-speedclass checks it against GSL. */
static inline size_t dsmc__sc_alias_pick(const gsl_ran_discrete_t *g, double u) {
  size_t c = (size_t)(u * (double)g->K);
  double f = g->F[c];
  return f == 1.0 || u < f ? c : g->A[c];
}

/* Proposal rate per unit beta c_nu: R / (beta c_nu) = Z N / (N - 1). */
static inline double dsmc__sc_rate(const dsmc_speedclass *s) {
  return s->z * (double)s->n / (double)(s->n - 1);
}

/* Moves particle i, in class `from` at slot `at`, into class k.
 * Returns 0 or DSMC_ENOMEM. */
int dsmc__sc_move(dsmc_speedclass *s, uint32_t i, int from, uint32_t at, int k);

#endif
