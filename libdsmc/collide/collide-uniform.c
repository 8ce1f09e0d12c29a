/* The uniform loop of the power-law kernels, on one thread or several, with
 * the same result for any count (doc/design.md, "One sim on several
 * threads").
 *
 * Candidates form a Poisson process of rate N M / 2 under a majorant M of
 * g^nu; each is a uniform distinct pair, accepted with g^nu / M.  Time
 * advances in windows of about N/2 candidates: a window's count K is
 * Poisson, and its candidates' numbers come from chunk streams under a
 * key drawn for the window (collide-chunk.h).  A window stops at the
 * candidate whose collision exceeds vmax (M is then stale), fills the
 * collision budget, or meets the host's stop flag or the stall cap (looked
 * at every DSMC_POLL_EVERY candidates of the batch); the process restarts
 * from that candidate's time, drawn from its conditional law (strong
 * Markov property), and the window's later candidates are never used.
 *
 * On T threads a window runs in blocks of chunks.  Each thread takes a
 * range of the block's chunks, draws them and marks the particles they
 * touch; a particle touched from two ranges is shared.  In the first
 * wave each thread runs, in order, its candidates whose particles are its
 * own (a candidate after a deferred one on the same particle is deferred
 * too); they see the same rows as in the sequential order, because every
 * earlier candidate on their particles is in their range and ran before
 * them.  The second wave is an ordered pass over the block: it books every
 * candidate in index order, runs the deferred ones (every earlier
 * candidate on their particles has run by then) and finds the stopping
 * candidate, after which the first wave's collisions are undone from the
 * rows they kept. */
#include "collide-block.h"
#include "collide-chunk.h"
#include "collide.h"

#include <stdlib.h>
#include <string.h>

#ifdef _OPENMP
#include <omp.h>
#endif

static inline double majorant(double nu, double vmax, double gcut) {
  if (nu == 0) return 1;
  if (nu > 0) return pow(2 * vmax, nu);
  return pow(gcut, nu);
}

/* Rows fetched ahead of the candidate that reads them: their misses overlap. */
enum { DSMC_AHEAD = 32 };

/* What a window of the loop works with: the constants of its candidates
 * and the tallies it adds to.  d, nu, sigma are passed beside it, as
 * compile-time constants of each specialisation. */
typedef struct window {
  dsmc_collide_job *job;
  const gsl_rng_type *type;
  double M, gcut2;
  uint64_t key, K, ncand0; /* its key, its count, the batch's candidates before it */
  dsmc_cand_tally *t;
  uint64_t next_poll; /* the window's candidate at which the next poll is due */
  int stop, halt;
  int d;              /* d, nu, sigma for the blocks of the loops not specialised */
  double nu, sigma;
} window;

/* The poll of the host's flag and the stall cap before candidate c of the
 * window, which is the batch's (DSMC_POLL_EVERY k - 1)-th for some k, for
 * any T: 1 when the window halts there (no candidate from c on is used). */
static int poll_due(window *w, uint64_t c) {
  w->next_poll += DSMC_POLL_EVERY;
  if (!(w->halt = dsmc__cand_poll(w->job, w->ncand0 + c))) return 0;
  w->stop = 1;
  return 1;
}

/* A window on one thread.  Candidates are drawn DSMC_AHEAD ahead of the
 * one that runs, into a ring, and their rows prefetched, so that the cache
 * misses of large N overlap; the drawing crosses into the next chunk's
 * stream at its first candidate.  What each candidate reads is in locals
 * (read through w, it would be reloaded after every store to a row). */
static inline DSMC_ALWAYS_INLINE_ uint64_t window_sequential(window *w, const int d,
                                                             const double nu, const double sigma) {
  double *restrict v = w->job->v;
  const size_t n = w->job->n;
  const double p = w->job->p, M = w->M, gcut2 = w->gcut2, vmax = w->t->vmax;
  const uint64_t K = w->K, max_coll = w->job->max_coll;
  const gsl_rng_type *const type = w->type;
  uint64_t ncoll = w->t->ncoll, next_poll = w->next_poll, used = K;
  double gn2_sum = w->t->gn2_sum; /* summed in index order, as the blocks do */
  uint32_t ri[DSMC_AHEAD], rj[DSMC_AHEAD];
  double ru[DSMC_AHEAD];
  uint64_t kick[2];
  dsmc_chunk_seed s = dsmc__chunk_seed(w->key, 0);
  dsmc_xoshiro_state st = s.pairs;
  gsl_rng local = {.type = type, .state = &st};
  kick[0] = s.kick_base;
  for (unsigned c = 0; c < K && c < DSMC_AHEAD; c++) {
    size_t i = dsmc_rng_index(&local, n), j = dsmc_rng_index(&local, n - 1);
    ri[c] = (uint32_t)i;
    rj[c] = (uint32_t)(j + (j >= i));
    if (nu != 0) ru[c] = dsmc_rng_u01(&local);
    dsmc__prefetch_row(v + ri[c] * (size_t)d, d);
    dsmc__prefetch_row(v + rj[c] * (size_t)d, d);
  }
  for (uint64_t c = 0; c < K; c++) {
    if (c == next_poll) {
      w->next_poll = next_poll;
      if (poll_due(w, c)) {
        used = c;
        break;
      }
      next_poll = w->next_poll;
    }
    const unsigned slot = (unsigned)(c % DSMC_AHEAD);
    const uint32_t i = ri[slot], j = rj[slot];
    const double u = nu != 0 ? ru[slot] : 0;
    const uint64_t ahead = c + DSMC_AHEAD; /* the candidate that takes the slot */
    if (ahead < K) {
      if (ahead % DSMC_CHUNK == 0) {
        s = dsmc__chunk_seed(w->key, ahead / DSMC_CHUNK);
        st = s.pairs;
        kick[(ahead / DSMC_CHUNK) & 1] = s.kick_base;
      }
      size_t ni = dsmc_rng_index(&local, n), nj = dsmc_rng_index(&local, n - 1);
      ri[slot] = (uint32_t)ni;
      rj[slot] = (uint32_t)(nj + (nj >= ni));
      if (nu != 0) ru[slot] = dsmc_rng_u01(&local);
      dsmc__prefetch_row(v + ri[slot] * (size_t)d, d);
      dsmc__prefetch_row(v + rj[slot] * (size_t)d, d);
    }
    double gn2, m2;
    int res = dsmc__chunk_candidate(v, d, nu, sigma, p, M, gcut2, vmax, type, i, j, u, kick, c,
                                    &gn2, &m2, NULL);
    if (!res) continue;
    ncoll++;
    gn2_sum += gn2;
    if (res & DSMC_CAND_BROKE) w->t->vmax = sqrt(m2);
    if ((res & DSMC_CAND_BROKE) || ncoll >= max_coll) {
      w->stop = 1;
      used = c + 1;
      break;
    }
  }
  w->t->ncoll = ncoll;
  w->t->gn2_sum = gn2_sum;
  return used;
}

void dsmc__blocks_free(dsmc_blocks *b) {
  free(b->ci);
  free(b->cj);
  free(b->cu);
  free(b->gn2);
  free(b->m2);
  free(b->old);
  free(b->flags);
  free(b->kick_base);
  free(b->stamps);
  b->ci = b->cj = NULL;
  b->cu = b->gn2 = b->m2 = b->old = NULL;
  b->flags = NULL;
  b->kick_base = NULL;
  b->stamps = NULL;
  b->cap = b->dim = b->stamps_n = b->stamps_t = 0;
}

/* Scratch for blocks of `cap` candidates in d, and n particles on
 * b->threads threads; -1 when
 * memory is short (the window then runs on one thread: the same result). */
static int blocks_reserve(dsmc_blocks *b, size_t cap, size_t d, size_t n) {
  size_t T = (size_t)b->threads;
  if (b->cap >= cap && b->dim >= d && b->stamps_n == n && b->stamps_t >= T) return 0;
  int threads = b->threads;
  uint64_t cand = b->cand, deferred = b->deferred, count = b->count;
  dsmc__blocks_free(b);
  *b = (dsmc_blocks){.threads = threads, .cand = cand, .deferred = deferred, .count = count};
  b->ci = malloc(cap * sizeof *b->ci);
  b->cj = malloc(cap * sizeof *b->cj);
  b->cu = malloc(cap * sizeof *b->cu);
  b->gn2 = malloc(cap * sizeof *b->gn2);
  b->m2 = malloc(cap * sizeof *b->m2);
  b->old = malloc(cap * 2 * d * sizeof *b->old);
  b->flags = malloc(cap);
  b->kick_base = malloc((cap / DSMC_CHUNK + 1) * sizeof *b->kick_base);
  b->stamps = calloc(n * T, sizeof *b->stamps);
  if (!b->ci || !b->cj || !b->cu || !b->gn2 || !b->m2 || !b->old || !b->flags ||
      !b->kick_base || !b->stamps) {
    dsmc__blocks_free(b);
    return -1;
  }
  b->cap = cap;
  b->dim = d;
  b->stamps_n = n;
  b->stamps_t = T;
  return 0;
}

uint64_t dsmc__block_size(size_t n, int threads) {
  uint64_t per = (uint64_t)n / (40u * (uint64_t)threads * DSMC_CHUNK);
  if (per < 1) per = 1;
  if (per > 64) per = 64;
  return per * DSMC_CHUNK * (uint64_t)threads;
}

/* A block: candidates [first, first + nb) of the window, chunk-aligned,
 * and the stamp its ranges write (even; stamp + 1 marks a deferred
 * candidate's own particle).  An old stamp equal to it by wrapping only
 * makes a particle look shared: a deferral too many, never one too few. */
typedef struct block {
  uint64_t first, nb;
  uint16_t stamp;
} block;

/* Thread `th`'s chunks [q_lo, q_hi) of the block: drawn, and their
 * particles stamped in its own row (no two threads write one row). */
static inline DSMC_ALWAYS_INLINE_ void block_draw(window *w, dsmc_blocks *b, const block *bk,
                                                 const double nu, uint64_t q_lo, uint64_t q_hi,
                                                 uint16_t *own) {
  for (uint64_t q = q_lo; q < q_hi; q++) {
    uint64_t c = q * DSMC_CHUNK, rest = bk->nb - c;
    unsigned len = rest < DSMC_CHUNK ? (unsigned)rest : DSMC_CHUNK;
    dsmc_chunk_seed s = dsmc__chunk_seed(w->key, bk->first / DSMC_CHUNK + q);
    b->kick_base[q] = s.kick_base;
    dsmc__chunk_fill(&s, w->type, w->job->n, nu, len, b->ci + c, b->cj + c, b->cu + c);
    for (unsigned r = 0; r < len; r++) {
      own[b->ci[c + r]] = bk->stamp;
      own[b->cj[c + r]] = bk->stamp;
    }
  }
}

/* 1 when another thread's range touches particle i in this block (rows:
 * the stamp rows of the nt threads; two threads: one look). */
static inline DSMC_ALWAYS_INLINE_ int touched_elsewhere(const uint16_t *rows, size_t n,
                                                       uint16_t stamp, uint32_t i, uint64_t th,
                                                       uint64_t nt) {
  if (nt == 2) return rows[(1 - th) * n + i] == stamp;
  for (uint64_t t = 0; t < nt; t++)
    if (t != th && rows[t * n + i] == stamp) return 1;
  return 0;
}

/* The first wave of thread th: its candidates [a, e) in order; one whose
 * particle another range touches, or that a deferred candidate of this
 * range touched, is deferred, and its particles that are this range's
 * alone are marked (stamp + 1), so every later candidate on them is
 * deferred too.  A particle two ranges touch is never re-marked, so each
 * sees the other's stamp.  What each candidate reads is in locals. */
static inline DSMC_ALWAYS_INLINE_ void block_first_wave(window *w, dsmc_blocks *b, const block *bk,
                                                       const int d, const double nu,
                                                       const double sigma, uint64_t a, uint64_t e,
                                                       uint64_t th, uint64_t nt) {
  double *restrict v = w->job->v;
  const double p = w->job->p, M = w->M, gcut2 = w->gcut2, vmax = w->t->vmax;
  const gsl_rng_type *const type = w->type;
  const uint32_t *const ci = b->ci, *const cj = b->cj;
  const double *const cu = b->cu;
  double *const gn2 = b->gn2, *const m2 = b->m2, *const old = b->old;
  uint8_t *const flags = b->flags;
  const uint64_t *const kick = b->kick_base;
  const size_t n = b->stamps_n;
  const uint16_t stamp = bk->stamp, *const rows = b->stamps;
  uint16_t *const own = b->stamps + th * n;
  for (uint64_t c = a; c < e; c++) {
    if (c + DSMC_AHEAD < e) {
      dsmc__prefetch_row(v + ci[c + DSMC_AHEAD] * (size_t)d, d);
      dsmc__prefetch_row(v + cj[c + DSMC_AHEAD] * (size_t)d, d);
    }
    uint32_t i = ci[c], j = cj[c];
    int si = touched_elsewhere(rows, n, stamp, i, th, nt);
    int sj = touched_elsewhere(rows, n, stamp, j, th, nt);
    if (si || sj || own[i] != stamp || own[j] != stamp) {
      flags[c] = DSMC_CAND_DEFERRED;
      if (!si) own[i] = (uint16_t)(stamp + 1);
      if (!sj) own[j] = (uint16_t)(stamp + 1);
      continue;
    }
    flags[c] = (uint8_t)dsmc__chunk_candidate(v, d, nu, sigma, p, M, gcut2, vmax, type, i, j,
                                              cu[c], kick + c / DSMC_CHUNK, c % DSMC_CHUNK,
                                              &gn2[c], &m2[c], old + c * 2 * (size_t)d);
  }
}

/* Undoes the first wave's collisions of candidates [from, nb), last first. */
static void block_undo(dsmc_blocks *b, double *v, int d, uint64_t from, uint64_t nb) {
  for (uint64_t c = nb; c-- > from;) {
    if ((b->flags[c] & DSMC_CAND_DEFERRED) || !(b->flags[c] & DSMC_CAND_ACCEPTED)) continue;
    memcpy(v + b->ci[c] * (size_t)d, b->old + c * 2 * (size_t)d, d * sizeof *v);
    memcpy(v + b->cj[c] * (size_t)d, b->old + c * 2 * (size_t)d + d, d * sizeof *v);
  }
}

/* The second wave: every candidate of the block in index order, booked;
 * the deferred ones run here.  Returns the candidates used (nb when the
 * window goes on). */
static inline DSMC_ALWAYS_INLINE_ uint64_t block_second_wave(window *w, dsmc_blocks *b,
                                                            const block *bk, const int d,
                                                            const double nu,
                                                            const double sigma) {
  dsmc_collide_job *job = w->job;
  for (uint64_t c = 0; c < bk->nb; c++) {
    if (bk->first + c == w->next_poll && poll_due(w, bk->first + c)) {
      block_undo(b, job->v, d, c, bk->nb);
      return c;
    }
    int f = b->flags[c];
    if (f & DSMC_CAND_DEFERRED) {
      b->deferred++;
      f = dsmc__chunk_candidate(job->v, d, nu, sigma, job->p, w->M, w->gcut2, w->t->vmax,
                                w->type, b->ci[c], b->cj[c], b->cu[c], b->kick_base + c / DSMC_CHUNK,
                                c % DSMC_CHUNK, &b->gn2[c], &b->m2[c], NULL);
    }
    if (!(f & DSMC_CAND_ACCEPTED)) continue;
    w->t->ncoll++;
    w->t->gn2_sum += b->gn2[c];
    if (f & DSMC_CAND_BROKE) w->t->vmax = sqrt(b->m2[c]);
    if ((f & DSMC_CAND_BROKE) || w->t->ncoll >= job->max_coll) {
      w->stop = 1;
      block_undo(b, job->v, d, c + 1, bk->nb);
      return c + 1;
    }
  }
  return bk->nb;
}

/* One thread's part of a block: draw and stamp its chunks, then, when all
 * have, its first wave. */
static inline DSMC_ALWAYS_INLINE_ void block_thread(window *w, dsmc_blocks *b, const block *bk,
                                                   const int d, const double nu,
                                                   const double sigma) {
  uint64_t nt = 1, th = 0;
#ifdef _OPENMP
  nt = (uint64_t)omp_get_num_threads();
  th = (uint64_t)omp_get_thread_num();
#endif
  uint64_t nq = (bk->nb + DSMC_CHUNK - 1) / DSMC_CHUNK, q_lo = nq * th / nt,
           q_hi = nq * (th + 1) / nt;
  uint64_t a = q_lo * DSMC_CHUNK, e = q_hi * DSMC_CHUNK < bk->nb ? q_hi * DSMC_CHUNK : bk->nb;
  block_draw(w, b, bk, nu, q_lo, q_hi, b->stamps + th * b->stamps_n);
#pragma omp barrier
  block_first_wave(w, b, bk, d, nu, sigma, a, e, th, nt);
}

/* The parallel part of a block, one function per (d, nu, sigma) of the
 * loop: OpenMP outlines a parallel region before inlining, so the region
 * itself must see them as constants. */
#define DSMC_BLOCK_FN_(NAME, D, NU, SIG)                                    \
  static void NAME(window *w, dsmc_blocks *b, const block *bk) {            \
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

static inline DSMC_ALWAYS_INLINE_ void block_parallel(window *w, dsmc_blocks *b, const block *bk,
                                                     const int d, const double nu,
                                                     const double sigma) {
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

/* A window on b->threads threads, block after block; returns the
 * candidates used, or UINT64_MAX when the scratch cannot be had (nothing
 * done: the caller runs it on one thread). */
static inline DSMC_ALWAYS_INLINE_ uint64_t window_parallel(window *w, dsmc_blocks *b, const int d,
                                                           const double nu, const double sigma) {
  const uint64_t size = dsmc__block_size(w->job->n, b->threads);
  if (blocks_reserve(b, size, (size_t)d, w->job->n)) return UINT64_MAX;
  w->d = d;
  w->nu = nu;
  w->sigma = sigma;
  for (uint64_t first = 0; first < w->K;) {
    block bk = {first, w->K - first < size ? w->K - first : size,
                (uint16_t)(2 * b->count + 2)};
    block_parallel(w, b, &bk, d, nu, sigma);
    b->count++;
    b->cand += bk.nb;
    uint64_t used = block_second_wave(w, b, &bk, d, nu, sigma);
    if (w->stop) return first + used;
    first += bk.nb;
  }
  return w->K;
}

/* A window runs on threads when it has a few chunks per thread. */
static inline int window_threaded(const dsmc_blocks *b, uint64_t K) {
  return b && b->threads > 1 && K >= 2u * DSMC_CHUNK * (uint64_t)b->threads;
}

/* The loop: window after window until the budget of internal time or of
 * collisions is used, or the batch halts. */
static inline DSMC_ALWAYS_INLINE_ int uniform_loop(dsmc_collide_job *job, const int d,
                                                  const double nu, const double sigma,
                                                  const double gcut, const double beta_sigma,
                                                  dsmc_blocks *b) {
  gsl_rng *const shared = job->rng;
  const size_t n = job->n;
  const double tau_max = job->tau_max;
  const double gcut_v = gcut * job->v0; /* gcut: in units of v0 */
  double tau = job->tau;
  dsmc_cand_tally t = {.ncoll = job->ncoll, .gn2_sum = 0, .vmax = job->vmax};
  uint64_t ncand = 0;
  int halt = 0; /* DSMC_EINTERRUPTED or DSMC_ESTALLED (dsmc__cand_poll) */
  while (tau < tau_max && t.ncoll < job->max_coll) {
    double M = majorant(nu, t.vmax, gcut_v);
    double rate = 0.5 * (double)n * beta_sigma * M; /* candidates per unit tau */
    double remaining = tau_max - tau;
    if (!(rate > 0)) { /* frozen gas (all v = 0): nothing can happen */
      if (isinf(remaining)) return DSMC_ENUMERIC;
      tau = tau_max;
      break;
    }
    double wd = 0.5 * (double)n / rate; /* about n/2 candidates, or the rest of the budget */
    int last_window = 0;
    if (wd >= remaining) {
      wd = remaining;
      last_window = 1;
    }
    window w = {.job = job, .type = shared->type, .M = M, .gcut2 = gcut_v * gcut_v,
                .K = gsl_ran_poisson(shared, rate * wd), .ncand0 = ncand, .t = &t};
    w.key = dsmc_rng_u64(shared);
    w.next_poll = DSMC_POLL_EVERY - 1 - ncand % DSMC_POLL_EVERY;
    uint64_t k = window_threaded(b, w.K) ? window_parallel(&w, b, d, nu, sigma) : UINT64_MAX;
    if (k == UINT64_MAX) k = window_sequential(&w, d, nu, sigma);
    ncand += k;
    halt = w.halt;
    if (w.stop)
      tau += dsmc__time_of_kth(shared, k, w.K, wd);
    else
      tau = last_window ? tau_max : tau + wd;
    if (halt) break;
  }
  job->tau = tau;
  job->ncoll = t.ncoll;
  job->ncand += ncand;
  job->gn2_sum += t.gn2_sum;
  job->vmax = t.vmax;
  return halt;
}

int dsmc__collide_uniform(dsmc_collide_job *job, const dsmc_kernel_info *k, double beta_sigma,
                          dsmc_blocks *b) {
  const double nu = k->nu, sigma = k->sigma, gcut = k->gcut;
  if (job->n < 2) { /* no pair: the budget passes */
    job->tau += job->tau_max;
    return 0;
  }
#define DSMC_CASE_(D, NU, SIG) \
  if (job->dim == D && nu == NU && sigma == SIG) \
    return uniform_loop(job, D, NU, SIG, gcut, beta_sigma, b);
  DSMC_CASE_(3, 1.0, 1.0) DSMC_CASE_(2, 1.0, 1.0) DSMC_CASE_(1, 1.0, 1.0)
  DSMC_CASE_(3, 0.0, 0.0) DSMC_CASE_(2, 0.0, 0.0) DSMC_CASE_(1, 0.0, 0.0)
  DSMC_CASE_(3, 0.0, 1.0) DSMC_CASE_(2, 0.0, 1.0)
#undef DSMC_CASE_
  if (job->dim == 1) return uniform_loop(job, 1, nu, 0.0, gcut, beta_sigma, b);
  if (job->dim == 2) return uniform_loop(job, 2, nu, sigma, gcut, beta_sigma, b);
  if (job->dim == 3) return uniform_loop(job, 3, nu, sigma, gcut, beta_sigma, b);
  return uniform_loop(job, job->dim, nu, sigma, gcut, beta_sigma, b);
}
