/* The scenario's obstacles in an engine world and the engine-neutral contact measures
 * (obstacles.h): one code for the ODE and Bullet backends. */
#include "obstacles.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#ifdef SUBSIM_HAVE_CONTACT
#include "subsim_contact.h"
#endif

static double dot3(const double a[3], const double b[3]) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }

ssStatus run_obstacles_init(RunObstacles *o, const ssScenario *sc, const ssWorldFrame *frame,
                            const ssAdapterSettings *adapter, ssError *err)
{
    memset(o, 0, sizeof *o);
    const ssObstaclesDef *ob = &sc->obstacles;
    o->has[RUN_OBST_ICE] = ob->ice.enabled;
    o->has[RUN_OBST_SEABED] = ob->seabed.enabled;
    o->law[RUN_OBST_ICE] = ob->ice.contact;
    o->law[RUN_OBST_SEABED] = ob->seabed.contact;
    o->any = ob->ice.enabled || ob->seabed.enabled;
    if (!o->any) return SS_OK;
    ssFrameMap map;
    ssStatus st = ss_frame_map_init(&map, frame, sc->env.sea_level_z, err);
    if (st != SS_OK) return st;
    const double sea = sc->env.sea_level_z, down_ned[3] = {0, 0, -1};
    ss_frame_vec_from_ned(&map, down_ned, o->up); /* NED -z = up */
    o->pts = malloc(sizeof *o->pts * RUN_MAX_POINTS);
    if (!o->pts) return ss_error_set(err, SS_ERR_NOMEM, "engine", "out of memory creating the contact buffers");
    if (ob->seabed.enabled) {
        double pn[3] = {0, 0, sea + ob->seabed.depth}, pe[3];
        ss_frame_pos_from_ned(&map, pn, pe);
        o->seabed_h = dot3(o->up, pe);
    }
    if (ob->ice.enabled) {
        const ssIceDef *ic = &ob->ice;
        double a[3] = {ic->x_min, ic->y_min, sea + ic->underside_depth - ic->thickness};
        double b[3] = {ic->x_max, ic->y_max, sea + ic->underside_depth}, ae[3], be[3];
        ss_frame_pos_from_ned(&map, a, ae);
        ss_frame_pos_from_ned(&map, b, be);
        for (int i = 0; i < 3; i++) {
            o->ice_lo[i] = fmin(ae[i], be[i]);
            o->ice_hi[i] = fmax(ae[i], be[i]);
            o->ice_center[i] = 0.5 * (ae[i] + be[i]);
            o->ice_half[i] = 0.5 * (o->ice_hi[i] - o->ice_lo[i]);
        }
        double pn[3] = {0, 0, sea + ic->underside_depth}, pe[3];
        ss_frame_pos_from_ned(&map, pn, pe);
        o->ice_h = dot3(o->up, pe);
    }
    /* the hull's pieces as the adapters list their shape points */
    ssHullBox box[2];
    o->n_boxes = ss_hull_collision_boxes(&sc->boat.hull, box);
    o->poly_points = adapter->hull_shape == SS_HULL_COLLISION_CONVEX
                         ? ss_hull_polytope(&sc->boat.hull, adapter->convex_sides, adapter->convex_stations, NULL, 0)
                         : 0;
    o->pen_ruler_max = o->pen_ruler_now = -1.0;
    return SS_OK;
}

void run_obstacles_free(RunObstacles *o)
{
    free(o->pts);
    o->pts = NULL;
}

/* The ruler (subsim_contact.h, libccd MPR): the convex hull's vertices and the casing and sail
 * box corners against the ice box and the seabed half-space. -1 when not built in or when the
 * points do not split into those pieces (a capsule hull: the geometric measure is used). */
static double ruler_penetration(const RunObstacles *o, int np)
{
#ifdef SUBSIM_HAVE_CONTACT
    if (o->poly_points < 4 || np != o->poly_points + 8 * o->n_boxes) return -1.0;
    ssContactPiece pc[3];
    int n = 0, k = 0;
    pc[n].v = (const double(*)[3])o->pts[k];
    pc[n].n = o->poly_points;
    pc[n++].radius = 0.0;
    k += o->poly_points;
    for (int b = 0; b < o->n_boxes; b++, k += 8) {
        pc[n].v = (const double(*)[3])o->pts[k];
        pc[n].n = 8;
        pc[n++].radius = 0.0;
    }
    return ss_contact_scene_penetration(pc, n, o->up, o->has[RUN_OBST_ICE], o->ice_lo, o->ice_hi,
                                        o->has[RUN_OBST_SEABED], o->seabed_h);
#else
    (void)o;
    (void)np;
    return -1.0;
#endif
}

/* The signed gap of the points pts[0..n) against obstacle k (> 0: penetrating), along its normal:
 * the deepest vertex (ice: only the vertices under the sheet's footprint). -inf when none. */
static double piece_gap(const RunObstacles *o, int k, const double (*pts)[3], int n)
{
    double gap = -INFINITY;
    for (int p = 0; p < n; p++) {
        const double *q = pts[p];
        const double h = dot3(q, o->up);
        if (k == RUN_OBST_SEABED) {
            gap = fmax(gap, o->seabed_h - h);
            continue;
        }
        int inside = 1;
        for (int a = 0; a < 3; a++)
            if (fabs(o->up[a]) < 0.5 && (q[a] < o->ice_lo[a] || q[a] > o->ice_hi[a])) inside = 0; /* horizontal axes */
        if (inside && h <= dot3(o->ice_hi, o->up) + 1e-12) gap = fmax(gap, h - o->ice_h);
    }
    return gap;
}

void run_obstacles_measure(RunObstacles *o, int np, double dt, ssContactNow *out)
{
    if (np > RUN_MAX_POINTS) np = RUN_MAX_POINTS;
    /* the pieces the engines collide one by one (each with the law's whole stiffness): the hull
     * shape's points, then 8 corners per box */
    int start[RUN_MAX_PIECES + 1], npc = 0;
    const int first = np - 8 * o->n_boxes;
    start[npc++] = 0;
    for (int b = 0; b < o->n_boxes && first >= 0; b++) start[npc++] = first + 8 * b;
    start[npc] = np;
    if (first < 0) npc = 1;
    double pen = 0.0, law = 0.0, gmax = -INFINITY, rate_of_max = 0.0;
    for (int k = 0; k < RUN_N_OBST; k++) {
        if (!o->has[k]) continue;
        for (int c = 0; c < npc; c++) {
            const double gap = piece_gap(o, k, (const double(*)[3])o->pts[start[c]], start[c + 1] - start[c]);
            const double prev = o->gap_prev[k][c];
            const double rate = o->have_prev && isfinite(prev) && isfinite(gap) ? (gap - prev) / dt : 0.0;
            o->gap_prev[k][c] = gap;
            if (!isfinite(gap)) continue;
            law += ss_contact_law_force(&o->law[k], gap, rate);
            pen = fmax(pen, gap);
            if (gap > gmax) {
                gmax = gap;
                rate_of_max = rate;
            }
        }
    }
    o->have_prev = 1;
    o->pen_geom_now = pen;
    o->pen_geom_max = fmax(o->pen_geom_max, pen);
    const double ruler = ruler_penetration(o, np);
    if (ruler >= 0.0) {
        o->pen_ruler_now = ruler;
        o->pen_ruler_max = fmax(o->pen_ruler_max, ruler);
        pen = ruler;
    }
    out->penetration = pen;
    out->penetration_geom = o->pen_geom_now;
    out->penetration_ruler = ruler;
    out->gap = isfinite(gmax) ? gmax : 0.0;
    out->gap_rate = rate_of_max;
    out->law_force = law;
}

void run_contact_stats_add(ssContactStats *st, const ssContactNow *now)
{
    if (now->points > 0) st->contact_steps++;
    st->max_penetration = fmax(st->max_penetration, now->penetration);
    st->peak_contact_force = fmax(st->peak_contact_force, now->force);
    st->final_contact_force = now->force;
}

void run_body_pose(const ssFloaterPose *ps, ssBodyKind kind, int index, ssBodyPose *out)
{
    out->kind = kind;
    out->index = index;
    memcpy(out->pos, ps->position, sizeof out->pos);
    ss_quat_from_matrix(ps->R, out->quat);
}
