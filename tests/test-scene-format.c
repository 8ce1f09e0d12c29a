/* dsmc_scene_format: the effective scene as INI text.
 * - format -> parse -> format is a fixed point (same text, byte for byte);
 * - the text holds every key, the defaults included (seed, init, alpha,
 *   the plugins' parameter defaults, observe.every = length / 100, ...);
 * - a sim created from the text evolves bit for bit like one created from
 *   the original scene: same velocities, time and counters after stepping;
 * - values that need 17 digits (0.1 + 0.2, 1/3) survive the round trip;
 * - an unvalidated scene is refused (DSMC_EINVAL), not half-formatted. */
#include <dsmc.h>
#include <string.h>

#include "tap.h"
#include "testutil.h"

static dsmc_scene *scene_from(const char *text) {
  dsmc_scene *sc;
  if (dsmc_scene_new(&sc) || dsmc_scene_load_string(sc, text, "test") ||
      dsmc_scene_validate(sc)) {
    printf("Bail out! scene failed: %s\n", dsmc_scene_errmsg(sc));
    exit(1);
  }
  return sc;
}

static char *format(dsmc_scene *sc) {
  char *text = NULL;
  int st = dsmc_scene_format(sc, &text);
  if (st || !text) {
    printf("Bail out! format failed: %d\n", st);
    exit(1);
  }
  return text;
}

/* Steps both sims the same way and compares them bit for bit. */
static int same_evolution(dsmc_scene *a, dsmc_scene *b, int by_collisions) {
  dsmc_sim *sa, *sb;
  if (dsmc_sim_create(a, &sa) || dsmc_sim_create(b, &sb)) return 0;
  int same = 1;
  for (int k = 0; k < 3 && same; k++) {
    int s1 = by_collisions ? dsmc_sim_step_collisions(sa, 1) : dsmc_sim_step(sa, 0.5);
    int s2 = by_collisions ? dsmc_sim_step_collisions(sb, 1) : dsmc_sim_step(sb, 0.5);
    dsmc_state x, y;
    dsmc_sim_state(sa, &x);
    dsmc_sim_state(sb, &y);
    size_t len = x.particles * (size_t)x.dim;
    double *va = malloc(len * sizeof *va), *vb = malloc(len * sizeof *vb);
    dsmc_sim_velocities(sa, va, len);
    dsmc_sim_velocities(sb, vb, len);
    same = !s1 && !s2 && x.time == y.time && x.collisions == y.collisions &&
           x.log_v0 == y.log_v0 && x.candidates == y.candidates &&
           x.energy_injected == y.energy_injected && memcmp(va, vb, len * sizeof *va) == 0;
    if (s1 || s2) tap_diag("step failed: %s / %s", dsmc_sim_errmsg(sa), dsmc_sim_errmsg(sb));
    free(va);
    free(vb);
  }
  dsmc_sim_free(sa);
  dsmc_sim_free(sb);
  return same;
}

static void check_round_trip(const char *name, const char *text, int by_collisions,
                             const char *const *must_have) {
  dsmc_scene *a = scene_from(text);
  char *t1 = format(a);
  dsmc_scene *b = scene_from(t1);
  char *t2 = format(b);
  tap_ok(strcmp(t1, t2) == 0, "%s: format -> parse -> format is a fixed point", name);
  int all = 1;
  for (const char *const *m = must_have; *m; m++)
    if (!strstr(t1, *m)) {
      tap_diag("%s: missing '%s' in:\n%s", name, *m, t1);
      all = 0;
    }
  tap_ok(all, "%s: every key present, defaults included", name);
  tap_ok(same_evolution(a, b, by_collisions),
         "%s: a sim from the formatted text evolves bit for bit like the original", name);
  free(t1);
  free(t2);
  dsmc_scene_free(a);
  dsmc_scene_free(b);
}

int main(void) {
  static const char *const free_keys[] = {
      "[system]\ndim = 2\nparticles = 300\nseed = 1\nstream = 0\nnumbers = sequential\ninit = maxwell\n",
      "[kernel hard]\nalpha = 0.8\n",
      "[run]\ncollisions = 3\nflows = exact\nforce = 0\ncheckpoint_every = 0\n"
      "cell_memory = 4000000000\n",
      "[observe]\nevery = 0.03\nmoments =\npair_moments =\npairs = 100000\n"
      "a2 = no\nhistogram = no\nhist_from = 0\nhist_min = 0.001\nhist_max = 100\n"
      "hist_bins = 20\n",
      NULL};
  check_round_trip("free cooling, defaults",
                   "[system]\ndim=2\nparticles=300\n[kernel hard]\nalpha=0.8\n[run]\n"
                   "collisions=3\n",
                   1, free_keys);

  /* a plugin with parameters (custom: nu, sigma, gcut defaults), two
   * forcings in scene order, a physical dt and every observable */
  static const char *const forced_keys[] = {
      "[system]\ndim = 3\nparticles = 200\nseed = 7\nstream = 0\nnumbers = sequential\ninit = shell\n",
      "[kernel custom]\nalpha = 0.3333333333333333\nnu = 0.5\nsigma = 1\n"
      "gcut = 0.05\n",
      "\n[forcing wn]\nD = 0.30000000000000004\n",
      "[forcing gaussian]\nv0 = 0\n",
      "[run]\nduration = 1.5\ndt = 0.01\nflows = exact\nforce = 0\ncheckpoint_every = 0\n"
      "cell_memory = 4000000000\n",
      "moments = 4 0.5 -1\n",
      "pair_moments = 3\n",
      "a2 = yes\nhistogram = yes\nhist_from = 0.5\n",
      NULL};
  check_round_trip("forced, custom kernel",
                   "[system]\ndim=3\nparticles=200\nseed=7\ninit=shell\n"
                   "[kernel custom]\nalpha=0.333333333333333314829616256247\nnu=0.5\n"
                   "[forcing wn]\nD=0.30000000000000004\n[forcing gaussian]\n"
                   "[run]\nduration=1.5\ndt=0.01\n"
                   "[observe]\nevery=0.25\nmoments=4 0.5 -1\npair_moments=3\npairs=500\n"
                   "a2=yes\nhistogram=yes\nhist_from=0.5\n",
                   0, forced_keys);

  /* run.flows = split must survive the formatter: a sim made from text
   * without it would run the exact flow instead of splitting */
  static const char *const dtc_keys[] = {
      "[run]\ncollisions = 2\ndt_collisions = 0.1\nflows = split\nforce = 0\n"
      "checkpoint_every = 5\ncell_memory = 1000000\n",
      NULL};
  check_round_trip("forced, dt in mean free times, split flows, checkpoints",
                   "[system]\ndim=2\nparticles=400\n[kernel maxwell]\nalpha=0.5\n"
                   "[forcing wn]\nD=0.05\n[run]\ncollisions=2\ndt_collisions=0.1\n"
                   "flows=split\ncheckpoint_every=5\ncell_memory=1e6\n",
                   1, dtc_keys);

  /* the overrides are part of the effective scene */
  dsmc_scene *sc = scene_from("[system]\ndim=2\nparticles=100\n[kernel hard]\n[run]\n"
                              "collisions=2\n");
  dsmc_scene_set_override(sc, "kernel.alpha=0.25");
  dsmc_scene_set_override(sc, "system.seed=42");
  char *text = NULL;
  tap_ok(dsmc_scene_format(sc, &text) == DSMC_EINVAL && text == NULL,
         "an unvalidated scene (set since validation) is refused with DSMC_EINVAL");
  dsmc_scene_validate(sc);
  text = format(sc);
  tap_ok(strstr(text, "alpha = 0.25\n") && strstr(text, "seed = 42\n"),
         "overrides appear in the formatted scene");
  free(text);
  dsmc_scene_free(sc);
  return tap_done();
}
