/* The uniform loop's state kept by a sim: how many threads run it and the
 * scratch of one block of candidates (collide-blocks.c).  Not installed. */
#ifndef DSMC_COLLIDE_BLOCK_H
#define DSMC_COLLIDE_BLOCK_H

#include <stddef.h>
#include <stdint.h>

/* What the first wave left of one chunk of a block: its accepted
 * candidates, its deferred ones, the first that broke vmax (its place in
 * the chunk, or -1), and the sum of its (g.n)^2 (valid when none was
 * deferred). */
typedef struct dsmc_chunk_tally {
  uint32_t acc, ndef;
  int32_t broke;
  double sum;
} dsmc_chunk_tally;

/* A thread's "my range of this block is drawn" (the block's serial), on a
 * cache line of its own. */
typedef struct dsmc_drawn {
  uint64_t serial;
  char pad[56];
} dsmc_drawn;

typedef struct dsmc_blocks {
  int threads;       /* >= 1 */
  /* a block's candidates: pairs, uniforms, what each did, (g.n)^2, new
   * squared speed, the rows before each kick; per chunk its kick base and
   * tally */
  uint32_t *ci, *cj;
  double *cu, *gn2, *m2, *old;
  uint8_t *flags;
  uint64_t *kick_base;
  dsmc_chunk_tally *chunk;
  size_t cap, dim;   /* candidates and d the arrays hold */
  /* threads 1 .. T-1: a bit per particle, set for the particles an
   * earlier range touches or a deferred candidate of its own touched */
  uint64_t *bits;
  size_t bits_n, bits_t, words;
  dsmc_drawn *drawn; /* per thread */
  /* what the blocks did (the benchmark's conflict rate): candidates in
   * parallel blocks, of them deferred to the ordered pass, blocks */
  uint64_t cand, deferred, count;
} dsmc_blocks;

/* Candidates per chunk: the unit of the streams, of a thread's share of a
 * block and of the (g.n)^2 sums. */
#define DSMC_CHUNK 256u

/* The candidates of a block on `threads` threads of a gas of n: about
 * n / 48 in whole chunks, at least one chunk per thread and at most 512
 * (doc/design.md: the deferred fraction is about twice the block's share
 * of n). */
uint64_t dsmc__block_size(size_t n, int threads);

/* Thread th's chunks [*lo, *hi) of a block of nq chunks on nt threads.
 * The earlier ranges are larger: a thread marks the particles of every
 * earlier range before its own first wave (collide-blocks.c). */
void dsmc__block_range(uint64_t nq, uint64_t nt, uint64_t th, uint64_t *lo, uint64_t *hi);

/* Releases the scratch (the count stays). */
void dsmc__blocks_free(dsmc_blocks *b);

#endif
