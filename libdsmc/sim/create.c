/* Creating a sim from a validated scene (initial velocities, plugins, the
 * kernel's declared law), freeing it, and its public getters.
 *
 * Collisions run in batches on internal velocities kept near v0 = 1 with zero
 * momentum (renormalised when the exactly tracked energy drifts); the
 * physical scale lives in log_scale and physical time in
 * log_time, so free cooling over any number of collisions neither underflows
 * nor loses precision.  With forcings the step is Strang splitting,
 * F(dt/2) C(dt) F(dt/2) (adjacent half steps merged); without, there is no
 * dt at all and collisions run as the exact jump process. */
#include "sim.h"
#include "weighted.h"
#include "core/random.h"

#include <stdio.h>
#include <stdlib.h>

static void draw_initial(dsmc_sim *sim, gsl_rng *r, int kind) {
  const int d = sim->d;
  for (size_t i = 0; i < sim->n; i++) {
    double *vi = sim->store.v + i * d;
    if (kind == DSMC_INIT_SHELL) {
      dsmc_unit(r, d, vi);
      if (d == 1 && (dsmc_rng_u64(r) >> 63)) vi[0] = -vi[0]; /* the 1-sphere is {-1, +1} */
    } else
      for (int k = 0; k < d; k++)
        vi[k] = kind == DSMC_INIT_MAXWELL ? gsl_ran_gaussian_ziggurat(r, 1.0)
                                          : 2 * dsmc_rng_u01(r) - 1;
  }
}

/* The sim shares the plugin the scene opened and runs its init. */
static int init_plugin(dsmc_sim *sim, const dsmc_scene_plugin *sp, dsmc_loaded_plugin *lp,
                       void **state) {
  char perr[DSMC_ERRLEN] = "";
  dsmc__plugin_share(&sp->lp, lp);
  dsmc_plugin_ctx ctx = {.struct_size = sizeof ctx,
                         .dim = sim->d,
                         .particles = sim->n,
                         .params = sp->params,
                         .alpha = sim->alpha,
                         .kinfo = sp->kind == DSMC_PLUGIN_KERNEL ? &sim->kinfo : NULL,
                         .err = perr,
                         .errlen = sizeof perr};
  int st = lp->desc->init(&ctx, state);
  if (st) {
    dsmc__plugin_close(lp);
    return dsmc__fail(sim->err, st < 0 ? st : DSMC_EINVAL, "%s: plugin '%s': %s", sp->where,
                      sp->name, perr[0] ? perr : dsmc_strerror(st));
  }
  return 0;
}

/* The law a kernel declared must be one the loop can run: sigma > -1 (the
 * angular law is normalisable), nu finite, and a cut-off when g^nu is
 * unbounded at g -> 0.  d = 1 has no angle: sigma is 0 there. */
static int check_kernel_info(dsmc_sim *sim, const dsmc_scene_plugin *sp) {
  dsmc_kernel_info *k = &sim->kinfo;
  if (isnan(k->nu) || isnan(k->sigma))
    return dsmc__fail(sim->err, DSMC_EABI,
                      "%s: kernel '%s' states no law: its init must fill kinfo (nu, sigma, "
                      "gcut), also when the descriptor gives its own collide",
                      sp->where, sp->name);
  if (!isfinite(k->nu))
    return dsmc__fail(sim->err, DSMC_ERANGE, "%s: kernel '%s': nu = %g is not finite", sp->where,
                      sp->name, k->nu);
  if (!(k->sigma > -1) || !isfinite(k->sigma))
    return dsmc__fail(sim->err, DSMC_ERANGE,
                      "%s: kernel '%s': sigma = %g: the angular law |g.n|^sigma is normalisable "
                      "only for sigma > -1",
                      sp->where, sp->name, k->sigma);
  if (k->nu < 0 && !(k->gcut > 0))
    return dsmc__fail(sim->err, DSMC_ERANGE,
                      "%s: kernel '%s': nu = %g < 0: g^nu has no bound as g -> 0; set the "
                      "cut-off gcut > 0 (collisions with g < gcut v0 are dropped)",
                      sp->where, sp->name, k->nu);
  if (k->nu >= 0) k->gcut = 0;
  if (sim->d == 1) k->sigma = 0;
  sim->beta_sigma = dsmc__beta_s(sim->d, k->sigma);
  return 0;
}

/* Everything from the validated scene's plan, read-only: what the sim uses
 * is copied into its own fields, and the plan itself is kept for the run
 * stage (dsmc__sim_plan). */
static int sim_create(const dsmc_scene *sc, dsmc_sim *sim) {
  const dsmc_plan *pl = &sc->plan;
  int st;
  sim->d = pl->dim;
  sim->n = pl->particles;
  sim->alpha = pl->alpha;
  sim->p = 0.5 * (1 + pl->alpha);
  sim->log_time = -INFINITY;
  if (dsmc__plan_copy(&sim->run_plan, pl)) return DSMC_ENOMEM;
  if ((st = dsmc_scene_format(sc, &sim->scene_text)))
    return dsmc__fail(sim->err, st, "cannot keep the scene's text for snapshots and run records");
  sim->counter_numbers = pl->counter_numbers;
  if ((st = dsmc_sim_set_threads(sim, pl->threads))) return st;
  sim->dt = pl->dt;
  sim->dt_collisions = pl->dt_collisions;
  if (dsmc__store_init(&sim->store, sim->d, sim->n))
    return dsmc__fail(sim->err, DSMC_ENOMEM, "cannot allocate %zu particles in d = %d", sim->n,
                      sim->d);
  /* independent streams: 0 initial state, 1 kernel, 2 observation, 3+ forcings */
  gsl_rng *init_rng = dsmc_rng_replica_stream(pl->seed, pl->stream, 0);
  sim->kernel_rng = dsmc_rng_replica_stream(pl->seed, pl->stream, 1);
  sim->obs_rng = dsmc_rng_replica_stream(pl->seed, pl->stream, 2);
  if (!init_rng || !sim->kernel_rng || !sim->obs_rng) {
    gsl_rng_free(init_rng);
    return DSMC_ENOMEM;
  }
  draw_initial(sim, init_rng, pl->init_kind);
  gsl_rng_free(init_rng);
  dsmc__store_normalise(&sim->store);
  sim->store.log_scale = 0; /* physical v0 = 1 at t = 0 */

  size_t nf = dsmc_scene_plugin_count(sc, "forcing");
  sim->forcing_lp = calloc(nf + 1, sizeof *sim->forcing_lp);
  sim->forcings = calloc(nf + 1, sizeof *sim->forcings);
  if (!sim->forcing_lp || !sim->forcings) return DSMC_ENOMEM;
  for (size_t k = 0; k < sc->nplugins; k++) {
    const dsmc_scene_plugin *sp = &sc->plugins[k];
    if (sp->kind == DSMC_PLUGIN_KERNEL) {
      /* NaN: init must state the law */
      sim->kinfo = (dsmc_kernel_info){.nu = NAN, .sigma = NAN, .gcut = 0};
      if ((st = init_plugin(sim, sp, &sim->kernel_lp, &sim->kernel_state))) return st;
      sim->kernel = sim->kernel_lp.desc;
      if ((st = check_kernel_info(sim, sp))) return st;
    } else {
      size_t i = sim->nforcings;
      dsmc_forcing_inst *f = &sim->forcings[i];
      if ((st = init_plugin(sim, sp, &sim->forcing_lp[i], &f->state))) return st;
      sim->nforcings++;
      f->desc = sim->forcing_lp[i].desc;
      f->name = f->desc->name;
      f->rng = dsmc_rng_replica_stream(pl->seed, pl->stream, 3 + (unsigned)i);
      if (!f->rng) return DSMC_ENOMEM;
    }
  }
  /* the scheme depends on nothing that changes during the sim's life */
  dsmc__pairsel_fix(&sim->pairsel, sim->d, sim->n, sim->kinfo.nu, sim->kinfo.gcut,
                    pl->cell_memory);
  int exact = sim->nforcings ? dsmc__flows_choose(sim) : 0;
  if (exact < 0) return DSMC_ENOMEM;
  sim->advance = !sim->nforcings ? dsmc__collide_for : exact ? dsmc__exact_for : dsmc__strang_for;
  return dsmc__weights_create(sim, sc); /* [weights]: its own step */
}

int dsmc_sim_create(dsmc_scene *sc, dsmc_sim **out) {
  if (!sc || !out) return DSMC_EINVAL;
  *out = NULL;
  int st;
  if (!sc->validated && (st = dsmc_scene_validate(sc))) return st; /* its message is the scene's */
  dsmc_sim *sim = calloc(1, sizeof *sim);
  if (!sim) return dsmc__scene_report(sc, DSMC_ENOMEM, NULL);
  /* GSL's error handler is process-wide: nothing here may call it (the
   * generators are allocated without gsl_rng_alloc) and it is never switched */
  st = sim_create(sc, sim);
  if (st) {
    /* no sim to read it from: the scene stage keeps the message */
    dsmc__scene_report(sc, st, sim->err);
    dsmc_sim_free(sim);
    return st;
  }
  *out = sim;
  return 0;
}

void dsmc_sim_free(dsmc_sim *sim) {
  if (!sim) return;
  if (sim->kernel && sim->kernel->destroy && sim->kernel_state)
    sim->kernel->destroy(sim->kernel_state);
  for (size_t k = 0; k < sim->nforcings; k++) {
    dsmc_forcing_inst *f = &sim->forcings[k];
    if (f->desc->destroy && f->state) f->desc->destroy(f->state);
    gsl_rng_free(f->rng);
    dsmc__plugin_close(&sim->forcing_lp[k]);
  }
  dsmc__plugin_close(&sim->kernel_lp);
  free(sim->forcings);
  free(sim->forcing_lp);
  if (sim->kernel_rng) gsl_rng_free(sim->kernel_rng);
  if (sim->obs_rng) gsl_rng_free(sim->obs_rng);
  dsmc__plan_free(&sim->run_plan);
  free(sim->scene_text);
  dsmc__store_free(&sim->store);
  dsmc__pairsel_free(&sim->pairsel);
  dsmc__blocks_free(&sim->blocks);
  dsmc__lazy_free(&sim->lazy);
  dsmc__weights_free(sim->weights);
  free(sim);
}

const char *dsmc_sim_errmsg(const dsmc_sim *sim) { return sim ? sim->err : "no sim"; }

const dsmc_plan *dsmc__sim_plan(const dsmc_sim *sim) { return &sim->run_plan; }

void dsmc__sim_set_stop(dsmc_sim *sim, const volatile sig_atomic_t *stop) { sim->stop = stop; }

int dsmc_sim_state_sized(const dsmc_sim *sim, dsmc_state *out, size_t size) {
  if (!sim) return DSMC_EINVAL;
  double log_v0 = dsmc__store_log_v0(&sim->store);
  dsmc_state st = {.dim = sim->d,
                     .particles = sim->n,
                     .time = exp(sim->log_time),
                     .log_time = sim->log_time,
                     .collisions = 2 * sim->ncoll / (double)sim->n,
                     .temperature = 0.5 * exp(2 * log_v0),
                     .log_v0 = log_v0,
                     .candidates = sim->ncand,
                     .accepted = sim->ncoll,
                     .energy_lost = sim->energy_lost,
                     .energy_injected = sim->energy_injected};
  return dsmc__copy_out(out, size, &st, sizeof st);
}

int dsmc_sim_work_sized(const dsmc_sim *sim, dsmc_work *out, size_t size) {
  if (!sim) return DSMC_EINVAL;
  dsmc_work w = sim->work;
  w.over_bound = sim->pairsel.overbound;
  w.over_bound += sim->lazy.over_bound; /* the lazy flow's margin (flows.c) */
  w.flow_touches = sim->lazy.touches;
  w.flow_flushes = sim->lazy.flushes;
  const dsmc_pairsel *ps = &sim->pairsel;
  w.cell_fallbacks = ps->fallback_batches;
  w.cell_fallback = ps->fallback;
  w.cell_builds = ps->cell_builds;
  int cells = ps->kind == DSMC_PAIRSEL_CELLS && ps->cells.n;
  w.cell_updates = ps->cell_updates + (cells ? ps->cells.updates : 0);
  w.cell_bytes = cells ? (uint64_t)ps->cells.bytes : 0;
  return dsmc__copy_out(out, size, &w, sizeof w);
}
