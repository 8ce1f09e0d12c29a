/* The sim stage: a running simulation, its flows, observers and snapshots. Not installed. */
#ifndef DSMC_SIM_H
#define DSMC_SIM_H

#include "scene/scene.h"
#include "collide/collide.h"
#include "flows/flows.h"
#include "core/store.h"
#include "theory/theory.h"
#include <gsl/gsl_histogram.h>
#include <signal.h>

typedef struct dsmc_forcing_inst {
  const dsmc_plugin *desc;
  const char *name;
  void *state;
  gsl_rng *rng;
} dsmc_forcing_inst;



/* Decimated history of the run for the stability monitor (monitor.c):
 * every stride-th record call is kept; when full, every other sample is
 * dropped and stride doubles.  `last` is always the latest call. */
typedef struct dsmc_monitor {
  double coll[DSMC_MONITOR_SAMPLES], log_t[DSMC_MONITOR_SAMPLES], log_v0[DSMC_MONITOR_SAMPLES];
  size_t count;
  uint64_t stride, calls;
  double last_coll, last_log_t, last_log_v0;
} dsmc_monitor;
void dsmc__monitor_record(dsmc_sim *sim, double log_v0);
/* The monitor's part of a snapshot, and its reading (a corrupt sample
 * count is an error naming path; 0 otherwise). */
void dsmc__monitor_save(FILE *fp, const dsmc_monitor *m);
int dsmc__monitor_restore(struct reader *r, dsmc_monitor *m, char *err, const char *path);

struct dsmc_sim {
  int d;
  size_t n;
  dsmc_store store;   /* velocities, scale, tracked energy, speed bound */
  double log_time;    /* ln of physical time */
  double alpha, p;
  /* kernel */
  dsmc_loaded_plugin kernel_lp;
  const dsmc_plugin *kernel;
  void *kernel_state;
  dsmc_kernel_info kinfo;
  double beta_sigma;  /* <|g_hat.n|^sigma> over the sphere, for the library's loop */
  gsl_rng *kernel_rng;
  dsmc_pairsel pairsel; /* the library loop's exact pair selection, kept across batches */
  dsmc_blocks blocks; /* the threads of the uniform loop and its block's scratch */
  int counter_numbers; /* the uniform loop draws per candidate ([system] numbers) */
  /* forcings */
  dsmc_loaded_plugin *forcing_lp;
  dsmc_forcing_inst *forcings;
  size_t nforcings;
  /* closed-form flows (flows.c), instead of splitting: */
  const dsmc_flow_ops *flow; /* the exact flow's kind (NULL: none) */
  void *flow_state;   /* and its state, one of: */
  dsmc_lazy lazy;     /* a Brownian or radial flow applied lazily (lazy.active) */
  dsmc_scale_flow scale; /* a scale flow on log_scale (scale.kind, 0: none) */
  dsmc_source_flow source; /* Poisson source events between batches (source.active) */
  double dt;          /* splitting step (physical), forcings only */
  double dt_collisions; /* or the step in mean free times (0: use dt) */
  /* the step, chosen at create: pure collisions or Strang splitting */
  int (*advance)(dsmc_sim *sim, double duration, double until_collisions);
  gsl_rng *obs_rng;   /* observation stream (pair sampling) */
  /* counters */
  double ncoll, ncand;
  /* the same for each loop a batch may take (0: uniform, lazy or the
   * kernel's own; 1: speed classes or cells): a stalled batch's yardstick */
  double path_coll[2], path_cand[2];
  double energy_lost, energy_injected;
  dsmc_work work;
  dsmc_plan run_plan; /* the scene's plan, copied at create, for the run stage (dsmc__sim_plan) */
  dsmc_monitor mon;   /* stability monitor history */
  const volatile sig_atomic_t *stop; /* host's stop flag, during dsmc_sim_run */
  char *scene_text;   /* the effective scene (dsmc_scene_format), for provenance and snapshots */
  struct dsmc_weights *weights; /* the weighted mode ([weights], sim/weighted.h), or NULL */
  char err[DSMC_ERRLEN];
};

/* ---- what the run stage asks of a sim (create.c) ---- */
/* The plan of the scene the sim was created from (read-only). */
const dsmc_plan *dsmc__sim_plan(const dsmc_sim *sim);
/* The host's stop flag the steps look at (NULL: none). */
void dsmc__sim_set_stop(dsmc_sim *sim, const volatile sig_atomic_t *stop);

/* The cores this process may run on (threads.c; 1 without OpenMP). */
int dsmc__cores(void);

/* Collisions per particle per unit time at ln v0 (Maxwellian estimate; splitting.c). */
double dsmc__collision_rate(const dsmc_sim *sim, double log_v0);

/* ---- the step pipeline (create.c, step.c, batch.c, normalise.c, splitting.c) ---- */
/* The three ways to advance (sim->advance), chosen at create: pure
 * collisions, collisions with exact flows, or Strang splitting. */
int dsmc__collide_for(dsmc_sim *sim, double duration, double until_cpp);
int dsmc__exact_for(dsmc_sim *sim, double duration, double until_cpp);
int dsmc__strang_for(dsmc_sim *sim, double duration, double until_cpp);
/* Collision batches up to a physical duration or an absolute count in
 * collisions per particle; *elapsed (may be NULL) gets the physical time. */
int dsmc__collide_run(dsmc_sim *sim, double duration, double until_cpp, double *elapsed);
/* 1 when the count until_cpp (collisions per particle) is met to the nearest collision. */
int dsmc__count_reached(const dsmc_sim *sim, double until_cpp);
/* One collision batch: at most `max_coll` collisions and `dt_phys` of
 * physical time (either may be infinite); *used gets the physical time used. */
int dsmc__collide_batch(dsmc_sim *sim, double dt_phys, uint64_t max_coll, double *used);
/* Whether the batch about to run needs a normalisation pass (normalise.c),
 * and the pass (the flow's own, if it has one); the pass returns the new vmax. */
int dsmc__needs_normalise(const dsmc_sim *sim);
double dsmc__normalise(dsmc_sim *sim);

/* ---- snapshots in memory (snapshot.c), for the run's checkpoints ---- */
/* The whole snapshot file into *buf (malloc'd). */
int dsmc__snapshot_encode(const dsmc_sim *sim, char **buf, size_t *len);
/* A new sim from a snapshot file's bytes; path names it in messages. */
int dsmc__snapshot_decode(const unsigned char *buf, size_t len, const char *path,
                          dsmc_sim **out, char *err);
/* Writes buf to a mkstemp temporary beside path, syncs, renames over path:
 * path holds the old bytes or the new ones, never a mix. */
int dsmc__write_atomically(const char *path, const char *buf, size_t len, char *err);
/* A regular file's bytes into *buf (malloc'd, one spare byte); anything else at
 * path (a FIFO, a device, a folder) is refused without waiting on it. */
int dsmc__read_whole_file(const char *path, unsigned char **buf, size_t *len, char *err);

/* ---- closed-form flows (flows.c) ---- */
/* Chooses an exact flow when every forcing states one that can be applied
 * so (one Brownian, radial, source or scale flow) and the scene does not
 * ask for splitting; sets sim->flow and its state.  Returns 1 if chosen,
 * -1 when out of memory. */
int dsmc__flows_choose(dsmc_sim *sim);
/* The sim as its flow sees it. */
dsmc_flow_ctx dsmc__flow_ctx(dsmc_sim *sim);
/* Brings every particle up to date and books the energy (between steps). */
void dsmc__flows_sync(dsmc_sim *sim);

/* ---- observation in one pass (observe.c, hist.c) ---- */
/* Moments <c^s[k]> into out (ns may be 0) and, if h, a histogram snapshot,
 * in one pass over the particles. */
int dsmc__observe_pass(dsmc_sim *sim, const double *s, size_t ns, double *out, dsmc_hist *h);
/* The pass itself on the sim's threads (observe-pass.c): sums of c^s[k]
 * over the particles into out, counts into bins (NULL: none); the sums of
 * g^s[k] and their squares over `pairs` pairs of the observation stream.
 * The same bytes for any thread count; DSMC_ENOMEM when scratch is short. */
int dsmc__observe_threads(dsmc_sim *sim, const double *s, size_t ns, double *out,
                          gsl_histogram *bins);
int dsmc__pair_sums_threads(dsmc_sim *sim, const double *s, size_t ns, size_t pairs, double *sum,
                            double *sum2);
void dsmc__hist_snapshot(dsmc_hist *h, double n);
/* The accumulated counts (*bins of them), snapshots and samples, to read or
 * put back (the run's checkpoints). */
double *dsmc__hist_accumulators(dsmc_hist *h, size_t *bins, double **snapshots,
                                double **samples);

#endif
