/* campaign.ini: a rerun of a campaign must ask what its folder's file
 * says was asked; the comparison of the two texts. */
#include "ensemble.h"

#include <stdlib.h>
#include <string.h>

/* The start of campaign.ini's line "key = ..." in text, or NULL. */
static char *campaign_line(const char *text, const char *key) {
  size_t k = strlen(key);
  for (const char *l = text; *l;) {
    if (strncmp(l, key, k) == 0 && strncmp(l + k, " = ", 3) == 0) return (char *)l;
    const char *next = strchr(l, '\n');
    if (!next) break;
    l = next + 1;
  }
  return NULL;
}

/* The value of campaign.ini's line "key = value" in text (empty if none). */
static void campaign_value(const char *text, const char *key, char *out, size_t len) {
  const char *l = campaign_line(text, key);
  out[0] = 0;
  if (!l) return;
  l += strlen(key) + 3;
  size_t n = strcspn(l, "\n");
  snprintf(out, len, "%.*s", (int)(n < len ? n : len - 1), l);
}

/* Removes the line "scene = PATH": a campaign is its scene's content (the
 * checksum), not where the scene file lies, so that a campaign folder copied
 * to another checkout, with its scene, resumes there. */
static void drop_scene_path(char *text) {
  char *l = campaign_line(text, "scene");
  if (!l) return;
  char *end = strchr(l, '\n');
  const char *rest = end ? end + 1 : l + strlen(l);
  memmove(l, rest, strlen(rest) + 1);
}

int campaign_ini_compare(char *old, size_t n, const char *text, const char *path,
                         const char *scene_path, char *err, size_t errlen) {
  char old_hash[64], new_hash[64], where[CAMPAIGN_PATH_MAX];
  campaign_value(old, "scene_fnv1a", old_hash, sizeof old_hash);
  campaign_value(old, "scene", where, sizeof where);
  campaign_value(text, "scene_fnv1a", new_hash, sizeof new_hash);
  drop_scene_path(old);
  char *mine = strdup(text);
  if (mine) drop_scene_path(mine);
  int st = -1;
  if (!mine)
    snprintf(err, errlen, "%s: out of memory", path);
  else if (!old_hash[0] || !where[0])
    snprintf(err, errlen,
             "%s: truncated or damaged (%zu bytes, no '%s = ' line): it cannot tell which "
             "campaign the folder holds; use a new -o folder",
             path, n, old_hash[0] ? "scene" : "scene_fnv1a");
  else if (strcmp(old_hash, new_hash) != 0)
    snprintf(err, errlen,
             "%s: the folder holds a campaign of another scene: %s differs in content from "
             "the scene it ran (%s, FNV-1a %s; now %s); use a new -o folder, or the "
             "campaign's own scene",
             path, scene_path, where, old_hash, new_hash);
  else if (strcmp(old, mine) != 0)
    snprintf(err, errlen,
             "%s: the folder holds another campaign (different overrides, sweep, replicas "
             "or libdsmc version); use a new -o folder",
             path);
  else
    st = 0;
  free(mine);
  return st;
}
