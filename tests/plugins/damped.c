/* Example kernel with its own collide: a rate that is not a power law,
 *     k(G) = G exp(-G / g1)      (G the physical relative speed),
 * with hard-sphere angles (sigma = 1).  It shows the path a kernel takes
 * when the library's power-law loop does not fit: it still declares nu = 1
 * (the engine's clock: internal time tau = exp(log_scale) t) and runs its
 * own candidate loop with the building blocks of dsmc-sdk.h.
 *
 * In internal units (G = s g, s = exp(log_scale)) a pair collides at
 * internal rate beta_1 g exp(-s g / g1) / (N - 1), bounded by the majorant
 * M = g1 / (s e) (the maximum of g exp(-a g) is 1 / (a e)).  Candidates are
 * a Poisson process of rate N beta_1 M / 2, each accepted with k / M; the
 * waiting time is drawn per candidate, so stopping at the budget or at the
 * collision limit is exact (memoryless). */
#include <dsmc-sdk.h>

#include <stdlib.h>

static const dsmc_param_spec params[] = {
    {"g1", 1.0, 1e-6, 1e6, "damping speed (physical): rate ~ g exp(-g / g1)"}, DSMC_PARAM_END};

typedef struct damped {
  double g1, beta;
} damped;

static int damped_init(const dsmc_plugin_ctx *ctx, void **state) {
  damped *k = malloc(sizeof *k);
  if (!k) return DSMC_ENOMEM;
  k->g1 = ctx->params[0];
  k->beta = dsmc_beta_s(ctx->dim, 1.0);
  *ctx->kinfo = (dsmc_kernel_info){.nu = 1, .sigma = 1, .gcut = 0};
  *state = k;
  return 0;
}

static void damped_destroy(void *state) { free(state); }

static int damped_collide(void *state, dsmc_collide_job *job) {
  const damped *k = state;
  if (!DSMC_HAS_FIELD(job, dsmc_collide_job, log_scale)) return DSMC_EABI;
  const int d = job->dim;
  const size_t n = job->n;
  const double a = exp(job->log_scale) / k->g1; /* internal 1 / g1 */
  const double M = 1 / (a * M_E);
  const double rate = 0.5 * (double)n * k->beta * M;
  gsl_rng *r = job->rng;
  double vmax2 = job->vmax * job->vmax;
  if (n < 2) {
    job->tau += job->tau_max;
    return 0;
  }
  while (job->ncoll < job->max_coll) {
    double t = job->tau - log(dsmc_rng_u01_pos(r)) / rate;
    if (t >= job->tau_max) {
      job->tau = job->tau_max;
      break;
    }
    job->tau = t;
    job->ncand++;
    size_t i = dsmc_rng_index(r, n), j = dsmc_rng_index(r, n - 1);
    j += j >= i;
    double *v1 = job->v + i * (size_t)d, *v2 = job->v + j * (size_t)d;
    double g[DSMC_MAX_DIM], g2 = 0, dv[DSMC_MAX_DIM];
    for (int c = 0; c < d; c++) {
      g[c] = v1[c] - v2[c];
      g2 += g[c] * g[c];
    }
    double gabs = sqrt(g2);
    if (dsmc_rng_u01(r) * M >= gabs * exp(-a * gabs)) continue;
    job->gn2_sum += dsmc_sample_kick(r, d, 1.0, job->p, g, g2, dv);
    dsmc_apply_kick(v1, v2, dv, d);
    job->ncoll++;
    for (double *w = v1; w; w = w == v1 ? v2 : NULL) { /* keep vmax an upper bound */
      double w2 = 0;
      for (int c = 0; c < d; c++) w2 += w[c] * w[c];
      if (w2 > vmax2) vmax2 = w2;
    }
  }
  job->vmax = sqrt(vmax2);
  return 0;
}

DSMC_PLUGIN(damped) = {DSMC_PLUGIN_HEADER,
                       .kind = DSMC_PLUGIN_KERNEL,
                       .name = "damped",
                       .summary = "example own-collide kernel: rate g exp(-g / g1), sigma = 1",
                       .params = params,
                       .init = damped_init,
                       .destroy = damped_destroy,
                       .collide = damped_collide};
