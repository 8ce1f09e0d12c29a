/* libFuzzer target for campaign.ini: any bytes as the file a campaign
 * folder holds, compared with the one a rerun of a fixed campaign would
 * write (examples/dsmc/ensemble-campaign.c).  The comparison must return 0
 * only for the same campaign and otherwise -1 with a message naming the
 * file: no crash, overrun, leak or undefined behaviour (ASan, UBSan).
 * Built with tests/fuzz-scene; seeds: tests/fuzz-seeds/campaign. */
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include "ensemble.h"

static const char mine[] =
    "# dsmc ensemble campaign; rerunning the same command resumes it\n"
    "[campaign]\nlibdsmc = 0.1.0\nscene = scenes/wn.ini\nscene_fnv1a = 0123456789abcdef\n"
    "replicas = 2\nstream_base = 0\naverage_from = later half\noverride = run.collisions=5\n"
    "sweep = kernel.alpha=0.5,0.9\n";

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size) {
  char *old = malloc(size + 1), err[1024] = "";
  if (!old) return 0;
  memcpy(old, data, size);
  old[size] = 0;
  int st = campaign_ini_compare(old, size, mine, "F/campaign.ini", "scenes/wn.ini", err, sizeof err);
  if (st != 0 && st != -1) abort();
  if (st == -1 && strncmp(err, "F/campaign.ini: ", 16) != 0) abort();
  if (st == 0 && err[0]) abort();
  free(old);
  return 0;
}
