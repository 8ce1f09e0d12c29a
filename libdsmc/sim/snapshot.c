/* Snapshots: the whole state of a sim to a file and back, so that a run
 * split anywhere by snapshot + restore continues exactly as if unsplit.
 *
 * File layout (native byte order, checked by a marker):
 *   "DSMCSNAP"                 8 bytes
 *   u32 format, u32 byte-order marker 0x01020304
 *   u32 library version (DSMC_VERSION_NUMBER), u32 plugin ABI version
 *   u64 scene length, the effective scene as INI text (dsmc_scene_format)
 *   u64 state length, the state (below)
 *   u32 CRC-32 (zlib) of every byte before it
 * The scene rebuilds the sim (plugins, parameters, plan); the state then
 * replaces everything that changed since: velocities and scale, tracked
 * energy and speed bound, time, counters, work, monitor history, every
 * random stream, the plugins' own mutable state (their optional save /
 * restore callbacks) and the pair-selection tables in their order
 * (collide/pairsel.c: speed classes or velocity cells); a weighted sim's state ([weights], its scene says so)
 * follows: its particles, weights, targets and counters (sim/weighted.c).
 * A file is written to a temporary name in the same folder and renamed, so
 * a crash leaves the old snapshot or the new one. */
#include "core/binio.h"
#include "sim.h"
#include "weighted.h"

#include <errno.h>
#include <fcntl.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>
#include <zlib.h>

#define SNAP_MAGIC "DSMCSNAP"
#define SNAP_FORMAT 3u /* 3: the pair-selection tables */
#define SNAP_ENDIAN 0x01020304u
/* magic, 4 u32, scene length */
#define SNAP_HEAD (8 + 4 * 4 + 8)

/* ---- writing ---- */

static void put_rng(FILE *fp, const gsl_rng *r) {
  put_u64(fp, r->type->size);
  put(fp, r->state, r->type->size);
}

/* A plugin's mutable state: its length, then its bytes (0: none). */
static int put_plugin_state(FILE *fp, const dsmc_plugin *desc, const void *state, char *err) {
  if (!desc->save || !desc->restore) {
    put_u64(fp, 0);
    return 0;
  }
  size_t len = desc->save(state, NULL, 0);
  unsigned char *buf = len ? malloc(len) : NULL;
  if (len && !buf) return dsmc__fail(err, DSMC_ENOMEM, "snapshot: out of memory");
  if (len && desc->save(state, buf, len) != len) {
    free(buf);
    return dsmc__fail(err, DSMC_EABI, "snapshot: plugin '%s': save returned another size",
                      desc->name);
  }
  put_u64(fp, len);
  put(fp, buf, len);
  free(buf);
  return 0;
}

static int put_state(FILE *fp, const dsmc_sim *sim) {
  put_i32(fp, sim->d);
  put_u64(fp, sim->n);
  dsmc__store_save(fp, &sim->store);
  put_f64(fp, sim->log_time);
  put_f64(fp, sim->ncoll);
  put_f64(fp, sim->ncand);
  put_f64(fp, sim->energy_lost);
  put_f64(fp, sim->energy_injected);
  /* the thermostat flow's target ln v0 is fixed at the first step and kept
   * by the sim, not the plugin: a restored sim must not fix it again */
  put_f64(fp, sim->scale.a);
  const dsmc_work *w = &sim->work;
  const uint64_t work[5] = {w->batches, w->forcing_calls, w->moment_evals, w->pair_evals,
                            w->hist_evals};
  put(fp, work, sizeof work);
  dsmc__monitor_save(fp, &sim->mon);
  put_rng(fp, sim->kernel_rng);
  put_rng(fp, sim->obs_rng);
  int st = put_plugin_state(fp, sim->kernel, sim->kernel_state, NULL);
  put_u64(fp, sim->nforcings);
  for (size_t k = 0; !st && k < sim->nforcings; k++) {
    put_rng(fp, sim->forcings[k].rng);
    st = put_plugin_state(fp, sim->forcings[k].desc, sim->forcings[k].state, NULL);
  }
  /* the pair-selection tables: their order decides the next candidates */
  dsmc__pairsel_save(fp, &sim->pairsel, sim->store.epoch);
  if (sim->weights) dsmc__weights_save(fp, sim->weights);
  return st;
}

/* The whole file in memory: header, scene, state, CRC. */
int dsmc__snapshot_encode(const dsmc_sim *sim, char **buf, size_t *len) {
  FILE *fp = open_memstream(buf, len);
  if (!fp) return DSMC_ENOMEM;
  char *state = NULL;
  size_t slen = 0;
  FILE *sp = open_memstream(&state, &slen);
  int st = sp ? put_state(sp, sim) : DSMC_ENOMEM;
  if (sp && (ferror(sp) | fclose(sp)) && !st) st = DSMC_ENOMEM;
  if (!st) {
    size_t tlen = strlen(sim->scene_text);
    put(fp, SNAP_MAGIC, 8);
    put_u32(fp, SNAP_FORMAT);
    put_u32(fp, SNAP_ENDIAN);
    put_u32(fp, (uint32_t)DSMC_VERSION_NUMBER);
    put_u32(fp, DSMC_ABI_VERSION);
    put_u64(fp, tlen);
    put(fp, sim->scene_text, tlen);
    put_u64(fp, slen);
    put(fp, state, slen);
  }
  free(state);
  if ((ferror(fp) | fclose(fp)) && !st) st = DSMC_ENOMEM;
  if (st) {
    free(*buf);
    *buf = NULL;
    return st;
  }
  uint32_t crc = crc32_of(*buf, *len);
  char *grown = realloc(*buf, *len + 4);
  if (!grown) {
    free(*buf);
    *buf = NULL;
    return DSMC_ENOMEM;
  }
  memcpy(grown + *len, &crc, 4);
  *buf = grown;
  *len += 4;
  return 0;
}

/* Temporary file in the target's folder, written, synced, renamed. */
int dsmc__write_atomically(const char *path, const char *buf, size_t len, char *err) {
  size_t plen = strlen(path);
  char *tmp = malloc(plen + 16);
  if (!tmp) return dsmc__fail(err, DSMC_ENOMEM, "%s: out of memory", path);
  const char *slash = strrchr(path, '/');
  size_t dirlen = slash ? (size_t)(slash - path) + 1 : 0;
  /* ".NAME.XXXXXX" beside NAME: hidden, and never a name a run writes */
  snprintf(tmp, plen + 16, "%.*s.%s.XXXXXX", (int)dirlen, path, path + dirlen);
  int fd = mkstemp(tmp);
  if (fd < 0) {
    int e = errno;
    free(tmp);
    return dsmc__fail(err, DSMC_EIO, "%s: cannot create a file there: %s", path, strerror(e));
  }
  int e = 0;
  for (size_t off = 0; off < len && !e;) {
    ssize_t w = write(fd, buf + off, len - off);
    if (w < 0 && errno != EINTR) e = errno;
    else if (w > 0) off += (size_t)w;
  }
  if (!e && fsync(fd) != 0) e = errno;
  if (close(fd) != 0 && !e) e = errno;
  if (!e && rename(tmp, path) != 0) e = errno;
  if (e) {
    unlink(tmp);
    free(tmp);
    return dsmc__fail(err, DSMC_EIO, "%s: write failed: %s (no file is changed)", path,
                      strerror(e));
  }
  free(tmp);
  return 0;
}

int dsmc_sim_snapshot(dsmc_sim *sim, const char *path) {
  if (!sim) return DSMC_EINVAL;
  if (!path || !*path) return dsmc__fail(sim->err, DSMC_EINVAL, "snapshot: no file name");
  char *buf = NULL;
  size_t len = 0;
  int st = dsmc__snapshot_encode(sim, &buf, &len);
  if (st) return dsmc__fail(sim->err, st, "snapshot %s: cannot encode the state: %s", path,
                            dsmc_strerror(st));
  st = dsmc__write_atomically(path, buf, len, sim->err);
  free(buf);
  return st;
}

/* ---- reading ---- */
static int get_rng(reader *r, gsl_rng *g) {
  uint64_t size = get_u64(r);
  if (size != g->type->size || size > r->left) return -1;
  get(r, g->state, size);
  return 0;
}

static int get_plugin_state(reader *r, const dsmc_plugin *desc, void *state, char *err,
                            const char *path) {
  uint64_t len = get_u64(r);
  if (len > r->left)
    return dsmc__fail(err, DSMC_EIO, "%s: corrupt: plugin '%s' state runs past the end", path,
                      desc->name);
  if (len == 0) return 0;
  if (!desc->restore)
    return dsmc__fail(err, DSMC_EABI,
                      "%s: plugin '%s' saved %zu bytes of state but has no restore callback",
                      path, desc->name, (size_t)len);
  int st = desc->restore(state, r->p, (size_t)len);
  r->p += len;
  r->left -= len;
  if (st)
    return dsmc__fail(err, st < 0 ? st : DSMC_EABI, "%s: plugin '%s' refused its saved state",
                      path, desc->name);
  return 0;
}

/* Replaces the fresh sim's state by the file's. */
static int apply_state(dsmc_sim *sim, reader *r, char *err, const char *path) {
  int32_t d = get_i32(r);
  uint64_t n = get_u64(r);
  if (d != sim->d || n != sim->n)
    return dsmc__fail(err, DSMC_EIO,
                      "%s: corrupt: the state has d = %d, N = %llu, its scene d = %d, N = %zu",
                      path, (int)d, (unsigned long long)n, sim->d, sim->n);
  dsmc__store_restore(r, &sim->store);
  sim->log_time = get_f64(r);
  sim->ncoll = get_f64(r);
  sim->ncand = get_f64(r);
  sim->energy_lost = get_f64(r);
  sim->energy_injected = get_f64(r);
  double scale_a = get_f64(r);
  if (sim->scale.kind) sim->scale.a = scale_a;
  uint64_t work[5];
  get(r, work, sizeof work);
  sim->work = (dsmc_work){.batches = work[0],
                          .forcing_calls = work[1],
                          .moment_evals = work[2],
                          .pair_evals = work[3],
                          .hist_evals = work[4]};
  int st = dsmc__monitor_restore(r, &sim->mon, err, path);
  if (st) return st;
  if (get_rng(r, sim->kernel_rng) || get_rng(r, sim->obs_rng))
    return dsmc__fail(err, DSMC_EIO, "%s: corrupt: a random stream has the wrong size", path);
  st = get_plugin_state(r, sim->kernel, sim->kernel_state, err, path);
  if (st) return st;
  uint64_t nf = get_u64(r);
  if (nf != sim->nforcings)
    return dsmc__fail(err, DSMC_EIO, "%s: corrupt: %llu forcing states, the scene has %zu", path,
                      (unsigned long long)nf, sim->nforcings);
  for (size_t k = 0; k < sim->nforcings; k++) {
    if (get_rng(r, sim->forcings[k].rng))
      return dsmc__fail(err, DSMC_EIO, "%s: corrupt: forcing '%s' stream has the wrong size",
                        path, sim->forcings[k].name);
    if ((st = get_plugin_state(r, sim->forcings[k].desc, sim->forcings[k].state, err, path)))
      return st;
  }
  st = dsmc__pairsel_restore(&sim->pairsel, r, sim->store.v, sim->n, sim->d, sim->kinfo.nu,
                             sim->kinfo.gcut, sim->store.epoch);
  if (st == DSMC_ENOMEM)
    return dsmc__fail(err, st, "%s: no memory for the speed classes of %zu particles", path,
                      sim->n);
  if (st)
    return dsmc__fail(err, DSMC_EIO, "%s: corrupt: the pair-selection tables do not fit the "
                      "velocities", path);
  if (sim->weights && (st = dsmc__weights_restore(r, sim->weights, err, path))) return st;
  if (r->short_read || r->left)
    return dsmc__fail(err, DSMC_EIO, "%s: corrupt: the state is %s than this library writes",
                      path, r->short_read ? "shorter" : "longer");
  return 0;
}

/* Opened non-blocking and its type checked before anything is read: a FIFO
 * at path would hold a blocking open until a writer came, a device or a
 * folder is no snapshot; all are refused at once. */
int dsmc__read_whole_file(const char *path, unsigned char **buf, size_t *len, char *err) {
  *buf = NULL;
  int fd = open(path, O_RDONLY | O_NONBLOCK | O_CLOEXEC);
  if (fd < 0) return dsmc__fail(err, DSMC_EIO, "%s: cannot read: %s", path, strerror(errno));
  struct stat sb;
  FILE *fp = fstat(fd, &sb) == 0 && S_ISREG(sb.st_mode) ? fdopen(fd, "rb") : NULL;
  if (!fp) {
    close(fd);
    return dsmc__fail(err, DSMC_EIO, "%s: not a regular file", path);
  }
  *len = (size_t)sb.st_size;
  *buf = malloc(*len + 1);
  if (!*buf) {
    fclose(fp);
    return dsmc__fail(err, DSMC_ENOMEM, "%s: cannot hold %zu bytes in memory", path, *len);
  }
  size_t got = fread(*buf, 1, *len, fp);
  int bad = ferror(fp);
  fclose(fp);
  if (bad || got != *len) {
    free(*buf);
    *buf = NULL;
    return dsmc__fail(err, DSMC_EIO, "%s: read error", path);
  }
  return 0;
}

/* Checks the envelope; on success scene and state point into buf. */
static int check_envelope(const unsigned char *buf, size_t len, const char *path, char *err,
                          reader *scene, reader *state) {
  if (memcmp(buf, SNAP_MAGIC, len < 8 ? len : 8) != 0)
    return dsmc__fail(err, DSMC_EIO, "%s: not a libdsmc snapshot (no %s magic at its start)",
                      path, SNAP_MAGIC);
  if (len < SNAP_HEAD)
    return dsmc__fail(err, DSMC_EIO, "%s: truncated: %zu bytes, shorter than a snapshot header",
                      path, len);
  reader r = {buf + 8, len - 8, 0};
  uint32_t format = get_u32(&r), endian = get_u32(&r), version = get_u32(&r), abi = get_u32(&r);
  if (endian != SNAP_ENDIAN)
    return dsmc__fail(err, DSMC_EIO,
                      "%s: written on a machine of another byte order (or corrupt): marker "
                      "0x%08x",
                      path, endian);
  if (format != SNAP_FORMAT)
    return dsmc__fail(err, DSMC_EVERSION,
                      "%s: snapshot format %u; this libdsmc reads format %u", path, format,
                      SNAP_FORMAT);
  uint64_t tlen = get_u64(&r);
  if (tlen > r.left || r.left - tlen < 8)
    return dsmc__fail(err, DSMC_EIO,
                      "%s: truncated: its scene alone should have %llu bytes, %zu are left", path,
                      (unsigned long long)tlen, r.left);
  *scene = (reader){r.p, (size_t)tlen, 0};
  r.p += tlen;
  r.left -= tlen;
  uint64_t slen = get_u64(&r);
  if (slen > r.left || r.left - slen < 4)
    return dsmc__fail(err, DSMC_EIO,
                      "%s: truncated: %zu bytes, the header announces %llu", path, len,
                      (unsigned long long)(len - r.left + slen + 4));
  *state = (reader){r.p, (size_t)slen, 0};
  if (r.left - slen > 4)
    return dsmc__fail(err, DSMC_EIO, "%s: corrupt: %zu unexpected bytes after the checksum",
                      path, r.left - slen - 4);
  uint32_t crc = crc32_of(buf, len - 4), want;
  memcpy(&want, buf + len - 4, 4);
  if (crc != want)
    return dsmc__fail(err, DSMC_EIO,
                      "%s: corrupt: CRC-32 is 0x%08x, the file says 0x%08x (damaged on disk or "
                      "in transfer)",
                      path, crc, want);
  if (version != (uint32_t)DSMC_VERSION_NUMBER || abi != DSMC_ABI_VERSION)
    return dsmc__fail(err, DSMC_EVERSION,
                      "%s: written by libdsmc %u.%u.%u (plugin ABI %u); this is libdsmc %s (ABI "
                      "%u): a snapshot continues only with the library that wrote it, so that "
                      "the continued run is the saved one",
                      path, version / 10000, version / 100 % 100, version % 100, abi,
                      DSMC_VERSION_STRING, DSMC_ABI_VERSION);
  return 0;
}

int dsmc__snapshot_decode(const unsigned char *buf, size_t len, const char *path,
                          dsmc_sim **out, char *err) {
  dsmc_scene *sc = NULL;
  dsmc_sim *sim = NULL;
  reader scene = {0}, state = {0};
  *out = NULL;
  int st = check_envelope(buf, len, path, err, &scene, &state);
  char *text = NULL;
  if (!st && !(text = malloc(scene.left + 1))) st = dsmc__fail(err, DSMC_ENOMEM, "out of memory");
  if (!st) {
    memcpy(text, scene.p, scene.left);
    text[scene.left] = 0;
    static const char its_scene[] = " (its scene)";
    char *origin = malloc(strlen(path) + sizeof its_scene);
    if (origin) sprintf(origin, "%s%s", path, its_scene);
    st = origin ? dsmc_scene_new(&sc) : DSMC_ENOMEM;
    if (!st) st = dsmc_scene_load_string(sc, text, origin);
    free(origin);
    if (!st) st = dsmc_scene_validate(sc);
    if (!st) st = dsmc_sim_create(sc, &sim);
    if (st) dsmc__fail(err, st, "%s", sc ? dsmc_scene_errmsg(sc) : dsmc_strerror(st));
  }
  if (!st) st = apply_state(sim, &state, err, path);
  free(text);
  dsmc_scene_free(sc);
  if (st) {
    dsmc_sim_free(sim);
    return st;
  }
  *out = sim;
  return 0;
}

int dsmc_sim_restore(const char *path, dsmc_sim **out, char *errbuf, size_t errlen) {
  char err[DSMC_ERRLEN] = "";
  if (!out || !path) return DSMC_EINVAL;
  *out = NULL;
  unsigned char *buf = NULL;
  size_t len = 0;
  int st = dsmc__read_whole_file(path, &buf, &len, err);
  if (!st) st = dsmc__snapshot_decode(buf, len, path, out, err);
  free(buf);
  if (st && errbuf && errlen) snprintf(errbuf, errlen, "%s", err[0] ? err : dsmc_strerror(st));
  return st;
}
