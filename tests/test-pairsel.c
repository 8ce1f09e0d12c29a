/* Pair selection that follows the kernel: speed classes (nu > 0) and the
 * velocity-cell hierarchy (nu < 0) are exact thinnings of the pair process.
 *
 * 1. Enumeration: d = 1, N = 8 frozen velocities (p = 0: the kick is zero,
 *    and in d = 1 the loop reports (g.n)^2 = g^2, which names the pair, all
 *    28 pair distances being distinct).  For nu in {-2, -0.5, 0.5, 1, 2}
 *    the accepted pairs must follow the exact law g^nu 1{g >= gcut} over all
 *    pairs: chi-square goodness of fit, failing below p = 1e-3; pairs under
 *    the cut must never be accepted; and the mean internal time per accepted
 *    collision must be (N - 1) / sum_pairs g^nu (exponential: its standard
 *    error is mean / sqrt(count); tolerance 4.5 sigma).
 * 2. Domination, exhaustively over all pairs of 300 random velocities: the
 *    bound a pair is drawn with is >= g^nu (speed classes, nu = 0.5 .. 3, d = 3;
 *    cells, nu = -0.5, -1, -2 in d = 2, -2 in d = 3, -1 in d = 1, every
 *    g >= gcut), a pair closer than
 *    r_l shares a cell at level l, and mult_l is the number of grids where
 *    the two are filed in one cell.
 * 3. Bookkeeping after real collisions: every particle is filed where its
 *    velocity says (class; cell in every grid of every level, member slots,
 *    counts, buckets, level weights and rates).
 * 1b. Speed classes with moves (nu = 2, 3): d = 1, p = 1 swaps a pair's
 *    velocities, so the value pairs' law is fixed while each collision
 *    moves both particles; one particle is 9x faster than the rest.  Same
 *    chi-square (small bins pooled) and mean-time test, filing checked.
 * 3b. Rebuilding the classes in place after collisions = a fresh build.
 * 4. The inlined alias lookup is GSL's: same class from the same uniform.
 * 5. Through the engine (nu = 2 and nu = -2 at gcut = 0.01, inelastic): the
 *    over_bound counter of dsmc_work stays 0.
 * 6. Free cooling renormalises (and rebuilds the cells) at 82 % of the
 *    energy, where their bound still holds: over_bound stays 0; in 30
 *    steps as in one (the tables carry over between steps).
 * 7. The cells' size estimate, from (d, N, gcut) alone, against the bytes
 *    the tables take when built on Maxwellian velocities: never below, at
 *    most 2.5x (measured 1.3-2.2x up to N = 1e6); the scheme falls back to
 *    the uniform loop exactly when the estimate is over the limit. */
#include <dsmc.h>
#include <gsl/gsl_cdf.h>
#include <string.h>

#include "cells-check.h"
#include "collide/pairsel.h"
#include "tap.h"
#include "testutil.h"

enum { NP = 8, NPAIRS = NP * (NP - 1) / 2, SAMPLES = 20000 };

/* exact pair law and the loop's empirical one */
static void enumerate(double nu, const double *v, double gcut) {
  double gnu[NPAIRS], g2s[NPAIRS], sum = 0;
  int np = 0;
  for (int i = 0; i < NP; i++)
    for (int j = i + 1; j < NP; j++) {
      double g = fabs(v[i] - v[j]);
      g2s[np] = g * g;
      gnu[np] = g >= gcut ? pow(g, nu) : 0;
      sum += gnu[np++];
    }
  dsmc_speedclass sc;
  dsmc_cells cells;
  double vv[NP];
  memcpy(vv, v, sizeof vv);
  int st = nu > 0 ? dsmc__sc_init(&sc, vv, NP, 1, nu) : dsmc__cells_init(&cells, vv, NP, 1, nu, gcut, 1.0);
  gsl_rng *r = dsmc_rng_stream(7, 1);
  long count[NPAIRS] = {0};
  double tau = 0;
  uint64_t over = 0;
  int unknown = 0;
  for (int s = 0; s < SAMPLES && !st; s++) {
    dsmc_collide_job job = {.v = vv, .n = NP, .dim = 1, .p = 0, .tau_max = INFINITY,
                            .max_coll = 1, .vmax = 2, .v0 = 1, .rng = r};
    st = nu > 0 ? dsmc__collide_speedclass(&sc, &job, nu, 0, 1.0, &over)
                : dsmc__collide_cells(&cells, &job, nu, 0, 1.0, &over);
    tau += job.tau;
    int best = -1;
    for (int k = 0; k < NPAIRS; k++)
      if (g2s[k] == job.gn2_sum) best = k;
    if (best < 0) unknown++;
    else count[best]++;
  }
  double chi2 = 0;
  int dof = -1, below_cut_hits = 0;
  for (int k = 0; k < NPAIRS; k++) {
    if (gnu[k] == 0) {
      below_cut_hits += count[k] > 0;
      continue;
    }
    double e = SAMPLES * gnu[k] / sum;
    chi2 += (count[k] - e) * (count[k] - e) / e;
    dof++;
  }
  double pval = gsl_cdf_chisq_Q(chi2, dof);
  tap_ok(!st && !unknown && pval > 1e-3,
         "%s nu=%g: accepted pairs follow g^nu (chi2 = %.1f, %d dof, p = %.3g; status %d, "
         "unnamed %d)",
         nu > 0 ? "speed classes" : "cells", nu, chi2, dof, pval, st, unknown);
  if (nu < 0)
    tap_ok(below_cut_hits == 0, "cells nu=%g: no pair with g < gcut = %g accepted", nu, gcut);
  double want = (NP - 1) / sum, got = tau / SAMPLES, se = want / sqrt(SAMPLES);
  tap_ok(fabs(got - want) < 4.5 * se,
         "%s nu=%g: mean time per collision %.6g, exact (N-1)/sum g^nu = %.6g (+- %.2g)",
         nu > 0 ? "speed classes" : "cells", nu, got, want, se);
  tap_ok(over == 0, "%s nu=%g: no candidate above its bound (%llu)",
         nu > 0 ? "speed classes" : "cells", nu, (unsigned long long)over);
  if (nu > 0) dsmc__sc_free(&sc);
  else dsmc__cells_free(&cells);
  gsl_rng_free(r);
}

static void random_velocities(gsl_rng *r, double *v, size_t n, int d);

/* Speed classes with moves: d = 1, p = 1 swaps the two velocities of a
 * collision, so the set of values (one of them nine times faster than the
 * rest), hence the exact law of the accepted value pairs (g^nu) and the
 * total rate, never change, while every collision moves both particles to
 * each other's class.  Values are multiples of 1/32: the swaps are exact.
 * Bins with fewer than 5 expected hits are pooled for the chi-square. */
static void enumerate_swapping(double nu) {
  /* (m - 16) / 32 for the marks m of a Golomb ruler: all 28 distances differ */
  const double v0[NP] = {-0.5, -0.46875, -0.375, -0.21875, -0.03125, 0.1875, 0.5, 4.5};
  double gnu[NPAIRS], g2s[NPAIRS], sum = 0, vv[NP];
  int np = 0;
  for (int i = 0; i < NP; i++)
    for (int j = i + 1; j < NP; j++) {
      double g = fabs(v0[i] - v0[j]);
      g2s[np] = g * g;
      gnu[np] = pow(g, nu);
      sum += gnu[np++];
    }
  memcpy(vv, v0, sizeof vv);
  dsmc_speedclass sc;
  int st = dsmc__sc_init(&sc, vv, NP, 1, nu);
  gsl_rng *r = dsmc_rng_stream(29, 1);
  long count[NPAIRS] = {0};
  double tau = 0;
  uint64_t over = 0;
  int unknown = 0;
  for (int k = 0; k < SAMPLES && !st; k++) {
    dsmc_collide_job job = {.v = vv, .n = NP, .dim = 1, .p = 1, .tau_max = INFINITY,
                            .max_coll = 1, .vmax = 4, .v0 = 1, .rng = r};
    st = dsmc__collide_speedclass(&sc, &job, nu, 0, 1.0, &over);
    tau += job.tau;
    int best = -1;
    for (int m = 0; m < NPAIRS; m++)
      if (g2s[m] == job.gn2_sum) best = m;
    if (best < 0) unknown++;
    else count[best]++;
  }
  double chi2 = 0, pool_e = 0, pool_o = 0;
  int dof = -1;
  for (int m = 0; m < NPAIRS; m++) {
    double e = SAMPLES * gnu[m] / sum;
    if (e < 5) {
      pool_e += e;
      pool_o += count[m];
      continue;
    }
    chi2 += (count[m] - e) * (count[m] - e) / e;
    dof++;
  }
  if (pool_e > 0) {
    chi2 += (pool_o - pool_e) * (pool_o - pool_e) / pool_e;
    dof++;
  }
  double pval = gsl_cdf_chisq_Q(chi2, dof);
  long wrong = 0; /* every particle filed where its (swapped) velocity says */
  for (int k = 0; k < DSMC_SC_CLASSES && !st; k++)
    for (uint32_t m = 0; m < sc.c[k].count; m++) {
      uint32_t i = sc.c[k].member[m];
      wrong += dsmc__sc_class_of(&sc, vv[i] * vv[i]) != k || sc.pos[i] != m;
    }
  int same_values = 1; /* the swaps only permute the values */
  double sorted[NP];
  memcpy(sorted, vv, sizeof sorted);
  for (int i = 1; i < NP; i++)
    for (int j = i; j > 0 && sorted[j - 1] > sorted[j]; j--) {
      double x = sorted[j];
      sorted[j] = sorted[j - 1];
      sorted[j - 1] = x;
    }
  for (int i = 0; i < NP; i++) same_values &= sorted[i] == v0[i];
  tap_ok(!st && !unknown && pval > 1e-3 && wrong == 0 && same_values,
         "speed classes nu=%g, swapping collisions, one particle 9x faster: accepted pairs "
         "follow g^nu (chi2 = %.1f, %d dof, p = %.3g; status %d, unnamed %d, misfiled %ld)",
         nu, chi2, dof, pval, st, unknown, wrong);
  double want = (NP - 1) / sum, got = tau / SAMPLES, se = want / sqrt(SAMPLES);
  tap_ok(fabs(got - want) < 4.5 * se && over == 0,
         "speed classes nu=%g, swapping: mean time per collision %.6g, exact (N-1)/sum g^nu = "
         "%.6g (+- %.2g, 4.5 sigma); over bound %llu",
         nu, got, want, se, (unsigned long long)over);
  if (!st) dsmc__sc_free(&sc);
  gsl_rng_free(r);
}

/* Rebuilding in place after collisions gives what a fresh build gives: the
 * same classes, counts, capacities and Z (the memory is reused, nothing
 * else may differ). */
static void rebuild_matches_init(void) {
  enum { N = 2000, D = 3 };
  static double v[N * D];
  gsl_rng *r = dsmc_rng_stream(31, 0);
  random_velocities(r, v, N, D);
  dsmc_speedclass s, f;
  int st = dsmc__sc_init(&s, v, N, D, 2);
  uint64_t over = 0;
  for (int b = 0; b < 4 && !st; b++) {
    dsmc_collide_job job = {.v = v, .n = N, .dim = D, .p = 0.8, .tau_max = INFINITY,
                            .max_coll = N / 2, .vmax = 10, .v0 = 1, .rng = r};
    st = dsmc__collide_speedclass(&s, &job, 2, 1, 1.0, &over);
    if (!st) st = dsmc__sc_rebuild(&s, v);
  }
  int st2 = st ? st : dsmc__sc_init(&f, v, N, D, 2);
  long differ = 0;
  if (!st && !st2) {
    differ += s.key_lo != f.key_lo || s.z != f.z;
    for (int k = 0; k < DSMC_SC_CLASSES; k++) {
      differ += s.c[k].count != f.c[k].count || s.c[k].cap != f.c[k].cap ||
                s.bound[k] != f.bound[k];
      for (uint32_t m = 0; m < s.c[k].count && m < f.c[k].count; m++)
        differ += s.c[k].member[m] != f.c[k].member[m];
    }
    for (size_t i = 0; i < N; i++) differ += s.pos[i] != f.pos[i];
    dsmc__sc_free(&f);
  }
  if (!st) dsmc__sc_free(&s);
  tap_ok(!st && !st2 && differ == 0 && over == 0,
         "speed classes: rebuilt in place after collisions = built afresh (%ld differences, "
         "status %d/%d, over bound %llu)",
         differ, st, st2, (unsigned long long)over);
  gsl_rng_free(r);
}

static void random_velocities(gsl_rng *r, double *v, size_t n, int d) {
  for (size_t i = 0; i < n * d; i++) v[i] = gsl_ran_gaussian(r, 0.7);
}

static double dist2(const double *a, const double *b, int d) {
  double s = 0;
  for (int k = 0; k < d; k++) s += (a[k] - b[k]) * (a[k] - b[k]);
  return s;
}

static void dominate_speedclass(double nu) {
  enum { N = 300, D = 3 };
  static double v[N * D];
  gsl_rng *r = dsmc_rng_stream(11, 0);
  random_velocities(r, v, N, D);
  dsmc_speedclass s;
  int st = dsmc__sc_init(&s, v, N, D, nu);
  long bad = 0;
  double worst = 0;
  for (int i = 0; i < N && !st; i++)
    for (int j = i + 1; j < N; j++) {
      double a2 = dist2(v + i * D, (double[3]){0, 0, 0}, D), b2 = dist2(v + j * D, (double[3]){0, 0, 0}, D);
      double B = s.c_nu * (s.bound[dsmc__sc_class_of(&s, a2)] + s.bound[dsmc__sc_class_of(&s, b2)]);
      double gnu = pow(dist2(v + i * D, v + j * D, D), 0.5 * nu);
      bad += gnu > B;
      if (gnu / B > worst) worst = gnu / B;
    }
  tap_ok(!st && bad == 0, "speed classes nu=%g: c_nu (A_i + A_j) >= g^nu for all %d pairs "
         "(largest ratio %.3f)", nu, N * (N - 1) / 2, worst);
  if (!st) dsmc__sc_free(&s);
  gsl_rng_free(r);
}

static void dominate_cells(double nu, int D) {
  enum { N = 300 };
  static double v[N * 3];
  const double gcut = 0.01;
  gsl_rng *r = dsmc_rng_stream(13, 0);
  random_velocities(r, v, N, D);
  /* a few close pairs, so that every level has neighbours */
  for (int k = 0; k < 40; k++)
    for (int x = 0; x < D; x++) v[(2 * k + 1) * D + x] = v[2 * k * D + x] + ldexp(0.7, -k % 9) * 0.1 * (x + 1);
  dsmc_cells c;
  int st = dsmc__cells_init(&c, v, N, D, nu, gcut, 1.0);
  long bad = 0, miss = 0, pairs = 0, shared = 0;
  for (int i = 0; i < N && !st; i++)
    for (int j = i + 1; j < N; j++) {
      double g2 = dist2(v + i * D, v + j * D, D);
      uint64_t a[3], b[3];
      st = dsmc__cells_fine(&c, v + i * D, a) || dsmc__cells_fine(&c, v + j * D, b);
      for (int l = 0; l < c.levels; l++) {
        int mult = dsmc__cells_mult(&c, l, a, b);
        double rl = ldexp(1, -l); /* r_l */
        if (g2 < rl * rl && mult == 0) miss++;
        /* mult_l counts the grids where both are filed in one cell */
        int same = 0;
        for (int G = 0; G < c.grids; G++)
          same += dsmc__cells_key(&c, l, G, a) == dsmc__cells_key(&c, l, G, b);
        shared += same != mult;
      }
      if (g2 < gcut * gcut) continue;
      pairs++;
      bad += pow(g2, 0.5 * nu) > dsmc__cells_bound(&c, a, b);
    }
  tap_ok(!st && bad == 0 && miss == 0 && shared == 0,
         "cells nu=%g d=%d: W >= g^nu for all %ld pairs with g >= gcut, g < r_l => a shared "
         "cell at level l, mult_l = shared cells (%ld violations, %ld misses, %ld miscounts, %d "
         "levels)",
         nu, D, pairs, bad, miss, shared, c.levels);
  if (!st) dsmc__cells_free(&c);
  gsl_rng_free(r);
}

/* after real collisions: the structure matches the velocities */
static void bookkeeping(int cells) {
  enum { N = 500 };
  const int d = cells ? 2 : 3;
  static double v[N * 3];
  gsl_rng *r = dsmc_rng_stream(17, 0);
  random_velocities(r, v, N, d);
  dsmc_speedclass s;
  dsmc_cells c;
  double nu = cells ? -2 : 2;
  int st = cells ? dsmc__cells_init(&c, v, N, d, nu, 0.01, 1.0) : dsmc__sc_init(&s, v, N, d, nu);
  uint64_t over = 0, coll = 0;
  for (int b = 0; b < 20 && !st; b++) {
    dsmc_collide_job job = {.v = v, .n = N, .dim = d, .p = 0.9, .tau_max = INFINITY,
                            .max_coll = N / 2, .vmax = 10, .v0 = 1, .rng = r};
    st = cells ? dsmc__collide_cells(&c, &job, nu, 1, 1.0, &over)
               : dsmc__collide_speedclass(&s, &job, nu, 1, 1.0, &over);
    coll += job.ncoll;
  }
  long wrong = 0;
  if (!st && !cells) {
    size_t filed = 0;
    for (int k = 0; k < DSMC_SC_CLASSES; k++) {
      const dsmc_sc_class *cl = &s.c[k];
      filed += cl->count;
      if (cl->count > cl->cap) wrong++;
      for (uint32_t m = 0; m < cl->count; m++) {
        uint32_t i = cl->member[m];
        double v2 = 0;
        for (int x = 0; x < d; x++) v2 += v[i * d + x] * v[i * d + x];
        wrong += dsmc__sc_class_of(&s, v2) != k || s.pos[i] != m;
      }
    }
    wrong += filed != N;
    dsmc__sc_free(&s);
  } else if (!st) {
    wrong = cells_check(&c, v);
    dsmc__cells_free(&c);
  }
  tap_ok(!st && wrong == 0 && over == 0 && coll == 20 * (N / 2),
         "%s: after %llu collisions every particle is filed where its velocity says (%ld wrong, "
         "status %d, over bound %llu)",
         cells ? "cells d=2 nu=-2" : "speed classes d=3 nu=2", (unsigned long long)coll, wrong,
         st, (unsigned long long)over);
  gsl_rng_free(r);
}

static void alias_matches_gsl(void) {
  double w[DSMC_SC_CLASSES];
  gsl_rng *r = dsmc_rng_stream(19, 0);
  for (int k = 0; k < DSMC_SC_CLASSES; k++) w[k] = k % 7 == 0 ? 0 : gsl_rng_uniform(r) * k;
  gsl_ran_discrete_t *g = gsl_ran_discrete_preproc(DSMC_SC_CLASSES, w);
  long differ = 0;
  for (int t = 0; t < 100000; t++) {
    gsl_rng *a = gsl_rng_clone(r);
    size_t want = gsl_ran_discrete(r, g);
    size_t got = dsmc__sc_alias_pick(g, gsl_rng_uniform(a));
    differ += want != got;
    gsl_rng_free(a);
  }
  tap_ok(differ == 0, "inlined alias lookup = gsl_ran_discrete on 1e5 uniforms (%ld differ)",
         differ);
  gsl_ran_discrete_free(g);
  gsl_rng_free(r);
}

static void engine_over_bound(const char *kernel, const char *label, int d) {
  char sc[512];
  snprintf(sc, sizeof sc,
           "[system]\ndim = %d\nparticles = 3000\nseed = 5\n[kernel custom]\n%s\nalpha = 0.8\n"
           "[run]\ncollisions = 1\n",
           d, kernel);
  dsmc_sim *sim = test_sim(sc);
  int st = sim ? dsmc_sim_step_collisions(sim, 30) : -1;
  dsmc_work w = {0};
  dsmc_state s = {0};
  if (sim) {
    dsmc_sim_work(sim, &w);
    dsmc_sim_state(sim, &s);
  }
  tap_ok(st == 0 && w.over_bound == 0 && s.collisions >= 30,
         "engine, custom %s d=%d alpha=0.8, 30 collisions per particle: over_bound = %llu, "
         "acceptance %.3f",
         label, d, (unsigned long long)w.over_bound, s.accepted / s.candidates);
  dsmc_sim_free(sim);
}

/* Free cooling at nu = -2, alpha = 0.5, d = 3 in one long step: the sim
 * renormalises (and rebuilds the cells) only when the internal energy fell
 * to DSMC_CELLS_RENORMALISE of its value, where the cells' bound still
 * holds (over_bound = 0).  The Maxwellian cooling law d ln v0 / d(cpp) =
 * -(1 - alpha^2)(d + nu) / (4 d^2) predicts the count: 1 + 2 kappa cpp /
 * ln(1 / 0.82) builds; at the old 95 % there were 20 for 30 batches. */
static void renormalisation_rebuilds(void) {
  const double alpha = 0.5, cpp = 30, d = 3, nu = -2;
  dsmc_sim *sim = test_sim("[system]\ndim = 3\nparticles = 4000\nseed = 8\n[kernel custom]\n"
                           "nu = -2\ngcut = 0.01\nalpha = 0.5\n[run]\ncollisions = 1\n");
  int st = dsmc_sim_step_collisions(sim, cpp);
  dsmc_work w;
  dsmc_sim_work(sim, &w);
  double kappa = (1 - alpha * alpha) * (d + nu) / (4 * d * d);
  double want = 1 + 2 * kappa * cpp / log(1 / DSMC_CELLS_RENORMALISE);
  tap_ok(st == 0 && w.over_bound == 0 && w.cell_builds >= 2 && w.cell_builds <= 1.5 * want,
         "free cooling nu=-2 alpha=0.5 d=3, %g collisions per particle in %llu batches: %llu "
         "cell builds (Maxwellian estimate %.1f), over_bound %llu",
         cpp, (unsigned long long)w.batches, (unsigned long long)w.cell_builds, want,
         (unsigned long long)w.over_bound);
  dsmc_sim_free(sim);
  /* the same in 30 steps of one collision per particle (a run's rows): the
   * tables carry over from step to step, so the steps add no builds */
  sim = test_sim("[system]\ndim = 3\nparticles = 4000\nseed = 8\n[kernel custom]\n"
                 "nu = -2\ngcut = 0.01\nalpha = 0.5\n[run]\ncollisions = 1\n");
  for (int k = 0; k < cpp && !st; k++) st = dsmc_sim_step_collisions(sim, 1);
  dsmc_sim_work(sim, &w);
  tap_ok(st == 0 && w.over_bound == 0 && w.cell_builds >= 2 && w.cell_builds <= 1.5 * want,
         "the same in %g steps of one collision per particle: %llu cell builds", cpp,
         (unsigned long long)w.cell_builds);
  dsmc_sim_free(sim);
}

static void size_estimate(int d, size_t n, double gcut) {
  double *v = malloc(n * d * sizeof *v);
  gsl_rng *r = dsmc_rng_stream(23, 0);
  for (size_t i = 0; i < n * (size_t)d; i++) v[i] = gsl_ran_gaussian(r, M_SQRT1_2);
  dsmc_cells c;
  int st = dsmc__cells_init(&c, v, n, d, -2, gcut, 1.0);
  double built = st ? 0 : dsmc__cells_bytes(&c), est = dsmc__cells_bytes_estimate(d, n, gcut);
  double b_in, b_over;
  int why_in, why_over;
  int in = dsmc__pairsel_choose(d, n, -2, gcut, est, &b_in, &why_in);
  int over = dsmc__pairsel_choose(d, n, -2, gcut, 0.999 * est, &b_over, &why_over);
  tap_ok(!st && built <= est && est <= 2.5 * built && built == c.bytes && in == DSMC_PAIRSEL_CELLS &&
             why_in == DSMC_CELLS_USED && over == DSMC_PAIRSEL_UNIFORM &&
             why_over == DSMC_CELLS_OVER_LIMIT && b_in == est && b_over == est,
         "cells d=%d N=%zu gcut=%g: tables %.3g bytes, estimated %.3g (%.2fx); limit at the "
         "estimate keeps the cells, just below it falls back",
         d, n, gcut, built, est, est / built);
  if (!st) dsmc__cells_free(&c);
  gsl_rng_free(r);
  free(v);
}

int main(void) {
  const double v[NP] = {-1.7, -1.1, -0.62, -0.55, 0.07, 0.10, 0.41, 0.52};
  const double nus[] = {-2, -0.5, 0.5, 1, 2};
  for (size_t k = 0; k < sizeof nus / sizeof *nus; k++) enumerate(nus[k], v, 0.05);
  enumerate_swapping(2);
  enumerate_swapping(3);
  rebuild_matches_init();
  const double pos[] = {0.5, 1, 1.5, 2, 3};
  for (size_t k = 0; k < sizeof pos / sizeof *pos; k++) dominate_speedclass(pos[k]);
  const double neg[] = {-0.5, -1, -2};
  for (size_t k = 0; k < sizeof neg / sizeof *neg; k++) dominate_cells(neg[k], 2);
  dominate_cells(-2, 3);
  dominate_cells(-1, 1);
  bookkeeping(0);
  bookkeeping(1);
  alias_matches_gsl();
  engine_over_bound("nu = 2", "nu=2", 3);
  engine_over_bound("nu = -2\ngcut = 0.01", "nu=-2 gcut=0.01", 2);
  renormalisation_rebuilds();
  for (int d = 1; d <= 3; d++) {
    size_estimate(d, 1000, 0.01);
    size_estimate(d, 20000, 0.001);
  }
  return tap_done();
}
