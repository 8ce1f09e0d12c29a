/* Validation: the whole scene checked in one pass, into the plan that sim creation
 * and the effective scene read (immutable until the scene changes).  Each
 * key's own type and range come from the key table; the rules between keys
 * are here. */
#include "scene.h"
#include "scene-weights.h"

#include <stdlib.h>
#include <string.h>

/* Observations per run when observe.every is not given. */
#define DEFAULT_OBSERVATIONS 100

void dsmc__plan_free(dsmc_plan *pl) {
  free(pl->moments.v);
  free(pl->pair_moments.v);
  pl->moments = pl->pair_moments = (dsmc_list){NULL, 0};
}

static int list_copy(dsmc_list *to, const dsmc_list *from) {
  *to = (dsmc_list){NULL, from->n};
  if (!from->v) return 0;
  to->v = malloc((from->n ? from->n : 1) * sizeof *to->v);
  if (!to->v) return DSMC_ENOMEM;
  memcpy(to->v, from->v, from->n * sizeof *to->v);
  return 0;
}

int dsmc__plan_copy(dsmc_plan *to, const dsmc_plan *from) {
  *to = *from;
  int st = list_copy(&to->moments, &from->moments);
  if (!st) st = list_copy(&to->pair_moments, &from->pair_moments);
  else to->pair_moments = (dsmc_list){NULL, 0};
  if (st) dsmc__plan_free(to);
  return st;
}

/* Every key of a section, in table order. */
static int read_section(const dsmc_scene *sc, const char *section, dsmc_plan *pl, char *err) {
  for (const dsmc_key_spec *k = dsmc__scene_keys; k->key; k++) {
    if (strcmp(k->section, section)) continue;
    int st = dsmc__scene_read_key(sc, k, pl, err);
    if (st) return st;
  }
  return 0;
}

/* Which of the run keys go together, decided by presence alone. */
static int check_run_keys(const dsmc_scene *sc, char *err) {
  const dsmc_scene_entry *ec = dsmc__scene_find(sc, "run", "collisions");
  const dsmc_scene_entry *ed = dsmc__scene_find(sc, "run", "duration");
  if (ec && ed)
    return dsmc__fail(err, DSMC_ESCENE,
                      "%s: [run] takes one of 'collisions' (per particle) or 'duration', "
                      "and both are given (duration at %s)",
                      ec->where, ed->where);
  int nforce = (int)dsmc_scene_plugin_count(sc, "forcing");
  const dsmc_scene_entry *edt = dsmc__scene_find(sc, "run", "dt");
  const dsmc_scene_entry *edc = dsmc__scene_find(sc, "run", "dt_collisions");
  if (nforce && !edt && !edc)
    return dsmc__fail(err, DSMC_ESCENE,
                      "scene: [run] needs 'dt' (physical) or 'dt_collisions' (mean free times), "
                      "the splitting time step, because the scene has forcings");
  if (edt && edc)
    return dsmc__fail(err, DSMC_ESCENE, "%s: give run.dt or run.dt_collisions, not both (%s)",
                      edc->where, edt->where);
  if (!nforce && (edt || edc))
    return dsmc__fail(err, DSMC_ESCENE,
                      "%s: run.%s is set but the scene has no forcing (free cooling needs no "
                      "time step)",
                      edt ? edt->where : edc->where, edt ? "dt" : "dt_collisions");
  return 0;
}

/* <c^s> and <<g^s>> diverge for s <= -d. */
static int check_moments(const dsmc_scene *sc, const char *key, const dsmc_list *s, int dim,
                         char *err) {
  for (size_t i = 0; i < s->n; i++)
    if (!(s->v[i] > -dim))
      return dsmc__fail(err, DSMC_ERANGE, "%s: observe.%s: s = %g diverges (need s > -d = %d)",
                        dsmc__scene_find(sc, "observe", key)->where, key, s->v[i], -dim);
  return 0;
}

/* The values that follow from others, and the rules between values. */
static int derive(const dsmc_scene *sc, dsmc_plan *pl, char *err) {
  pl->by_collisions = !isnan(pl->collisions);
  /* a run length is optional: a host that steps by hand needs none, only
   * dsmc_sim_run does (length and every stay NAN then) */
  pl->has_length = pl->by_collisions || !isnan(pl->duration);
  pl->length = pl->by_collisions ? pl->collisions : pl->duration;
  if (pl->has_length && isnan(pl->every)) pl->every = pl->length / DEFAULT_OBSERVATIONS;
  if (!isnan(pl->hist_to) && !(pl->hist_to >= pl->hist_from)) {
    const dsmc_scene_entry *e = dsmc__scene_find(sc, "observe", "hist_to");
    return dsmc__fail(err, DSMC_ERANGE,
                      "%s: observe.hist_to = %g is before hist_from = %g: no observation would "
                      "enter the histogram",
                      e ? e->where : "scene", pl->hist_to, pl->hist_from);
  }
  if (!(pl->hist_max > pl->hist_min)) {
    const dsmc_scene_entry *e = dsmc__scene_find(sc, "observe", "hist_max");
    if (!e) e = dsmc__scene_find(sc, "observe", "hist_min");
    return dsmc__fail(err, DSMC_ERANGE, "%s: observe.hist_max = %g must exceed hist_min = %g",
                      e ? e->where : "scene", pl->hist_max, pl->hist_min);
  }
  int st = check_moments(sc, "moments", &pl->moments, pl->dim, err);
  if (!st) st = check_moments(sc, "pair_moments", &pl->pair_moments, pl->dim, err);
  return st;
}

static int build_plan(const dsmc_scene *sc, dsmc_plan *pl, char *err) {
  int st = read_section(sc, "system", pl, err);
  if (st) return st;
  /* threads promise the same output on any count: the counter-based numbers */
  if (dsmc__scene_find(sc, "system", "threads") && !dsmc__scene_find(sc, "system", "numbers"))
    pl->counter_numbers = 1;
  const dsmc_scene_plugin *k = dsmc__scene_nth_plugin(sc, "kernel", 0);
  if (!k)
    return dsmc__fail(err, DSMC_ESCENE,
                      "scene: no collision kernel; add a section such as [kernel hard]");
  pl->alpha = k->given[k->lp.nparams] ? k->params[k->lp.nparams] : 1.0;
  if ((st = check_run_keys(sc, err))) return st;
  if (!(st = read_section(sc, "run", pl, err)) && !(st = read_section(sc, "observe", pl, err)))
    st = derive(sc, pl, err);
  if (!st && !(st = read_section(sc, "weights", pl, err))) st = dsmc__weights_plan(sc, pl, err);
  return st;
}

int dsmc_scene_validate(dsmc_scene *sc) {
  if (!sc) return DSMC_EINVAL;
  dsmc__scene_invalidate(sc);
  dsmc_plan plan;
  memset(&plan, 0, sizeof plan);
  int st = build_plan(sc, &plan, sc->err);
  if (st) {
    dsmc__plan_free(&plan);
    return st;
  }
  sc->plan = plan;
  sc->validated = 1;
  return 0;
}
