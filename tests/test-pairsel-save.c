/* The pair-selection tables in a snapshot (collide/pairsel-cells-save.c,
 * pairsel-speedclass.c): after 20 batches of collisions have moved the
 * members of the speed classes (d = 3, nu = 2) and of the velocity cells
 * (d = 2, nu = -2, gcut = 0.01) out of their build order,
 * 1. save, restore and save again gives the same bytes (the order is
 *    carried: records in each bucket, members in each cell, class
 *    members), the restored cells are filed where the velocities say
 *    (cells_check), and a fresh build from the same velocities saves other
 *    bytes (so the order is not the build's);
 * 2. the restored tables draw the same collisions: one more batch from the
 *    original and from the restored tables, with equal streams, leaves the
 *    same velocities bit for bit;
 * 3. a saved state that does not describe the velocities is refused with
 *    DSMC_ERANGE and leaves nothing allocated: a member named twice in a
 *    cell, a record in the wrong bucket, a particle in another speed class,
 *    a stream cut short. */
#include <dsmc.h>
#include <stdlib.h>
#include <string.h>

#include "cells-check.h"
#include "collide/pairsel.h"
#include "core/binio.h"
#include "tap.h"
#include "testutil.h"

enum { N = 500 };
static const double GCUT = 0.01;

typedef struct tables {
  int cells, d;
  double nu;
  dsmc_speedclass s;
  dsmc_cells c;
} tables;

static void random_velocities(gsl_rng *r, double *v, size_t n, int d) {
  for (size_t i = 0; i < n * (size_t)d; i++) v[i] = gsl_ran_gaussian(r, M_SQRT1_2);
}

static int batch(tables *t, double *v, gsl_rng *r) {
  dsmc_collide_job job = {.v = v, .n = N, .dim = t->d, .p = 0.9, .tau_max = INFINITY,
                          .max_coll = N / 2, .vmax = 10, .v0 = 1, .rng = r};
  uint64_t over = 0;
  return t->cells ? dsmc__collide_cells(&t->c, &job, t->nu, 1, 1.0, &over)
                  : dsmc__collide_speedclass(&t->s, &job, t->nu, 1, 1.0, &over);
}

static char *save(const tables *t, size_t *len) {
  char *buf = NULL;
  FILE *fp = open_memstream(&buf, len);
  if (t->cells) dsmc__cells_save(fp, &t->c);
  else dsmc__sc_save(fp, &t->s);
  fclose(fp);
  return buf;
}

static int restore(tables *t, const char *buf, size_t len, const double *v) {
  reader r = {(const unsigned char *)buf, len, 0};
  int st = t->cells ? dsmc__cells_restore(&t->c, &r, v, N, t->d, t->nu, GCUT)
                    : dsmc__sc_restore(&t->s, &r, v, N, t->d, t->nu);
  return !st && (r.short_read || r.left) ? DSMC_ERANGE : st;
}

static void release(tables *t) {
  if (t->cells) dsmc__cells_free(&t->c);
  else dsmc__sc_free(&t->s);
}

static int build(tables *t, const double *v) {
  return t->cells ? dsmc__cells_init(&t->c, v, N, t->d, t->nu, GCUT, 1.0)
                  : dsmc__sc_init(&t->s, v, N, t->d, t->nu);
}

/* A copy of buf with the u32 at byte `at` set to x. */
static char *edited(const char *buf, size_t len, size_t at, uint32_t x) {
  char *e = malloc(len);
  memcpy(e, buf, len);
  memcpy(e + at, &x, sizeof x);
  return e;
}

static void refused(tables *t, const char *buf, size_t len, const double *v, const char *what) {
  tables u = *t;
  int st = restore(&u, buf, len, v);
  if (!st) release(&u);
  tap_ok(st == DSMC_ERANGE, "%s: %s refused (status %d)", t->cells ? "cells" : "speed classes",
         what, st);
}

/* The first members of two classes swapped: each is then in a class its speed is not in. */
static void swapped_classes(tables *t, const char *buf, size_t len, const double *v) {
  size_t at = 8 + 8 * DSMC_SC_CLASSES, first = 0, second = 0;
  int found = 0;
  for (int k = 0; k < DSMC_SC_CLASSES && found < 2; k++) {
    uint32_t count;
    memcpy(&count, buf + 8 + 8 * k, sizeof count);
    if (count && found++ == 0) first = at;
    else if (count) second = at;
    at += 4 * (size_t)count;
  }
  uint32_t a, b;
  memcpy(&a, buf + first, 4);
  memcpy(&b, buf + second, 4);
  char *e = edited(buf, len, first, b), *f = edited(e, len, second, a);
  refused(t, f, len, v, "a particle filed in another class");
  free(e);
  free(f);
}

static void damaged(tables *t, const char *buf, size_t len, const double *v) {
  refused(t, buf, len - 4, v, "a stream cut short");
  if (!t->cells) {
    swapped_classes(t, buf, len, v);
    return;
  }
  /* the first level's first record: v0, bytes, updates, then bucket, size,
   * grid, count, members */
  uint32_t m0, b;
  memcpy(&b, buf + 24, 4);
  memcpy(&m0, buf + 40, 4);
  char *e = edited(buf, len, 44, m0);
  refused(t, e, len, v, "a member named twice");
  free(e);
  e = edited(buf, len, 24, b + 1);
  refused(t, e, len, v, "a record in the wrong bucket");
  free(e);
}

static void round_trip(int cells) {
  static double v[N * 3], w[N * 3], at_save[N * 3];
  tables t = {.cells = cells, .d = cells ? 2 : 3, .nu = cells ? -2 : 2};
  const char *name = cells ? "cells d=2 nu=-2" : "speed classes d=3 nu=2";
  gsl_rng *r = dsmc_rng_stream(17, 0);
  random_velocities(r, v, N, t.d);
  int st = build(&t, v);
  for (int k = 0; k < 20 && !st; k++) st = batch(&t, v, r);
  size_t len = 0, len2 = 0, len3 = 0;
  char *buf = save(&t, &len);
  memcpy(at_save, v, sizeof at_save);
  tables u = t, f = t;
  int st2 = restore(&u, buf, len, v), st3 = build(&f, v);
  char *again = st2 ? NULL : save(&u, &len2), *fresh = st3 ? NULL : save(&f, &len3);
  long wrong = cells && !st2 ? cells_check(&u.c, v) : 0;
  tap_ok(!st && !st2 && again && len2 == len && !memcmp(buf, again, len) && wrong == 0,
         "%s: restored and saved again, the same %zu bytes (%ld filed wrong)", name, len, wrong);
  tap_ok(fresh && (len3 != len || memcmp(buf, fresh, len)),
         "%s: a fresh build from the same velocities has another order", name);
  memcpy(w, v, sizeof w);
  gsl_rng *r2 = gsl_rng_clone(r);
  int sa = batch(&t, v, r), sb = st2 ? -1 : batch(&u, w, r2);
  tap_ok(!sa && !sb && !memcmp(v, w, sizeof v),
         "%s: the next batch from the restored tables = from the original, bit for bit", name);
  damaged(&t, buf, len, at_save);
  if (!st2) release(&u);
  if (!st3) release(&f);
  release(&t);
  free(buf);
  free(again);
  free(fresh);
  gsl_rng_free(r2);
  gsl_rng_free(r);
}

int main(void) {
  round_trip(0);
  round_trip(1);
  return tap_done();
}
