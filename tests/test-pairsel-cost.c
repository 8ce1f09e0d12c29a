/* The velocity cells' size check and fallback, and the cost estimate of
 * the scheme the loop takes (public API only).
 *
 * 1. Over run.cell_memory the uniform loop runs instead, and it is exact:
 *    elastic Maxwell gas, d = 3, nu = -1, gcut = 0.01: collisions per
 *    particle per unit time = beta <<g^-1; g >= gcut>> (the exact rate,
 *    by GSL quadrature here), within 4 sigma (sigma = rate / sqrt(accepted
 *    collisions)), for the fallback and for the cells; dsmc_work says why
 *    and counts the batches; no table is built, none refiled; run.tsv's
 *    pair_selection names the limit.
 * 1b. A kernel.gcut deeper than the cell keys hold (d = 3, gcut = 1e-6):
 *    the uniform loop, the reason in dsmc_work before the first batch and
 *    after the run (every batch counted, no table built), run.tsv names
 *    kernel.gcut.
 * 2. An allocation failure (the address space capped by setrlimit, so the
 *    tables cannot be mapped) falls back too, with no error, and gives bit
 *    for bit the run that never tried the cells (skipped under ASan, which
 *    cannot run with a capped address space).
 * 3. The estimate's candidates and table refilings against the counters
 *    of real runs (fixed seeds, so the numbers are deterministic): cells
 *    d = 1, 2, 3 at gcut 0.01 and 0.001, speed classes nu = 2, 3, the
 *    uniform loop at gcut = 0.05; within a factor 1.25 (measured:
 *    0.90-1.06), and the estimate names the scheme.
 * 4. The exact flow's touches at nu = -2 (estimate_touches below).
 * 5. The pairs stuck under the cut-off (run-cost.c, cell_stuck_candidates):
 *    d = 2, nu = -2, alpha = 1/2, N = 2000 free cooling, whose measured
 *    candidates per collision are 33, 1300 and 7.8e4 at gcut = 1e-3, 1e-4,
 *    1e-5 (the Maxwellian bound alone gives 15 at each): the estimate grows
 *    by more than 50x from 1e-4 to 1e-5 (the model: as gcut^nu over the
 *    cut moment, 79x), as 1/N (N = 500: 3.5x - 4x of N = 2000 at 1e-5), and
 *    not at all for an elastic gas (no stuck pairs: within 1.2x); a run
 *    whose estimate is over the limits (gcut = 1e-6, 100 collisions per
 *    particle, ~3 CPU hours) is refused with DSMC_ERANGE, and the message
 *    names kernel.gcut. */
#include <dsmc.h>
#include <gsl/gsl_integration.h>
#include <stdio.h>
#include <string.h>
#include <sys/resource.h>

#include "tap.h"
#include "testutil.h"

#if defined(__SANITIZE_ADDRESS__)
#define UNDER_ASAN 1
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
#define UNDER_ASAN 1
#endif
#endif

#ifdef UNDER_ASAN
static void tap_skip(const char *why) { printf("ok %d # SKIP %s\n", ++tap_count_, why); }
#endif

static dsmc_sim *cell_sim(int d, double n, double nu, double gcut, double alpha,
                          const char *memory, unsigned seed) {
  char sc[512];
  snprintf(sc, sizeof sc,
           "[system]\ndim = %d\nparticles = %.0f\nseed = %u\n[kernel custom]\nnu = %g\n"
           "%s = %g\nalpha = %g\n[run]\ncollisions = 1\n%s%s\n",
           d, n, seed, nu, gcut > 0 ? "gcut" : "sigma", gcut > 0 ? gcut : 1, alpha,
           memory ? "cell_memory = " : "", memory ? memory : "");
  return test_sim(sc);
}

/* chi_3 density times g^-1 */
static double integrand(double g, void *p) {
  (void)p;
  return g * sqrt(2 / M_PI) * exp(-0.5 * g * g); /* g^-1 g^2 sqrt(2/pi) e^(-g^2/2) */
}

static void fallback_is_exact(void) {
  const double gcut = 0.01, cpp = 40;
  gsl_integration_workspace *ws = gsl_integration_workspace_alloc(200);
  gsl_function F = {integrand, NULL};
  double m, abserr;
  gsl_integration_qagiu(&F, gcut, 0, 1e-10, 200, ws, &m, &abserr);
  gsl_integration_workspace_free(ws);
  /* beta_sigma for sigma = 1 in d = 3: <|g_hat.n|> = 1/2 */
  const double exact = 0.5 * m;
  for (int over = 0; over <= 1; over++) {
    dsmc_sim *sim = cell_sim(3, 2000, -1, gcut, 1, over ? "1e5" : NULL, 21);
    int st = dsmc_sim_step_collisions(sim, cpp);
    dsmc_state s;
    dsmc_work w;
    dsmc_sim_state(sim, &s);
    dsmc_sim_work(sim, &w);
    double rate = s.collisions / s.time, se = rate / sqrt(s.accepted);
    tap_ok(st == 0 && fabs(rate - exact) < 4 * se,
           "%s: %g collisions per particle per unit time, exact %g (+- %.2g, 4 sigma)",
           over ? "over run.cell_memory = 1e5, uniform loop" : "velocity cells", rate, exact, se);
    if (over)
      tap_ok(w.cell_fallback == DSMC_CELLS_OVER_LIMIT && w.cell_fallbacks == w.batches &&
                 w.cell_fallbacks > 0 && w.cell_bytes == 0 && w.cell_updates == 0 &&
                 w.over_bound == 0,
             "fallback reported: reason %d, %llu of %llu batches, %llu bytes, %llu refilings",
             w.cell_fallback, (unsigned long long)w.cell_fallbacks,
             (unsigned long long)w.batches, (unsigned long long)w.cell_bytes,
             (unsigned long long)w.cell_updates);
    else
      tap_ok(w.cell_fallback == DSMC_CELLS_USED && w.cell_fallbacks == 0 && w.cell_bytes > 0 &&
                 w.cell_updates > 0 && w.over_bound == 0,
             "cells used: %llu bytes of tables, %llu refilings, over_bound %llu",
             (unsigned long long)w.cell_bytes, (unsigned long long)w.cell_updates,
             (unsigned long long)w.over_bound);
    dsmc_sim_free(sim);
  }
}

/* 1 when run.tsv in dir has a pair_selection row naming the uniform loop
 * and holding `why`. */
static int pair_selection_says(const char *dir, const char *why) {
  char path[4200], line[512];
  int found = 0;
  snprintf(path, sizeof path, "%s/run.tsv", dir);
  FILE *fp = fopen(path, "r");
  while (fp && fgets(line, sizeof line, fp))
    if (!strncmp(line, "pair_selection\t", 15))
      found = strstr(line, "uniform candidate loop") && strstr(line, why);
  if (fp) fclose(fp);
  return found;
}

/* the same scene over the limit through dsmc_sim_run: run.tsv says so */
static void run_record_names_the_limit(void) {
  char dir[] = "/tmp/dsmc-cellcost-XXXXXX";
  if (!mkdtemp(dir)) {
    tap_ok(0, "mkdtemp");
    return;
  }
  dsmc_sim *sim = cell_sim(2, 500, -2, 0.01, 0.9, "1000", 3);
  int st = dsmc_sim_run(sim, dir, NULL, NULL);
  int found = pair_selection_says(dir, "over run.cell_memory = 1e+03");
  tap_ok(st == 0 && found, "run.tsv: pair_selection names the cells' limit (status %d)", st);
  dsmc_sim_free(sim);
  test_rm_run(dir);
}

/* d = 3, gcut = 1e-6: the cells would need 21 levels, their keys hold 18;
 * nu = -0.5 keeps the uniform loop's majorant gcut^nu at 1e3 */
static void too_deep(void) {
  char dir[] = "/tmp/dsmc-celldeep-XXXXXX";
  if (!mkdtemp(dir)) {
    tap_ok(0, "mkdtemp");
    return;
  }
  dsmc_sim *sim = cell_sim(3, 300, -0.5, 1e-6, 0.9, NULL, 4);
  dsmc_work w0, w;
  dsmc_sim_work(sim, &w0);
  int st = dsmc_sim_run(sim, dir, NULL, NULL);
  dsmc_sim_work(sim, &w);
  int found = pair_selection_says(dir, "kernel.gcut = 1e-06");
  tap_ok(st == 0 && w0.cell_fallback == DSMC_CELLS_TOO_DEEP && w.cell_fallback == DSMC_CELLS_TOO_DEEP &&
             w.cell_fallbacks == w.batches && w.batches > 0 && w.cell_builds == 0 && found,
         "gcut = 1e-6 in d = 3, too deep for the cell keys: the uniform loop, said before the "
         "first batch and in run.tsv (status %d, reason %d, %llu of %llu batches, %llu builds)",
         st, w.cell_fallback, (unsigned long long)w.cell_fallbacks,
         (unsigned long long)w.batches, (unsigned long long)w.cell_builds);
  dsmc_sim_free(sim);
  test_rm_run(dir);
}

static void velocities(dsmc_sim *sim, double *v, size_t len) {
  double ls;
  dsmc_sim_velocities_internal(sim, v, len, &ls);
}

static void allocation_failure(void) {
#ifdef UNDER_ASAN
  tap_skip("allocation failure by setrlimit: not under ASan");
  tap_skip("allocation failure: bit for bit");
#else
  /* the tables of N = 2e5, d = 3, gcut = 0.001: about 0.9 GB */
  enum { N = 200000, D = 3 };
  const double cpp = 0.2;
  static double a[N * D], b[N * D];
  dsmc_sim *ref = cell_sim(D, N, -1, 0.001, 0.9, "0", 9);
  int st_ref = dsmc_sim_step_collisions(ref, cpp);
  velocities(ref, a, N * D);
  dsmc_sim *sim = cell_sim(D, N, -1, 0.001, 0.9, NULL, 9);
  struct rlimit old, cap;
  getrlimit(RLIMIT_AS, &old);
  long pages = 0;
  FILE *fp = fopen("/proc/self/statm", "r");
  if (fp && fscanf(fp, "%ld", &pages) != 1) pages = 0;
  if (fp) fclose(fp);
  /* 100 MB above what the process maps now: the first tables do not fit */
  cap = old;
  cap.rlim_cur = (rlim_t)pages * 4096 + ((rlim_t)100 << 20);
  int capped = pages > 0 && setrlimit(RLIMIT_AS, &cap) == 0;
  int st = dsmc_sim_step_collisions(sim, cpp);
  if (capped) setrlimit(RLIMIT_AS, &old);
  dsmc_work w;
  dsmc_sim_work(sim, &w);
  tap_ok(capped && st == 0 && st_ref == 0 && w.cell_fallback == DSMC_CELLS_NO_MEMORY &&
             w.cell_fallbacks == w.batches && w.cell_bytes == 0,
         "tables not allocatable: the uniform loop runs (status %d, reason %d, %llu of %llu "
         "batches)",
         st, w.cell_fallback, (unsigned long long)w.cell_fallbacks,
         (unsigned long long)w.batches);
  velocities(sim, b, N * D);
  tap_ok(!memcmp(a, b, sizeof a),
         "after the failure the run is bit for bit the one with run.cell_memory = 0");
  dsmc_sim_free(sim);
  dsmc_sim_free(ref);
#endif
}

static void estimate_counts(int d, double n, double nu, double gcut, double alpha, double cpp,
                            int loop) {
  dsmc_sim *sim = cell_sim(d, n, nu, gcut, alpha, NULL, 5);
  char sc[128];
  dsmc_run_cost c;
  int st = dsmc_sim_run_cost(sim, &c); /* collisions = 1 per particle */
  st = st ? st : dsmc_sim_step_collisions(sim, cpp);
  dsmc_state s;
  dsmc_work w;
  dsmc_sim_state(sim, &s);
  dsmc_sim_work(sim, &w);
  double cand = c.candidates * cpp / s.candidates, upd = c.cell_updates * cpp / (double)w.cell_updates;
  snprintf(sc, sizeof sc, "d=%d N=%g nu=%g gcut=%g alpha=%g", d, n, nu, gcut, alpha);
  int ok = st == 0 && c.pair_selection == loop && cand > 1 / 1.25 && cand < 1.25;
  if (loop == DSMC_LOOP_CELLS) ok = ok && upd > 1 / 1.25 && upd < 1.25;
  else ok = ok && c.cell_updates == 0 && w.cell_updates == 0;
  tap_ok(ok,
         "%s: estimated/counted candidates %.3f, refilings %.3f (loop %d, want %d; within 1.25x)",
         sc, cand, loop == DSMC_LOOP_CELLS ? upd : 0, c.pair_selection, loop);
  dsmc_sim_free(sim);
}

/* The exact Brownian flow at nu = -2 (white noise at the threshold of the
 * seed's Fig. 2, d = 2): the touches the estimate counts (forcing_updates
 * less the observations' passes, rows x N) against dsmc_work.flow_touches
 * after a step of the run's duration, within 1.5x.  Counting two touches
 * per candidate (before the stale-row pre-test was modelled) gives
 * 10x (gcut 0.05) to 570x (gcut 0.001) here. */
static void estimate_touches(double gcut) {
  char text[512];
  snprintf(text, sizeof text,
           "[system]\ndim=2\nparticles=4000\nseed=3\n[kernel custom]\nalpha=0.5\nnu=-2\n"
           "sigma=1\ngcut=%g\n[forcing wn]\nD=0.0198944\n[run]\nduration=0.2\ndt=0.2\n",
           gcut);
  dsmc_sim *sim = test_sim(text);
  dsmc_run_cost c;
  int st = dsmc_sim_run_cost(sim, &c);
  st = st ? st : dsmc_sim_step(sim, 0.2);
  dsmc_work w;
  dsmc_sim_work(sim, &w);
  double est = c.forcing_updates - c.rows * 4000, ratio = est / (double)w.flow_touches;
  tap_ok(st == 0 && ratio > 1 / 1.5 && ratio < 1.5,
         "exact flow, wn at nu = -2, gcut = %g: estimated/counted touches %.3f (%.3g / %llu; "
         "within 1.5x)",
         gcut, ratio, est, (unsigned long long)w.flow_touches);
  dsmc_sim_free(sim);
}

/* Estimated candidates per collision of a free-cooling cells run. */
static double cells_per_collision(double n, double gcut, double alpha) {
  dsmc_sim *sim = cell_sim(2, n, -2, gcut, alpha, NULL, 5);
  dsmc_run_cost c;
  int st = dsmc_sim_run_cost(sim, &c);
  dsmc_sim_free(sim);
  return st || c.pair_selection != DSMC_LOOP_CELLS ? NAN : c.candidates / c.collisions;
}

static void stuck_pairs(void) {
  double a = cells_per_collision(2000, 1e-4, 0.5), b = cells_per_collision(2000, 1e-5, 0.5);
  double small = cells_per_collision(500, 1e-5, 0.5);
  double ea = cells_per_collision(2000, 1e-4, 1), eb = cells_per_collision(2000, 1e-5, 1);
  tap_ok(b / a > 50 && small / b > 3.5 && small / b < 4 && eb / ea < 1.2 && eb / ea > 1 / 1.2,
         "cells, nu = -2, d = 2, alpha = 1/2: estimated candidates per collision %.3g at gcut "
         "1e-4, %.3g at 1e-5 (x%.3g), %.3g at N = 500 (x%.3g); elastic %.3g and %.3g",
         a, b, b / a, small, small / b, ea, eb);
  char dir[] = "/tmp/dsmc-cellcost-XXXXXX";
  if (!mkdtemp(dir)) {
    tap_ok(0, "mkdtemp");
    return;
  }
  dsmc_sim *sim = test_sim("[system]\ndim = 2\nparticles = 2000\nseed = 1\n[kernel custom]\n"
                           "alpha = 0.5\nnu = -2\nsigma = 1\ngcut = 1e-6\n[run]\ncollisions = 100\n");
  int st = dsmc_sim_run(sim, dir, NULL, NULL);
  const char *msg = dsmc_sim_errmsg(sim);
  tap_ok(st == DSMC_ERANGE && strstr(msg, "refusing") && strstr(msg, "kernel.gcut"),
         "gcut = 1e-6, 100 collisions per particle: refused, naming kernel.gcut (status %d: %s)",
         st, msg);
  dsmc_sim_free(sim);
  test_rm_run(dir);
}

int main(void) {
  fallback_is_exact();
  run_record_names_the_limit();
  too_deep();
  allocation_failure();
  for (int d = 1; d <= 3; d++) {
    estimate_counts(d, 4000, -2, 0.01, 0.9, 2, DSMC_LOOP_CELLS);
    estimate_counts(d, 4000, -1, 0.001, 0.9, 2, DSMC_LOOP_CELLS);
  }
  /* the speed classes' model is the Maxwellian's: elastic (at alpha = 0.9
   * the overpopulated tail makes 1.3x the candidates at nu = 3) */
  estimate_counts(3, 20000, 2, 0, 1, 2, DSMC_LOOP_SPEED_CLASSES);
  estimate_counts(2, 20000, 3, 0, 1, 2, DSMC_LOOP_SPEED_CLASSES);
  estimate_counts(2, 4000, -2, 0.05, 0.9, 2, DSMC_LOOP_UNIFORM);
  estimate_touches(0.05);
  estimate_touches(0.01);
  estimate_touches(0.001);
  stuck_pairs();
  return tap_done();
}
