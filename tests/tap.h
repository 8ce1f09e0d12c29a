/* Minimal TAP producer for the test programs (run by build-aux/tap-driver.sh).
 * Each test program: plan with tap_plan(n) or end with tap_done(). */
#ifndef DSMC_TAP_H
#define DSMC_TAP_H

#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>

static int tap_count_ = 0;
static int tap_failed_ = 0;

static inline void tap_diag(const char *fmt, ...) {
  va_list ap;
  va_start(ap, fmt);
  fputs("# ", stdout);
  vfprintf(stdout, fmt, ap);
  fputc('\n', stdout);
  va_end(ap);
  fflush(stdout);
}

/* ok(cond, "name %d", ...): one test point. Returns cond. */
static inline int tap_ok(int cond, const char *fmt, ...) {
  va_list ap;
  tap_count_++;
  if (!cond) tap_failed_++;
  printf("%s %d - ", cond ? "ok" : "not ok", tap_count_);
  va_start(ap, fmt);
  vprintf(fmt, ap);
  va_end(ap);
  putchar('\n');
  fflush(stdout);
  return cond;
}

/* |got - want| <= tol, with both printed on failure. */
static inline int tap_near(double got, double want, double tol, const char *name) {
  int ok = isfinite(got) && fabs(got - want) <= tol;
  tap_ok(ok, "%s: got %.10g, want %.10g +- %.3g", name, got, want, tol);
  return ok;
}

static inline int tap_done(void) {
  printf("1..%d\n", tap_count_);
  return tap_failed_ ? 1 : 0;
}

#endif
