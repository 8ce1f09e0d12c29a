/* Which exact pair-selection scheme a power-law kernel gets, and its state
 * across batches (pairsel.h). */
#include "pairsel.h"

#include "core/binio.h"

int dsmc__pairsel_wanted(int d, size_t n, double nu, double gcut) {
  if (n < DSMC_PAIRSEL_MIN_N || n >= UINT32_MAX) return DSMC_PAIRSEL_UNIFORM;
  if (nu > DSMC_PAIRSEL_SPEEDCLASS_NU) return DSMC_PAIRSEL_SPEEDCLASS;
  if (nu < 0 && gcut > 0 && gcut <= DSMC_PAIRSEL_CELLS_GCUT && d <= DSMC_CELLS_MAX_DIM)
    return DSMC_PAIRSEL_CELLS;
  return DSMC_PAIRSEL_UNIFORM;
}

int dsmc__pairsel_choose(int d, size_t n, double nu, double gcut, double max_bytes,
                         double *bytes, int *fallback) {
  int kind = dsmc__pairsel_wanted(d, n, nu, gcut);
  int why = DSMC_CELLS_USED;
  if (kind == DSMC_PAIRSEL_CELLS && !dsmc__cells_fit(d, gcut)) {
    kind = DSMC_PAIRSEL_UNIFORM; /* each build would fail: say so instead */
    why = DSMC_CELLS_TOO_DEEP;
  }
  double b = kind == DSMC_PAIRSEL_CELLS ? dsmc__cells_bytes_estimate(d, n, gcut) : 0;
  if (kind == DSMC_PAIRSEL_CELLS && !(b <= max_bytes)) {
    kind = DSMC_PAIRSEL_UNIFORM;
    why = DSMC_CELLS_OVER_LIMIT;
  }
  if (bytes) *bytes = b;
  if (fallback) *fallback = why;
  return kind;
}

void dsmc__pairsel_fix(dsmc_pairsel *ps, int d, size_t n, double nu, double gcut,
                       double max_bytes) {
  ps->max_bytes = max_bytes;
  ps->choice = dsmc__pairsel_choose(d, n, nu, gcut, max_bytes, &ps->choice_bytes, &ps->choice_why);
  ps->fallback = ps->choice_why; /* known before the first batch */
}

static void release(dsmc_pairsel *ps) {
  if (ps->kind == DSMC_PAIRSEL_SPEEDCLASS) dsmc__sc_free(&ps->sc);
  if (ps->kind == DSMC_PAIRSEL_CELLS) {
    ps->cell_updates += ps->cells.updates;
    dsmc__cells_free(&ps->cells);
  }
  ps->valid = 0;
}

/* The cells' tables could not be allocated: the uniform loop from here on
 * (trying again each batch would fault in and free gigabytes each time). */
static void give_up_cells(dsmc_pairsel *ps) {
  release(ps);
  ps->kind = DSMC_PAIRSEL_UNIFORM;
  ps->fallback = DSMC_CELLS_NO_MEMORY;
  ps->fallback_batches++;
}

int dsmc__pairsel_collide(dsmc_pairsel *ps, dsmc_collide_job *job, double nu, double sigma,
                          double gcut, double beta_sigma, int *used) {
  int why = ps->choice_why, kind = ps->choice;
  *used = 0;
  if (kind == DSMC_PAIRSEL_CELLS && ps->fallback == DSMC_CELLS_NO_MEMORY) {
    ps->fallback_batches++;
    return 0;
  }
  if (why != DSMC_CELLS_USED) {
    ps->fallback = why;
    ps->fallback_batches++;
  }
  if (kind == DSMC_PAIRSEL_UNIFORM) return 0;
  /* the deepest cell bound holds down to gcut_lo only (cooling lowers v0) */
  if (ps->valid && kind == DSMC_PAIRSEL_CELLS && gcut * job->v0 < ps->cells.gcut_lo) ps->valid = 0;
  if (!ps->valid) {
    int st;
    if (kind == DSMC_PAIRSEL_CELLS && ps->kind == kind && ps->cells.n) {
      /* rebuilt at every renormalisation: in the memory it already has */
      ps->cell_updates += ps->cells.updates;
      st = dsmc__cells_rebuild(&ps->cells, job->v, job->n, job->dim, nu, gcut, job->v0);
    } else if (kind == DSMC_PAIRSEL_SPEEDCLASS && ps->kind == kind && ps->sc.n == job->n &&
               ps->sc.d == job->dim && ps->sc.nu == nu) {
      st = dsmc__sc_rebuild(&ps->sc, job->v); /* at every step: in the memory it has */
    } else {
      release(ps);
      ps->kind = kind;
      st = kind == DSMC_PAIRSEL_SPEEDCLASS
               ? dsmc__sc_init(&ps->sc, job->v, job->n, job->dim, nu)
               : dsmc__cells_init(&ps->cells, job->v, job->n, job->dim, nu, gcut, job->v0);
    }
    if (st == DSMC_ENOMEM && kind == DSMC_PAIRSEL_CELLS) {
      give_up_cells(ps);
      return 0;
    }
    if (st) {
      if (kind == DSMC_PAIRSEL_SPEEDCLASS) release(ps); /* a failed rebuild keeps its memory */
      ps->kind = DSMC_PAIRSEL_UNIFORM;
      /* speeds beyond the cell keys: the uniform loop takes this batch */
      return st == DSMC_ERANGE ? 0 : st;
    }
    ps->valid = 1;
    ps->cell_builds += kind == DSMC_PAIRSEL_CELLS;
  }
  *used = 1;
  int st = kind == DSMC_PAIRSEL_SPEEDCLASS
               ? dsmc__collide_speedclass(&ps->sc, job, nu, sigma, beta_sigma, &ps->overbound)
               : dsmc__collide_cells(&ps->cells, job, nu, sigma, beta_sigma, &ps->overbound);
  /* a table that could not grow ends the batch where it stood (the
   * velocities and the clock are consistent); the uniform loop goes on */
  if (st == DSMC_ENOMEM && kind == DSMC_PAIRSEL_CELLS) {
    give_up_cells(ps);
    return 0;
  }
  /* a stopped batch (host's flag, or no progress) left the tables consistent */
  if (st && st != DSMC_EINTERRUPTED && st != DSMC_ESTALLED) release(ps);
  /* a collision left a speed beyond the cell keys: the batch ends there,
   * and the next one rebuilds */
  return st == DSMC_ERANGE ? 0 : st;
}

void dsmc__pairsel_free(dsmc_pairsel *ps) {
  release(ps);
  ps->kind = DSMC_PAIRSEL_UNIFORM;
}

/* Snapshots: the counters, then the tables when they describe the
 * velocities (built at the store's normalisation count `epoch`), so that a
 * restored sim goes on with the same tables instead of new ones. */
void dsmc__pairsel_save(FILE *fp, const dsmc_pairsel *ps, uint64_t epoch) {
  const int tables = ps->valid && ps->epoch == epoch && ps->kind != DSMC_PAIRSEL_UNIFORM;
  const int cells = ps->kind == DSMC_PAIRSEL_CELLS && ps->cells.n;
  put_i32(fp, ps->fallback);
  put_u64(fp, ps->fallback_batches);
  /* without their tables, the refilings of the current ones count here */
  put_u64(fp, ps->cell_updates + (cells && !tables ? ps->cells.updates : 0));
  put_u64(fp, ps->cell_builds);
  put_u64(fp, ps->overbound);
  put_i32(fp, tables ? ps->kind : DSMC_PAIRSEL_UNIFORM);
  if (!tables) return;
  /* the tables after their length, so that a restore that cannot allocate
   * them can step over them */
  const int classes = ps->kind == DSMC_PAIRSEL_SPEEDCLASS;
  put_u64(fp, classes ? dsmc__sc_saved_bytes(&ps->sc) : dsmc__cells_saved_bytes(&ps->cells));
  if (classes) dsmc__sc_save(fp, &ps->sc);
  else dsmc__cells_save(fp, &ps->cells);
}

int dsmc__pairsel_restore(dsmc_pairsel *ps, reader *r, const double *v, size_t n, int d,
                          double nu, double gcut, uint64_t epoch) {
  release(ps);
  ps->kind = DSMC_PAIRSEL_UNIFORM;
  int32_t fallback = get_i32(r);
  ps->fallback_batches = get_u64(r);
  ps->cell_updates = get_u64(r);
  ps->cell_builds = get_u64(r);
  ps->overbound = get_u64(r);
  int32_t kind = get_i32(r);
  if (fallback < DSMC_CELLS_USED || fallback > DSMC_CELLS_TOO_DEEP ||
      (kind != DSMC_PAIRSEL_UNIFORM && kind != ps->choice))
    return DSMC_ERANGE;
  ps->fallback = fallback;
  if (kind == DSMC_PAIRSEL_UNIFORM) return r->short_read ? DSMC_ERANGE : 0;
  uint64_t len = get_u64(r);
  if (len > r->left) return DSMC_ERANGE;
  reader t = {r->p, (size_t)len, 0};
  r->p += len;
  r->left -= len;
  int st = kind == DSMC_PAIRSEL_SPEEDCLASS ? dsmc__sc_restore(&ps->sc, &t, v, n, d, nu)
                                           : dsmc__cells_restore(&ps->cells, &t, v, n, d, nu, gcut);
  if (st == DSMC_ENOMEM && kind == DSMC_PAIRSEL_CELLS) { /* as a failed build in a batch */
    ps->fallback = DSMC_CELLS_NO_MEMORY;
    return 0;
  }
  if (!st && (t.short_read || t.left)) st = DSMC_ERANGE;
  if (st) {
    ps->kind = kind;
    release(ps);
    ps->kind = DSMC_PAIRSEL_UNIFORM;
    return st;
  }
  ps->kind = kind;
  ps->valid = 1;
  ps->epoch = epoch;
  return r->short_read ? DSMC_ERANGE : 0;
}
