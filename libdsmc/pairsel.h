/* Pair selection that follows the kernel (not installed): which exact
 * candidate scheme a power-law kernel uses, and the state it keeps between
 * collision batches.
 *   nu > 1:                  speed classes (pairsel-speedclass.h);
 *   nu < 0, gcut <= 0.012:   a hierarchy of shifted velocity grids (pairsel-cells.h);
 *   otherwise, and N < 64:   the uniform candidate loop (nu = 0 accepts every
 *                            candidate already; for 0 < nu <= 1 and for
 *                            gcut > 0.012 it measured faster, doc/results/pairsel.tsv).
 * The state describes the velocities as the last batch left them: when they
 * change otherwise (renormalisation, which also follows every change by a
 * forcing or the host) the sim calls dsmc__pairsel_invalidate and the next
 * batch rebuilds it (O(N)). */
#ifndef DSMC_PAIRSEL_H
#define DSMC_PAIRSEL_H

#include "pairsel-cells.h"
#include "pairsel-speedclass.h"

/* Where each scheme takes over from the uniform loop (measured, see above). */
#define DSMC_PAIRSEL_MIN_N 64
#define DSMC_PAIRSEL_SPEEDCLASS_NU 1.0
#define DSMC_PAIRSEL_CELLS_GCUT 0.012

typedef enum { DSMC_PAIRSEL_UNIFORM = 0, DSMC_PAIRSEL_SPEEDCLASS, DSMC_PAIRSEL_CELLS } dsmc_pairsel_kind;

typedef struct dsmc_pairsel {
  int kind;  /* dsmc_pairsel_kind, chosen at the first batch */
  int valid; /* the state matches the velocities */
  dsmc_speedclass sc;
  dsmc_cells cells;
  uint64_t overbound; /* candidates whose rate exceeded their bound: stays 0 */
  uint64_t epoch;     /* the store's normalisation count the state was built at */
} dsmc_pairsel;

/* The scheme for a kernel and N. */
int dsmc__pairsel_choose(int d, size_t n, double nu, double gcut);

/* One batch through the scheme chosen for (nu, gcut): returns 0 or a
 * negative status; *used is 0 when the uniform loop must run instead. */
int dsmc__pairsel_collide(dsmc_pairsel *ps, dsmc_collide_job *job, double nu, double sigma,
                          double gcut, double beta_sigma, int *used);
static inline void dsmc__pairsel_invalidate(dsmc_pairsel *ps) { ps->valid = 0; }
void dsmc__pairsel_free(dsmc_pairsel *ps);

/* The loops (collide-speedclass.c, collide-cells.c). */
int dsmc__collide_speedclass(dsmc_speedclass *s, dsmc_collide_job *job, double nu, double sigma,
                             double beta_sigma, uint64_t *overbound);
int dsmc__collide_cells(dsmc_cells *c, dsmc_collide_job *job, double nu, double sigma,
                        double beta_sigma, uint64_t *overbound);

#endif
