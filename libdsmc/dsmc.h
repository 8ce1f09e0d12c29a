/* libdsmc: Direct Simulation Monte Carlo of the homogeneous inelastic
 * Boltzmann equation (Ernst, Trizac, Barrat).  This is the one public header.
 *
 * Lifecycle: build or load a scene -> create a sim from it -> step -> observe
 * -> destroy.  Every function returns 0 or a negative DSMC_E* status; the
 * detail (file:line, parameter, allowed range) is in the object's message,
 * read with dsmc_scene_errmsg() / dsmc_sim_errmsg().  The library never
 * prints, exits or aborts. */
#ifndef DSMC_H
#define DSMC_H

#include <stddef.h>
#include <stdint.h>
#include <stdio.h>

#ifdef __cplusplus
extern "C" {
#endif

#define DSMC_VERSION_MAJOR 0
#define DSMC_VERSION_MINOR 1
#define DSMC_VERSION_PATCH 0
#define DSMC_VERSION_STRING "0.1.0"
#define DSMC_VERSION_NUMBER \
  (DSMC_VERSION_MAJOR * 10000 + DSMC_VERSION_MINOR * 100 + DSMC_VERSION_PATCH)

/* Run-time version; dsmc_version_check() fails when the header a program was
 * compiled against has another major version than the library it runs with. */
int dsmc_version(void);
const char *dsmc_version_string(void);
#define dsmc_version_check() (dsmc_version() / 10000 == DSMC_VERSION_MAJOR ? 0 : DSMC_EVERSION)

/* ---- status codes ------------------------------------------------------- */
enum {
  DSMC_OK = 0,
  DSMC_EINVAL = -1,    /* bad argument or parameter value */
  DSMC_ENOMEM = -2,    /* out of memory */
  DSMC_ESCENE = -3,    /* malformed scene (syntax, unknown key) */
  DSMC_ERANGE = -4,    /* parameter outside its allowed range */
  DSMC_ENOPLUGIN = -5, /* plugin not found or cannot be opened */
  DSMC_EABI = -6,      /* plugin ABI mismatch or bad descriptor */
  DSMC_EIO = -7,       /* file could not be read or written */
  DSMC_ENUMERIC = -8,  /* numerical failure (non-finite value, no root) */
  DSMC_EVERSION = -9,  /* header / library version mismatch */
  DSMC_EUNSTABLE = -10 /* the dynamics has no steady state (b < 0) */
};
const char *dsmc_strerror(int status);

/* ---- scenes --------------------------------------------------------------
 * A scene is INI text (see doc/scene.md):
 *   [system]            dim, particles, seed, stream, init
 *   [kernel NAME]       alpha and the kernel plugin's parameters
 *   [forcing NAME]      the forcing plugin's parameters (any number of them)
 *   [run]               collisions (per particle) or duration, dt
 *   [observe]           every, moments, pair_moments, histogram, ...
 * Plugin sections are checked against the plugin's parameter table as they
 * are read, so an unknown key or a value out of range names its line. */
typedef struct dsmc_scene dsmc_scene;

int dsmc_scene_new(dsmc_scene **out);
int dsmc_scene_load_file(dsmc_scene *sc, const char *path);
int dsmc_scene_load_string(dsmc_scene *sc, const char *text, const char *origin);
/* Set one key; section as in the file ("system", "kernel hard", ...).
 * Later sets of the same key override earlier ones. */
int dsmc_scene_set(dsmc_scene *sc, const char *section, const char *key, const char *value);
/* "key=value" (for system/run/observe keys, or section.key=value, e.g.
 * "kernel.alpha=0.5" applies to the scene's kernel section). */
int dsmc_scene_set_override(dsmc_scene *sc, const char *assignment);
/* Checks the whole scene (required keys, cross-key constraints). */
int dsmc_scene_validate(dsmc_scene *sc);
const char *dsmc_scene_errmsg(const dsmc_scene *sc);
void dsmc_scene_free(dsmc_scene *sc);

/* Read back a key's value as text (NULL if unset): the scene is also how a
 * host or the theory module learns d, alpha, the kernel, the forcings. */
const char *dsmc_scene_get(const dsmc_scene *sc, const char *section, const char *key);
/* Plugin sections in file order: kind is "kernel" or "forcing". */
size_t dsmc_scene_plugin_count(const dsmc_scene *sc, const char *kind);
const char *dsmc_scene_plugin_name(const dsmc_scene *sc, const char *kind, size_t i);
/* A plugin parameter as a number: the scene's value or the plugin's default. */
int dsmc_scene_plugin_param(const dsmc_scene *sc, const char *kind, size_t i,
                            const char *key, double *value);

/* ---- simulations --------------------------------------------------------- */
typedef struct dsmc_sim dsmc_sim;

/* Creates a sim: validates the scene if needed, instantiates exactly the
 * plugins the scene names, draws the initial velocities (physical v0 = 1),
 * assembles the step pipeline.  The scene may be freed afterwards. */
int dsmc_sim_create(dsmc_scene *sc, dsmc_sim **out);
void dsmc_sim_free(dsmc_sim *sim);
const char *dsmc_sim_errmsg(const dsmc_sim *sim);

/* Advance by a physical duration, or until the collisions per particle
 * (2 x accepted collisions / N, counted from the start) reach a target. */
int dsmc_sim_step(dsmc_sim *sim, double duration);
int dsmc_sim_step_collisions(dsmc_sim *sim, double per_particle);

/* Out-structs (dsmc_state, dsmc_work, dsmc_stability) grow by appending
 * fields.  The caller passes the size it was compiled with and the library
 * writes min(size, its own sizeof), so a host built against an older header
 * is never overrun; the macros dsmc_sim_state(), dsmc_sim_work() and
 * dsmc_sim_stability() pass sizeof *(out) for you.  Bindings that cannot use
 * the macros (e.g. through dlsym) call the *_sized functions.
 *
 * The state of a sim.  Physical quantities that can over/underflow a double
 * in very long free-cooling runs are also given as logarithms. */
typedef struct dsmc_state {
  int dim;
  size_t particles;
  double time;             /* physical time (may be +Inf after ~1e300) */
  double log_time;         /* ln(time), -Inf at t = 0 */
  double collisions;       /* collisions per particle so far */
  double temperature;      /* granular temperature <v^2>/d (physical) */
  double log_v0;           /* ln v0, <v^2> = (d/2) v0^2 */
  double candidates;       /* candidate pairs tried so far */
  double accepted;         /* accepted collisions so far */
  double energy_lost;      /* sum over collisions of d<v^2>, physical, per particle */
  double energy_injected;  /* sum over forcings of d<v^2>, physical, per particle */
} dsmc_state;
int dsmc_sim_state_sized(const dsmc_sim *sim, dsmc_state *st, size_t size);
#define dsmc_sim_state(sim, st) dsmc_sim_state_sized((sim), (st), sizeof *(st))

/* How much work each part of the pipeline has done: a part the scene does
 * not use stays at zero (tests check this). */
typedef struct dsmc_work {
  uint64_t batches;       /* collision batches */
  uint64_t forcing_calls; /* forcing sub-steps, summed over forcings */
  uint64_t moment_evals;  /* <c^s> evaluations (each one pass over N) */
  uint64_t pair_evals;    /* pair-moment estimates */
  uint64_t hist_evals;    /* histogram snapshots */
  uint64_t over_bound;    /* candidates whose rate exceeded the bound they were drawn
                           * with (pair selection that follows the kernel): a defect if > 0 */
  uint64_t flow_touches;  /* exact Brownian flow: rows brought up to date by the loop */
  uint64_t flow_flushes;  /* exact Brownian flow: passes that brought everyone up to date */
} dsmc_work;
int dsmc_sim_work_sized(const dsmc_sim *sim, dsmc_work *w, size_t size);
#define dsmc_sim_work(sim, w) dsmc_sim_work_sized((sim), (w), sizeof *(w))

/* Observers read the particles and count their work in dsmc_work, hence
 * the non-const sim. */
/* Scaled moments <c^s>, c = v / v0, for each s[k]; s may be any real > -d. */
int dsmc_sim_moments(dsmc_sim *sim, const double *s, size_t n, double *out);
/* Sonine coefficient a2 = d/(d+2) <c^4>/<c^2>^2 - 1. */
int dsmc_sim_a2(dsmc_sim *sim, double *a2);
/* Pair moments <<g^s>> of scaled relative speeds, from `pairs` random
 * distinct pairs drawn from the sim's observation stream; err gets the
 * standard error (may be NULL). */
int dsmc_sim_pair_moments(dsmc_sim *sim, const double *s, size_t n, size_t pairs,
                          double *out, double *err);
/* The scaled velocities c_i = v_i / v0 (N x dim, row-major) into caller memory. */
int dsmc_sim_velocities(const dsmc_sim *sim, double *c, size_t len);
/* Replace the velocities (physical units); total momentum is removed. */
int dsmc_sim_set_velocities(dsmc_sim *sim, const double *v, size_t len);

/* ---- speed histogram ------------------------------------------------------
 * f(c) on logarithmic bins, normalised as a d-dimensional density
 * (integral of f over d^d c is 1), accumulated over snapshots. */
typedef struct dsmc_hist dsmc_hist;
int dsmc_hist_new(int dim, double cmin, double cmax, int bins_per_decade, dsmc_hist **out);
void dsmc_hist_free(dsmc_hist *h);
int dsmc_hist_accumulate(dsmc_hist *h, dsmc_sim *sim);
size_t dsmc_hist_bins(const dsmc_hist *h);
/* Bin k: edges, density f, its standard error (Poisson), raw count. */
int dsmc_hist_bin(const dsmc_hist *h, size_t k, double *lo, double *hi, double *f,
                  double *err, double *count);
double dsmc_hist_snapshots(const dsmc_hist *h);

/* ---- running a whole scene -------------------------------------------------
 * Runs the scene's [run] and [observe] sections and writes TSV files into
 * outdir (created if missing): timeseries.tsv, histogram.tsv.  Each file is
 * written to a temporary name and renamed, so no half-written file is left.
 * progress (may be NULL) is called after each observation with the fraction
 * done. */
typedef void (*dsmc_progress_fn)(double fraction, const dsmc_state *st, void *user_data);
int dsmc_sim_run(dsmc_sim *sim, const char *outdir, dsmc_progress_fn progress, void *user_data);

/* ---- plugins --------------------------------------------------------------- */
/* A statically linked host (or one built with libtool -dlpreopen) registers
 * its preloaded plugins with
 *     #include <ltdl.h>
 *     dsmc_plugins_preload(lt_preloaded_symbols);
 * before creating scenes; preloaded plugins are found before any file. */
int dsmc_plugins_preload(const void *lt_symlist);
/* Lists every plugin found (preloaded first, then $DSMC_PLUGIN_PATH, then the
 * installed directory) with its parameters, as text to `out`. */
int dsmc_plugins_list(FILE *out);
/* Prints one plugin's summary and parameter table. */
int dsmc_plugin_help(const char *name, FILE *out, char *err, size_t errlen);

/* ---- stability monitor ----------------------------------------------------
 * The sim keeps a decimated history of (collisions per particle, ln t,
 * ln v0), sampled after every Strang step (forced runs) or collision batch
 * (free cooling), at most DSMC_MONITOR_SAMPLES samples spread over the whole
 * run.  dsmc_sim_stability() fits ln v0 against collisions per particle over
 * the later half of that history:
 *   STEADY        ln v0 changes by less than 0.05 (or by less than 4 of its
 *                 block-estimated standard errors) across the window;
 *   HEATING / COOLING  it drifts: the temperature grows or decays without
 *                 bound.  runaway = 0: at a constant rate per collision (a
 *                 scaling state: free cooling, or the marginal b = 0);
 *                 runaway = 1: the rate per collision is growing (finite-time
 *                 blow-up, the seed's b < 0 heating branch);
 *   UNDETERMINED  fewer than 16 samples.
 * A sim whose step failed (e.g. DSMC_EUNSTABLE from a runaway forcing) keeps
 * its history, so the verdict can be read afterwards. */
#define DSMC_MONITOR_SAMPLES 512
enum {
  DSMC_STABILITY_UNDETERMINED = 0,
  DSMC_STABILITY_STEADY = 1,
  DSMC_STABILITY_COOLING = 2, /* cooling without bound */
  DSMC_STABILITY_HEATING = 3  /* heating without bound */
};
typedef struct dsmc_stability {
  int verdict;          /* DSMC_STABILITY_* */
  int runaway;          /* 1: |d ln v0 / d collision| grows (b < 0 blow-up) */
  size_t samples;       /* samples in the history */
  double window;        /* collisions per particle spanned by the fit window */
  double change;        /* ln v0 change across the window (fit) */
  double change_err;    /* its standard error (batch means over 8 blocks) */
  double rate;          /* d ln v0 / d(collisions per particle), whole window */
  double rate_early;    /* the same over the first half of the window */
  double rate_late;     /* and over the second half */
} dsmc_stability;
int dsmc_sim_stability_sized(const dsmc_sim *sim, dsmc_stability *out, size_t size);
#define dsmc_sim_stability(sim, out) dsmc_sim_stability_sized((sim), (out), sizeof *(out))
/* "steady", "cooling without bound", ...: a one-line summary into buf. */
const char *dsmc_stability_format(const dsmc_stability *s, char *buf, size_t len);

#include <dsmc-theory.h>

#ifdef __cplusplus
}
#endif
#endif
