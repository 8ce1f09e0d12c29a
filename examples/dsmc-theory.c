/* placeholder */
#include "dsmc-theory-cmd.h"
int dsmc_theory_command(const dsmc_scene *sc, FILE *out) { (void)sc; fprintf(out, "theory: not yet available\n"); return 1; }
