/* What a run of the scene's [run]/[observe] will cost, estimated before it
 * starts from the state at creation: collisions, candidate pairs (the
 * acceptance of the kernel's majorant), forcing sub-steps, rows and bytes,
 * and from those a rough CPU time.  It only has to tell a run of minutes
 * from one of weeks, so Maxwellian values stand in for the unknown f and
 * the per-item costs are round numbers measured on a 2020s x86 core. */
#include "internal.h"

#include <string.h>

/* CPU seconds per item (measured, order of magnitude) */
#define COST_CANDIDATE 1.5e-8   /* one candidate pair of the collision loop */
#define COST_PARTICLE 3e-9      /* one particle-component in a pass (forcing, moment) */
#define COST_PAIR 3e-8          /* one pair of a pair-moment estimate */
#define BYTES_PER_NUMBER 16.0   /* a %.9g value and its tab */

/* Collisions per particle a run of physical `duration` makes from the
 * present v0 (1 for a new sim).
 * Free cooling: d ln v0 / d(collisions per particle) = -kappa with
 * kappa = (1 - alpha^2)(d + nu) / (4 d^2) (Maxwellian average of the loss
 * per collision), and the rate is f0 v0^nu, so
 * c(t) = ln(1 + nu kappa f0 t) / (nu kappa), infinite when nu kappa f0 t
 * <= -1 (nu < 0: the collision rate diverges at a finite time); the law
 * does not depend on where it starts, so a resumed run uses its present
 * rate.  With forcings v0 is not known in advance: the present rate stands
 * in. */
static double collisions_in(const dsmc_sim *sim, double duration) {
  double f0 = dsmc__collision_rate(sim, dsmc__store_log_v0(&sim->store));
  const double d = sim->d, nu = sim->kinfo.nu;
  double kappa = (1 - sim->alpha * sim->alpha) * (d + nu) / (4 * d * d);
  double x = nu * kappa;
  if (sim->nforcings || x == 0) return f0 * duration;
  double y = x * f0 * duration;
  return y > -1 ? log1p(y) / x : INFINITY;
}

int dsmc_sim_run_cost(const dsmc_sim *sim, dsmc_run_cost *c) {
  if (!sim || !c) return DSMC_EINVAL;
  const dsmc_plan *pl = &sim->plan;
  return dsmc__run_cost_left(sim, pl->length, floor(pl->length / pl->every) + 2, c);
}

int dsmc__run_cost_left(const dsmc_sim *sim, double length, double rows, dsmc_run_cost *c) {
  const dsmc_plan *pl = &sim->plan;
  const double n = (double)sim->n, d = sim->d;
  memset(c, 0, sizeof *c);
  double cpp = pl->by_collisions ? length : collisions_in(sim, length);
  c->collisions = cpp * n / 2;
  /* candidates per collision: the majorant over <<g^nu>> (internal v0 = 1) */
  /* the loop's majorant of g^nu: (2 vmax)^nu, 1, or gcut^nu for nu < 0 */
  const double nu = sim->kinfo.nu, vmax = sim->store.vmax > 0 ? sim->store.vmax : 1;
  double log_major = nu > 0 ? nu * log(2 * vmax) : nu < 0 ? nu * log(sim->kinfo.gcut) : 0;
  /* the Maxwellian <<g^nu>> at v0 = 1 is the collision rate over beta_sigma */
  double g_nu = dsmc__collision_rate(sim, 0) / dsmc_beta_s(sim->d, sim->kinfo.sigma);
  c->candidates = c->collisions * exp(log_major) / g_nu;
  c->rows = rows;
  if (sim->nforcings) {
    double rate = dsmc__collision_rate(sim, dsmc__store_log_v0(&sim->store));
    double steps;
    if (pl->dt_collisions > 0) steps = cpp / pl->dt_collisions;
    else {
      double dt = pl->dt;
      for (size_t k = 0; k < sim->nforcings; k++) {
        const dsmc_forcing_inst *f = &sim->forcings[k];
        if (!f->desc->max_dt) continue;
        dsmc_forcing_job job = {.struct_size = sizeof job, .v = sim->store.v, .n = sim->n,
                                .dim = sim->d, .log_scale = sim->store.log_scale, .rng = f->rng};
        double m = f->desc->max_dt(f->state, &job);
        if (m > 0 && m < dt) dt = m;
      }
      steps = (pl->by_collisions ? cpp / rate : length) / dt;
    }
    c->forcing_substeps = (steps + c->rows) * 2 * (double)sim->nforcings;
  }
  double columns = 6 + pl->a2 + (double)pl->nmoments + 2 * (double)pl->npair_moments;
  double hist_bins = pl->histogram ? ceil(log10(pl->hist_max / pl->hist_min) * pl->hist_bins) : 0;
  c->bytes = c->rows * columns * BYTES_PER_NUMBER + hist_bins * 6 * BYTES_PER_NUMBER;
  double per_row = n * d * COST_PARTICLE * (1 + pl->a2 + (double)pl->nmoments + pl->histogram) +
                   (double)pl->pairs * (double)pl->npair_moments * COST_PAIR;
  c->cpu_seconds = c->candidates * COST_CANDIDATE + c->forcing_substeps * n * d * COST_PARTICLE +
                   c->rows * per_row;
  return 0;
}

const char *dsmc_run_cost_format(const dsmc_run_cost *c, char *buf, size_t len) {
  if (!buf || !len) return buf;
  double s = c->cpu_seconds;
  char t[64];
  if (s < 120) snprintf(t, sizeof t, "%.2g CPU seconds", s);
  else if (s < 7200) snprintf(t, sizeof t, "%.2g CPU minutes", s / 60);
  else if (s < 172800) snprintf(t, sizeof t, "%.2g CPU hours", s / 3600);
  else snprintf(t, sizeof t, "%.2g CPU days", s / 86400);
  snprintf(buf, len,
           "%s (%.3g collisions, %.3g candidate pairs, %.3g forcing sub-steps), "
           "%.3g rows, %.3g bytes",
           t, c->collisions, c->candidates, c->forcing_substeps, c->rows, c->bytes);
  return buf;
}
