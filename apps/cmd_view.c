/* subsim view: one self-contained HTML page (three.js inlined) for one or several results
 * directories. */
#include "cli_cmds.h"
#include "cli_util.h"

#include <stdio.h>
#include <string.h>

#include "subsim_viewer/viewer.h"

static const char *VIEW_HELP =
    "usage: subsim view DIR... [--out FILE]\n"
    "\n"
    "Writes one self-contained HTML page (three.js r111 from Debian's libjs-three inlined at build\n"
    "time: it opens from disk, no network) that plays the runs in the results directories DIR...\n"
    "(written by subsim run; at most 16) together, as overlaid hulls with a legend. Each DIR needs\n"
    "trajectory.csv and the first one scene.json (the geometry: hull stations, casing, sail, X-stern\n"
    "planes, tanks, sea, ice, seabed, floes, buoy); tanks.csv, bodies.csv and contacts.csv are used\n"
    "when present. subsim run writes DIR/view.html itself; use this command for older directories\n"
    "or to overlay runs (e.g. the three conditions: subsim view results/X/ref-c1 results/X/ref-c2\n"
    "results/X/ref-c3).\n"
    "\n"
    "The page: the hull as modelled, each tank as a transparent shell with its water cut at the\n"
    "re-levelled free surface, the sea surface, ice sheet, seabed, floes, the buoy and its tether,\n"
    "contact points with force arrows; play, pause, speed, a time slider, camera follow or orbit\n"
    "(drag to orbit, wheel to zoom), x-ray hull; a HUD with t, depth, roll, pitch, yaw, speed and\n"
    "each tank's fill; depth and pitch plots with a cursor at the current time. view.html#t=T opens\n"
    "paused at t = T s and writes the state it shows (t_s, z_m, roll_deg, pitch_deg, yaw_deg of the\n"
    "first run) as JSON into the element id=\"subsim-state\" (docs/viewer.md).\n"
    "\n"
    "  --out FILE   the page (default DIR/view.html for one DIR, else view.html beside the first\n"
    "               DIR, in its parent directory)\n"
    "Exit codes: 0 success, 2 bad input or usage, 1 I/O failure or no three.js in this build.\n";

int cmd_view(int argc, char **argv)
{
    enum { MAXR = 16 };
    ssViewRun runs[MAXR];
    int n = 0;
    const char *out = NULL;
    for (int i = 1; i < argc; i++) {
        if (!strcmp(argv[i], "--help") || !strcmp(argv[i], "-h")) {
            fputs(VIEW_HELP, stdout);
            return CLI_OK;
        }
        if (!strcmp(argv[i], "--out")) {
            if (i + 1 >= argc) return cli_usage_error("view", "--out needs a file name");
            out = argv[++i];
            continue;
        }
        if (argv[i][0] == '-' && argv[i][1] == '-')
            return cli_usage_error("view", "unknown option '%s' (see subsim view --help)", argv[i]);
        if (n >= MAXR) return cli_usage_error("view", "more than %d directories", MAXR);
        runs[n].dir = argv[i];
        runs[n].label = NULL;
        runs[n].trajectory = NULL;
        n++;
    }
    if (n == 0) return cli_usage_error("view", "no results directory given (usage: subsim view DIR... [--out FILE])");
    char path[1200];
    if (out) snprintf(path, sizeof path, "%s", out);
    else if (n == 1) snprintf(path, sizeof path, "%s/view.html", runs[0].dir);
    else {
        size_t l = strlen(runs[0].dir);
        while (l > 1 && runs[0].dir[l - 1] == '/') l--;
        while (l > 0 && runs[0].dir[l - 1] != '/') l--;
        snprintf(path, sizeof path, "%.*sview.html", (int)l, runs[0].dir);
    }
    ssError err = {0};
    const ssStatus st = ss_view_write_html(runs, n, NULL, path, &err);
    if (st != SS_OK) {
        fprintf(stderr, "subsim view: %s\n", err.message);
        return st == SS_ERR_INVALID ? CLI_USAGE : CLI_FAILURE;
    }
    fprintf(stderr, "subsim view: %s\n", path);
    return CLI_OK;
}
