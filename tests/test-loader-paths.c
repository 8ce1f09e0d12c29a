/* Where the loader looks for a plugin: the preloaded lists, each folder of
 * $DSMC_PLUGIN_PATH, the installed plugin directory, and nowhere else.  A
 * name must never reach ltdl's or the dynamic linker's own search, so a
 * module on LTDL_LIBRARY_PATH or LD_LIBRARY_PATH (tests/stray, whose
 * constructor marks the environment) or a system library ([kernel libz]) is
 * not opened.  The not-found message says where it looked.  Run from the top
 * build directory by `make check`. */
#define _GNU_SOURCE
#include <dlfcn.h>
#include <dsmc.h>
#include <string.h>
#include <unistd.h>

#include "tap.h"
#include "testutil.h"

static char msg[1024];

/* dsmc_plugin_help's status for NAME; its message in msg. */
static int open_plugin(const char *name) {
  FILE *out = tmpfile();
  msg[0] = 0;
  int st = dsmc_plugin_help(name, out, msg, sizeof msg);
  fclose(out);
  return st;
}

static int stray_loaded(void) { return getenv("DSMC_STRAY_LOADED") != NULL; }

static int libz_loaded(void) {
  void *h = dlopen("libz.so.1", RTLD_LAZY | RTLD_NOLOAD);
  if (h) dlclose(h);
  return h != NULL;
}

int main(void) {
  char cwd[2048], stray[2100], plugins[2100];
  if (!getcwd(cwd, sizeof cwd)) return 1;
  snprintf(stray, sizeof stray, "%s/tests/stray", cwd);
  snprintf(plugins, sizeof plugins, "%s/tests/plugins", cwd);
  unsetenv("DSMC_STRAY_LOADED");

  /* 1-2: a module only on LTDL_LIBRARY_PATH */
  setenv("DSMC_PLUGIN_PATH", plugins, 1);
  setenv("LTDL_LIBRARY_PATH", stray, 1);
  int st = open_plugin("stray");
  tap_ok(st == DSMC_ENOPLUGIN && strstr(msg, "not found"),
         "a module only on LTDL_LIBRARY_PATH is not found: status %d, %s", st, msg);
  tap_ok(!stray_loaded(), "... and was never opened (its constructor did not run)");
  unsetenv("LTDL_LIBRARY_PATH");

  /* 3-4: a module only on LD_LIBRARY_PATH (ltdl reads it at each open) */
  setenv("LD_LIBRARY_PATH", stray, 1);
  st = open_plugin("stray");
  tap_ok(st == DSMC_ENOPLUGIN && strstr(msg, "not found"),
         "a module only on LD_LIBRARY_PATH is not found: status %d, %s", st, msg);
  tap_ok(!stray_loaded(), "... and was never opened (its constructor did not run)");
  unsetenv("LD_LIBRARY_PATH");

  /* 5-7: [kernel libz] names a system library, not a plugin */
  int libz_before = libz_loaded();
  st = test_scene_error("[system]\ndim = 2\nparticles = 10\n[kernel libz]\n[run]\ncollisions = 1\n",
                        msg, sizeof msg);
  tap_ok(st == DSMC_ENOPLUGIN && strstr(msg, "test:4") && strstr(msg, "not found"),
         "[kernel libz]: status %d, %s", st, msg);
  if (libz_before) tap_diag("libz was loaded before the test; skipping the no-dlopen check");
  tap_ok(libz_before || !libz_loaded(), "[kernel libz] did not dlopen the system's libz");
  tap_ok(strstr(msg, "DSMC_PLUGIN_PATH") && strstr(msg, plugins) && strstr(msg, DSMC_PLUGIN_DIR),
         "the not-found message names DSMC_PLUGIN_PATH, its folders and the installed directory");

  /* 8-9: folders of the path are searched in order, relative ones included */
  setenv("DSMC_PLUGIN_PATH", "::/nonexistent-dir:tests/plugins", 1);
  st = open_plugin("counting");
  tap_ok(st == 0, "counting found through an empty, a missing and a relative folder: %d %s", st,
         msg);
  setenv("DSMC_PLUGIN_PATH", "", 1);
  st = open_plugin("counting");
  tap_ok(st == DSMC_ENOPLUGIN && strstr(msg, "unset"),
         "with DSMC_PLUGIN_PATH empty a test plugin is not found, and the message says so: %s",
         msg);

  /* 10: a file that is there but is no shared object: an error naming it */
  char dir[] = "/tmp/dsmc-loader-XXXXXX", file[256];
  if (mkdtemp(dir)) {
    snprintf(file, sizeof file, "%s/broken.so", dir);
    FILE *fp = fopen(file, "w");
    if (fp) fputs("not an ELF file\n", fp), fclose(fp);
    setenv("DSMC_PLUGIN_PATH", dir, 1);
    st = open_plugin("broken");
    tap_ok(st == DSMC_ENOPLUGIN && strstr(msg, "cannot be loaded") && strstr(msg, dir),
           "an unloadable broken.so: status %d, %s", st, msg);
    remove(file);
    rmdir(dir);
  } else {
    tap_ok(0, "mkdtemp");
  }
  return tap_done();
}
