/* Run checkpoints through the library (dsmc_sim_run_with with
 * run.checkpoint_every, dsmc_run_resume), killed at exact points: a forked
 * child runs the scene and raises SIGKILL from its progress callback right
 * after observation j (at a checkpoint, between two, just before the next,
 * near the end), and the parent resumes the folder.  timeseries.tsv and
 * histogram.tsv must be byte-identical to the unbroken run's and the final
 * state (time, collisions, candidates, energies) exactly equal, for
 * - free cooling measured in collisions per particle and a white-noise run
 *   measured in physical time (the two schedules), and the Gaussian
 *   thermostat's exact flow (its target is fixed at the first step and must
 *   travel in the snapshot, not be fixed again at the resumed one);
 * - a sim the host stepped by hand before dsmc_sim_run_with, so that the
 *   schedule's origin is not zero and must come from the checkpoint;
 * - the host's stop flag instead of a kill (DSMC_EINTERRUPTED, the
 *   checkpoint kept), then a resume.
 * - a weighted run ([weights]: particles, weights, counters and the
 *   histogram's batch-means errors travel in the checkpoint).
 * A folder without checkpoint is DSMC_EIO with no sim and a message naming
 * the file; a checkpoint edited after its snapshot (the CRC made valid
 * again: a weighted run's bad batch-means record, bytes after a plain
 * run's snapshot) is refused by name. */
#include <dsmc.h>
#include <signal.h>
#include <string.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>
#include <zlib.h>

#include "tap.h"
#include "testutil.h"

static const struct {
  const char *name, *text;
} scenes[] = {
    {"free cooling, hard disks, by collisions",
     "[system]\ndim = 2\nparticles = 500\nseed = 11\n[kernel hard]\nalpha = 0.7\n"
     "[run]\ncollisions = 6\ncheckpoint_every = 7\n[observe]\nevery = 0.1\nmoments = 3\n"
     "pair_moments = 1\npairs = 2000\nhistogram = yes\nhist_from = 1\n"},
    {"white noise, Maxwell 3D, by duration",
     "[system]\ndim = 3\nparticles = 400\nseed = 12\n[kernel maxwell]\nalpha = 0.5\n"
     "[forcing wn]\nD = 0.3\n[run]\nduration = 3\ndt_collisions = 0.3\ncheckpoint_every = 7\n"
     "[observe]\nevery = 0.05\na2 = yes\nhistogram = yes\n"},
    {"Gaussian thermostat by its exact flow, hard disks (nu = 1)",
     "[system]\ndim = 2\nparticles = 400\nseed = 13\n[kernel hard]\nalpha = 0.6\n"
     "[forcing gaussian]\n[run]\ncollisions = 6\ndt = 0.05\ncheckpoint_every = 7\n"
     "[observe]\nevery = 0.1\nmoments = 4\n"},
    {"weighted Maxwell d = 1, Gaussian thermostat, histogram with batch-means errors",
     "[system]\ndim = 1\nparticles = 400\nseed = 14\n[kernel maxwell]\nalpha = 0.5\n"
     "[forcing gaussian]\n[run]\nduration = 6\ndt = 0.5\ncheckpoint_every = 7\n"
     "[observe]\nevery = 0.1\nmoments = 4\npair_moments = 1\npairs = 2000\nhistogram = yes\n"
     "hist_from = 0.5\nhist_min = 0.01\nhist_max = 100\n[weights]\nparticles = 900\n"
     "per_ln_c = 40\n"},
};
#define WEIGHTED 3 /* its histogram: 4 decades of 20 bins */
#define WEIGHTED_BINS 80
#define NOBS 60 /* every scene: 6 / 0.1 or 3 / 0.05 observations */
static const int kill_at[] = {7, 10, 20, 41};

static char *slurp_bytes(const char *path, size_t *len) {
  FILE *fp = fopen(path, "rb");
  if (!fp) return NULL;
  char *buf = NULL;
  FILE *out = open_memstream(&buf, len);
  int c;
  while ((c = fgetc(fp)) != EOF) fputc(c, out);
  fclose(fp);
  fclose(out);
  return buf;
}

static char *slurp(const char *dir, const char *name) {
  char path[4300];
  size_t len;
  snprintf(path, sizeof path, "%s/%s", dir, name);
  return slurp_bytes(path, &len);
}

/* Both there with the same bytes, or both absent. */
static int same_file(const char *a, const char *b, const char *name) {
  char *x = slurp(a, name), *y = slurp(b, name);
  int same = x && y ? !strcmp(x, y) : !x && !y;
  free(x);
  free(y);
  return same;
}

static int exists(const char *dir, const char *name) {
  char path[4300];
  snprintf(path, sizeof path, "%s/%s", dir, name);
  return access(path, F_OK) == 0;
}

static void rm_all(const char *dir) {
  char cmd[4400];
  snprintf(cmd, sizeof cmd, "rm -rf '%s'", dir);
  if (system(cmd) != 0) tap_diag("could not remove %s", dir);
}

typedef struct killer {
  double at;                        /* fraction after which to act */
  int by_kill;                      /* 1: SIGKILL, 0: the stop flag */
  volatile sig_atomic_t stop;
} killer;

static void progress(double fraction, const dsmc_state *st, void *user_data) {
  (void)st;
  killer *k = user_data;
  if (fraction < k->at - 1e-12) return;
  if (k->by_kill) raise(SIGKILL);
  k->stop = 1;
}

static dsmc_sim *new_sim(const char *text, double prestep) {
  dsmc_sim *sim = test_sim(text);
  if (prestep > 0 && dsmc_sim_step_collisions(sim, prestep)) {
    printf("Bail out! prestep: %s\n", dsmc_sim_errmsg(sim));
    exit(1);
  }
  return sim;
}

static int same_state(dsmc_sim *a, dsmc_sim *b) {
  dsmc_state x, y;
  dsmc_sim_state(a, &x);
  dsmc_sim_state(b, &y);
  return x.time == y.time && x.collisions == y.collisions && x.candidates == y.candidates &&
         x.accepted == y.accepted && x.log_v0 == y.log_v0 && x.energy_lost == y.energy_lost &&
         x.energy_injected == y.energy_injected;
}

/* Kills (or stops) a run of scene s at observation j, resumes it, compares. */
static void broken_run(size_t s, double prestep, int j, int by_kill, const char *ref,
                       dsmc_sim *ref_sim, const char *dir) {
  rm_all(dir);
  killer k = {.at = (double)j / NOBS, .by_kill = by_kill};
  dsmc_run_options opt = {.struct_size = sizeof opt, .progress = progress, .user_data = &k,
                          .stop = &k.stop};
  const char *how = by_kill ? "SIGKILL" : "stop flag";
  if (by_kill) {
    fflush(stdout);
    pid_t pid = fork();
    if (pid == 0) {
      dsmc_sim *sim = new_sim(scenes[s].text, prestep);
      dsmc_sim_run_with(sim, dir, &opt);
      _exit(0); /* the kill never came: the parent says so */
    }
    int status = 0;
    waitpid(pid, &status, 0);
    tap_ok(WIFSIGNALED(status) && WTERMSIG(status) == SIGKILL &&
               exists(dir, "checkpoint.dsmc") && !exists(dir, "timeseries.tsv"),
           "%s, prestep %g: killed after observation %d, a checkpoint and no finished file",
           scenes[s].name, prestep, j);
  } else {
    dsmc_sim *sim = new_sim(scenes[s].text, prestep);
    int st = dsmc_sim_run_with(sim, dir, &opt);
    tap_ok(st == DSMC_EINTERRUPTED && exists(dir, "checkpoint.dsmc") &&
               exists(dir, "timeseries.tsv"),
           "%s, prestep %g: the stop flag after observation %d ends it (interrupted, "
           "checkpoint kept)", scenes[s].name, prestep, j);
    dsmc_sim_free(sim);
  }
  dsmc_run_options ropt = {.struct_size = sizeof ropt};
  dsmc_sim *sim = NULL;
  char err[1024] = "";
  int st = dsmc_run_resume(dir, &ropt, &sim, err, sizeof err);
  if (st) tap_diag("resume: %s", err);

  tap_ok(st == 0 && sim && exists(dir, "timeseries.tsv") && same_file(ref, dir, "timeseries.tsv") &&
             same_file(ref, dir, "histogram.tsv") && same_file(ref, dir, "scene.ini"),
         "%s, prestep %g, %s at %d: resumed, the files are the unbroken run's byte for byte",
         scenes[s].name, prestep, how, j);
  tap_ok(sim && same_state(sim, ref_sim) && !exists(dir, "checkpoint.dsmc"),
         "%s, prestep %g, %s at %d: and the final state is exactly the same, no checkpoint left",
         scenes[s].name, prestep, how, j);
  dsmc_sim_free(sim);
}

/* The checkpoint's CRC-32 made valid again after an edit. */
static void reseal(unsigned char *b, size_t len) {
  uint32_t crc = (uint32_t)crc32(crc32(0L, Z_NULL, 0), b, (uInt)(len - 4));
  memcpy(b + len - 4, &crc, 4);
}

/* Resuming dir fails with DSMC_EIO, no sim, a message holding `want`. */
static void refused(const char *dir, const char *want, const char *what) {
  dsmc_sim *sim = (dsmc_sim *)1;
  char err[1024] = "";
  int st = dsmc_run_resume(dir, NULL, &sim, err, sizeof err);
  tap_ok(st == DSMC_EIO && sim == NULL && strstr(err, want) && strstr(err, "checkpoint.dsmc"),
         "%s: DSMC_EIO, no sim, the file named (%s)", what, err);
}

/* A weighted run's checkpoint ends with its histogram's batch-means record
 * (bins, blocks, block length, open count, the bins' counts and open
 * block, the blocks) before the CRC; a plain one ends with its snapshot.
 * Each edited (CRC made valid) is refused by name. */
static void damaged_records(const char *dir) {
  char path[4300];
  snprintf(path, sizeof path, "%s/checkpoint.dsmc", dir);
  for (int weighted = 0; weighted < 2; weighted++) {
    rm_all(dir);
    killer k = {.at = 20.0 / NOBS};
    dsmc_run_options opt = {.struct_size = sizeof opt, .progress = progress, .user_data = &k,
                            .stop = &k.stop};
    dsmc_sim *sim = new_sim(scenes[weighted ? WEIGHTED : 0].text, 0);
    dsmc_sim_run_with(sim, dir, &opt);
    dsmc_sim_free(sim);
    size_t len = 0;
    unsigned char *b = (unsigned char *)slurp_bytes(path, &len);
    if (!b) {
      tap_ok(0, "the stopped run left its checkpoint");
      continue;
    }
    size_t at = 0;
    for (uint64_t nb = 0; weighted && nb <= 64 && !at; nb++) {
      size_t start = len - 4 - 8 * WEIGHTED_BINS * (2 + nb) - 32;
      uint64_t x[2];
      memcpy(x, b + start, 16);
      if (x[0] == WEIGHTED_BINS && x[1] == nb) at = start;
    }
    FILE *fp = fopen(path, "wb");
    if (weighted) {
      uint64_t too_many = 65; /* blocks: at most 64 */
      if (at) memcpy(b + at + 8, &too_many, 8);
      reseal(b, len);
      fwrite(b, 1, len, fp);
    } else { /* 8 bytes more after the snapshot */
      unsigned char *c = calloc(len + 8, 1);
      memcpy(c, b, len - 4);
      reseal(c, len + 8);
      fwrite(c, 1, len + 8, fp);
      free(c);
    }
    fclose(fp);
    free(b);
    if (weighted) {
      tap_ok(at != 0, "the weighted checkpoint ends with its histogram's record");
      refused(dir, "corrupt: bad histogram errors after its snapshot",
              "a weighted checkpoint with 65 batch-means blocks (CRC valid)");
    } else {
      refused(dir, "corrupt: unexpected bytes after its snapshot",
              "a plain checkpoint with 8 bytes after its snapshot (CRC valid)");
    }
  }
}

int main(void) {
  char base[] = "/tmp/dsmc-resume-api-XXXXXX";
  if (!mkdtemp(base)) {
    printf("Bail out! mkdtemp\n");
    return 1;
  }
  char ref[4200], dir[4200];
  snprintf(ref, sizeof ref, "%s/ref", base);
  snprintf(dir, sizeof dir, "%s/run", base);
  for (size_t s = 0; s < sizeof scenes / sizeof *scenes; s++)
    for (int pre = 0; pre < 2; pre++) {
      double prestep = pre ? 0.37 : 0; /* the host steps first: origin not zero */
      rm_all(ref);
      dsmc_sim *ref_sim = new_sim(scenes[s].text, prestep);
      int st = dsmc_sim_run_with(ref_sim, ref, NULL);
      tap_ok(st == 0 && !exists(ref, "checkpoint.dsmc"),
             "%s, prestep %g: the unbroken run with checkpoints removes its checkpoint",
             scenes[s].name, prestep);
      for (size_t j = 0; j < sizeof kill_at / sizeof *kill_at; j++)
        broken_run(s, prestep, kill_at[j], 1, ref, ref_sim, dir);
      broken_run(s, prestep, 23, 0, ref, ref_sim, dir);
      dsmc_sim_free(ref_sim);
    }
  damaged_records(dir);
  /* a finished run, and a folder without checkpoint */
  dsmc_sim *sim = (dsmc_sim *)1;
  char err[1024] = "";
  int st = dsmc_run_resume(ref, NULL, &sim, err, sizeof err);
  tap_ok(st == DSMC_EIO && sim == NULL && strstr(err, "ref: the run there is complete"),
         "a finished run: DSMC_EIO, no sim, says so (%s)", err);
  rm_all(dir);
  mkdir(dir, 0777);
  sim = (dsmc_sim *)1;
  st = dsmc_run_resume(dir, NULL, &sim, err, sizeof err);
  tap_ok(st == DSMC_EIO && sim == NULL && strstr(err, "run/checkpoint.dsmc: no checkpoint"),
         "a folder without checkpoint: DSMC_EIO, no sim, the file named (%s)", err);
  rm_all(base);
  return tap_done();
}
