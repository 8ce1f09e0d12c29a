/* Gases of N = 2, 3 and 4 particles run on every flow kind and every loop.
 *
 * 1. Through the engine, d = 1, 2, 3 and N = 2, 3, 4, for each flow kind
 *    (free cooling; white noise and nonlinear friction theta = 1/2, the
 *    lazy Brownian and radial flows; friction theta = 1 and the Gaussian
 *    thermostat, the scale flows; the source's jump process) and each
 *    kernel law the flow takes (hard spheres nu = 1, Maxwell nu = 0, nu = 2,
 *    nu = -1): 40 collisions per particle in at most 3 CPU s (a timer raises
 *    the stop flag: a stall fails instead of hanging), and after them
 *      - the collisions counted: 2 ncoll / N = 40 (to the nearest one);
 *      - T finite and > 0;
 *      - the energy books: (d/2) (v0^2 - v0(0)^2) = injected - lost to
 *        1e-9 of the larger of the three;
 *      - the centre of mass at rest, |sum v| <= 1e-12 N v0, and T equal to
 *        the mean |v|^2 / d of the velocities to 1e-9: the state a forcing
 *        leaves (its own sub-steps remove the centre of mass).
 *    The lazy Brownian flow runs with no splitting (forcing_calls = 0).
 *    Left out, as physics with no steady state at these N: nu = -1 under
 *    free cooling and under the source (T reaches 0 in a finite time
 *    between its rare events), and under the radial flow (split, and b =
 *    1 + nu - theta < 0 heats without bound).
 *    The white-noise cases with (N - 1) d <= 2 are the ones where the
 *    relative velocities' Brownian motion comes arbitrarily close to 0:
 *    they stall or hang if the lazy flow's sweep interval or its nu < 0
 *    epochs shrink with the gas (flows/lazy-forcing.c, noise_margin); every
 *    white-noise case fails the centre-of-mass check if a step's end does
 *    not remove it (flows/lazy-flow.c, lazy_sync).
 * 2. The speed classes (nu = 2) and the velocity cells (nu = -1, gcut 0.01),
 *    which the engine uses from N = 64 on, called directly on N = 2, 3, 4
 *    in d = 1, 2, 3 with p = 3/4: a batch of 4 collisions (the engine
 *    renormalises and rebuilds between batches; a longer one cools the gas
 *    below the bounds the build took) ends with all of them done, and the
 *    energy the loop reports is the energy the velocities lost: sum |v|^2
 *    falls by 2 p (1 - p) sum (g.n)^2 to 1e-12. */
#include <dsmc.h>
#include <signal.h>
#include <string.h>
#include <sys/time.h>

#include "collide/pairsel.h"
#include "sim/sim.h"
#include "energy-identity.h"
#include "tap.h"
#include "testutil.h"

static volatile sig_atomic_t stop_flag = 0;
static void on_timer(int sig) {
  (void)sig;
  stop_flag = 1;
}

typedef struct flow_case {
  const char *name, *section;
  int nu_ok[4]; /* hard, maxwell, nu = 2, nu = -1 */
} flow_case;

static const flow_case flows[] = {
    {"free cooling", "", {1, 1, 1, 0}},
    {"white noise (lazy Brownian)", "[forcing wn]\nD = 0.1\n", {1, 1, 1, 1}},
    {"friction theta = 1/2 (lazy radial)", "[forcing nf]\ngamma = 0.1\ntheta = 0.5\n", {1, 1, 1, 0}},
    {"friction theta = 1 (scale flow)", "[forcing nf]\ngamma = 0.1\ntheta = 1\n", {1, 0, 1, 0}},
    {"Gaussian thermostat (scale flow)", "[forcing gaussian]\n", {1, 1, 1, 1}},
    {"source (jump process)", "[forcing source]\nrate = 0.05\nV = 30\n", {1, 1, 1, 0}},
};
static const char *kernels[4] = {"[kernel hard]\nalpha = 0.5\n", "[kernel maxwell]\nalpha = 0.5\n",
                                 "[kernel custom]\nalpha = 0.5\nnu = 2\nsigma = 1\n",
                                 "[kernel custom]\nalpha = 0.5\nnu = -1\nsigma = 1\n"};
static const char *kernel_names[4] = {"hard", "maxwell", "nu = 2", "nu = -1"};

/* |sum v| / N and mean |v|^2 / d of the physical velocities. */
static void velocity_sums(const dsmc_sim *sim, int d, int n, double *cm, double *T) {
  double v[4 * 3], s[3] = {0}, s2 = 0;
  dsmc_sim_velocities(sim, v, (size_t)(n * d));
  for (int i = 0; i < n; i++)
    for (int k = 0; k < d; k++) {
      s[k] += v[i * d + k];
      s2 += v[i * d + k] * v[i * d + k];
    }
  double c2 = 0;
  for (int k = 0; k < d; k++) c2 += s[k] * s[k];
  *cm = sqrt(c2) / n;
  *T = s2 / n / d;
}

static void one_case(const flow_case *f, int k, int d, int n) {
  char text[600];
  snprintf(text, sizeof text, "[system]\ndim = %d\nparticles = %d\nseed = 3\n%s%s%s", d, n,
           kernels[k], f->section, *f->section ? "[run]\ndt = 0.01\n" : "");
  dsmc_sim *sim = test_sim(text);
  dsmc__sim_set_stop(sim, &stop_flag);
  dsmc_state a, b;
  dsmc_sim_state(sim, &a);
  stop_flag = 0;
  struct itimerval it = {.it_value = {.tv_sec = 3}};
  setitimer(ITIMER_PROF, &it, NULL);
  int st = dsmc_sim_step_collisions(sim, 40);
  struct itimerval off = {{0, 0}, {0, 0}};
  setitimer(ITIMER_PROF, &off, NULL);
  dsmc_sim_state(sim, &b);
  dsmc_work w;
  dsmc_sim_work(sim, &w);
  tf_energy e = tf_energy_sides(&a, &b);
  double scale = fmax(1, e.scale); /* a tiny gas may inject almost nothing */
  double cm, Tv, v0 = exp(b.log_v0);
  velocity_sums(sim, d, n, &cm, &Tv);
  int lazy = strstr(f->section, "wn") != NULL;
  tap_ok(st == 0 && fabs(b.collisions - 40) <= 1.0 / n && isfinite(b.temperature) &&
             b.temperature > 0 && fabs(e.dE - e.bal) <= 1e-9 * scale && cm <= 1e-12 * v0 &&
             fabs(Tv / b.temperature - 1) < 1e-9 && (!lazy || w.forcing_calls == 0),
         "%s, %s, d = %d, N = %d: status %d, %.6g collisions per particle, T = %.4g, "
         "d<v^2>/2 - (injected - lost) = %.3g, |centre of mass| / v0 = %.3g, T from v / T = %.12g%s",
         f->name, kernel_names[k], d, n, st, b.collisions, b.temperature, e.dE - e.bal, cm / v0,
         Tv / b.temperature, st ? dsmc_sim_errmsg(sim) : "");
  dsmc_sim_free(sim);
}

static double sum_v2(const double *v, int m) {
  double s = 0;
  for (int i = 0; i < m; i++) s += v[i] * v[i];
  return s;
}

/* 2: one batch of the speed classes (cells = 0) or the cells (cells = 1). */
static void direct_loop(int cells, int d, int n, gsl_rng *r) {
  double v[4 * 3];
  for (int i = 0; i < n * d; i++) v[i] = gsl_ran_gaussian(r, M_SQRT1_2);
  double before = sum_v2(v, n * d), nu = cells ? -1 : 2;
  uint64_t want = 4, over = 0;
  dsmc_collide_job job = {.v = v, .n = (size_t)n, .dim = d, .p = 0.75, .tau_max = INFINITY,
                          .max_coll = want, .vmax = 10, .v0 = 1, .rng = r,
                          .max_cand = 1u << 26};
  int st;
  if (cells) {
    dsmc_cells c;
    st = dsmc__cells_init(&c, v, (size_t)n, d, nu, 0.01, 1.0);
    if (!st) st = dsmc__collide_cells(&c, &job, nu, 1, 1.0, &over);
    dsmc__cells_free(&c);
  } else {
    dsmc_speedclass s;
    st = dsmc__sc_init(&s, v, (size_t)n, d, nu);
    if (!st) st = dsmc__collide_speedclass(&s, &job, nu, 1, 1.0, &over);
    dsmc__sc_free(&s);
  }
  double lost = before - sum_v2(v, n * d), want_lost = 2 * 0.75 * 0.25 * job.gn2_sum;
  tap_ok(st == 0 && job.ncoll == want && fabs(lost - want_lost) <= 1e-12 * before,
         "%s, d = %d, N = %d: status %d, %llu of %llu collisions (%llu candidates), energy lost "
         "%.12g, reported %.12g",
         cells ? "velocity cells (nu = -1)" : "speed classes (nu = 2)", d, n, st,
         (unsigned long long)job.ncoll, (unsigned long long)want, (unsigned long long)job.ncand,
         lost, want_lost);
}

int main(void) {
  signal(SIGPROF, on_timer);
  for (size_t f = 0; f < sizeof flows / sizeof *flows; f++)
    for (int k = 0; k < 4; k++)
      if (flows[f].nu_ok[k])
        for (int d = 1; d <= 3; d++)
          for (int n = 2; n <= 4; n++) one_case(&flows[f], k, d, n);
  gsl_rng *r = dsmc_rng_stream(11, 0);
  for (int cells = 0; cells <= 1; cells++)
    for (int d = 1; d <= 3; d++)
      for (int n = 2; n <= 4; n++) direct_loop(cells, d, n, r);
  gsl_rng_free(r);
  return tap_done();
}
