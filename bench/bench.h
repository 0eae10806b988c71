/* Benchmarks behind `subsim bench ...`: each prints a readable report or one JSON object. */
#ifndef SUBSIM_BENCH_H
#define SUBSIM_BENCH_H

/* Tank evaluators at one grid (nx,ny,nz) plus the scaling study 16^3 .. 200^3.
 * scaling = 0 skips the study. Returns a CLI exit code. */
int ss_bench_tank(const int grid[3], int scaling, int json);

/* A scenario file on an engine ("ref", "ode", "bullet"): real-time factor at the scenario's grid
 * and at the paper's, to surfacing and over the full duration. */
int ss_bench_scenario(const char *path, const char *engine, int json);

/* 16 submarines and 32 ice floes in one engine world ("ode", "bullet"), dt = 1 ms, default grids,
 * for `duration` simulated seconds: real-time factor (target >= 5x) and the time per part. */
int ss_bench_scene(const char *engine, double duration, int json);

#endif
