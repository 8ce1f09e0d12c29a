/* The velocity cells in a snapshot.  A pair is drawn by its place: a
 * bucket's record at a position, then two members at positions of that
 * record, so the order of the records in each bucket and of the members in
 * each shared cell are part of the process's state (the hash tables' slots
 * and the records' labels are not: they only find a cell).  A snapshot
 * holds that order; a restore builds the tables from the velocities, which
 * gives every cell its members, and then puts records and members in the
 * saved order.
 *
 * Layout: f64 v0 of the build, f64 bytes at the build, u64 refilings; per
 * level, per non-empty bucket in increasing order: u32 bucket, u32 size,
 * then size records (u32 grid, u32 count, count u32 members); u32
 * UINT32_MAX ends the level. */
#include "pairsel-cells.h"

#include "core/binio.h"

/* The words go out in blocks: one fwrite per word would cost more than
 * the rest of a checkpoint. */
typedef struct words {
  FILE *fp;
  size_t n;
  uint32_t w[2048];
} words;

static void word(words *o, uint32_t x) {
  if (o->n == sizeof o->w / sizeof o->w[0]) {
    put(o->fp, o->w, sizeof o->w);
    o->n = 0;
  }
  o->w[o->n++] = x;
}

size_t dsmc__cells_saved_bytes(const dsmc_cells *c) {
  size_t b = 24;
  for (int l = 0; l < c->levels; l++) {
    const dsmc_cell_level *lv = &c->lv[l];
    b += 4;
    for (int k = 0; k < DSMC_CELLS_BUCKETS; k++) {
      const dsmc_cell_bucket *bk = &lv->bucket[k];
      if (!bk->size) continue;
      b += 8 + 8 * (size_t)bk->size;
      for (uint32_t r = 0; r < bk->size; r++) b += 4 * (size_t)lv->shared[bk->rec[r]].count;
    }
  }
  return b;
}

void dsmc__cells_save(FILE *fp, const dsmc_cells *c) {
  put_f64(fp, c->v0);
  put_f64(fp, c->bytes);
  put_u64(fp, c->updates);
  words o = {.fp = fp};
  for (int l = 0; l < c->levels; l++) {
    const dsmc_cell_level *lv = &c->lv[l];
    for (int b = 0; b < DSMC_CELLS_BUCKETS; b++) {
      const dsmc_cell_bucket *bk = &lv->bucket[b];
      if (!bk->size) continue;
      word(&o, (uint32_t)b);
      word(&o, bk->size);
      for (uint32_t k = 0; k < bk->size; k++) {
        const dsmc_cell_shared *sh = &lv->shared[bk->rec[k]];
        const uint32_t *m = dsmc__cell_members_c(sh);
        word(&o, sh->grid);
        word(&o, sh->count);
        for (uint32_t a = 0; a < sh->count; a++) word(&o, m[a]);
      }
    }
    word(&o, UINT32_MAX);
  }
  put(fp, o.w, o.n * sizeof o.w[0]);
}

/* The shared record of the cell at level l, grid G that holds velocity u
 * (UINT32_MAX: no such cell, or one with another count). */
static uint32_t record_of(const dsmc_cells *c, int l, int G, const double *u, uint32_t count) {
  uint64_t U[DSMC_CELLS_MAX_DIM];
  if (dsmc__cells_fine(c, u, U)) return UINT32_MAX;
  const dsmc_cell_level *lv = &c->lv[l];
  long t = dsmc__cells_find(lv, dsmc__cells_key(c, l, G, U));
  if (t < 0 || lv->cell[t].count != count) return UINT32_MAX;
  return lv->cell[t].ref;
}

/* The saved record at position k of bucket b: the members in their order
 * (each one in that cell, none twice), and the record moved to position k
 * (the ones before it are placed: a record named twice is refused). */
static int place_record(dsmc_cells *c, int l, int b, uint32_t k, const double *v, reader *r) {
  dsmc_cell_level *lv = &c->lv[l];
  uint32_t G = get_u32(r), count = get_u32(r);
  if (G >= (uint32_t)c->grids || count < 2 || dsmc__cells_bucket(count) != b ||
      (size_t)count * sizeof(uint32_t) > r->left)
    return DSMC_ERANGE;
  uint32_t first;
  get(r, &first, sizeof first);
  if (first >= c->n) return DSMC_ERANGE;
  uint32_t rec = record_of(c, l, (int)G, v + (size_t)first * c->d, count);
  if (rec == UINT32_MAX || lv->shared[rec].bpos < k) return DSMC_ERANGE;
  dsmc_cell_shared *sh = &lv->shared[rec];
  uint32_t *m = dsmc__cell_members(sh), *pos = lv->pos + G;
  const size_t g = (size_t)c->grids;
  m[0] = first;
  get(r, m + 1, (count - 1) * sizeof *m);
  for (uint32_t a = 0; a < count; a++) {
    if (m[a] >= c->n || record_of(c, l, (int)G, v + (size_t)m[a] * c->d, count) != rec)
      return DSMC_ERANGE;
    pos[m[a] * g] = a;
  }
  for (uint32_t a = 0; a < count; a++) /* a member named twice left another out */
    if (pos[m[a] * g] != a) return DSMC_ERANGE;
  dsmc_cell_bucket *bk = &lv->bucket[b];
  uint32_t at = sh->bpos, other = bk->rec[k];
  bk->rec[at] = other;
  lv->shared[other].bpos = at;
  bk->rec[k] = rec;
  sh->bpos = k;
  return 0;
}

/* Level l's buckets in the saved order; each saved bucket must have the
 * size the build gave it, and no bucket may be left out. */
static int place_level(dsmc_cells *c, int l, const double *v, reader *r) {
  dsmc_cell_level *lv = &c->lv[l];
  int next = 0;
  for (;;) {
    uint32_t b = get_u32(r);
    if (r->short_read) return DSMC_ERANGE;
    if (b == UINT32_MAX) break;
    if (b >= DSMC_CELLS_BUCKETS || (int)b < next) return DSMC_ERANGE;
    for (; next < (int)b; next++)
      if (lv->bucket[next].size) return DSMC_ERANGE;
    uint32_t size = get_u32(r);
    if (size != lv->bucket[b].size) return DSMC_ERANGE;
    for (uint32_t k = 0; k < size; k++) {
      int st = place_record(c, l, (int)b, k, v, r);
      if (st) return st;
    }
    next = (int)b + 1;
  }
  for (; next < DSMC_CELLS_BUCKETS; next++)
    if (lv->bucket[next].size) return DSMC_ERANGE;
  return 0;
}

int dsmc__cells_restore(dsmc_cells *c, reader *r, const double *v, size_t n, int d, double nu,
                        double gcut) {
  double v0 = get_f64(r), bytes = get_f64(r);
  uint64_t updates = get_u64(r);
  if (!(v0 > 0 && v0 < INFINITY)) return DSMC_ERANGE;
  int st = dsmc__cells_init(c, v, n, d, nu, gcut, v0);
  if (st) return st;
  for (int l = 0; l < c->levels && !st; l++) st = place_level(c, l, v, r);
  if (st) {
    dsmc__cells_free(c);
    return st;
  }
  c->bytes = bytes;
  c->updates = updates;
  return 0;
}
