/* Elastic collisions (alpha = 1) relax any start to the Maxwellian
 * pi^(-d/2) exp(-c^2): d = 2, 3, kernels hard and maxwell (sigma = 0 and 1),
 * starts system.init = shell (all speeds equal) and cube (uniform).
 *
 * - Energy is conserved: the physical temperature stays at its initial value
 *   to 1e-10 relative (only rounding), and energy_lost is exactly 0.
 * - After 15 collisions per particle, 40 snapshots 4 collisions per particle
 *   apart (nearly independent: a particle's velocity decorrelates within
 *   ~1-2 collisions) fill a histogram of c; chi-square against the
 *   Maxwellian's bin probabilities (c^2 ~ Gamma(d/2, 1)) over all bins with
 *   at least 20 expected counts; fails for p < 1e-5 (~4.4 sigma).  The
 *   histogram's density f(c) integrates to the fraction of samples in range
 *   (normalisation identity, to rounding).
 * - The mean a2 over the snapshots is 0 within 4.5 standard errors (finite-N
 *   bias of the microcanonical state is O(1/N) = 5e-5, negligible).
 * - Power: the initial state fails the same chi-square test. */
#include <dsmc.h>
#include <gsl/gsl_cdf.h>
#include <string.h>

#include "tap.h"
#include "testutil.h"

#define N 20000

static double chi2_maxwell(const dsmc_hist *h, int d, int *dof, double *norm_err) {
  double chi2 = 0, fsum = 0, nin = 0;
  double total = dsmc_hist_snapshots(h) * N;
  *dof = 0;
  for (size_t k = 0; k < dsmc_hist_bins(h); k++) {
    double lo, hi, f, err, n;
    dsmc_hist_bin(h, k, &lo, &hi, &f, &err, &n);
    double vol = pow(M_PI, 0.5 * d) / tgamma(0.5 * d + 1) * (pow(hi, d) - pow(lo, d));
    fsum += f * vol;
    nin += n;
    double e = total * (gsl_cdf_gamma_P(hi * hi, 0.5 * d, 1) - gsl_cdf_gamma_P(lo * lo, 0.5 * d, 1));
    if (e < 20) continue;
    chi2 += (n - e) * (n - e) / e;
    (*dof)++;
  }
  *norm_err = fabs(fsum - nin / total);
  return chi2;
}

static void relax(int d, const char *kernel, double sigma, const char *init, int seed) {
  char text[512], ksec[64] = "";
  if (!strcmp(kernel, "maxwell")) snprintf(ksec, sizeof ksec, "sigma = %g\n", sigma);
  snprintf(text, sizeof text,
           "[system]\ndim = %d\nparticles = %d\nseed = %d\ninit = %s\n[kernel %s]\nalpha = 1\n%s"
           "[run]\ncollisions = 1\n",
           d, N, seed, init, kernel, ksec);
  dsmc_sim *sim = test_sim(text);
  char name[128];
  snprintf(name, sizeof name, "d=%d %s%s init=%s", d, kernel,
           !strcmp(kernel, "maxwell") ? (sigma == 0 ? "(sigma=0)" : "(sigma=1)") : "", init);
  dsmc_state st0, st;
  dsmc_sim_state(sim, &st0);
  double a2_0;
  dsmc_sim_a2(sim, &a2_0);
  /* the start is far from Maxwellian */
  dsmc_hist *h0;
  dsmc_hist_new(d, 0.01, 10, 20, &h0);
  dsmc_hist_accumulate(h0, sim);
  int dof0;
  double ne;
  double chi0 = chi2_maxwell(h0, d, &dof0, &ne);
  dsmc_hist_free(h0);

  dsmc_sim_step_collisions(sim, 15);
  dsmc_hist *h;
  dsmc_hist_new(d, 0.01, 10, 20, &h);
  enum { SNAP = 40 };
  double a2s[SNAP], worst_T = 0;
  for (int s = 0; s < SNAP; s++) {
    dsmc_sim_step_collisions(sim, 4);
    dsmc_hist_accumulate(h, sim);
    dsmc_sim_a2(sim, &a2s[s]);
    dsmc_sim_state(sim, &st);
    worst_T = fmax(worst_T, fabs(st.temperature / st0.temperature - 1));
  }
  double m = 0, v = 0;
  for (int s = 0; s < SNAP; s++) m += a2s[s] / SNAP;
  for (int s = 0; s < SNAP; s++) v += (a2s[s] - m) * (a2s[s] - m) / (SNAP - 1);
  double se = sqrt(v / SNAP);
  int dof;
  double chi = chi2_maxwell(h, d, &dof, &ne);
  double pv = gsl_cdf_chisq_Q(chi, dof);
  tap_ok(worst_T < 1e-10 && st.energy_lost == 0,
         "%s: temperature conserved to %.2g relative over %.0f collisions per particle, "
         "energy_lost = %g",
         name, worst_T, st.collisions, st.energy_lost);
  tap_ok(fabs(m) < 4.5 * se && se < 0.01,
         "%s: a2 %.4f -> %.5f +- %.5f (zero within 4.5 sigma)", name, a2_0, m, se);
  tap_ok(pv > 1e-5 && dof >= 20 && ne < 1e-12,
         "%s: f(c) vs Maxwellian: chi2 = %.1f, dof = %d, p = %.3g (start: chi2 = %.0f over %d "
         "bins); normalisation %.1g",
         name, chi, dof, pv, chi0, dof0, ne);
  tap_ok(gsl_cdf_chisq_Q(chi0, dof0) < 1e-10, "%s: the initial state is rejected (p = %.3g)",
         name, gsl_cdf_chisq_Q(chi0, dof0));
  dsmc_hist_free(h);
  dsmc_sim_free(sim);
}

int main(void) {
  int seed = 1;
  for (int d = 2; d <= 3; d++) {
    relax(d, "hard", 1, "shell", seed++);
    relax(d, "hard", 1, "cube", seed++);
    relax(d, "maxwell", 0, "shell", seed++);
    relax(d, "maxwell", 1, "cube", seed++);
  }
  return tap_done();
}
