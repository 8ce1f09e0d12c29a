/* Pair selection that follows the kernel (not installed): which exact
 * candidate scheme a power-law kernel uses, and the state it keeps between
 * collision batches.
 *   nu > 1:                  speed classes (pairsel-speedclass.h);
 *   nu < 0, gcut <= 0.012:   a hierarchy of shifted velocity grids (pairsel-cells.h),
 *                            when its tables' estimated size (dsmc__cells_bytes_estimate)
 *                            fits in the scene's run.cell_memory and can be allocated;
 *   otherwise, and N < 64:   the uniform candidate loop (nu = 0 accepts every
 *                            candidate already; for 0 < nu <= 1 and for
 *                            gcut > 0.012 it measured faster, doc/results/pairsel.tsv).
 * The state describes the velocities as the last batch left them, and it
 * carries over from batch to batch and step to step (observations only read
 * the velocities).  Velocities change otherwise only by a renormalisation
 * (the store's epoch moves; it also follows every change by a forcing under
 * splitting, by dsmc_sim_set_velocities or a restore), by an exact flow that
 * moved them (dsmc_flow_batch.moved), or by a cooling below the cells'
 * deepest bound (gcut v0 < gcut_lo): then the sim calls
 * dsmc__pairsel_invalidate and the next batch rebuilds it (O(N)).  A
 * snapshot carries the state with its order (dsmc__pairsel_save), so that
 * a restored sim draws the same candidates. */
#ifndef DSMC_PAIRSEL_H
#define DSMC_PAIRSEL_H

#include "pairsel-cells.h"
#include "pairsel-speedclass.h"

/* Where each scheme takes over from the uniform loop (measured, see above). */
#define DSMC_PAIRSEL_MIN_N 64
#define DSMC_PAIRSEL_SPEEDCLASS_NU 1.0
#define DSMC_PAIRSEL_CELLS_GCUT 0.012
/* run.cell_memory's default: the cells' tables may take up to 4 GB */
#define DSMC_PAIRSEL_CELL_MEMORY 4e9

typedef enum { DSMC_PAIRSEL_UNIFORM = 0, DSMC_PAIRSEL_SPEEDCLASS, DSMC_PAIRSEL_CELLS } dsmc_pairsel_kind;

typedef struct dsmc_pairsel {
  int kind;  /* dsmc_pairsel_kind, chosen at the first batch */
  int valid; /* the state matches the velocities */
  dsmc_speedclass sc;
  dsmc_cells cells;
  uint64_t overbound; /* candidates whose rate exceeded their bound: stays 0 */
  uint64_t epoch;     /* the store's normalisation count at the state's build */
  double max_bytes;   /* run.cell_memory */
  int fallback;       /* DSMC_CELLS_USED, _OVER_LIMIT, _NO_MEMORY or _TOO_DEEP (dsmc.h) */
  uint64_t fallback_batches; /* batches the uniform loop ran in place of the cells */
  uint64_t cell_updates;     /* table refilings by collisions, over all builds */
  uint64_t cell_builds;      /* times the cells' tables were built */
  /* the scheme the scene asks for (dsmc__pairsel_choose), fixed by
   * dsmc__pairsel_fix: it depends only on d, N, the kernel and max_bytes */
  int choice, choice_why;
  double choice_bytes;
} dsmc_pairsel;

/* The scheme a kernel and N ask for, before any size check. */
int dsmc__pairsel_wanted(int d, size_t n, double nu, double gcut);
/* The scheme a batch uses: the wanted one, unless the cells' estimated
 * tables exceed max_bytes (then *fallback = DSMC_CELLS_OVER_LIMIT and
 * the uniform loop) or gcut needs more levels than the tables hold
 * (DSMC_CELLS_TOO_DEEP); *bytes gets the estimate (0 without cells).
 * Both outputs may be NULL. */
int dsmc__pairsel_choose(int d, size_t n, double nu, double gcut, double max_bytes,
                         double *bytes, int *fallback);

/* Sets max_bytes (run.cell_memory) and fixes the scheme for (d, n, nu,
 * gcut): a single time, at sim creation, instead of a size estimate (a log, a sqrt,
 * a loop over levels) twice per batch. */
void dsmc__pairsel_fix(dsmc_pairsel *ps, int d, size_t n, double nu, double gcut,
                       double max_bytes);

/* One batch through the scheme fixed by dsmc__pairsel_fix: returns 0 or a
 * negative status; *used is 0 when the uniform loop must run instead (also
 * when the cells' tables cannot be allocated: ps->fallback says so, and
 * the cells are not tried again). */
int dsmc__pairsel_collide(dsmc_pairsel *ps, dsmc_collide_job *job, double nu, double sigma,
                          double gcut, double beta_sigma, int *used);
/* Snapshots (the tables' order is the process's state: pairsel-cells-save.c).
 * save: the counters, and the tables when valid at the store's
 * normalisation count `epoch`.  restore: the same into ps, whose scheme
 * dsmc__pairsel_fix set, for the restored velocities v; returns 0,
 * DSMC_ENOMEM, or DSMC_ERANGE when the saved state does not fit them. */
struct reader;
void dsmc__pairsel_save(FILE *fp, const dsmc_pairsel *ps, uint64_t epoch);
int dsmc__pairsel_restore(dsmc_pairsel *ps, struct reader *r, const double *v, size_t n, int d,
                          double nu, double gcut, uint64_t epoch);
static inline void dsmc__pairsel_invalidate(dsmc_pairsel *ps) { ps->valid = 0; }
void dsmc__pairsel_free(dsmc_pairsel *ps);

/* The loops (collide-speedclass.c, collide-cells.c). */
int dsmc__collide_speedclass(dsmc_speedclass *s, dsmc_collide_job *job, double nu, double sigma,
                             double beta_sigma, uint64_t *overbound);
int dsmc__collide_cells(dsmc_cells *c, dsmc_collide_job *job, double nu, double sigma,
                        double beta_sigma, uint64_t *overbound);

#endif
