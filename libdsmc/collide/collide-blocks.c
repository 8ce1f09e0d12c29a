/* A window of the uniform loop on T threads, in blocks of chunks, with the
 * result of the sequential order (doc/design.md, "One sim on several
 * threads").
 *
 * Each thread takes a range of the block's chunks, the earlier ranges the
 * larger, and draws its candidates.  Thread 0 runs its whole range at once:
 * no earlier candidate of the block is outside it.  Thread th > 0 first
 * marks in a bit row of its own every particle that an earlier range
 * touches (reading their drawn pairs), then runs its range in order,
 * deferring a candidate with a marked particle and marking both its
 * particles, so that every later candidate of its range on them is
 * deferred too.  A candidate that runs sees the rows of the sequential
 * order: every earlier candidate on its particles is in its own range and
 * ran before it.  Candidates of later ranges never matter to it, and they
 * defer themselves on its particles.  The ordered pass then books the
 * chunks in order, runs the deferred candidates in index order (every
 * earlier candidate on their particles has run) and finds the stopping
 * candidate (vmax exceeded, the collision budget, the host's poll), after
 * which the first wave's collisions are undone from the rows they kept. */
#include "collide-chunk.h"
#include "collide-window.h"
#include "collide.h"

#include <sched.h>
#include <stdlib.h>
#include <string.h>

#ifdef _OPENMP
#include <omp.h>
#endif

/* Rows fetched ahead of the candidate that reads them: their misses overlap. */
enum { AHEAD = 32 };

void dsmc__blocks_free(dsmc_blocks *b) {
  free(b->ci);
  free(b->cj);
  free(b->cu);
  free(b->gn2);
  free(b->m2);
  free(b->old);
  free(b->flags);
  free(b->kick_base);
  free(b->chunk);
  free(b->bits);
  free(b->drawn);
  int threads = b->threads;
  uint64_t cand = b->cand, deferred = b->deferred, count = b->count;
  *b = (dsmc_blocks){.threads = threads, .cand = cand, .deferred = deferred, .count = count};
}

/* Scratch for blocks of `cap` candidates in d, and n particles on
 * b->threads threads; -1 when memory is short. */
static int blocks_reserve(dsmc_blocks *b, size_t cap, size_t d, size_t n) {
  size_t T = (size_t)b->threads, nq = cap / DSMC_CHUNK + 1, words = (n + 63) / 64;
  if (b->cap >= cap && b->dim >= d && b->bits_n == n && b->bits_t >= T) return 0;
  dsmc__blocks_free(b);
  b->ci = malloc(cap * sizeof *b->ci);
  b->cj = malloc(cap * sizeof *b->cj);
  b->cu = malloc(cap * sizeof *b->cu);
  b->gn2 = malloc(cap * sizeof *b->gn2);
  b->m2 = malloc(cap * sizeof *b->m2);
  b->old = malloc(cap * 2 * d * sizeof *b->old);
  b->flags = malloc(cap);
  b->kick_base = malloc(nq * sizeof *b->kick_base);
  b->chunk = malloc(nq * sizeof *b->chunk);
  b->bits = malloc((T - 1) * words * sizeof *b->bits + 1);
  b->drawn = calloc(T, sizeof *b->drawn);
  if (!b->ci || !b->cj || !b->cu || !b->gn2 || !b->m2 || !b->old || !b->flags ||
      !b->kick_base || !b->chunk || !b->bits || !b->drawn) {
    dsmc__blocks_free(b);
    return -1;
  }
  b->cap = cap;
  b->dim = d;
  b->bits_n = n;
  b->bits_t = T;
  b->words = words;
  return 0;
}

uint64_t dsmc__block_size(size_t n, int threads) {
  uint64_t q = (uint64_t)n / (48u * DSMC_CHUNK), T = (uint64_t)threads;
  if (q < T) q = T;
  if (q > 512 * T) q = 512 * T;
  return q * DSMC_CHUNK;
}

/* Thread th's weight: a thread marks about 2 particles per candidate of
 * every earlier range, at about a twelfth of what running one costs, so
 * its own range is shorter by that much (never below a twelfth). */
static double range_weight(uint64_t th) {
  double w = 1, before = 0;
  for (uint64_t t = 1; t <= th; t++) {
    before += w;
    w = 1 - before / 12;
    if (w < 1.0 / 12) w = 1.0 / 12;
  }
  return w;
}

void dsmc__block_range(uint64_t nq, uint64_t nt, uint64_t th, uint64_t *lo, uint64_t *hi) {
  double total = 0, below = 0;
  for (uint64_t t = 0; t < nt; t++) {
    double w = range_weight(t);
    if (t < th) below += w;
    total += w;
  }
  *lo = th == 0 ? 0 : (uint64_t)((double)nq * below / total + 0.5);
  *hi = th + 1 == nt ? nq : (uint64_t)((double)nq * (below + range_weight(th)) / total + 0.5);
}

/* A block: candidates [first, first + nb) of the window, chunk-aligned,
 * and its serial (never 0, never reused). */
typedef struct block {
  uint64_t first, nb, serial;
} block;

static inline uint64_t chunk_len(const block *bk, uint64_t q) {
  uint64_t rest = bk->nb - q * DSMC_CHUNK;
  return rest < DSMC_CHUNK ? rest : DSMC_CHUNK;
}

/* Chunks [q_lo, q_hi) of the block drawn, then said drawn. */
static void block_draw(dsmc_window *w, dsmc_blocks *b, const block *bk, uint64_t q_lo,
                       uint64_t q_hi, uint64_t th) {
  for (uint64_t q = q_lo; q < q_hi; q++) {
    uint64_t c = q * DSMC_CHUNK;
    dsmc_chunk_seed s = dsmc__chunk_seed(w->key, bk->first / DSMC_CHUNK + q);
    b->kick_base[q] = s.kick_base;
    dsmc__chunk_fill(&s, w->type, w->job->n, w->nu, (unsigned)chunk_len(bk, q), b->ci + c,
                     b->cj + c, b->cu + c);
  }
  __atomic_store_n(&b->drawn[th].serial, bk->serial, __ATOMIC_RELEASE);
}

static inline int bit_of(const uint64_t *bits, uint32_t i) { return (bits[i >> 6] >> (i & 63)) & 1; }
static inline void set_bit(uint64_t *bits, uint32_t i) { bits[i >> 6] |= 1ULL << (i & 63); }

/* Thread th > 0: its bit row cleared, then, as each earlier range is
 * drawn, the particles it touches marked. */
static void mark_earlier(dsmc_blocks *b, const block *bk, uint64_t nq, uint64_t nt, uint64_t th,
                         uint64_t *bits) {
  memset(bits, 0, b->words * sizeof *bits);
  for (uint64_t t = 0; t < th; t++) {
    for (unsigned spin = 0; __atomic_load_n(&b->drawn[t].serial, __ATOMIC_ACQUIRE) != bk->serial;)
      if (++spin > 1000) { /* more threads than cores: let the drawer run */
        sched_yield();
        spin = 0;
      }
    uint64_t q_lo, q_hi;
    dsmc__block_range(nq, nt, t, &q_lo, &q_hi);
    uint64_t c_hi = q_hi * DSMC_CHUNK < bk->nb ? q_hi * DSMC_CHUNK : bk->nb;
    for (uint64_t c = q_lo * DSMC_CHUNK; c < c_hi; c++) {
      set_bit(bits, b->ci[c]);
      set_bit(bits, b->cj[c]);
    }
  }
}

/* The first wave over chunks [q_lo, q_hi): with bits (thread th > 0) a
 * candidate on a marked particle is deferred and marks both; thread 0
 * (bits NULL) defers nothing.  Each chunk's tally is left in b->chunk.
 * What each candidate reads is in locals. */
static inline DSMC_ALWAYS_INLINE_ void first_wave(dsmc_window *w, dsmc_blocks *b, const block *bk,
                                                 const int d, const double nu, const double sigma,
                                                 uint64_t q_lo, uint64_t q_hi, uint64_t *bits) {
  double *restrict v = w->job->v;
  const double p = w->job->p, M = w->M, gcut2 = w->gcut2, vmax = w->t->vmax;
  const gsl_rng_type *const type = w->type;
  const uint32_t *const ci = b->ci, *const cj = b->cj;
  const double *const cu = b->cu;
  double *const gn2 = b->gn2, *const m2 = b->m2, *const old = b->old;
  uint8_t *const flags = b->flags;
  const uint64_t e = q_hi * DSMC_CHUNK < bk->nb ? q_hi * DSMC_CHUNK : bk->nb;
  for (uint64_t q = q_lo; q < q_hi; q++) {
    dsmc_chunk_tally ct = {0, 0, -1, 0};
    const uint64_t lo = q * DSMC_CHUNK, hi = lo + chunk_len(bk, q);
    for (uint64_t c = lo; c < hi; c++) {
      if (c + AHEAD < e) {
        const uint32_t ai = ci[c + AHEAD], aj = cj[c + AHEAD];
        dsmc__prefetch_row(v + ai * (size_t)d, d);
        dsmc__prefetch_row(v + aj * (size_t)d, d);
        if (bits) {
          __builtin_prefetch(bits + (ai >> 6), 0);
          __builtin_prefetch(bits + (aj >> 6), 0);
        }
      }
      const uint32_t i = ci[c], j = cj[c];
      gn2[c] = 0;
      if (bits && (bit_of(bits, i) | bit_of(bits, j))) {
        flags[c] = DSMC_CAND_DEFERRED;
        set_bit(bits, i);
        set_bit(bits, j);
        ct.ndef++;
        continue;
      }
      int f = dsmc__chunk_candidate(v, d, nu, sigma, p, M, gcut2, vmax, type, i, j, cu[c],
                                    b->kick_base + q, c - lo, &gn2[c], &m2[c],
                                    old + c * 2 * (size_t)d);
      flags[c] = (uint8_t)f;
      ct.acc += (uint32_t)(f & DSMC_CAND_ACCEPTED);
      if ((f & DSMC_CAND_BROKE) && ct.broke < 0) ct.broke = (int32_t)(c - lo);
    }
    if (!ct.ndef) ct.sum = dsmc__chunk_sum(gn2 + lo, (unsigned)(hi - lo));
    b->chunk[q] = ct;
  }
}

/* One thread's part of a block. */
static inline DSMC_ALWAYS_INLINE_ void block_thread(dsmc_window *w, dsmc_blocks *b,
                                                   const block *bk, const int d, const double nu,
                                                   const double sigma) {
  uint64_t nt = 1, th = 0;
#ifdef _OPENMP
  nt = (uint64_t)omp_get_num_threads();
  th = (uint64_t)omp_get_thread_num();
#endif
  const uint64_t nq = (bk->nb + DSMC_CHUNK - 1) / DSMC_CHUNK;
  uint64_t q_lo, q_hi;
  dsmc__block_range(nq, nt, th, &q_lo, &q_hi);
  block_draw(w, b, bk, q_lo, q_hi, th);
  if (th == 0) {
    first_wave(w, b, bk, d, nu, sigma, q_lo, q_hi, NULL);
    return;
  }
  uint64_t *bits = b->bits + (th - 1) * b->words;
  mark_earlier(b, bk, nq, nt, th, bits);
  first_wave(w, b, bk, d, nu, sigma, q_lo, q_hi, bits);
}

/* The parallel part of a block, one function per (d, nu, sigma) of the
 * loop: OpenMP outlines a parallel region before inlining, so the region
 * itself must see them as constants. */
#define DSMC_BLOCK_FN_(NAME, D, NU, SIG)                                    \
  static void NAME(dsmc_window *w, dsmc_blocks *b, const block *bk) {       \
    _Pragma("omp parallel num_threads(b->threads)")                         \
    block_thread(w, b, bk, D, NU, SIG);                                     \
  }
DSMC_BLOCK_FN_(block_311, 3, 1.0, 1.0)
DSMC_BLOCK_FN_(block_211, 2, 1.0, 1.0)
DSMC_BLOCK_FN_(block_111, 1, 1.0, 1.0)
DSMC_BLOCK_FN_(block_300, 3, 0.0, 0.0)
DSMC_BLOCK_FN_(block_200, 2, 0.0, 0.0)
DSMC_BLOCK_FN_(block_100, 1, 0.0, 0.0)
DSMC_BLOCK_FN_(block_301, 3, 0.0, 1.0)
DSMC_BLOCK_FN_(block_201, 2, 0.0, 1.0)
DSMC_BLOCK_FN_(block_any, w->d, w->nu, w->sigma)
#undef DSMC_BLOCK_FN_

static void block_parallel(dsmc_window *w, dsmc_blocks *b, const block *bk) {
  const int d = w->d;
  const double nu = w->nu, sigma = w->sigma;
  if (d == 3 && nu == 1 && sigma == 1) block_311(w, b, bk);
  else if (d == 2 && nu == 1 && sigma == 1) block_211(w, b, bk);
  else if (d == 1 && nu == 1 && sigma == 1) block_111(w, b, bk);
  else if (d == 3 && nu == 0 && sigma == 0) block_300(w, b, bk);
  else if (d == 2 && nu == 0 && sigma == 0) block_200(w, b, bk);
  else if (d == 1 && nu == 0 && sigma == 0) block_100(w, b, bk);
  else if (d == 3 && nu == 0 && sigma == 1) block_301(w, b, bk);
  else if (d == 2 && nu == 0 && sigma == 1) block_201(w, b, bk);
  else block_any(w, b, bk);
}

/* Undoes the first wave's collisions of candidates [from, nb), last first. */
static void block_undo(dsmc_blocks *b, double *v, int d, uint64_t from, uint64_t nb) {
  for (uint64_t c = nb; c-- > from;) {
    if ((b->flags[c] & DSMC_CAND_DEFERRED) || !(b->flags[c] & DSMC_CAND_ACCEPTED)) continue;
    memcpy(v + b->ci[c] * (size_t)d, b->old + c * 2 * (size_t)d, d * sizeof *v);
    memcpy(v + b->cj[c] * (size_t)d, b->old + c * 2 * (size_t)d + d, d * sizeof *v);
  }
}

/* Deferred candidate c (place c - lo in chunk q) run now, on the rows the
 * sequential order gives it; its DSMC_CAND_* bits (the flag itself keeps
 * DEFERRED, so an undo passes it by). */
static int run_deferred(dsmc_window *w, dsmc_blocks *b, uint64_t q, uint64_t lo, uint64_t c) {
  dsmc_collide_job *job = w->job;
  b->deferred++;
  return dsmc__chunk_candidate(job->v, w->d, w->nu, w->sigma, job->p, w->M, w->gcut2,
                               w->t->vmax, w->type, b->ci[c], b->cj[c], b->cu[c],
                               b->kick_base + q, c - lo, &b->gn2[c], &b->m2[c], NULL);
}

/* A chunk [lo, hi) of the block in index order: its deferred candidates run
 * (their rows fetched first), every candidate booked.  Returns hi, or the
 * candidates used when the window stops in it. */
static uint64_t chunk_ordered(dsmc_window *w, dsmc_blocks *b, const block *bk, uint64_t lo,
                              uint64_t hi) {
  dsmc_collide_job *job = w->job;
  const int d = w->d;
  uint64_t q = lo / DSMC_CHUNK;
  for (uint64_t c = lo; c < hi; c++) {
    if (bk->first + c == w->next_poll && dsmc__window_poll(w, bk->first + c)) {
      w->t->gn2_sum += dsmc__chunk_sum(b->gn2 + lo, (unsigned)(c - lo));
      block_undo(b, job->v, d, c, bk->nb);
      return c;
    }
    int f = b->flags[c];
    if (f & DSMC_CAND_DEFERRED) f = run_deferred(w, b, q, lo, c);
    if (!(f & DSMC_CAND_ACCEPTED)) continue;
    w->t->ncoll++;
    if (f & DSMC_CAND_BROKE) w->t->vmax = sqrt(b->m2[c]);
    if ((f & DSMC_CAND_BROKE) || w->t->ncoll >= job->max_coll) {
      w->stop = 1;
      w->t->gn2_sum += dsmc__chunk_sum(b->gn2 + lo, (unsigned)(c + 1 - lo));
      block_undo(b, job->v, d, c + 1, bk->nb);
      return c + 1;
    }
  }
  w->t->gn2_sum += dsmc__chunk_sum(b->gn2 + lo, (unsigned)(hi - lo));
  return hi;
}

/* A chunk [lo, hi) in which only a deferred candidate can stop the window
 * (no broken bound or poll in the first wave, room in the budget for every
 * candidate): its deferred candidates run in order and the chunk is booked
 * from its tally.  Returns hi, or the candidates used when a deferred
 * collision breaks vmax. */
static uint64_t chunk_deferred(dsmc_window *w, dsmc_blocks *b, const block *bk, uint64_t lo,
                               uint64_t hi) {
  dsmc_collide_job *job = w->job;
  const int d = w->d;
  const uint64_t q = lo / DSMC_CHUNK;
  uint32_t acc = 0; /* accepted deferred candidates so far */
  for (uint64_t c = lo; c < hi; c++) {
    if (!(b->flags[c] & DSMC_CAND_DEFERRED)) continue;
    int f = run_deferred(w, b, q, lo, c);
    acc += (uint32_t)(f & DSMC_CAND_ACCEPTED);
    if (!(f & DSMC_CAND_BROKE)) continue;
    for (uint64_t e = lo; e < c; e++) /* the first wave's accepted before it */
      acc += (b->flags[e] & (DSMC_CAND_DEFERRED | DSMC_CAND_ACCEPTED)) == DSMC_CAND_ACCEPTED;
    w->t->ncoll += acc;
    w->t->vmax = sqrt(b->m2[c]);
    w->stop = 1;
    w->t->gn2_sum += dsmc__chunk_sum(b->gn2 + lo, (unsigned)(c + 1 - lo));
    block_undo(b, job->v, d, c + 1, bk->nb);
    return c + 1;
  }
  w->t->ncoll += b->chunk[q].acc + acc;
  w->t->gn2_sum += dsmc__chunk_sum(b->gn2 + lo, (unsigned)(hi - lo));
  return hi;
}

/* Chunks fetched ahead by the ordered pass: the rows of their deferred
 * candidates are in cache when it reaches them. */
enum { ORDERED_AHEAD = 3 };

static void prefetch_deferred(dsmc_window *w, const dsmc_blocks *b, const block *bk, uint64_t q) {
  if (!b->chunk[q].ndef) return;
  const uint64_t lo = q * DSMC_CHUNK, hi = lo + chunk_len(bk, q);
  for (uint64_t c = lo; c < hi; c++)
    if (b->flags[c] & DSMC_CAND_DEFERRED) {
      dsmc__prefetch_row(w->job->v + b->ci[c] * (size_t)w->d, w->d);
      dsmc__prefetch_row(w->job->v + b->cj[c] * (size_t)w->d, w->d);
    }
}

/* The ordered pass: a chunk with nothing deferred, no broken bound, no
 * poll and room in the budget is booked from its tally; one where only a
 * deferred candidate can stop the window runs those; any other is walked
 * candidate by candidate.  Returns the candidates used (nb when the window goes on). */
static uint64_t block_ordered(dsmc_window *w, dsmc_blocks *b, const block *bk) {
  const uint64_t nq = (bk->nb + DSMC_CHUNK - 1) / DSMC_CHUNK;
  for (uint64_t q = 0; q < nq && q < ORDERED_AHEAD; q++) prefetch_deferred(w, b, bk, q);
  for (uint64_t q = 0; q < nq; q++) {
    if (q + ORDERED_AHEAD < nq) prefetch_deferred(w, b, bk, q + ORDERED_AHEAD);
    const dsmc_chunk_tally *ct = &b->chunk[q];
    const uint64_t lo = q * DSMC_CHUNK, hi = lo + chunk_len(bk, q);
    const int poll_in = w->next_poll < bk->first + hi;
    if (!ct->ndef && ct->broke < 0 && !poll_in && w->t->ncoll + ct->acc < w->job->max_coll) {
      w->t->ncoll += ct->acc;
      w->t->gn2_sum += ct->sum;
      continue;
    }
    const int no_stop_first = ct->broke < 0 && !poll_in &&
                              w->t->ncoll + ct->acc + ct->ndef < w->job->max_coll;
    uint64_t used = no_stop_first ? chunk_deferred(w, b, bk, lo, hi)
                                  : chunk_ordered(w, b, bk, lo, hi);
    if (w->stop) return used;
  }
  return bk->nb;
}

uint64_t dsmc__window_blocks(dsmc_window *w, dsmc_blocks *b) {
  const uint64_t size = dsmc__block_size(w->job->n, b->threads);
  if (blocks_reserve(b, size, (size_t)w->d, w->job->n)) return UINT64_MAX;
  for (uint64_t first = 0; first < w->K;) {
    block bk = {first, w->K - first < size ? w->K - first : size, b->count + 1};
    block_parallel(w, b, &bk);
    b->count++;
    b->cand += bk.nb;
    uint64_t used = block_ordered(w, b, &bk);
    if (w->stop) return first + used;
    first += bk.nb;
  }
  return w->K;
}
