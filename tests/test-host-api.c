/* The host API: what a program that embeds libdsmc needs beyond stepping.
 * - A scene without [run] makes a sim that steps by hand; only
 *   dsmc_sim_run needs a run length, and says so.
 * - dsmc_sim_kernel_info / dsmc_scene_kernel_info report the kernel's law
 *   as the kernel states it (hard: nu = sigma = 1; soft with a: nu = sigma
 *   = 1 - 2(d-1)/a; ...), the same from the scene and the sim, and write no
 *   byte beyond the size the caller passes.
 * - Velocities get and set in one unit: the physical <v^2>/d of the values
 *   read equals T; a get/set round trip changes T and the moments by
 *   rounding only (1e-13 relative), and the next step too (Maxwell
 *   molecules: the same random numbers give the same collisions, so any
 *   difference beyond rounding is a unit error).
 * - A set that cannot be honoured (speeds spread over 1e+-200, NaN, all
 *   equal, too few values, thermal speed below rounding of the bulk) fails
 *   with a message and leaves the sim exactly as it was: the internal
 *   velocities and state are byte-identical, and the next step gives
 *   byte-identical results to a twin sim that never saw the call.
 * - The internal form holds states far outside a double's range. */
#include <dsmc.h>
#include <float.h>
#include <string.h>

#include "tap.h"
#include "testutil.h"

#define MAXWELL_3D \
  "[system]\ndim = 3\nparticles = 2000\nseed = 11\n[kernel maxwell]\nalpha = 0.6\n"
#define HARD_2D "[system]\ndim = 2\nparticles = 1000\nseed = 5\n[kernel hard]\nalpha = 0.8\n"

static dsmc_scene *scene_of(const char *text) {
  dsmc_scene *sc;
  if (dsmc_scene_new(&sc) || dsmc_scene_load_string(sc, text, "test") ||
      dsmc_scene_validate(sc)) {
    printf("Bail out! scene: %s\n", dsmc_scene_errmsg(sc));
    exit(1);
  }
  return sc;
}

static void without_run(void) {
  dsmc_sim *sim = test_sim(HARD_2D);
  dsmc_state st;
  int s1 = dsmc_sim_step_collisions(sim, 2.0);
  dsmc_sim_state(sim, &st);
  tap_ok(s1 == 0 && st.collisions >= 2.0 && st.time > 0,
         "a scene without [run] makes a sim that steps by hand (%.3f collisions, t = %.3g)",
         st.collisions, st.time);
  char dir[] = "/tmp/dsmc-test-norun-XXXXXX";
  if (!mkdtemp(dir)) dir[0] = 0;
  int s2 = dsmc_sim_run(sim, dir, NULL, NULL);
  tap_ok(s2 == DSMC_ESCENE && strstr(dsmc_sim_errmsg(sim), "no run length"),
         "dsmc_sim_run without a run length: status %d, '%s'", s2, dsmc_sim_errmsg(sim));
  test_rm_run(dir);
  dsmc_sim_free(sim);
  /* a forced scene still needs its splitting step, a physical time step */
  char msg[512];
  int s3 = test_scene_error("[system]\ndim = 2\nparticles = 100\n[kernel hard]\n[forcing wn]\n",
                            msg, sizeof msg);
  tap_ok(s3 == DSMC_ESCENE && strstr(msg, "dt"),
         "a forced scene without [run] dt is still refused: '%s'", msg);
}

static void kernel_info(void) {
  static const struct {
    const char *text;
    const char *name;
    double nu, sigma, gcut;
  } cases[] = {
      {"[system]\ndim = 3\nparticles = 10\n[kernel hard]\nalpha = 0.9\n", "hard", 1, 1, 0},
      {"[system]\ndim = 2\nparticles = 10\n[kernel maxwell]\nalpha = 0.9\nsigma = 0.5\n",
       "maxwell", 0, 0.5, 0},
      /* soft spheres U ~ r^-a: nu = sigma = 1 - 2(d-1)/a; d = 3, a = 8: 1/2 */
      {"[system]\ndim = 3\nparticles = 10\n[kernel soft]\nalpha = 0.9\na = 8\n", "soft", 0.5,
       0.5, 0},
      {"[system]\ndim = 2\nparticles = 10\n[kernel custom]\nalpha = 0.9\nnu = -0.5\n"
       "sigma = 2\ngcut = 0.1\n[forcing wn]\n[run]\ndt = 0.1\n",
       "custom", -0.5, 2, 0.1},
  };
  for (size_t k = 0; k < sizeof cases / sizeof cases[0]; k++) {
    dsmc_scene *sc = scene_of(cases[k].text);
    dsmc_model a, b;
    int s1 = dsmc_scene_kernel_info(sc, &a);
    dsmc_sim *sim = NULL;
    int s2 = dsmc_sim_create(sc, &sim);
    if (!s2) s2 = dsmc_sim_kernel_info(sim, &b);
    int ok = s1 == 0 && s2 == 0 && !strcmp(a.kernel, cases[k].name) && a.nu == cases[k].nu &&
             a.sigma == cases[k].sigma && a.gcut == cases[k].gcut && a.alpha == 0.9 &&
             a.particles == 10 && a.forcings == (k == 3);
    ok = ok && !strcmp(b.kernel, a.kernel) && b.nu == a.nu && b.sigma == a.sigma &&
         b.gcut == a.gcut && b.alpha == a.alpha && b.dim == a.dim && b.forcings == a.forcings;
    tap_ok(ok, "kernel info of '%s': nu = %g, sigma = %g, gcut = %g, d = %d (scene and sim agree)",
           cases[k].name, a.nu, a.sigma, a.gcut, a.dim);
    dsmc_sim_free(sim);
    dsmc_scene_free(sc);
  }
  /* a host built against a header whose dsmc_model ended after `alpha` */
  dsmc_sim *sim = test_sim(HARD_2D);
  unsigned char buf[sizeof(dsmc_model) + 16];
  memset(buf, 0xa5, sizeof buf);
  size_t short_size = offsetof(dsmc_model, alpha) + sizeof(double);
  int st = dsmc_sim_kernel_info_sized(sim, (dsmc_model *)buf, short_size);
  int untouched = 1;
  for (size_t i = short_size; i < sizeof buf; i++) untouched = untouched && buf[i] == 0xa5;
  tap_ok(st == 0 && untouched && ((dsmc_model *)buf)->alpha == 0.8,
         "kernel info writes only the %zu bytes the caller has", short_size);
  dsmc_scene *raw;
  dsmc_scene_new(&raw);
  dsmc_scene_load_string(raw, HARD_2D, "test");
  dsmc_model m;
  tap_ok(dsmc_scene_kernel_info(raw, &m) == DSMC_EINVAL,
         "kernel info of a scene not yet validated is refused");
  dsmc_scene_free(raw);
  dsmc_sim_free(sim);
}

static double rel(double a, double b) { return fabs(a - b) / fmax(fabs(b), 1e-300); }

/* T, <c^1>, <c^4>, a2 of a sim */
static void observe(dsmc_sim *sim, double out[4]) {
  dsmc_state st;
  const double s[2] = {1, 4};
  dsmc_sim_state(sim, &st);
  out[0] = st.temperature;
  dsmc_sim_moments(sim, s, 2, out + 1);
  dsmc_sim_a2(sim, out + 3);
}

static double max_rel(const double *a, const double *b, int n) {
  double m = 0;
  for (int k = 0; k < n; k++) m = fmax(m, rel(a[k], b[k]));
  return m;
}

static void round_trip(void) {
  const size_t n = 2000, d = 3;
  dsmc_sim *a = test_sim(MAXWELL_3D), *b = test_sim(MAXWELL_3D);
  dsmc_sim_step_collisions(a, 3.0);
  dsmc_sim_step_collisions(b, 3.0);
  double *v = malloc(n * d * sizeof *v);
  int s1 = dsmc_sim_velocities(b, v, n * d);
  /* the values read are physical: their <v^2>/d is the sim's T */
  double v2 = 0, mom = 0;
  for (size_t i = 0; i < n * d; i++) v2 += v[i] * v[i];
  for (size_t i = 0; i < n; i++) mom += v[i * d];
  dsmc_state st;
  dsmc_sim_state(b, &st);
  tap_ok(s1 == 0 && rel(v2 / (double)n / (double)d, st.temperature) < 1e-13 &&
             fabs(mom / (double)n) < 1e-12 * sqrt(st.temperature),
         "dsmc_sim_velocities is physical: <v^2>/d = %.15g, T = %.15g (T = %.3g after cooling)",
         v2 / (double)n / (double)d, st.temperature, st.temperature);
  double before[4], after[4];
  observe(b, before);
  int s2 = dsmc_sim_set_velocities(b, v, n * d);
  observe(b, after);
  tap_ok(s2 == 0 && max_rel(before, after, 4) < 1e-13,
         "get/set round trip: T, <c>, <c^4>, a2 change by %.2g relative (T %.15g -> %.15g)",
         max_rel(before, after, 4), before[0], after[0]);
  /* the next step: the same collisions as the twin that had no round trip */
  dsmc_sim_step_collisions(a, 1.0);
  dsmc_sim_step_collisions(b, 1.0);
  double oa[4], ob[4];
  observe(a, oa);
  observe(b, ob);
  dsmc_state sa, sb;
  dsmc_sim_state(a, &sa);
  dsmc_sim_state(b, &sb);
  tap_ok(max_rel(oa, ob, 4) < 1e-12 && rel(sa.time, sb.time) < 1e-12 &&
             sa.accepted == sb.accepted,
         "the step after a round trip: T, moments, a2 within %.2g, t %.15g vs %.15g, %.0f "
         "collisions both",
         max_rel(oa, ob, 4), sa.time, sb.time, sb.accepted);
  /* the internal form: exact scale, any magnitude */
  double ls;
  int s3 = dsmc_sim_velocities_internal(b, v, n * d, &ls);
  observe(b, before);
  int s4 = dsmc_sim_set_velocities_internal(b, v, n * d, ls);
  observe(b, after);
  tap_ok(s3 == 0 && s4 == 0 && max_rel(before, after, 4) < 1e-13,
         "internal round trip (log_scale %.6g): changes by %.2g relative", ls,
         max_rel(before, after, 4));
  /* a state 1e-900 of the initial speed: only the internal form holds it */
  int s5 = dsmc_sim_set_velocities_internal(b, v, n * d, ls - 2000);
  dsmc_sim_state(b, &st);
  double c[3];
  int s6 = dsmc_sim_velocities(b, v, n * d);
  int s7 = dsmc_sim_step_collisions(b, 1.0);
  int s8 = dsmc_sim_scaled_velocities(b, v, n * d);
  memcpy(c, v, sizeof c);
  tap_ok(s5 == 0 && rel(st.log_v0, log(sqrt(2 * before[0])) - 2000) < 1e-12 && s6 == DSMC_ERANGE &&
             s7 == 0 && s8 == 0 && isfinite(c[0]),
         "internal set at ln scale - 2000: log_v0 = %.10g, physical get refused (%d), steps",
         st.log_v0, s6);
  free(v);
  dsmc_sim_free(a);
  dsmc_sim_free(b);
}

/* field by field (struct padding need not compare equal) */
static int same_state(const dsmc_state *x, const dsmc_state *y) {
  return x->dim == y->dim && x->particles == y->particles &&
         !memcmp(&x->time, &y->time, (size_t)((const char *)(&x->energy_injected + 1) -
                                              (const char *)&x->time));
}

/* A refused set: message, nothing changed (bytes), twin-identical next step. */
static void refused(const char *what, const double *v, size_t len, const char *expect) {
  const size_t n = 1000, d = 2;
  dsmc_sim *a = test_sim(HARD_2D), *b = test_sim(HARD_2D);
  dsmc_sim_step_collisions(a, 1.0);
  dsmc_sim_step_collisions(b, 1.0);
  double *u0 = malloc(n * d * sizeof *u0), *u1 = malloc(n * d * sizeof *u1), ls0, ls1;
  dsmc_state st0, st1;
  dsmc_sim_velocities_internal(b, u0, n * d, &ls0);
  dsmc_sim_state(b, &st0);
  int st = dsmc_sim_set_velocities(b, v, len);
  dsmc_sim_velocities_internal(b, u1, n * d, &ls1);
  dsmc_sim_state(b, &st1);
  int same = !memcmp(u0, u1, n * d * sizeof *u0) && ls0 == ls1 && same_state(&st0, &st1);
  int sa = dsmc_sim_step_collisions(a, 2.0), sb = dsmc_sim_step_collisions(b, 2.0);
  dsmc_state ea, eb;
  dsmc_sim_state(a, &ea);
  dsmc_sim_state(b, &eb);
  dsmc_sim_velocities_internal(a, u0, n * d, &ls0);
  dsmc_sim_velocities_internal(b, u1, n * d, &ls1);
  int twin = sa == 0 && sb == 0 && same_state(&ea, &eb) &&
             !memcmp(u0, u1, n * d * sizeof *u0);
  tap_ok(st < 0 && strstr(dsmc_sim_errmsg(b), expect) && same && twin,
         "set_velocities with %s: status %d, '%s'; sim unchanged (%s), next step as its twin (%s)",
         what, st, dsmc_sim_errmsg(b), same ? "yes" : "no", twin ? "yes" : "no");
  free(u0);
  free(u1);
  dsmc_sim_free(a);
  dsmc_sim_free(b);
}

static void refused_sets(void) {
  const size_t n = 1000, d = 2;
  double *v = malloc(n * d * sizeof *v);
  /* speeds spread over 1e-200 .. 1e200 (the case of the report) */
  for (size_t i = 0; i < n * d; i++) v[i] = (i % 2 ? 1 : -1) * pow(10, -200 + 400.0 * i / (n * d - 1));
  refused("speeds 1e-200 .. 1e200", v, n * d, "outside the range of a double");
  v[17] = NAN;
  refused("a NaN", v, n * d, "value 17 (particle 8, component 1)");
  for (size_t i = 0; i < n * d; i++) v[i] = i % 2 ? 0.25 : -3.0;
  refused("all velocities equal", v, n * d, "all 1000 velocities are equal");
  refused("too few values", v, n * d - 1, "need N x d = 1000 x 2 = 2000");
  /* a bulk flow 1e14 times the thermal speed: the thermal part is rounding */
  for (size_t i = 0; i < n * d; i++) v[i] = 1e14 + (double)(i % 7) * 0.01;
  refused("a thermal speed below the rounding of the bulk", v, n * d, "too small to be resolved");
  /* spread over 1e-100 .. 1e100: <v^2> ~ 1e200 is a double, so it is taken */
  for (size_t i = 0; i < n * d; i++) v[i] = (i % 2 ? 1 : -1) * pow(10, -100 + 200.0 * i / (n * d - 1));
  dsmc_sim *sim = test_sim(HARD_2D);
  int st = dsmc_sim_set_velocities(sim, v, n * d);
  dsmc_state s;
  dsmc_sim_state(sim, &s);
  /* the total momentum is removed: T from the values less their mean */
  double mean[2] = {0, 0}, v2 = 0;
  for (size_t i = 0; i < n * d; i++) mean[i % d] += v[i] / (double)n;
  for (size_t i = 0; i < n * d; i++) v2 += (v[i] - mean[i % d]) * (v[i] - mean[i % d]);
  int s2 = dsmc_sim_step_collisions(sim, 1.0);
  tap_ok(st == 0 && rel(s.temperature, v2 / (double)n / (double)d) < 1e-6 && s2 == 0,
         "speeds 1e-100 .. 1e100 are accepted: T = %.6g (<v^2>/d = %.6g), and it steps",
         s.temperature, v2 / (double)n / (double)d);
  dsmc_sim_free(sim);
  free(v);
}

int main(void) {
  without_run();
  kernel_info();
  round_trip();
  refused_sets();
  return tap_done();
}
