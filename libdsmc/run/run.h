/* A run of a scene in progress (run.c) and its checkpoints
 * (run-checkpoint.c, run-checkpoint-hist.c).  Not installed. */
#ifndef DSMC_RUN_H
#define DSMC_RUN_H

#include "sim/sim.h"

#include <stdio.h>
#include <time.h>

#define DSMC_CHECKPOINT_FILE "checkpoint.dsmc"

/* Paths in the output folder, OUTDIR/NAME, terminator included.  A longer
 * one is an error (dsmc__run_path), never cut. */
#define DSMC_RUN_PATH_MAX 4096
/* The longest NAME the run writes there (".checkpoint.dsmc.XXXXXX"), with room to spare. */
#define DSMC_RUN_NAME_MAX 64
/* OUTDIR/NAME into buf (DSMC_RUN_PATH_MAX bytes); err names the path and the limit. */
int dsmc__run_path(char *buf, const char *dir, const char *name, char *err);
/* The output folder's name leaves room for every NAME (checked before anything is written). */
int dsmc__run_check_outdir(const char *dir, char *err);

/* An output file written to a mkstemp temporary in the folder. */
typedef struct out_file {
  char path[DSMC_RUN_PATH_MAX], tmp[DSMC_RUN_PATH_MAX];
  FILE *fp;
} out_file;
int dsmc__out_open(out_file *o, const char *dir, const char *name, char *err);
/* Flushes and closes; the temporary stays until commit or discard. */
int dsmc__out_close(out_file *o, char *err);
/* Renames the finished temporary over the file. */
int dsmc__out_commit(out_file *o, char *err);
/* Removes the temporary (if any) and forgets the file. */
void dsmc__out_discard(out_file *o);
/* mkdir -p of the output folder. */
int dsmc__make_dir(const char *dir, char *err);

/* An output folder's lock (run-lock.c). */
struct dsmc_lock {
  int fd; /* the folder, opened and flocked */
};
/* The names a run writes in its folder, NULL-terminated: their temporaries
 * found under the lock are leftovers of a dead process. */
extern const char *const dsmc__run_file_names[];

/* What run.tsv records besides the sim. */
typedef struct run_record {
  char *command;       /* the command that started the run (owned; NULL: a library call) */
  time_t start;        /* when the run started (its first part, if resumed) */
  double cpu_start;    /* this process's CPU clock when its part began */
  double cpu_before;   /* CPU seconds of the earlier parts, up to their checkpoint */
  double estimate;     /* CPU seconds estimated for the whole run at its start */
  double estimate_left; /* resumed: for what is left */
  uint32_t resumes;    /* times it has been resumed */
  char *resumed_by;    /* the last resume's command (owned; NULL: not resumed) */
  uint64_t resumed_at; /* the observation it was resumed from */
} run_record;

typedef struct run_ctx {
  dsmc_sim *sim;
  const char *outdir;
  dsmc_run_options opt;
  run_record rec;
  int force;              /* started with options.force: a resume runs on past the limits too */
  dsmc_hist *hist;        /* NULL without observe.histogram */
  out_file ts;            /* the rows so far, in their temporary */
  uint64_t k, nobs;       /* rows 0..k are written; the last one is row nobs */
  double s0_coll, s0_time; /* the origin the observation schedule is measured from */
  char ckpt[DSMC_RUN_PATH_MAX]; /* OUTDIR/checkpoint.dsmc */
  uint64_t rows_k;        /* the last checkpoint's k (0: none yet) */
  uint64_t rows_len;      /* bytes of the rows then (0: no checkpoint yet) */
  uint32_t rows_crc;      /* and their CRC-32 */
  char *rows;             /* resumed: the rows so far, read and checked, until copied */
  char old_rows[DSMC_RUN_PATH_MAX]; /* resumed: the temporary its rows came from, dropped at the
                           * next checkpoint or the end ("" none) */
} run_ctx;

/* Observations after row 0 (the last lands on the run length exactly):
 * every `every`, or with per_decade the first at `every` and per_decade of
 * them per decade. */
static inline uint64_t dsmc__run_observations(const dsmc_plan *pl) {
  double n = isnan(pl->per_decade)
                 ? ceil(pl->length / pl->every - 1e-9)
                 : pl->every < pl->length ? 1 + ceil(pl->per_decade * log10(pl->length / pl->every) - 1e-9)
                                          : 1;
  return n < 1 ? 1 : (uint64_t)n;
}
/* Where observation k of nobs falls, in the run's unit. */
static inline double dsmc__run_target(const dsmc_plan *pl, uint64_t k, uint64_t nobs) {
  if (k >= nobs) return pl->length;
  if (isnan(pl->per_decade)) return (double)k * pl->every;
  return pl->every * pow(10.0, (double)(k - 1) / pl->per_decade);
}
/* Whether an observation at target enters the histogram. */
static inline int dsmc__run_in_histogram(const dsmc_plan *pl, double target) {
  return target >= pl->hist_from && !(target > pl->hist_to);
}
/* The text of OUTDIR/scene.ini for this sim's run (run.c). */
void dsmc__put_scene_ini(const dsmc_sim *sim, FILE *fp);

/* Writes OUTDIR/checkpoint.dsmc for rows 0..k (flushed and synced first). */
int dsmc__checkpoint_write(run_ctx *c, double cpu_so_far);
/* Fills c (the sim, the schedule, the histogram, the record, the rows so
 * far in c->rows) from c->outdir's checkpoint, after checking it whole:
 * err gets a message naming the file and the problem.  Writes nothing. */
int dsmc__checkpoint_load(run_ctx *c, char *err);
/* Removes OUTDIR's checkpoint, the rows temporary it names and the
 * temporaries of checkpoints a kill interrupted (a finished or a new run's
 * folder has none). */
void dsmc__checkpoint_remove(const char *outdir);
/* The histogram's part of a checkpoint (run-checkpoint-hist.c): its counts,
 * and a weighted run's batch-means errors after the snapshot (get: the end
 * of the file must follow). */
struct reader;
void dsmc__checkpoint_put_hist(FILE *fp, dsmc_hist *h);
/* Past the counts, to the snapshot (the sim that sizes them comes after). */
int dsmc__checkpoint_skip_hist(struct reader *r, const char *path, char *err);
int dsmc__checkpoint_get_hist(run_ctx *c, struct reader *r, const char *path, char *err);
void dsmc__checkpoint_put_hist_errors(FILE *fp, dsmc_hist *h);
int dsmc__checkpoint_get_hist_errors(run_ctx *c, struct reader *r, const char *path,
                                     char *err);

/* ---- run cost (run-cost.c) ---- */
/* What a run of `length` more (the run's unit) and `rows` more rows costs
 * from the sim's present state (run-cost.c). */
int dsmc__run_cost_left(const dsmc_sim *sim, double length, double rows, dsmc_run_cost *c);
/* Free cooling with nu < 0: the physical time from now at which the
 * collision count diverges (T reaches 0); INFINITY when there is none. */
double dsmc__collapse_time(const dsmc_sim *sim);
/* The collision loop the sim runs, and why (run.tsv's pair_selection). */
void dsmc__pairsel_describe(const dsmc_sim *sim, char *buf, size_t len);

#endif
