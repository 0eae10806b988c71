/* subsim export: a run as an animated glTF 2.0 binary. */
#include "cli_cmds.h"
#include "cli_util.h"

#include <stdio.h>
#include <string.h>

#include "subsim_viewer/viewer.h"

static const char *EXPORT_HELP =
    "usage: subsim export DIR --gltf FILE.glb\n"
    "\n"
    "Writes the run in the results directory DIR (trajectory.csv, scene.json, bodies.csv when\n"
    "present; written by subsim run) as an animated glTF 2.0 binary scene that Blender\n"
    "(File > Import > glTF 2.0) and any glTF viewer play: the hull as modelled (body of\n"
    "revolution, casing, sail, X-stern planes) with its tanks as transparent shells, the floes and\n"
    "the buoy, the sea plane, ice sheet and seabed; one animation \"run\" with linear translation\n"
    "and rotation samplers for the boat and every body, in seconds from the run's start. glTF is\n"
    "y-up: X = north, Y = up, Z = east (docs/viewer.md).\n"
    "\n"
    "  --gltf FILE   the .glb to write (complete or not at all)\n"
    "Exit codes: 0 success, 2 bad input or usage, 1 I/O failure.\n";

int cmd_export(int argc, char **argv)
{
    const char *dir = NULL, *out = NULL;
    for (int i = 1; i < argc; i++) {
        if (!strcmp(argv[i], "--help") || !strcmp(argv[i], "-h")) {
            fputs(EXPORT_HELP, stdout);
            return CLI_OK;
        }
        if (!strcmp(argv[i], "--gltf")) {
            if (i + 1 >= argc) return cli_usage_error("export", "--gltf needs a file name");
            out = argv[++i];
            continue;
        }
        if (argv[i][0] == '-' && argv[i][1] == '-')
            return cli_usage_error("export", "unknown option '%s' (see subsim export --help)", argv[i]);
        if (dir) return cli_usage_error("export", "one results directory only ('%s' and '%s')", dir, argv[i]);
        dir = argv[i];
    }
    if (!dir || !out) return cli_usage_error("export", "usage: subsim export DIR --gltf FILE.glb");
    ssError err = {0};
    const ssStatus st = ss_view_export_glb(dir, out, &err);
    if (st != SS_OK) {
        fprintf(stderr, "subsim export: %s\n", err.message);
        return st == SS_ERR_INVALID ? CLI_USAGE : CLI_FAILURE;
    }
    fprintf(stderr, "subsim export: %s\n", out);
    return CLI_OK;
}
