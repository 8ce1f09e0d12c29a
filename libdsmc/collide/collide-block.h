/* The block loop's state kept by a sim: how many threads run it and the
 * scratch of one block of candidates (collide-block.c).  Not installed. */
#ifndef DSMC_COLLIDE_BLOCK_H
#define DSMC_COLLIDE_BLOCK_H

#include <stddef.h>
#include <stdint.h>

typedef struct dsmc_blocks {
  int threads; /* >= 1 */
} dsmc_blocks;

#endif
