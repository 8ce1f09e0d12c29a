/* The effective scene as INI text: every key the run depends on, the
 * defaults included, in a fixed order (system, kernel, forcings in scene
 * order, run, observe; the engine's keys as the key table lists them).
 * Numbers are printed with the fewest digits that read back to the same
 * double, so parsing the text gives the same sim, bit for bit; formatting
 * that parse again gives the same text. */
#include "scene.h"

#include <inttypes.h>
#include <stdlib.h>
#include <string.h>

/* Shortest %.Ng that strtod reads back exactly (at most 17 digits);
 * integers below 1e15 in plain digits (100, not 1e+02). */
static void exact_number(char *buf, size_t len, double x) {
  if (x == floor(x) && fabs(x) < 1e15) {
    snprintf(buf, len, "%.0f", x);
    return;
  }
  for (int prec = 1; prec <= 17; prec++) {
    snprintf(buf, len, "%.*g", prec, x);
    if (strtod(buf, NULL) == x) return;
  }
}

static void put_number(FILE *fp, const char *key, double x) {
  char b[40];
  exact_number(b, sizeof b, x);
  fprintf(fp, "%s = %s\n", key, b);
}

static void put_list(FILE *fp, const char *key, const double *a, size_t n) {
  fprintf(fp, "%s =", key);
  for (size_t k = 0; k < n; k++) {
    char b[40];
    exact_number(b, sizeof b, a[k]);
    fprintf(fp, " %s", b);
  }
  fputc('\n', fp);
}

static void put_plugin(FILE *fp, const dsmc_scene_plugin *p) {
  fprintf(fp, "\n[%s %s]\n", p->kind == DSMC_PLUGIN_KERNEL ? "kernel" : "forcing", p->name);
  if (p->kind == DSMC_PLUGIN_KERNEL)
    put_number(fp, "alpha", p->given[p->lp.nparams] ? p->params[p->lp.nparams] : 1.0);
  /* a parameter without default that the scene leaves unset stays unset:
   * the plugin derives it from the others (soft: a or nu) */
  for (size_t k = 0; k < p->lp.nparams; k++)
    if (!isnan(p->params[k])) put_number(fp, p->lp.desc->params[k].name, p->params[k]);
}

/* The k-th word of "a|b|c". */
static void put_word(FILE *fp, const char *words, int k) {
  const char *w = words;
  for (; k > 0 && strchr(w, '|'); k--) w = strchr(w, '|') + 1;
  const char *bar = strchr(w, '|');
  fprintf(fp, "%.*s", bar ? (int)(bar - w) : (int)strlen(w), w);
}

/* One key of the plan as its row of the key table says; a real without a
 * default that the scene leaves unset (NAN) is left out. */
static void put_key(FILE *fp, const dsmc_key_spec *k, const dsmc_plan *pl) {
  const char *field = (const char *)pl + k->offset;
  uint64_t whole = 0;
  switch (k->store) {
  case DSMC_AS_INT: whole = (uint64_t) * (const int *)field; break;
  case DSMC_AS_SIZE: whole = *(const size_t *)field; break;
  case DSMC_AS_U64: whole = *(const uint64_t *)field; break;
  case DSMC_AS_DOUBLE:
    if (!isnan(*(const double *)field)) put_number(fp, k->key, *(const double *)field);
    return;
  case DSMC_AS_LIST: {
    const dsmc_list *l = (const dsmc_list *)field;
    put_list(fp, k->key, l->v, l->n);
    return;
  }
  }
  fprintf(fp, "%s = ", k->key);
  if (k->words) put_word(fp, k->words, (int)whole);
  else fprintf(fp, "%" PRIu64, whole);
  fputc('\n', fp);
}

static void put_section(FILE *fp, const char *section, const dsmc_plan *pl) {
  fprintf(fp, "[%s]\n", section);
  for (const dsmc_key_spec *k = dsmc__scene_keys; k->key; k++)
    if (!strcmp(k->section, section) && !k->how_not_what) put_key(fp, k, pl);
}

static void put_scene(FILE *fp, const dsmc_scene *sc, const dsmc_plan *pl) {
  put_section(fp, "system", pl);
  for (size_t k = 0; k < sc->nplugins; k++)
    if (sc->plugins[k].kind == DSMC_PLUGIN_KERNEL) put_plugin(fp, &sc->plugins[k]);
  for (size_t k = 0; k < sc->nplugins; k++)
    if (sc->plugins[k].kind == DSMC_PLUGIN_FORCING) put_plugin(fp, &sc->plugins[k]);
  fputc('\n', fp);
  put_section(fp, "run", pl);
  fputc('\n', fp);
  put_section(fp, "observe", pl);
  if (pl->weights.active) { /* only a weighted scene has the section */
    fputc('\n', fp);
    put_section(fp, "weights", pl);
  }
}

int dsmc_scene_format(const dsmc_scene *sc, char **text) {
  if (!sc || !text) return DSMC_EINVAL;
  *text = NULL;
  if (!sc->validated) return DSMC_EINVAL; /* the typed values come from validation */
  char *buf = NULL;
  size_t len = 0;
  FILE *fp = open_memstream(&buf, &len);
  if (!fp) return DSMC_ENOMEM;
  put_scene(fp, sc, &sc->plan);
  if (ferror(fp) | fclose(fp)) {
    free(buf);
    return DSMC_ENOMEM;
  }
  *text = buf;
  return 0;
}
