/* dsmc ensemble: a campaign of independent replicas over a parameter sweep.
 * The pieces, one file each:
 *   ensemble-sweep.c     KEY=LIST arguments and the grid of points
 *   ensemble-tsv.c       reading the TSV files a run writes
 *   ensemble-files.c     atomic files, folder names, replica.tsv
 *   ensemble-campaign.c  campaign.ini against what a rerun asks
 *   ensemble-merge.c     replicas -> one point folder, points -> summary.tsv
 *   ensemble-schedule.c  spreading (point, replica) jobs over MPI ranks
 *   dsmc-ensemble.c      the command: campaign folder, resume, one replica
 * See doc/campaigns.md for the layout of the output folder. */
#ifndef DSMC_ENSEMBLE_H
#define DSMC_ENSEMBLE_H

#include <stddef.h>
#include <stdint.h>
#include <stdio.h>

/* ---- sweeps ---- */
typedef struct sweep_axis {
  char *key;     /* SECTION.KEY, as a driver override */
  char **values; /* the values, as text */
  size_t n;
} sweep_axis;

typedef struct sweep {
  sweep_axis *axes;
  size_t naxes;
} sweep;

/* Adds one "KEY=LIST" axis; LIST is "a,b,c" or "start:stop:step" (stop
 * included within a step/1e6).  0, or -1 with a message naming arg in err. */
int sweep_add(sweep *sw, const char *arg, char *err, size_t errlen);
/* Points of the grid: the product of the axes' lengths (1 with no axis). */
size_t sweep_points(const sweep *sw);
/* The value of axis a at point k; the first axis varies slowest. */
const char *sweep_value(const sweep *sw, size_t k, size_t a);
void sweep_free(sweep *sw);

/* ---- TSV tables (header line + rows of numbers) ---- */
typedef struct tsv_table {
  char **names;
  size_t ncols, nrows;
  double *data; /* nrows x ncols, row-major; NAN where a cell is "NA" */
} tsv_table;

/* 0, or -1 with a message naming the file (and line) in err. */
int tsv_read(const char *path, tsv_table *t, char *err, size_t errlen);
/* Column index of name, or -1. */
long tsv_column(const tsv_table *t, const char *name);
void tsv_free(tsv_table *t);
/* One number as written in every merged file: %.9g, or NA when not finite. */
void tsv_put(FILE *fp, const char *sep, double x);

/* ---- paths ---- */
/* Bytes of any path the campaign builds, terminator included. */
#define CAMPAIGN_PATH_MAX 4096
/* Room the campaign folder's name leaves for what goes under it:
 * ".point-NNNN.part/rNN/" and the longest name a run writes there. */
#define CAMPAIGN_NAME_MAX 128
/* A formatted path into buf (CAMPAIGN_PATH_MAX bytes); -1 and buf "" when
 * it does not fit, so a cut path never names another file. */
int path_format(char *buf, const char *fmt, ...) __attribute__((format(printf, 2, 3)));
/* -1 with a message naming the folder and the limit when dir leaves no room. */
int campaign_dir_check(const char *dir, char *err, size_t errlen);

/* ---- files written whole or not at all ---- */
typedef struct atomic_file {
  char path[CAMPAIGN_PATH_MAX], tmp[CAMPAIGN_PATH_MAX];
  FILE *fp;
} atomic_file;
/* Temporaries are DIR/.NAME.XXXXXX, the run stage's pattern, so one sweep
 * finds the leftovers of a dead process. */
#define CAMPAIGN_TMP_PREFIX "."
/* Opens a temporary name beside DIR/NAME; NULL with a message in err. */
FILE *atomic_open(atomic_file *f, const char *dir, const char *name, char *err, size_t errlen);
/* Closes and renames onto path (0), or removes the temporary (-1, err). */
int atomic_commit(atomic_file *f, char *err, size_t errlen);
/* mkdir -p; 0 or -1 with a message. */
int make_folder(const char *dir, char *err, size_t errlen);
/* Copies text into a TSV field: tabs and newlines become spaces, "" becomes "-". */
void tsv_field(char *dst, size_t len, const char *text);

/* ---- campaign.ini ---- */
/* old: the folder's campaign.ini (n bytes read, terminated; its "scene = "
 * line is removed in place), text: the one this run would write.  0 when
 * they ask the same (the scene's path aside: its content counts, through
 * scene_fnv1a), or -1 with a message naming path in err. */
int campaign_ini_compare(char *old, size_t n, const char *text, const char *path,
                         const char *scene_path, char *err, size_t errlen);

/* ---- the campaign ---- */
typedef struct campaign {
  const char *scene_path;
  char **overrides; /* applied to every point before its sweep values */
  size_t noverrides;
  sweep sw;
  size_t replicas;
  double average_from; /* start of the averaging window (run's unit); NAN: half the run */
  const char *dir;
  uint64_t stream_base; /* the scene's own system.stream */
} campaign;

/* Folder of point k ("point-0003") and of replica r inside a folder. */
void campaign_point_name(size_t k, char *buf, size_t len);
/* 0, or -1 (buf "") when the path does not fit in CAMPAIGN_PATH_MAX. */
int campaign_replica_dir(const char *pointdir, size_t r, char *buf);

/* Each replica leaves replica.tsv (written last, atomically) in its folder. */
typedef struct replica_result {
  int ok;             /* 1: the run completed */
  uint64_t stream;    /* system.stream it ran with */
  double cpu;         /* CPU seconds of the run */
  char stability[32]; /* verdict: steady, cooling, heating, undetermined (+ " runaway") */
  char message[512];  /* why it failed, or "-" */
} replica_result;
int replica_result_write(const char *dir, const replica_result *res, char *err, size_t errlen);
/* 0 if dir holds a readable replica.tsv, -1 otherwise. */
int replica_result_read(const char *dir, replica_result *res);

/* Merges the replicas in partdir (replica folders r00, r01, ...) into its
 * timeseries.tsv, histogram.tsv, replicas.tsv and point.tsv (the point's
 * summary row with its header).  0, or -1 with a message in err;
   unit is the column the run is measured in ("collisions" or "t"). */
int merge_point(const campaign *c, size_t k, const char *partdir, const char *unit, char *err,
                size_t errlen);
/* summary.tsv from every point's point.tsv, in point order. */
/* POINT/checksums.fnv1a: every file of a finished point with its FNV-1a,
 * written last (0, or -1 and err); checked by a rerun, which refuses a
 * point whose files changed, naming the file. */
int point_checksums_write(const char *partdir, char *err, size_t errlen);
int point_checksums_check(const char *pointdir, char *err, size_t errlen);
int merge_summary(const campaign *c, char *err, size_t errlen);

/* ---- scheduling over ranks ---- */
/* MPI_Init when built with MPI; rank 0 of 1 otherwise. */
int schedule_init(int *argc, char ***argv);
void schedule_finalize(void);
int schedule_rank(void);
int schedule_size(void);
/* Rank 0's value of x on every rank. */
int schedule_broadcast(int x);
/* Runs every job of jobs[0..njobs) (only rank 0's list is read) on some
 * rank, handing out one job at a time as ranks become free (dynamic
 * balance).  run(job) executes on the rank that got it; done(job) is
 * called on rank 0 when each job has finished, in completion order. */
typedef void (*schedule_fn)(size_t job, void *ctx);
void schedule_run(const size_t *jobs, size_t njobs, schedule_fn run, schedule_fn done, void *ctx);
/* Rank 0 calls this often while it runs a job itself (from the run's
 * progress callback): it answers the other ranks' requests. */
void schedule_poll(void);

#endif
