/* The candidates of the uniform loop as numbers any thread can draw: a
 * window's candidates fall in chunks of DSMC_CHUNK, and chunk q's pairs and
 * uniforms come from its own xoshiro256++ stream, seeded by Philox4x32-10
 * under the window's key with q in the counter; an accepted candidate's
 * kick draws from a generator of its own (four SplitMix64 words at its
 * place in the chunk).  So a candidate's numbers depend on the window's
 * key and its index only, never on which thread draws them or when, and
 * the sequential loop and the parallel blocks (collide-uniform.c) draw the
 * same numbers.  Not installed. */
#ifndef DSMC_COLLIDE_CHUNK_H
#define DSMC_COLLIDE_CHUNK_H

#include "collide-block.h"
#include "collide-candidate.h"
#include "core/philox.h"
#include "core/random.h"


/* What a chunk's stream gives: its pair and uniform generator, and the
 * base of its candidates' kick generators. */
typedef struct dsmc_chunk_seed {
  dsmc_xoshiro_state pairs;
  uint64_t kick_base;
} dsmc_chunk_seed;

static inline dsmc_philox4x32 dsmc__chunk_philox(uint64_t key, uint64_t q, uint32_t lane) {
  dsmc_philox4x32 ctr = {{(uint32_t)q, lane, (uint32_t)(q >> 32), 0}};
  return dsmc__philox4x32_10(ctr, (uint32_t)key, (uint32_t)(key >> 32));
}

/* Chunk q of the window keyed `key`: 256 bits of pair stream (never the
 * all-zero state, which xoshiro cannot leave) and 64 of kick base. */
static inline dsmc_chunk_seed dsmc__chunk_seed(uint64_t key, uint64_t q) {
  dsmc_philox4x32 a = dsmc__chunk_philox(key, q, 0), b = dsmc__chunk_philox(key, q, 1),
                  c = dsmc__chunk_philox(key, q, 2);
  dsmc_chunk_seed s = {{{dsmc__philox_u64(&a, 0), dsmc__philox_u64(&a, 1),
                         dsmc__philox_u64(&b, 0), dsmc__philox_u64(&b, 1)}},
                       dsmc__philox_u64(&c, 0)};
  if (!(s.pairs.s[0] | s.pairs.s[1] | s.pairs.s[2] | s.pairs.s[3])) s.pairs.s[0] = 1;
  return s;
}

/* One candidate's numbers from its chunk's stream: a uniform distinct pair
 * and, for nu != 0, its thinning uniform.  Every path that draws a chunk
 * (the fill below, the one-thread ring of collide-uniform.c) draws through
 * this, so they read the stream in the same order. */
static inline DSMC_ALWAYS_INLINE_ void dsmc__chunk_draw(gsl_rng *local, size_t n, const double nu,
                                                       uint32_t *ci, uint32_t *cj, double *cu) {
  size_t i = dsmc_rng_index(local, n), j = dsmc_rng_index(local, n - 1);
  *ci = (uint32_t)i;
  *cj = (uint32_t)(j + (j >= i));
  if (nu != 0) *cu = dsmc_rng_u01(local);
}

/* The pairs (and, for nu != 0, the thinning uniforms) of `len` candidates
 * of one chunk into ci, cj, cu, in the chunk's order. */
static inline DSMC_ALWAYS_INLINE_ void dsmc__chunk_fill(const dsmc_chunk_seed *s,
                                                       const gsl_rng_type *type, size_t n,
                                                       const double nu, unsigned len,
                                                       uint32_t *ci, uint32_t *cj, double *cu) {
  dsmc_xoshiro_state st = s->pairs;
  gsl_rng local = {.type = type, .state = &st};
  for (unsigned r = 0; r < len; r++) dsmc__chunk_draw(&local, n, nu, ci + r, cj + r, cu + r);
}

/* SplitMix64 (Steele, Lea and Flood), the step of rng.c's seeding. */
static inline DSMC_ALWAYS_INLINE_ uint64_t dsmc__splitmix64(uint64_t *x) {
  uint64_t z = (*x += 0x9e3779b97f4a7c15ULL);
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
  return z ^ (z >> 31);
}

/* The kick generator of candidate r of a chunk: two SplitMix64 words at
 * its place (words 2r, 2r + 1 from the chunk's base), so no two candidates
 * share one.  They fill the xoshiro256++ state as (a, b, a ^ K1, b ^ K2):
 * its first output, rotl(a + (b ^ K2), 23) + a, is for each a a bijection
 * of b, so uniform over independent SplitMix words; two words where four
 * were drawn halve the cost that the kick adds to a Maxwell candidate. */
static inline DSMC_ALWAYS_INLINE_ dsmc_xoshiro_state dsmc__kick_state(uint64_t kick_base,
                                                                     uint64_t r) {
  uint64_t x = kick_base + r * 2 * 0x9e3779b97f4a7c15ULL;
  uint64_t a = dsmc__splitmix64(&x), b = dsmc__splitmix64(&x);
  return (dsmc_xoshiro_state){{a, b, a ^ 0x6a09e667f3bcc908ULL, b ^ 0xbb67ae8584caa73bULL}};
}

/* Thinning with the candidate's own uniform u against the bound Mc (the
 * test of collide.c's accept_pair, with u drawn at the fill). */
static inline DSMC_ALWAYS_INLINE_ int dsmc__chunk_accept(double nu, double u, double g2,
                                                        double Mc, double gcut2) {
  if (nu == 0) return 1;
  if (nu == 1) {
    double uM = u * Mc;
    return uM * uM < g2;
  }
  if (nu == 2) return u * Mc < g2;
  if (nu < 0 && g2 < gcut2) return 0;
  return u * Mc < dsmc__pow_g(g2, nu);
}

/* What a candidate did. */
enum { DSMC_CAND_ACCEPTED = 1, DSMC_CAND_BROKE = 2, DSMC_CAND_DEFERRED = 4 };

/* One candidate (rows i, j; its uniform u; kick: the kick bases of its
 * chunk and the next, c its index in the window) under the window's majorant M: the thinning and, if accepted,
 * the kick.  Returns DSMC_CAND_* bits; *gn2 gets (g.n)^2; BROKE when a new
 * speed is above vmax (nu > 0; *m2 gets its square), which makes M stale.
 * With `old` the rows before the kick are kept there (2d doubles). */
static inline DSMC_ALWAYS_INLINE_ int dsmc__chunk_candidate(
    double *restrict v, const int d, const double nu, const double sigma, double p, double M,
    double gcut2, double vmax, const gsl_rng_type *type, size_t i, size_t j, double u,
    const uint64_t *kick, uint64_t c, double *gn2, double *m2, double *old) {
  double *v1 = v + i * (size_t)d, *v2 = v + j * (size_t)d;
  double g[DSMC_MAX_DIM], g2 = 0;
  for (int k = 0; k < d; k++) {
    g[k] = v1[k] - v2[k];
    g2 += g[k] * g[k];
  }
  if (!dsmc__chunk_accept(nu, u, g2, M, gcut2)) return 0;
  if (old)
    for (int k = 0; k < d; k++) {
      old[k] = v1[k];
      old[d + k] = v2[k];
    }
  dsmc_xoshiro_state ks = dsmc__kick_state(kick[(c / DSMC_CHUNK) & 1], c % DSMC_CHUNK);
  gsl_rng kr = {.type = type, .state = &ks};
  double dv[DSMC_MAX_DIM];
  *gn2 = dsmc_sample_kick(&kr, d, sigma, p, g, g2, dv);
  dsmc_apply_kick(v1, v2, dv, d);
  if (!(nu > 0)) return DSMC_CAND_ACCEPTED;
  double x = 0, y = 0;
  for (int k = 0; k < d; k++) {
    x += v1[k] * v1[k];
    y += v2[k] * v2[k];
  }
  *m2 = x > y ? x : y;
  return *m2 <= vmax * vmax ? DSMC_CAND_ACCEPTED : DSMC_CAND_ACCEPTED | DSMC_CAND_BROKE;
}

#endif
