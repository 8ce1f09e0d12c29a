/* The cell hierarchy for nu < 0: building, keys, moving a particle
 * (pairsel-cells.h has the thinning argument). */
#include "pairsel-cells.h"

#include <stdlib.h>
#include <string.h>

static int rehash(dsmc_cell_level *lv, size_t size) {
  dsmc_cell *old = lv->cell;
  size_t oldsize = old ? lv->mask + 1 : 0;
  dsmc_cell *cell = malloc(size * sizeof *cell);
  if (!cell) return DSMC_ENOMEM;
  for (size_t s = 0; s < size; s++) cell[s] = (dsmc_cell){.key = DSMC_CELL_FREE};
  for (size_t s = 0; s < oldsize; s++) {
    if (old[s].key == DSMC_CELL_FREE) continue;
    size_t t = dsmc__cells_slot(old[s].key, size - 1);
    while (cell[t].key != DSMC_CELL_FREE) t = (t + 1) & (size - 1);
    cell[t] = old[s];
  }
  lv->cell = cell;
  lv->mask = size - 1;
  /* particles name their cell by table index: follow the move */
  if (oldsize)
    for (size_t s = 0; s < size; s++)
      for (uint32_t k = 0; k < cell[s].count; k++) lv->where[cell[s].member[k]] = (uint32_t)s;
  free(old);
  return 0;
}

/* The cell with `key` at level l, created if absent; -1 when out of memory. */
static long find_or_add(dsmc_cells *c, int l, uint64_t key) {
  dsmc_cell_level *lv = &c->lv[l];
  if (2 * (lv->used + 1) > lv->mask + 1 && rehash(lv, 2 * (lv->mask + 1))) return -1;
  size_t s = dsmc__cells_slot(key, lv->mask);
  for (;; s = (s + 1) & lv->mask) {
    if (lv->cell[s].key == key) return (long)s;
    if (lv->cell[s].key == DSMC_CELL_FREE) break;
  }
  lv->cell[s].key = key;
  lv->used++;
  return (long)s;
}

static int file_in(dsmc_cells *c, int l, uint32_t i, long s) {
  dsmc_cell_level *lv = &c->lv[l];
  dsmc_cell *cl = &lv->cell[s];
  if (cl->count == cl->alloc) {
    uint32_t alloc = cl->alloc ? 2 * cl->alloc : 4;
    uint32_t *m = realloc(cl->member, alloc * sizeof *m);
    if (!m) return DSMC_ENOMEM;
    cl->member = m;
    cl->alloc = alloc;
  }
  lv->where[i] = (uint32_t)s;
  lv->pos[i] = cl->count;
  cl->member[cl->count++] = i;
  if (cl->count > lv->cmax) {
    lv->cmax = cl->count;
    c->rates_changed = 1;
  }
  return 0;
}

void dsmc__cells_rates(dsmc_cells *c) {
  const double n = (double)c->n, nb = n / (2 * (n - 1));
  double three_d = c->d == 1 ? 3 : c->d == 2 ? 9 : 27;
  c->rate[0] = c->w_all * n * nb;
  c->total = c->rate[0];
  for (int l = 0; l < c->levels; l++) {
    c->rate[l + 1] = c->lv[l].w * three_d * (double)c->lv[l].cmax * nb;
    c->total += c->rate[l + 1];
  }
  c->rates_changed = 0;
}

int dsmc__cells_moved(dsmc_cells *c, uint32_t i, const double *u) {
  for (int l = 0; l < c->levels; l++) {
    dsmc_cell_level *lv = &c->lv[l];
    uint64_t key;
    if (dsmc__cells_key(c, l, u, &key)) return DSMC_ERANGE;
    dsmc_cell *old = &lv->cell[lv->where[i]];
    if (old->key == key) continue; /* unchanged at this level */
    uint32_t last = old->member[--old->count]; /* swap-remove */
    old->member[lv->pos[i]] = last;
    lv->pos[last] = lv->pos[i];
    long s = find_or_add(c, l, key);
    if (s < 0) return DSMC_ENOMEM;
    int st = file_in(c, l, i, s);
    if (st) return st;
  }
  return 0;
}

int dsmc__cells_init(dsmc_cells *c, const double *v, size_t n, int d, double nu, double gcut,
                     double v0) {
  memset(c, 0, sizeof *c);
  if (d > DSMC_CELLS_MAX_DIM || !(gcut > 0) || !(v0 > 0) || !(nu < 0)) return DSMC_EINVAL;
  c->n = n;
  c->d = d;
  c->nu = nu;
  c->gcut = gcut;
  /* the internal v0 drifts by up to a few per cent between rebuilds */
  c->gcut_lo = 0.9 * gcut * v0;
  const double h0 = 1.0; /* internal thermal speed */
  /* L + 1 = ceil(log2(h0 / gcut_lo)): h_(L+1) <= gcut_lo < h_L */
  int levels = (int)ceil(log2(h0 / c->gcut_lo));
  if (levels < 1) levels = 1;
  if (levels > DSMC_CELLS_MAX_LEVELS) return DSMC_ERANGE;
  c->levels = levels;
  c->w_all = pow(h0, nu);
  c->prefix[0] = c->w_all;
  for (int l = 0; l < levels; l++) {
    double h = ldexp(h0, -l);
    c->lv[l].inv_h = 1 / h;
    c->lv[l].w = l == levels - 1 ? pow(c->gcut_lo, nu) : pow(0.5 * h, nu);
    c->prefix[l + 1] = c->prefix[l] + c->lv[l].w;
  }
  for (int l = 0; l < levels; l++) {
    dsmc_cell_level *lv = &c->lv[l];
    lv->where = malloc(n * sizeof *lv->where);
    lv->pos = malloc(n * sizeof *lv->pos);
    size_t size = 64; /* grows with the cells (load <= 1/2) */
    if (!lv->where || !lv->pos || rehash(lv, size)) {
      dsmc__cells_free(c);
      return DSMC_ENOMEM;
    }
    for (size_t i = 0; i < n; i++) {
      uint64_t key;
      int st = dsmc__cells_key(c, l, v + i * d, &key);
      long s = st ? -1 : find_or_add(c, l, key);
      if (!st && s < 0) st = DSMC_ENOMEM;
      if (!st) st = file_in(c, l, (uint32_t)i, s);
      if (st) {
        dsmc__cells_free(c);
        return st;
      }
    }
  }
  dsmc__cells_rates(c);
  return 0;
}

void dsmc__cells_free(dsmc_cells *c) {
  for (int l = 0; l < DSMC_CELLS_MAX_LEVELS; l++) {
    dsmc_cell_level *lv = &c->lv[l];
    if (lv->cell)
      for (size_t s = 0; s <= lv->mask; s++) free(lv->cell[s].member);
    free(lv->cell);
    free(lv->where);
    free(lv->pos);
  }
  memset(c, 0, sizeof *c);
}
