/* ensemble-coverage SUMMARY D ALPHA REPLICAS
 * Reads a `dsmc ensemble` summary.tsv of Maxwell molecules (sigma = 0) under
 * white noise in D dimensions at restitution ALPHA, every point an
 * independent repetition (a sweep over system.seed), and checks that the
 * between-replica standard errors are honest: for each point, the exact
 * stationary
 *   a2 = d/(d+2) R_WN - 1,  R_WN = <c^4>/<c^2>^2 = (B + 2(d+2) lambda_2/d) / A
 * (closed moment equations, libdsmc's theory module) lies within 2 standard
 * errors of the merged a2 with probability p = P(|t_(R-1)| < 2) (the mean of
 * R replicas over its estimated error is Student-t with R - 1 degrees of
 * freedom).  The number of covered points is binomial(n, p): the test fails
 * when that count is in either tail beyond probability 1e-3 (errors too
 * small, or too large).  Exit 0 on pass; details on stdout as TAP comments. */
#include <dsmc.h>
#include <gsl/gsl_cdf.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#define TAIL 1e-3

static int column(char **names, int n, const char *name) {
  for (int j = 0; j < n; j++)
    if (!strcmp(names[j], name)) return j;
  return -1;
}

static int split(char *line, char **f, int max) {
  int n = 0;
  line[strcspn(line, "\n")] = 0;
  for (char *s = line; n < max;) {
    f[n++] = s;
    char *tab = strchr(s, '\t');
    if (!tab) break;
    *tab = 0;
    s = tab + 1;
  }
  return n;
}

int main(int argc, char **argv) {
  if (argc != 5) {
    fprintf(stderr, "usage: ensemble-coverage SUMMARY D ALPHA REPLICAS\n");
    return 2;
  }
  int d = atoi(argv[2]), R = atoi(argv[4]);
  double alpha = atof(argv[3]);
  dsmc_theory_maxwell m;
  if (dsmc_theory_maxwell_moments(d, 0, alpha, &m)) {
    fprintf(stderr, "ensemble-coverage: no exact moments for d = %d, alpha = %g\n", d, alpha);
    return 2;
  }
  FILE *fp = fopen(argv[1], "r");
  if (!fp || d < 2 || R < 2) {
    fprintf(stderr, "ensemble-coverage: cannot read %s or bad D/REPLICAS\n", argv[1]);
    return 2;
  }
  char header[4096], line[4096], *names[64], *f[64];
  if (!fgets(header, sizeof header, fp)) return 2;
  int nh = split(header, names, 64);
  int jp = column(names, nh, "point"), jm = column(names, nh, "a2"),
      js = column(names, nh, "a2_se"), jok = column(names, nh, "replicas_ok");
  if (jp < 0 || jm < 0 || js < 0 || jok < 0) {
    fprintf(stderr, "ensemble-coverage: %s lacks point, a2, a2_se or replicas_ok\n", argv[1]);
    return 2;
  }
  int n = 0, covered = 0, bad = 0;
  double zsum = 0;
  while (fgets(line, sizeof line, fp)) {
    if (split(line, f, 64) != nh) return 2;
    double a2 = atof(f[jm]), se = atof(f[js]);
    if (atoi(f[jok]) != R || !(se > 0)) {
      printf("# point %s: %s replicas ok, a2_se = %s: unusable\n", f[jp], f[jok], f[js]);
      bad++;
      continue;
    }
    double z = (a2 - m.a2_wn) / se;
    printf("# point %-3s a2 = %.5f +- %.5f  exact %.5f  z = %+.2f\n", f[jp], a2, se, m.a2_wn, z);
    n++;
    covered += fabs(z) < 2;
    zsum += z;
  }
  fclose(fp);
  double p = 1 - 2 * gsl_cdf_tdist_Q(2.0, R - 1);
  /* P(X <= covered) and P(X >= covered) for X ~ binomial(n, p) */
  double lower = gsl_cdf_binomial_P((unsigned)covered, p, (unsigned)n);
  double upper = covered ? gsl_cdf_binomial_Q((unsigned)covered - 1, p, (unsigned)n) : 1;
  printf(
      "# %d of %d points within 2 standard errors; expected %.1f (p = %.3f, Student t with %d "
      "dof); P(X <= %d) = %.3g, P(X >= %d) = %.3g; mean z = %+.2f\n",
      covered, n, n * p, p, R - 1, covered, lower, covered, upper, n ? zsum / n : 0.0);
  return !bad && n >= 10 && lower > TAIL && upper > TAIL ? 0 : 1;
}
