/* libdsmc plugin ABI (abi_version DSMC_ABI_VERSION).
 *
 * A plugin is a libtool module that exports one descriptor,
 *     DSMC_PLUGIN(myname) = { DSMC_PLUGIN_HEADER, .kind = ..., ... };
 * which defines the symbol myname_LTX_dsmc_plugin (so that dlopen and
 * dlpreopen/static builds both find it).  The module's file name must be
 * myname.la / myname.so.
 *
 * A kernel states its physics: init fills a dsmc_kernel_info with the rate
 * exponent nu (a pair collides at rate ~ g^nu), the angular exponent sigma
 * (impact direction ~ |g_hat.n|^sigma) and a cut-off gcut, and the library
 * runs its own collision loop, specialised for the common (d, nu, sigma).
 * Only a kernel whose rule is not such a power law supplies `collide`, a
 * callback for a whole batch of candidates, built with dsmc-sdk.h.  A forcing
 * advances all particles over dt.
 *
 * This header holds no engine internals (no loop, no generator layout): a
 * plugin built against it alone keeps working when they change.
 *
 * Evolution rules (doc/plugins.md): fields are only ever appended, to the
 * descriptor and to the ctx and job structs; each struct carries its size
 * first (descriptor: second), so each side reads only what the other has;
 * the loader copies min(struct_size, sizeof) of a descriptor into a zeroed
 * one, so an older plugin's missing fields read as zero.  abi_version
 * changes only for an incompatible change. */
#ifndef DSMC_PLUGIN_H
#define DSMC_PLUGIN_H

#include <gsl/gsl_rng.h>
#include <math.h>
#include <stddef.h>
#include <stdint.h>

#include "dsmc.h" /* status codes */

#ifdef __cplusplus
extern "C" {
#endif

/* 1: libdsmc 0.1 (loop inline in this header, unsized ctx/jobs); 2: this. */
#define DSMC_ABI_VERSION 2u

typedef enum { DSMC_PLUGIN_KERNEL = 1, DSMC_PLUGIN_FORCING = 2 } dsmc_plugin_kind;

/* One numeric parameter.  def = DSMC_PARAM_UNSET means "no default: the
 * plugin decides from the other parameters" (e.g. soft: a or nu).  Values are
 * checked against [min, max] by the engine before init is called. */
typedef struct dsmc_param_spec {
  const char *name;
  double def;
  double min;
  double max;
  const char *help; /* unit and meaning, one line */
} dsmc_param_spec;
#define DSMC_PARAM_UNSET NAN
#define DSMC_PARAM_END {NULL, 0, 0, 0, NULL}

/* What a kernel tells the engine about itself at init.  The engine checks
 * it: sigma > -1; nu < 0 needs gcut > 0. */
typedef struct dsmc_kernel_info {
  double nu;    /* rate ~ g^nu; also converts internal to physical time */
  double sigma; /* angular exponent of |g_hat.n|^sigma */
  double gcut;  /* relative-speed cut-off in units of v0 (0: none; used for nu < 0) */
} dsmc_kernel_info;

/* Passed to init.  params[k] is the value of the descriptor's k-th parameter
 * (default filled in, range checked).  On failure init writes a message to
 * err and returns a negative DSMC_E* status. */
typedef struct dsmc_plugin_ctx {
  uint32_t struct_size;    /* sizeof as the library compiled it: read no field beyond */
  int dim;
  size_t particles;
  const double *params;
  double alpha;            /* kernels: restitution coefficient */
  dsmc_kernel_info *kinfo; /* kernels: to be filled by init */
  char *err;
  size_t errlen;
} dsmc_plugin_ctx;

/* ---- collision batches (kernels with their own collide) -------------------
 * Velocities are kept in internal units, O(1): physical v = exp(log_scale) v.
 * The engine rescales to <v^2> = d/2 (v0 = 1) and zero total momentum
 * whenever the energy has drifted (not before every batch: job->v0 is the
 * current internal thermal speed, within a few per cent of 1; job->vmax a
 * valid upper bound of the speeds).  Internal time tau runs with the internal
 * rates: the engine converts it to physical time as t = tau exp(-nu
 * log_scale), with the kernel's declared nu. */
typedef struct dsmc_collide_job {
  uint32_t struct_size; /* sizeof as the library compiled it: read no field beyond */
  /* in */
  double *v;         /* n x dim, row-major */
  size_t n;
  int dim;
  double p;          /* (1 + alpha) / 2 */
  double tau_max;    /* internal-time budget of this batch */
  uint64_t max_coll; /* stop after this many accepted collisions */
  double vmax;       /* upper bound of max_i |v_i| (engine computes it; kernels
                      * raise it when a collision exceeds it) */
  double v0;         /* current internal thermal speed sqrt(2<v^2>/d), close to 1:
                      * the unit of the cut-off gcut */
  gsl_rng *rng;      /* the kernel's own stream (draw with dsmc-sdk.h or gsl_ran_*) */
  double log_scale;  /* physical v = exp(log_scale) v: for rates with a speed scale */
  /* out (the kernel adds to them) */
  double tau;        /* internal time elapsed */
  uint64_t ncand;    /* candidate pairs tried */
  uint64_t ncoll;    /* collisions performed */
  double gn2_sum;    /* sum of (g.n)^2 over collisions: energy loss / (2pq) */
  /* ---- appended ---- */
  const volatile sig_atomic_t *stop; /* in, may be NULL: the host's stop flag
                      * (dsmc_run_options.stop).  A long collide may look at it
                      * now and then (the library's loops: every 2^16
                      * candidates) and, once *stop is non-zero, return
                      * DSMC_EINTERRUPTED with tau, ncoll, ncand, gn2_sum and
                      * vmax consistent with the velocities */
  uint64_t max_cand; /* in, 0: none.  A batch that has tried more candidates
                      * than this cannot make progress (doc/design.md, "A run
                      * that cannot end"): return DSMC_ESTALLED, consistent
                      * as above */
} dsmc_collide_job;

/* ---- forcing steps ------------------------------------------------------ */
typedef struct dsmc_forcing_job {
  uint32_t struct_size; /* sizeof as the library compiled it: read no field beyond */
  double *v;         /* n x dim internal velocities, may be modified */
  size_t n;
  int dim;
  double log_scale;  /* in/out: physical v = exp(log_scale) * v */
  double dt;         /* physical duration of this sub-step */
  gsl_rng *rng;      /* the forcing's own stream */
  double dv2;        /* out: change of physical <v^2> this sub-step */
  char *err;         /* on failure: a message for the user (may stay empty) */
  size_t errlen;
  /* ---- appended ---- */
  int changed;       /* out: the library sets 1; a forcing that left v as it
                      * was (e.g. no event this sub-step) may set 0, which
                      * spares the pass that re-normalises after it */
  /* ---- appended ---- */
  const volatile sig_atomic_t *stop; /* in, may be NULL: the host's stop flag
                      * (dsmc_run_options.stop).  A long advance may look at it
                      * now and then and, once *stop is non-zero, return
                      * DSMC_EINTERRUPTED with the sub-step cut short but
                      * consistent (momentum removed, dv2 and log_scale set) */
} dsmc_forcing_job;

/* ---- closed-form flows ---------------------------------------------------
 * A forcing whose flow between collisions is known in closed form states it
 * (descriptor field `flow`); the library then applies it exactly and only
 * where needed, with no sub-steps and no splitting error: the Brownian
 * increment to a particle when it is touched (a collision candidate, an
 * observation, a renormalisation), the scale flows to log_scale alone.
 * `advance` must still implement the same flow: it is used when the scene
 * asks for splitting (run.flows = split) or the flows cannot be combined. */
typedef enum {
  DSMC_FLOW_NONE = 0,       /* no closed form: Strang splitting through advance */
  DSMC_FLOW_BROWNIAN = 1,   /* dv = sqrt(2 a) dW per component (a = D > 0) */
  DSMC_FLOW_SCALE = 2,      /* dv/dt = a v, a pure rescaling (a = gamma, any sign) */
  DSMC_FLOW_THERMOSTAT = 3, /* energy held at <v^2> = (d/2) exp(2 a); a = NAN: the
                             * energy at the first step */
  DSMC_FLOW_SOURCE = 4,     /* Poisson events, a (> 0) per particle per unit physical
                             * time: a uniform particle's velocity becomes b e (e a
                             * uniform direction) relative to the centre of mass,
                             * which stays at rest; b physical (c = 0) or in units of
                             * the current v0 (c = 1).  Needs fields b and c. */
  DSMC_FLOW_RADIAL = 5      /* dv/dt = a |v|^(b-1) v per particle (a > 0, b >= 0, b != 1);
                             * the centre-of-mass velocity it creates is removed at
                             * each normalisation.  Needs field b. */
} dsmc_flow_kind;

typedef struct dsmc_flow_info {
  uint32_t struct_size; /* sizeof as the library compiled it */
  int kind;             /* dsmc_flow_kind */
  double a;             /* the flow's parameter (see the kinds) */
  double b, c;          /* appended (DSMC_HAS_FIELD): the kind's further parameters */
} dsmc_flow_info;

/* A plugin may read a field of a ctx or job only if the library's struct has
 * it: DSMC_HAS_FIELD(job, dsmc_collide_job, log_scale). */
#define DSMC_HAS_FIELD(ptr, type, field) \
  ((ptr)->struct_size >= offsetof(type, field) + sizeof((ptr)->field))

typedef struct dsmc_plugin {
  uint32_t abi_version; /* DSMC_ABI_VERSION */
  uint32_t struct_size; /* sizeof(dsmc_plugin) as compiled */
  int kind;             /* dsmc_plugin_kind */
  const char *name;
  const char *summary;  /* one line */
  const dsmc_param_spec *params; /* terminated by DSMC_PARAM_END */
  int (*init)(const dsmc_plugin_ctx *ctx, void **state); /* kernels: fill ctx->kinfo */
  void (*destroy)(void *state);                          /* optional */
  /* kernels, optional: a batch of candidates by the plugin's own rule.  NULL:
   * the library's loop for the power law in kinfo. */
  int (*collide)(void *state, dsmc_collide_job *job);
  /* forcings (advance required for DSMC_PLUGIN_FORCING) */
  int (*advance)(void *state, dsmc_forcing_job *job);
  /* optional: largest stable physical dt for the current velocities
   * (job->dt unused); return INFINITY when there is no limit. */
  double (*max_dt)(void *state, const dsmc_forcing_job *job);
  /* ---- end of the first sized descriptor (DSMC_PLUGIN_V1_SIZE) ---- */
  /* 0: the plugin does not use dsmc-sdk.h; else the DSMC_SDK_VERSION it
   * was built with (the loader refuses another one). */
  uint32_t sdk_version;
  /* ---- appended after the first sized descriptor ---- */
  /* optional, any kind (snapshots, dsmc_sim_snapshot): the part of the
   * plugin's state that changes during a run, as bytes.  save writes at most
   * cap bytes to buf and returns the number it needs (buf may be NULL with
   * cap 0 to ask); restore gets those bytes back for a state fresh from
   * init with the same parameters and returns 0 or a negative DSMC_E*.  A
   * plugin whose state init fixes for good needs neither.  An older
   * plugin's descriptor reads them as NULL. */
  size_t (*save)(const void *state, void *buf, size_t cap);
  int (*restore)(void *state, const void *buf, size_t len);
  /* forcings, optional (appended): states the closed-form flow, called once
   * after init; NULL or kind DSMC_FLOW_NONE: splitting through advance. */
  int (*flow)(void *state, dsmc_flow_info *out);
  /* forcings, optional (appended): the expected work of one advance over
   * job->dt from the state in job, in particle updates (one particle given a
   * new velocity: a few random numbers and d components).  Read only by the
   * cost estimate before a run (dsmc_sim_run_cost), never during it.  NULL
   * (an older plugin too): N updates per sub-step, one pass over every
   * particle.  A forcing whose work grows with its parameters (source: rate
   * N dt events) gives it, so that an absurd scene is refused up front. */
  double (*cost)(void *state, const dsmc_forcing_job *job);
} dsmc_plugin;

/* Frozen: the smallest descriptor the loader accepts (fields up to max_dt). */
#define DSMC_PLUGIN_V1_SIZE (offsetof(dsmc_plugin, max_dt) + sizeof(((dsmc_plugin *)0)->max_dt))

/* dsmc-sdk.h redefines this to its DSMC_SDK_VERSION. */
#ifndef DSMC_PLUGIN_SDK_
#define DSMC_PLUGIN_SDK_ 0u
#endif
#define DSMC_PLUGIN_HEADER \
  .abi_version = DSMC_ABI_VERSION, .struct_size = sizeof(dsmc_plugin), \
  .sdk_version = DSMC_PLUGIN_SDK_
#define DSMC_PLUGIN(name) \
  extern const dsmc_plugin name##_LTX_dsmc_plugin; \
  const dsmc_plugin name##_LTX_dsmc_plugin

#ifdef __cplusplus
}
#endif
#endif
