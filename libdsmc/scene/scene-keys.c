/* The engine's own scene keys, [system], [run], [observe] and [weights], in one table:
 * it drives reading and checking them (scene-values.c), the effective
 * scene (scene-format.c) and doc/scene.md's key reference, which
 * tests/test-scene-keys checks against dsmc__scene_keys_markdown.  A new
 * key is a row here, a field in dsmc_plan and the code that uses it. */
#include "scene.h"
#include "collide/pairsel.h" /* the cell tables' default memory limit */

#include <stddef.h>
#include <string.h>

/* 2^53: every seed up to it is exact as the double the reader parses. */
#define DSMC_SEED_MAX 9007199254740992.0
/* Replica streams: reaching one costs a long jump per stream. */
#define DSMC_STREAM_MAX 1e6
#define DSMC_PARTICLES_MAX 1e9
/* "> 0" for lengths and steps: any positive finite number. */
#define POSITIVE 1e-300, 1e300

#define AT(field) offsetof(dsmc_plan, field)

const dsmc_key_spec dsmc__scene_keys[] = {
    {"system", "dim", DSMC_KEY_INT, NAN, 1, 1, DSMC_MAX_DIM, NULL, DSMC_AS_INT, AT(dim), NULL,
     "space dimension d, 1..16", "required", "integer 1..16", "space dimension d", 0},
    {"system", "particles", DSMC_KEY_INT, NAN, 1, 2, DSMC_PARTICLES_MAX, NULL, DSMC_AS_SIZE,
     AT(particles), NULL, "number of particles N >= 2", "required", "integer 2..1e9",
     "number of particles N", 0},
    {"system", "seed", DSMC_KEY_INT, 1, 0, 0, DSMC_SEED_MAX, NULL, DSMC_AS_U64, AT(seed), NULL,
     "random seed (non-negative integer), default 1", "1", "integer 0..2^53",
     "random seed; same seed and same build give identical output", 0},
    {"system", "stream", DSMC_KEY_INT, 0, 0, 0, DSMC_STREAM_MAX, NULL, DSMC_AS_U64, AT(stream),
     NULL, "independent replica stream of the seed (integer 0..1e6), default 0", "0",
     "integer 0..1e6",
     "independent replica of the same seed: every random stream of the sim starts `stream` long "
     "jumps (2^192 draws each) further on, so replicas never share a sequence (`dsmc ensemble` "
     "sets it; see campaigns.md)", 0},
    {"system", "threads", DSMC_KEY_INT, 1, 0, 0, DSMC_THREADS_MAX, NULL, DSMC_AS_INT, AT(threads),
     NULL, "threads that run the sim (0: every core), default 1", "1", "integer 0..4096",
     "threads that run the sim's collisions and observations (0: every core the process may "
     "use); the output is the same bytes for any count, and a count above the cores is allowed "
     "(run.tsv says so); not written to scene.ini, which depends only on what is computed; "
     "giving it selects numbers = counter",
     1},
    {"system", "numbers", DSMC_KEY_ENUM, 0, 0, 0, 0, "sequential|counter", DSMC_AS_INT,
     AT(counter_numbers), NULL,
     "how the uniform loop draws its random numbers: sequential (default, one stream) or "
     "counter (per candidate, the same on any number of threads)",
     "`sequential` (`counter` when `threads` is given)", "`sequential`, `counter`",
     "`sequential`: the uniform loop draws every pair and kick from one stream in turn, the "
     "fastest on one thread; `counter`: each candidate's numbers come from counter-based streams "
     "by its index, so the output is the same bytes for any `threads` (it costs 13-37 % more "
     "CPU on one thread: results.md, \"One sim on several threads\"); a sim with `sequential` "
     "runs on one thread", 0},
    {"system", "init", DSMC_KEY_ENUM, DSMC_INIT_MAXWELL, 0, 0, 0, "maxwell|shell|cube",
     DSMC_AS_INT, AT(init_kind), NULL, "initial velocities: maxwell (default), shell, cube",
     "`maxwell`", "`maxwell`, `shell`, `cube`", "initial velocities", 0},
    {"run", "collisions", DSMC_KEY_REAL, NAN, 0, POSITIVE, NULL, DSMC_AS_DOUBLE, AT(collisions),
     NULL, "run length in collisions per particle", "-", "(0, 1e300]",
     "run length in collisions per particle", 0},
    {"run", "duration", DSMC_KEY_REAL, NAN, 0, POSITIVE, NULL, DSMC_AS_DOUBLE, AT(duration), NULL,
     "run length in physical time", "-", "(0, 1e300]", "run length in physical time", 0},
    {"run", "dt", DSMC_KEY_REAL, NAN, 0, POSITIVE, NULL, DSMC_AS_DOUBLE, AT(dt), NULL,
     "splitting time step (physical) when forcings are present", "-", "(0, 1e300]",
     "splitting step, physical time", 0},
    {"run", "dt_collisions", DSMC_KEY_REAL, NAN, 0, 1e-12, 1e6, NULL, DSMC_AS_DOUBLE,
     AT(dt_collisions), NULL,
     "splitting time step in mean free times (adapts as v0 changes); instead of dt", "-",
     "[1e-12, 1e6]", "splitting step in mean free times", 0},
    {"run", "flows", DSMC_KEY_ENUM, 0, 0, 0, 0, "exact|split", DSMC_AS_INT, AT(split_flows), NULL,
     "exact (default: forcings with a closed-form flow are applied exactly) or split (always "
     "Strang splitting)",
     "`exact`", "`exact`, `split`",
     "`exact`: a single forcing with a closed-form flow (`wn`, `nf` with theta = 1, `gaussian`) "
     "is applied exactly, with no time step; `split`: always Strang splitting", 0},
    {"run", "force", DSMC_KEY_YESNO, 0, 0, 0, 0, "0|1", DSMC_AS_INT, AT(force), NULL,
     "yes/no: run even when the cost estimate is over the limits, default no", "no", "yes/no",
     "run even when the cost estimate is over the limits (see below)", 0},
    {"run", "checkpoint_every", DSMC_KEY_INT, 0, 0, 0, 1e15, NULL, DSMC_AS_U64,
     AT(checkpoint_every), "a whole number of observations",
     "write a checkpoint into the output folder every K observations (dsmc resume continues "
     "it), default 0: none",
     "0", "whole number in [0, 1e15]",
     "write a checkpoint into the output folder after every K-th observation (0: none); `dsmc "
     "resume OUTDIR` continues from it", 0},
    {"run", "cell_memory", DSMC_KEY_REAL, DSMC_PAIRSEL_CELL_MEMORY, 0, 0, 1e18, NULL,
     DSMC_AS_DOUBLE, AT(cell_memory), NULL,
     "bytes the velocity-cell tables of a nu < 0 kernel may take (estimated before they are "
     "built); over it the uniform candidate loop runs instead, default 4e9",
     "4e9", "[0, 1e18]",
     "bytes the velocity cells of a nu < 0 kernel may take; over it the uniform candidate loop "
     "runs instead (see below)", 0},
    /* the default of every, run length / 100, is the plan's (scene-plan.c) */
    {"observe", "every", DSMC_KEY_REAL, NAN, 0, POSITIVE, NULL, DSMC_AS_DOUBLE, AT(every), NULL,
     "observation interval, in the run's unit (default: run length / 100)", "run length / 100",
     "> 0", "observation interval, in the run's unit (with `per_decade`: the first observation)", 0},
    /* NAN default: left out of the effective scene unless given */
    {"observe", "per_decade", DSMC_KEY_INT, NAN, 0, 1, 1e6, NULL, DSMC_AS_DOUBLE, AT(per_decade),
     NULL, "log-spaced observations: this many per decade of the run's unit, from every on",
     "none (spacing `every`)", "integer 1..1e6",
     "log-spaced observations for runs over decades (free cooling by duration): the first at "
     "`every`, then this many per decade (at every 10^(k/per_decade)), the last at the run "
     "length", 0},
    {"observe", "moments", DSMC_KEY_LIST, NAN, 0, 0, 0, NULL, DSMC_AS_LIST, AT(moments), NULL,
     "list of s for <c^s> (scaled moments)", "none", "list of s > -d", "record `<c^s>`", 0},
    {"observe", "pair_moments", DSMC_KEY_LIST, NAN, 0, 0, 0, NULL, DSMC_AS_LIST,
     AT(pair_moments), NULL, "list of s for <<g^s>> (scaled pair moments)", "none",
     "list of s > -d", "record `<<g^s>>` (scaled pair moments) and their errors", 0},
    /* a count read as a real: a fraction is truncated */
    {"observe", "pairs", DSMC_KEY_INT, 1e5, 0, 2, 1e12, NULL, DSMC_AS_SIZE, AT(pairs), NULL,
     "random pairs per pair-moment estimate, default 100000", "100000", "[2, 1e12]",
     "random pairs per `<<g^s>>` estimate", 0},
    {"observe", "a2", DSMC_KEY_YESNO, 0, 0, 0, 0, "no|yes", DSMC_AS_INT, AT(a2), NULL,
     "yes/no: Sonine coefficient a2 in the time series", "no", "yes/no",
     "record the Sonine coefficient a2", 0},
    {"observe", "histogram", DSMC_KEY_YESNO, 0, 0, 0, 0, "no|yes", DSMC_AS_INT, AT(histogram),
     NULL, "yes/no: accumulate the speed distribution f(c)", "no", "yes/no",
     "accumulate the speed distribution f(c)", 0},
    {"observe", "hist_from", DSMC_KEY_REAL, 0, 0, 0, 1e300, NULL, DSMC_AS_DOUBLE, AT(hist_from),
     NULL, "start histogram accumulation here (run's unit), default 0", "0", ">= 0",
     "first observation (run's unit) that enters the histogram", 0},
    {"observe", "hist_to", DSMC_KEY_REAL, NAN, 0, 0, 1e300, NULL, DSMC_AS_DOUBLE, AT(hist_to),
     NULL, "end histogram accumulation here (run's unit), default: the end of the run",
     "the run's end", ">= hist_from", "last observation (run's unit) that enters the histogram", 0},
    {"observe", "hist_min", DSMC_KEY_REAL, 1e-3, 0, POSITIVE, NULL, DSMC_AS_DOUBLE, AT(hist_min),
     NULL, "smallest c of the histogram, default 1e-3", "1e-3", "> 0",
     "smallest c of the histogram", 0},
    {"observe", "hist_max", DSMC_KEY_REAL, 100, 0, POSITIVE, NULL, DSMC_AS_DOUBLE, AT(hist_max),
     NULL, "largest c of the histogram, default 100", "100", "> hist_min", "largest c", 0},
    {"observe", "hist_bins", DSMC_KEY_INT, 20, 0, 1, 1000, NULL, DSMC_AS_INT, AT(hist_bins), NULL,
     "histogram bins per decade of c, default 20", "20", "[1, 1000]", "bins per decade of c", 0},
    /* [weights]: particles 0 and per_ln_c NAN are derived (scene-weights.c) */
    {"weights", "particles", DSMC_KEY_INT, 0, 0, 0, DSMC_PARTICLES_MAX, NULL, DSMC_AS_SIZE,
     AT(weights.cap), NULL, "most particles at once (the memory cap), default 4 x system.particles",
     "4 x system.particles", "integer 0..1e9, >= 2 x system.particles (0: the default)",
     "the cap: most particles at once (the memory bound)", 0},
    {"weights", "per_ln_c", DSMC_KEY_REAL, NAN, 0, 1, 1e8, NULL, DSMC_AS_DOUBLE, AT(weights.per_ln_c),
     NULL, "tail particles wanted per unit of ln c, default 1000 (fewer for a small cap)",
     "1000, or fewer so that the tail takes at most reduce_to x particles / 4",
     "[1, 1e8]; the tail's per_ln_c x ln(split_to / tail_from) at most reduce_to x particles / 2",
     "tail particles wanted per unit of ln c (the tail's resolution)", 0},
    {"weights", "tail_from", DSMC_KEY_REAL, 2, 0, 0.1, 1e6, NULL, DSMC_AS_DOUBLE,
     AT(weights.tail_from), NULL, "c beyond which particles are split toward the target, default 2",
     "2", "[0.1, 1e6]", "c beyond which particles are split toward the target weight", 0},
    {"weights", "split_to", DSMC_KEY_REAL, 1000, 0, 0.2, 1e12, NULL, DSMC_AS_DOUBLE,
     AT(weights.split_to), NULL, "c beyond which nothing is split, default 1000", "1000",
     "[0.2, 1e12], > tail_from",
     "c beyond which nothing is split (the tail's reach; without it the count would grow "
     "without bound)", 0},
    {"weights", "merge_cell", DSMC_KEY_REAL, 0.02, 0, 1e-4, 10, NULL, DSMC_AS_DOUBLE,
     AT(weights.merge_cell), NULL,
     "side of the bulk merge cells in units of v0 (doubled while too few particles share a "
     "cell), default 0.02",
     "0.02", "[1e-4, 10]",
     "side of the bulk merge cells in units of v0 (doubled while too few particles share a "
     "cell)", 0},
    {"weights", "tail_cell", DSMC_KEY_REAL, 0.05, 0, 1e-3, 1, NULL, DSMC_AS_DOUBLE,
     AT(weights.tail_cell), NULL, "width of the tail merge cells in ln c, default 0.05", "0.05",
     "[1e-3, 1]", "width of the tail merge cells in ln c", 0},
    {"weights", "group", DSMC_KEY_INT, 4, 0, 3, 64, NULL, DSMC_AS_INT, AT(weights.group), NULL,
     "particles merged into two at a time, default 4", "4", "integer 3..64",
     "particles merged into two at a time", 0},
    {"weights", "reduce_to", DSMC_KEY_REAL, 0.8, 0, 0.1, 0.99, NULL, DSMC_AS_DOUBLE,
     AT(weights.reduce_to), NULL,
     "a reduction brings the count down to this fraction of the cap, default 0.8", "0.8",
     "[0.1, 0.99]", "a reduction brings the count down to this fraction of the cap", 0},
    {"weights", "split_max", DSMC_KEY_INT, 64, 0, 2, 65536, NULL, DSMC_AS_INT,
     AT(weights.split_max), NULL, "most copies one split makes, default 64", "64",
     "integer 2..65536", "most copies one split makes", 0},
    {"weights", "source_piece", DSMC_KEY_REAL, 0.01, 0, 1e-6, 1e6, NULL, DSMC_AS_DOUBLE,
     AT(weights.source_piece), NULL,
     "most weight one event of the energy source moves, in units of 1 / system.particles, "
     "default 0.01",
     "0.01", "[1e-6, 1e6]",
     "most weight one event of the energy source moves, in units of a starting particle's "
     "1 / system.particles (the source's finite-N parameter is epsilon x source_piece)", 0},
    {NULL, NULL, 0, 0, 0, 0, 0, NULL, 0, 0, NULL, NULL, NULL, NULL, NULL, 0}};

const dsmc_key_spec *dsmc__scene_key(const char *section, const char *key) {
  for (const dsmc_key_spec *k = dsmc__scene_keys; k->key; k++)
    if (strcmp(k->section, section) == 0 && strcmp(k->key, key) == 0) return k;
  return NULL;
}

int dsmc__scene_section_is_engine(const char *section) {
  for (const dsmc_key_spec *k = dsmc__scene_keys; k->key; k++)
    if (strcmp(k->section, section) == 0) return 1;
  return 0;
}

void dsmc__scene_keys_markdown(const char *section, FILE *out) {
  fprintf(out, "| key | default | range | meaning |\n|---|---|---|---|\n");
  for (const dsmc_key_spec *k = dsmc__scene_keys; k->key; k++)
    if (strcmp(k->section, section) == 0)
      fprintf(out, "| `%s` | %s | %s | %s |\n", k->key, k->doc_default, k->doc_range,
              k->doc_meaning);
}
