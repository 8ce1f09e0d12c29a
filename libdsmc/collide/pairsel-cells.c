/* The shifted-grid hierarchy for nu < 0: building, filing a particle,
 * buckets of cells by count (pairsel-cells.h has the thinning argument). */
#include "pairsel-cells.h"

#include <stdlib.h>
#include <string.h>

static int rehash(dsmc_cell_level *lv, size_t size) {
  dsmc_cell *old = lv->cell;
  size_t oldsize = old ? lv->mask + 1 : 0;
  if (size > (size_t)UINT32_MAX + 1) return DSMC_ENOMEM;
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
  free(old);
  return 0;
}

/* Removes the cell at s, shifting later cells of its probe run back (they
 * are named by key only, so nothing else follows them). */
static void remove_cell(dsmc_cell_level *lv, size_t s) {
  for (size_t t = (s + 1) & lv->mask;; t = (t + 1) & lv->mask) {
    uint64_t key = lv->cell[t].key;
    if (key == DSMC_CELL_FREE) break;
    size_t home = dsmc__cells_slot(key, lv->mask);
    /* the entry at t may move to s unless its home lies cyclically in (s, t] */
    int stays = s < t ? (home > s && home <= t) : (home > s || home <= t);
    if (stays) continue;
    lv->cell[s] = lv->cell[t];
    s = t;
  }
  lv->cell[s] = (dsmc_cell){.key = DSMC_CELL_FREE};
  lv->used--;
}

static int bucket_push(dsmc_cell_level *lv, int b, uint32_t rec) {
  dsmc_cell_bucket *bk = &lv->bucket[b];
  if (bk->size == bk->alloc) {
    uint32_t alloc = bk->alloc ? 2 * bk->alloc : 16;
    uint32_t *m = realloc(bk->rec, alloc * sizeof *m);
    if (!m) return DSMC_ENOMEM;
    bk->rec = m;
    bk->alloc = alloc;
  }
  lv->shared[rec].bpos = bk->size;
  bk->rec[bk->size++] = rec;
  lv->nonempty[b / 64] |= (uint64_t)1 << (b % 64);
  lv->weight += dsmc__cells_bucket_bound(b);
  return 0;
}

static void bucket_pop(dsmc_cell_level *lv, int b, uint32_t rec) {
  dsmc_cell_bucket *bk = &lv->bucket[b];
  uint32_t last = bk->rec[--bk->size], at = lv->shared[rec].bpos;
  bk->rec[at] = last;
  lv->shared[last].bpos = at;
  if (!bk->size) lv->nonempty[b / 64] &= ~((uint64_t)1 << (b % 64));
  lv->weight -= dsmc__cells_bucket_bound(b);
}

/* Shared record rec's count changed from `from` to `to` (both >= 2): its bucket follows. */
static int recount(dsmc_cell_level *lv, uint32_t rec, uint32_t from, uint32_t to) {
  int bf = dsmc__cells_bucket(from), bt = dsmc__cells_bucket(to);
  if (bf == bt) return 0;
  bucket_pop(lv, bf, rec);
  return bucket_push(lv, bt, rec);
}

/* A shared record for members a, b (in that order); UINT32_MAX when out of memory. */
static uint32_t new_shared(dsmc_cell_level *lv, int G, uint32_t a, uint32_t b) {
  uint32_t r = lv->free_shared;
  if (r == UINT32_MAX) {
    uint32_t n = lv->nshared ? 2 * lv->nshared : 64;
    dsmc_cell_shared *p = realloc(lv->shared, n * sizeof *p);
    if (!p) return UINT32_MAX;
    lv->shared = p;
    for (uint32_t k = lv->nshared; k < n; k++)
      p[k] = (dsmc_cell_shared){.bpos = k + 1 < n ? k + 1 : UINT32_MAX};
    lv->free_shared = lv->nshared;
    lv->nshared = n;
    r = lv->free_shared;
  }
  dsmc_cell_shared *sh = &lv->shared[r];
  lv->free_shared = sh->bpos;
  *sh = (dsmc_cell_shared){
      .count = 2, .cap = DSMC_CELL_INLINE, .grid = (uint32_t)G, .m.in = {a, b}};
  if (bucket_push(lv, dsmc__cells_bucket(2), r)) {
    sh->bpos = lv->free_shared;
    lv->free_shared = r;
    return UINT32_MAX;
  }
  return r;
}

static void free_shared(dsmc_cell_level *lv, uint32_t r) {
  dsmc_cell_shared *sh = &lv->shared[r];
  if (sh->cap > DSMC_CELL_INLINE) free(sh->m.heap);
  sh->cap = 0;
  sh->bpos = lv->free_shared;
  lv->free_shared = r;
}

static int file_in(dsmc_cells *c, dsmc_cell_level *lv, int G, uint32_t i, uint64_t key) {
  size_t s = dsmc__cells_slot(key, lv->mask);
  for (; lv->cell[s].key != key; s = (s + 1) & lv->mask) {
    if (lv->cell[s].key != DSMC_CELL_FREE) continue;
    /* a new singleton */
    if (4 * (lv->used + 1) > 3 * (lv->mask + 1)) { /* load <= 3/4: compact, still short runs */
      if (rehash(lv, 2 * (lv->mask + 1))) return DSMC_ENOMEM;
      for (s = dsmc__cells_slot(key, lv->mask); lv->cell[s].key != DSMC_CELL_FREE;)
        s = (s + 1) & lv->mask;
    }
    lv->cell[s] = (dsmc_cell){.key = key, .count = 1, .ref = i};
    lv->used++;
    return 0;
  }
  dsmc_cell *cl = &lv->cell[s];
  uint32_t *pos = lv->pos + G;
  const size_t g = c->grids;
  if (cl->count == 1) {
    uint32_t other = cl->ref, r = new_shared(lv, G, other, i);
    if (r == UINT32_MAX) return DSMC_ENOMEM;
    pos[other * g] = 0;
    pos[i * g] = 1;
    cl->ref = r;
    cl->count = 2;
    return 0;
  }
  dsmc_cell_shared *sh = &lv->shared[cl->ref];
  if (sh->count == sh->cap) {
    uint32_t cap = 2 * sh->cap;
    uint32_t *m = sh->cap > DSMC_CELL_INLINE ? realloc(sh->m.heap, cap * sizeof *m)
                                             : malloc(cap * sizeof *m);
    if (!m) return DSMC_ENOMEM;
    if (sh->cap == DSMC_CELL_INLINE) memcpy(m, sh->m.in, sizeof sh->m.in);
    sh->m.heap = m;
    sh->cap = cap;
  }
  pos[i * g] = sh->count;
  dsmc__cell_members(sh)[sh->count++] = i;
  cl->count = sh->count;
  return recount(lv, cl->ref, sh->count - 1, sh->count);
}

static int file_out(dsmc_cells *c, dsmc_cell_level *lv, int G, uint32_t i, uint64_t key) {
  long t = dsmc__cells_find(lv, key);
  if (t < 0) return DSMC_EINVAL; /* not filed: cannot happen */
  dsmc_cell *cl = &lv->cell[t];
  if (cl->count == 1) {
    remove_cell(lv, (size_t)t);
    return 0;
  }
  uint32_t *pos = lv->pos + G;
  const size_t g = c->grids;
  dsmc_cell_shared *sh = &lv->shared[cl->ref];
  uint32_t *m = dsmc__cell_members(sh);
  uint32_t at = pos[i * g], last = m[--sh->count]; /* swap-remove */
  m[at] = last;
  pos[last * g] = at;
  cl->count = sh->count;
  if (sh->count >= 2) return recount(lv, cl->ref, sh->count + 1, sh->count);
  /* back to a singleton */
  bucket_pop(lv, dsmc__cells_bucket(2), cl->ref);
  uint32_t r = cl->ref;
  cl->ref = m[0];
  free_shared(lv, r);
  return 0;
}

static void level_rate(dsmc_cells *c, int l) {
  c->rate[l] = c->lv[l].w * (double)c->lv[l].weight / (2 * ((double)c->n - 1));
}

static void total_rate(dsmc_cells *c) {
  double t = c->rate_all;
  for (int l = 0; l < c->levels; l++) t += c->rate[l];
  c->total = t;
}

/* The grids of each level where a particle's cell changed (bit G of
 * changed[l]); returns the coarsest level that may have changed (the
 * coarser ones did not). */
static int changes(const dsmc_cells *c, const uint64_t *uo, const uint64_t *un, int *changed) {
  const int mask = c->grids - 1;
  int l = c->levels - 1;
  /* finest first: when the offset-0 cell of a level is unchanged in every
   * coordinate, no coarser boundary (all multiples of its side) is crossed */
  for (; l >= 0; l--) {
    const int s = c->lv[l].shift;
    const uint64_t half = (uint64_t)1 << (s - 1);
    int ch0 = 0, ch1 = 0;
    for (int x = 0; x < c->d; x++) {
      ch0 |= ((uo[x] >> s) != (un[x] >> s)) << x;
      ch1 |= (((uo[x] + half) >> s) != ((un[x] + half) >> s)) << x;
    }
    int m = 0;
    for (int G = 0; G <= mask; G++) m |= (((ch0 & ~G) | (ch1 & G)) & mask ? 1 : 0) << G;
    changed[l] = m;
    if (!ch0) break;
  }
  return l < 0 ? 0 : l;
}

/* Brings the table lines a refiling will probe into the cache, all at
 * together, so that their misses overlap: the old and new cells' home entries. */
static void prefetch_moves(const dsmc_cells *c, const uint64_t *uo, const uint64_t *un,
                           int from, const int *changed) {
  for (int l = from; l < c->levels; l++) {
    const dsmc_cell_level *lv = &c->lv[l];
    for (int G = 0; G < c->grids; G++)
      if (changed[l] >> G & 1) {
        __builtin_prefetch(&lv->cell[dsmc__cells_slot(dsmc__cells_key(c, l, G, uo), lv->mask)], 1);
        __builtin_prefetch(&lv->cell[dsmc__cells_slot(dsmc__cells_key(c, l, G, un), lv->mask)], 1);
      }
  }
}

static int refile(dsmc_cells *c, uint32_t i, const uint64_t *uo, const uint64_t *un, int from,
                  const int *changed) {
  int st = 0;
  for (int l = from; l < c->levels && !st; l++) {
    if (!changed[l]) continue;
    dsmc_cell_level *lv = &c->lv[l];
    for (int G = 0; G < c->grids && !st; G++) {
      if (!(changed[l] >> G & 1)) continue;
      st = file_out(c, lv, G, i, dsmc__cells_key(c, l, G, uo));
      if (!st) st = file_in(c, lv, G, i, dsmc__cells_key(c, l, G, un));
      c->updates++;
    }
    level_rate(c, l);
  }
  return st;
}

int dsmc__cells_moved(dsmc_cells *c, uint32_t i, const uint64_t *uoi, const uint64_t *uni,
                      uint32_t j, const uint64_t *uoj, const uint64_t *unj) {
  int chi[DSMC_CELLS_MAX_LEVELS], chj[DSMC_CELLS_MAX_LEVELS];
  int fi = changes(c, uoi, uni, chi), fj = changes(c, uoj, unj, chj);
  prefetch_moves(c, uoi, uni, fi, chi);
  prefetch_moves(c, uoj, unj, fj, chj);
  int st = refile(c, i, uoi, uni, fi, chi);
  if (!st) st = refile(c, j, uoj, unj, fj, chj);
  total_rate(c);
  return st;
}

/* Level l's arrays from the previous structure `old` (NULL: none), when
 * they fit, so that the frequent rebuilds (every renormalisation) reuse
 * memory already mapped instead of faulting fresh pages in; `size` is the
 * table size wanted. */
static int level_arrays(dsmc_cells *c, dsmc_cell_level *lv, dsmc_cell_level *old, size_t old_n,
                        int old_grids, size_t size) {
  const size_t n = c->n;
  lv->free_shared = UINT32_MAX;
  if (old) {
    if (old_n == n && old_grids == c->grids) {
      lv->pos = old->pos;
      old->pos = NULL;
    }
    size_t have = old->cell ? old->mask + 1 : 0;
    if (have >= size && have <= 4 * size) {
      lv->cell = old->cell;
      lv->mask = have - 1;
      old->cell = NULL;
      for (size_t t = 0; t < have; t++) lv->cell[t] = (dsmc_cell){.key = DSMC_CELL_FREE};
    }
    /* the shared records, all free again, and the buckets' arrays, empty */
    for (uint32_t r = 0; r < old->nshared; r++) {
      if (old->shared[r].cap > DSMC_CELL_INLINE) free(old->shared[r].m.heap);
      old->shared[r] = (dsmc_cell_shared){.bpos = r + 1 < old->nshared ? r + 1 : UINT32_MAX};
    }
    lv->shared = old->shared;
    lv->nshared = old->nshared;
    lv->free_shared = old->nshared ? 0 : UINT32_MAX;
    old->shared = NULL;
    old->nshared = 0;
    for (int b = 0; b < DSMC_CELLS_BUCKETS; b++) {
      lv->bucket[b] = (dsmc_cell_bucket){.alloc = old->bucket[b].alloc, .rec = old->bucket[b].rec};
      old->bucket[b] = (dsmc_cell_bucket){0};
    }
  }
  if (!lv->pos) lv->pos = malloc(n * c->grids * sizeof *lv->pos);
  if (!lv->pos) return DSMC_ENOMEM;
  return lv->cell ? 0 : rehash(lv, size);
}

/* r_l = 2^-l; L is the smallest level with r_(L+1) <= gcut_lo */
static int levels_for(double gcut_lo) {
  int L = (int)ceil(-log2(gcut_lo)) - 1;
  return L < 0 ? 1 : L + 1;
}

int dsmc__cells_levels(double gcut) { return levels_for(DSMC_CELLS_MARGIN * gcut); }

/* Bits per coordinate in a key of d coordinates and the grid's d bits. */
static int key_bits(int d) { return d == 1 ? 52 : d == 2 ? 31 : 20; }

/* A build sees v0 down to sqrt(DSMC_CELLS_RENORMALISE) (the sim
 * renormalises below it), one level deeper at most than at v0 = 1. */
int dsmc__cells_fit(int d, double gcut) {
  if (d < 1 || d > DSMC_CELLS_MAX_DIM) return 0;
  int L = levels_for(DSMC_CELLS_MARGIN * gcut * sqrt(DSMC_CELLS_RENORMALISE)) - 1;
  return L + 1 <= DSMC_CELLS_MAX_LEVELS && L <= key_bits(d) - 3;
}

/* Hash-table entries for `cells` cells: the build's size rule. */
static size_t table_size(double cells) {
  size_t size = 64;
  while (3 * (double)size < 4 * (cells + 1)) size *= 2;
  return size;
}

static int build(dsmc_cells *c, dsmc_cells *old, const double *v, size_t n, int d, double nu,
                 double gcut, double v0) {
  memset(c, 0, sizeof *c);
  if (d < 1 || d > DSMC_CELLS_MAX_DIM || !(gcut > 0) || !(v0 > 0) || !(nu < 0) || n < 2 ||
      n >= ((size_t)1 << 31))
    return DSMC_EINVAL;
  c->n = n;
  c->d = d;
  c->grids = 1 << d;
  c->nu = nu;
  c->gcut = gcut;
  c->v0 = v0;
  /* the internal v0 drifts by up to a few per cent between rebuilds */
  c->gcut_lo = DSMC_CELLS_MARGIN * gcut * v0;
  int L = levels_for(c->gcut_lo) - 1;
  c->bits = key_bits(d);
  if (L + 1 > DSMC_CELLS_MAX_LEVELS || L > c->bits - 3) return DSMC_ERANGE;
  c->levels = L + 1;
  c->scale = ldexp(1, L);
  c->bias = (uint64_t)1 << (c->bits - 1);
  /* U + the largest grid offset (2^L) must stay below 2^bits */
  c->umax = (double)(c->bias - ((uint64_t)1 << L));
  c->w_all = 1; /* r_0 = 1 */
  for (int l = 0; l <= L; l++) {
    c->lv[l].shift = L - l + 1;
    c->lv[l].w = l == L ? pow(c->gcut_lo, nu) : pow(ldexp(1, -(l + 1)), nu);
  }
  c->rate_all = c->w_all * (double)n / 2;
  uint64_t *U = malloc(n * d * sizeof *U), lo[DSMC_CELLS_MAX_DIM], hi[DSMC_CELLS_MAX_DIM];
  int st = U ? 0 : DSMC_ENOMEM;
  for (size_t i = 0; i < n && !st; i++) {
    st = dsmc__cells_fine(c, v + i * d, U + i * d);
    for (int x = 0; x < d && !st; x++) {
      uint64_t u = U[i * d + x];
      if (!i || u < lo[x]) lo[x] = u;
      if (!i || u > hi[x]) hi[x] = u;
    }
  }
  for (int l = 0; l <= L && !st; l++) {
    dsmc_cell_level *lv = &c->lv[l];
    /* the table at its final size: at most n per grid, and at most the
     * cells of the velocities' bounding box */
    double cells = 1;
    for (int x = 0; x < d; x++) cells *= ldexp((double)(hi[x] - lo[x]), -lv->shift) + 2;
    if (cells > (double)n) cells = (double)n;
    size_t size = table_size(cells * c->grids);
    st = level_arrays(c, lv, old && l < old->levels ? &old->lv[l] : NULL, old ? old->n : 0,
                      old ? old->grids : 0, size);
    for (int G = 0; G < c->grids && !st; G++)
      for (size_t i = 0; i < n && !st; i++)
        st = file_in(c, lv, G, (uint32_t)i, dsmc__cells_key(c, l, G, U + i * d));
    level_rate(c, l);
  }
  free(U);
  if (st) {
    dsmc__cells_free(c);
    return st;
  }
  total_rate(c);
  c->bytes = dsmc__cells_bytes(c);
  return 0;
}

int dsmc__cells_init(dsmc_cells *c, const double *v, size_t n, int d, double nu, double gcut,
                     double v0) {
  return build(c, NULL, v, n, d, nu, gcut, v0);
}

int dsmc__cells_rebuild(dsmc_cells *c, const double *v, size_t n, int d, double nu, double gcut,
                        double v0) {
  dsmc_cells old = *c;
  int st = build(c, &old, v, n, d, nu, gcut, v0);
  dsmc__cells_free(&old); /* what is not taken over */
  return st;
}

double dsmc__cells_bytes(const dsmc_cells *c) {
  double b = sizeof *c;
  for (int l = 0; l < c->levels; l++) {
    const dsmc_cell_level *lv = &c->lv[l];
    if (lv->pos) b += (double)c->n * c->grids * sizeof *lv->pos;
    if (lv->cell) b += (double)(lv->mask + 1) * sizeof *lv->cell;
    b += (double)lv->nshared * sizeof *lv->shared;
    for (uint32_t r = 0; r < lv->nshared; r++)
      if (lv->shared[r].cap > DSMC_CELL_INLINE) b += lv->shared[r].cap * sizeof(uint32_t);
    for (int k = 0; k < DSMC_CELLS_BUCKETS; k++) b += lv->bucket[k].alloc * sizeof(uint32_t);
  }
  return b;
}

/* Measured on Maxwellian velocities (tests/test-pairsel): the shared-cell
 * records, their member arrays and the buckets together take at most about
 * 3.6 x 4 bytes per (particle, grid) at a level (most at the levels whose
 * cells hold a few particles each); 16 bytes per (particle, grid) bound
 * them.  The velocity box is a Maxwellian's largest component, about
 * sqrt(ln n) for internal v0 = 1, with one unit to spare each side. */
double dsmc__cells_bytes_estimate(int d, size_t n, double gcut) {
  const double grids = (double)(1 << d), slots = (double)n * grids;
  const double box = 2 * sqrt(log((double)n)) + 2;
  const int levels = dsmc__cells_levels(gcut);
  double b = sizeof(dsmc_cells) + (double)n * d * sizeof(uint64_t); /* + the build's scratch */
  for (int l = 0; l < levels; l++) {
    double cells = 1, h = ldexp(1, 1 - l);
    for (int x = 0; x < d; x++) cells *= box / h + 2;
    if (cells > (double)n) cells = (double)n;
    b += slots * sizeof(uint32_t) + (double)table_size(cells * grids) * sizeof(dsmc_cell) +
         16 * slots;
  }
  return b;
}

void dsmc__cells_free(dsmc_cells *c) {
  for (int l = 0; l < DSMC_CELLS_MAX_LEVELS; l++) {
    dsmc_cell_level *lv = &c->lv[l];
    for (uint32_t r = 0; r < lv->nshared; r++)
      if (lv->shared[r].cap > DSMC_CELL_INLINE) free(lv->shared[r].m.heap);
    for (int b = 0; b < DSMC_CELLS_BUCKETS; b++) free(lv->bucket[b].rec);
    free(lv->shared);
    free(lv->cell);
    free(lv->pos);
  }
  memset(c, 0, sizeof *c);
}
