/* A window of the uniform loop: what its candidates share, on one thread
 * (collide-uniform.c) or in blocks on several (collide-blocks.c).  Not
 * installed. */
#ifndef DSMC_COLLIDE_WINDOW_H
#define DSMC_COLLIDE_WINDOW_H

#include "collide-block.h"
#include "collide-candidate.h"

/* The constants of a window's candidates and the tallies it adds to. */
typedef struct dsmc_window {
  dsmc_collide_job *job;
  const gsl_rng_type *type;
  double M, gcut2;
  uint64_t key, K, ncand0; /* its key, its count, the batch's candidates before it */
  dsmc_cand_tally *t;
  uint64_t next_poll; /* the window's candidate at which the next poll is due */
  int stop, halt;
  int d; /* d, nu, sigma of the kernel */
  double nu, sigma;
} dsmc_window;

/* The poll of the host's flag and the stall cap before candidate c of the
 * window, which is the batch's (DSMC_POLL_EVERY k - 1)-th for some k, for
 * any T: 1 when the window halts there (no candidate from c on is used). */
static inline int dsmc__window_poll(dsmc_window *w, uint64_t c) {
  w->next_poll += DSMC_POLL_EVERY;
  if (!(w->halt = dsmc__cand_poll(w->job, w->ncand0 + c))) return 0;
  w->stop = 1;
  return 1;
}

/* The (g.n)^2 of `len` consecutive candidates of a chunk (0 for those not
 * accepted) summed in a fixed order, four interleaved partial sums: the
 * window's energy loss is the sum of its chunks' sums in chunk order, so
 * it does not depend on which thread ran which candidate. */
static inline double dsmc__chunk_sum(const double *g, unsigned len) {
  double s[4] = {0, 0, 0, 0};
  unsigned r = 0;
  for (; r + 4 <= len; r += 4)
    for (unsigned k = 0; k < 4; k++) s[k] += g[r + k];
  for (; r < len; r++) s[r & 3] += g[r];
  return (s[0] + s[1]) + (s[2] + s[3]);
}

/* The window on b->threads threads in blocks; returns the candidates used, or
 * UINT64_MAX when the scratch cannot be had (nothing done: the caller
 * runs the window on one thread, with the same result). */
uint64_t dsmc__window_blocks(dsmc_window *w, dsmc_blocks *b);

#endif
