/* What a run of the scene's [run]/[observe] will cost, estimated before it
 * starts from the state at creation: collisions, candidate pairs (the
 * acceptance of the kernel's majorant), forcing sub-steps, rows and bytes,
 * and from those a rough CPU time.  It only has to tell a run of minutes
 * from one of weeks, so Maxwellian values stand in for the unknown f and
 * the per-item costs are round numbers measured on a 2020s x86 core. */
#include "run.h"
#include "sim/weighted.h"
#include "core/random.h"

#include <gsl/gsl_cdf.h>
#include <gsl/gsl_integration.h>
#include <inttypes.h>
#include <string.h>

/* CPU seconds per item (measured, order of magnitude; doc/design.md,
 * "What a run costs") */
#define COST_CANDIDATE 1.5e-8   /* one candidate pair of the uniform loop */
#define COST_SC_CANDIDATE 2e-8  /* one candidate of the speed classes */
#define COST_CELL_CANDIDATE 3e-8 /* one candidate of the velocity cells */
#define COST_CELL_STUCK 1.5e-8  /* one rejected at the cut-off, before its bound */
#define COST_CELL_UPDATE 5e-7   /* one cell-table refiling (out and in: cache misses) */
#define COST_CELL_FILING 3e-8   /* one (particle, grid, level) of a table build */
/* accepted / modelled acceptance of the cells (the count buckets' rounding
 * the model leaves out): measured 0.88-0.99 */
#define CELL_ACCEPT_FACTOR 0.94
#define COST_PARTICLE 3e-9      /* one particle-component in a pass (forcing, moment) */
#define COST_PAIR 3e-8          /* one pair of a pair-moment estimate */
#define COST_UPDATE 2e-8        /* one particle update of a forcing (a few draws) */
#define BYTES_PER_NUMBER 16.0   /* a %.9g value and its tab */
/* one candidate of the weighted loop, with its share of the passes and
 * reductions (measured: 115 s for 2.6e8 candidates, tail-maxwell-1d) */
#define COST_W_CANDIDATE 4.5e-7
/* the same for the speed-biased candidates of nu > 0, half of them accepted
 * (measured: 3.6 s for 4.2e6 candidates, hard spheres d = 3, N = 2e4) */
#define COST_W_SPEED_CANDIDATE 8.6e-7

/* E[(chi / c)^nu f(chi); chi >= c] for chi the length of a standard
 * normal vector in d dimensions (f = 1 when NULL): with f = 1 the
 * Maxwellian <<g^nu>> with the cut-off c, in units of c^nu (at most 1 for
 * nu < 0, so it never overflows).  Gauss-Legendre in ln chi, piecewise
 * from c to 12 (the rest is below 1e-30). */
typedef struct cell_walk {
  int d, levels;
  double p;
} cell_walk;
static double cell_refilings(double g, const cell_walk *w);

static double cut_integral(int d, double nu, double c, const cell_walk *f) {
  gsl_integration_glfixed_table *t = gsl_integration_glfixed_table_alloc(20);
  if (!t) return NAN;
  const int pieces = 48;
  double lo = log(c), hi = log(12.0), sum = 0, norm;
  if (!(hi > lo)) {
    gsl_integration_glfixed_table_free(t);
    return 0;
  }
  int sign;
  norm = (1 - 0.5 * d) * M_LN2 - lgamma_r(0.5 * d, &sign);
  for (int k = 0; k < pieces; k++) {
    double a = lo + (hi - lo) * k / pieces, b = lo + (hi - lo) * (k + 1) / pieces;
    for (size_t i = 0; i < t->n; i++) {
      double u, w;
      gsl_integration_glfixed_point(a, b, i, &u, &w, t);
      double chi = exp(u);
      sum += w * exp(nu * (u - lo) + d * u - 0.5 * chi * chi + norm) *
             (f ? cell_refilings(chi, f) : 1);
    }
  }
  gsl_integration_glfixed_table_free(t);
  return sum;
}

static double cut_moment(int d, double nu, double c) { return cut_integral(d, nu, c, NULL); }

/* Refilings a collision of relative speed g makes: each of its two
 * particles moves by p (g.n) n, about p g / d in each coordinate (measured:
 * this gives the counts within 2 %, doc/design.md); a grid of cell side h
 * refiles it when some coordinate crosses one of its boundaries, with
 * probability 1 - (1 - min(1, p g / (d h)))^d. */
static double cell_refilings(double g, const cell_walk *w) {
  double n = 0, step = w->p * g / w->d;
  for (int l = 0; l < w->levels; l++) {
    double cross = fmin(1, step / ldexp(1, 1 - l));
    n += 1 - pow(1 - cross, w->d);
  }
  return 2 * (double)(1 << w->d) * n;
}

/* The collision rate per particle at log v0: beta_sigma <<g^nu>> v0^nu
 * with the Maxwellian <<g^nu>>, the pairs under the cut-off left out. */
static double rate_at(const dsmc_sim *sim, double log_v0) {
  const double nu = sim->kinfo.nu, gcut = sim->kinfo.gcut;
  if (!(nu < 0 && gcut > 0)) return dsmc__collision_rate(sim, log_v0);
  return sim->beta_sigma * exp(nu * log(gcut) + nu * log_v0) * cut_moment(sim->d, nu, gcut);
}

/* Free cooling: d ln v0 / d(collisions per particle) = -kappa, the
 * Maxwellian average of the loss per collision:
 * kappa = (1 - alpha^2) E[chi^(nu+2)] / (4 d^2 E[chi^nu]) over the relative
 * speeds chi = g / v0 that collide, i.e. (1 - alpha^2)(d + nu) / (4 d^2)
 * without a cut-off.  With one (nu < 0) the moments leave out chi < gcut;
 * for d + nu <= 0 only they are finite (the uncut formula gave kappa <= 0
 * there, a gas that does not cool, and runs that could never end passed). */
static double cooling_kappa(const dsmc_sim *sim) {
  const int d = sim->d;
  const double nu = sim->kinfo.nu, gcut = sim->kinfo.gcut, loss = 1 - sim->alpha * sim->alpha;
  if (!(nu < 0 && gcut > 0)) return loss * (d + nu) / (4.0 * d * d);
  /* cut_moment is in units of gcut^s: E[chi^(nu+2)] / E[chi^nu] = gcut^2 m(nu+2) / m(nu) */
  return loss * gcut * gcut * cut_moment(d, nu + 2, gcut) / (4.0 * d * d * cut_moment(d, nu, gcut));
}

/* The physical time from now at which free cooling's collision count
 * diverges: for nu < 0 the rate grows as v0^nu while v0 falls, and
 * c(t) = ln(1 + nu kappa f0 t) / (nu kappa) is infinite from
 * t* = -1 / (nu kappa f0) on; INFINITY when there is no such time (nu >= 0,
 * forcings, an elastic gas). */
double dsmc__collapse_time(const dsmc_sim *sim) {
  double x = sim->kinfo.nu * cooling_kappa(sim);
  if (sim->nforcings || !(x < 0)) return INFINITY;
  return -1 / (x * rate_at(sim, dsmc__store_log_v0(&sim->store)));
}

/* Collisions per particle a run of physical `duration` makes from the
 * present v0 (1 for a new sim): with f0 the present rate (f0 v0^nu
 * later), c(t) above; the law does not depend on where it starts, so a
 * resumed run uses its present rate.  With forcings v0 is not known in
 * advance: the present rate stands in. */
static double collisions_in(const dsmc_sim *sim, double duration) {
  double f0 = rate_at(sim, dsmc__store_log_v0(&sim->store));
  double x = sim->kinfo.nu * cooling_kappa(sim);
  if (sim->nforcings || x == 0) return f0 * duration;
  double y = x * f0 * duration;
  return y > -1 ? log1p(y) / x : INFINITY;
}

/* nu < 0 under the lazy Brownian flow: the fraction of candidates whose
 * rows are touched.  A candidate is first thinned against max(gcut, g -
 * m)^nu from its stale rows (dsmc__lazy_pair_g_below), m = z sqrt(kappa
 * (lag_i + lag_j)) the drift the two may have had: it passes (and is
 * touched) with probability F(m) = E[max(1, (chi - m) / gcut)^nu] over the
 * Maxwellian's relative speeds chi (internal v0 = 1).  The lags depend on
 * the touches: a particle is touched at rate r = p beta M (p the pass
 * rate, M = gcut^nu the majorant), so lag_i + lag_j ~ Gamma(2, 1 / r),
 * whose root has mean Gamma(5/2) / sqrt(r); p = F(m(p)) is solved by
 * bisection (F falls as p grows).  Counts the touches within ~1.5x
 * (test-pairsel-cost); a flat 2 per candidate would be 4-100x high. */
static double pass_fraction(const gsl_integration_glfixed_table *t, int d, double nu, double gcut,
                            double m) {
  const double lo = log(gcut + m), hi = log(m + 12);
  double below = gsl_cdf_chisq_P((gcut + m) * (gcut + m), d), sum = 0;
  int sign;
  const double norm = (1 - 0.5 * d) * M_LN2 - lgamma_r(0.5 * d, &sign);
  const int pieces = 48;
  for (int k = 0; k < pieces && hi > lo; k++) {
    double a = lo + (hi - lo) * k / pieces, b = lo + (hi - lo) * (k + 1) / pieces;
    for (size_t i = 0; i < t->n; i++) {
      double u, w;
      gsl_integration_glfixed_point(a, b, i, &u, &w, t);
      double chi = exp(u);
      sum += w * exp(nu * (log(chi - m) - log(gcut)) + d * u - 0.5 * chi * chi + norm);
    }
  }
  return fmin(1, below + sum);
}

static double lazy_touched_fraction(const dsmc_sim *sim) {
  const int d = sim->d;
  const double nu = sim->kinfo.nu, gcut = sim->kinfo.gcut;
  if (!(nu < 0)) return 1;
  const double ls = sim->store.log_scale;
  const double zk = dsmc__lazy_drift_sigmas(d) * sqrt(2 * sim->lazy.D * exp(-(2 + nu) * ls));
  const double M = exp(nu * log(gcut)), mean_root = 0.75 * sqrt(M_PI); /* Gamma(5/2) */
  gsl_integration_glfixed_table *t = gsl_integration_glfixed_table_alloc(20);
  if (!t) return 1; /* two touches per candidate: the old, high estimate */
  double lo = log(cut_moment(d, nu, gcut)), hi = 0; /* p between the acceptance and 1 */
  for (int k = 0; k < 40; k++) {
    double p = exp(0.5 * (lo + hi));
    double m = zk * mean_root / sqrt(p * sim->beta_sigma * M);
    if (pass_fraction(t, d, nu, gcut, m) > p) lo = log(p);
    else hi = log(p);
  }
  gsl_integration_glfixed_table_free(t);
  return exp(0.5 * (lo + hi));
}

/* The forcings' sub-steps and the particle updates they make.  Each
 * forcing advances over the run's physical time T in two sub-steps per
 * splitting step (the step shortened to the forcings' stability limits)
 * plus one per observation; the updates of a sub-step of the mean length
 * come from the forcing's cost callback, else one pass over the N
 * particles (the first forcing's merged half steps, one call per step,
 * are counted as two: an upper bound).  An exact flow has no sub-steps: a
 * Brownian increment for each particle a candidate touches, a catch-up
 * pass per observation. */
static void forcing_cost(const dsmc_sim *sim, double cpp, double length, dsmc_run_cost *c) {
  const dsmc_plan *pl = dsmc__sim_plan(sim);
  if (sim->lazy.active || sim->scale.kind) {
    c->forcing_updates =
        (sim->lazy.active ? 2 * c->candidates * lazy_touched_fraction(sim) : 0) +
        c->rows * (double)sim->n;
    return;
  }
  double rate = rate_at(sim, dsmc__store_log_v0(&sim->store)); /* the present one */
  double T = pl->by_collisions ? cpp / rate : length;
  double dt = pl->dt_collisions > 0 ? pl->dt_collisions / rate : pl->dt;
  dsmc_forcing_job job = {.struct_size = sizeof job, .v = sim->store.v, .n = sim->n,
                          .dim = sim->d, .log_scale = sim->store.log_scale};
  for (size_t k = 0; k < sim->nforcings; k++) {
    const dsmc_forcing_inst *f = &sim->forcings[k];
    if (!f->desc->max_dt) continue;
    job.rng = f->rng;
    double m = f->desc->max_dt(f->state, &job);
    if (m > 0 && m < dt) dt = m;
  }
  double per_forcing = 2 * (T / dt + c->rows);
  c->forcing_substeps = per_forcing * (double)sim->nforcings;
  for (size_t k = 0; k < sim->nforcings; k++) {
    const dsmc_forcing_inst *f = &sim->forcings[k];
    job.rng = f->rng;
    job.dt = T / per_forcing;
    double u = f->desc->cost ? f->desc->cost(f->state, &job) : NAN;
    /* no callback, or one that returns nonsense: one pass per sub-step */
    if (!(u >= 0)) u = (double)sim->n;
    c->forcing_updates += per_forcing * u;
  }
}

/* Expected cell-table bound over a pair, in units of gcut^nu, for the
 * Maxwellian at internal v0 = 1 (pairsel-cells.h): sum over levels of w_l
 * E[mult_l], where a coordinate difference z ~ N(0, 1) puts the pair in one
 * cell of side h in E[2 (1 - |z| / h)+] of the 2 grids on average (the
 * pair's place among the cells uniform), and the coordinates multiply. */
static double cell_bound(int d, double nu, double gcut) {
  const int levels = dsmc__cells_levels(gcut);
  const double lo = DSMC_CELLS_MARGIN * gcut;
  double W = exp(-nu * log(gcut)); /* w_-1 = 1 */
  for (int l = 0; l < levels; l++) {
    double h = ldexp(1, 1 - l), r = l == levels - 1 ? lo : ldexp(1, -(l + 1));
    double per_axis = 2 * (erf(h * M_SQRT1_2) - (2 / h) * (1 - exp(-0.5 * h * h)) / sqrt(2 * M_PI));
    W += exp(nu * (log(r) - log(gcut))) * pow(per_axis, d);
  }
  return W;
}

/* The pairs under the cut-off.  A collision leaves its pair at about
 * alpha g; when the pair's own rate beta g^nu is most of its particles'
 * rates, the pair collides again, and again, until g falls under gcut v0,
 * where its rate is 0: it is stuck until one of the two collides with a
 * third.  In the cells it shares a cell in the grids of every level down
 * to the deepest, so it is proposed with about W0 gcut^nu, W0 = w_-1 +
 * 2^d sum_l w_l (pairsel-cells.h), and always rejected: s N stuck pairs add
 *     2 s W0' / (N m)     candidates per collision,
 * W0' their mean bound, m the Maxwellian E[(g/gcut)^nu; g >= gcut] over
 * pairs (cut_moment).  They grow as gcut^nu / N: at nu = -2, d = 2,
 * N = 2000, alpha = 1/2 they are 18 of 33 per collision at gcut = 1e-3 and
 * 7.8e4 of 7.8e4 at 1e-5.  s W0' is measured (doc/design.md, "What a run
 * costs"): 0.16 ln(1/alpha) at d + nu = 0 (d = 2, nu = -2, alpha 0.2 -
 * 0.9, N 500 - 8000, gcut 1e-3 - 1e-5: within 30 %), 0.015 at d + nu = 1/2
 * and 0.0035 at d + nu = 1 (alpha = 1/2): about exp(-3.5 (d + nu)) times
 * the first.  d + nu < 0 is taken as 0.  An elastic gas has none, and
 * neither has one under split white noise, whose kicks (sqrt(2 D dt) >>
 * gcut v0) part every stuck pair at every step (d = 2, N = 2000, D = 0.1,
 * dt = 0.01, gcut = 1e-6: 1.4 CPU s for 2 collisions per particle); the
 * scale flows and nonlinear friction move a stuck pair's two velocities
 * alike and keep it. */
static int noise_unsticks(const dsmc_sim *sim) {
  for (size_t k = 0; k < sim->nforcings; k++) {
    const dsmc_forcing_inst *f = &sim->forcings[k];
    dsmc_flow_info info = {.struct_size = sizeof info, .kind = DSMC_FLOW_NONE};
    if (f->desc->flow && !f->desc->flow(f->state, &info) && info.kind == DSMC_FLOW_BROWNIAN)
      return 1;
  }
  return 0;
}

static double cell_stuck_candidates(const dsmc_sim *sim, int d, double nu, double gcut) {
  const double alpha = sim->alpha;
  if (!(alpha < 1) || noise_unsticks(sim)) return 0;
  double sW0 = 0.16 * (alpha > 0 ? -log(alpha) : 40) * exp(-3.5 * fmax(0, d + nu));
  return 2 * sW0 / ((double)sim->n * cut_moment(d, nu, gcut));
}

/* The collision loop's candidates and CPU time for c->collisions, through
 * the scheme the library's loop takes (pairsel.h): candidates per
 * collision are the scheme's bound over <<g^nu>> for the Maxwellian. */
static double loop_cost(const dsmc_sim *sim, dsmc_run_cost *c) {
  const double nu = sim->kinfo.nu, gcut = sim->kinfo.gcut;
  const int d = sim->d;
  int kind = DSMC_PAIRSEL_UNIFORM;
  if (!sim->kernel->collide && !sim->lazy.active) {
    kind = sim->pairsel.choice; /* fixed at creation (dsmc__pairsel_fix) */
    c->cell_bytes = sim->pairsel.choice_bytes;
  }
  if (sim->pairsel.fallback == DSMC_CELLS_NO_MEMORY) kind = DSMC_PAIRSEL_UNIFORM;
  c->pair_selection = kind == DSMC_PAIRSEL_CELLS        ? DSMC_LOOP_CELLS
                      : kind == DSMC_PAIRSEL_SPEEDCLASS ? DSMC_LOOP_SPEED_CLASSES
                                                        : DSMC_LOOP_UNIFORM;
  if (sim->kernel->collide) c->pair_selection = DSMC_LOOP_KERNEL;
  if (kind == DSMC_PAIRSEL_SPEEDCLASS) {
    /* the bound c_nu (A_i + A_j) over g^nu: <|v|^nu> = 2^(-nu/2) <<g^nu>>
     * for the Maxwellian; A_i the top of a class, 2^(nu/16) wide (its mean
     * over a class, v^2 log-uniform in it), capacities 33/32 of counts */
    double c_nu = fmax(1, exp2(nu - 1)), top = (exp2(nu / 16) - 1) / (nu / 16 * M_LN2);
    c->candidates = c->collisions * 2 * c_nu * exp2(-nu / 2) * top * 33.0 / 32;
    return c->candidates * COST_SC_CANDIDATE;
  }
  if (kind == DSMC_PAIRSEL_CELLS) {
    double stuck = c->collisions * cell_stuck_candidates(sim, d, nu, gcut);
    c->candidates = c->collisions * cell_bound(d, nu, gcut) / cut_moment(d, nu, gcut) /
                        CELL_ACCEPT_FACTOR + stuck;
    /* collisions follow g^nu: the mean refilings over that law */
    cell_walk w = {.d = d, .levels = dsmc__cells_levels(gcut), .p = sim->p};
    c->cell_updates = c->collisions * cut_integral(d, nu, gcut, &w) / cut_moment(d, nu, gcut);
    /* the tables carry over from row to row and are built anew at each
     * renormalisation: in free cooling when the energy fell to 82 % (the
     * cooling law) or after 64 batches of N/2 collisions; a forcing under
     * splitting changes the velocities at every step, at least once a row */
    double cpp = 2 * c->collisions / (double)sim->n;
    double cooled = 2 * cooling_kappa(sim) * cpp / log(1 / DSMC_CELLS_RENORMALISE);
    double builds = sim->nforcings ? c->rows + 1 : 1 + cpp / 64 + cooled;
    double filings = (double)sim->n * (1 << d) * w.levels;
    return (c->candidates - stuck) * COST_CELL_CANDIDATE + stuck * COST_CELL_STUCK +
           c->cell_updates * COST_CELL_UPDATE + builds * filings * COST_CELL_FILING;
  }
  /* the uniform loop's majorant of g^nu: (2 vmax)^nu, 1, or gcut^nu */
  if (nu < 0) c->candidates = c->collisions / cut_moment(d, nu, gcut);
  else {
    const double vmax = sim->store.vmax > 0 ? sim->store.vmax : 1;
    /* the Maxwellian <<g^nu>> at v0 = 1 is the collision rate over beta_sigma */
    double g_nu = dsmc__collision_rate(sim, 0) / dsmc__beta_s(d, sim->kinfo.sigma);
    c->candidates = c->collisions * exp(nu * log(2 * vmax)) / g_nu;
  }
  return c->candidates * COST_CANDIDATE;
}

/* nu > 0: the speed-biased candidates' rate over n beta_sigma,
 * K (<c^nu> over the particles + <c^nu> by weight): the bulk's Maxwellian
 * <c^nu> = Gamma((d + nu) / 2) / Gamma(d / 2), and the tail's particles
 * (per_ln_c per unit of ln c out to its reach, at most 10 v0 for the
 * stretched-exponential tails) spread evenly in ln c. */
static double speed_bound(const dsmc_weights *w, int d, double nu, double n) {
  double bulk = exp(lgamma(0.5 * (d + nu)) - lgamma(0.5 * d));
  double from = w->plan.tail_from, reach = fmax(from, fmin(w->plan.split_to, 10));
  double span = log(reach / from), share = fmin(1, w->plan.per_ln_c * span / n);
  double tail = span > 0 ? (pow(reach, nu) - pow(from, nu)) / (nu * span) : bulk;
  double K = nu <= 1 ? 1 : pow(2, nu - 1);
  return K * ((1 - share) * bulk + share * tail + bulk);
}

/* The weighted mode: its count sits between reduce_to x cap and the cap
 * (its start is N), and candidates come at rate n beta_sigma M with M the
 * loop's bound of g^nu: 1, gcut^nu, or the speed-biased bound (nu > 0).
 * Memory: the arrays at the cap. */
static double weighted_cost(const dsmc_sim *sim, double cpp, dsmc_run_cost *c) {
  const dsmc_weights *w = sim->weights;
  const double nu = sim->kinfo.nu, lv0 = dsmc__store_log_v0(&sim->store);
  double n = 0.5 * (1 + w->plan.reduce_to) * (double)w->plan.cap;
  double M = nu == 0 ? 1 : nu < 0 ? pow(sim->kinfo.gcut, nu) : speed_bound(w, sim->d, nu, n);
  double T = cpp / rate_at(sim, lv0);
  c->candidates = n * sim->beta_sigma * M * exp(nu * lv0) * T;
  c->memory_bytes = (double)w->st.alloc * dsmc__weights_bytes_per_particle(sim->d, sim->kinfo.nu);
  c->forcing_updates = w->noise_D > 0 ? 2 * n * T / sim->dt : 0;
  c->pair_selection = DSMC_LOOP_WEIGHTED;
  return c->candidates * (nu > 0 ? COST_W_SPEED_CANDIDATE : COST_W_CANDIDATE);
}

int dsmc_sim_run_cost_sized(const dsmc_sim *sim, dsmc_run_cost *out, size_t size) {
  if (!sim || !out || !size) return DSMC_EINVAL;
  const dsmc_plan *pl = dsmc__sim_plan(sim);
  if (!pl->has_length) return DSMC_ESCENE; /* no run, no cost */
  dsmc_run_cost c;
  double rows = isnan(pl->per_decade) ? floor(pl->length / pl->every) + 2
                                      : (double)dsmc__run_observations(pl) + 1;
  int st = dsmc__run_cost_left(sim, pl->length, rows, &c);
  return st ? st : dsmc__copy_out(out, size, &c, sizeof c);
}

/* What is left of a run: `length` more and `rows` more observations (a
 * resumed run), into the library's own full struct. */
int dsmc__run_cost_left(const dsmc_sim *sim, double length, double rows, dsmc_run_cost *c) {
  const dsmc_plan *pl = dsmc__sim_plan(sim);
  const double n = (double)sim->n, d = sim->d;
  memset(c, 0, sizeof *c);
  double cpp = pl->by_collisions ? length : collisions_in(sim, length);
  c->collisions = cpp * n / 2;
  c->rows = rows;
  double loop_seconds = sim->weights ? weighted_cost(sim, cpp, c) : loop_cost(sim, c);
  if (sim->nforcings && !sim->weights) forcing_cost(sim, cpp, length, c);
  double columns = 6 + pl->a2 + (double)pl->moments.n + 2 * (double)pl->pair_moments.n;
  double hist_bins = pl->histogram ? ceil(log10(pl->hist_max / pl->hist_min) * pl->hist_bins) : 0;
  c->bytes = c->rows * columns * BYTES_PER_NUMBER + hist_bins * 6 * BYTES_PER_NUMBER;
  double per_row = n * d * COST_PARTICLE * (1 + pl->a2 + (double)pl->moments.n + pl->histogram) +
                   (double)pl->pairs * (double)pl->pair_moments.n * COST_PAIR;
  c->cpu_seconds = loop_seconds + c->forcing_updates * COST_UPDATE + c->rows * per_row;
  return 0;
}

void dsmc__pairsel_describe(const dsmc_sim *sim, char *buf, size_t len) {
  const dsmc_pairsel *ps = &sim->pairsel;
  double bytes = ps->choice_bytes;
  int kind = ps->choice;
  dsmc_weights_info wi;
  if (!dsmc_sim_weights_info(sim, &wi)) /* what the mode did so far */
    snprintf(buf, len,
             "weighted particles: %zu now (most %zu, cap %zu), %" PRIu64 " splits, %" PRIu64
             " reductions removing %.6g particles",
             wi.particles, wi.most, wi.cap, wi.splits, wi.reductions, wi.merged);
  else if (sim->kernel->collide) snprintf(buf, len, "the kernel's own collide");
  else if (sim->lazy.active) snprintf(buf, len, "uniform candidate loop (exact forcing flow)");
  else if (ps->fallback == DSMC_CELLS_NO_MEMORY)
    snprintf(buf, len,
             "uniform candidate loop: allocating the velocity cells' tables (about %.3g bytes) "
             "failed",
             bytes);
  else if (ps->fallback == DSMC_CELLS_TOO_DEEP)
    snprintf(buf, len,
             "uniform candidate loop: kernel.gcut = %g needs more velocity-cell levels than "
             "their keys hold in d = %d",
             sim->kinfo.gcut, sim->d);
  else if (bytes > 0 && kind == DSMC_PAIRSEL_UNIFORM)
    snprintf(buf, len,
             "uniform candidate loop: the velocity cells' tables would take about %.3g bytes, "
             "over run.cell_memory = %.3g",
             bytes, ps->max_bytes);
  else if (kind == DSMC_PAIRSEL_CELLS)
    snprintf(buf, len, "velocity cells (tables estimated at %.3g bytes, run.cell_memory = %.3g)",
             bytes, ps->max_bytes);
  else snprintf(buf, len, kind == DSMC_PAIRSEL_SPEEDCLASS ? "speed classes" : "uniform candidate loop");
}

const char *dsmc_run_cost_format(const dsmc_run_cost *c, char *buf, size_t len) {
  if (!buf || !len) return buf;
  double s = c->cpu_seconds;
  char t[64];
  if (s < 120) snprintf(t, sizeof t, "%.2g CPU seconds", s);
  else if (s < 7200) snprintf(t, sizeof t, "%.2g CPU minutes", s / 60);
  else if (s < 172800) snprintf(t, sizeof t, "%.2g CPU hours", s / 3600);
  else snprintf(t, sizeof t, "%.2g CPU days", s / 86400);
  char loop[160];
  if (c->pair_selection == DSMC_LOOP_CELLS)
    snprintf(loop, sizeof loop, "velocity cells, %.3g table updates, tables about %.3g bytes",
             c->cell_updates, c->cell_bytes);
  else if (c->pair_selection == DSMC_LOOP_UNIFORM && c->cell_bytes > 0)
    snprintf(loop, sizeof loop,
             "uniform loop: the velocity cells' tables would take about %.3g bytes, over "
             "run.cell_memory",
             c->cell_bytes);
  else
    snprintf(loop, sizeof loop, "%s",
             c->pair_selection == DSMC_LOOP_SPEED_CLASSES ? "speed classes"
             : c->pair_selection == DSMC_LOOP_WEIGHTED    ? "weighted particles"
             : c->pair_selection == DSMC_LOOP_KERNEL      ? "the kernel's own loop"
                                                          : "uniform loop");
  /* an exact flow updates particles without sub-steps */
  char forcing[128] = "";
  if (c->forcing_substeps > 0)
    snprintf(forcing, sizeof forcing, ", %.3g forcing sub-steps making %.3g particle updates",
             c->forcing_substeps, c->forcing_updates);
  else if (c->forcing_updates > 0)
    snprintf(forcing, sizeof forcing, ", %.3g particle updates by the forcing's exact flow",
             c->forcing_updates);
  int n = snprintf(buf, len, "%s (%.3g collisions, %.3g candidate pairs (%s)%s), %.3g rows, %.3g bytes",
                   t, c->collisions, c->candidates, loop, forcing, c->rows, c->bytes);
  if (c->memory_bytes > 0 && n > 0 && (size_t)n < len)
    snprintf(buf + n, len - (size_t)n, ", %.3g bytes of weighted particles", c->memory_bytes);
  return buf;
}
