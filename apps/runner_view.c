/* The viewer's pages of several runs (runner_view.h). */
#include "runner_view.h"

#include <string.h>

#include "subsim_viewer/viewer.h"

static int write_scene(const ssResultsDir *rd, const ssScenario *sc, const char *who)
{
    char path[1300];
    ssError ve = {0};
    ss_results_path(rd, "scene.json", path, sizeof path);
    if (ss_view_write_scene(sc, path, &ve) != SS_OK) {
        fprintf(stderr, "subsim %s: warning: %s\n", who, ve.message);
        return -1;
    }
    if (!ss_view_available()) {
        fprintf(stderr, "subsim %s: note: view.html not written (built without three.js: apt-get install "
                        "libjs-three and rebuild)\n", who);
        return -1;
    }
    return 0;
}

void runner_view_compare(const ssResultsDir *rd, const ssScenario *sc, const char *const *csv,
                         const char *const *labels, int n)
{
    if (n < 1 || write_scene(rd, sc, "compare") != 0) return;
    ssViewRun r[16];
    if (n > 16) n = 16;
    for (int i = 0; i < n; i++) {
        r[i].dir = rd->partial_dir;
        r[i].label = labels[i];
        r[i].trajectory = csv[i];
    }
    char path[1300];
    ssError ve = {0};
    ss_results_path(rd, "view.html", path, sizeof path);
    if (ss_view_write_html(r, n, NULL, path, &ve) != SS_OK)
        fprintf(stderr, "subsim compare: warning: view.html not written: %s\n", ve.message);
}

void runner_view_dirs(const ssResultsDir *rd, const char *const *dirs, const char *const *labels, int n)
{
    if (n < 1 || n > 16 || !ss_view_available()) return;
    ssViewRun r[16];
    for (int i = 0; i < n; i++) {
        r[i].dir = dirs[i];
        r[i].label = labels[i];
        r[i].trajectory = NULL;
    }
    char path[1300];
    ssError ve = {0};
    ss_results_path(rd, "view.html", path, sizeof path);
    if (ss_view_write_html(r, n, NULL, path, &ve) != SS_OK)
        fprintf(stderr, "subsim run: warning: view.html not written: %s\n", ve.message);
}
