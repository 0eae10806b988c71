/* The ODE adapter (issue 4), free motion. The tests every engine shares (tests/engine_motion.c:
 * agreement with the reference and first-order convergence, the start-up spectral radius, the
 * predicted acceleration, world-frame independence, the pressure blow, tumbling with products of
 * inertia, added-mass stability at A/m = 5 and 30, the 10-minute run) on an ODE MotionEngine,
 * and ODE's own: mass-property pushes (hull does not move, hull-point velocities continuous,
 * full tensor in ODE), the collision geometry, the plain split and the explicit scheme at large
 * added mass, the runner glue. Numbers, printed. `test_ode long` runs the 10-minute run. */
#define _POSIX_C_SOURCE 200809L
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "engine_motion.h"
#include "ss_test.h"
#include "subsim/ode.h"
#include "subsim/runner.h"

#define PI 3.14159265358979323846
#define DEG (PI / 180.0)
#define model_or_die motion_model_or_die

/* A world of the user's: gravity ON (it must not act on the hull), a hash space. */
typedef struct World {
    dWorldID world;
    dSpaceID space;
} World;

static World world_create(const ssWorldFrame *f)
{
    World w;
    w.world = dWorldCreate();
    w.space = dHashSpaceCreate(0);
    double g[3] = {0, 0, 0};
    g[f->up_axis] = -9.81 * f->up_sign;
    dWorldSetGravity(w.world, g[0], g[1], g[2]);
    return w;
}

static void world_destroy(World *w)
{
    dSpaceDestroy(w->space);
    dWorldDestroy(w->world);
}

/* The default scenario's model *m with the default definition *def in a user's world *w (all the
 * test's to destroy); the sub, or the test exits */
static ssOdeSub *default_sub(ssModel **m, ssOdeDef *def, World *w)
{
    ssScenario sc = ss_default_scenario();
    *m = model_or_die(&sc);
    *def = ss_default_ode_def();
    *w = world_create(&def->frame);
    ssError err = {0};
    return motion_or_die(ss_ode_sub_create(w->world, w->space, *m, def, &err), "ss_ode_sub_create", &err);
}

/* ---- the ODE MotionEngine: a user's world (gravity on) with one sub ------------------------ */

static void *ode_world_create(const ssWorldFrame *f)
{
    World *w = malloc(sizeof *w);
    if (!w) {
        fprintf(stderr, "out of memory\n");
        exit(1);
    }
    *w = world_create(f);
    return w;
}

static void ode_world_destroy(void *w)
{
    world_destroy(w);
    free(w);
}

static void *ode_sub_create(void *w, const ssModel *m, const ssWorldFrame *f, const ssAdapterSettings *a, ssError *err)
{
    ssOdeDef def = ss_default_ode_def();
    def.frame = *f;
    def.adapter = *a;
    return ss_ode_sub_create(((World *)w)->world, ((World *)w)->space, m, &def, err);
}

static void ode_sub_destroy(void *s) { ss_ode_sub_destroy(s); }

static ssStatus ode_frame(void *w, void *s, double dt, int n, ssError *err)
{
    for (int j = 0; j < n; j++) {
        ssStatus st = ss_ode_sub_prestep(s, dt / n, err);
        if (st != SS_OK) return st;
        dWorldStep(((World *)w)->world, dt / n);
    }
    return SS_OK;
}

static ssAdapterCore *ode_core(void *s) { return ss_ode_sub_core(s); }

static void added_mass_schemes(const ssModel *m, double ratio); /* below */
static const MotionEngine ODE_ENGINE = {"ODE", ode_world_create, ode_world_destroy, ode_sub_create, ode_sub_destroy, ode_frame, ode_core, 0, added_mass_schemes};

/* ---- (b) mass-property pushes ---------------------------------------------------------------- */

typedef struct Snapshot {
    double gpos[SS_ODE_MAX_GEOMS][3], grot[SS_ODE_MAX_GEOMS][9];
    MotionPoints pts; /* the hull points */
} Snapshot;

static void snapshot(const void *sub, void *out) /* a MotionProbe's snap */
{
    const ssOdeSub *s = sub;
    Snapshot *o = out;
    dBodyID b = ss_ode_sub_body(s);
    for (int g = 0; g < ss_ode_sub_geom_count(s); g++) {
        dGeomID gi = ss_ode_sub_geom(s, g);
        const dReal *p = dGeomGetPosition(gi), *R = dGeomGetRotation(gi);
        for (int i = 0; i < 3; i++) {
            o->gpos[g][i] = p[i];
            for (int j = 0; j < 3; j++) o->grot[g][3 * i + j] = R[4 * i + j];
        }
    }
    /* hull points fixed in the hull: the geom-0 frame is O; nose, tail, sail-top-ish, keel */
    dGeomID h = ss_ode_sub_geom(s, 0);
    const dReal *p = dGeomGetPosition(h), *R = dGeomGetRotation(h);
    for (int k = 0; k < MOTION_HULL_POINTS; k++) {
        const double *loc = motion_hull_points[k];
        double *pk = o->pts.pos[k];
        for (int i = 0; i < 3; i++) pk[i] = p[i] + R[4 * i] * loc[0] + R[4 * i + 1] * loc[1] + R[4 * i + 2] * loc[2];
        dVector3 v;
        dBodyGetPointVel(b, pk[0], pk[1], pk[2], v);
        for (int i = 0; i < 3; i++) o->pts.vel[k][i] = v[i];
    }
}

static void snap_diff(const void *pa, const void *pb, double *dpos, double *dvel) /* a MotionProbe's diff */
{
    const Snapshot *a = pa, *b = pb;
    const int ng = 3; /* hull, casing, sail */
    *dpos = *dvel = 0.0;
    for (int g = 0; g < ng; g++)
        for (int i = 0; i < 3; i++) {
            *dpos = fmax(*dpos, fabs(a->gpos[g][i] - b->gpos[g][i]));
            for (int j = 0; j < 3; j++) *dpos = fmax(*dpos, fabs(a->grot[g][3 * i + j] - b->grot[g][3 * i + j]));
        }
    motion_points_diff(&a->pts, &b->pts, dpos, dvel);
}

static void test_mass_push(void)
{
    ssModel *m;
    ssOdeDef def;
    World w;
    ssOdeSub *s = default_sub(&m, &def, &w);
    ssError err = {0};
    SS_CHECK_EQ_INT("hull, casing and sail geoms", 3, ss_ode_sub_geom_count(s));
    double x[SS_MAX_STATE];
    ss_adapter_core_state(ss_ode_sub_core(s), x, &err);
    motion_lively_state(x);
    SS_CHECK_EQ_INT("set_state", SS_OK, ss_adapter_core_set_state(ss_ode_sub_core(s), x, &err));
    /* run 2 s of the blow: the model changes mass, tensor and COM every step */
    double worst_pos = 0, worst_vel = 0;
    Snapshot a, b;
    for (int k = 0; k < 2000; k++) {
        snapshot(s, &a);
        if (ss_ode_sub_prestep(s, 1e-3, &err) != SS_OK) {
            fprintf(stderr, "prestep: %s\n", err.message);
            ss_test_failures++;
            break;
        }
        snapshot(s, &b);
        double dp, dv;
        snap_diff(&a, &b, &dp, &dv);
        worst_pos = fmax(worst_pos, dp);
        worst_vel = fmax(worst_vel, dv);
        dWorldStep(w.world, 1e-3);
    }
    ssOdeStats st;
    ss_ode_sub_stats(s, &st);
    printf("mass push (blow, 2000 presteps): largest COM move %.3g mm/step; hull moved %.2g m, hull-point velocity jump %.2g m/s\n",
           1e3 * st.com_shift_max, worst_pos, worst_vel);
    motion_push_run_checks("presteps", st.com_shift_max, worst_pos, worst_vel);

    /* one large push: mass x 0.6, COM 12 cm away, a rotated tensor with products, new M_A */
    const MotionProbe probe = {&ODE_ENGINE, s, snapshot, snap_diff, &a, &b};
    ssMassProps mp;
    double ma[6][6];
    motion_push_large(&probe, 1e-12, &mp, ma);
    ssOdeApplied ap;
    /* ODE holds the engine mass and the full tensor (products) about the body origin */
    dMass dm;
    dBodyGetMass(ss_ode_sub_body(s), &dm);
    ss_ode_sub_applied(s, &ap);
    SS_CHECK_NEAR("ODE mass = s (m + alpha) (kg)", ap.split.scale * (mp.mass + ap.split.alpha), dm.mass, 1e-9);
    double Ie[3][3];
    ssFrameMap map;
    ss_frame_map_init(&map, &def.frame, 0.0, NULL);
    ss_frame_tensor_from_frd(&map, SS_CONST_M3(ap.split.engine_inertia), Ie);
    double dI = 0;
    for (int i = 0; i < 3; i++)
        for (int j = 0; j < 3; j++) dI = fmax(dI, fabs(dm.I[4 * i + j] - Ie[i][j]));
    SS_CHECK_NEAR("ODE tensor = C^T (I_G + A_rot) C, products included (kg m^2)", 0.0, dI, 1e-9);
    SS_CHECK("the tensor has products of inertia", fabs(dm.I[1]) > 1.0 && fabs(dm.I[2]) > 1.0);
    SS_CHECK_NEAR("ODE COM at the body origin", 0.0, fabs(dm.c[0]) + fabs(dm.c[1]) + fabs(dm.c[2]), 0.0);

    /* invalid pushes: caught, nothing changed, no abort */
    const double moved = motion_push_invalid(&probe, &mp, SS_CONST_M6(ma), &err);
    printf("invalid push: %s: %s\n", err.field, err.message);
    dMass dm2;
    dBodyGetMass(ss_ode_sub_body(s), &dm2);
    SS_CHECK_NEAR("rejected pushes leave the body alone", 0.0, moved + fabs(dm2.mass - dm.mass), 0.0);
    /* non-finite body state: caught in the prestep */
    dBodyID body = ss_ode_sub_body(s);
    const dReal *v = dBodyGetLinearVel(body);
    double v0[3] = {v[0], v[1], v[2]};
    dBodySetLinearVel(body, NAN, 0, 0);
    SS_CHECK_EQ_INT("NaN velocity caught", SS_ERR_NUMERIC, ss_ode_sub_prestep(s, 1e-3, &err));
    printf("invalid state: %s: %s\n", err.field, err.message);
    dBodySetLinearVel(body, v0[0], v0[1], v0[2]);
    SS_CHECK_EQ_INT("bad dt", SS_ERR_INVALID, ss_ode_sub_prestep(s, -1.0, &err));
    double xb[SS_MAX_STATE];
    ss_adapter_core_state(ss_ode_sub_core(s), xb, &err);
    xb[3] = xb[4] = xb[5] = xb[6] = 0.0;
    SS_CHECK_EQ_INT("zero quaternion rejected", SS_ERR_INVALID, ss_adapter_core_set_state(ss_ode_sub_core(s), xb, &err));
    SS_CHECK_EQ_INT("recovers after rejected inputs", SS_OK, ss_ode_sub_prestep(s, 1e-3, &err));
    SS_CHECK("owns its geoms", ss_ode_sub_owns_geom(s, ss_ode_sub_geom(s, 1)) && dGeomGetData(ss_ode_sub_geom(s, 2)) == (void *)s);
    ss_ode_sub_destroy(s);
    /* bad definitions */
    ssOdeDef bd = def;
    bd.adapter.convex_sides = 3;
    SS_CHECK("convex_sides 3 rejected", ss_ode_sub_create(w.world, w.space, m, &bd, &err) == NULL && strcmp(err.field, "ode.convex_sides") == 0);
    bd = def;
    bd.frame.up_axis = 5;
    SS_CHECK("up_axis 5 rejected", ss_ode_sub_create(w.world, w.space, m, &bd, &err) == NULL && strcmp(err.field, "frame.up_axis") == 0);
    SS_CHECK("NULL world rejected", ss_ode_sub_create(0, w.space, m, &def, &err) == NULL);
    /* the capsule hull and no geometry build too */
    bd = def;
    bd.adapter.hull_shape = SS_ODE_HULL_CAPSULE;
    s = ss_ode_sub_create(w.world, w.space, m, &bd, &err);
    SS_CHECK("capsule hull", s != NULL && ss_ode_sub_geom_count(s) == 3);
    ss_ode_sub_destroy(s);
    bd.adapter.hull_shape = SS_ODE_HULL_NONE;
    s = ss_ode_sub_create(w.world, w.space, m, &bd, &err);
    SS_CHECK("no geometry", s != NULL && ss_ode_sub_geom_count(s) == 0);
    ss_ode_sub_destroy(s);
    world_destroy(&w);
    ss_model_destroy(m);
}

/* The convex hull geom follows the hull: its AABB is the body of revolution's (to the polygon
 * rounding), and the penetration depths ODE reports against planes (native convex-plane) and a
 * box (libccd) match the exact hull profile. (Rays are not used: ODE 0.16's ray-convex test
 * compares with the wrong plane offset for faces at different distances.) */
static double max_depth(dGeomID a, dGeomID b)
{
    dContactGeom c[16];
    int n = dCollide(a, b, 16, c, sizeof c[0]);
    double d = -1.0;
    for (int i = 0; i < n; i++) d = fmax(d, c[i].depth);
    return d;
}

static void test_geometry(void)
{
    ssModel *m;
    ssOdeDef def;
    World w;
    ssOdeSub *s = default_sub(&m, &def, &w);
    /* upright at 10 m depth, heading north: engine (x, y, z) = (N, -E, -D); O at z = -10 */
    dGeomID hull = ss_ode_sub_geom(s, 0), casing = ss_ode_sub_geom(s, 1), sail = ss_ode_sub_geom(s, 2);
    dReal aabb[6];
    dGeomGetAABB(hull, aabb);
    printf("geometry: hull convex AABB x [%.4f, %.4f] y [%.4f, %.4f] z [%.4f, %.4f]\n", aabb[0], aabb[1], aabb[2], aabb[3], aabb[4], aabb[5]);
    SS_CHECK_NEAR("hull length (AABB, m)", 3.51, aabb[1] - aabb[0], 1e-6);
    SS_CHECK_NEAR("hull diameter (AABB, m; equal-area polygons)", 0.48, aabb[5] - aabb[4], 0.01);
    SS_CHECK_NEAR("hull centred on O (depth 10 m)", -10.0, 0.5 * (aabb[4] + aabb[5]), 1e-6);
    dGeomGetAABB(sail, aabb);
    SS_CHECK_NEAR("sail top 0.57 m above the axis", -10.0 + 0.57, aabb[5], 1e-9);
    SS_CHECK_NEAR("sail leading edge at 0.70 + chord/4", 0.70 + 0.25 * 0.35, aabb[1], 1e-9);
    dGeomGetAABB(casing, aabb);
    SS_CHECK_NEAR("casing deck 0.29 m above the axis", -10.0 + 0.29, aabb[5], 1e-9);
    SS_CHECK_NEAR("casing from x = -0.75 to 1.25", 2.0, aabb[1] - aabb[0], 1e-9);
    /* a seabed plane 3 cm above the keel: penetration 3 cm (+ the polygon's rounding) */
    const double R = 0.24;
    /* the 24-gon of equal area has a vertex on the keel, 1.4 mm outside the circle */
    const double poly = R * (sqrt(2.0 * PI / (24.0 * sin(2.0 * PI / 24.0))) - 1.0);
    dGeomID bed = dCreatePlane(0, 0, 0, 1, -10.0 - R + 0.03);
    double d_bed = max_depth(hull, bed);
    /* an ice underside (a plane facing down) 2 cm below the casing deck: the casing box */
    dGeomID ice = dCreatePlane(0, 0, 0, -1, -(-10.0 + 0.29 - 0.02));
    double d_ice = max_depth(casing, ice);
    /* a wall facing aft 5 cm behind the nose tip (the convex's apex) */
    dGeomID wall = dCreatePlane(0, -1, 0, 0, -(1.755 - 0.05));
    double d_wall = max_depth(hull, wall);
    printf("geometry: penetration: seabed %.5f m (exact 0.03 + %.5f polygon), ice on the casing %.5f m (0.02), wall at the bow %.5f m (0.05)\n", d_bed, poly, d_ice, d_wall);
    SS_CHECK_NEAR("convex-plane depth under the keel (m)", 0.03 + poly, d_bed, 1e-9);
    SS_CHECK_NEAR("box-plane depth on the casing (m)", 0.02, d_ice, 1e-9);
    SS_CHECK_NEAR("convex-plane depth at the bow tip (m)", 0.05, d_wall, 1e-9);
    /* a small box pressed 1 cm into the keel of the middle body (convex-box through libccd) */
    dGeomID blk = dCreateBox(0, 0.1, 0.1, 0.1);
    dGeomSetPosition(blk, -0.2, 0.0, -10.0 - R - 0.05 + 0.01);
    double d_blk = max_depth(hull, blk);
    printf("geometry: box 1 cm into the keel: depth %.5f m (exact %.5f with the polygon)\n", d_blk, 0.01 + poly);
    SS_CHECK_NEAR("convex-box depth at the keel (m)", 0.01 + poly, d_blk, 1e-3);
    dGeomDestroy(bed);
    dGeomDestroy(ice);
    dGeomDestroy(wall);
    dGeomDestroy(blk);
    ss_ode_sub_destroy(s);
    world_destroy(&w);
    ss_model_destroy(m);
}

/* ---- added mass: ODE's own checks of the schemes ------------------------------------------- */

/* docs/physics-model.md §9's plain split (no balancing): fine at 5, refused at 30 (COM-offset coupling); the
 * classic explicit scheme: refused at start-up, and diverging (caught, no abort) if forced */
static void added_mass_schemes(const ssModel *m, double ratio)
{
    const int k = ratio > 10.0; /* 0: A/m = 5, 1: A/m = 30 */
    ssOdeDef def = ss_default_ode_def();
    def.adapter.hull_shape = SS_ODE_HULL_NONE;
    /* docs/physics-model.md §9's plain split (no balancing): fine at 5, refused at 30 (COM-offset coupling) */
    ssOdeDef dp = def;
    dp.adapter.balance_added_mass = 0;
    ssError err = {0};
    World w = world_create(&dp.frame);
    ssOdeSub *s = ss_ode_sub_create(w.world, w.space, m, &dp, &err);
    if (k == 0) {
        SS_CHECK("plain split accepted at A/m = 5", s != NULL);
    } else {
        SS_CHECK("plain split refused at A/m = 30 (rho >= 1)", s == NULL && err.status == SS_ERR_NUMERIC);
        printf("added mass A/m = 30, plain split: %s\n", err.message);
    }
    ss_ode_sub_destroy(s);
    /* the classic explicit scheme: refused at start-up (rho >= 1), and diverges if forced */
    ssOdeDef de = dp;
    de.adapter.added_mass = SS_ADDED_MASS_EXPLICIT;
    s = ss_ode_sub_create(w.world, w.space, m, &de, &err);
    SS_CHECK("explicit scheme refused at start-up", s == NULL && err.status == SS_ERR_NUMERIC);
    if (k == 0) printf("added mass A/m = 5, explicit scheme: %s\n", err.message);
    de.adapter.max_spectral_radius = 1e9;
    s = ss_ode_sub_create(w.world, w.space, m, &de, &err);
    SS_CHECK("explicit scheme forced", s != NULL);
    int diverged_at = -1;
    double x[SS_MAX_STATE];
    for (int i = 0; s && i < 3000; i++) {
        if (ss_ode_sub_prestep(s, 1e-3, &err) != SS_OK) { /* non-finite: caught, no abort */
            diverged_at = i;
            break;
        }
        dWorldStep(w.world, 1e-3);
        ss_adapter_core_state(ss_ode_sub_core(s), x, &err);
        if (!(fabs(x[9]) < 100.0)) {
            diverged_at = i;
            break;
        }
    }
    printf("added mass A/m = %2.0f: the forced explicit scheme diverges (|w| > 100 m/s) after %d steps\n", ratio, diverged_at);
    SS_CHECK("explicit scheme diverges (the test can fail)", diverged_at > 0);
    ss_ode_sub_destroy(s);
    world_destroy(&w);
}

/* ---- the CLI runner's glue: same motion as a sub in a user's world ------------------------- */

static void test_runner(void)
{
    ssScenario sc = ss_default_scenario();
    ssModel *m = model_or_die(&sc);
    ssError err = {0};
    ssRunEngine *r = ss_run_engine_create(ss_run_backend("ode"), m, NULL, &err);
    SS_CHECK("runner create", r != NULL);
    if (!r) {
        fprintf(stderr, "runner: %s\n", err.message);
        ss_model_destroy(m);
        return;
    }
    ssOdeDef def = ss_default_ode_def();
    World w = world_create(&def.frame); /* gravity on: must not matter */
    ssOdeSub *s = ss_ode_sub_create(w.world, w.space, m, &def, &err);
    double x[SS_MAX_STATE], diff = 0.0;
    const int n = ss_model_state_size(m);
    int step_ok = 1;
    for (int k = 0; k < 3000; k++) {
        step_ok &= ss_run_engine_step(r, 1e-3, &err) == SS_OK;
        ss_ode_sub_prestep(s, 1e-3, &err);
        dWorldStep(w.world, 1e-3);
    }
    SS_CHECK("runner steps", step_ok);
    ss_adapter_core_state(ss_ode_sub_core(s), x, &err);
    const double *xr = ss_run_engine_state(r);
    for (int i = 0; i < n; i++) diff = fmax(diff, fabs(xr[i] - x[i]));
    ssLoads L;
    SS_CHECK_EQ_INT("runner loads", SS_OK, ss_run_engine_loads(r, &L, &err));
    printf("runner: 3 s through the runner glue vs a sub in a user's world (gravity on): max state diff %.3g; t = %.3f s, "
           "water %.2f kg\n", diff, ss_run_engine_time(r), L.water[0].mass + L.water[1].mass);
    SS_CHECK_NEAR("runner = sub in a user world", 0.0, diff, 1e-12);
    SS_CHECK_NEAR("runner time", 3.0, ss_run_engine_time(r), 1e-9);
    SS_CHECK_NEAR("runner loads at t = 3 s: tank 1 at 1/4 (kg)", 0.25 * 1025.0 * 3.14159265358979 * 0.13 * 0.13 * 0.60, L.water[0].mass, 0.3); /* r 0.13 x 0.60 m tank (issue 11 boat) */
    ss_ode_sub_destroy(s);
    world_destroy(&w);
    ss_run_engine_destroy(r);
    ss_model_destroy(m);
}

int main(int argc, char **argv)
{
    static const MotionCase own[] = {{"push", test_mass_push}, {"geometry", test_geometry}, {"runner", test_runner}};
    dInitODE2(0);
    motion_run_cases(&ODE_ENGINE, argc > 1 ? argv[1] : "", own, (int)(sizeof own / sizeof own[0]));
    dCloseODE();
    return ss_test_finish("ode");
}
