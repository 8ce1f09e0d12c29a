/* host: a program that embeds libdsmc without a scene file.
 *
 * It builds a scene key by key (free cooling of 3D Maxwell molecules),
 * creates a sim, advances it one collision per particle at a time, copies
 * the observables into its own memory, and compares the cooling with the
 * exact law for Maxwell molecules (doc/theory.md):
 *     d<v^2>/dt = -lambda_2 N/(N-1) <v^2>,   lambda_2 = 2 p q beta_(sigma+2).
 * Every call's status is checked; on failure the program prints
 * dsmc_strerror() and the object's message and exits with status 1.
 *
 *   host [SECTION.KEY=VALUE ...]     e.g. host system.particles=5000 kernel.alpha=0.9
 *
 * Output: one row per collision per particle, then a line
 *     decay rate: measured X, exact Y, relative error Z
 * and exit status 0 if |Z| < 0.02 and <c^2> = d/2, 1 otherwise.
 *
 * Plugins are found on $DSMC_PLUGIN_PATH, then in the installed plugin
 * directory (this program does not preload any).  Uninstalled:
 *     DSMC_PLUGIN_PATH=$builddir/plugins ./examples/host */
#include <dsmc.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>

/* Each helper prints what went wrong and returns nonzero. */
static int scene_failed(int st, const dsmc_scene *sc, const char *what) {
  if (st == 0) return 0;
  fprintf(stderr, "host: %s: %s: %s\n", what, dsmc_strerror(st), dsmc_scene_errmsg(sc));
  return 1;
}

static int sim_failed(int st, const dsmc_sim *sim, const char *what) {
  if (st == 0) return 0;
  fprintf(stderr, "host: %s: %s: %s\n", what, dsmc_strerror(st), dsmc_sim_errmsg(sim));
  return 1;
}

int main(int argc, char **argv) {
  if (dsmc_version_check() != 0) {
    fprintf(stderr, "host: compiled against libdsmc %s, running with %s\n", DSMC_VERSION_STRING,
            dsmc_version_string());
    return 1;
  }

  /* ---- the scene, key by key: the same keys as in a file (doc/scene.md) ---- */
  static const char *const keys[][3] = {
      {"system", "dim", "3"},
      {"system", "particles", "20000"},
      {"system", "seed", "7"},
      {"kernel maxwell", "alpha", "0.5"},
      {"kernel maxwell", "sigma", "0"},
      {"run", "collisions", "10"}, /* needed by validation; this host steps by itself */
  };
  const int steps = 10; /* collisions per particle, one per row */
  dsmc_scene *sc = NULL;
  dsmc_sim *sim = NULL;
  double *c = NULL;
  int status = 1;

  int st = dsmc_scene_new(&sc);
  if (st) {
    fprintf(stderr, "host: dsmc_scene_new: %s\n", dsmc_strerror(st));
    return 1;
  }
  for (size_t k = 0; k < sizeof keys / sizeof keys[0]; k++)
    if (scene_failed(dsmc_scene_set(sc, keys[k][0], keys[k][1], keys[k][2]), sc,
                     "dsmc_scene_set"))
      goto done;
  /* command-line overrides, as the dsmc driver takes them */
  for (int k = 1; k < argc; k++)
    if (scene_failed(dsmc_scene_set_override(sc, argv[k]), sc, argv[k])) goto done;
  if (scene_failed(dsmc_scene_validate(sc), sc, "dsmc_scene_validate")) goto done;

  /* read the model back from the scene: it may have been overridden */
  double alpha, sigma;
  if (scene_failed(dsmc_scene_plugin_param(sc, "kernel", 0, "alpha", &alpha), sc, "alpha") ||
      scene_failed(dsmc_scene_plugin_param(sc, "kernel", 0, "sigma", &sigma), sc, "sigma"))
    goto done;

  /* ---- the sim; on failure the message is in the scene ---- */
  st = dsmc_sim_create(sc, &sim);
  if (scene_failed(st, sc, "dsmc_sim_create")) goto done;
  dsmc_scene_free(sc); /* the sim keeps what it needs */
  sc = NULL;

  dsmc_state s0;
  if (sim_failed(dsmc_sim_state(sim, &s0), sim, "dsmc_sim_state")) goto done;
  const int d = s0.dim;
  const size_t n = s0.particles;
  double lambda2;
  st = dsmc_theory_lambda2(d, sigma, alpha, &lambda2);
  if (st) {
    fprintf(stderr, "host: dsmc_theory_lambda2: %s\n", dsmc_strerror(st));
    goto done;
  }
  const double exact_rate = lambda2 * (double)n / (double)(n - 1); /* of <v^2> */

  c = malloc(n * (size_t)d * sizeof *c);
  if (!c) {
    fprintf(stderr, "host: out of memory\n");
    goto done;
  }

  printf("# d = %d, N = %zu, Maxwell molecules sigma = %g, alpha = %g, lambda_2 = %.6g\n", d, n,
         sigma, alpha, lambda2);
  printf("# collisions\tt\tT\ta2\t<c^1>\t<c^4>\t<c^2> (host)\n");
  const double s[2] = {1, 4};
  for (int step = 0; step <= steps; step++) {
    if (step > 0 && sim_failed(dsmc_sim_step_collisions(sim, 1.0), sim, "dsmc_sim_step_collisions"))
      goto done;
    dsmc_state now;
    double a2, m[2];
    if (sim_failed(dsmc_sim_state(sim, &now), sim, "dsmc_sim_state") ||
        sim_failed(dsmc_sim_a2(sim, &a2), sim, "dsmc_sim_a2") ||
        sim_failed(dsmc_sim_moments(sim, s, 2, m), sim, "dsmc_sim_moments") ||
        sim_failed(dsmc_sim_velocities(sim, c, n * (size_t)d), sim, "dsmc_sim_velocities"))
      goto done;
    /* the scaled velocities are in our memory now: <c^2> = d/2 by definition */
    double c2 = 0;
    for (size_t i = 0; i < n * (size_t)d; i++) c2 += c[i] * c[i];
    c2 /= (double)n;
    printf("%.4f\t%.6g\t%.6g\t%.5f\t%.6f\t%.6f\t%.9f\n", now.collisions, now.time,
           now.temperature, a2, m[0], m[1], c2);
    if (!(fabs(c2 - 0.5 * d) < 1e-9 * d)) {
      fprintf(stderr, "host: <c^2> = %.12g, expected d/2 = %g\n", c2, 0.5 * d);
      goto done;
    }
    if (step == steps) {
      /* T = <v^2>/d decays like <v^2>: ln T(t) - ln T(0) = -rate t */
      double rate = -(log(now.temperature) - log(s0.temperature)) / now.time;
      /* relative to the exact rate (absolute when it is 0, alpha = 1) */
      double rel = (rate - exact_rate) / (exact_rate > 0 ? exact_rate : 1);
      printf("decay rate: measured %.6g, exact %.6g, relative error %.4f\n", rate, exact_rate,
             rel);
      if (!(fabs(rel) < 0.02)) {
        fprintf(stderr, "host: decay rate off by more than 2%%\n");
        goto done;
      }
    }
  }
  status = 0;

done:
  free(c);
  dsmc_sim_free(sim); /* both accept NULL */
  dsmc_scene_free(sc);
  return status;
}
