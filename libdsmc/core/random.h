/* The core stage's random building blocks shared by the library's loops and
 * flows (the plugins' ones are in dsmc-sdk.h, which this includes): the
 * loops' register copy of the generator state, g^nu from g^2, beta_s, and
 * 2^53.  Not installed. */
#ifndef DSMC_RANDOM_H
#define DSMC_RANDOM_H

#include <math.h>

#include "dsmc-sdk.h"

/* 2^53: the count of distinct doubles a 53-bit uniform takes, and the
 * largest count a double holds exactly. */
#define DSMC_2POW53 DSMC_2POW53_

/* A loop's local copy of the generator state: read through the shared
 * gsl_rng it is reloaded and stored at every draw (a third of a loop's
 * instructions); in a local it stays in registers.  DSMC_RNG_LOCAL(r,
 * shared) declares the copy and `r`, the gsl_rng that draws from it (two
 * plain locals: the compiler keeps them in registers, a struct holding both
 * it does not).  `give` it back before
 * anything out of line draws from the shared generator, `take` it after,
 * and give it back at the end, so the stream is the same draw for draw. */
#define DSMC_RNG_LOCAL(r, shared)                                                  \
  dsmc_xoshiro_state r##_state_ = *(dsmc_xoshiro_state *)(shared)->state;         \
  gsl_rng r##_local_ = {.type = (shared)->type, .state = &r##_state_};            \
  gsl_rng *const r = &r##_local_
static inline DSMC_ALWAYS_INLINE_ void dsmc__rng_give(gsl_rng *shared, gsl_rng *local) {
  *(dsmc_xoshiro_state *)shared->state = *(dsmc_xoshiro_state *)local->state;
}
static inline DSMC_ALWAYS_INLINE_ void dsmc__rng_take(gsl_rng *shared, gsl_rng *local) {
  *(dsmc_xoshiro_state *)local->state = *(dsmc_xoshiro_state *)shared->state;
}

/* The same copy for loops that keep the four words in named locals (the
 * lazy flows' refills): nothing takes their address but the rare slow
 * paths, which get a temporary.  The same draws as from the stream itself. */
typedef struct dsmc_rng_regs {
  uint64_t s0, s1, s2, s3;
} dsmc_rng_regs;

static inline DSMC_ALWAYS_INLINE_ uint64_t dsmc__regs_u64(dsmc_rng_regs *h) {
  return dsmc_xoshiro_step_(&h->s0, &h->s1, &h->s2, &h->s3);
}

static inline dsmc_rng_regs dsmc__regs_load(const gsl_rng *r) {
  const uint64_t *s = ((const dsmc_xoshiro_state *)r->state)->s;
  return (dsmc_rng_regs){s[0], s[1], s[2], s[3]};
}

static inline void dsmc__regs_store(gsl_rng *r, const dsmc_rng_regs *h) {
  uint64_t *s = ((dsmc_xoshiro_state *)r->state)->s;
  s[0] = h->s0;
  s[1] = h->s1;
  s[2] = h->s2;
  s[3] = h->s3;
}

/* g^nu from g^2, with the cheap cases spelled out for a constant nu (the
 * loops are specialised per nu, so all but one branch fold away; for a nu
 * that is not, a few predictable compares).  The half-integer and
 * quarter powers by sqrt: a pow per candidate costs the soft kernels
 * (nu = 1/2, the seed's -1/2) about half their speed.  They may differ
 * from pow in the last bit, as pow's own rounding does. */
static inline DSMC_ALWAYS_INLINE_ double dsmc__pow_g(double g2, double nu) {
  if (nu == 0) return 1;
  if (nu == 1) return sqrt(g2);
  if (nu == 2) return g2;
  if (nu == -1) return 1 / sqrt(g2);
  if (nu == -2) return 1 / g2;
  if (nu == 0.5) return sqrt(sqrt(g2));
  if (nu == -0.5) return 1 / sqrt(sqrt(g2));
  if (nu == 1.5) return sqrt(g2) * sqrt(sqrt(g2));
  if (nu == 3) return g2 * sqrt(g2);
  return pow(g2, 0.5 * nu);
}

/* beta_s = <|a_hat.n|^s> over the unit sphere of R^d (1 in d = 1), as
 * dsmc_beta_s of dsmc-sdk.h but by lgamma_r (random.c). */
double dsmc__beta_s(int d, double s);

#endif
