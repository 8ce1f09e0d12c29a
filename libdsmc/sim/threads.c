/* The threads one sim runs on: [system] threads, dsmc_sim_set_threads.  The
 * count changes how fast a sim runs, never what it computes. */
#include "sim.h"

#ifdef _OPENMP
#include <omp.h>
#endif

int dsmc__cores(void) {
#ifdef _OPENMP
  return omp_get_num_procs(); /* the cores of the process's affinity mask */
#else
  return 1;
#endif
}

int dsmc_sim_set_threads(dsmc_sim *sim, int threads) {
  if (!sim) return DSMC_EINVAL;
  if (threads < 0 || threads > DSMC_THREADS_MAX)
    return dsmc__fail(sim->err, DSMC_EINVAL,
                      "threads = %d: give 0 (every core) or a count from 1 to %d", threads,
                      DSMC_THREADS_MAX);
  int t = threads ? threads : dsmc__cores();
#ifndef _OPENMP
  if (t > 1)
    return dsmc__fail(sim->err, DSMC_EINVAL,
                      "threads = %d: this libdsmc is built without threads (configure found no "
                      "OpenMP), so it runs 1",
                      threads);
#endif
  if (t > 1 && !sim->counter_numbers)
    return dsmc__fail(sim->err, DSMC_EINVAL,
                      "threads = %d: this sim's uniform loop draws its numbers from one stream "
                      "([system] numbers = sequential), which one thread must run; give [system] "
                      "threads or numbers = counter in the scene",
                      threads);
  sim->blocks.threads = t;
  return 0;
}

int dsmc_sim_threads(const dsmc_sim *sim) { return sim ? sim->blocks.threads : 0; }
