/* The energy source at infinity inside the weighted loop.  Its events are
 * a Poisson process of `rate` per particle per unit time, each putting one
 * particle at speed V in a random direction (plus the centre-of-mass
 * velocity the events so far left, as in the plain engine).  For weighted
 * particles each particle jumps wholly at that rate, whatever its weight:
 * the mass leaving dv is then rate f(v) dv and lands on the sphere of
 * radius V, the same law for the measure sum w delta(v - v_i) as for the
 * plain gas, and with equal weights it is the plain process itself.  The
 * loop draws the events as candidates competing with the collisions' at
 * rate n x rate (internal time), so they come at their exact times. */
#include "weights.h"

#include "dsmc.h"

int dsmc__wsource_event(dsmc_wsource *src, dsmc_wstore *s, size_t *moved, char *err) {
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
  size_t i = dsmc_rng_index(src->rng, s->n);
  double dir[DSMC_MAX_DIM];
  if (d == 1) dir[0] = (dsmc_rng_u64(src->rng) >> 63) ? 1.0 : -1.0;
  else dsmc_unit(src->rng, d, dir);
  double *vi = s->v + i * (size_t)d, de = 0;
  for (int k = 0; k < d; k++) {
    double y = Vi * dir[k] + cm[k];
    de += y * y - vi[k] * vi[k];
    src->P[k] += s->w[i] * (y - vi[k]);
    vi[k] = y;
  }
  s->e2 += s->w[i] * de;
  src->de2 += s->w[i] * de;
  src->events++;
  *moved = i;
  return 0;
}
