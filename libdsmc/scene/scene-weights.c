/* The [weights] section's rules: the values that follow from others (the
 * cap and per_ln_c by default), the checks between them, and what the
 * weighted mode does not serve, each refused with one line.  Its keys are
 * rows of the key table (scene-keys.c). */
#include "scene-weights.h"

#include <string.h>

static const char *where_of(const dsmc_scene *sc, const char *key) {
  const dsmc_scene_entry *e = dsmc__scene_find(sc, "weights", key);
  return e ? e->where : "[weights]";
}

/* The cap and the tail's share of it. */
static int derive(const dsmc_scene *sc, const dsmc_plan *pl, dsmc_wplan *wp, char *err) {
  if (wp->cap == 0) wp->cap = (size_t)fmax(16, 4.0 * (double)pl->particles);
  if (wp->cap < 2 * pl->particles)
    return dsmc__fail(err, DSMC_ERANGE,
                      "%s: weights.particles = %zu must be at least twice system.particles = "
                      "%zu (room for the particles the collisions make)",
                      where_of(sc, "particles"), wp->cap, pl->particles);
  if (!(wp->split_to > wp->tail_from))
    return dsmc__fail(err, DSMC_ERANGE, "%s: weights.split_to = %g must exceed tail_from = %g",
                      where_of(sc, "split_to"), wp->split_to, wp->tail_from);
  /* per_ln_c unset: 1000, or fewer so that the tail takes at most a quarter
   * of what a reduction leaves; the tail must leave the bulk room */
  double span = log(wp->split_to / wp->tail_from), room = wp->reduce_to * (double)wp->cap;
  if (isnan(wp->per_ln_c)) wp->per_ln_c = fmax(1, fmin(1000, 0.25 * room / span));
  if (wp->per_ln_c * span > 0.5 * room)
    return dsmc__fail(err, DSMC_ERANGE,
                      "%s: [weights]: the tail wants per_ln_c x ln(split_to / tail_from) = %.4g "
                      "particles, more than half of reduce_to x particles = %.4g: raise "
                      "weights.particles or lower per_ln_c or split_to",
                      where_of(sc, "per_ln_c"), wp->per_ln_c * span, room);
  return 0;
}

/* What the mode does not serve; forcings are checked at creation, where
 * their flows are known (sim/weighted.c). */
static int served(const dsmc_scene *sc, const dsmc_plan *pl, char *err) {
  if (pl->dim > 3)
    return dsmc__fail(err, DSMC_ESCENE,
                      "[weights]: the weighted mode serves d = 1, 2, 3 (its merge cells), not "
                      "d = %d",
                      pl->dim);
  for (size_t k = 0; k < sc->nplugins; k++)
    if (sc->plugins[k].kind == DSMC_PLUGIN_KERNEL && sc->plugins[k].lp.desc->collide)
      return dsmc__fail(err, DSMC_ESCENE,
                        "%s: [weights]: kernel '%s' brings its own collide; the weighted mode "
                        "runs power-law kernels in the library's loop only",
                        sc->plugins[k].where, sc->plugins[k].name);
  size_t nf = dsmc_scene_plugin_count(sc, "forcing");
  if (nf > 1)
    return dsmc__fail(err, DSMC_ESCENE,
                      "[weights]: the weighted mode serves at most one forcing, the scene has %zu",
                      nf);
  if (pl->split_flows)
    return dsmc__fail(err, DSMC_ESCENE,
                      "%s: [weights]: run.flows = split is not served: the weighted mode applies "
                      "the scale flows exactly and white noise at half steps of run.dt",
                      dsmc__scene_find(sc, "run", "flows")->where);
  return 0;
}

int dsmc__weights_plan(const dsmc_scene *sc, dsmc_plan *pl, char *err) {
  dsmc_wplan *wp = &pl->weights;
  wp->active = sc->weights_section;
  if (!wp->active) return 0;
  int st = derive(sc, pl, wp, err);
  return st ? st : served(sc, pl, err);
}
