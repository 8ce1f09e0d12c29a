/* Pair selection for nu < 0 with a cut-off, by a hierarchy of shifted
 * velocity grids (not installed).
 *
 * Levels l = 0..L have cells of side h_l = 2^(1-l) (internal units, v0 ~ 1)
 * in 2^d grids, shifted by 0 or h_l / 2 in each coordinate.  Two velocities
 * closer than r_l = h_l / 2 in every coordinate share a cell in at least one
 * of the grids (per coordinate, the two grids' boundaries together are the
 * multiples of h_l / 2, and an interval shorter than that crosses at most
 * one of them).  mult_l(i, j) counts the grids at level l where i and j
 * share a cell; it is > 0 whenever g < r_l, and mult_(l+1) > 0 implies
 * mult_l > 0.  Level -1 is all pairs.  Bounds:
 *     w_-1 = r_0^nu,  w_l = r_(l+1)^nu (l < L),  w_L = gcut_lo^nu,
 * with r_(L+1) <= gcut_lo <= gcut (the cut-off in internal units), so that
 *     W(i, j) = w_-1 + sum_l w_l mult_l(i, j) >= g^nu   for every g >= gcut
 * (the deepest l with g < r_l has g >= r_(l+1), or g >= gcut_lo at l = L).
 *
 * Proposals: level -1 draws an ordered distinct pair uniformly, at rate
 * w_-1 N (N - 1) / (2 (N - 1)); level l draws an ordered pair sharing a cell
 * of one of its grids uniformly among all such (grid, pair) choices: a cell
 * with probability n_c (n_c - 1) / P_l, then two distinct members.  Cells are
 * kept in buckets by count (exact up to 63, then 8 per binade), so that a
 * bucket is drawn by its total bound, a cell uniformly in it, and accepted
 * with n_c (n_c - 1) / max_bucket (>= 0.79): P_l is the sum of the bucket
 * bounds, an integer kept exactly, and level l's rate is w_l P_l / (2 (N - 1)).
 * Each unordered pair then gets intensity beta W(i, j) / (N - 1); accepting
 * with g^nu / W (never below the cut) thins it to exactly the kernel's rate.
 * The rates change with every refiling, so time advances by the exact
 * Gamma-distributed wait of each accepted candidate (collide-cells.c).
 *
 * A velocity's cells come from one integer per coordinate, its fine
 * coordinate U = floor(v / r_L) + bias (r_L a power of two: exact), so that
 * the cell in grid offset o at level l is (U + o 2^(s_l - 1)) >> s_l with
 * s_l = L - l + 1, and the whole hierarchy needs one conversion per axis. */
#ifndef DSMC_PAIRSEL_CELLS_H
#define DSMC_PAIRSEL_CELLS_H

#include <math.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>

#include "dsmc-sdk.h"

#define DSMC_CELLS_MAX_LEVELS 24
#define DSMC_CELLS_MAX_DIM 3
#define DSMC_CELLS_BUCKETS 270 /* counts 2 .. 2^32 - 1 */
#define DSMC_CELL_FREE UINT64_MAX /* key of an unused table entry */
#define DSMC_CELL_INLINE 4        /* members kept in the cell itself up to this many */
/* The deepest bound is built for the cut-off at DSMC_CELLS_MARGIN x v0:
 * it holds while v0 stays above that fraction of its value at the build,
 * so the sim renormalises (and rebuilds) before the internal energy falls
 * below DSMC_CELLS_RENORMALISE > DSMC_CELLS_MARGIN^2 of it. */
#define DSMC_CELLS_MARGIN 0.9
#define DSMC_CELLS_RENORMALISE 0.82

/* A table entry: 16 bytes, so that the many singleton cells of the deep
 * levels stay compact.  A cell with one member names it; a cell with more
 * names its record in the level's pool of shared cells. */
typedef struct dsmc_cell {
  uint64_t key;   /* grid (low d bits) and packed cell coordinates; DSMC_CELL_FREE when unused */
  uint32_t count; /* members (>= 1: an emptied cell is removed) */
  uint32_t ref;   /* count == 1: the member; count >= 2: index in `shared` */
} dsmc_cell;

/* A cell with two members or more: its members, and its place in a bucket. */
typedef struct dsmc_cell_shared {
  uint32_t count; /* = the cell's count */
  uint32_t cap;   /* member capacity: DSMC_CELL_INLINE (inline) or that of `heap` */
  uint32_t bpos;  /* position in its bucket; next free record when unused */
  uint32_t grid;  /* the grid G of its cell (a snapshot names the cell by it) */
  union {
    uint32_t in[DSMC_CELL_INLINE];
    uint32_t *heap;
  } m;
} dsmc_cell_shared;

typedef struct dsmc_cell_bucket {
  uint32_t size, alloc;
  uint32_t *rec; /* indices in `shared` */
} dsmc_cell_bucket;

typedef struct dsmc_cell_level {
  int shift;       /* s_l: a cell is 2^s_l fine units wide */
  double w;        /* w_l */
  uint64_t weight; /* P_l = sum over non-empty buckets of size x bound */
  size_t mask;     /* hash table size - 1 */
  size_t used;     /* cells in the table */
  dsmc_cell *cell; /* open addressing, linear probing, deletion by backward shift */
  dsmc_cell_shared *shared; /* pool of shared-cell records */
  uint32_t nshared, free_shared; /* pool size; head of its free list (UINT32_MAX: none) */
  uint32_t *pos;   /* particle i, grid G: pos[i * grids + G], its place among the
                    * members of a shared cell (meaningless in a singleton) */
  uint64_t nonempty[(DSMC_CELLS_BUCKETS + 63) / 64]; /* buckets with size > 0 */
  dsmc_cell_bucket bucket[DSMC_CELLS_BUCKETS];
} dsmc_cell_level;

typedef struct dsmc_cells {
  size_t n;
  int d, levels, grids; /* levels = L + 1, grids = 2^d */
  int bits;             /* bits per coordinate in a key */
  double nu;
  double gcut;          /* cut-off in units of v0, as given */
  double v0;            /* the internal thermal speed the build was given */
  double gcut_lo;       /* internal cut-off at build time x 0.9: the deepest bound is
                         * gcut_lo^nu, valid while gcut v0 >= gcut_lo */
  double scale;         /* 1 / r_L: fine units per internal velocity unit */
  double umax;          /* |floor(v scale)| must stay below this */
  uint64_t bias;
  double w_all;         /* w_-1 */
  double rate_all;      /* level -1's rate / beta */
  double rate[DSMC_CELLS_MAX_LEVELS]; /* level l's rate / beta */
  double total;         /* sum of the rates / beta */
  uint64_t updates;     /* refilings (one particle out of a cell, into another) */
  double bytes;         /* what the tables took when built (dsmc__cells_bytes) */
  dsmc_cell_level lv[DSMC_CELLS_MAX_LEVELS];
} dsmc_cells;

/* Levels L + 1 for cut-off gcut at internal v0 = 1 (the build's rule). */
int dsmc__cells_levels(double gcut);
/* 1 when every build for cut-off gcut in d dimensions has the levels it
 * needs: at most DSMC_CELLS_MAX_LEVELS, and few enough for the bits of a
 * key (d = 3: 18 levels, gcut >= about 5e-6). */
int dsmc__cells_fit(int d, double gcut);
/* The bytes the tables take for n velocities in d dimensions at cut-off
 * gcut, estimated before building them, from (d, n, gcut) alone: per level,
 * the member slots (4 n 2^d), the hash table at its build size for the
 * cells of a Maxwellian's velocity box (at most n per grid), and the
 * shared-cell records of its crowded cells (pairsel-cells.c).  Measured
 * against dsmc__cells_bytes in tests/test-pairsel. */
double dsmc__cells_bytes_estimate(int d, size_t n, double gcut);
/* The bytes the tables of c hold. */
double dsmc__cells_bytes(const dsmc_cells *c);

/* Builds the levels for the velocities v (n x d, d <= 3, 2 <= n < 2^31),
 * for cut-off gcut (units of v0, > 0) at internal thermal speed v0.  Returns 0, DSMC_ENOMEM or
 * DSMC_ERANGE (velocities too large for the cell keys, or not finite). */
int dsmc__cells_init(dsmc_cells *c, const double *v, size_t n, int d, double nu, double gcut,
                     double v0);
/* The same for a structure c built before (by init or rebuild), reusing
 * its memory; on failure c is left empty (freed). */
int dsmc__cells_rebuild(dsmc_cells *c, const double *v, size_t n, int d, double nu, double gcut,
                        double v0);
void dsmc__cells_free(dsmc_cells *c);

struct reader;
/* Writes the tables' order to a snapshot (pairsel-cells-save.c), in the
 * number of bytes dsmc__cells_saved_bytes gives. */
void dsmc__cells_save(FILE *fp, const dsmc_cells *c);
size_t dsmc__cells_saved_bytes(const dsmc_cells *c);
/* Builds c for the velocities v and puts its records and members in the
 * order dsmc__cells_save wrote.  Returns 0, DSMC_ENOMEM, or DSMC_ERANGE
 * when the saved order does not describe the cells of v. */
int dsmc__cells_restore(dsmc_cells *c, struct reader *r, const double *v, size_t n, int d,
                        double nu, double gcut);

/* Particles i and j (a collision) moved from fine coordinates uoi, uoj to
 * uni, unj: refiles them in every grid where their cell changed and updates
 * the rates.  0 or DSMC_ENOMEM. */
int dsmc__cells_moved(dsmc_cells *c, uint32_t i, const uint64_t *uoi, const uint64_t *uni,
                      uint32_t j, const uint64_t *uoj, const uint64_t *unj);

/* Fine coordinates of velocity u; 0, or DSMC_ERANGE outside the key range. */
static inline int dsmc__cells_fine(const dsmc_cells *c, const double *u, uint64_t *U) {
  for (int x = 0; x < c->d; x++) {
    double f = floor(u[x] * c->scale);
    if (!(fabs(f) < c->umax)) return DSMC_ERANGE;
    U[x] = (uint64_t)(int64_t)f + c->bias;
  }
  return 0;
}

/* Key of the cell of fine coordinates U in grid G at level l. */
static inline uint64_t dsmc__cells_key(const dsmc_cells *c, int l, int G, const uint64_t *U) {
  const int s = c->lv[l].shift;
  const uint64_t half = (uint64_t)1 << (s - 1);
  uint64_t k = (uint64_t)G;
  for (int x = 0; x < c->d; x++)
    k |= ((U[x] + ((G >> x) & 1) * half) >> s) << (c->d + c->bits * x);
  return k;
}

/* mult_l: in how many grids of level l fine coordinates a and b share a cell. */
static inline int dsmc__cells_mult(const dsmc_cells *c, int l, const uint64_t *a,
                                   const uint64_t *b) {
  const int s = c->lv[l].shift;
  const uint64_t half = (uint64_t)1 << (s - 1);
  int mult = 1;
  for (int x = 0; x < c->d; x++)
    mult *= ((a[x] >> s) == (b[x] >> s)) + (((a[x] + half) >> s) == ((b[x] + half) >> s));
  return mult;
}

/* The pair's bound W = w_-1 + sum_l w_l mult_l (levels stop at the first mult_l = 0). */
static inline double dsmc__cells_bound(const dsmc_cells *c, const uint64_t *a, const uint64_t *b) {
  double W = c->w_all;
  for (int l = 0; l < c->levels; l++) {
    int mult = dsmc__cells_mult(c, l, a, b);
    if (!mult) break;
    W += mult * c->lv[l].w;
  }
  return W;
}

/* Fibonacci hashing: the high bits of key x 2^64/phi, folded down. */
static inline size_t dsmc__cells_slot(uint64_t key, size_t mask) {
  uint64_t h = key * 0x9E3779B97F4A7C15ull;
  return (size_t)(h ^ (h >> 29) ^ (h >> 43)) & mask;
}

static inline uint32_t *dsmc__cell_members(dsmc_cell_shared *sh) {
  return sh->cap > DSMC_CELL_INLINE ? sh->m.heap : sh->m.in;
}
static inline const uint32_t *dsmc__cell_members_c(const dsmc_cell_shared *sh) {
  return sh->cap > DSMC_CELL_INLINE ? sh->m.heap : sh->m.in;
}

/* Table index of the cell with `key` at level lv, or -1. */
static inline long dsmc__cells_find(const dsmc_cell_level *lv, uint64_t key) {
  for (size_t s = dsmc__cells_slot(key, lv->mask);; s = (s + 1) & lv->mask) {
    if (lv->cell[s].key == key) return (long)s;
    if (lv->cell[s].key == DSMC_CELL_FREE) return -1;
  }
}

/* Bucket of a cell with n >= 2 members: exact below 64, then 8 per binade. */
static inline int dsmc__cells_bucket(uint32_t n) {
  if (n < 64) return (int)n - 2;
  int k = 31 - __builtin_clz(n); /* >= 6 */
  return 62 + (k - 6) * 8 + (int)((n >> (k - 3)) & 7);
}
/* The largest count in bucket b. */
static inline uint64_t dsmc__cells_bucket_nmax(int b) {
  if (b < 62) return (uint64_t)b + 2;
  int k = 6 + (b - 62) / 8, sub = (b - 62) % 8;
  return ((uint64_t)(9 + sub) << (k - 3)) - 1;
}
/* Bucket b's bound n (n - 1) at its largest count. */
static inline uint64_t dsmc__cells_bucket_bound(int b) {
  uint64_t n = dsmc__cells_bucket_nmax(b);
  return n * (n - 1);
}

#endif
