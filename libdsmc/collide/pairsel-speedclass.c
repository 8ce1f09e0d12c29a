/* Speed classes for nu > 0: building, moving a particle, freeing.  The
 * thinning argument is in pairsel-speedclass.h and doc/design.md. */
#include "pairsel-speedclass.h"

#include <stdlib.h>

#include "core/bigalloc.h"
#include "core/binio.h"

/* Headroom: speeds may grow by 2^4 over the fastest at build time before a
 * rebuild is needed. */
enum { HEADROOM_CLASSES = 8 * 8 };

static double key_value(uint64_t key) {
  uint64_t b = key << 49;
  double x;
  memcpy(&x, &b, sizeof x);
  return x;
}

/* Slots for a class of `count` members: enough slack that a class's count,
 * a random walk, rarely reaches it (each time it does, the rate changes). */
static uint32_t slots_for(uint32_t count) { return count + 8 + count / 32; }

static int grow(dsmc_speedclass *s, dsmc_sc_class *c) {
  uint32_t cap = slots_for(c->count + 1);
  if (cap > c->alloc) {
    uint32_t alloc = cap + cap / 2;
    uint32_t *m = realloc(c->member, alloc * sizeof *m);
    if (!m) return DSMC_ENOMEM;
    c->member = m;
    c->alloc = alloc;
  }
  c->cap = cap;
  s->caps_changed = 1;
  return 0;
}

int dsmc__sc_move(dsmc_speedclass *s, uint32_t i, int from, uint32_t at, int k) {
  dsmc_sc_class *c = &s->c[k];
  if (c->count == c->cap && grow(s, c)) return DSMC_ENOMEM;
  dsmc_sc_class *o = &s->c[from];
  uint32_t last = o->member[--o->count]; /* swap-remove */
  o->member[at] = last;
  s->pos[last] = at;
  s->pos[i] = c->count;
  c->member[c->count++] = i;
  return 0;
}

int dsmc__sc_reweigh(dsmc_speedclass *s) {
  double w[DSMC_SC_CLASSES];
  s->z = 0;
  for (int k = 0; k < DSMC_SC_CLASSES; k++) {
    w[k] = (double)s->c[k].cap * s->bound[k];
    s->z += w[k];
  }
  gsl_ran_discrete_free(s->alias);
  s->alias = gsl_ran_discrete_preproc(DSMC_SC_CLASSES, w);
  s->caps_changed = 0;
  return s->alias ? 0 : DSMC_ENOMEM;
}

/* The classes' place on the v^2 axis and their bounds A_k. */
static void place_classes(dsmc_speedclass *s, uint64_t key_lo) {
  s->key_lo = key_lo;
  for (int k = 0; k < DSMC_SC_CLASSES; k++) {
    double edge2 = key_value(key_lo + (uint64_t)k + 1); /* class k: v^2 < edge2 */
    s->bound[k] = pow(edge2, 0.5 * s->nu) * (1 + 1e-12); /* over pow's rounding */
  }
}

static inline double row_v2(const double *row, const int d) {
  double v2 = 0;
  for (int k = 0; k < d; k++) v2 += row[k] * row[k];
  return v2;
}

/* The class of every particle, in three sequential passes over the rows:
 * the top speed (the classes are placed under it), each class's count
 * (pos[] holds the class meanwhile), then the members.  d is a constant in
 * each instance (the passes are most of a step's fixed cost at large N). */
static inline DSMC_ALWAYS_INLINE_ int rebuild(dsmc_speedclass *s, const double *v, const int d) {
  const size_t n = s->n;
  double max2 = 0;
  for (size_t i = 0; i < n; i++) {
    double v2 = row_v2(v + i * d, d);
    if (!isfinite(v2)) return DSMC_ERANGE;
    if (v2 > max2) max2 = v2;
  }
  uint64_t top = dsmc__sc_key(max2 > 0 ? max2 : 1) + HEADROOM_CLASSES;
  place_classes(s, top - (DSMC_SC_CLASSES - 1));
  for (int k = 0; k < DSMC_SC_CLASSES; k++) s->c[k].count = 0;
  for (size_t i = 0; i < n; i++) {
    int k = dsmc__sc_class_of(s, row_v2(v + i * d, d));
    s->pos[i] = (uint32_t)k;
    s->c[k].count++;
  }
  for (int k = 0; k < DSMC_SC_CLASSES; k++) {
    dsmc_sc_class *c = &s->c[k];
    c->cap = c->count ? slots_for(c->count) : 0; /* empty classes weigh nothing until entered */
    if (c->cap > c->alloc) {
      uint32_t alloc = c->cap + c->cap / 2;
      uint32_t *m = realloc(c->member, alloc * sizeof *m);
      if (!m) return DSMC_ENOMEM;
      c->member = m;
      c->alloc = alloc;
    }
    c->count = 0;
  }
  for (size_t i = 0; i < n; i++) {
    dsmc_sc_class *c = &s->c[s->pos[i]];
    s->pos[i] = c->count;
    c->member[c->count++] = (uint32_t)i;
  }
  return dsmc__sc_reweigh(s);
}

int dsmc__sc_rebuild(dsmc_speedclass *s, const double *v) {
  if (s->d == 3) return rebuild(s, v, 3);
  if (s->d == 2) return rebuild(s, v, 2);
  if (s->d == 1) return rebuild(s, v, 1);
  return rebuild(s, v, s->d);
}

int dsmc__sc_init(dsmc_speedclass *s, const double *v, size_t n, int d, double nu) {
  memset(s, 0, sizeof *s);
  s->n = n;
  s->d = d;
  s->nu = nu;
  s->c_nu = nu > 1 ? pow(2, nu - 1) : 1;
  s->pos = dsmc__bigalloc(n * sizeof *s->pos);
  if (!s->pos) return DSMC_ENOMEM;
  int st = dsmc__sc_rebuild(s, v);
  if (st) dsmc__sc_free(s);
  return st;
}

void dsmc__sc_free(dsmc_speedclass *s) {
  for (int k = 0; k < DSMC_SC_CLASSES; k++) free(s->c[k].member);
  free(s->pos);
  gsl_ran_discrete_free(s->alias);
  memset(s, 0, sizeof *s);
}

/* Snapshots: the classes' place, each class's count and capacity, then the
 * members in their order (the proposals read a slot, so the order is part
 * of the process's state). */
void dsmc__sc_save(FILE *fp, const dsmc_speedclass *s) {
  put_u64(fp, s->key_lo);
  for (int k = 0; k < DSMC_SC_CLASSES; k++) {
    put_u32(fp, s->c[k].count);
    put_u32(fp, s->c[k].cap);
  }
  for (int k = 0; k < DSMC_SC_CLASSES; k++)
    if (s->c[k].count) put(fp, s->c[k].member, s->c[k].count * sizeof *s->c[k].member);
}

/* The members of class k from r: each one a particle of that class, and
 * none seen before (pos[] starts at UINT32_MAX). */
static int restore_members(dsmc_speedclass *s, reader *r, const double *v, int k) {
  dsmc_sc_class *c = &s->c[k];
  if (!c->count) return 0; /* an empty class may have no array */
  if ((size_t)c->count * sizeof(uint32_t) > r->left) return DSMC_ERANGE;
  get(r, c->member, c->count * sizeof *c->member);
  for (uint32_t a = 0; a < c->count; a++) {
    uint32_t i = c->member[a];
    if (i >= s->n || s->pos[i] != UINT32_MAX ||
        dsmc__sc_class_of(s, row_v2(v + (size_t)i * s->d, s->d)) != k)
      return DSMC_ERANGE;
    s->pos[i] = a;
  }
  return 0;
}

int dsmc__sc_restore(dsmc_speedclass *s, reader *r, const double *v, size_t n, int d,
                     double nu) {
  int st = dsmc__sc_init(s, v, n, d, nu); /* the memory, and a check of the velocities */
  if (st) return st;
  uint64_t key_lo = get_u64(r);
  /* the top class's edge below the key of +Inf (a finite bound A_k) */
  if (key_lo + DSMC_SC_CLASSES >= dsmc__sc_key(INFINITY)) st = DSMC_ERANGE;
  else place_classes(s, key_lo);
  size_t total = 0;
  for (int k = 0; k < DSMC_SC_CLASSES && !st; k++) {
    dsmc_sc_class *c = &s->c[k];
    c->count = get_u32(r);
    c->cap = get_u32(r);
    total += c->count;
    if (c->count > c->cap || c->cap > slots_for((uint32_t)n) || total > n) st = DSMC_ERANGE;
    else if (c->cap > c->alloc) {
      uint32_t *m = realloc(c->member, c->cap * sizeof *m);
      if (!m) st = DSMC_ENOMEM;
      else {
        c->member = m;
        c->alloc = c->cap;
      }
    }
  }
  if (!st && total != n) st = DSMC_ERANGE;
  for (size_t i = 0; i < n && !st; i++) s->pos[i] = UINT32_MAX;
  for (int k = 0; k < DSMC_SC_CLASSES && !st; k++) st = restore_members(s, r, v, k);
  if (!st) st = dsmc__sc_reweigh(s);
  if (st) dsmc__sc_free(s);
  return st;
}
