/* The weighted mode inside a sim: set up from the scene and the particles
 * the sim drew (equal weights 1/N, so the start is the plain start), the
 * forcings it serves, its snapshot, and teardown.  The step is in
 * weighted-step.c. */
#include "weighted.h"

#include <stdlib.h>
#include <string.h>

#include "core/binio.h"

/* The forcing's flow, as the mode applies it: a scale flow or the
 * thermostat exactly on log_scale (as the plain engine does), white noise
 * as independent Brownian increments per particle, which move each
 * weighted particle's measure exactly as the Fokker-Planck flow moves f,
 * the energy source's events inside the loop (weights/wsource.c). */
static int choose_flow(dsmc_sim *sim, dsmc_weights *w, const char *where) {
  if (!sim->nforcings) return 0;
  dsmc_forcing_inst *f = &sim->forcings[0];
  dsmc_flow_info info = {.struct_size = sizeof info, .kind = DSMC_FLOW_NONE, .a = NAN,
                         .b = NAN, .c = NAN};
  if (f->desc->flow && f->desc->flow(f->state, &info)) info.kind = DSMC_FLOW_NONE;
  switch (info.kind) {
  case DSMC_FLOW_THERMOSTAT:
    if (isinf(info.a)) break;
    sim->weights->scale.kind = DSMC_FLOW_THERMOSTAT;
    sim->weights->scale.a = info.a;
    return 0;
  case DSMC_FLOW_SCALE:
    if (!isfinite(info.a)) break;
    sim->weights->scale.kind = DSMC_FLOW_SCALE;
    sim->weights->scale.a = info.a;
    return 0;
  case DSMC_FLOW_BROWNIAN:
    if (!(info.a > 0) || !isfinite(info.a)) break;
    w->noise_D = info.a;
    w->noise_rng = f->rng;
    return 0;
  case DSMC_FLOW_SOURCE:
    if (!(info.a > 0) || !isfinite(info.a) || !(info.b > 0)) break;
    w->source_rate = info.a;
    w->source = (dsmc_wsource){.V = info.b, .relative = info.c != 0, .rng = f->rng};
    return 0;
  default: break;
  }
  return dsmc__fail(sim->err, DSMC_ESCENE,
                    "%s: [weights]: forcing '%s' has no flow the weighted mode applies (it "
                    "serves the Gaussian thermostat, friction nf with theta = 1, white noise wn "
                    "and the energy source)",
                    where, f->name);
}

static int setup(dsmc_sim *sim, dsmc_weights *w) {
  const dsmc_wplan *wp = &w->plan;
  /* room for a batch's overshoot past the cap and one collision's splits */
  size_t alloc = wp->cap + wp->cap / 8 + 4 * (size_t)wp->split_max + 64;
  if (dsmc__wstore_init(&w->st, sim->d, wp->cap, alloc) || dsmc__wtarget_init(&w->tg, wp) ||
      dsmc__wreduce_init(&w->red, alloc) ||
      (sim->kinfo.nu > 0 && dsmc__wspeed_init(&w->speed, alloc, sim->kinfo.nu)))
    return dsmc__fail(sim->err, DSMC_ENOMEM,
                      "[weights]: cannot allocate %zu weighted particles (%.3g bytes)", alloc,
                      (double)alloc * dsmc__weights_bytes_per_particle(sim->d, sim->kinfo.nu));
  dsmc_wstore *s = &w->st;
  s->n = sim->n;
  memcpy(s->v, sim->store.v, sim->n * (size_t)sim->d * sizeof *s->v);
  for (size_t i = 0; i < sim->n; i++) s->w[i] = 1.0 / (double)sim->n;
  s->log_scale = sim->store.log_scale;
  if (dsmc__wstore_normalise(s))
    return dsmc__fail(sim->err, DSMC_ENUMERIC, "[weights]: the initial state has no energy");
  s->log_scale = 0; /* physical v0 = 1 at t = 0, as in the plain sim */
  w->most = s->n;
  return 0;
}

int dsmc__weights_create(dsmc_sim *sim, const dsmc_scene *sc) {
  const dsmc_wplan wp = sc->plan.weights;
  if (!wp.active) return 0;
  int st;
  dsmc_weights *w = calloc(1, sizeof *w);
  if (!w) return DSMC_ENOMEM;
  sim->weights = w;
  w->plan = wp;
  sim->flow = NULL; /* the mode applies its flows itself */
  sim->flow_state = NULL;
  const char *where = "scene";
  for (size_t k = 0; k < sc->nplugins; k++)
    if (sc->plugins[k].kind == DSMC_PLUGIN_FORCING) where = sc->plugins[k].where;
  if ((st = choose_flow(sim, w, where)) || (st = setup(sim, w))) return st;
  sim->advance = dsmc__weights_advance;
  return 0;
}

void dsmc__weights_free(dsmc_weights *w) {
  if (!w) return;
  dsmc__wstore_free(&w->st);
  dsmc__wtarget_free(&w->tg);
  dsmc__wreduce_free(&w->red);
  dsmc__wspeed_free(&w->speed);
  free(w);
}

/* The store and targets, the thermostat's target (fixed at the first
 * batch), the counters; the streams are the sim's (kernel, forcing). */
void dsmc__weights_save(FILE *fp, const dsmc_weights *w) {
  dsmc__wstore_save(fp, &w->st, &w->tg);
  put_f64(fp, w->scale.a);
  const uint64_t counts[6] = {w->splits, w->copies, w->accepted, w->most,
                              w->rstats.reductions, w->rstats.groups};
  put(fp, counts, sizeof counts);
  put_f64(fp, w->rstats.merged);
}

int dsmc__weights_restore(struct reader *r, dsmc_weights *w, char *err, const char *path) {
  int st = dsmc__wstore_restore(r, &w->st, &w->tg, err, path);
  if (st) return st;
  w->scale.a = get_f64(r);
  uint64_t counts[6];
  get(r, counts, sizeof counts);
  w->splits = counts[0];
  w->copies = counts[1];
  w->accepted = counts[2];
  w->most = (size_t)counts[3];
  w->rstats.reductions = counts[4];
  w->rstats.groups = counts[5];
  w->rstats.merged = get_f64(r);
  return 0;
}

/* The getters take a const sim; the message buffer is the one field they
 * write (the sim is always heap memory the library allocated). */
int dsmc__weights_refuse(const dsmc_sim *sim, const char *what) {
  return dsmc__fail(((dsmc_sim *)sim)->err, DSMC_EINVAL,
                    "%s: not served for a weighted sim ([weights]): its particles carry weights "
                    "and their number changes; read them with dsmc_sim_weighted_particles",
                    what);
}
