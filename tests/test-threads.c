/* Threads: sims share nothing, and creating or stepping one changes no
 * process-wide state.
 * - Two sims (hard-sphere free cooling; Maxwell molecules under white
 *   noise) are each created, stepped and observed in their own pthread,
 *   both at once, twice over; every result (state, work counters, moments,
 *   pair moments from the observation stream, internal velocities) is
 *   byte-identical to what the same sims give one after the other.
 * - GSL's error handler is process-wide: this program defines its own
 *   gsl_set_error_handler and gsl_set_error_handler_off, which the library's
 *   calls then reach (the executable's symbols come first), and counts
 *   them: creating, stepping, observing, running and freeing a sim must not
 *   call either. */
#include <dsmc.h>
#include <gsl/gsl_errno.h>
#include <pthread.h>
#include <string.h>

#include "tap.h"
#include "testutil.h"

static int handler_calls = 0;
gsl_error_handler_t *gsl_set_error_handler(gsl_error_handler_t *h) {
  (void)h;
  __atomic_add_fetch(&handler_calls, 1, __ATOMIC_SEQ_CST);
  return NULL;
}
gsl_error_handler_t *gsl_set_error_handler_off(void) {
  __atomic_add_fetch(&handler_calls, 1, __ATOMIC_SEQ_CST);
  return NULL;
}

static const char *const scenes[2] = {
    "[system]\ndim = 3\nparticles = 3000\nseed = 21\n[kernel hard]\nalpha = 0.7\n",
    "[system]\ndim = 2\nparticles = 3000\nseed = 22\n[kernel maxwell]\nalpha = 0.5\n"
    "[forcing wn]\nD = 0.2\n[run]\ndt_collisions = 0.2\n"};

#define NPART 3000
#define MAXD 3

typedef struct result {
  int status;
  dsmc_state state;
  dsmc_work work;
  double moments[3], pairs[2], pair_err[2];
  double u[NPART * MAXD], log_scale;
} result;

typedef struct job {
  const char *scene;
  result *out;
} job;

static void *work(void *arg) {
  job *j = arg;
  result *r = j->out;
  memset(r, 0, sizeof *r);
  dsmc_scene *sc;
  dsmc_sim *sim = NULL;
  r->status = dsmc_scene_new(&sc);
  if (!r->status) r->status = dsmc_scene_load_string(sc, j->scene, "thread");
  if (!r->status) r->status = dsmc_sim_create(sc, &sim);
  dsmc_scene_free(sc);
  const double s[3] = {1, 4, 6}, g[2] = {1, 3};
  for (int k = 0; k < 4 && !r->status; k++) {
    r->status = dsmc_sim_step_collisions(sim, 2.0);
    if (!r->status) r->status = dsmc_sim_moments(sim, s, 3, r->moments);
    if (!r->status) r->status = dsmc_sim_pair_moments(sim, g, 2, 5000, r->pairs, r->pair_err);
  }
  if (!r->status) {
    dsmc_sim_state(sim, &r->state);
    dsmc_sim_work(sim, &r->work);
    r->status = dsmc_sim_velocities_internal(sim, r->u, NPART * MAXD, &r->log_scale);
  }
  dsmc_sim_free(sim);
  return NULL;
}

static result alone[2], together[2];

/* field by field: struct padding need not compare equal */
static int same(const result *a, const result *b) {
  const dsmc_state *x = &a->state, *y = &b->state;
  return a->status == b->status && x->dim == y->dim && x->particles == y->particles &&
         !memcmp(&x->time, &y->time, (size_t)((const char *)(&x->energy_injected + 1) - (const char *)&x->time)) &&
         !memcmp(&a->work, &b->work, sizeof a->work) &&
         !memcmp(a->moments, b->moments, sizeof a->moments) &&
         !memcmp(a->pairs, b->pairs, sizeof a->pairs) &&
         !memcmp(a->pair_err, b->pair_err, sizeof a->pair_err) &&
         !memcmp(a->u, b->u, sizeof a->u) && a->log_scale == b->log_scale;
}

int main(void) {
  for (int k = 0; k < 2; k++) {
    job j = {scenes[k], &alone[k]};
    work(&j);
    tap_ok(alone[k].status == 0 && alone[k].state.collisions >= 8,
           "sim %d alone: status %d, %.3f collisions per particle", k, alone[k].status,
           alone[k].state.collisions);
  }
  for (int round = 0; round < 2; round++) {
    pthread_t t[2];
    job j[2] = {{scenes[0], &together[0]}, {scenes[1], &together[1]}};
    int started = 1;
    for (int k = 0; k < 2; k++) started = started && !pthread_create(&t[k], NULL, work, &j[k]);
    for (int k = 0; k < 2; k++) pthread_join(t[k], NULL);
    for (int k = 0; k < 2; k++)
      tap_ok(started && together[k].status == 0 &&
                 same(&together[k], &alone[k]),
             "round %d, sim %d in a thread beside the other: results byte-identical to it "
             "alone (T = %.10g)",
             round, k, together[k].state.temperature);
  }
  /* the whole-scene path too: dsmc_sim_run with a histogram */
  char dir[] = "/tmp/dsmc-test-threads-XXXXXX";
  int made = mkdtemp(dir) != NULL;
  dsmc_sim *sim = test_sim("[system]\ndim = 2\nparticles = 200\n[kernel hard]\n"
                           "[run]\ncollisions = 2\n[observe]\nhistogram = yes\n");
  int st = made ? dsmc_sim_run(sim, dir, NULL, NULL) : DSMC_EIO;
  dsmc_sim_free(sim);
  test_rm_run(dir);
  tap_ok(st == 0 && handler_calls == 0,
         "creating, stepping, observing, running and freeing sims never touched GSL's "
         "process-wide error handler (%d calls)",
         handler_calls);
  return tap_done();
}
