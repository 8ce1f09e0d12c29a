/* The scene stage: scene text, its entries and plugin sections, the typed
 * key table of the engine's own sections, and the plan that validation
 * builds from them. Not installed. */
#ifndef DSMC_SCENE_H
#define DSMC_SCENE_H

#include "plugin/plugin.h"
#include "weights/weights.h"

#include <stdint.h>
#include <stdio.h>

typedef struct dsmc_scene_entry {
  char *section;
  char *key;
  char *value;
  char *where; /* "file:line" or "(set)" */
} dsmc_scene_entry;

typedef struct dsmc_scene_plugin {
  int kind;            /* DSMC_PLUGIN_KERNEL / FORCING */
  char *name;
  char *section;       /* "kernel hard" */
  char *where;
  dsmc_loaded_plugin lp; /* opened when its section is read; a sim shares it */
  double *params;      /* nparams values; NAN where unset and no default */
  unsigned char *given;
} dsmc_scene_plugin;

/* The most threads one sim may be given ([system] threads). */
#define DSMC_THREADS_MAX 4096

/* Section names (and so plugin names) are cut at this length. */
#define DSMC_PLUGIN_NAME_MAX 128

/* The initial velocity law, system.init. */
enum { DSMC_INIT_MAXWELL, DSMC_INIT_SHELL, DSMC_INIT_CUBE };

/* A list of numbers ([observe] moments). */
typedef struct dsmc_list {
  double *v;
  size_t n;
} dsmc_list;

/* What a validated scene asks for: every engine key's value, the defaults
 * filled in, built by dsmc_scene_validate and read-only until the scene changes. */
typedef struct dsmc_plan {
  /* [system] */
  int dim;
  size_t particles;
  uint64_t seed;
  uint64_t stream;    /* replica block of the random streams */
  int init_kind;      /* DSMC_INIT_* */
  int threads;        /* threads of the sim (0: every core) */
  int counter_numbers; /* [system] numbers = counter: the uniform loop's numbers per candidate */
  double alpha;       /* the kernel section's restitution coefficient */
  /* [run] */
  int by_collisions;  /* run length unit: 1 collisions per particle, 0 time */
  int has_length;     /* collisions or duration given (dsmc_sim_run needs it) */
  double collisions, duration; /* NAN when not given */
  double length;      /* the one given, NAN when neither is */
  double dt, dt_collisions; /* splitting step: physical, or in mean free times; NAN unset */
  int split_flows;    /* run.flows = split: no exact flows, always splitting */
  int force;          /* run even over the cost limits */
  uint64_t checkpoint_every; /* observations between checkpoints (0: none) */
  double cell_memory; /* bytes the nu < 0 cell tables may take */
  /* [observe] */
  double every;       /* NAN without a run length and without observe.every */
  double per_decade;  /* log-spaced observations, this many per decade from every on; NAN: linear */
  dsmc_list moments, pair_moments;
  size_t pairs;
  int a2, histogram;
  double hist_from, hist_to; /* the histogram's window; hist_to NAN: to the end */
  double hist_min, hist_max;
  int hist_bins;
  /* [weights]: the weighted-particle mode (weights.active: the section is there) */
  dsmc_wplan weights;
} dsmc_plan;

/* ---- the key table (scene-keys.c) ---- */
typedef enum {
  DSMC_KEY_INT,   /* a whole number */
  DSMC_KEY_REAL,  /* a finite number */
  DSMC_KEY_YESNO, /* yes/true/1 or no/false/0 */
  DSMC_KEY_ENUM,  /* one of the words */
  DSMC_KEY_LIST   /* numbers separated by blanks or commas */
} dsmc_key_type;

/* Where a value goes in the plan, and as what C type. */
typedef enum {
  DSMC_AS_INT,
  DSMC_AS_SIZE,
  DSMC_AS_U64,
  DSMC_AS_DOUBLE,
  DSMC_AS_LIST
} dsmc_key_store;

typedef struct dsmc_key_spec {
  const char *section;
  const char *key;
  dsmc_key_type type;
  double def;          /* NAN: required (required = 1) or none */
  int required;
  double lo, hi;       /* the range of INT and REAL values */
  const char *words;   /* ENUM, YESNO: how 0, 1, ... read in the effective scene, '|'-separated */
  dsmc_key_store store;
  size_t offset;       /* of the field in dsmc_plan */
  const char *whole;   /* INT: what a fraction is told it must be (NULL: "an integer") */
  const char *help;    /* short: in messages */
  const char *doc_default, *doc_range, *doc_meaning; /* doc/scene.md's key reference */
  /* how the sim runs, not what it computes: left out of the effective
   * scene, so scene.ini and snapshots do not depend on it */
  int how_not_what;
} dsmc_key_spec;

/* The engine's keys in the order of the effective scene; ends with a NULL key. */
extern const dsmc_key_spec dsmc__scene_keys[];
const dsmc_key_spec *dsmc__scene_key(const char *section, const char *key);
int dsmc__scene_section_is_engine(const char *section);
/* The key reference of a section as doc/scene.md's markdown table. */
void dsmc__scene_keys_markdown(const char *section, FILE *out);

struct dsmc_scene {
  dsmc_scene_entry *entries; /* system/run/observe keys */
  size_t nentries, capentries;
  dsmc_scene_plugin *plugins;
  size_t nplugins;
  char err[DSMC_ERRLEN];
  int validated;  /* plan is the plan of the present entries */
  int weights_section; /* a [weights] header or key was read: the weighted mode */
  dsmc_plan plan;
};

const dsmc_scene_entry *dsmc__scene_find(const dsmc_scene *sc, const char *section,
                                         const char *key);
/* The scene is changing: its plan is gone until the next validation. */
void dsmc__scene_invalidate(dsmc_scene *sc);
/* A failure to build from the scene (sim creation), kept in the scene's
 * message buffer where the caller reads it; returns status. */
int dsmc__scene_report(dsmc_scene *sc, int status, const char *message);

/* ---- values (scene-values.c) ---- */
/* A finite number filling the whole string. */
int dsmc__parse_number(const char *text, double *out);
/* What is wrong with a value dsmc__parse_number refused (its status). */
const char *dsmc__parse_problem(int st);
/* x with the fewest digits that give it back (and "(subnormal)" when it is). */
const char *dsmc__scene_num(double x, char *buf, size_t len);
/* Parses a whitespace/comma separated list of numbers. */
int dsmc__parse_list(const char *text, double **out, size_t *n);
/* Reads the key of spec into plan (its default when absent); err names the
 * key, its origin and what is wrong. */
int dsmc__scene_read_key(const dsmc_scene *sc, const dsmc_key_spec *spec, dsmc_plan *plan,
                         char *err);

/* ---- hints (scene-hints.c) ---- */
/* The candidate closest to word, if it is close enough to be a typo. */
const char *dsmc__closest(const char *word, const char *const *cands, size_t n);
/* " (did you mean [system]?)" or "" for an unknown section. */
void dsmc__section_hint(const char *section, char *buf, size_t len);

/* ---- plugin sections (scene-plugins.c) ---- */
/* "kernel hard" -> kind and name; returns 0 if the section is not a plugin's. */
int dsmc__split_plugin_section(const char *section, int *kind, char *name, size_t len);
/* Opens the plugin a section names at its first mention; later mentions reuse it. */
int dsmc__scene_open_plugin(dsmc_scene *sc, const char *section, const char *where,
                            dsmc_scene_plugin **out);
int dsmc__scene_set_param(dsmc_scene *sc, dsmc_scene_plugin *p, const char *key,
                          const char *value, const char *where, int from_file);
void dsmc__scene_plugin_free(dsmc_scene_plugin *p);
const dsmc_scene_plugin *dsmc__scene_nth_plugin(const dsmc_scene *sc, const char *kind, size_t i);
int dsmc__unknown_section(dsmc_scene *sc, const char *section, const char *where);

/* ---- setting keys (scene.c) ---- */
/* Any key of any section; where names the origin, from_file refuses a key given twice. */
int dsmc__scene_set_at(dsmc_scene *sc, const char *section, const char *key, const char *value,
                       const char *where, int from_file);
/* Removes an engine key (its default applies again); an unknown key is an
 * error, an absent one is nothing to do. */
int dsmc__scene_unset(dsmc_scene *sc, const char *section, const char *key, const char *where);
/* The same for a plugin parameter (scene-plugins.c): back to its default. */
int dsmc__scene_unset_param(dsmc_scene *sc, dsmc_scene_plugin *p, const char *key,
                            const char *where);

/* ---- the plan (scene-plan.c) ---- */
void dsmc__plan_free(dsmc_plan *pl);
/* A deep copy (lists included) for an owner that outlives the scene. */
int dsmc__plan_copy(dsmc_plan *to, const dsmc_plan *from);

#endif
