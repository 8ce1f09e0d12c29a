/* Splitting order: Strang splitting F(dt/2) C(dt) F(dt/2) of white noise and
 * collisions is second order in dt.
 *
 * Oracle: for Maxwell molecules both sub-flows act exactly and in closed
 * form on (m2, m4) (mean field, doc/theory.md):
 *   C(t): m2 -> m2 e^(-l t), m4 -> e^(-A t) m4 + B m2^2 (e^(-2 l t) - e^(-A t)) / (A - 2 l)
 *   F(h): v -> v + w, w ~ N(0, 2 D h) per component:
 *         m2 -> m2 + 2 d D h, m4 -> m4 + 2(d+2)(2 D h) m2 + d(d+2)(2 D h)^2
 * so the steady state of the split scheme, R(dt) = m4 / m2^2 seen after a
 * full step, is the fixed point of the composed map.  Its local slope
 * d ln|R(dt) - R(0)| / d ln dt is 2 as dt -> 0 (checked to 1%), and DSMC
 * (d = 1, alpha = 0, R(0) = 27/7) measures R(dt) at dt = 0.5, 1, 2 collision
 * times, where the splitting error is large enough to see: it must agree with
 * the map (4 batch-mean standard errors), and the log-log slope of the
 * measured error between dt = 0.5 and 2 must agree with the map's slope
 * over the same range (4 standard errors, propagated). */
#include "tap.h"
#include "test-forcing-util.h"
#include "testutil.h"

static const int D_ = 1;
static const double ALPHA = 0.0;

static double split_R(double dt, double A, double B, double l, double D) {
  const int d = D_;
  double m2 = 0.5 * d, m4 = 0.75 * d * d, h = 0.5 * dt, k = 2 * D * h;
  for (int it = 0; it < 200000; it++) {
    double o4 = m4;
    m4 += 2 * (d + 2) * k * m2 + d * (d + 2) * k * k;
    m2 += d * k;
    double e2 = exp(-l * dt), eA = exp(-A * dt);
    m4 = eA * m4 + B * m2 * m2 * (e2 * e2 - eA) / (A - 2 * l);
    m2 *= e2;
    m4 += 2 * (d + 2) * k * m2 + d * (d + 2) * k * k;
    m2 += d * k;
    if (fabs(m4 - o4) < 1e-15 * m4) break;
  }
  return m4 / (m2 * m2);
}

int main(void) {
  const int d = D_;
  double p = 0.5 * (1 + ALPHA), q = 1 - p, B2 = 1, B4 = 1;
  double A = 2 * p * (1 + q) * B2 - 2 * p * p * (1 + q * q) * B4;
  double B = 2 * p * p * B2 + (4 * p * p / d) * (B2 - B4) - 2 * p * p * B4 * (1 - q * q * (1 + 2.0 / d));
  double l = 2 * p * q * B2, D = l * 0.5 * d / (2 * d);
  double R0 = (B + 2 * (d + 2) * l / d) / A;
  tap_near(R0, 27.0 / 7, 1e-12, "R_WN(d=1, alpha=0) = 27/7");
  tap_near(split_R(1e-4, A, B, l, D), R0, 1e-6, "split map -> exact R as dt -> 0");
  double e1 = split_R(0.01, A, B, l, D) - R0, e2 = split_R(0.02, A, B, l, D) - R0;
  double slope0 = log(e2 / e1) / log(2);
  tap_diag("split map: R(0.01) - R = %.4g, R(0.02) - R = %.4g", e1, e2);
  tap_near(slope0, 2, 0.02, "split map: local order at dt -> 0 is 2");

  const double dts[3] = {0.5, 1, 2};
  double err[3], se[3], map[3];
  int okall = 1;
  for (int k = 0; k < 3; k++) {
    char scene[512];
    snprintf(scene, sizeof scene,
             "[system]\ndim = 1\nparticles = 10000\nseed = 21\n[kernel maxwell]\nalpha = %g\n"
             "[forcing wn]\nD = %.12g\n[run]\nduration = 1\ndt = %g\nflows = split\n",
             ALPHA, D, dts[k]);
    dsmc_sim *sim = test_sim(scene);
    int st = dsmc_sim_step(sim, 10);
    tf_series m = {0};
    const double s4 = 4;
    for (double t = 0; !st && t < 3000; t += dts[k]) {
      st = dsmc_sim_step(sim, dts[k]);
      double c4;
      dsmc_sim_moments(sim, &s4, 1, &c4);
      tf_push(&m, c4 / (0.25 * d * d));
    }
    okall &= st == 0;
    map[k] = split_R(dts[k], A, B, l, D);
    err[k] = tf_mean(&m) - R0;
    se[k] = tf_batch_err(&m, 10);
    tap_diag("dt = %g: DSMC R = %.5f +- %.5f, split map %.5f, exact %.5f", dts[k], tf_mean(&m), se[k],
             map[k], R0);
    char name[64];
    snprintf(name, sizeof name, "DSMC R(dt = %g) = split map", dts[k]);
    tap_near(tf_mean(&m), map[k], 4 * se[k], name);
    tf_free(&m);
    dsmc_sim_free(sim);
  }
  tap_ok(okall, "runs completed");
  double slope = log(err[2] / err[0]) / log(dts[2] / dts[0]);
  double sslope = sqrt(pow(se[2] / err[2], 2) + pow(se[0] / err[0], 2)) / log(dts[2] / dts[0]);
  double mslope = log((map[2] - R0) / (map[0] - R0)) / log(dts[2] / dts[0]);
  tap_diag("measured order between dt = 0.5 and 2: %.3f +- %.3f (map: %.3f, asymptotic 2)", slope,
           sslope, mslope);
  tap_near(slope, mslope, 4 * sslope, "measured splitting order = map's");
  tap_ok(err[0] < 0 && err[1] < 0 && err[2] < 0 && fabs(err[0]) < fabs(err[1]) &&
             fabs(err[1]) < fabs(err[2]),
         "error grows monotonically with dt");
  return tap_done();
}
