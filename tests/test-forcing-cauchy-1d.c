/* d = 1, Maxwell molecules, Gaussian thermostat: the scaled state is the
 * exact homogeneous cooling state f(c) = 2 / (pi (1 + c^2)^2) (in units where
 * <c^2> = 1; doc/theory.md).  Its fourth moment is infinite, so the check is
 * scale free: ratios of quantiles of |c| in each snapshot (independent of
 * the normalisation), averaged over snapshots, against the exact ratios from
 * P(|c| < x) = (2/pi) (atan x + x / (1 + x^2)).  Goodness of fit: each ratio
 * within 4 batch-mean standard errors (10 blocks) and a chi-square over the
 * three ratios (treated as independent; p > 1e-3); the Gaussian's ratios
 * (2.1168, 2.4387) must be rejected by far, to show the test has power.
 * It runs the default path, the thermostat's exact scale flow.  At finite N
 * the ratios sit slightly below their N -> infinity values, on either path
 * and shrinking with N (doc/results/cauchy-quantiles.tsv, 30 runs of
 * examples/benchmarks/cauchy-quantiles at N = 5e3, 2e4, 8e4): the shifts
 * measured at N = 2e4 over 12 runs (both paths, seeds 1-6) are added to the
 * exact ratios, and their standard errors to each run's. */
#include "tap.h"
#include "cauchy-1d.h"
#include "testutil.h"

#include <gsl/gsl_cdf.h>

int main(void) {
  double want[3];
  cauchy_exact_ratios(want);
  tap_near(want[0], 2.1903, 1e-4, "exact q50/q25");
  tap_near(want[2], 3.0767, 1e-4, "exact q90/q50");
  /* the finite-N shifts at N = 2e4 and their standard errors (see above) */
  const double shift[3] = {-0.00035, -0.00101, -0.00397}, shift_se[3] = {0.0002, 0.00016, 0.00072};
  const size_t N = 20000;
  dsmc_sim *sim = test_sim("[system]\ndim = 1\nparticles = 20000\nseed = 3\n"
                           "[kernel maxwell]\nalpha = 0.5\n[forcing gaussian]\n"
                           "[run]\nduration = 1\ndt = 0.5\n");
  tf_series r[3] = {{0}};
  int st = cauchy_sample_ratios(sim, N, 2000, r);
  tap_ok(st == 0, "run: %s", st ? dsmc_sim_errmsg(sim) : "ok");
  const char *names[3] = {"q50/q25", "q75/q50", "q90/q50"};
  const double gauss[3] = {2.1168, 1.7058, 2.4387};
  double chi2 = 0, chi2g = 0;
  for (int k = 0; k < 3; k++) {
    double m = tf_mean(&r[k]), e = tf_batch_err(&r[k], 10);
    double e_all = sqrt(e * e + shift_se[k] * shift_se[k]), at_n = want[k] + shift[k];
    char name[96];
    snprintf(name, sizeof name, "DSMC %s (+- %.2g) against %.5f (N = 2e4)", names[k], e_all, at_n);
    tap_near(m, at_n, 4 * e_all, name);
    chi2 += pow((m - at_n) / e_all, 2);
    chi2g += pow((m - gauss[k]) / e, 2);
  }
  double pval = gsl_cdf_chisq_Q(chi2, 3);
  tap_diag("chi2 = %.3g (3 dof, p = %.3g); against the Gaussian's ratios chi2 = %.3g", chi2, pval,
           chi2g);
  tap_ok(pval > 1e-3, "goodness of fit to 2/(pi(1+c^2)^2): p = %.3g", pval);
  tap_ok(gsl_cdf_chisq_Q(chi2g, 3) < 1e-10, "the Gaussian is rejected");
  for (int k = 0; k < 3; k++) tf_free(&r[k]);
  dsmc_sim_free(sim);
  return tap_done();
}
