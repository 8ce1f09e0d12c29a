/* The energy source at infinity inside the weighted loop.  Its events are
 * a Poisson process of `rate` per particle per unit time, each putting one
 * particle at speed V in a random direction (plus the centre-of-mass
 * velocity the events so far left, as in the plain engine).  The law for
 * the measure sum w delta(v - v_i) is that the mass leaving dv is
 * rate f(v) dv and lands on the sphere |v| = V.
 *
 * One event moves at most `piece` of weight: a particle no heavier jumps
 * wholly at `rate`; a heavier one i sends a piece of that weight to V at
 * rate rate w_i / piece and keeps the rest, which is the same mass rate
 * rate w_i.  Why the cap: the energy one event brings is its weight times
 * V^2, and it is the source's own finite-N parameter (epsilon = V^2 /
 * (N <v^2>) for the plain gas).  Whole particles picked by count would
 * make it the weight of the heavy bulk particles the reduction leaves
 * under hard kernels (8.5 / N at a cap of 12 N), and the cascade that of a
 * plain gas that many times smaller (3-10 % too steep, doc/results.md
 * 12b).  With equal weights 1/N and piece 1/N every particle jumps
 * wholly: the plain process.  The loop draws the events as candidates
 * competing with the collisions' at the total rate rate (n + W / piece),
 * each stream thinned to its particles:
 *   by count, rate per particle: moves i wholly when w_i <= piece;
 *   by weight, rate W / piece in all: moves a piece of i when w_i > piece. */
#include "weights.h"

#include "dsmc.h"

double dsmc__wsource_rate(const dsmc_wsource *src, const dsmc_wstore *s) {
  return src->rate * ((double)s->n + s->W / src->piece);
}

/* The particle an event takes (SIZE_MAX: the stream's draw is thinned
 * away) and whether it moves wholly.  Both streams split the particles at
 * the same line, a hair above the piece: equal weights 1/N and a piece
 * W / N differ by rounding, and they must jump wholly, not leave a weight
 * of 1e-20 behind. */
static size_t pick(dsmc_wsource *src, const dsmc_wstore *s, int *whole) {
  const double light = src->piece * (1 + 1e-9);
  double by_count = (double)s->n, total = by_count + s->W / src->piece;
  if (dsmc_rng_u01(src->rng) * total < by_count) {
    size_t i = dsmc_rng_index(src->rng, s->n);
    *whole = 1;
    return s->w[i] <= light ? i : SIZE_MAX;
  }
  size_t i = dsmc__fenwick_find(&s->fw, dsmc_rng_u01(src->rng) * dsmc__fenwick_total(&s->fw));
  if (i >= s->n) i = s->n - 1;
  *whole = 0;
  return s->w[i] > light ? i : SIZE_MAX;
}

int dsmc__wsource_event(dsmc_wsource *src, dsmc_wstore *s, size_t *moved, size_t *changed,
                        char *err) {
  const int d = s->d;
  double cm[DSMC_MAX_DIM], c2 = 0;
  for (int k = 0; k < d; k++) {
    cm[k] = src->P[k] / s->W;
    c2 += cm[k] * cm[k];
  }
  double th2 = s->e2 / s->W - c2; /* internal <v^2> in the centre-of-mass frame */
  double u0 = th2 > 0 ? sqrt(2 * th2 / d) : 0;
  double Vi = src->relative ? src->V * u0 : src->V * exp(-s->log_scale);
  if (!(Vi > u0))
    return dsmc__fail(err, DSMC_EINVAL,
                      "forcing 'source': the bulk thermal speed (%g) has reached the source speed "
                      "V = %g: the energy source is no longer 'at infinity'",
                      u0 * exp(s->log_scale), Vi * exp(s->log_scale));
  int whole;
  size_t i = pick(src, s, &whole);
  *moved = *changed = i;
  if (i == SIZE_MAX) return 0;
  double dir[DSMC_MAX_DIM], y[DSMC_MAX_DIM];
  if (d == 1) dir[0] = (dsmc_rng_u64(src->rng) >> 63) ? 1.0 : -1.0;
  else dsmc_unit(src->rng, d, dir);
  double *vi = s->v + i * (size_t)d, m = whole ? s->w[i] : src->piece, de = 0;
  for (int k = 0; k < d; k++) {
    y[k] = Vi * dir[k] + cm[k];
    de += y[k] * y[k] - vi[k] * vi[k];
    src->P[k] += m * (y[k] - vi[k]);
  }
  if (whole) {
    for (int k = 0; k < d; k++) vi[k] = y[k];
  } else {
    s->w[i] -= m;
    dsmc__fenwick_add(&s->fw, i, -m);
    *moved = dsmc__wstore_append(s, y, m); /* room: the loop stops short of alloc */
  }
  s->e2 += m * de;
  src->de2 += m * de;
  src->events++;
  return 0;
}
