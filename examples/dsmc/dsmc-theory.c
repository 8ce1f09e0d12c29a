/* `dsmc theory SCENE`: the seed's predictions for a scene, beside the list of
 * those that do not apply and why.  Everything is computed by the theory
 * module (libdsmc/dsmc-theory.h, doc/theory.md); this file only reads the
 * scene and prints.
 *
 * Moments that the tail formulas need (<<g^(nu+2)>>, <c^(theta+1)>,
 * Gamma(theta)) are only known from a run; here they are replaced by their
 * Maxwellian values, and labelled so.  For a comparison with a simulation,
 * use the measured values (dsmc_sim_pair_moments, dsmc_sim_moments). */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "dsmc-theory-cmd.h"

typedef struct model {
  int d;
  const char *kernel;
  double alpha, nu, sigma;
} model;

/* The theory module's Maxwellian <c^k> and <<g^k>> (NaN where they diverge). */
static double maxwell_c_moment(int d, double k) {
  double m;
  return dsmc_theory_maxwell_c_moment(d, k, &m) ? NAN : m;
}
static double maxwell_g_moment(int d, double k) {
  double m;
  return dsmc_theory_maxwell_g_moment(d, k, &m) ? NAN : m;
}

static int param(const dsmc_scene *sc, const char *kind, size_t i, const char *key, double def,
                 double *x) {
  if (dsmc_scene_plugin_param(sc, kind, i, key, x) || isnan(*x)) *x = def;
  return 0;
}

/* d, alpha and the kernel's law as the kernel itself states it. */
static int read_model(const dsmc_scene *sc, model *m, FILE *out) {
  dsmc_model info;
  int st = dsmc_scene_kernel_info(sc, &info);
  if (st) {
    fprintf(out, "theory: the scene's kernel does not give its law: %s\n", dsmc_strerror(st));
    return st;
  }
  m->d = info.dim;
  m->kernel = info.kernel;
  m->alpha = info.alpha;
  m->nu = info.nu;
  m->sigma = info.sigma;
  if (dsmc_theory_check_model(m->d, m->sigma, m->alpha)) {
    fprintf(out, "theory: d = %d, sigma = %g, alpha = %g is outside the model (sigma > -1)\n",
            m->d, m->sigma, m->alpha);
    return DSMC_EINVAL;
  }
  return 0;
}

/* 1 when the scene's kernel brings its own collide (the library's run cost
 * says so of a sim): its collision rule is its own, not the constant-alpha
 * rule the theory is about.  Asked of a 16-particle copy of the scene. */
static int own_collide(const dsmc_scene *sc) {
  char *text = NULL;
  dsmc_scene *copy = NULL;
  dsmc_sim *sim = NULL;
  dsmc_run_cost c;
  int own = 0;
  if (dsmc_scene_format(sc, &text) || dsmc_scene_new(&copy) ||
      dsmc_scene_load_string(copy, text, "scene") ||
      dsmc_scene_set_override(copy, "system.particles=16"))
    goto done;
  if (!dsmc_scene_get(copy, "run", "collisions") && !dsmc_scene_get(copy, "run", "duration") &&
      dsmc_scene_set_override(copy, "run.collisions=1"))
    goto done;
  if (!dsmc_sim_create(copy, &sim) && !dsmc_sim_run_cost(sim, &c))
    own = c.pair_selection == DSMC_LOOP_KERNEL;
done:
  dsmc_sim_free(sim);
  dsmc_scene_free(copy);
  free(text);
  return own;
}

static void print_root(FILE *out, const char *what, int st, const dsmc_theory_root *r,
                       const char *law) {
  if (st) {
    fprintf(out, "  %s: no power law: %s\n", what, dsmc_theory_root_reason(r->why));
    return;
  }
  fprintf(out, "  %s: s* = %.10g, %s ~ c^-%.10g   [seed Eq. TE; |G(s*)| = %.1e]\n", what, r->s,
          law, r->a, fabs(r->residual));
}

/* The stretched terms beta_j c^(b_j) of sigma < 1 and chi with where it
 * comes from; theta is NaN for WN. */
static void print_subleading(FILE *out, const model *m, const dsmc_theory_tail *t, double theta) {
  int wn = isnan(theta);
  double bj[8], betaj[8], chi;
  size_t n = 0;
  if (wn) dsmc_theory_terms_wn(t, m->d, m->sigma, m->alpha, 8, bj, betaj, &n, &chi);
  else dsmc_theory_terms_nf(t, m->d, m->sigma, m->alpha, theta, 8, bj, betaj, &n, &chi);
  if (t->beta_prime_zero) fprintf(out, "  beta' = 0\n");
  for (size_t j = 0; j < n && j < 8; j++)
    fprintf(out, "  %s = %.6g at b%s = %.10g   [repeated grazing gains, doc/theory.md]\n",
            j ? "beta_j" : "beta'", betaj[j], j ? "_j" : "'", bj[j]);
  if (n > 8) fprintf(out, "  ... %zu stretched terms in all\n", n);
  if (t->regime == DSMC_THEORY_SIGMA_1 && wn && m->d > 1)
    fprintf(out, "  chi = %.10g   [large-c analysis, doc/theory.md; favoured by DSMC, "
            "doc/results.md]\n  chi = %.10g is the seed's Eq. chi (q-term of the other sign)\n",
            t->chi, t->chi_seed);
  else if (t->regime == DSMC_THEORY_SIGMA_BELOW_1)
    fprintf(out, "  chi = %.10g   [large-c analysis, doc/theory.md; the seed prints chi = 0 for "
            "sigma < 1]\n", t->chi);
  else
    fprintf(out, "  chi = %.10g   [%s; the large-c analysis agrees]\n", t->chi,
            t->regime == DSMC_THEORY_SIGMA_1 ? "seed Eq. chi" : "seed, sigma > 1");
}

static void print_tail(FILE *out, const model *m, const dsmc_theory_tail *t, int st,
                       const char *moments, double theta) {
  if (st == DSMC_ERANGE && m->alpha == 1.0) {
    fprintf(out, "  elastic collisions: the steady state is Maxwellian; no tail predictions\n");
    return;
  }
  if (st) return;
  fprintf(out, "  ln f(c) ~ -beta c^b + beta' c^b' + chi ln c   [seed Eq. f-asympt]\n");
  fprintf(out, "  b = %.10g\n", t->b);
  fprintf(out, "  beta b = %.6g, beta = %.6g   [seed Eq. beta%s; %s]\n", t->beta_b, t->beta,
          t->regime == DSMC_THEORY_SIGMA_1 ? "" : " extended to sigma != 1 (doc/theory.md)",
          moments);
  print_subleading(out, m, t, theta);
}

/* Hard spheres: the first Sonine approximation of a2 (van Noije and Ernst). */
static void sonine_a2(FILE *out, const model *m, int wn) {
  double a2;
  int st = wn ? dsmc_theory_sonine_a2_wn(m->d, m->alpha, &a2)
              : dsmc_theory_sonine_a2_cooling(m->d, m->alpha, &a2);
  if (st) fprintf(out, "  Sonine a2: not defined (d = 1, alpha = 1: elastic rods select no state)\n");
  else fprintf(out, "  a2 = %.6g   [first Sonine approximation, van Noije and Ernst 1998; "
               "doc/theory.md]\n", a2);
}

static void maxwell_moments(FILE *out, const model *m, int wn) {
  dsmc_theory_maxwell mx;
  if (m->nu == 1.0 && m->sigma == 1.0) {
    sonine_a2(out, m, wn);
    return;
  }
  if (m->nu != 0.0) {
    fprintf(out, "  exact <c^4>: does not apply (nu = %g; the moment equations close only for nu = 0)\n",
            m->nu);
    return;
  }
  if (dsmc_theory_maxwell_moments(m->d, m->sigma, m->alpha, &mx)) {
    fprintf(out, "  exact <c^4>: not defined (d = 1, alpha = 1: collisions change nothing)\n");
    return;
  }
  if (wn) fprintf(out, "  exact <c^4>/<c^2>^2 = %.10g, a2 = %.10g   [Maxwell moment equations]\n",
                  mx.R_wn, mx.a2_wn);
  else if (mx.hcs_finite)
    fprintf(out, "  exact <c^4>/<c^2>^2 = %.10g, a2 = %.10g   [Maxwell moment equations]\n",
            mx.R_hcs, mx.a2_hcs);
  else fprintf(out, "  exact <c^4>: infinite (A - 2 lambda_2 <= 0): the cooling state has a fat tail\n");
}

/* Haff's law of free cooling, from the Maxwellian pair moments (the
 * scaling state's differ by a percent or so: the measured ones make it exact). */
static void haff(FILE *out, const model *m) {
  dsmc_theory_cooling h;
  double g = maxwell_g_moment(m->d, m->nu + 2), gnu = maxwell_g_moment(m->d, m->nu);
  if (dsmc_theory_haff(m->d, m->sigma, m->alpha, m->nu, g, gnu, 0.5, &h)) return;
  if (m->nu == 0.0)
    fprintf(out, "  cooling: T(t) = T(0) exp(-lambda_2 t), -d ln T/dt = %.10g   [exact for "
                 "Maxwell kernels; N/(N-1) at finite N]\n",
            h.rate0);
  else
    fprintf(out, "  cooling (Haff's law): T(t) = T(0) (1 + t/t0)^-%.6g, t0 = %.6g%s   "
                 "[Maxwellian <<g^(nu+2)>> = %.6g at T(0) = 0.5; use the measured value]\n",
            h.exponent, h.t0, m->nu < 0 ? " (< 0: T reaches 0 at t = -t0)" : "", g);
  fprintf(out, "  -d ln T / d(collisions per particle) = %.6g   [%s]\n", h.per_collision,
          m->nu == 0.0 ? "Maxwellian <<g^0>> = 1: exact" : "Maxwellian pair moments");
}

/* The white-noise steady temperature T(D). */
static void wn_temperature(FILE *out, const model *m, double D) {
  double T, g = m->nu == 0.0 ? m->d : maxwell_g_moment(m->d, m->nu + 2);
  int st = dsmc_theory_wn_temperature(m->d, m->sigma, m->alpha, m->nu, D, g, &T);
  if (st == DSMC_ERANGE)
    fprintf(out, "  steady temperature: none (%s)\n",
            m->alpha == 1.0 ? "alpha = 1: no loss to balance the noise"
                            : "nu <= -2: the loss does not grow with T");
  else if (st) return;
  else if (m->nu == 0.0)
    fprintf(out, "  steady T = 2 D / lambda_2 = %.10g (D = %g)   [exact for Maxwell kernels; "
                 "(1 - 1/N)^2 times that at finite N]\n", T, D);
  else
    fprintf(out, "  steady T = (4 d D / (lambda_2 <<g^(nu+2)>>))^(2/(nu+2)) / 2 = %.6g (D = %g)   "
                 "[Maxwellian estimate <<g^(nu+2)>> = %.6g; the measured value makes it exact]\n",
            T, D, g);
}

/* White noise of strength D. */
static void predict_wn(FILE *out, const model *m, double D) {
  double b;
  dsmc_theory_stability c;
  dsmc_theory_b_wn(m->nu, &b);
  dsmc_theory_classify(b, &c);
  fprintf(out, "  b_WN = 1 + nu/2 = %.10g: %s   [seed Eq. v0]\n", b,
          c == DSMC_THEORY_STABLE ? "stable" : c == DSMC_THEORY_MARGINAL ? "marginal" : "unstable");
  if (c == DSMC_THEORY_STABLE) {
    dsmc_theory_tail t;
    double g = maxwell_g_moment(m->d, m->nu + 2);
    char note[128];
    snprintf(note, sizeof note, "Maxwellian <<g^(nu+2)>> = %.6g; use the measured value", g);
    print_tail(out, m, &t, dsmc_theory_tail_wn(m->d, m->sigma, m->alpha, m->nu, g, &t), note,
               NAN);
    fprintf(out, "  power law: does not apply (b > 0)\n");
  } else if (c == DSMC_THEORY_MARGINAL) {
    dsmc_theory_root r;
    int st = dsmc_theory_root_wn(m->d, m->sigma, m->alpha, &r);
    print_root(out, "power law", st, &r, "f(c)");
    fprintf(out, "  stretched exponential: does not apply (b = 0)\n");
  } else {
    fprintf(out, "  no steady state: the scaled distribution does not converge (b < 0)\n");
  }
  maxwell_moments(out, m, 1);
  wn_temperature(out, m, D);
}

/* Negative friction with exponent theta (theta = 1: the Gaussian thermostat,
 * the scaling state of free cooling). */
static void predict_nf(FILE *out, const model *m, double theta) {
  double b;
  dsmc_theory_stability c;
  dsmc_theory_b_nf(m->nu, theta, &b);
  dsmc_theory_classify(b, &c);
  fprintf(out, "  b_NF = 1 + nu - theta = %.10g (theta = %g): %s   [seed Eq. v0]\n", b, theta,
          c == DSMC_THEORY_STABLE ? "stable" : c == DSMC_THEORY_MARGINAL ? "marginal" : "unstable");
  if (c == DSMC_THEORY_STABLE) {
    dsmc_theory_tail t;
    double g = maxwell_g_moment(m->d, m->nu + 2), cm = maxwell_c_moment(m->d, theta + 1);
    char note[160];
    snprintf(note, sizeof note,
             "Maxwellian <<g^(nu+2)>> = %.6g, <c^(theta+1)> = %.6g; use measured values", g, cm);
    print_tail(out, m, &t,
               dsmc_theory_tail_nf(m->d, m->sigma, m->alpha, m->nu, theta, g, cm, &t), note,
               theta);
    fprintf(out, "  power law: does not apply (b > 0)\n");
  } else if (c == DSMC_THEORY_MARGINAL) {
    /* Gamma(1) = 1 exactly; otherwise only a run knows it */
    double gam = theta == 1.0 ? 1.0
                              : maxwell_g_moment(m->d, theta + 1) / (2 * maxwell_c_moment(m->d, theta + 1));
    dsmc_theory_root r;
    int st = dsmc_theory_root_nf(m->d, m->sigma, m->alpha, theta, gam, &r);
    if (theta != 1.0)
      fprintf(out, "  Gamma(theta) = %.6g (Maxwellian estimate; measure <<g^(theta+1)>>/(2<c^(theta+1)>))\n", gam);
    print_root(out, "power law", st, &r, "f(c)");
    fprintf(out, "  stretched exponential: does not apply (b = 0)\n");
  } else {
    fprintf(out, "  no steady state: the scaled distribution does not converge (b < 0)\n");
  }
  if (theta == 1.0) maxwell_moments(out, m, 0);
  else fprintf(out, "  exact <c^4>: does not apply (known for WN and theta = 1 only)\n");
}

static void predict_source(FILE *out, const model *m) {
  dsmc_theory_root r;
  int st = dsmc_theory_root_source(m->d, m->sigma, m->alpha, m->nu, &r);
  if (st) fprintf(out, "  cascade tail: none: %s\n", dsmc_theory_root_reason(r.why));
  else fprintf(out, "  cascade tail h(c) ~ c^-%.10g between bulk and source (lambda_s* = 0, s* = %.10g)\n",
               r.a, r.s);
  fprintf(out, "  stability exponent, stretched exponential, exact <c^4>: do not apply\n");
}

int dsmc_theory_command(const dsmc_scene *sc, FILE *out) {
  model m;
  if (!sc || !out) return DSMC_EINVAL;
  int st = read_model(sc, &m, out);
  if (st) return st;
  double p = 0.5 * (1 + m.alpha), q = 0.5 * (1 - m.alpha), l2, l4;
  fprintf(out, "model: d = %d, kernel '%s': nu = %g, sigma = %g, alpha = %g (p = %g, q = %g)\n",
          m.d, m.kernel, m.nu, m.sigma, m.alpha, p, q);
  if (own_collide(sc)) {
    fprintf(out, "no predictions for a kernel with its own collision rule: kernel '%s' brings "
                 "its own collide, and the theory is for the constant-alpha rule at rate "
                 "g^nu |g_hat.n|^sigma\n", m.kernel);
    return 0;
  }
  if ((st = dsmc_theory_lambda2(m.d, m.sigma, m.alpha, &l2)) ||
      (st = dsmc_theory_lambda(m.d, m.sigma, m.alpha, 4, &l4))) {
    fprintf(out, "theory: lambda_s failed: %s\n", dsmc_strerror(st));
    return st;
  }
  fprintf(out, "  lambda_2 = 2 p q beta_(sigma+2) = %.10g (energy loss rate), lambda_4 = %.10g\n", l2,
          l4);

  size_t nf = dsmc_scene_plugin_count(sc, "forcing");
  if (nf == 0) {
    fprintf(out, "no forcing: free cooling; its scaling state is that of the Gaussian thermostat\n");
    predict_nf(out, &m, 1.0);
    haff(out, &m);
    return 0;
  }
  if (nf > 1)
    fprintf(out, "note: %zu forcings; the seed's predictions are for one forcing at a time, "
                 "each is shown alone\n", nf);
  for (size_t i = 0; i < nf; i++) {
    const char *name = dsmc_scene_plugin_name(sc, "forcing", i);
    if (!strcmp(name, "wn")) {
      double D;
      param(sc, "forcing", i, "D", NAN, &D);
      fprintf(out, "forcing 'wn' (white noise):\n");
      predict_wn(out, &m, D);
    } else if (!strcmp(name, "nf")) {
      double theta;
      param(sc, "forcing", i, "theta", 1.0, &theta);
      fprintf(out, "forcing 'nf' (negative friction):\n");
      predict_nf(out, &m, theta);
    } else if (!strcmp(name, "gaussian")) {
      fprintf(out, "forcing 'gaussian' (Gaussian thermostat = NF with theta = 1, the cooling state):\n");
      predict_nf(out, &m, 1.0);
    } else if (!strcmp(name, "source")) {
      fprintf(out, "forcing 'source' (energy source at high speed):\n");
      predict_source(out, &m);
    } else {
      fprintf(out, "forcing '%s': not one the seed treats; no predictions\n", name);
    }
  }
  return 0;
}

/* The seed's prediction for the monitor to be read against: b of the first
 * forcing (Eq. v0), as one line. */
int dsmc_theory_stability_line(const dsmc_scene *sc, char *buf, size_t len) {
  model m;
  FILE *sink = fopen("/dev/null", "w");
  int st = sink ? read_model(sc, &m, sink) : DSMC_EIO;
  if (sink) fclose(sink);
  if (st) return st;
  if (own_collide(sc)) {
    snprintf(buf, len, "kernel '%s' has its own collision rule: no prediction", m.kernel);
    return 0;
  }
  const char *name = dsmc_scene_plugin_name(sc, "forcing", 0);
  double b, theta = 1;
  const char *which = "b_NF = 1 + nu - theta";
  if (!name) {
    snprintf(buf, len, "free cooling: no steady state; the scaled state is the Gaussian "
             "thermostat's (b_NF = nu = %g)", m.nu);
    return 0;
  }
  if (!strcmp(name, "wn")) {
    dsmc_theory_b_wn(m.nu, &b);
    which = "b_WN = 1 + nu/2";
  } else if (!strcmp(name, "nf") || !strcmp(name, "gaussian")) {
    if (!strcmp(name, "nf")) param(sc, "forcing", 0, "theta", 1.0, &theta);
    dsmc_theory_b_nf(m.nu, theta, &b);
  } else {
    snprintf(buf, len, "forcing '%s': the seed gives no stability exponent", name);
    return 0;
  }
  dsmc_theory_stability c;
  dsmc_theory_classify(b, &c);
  snprintf(buf, len, "%s = %g: %s [seed Eq. v0]", which, b,
           c == DSMC_THEORY_STABLE     ? "stable, a steady state is expected"
           : c == DSMC_THEORY_MARGINAL ? "marginal, v0 drifts at a constant rate per collision"
                                       : "unstable, no steady state (runaway)");
  return 0;
}
