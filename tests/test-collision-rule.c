/* The collision rule, exactly: every collision conserves momentum to
 * rounding and removes exactly 2 p q (g.n)^2 from v1^2 + v2^2, for every
 * direction-sampling path (d = 1, 2, 3, 5; sigma = 0, 1, 0.37, -0.6). */
#include <dsmc-sdk.h>
#include <gsl/gsl_rng.h>

#include "tap.h"

int main(void) {
  const int dims[] = {1, 2, 3, 5};
  const double sigmas[] = {0, 1, 0.37, -0.6};
  const double alphas[] = {0, 0.5, 1};
  gsl_rng *r = dsmc_rng_stream(7, 0);
  for (int di = 0; di < 4; di++)
    for (int si = 0; si < 4; si++)
      for (int ai = 0; ai < 3; ai++) {
        int d = dims[di];
        double sigma = sigmas[si], alpha = alphas[ai], p = 0.5 * (1 + alpha), q = 1 - p;
        double worst_mom = 0, worst_energy = 0, worst_gn = 0;
        for (int trial = 0; trial < 2000; trial++) {
          double v1[DSMC_MAX_DIM], v2[DSMC_MAX_DIM], g[DSMC_MAX_DIM], dv[DSMC_MAX_DIM];
          double g2 = 0, e0 = 0, e1 = 0, scale = 0;
          for (int k = 0; k < d; k++) {
            v1[k] = gsl_ran_gaussian(r, 1.0);
            v2[k] = gsl_ran_gaussian(r, 1.0);
            g[k] = v1[k] - v2[k];
            g2 += g[k] * g[k];
            e0 += v1[k] * v1[k] + v2[k] * v2[k];
          }
          double P0[DSMC_MAX_DIM];
          for (int k = 0; k < d; k++) P0[k] = v1[k] + v2[k];
          double gn2 = dsmc_sample_kick(r, d, sigma, p, g, g2, dv);
          /* (g.n)^2 <= g^2 and dv = p (g.n) n so |dv|^2 = p^2 (g.n)^2 */
          double dv2 = 0;
          for (int k = 0; k < d; k++) dv2 += dv[k] * dv[k];
          if (p > 0) worst_gn = fmax(worst_gn, fabs(dv2 / (p * p) - gn2) / g2);
          if (gn2 > g2 * (1 + 1e-12)) worst_gn = fmax(worst_gn, 1);
          dsmc_apply_kick(v1, v2, dv, d);
          for (int k = 0; k < d; k++) {
            e1 += v1[k] * v1[k] + v2[k] * v2[k];
            worst_mom = fmax(worst_mom, fabs(v1[k] + v2[k] - P0[k]));
          }
          scale = e0;
          worst_energy = fmax(worst_energy, fabs((e0 - e1) - 2 * p * q * gn2) / scale);
        }
        /* rounding: a few ulps of O(1) numbers */
        tap_ok(worst_mom < 1e-13 && worst_energy < 1e-13 && worst_gn < 1e-12,
               "d=%d sigma=%g alpha=%g: momentum %.2g, energy-loss identity %.2g, |dv|=p|g.n| %.2g",
               d, sigma, alpha, worst_mom, worst_energy, worst_gn);
      }
  gsl_rng_free(r);
  return tap_done();
}
