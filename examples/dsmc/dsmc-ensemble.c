/* dsmc ensemble SCENE -o DIR [--replicas R] [--sweep KEY=LIST ...]
 *                  [--average-from X] [SECTION.KEY=VALUE ...]
 * A campaign: every point of the sweep grid, R independent replicas each.
 * Replica r of point k runs with system.stream = base + k R + r, so its
 * random numbers come from a block of the seed's sequence that no other
 * replica touches, and the results do not depend on how many ranks ran the
 * campaign or in which order.  Layout of DIR (see doc/campaigns.md):
 *   campaign.ini          what was asked; a rerun must ask the same (resume)
 *   .point-0003.part/     a point in progress: r00/, r01/, ... (replica runs)
 *   point-0003/           a finished point (the .part folder, renamed)
 *   summary.tsv           one row per point */
#include <dsmc.h>
#include <errno.h>
#include <inttypes.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <time.h>

#include "dsmc-ensemble-cmd.h"
#include "ensemble.h"

#define ERRLEN 10000

static void usage(FILE *out) {
  fprintf(out,
          "usage: dsmc ensemble SCENE -o DIR [--replicas R] [--sweep KEY=LIST ...]\n"
          "                     [--average-from X] [SECTION.KEY=VALUE ...]\n"
          "  R independent replicas (default 4) of every point of the sweep grid;\n"
          "  LIST is a,b,c or START:STOP:STEP; several --sweep keys form a grid.\n"
          "  Run it as it is or under mpirun -np K; rerunning resumes a campaign.\n");
}

typedef struct ensemble {
  campaign c;
  const char *unit; /* "collisions" or "t": the column the run is measured in */
  size_t npoints;
  size_t *finished; /* rank 0: replicas finished per point */
  size_t failed_points;
  dsmc_lock *lock; /* rank 0: the campaign folder's, for the whole campaign */
} ensemble;

static int parse_args(int argc, char **argv, campaign *c, char *err) {
  c->replicas = 4;
  c->average_from = NAN;
  for (int i = 0; i < argc; i++) {
    const char *a = argv[i];
    int has_value = i + 1 < argc;
    if (!strcmp(a, "-o") || !strcmp(a, "--replicas") || !strcmp(a, "--sweep") ||
        !strcmp(a, "--average-from")) {
      if (!has_value) {
        snprintf(err, ERRLEN, "%s needs a value", a);
        return -1;
      }
      const char *v = argv[++i];
      char *end;
      if (!strcmp(a, "-o"))
        c->dir = v;
      else if (!strcmp(a, "--sweep")) {
        if (sweep_add(&c->sw, v, err, ERRLEN)) return -1;
      } else if (!strcmp(a, "--replicas")) {
        long r = strtol(v, &end, 10);
        if (*end || end == v || r < 1 || r > 100000) {
          snprintf(err, ERRLEN, "--replicas %s: expected an integer 1..100000", v);
          return -1;
        }
        c->replicas = (size_t)r;
      } else {
        c->average_from = strtod(v, &end);
        if (*end || end == v || !(c->average_from >= 0)) {
          snprintf(err, ERRLEN, "--average-from %s: expected a number >= 0", v);
          return -1;
        }
      }
    } else if (a[0] == '-') {
      snprintf(err, ERRLEN, "unknown option '%s'", a);
      return -1;
    } else if (!c->scene_path && !strchr(a, '=')) {
      c->scene_path = a;
    } else if (strchr(a, '=')) {
      c->overrides = realloc(c->overrides, (c->noverrides + 1) * sizeof *c->overrides);
      if (!c->overrides) {
        snprintf(err, ERRLEN, "out of memory");
        return -1;
      }
      c->overrides[c->noverrides++] = (char *)a;
    } else {
      snprintf(err, ERRLEN, "unexpected argument '%s' (one scene only)", a);
      return -1;
    }
  }
  if (!c->scene_path || !c->dir) {
    snprintf(err, ERRLEN, "%s", !c->scene_path ? "no scene given" : "-o DIR is required");
    return -1;
  }
  return 0;
}

/* The scene of point k: file, overrides, then the sweep's values; stream
 * (if not NULL) sets system.stream.  NULL with the message in err. */
static dsmc_scene *point_scene(const campaign *c, size_t k, const uint64_t *stream, char *err,
                               int *status) {
  dsmc_scene *sc;
  if (dsmc_scene_new(&sc)) {
    snprintf(err, ERRLEN, "out of memory");
    return NULL;
  }
  int st = dsmc_scene_load_file(sc, c->scene_path);
  for (size_t i = 0; !st && i < c->noverrides; i++)
    st = dsmc_scene_set_override(sc, c->overrides[i]);
  for (size_t a = 0; !st && a < c->sw.naxes; a++) {
    char buf[1024];
    snprintf(buf, sizeof buf, "%s=%s", c->sw.axes[a].key, sweep_value(&c->sw, k, a));
    st = dsmc_scene_set_override(sc, buf);
  }
  if (!st && stream) {
    char buf[64];
    snprintf(buf, sizeof buf, "system.stream=%" PRIu64, *stream);
    st = dsmc_scene_set_override(sc, buf);
  }
  if (!st) st = dsmc_scene_validate(sc);
  if (status) *status = st;
  if (st) {
    snprintf(err, ERRLEN, "%s", dsmc_scene_errmsg(sc));
    dsmc_scene_free(sc);
    return NULL;
  }
  return sc;
}

static double cpu_seconds(void) {
  struct timespec ts;
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
  return ts.tv_sec + 1e-9 * ts.tv_nsec;
}

static const char *verdict_name(const dsmc_stability *s) {
  switch (s->verdict) {
  case DSMC_STABILITY_STEADY: return "steady";
  case DSMC_STABILITY_COOLING: return s->runaway ? "cooling-runaway" : "cooling";
  case DSMC_STABILITY_HEATING: return s->runaway ? "heating-runaway" : "heating";
  default: return "undetermined";
  }
}

static void poll_others(double fraction, const dsmc_state *st, void *user_data) { schedule_poll(); }

/* The folder point k is merged in (CAMPAIGN_PATH_MAX bytes); -1 when it does not fit. */
static int part_dir(const campaign *c, size_t k, char *buf) {
  char name[64];
  campaign_point_name(k, name, sizeof name);
  return path_format(buf, "%s/.%s.part", c->dir, name);
}

/* One replica: its own folder, then replica.tsv (last) saying how it went. */
static void run_replica(size_t job, void *ctx) {
  ensemble *e = ctx;
  const campaign *c = &e->c;
  size_t k = job / c->replicas, r = job % c->replicas;
  char part[CAMPAIGN_PATH_MAX], dir[CAMPAIGN_PATH_MAX], err[ERRLEN];
  replica_result res = {.stream = c->stream_base + job, .stability = "-"};
  /* parse_args checked the campaign folder's name: these fit */
  if (part_dir(c, k, part) || campaign_replica_dir(part, r, dir)) return;
  double t0 = cpu_seconds();
  dsmc_scene *sc = point_scene(c, k, &res.stream, err, NULL);
  dsmc_sim *sim = NULL;
  if (sc && dsmc_sim_create(sc, &sim)) snprintf(err, ERRLEN, "%s", dsmc_scene_errmsg(sc));
  dsmc_scene_free(sc);
  if (sim) {
    if (dsmc_sim_run(sim, dir, poll_others, NULL))
      snprintf(err, ERRLEN, "%s", dsmc_sim_errmsg(sim));
    else
      res.ok = 1;
    dsmc_stability sb;
    if (!dsmc_sim_stability(sim, &sb))
      snprintf(res.stability, sizeof res.stability, "%s", verdict_name(&sb));
    dsmc_sim_free(sim);
  }
  res.cpu = cpu_seconds() - t0;
  tsv_field(res.message, sizeof res.message, res.ok ? "-" : err);
  if (replica_result_write(dir, &res, err, ERRLEN))
    fprintf(stderr, "dsmc ensemble: %s\n", err); /* the merge reports it as not finished */
}

/* Rank 0: merge a point whose replicas are all done and publish its folder. */
static void finish_point(ensemble *e, size_t k) {
  const campaign *c = &e->c;
  char part[CAMPAIGN_PATH_MAX], name[64], final[CAMPAIGN_PATH_MAX], err[ERRLEN];
  campaign_point_name(k, name, sizeof name);
  int st = part_dir(c, k, part) || path_format(final, "%s/%s", c->dir, name);
  if (st) snprintf(err, ERRLEN, "%.300s: path too long", c->dir);
  else st = merge_point(c, k, part, e->unit, err, ERRLEN);
  if (!st) st = point_checksums_write(part, err, ERRLEN);
  if (!st && rename(part, final)) {
    snprintf(err, ERRLEN, "%s -> %s: %s", part, final, strerror(errno));
    st = -1;
  }
  if (st) {
    fprintf(stderr, "dsmc ensemble: point %zu: %s\n", k, err);
    e->failed_points++;
    return;
  }
  printf("dsmc ensemble: point %zu of %zu done:", k + 1, e->npoints);
  for (size_t a = 0; a < c->sw.naxes; a++)
    printf(" %s=%s", c->sw.axes[a].key, sweep_value(&c->sw, k, a));
  putchar('\n');
  fflush(stdout);
}

static void replica_done(size_t job, void *ctx) {
  ensemble *e = ctx;
  size_t k = job / e->c.replicas;
  if (++e->finished[k] == e->c.replicas) finish_point(e, k);
}

/* FNV-1a of the scene file: a rerun with an edited scene is not a resume. */
static int file_checksum(const char *path, uint64_t *h, char *err) {
  FILE *fp = fopen(path, "rb");
  if (!fp) {
    snprintf(err, ERRLEN, "%s: cannot read: %s", path, strerror(errno));
    return -1;
  }
  *h = 0xcbf29ce484222325ULL;
  for (int ch; (ch = getc(fp)) != EOF;) *h = (*h ^ (unsigned char)ch) * 0x100000001b3ULL;
  fclose(fp);
  return 0;
}

/* campaign.ini: written by the first run, compared by every rerun (all but
 * the scene's path: its content is compared through its checksum). */
static int campaign_file(const ensemble *e, char *err) {
  const campaign *c = &e->c;
  uint64_t h;
  if (file_checksum(c->scene_path, &h, err)) return -1;
  char *text = NULL;
  size_t len = 0;
  FILE *m = open_memstream(&text, &len);
  if (!m) return -1;
  fprintf(m, "# dsmc ensemble campaign; rerunning the same command resumes it\n");
  fprintf(m, "[campaign]\nlibdsmc = %s\nscene = %s\nscene_fnv1a = %016" PRIx64 "\n",
          dsmc_version_string(), c->scene_path, h);
  fprintf(m, "replicas = %zu\nstream_base = %" PRIu64 "\n", c->replicas, c->stream_base);
  if (isnan(c->average_from))
    fprintf(m, "average_from = later half\n");
  else
    fprintf(m, "average_from = %.17g\n", c->average_from);
  for (size_t i = 0; i < c->noverrides; i++) fprintf(m, "override = %s\n", c->overrides[i]);
  for (size_t a = 0; a < c->sw.naxes; a++) {
    fprintf(m, "sweep = %s=", c->sw.axes[a].key);
    for (size_t i = 0; i < c->sw.axes[a].n; i++)
      fprintf(m, "%s%s", i ? "," : "", c->sw.axes[a].values[i]);
    fputc('\n', m);
  }
  fclose(m);
  char path[CAMPAIGN_PATH_MAX];
  int st = 0;
  FILE *fp = path_format(path, "%s/campaign.ini", c->dir) ? NULL : fopen(path, "r");
  if (fp) {
    enum { MAX_CAMPAIGN = 1 << 20 };
    char *old = malloc(MAX_CAMPAIGN + 1);
    size_t n = old ? fread(old, 1, MAX_CAMPAIGN, fp) : 0;
    fclose(fp);
    if (!old) {
      snprintf(err, ERRLEN, "%s: out of memory", path);
      st = -1;
    } else {
      old[n] = 0;
      st = campaign_ini_compare(old, n, text, path, c->scene_path, err, ERRLEN);
    }
    free(old);
  } else {
    atomic_file f;
    if (!atomic_open(&f, c->dir, "campaign.ini", err, ERRLEN))
      st = -1;
    else {
      fwrite(text, 1, len, f.fp);
      st = atomic_commit(&f, err, ERRLEN);
    }
  }
  free(text);
  return st;
}

/* Under the lock: the temporaries of the unfinished point k's files, its
 * replicas' and their runs', all left by dead processes. */
static void clean_point(const campaign *c, const char *part) {
  static const char *const point_files[] = {"timeseries.tsv", "histogram.tsv", "replicas.tsv",
                                            "point.tsv", NULL};
  static const char *const replica_files[] = {"replica.tsv", "timeseries.tsv", "histogram.tsv",
                                              "scene.ini", "run.tsv", "checkpoint.dsmc", NULL};
  char rdir[CAMPAIGN_PATH_MAX];
  dsmc_folder_clean(part, point_files, NULL);
  for (size_t r = 0; r < c->replicas; r++)
    if (!campaign_replica_dir(part, r, rdir)) dsmc_folder_clean(rdir, replica_files, NULL);
}

static int is_dir_entry(const char *path) {
  struct stat sb;
  return stat(path, &sb) == 0;
}

/* Rank 0: the scene and sweep keys are sound, the folder is ours; the jobs
 * still to run (finished points and finished replicas are skipped). */
static int plan_campaign(ensemble *e, size_t **jobs, size_t *njobs, char *err) {
  campaign *c = &e->c;
  int st;
  dsmc_scene *sc = point_scene(c, 0, NULL, err, &st);
  if (!sc && (st == DSMC_ESCENE || st == DSMC_EIO || c->sw.naxes == 0)) return -1;
  /* a value out of range at point 0 is that point's failure, not the campaign's */
  if (!sc) {
    char ignore[ERRLEN];
    sc = point_scene(
        &(campaign){
            .scene_path = c->scene_path, .overrides = c->overrides, .noverrides = c->noverrides},
        0, NULL, ignore, NULL);
    if (!sc) return -1;
  }
  const char *stream = dsmc_scene_get(sc, "system", "stream");
  c->stream_base = stream ? strtoull(stream, NULL, 10) : 0;
  e->unit = dsmc_scene_get(sc, "run", "collisions") ? "collisions" : "t";
  for (size_t a = 0; a < c->sw.naxes; a++) {
    const char *key = c->sw.axes[a].key;
    if (!strcmp(key, "system.stream") || !strncmp(key, "observe.", 8)) {
      snprintf(err, ERRLEN, "--sweep %s: %s", key,
               key[1] == 'y' ? "the ensemble sets system.stream per replica"
                             : "[observe] keys fix the summary's columns and cannot be swept");
      dsmc_scene_free(sc);
      return -1;
    }
    char buf[1024];
    snprintf(buf, sizeof buf, "%s=%s", key, c->sw.axes[a].values[0]);
    if (dsmc_scene_set_override(sc, buf) == DSMC_ESCENE) {
      snprintf(err, ERRLEN, "--sweep %s: %s", key, dsmc_scene_errmsg(sc));
      dsmc_scene_free(sc);
      return -1;
    }
  }
  dsmc_scene_free(sc);
  if (c->stream_base + sweep_points(&c->sw) * c->replicas > 1000000) {
    snprintf(err, ERRLEN,
             "%zu points x %zu replicas from stream %" PRIu64 " exceed the 1e6 replica streams",
             sweep_points(&c->sw), c->replicas, c->stream_base);
    return -1;
  }
  if (make_folder(c->dir, err, ERRLEN) || dsmc_lock_take(c->dir, &e->lock, err, ERRLEN))
    return -1;
  static const char *const campaign_files[] = {"campaign.ini", "summary.tsv", NULL};
  dsmc_folder_clean(c->dir, campaign_files, NULL);
  if (campaign_file(e, err)) return -1;
  *jobs = malloc((e->npoints * c->replicas + 1) * sizeof **jobs);
  if (!*jobs) return -1;
  *njobs = 0;
  for (size_t k = 0; k < e->npoints; k++) {
    char name[64], path[CAMPAIGN_PATH_MAX], part[CAMPAIGN_PATH_MAX], rdir[CAMPAIGN_PATH_MAX];
    campaign_point_name(k, name, sizeof name);
    if (path_format(path, "%s/%s/point.tsv", c->dir, name) || part_dir(c, k, part)) {
      snprintf(err, ERRLEN, "%.300s: path too long", c->dir);
      return -1;
    }
    if (is_dir_entry(path)) {
      char pointdir[CAMPAIGN_PATH_MAX];
      if (path_format(pointdir, "%s/%s", c->dir, name) ||
          point_checksums_check(pointdir, err, ERRLEN)) {
        size_t n = strlen(err);
        snprintf(err + n, ERRLEN - n, "; remove %s to run the point again", pointdir);
        return -1;
      }
      e->finished[k] = c->replicas;
      continue;
    }
    clean_point(c, part);
    for (size_t r = 0; r < c->replicas; r++) {
      replica_result res;
      if (!campaign_replica_dir(part, r, rdir) && !replica_result_read(rdir, &res) &&
          res.stream == c->stream_base + k * c->replicas + r)
        e->finished[k]++;
      else
        (*jobs)[(*njobs)++] = k * c->replicas + r;
    }
    if (e->finished[k] == c->replicas) finish_point(e, k);
  }
  return 0;
}

/* Failed replicas over the whole summary (its replicas_failed column). */
static size_t count_failed(const campaign *c) {
  char path[CAMPAIGN_PATH_MAX];
  FILE *fp = path_format(path, "%s/summary.tsv", c->dir) ? NULL : fopen(path, "r");
  if (!fp) return 1;
  char *line = NULL;
  size_t cap = 0, failed = 0;
  long col = -1;
  for (long lineno = 0; getline(&line, &cap, fp) > 0; lineno++) {
    char *save = NULL, *f = strtok_r(line, "\t\n", &save);
    for (long j = 0; f; j++, f = strtok_r(NULL, "\t\n", &save)) {
      if (lineno == 0 && !strcmp(f, "replicas_failed"))
        col = j;
      else if (lineno > 0 && j == col)
        failed += strtoul(f, NULL, 10);
    }
  }
  free(line);
  fclose(fp);
  return failed;
}

int dsmc_ensemble_command(int argc, char **argv) {
  ensemble e = {0};
  char err[ERRLEN] = "";
  if (argc >= 1 && (!strcmp(argv[0], "-h") || !strcmp(argv[0], "--help"))) {
    usage(stdout);
    return 0;
  }
  /* a command line that is not one prints the usage; a folder it cannot
   * use (its name too long) is not a usage error */
  int bad_args = parse_args(argc, argv, &e.c, err);
  if (bad_args || campaign_dir_check(e.c.dir, err, ERRLEN)) {
    fprintf(stderr, "dsmc ensemble: %s\n", err);
    if (bad_args) usage(stderr);
    free(e.c.overrides);
    sweep_free(&e.c.sw);
    return 2;
  }
  if (schedule_init(NULL, NULL)) {
    fprintf(stderr, "dsmc ensemble: MPI_Init failed\n");
    return 2;
  }
  e.npoints = sweep_points(&e.c.sw);
  size_t *jobs = NULL, njobs = 0;
  int code = 0;
  if (schedule_rank() == 0) {
    e.finished = calloc(e.npoints, sizeof *e.finished);
    if (!e.finished) snprintf(err, ERRLEN, "out of memory");
    if (!e.finished || plan_campaign(&e, &jobs, &njobs, err)) {
      fprintf(stderr, "dsmc ensemble: %s\n", err);
      code = 2;
    } else
      printf("dsmc ensemble: %zu points x %zu replicas, %zu jobs to run on %d rank%s\n", e.npoints,
             e.c.replicas, njobs, schedule_size(), schedule_size() > 1 ? "s" : "");
    fflush(stdout);
  }
  code = schedule_broadcast(code);
  if (!code) {
    e.c.stream_base = (uint64_t)schedule_broadcast((int)e.c.stream_base);
    schedule_run(jobs, njobs, run_replica, replica_done, &e);
    if (schedule_rank() == 0) {
      if (merge_summary(&e.c, err, ERRLEN)) {
        fprintf(stderr, "dsmc ensemble: %s\n", err);
        code = 1;
      } else {
        size_t failed = count_failed(&e.c);
        printf("dsmc ensemble: summary in %s/summary.tsv%s\n", e.c.dir,
               failed ? " (some replicas failed: see its message column)" : "");
        code = failed || e.failed_points ? 1 : 0;
      }
    }
    code = schedule_broadcast(code);
  }
  dsmc_lock_release(e.lock);
  free(jobs);
  free(e.finished);
  free(e.c.overrides);
  sweep_free(&e.c.sw);
  schedule_finalize();
  return code;
}
