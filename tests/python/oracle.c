/* The C side of the Python tests (tests/python): prints what the Python
 * package must agree with, straight from the public headers.
 *   oracle layout   size, field offsets and field sizes of every struct Python mirrors
 *   oracle status   the status codes Python names, from the header
 *   oracle theory   theory functions on a fixed grid, %a (exact doubles)
 * The layout check is what keeps python/dsmc/_capi.py honest when a struct
 * in dsmc.h or dsmc-theory.h changes. */
#include <dsmc.h>
#include <stddef.h>
#include <stdio.h>
#include <string.h>

#define FIELD(T, f) printf(" %s=%zu:%zu", #f, offsetof(T, f), sizeof(((T *)0)->f))

static void layout(void) {
  printf("dsmc_state %zu", sizeof(dsmc_state));
  FIELD(dsmc_state, dim); FIELD(dsmc_state, particles); FIELD(dsmc_state, time);
  FIELD(dsmc_state, log_time); FIELD(dsmc_state, collisions); FIELD(dsmc_state, temperature);
  FIELD(dsmc_state, log_v0); FIELD(dsmc_state, candidates); FIELD(dsmc_state, accepted);
  FIELD(dsmc_state, energy_lost); FIELD(dsmc_state, energy_injected);
  printf("\ndsmc_work %zu", sizeof(dsmc_work));
  FIELD(dsmc_work, batches); FIELD(dsmc_work, forcing_calls); FIELD(dsmc_work, moment_evals);
  FIELD(dsmc_work, pair_evals); FIELD(dsmc_work, hist_evals); FIELD(dsmc_work, over_bound);
  FIELD(dsmc_work, flow_touches); FIELD(dsmc_work, flow_flushes);
  FIELD(dsmc_work, cell_fallbacks); FIELD(dsmc_work, cell_updates); FIELD(dsmc_work, cell_bytes);
  FIELD(dsmc_work, cell_fallback); FIELD(dsmc_work, cell_builds);
  printf("\ndsmc_stability %zu", sizeof(dsmc_stability));
  FIELD(dsmc_stability, verdict); FIELD(dsmc_stability, runaway);
  FIELD(dsmc_stability, samples); FIELD(dsmc_stability, window);
  FIELD(dsmc_stability, change); FIELD(dsmc_stability, change_err);
  FIELD(dsmc_stability, rate); FIELD(dsmc_stability, rate_early);
  FIELD(dsmc_stability, rate_late);
  printf("\ndsmc_theory_tail %zu", sizeof(dsmc_theory_tail));
  FIELD(dsmc_theory_tail, b); FIELD(dsmc_theory_tail, stability);
  FIELD(dsmc_theory_tail, regime); FIELD(dsmc_theory_tail, beta_b);
  FIELD(dsmc_theory_tail, beta); FIELD(dsmc_theory_tail, b_prime);
  FIELD(dsmc_theory_tail, beta_prime_zero); FIELD(dsmc_theory_tail, chi);
  FIELD(dsmc_theory_tail, chi_seed);
  printf("\ndsmc_theory_root %zu", sizeof(dsmc_theory_root));
  FIELD(dsmc_theory_root, s); FIELD(dsmc_theory_root, a); FIELD(dsmc_theory_root, residual);
  FIELD(dsmc_theory_root, lo); FIELD(dsmc_theory_root, hi);
  FIELD(dsmc_theory_root, evaluations); FIELD(dsmc_theory_root, why);
  printf("\ndsmc_run_options %zu", sizeof(dsmc_run_options));
  FIELD(dsmc_run_options, struct_size); FIELD(dsmc_run_options, progress);
  FIELD(dsmc_run_options, user_data); FIELD(dsmc_run_options, stop);
  FIELD(dsmc_run_options, force); FIELD(dsmc_run_options, command);
  printf("\ndsmc_theory_maxwell %zu", sizeof(dsmc_theory_maxwell));
  FIELD(dsmc_theory_maxwell, lambda2); FIELD(dsmc_theory_maxwell, A);
  FIELD(dsmc_theory_maxwell, B); FIELD(dsmc_theory_maxwell, R_wn);
  FIELD(dsmc_theory_maxwell, a2_wn); FIELD(dsmc_theory_maxwell, hcs_finite);
  FIELD(dsmc_theory_maxwell, R_hcs); FIELD(dsmc_theory_maxwell, a2_hcs);
  printf("\ndsmc_run_cost %zu", sizeof(dsmc_run_cost));
  FIELD(dsmc_run_cost, collisions); FIELD(dsmc_run_cost, candidates);
  FIELD(dsmc_run_cost, forcing_substeps); FIELD(dsmc_run_cost, rows);
  FIELD(dsmc_run_cost, bytes); FIELD(dsmc_run_cost, cpu_seconds);
  FIELD(dsmc_run_cost, forcing_updates); FIELD(dsmc_run_cost, cell_bytes);
  FIELD(dsmc_run_cost, cell_updates); FIELD(dsmc_run_cost, pair_selection);
  FIELD(dsmc_run_cost, memory_bytes);
  printf("\ndsmc_theory_cooling %zu", sizeof(dsmc_theory_cooling));
  FIELD(dsmc_theory_cooling, rate0); FIELD(dsmc_theory_cooling, t0);
  FIELD(dsmc_theory_cooling, exponent); FIELD(dsmc_theory_cooling, per_collision);
#ifdef dsmc_sim_weights_info /* a macro over dsmc_sim_weights_info_sized, where it exists */
  printf("\ndsmc_weights_info %zu", sizeof(dsmc_weights_info));
  FIELD(dsmc_weights_info, particles); FIELD(dsmc_weights_info, cap);
  FIELD(dsmc_weights_info, most); FIELD(dsmc_weights_info, total_weight);
  FIELD(dsmc_weights_info, collisions); FIELD(dsmc_weights_info, splits);
  FIELD(dsmc_weights_info, copies); FIELD(dsmc_weights_info, reductions);
  FIELD(dsmc_weights_info, merge_groups); FIELD(dsmc_weights_info, merged);
  FIELD(dsmc_weights_info, bytes);
#endif
#ifdef dsmc_sim_kernel_info /* a macro over dsmc_sim_kernel_info_sized, where it exists */
  printf("\ndsmc_model %zu", sizeof(dsmc_model));
  FIELD(dsmc_model, dim); FIELD(dsmc_model, particles); FIELD(dsmc_model, kernel);
  FIELD(dsmc_model, alpha); FIELD(dsmc_model, nu); FIELD(dsmc_model, sigma);
  FIELD(dsmc_model, gcut); FIELD(dsmc_model, forcings);
#endif
  printf("\n");
}

/* One line per function and grid point: name, status, inputs, outputs. */
static void theory(void) {
  static const int dims[] = {1, 2, 3};
  static const double sigmas[] = {0, 1, 2.5};
  static const double alphas[] = {0, 0.3, 0.8, 1};
  static const double ss[] = {0, 0.5, 2, 3, 7.5};
  for (size_t a = 0; a < 3; a++)
    for (size_t b = 0; b < 3; b++)
      for (size_t c = 0; c < 4; c++) {
        int d = dims[a];
        double sg = sigmas[b], al = alphas[c], x;
        int st = dsmc_theory_lambda2(d, sg, al, &x);
        printf("lambda2 %d %d %a %a %a\n", st, d, sg, al, x);
        for (size_t k = 0; k < 5; k++) {
          st = dsmc_theory_lambda(d, sg, al, ss[k], &x);
          printf("lambda_s %d %d %a %a %a %a\n", st, d, sg, al, ss[k], x);
          st = dsmc_theory_te_wn(d, sg, al, ss[k], &x);
          printf("te_wn %d %d %a %a %a %a\n", st, d, sg, al, ss[k], x);
        }
        dsmc_theory_root r;
        memset(&r, 0, sizeof r);
        st = dsmc_theory_root_wn(d, sg, al, &r);
        printf("root_wn %d %d %a %a %a %a %d %d\n", st, d, sg, al, r.s, r.a, r.evaluations,
               (int)r.why);
        memset(&r, 0, sizeof r);
        st = dsmc_theory_root_source(d, sg, al, 0.5, &r);
        printf("root_source %d %d %a %a %a %a %d %d\n", st, d, sg, al, r.s, r.a, r.evaluations,
               (int)r.why);
        dsmc_theory_maxwell m;
        memset(&m, 0, sizeof m);
        st = dsmc_theory_maxwell_moments(d, sg, al, &m);
        printf("maxwell %d %d %a %a %a %a %a %d %a\n", st, d, sg, al, m.A, m.B, m.a2_wn,
               m.hcs_finite, m.a2_hcs);
        dsmc_theory_tail t;
        memset(&t, 0, sizeof t);
        st = dsmc_theory_tail_wn(d, sg, al, 1.0, 2.5, &t);
        printf("tail_wn %d %d %a %a %a %d %d %a %a %a\n", st, d, sg, al, t.b, (int)t.stability,
               (int)t.regime, t.beta, t.chi, t.chi_seed);
      }
  for (size_t a = 0; a < 3; a++)
    for (size_t k = 0; k < 5; k++) {
      double x;
      int st = dsmc_theory_beta(dims[a], ss[k], &x);
      printf("beta_s %d %d %a %a\n", st, dims[a], ss[k], x);
    }
  for (size_t a = 0; a < 3; a++)
    for (size_t c = 0; c < 4; c++) {
      double x;
      int st = dsmc_theory_sonine_a2_cooling(dims[a], alphas[c], &x);
      printf("sonine_a2_cooling %d %d %a %a\n", st, dims[a], alphas[c], x);
      st = dsmc_theory_sonine_a2_wn(dims[a], alphas[c], &x);
      printf("sonine_a2_wn %d %d %a %a\n", st, dims[a], alphas[c], x);
      st = dsmc_theory_chi_wn(dims[a], alphas[c], 1.0, &x);
      printf("chi_wn %d %d %a %a\n", st, dims[a], alphas[c], x);
      st = dsmc_theory_chi_wn_seed(dims[a], alphas[c], 1.0, &x);
      printf("chi_wn_seed %d %d %a %a\n", st, dims[a], alphas[c], x);
      st = dsmc_theory_k_sigma(dims[a], 0.5, alphas[c], 1.5, &x);
      printf("k_sigma %d %d %a %a\n", st, dims[a], alphas[c], x);
    }
}

/* The status codes Python names, as the header defines them. */
static void statuses(void) {
#define STATUS(x) printf("%s %d\n", #x, DSMC_##x)
  STATUS(OK); STATUS(EINVAL); STATUS(ENOMEM); STATUS(ESCENE); STATUS(ERANGE);
  STATUS(ENOPLUGIN); STATUS(EABI); STATUS(EIO); STATUS(ENUMERIC); STATUS(EVERSION);
  STATUS(EUNSTABLE); STATUS(EINTERRUPTED); STATUS(ESTALLED);
#undef STATUS
}

int main(int argc, char **argv) {
  if (argc == 2 && strcmp(argv[1], "layout") == 0) layout();
  else if (argc == 2 && strcmp(argv[1], "status") == 0) statuses();
  else if (argc == 2 && strcmp(argv[1], "theory") == 0) theory();
  else {
    fprintf(stderr, "usage: oracle layout|status|theory\n");
    return 2;
  }
  return 0;
}
