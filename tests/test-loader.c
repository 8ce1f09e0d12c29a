/* The plugin loader and the plugin-parameter checks: every broken plugin or
 * bad plugin section gives the right DSMC_E* status and a message naming
 * the plugin (and the field, key, line), without crashing.  The broken test
 * plugins live in tests/plugins and are found through $DSMC_PLUGIN_PATH. */
#include <dsmc.h>
#include <string.h>

#include "tap.h"
#include "testutil.h"

static const char *SYS = "[system]\ndim = 3\nparticles = 10\n";

/* Status and message of a scene made of SYS + body + a [run] section. */
static int try_scene(const char *body, char *msg, size_t len) {
  char text[2048];
  snprintf(text, sizeof text, "%s%s[run]\ncollisions = 1\n", SYS, body);
  return test_scene_error(text, msg, len);
}

static int has_all(const char *msg, const char *a, const char *b, const char *c) {
  return strstr(msg, a) && (!b || strstr(msg, b)) && (!c || strstr(msg, c));
}

static void expect(const char *body, int status, const char *a, const char *b, const char *c,
                   const char *what) {
  char msg[1024];
  int st = try_scene(body, msg, sizeof msg);
  tap_ok(st == status && has_all(msg, a, b, c), "%s: status %d (%s), want %d; message: %s", what,
         st, dsmc_strerror(st), status, msg);
}

static char *slurp(FILE *fp) {
  long n = ftell(fp);
  rewind(fp);
  char *buf = calloc((size_t)n + 1, 1);
  if (fread(buf, 1, (size_t)n, fp) != (size_t)n) buf[0] = 0;
  return buf;
}

int main(void) {
  /* the line of the section header is line 4: SYS has 3 lines */
  expect("[kernel nosuch]\nalpha = 0.5\n", DSMC_ENOPLUGIN, "nosuch", "test:4", "not found",
         "missing plugin");
  expect("[kernel badabi]\n", DSMC_EABI, "badabi", "abi_version", "test:4", "wrong ABI number");
  expect("[kernel shortdesc]\n", DSMC_EABI, "shortdesc", "struct_size", "test:4",
         "too-small descriptor");
  expect("[kernel nosymbol]\n", DSMC_EABI, "nosymbol", "nosymbol_LTX_dsmc_plugin", "test:4",
         "module without the descriptor symbol");
  expect("[kernel nocollide]\n", DSMC_EABI, "nocollide", "collide", "test:4",
         "kernel that states no law and has no collide");
  expect("[kernel misnamed]\n", DSMC_EABI, "misnamed", "calls itself 'hard'", "test:4",
         "a descriptor whose name differs from its file");
  expect("[kernel counting]\n", DSMC_EABI, "counting", "forcing", "not a kernel",
         "a forcing named as a kernel");
  expect("[forcing hard]\n[kernel maxwell]\n", DSMC_EABI, "hard", "kernel", "not a forcing",
         "a kernel named as a forcing");
  expect("[kernel bad/name]\n", DSMC_ENOPLUGIN, "bad/name", "not a plugin name", NULL,
         "a name that is no plugin name");
  expect("[kernel maxwell]\nsigma = -1\n", DSMC_ERANGE, "maxwell.sigma", "test:5", "range",
         "maxwell sigma = -1 out of range");
  expect("[kernel maxwell]\nalpha = 1.5\n", DSMC_ERANGE, "maxwell.alpha", "test:5", "[0, 1]",
         "alpha = 1.5 out of range");
  expect("[kernel hard]\nalpha = -0.1\n", DSMC_ERANGE, "hard.alpha", "test:5", NULL,
         "alpha = -0.1 out of range");
  expect("[kernel custom]\nsigma = -1.5\n", DSMC_ERANGE, "custom.sigma", "test:5", NULL,
         "custom sigma = -1.5 out of range");
  expect("[kernel maxwell]\nalpha = 0.5\nsigmaa = 1\n", DSMC_ESCENE, "sigmaa", "test:6", "maxwell",
         "unknown key in a plugin section");
  expect("[kernel hard]\nsigma = 0.5\n", DSMC_ESCENE, "'sigma'", "hard", "test:5",
         "hard takes no sigma");
  expect("[kernel maxwell]\nsigma = abc\n", DSMC_ESCENE, "abc", "test:5", "not a finite number",
         "non-numeric plugin parameter");
  expect("[kernel maxwell]\nsigma = 1\nsigma = 0\n", DSMC_ESCENE, "sigma", "test:6", "twice",
         "duplicate plugin key");
  expect("[kernel hard]\n[kernel maxwell]\n", DSMC_ESCENE, "second kernel", "test:5", "hard",
         "two kernels");
  expect("", DSMC_ESCENE, "no collision kernel", NULL, NULL, "no kernel at all");
  /* a sound scene still works after all the failures */
  {
    char msg[512];
    int st = try_scene("[kernel maxwell]\nsigma = 0.5\nalpha = 0.3\n", msg, sizeof msg);
    tap_ok(st == 0, "a valid maxwell scene after the failures: status %d %s", st, msg);
  }

  /* dsmc_plugins_list: the four kernels with their parameters */
  {
    FILE *fp = tmpfile();
    int st = dsmc_plugins_list(fp);
    char *text = slurp(fp);
    fclose(fp);
    tap_ok(st == 0 && strstr(text, "hard (kernel)") && strstr(text, "maxwell (kernel)") &&
               strstr(text, "soft (kernel)") && strstr(text, "custom (kernel)"),
           "plugins_list lists hard, maxwell, soft, custom");
    /* parameters: maxwell sigma; soft a, nu, gcut; custom nu, sigma, gcut; alpha everywhere */
    const char *m = strstr(text, "maxwell (kernel)"), *s = strstr(text, "soft (kernel)"),
               *c = strstr(text, "custom (kernel)");
    int params_ok = m && s && c && strstr(m, "sigma") && strstr(s, "    a ") &&
                    strstr(s, "    nu ") && strstr(s, "gcut") && strstr(c, "    nu ") &&
                    strstr(c, "    sigma ") && strstr(c, "gcut") && strstr(text, "alpha");
    tap_ok(params_ok, "plugins_list shows each kernel's parameters (sigma, a, nu, gcut, alpha)");
    tap_ok(strstr(text, "counting (forcing)") != NULL && !strstr(text, "badabi") &&
               !strstr(text, "shortdesc (") && !strstr(text, "newdesc (") &&
               strstr(text, "olddesc (kernel)") && strstr(text, "longdesc (kernel)"),
           "plugins_list shows the test forcing and the older/newer-sized kernels, skips the broken test plugins");
    if (!params_ok) tap_diag("listing was:\n%s", text);
    free(text);
  }
  /* dsmc_plugin_help */
  {
    FILE *fp = tmpfile();
    char err[512] = "";
    int st = dsmc_plugin_help("custom", fp, err, sizeof err);
    char *text = slurp(fp);
    fclose(fp);
    tap_ok(st == 0 && strstr(text, "custom") && strstr(text, "gcut") && strstr(text, "nu") &&
               strstr(text, "[-10, 10]"),
           "plugin_help custom: summary and parameter table with ranges");
    free(text);
    fp = tmpfile();
    st = dsmc_plugin_help("nosuch", fp, err, sizeof err);
    tap_ok(st == DSMC_ENOPLUGIN && strstr(err, "nosuch") && ftell(fp) == 0,
           "plugin_help of a missing plugin: status %d, message: %s", st, err);
    st = dsmc_plugin_help("badabi", fp, err, sizeof err);
    tap_ok(st == DSMC_EABI && strstr(err, "badabi") && strstr(err, "abi_version"),
           "plugin_help of a wrong-ABI plugin: status %d, message: %s", st, err);
    fclose(fp);
  }
  tap_ok(dsmc_version_check() == 0 && !strcmp(dsmc_version_string(), DSMC_VERSION_STRING),
         "header and library versions agree (%s)", dsmc_version_string());
  return tap_done();
}
