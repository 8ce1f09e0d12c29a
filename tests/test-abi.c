/* The ABI can evolve: a plugin built against an older, shorter descriptor
 * (struct_size = DSMC_PLUGIN_V1_SIZE) loads and runs, one built against a
 * newer, longer descriptor loads when its extra fields are zero and is
 * refused, with a message naming plugin and cause, when one is set; both
 * running ones declare the hard-sphere law and must give exactly the run of
 * [kernel hard].  A forcing's appended `cost` callback is read when the
 * descriptor has it and not from one built before it.  The public
 * out-structs are written only as far as the caller's size. */
#include <dsmc.h>
#include <dsmc-plugin.h>
#include <math.h>
#include <string.h>

#include "tap.h"
#include "testutil.h"

static const char *SCENE = "[system]\ndim = 3\nparticles = 1000\nseed = 5\n"
                           "[kernel %s]\nalpha = 0.8\n[run]\ncollisions = 1\n";

static int run(const char *kernel, dsmc_state *out) {
  char text[512], msg[1024];
  snprintf(text, sizeof text, SCENE, kernel);
  int st = test_scene_error(text, msg, sizeof msg);
  if (st) {
    tap_diag("%s: %s", kernel, msg);
    return st;
  }
  dsmc_sim *sim = test_sim(text);
  st = dsmc_sim_step_collisions(sim, 5);
  dsmc_sim_state(sim, out);
  dsmc_sim_free(sim);
  return st;
}

int main(void) {
  tap_ok(DSMC_PLUGIN_V1_SIZE < sizeof(dsmc_plugin),
         "the descriptor has grown past the frozen v1 size (%zu < %zu)",
         (size_t)DSMC_PLUGIN_V1_SIZE, sizeof(dsmc_plugin));
  dsmc_state hard, old, longer;
  tap_ok(run("hard", &hard) == 0, "hard runs");
  tap_ok(run("olddesc", &old) == 0, "a v1-sized descriptor loads and runs");
  tap_ok(old.accepted == hard.accepted && old.candidates == hard.candidates &&
             old.log_v0 == hard.log_v0 && old.log_time == hard.log_time,
         "v1-sized descriptor: the same run as hard (%.0f vs %.0f collisions, ln v0 %.17g vs "
         "%.17g)", old.accepted, hard.accepted, old.log_v0, hard.log_v0);
  tap_ok(run("longdesc", &longer) == 0, "a longer descriptor with zero extra fields loads, runs");
  tap_ok(longer.accepted == hard.accepted && longer.log_v0 == hard.log_v0 &&
             longer.log_time == hard.log_time,
         "longer descriptor: the same run as hard");

  char msg[1024];
  int st = test_scene_error("[system]\ndim = 3\nparticles = 10\n[kernel newdesc]\n"
                            "[run]\ncollisions = 1\n", msg, sizeof msg);
  tap_ok(st == DSMC_EABI && strstr(msg, "newdesc") && strstr(msg, "newer libdsmc") &&
             strstr(msg, "test:4"),
         "a longer descriptor with an extra field set is refused: %s", msg);

  /* the appended `cost` field: read from a descriptor that has it, zero
   * (the default, one pass over the N particles per sub-step) from one
   * built before it, whatever lies beyond its struct_size */
  const char *forced = "[system]\ndim = 2\nparticles = 500\n[kernel maxwell]\n"
                       "[forcing %s]\n%s[run]\nduration = 3\ndt = 0.01\n";
  char text[512];
  dsmc_run_cost pre, src;
  snprintf(text, sizeof text, forced, "precost", "");
  dsmc_sim *fs = test_sim(text);
  st = dsmc_sim_run_cost(fs, &pre);
  tap_ok(st == 0 && pre.forcing_substeps > 600 && pre.forcing_updates == 500 * pre.forcing_substeps,
         "a descriptor from before `cost` loads, its sub-steps cost the default N each "
         "(%.4g updates in %.4g sub-steps, %.3g CPU s), not its stray callback",
         pre.forcing_updates, pre.forcing_substeps, pre.cpu_seconds);
  tap_ok(fs && dsmc_sim_step(fs, 0.05) == 0, "and it runs");
  dsmc_sim_free(fs);
  /* source's callback: a sub-step of dt has rate N dt events, so the run's
   * events are rate N duration exactly, whatever the sub-steps; each
   * sub-step with an event (probability 1 - exp(-mu)) adds N/2 */
  snprintf(text, sizeof text, forced, "source", "rate = 2e4\nV = 1e6\n");
  fs = test_sim(text);
  st = dsmc_sim_run_cost(fs, &src);
  double mu = 2e4 * 500 * 3 / src.forcing_substeps;
  double passes = -expm1(-mu) * 250 * src.forcing_substeps;
  double events = src.forcing_updates - passes;
  tap_ok(st == 0 && fabs(events / (2e4 * 500 * 3) - 1) < 1e-12,
         "source's cost callback is read: %.6g events = rate N duration = 3e7 (+ %.4g for the "
         "passes)", events, passes);
  /* same kernel, length, rows and sub-steps: the CPU times differ by the
   * updates alone, at the documented ~20 ns each */
  double price = (src.cpu_seconds - pre.cpu_seconds) / (src.forcing_updates - pre.forcing_updates);
  tap_ok(price > 1e-8 && price < 4e-8, "and priced into the CPU time: %.3g s an update", price);
  /* dsmc_run_cost is caller-sized: a caller from before forcing_updates */
  dsmc_run_cost cut_cost;
  memset(&cut_cost, 0xab, sizeof cut_cost);
  st = dsmc_sim_run_cost_sized(fs, &cut_cost, offsetof(dsmc_run_cost, forcing_updates));
  tap_ok(st == 0 && cut_cost.cpu_seconds == src.cpu_seconds &&
             memcmp(&cut_cost.forcing_updates, "\xab\xab\xab\xab\xab\xab\xab\xab", 8) == 0,
         "run cost: only the fields the caller has");
  dsmc_sim_free(fs);
  fs = test_sim("[system]\ndim = 2\nparticles = 10\n[kernel hard]\n");
  tap_ok(dsmc_sim_run_cost(fs, &src) == DSMC_ESCENE, "no run length: no cost (DSMC_ESCENE)");
  dsmc_sim_free(fs);

  /* out-structs: a caller with an older, shorter dsmc_state */
  dsmc_sim *sim = test_sim("[system]\ndim = 2\nparticles = 100\n[kernel hard]\n"
                           "[run]\ncollisions = 1\n");
  dsmc_sim_step_collisions(sim, 1);
  dsmc_state full, part;
  dsmc_sim_state(sim, &full);
  size_t cut = offsetof(dsmc_state, collisions);
  memset(&part, 0xab, sizeof part);
  st = dsmc_sim_state_sized(sim, &part, cut);
  tap_ok(st == 0, "state into a shorter struct");
  const unsigned char *raw = (const unsigned char *)&part;
  int untouched = 1;
  for (size_t k = cut; k < sizeof part; k++) untouched &= raw[k] == 0xab;
  /* field by field: the padding after dim is not part of the contract (its
   * bytes differ between the library's copy and ours, e.g. under ASan) */
  int same = part.dim == full.dim && part.particles == full.particles &&
             part.time == full.time && part.log_time == full.log_time;
  tap_ok(same && untouched,
         "state: the first %zu bytes written, the %zu after them untouched", cut,
         sizeof part - cut);
  dsmc_work w, wfull;
  dsmc_sim_work(sim, &wfull);
  memset(&w, 0xab, sizeof w);
  st = dsmc_sim_work_sized(sim, &w, offsetof(dsmc_work, forcing_calls));
  tap_ok(st == 0 && w.batches == wfull.batches && wfull.batches > 0 &&
             w.forcing_calls == (uint64_t)0xababababababababULL,
         "work: only the fields the caller has (%llu batches)", (unsigned long long)w.batches);
  dsmc_stability sb;
  memset(&sb, 0xab, sizeof sb);
  st = dsmc_sim_stability_sized(sim, &sb, offsetof(dsmc_stability, samples));
  tap_ok(st == 0 && sb.verdict == DSMC_STABILITY_UNDETERMINED &&
             sb.samples == (size_t)0xababababababababULL,
         "stability: only the fields the caller has");
  tap_ok(dsmc_sim_state_sized(sim, &part, 0) == DSMC_EINVAL, "size 0 is refused");
  dsmc_sim_free(sim);
  return tap_done();
}
