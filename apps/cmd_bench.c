/* subsim bench: benchmarks with machine-readable output (the code lives in bench/). */
#include "cli_cmds.h"
#include "cli_util.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "bench.h"

static const char *BENCH_HELP =
    "usage: subsim bench tank [--grid NX,NY,NZ] [--no-scaling] [--json]\n"
    "       subsim bench scenario SCENARIO.yaml [--engine ref|ode|bullet] [--json]\n"
    "       subsim bench scene [--engine ode|bullet] [--duration S] [--json]\n"
    "\n"
    "tank   times the fast cell evaluator (warm and cold start), the paper's sort method and the\n"
    "       exact evaluators in one run at the grid (default 50,100,100, the paper's), then the\n"
    "       cost against grid size from 16^3 to 200^3 (skip with --no-scaling). --json prints one\n"
    "       object: grid, median_us_cells, median_us_sort, speedup, median_us_exact, scaling, ...\n"
    "       Progress goes to stderr when it is a terminal.\n"
    "scenario  wall time and real-time factor of the reference integrator on the scenario at its\n"
    "       own tank grids and at the paper's 50x100x100, to surfacing and over the full duration\n"
    "       (target: >= 50x real time at the scenario's grid).\n"
    "scene  16 submarines (the default boat, default grids) and 32 floating ice floes in ONE engine\n"
    "       world (default --engine ode), dt = 1 ms, for --duration simulated seconds (default 20:\n"
    "       every boat surfaces under a floe): real-time factor (target >= 5x) and the time in the\n"
    "       subs' adapter, the load path, the floaters and the engine (docs/scenes.md).\n";

int cmd_bench(int argc, char **argv)
{
    if (argc < 2 || !strcmp(argv[1], "--help") || !strcmp(argv[1], "-h")) {
        fputs(BENCH_HELP, argc < 2 ? stderr : stdout);
        return argc < 2 ? CLI_USAGE : CLI_OK;
    }
    if (!strcmp(argv[1], "tank")) {
        int grid[3] = {50, 100, 100}, json = 0, scaling = 1;
        for (int i = 2; i < argc; i++) {
            if (!strcmp(argv[i], "--json")) {
                json = 1;
            } else if (!strcmp(argv[i], "--no-scaling")) {
                scaling = 0;
            } else if (!strcmp(argv[i], "--grid")) {
                if (i + 1 >= argc)
                    return cli_usage_error("bench tank", "--grid needs NX,NY,NZ");
                if (!cli_parse_ints("bench tank", "--grid", argv[++i], grid, 3, 1, 1000))
                    return CLI_USAGE;
            } else {
                return cli_usage_error("bench tank", "unknown option '%s' (see subsim bench --help)", argv[i]);
            }
        }
        return ss_bench_tank(grid, scaling, json);
    }
    if (!strcmp(argv[1], "scenario")) {
        const char *path = NULL, *engine = "ref";
        int json = 0;
        for (int i = 2; i < argc; i++) {
            if (!strcmp(argv[i], "--json")) json = 1;
            else if (!strcmp(argv[i], "--engine")) {
                if (i + 1 >= argc) return cli_usage_error("bench scenario", "--engine needs ref, ode or bullet");
                engine = argv[++i];
            } else if (argv[i][0] == '-') return cli_usage_error("bench scenario", "unknown option '%s'", argv[i]);
            else if (!path) path = argv[i];
            else return cli_usage_error("bench scenario", "unexpected argument '%s'", argv[i]);
        }
        if (!path) return cli_usage_error("bench scenario", "missing SCENARIO.yaml");
        return ss_bench_scenario(path, engine, json);
    }
    if (!strcmp(argv[1], "scene")) {
        int json = 0;
        const char *engine = "ode";
        double duration = 20.0;
        for (int i = 2; i < argc; i++) {
            if (!strcmp(argv[i], "--json")) json = 1;
            else if (!strcmp(argv[i], "--engine")) {
                if (i + 1 >= argc) return cli_usage_error("bench scene", "--engine needs ode or bullet");
                engine = argv[++i];
            } else if (!strcmp(argv[i], "--duration")) {
                char *end = NULL;
                if (i + 1 >= argc) return cli_usage_error("bench scene", "--duration needs seconds");
                duration = strtod(argv[++i], &end);
                if (!end || *end || !(duration > 0.0 && duration <= 3600.0))
                    return cli_usage_error("bench scene", "--duration '%s': expected seconds in (0, 3600]", argv[i]);
            } else return cli_usage_error("bench scene", "unknown option '%s' (see subsim bench --help)", argv[i]);
        }
        return ss_bench_scene(engine, duration, json);
    }
    return cli_usage_error("bench", "unknown benchmark '%s' (see subsim bench --help)", argv[1]);
}
