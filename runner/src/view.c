/* The viewer's outputs of a run (view.h). */
#include "view.h"

#include "obstacles.h"

#include <math.h>
#include <string.h>

#include "subsim_viewer/viewer.h"

int run_view_begin(RunView *v, const ssResultsDir *rd, const ssScenario *sc, const ssRunOptions *opt, int contact_engine,
                   char *msg, size_t mn)
{
    memset(v, 0, sizeof *v);
    if (ss_frame_map_init(&v->map, &opt->frame, sc->env.sea_level_z, NULL) != SS_OK) {
        snprintf(msg, mn, "%s", "the engine world frame is invalid");
        return 1;
    }
    if (contact_engine && SS_SCENARIO_HAS_BODIES(sc)) {
        for (int i = 0; i < sc->scene.floes.count && v->n_bodies < RUN_VIEW_MAX_BODIES; i++)
            snprintf(v->names[v->n_bodies++], 32, "floe%d", i);
        if (sc->scene.buoy.enabled && v->n_bodies < RUN_VIEW_MAX_BODIES) snprintf(v->names[v->n_bodies++], 32, "buoy");
        v->bodies = ss_results_open(rd, "bodies.csv");
        if (!v->bodies) goto fail;
        ss_view_bodies_header(v->bodies);
    }
    if (contact_engine && (SS_SCENARIO_HAS_OBSTACLES(sc) || SS_SCENARIO_HAS_BODIES(sc))) {
        v->contacts = ss_results_open(rd, "contacts.csv");
        if (!v->contacts) goto fail;
        ss_view_contacts_header(v->contacts);
    }
    return 0;
fail:
    snprintf(msg, mn, "cannot create bodies.csv / contacts.csv in %s", rd->partial_dir);
    run_view_close(v);
    return 1;
}

/* rotation matrix -> unit quaternion (w, x, y, z), w >= 0 */
static void mat_to_quat(const double R[3][3], double *q)
{
    ss_quat_from_matrix(R, q);
    if (q[0] < 0)
        for (int k = 0; k < 4; k++) q[k] = -q[k];
}

void run_view_sample(RunView *v, const ssRunEngine *e, double t)
{
    if (v->bodies) {
        ssBodyPose bp[RUN_VIEW_MAX_BODIES + 1];
        double pose[RUN_VIEW_MAX_BODIES][7];
        int n = ss_run_engine_bodies(e, bp, RUN_VIEW_MAX_BODIES + 1) - 1; /* the hull first: not a body row */
        if (n > v->n_bodies) n = v->n_bodies;
        for (int i = 0; i < n; i++) {
            /* the viewer's rotation is from the body's level-at-rest NED axes (the engine's
             * axes, C^T) to NED: R C^T */
            double R[3][3], Rv[3][3];
            ss_quat_to_matrix(bp[i + 1].quat, R);
            for (int a = 0; a < 3; a++)
                for (int b = 0; b < 3; b++) {
                    double s = 0.0;
                    for (int k = 0; k < 3; k++) s += R[a][k] * v->map.C[b][k];
                    Rv[a][b] = s;
                }
            memcpy(pose[i], bp[i + 1].pos, sizeof bp[i + 1].pos);
            mat_to_quat((const double(*)[3])Rv, pose[i] + 3);
        }
        const char *names[RUN_VIEW_MAX_BODIES];
        for (int i = 0; i < n; i++) names[i] = v->names[i];
        if (n == v->n_bodies) ss_view_bodies_rows(v->bodies, t, n, names, (const double(*)[7])pose);
    }
    if (v->contacts) {
        double pf[RUN_VIEW_MAX_POINTS][6];
        const int n = ss_run_engine_contact_points(e, pf, RUN_VIEW_MAX_POINTS);
        ss_view_contacts_rows(v->contacts, t, n, (const double(*)[6])pf);
    }
}

int run_view_close(RunView *v)
{
    int rc = 0;
    if (v->bodies && fclose(v->bodies) != 0) rc = -1;
    if (v->contacts && fclose(v->contacts) != 0) rc = -1;
    v->bodies = v->contacts = NULL;
    return rc;
}

void run_view_finish(const ssResultsDir *rd, const ssScenario *sc, const char *label)
{
    char path[1300];
    ssError ve = {0};
    ss_results_path(rd, "scene.json", path, sizeof path);
    if (ss_view_write_scene(sc, path, &ve) != SS_OK) {
        fprintf(stderr, "subsim run: warning: %s\n", ve.message);
        return;
    }
    if (!ss_view_available()) {
        fprintf(stderr, "subsim run: note: view.html not written (built without three.js: apt-get install "
                        "libjs-three and rebuild)\n");
        return;
    }
    ssViewRun r = {rd->partial_dir, label, NULL};
    ss_results_path(rd, "view.html", path, sizeof path);
    if (ss_view_write_html(&r, 1, NULL, path, &ve) != SS_OK)
        fprintf(stderr, "subsim run: warning: view.html not written: %s\n", ve.message);
}
