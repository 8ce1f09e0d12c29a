/* Pair selection for nu < 0 with a cut-off, by a hierarchy of velocity
 * cells (not installed).
 *
 * Levels l = 0..L cut velocity space into cubes of side h_l = h_0 2^-l; two
 * particles are neighbours at level l when their cell indices differ by at
 * most 1 in every coordinate, which every pair with g < h_l is.  Neighbours
 * at level l are neighbours at every coarser level, so a pair's neighbour
 * levels are 0..m for some m >= -1.  Level -1 is all pairs.  Bounds:
 *     w_-1 = h_0^nu,  w_l = h_(l+1)^nu (l < L),  w_L = gcut_lo^nu,
 * with h_(L+1) <= gcut_lo <= gcut (the cut-off in internal units).  A pair
 * with h_(l+1) <= g < h_l is a neighbour at levels 0..l, so
 *     W = w_-1 + sum_(l <= m) w_l >= g^nu   for every g >= gcut.
 * Level l proposes ordered pairs (i, j) with i uniform, j drawn from one of
 * the 3^d cells around i's (uniform) and a slot uniform in [0, Cmax_l)
 * (Cmax_l >= every cell's count; empty slot or j = i: rejected), i.e. with
 * probability 1 / (N 3^d Cmax_l) for each neighbour j; level -1 draws j
 * uniform in [0, N).  With level rates
 *     R_l = beta w_l N 3^d Cmax_l / (2 (N - 1)),  R_-1 = beta w_-1 N^2 / (2 (N - 1))
 * each neighbour pair gets intensity beta w_l / (N - 1) from level l, and a
 * pair with neighbour levels up to m gets beta W / (N - 1) in all.  Accepting
 * with g^nu / W when g >= gcut (and never below) thins that to exactly the
 * kernel's rate.  The rates change only when some Cmax_l must grow. */
#ifndef DSMC_PAIRSEL_CELLS_H
#define DSMC_PAIRSEL_CELLS_H

#include <math.h>
#include <stddef.h>
#include <stdint.h>

#include "dsmc-sdk.h"

#define DSMC_CELLS_MAX_LEVELS 24
#define DSMC_CELLS_MAX_DIM 3
#define DSMC_CELL_FREE UINT64_MAX /* key of an unused table entry */

typedef struct dsmc_cell {
  uint64_t key;     /* packed cell coordinates; DSMC_CELL_FREE when unused */
  uint32_t count, alloc;
  uint32_t *member;
} dsmc_cell;

typedef struct dsmc_cell_level {
  double inv_h;     /* 1 / h_l */
  double w;         /* w_l */
  uint32_t cmax;    /* >= every cell's count */
  size_t mask;      /* hash table size - 1 */
  size_t used;      /* cells in the table */
  dsmc_cell *cell;  /* open addressing, linear probing */
  uint32_t *where;  /* cell of each particle (index in `cell`) */
  uint32_t *pos;    /* its slot in that cell's member array */
} dsmc_cell_level;

typedef struct dsmc_cells {
  size_t n;
  int d, levels;    /* levels = L + 1 */
  double nu;
  double gcut;      /* cut-off in units of v0, as given */
  double gcut_lo;   /* internal cut-off at build time x 0.9: the deepest bound is
                     * gcut_lo^nu, valid while gcut v0 >= gcut_lo */
  double w_all;     /* w_-1 */
  double prefix[DSMC_CELLS_MAX_LEVELS + 1]; /* prefix[m + 1] = w_-1 + sum_(l <= m) w_l */
  double rate[DSMC_CELLS_MAX_LEVELS + 1];   /* R_l / beta, index l + 1 */
  double total;     /* sum of rate[] */
  int rates_changed;
  dsmc_cell_level lv[DSMC_CELLS_MAX_LEVELS];
} dsmc_cells;

/* Builds the levels for the velocities v (n x d, d <= 3, 2 <= n < 2^32),
 * for cut-off gcut (units of v0, > 0) at internal thermal speed v0.  Returns 0, DSMC_ENOMEM or
 * DSMC_ERANGE (velocities too large for the cell keys, or not finite). */
int dsmc__cells_init(dsmc_cells *c, const double *v, size_t n, int d, double nu, double gcut,
                     double v0);
void dsmc__cells_free(dsmc_cells *c);

/* Particle i's velocity changed to u: refiles it at every level where its
 * cell changed.  Returns 0, DSMC_ENOMEM or DSMC_ERANGE (then rebuild). */
int dsmc__cells_moved(dsmc_cells *c, uint32_t i, const double *u);
/* Recomputes the level rates after some cmax grew. */
void dsmc__cells_rates(dsmc_cells *c);

/* Bits per coordinate in a key; at most 40, so that index + bias is exact in a double. */
static inline int dsmc__cells_bits(int d) { return d == 1 ? 40 : 63 / d; }

/* Cell key of velocity u at level l; 0 on success, DSMC_ERANGE outside the key range. */
static inline int dsmc__cells_key(const dsmc_cells *c, int l, const double *u, uint64_t *key) {
  const int bits = dsmc__cells_bits(c->d);
  const double bias = (double)((uint64_t)1 << (bits - 1));
  uint64_t k = 0;
  for (int x = 0; x < c->d; x++) {
    double f = floor(u[x] * c->lv[l].inv_h) + bias;
    /* room for the neighbours at -1 and +1 */
    if (!(f >= 1 && f <= 2 * bias - 2)) return DSMC_ERANGE;
    k |= (uint64_t)f << (bits * x);
  }
  *key = k;
  return 0;
}

/* The key of the cell at offset o (0 .. 3^d - 1) around `key`. */
static inline uint64_t dsmc__cells_neighbour(const dsmc_cells *c, uint64_t key, int o) {
  const int bits = dsmc__cells_bits(c->d);
  for (int x = 0; x < c->d; x++, o /= 3) key += ((uint64_t)(o % 3) - 1) << (bits * x);
  return key;
}

/* Fibonacci hashing: the high bits of key x 2^64/phi, folded down. */
static inline size_t dsmc__cells_slot(uint64_t key, size_t mask) {
  uint64_t h = key * 0x9E3779B97F4A7C15ull;
  return (size_t)(h ^ (h >> 29) ^ (h >> 43)) & mask;
}

/* Index of the cell with `key` at level l, or -1 if it has none. */
static inline long dsmc__cells_find(const dsmc_cells *c, int l, uint64_t key) {
  const dsmc_cell_level *lv = &c->lv[l];
  for (size_t s = dsmc__cells_slot(key, lv->mask);; s = (s + 1) & lv->mask) {
    if (lv->cell[s].key == key) return (long)s;
    if (lv->cell[s].key == DSMC_CELL_FREE) return -1;
  }
}

/* Deepest level m (-1 .. L) at which velocities a and b are neighbours. */
static inline int dsmc__cells_depth(const dsmc_cells *c, const double *a, const double *b) {
  int m = -1;
  for (int l = 0; l < c->levels; l++) {
    double ih = c->lv[l].inv_h;
    for (int x = 0; x < c->d; x++)
      if (fabs(floor(a[x] * ih) - floor(b[x] * ih)) > 1) return m;
    m = l;
  }
  return m;
}

#endif
