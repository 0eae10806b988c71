/* subsim bench: benchmarks with machine-readable output (the code lives in bench/). */
#include "cli_cmds.h"
#include "cli_util.h"

#include <stdio.h>

#include "bench.h"

static const char *BENCH_HELP =
    "usage: subsim bench tank [--grid NX,NY,NZ] [--no-scaling] [--json]\n"
    "       subsim bench scenario SCENARIO.yaml [--engine ref|ode|bullet] [--json]\n"
    "\n"
    "tank   times the fast cell evaluator (warm and cold start), the paper's sort method and the\n"
    "       exact evaluators in one run at the grid (default 50,100,100, the paper's), then the\n"
    "       cost against grid size from 16^3 to 200^3 (skip with --no-scaling). --json prints one\n"
    "       object: grid, median_us_cells, median_us_sort, speedup, median_us_exact, scaling, ...\n"
    "       Progress goes to stderr when it is a terminal.\n"
    "scenario  wall time and real-time factor of the reference integrator on the scenario at its\n"
    "       own tank grids and at the paper's 50x100x100, to surfacing and over the full duration\n"
    "       (target: >= 50x real time at the scenario's grid).\n";

int cmd_bench(int argc, char **argv)
{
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
    return ss_bench_scenario(a.path, a.engine, a.json);
}
