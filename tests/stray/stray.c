/* A shared object that is not a libdsmc plugin and lives outside every
 * plugin folder.  Its constructor leaves a mark in the environment, so
 * tests/test-loader-paths.c can tell whether the loader opened it (it must
 * not: the folder is only on LTDL_LIBRARY_PATH / LD_LIBRARY_PATH). */
#include <stdlib.h>

__attribute__((constructor)) static void stray_loaded(void) { setenv("DSMC_STRAY_LOADED", "1", 1); }

int stray_marker(void) { return 42; }
