/* Checkpoints of dsmc_sim_run: every run.checkpoint_every observations the
 * run writes OUTDIR/checkpoint.dsmc, from which dsmc_run_resume continues it
 * to the same files, byte for byte, as the run unbroken.
 *
 * File layout (native byte order, checked by a marker, as in a snapshot):
 *   "DSMCCKPT", u32 format, u32 byte-order marker 0x01020304
 *   u64 k (rows 0..k are written), u64 nobs (the last row)
 *   f64 x 2  the schedule's origin: collisions per particle, time
 *   i32 force, u32 resumes, u64 resumed_at, i64 start (Unix time)
 *   f64 x 3  CPU seconds so far, the estimate at the start, the last resume's
 *   text x 2 the starting command, the last resume's (u64 length, bytes;
 *            UINT64_MAX: none)
 *   text     the rows' temporary in OUTDIR; u64 their length, u32 their CRC-32
 *   u64, u32 OUTDIR/scene.ini as it was (length, UINT64_MAX: absent; CRC-32)
 *   u64 histogram bins (0: none), f64 snapshots, f64 samples, the counts
 *   u64 length, the sim's snapshot (dsmc_sim_snapshot's file, its own checks)
 *   a weighted run's histogram errors (batch-means blocks, weights/whist.c)
 *   u32 CRC-32 of every byte before it
 * The rows stay in their temporary, synced before the checkpoint is renamed
 * into place, so a checkpoint costs the snapshot, not every row so far; a
 * crash leaves the previous checkpoint or the new one, and the temporary
 * holds at least the rows either one names. */
#include "core/binio.h"
#include "run.h"

#include <dirent.h>
#include <errno.h>
#include <fcntl.h>
#include <inttypes.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#define CKPT_MAGIC "DSMCCKPT"
#define CKPT_FORMAT 1u
#define CKPT_ENDIAN 0x01020304u
#define CKPT_HEAD (8 + 4 + 4)
#define NO_TEXT UINT64_MAX
#define ROWS_PREFIX ".timeseries.tsv." /* dsmc__out_open's temporaries */

/* ---- small pieces ---- */
static void put_text(FILE *fp, const char *s) {
  if (!s) {
    put_u64(fp, NO_TEXT);
    return;
  }
  put_u64(fp, strlen(s));
  put(fp, s, strlen(s));
}

/* A text field as a new string (*out NULL for none); -1 if corrupt. */
static int get_text(reader *r, char **out) {
  *out = NULL;
  uint64_t n = get_u64(r);
  if (n == NO_TEXT) return 0;
  if (n > r->left || !(*out = malloc(n + 1))) return -1;
  get(r, *out, n);
  (*out)[n] = 0;
  return memchr(*out, 0, n) ? -1 : 0;
}

/* A file's length (NO_TEXT when it does not exist) and CRC-32. */
static int fingerprint(const char *path, uint64_t *len, uint32_t *crc, char *err) {
  unsigned char *buf;
  size_t n;
  char ignored[DSMC_ERRLEN];
  *len = NO_TEXT;
  *crc = 0;
  if (access(path, F_OK) != 0 && errno == ENOENT) return 0;
  int st = dsmc__read_whole_file(path, &buf, &n, err ? err : ignored);
  if (st) return st;
  *len = n;
  *crc = crc32_of(buf, n);
  free(buf);
  return 0;
}

/* Temporaries of checkpoints whose writing was killed (".checkpoint.dsmc.XXXXXX"). */
static void remove_killed_writes(const char *outdir) {
  DIR *dir = opendir(outdir);
  if (!dir) return;
  const char *prefix = "." DSMC_CHECKPOINT_FILE ".";
  struct dirent *e;
  while ((e = readdir(dir)))
    if (!strncmp(e->d_name, prefix, strlen(prefix)) &&
        strlen(e->d_name) == strlen(prefix) + 6) {
      char path[DSMC_RUN_PATH_MAX], err[DSMC_ERRLEN];
      if (!dsmc__run_path(path, outdir, e->d_name, err)) unlink(path);
    }
  closedir(dir);
}

/* ---- writing ---- */
static void put_record(FILE *fp, const run_ctx *c, double cpu_so_far) {
  const run_record *r = &c->rec;
  put_u64(fp, c->k);
  put_u64(fp, c->nobs);
  put_f64(fp, c->s0_coll);
  put_f64(fp, c->s0_time);
  put_i32(fp, c->force);
  put_u32(fp, r->resumes);
  put_u64(fp, r->resumed_at);
  int64_t start = (int64_t)r->start;
  put(fp, &start, sizeof start);
  put_f64(fp, cpu_so_far);
  put_f64(fp, r->estimate);
  put_f64(fp, r->estimate_left);
  put_text(fp, r->command);
  put_text(fp, r->resumed_by);
}

/* Flushes and syncs the rows and extends their CRC to the new ones. */
static int sync_rows(run_ctx *c, uint64_t *len, uint32_t *crc) {
  char *err = c->sim->err;
  int fd = fileno(c->ts.fp);
  if (fflush(c->ts.fp) != 0 || fsync(fd) != 0)
    return dsmc__fail(err, DSMC_EIO, "%s: cannot write the rows for a checkpoint: %s",
                      c->ts.path, strerror(errno));
  off_t end = lseek(fd, 0, SEEK_END);
  if (end < 0)
    return dsmc__fail(err, DSMC_EIO, "%s: %s", c->ts.path, strerror(errno));
  *crc = c->rows_len ? c->rows_crc : crc32_of(NULL, 0);
  unsigned char buf[1 << 16];
  for (off_t off = (off_t)c->rows_len; off < end;) {
    size_t want = end - off < (off_t)sizeof buf ? (size_t)(end - off) : sizeof buf;
    ssize_t got = pread(fd, buf, want, off);
    if (got <= 0)
      return dsmc__fail(err, DSMC_EIO, "%s: cannot read the rows back: %s", c->ts.path,
                        got < 0 ? strerror(errno) : "short file");
    *crc = crc32_more(*crc, buf, (size_t)got);
    off += got;
  }
  *len = (uint64_t)end;
  return 0;
}

int dsmc__checkpoint_write(run_ctx *c, double cpu_so_far) {
  dsmc_sim *sim = c->sim;
  uint64_t rows_len, scene_len;
  uint32_t rows_crc, scene_crc;
  int st = sync_rows(c, &rows_len, &rows_crc);
  if (st) return st;
  /* a new run's first checkpoint replaces an older run's, rows and all */
  if (!c->rows_len) dsmc__checkpoint_remove(c->outdir);
  char scene_path[DSMC_RUN_PATH_MAX];
  if ((st = dsmc__run_path(scene_path, c->outdir, "scene.ini", sim->err))) return st;
  if ((st = fingerprint(scene_path, &scene_len, &scene_crc, sim->err))) return st;
  char *snap = NULL, *buf = NULL;
  size_t snap_len = 0, len = 0;
  if ((st = dsmc__snapshot_encode(sim, &snap, &snap_len)))
    return dsmc__fail(sim->err, st, "%s: cannot encode the state: %s", c->ckpt,
                      dsmc_strerror(st));
  FILE *fp = open_memstream(&buf, &len);
  if (!fp) {
    free(snap);
    return dsmc__fail(sim->err, DSMC_ENOMEM, "%s: out of memory", c->ckpt);
  }
  put(fp, CKPT_MAGIC, 8);
  put_u32(fp, CKPT_FORMAT);
  put_u32(fp, CKPT_ENDIAN);
  put_record(fp, c, cpu_so_far);
  const char *slash = strrchr(c->ts.tmp, '/');
  put_text(fp, slash ? slash + 1 : c->ts.tmp);
  put_u64(fp, rows_len);
  put_u32(fp, rows_crc);
  put_u64(fp, scene_len);
  put_u32(fp, scene_crc);
  dsmc__checkpoint_put_hist(fp, c->hist);
  put_u64(fp, snap_len);
  put(fp, snap, snap_len);
  free(snap);
  if (sim->weights) dsmc__checkpoint_put_hist_errors(fp, c->hist);
  if (ferror(fp) | fclose(fp)) {
    free(buf);
    return dsmc__fail(sim->err, DSMC_ENOMEM, "%s: out of memory", c->ckpt);
  }
  uint32_t crc = crc32_of(buf, len);
  char *grown = realloc(buf, len + 4);
  if (!grown) {
    free(buf);
    return dsmc__fail(sim->err, DSMC_ENOMEM, "%s: out of memory", c->ckpt);
  }
  memcpy(grown + len, &crc, 4);
  st = dsmc__write_atomically(c->ckpt, grown, len + 4, sim->err);
  free(grown);
  if (st) return st;
  c->rows_k = c->k;
  c->rows_len = rows_len;
  c->rows_crc = rows_crc;
  /* the new checkpoint names this part's rows: the ones it came from go,
   * with what a kill during an earlier part's checkpoint left behind */
  if (c->old_rows[0]) {
    unlink(c->old_rows);
    remove_killed_writes(c->outdir);
  }
  c->old_rows[0] = 0;
  return 0;
}

/* ---- reading ---- */
/* A descriptor of the regular file at path (never a link), -1 for anything
 * else; opened non-blocking so that a FIFO cannot hold the open. */
static int open_regular(const char *path) {
  int fd = open(path, O_RDONLY | O_NONBLOCK | O_NOFOLLOW | O_CLOEXEC);
  struct stat sb;
  if (fd >= 0 && (fstat(fd, &sb) != 0 || !S_ISREG(sb.st_mode))) {
    close(fd);
    fd = -1;
  }
  return fd;
}

static int status_complete(const char *outdir) {
  char path[DSMC_RUN_PATH_MAX], line[256], err[DSMC_ERRLEN];
  int fd = dsmc__run_path(path, outdir, "run.tsv", err) ? -1 : open_regular(path);
  FILE *fp = fd < 0 ? NULL : fdopen(fd, "r");
  if (fd >= 0 && !fp) close(fd);
  int complete = 0;
  while (fp && fgets(line, sizeof line, fp))
    if (!strcmp(line, "status\tcomplete\n")) complete = 1;
  if (fp) fclose(fp);
  return complete;
}

/* The envelope: magic, format, byte order, CRC; on success r is at the
 * first field. */
static int check_envelope(const unsigned char *buf, size_t len, const char *path, char *err,
                          reader *r) {
  if (memcmp(buf, CKPT_MAGIC, len < 8 ? len : 8) != 0)
    return dsmc__fail(err, DSMC_EIO, "%s: not a libdsmc run checkpoint (no %s magic at its start)",
                      path, CKPT_MAGIC);
  if (len < CKPT_HEAD + 4)
    return dsmc__fail(err, DSMC_EIO, "%s: truncated: %zu bytes, shorter than a checkpoint header",
                      path, len);
  *r = (reader){buf + 8, len - 8 - 4, 0};
  uint32_t format = get_u32(r), endian = get_u32(r), want;
  if (endian != CKPT_ENDIAN)
    return dsmc__fail(err, DSMC_EIO,
                      "%s: written on a machine of another byte order (or corrupt): marker 0x%08x",
                      path, endian);
  if (format != CKPT_FORMAT)
    return dsmc__fail(err, DSMC_EVERSION, "%s: checkpoint format %u; this libdsmc reads format %u",
                      path, format, CKPT_FORMAT);
  uint32_t crc = crc32_of(buf, len - 4);
  memcpy(&want, buf + len - 4, 4);
  if (crc != want)
    return dsmc__fail(err, DSMC_EIO,
                      "%s: corrupt or truncated: CRC-32 is 0x%08x, the file says 0x%08x", path, crc,
                      want);
  return 0;
}

/* The rows of rows 0..k: the named temporary if it is there, else the start
 * of timeseries.tsv (a stopped run wrote its files); checked by length, CRC
 * and a final newline.  *from_tmp tells which. */
static int find_rows(run_ctx *c, const char *name, const char *path, int *from_tmp, char *err) {
  char tmp[DSMC_RUN_PATH_MAX], tsv[DSMC_RUN_PATH_MAX];
  int st = dsmc__run_path(tmp, c->outdir, name, err);
  if (!st) st = dsmc__run_path(tsv, c->outdir, "timeseries.tsv", err);
  if (st) return st;
  const char *where[2] = {tmp, tsv};
  for (int w = 0; w < 2; w++) {
    int fd = open_regular(where[w]);
    if (fd < 0) continue;
    char *rows = malloc(c->rows_len + 1);
    size_t got = 0;
    while (rows && got < c->rows_len) {
      ssize_t n = read(fd, rows + got, c->rows_len - got);
      if (n <= 0) break;
      got += (size_t)n;
    }
    close(fd);
    if (rows && got == c->rows_len && rows[got - 1] == '\n' &&
        crc32_of(rows, got) == c->rows_crc) {
      c->rows = rows;
      *from_tmp = w == 0;
      if (w == 0) memcpy(c->old_rows, tmp, sizeof c->old_rows); /* the same size */
      return 0;
    }
    free(rows);
  }
  return dsmc__fail(err, DSMC_EIO,
                    "%s: the rows written before it are missing or changed: neither %s nor %s "
                    "begins with its %" PRIu64 " bytes (CRC-32 0x%08x)",
                    path, tmp, tsv, c->rows_len, c->rows_crc);
}

/* The folder's scene.ini must be the one there at the checkpoint, this
 * run's own (a stopped run wrote it) or gone: anything else was edited, and
 * the resumed run would neither use nor keep the edit. */
static int check_scene_ini(const run_ctx *c, uint64_t then_len, uint32_t then_crc,
                           const char *path, char *err) {
  char scene[DSMC_RUN_PATH_MAX];
  uint64_t len;
  uint32_t crc;
  int st = dsmc__run_path(scene, c->outdir, "scene.ini", err);
  if (!st) st = fingerprint(scene, &len, &crc, err);
  if (st) return st;
  /* removing it is harmless: the resumed run writes it */
  if (len == NO_TEXT || (len == then_len && crc == then_crc)) return 0;
  char *own = NULL;
  size_t own_len = 0;
  FILE *fp = open_memstream(&own, &own_len);
  if (!fp) return dsmc__fail(err, DSMC_ENOMEM, "out of memory");
  dsmc__put_scene_ini(c->sim, fp);
  fclose(fp);
  int same = own && len == own_len && crc == crc32_of(own, own_len);
  free(own);
  if (same) return 0;
  return dsmc__fail(err, DSMC_EIO,
                    "%s: changed since the checkpoint was written: the resumed run continues the "
                    "scene inside %s and would replace it; undo the edit (or move the file "
                    "away), or start a new run",
                    scene, path);
}

/* The fields up to the rows' name, which must be a temporary of the run's
 * (a plain name in OUTDIR). */
static int get_record(reader *r, run_ctx *c, char **rows_name, const char *path, char *err) {
  c->k = get_u64(r);
  c->nobs = get_u64(r);
  c->s0_coll = get_f64(r);
  c->s0_time = get_f64(r);
  c->force = get_i32(r);
  c->rec.resumes = get_u32(r);
  c->rec.resumed_at = get_u64(r);
  int64_t start;
  get(r, &start, sizeof start);
  c->rec.start = (time_t)start;
  c->rec.cpu_before = get_f64(r);
  c->rec.estimate = get_f64(r);
  c->rec.estimate_left = get_f64(r);
  if (get_text(r, &c->rec.command) || get_text(r, &c->rec.resumed_by) ||
      get_text(r, rows_name) || !*rows_name || strchr(*rows_name, '/') ||
      strncmp(*rows_name, ROWS_PREFIX, strlen(ROWS_PREFIX)))
    return dsmc__fail(err, DSMC_EIO, "%s: corrupt: a bad text field", path);
  return 0;
}



int dsmc__checkpoint_load(run_ctx *c, char *err) {
  char path[DSMC_RUN_PATH_MAX];
  struct stat sb;
  if (stat(c->outdir, &sb) != 0 || !S_ISDIR(sb.st_mode))
    return dsmc__fail(err, DSMC_EIO, "%s: no such folder", c->outdir);
  int st = dsmc__run_path(c->ckpt, c->outdir, DSMC_CHECKPOINT_FILE, err);
  if (st) return st;
  memcpy(path, c->ckpt, sizeof path);
  if (access(path, F_OK) != 0 && errno == ENOENT) {
    if (status_complete(c->outdir))
      return dsmc__fail(err, DSMC_EIO,
                        "%s: the run there is complete (run.tsv: status complete), nothing to "
                        "resume",
                        c->outdir);
    return dsmc__fail(err, DSMC_EIO,
                      "%s: no checkpoint to resume (a run writes one every run.checkpoint_every "
                      "observations)",
                      path);
  }
  unsigned char *buf = NULL;
  size_t len = 0;
  reader r;
  char *rows_name = NULL;
  st = dsmc__read_whole_file(path, &buf, &len, err);
  if (!st) st = check_envelope(buf, len, path, err, &r);
  if (st) goto done;
  if ((st = get_record(&r, c, &rows_name, path, err))) goto done;
  c->rows_len = get_u64(&r);
  c->rows_crc = get_u32(&r);
  c->rows_k = c->k;
  uint64_t scene_len = get_u64(&r);
  uint32_t scene_crc = get_u32(&r);
  /* the snapshot follows the histogram, whose size the scene gives: read
   * the histogram's place, restore the sim, then come back to it */
  reader at_hist = r;
  if ((st = dsmc__checkpoint_skip_hist(&r, path, err))) goto done;
  uint64_t snap_len = get_u64(&r);
  if (r.short_read || snap_len > r.left) {
    st = dsmc__fail(err, DSMC_EIO, "%s: corrupt: its snapshot should have %" PRIu64
                    " bytes, %zu are there", path, snap_len, r.left);
    goto done;
  }
  char label[4300];
  snprintf(label, sizeof label, "%s (its snapshot)", path);
  if ((st = dsmc__snapshot_decode(r.p, snap_len, label, &c->sim, err))) goto done;
  reader after_snap = {r.p + snap_len, r.left - snap_len, 0};
  const dsmc_plan *pl = dsmc__sim_plan(c->sim);
  if (!pl->has_length || c->nobs != dsmc__run_observations(pl) || !(c->k > 0 && c->k < c->nobs) ||
      !pl->checkpoint_every || !(c->rows_len > 0)) {
    st = dsmc__fail(err, DSMC_EIO,
                    "%s: corrupt: observation %" PRIu64 " of %" PRIu64 " does not fit its scene",
                    path, c->k, c->nobs);
    goto done;
  }
  if ((st = dsmc__checkpoint_get_hist(c, &at_hist, path, err))) goto done;
  if ((st = dsmc__checkpoint_get_hist_errors(c, &after_snap, path, err))) goto done;
  int from_tmp = 0;
  if ((st = find_rows(c, rows_name, path, &from_tmp, err))) goto done;
  st = check_scene_ini(c, scene_len, scene_crc, path, err);
done:
  free(buf);
  free(rows_name);
  if (st) {
    dsmc_sim_free(c->sim);
    c->sim = NULL;
    dsmc_hist_free(c->hist);
    c->hist = NULL;
    free(c->rows);
    c->rows = NULL;
    c->old_rows[0] = 0;
  }
  return st;
}

void dsmc__checkpoint_remove(const char *outdir) {
  char path[DSMC_RUN_PATH_MAX], err[DSMC_ERRLEN], *rows_name = NULL;
  if (dsmc__run_path(path, outdir, DSMC_CHECKPOINT_FILE, err)) return;
  unsigned char *buf = NULL;
  size_t len = 0;
  reader r;
  run_ctx c;
  memset(&c, 0, sizeof c);
  /* the rows temporary it names too, if the file is whole */
  if (!dsmc__read_whole_file(path, &buf, &len, err) && !check_envelope(buf, len, path, err, &r) &&
      !get_record(&r, &c, &rows_name, path, err)) {
    char tmp[DSMC_RUN_PATH_MAX];
    if (!dsmc__run_path(tmp, outdir, rows_name, err)) unlink(tmp);
  }
  free(c.rec.command);
  free(c.rec.resumed_by);
  free(rows_name);
  free(buf);
  unlink(path);
  remove_killed_writes(outdir);
}
