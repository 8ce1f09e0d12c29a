/* `dsmc theory SCENE`: prints the seed's predictions that apply to a scene. */
#ifndef DSMC_THEORY_CMD_H
#define DSMC_THEORY_CMD_H
#include <dsmc.h>
#include <stdio.h>
int dsmc_theory_command(const dsmc_scene *sc, FILE *out);
#endif
