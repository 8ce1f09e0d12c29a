/* Philox4x32-10, the counter-based generator of Salmon, Moraes, Dror and
 * Shaw ("Parallel random numbers: as easy as 1, 2, 3", SC'11; Random123):
 * four 32-bit words of output are a bijection of a 128-bit counter under a
 * 64-bit key, so the numbers of any counter are drawn in any order, by any
 * thread, with no state.  Not installed.
 *
 * The collision loops key it by a word of the sim's kernel stream per block
 * of candidates and count the block's chunks in the counter, so that the
 * chunk of candidates a thread takes can be drawn by that thread
 * (collide/collide-block.h). */
#ifndef DSMC_PHILOX_H
#define DSMC_PHILOX_H

#include <stdint.h>

typedef struct dsmc_philox4x32 {
  uint32_t v[4];
} dsmc_philox4x32;

/* Random123's multipliers and Weyl key increments (golden ratio, sqrt(3) - 1). */
#define DSMC_PHILOX_M0 0xD2511F53u
#define DSMC_PHILOX_M1 0xCD9E8D57u
#define DSMC_PHILOX_W0 0x9E3779B9u
#define DSMC_PHILOX_W1 0xBB67AE85u

static inline dsmc_philox4x32 dsmc__philox_round(dsmc_philox4x32 c, uint32_t k0, uint32_t k1) {
  uint64_t p0 = (uint64_t)DSMC_PHILOX_M0 * c.v[0], p1 = (uint64_t)DSMC_PHILOX_M1 * c.v[2];
  dsmc_philox4x32 r = {{(uint32_t)(p1 >> 32) ^ c.v[1] ^ k0, (uint32_t)p1,
                        (uint32_t)(p0 >> 32) ^ c.v[3] ^ k1, (uint32_t)p0}};
  return r;
}

/* The ten rounds; the key is bumped between rounds. */
static inline dsmc_philox4x32 dsmc__philox4x32_10(dsmc_philox4x32 ctr, uint32_t k0, uint32_t k1) {
  for (int round = 0; round < 10; round++) {
    if (round) {
      k0 += DSMC_PHILOX_W0;
      k1 += DSMC_PHILOX_W1;
    }
    ctr = dsmc__philox_round(ctr, k0, k1);
  }
  return ctr;
}

/* Words 2w and 2w + 1 of the output as one 64-bit number (w = 0 or 1). */
static inline uint64_t dsmc__philox_u64(const dsmc_philox4x32 *x, int w) {
  return (uint64_t)x->v[2 * w] | (uint64_t)x->v[2 * w + 1] << 32;
}

#endif
