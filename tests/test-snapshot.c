/* Snapshots (dsmc_sim_snapshot / dsmc_sim_restore).
 * - A run split anywhere (before the first step, in the middle, before the
 *   last, twice) by snapshot, free and restore gives byte-identical outputs
 *   to the same run unsplit: every state field, moments, pair moments (the
 *   observation stream), work counters and the stability verdict, printed
 *   as exact hex floats after each step.  Free cooling; white noise with
 *   dt_collisions; the Gaussian thermostat (its target is fixed at the
 *   first sub-step: mutable plugin state, carried by its save/restore);
 *   nonlinear friction with a stability limit (no merged half steps) plus
 *   the Poisson energy source (two forcings, two streams); a kernel with
 *   its own collide loop (test plugin damped); weighted sims ([weights]:
 *   d = 1 Maxwell under the thermostat, hard spheres under white noise,
 *   free cooling, the energy source), whose steps split and reduce, with their counters and
 *   every particle and weight recorded.
 * - A weighted snapshot's state edited (negative weight, a count past the
 *   cap or one short; CRC made valid) or a flipped bit in it: refused.
 * - A missing, empty, foreign, truncated (at every length class), corrupt
 *   (a flipped byte in the scene or the state), wrong-version, wrong-format
 *   or wrong-byte-order file is refused with a message that names the file
 *   and the problem, and no sim.
 * - Writing is atomic: no temporary file is left beside the snapshot, and a
 *   snapshot into a missing folder fails clearly and creates nothing.
 * - A FIFO at the path is refused at once as "not a regular file", with no
 *   writer at its other end (a blocking open would wait for one: an alarm
 *   after 2 s interrupts it, and the test fails instead of hanging). */
#define _GNU_SOURCE /* memmem */
#include <dirent.h>
#include <dsmc.h>
#include <signal.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>
#include <math.h>
#include <zlib.h>

#include "tap.h"
#include "testutil.h"

static const struct {
  const char *name, *text;
} scenes[] = {
    {"free cooling, hard disks",
     "[system]\ndim = 2\nparticles = 400\nseed = 3\n[kernel hard]\nalpha = 0.7\n"},
    {"white noise, Maxwell 3D, dt_collisions",
     "[system]\ndim = 3\nparticles = 300\nseed = 4\n[kernel maxwell]\nalpha = 0.5\n"
     "[forcing wn]\nD = 0.3\n[run]\ndt_collisions = 0.3\n"},
    {"Gaussian thermostat (mutable target), hard disks",
     "[system]\ndim = 2\nparticles = 300\nseed = 5\n[kernel hard]\nalpha = 0.8\n"
     "[forcing gaussian]\n[run]\ndt = 0.05\n"},
    {"nonlinear friction theta = 1.2 + energy source, custom nu = 0.5",
     "[system]\ndim = 2\nparticles = 300\nseed = 6\n[kernel custom]\nalpha = 0.6\nnu = 0.5\n"
     "[forcing nf]\ngamma = 0.5\ntheta = 1.2\n[forcing source]\nrate = 0.05\nV = 10\n"
     "[run]\ndt = 0.05\n"},
    {"nu = 2 (speed-class pair selection)",
     "[system]\ndim = 3\nparticles = 300\nseed = 8\n[kernel custom]\nalpha = 0.7\nnu = 2\n"},
    {"nu = -2, gcut = 0.01 (velocity-cell pair selection)",
     "[system]\ndim = 2\nparticles = 300\nseed = 9\n[kernel custom]\nalpha = 0.7\nnu = -2\n"
     "gcut = 0.01\n"},
    {"a kernel with its own collide (test plugin damped)",
     "[system]\ndim = 3\nparticles = 300\nseed = 7\n[kernel damped]\nalpha = 0.9\ng1 = 0.5\n"},
    {"weighted: Maxwell d = 1, Gaussian thermostat, splits and reductions",
     "[system]\ndim = 1\nparticles = 300\nseed = 10\n[kernel maxwell]\nalpha = 0.5\n"
     "[forcing gaussian]\n[run]\ndt = 0.5\n[weights]\nparticles = 700\nper_ln_c = 40\n"},
    {"weighted: hard spheres d = 3, white noise (its own stream), reductions",
     "[system]\ndim = 3\nparticles = 300\nseed = 11\n[kernel hard]\nalpha = 0.6\n"
     "[forcing wn]\nD = 0.2\n[run]\ndt = 0.05\n[weights]\nparticles = 600\n"},
    {"weighted: free cooling, hard disks",
     "[system]\ndim = 2\nparticles = 300\nseed = 12\n[kernel hard]\nalpha = 0.7\n"
     "[weights]\nparticles = 600\ntail_from = 1.2\nsplit_to = 10\n"},
    {"weighted: energy source (events in the loop, its own stream), Maxwell d = 2",
     "[system]\ndim = 2\nparticles = 300\nseed = 13\n[kernel maxwell]\nalpha = 0.5\n"
     "[forcing source]\nrate = 0.01\nV = 20\n[run]\ndt = 0.1\n[weights]\nparticles = 600\n"},
    {"weighted: energy source with pieces of 0.1 / N, hard disks",
     "[system]\ndim = 2\nparticles = 300\nseed = 14\n[kernel hard]\nalpha = 0.5\n"
     "[forcing source]\nrate = 0.01\nV = 20\n[run]\ndt = 0.1\n[weights]\nparticles = 600\n"
     "source_piece = 0.1\n"},
};
#define FIRST_WEIGHTED 7

/* A weighted sim's own state: its counters and every particle, exactly. */
static void record_weighted(dsmc_sim *sim, FILE *fp) {
  dsmc_weights_info wi;
  if (dsmc_sim_weights_info(sim, &wi)) return;
  fprintf(fp, " | %zu %zu %a %llu %llu %llu %llu %llu %a", wi.particles, wi.most,
          wi.total_weight, (unsigned long long)wi.collisions, (unsigned long long)wi.splits,
          (unsigned long long)wi.copies, (unsigned long long)wi.reductions,
          (unsigned long long)wi.merge_groups, wi.merged);
  size_t n = wi.particles, got = 0;
  double *c = calloc(n * 3, sizeof *c), *w = calloc(n, sizeof *w); /* d <= 3 */
  if (c && w && !dsmc_sim_weighted_particles(sim, c, w, n, &got)) {
    uLong crc = crc32(0L, Z_NULL, 0);
    crc = crc32(crc, (const Bytef *)c, (uInt)(got * 3 * sizeof *c));
    crc = crc32(crc, (const Bytef *)w, (uInt)(got * sizeof *w));
    fprintf(fp, " | particles crc %08lx", crc);
  }
  free(c);
  free(w);
}

#define STEPS 6

/* Everything a host can observe, exactly. */
static void record(dsmc_sim *sim, FILE *fp) {
  dsmc_state st;
  dsmc_work w;
  dsmc_stability sb;
  const double s[3] = {1, 4, 6}, g[2] = {1, 3};
  double m[3], pm[2], pe[2];
  dsmc_sim_state(sim, &st);
  fprintf(fp, "%a %a %a %a %a %a %a %a %a", st.time, st.log_time, st.collisions, st.temperature,
          st.log_v0, st.candidates, st.accepted, st.energy_lost, st.energy_injected);
  dsmc_sim_moments(sim, s, 3, m);
  dsmc_sim_pair_moments(sim, g, 2, 2000, pm, pe);
  fprintf(fp, " | %a %a %a | %a %a %a %a", m[0], m[1], m[2], pm[0], pm[1], pe[0], pe[1]);
  dsmc_sim_work(sim, &w);
  fprintf(fp, " | %llu %llu %llu %llu %llu", (unsigned long long)w.batches,
          (unsigned long long)w.forcing_calls, (unsigned long long)w.moment_evals,
          (unsigned long long)w.pair_evals, (unsigned long long)w.hist_evals);
  fprintf(fp, " | cells %llu %llu %llu %llu %d", (unsigned long long)w.cell_builds,
          (unsigned long long)w.cell_updates, (unsigned long long)w.cell_fallbacks,
          (unsigned long long)w.over_bound, w.cell_fallback);
  dsmc_sim_stability(sim, &sb);
  fprintf(fp, " | %d %d %zu %a %a %a", sb.verdict, sb.runaway, sb.samples, sb.window,
          sb.change, sb.rate);
  record_weighted(sim, fp);
  fputc('\n', fp);
}

/* Step k: alternately by collisions and by time; five times longer for
 * the weighted scenes, so that their counts reach the cap. */
static int step(dsmc_sim *sim, const char *text, int k) {
  double m = strstr(text, "[weights]") ? 5 : 1;
  return k % 2 ? dsmc_sim_step(sim, 0.25 * m) : dsmc_sim_step_collisions(sim, 0.6 * m);
}

/* STEPS steps (alternately by collisions and by time), with a snapshot +
 * free + restore before each step whose bit is set in `splits`. */
static char *run(const char *text, unsigned splits, const char *path, int *failed) {
  char *out = NULL;
  size_t len = 0;
  FILE *fp = open_memstream(&out, &len);
  dsmc_sim *sim = test_sim(text);
  for (int k = 0; k < STEPS && sim; k++) {
    if (splits & (1u << k)) {
      char err[512];
      if (dsmc_sim_snapshot(sim, path)) {
        tap_diag("snapshot: %s", dsmc_sim_errmsg(sim));
        *failed = 1;
      }
      dsmc_sim_free(sim);
      sim = NULL;
      if (dsmc_sim_restore(path, &sim, err, sizeof err)) {
        tap_diag("restore: %s", err);
        *failed = 1;
        break;
      }
    }
    int st = step(sim, text, k);
    if (st) {
      tap_diag("step %d: %s", k, dsmc_sim_errmsg(sim));
      *failed = 1;
    }
    record(sim, fp);
  }
  dsmc_sim_free(sim);
  fclose(fp);
  return out;
}

static void split_runs(const char *dir) {
  char path[4300];
  snprintf(path, sizeof path, "%s/state.snap", dir);
  static const struct {
    unsigned splits;
    const char *where;
  } cuts[] = {{1u << 0, "before the first step"},
              {1u << 3, "in the middle"},
              {1u << (STEPS - 1), "before the last step"},
              {(1u << 2) | (1u << 4), "twice"}};
  for (size_t k = 0; k < sizeof scenes / sizeof scenes[0]; k++) {
    int failed = 0;
    char *whole = run(scenes[k].text, 0, path, &failed);
    for (size_t c = 0; c < sizeof cuts / sizeof cuts[0]; c++) {
      char *split = run(scenes[k].text, cuts[c].splits, path, &failed);
      int same = !failed && whole && split && !strcmp(whole, split);
      tap_ok(same, "%s: split %s = unsplit, byte for byte (%zu bytes of output)", scenes[k].name,
             cuts[c].where, strlen(whole));
      if (!same && whole && split) tap_diag("unsplit:\n%s# split:\n%s", whole, split);
      free(split);
    }
    free(whole);
  }
  unlink(path);
}

/* The weighted scenes split and reduce within the steps the split runs take
 * (so their state across a snapshot includes both). */
static void weighted_coverage(void) {
  for (size_t k = FIRST_WEIGHTED; k < sizeof scenes / sizeof scenes[0]; k++) {
    dsmc_sim *sim = test_sim(scenes[k].text);
    for (int s = 0; s < STEPS; s++)
      if (step(sim, scenes[k].text, s)) break;
    dsmc_weights_info wi = {0};
    dsmc_sim_weights_info(sim, &wi);
    tap_ok(wi.splits > 0 && wi.reductions > 0 && wi.particles != 300,
           "%s: the steps split (%llu) and reduce (%llu); %zu particles at the end",
           scenes[k].name, (unsigned long long)wi.splits, (unsigned long long)wi.reductions,
           wi.particles);
    dsmc_sim_free(sim);
  }
}

static unsigned char *slurp(const char *path, size_t *len) {
  FILE *fp = fopen(path, "rb");
  if (!fp) return NULL;
  fseek(fp, 0, SEEK_END);
  *len = (size_t)ftell(fp);
  rewind(fp);
  unsigned char *b = malloc(*len + 1);
  if (fread(b, 1, *len, fp) != *len) *len = 0;
  fclose(fp);
  return b;
}

static void spit(const char *path, const void *b, size_t len) {
  FILE *fp = fopen(path, "wb");
  fwrite(b, 1, len, fp);
  fclose(fp);
}

/* Restoring `path` fails with `status` and a message holding `a` and the path. */
static void refused(const char *path, int status, const char *a, const char *what) {
  char err[1024] = "";
  dsmc_sim *sim = (dsmc_sim *)&err; /* must be set to NULL */
  int st = dsmc_sim_restore(path, &sim, err, sizeof err);
  tap_ok(st == status && sim == NULL && strstr(err, a) && strstr(err, path),
         "%s: status %d (want %d), '%s'", what, st, status, err);
}

/* The CRC-32 over all but the last 4 bytes, written into them. */
static void reseal(unsigned char *b, size_t len) {
  uint32_t crc = (uint32_t)crc32(crc32(0L, Z_NULL, 0), b, (uInt)(len - 4));
  memcpy(b + len - 4, &crc, 4);
}

static void bad_files(const char *dir) {
  char good[4300], bad[4300];
  snprintf(good, sizeof good, "%s/good.snap", dir);
  snprintf(bad, sizeof bad, "%s/bad.snap", dir);
  dsmc_sim *sim = test_sim(scenes[2].text);
  dsmc_sim_step_collisions(sim, 1.0);
  int st = dsmc_sim_snapshot(sim, good);
  dsmc_sim_free(sim);
  size_t len = 0;
  unsigned char *b = slurp(good, &len);
  tap_ok(st == 0 && b && len > 300 * 2 * 8, "a snapshot is written (%zu bytes)", len);
  if (!b || len < 100) return;
  /* the scene text is stored in plain text after the 32-byte header */
  tap_ok(!memcmp(b, "DSMCSNAP", 8) && memmem(b, len, "[forcing gaussian]", 18) != NULL,
         "the file starts with its magic and carries its scene as text");

  snprintf(bad, sizeof bad, "%s/no-such-file.snap", dir);
  refused(bad, DSMC_EIO, "cannot read", "a missing file");
  snprintf(bad, sizeof bad, "%s/bad.snap", dir);
  spit(bad, "", 0);
  refused(bad, DSMC_EIO, "truncated", "an empty file");
  const size_t cuts[] = {5, 8, 20, 40, len / 2, len - 5, len - 1};
  for (size_t k = 0; k < sizeof cuts / sizeof cuts[0]; k++) {
    spit(bad, b, cuts[k]);
    char what[64];
    snprintf(what, sizeof what, "truncated to %zu of %zu bytes", cuts[k], len);
    refused(bad, DSMC_EIO, "truncated", what);
  }
  spit(bad, "[system]\ndim = 2\nparticles = 10\n", 31);
  refused(bad, DSMC_EIO, "not a libdsmc snapshot", "a foreign file (a scene)");
  spit(bad, "\x89PNG\r\n\x1a\n\0\0\0\rIHDR and more bytes here", 36);
  refused(bad, DSMC_EIO, "not a libdsmc snapshot", "a foreign file (a PNG)");

  unsigned char *c = malloc(len + 8);
  memcpy(c, b, len);
  c[len - 100] ^= 0x10; /* in the state */
  spit(bad, c, len);
  refused(bad, DSMC_EIO, "CRC-32", "a flipped bit in the state");
  memcpy(c, b, len);
  c[40] ^= 0x01; /* in the scene text */
  spit(bad, c, len);
  refused(bad, DSMC_EIO, "CRC-32", "a flipped bit in the scene");
  memcpy(c, b, len);
  memcpy(c + len, "junk", 4);
  spit(bad, c, len + 4);
  refused(bad, DSMC_EIO, "after the checksum", "bytes appended");

  /* header fields changed, the CRC made valid again: the version checks */
  static const struct {
    size_t offset;
    int status;
    const char *message, *what;
  } fields[] = {{16, DSMC_EVERSION, "written by libdsmc", "another library version (CRC valid)"},
                {20, DSMC_EVERSION, "plugin ABI", "another plugin ABI version (CRC valid)"},
                {8, DSMC_EVERSION, "snapshot format", "another snapshot format"},
                {12, DSMC_EIO, "byte order", "the other byte order"}};
  for (size_t k = 0; k < sizeof fields / sizeof fields[0]; k++) {
    uint32_t x;
    memcpy(c, b, len);
    memcpy(&x, c + fields[k].offset, 4);
    x = fields[k].offset == 12 ? 0x04030201u : x + 1; /* the marker read the other way */
    memcpy(c + fields[k].offset, &x, 4);
    reseal(c, len);
    spit(bad, c, len);
    refused(bad, fields[k].status, fields[k].message, fields[k].what);
  }
  free(c);
  unlink(bad);

  /* atomic writing: overwrite the good file, then look for leftovers */
  sim = test_sim(scenes[2].text);
  st = dsmc_sim_snapshot(sim, good);
  int entries = 0;
  DIR *dp = opendir(dir);
  for (struct dirent *e; dp && (e = readdir(dp));)
    if (strcmp(e->d_name, ".") && strcmp(e->d_name, "..")) entries++;
  if (dp) closedir(dp);
  tap_ok(st == 0 && entries == 1, "overwriting a snapshot leaves just it in the folder (%d files)",
         entries);
  snprintf(bad, sizeof bad, "%s/missing-folder/x.snap", dir);
  st = dsmc_sim_snapshot(sim, bad);
  struct stat sb;
  tap_ok(st == DSMC_EIO && strstr(dsmc_sim_errmsg(sim), bad) && stat(bad, &sb) != 0,
         "a snapshot into a missing folder: status %d, '%s'", st, dsmc_sim_errmsg(sim));
  dsmc_sim_free(sim);
  unlink(good);
  free(b);
}

static void on_alarm(int sig) { (void)sig; }

static void fifo_refused(const char *dir) {
  char path[4200], err[512] = "";
  snprintf(path, sizeof path, "%s/fifo.dsmc", dir);
  if (mkfifo(path, 0600) != 0) {
    tap_ok(0, "mkfifo %s", path);
    return;
  }
  struct sigaction sa = {.sa_handler = on_alarm}; /* no SA_RESTART: the open returns EINTR */
  sigaction(SIGALRM, &sa, NULL);
  alarm(2);
  dsmc_sim *sim = NULL;
  int st = dsmc_sim_restore(path, &sim, err, sizeof err);
  alarm(0);
  tap_ok(st == DSMC_EIO && !sim && strstr(err, "not a regular file") && strstr(err, path),
         "a FIFO is refused at once (status %d: %s)", st, err);
  unlink(path);
}

/* A weighted sim's damaged state, the CRC made valid again: refused by
 * name.  The weighted part ends the state: count, W, scale, e2, vmax,
 * velocities, weights, target bins and masses, thermostat target, six
 * counters, merged. */
static void weighted_bad_files(const char *dir) {
  char good[4300], bad[4300];
  snprintf(good, sizeof good, "%s/weighted.snap", dir);
  snprintf(bad, sizeof bad, "%s/bad.snap", dir);
  dsmc_sim *sim = test_sim(scenes[FIRST_WEIGHTED].text);
  dsmc_sim_step_collisions(sim, 3.0);
  dsmc_weights_info wi;
  dsmc_sim_weights_info(sim, &wi);
  int st = dsmc_sim_snapshot(sim, good);
  dsmc_sim_free(sim);
  size_t len = 0, n = wi.particles, nbins = (size_t)ceil(4 * log(1000 / 2.0)), d = 1;
  unsigned char *b = slurp(good, &len), *c = b ? malloc(len) : NULL;
  size_t last_w = len - 4 - 8 - 6 * 8 - 8 - nbins * 8 - 8 - 8;
  size_t count_at = last_w - 8 * (n - 1) - 8 * n * d - 4 * 8 - 8;
  uint64_t saved_n = 0;
  if (c) memcpy(&saved_n, b + count_at, 8);
  tap_ok(st == 0 && c && saved_n == n, "a weighted sim's snapshot holds its %zu particles (%zu bytes)",
         n, len);
  if (!c || saved_n != n) return;
  double minus = -1;
  memcpy(c, b, len);
  memcpy(c + last_w, &minus, 8);
  reseal(c, len);
  spit(bad, c, len);
  char want[64];
  snprintf(want, sizeof want, "weighted particle %zu has weight -1", n - 1);
  refused(bad, DSMC_EIO, want, "a negative weight (CRC valid)");
  uint64_t huge = 1000000000;
  memcpy(c, b, len);
  memcpy(c + count_at, &huge, 8);
  reseal(c, len);
  spit(bad, c, len);
  refused(bad, DSMC_EIO, "corrupt: 1000000000 weighted particles", "a count past the cap (CRC valid)");
  uint64_t fewer = n - 1;
  memcpy(c, b, len);
  memcpy(c + count_at, &fewer, 8);
  reseal(c, len);
  spit(bad, c, len);
  refused(bad, DSMC_EIO, "corrupt", "a count one short (CRC valid)");
  memcpy(c, b, len);
  c[len - 30] ^= 0x04;
  spit(bad, c, len);
  refused(bad, DSMC_EIO, "CRC-32", "a flipped bit in the weighted state");
  free(b);
  free(c);
  unlink(good);
  unlink(bad);
}

int main(void) {
  char dir[] = "/tmp/dsmc-test-snapshot-XXXXXX";
  if (!mkdtemp(dir)) {
    printf("Bail out! mkdtemp\n");
    return 1;
  }
  split_runs(dir);
  weighted_coverage();
  bad_files(dir);
  weighted_bad_files(dir);
  fifo_refused(dir);
  rmdir(dir);
  return tap_done();
}
