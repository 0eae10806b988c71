/* The ODE adapter (issue 4), free motion: agreement with the reference simulator on the default
 * scenario and first-order convergence, mass-property pushes (hull does not move, hull-point
 * velocities continuous, full tensor in ODE), a tumbling body with products of inertia against
 * the reference, added-mass stability at A/m = 5 and 30 (and the classic explicit scheme
 * diverging), the start-up spectral radius, frame independence (z-up vs y-up), invalid input
 * caught before ODE's asserts. Numbers, printed. `test_ode long` adds a 10-minute run. */
#define _POSIX_C_SOURCE 200809L
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "ss_test.h"
#include "subsim_ode.h"
#include "subsim_ode_runner.h"

#define PI 3.14159265358979323846
#define DEG (PI / 180.0)

static double now_s(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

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

static ssModel *model_or_die(const ssScenario *sc)
{
    ssError err = {0};
    ssModel *m = ss_model_create(sc, &err);
    if (!m) {
        fprintf(stderr, "model: %s\n", err.message);
        exit(1);
    }
    return m;
}

static double pitch_of(const double *x)
{
    double rpy[3];
    ss_quat_to_euler(x + 3, rpy);
    return rpy[1];
}

/* ---- (a) free-motion agreement with the reference on the default scenario ---------------- */

typedef struct Track {
    int n;          /* samples, one per millisecond from t = 0 */
    double *z, *pitch;
} Track;

static Track track_alloc(int n)
{
    Track t = {n, calloc((size_t)n, sizeof(double)), calloc((size_t)n, sizeof(double))};
    return t;
}

static void track_free(Track *t)
{
    free(t->z);
    free(t->pitch);
}

/* reference RK4 at 1 ms until surfaced; returns the samples and the surfacing sample */
static Track run_reference(const ssModel *m, int nmax, int *n_surf, double *peak_pitch)
{
    ssError err = {0};
    ssSim *s = ss_sim_create(m, &err);
    Track t = track_alloc(nmax);
    const double surf = ss_model_scenario(m)->run.surfaced_depth;
    *peak_pitch = 0.0;
    *n_surf = -1;
    int k;
    for (k = 0; k < nmax; k++) {
        const double *x = ss_sim_state(s);
        t.z[k] = x[2];
        t.pitch[k] = pitch_of(x);
        *peak_pitch = fmax(*peak_pitch, fabs(t.pitch[k]));
        if (x[2] <= surf) {
            *n_surf = k;
            break;
        }
        if (ss_sim_step(s, 1e-3, &err) != SS_OK) {
            fprintf(stderr, "reference step: %s\n", err.message);
            ss_test_failures++;
            break;
        }
    }
    t.n = k + 1 <= nmax ? k + 1 : nmax;
    ss_sim_destroy(s);
    return t;
}

typedef struct OdeRun {
    double dz, dpitch;          /* max |difference| to the reference over the samples */
    double wall, t_prestep, t_step;
    long steps;
    ssOdeStats stats;
    int ok;
} OdeRun;

/* ODE at dt = 1 ms / sub, sampled every millisecond, compared with ref over ref.n samples */
static OdeRun run_ode(const ssModel *m, int sub, const ssOdeDef *def, const Track *ref)
{
    OdeRun r;
    memset(&r, 0, sizeof r);
    World w = world_create(&def->frame);
    ssError err = {0};
    ssOdeSub *s = ss_ode_sub_create(w.world, w.space, m, def, &err);
    if (!s) {
        fprintf(stderr, "ss_ode_sub_create: %s\n", err.message);
        ss_test_failures++;
        world_destroy(&w);
        return r;
    }
    const double dt = 1e-3 / sub;
    double x[SS_MAX_STATE];
    double t0 = now_s();
    r.ok = 1;
    for (int k = 0; k < ref->n; k++) {
        if (ss_ode_sub_state(s, x, &err) != SS_OK) {
            fprintf(stderr, "state: %s\n", err.message);
            r.ok = 0;
            break;
        }
        r.dz = fmax(r.dz, fabs(x[2] - ref->z[k]));
        r.dpitch = fmax(r.dpitch, fabs(pitch_of(x) - ref->pitch[k]));
        if (k == ref->n - 1) break;
        for (int j = 0; j < sub; j++) {
            double a = now_s();
            if (ss_ode_sub_prestep(s, dt, &err) != SS_OK) {
                fprintf(stderr, "prestep: %s\n", err.message);
                r.ok = 0;
                break;
            }
            double b = now_s();
            dWorldStep(w.world, dt);
            double c = now_s();
            r.t_prestep += b - a;
            r.t_step += c - b;
            r.steps++;
        }
        if (!r.ok) break;
    }
    r.wall = now_s() - t0;
    ss_ode_sub_stats(s, &r.stats);
    ss_ode_sub_destroy(s);
    world_destroy(&w);
    SS_CHECK("ODE run completed", r.ok);
    return r;
}

static void test_agreement(void)
{
    ssScenario sc = ss_default_scenario();
    ssModel *m = model_or_die(&sc);
    int n_surf;
    double peak;
    const int quick = ss_test_quick(); /* the first 2 s only (the suite under valgrind) */
    Track ref = run_reference(m, quick ? 2001 : 60001, &n_surf, &peak);
    if (!quick) SS_CHECK("reference surfaces", n_surf > 0);
    printf("agreement: reference (RK4, 1 ms) surfaces at t = %.3f s, peak |pitch| %.3f deg\n", n_surf * 1e-3, peak / DEG);
    const double tol_z = 0.01, tol_p = fmax(0.1 * DEG, 0.02 * peak);
    ssOdeDef def = ss_ode_default_def();
    OdeRun r[3];
    const int subs[3] = {1, 2, 4};
    for (int i = 0; i < 3; i++) {
        r[i] = run_ode(m, subs[i], &def, &ref);
        printf("agreement: ODE dt = %.3g ms: max |depth diff| %.3e m, max |pitch diff| %.3e deg (%.3g %% of peak); "
               "%ld steps in %.3f s = %.1fx real time (prestep %.2f us/step, dWorldStep %.2f us/step)\n",
               1.0 / subs[i], r[i].dz, r[i].dpitch / DEG, 100.0 * r[i].dpitch / peak, r[i].steps, r[i].wall,
               (n_surf * 1e-3) / r[i].wall, 1e6 * r[i].t_prestep / (double)r[i].steps, 1e6 * r[i].t_step / (double)r[i].steps);
    }
    SS_CHECK_NEAR("depth within 1 cm of the reference at dt = 1 ms (m)", 0.0, r[0].dz, tol_z);
    SS_CHECK_NEAR("pitch within max(0.1 deg, 2 % of peak) at dt = 1 ms (rad)", 0.0, r[0].dpitch, tol_p);
    double oz1 = log2(r[0].dz / r[1].dz), oz2 = log2(r[1].dz / r[2].dz);
    double op1 = log2(r[0].dpitch / r[1].dpitch), op2 = log2(r[1].dpitch / r[2].dpitch);
    printf("agreement: observed order, depth %.2f (1 -> 0.5 ms), %.2f (0.5 -> 0.25 ms); pitch %.2f, %.2f\n", oz1, oz2, op1, op2);
    SS_CHECK_NEAR("first-order convergence in depth (1 -> 0.5 ms)", 1.0, oz1, 0.35);
    SS_CHECK_NEAR("first-order convergence in pitch (1 -> 0.5 ms)", 1.0, op1, 0.35);
    SS_CHECK_NEAR("first-order convergence in depth (0.5 -> 0.25 ms)", 1.0, oz2, 0.35);
    SS_CHECK_NEAR("first-order convergence in pitch (0.5 -> 0.25 ms)", 1.0, op2, 0.35);
    /* (e) the start-up spectral radius of the default boat */
    printf("spectral radius: default boat rho(M_E^-1 M_res) = %.4f at start-up (plain split %.4f, balance scale %.4f), max %.4f during the rise\n",
           r[0].stats.spectral_radius_start, r[0].stats.spectral_radius_unbalanced, r[0].stats.added_mass_scale, r[0].stats.spectral_radius_max);
    SS_CHECK("start-up spectral radius < 1", r[0].stats.spectral_radius_start < 1.0 && r[0].stats.spectral_radius_start > 0.0);
    SS_CHECK_EQ_INT("no periodic check at or above 1", 0, r[0].stats.spectral_radius_exceeded);
    /* the PREDICTED acceleration (free flight only): removes the lag */
    ssOdeDef dp = def;
    dp.accel = SS_ODE_ACCEL_PREDICTED;
    OdeRun rp = run_ode(m, 1, &dp, &ref);
    printf("agreement: ODE dt = 1 ms with the predicted acceleration: depth %.3e m, pitch %.3e deg\n", rp.dz, rp.dpitch / DEG);
    SS_CHECK_NEAR("predicted-acceleration option: depth within 1 cm (m)", 0.0, rp.dz, tol_z);
    SS_CHECK_NEAR("predicted-acceleration option: pitch within tolerance (rad)", 0.0, rp.dpitch, tol_p);
    /* a y-up world with the sea at y = 2 gives the same NED motion */
    Track shortref = ref;
    shortref.n = ref.n < 3001 ? ref.n : 3001; /* quick: the track is shorter */
    OdeRun rz = run_ode(m, 1, &def, &shortref);
    ssOdeDef dy = def;
    dy.frame.up_axis = 1;
    dy.frame.up_sign = 1;
    dy.frame.sea_level = 2.0;
    OdeRun ry = run_ode(m, 1, &dy, &shortref);
    ssOdeDef dd = def;
    dd.frame.up_axis = 2;
    dd.frame.up_sign = -1; /* an NED-like engine world */
    OdeRun rd = run_ode(m, 1, &dd, &shortref);
    printf("frames: first 3 s, depth diff to the reference: z-up %.3e, y-up %.3e, z-down %.3e m\n", rz.dz, ry.dz, rd.dz);
    SS_CHECK_NEAR("y-up world = z-up world (depth diff to reference, m)", rz.dz, ry.dz, 1e-9);
    SS_CHECK_NEAR("z-down world = z-up world (depth diff to reference, m)", rz.dz, rd.dz, 1e-9);
    SS_CHECK_NEAR("y-up world = z-up world (pitch diff to reference, rad)", rz.dpitch, ry.dpitch, 1e-9);
    track_free(&ref);
    ss_model_destroy(m);

    /* the pressure-driven blow from 25 m: the adapter integrates the gas states itself */
    ssScenario sp = ss_default_scenario();
    sp.blow_mode = SS_BLOW_PRESSURE;
    sp.init.position[2] = 25.0;
    ssModel *mp = model_or_die(&sp);
    int np;
    double peakp;
    Track refp = run_reference(mp, quick ? 2001 : 120001, &np, &peakp);
    if (!quick) SS_CHECK("pressure blow: reference surfaces", np > 0);
    OdeRun rpb = run_ode(mp, 1, &def, &refp);
    printf("agreement: pressure blow from 25 m (surfaces at %.2f s, peak |pitch| %.2f deg): ODE 1 ms depth %.3e m, pitch %.3e deg\n",
           np * 1e-3, peakp / DEG, rpb.dz, rpb.dpitch / DEG);
    SS_CHECK_NEAR("pressure blow: depth within 1 cm (m)", 0.0, rpb.dz, 0.01);
    SS_CHECK_NEAR("pressure blow: pitch within max(0.1 deg, 2 % of peak) (rad)", 0.0, rpb.dpitch, fmax(0.1 * DEG, 0.02 * peakp));
    track_free(&refp);
    ss_model_destroy(mp);
}

/* ---- (b) mass-property pushes ---------------------------------------------------------------- */

typedef struct Snapshot {
    double gpos[SS_ODE_MAX_GEOMS][3], grot[SS_ODE_MAX_GEOMS][9];
    double pts[4][3], vel[4][3];
} Snapshot;

static void snapshot(const ssOdeSub *s, Snapshot *o)
{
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
    const double loc[4][3] = {{1.755, 0, 0}, {-1.755, 0, 0}, {0.6, 0, 0.57}, {0.0, 0.1, -0.24}};
    for (int k = 0; k < 4; k++) {
        for (int i = 0; i < 3; i++) o->pts[k][i] = p[i] + R[4 * i] * loc[k][0] + R[4 * i + 1] * loc[k][1] + R[4 * i + 2] * loc[k][2];
        dVector3 v;
        dBodyGetPointVel(b, o->pts[k][0], o->pts[k][1], o->pts[k][2], v);
        for (int i = 0; i < 3; i++) o->vel[k][i] = v[i];
    }
}

static void snap_diff(const Snapshot *a, const Snapshot *b, int ng, double *dpos, double *dvel)
{
    *dpos = *dvel = 0.0;
    for (int g = 0; g < ng; g++)
        for (int i = 0; i < 3; i++) {
            *dpos = fmax(*dpos, fabs(a->gpos[g][i] - b->gpos[g][i]));
            for (int j = 0; j < 3; j++) *dpos = fmax(*dpos, fabs(a->grot[g][3 * i + j] - b->grot[g][3 * i + j]));
        }
    for (int k = 0; k < 4; k++)
        for (int i = 0; i < 3; i++) {
            *dpos = fmax(*dpos, fabs(a->pts[k][i] - b->pts[k][i]));
            *dvel = fmax(*dvel, fabs(a->vel[k][i] - b->vel[k][i]));
        }
}

static void test_mass_push(void)
{
    ssScenario sc = ss_default_scenario();
    ssModel *m = model_or_die(&sc);
    ssOdeDef def = ss_ode_default_def();
    World w = world_create(&def.frame);
    ssError err = {0};
    ssOdeSub *s = ss_ode_sub_create(w.world, w.space, m, &def, &err);
    SS_CHECK("create", s != NULL);
    if (!s) return;
    SS_CHECK_EQ_INT("hull, casing and sail geoms", 3, ss_ode_sub_geom_count(s));
    /* a lively state: turning, pitching, rolling, sideslip */
    double x[SS_MAX_STATE];
    ss_ode_sub_state(s, x, &err);
    const double nu[6] = {1.0, 0.2, -0.3, 0.3, -0.2, 0.4};
    for (int i = 0; i < 6; i++) x[7 + i] = nu[i];
    double q[4];
    ss_quat_from_euler((const double[3]){10 * DEG, -15 * DEG, 30 * DEG}, q);
    for (int i = 0; i < 4; i++) x[3 + i] = q[i];
    SS_CHECK_EQ_INT("set_state", SS_OK, ss_ode_sub_set_state(s, x, &err));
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
        snap_diff(&a, &b, 3, &dp, &dv);
        worst_pos = fmax(worst_pos, dp);
        worst_vel = fmax(worst_vel, dv);
        dWorldStep(w.world, 1e-3);
    }
    ssOdeStats st;
    ss_ode_sub_stats(s, &st);
    printf("mass push (blow, 2000 presteps): largest COM move %.3g mm/step; hull moved %.2g m, hull-point velocity jump %.2g m/s\n",
           1e3 * st.com_shift_max, worst_pos, worst_vel);
    SS_CHECK("the blow moves the COM", st.com_shift_max > 1e-6);
    SS_CHECK_NEAR("hull geometry across presteps (m)", 0.0, worst_pos, 1e-9);
    SS_CHECK_NEAR("hull-point velocities across presteps (m/s)", 0.0, worst_vel, 1e-12);

    /* one large push: mass x 0.6, COM 12 cm away, a rotated tensor with products, new M_A */
    ssOdeApplied ap;
    ss_ode_sub_applied(s, &ap);
    ssMassProps mp = ap.mass;
    mp.mass *= 0.6;
    mp.com[0] += 0.10;
    mp.com[1] -= 0.03;
    mp.com[2] += 0.06;
    double Rq[3][3], D[3] = {30.0, 250.0, 260.0};
    ss_quat_to_matrix((const double[4]){0.9, 0.3, -0.2, 0.25}, Rq);
    for (int i = 0; i < 3; i++)
        for (int j = 0; j < 3; j++) {
            double v = 0;
            for (int k = 0; k < 3; k++) v += Rq[i][k] * D[k] * Rq[j][k];
            mp.inertia[i][j] = v;
        }
    ssLoads L;
    ss_ode_sub_loads(s, &L, &err);
    double ma[6][6];
    memcpy(ma, L.ma, sizeof ma);
    for (int i = 0; i < 6; i++) ma[i][i] *= 1.3;
    snapshot(s, &a);
    SS_CHECK_EQ_INT("large push", SS_OK, ss_ode_sub_set_mass(s, &mp, SS_CONST_M6(ma), &err));
    snapshot(s, &b);
    double dp, dv;
    snap_diff(&a, &b, 3, &dp, &dv);
    printf("mass push (large: mass x0.6, COM moved 12 cm, rotated tensor): hull moved %.2g m, velocity jump %.2g m/s\n", dp, dv);
    SS_CHECK_NEAR("large push: hull geometry (m)", 0.0, dp, 1e-9);
    SS_CHECK_NEAR("large push: hull-point velocities (m/s)", 0.0, dv, 1e-12);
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
    ssMassProps bad = mp;
    bad.inertia[0][1] = bad.inertia[1][0] = 200.0;
    snapshot(s, &a);
    ssStatus rc = ss_ode_sub_set_mass(s, &bad, SS_CONST_M6(ma), &err);
    SS_CHECK_EQ_INT("non-positive-definite tensor rejected", SS_ERR_INVALID, rc);
    printf("invalid push: %s: %s\n", err.field, err.message);
    bad = mp;
    bad.mass = NAN;
    SS_CHECK_EQ_INT("NaN mass rejected", SS_ERR_INVALID, ss_ode_sub_set_mass(s, &bad, SS_CONST_M6(ma), &err));
    SS_CHECK("names boat.mass", strcmp(err.field, "boat.mass") == 0);
    snapshot(s, &b);
    snap_diff(&a, &b, 3, &dp, &dv);
    dMass dm2;
    dBodyGetMass(ss_ode_sub_body(s), &dm2);
    SS_CHECK_NEAR("rejected pushes leave the body alone", 0.0, dp + dv + fabs(dm2.mass - dm.mass), 0.0);
    /* non-finite body state: caught in the prestep */
    dBodyID body = ss_ode_sub_body(s);
    const dReal *v = dBodyGetLinearVel(body);
    double v0[3] = {v[0], v[1], v[2]};
    dBodySetLinearVel(body, NAN, 0, 0);
    rc = ss_ode_sub_prestep(s, 1e-3, &err);
    SS_CHECK_EQ_INT("NaN velocity caught", SS_ERR_NUMERIC, rc);
    printf("invalid state: %s: %s\n", err.field, err.message);
    dBodySetLinearVel(body, v0[0], v0[1], v0[2]);
    SS_CHECK_EQ_INT("bad dt", SS_ERR_INVALID, ss_ode_sub_prestep(s, -1.0, &err));
    double xb[SS_MAX_STATE];
    ss_ode_sub_state(s, xb, &err);
    xb[3] = xb[4] = xb[5] = xb[6] = 0.0;
    SS_CHECK_EQ_INT("zero quaternion rejected", SS_ERR_INVALID, ss_ode_sub_set_state(s, xb, &err));
    SS_CHECK_EQ_INT("recovers after rejected inputs", SS_OK, ss_ode_sub_prestep(s, 1e-3, &err));
    SS_CHECK("owns its geoms", ss_ode_sub_owns_geom(s, ss_ode_sub_geom(s, 1)) && dGeomGetData(ss_ode_sub_geom(s, 2)) == (void *)s);
    ss_ode_sub_destroy(s);
    /* bad definitions */
    ssOdeDef bd = def;
    bd.convex_sides = 3;
    SS_CHECK("convex_sides 3 rejected", ss_ode_sub_create(w.world, w.space, m, &bd, &err) == NULL && strcmp(err.field, "ode.convex_sides") == 0);
    bd = def;
    bd.frame.up_axis = 5;
    SS_CHECK("up_axis 5 rejected", ss_ode_sub_create(w.world, w.space, m, &bd, &err) == NULL && strcmp(err.field, "frame.up_axis") == 0);
    SS_CHECK("NULL world rejected", ss_ode_sub_create(0, w.space, m, &def, &err) == NULL);
    /* the capsule hull and no geometry build too */
    bd = def;
    bd.hull_shape = SS_ODE_HULL_CAPSULE;
    s = ss_ode_sub_create(w.world, w.space, m, &bd, &err);
    SS_CHECK("capsule hull", s != NULL && ss_ode_sub_geom_count(s) == 3);
    ss_ode_sub_destroy(s);
    bd.hull_shape = SS_ODE_HULL_NONE;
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
    ssScenario sc = ss_default_scenario();
    ssModel *m = model_or_die(&sc);
    ssOdeDef def = ss_ode_default_def();
    World w = world_create(&def.frame);
    ssError err = {0};
    ssOdeSub *s = ss_ode_sub_create(w.world, w.space, m, &def, &err);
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

/* ---- (c) tumbling with a full tensor --------------------------------------------------------- */

static ssScenario tumbling_scenario(int products)
{
    ssScenario sc = ss_default_scenario();
    sc.boat.n_tanks = 0;
    sc.boat.trim.enabled = 0;
    sc.boat.propeller.enabled = 0;
    sc.boat.dry.mass = 500.0;
    sc.boat.dry.com[0] = 0.05;
    sc.boat.dry.com[1] = 0.01;
    sc.boat.dry.com[2] = 0.03;
    double R[3][3], D[3] = {25.0, 300.0, 310.0};
    double q[4];
    ss_quat_from_euler((const double[3]){25 * DEG, 12 * DEG, -20 * DEG}, q);
    ss_quat_to_matrix(q, R);
    for (int i = 0; i < 3; i++)
        for (int j = 0; j < 3; j++) {
            double v = 0;
            for (int k = 0; k < 3; k++) v += R[i][k] * D[k] * R[j][k];
            sc.boat.dry.inertia[i][j] = (products || i == j) ? v : 0.0;
        }
    sc.init.position[2] = -200.0; /* in the air: no water loads, free fall, torque-free */
    double nu[6] = {1.0, 0.0, 0.0, 1.0, 0.2, -0.25};
    memcpy(sc.init.nu, nu, sizeof nu);
    sc.run.stop_on_surface = 0;
    return sc;
}

/* max attitude (rotation angle) and rate differences between two state histories */
typedef struct Hist {
    int n;
    double *x; /* n x 13 */
} Hist;

static Hist hist_ref(const ssModel *m, double T)
{
    int n = (int)llround(T / 1e-3) + 1;
    Hist h = {n, calloc((size_t)n * 13, sizeof(double))};
    ssError err = {0};
    ssSim *s = ss_sim_create(m, &err);
    for (int k = 0; k < n; k++) {
        memcpy(h.x + 13 * k, ss_sim_state(s), 13 * sizeof(double));
        if (k < n - 1) ss_sim_step(s, 1e-3, &err);
    }
    ss_sim_destroy(s);
    return h;
}

static Hist hist_ode(const ssModel *m, double T, int sub)
{
    int n = (int)llround(T / 1e-3) + 1;
    Hist h = {n, calloc((size_t)n * 13, sizeof(double))};
    ssOdeDef def = ss_ode_default_def();
    World w = world_create(&def.frame);
    ssError err = {0};
    ssOdeSub *s = ss_ode_sub_create(w.world, w.space, m, &def, &err);
    double x[SS_MAX_STATE];
    for (int k = 0; k < n; k++) {
        ss_ode_sub_state(s, x, &err);
        memcpy(h.x + 13 * k, x, 13 * sizeof(double));
        for (int j = 0; j < sub && k < n - 1; j++) {
            ss_ode_sub_prestep(s, 1e-3 / sub, &err);
            dWorldStep(w.world, 1e-3 / sub);
        }
    }
    ss_ode_sub_destroy(s);
    world_destroy(&w);
    return h;
}

static void hist_diff(const Hist *a, const Hist *b, double *dang, double *drate, double *dpos)
{
    *dang = *drate = *dpos = 0.0;
    for (int k = 0; k < a->n; k++) {
        const double *p = a->x + 13 * k, *q = b->x + 13 * k;
        double d = fabs(p[3] * q[3] + p[4] * q[4] + p[5] * q[5] + p[6] * q[6]);
        *dang = fmax(*dang, 2.0 * acos(fmin(1.0, d)));
        for (int i = 10; i < 13; i++) *drate = fmax(*drate, fabs(p[i] - q[i]));
        for (int i = 0; i < 3; i++) *dpos = fmax(*dpos, fabs(p[i] - q[i]));
    }
}

static void test_tumbling(void)
{
    const double T = ss_test_quick() ? 2.0 : 5.0; /* quick: the suite under valgrind */
    ssScenario sc = tumbling_scenario(1), sd = tumbling_scenario(0);
    ssModel *m = model_or_die(&sc), *md = model_or_die(&sd);
    Hist ref = hist_ref(m, T), refd = hist_ref(md, T);
    Hist o1 = hist_ode(m, T, 1), o2 = hist_ode(m, T, 2);
    double a_d, r_d, p_d, a1, r1, p1, a2, r2, p2;
    hist_diff(&ref, &refd, &a_d, &r_d, &p_d);
    hist_diff(&ref, &o1, &a1, &r1, &p1);
    hist_diff(&ref, &o2, &a2, &r2, &p2);
    printf("tumbling (5 s in the air, |w| = 1.05 rad/s, full tensor): ODE vs reference: attitude %.3e rad, rate %.3e rad/s, "
           "position %.3e m at 1 ms; %.3e rad, %.3e rad/s at 0.5 ms\n", a1, r1, p1, a2, r2);
    printf("tumbling: dropping the products of inertia changes the reference by %.3f rad, %.3f rad/s (%.0fx the ODE error)\n",
           a_d, r_d, a_d / a1);
    SS_CHECK_NEAR("tumbling: attitude vs reference at 1 ms (rad)", 0.0, a1, 0.05);
    SS_CHECK_NEAR("tumbling: body rates vs reference at 1 ms (rad/s)", 0.0, r1, 0.05);
    /* symplectic Euler under constant g: the position lags by g T dt / 2 = 2.45 cm after 5 s */
    SS_CHECK_NEAR("tumbling: free fall vs reference = g T dt / 2 (m)", 9.81 * T * 0.5e-3, p1, 2e-3);
    SS_CHECK("tumbling: the products of inertia matter 20x more than the ODE error", a_d > 20.0 * a1);
    SS_CHECK_NEAR("tumbling: first order (attitude error halves with dt)", 1.0, log2(a1 / a2), 0.35);
    free(ref.x);
    free(refd.x);
    free(o1.x);
    free(o2.x);
    ss_model_destroy(m);
    ss_model_destroy(md);
}

/* ---- (d) added-mass stability ---------------------------------------------------------------- */

static ssScenario heavy_added_mass(double ratio)
{
    ssScenario sc = ss_default_scenario();
    sc.boat.propeller.enabled = 0;
    const double nu[6] = {0.05, 0.03, 0.0, 0.02, 0.01, -0.01}; /* small disturbances */
    memcpy(sc.init.nu, nu, sizeof nu);
    const double md = 570.0; /* ~ the displaced mass, kg */
    sc.boat.hydro.added_mass[1] = ratio * md;
    sc.boat.hydro.added_mass[2] = ratio * md;
    sc.run.stop_on_surface = 0;
    return sc;
}

typedef struct HeavyRun {
    int finite;
    double vmax, dz;
    ssOdeStats stats;
    ssOdeApplied applied;
} HeavyRun;

/* ODE at 1 ms / sub over the reference history (1 ms samples) */
static HeavyRun run_heavy(const ssModel *m, const ssOdeDef *def, int sub, const Hist *ref)
{
    HeavyRun h;
    memset(&h, 0, sizeof h);
    World w = world_create(&def->frame);
    ssError err = {0};
    ssOdeSub *s = ss_ode_sub_create(w.world, w.space, m, def, &err);
    if (!s) {
        fprintf(stderr, "create: %s\n", err.message);
        world_destroy(&w);
        return h;
    }
    ss_ode_sub_stats(s, &h.stats);
    ss_ode_sub_applied(s, &h.applied);
    h.finite = 1;
    double x[SS_MAX_STATE];
    for (int i = 0; i < ref->n && h.finite; i++) {
        if (ss_ode_sub_state(s, x, &err) != SS_OK) {
            h.finite = 0;
            break;
        }
        for (int j = 7; j < 13; j++) h.vmax = fmax(h.vmax, fabs(x[j]));
        h.dz = fmax(h.dz, fabs(x[2] - ref->x[13 * i + 2]));
        for (int j = 0; j < sub && i < ref->n - 1; j++) {
            if (ss_ode_sub_prestep(s, 1e-3 / sub, &err) != SS_OK) {
                h.finite = 0;
                break;
            }
            dWorldStep(w.world, 1e-3 / sub);
        }
    }
    ss_ode_sub_destroy(s);
    world_destroy(&w);
    return h;
}

static void test_added_mass(void)
{
    const double ratios[2] = {5.0, 30.0};
    for (int k = 0; k < 2; k++) {
        ssScenario sc = heavy_added_mass(ratios[k]);
        ssModel *m = model_or_die(&sc);
        const double T = ss_test_quick() ? 6.0 : 10.0; /* quick: the suite under valgrind */
        Hist ref = hist_ref(m, T);
        double rise = ref.x[2] - ref.x[13 * (ref.n - 1) + 2];
        ssOdeDef def = ss_ode_default_def(); /* the balanced split */
        def.hull_shape = SS_ODE_HULL_NONE;
        HeavyRun h1 = run_heavy(m, &def, 1, &ref), h2 = run_heavy(m, &def, 2, &ref);
        printf("added mass A/m = %2.0f: engine mass %.0f kg = %.3f x (m %.0f + alpha %.0f); start-up rho %.3f (plain split %.3f); "
               "10 s: max |nu| %.3f, rise %.3f m, depth diff %.2e m at 1 ms, %.2e m at 0.5 ms\n",
               ratios[k], h1.applied.split.engine_mass, h1.stats.added_mass_scale, h1.applied.mass.mass, h1.applied.split.alpha,
               h1.stats.spectral_radius_start, h1.stats.spectral_radius_unbalanced, h1.vmax, rise, h1.dz, h2.dz);
        SS_CHECK("added mass: the run stays finite", h1.finite && h2.finite);
        SS_CHECK("added mass: start-up rho < 1", h1.stats.spectral_radius_start < 1.0);
        SS_CHECK("added mass: velocities stay bounded (< 2 m/s, 2 rad/s)", h1.vmax < 2.0 && h2.vmax < 2.0);
        SS_CHECK("added mass: the boat rises", rise > 0.5);
        SS_CHECK_NEAR("added mass: depth follows the reference within 3 % of the rise at 1 ms (m)", 0.0, h1.dz, 0.03 * rise);
        SS_CHECK_NEAR("added mass: first-order convergence of the depth", 1.0, log2(h1.dz / h2.dz), 0.35);

        /* engines.md's plain split (no balancing): fine at 5, refused at 30 (COM-offset coupling) */
        ssOdeDef dp = def;
        dp.balance_added_mass = 0;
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
        de.added_mass = SS_ADDED_MASS_EXPLICIT;
        s = ss_ode_sub_create(w.world, w.space, m, &de, &err);
        SS_CHECK("explicit scheme refused at start-up", s == NULL && err.status == SS_ERR_NUMERIC);
        if (k == 0) printf("added mass A/m = 5, explicit scheme: %s\n", err.message);
        de.max_spectral_radius = 1e9;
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
            ss_ode_sub_state(s, x, &err);
            if (!(fabs(x[9]) < 100.0)) {
                diverged_at = i;
                break;
            }
        }
        printf("added mass A/m = %2.0f: the forced explicit scheme diverges (|w| > 100 m/s) after %d steps\n", ratios[k], diverged_at);
        SS_CHECK("explicit scheme diverges (the test can fail)", diverged_at > 0);
        ss_ode_sub_destroy(s);
        world_destroy(&w);
        free(ref.x);
        ss_model_destroy(m);
    }
}

/* ---- the CLI runner's glue: same motion as a sub in a user's world ------------------------- */

static void test_runner(void)
{
    ssScenario sc = ss_default_scenario();
    ssModel *m = model_or_die(&sc);
    ssError err = {0};
    void *r = ss_ode_runner_create(m, &err);
    SS_CHECK("runner create", r != NULL);
    if (!r) {
        fprintf(stderr, "runner: %s\n", err.message);
        ss_model_destroy(m);
        return;
    }
    ssOdeDef def = ss_ode_default_def();
    World w = world_create(&def.frame); /* gravity on: must not matter */
    ssOdeSub *s = ss_ode_sub_create(w.world, w.space, m, &def, &err);
    double x[SS_MAX_STATE], diff = 0.0;
    const int n = ss_model_state_size(m);
    int step_ok = 1;
    for (int k = 0; k < 3000; k++) {
        step_ok &= ss_ode_runner_step(r, 1e-3, &err) == SS_OK;
        ss_ode_sub_prestep(s, 1e-3, &err);
        dWorldStep(w.world, 1e-3);
    }
    SS_CHECK("runner steps", step_ok);
    ss_ode_sub_state(s, x, &err);
    const double *xr = ss_ode_runner_state(r);
    for (int i = 0; i < n; i++) diff = fmax(diff, fabs(xr[i] - x[i]));
    ssLoads L;
    SS_CHECK_EQ_INT("runner loads", SS_OK, ss_ode_runner_loads(r, &L, &err));
    printf("runner: 3 s through the runner glue vs a sub in a user's world (gravity on): max state diff %.3g; t = %.3f s, "
           "water %.2f kg\n", diff, ss_ode_runner_time(r), L.water[0].mass + L.water[1].mass);
    SS_CHECK_NEAR("runner = sub in a user world", 0.0, diff, 1e-12);
    SS_CHECK_NEAR("runner time", 3.0, ss_ode_runner_time(r), 1e-9);
    SS_CHECK_NEAR("runner loads at t = 3 s: tank 1 at 1/4 (kg)", 0.25 * 24.5, L.water[0].mass, 0.3);
    ss_ode_sub_destroy(s);
    world_destroy(&w);
    ss_ode_runner_destroy(r);
    ss_model_destroy(m);
}

/* ---- long run: 10 simulated minutes stay finite ---------------------------------------------- */

static void test_long(void)
{
    ssScenario sc = ss_default_scenario();
    ssModel *m = model_or_die(&sc);
    ssOdeDef def = ss_ode_default_def();
    World w = world_create(&def.frame);
    ssError err = {0};
    ssOdeSub *s = ss_ode_sub_create(w.world, w.space, m, &def, &err);
    double x[SS_MAX_STATE], t0 = now_s(), vmax = 0;
    int ok = 1;
    for (long i = 0; i < 600000; i++) {
        if (ss_ode_sub_prestep(s, 1e-3, &err) != SS_OK) {
            fprintf(stderr, "long run, step %ld: %s\n", i, err.message);
            ok = 0;
            break;
        }
        dWorldStep(w.world, 1e-3);
        if (i % 1000 == 0) {
            if (ss_ode_sub_state(s, x, &err) != SS_OK) {
                ok = 0;
                break;
            }
            for (int j = 7; j < 13; j++) vmax = fmax(vmax, fabs(x[j]));
        }
    }
    ss_ode_sub_state(s, x, &err);
    double rpy[3];
    ss_quat_to_euler(x + 3, rpy);
    printf("long run: 600 s at 1 ms in %.1f s wall: finite %d, final depth %.3f m, roll %.1f deg, pitch %.1f deg, max |nu| %.3f\n",
           now_s() - t0, ok, x[2], rpy[0] / DEG, rpy[1] / DEG, vmax);
    SS_CHECK("10-minute run stays finite", ok && isfinite(x[2]));
    SS_CHECK("10-minute run stays bounded", vmax < 5.0);
    ss_ode_sub_destroy(s);
    world_destroy(&w);
    ss_model_destroy(m);
}

int main(int argc, char **argv)
{
    const char *only = argc > 1 ? argv[1] : "";
    dInitODE2(0);
    if (!strcmp(only, "long")) {
        test_long();
    } else {
        if (!*only || !strcmp(only, "agreement")) test_agreement();
        if (!*only || !strcmp(only, "push")) test_mass_push();
        if (!*only || !strcmp(only, "geometry")) test_geometry();
        if (!*only || !strcmp(only, "tumbling")) test_tumbling();
        if (!*only || !strcmp(only, "addedmass")) test_added_mass();
        if (!*only || !strcmp(only, "runner")) test_runner();
    }
    dCloseODE();
    return ss_test_finish("ode");
}
