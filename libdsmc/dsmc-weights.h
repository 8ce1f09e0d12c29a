/* libdsmc: the weighted-particle mode's own calls (included by dsmc.h).
 * A scene with a [weights] section (doc/scene.md) runs the stochastic
 * weighted particle method: particles carry weights, their number changes,
 * and the calls that read or set N velocities (dsmc_sim_velocities and its
 * kin) refuse such a sim with a message; these read it.  Snapshots and
 * checkpoints carry its whole state. */
#ifndef DSMC_WEIGHTS_PUBLIC_H
#define DSMC_WEIGHTS_PUBLIC_H

#include <stddef.h>
#include <stdint.h>

#include "dsmc.h" /* dsmc_sim; dsmc.h includes this header at its end */

#ifdef __cplusplus
extern "C" {
#endif


/* Caller-sized like the other out-structs (fields are only appended). */
typedef struct dsmc_weights_info {
  size_t particles;      /* weighted particles now */
  size_t cap;            /* weights.particles */
  size_t most;           /* the largest count reached */
  double total_weight;   /* sum of the weights (1 at the start) */
  uint64_t collisions;   /* accepted collisions (each moves min(w_i, w_j)) */
  uint64_t splits;       /* particles split toward the target weight */
  uint64_t copies;       /* particles the splits added */
  uint64_t reductions;   /* reductions run (the count passed the cap) */
  uint64_t merge_groups; /* groups merged into two */
  double merged;         /* particles the reductions removed */
  double bytes;          /* memory of the weighted arrays */
} dsmc_weights_info;
/* DSMC_EINVAL for a sim without [weights]. */
int dsmc_sim_weights_info_sized(const dsmc_sim *sim, dsmc_weights_info *out, size_t size);
#define dsmc_sim_weights_info(sim, out) dsmc_sim_weights_info_sized((sim), (out), sizeof *(out))

/* The scaled velocities c = v / v0 (n x dim, row-major) and the weights
 * (summing to 1) of a weighted sim: at most max particles are written,
 * *n gets the count (call with max = 0 to learn it). */
int dsmc_sim_weighted_particles(const dsmc_sim *sim, double *c, double *w, size_t max,
                                size_t *n);

#ifdef __cplusplus
}
#endif
#endif
