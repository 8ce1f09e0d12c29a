/* The collide stage: the library's collision loop for power-law kernels. Not installed. */
#ifndef DSMC_COLLIDE_H
#define DSMC_COLLIDE_H

#include "dsmc-plugin.h"
#include "collide/pairsel.h"
#include "collide/collide-block.h"
#include "flows/lazy-forcing.h"

/* One batch of the power law k (nu, sigma, gcut checked) on job; lz: the
 * lazy Brownian forcing to apply to the rows it reads (NULL: none). */
struct dsmc_lazy;
int dsmc__collide_powerlaw(dsmc_collide_job *job, const dsmc_kernel_info *k, double beta_sigma,
                           struct dsmc_lazy *lz);

/* The uniform loop of the power law k on job, on b's threads (b NULL: one;
 * the same result for any count); collide-uniform.c. */
int dsmc__collide_uniform(dsmc_collide_job *job, const dsmc_kernel_info *k, double beta_sigma,
                          dsmc_blocks *b);

#endif
