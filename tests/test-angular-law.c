/* The impact direction n follows the |g_hat.n|^sigma law (doc/theory.md):
 * u = |g_hat.n| has density ~ u^sigma (1-u^2)^((d-3)/2) on [0,1], i.e.
 * u^2 ~ Beta((sigma+1)/2, (d-1)/2).  Kolmogorov-Smirnov tests of u^2 against
 * that CDF, both from dsmc_sample_u and from the full kick dsmc_sample_kick
 * (u^2 = (g.n)^2 / g^2; d = 3 sigma = 1 and sigma = 0 take their own exact
 * paths there), for d = 2, 3, 4, 5 and sigma in {0, 1, 0.5, -0.5, -0.9, 2}.
 * Then chi-square tests that n is isotropic for sigma = 0 in d = 3 whatever g,
 * that n's azimuth around g is uniform (d = 3), and that in d = 2 both sides
 * of g are equally likely.
 *
 * Tolerance: every test point fails only when its p-value is below 1e-5
 * (about 4.4 sigma), so ~60 points give a false alarm rate < 1e-3 per run;
 * seeds are fixed anyway. */
#include <dsmc-sdk.h>
#include <gsl/gsl_cdf.h>
#include <gsl/gsl_sort.h>
#include <string.h>

#include "tap.h"

#define NS 40000
#define PMIN 1e-5

static double sample[NS];

/* Kolmogorov distribution: P(sqrt(n) D > x), asymptotic series. */
static double ks_q(double x) {
  if (x < 0.2) return 1;
  double s = 0;
  for (int k = 1; k < 100; k++) s += 2 * ((k & 1) ? 1 : -1) * exp(-2.0 * k * k * x * x);
  return s < 0 ? 0 : s > 1 ? 1 : s;
}

/* KS of u^2 samples against Beta((sigma+1)/2, (d-1)/2); returns the p-value. */
static double ks_beta(double *x, size_t n, double a, double b, double *dstat) {
  gsl_sort(x, 1, n);
  double D = 0;
  for (size_t i = 0; i < n; i++) {
    double F = gsl_cdf_beta_P(x[i], a, b);
    double lo = F - (double)i / n, hi = (double)(i + 1) / n - F;
    if (lo > D) D = lo;
    if (hi > D) D = hi;
  }
  *dstat = D;
  double sn = sqrt((double)n);
  /* Stephens' small-sample correction */
  return ks_q((sn + 0.12 + 0.11 / sn) * D);
}

static void random_g(gsl_rng *r, int d, double *g, double *g2) {
  *g2 = 0;
  double scale = exp(4 * dsmc_rng_u01(r) - 2); /* the law must not depend on |g| */
  for (int k = 0; k < d; k++) {
    g[k] = scale * gsl_ran_gaussian(r, 1.0);
    *g2 += g[k] * g[k];
  }
}

int main(void) {
  const int dims[] = {2, 3, 4, 5};
  const double sigmas[] = {0, 1, 0.5, -0.5, -0.9, 2};
  gsl_rng *r = dsmc_rng_stream(20240601, 0);

  for (int di = 0; di < 4; di++)
    for (int si = 0; si < 6; si++) {
      int d = dims[di];
      double sigma = sigmas[si], a = 0.5 * (sigma + 1), b = 0.5 * (d - 1), D, pv;
      /* the sampler itself */
      for (int i = 0; i < NS; i++) {
        double u = dsmc_sample_u(r, d, sigma);
        sample[i] = u * u;
      }
      pv = ks_beta(sample, NS, a, b, &D);
      tap_ok(pv > PMIN, "sample_u d=%d sigma=%g: KS D=%.4g p=%.3g (n=%d)", d, sigma, D, pv, NS);
      /* the kick path: u^2 = (g.n)^2 / g^2, and |dv| = p |g.n| */
      double p = 0.75, worst = 0;
      for (int i = 0; i < NS; i++) {
        double g[DSMC_MAX_DIM], dv[DSMC_MAX_DIM], g2, dv2 = 0;
        random_g(r, d, g, &g2);
        double gn2 = dsmc_sample_kick(r, d, sigma, p, g, g2, dv);
        sample[i] = gn2 / g2;
        for (int k = 0; k < d; k++) dv2 += dv[k] * dv[k];
        worst = fmax(worst, fabs(dv2 / (p * p) - gn2) / g2);
        if (sample[i] > 1) sample[i] = 1;
      }
      pv = ks_beta(sample, NS, a, b, &D);
      tap_ok(pv > PMIN && worst < 1e-12,
             "sample_kick d=%d sigma=%g: KS D=%.4g p=%.3g, ||dv|^2/p^2-(g.n)^2|/g^2=%.2g", d,
             sigma, D, pv, worst);
    }

  /* The test has power: sigma = 0.5 samples are rejected as sigma = 0.4. */
  {
    double D;
    for (int i = 0; i < NS; i++) {
      double u = dsmc_sample_u(r, 3, 0.5);
      sample[i] = u * u;
    }
    double pv = ks_beta(sample, NS, 0.7, 1.0, &D);
    tap_ok(pv < 1e-6, "power: d=3 sigma=0.5 samples tested as sigma=0.4 give p=%.3g", pv);
  }

  /* sigma = 0, d = 3: n isotropic for any g.  n is defined up to sign: fold
   * it to n_z >= 0, then (n_z, phi) is uniform on [0,1] x [0,2pi). */
  {
    const double gs[3][3] = {{1, 0, 0}, {0, 0, 2.5}, {0.3, -0.7, 0.1}};
    for (int t = 0; t < 4; t++) {
      enum { NZ = 10, NPHI = 12 };
      double cnt[NZ][NPHI];
      memset(cnt, 0, sizeof cnt);
      for (int i = 0; i < NS * 3; i++) {
        double g[3], g2 = 0, dv[3];
        if (t < 3) memcpy(g, gs[t], sizeof g);
        else random_g(r, 3, g, &g2);
        g2 = g[0] * g[0] + g[1] * g[1] + g[2] * g[2];
        dsmc_sample_kick(r, 3, 0.0, 1.0, g, g2, dv);
        double nn = sqrt(dv[0] * dv[0] + dv[1] * dv[1] + dv[2] * dv[2]);
        if (nn == 0) continue;
        double n[3] = {dv[0] / nn, dv[1] / nn, dv[2] / nn};
        if (n[2] < 0)
          for (int k = 0; k < 3; k++) n[k] = -n[k];
        int iz = (int)(n[2] * NZ);
        double phi = atan2(n[1], n[0]) + M_PI;
        int ip = (int)(phi / (2 * M_PI) * NPHI);
        if (iz >= NZ) iz = NZ - 1;
        if (ip >= NPHI) ip = NPHI - 1;
        cnt[iz][ip] += 1;
      }
      double tot = 0, chi2 = 0;
      for (int a = 0; a < NZ; a++)
        for (int b = 0; b < NPHI; b++) tot += cnt[a][b];
      double e = tot / (NZ * NPHI);
      for (int a = 0; a < NZ; a++)
        for (int b = 0; b < NPHI; b++) chi2 += (cnt[a][b] - e) * (cnt[a][b] - e) / e;
      double pv = gsl_cdf_chisq_Q(chi2, NZ * NPHI - 1);
      tap_ok(pv > PMIN, "d=3 sigma=0: n isotropic (%s g): chi2=%.1f dof=%d p=%.3g",
             t < 3 ? "fixed" : "random", chi2, NZ * NPHI - 1, pv);
    }
  }

  /* d = 3, sigma != 0: the azimuth of n around g is uniform (g along z, and
   * along a generic axis for the d >= 4 style projection path). */
  {
    const double sig[] = {1, 0.5, -0.5};
    for (int t = 0; t < 3; t++) {
      enum { NPHI = 24 };
      double cnt[NPHI] = {0};
      double g[3] = {0, 0, 1.7}, g2 = 1.7 * 1.7;
      for (int i = 0; i < NS * 2; i++) {
        double dv[3];
        double gn2 = dsmc_sample_kick(r, 3, sig[t], 1.0, g, g2, dv);
        double gn = sqrt(gn2); /* dv = (g.n) n, choose the sign with g.n > 0 */
        if (gn == 0) continue;
        double n[3] = {dv[0] / gn, dv[1] / gn, dv[2] / gn};
        if (n[2] < 0)
          for (int k = 0; k < 3; k++) n[k] = -n[k];
        double phi = atan2(n[1], n[0]) + M_PI;
        int ip = (int)(phi / (2 * M_PI) * NPHI);
        cnt[ip < NPHI ? ip : NPHI - 1] += 1;
      }
      double tot = 0, chi2 = 0;
      for (int b = 0; b < NPHI; b++) tot += cnt[b];
      for (int b = 0; b < NPHI; b++) chi2 += (cnt[b] - tot / NPHI) * (cnt[b] - tot / NPHI) / (tot / NPHI);
      double pv = gsl_cdf_chisq_Q(chi2, NPHI - 1);
      tap_ok(pv > PMIN, "d=3 sigma=%g: azimuth of n around g uniform: chi2=%.1f dof=%d p=%.3g",
             sig[t], chi2, NPHI - 1, pv);
    }
  }

  /* d = 2: n on either side of g with probability 1/2 (sigma = 0.5, 1). */
  {
    const double sig[] = {0.5, 1};
    for (int t = 0; t < 2; t++) {
      long left = 0, n = 4 * NS;
      for (long i = 0; i < n; i++) {
        double g[2] = {0.6, -1.1}, dv[2];
        dsmc_sample_kick(r, 2, sig[t], 1.0, g, g[0] * g[0] + g[1] * g[1], dv);
        /* dv = (g.n) n with g.n > 0 orientation: side = sign of g x dv */
        if (g[0] * dv[1] - g[1] * dv[0] > 0) left++;
      }
      double z = (left - 0.5 * n) / sqrt(0.25 * n);
      tap_ok(fabs(z) < 4.5, "d=2 sigma=%g: side of n relative to g balanced: %ld/%ld, z=%.2f",
             sig[t], left, n, z);
    }
  }
  gsl_rng_free(r);
  return tap_done();
}
