/* subsim bench: benchmarks with machine-readable output (the code lives in bench/). */
#include "cli_cmds.h"
#include "cli_util.h"

#include <stdio.h>
#include <string.h>

#include "bench.h"

static const char *BENCH_HELP =
    "usage: subsim bench tank [--grid NX,NY,NZ] [--no-scaling] [--json]\n"
    "       subsim bench scenario SCENARIO.yaml [--engine ref|ode|bullet] [--json]\n"
    "       subsim bench scene [--engine ode|bullet] [--duration S] [--json]\n"
    "       subsim bench sweep [SCENARIO.yaml] [--runs N] [--no-mpi] [--json]\n"
    "\n"
    "tank   times the fast cell evaluator (warm and cold start), the paper's sort method and the\n"
    "       exact evaluators in one run at the grid (default 50,100,100, the paper's), then the\n"
    "       cost against grid size from 16^3 to 200^3 (skip with --no-scaling), and the portable\n"
    "       and AVX2 column kernels forced. --json prints one object: grid, median_us_cells,\n"
    "       median_us_cells_cold, kernels, median_us_sort, speedup, median_us_exact, scaling, ...\n"
    "       Progress goes to stderr when it is a terminal.\n"
    "scenario  wall time and real-time factor of the engine (default the reference integrator) on\n"
    "       the scenario at its own tank grids and at the default grid 50x100x100 (the paper's), to\n"
    "       surfacing and over the full duration, each the fastest of 3 runs, and for ode and\n"
    "       bullet the adapter's share of the step (targets at the default grid: >= 100x real time\n"
    "       for ref, >= 250x for ode and bullet; adapter < 10 %); then where a step's time goes\n"
    "       (split_per_step_us: tanks, hull, hydrodynamics, load path, adapter, engine/integrator;\n"
    "       sampled clock reads in the load path, the fastest of 3 more runs).\n"
    "scene  16 submarines (the default boat, default grids) and 32 floating ice floes in ONE engine\n"
    "       world (default --engine ode; the runner layer's scene builder: 16 copies of the boat\n"
    "       and its two floes on a 4 x 4 grid 25 m apart), dt = 1 ms, for --duration simulated\n"
    "       seconds (default 20: every boat surfaces under a floe): real-time factor (target >= 5x)\n"
    "       and the time in the subs' adapter, the load path, the floaters and the engine\n"
    "       (docs/scenes.md).\n"
    "sweep  subsim sweep's per-run overhead against a solo subsim run, throughput with 1 and 2 local\n"
    "       workers and 1 and 2 MPI ranks, the coordinator's cost, and the estimate for 10000 runs\n"
    "       on 64 and 1024 cores (docs/sweep.md; subsim bench sweep --help).\n";

int cmd_bench(int argc, char **argv)
{
    if (argc >= 2 && !strcmp(argv[1], "sweep")) /* the sweep's bench drives subsim sweep (apps/cmd_sweep.c) */
        return cmd_bench_sweep(argc - 1, argv + 1);
    BenchArgs a;
    char pmsg[1024];
    int prc = cli_parse_bench(argc, argv, &a, pmsg, sizeof pmsg);
    if (a.help) {
        fputs(BENCH_HELP, prc == CLI_OK ? stdout : stderr);
        return prc;
    }
    if (prc != CLI_OK) {
        fprintf(stderr, "%s\n", pmsg);
        return prc;
    }
    if (a.kind == CLI_BENCH_TANK)
        return ss_bench_tank(a.grid, a.scaling, a.json);
    if (a.kind == CLI_BENCH_SCENE)
        return ss_bench_scene(a.engine, a.duration, a.json);
    return ss_bench_scenario(a.path, a.engine, a.json);
}
