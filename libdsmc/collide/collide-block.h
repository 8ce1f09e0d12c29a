/* The uniform loop's state kept by a sim: how many threads run it and the
 * scratch of one block of candidates (collide-uniform.c).  Not installed. */
#ifndef DSMC_COLLIDE_BLOCK_H
#define DSMC_COLLIDE_BLOCK_H

#include <stddef.h>
#include <stdint.h>

typedef struct dsmc_blocks {
  int threads;       /* >= 1 */
  /* a block's candidates: pairs, uniforms, what each did, (g.n)^2, new
   * squared speed; per chunk its kick base; the rows before each kick */
  uint32_t *ci, *cj;
  double *cu, *gn2, *m2, *old;
  uint8_t *flags;
  uint64_t *kick_base;
  size_t cap, dim;   /* candidates and d the arrays hold */
  uint16_t *stamps;  /* per thread, per particle: the stamp of the last block
                      * that thread's range touched it in (its own row of n) */
  size_t stamps_n, stamps_t;
  /* what the blocks did (the benchmark's conflict rate): candidates in
   * parallel blocks, of them deferred to the ordered pass, blocks */
  uint64_t cand, deferred, count;
} dsmc_blocks;

/* Candidates per chunk: the unit of the streams and of a thread's share of
 * a block. */
#define DSMC_CHUNK 256u

/* The candidates of a block on `threads` threads of a gas of n: about
 * n / 40, as T shares of n / (40 T) rounded down to chunks, at least one
 * chunk and at most 64 per thread (a block of n / 40 defers 5 % of its
 * candidates at T = 2, 10 % for large T: doc/results.md). */
uint64_t dsmc__block_size(size_t n, int threads);

/* Releases the scratch (the count stays). */
void dsmc__blocks_free(dsmc_blocks *b);

#endif
