/* libFuzzer target for the scene parser: any bytes, read as a scene file,
 * then (after a line "--") as command-line overrides, then validated.  The
 * parser must return a status and a message for every input: no crash,
 * leak, hang or undefined behaviour (built with ASan and UBSan).
 *
 * Built by `make` when configure finds clang with libFuzzer (FUZZ_CC).
 * tests/test-fuzz-scene.sh runs it briefly in `make check`; a long run:
 *   make -C build fuzz FUZZ_SECONDS=3600
 * Seeds: examples/scenes; dictionary: tests/fuzz-scene.dict. */
#include <dsmc.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

int LLVMFuzzerInitialize(int *argc, char ***argv) {
  (void)argc, (void)argv;
  /* the built plugins, unless the caller points elsewhere */
  setenv("DSMC_PLUGIN_PATH", FUZZ_PLUGIN_DIR, 0);
  return 0;
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size) {
  char *text = malloc(size + 1);
  if (!text) return 0;
  memcpy(text, data, size);
  text[size] = 0;
  char *overrides = strstr(text, "\n--\n");
  if (overrides) *overrides = 0, overrides += 4;

  dsmc_scene *sc = NULL;
  if (dsmc_scene_new(&sc) == 0) {
    int st = dsmc_scene_load_string(sc, text, "fuzz");
    for (char *line = overrides; st == 0 && line && *line;) {
      char *end = strchr(line, '\n');
      if (end) *end = 0;
      st = dsmc_scene_set_override(sc, line);
      line = end ? end + 1 : NULL;
    }
    if (st == 0) st = dsmc_scene_validate(sc);
    /* a message always exists and is a terminated string */
    const char *msg = dsmc_scene_errmsg(sc);
    if (st != 0 && (!msg || strlen(msg) == 0)) abort();
    if (st == 0) {
      (void)dsmc_scene_get(sc, "system", "dim");
      (void)dsmc_scene_plugin_count(sc, "forcing");
    }
    dsmc_scene_free(sc);
  }
  free(text);
  return 0;
}
