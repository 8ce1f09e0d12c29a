/* dsmc__pow_g (core/random.h), the g^nu of every candidate's thinning:
 * the forms it spells out by sqrt (nu = +-1/2, +-1, 3/2, 2, 3, -2) against
 * libm's pow(g^2, nu/2) over g^2 from 1e-30 to 1e30, 4001 points a case:
 * within 2 units in the last place (the last bit is rounding, as pow's own
 * is), and exactly 1 at nu = 0.  A nu it does not spell out is pow itself. */
#include <math.h>

#include "core/random.h"
#include "tap.h"

/* |a - b| in units of the last place of b. */
static double ulps(double a, double b) { return fabs(a - b) / (nextafter(b, INFINITY) - b); }

int main(void) {
  static const double nus[] = {0.5, -0.5, 1, -1, 1.5, 2, -2, 3};
  for (unsigned k = 0; k < sizeof nus / sizeof *nus; k++) {
    double worst = 0;
    for (int e = -2000; e <= 2000; e++) {
      double g2 = pow(10, e / 66.67);
      double u = ulps(dsmc__pow_g(g2, nus[k]), pow(g2, 0.5 * nus[k]));
      if (u > worst) worst = u;
    }
    tap_ok(worst <= 2, "nu = %g: within %.2g ulp of pow over g^2 = 1e-30 .. 1e30", nus[k], worst);
  }
  tap_ok(dsmc__pow_g(3.7, 0) == 1, "nu = 0: exactly 1");
  tap_ok(dsmc__pow_g(3.7, 0.7) == pow(3.7, 0.35), "nu = 0.7: pow itself");
  return tap_done();
}
