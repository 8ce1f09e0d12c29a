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
 * On T threads a window runs in blocks of chunks (collide-blocks.c) with
 * the numbers and the result of the one-thread order below: the energy
 * loss is summed chunk by chunk in a fixed order (dsmc__chunk_sum) on
 * either path. */
#include "collide-chunk.h"
#include "collide-window.h"
#include "collide.h"

static inline double majorant(double nu, double vmax, double gcut) {
  if (nu == 0) return 1;
  if (nu > 0) return pow(2 * vmax, nu);
  return pow(gcut, nu);
}

/* Rows fetched ahead of the candidate that reads them: their misses overlap. */
enum { DSMC_AHEAD = 32 };

typedef dsmc_window window;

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
  double gn2_sum = w->t->gn2_sum;
  double chunk_gn2[DSMC_CHUNK]; /* the current chunk's (g.n)^2, 0 where not accepted */
  uint32_t ri[DSMC_AHEAD], rj[DSMC_AHEAD];
  double ru[DSMC_AHEAD];
  uint64_t kick[2];
  dsmc_chunk_seed s = dsmc__chunk_seed(w->key, 0);
  dsmc_xoshiro_state st = s.pairs;
  gsl_rng local = {.type = type, .state = &st};
  kick[0] = s.kick_base;
  for (unsigned c = 0; c < K && c < DSMC_AHEAD; c++) {
    dsmc__chunk_draw(&local, n, nu, ri + c, rj + c, ru + c);
    dsmc__prefetch_row(v + ri[c] * (size_t)d, d);
    dsmc__prefetch_row(v + rj[c] * (size_t)d, d);
  }
  for (uint64_t c = 0; c < K; c++) {
    if (c == next_poll) {
      w->next_poll = next_poll;
      if (dsmc__window_poll(w, c)) {
        used = c;
        gn2_sum += dsmc__chunk_sum(chunk_gn2, (unsigned)(c % DSMC_CHUNK));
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
      dsmc__chunk_draw(&local, n, nu, ri + slot, rj + slot, ru + slot);
      dsmc__prefetch_row(v + ri[slot] * (size_t)d, d);
      dsmc__prefetch_row(v + rj[slot] * (size_t)d, d);
    }
    double gn2 = 0, m2 = 0;
    int res = dsmc__chunk_candidate(v, d, nu, sigma, p, M, gcut2, vmax, type, i, j, u, kick, c,
                                    &gn2, &m2, NULL);
    chunk_gn2[c % DSMC_CHUNK] = gn2;
    if (c % DSMC_CHUNK == DSMC_CHUNK - 1) gn2_sum += dsmc__chunk_sum(chunk_gn2, DSMC_CHUNK);
    if (!res) continue;
    ncoll++;
    if (res & DSMC_CAND_BROKE) w->t->vmax = sqrt(m2);
    if ((res & DSMC_CAND_BROKE) || ncoll >= max_coll) {
      w->stop = 1;
      used = c + 1;
      if (used % DSMC_CHUNK)
        gn2_sum += dsmc__chunk_sum(chunk_gn2, (unsigned)(used % DSMC_CHUNK));
      break;
    }
  }
  if (!w->stop && K % DSMC_CHUNK) gn2_sum += dsmc__chunk_sum(chunk_gn2, (unsigned)(K % DSMC_CHUNK));
  w->t->ncoll = ncoll;
  w->t->gn2_sum = gn2_sum;
  return used;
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
    w.d = d;
    w.nu = nu;
    w.sigma = sigma;
    uint64_t k = window_threaded(b, w.K) ? dsmc__window_blocks(&w, b) : UINT64_MAX;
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
