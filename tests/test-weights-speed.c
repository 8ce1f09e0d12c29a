/* The speed-biased candidates of the weighted loop (nu > 0) give each pair
 * exactly its rate.  Thinning: a candidate comes at rate beta K n (S / (n -
 * 1) + sum w s / W) (dsmc__wspeed_rate) and is accepted with
 * dsmc__wspeed_accept, so pair {i, j} must be accepted per candidate with
 *   P_ij = n max(w_i, w_j) g_ij^nu / (W (n - 1) rate),
 * the weighted mode's law (rate max(w_i, w_j) beta g^nu / (W (1 - 1/n))).
 * For 7 particles (weights over three decades, one at |v| = 15) and
 * nu = 1, 0.5 and 2 (K = 1, 1, 2), 4e6 candidates each: every pair's count
 * of acceptances within 4.5 binomial standard errors of P_ij x candidates,
 * the chi-square over the 21 pairs below its 0.999 quantile (46.8), and
 * every P_ij <= its proposal share (acceptance <= 1, checked per draw).
 * Then the trees follow changes: after velocities and weights are changed
 * and refreshed (and a particle appended), the trees' totals equal sums
 * from scratch to 1e-12 relative. */
#include <gsl/gsl_rng.h>
#include <math.h>
#include <stdlib.h>

#include "tap.h"
#include "weights/weights.h"

#define NP 7
#define DRAWS 4000000

static const double weights[NP] = {1, 0.5, 0.1, 0.01, 2, 0.3, 0.002};
static const double vel[NP][3] = {{0.3, -0.2, 0.1}, {-1.0, 0.4, 0.2}, {0.1, 2.5, -0.7},
                                  {15, 0, 0},       {0.0, 0.1, -0.6}, {1.2, -1.1, 0.9},
                                  {-4.0, 3.0, 0.5}};

static void fill(dsmc_wstore *s) {
  s->n = NP;
  s->W = 0;
  for (size_t i = 0; i < NP; i++) {
    for (int k = 0; k < 3; k++) s->v[i * 3 + k] = vel[i][k];
    s->w[i] = weights[i];
    s->W += weights[i];
  }
  dsmc__fenwick_build(&s->fw, s->w, s->n);
}

static double g_nu(const dsmc_wstore *s, size_t i, size_t j, double nu) {
  double g2 = 0;
  for (int k = 0; k < 3; k++) {
    double g = s->v[i * 3 + k] - s->v[j * 3 + k];
    g2 += g * g;
  }
  return pow(g2, 0.5 * nu);
}

static void pair_law(gsl_rng *r, double nu) {
  dsmc_wstore s;
  dsmc_wspeed p;
  if (dsmc__wstore_init(&s, 3, 16, 16) || dsmc__wspeed_init(&p, 16, nu)) {
    tap_ok(0, "allocation");
    return;
  }
  fill(&s);
  dsmc__wspeed_build(&p, &s);
  static double count[NP][NP];
  for (size_t i = 0; i < NP; i++)
    for (size_t j = 0; j < NP; j++) count[i][j] = 0;
  int over = 0;
  for (long k = 0; k < DRAWS; k++) {
    size_t i, j;
    if (!dsmc__wspeed_pick(&p, &s, r, &i, &j)) continue;
    double acc = dsmc__wspeed_accept(&p, &s, i, j, g_nu(&s, i, j, nu));
    if (acc > 1 + 1e-12) over++;
    if (dsmc_rng_u01(r) < acc) count[i < j ? i : j][i < j ? j : i]++;
  }
  double rate = dsmc__wspeed_rate(&p, &s), chi2 = 0, worst = 0;
  for (size_t i = 0; i < NP; i++)
    for (size_t j = i + 1; j < NP; j++) {
      double wmax = fmax(weights[i], weights[j]);
      double P = NP * wmax * g_nu(&s, i, j, nu) / (s.W * (NP - 1) * rate);
      double mean = P * DRAWS, sd = sqrt(DRAWS * P * (1 - P));
      double z = (count[i][j] - mean) / sd;
      chi2 += z * z;
      if (fabs(z) > fabs(worst)) worst = z;
    }
  tap_ok(over == 0 && fabs(worst) < 4.5 && chi2 < 46.8,
         "nu = %g (K = %g): 21 pairs accepted at their rates: worst %.2f SE, chi-square %.1f "
         "(21 pairs), %d acceptances above 1",
         nu, p.K, worst, chi2, over);
  dsmc__wspeed_free(&p);
  dsmc__wstore_free(&s);
}

/* The trees after changes refreshed one by one, against sums from scratch. */
static void follows_changes(gsl_rng *r) {
  dsmc_wstore s;
  dsmc_wspeed p;
  if (dsmc__wstore_init(&s, 3, 16, 16) || dsmc__wspeed_init(&p, 16, 1)) return;
  fill(&s);
  dsmc__wspeed_build(&p, &s);
  for (int step = 0; step < 1000; step++) {
    size_t i = dsmc_rng_index(r, s.n);
    for (int k = 0; k < 3; k++) s.v[i * 3 + k] = 3 * (dsmc_rng_u01(r) - 0.5);
    double dw = s.w[i] * 0.5 * dsmc_rng_u01(r);
    s.w[i] -= dw;
    dsmc__fenwick_add(&s.fw, i, -dw);
    dsmc__wspeed_refresh(&p, &s, i, 0);
    if (s.n < 16 && step % 100 == 0) {
      size_t k = dsmc__wstore_append(&s, s.v + i * 3, dw);
      dsmc__wspeed_refresh(&p, &s, k, 1);
    } else {
      s.w[i] += dw;
      dsmc__fenwick_add(&s.fw, i, dw);
      dsmc__wspeed_refresh(&p, &s, i, 0);
    }
  }
  double S = 0, WS = 0;
  for (size_t i = 0; i < s.n; i++) {
    double c = sqrt(s.v[i * 3] * s.v[i * 3] + s.v[i * 3 + 1] * s.v[i * 3 + 1] +
                    s.v[i * 3 + 2] * s.v[i * 3 + 2]);
    S += c;
    WS += s.w[i] * c;
  }
  double eS = fabs(dsmc__fenwick_total(&p.st) - S) / S;
  double eWS = fabs(dsmc__fenwick_total(&p.wst) - WS) / WS;
  tap_ok(s.n > NP && eS < 1e-12 && eWS < 1e-12,
         "after 1000 refreshed changes and %zu appends the trees hold sum s and sum w s (%.1e, "
         "%.1e relative)",
         s.n - NP, eS, eWS);
  dsmc__wspeed_free(&p);
  dsmc__wstore_free(&s);
}

int main(void) {
  gsl_rng *r = dsmc_rng_replica_stream(11, 0, 0);
  if (!r) {
    printf("Bail out! no random stream\n");
    return 1;
  }
  pair_law(r, 1);
  pair_law(r, 0.5);
  pair_law(r, 2);
  follows_changes(r);
  gsl_rng_free(r);
  return tap_done();
}
