/* Histogram errors of the weighted mode.  A bin's content is a sum of
 * weights, not a count, so Poisson errors do not apply; and snapshots of
 * one run are correlated.  The error is the batch-means one: snapshots are
 * summed in blocks, at most 64 of them (when full, neighbours are joined
 * and the block length doubles), and the standard error of the mean per
 * snapshot comes from the spread of the block means.  With blocks far
 * longer than the tail's correlation time (a few collision times) this is
 * an honest error bar. */
#include "weights.h"

#include <stdlib.h>
#include <string.h>

#include "core/binio.h"
#include "dsmc.h"

#define MAX_BLOCKS 64

struct dsmc_whist {
  size_t bins;
  double *count;        /* particles counted per bin, over all snapshots */
  double *block;        /* MAX_BLOCKS x bins: sums of the completed blocks */
  double *open;         /* the block being filled */
  size_t nblocks, block_len, in_open;
};

int dsmc__whist_new(size_t bins, dsmc_whist **out) {
  dsmc_whist *x = calloc(1, sizeof *x);
  if (!x) return DSMC_ENOMEM;
  x->bins = bins;
  x->block_len = 1;
  x->count = calloc(bins, sizeof *x->count);
  x->block = calloc(bins * MAX_BLOCKS, sizeof *x->block);
  x->open = calloc(bins, sizeof *x->open);
  if (!x->count || !x->block || !x->open) {
    dsmc__whist_free(x);
    return DSMC_ENOMEM;
  }
  *out = x;
  return 0;
}

void dsmc__whist_free(dsmc_whist *x) {
  if (!x) return;
  free(x->count);
  free(x->block);
  free(x->open);
  free(x);
}

/* Full: join neighbours, so 32 blocks of twice the length remain. */
static void join_blocks(dsmc_whist *x) {
  for (size_t b = 0; b < MAX_BLOCKS / 2; b++)
    for (size_t k = 0; k < x->bins; k++)
      x->block[b * x->bins + k] =
          x->block[2 * b * x->bins + k] + x->block[(2 * b + 1) * x->bins + k];
  memset(x->block + MAX_BLOCKS / 2 * x->bins, 0, MAX_BLOCKS / 2 * x->bins * sizeof *x->block);
  x->nblocks = MAX_BLOCKS / 2;
  x->block_len *= 2;
}

void dsmc__whist_snapshot(dsmc_whist *x, const double *wbin, const double *nbin) {
  for (size_t k = 0; k < x->bins; k++) {
    x->open[k] += wbin[k];
    x->count[k] += nbin[k];
  }
  if (++x->in_open < x->block_len) return;
  if (x->nblocks == MAX_BLOCKS) join_blocks(x);
  memcpy(x->block + x->nblocks * x->bins, x->open, x->bins * sizeof *x->open);
  memset(x->open, 0, x->bins * sizeof *x->open);
  x->nblocks++;
  x->in_open = 0;
}

void dsmc__whist_bin(const dsmc_whist *x, size_t k, double *se, double *count) {
  if (count) *count = x->count[k];
  if (!se) return;
  size_t B = x->nblocks;
  if (B < 2) {
    *se = NAN;
    return;
  }
  double mean = 0, var = 0, L = (double)x->block_len;
  for (size_t b = 0; b < B; b++) mean += x->block[b * x->bins + k] / L;
  mean /= (double)B;
  for (size_t b = 0; b < B; b++) {
    double dev = x->block[b * x->bins + k] / L - mean;
    var += dev * dev;
  }
  *se = sqrt(var / ((double)B - 1) / (double)B); /* per snapshot */
}

/* bins (0: none), the block state, the counts, the open block and the
 * completed blocks (those past nblocks are zero) */
void dsmc__whist_save(FILE *fp, const dsmc_whist *x) {
  if (!x) {
    put_u64(fp, 0);
    return;
  }
  put_u64(fp, x->bins);
  put_u64(fp, x->nblocks);
  put_u64(fp, x->block_len);
  put_u64(fp, x->in_open);
  put(fp, x->count, x->bins * sizeof *x->count);
  put(fp, x->open, x->bins * sizeof *x->open);
  put(fp, x->block, x->nblocks * x->bins * sizeof *x->block);
}

int dsmc__whist_restore(struct reader *r, size_t bins, dsmc_whist **out) {
  *out = NULL;
  uint64_t saved = get_u64(r);
  if (saved == 0) return r->short_read ? DSMC_EIO : 0;
  if (saved != bins) return DSMC_EIO;
  dsmc_whist *x;
  if (dsmc__whist_new(bins, &x)) return DSMC_ENOMEM;
  x->nblocks = get_u64(r);
  x->block_len = get_u64(r);
  x->in_open = get_u64(r);
  if (x->nblocks > MAX_BLOCKS || x->block_len < 1 || x->in_open >= x->block_len ||
      x->nblocks * bins * sizeof *x->block > r->left) {
    dsmc__whist_free(x);
    return DSMC_EIO;
  }
  get(r, x->count, bins * sizeof *x->count);
  get(r, x->open, bins * sizeof *x->open);
  get(r, x->block, x->nblocks * bins * sizeof *x->block);
  if (r->short_read) {
    dsmc__whist_free(x);
    return DSMC_EIO;
  }
  *out = x;
  return 0;
}
