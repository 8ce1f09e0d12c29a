/* Determinism and robustness.
 * - Same scene, same seed, same build: dsmc_sim_run writes byte-identical
 *   files into two folders; another seed gives different files.
 * - N = 2 and N = 3 (hard, maxwell; d = 1, 2, 3; alpha = 0, 0.5, 1) run
 *   without crash or NaN (N = 2, d = 1, alpha = 0 stops dead at the first
 *   collision: a clear DSMC_ENUMERIC is expected there).
 * - alpha = 0 free cooling of hard spheres (d = 3, N = 1000) over 1e4
 *   collisions per particle: the physical v0 underflows any double (ln v0
 *   ~ -1e3), but log_v0 stays finite, nothing is NaN, and the internal
 *   scale stays O(1): the scaled velocities have <c^2> = d/2. */
#include <dsmc.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "tap.h"
#include "testutil.h"

static char *slurp(const char *path, size_t *len) {
  FILE *fp = fopen(path, "rb");
  if (!fp) return NULL;
  fseek(fp, 0, SEEK_END);
  long n = ftell(fp);
  rewind(fp);
  char *buf = malloc((size_t)n + 1);
  *len = fread(buf, 1, (size_t)n, fp);
  buf[*len] = 0;
  fclose(fp);
  return buf;
}

static int run_into(const char *scene, const char *dir) {
  dsmc_sim *sim = test_sim(scene);
  int st = dsmc_sim_run(sim, dir, NULL, NULL);
  if (st) tap_diag("run failed: %s", dsmc_sim_errmsg(sim));
  dsmc_sim_free(sim);
  return st;
}

/* 1 if the two files exist and are byte-identical */
static int same_file(const char *a, const char *b, size_t *len) {
  size_t la, lb;
  char *x = slurp(a, &la), *y = slurp(b, &lb);
  int same = x && y && la == lb && memcmp(x, y, la) == 0;
  *len = la;
  free(x);
  free(y);
  return same;
}

static int finite_state(dsmc_sim *sim, dsmc_state *st) {
  dsmc_sim_state(sim, st);
  return isfinite(st->log_v0) && !isnan(st->temperature) && !isnan(st->time) &&
         !isnan(st->collisions) && !isnan(st->energy_lost);
}

int main(void) {
  char base[] = "/tmp/dsmc-test-det-XXXXXX";
  if (!mkdtemp(base)) {
    printf("Bail out! mkdtemp\n");
    return 1;
  }
  char d1[4200], d2[4200], d3[4200];
  snprintf(d1, sizeof d1, "%s/a", base);
  snprintf(d2, sizeof d2, "%s/b", base);
  snprintf(d3, sizeof d3, "%s/c", base);
  const char *fmt =
      "[system]\ndim = 2\nparticles = 3000\nseed = %d\n[kernel hard]\nalpha = 0.7\n"
      "[run]\ncollisions = 6\n[observe]\nevery = 0.5\na2 = yes\nmoments = 1 3 -1.5\n"
      "pair_moments = 1 2\npairs = 5000\nhistogram = yes\nhist_from = 2\n";
  char s1[1024], s2[1024];
  snprintf(s1, sizeof s1, fmt, 42);
  snprintf(s2, sizeof s2, fmt, 43);
  int st = run_into(s1, d1) | run_into(s1, d2) | run_into(s2, d3);
  tap_ok(st == 0, "three runs of the scene succeed");
  const char *files[] = {"timeseries.tsv", "histogram.tsv"};
  for (int f = 0; f < 2; f++) {
    char a[4300], b[4300], c[4300];
    snprintf(a, sizeof a, "%s/%s", d1, files[f]);
    snprintf(b, sizeof b, "%s/%s", d2, files[f]);
    snprintf(c, sizeof c, "%s/%s", d3, files[f]);
    size_t la, lc;
    int same = same_file(a, b, &la);
    tap_ok(same && la > 100, "same seed: %s byte-identical (%zu bytes)", files[f], la);
    tap_ok(!same_file(a, c, &lc) && lc > 100, "another seed: %s differs", files[f]);
  }
  /* no temporary files are left behind */
  {
    char p[4300];
    snprintf(p, sizeof p, "%s/.timeseries.tsv.tmp%ld", d1, (long)getpid());
    struct stat sb;
    tap_ok(stat(p, &sb) != 0, "no temporary file left in the output folder");
  }
  test_rm_run(d1);
  test_rm_run(d2);
  test_rm_run(d3);
  rmdir(base);

  /* the same sim stepped in different chunks: collisions and observables are
   * a function of the seed only when the step sequence is the same; check
   * that two identical step sequences agree exactly */
  {
    const char *sc = "[system]\ndim = 3\nparticles = 500\nseed = 9\n[kernel maxwell]\nsigma = 0.5\n"
                     "alpha = 0.4\n[run]\nduration = 1\n";
    dsmc_sim *a = test_sim(sc), *b = test_sim(sc);
    for (int k = 0; k < 50; k++) {
      dsmc_sim_step(a, 0.37);
      dsmc_sim_step(b, 0.37);
    }
    dsmc_state sa, sb;
    dsmc_sim_state(a, &sa);
    dsmc_sim_state(b, &sb);
    double *va = malloc(500 * 3 * sizeof *va), *vb = malloc(500 * 3 * sizeof *vb);
    dsmc_sim_scaled_velocities(a, va, 1500);
    dsmc_sim_scaled_velocities(b, vb, 1500);
    tap_ok(memcmp(va, vb, 1500 * sizeof *va) == 0 && sa.log_v0 == sb.log_v0 &&
               sa.accepted == sb.accepted,
           "two sims from one scene give bit-identical velocities (%.0f collisions)", sa.accepted);
    free(va);
    free(vb);
    dsmc_sim_free(a);
    dsmc_sim_free(b);
  }

  /* N = 2 and N = 3 */
  {
    const char *kernels[] = {"hard", "maxwell"};
    const double alphas[] = {0, 0.5, 1};
    int bad = 0, total = 0;
    char detail[256] = "";
    for (int n = 2; n <= 3; n++)
      for (int d = 1; d <= 3; d++)
        for (int k = 0; k < 2; k++)
          for (int a = 0; a < 3; a++) {
            char sc[512];
            snprintf(sc, sizeof sc,
                     "[system]\ndim = %d\nparticles = %d\nseed = %d\n[kernel %s]\nalpha = %g\n"
                     "[run]\ncollisions = 1\n",
                     d, n, 5 + a, kernels[k], alphas[a]);
            dsmc_sim *sim = test_sim(sc);
            int s1 = dsmc_sim_step_collisions(sim, 200);
            int s2 = dsmc_sim_step(sim, 3.0);
            dsmc_state st;
            double c[9], a2;
            int fin = finite_state(sim, &st);
            int s3 = dsmc_sim_scaled_velocities(sim, c, sizeof c / sizeof c[0]);
            int s4 = dsmc_sim_a2(sim, &a2);
            for (int i = 0; i < n * d; i++) fin = fin && isfinite(c[i]);
            int ok = s1 == 0 && s2 == 0 && s3 == 0 && s4 == 0 && fin && isfinite(a2) &&
                     st.collisions >= 200;
            /* N = 2, d = 1, alpha = 0: the first collision brings both particles
             * to rest (v1' = v2' = (v1+v2)/2 = 0).  The right outcome is a clear
             * DSMC_ENUMERIC ("stopped"), not NaN. */
            if (n == 2 && d == 1 && alphas[a] == 0)
              ok = s1 == DSMC_ENUMERIC && strstr(dsmc_sim_errmsg(sim), "stopped") &&
                   !isnan(st.log_v0) && !isnan(st.temperature) && st.collisions >= 1;
            total++;
            if (!ok) {
              bad++;
              snprintf(detail, sizeof detail, "N=%d d=%d %s alpha=%g: status %d/%d, %s", n, d,
                       kernels[k], alphas[a], s1, s2, dsmc_sim_errmsg(sim));
              tap_diag("%s", detail);
            }
            dsmc_sim_free(sim);
          }
    tap_ok(bad == 0, "N = 2 and 3, d = 1..3, hard and maxwell, alpha 0/0.5/1: %d of %d runs "
                     "finite %s",
           total - bad, total, detail);
  }

  /* alpha = 0, 1e4 collisions per particle: the underflow trap */
  {
    dsmc_sim *sim = test_sim("[system]\ndim = 3\nparticles = 1000\nseed = 3\n[kernel hard]\n"
                             "alpha = 0\n[run]\ncollisions = 1\n");
    int st = 0;
    for (int k = 0; k < 100 && !st; k++) st = dsmc_sim_step_collisions(sim, 100);
    if (st) tap_diag("step failed: status %d: %s", st, dsmc_sim_errmsg(sim));
    dsmc_state s;
    int fin = finite_state(sim, &s);
    double *c = malloc(3000 * sizeof *c), c2 = 0, cmax = 0, mom[3] = {0, 0, 0};
    dsmc_sim_scaled_velocities(sim, c, 3000);
    int allfin = 1;
    for (int i = 0; i < 1000; i++) {
      double x = 0;
      for (int k = 0; k < 3; k++) {
        x += c[3 * i + k] * c[3 * i + k];
        mom[k] += c[3 * i + k];
        allfin = allfin && isfinite(c[3 * i + k]);
      }
      c2 += x / 1000;
      cmax = fmax(cmax, sqrt(x));
    }
    double pnorm = sqrt(mom[0] * mom[0] + mom[1] * mom[1] + mom[2] * mom[2]) / 1000;
    tap_ok(st == 0 && fin && s.collisions >= 1e4 - 0.5 && s.log_v0 < -300,
           "alpha=0 hard d=3 N=1000 after %.0f collisions per particle: log_v0 = %.1f finite "
           "(v0 = %g, T = %g), log_time = %.2f",
           s.collisions, s.log_v0, exp(s.log_v0), s.temperature, s.log_time);
    tap_ok(isfinite(s.log_time) && s.log_time > 0, "log_time finite: %.3f", s.log_time);
    tap_ok(allfin && fabs(c2 - 1.5) < 1e-12 && cmax < 20 && pnorm < 1e-12,
           "internal scale O(1): <c^2> = %.15f (want 1.5), max |c| = %.2f, |<c>| = %.2g", c2, cmax,
           pnorm);
    double a2;
    dsmc_sim_a2(sim, &a2);
    tap_ok(isfinite(a2) && a2 > -0.5 && a2 < 2, "a2 = %.4f finite and moderate", a2);
    free(c);
    dsmc_sim_free(sim);
  }
  return tap_done();
}
