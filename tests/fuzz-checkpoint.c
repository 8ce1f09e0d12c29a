/* libFuzzer target for run checkpoints (run/run-checkpoint.c, and the
 * snapshot inside, sim/snapshot.c): any bytes as OUTDIR/checkpoint.dsmc,
 * loaded as dsmc_run_resume loads it.  So that mutations reach the fields
 * behind the two CRC-32s, the input is a checkpoint without them: the
 * snapshot's is appended after its last byte (the snapshot is taken to
 * start at the first "DSMCSNAP" and run to the end) and the checkpoint's
 * after it.  The load must return 0 or a status with a message: no crash,
 * overrun, leak, hang or undefined behaviour.
 * Built with tests/fuzz-scene; seeds: checkpoints of stopped runs that it
 * writes itself (DSMC_FUZZ_MAKE_SEEDS below: they depend on the library's
 * version, which the load checks). */
#define _GNU_SOURCE /* memmem */
#include <dsmc.h>
#include <signal.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>
#include <zlib.h>

#include "run/run.h"

static char dir[] = "/tmp/dsmc-fuzz-ckpt-XXXXXX";

/* ---- seeds: DSMC_FUZZ_MAKE_SEEDS=DIR writes checkpoints of stopped runs,
 * both CRCs stripped, into DIR and exits ---- */
static volatile sig_atomic_t stop_flag;
static void stop_at_third(double fraction, const dsmc_state *st, void *user_data) {
  (void)fraction, (void)st;
  if (++*(int *)user_data == 3) stop_flag = 1;
}

static void make_seed(const char *scene, const char *out) {
  char run[] = "/tmp/dsmc-fuzz-seed-XXXXXX", path[64];
  dsmc_scene *sc;
  dsmc_sim *sim;
  if (!mkdtemp(run) || dsmc_scene_new(&sc) || dsmc_scene_load_string(sc, scene, "seed") ||
      dsmc_sim_create(sc, &sim))
    abort();
  dsmc_scene_free(sc);
  int rows = 0;
  stop_flag = 0;
  dsmc_run_options o = {.struct_size = sizeof o, .progress = stop_at_third, .user_data = &rows,
                        .stop = &stop_flag};
  dsmc_sim_run_with(sim, run, &o);
  dsmc_sim_free(sim);
  snprintf(path, sizeof path, "%s/checkpoint.dsmc", run);
  FILE *fp = fopen(path, "rb"), *sp = fopen(out, "wb");
  if (!fp || !sp) abort();
  unsigned char b[1 << 16];
  size_t n = fread(b, 1, sizeof b, fp);
  fclose(fp);
  if (n < 8) abort();
  fwrite(b, 1, n - 8, sp); /* the snapshot's CRC, then the checkpoint's */
  fclose(sp);
  char cmd[128];
  snprintf(cmd, sizeof cmd, "rm -rf %s", run);
  if (system(cmd)) abort();
}

static void make_seeds(const char *to) {
  static const char *scenes[] = {
      "[system]\ndim = 2\nparticles = 8\nseed = 1\n[kernel hard]\nalpha = 0.5\n"
      "[run]\ncollisions = 10\ncheckpoint_every = 1\n[observe]\nevery = 1\nhistogram = yes\n",
      "[system]\ndim = 3\nparticles = 6\nseed = 2\n[kernel maxwell]\nalpha = 0.5\n"
      "[forcing wn]\nD = 0.1\n[run]\nduration = 10\ndt = 0.1\ncheckpoint_every = 1\n"
      "[observe]\nevery = 1\n",
      "[system]\ndim = 1\nparticles = 5\nseed = 3\n[kernel custom]\nnu = -1\nalpha = 0.9\n"
      "[forcing source]\nrate = 0.1\nV = 20\n[run]\ncollisions = 10\ndt = 0.1\n"
      "checkpoint_every = 1\n[observe]\nevery = 1\n"};
  for (size_t k = 0; k < sizeof scenes / sizeof *scenes; k++) {
    char out[4200];
    snprintf(out, sizeof out, "%s/seed-%zu", to, k);
    make_seed(scenes[k], out);
  }
}

/* The one file the target writes, and its folder, go at exit. */
static void clean_dir(void) {
  char path[sizeof dir + 32];
  snprintf(path, sizeof path, "%s/checkpoint.dsmc", dir);
  unlink(path);
  rmdir(dir);
}

int LLVMFuzzerInitialize(int *argc, char ***argv) {
  (void)argc, (void)argv;
  setenv("DSMC_PLUGIN_PATH", FUZZ_PLUGIN_DIR, 0);
  const char *seeds = getenv("DSMC_FUZZ_MAKE_SEEDS");
  if (seeds) {
    make_seeds(seeds);
    exit(0);
  }
  if (!mkdtemp(dir)) abort();
  atexit(clean_dir);
  return 0;
}

static void put_crc(FILE *fp, const unsigned char *p, size_t n) {
  uint32_t crc = (uint32_t)crc32(0L, p, (uInt)n);
  fwrite(&crc, 4, 1, fp);
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size) {
  char path[sizeof dir + 32];
  snprintf(path, sizeof path, "%s/checkpoint.dsmc", dir);
  unsigned char *buf = malloc(size + 8);
  if (!buf) return 0;
  memcpy(buf, data, size);
  size_t n = size;
  const unsigned char *snap = size >= 8 ? memmem(buf, size, "DSMCSNAP", 8) : NULL;
  if (snap) {
    uint32_t crc = (uint32_t)crc32(0L, snap, (uInt)(buf + n - snap));
    memcpy(buf + n, &crc, 4);
    n += 4;
  }
  FILE *fp = fopen(path, "wb");
  if (!fp) abort();
  fwrite(buf, 1, n, fp);
  put_crc(fp, buf, n);
  fclose(fp);
  free(buf);
  run_ctx c;
  memset(&c, 0, sizeof c);
  c.outdir = dir;
  char err[DSMC_ERRLEN] = "";
  int st = dsmc__checkpoint_load(&c, err);
  if (st && !err[0]) abort(); /* a failure always says why */
  if (getenv("DSMC_FUZZ_VERBOSE")) fprintf(stderr, "status %d: %s\n", st, err);
  dsmc_sim_free(c.sim);
  dsmc_hist_free(c.hist);
  free(c.rows);
  free(c.rec.command);
  free(c.rec.resumed_by);
  return 0;
}
