/* The Bullet adapter (issue 5). The tests every engine shares (tests/engine_motion.c: agreement
 * with the reference and first-order convergence, the start-up spectral radius and the principal
 * frame's continuity, the predicted acceleration, world-frame independence, the pressure blow,
 * tumbling with products of inertia, added-mass stability at A/m = 5 and 30, the 10-minute run)
 * on a Bullet MotionEngine, and Bullet's own: 1, 4 and 10 substeps per stepSimulation (forces
 * neither accumulate nor vanish), geometry continuity across mass pushes (compound re-offset), a
 * sleeping-prone hull resting on the seabed lifting off when blown, the user's pre-tick callback
 * beside the dispatcher, the runner. `test_bullet long` runs the 10-minute run. */
#define _POSIX_C_SOURCE 200809L
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "engine_motion.h"
#include "ss_test.h"
#include "subsim/bullet.h"
#include "subsim/runner.h"

#define PI 3.14159265358979323846
#define DEG (PI / 180.0)
#define model_or_die motion_model_or_die
#define pitch_of motion_pitch_of

/* a user's world: gravity ON (it must not act on the hull), z up */
static ssBulletWorld *world_create(void)
{
    const double g[3] = {0, 0, -9.81};
    ssError err = {0};
    return motion_or_die(ss_bullet_world_create(g, &err), "world", &err);
}

/* one frame of dt with n substeps of dt/n (the frame is nudged by 1e-12 relative so that
 * stepSimulation's accumulator never rounds to n - 1 substeps) */
static int frame(ssBulletWorld *w, double dt, int n)
{
    int taken = -1;
    ss_bullet_world_step(w, dt * (1.0 + 1e-12), n, dt / n, &taken, NULL);
    return taken;
}

static ssBulletSub *sub_or_die(ssBulletWorld *w, const ssModel *m, const ssBulletDef *def)
{
    ssError err = {0};
    return motion_or_die(ss_bullet_sub_create(ss_bullet_world_handle(w), m, def, &err), "ss_bullet_sub_create", &err);
}

/* ---- the Bullet MotionEngine: a user's world (gravity on, the helper's, z up) with one sub ---- */

static void *bt_world_create(const ssWorldFrame *f)
{
    (void)f; /* the helper's world: gravity along -z whatever the sub's frame */
    return world_create();
}

static void bt_world_destroy(void *w) { ss_bullet_world_destroy(w); }

static void *bt_sub_create(void *w, const ssModel *m, const ssWorldFrame *f, const ssAdapterSettings *a, ssError *err)
{
    ssBulletDef def = ss_default_bullet_def();
    def.frame = *f;
    def.adapter = *a;
    return ss_bullet_sub_create(ss_bullet_world_handle(w), m, &def, err);
}

static void bt_sub_destroy(void *s) { ss_bullet_sub_destroy(s); }

static ssStatus bt_frame(void *w, void *s, double dt, int n, ssError *err)
{
    frame(w, dt, n);
    return ss_bullet_sub_error(s, err);
}

static ssAdapterCore *bt_core(void *s) { return ss_bullet_sub_core(s); }

static void added_mass_schemes(const ssModel *m, double ratio); /* below */
static const MotionEngine BULLET_ENGINE = {"Bullet", bt_world_create, bt_world_destroy, bt_sub_create, bt_sub_destroy, bt_frame, bt_core, 1, added_mass_schemes};

/* the classic explicit scheme is refused by the start-up check */
static void added_mass_schemes(const ssModel *m, double ratio)
{
    (void)ratio;
    ssBulletDef de = ss_default_bullet_def();
    de.adapter.hull_shape = SS_BULLET_HULL_NONE;
    de.adapter.balance_added_mass = 0;
    de.adapter.added_mass = SS_ADDED_MASS_EXPLICIT;
    ssBulletWorld *w = world_create();
    ssError err = {0};
    ssBulletSub *s = ss_bullet_sub_create(ss_bullet_world_handle(w), m, &de, &err);
    SS_CHECK("explicit scheme refused at start-up", s == NULL && err.status == SS_ERR_NUMERIC);
    ss_bullet_sub_destroy(s);
    ss_bullet_world_destroy(w);
}

/* ---- forces neither accumulate nor vanish across substeps ------------------------------------ */

/* 1 ms frames with 1, 4 and 10 substeps per stepSimulation call: first-order errors e1/n, and n
 * substeps in one call = n calls of one substep */
static void test_substeps(void)
{
    ssScenario sc = ss_default_scenario();
    ssModel *m = model_or_die(&sc);
    int n_surf;
    double peak;
    MotionTrack ref = motion_reference(m, ss_test_quick() ? 2001 : 60001, &n_surf, &peak); /* quick: valgrind */
    const MotionOpts o = motion_default_opts();
    const ssBulletDef def = ss_default_bullet_def();
    /* (b) 1, 4 and 10 substeps per stepSimulation call */
    MotionRun s1 = motion_run(&BULLET_ENGINE, m, 1, &o, &ref, 1), s4 = motion_run(&BULLET_ENGINE, m, 4, &o, &ref, 1),
              s10 = motion_run(&BULLET_ENGINE, m, 10, &o, &ref, 1);
    double d4 = 0, d10 = 0, p4 = 0, p10 = 0;
    for (int k = 0; k < ref.n; k++) {
        d4 = fmax(d4, fabs(s4.samples.z[k] - s1.samples.z[k]));
        d10 = fmax(d10, fabs(s10.samples.z[k] - s1.samples.z[k]));
        p4 = fmax(p4, fabs(s4.samples.pitch[k] - s1.samples.pitch[k]));
        p10 = fmax(p10, fabs(s10.samples.pitch[k] - s1.samples.pitch[k]));
    }
    printf("substeps: 1 ms frames with 1/4/10 substeps: depth vs reference %.3e / %.3e / %.3e m, pitch %.3e / %.3e / %.3e deg; "
           "vs 1 substep: depth %.3e / %.3e m (first-order bound %.3e / %.3e), pitch %.3e / %.3e deg\n",
           s1.dz, s4.dz, s10.dz, s1.dpitch / DEG, s4.dpitch / DEG, s10.dpitch / DEG, d4, d10, 0.75 * s1.dz, 0.9 * s1.dz,
           p4 / DEG, p10 / DEG);
    /* first order: the 1/n-substep error is ~ e1 / n, so the runs differ by ~ e1 (1 - 1/n) */
    SS_CHECK_NEAR("4 substeps: error vs reference ~ 1/4 of 1 substep's (m)", s1.dz / 4.0, s4.dz, 0.35 * s1.dz / 4.0);
    SS_CHECK_NEAR("10 substeps: error vs reference ~ 1/10 of 1 substep's (m)", s1.dz / 10.0, s10.dz, 0.35 * s1.dz / 10.0);
    SS_CHECK("4 substeps within first-order error of 1 substep", d4 <= 1.2 * 0.75 * s1.dz);
    SS_CHECK("10 substeps within first-order error of 1 substep", d10 <= 1.2 * 0.9 * s1.dz);
    SS_CHECK("pitch: 10 substeps within first-order error", p10 <= 1.2 * s1.dpitch);
    /* n substeps in one call = n calls of one substep each (same dt): per-substep forces */
    struct { double dz; } q4;
    {
        ssBulletWorld *w = world_create();
        ssBulletSub *s = sub_or_die(w, m, &def);
        ssError err = {0};
        double x[SS_MAX_STATE];
        q4.dz = 0;
        for (int k = 0; k < 3000 && k < ref.n; k++) {
            ss_adapter_core_state(ss_bullet_sub_core(s), x, &err);
            q4.dz = fmax(q4.dz, fabs(x[2] - s4.samples.z[k]));
            for (int j = 0; j < 4; j++) frame(w, 0.25e-3, 1);
        }
        ss_bullet_sub_destroy(s);
        ss_bullet_world_destroy(w);
    }
    printf("substeps: 4 substeps per call vs 4 calls of 0.25 ms (3 s): max depth diff %.3e m\n", q4.dz);
    SS_CHECK_NEAR("4 substeps per call = 4 single-substep calls (m)", 0.0, q4.dz, 1e-9);
    motion_track_free(&s1.samples);
    motion_track_free(&s4.samples);
    motion_track_free(&s10.samples);
    motion_track_free(&ref);
    ss_model_destroy(m);
}

/* ---- (c) geometry continuity across mass pushes --------------------------------------------- */

/* a MotionProbe's snap and diff: the hull points */
static void snap(const void *sub, void *out)
{
    MotionPoints *o = out;
    for (int k = 0; k < MOTION_HULL_POINTS; k++) ss_bullet_sub_hull_point(sub, motion_hull_points[k], o->pos[k], o->vel[k]);
}

static void snap_diff(const void *a, const void *b, double *dp, double *dv)
{
    *dp = *dv = 0;
    motion_points_diff(a, b, dp, dv);
}

static void test_mass_push(void)
{
    ssScenario sc = ss_default_scenario();
    ssModel *m = model_or_die(&sc);
    ssBulletDef def = ss_default_bullet_def();
    ssBulletWorld *w = world_create();
    ssBulletSub *s = sub_or_die(w, m, &def);
    ssError err = {0};
    double x[SS_MAX_STATE];
    ss_adapter_core_state(ss_bullet_sub_core(s), x, &err);
    motion_lively_state(x);
    SS_CHECK_EQ_INT("set_state", SS_OK, ss_adapter_core_set_state(ss_bullet_sub_core(s), x, &err));
    double x2[SS_MAX_STATE], dx = 0;
    ss_adapter_core_state(ss_bullet_sub_core(s), x2, &err);
    for (int i = 0; i < 13; i++) dx = fmax(dx, fabs(x2[i] - x[i]));
    SS_CHECK_NEAR("state round trip (set_state -> state)", 0.0, dx, 1e-12);
    /* 2 s of the blow; before each step push what the substep will push (same path), observe */
    double worst_pos = 0, worst_vel = 0;
    MotionPoints a, b;
    const MotionProbe probe = {&BULLET_ENGINE, s, snap, snap_diff, &a, &b};
    for (int k = 0; k < 2000; k++) {
        ssLoads L;
        ss_adapter_core_loads(ss_bullet_sub_core(s), &L, &err);
        double dp, dv;
        if (motion_probe_push(&probe, &L.mass, SS_CONST_M6(L.ma), &dp, &dv, &err) != SS_OK) {
            fprintf(stderr, "push: %s\n", err.message);
            ss_test_failures++;
            break;
        }
        worst_pos = fmax(worst_pos, dp);
        worst_vel = fmax(worst_vel, dv);
        frame(w, 1e-3, 1);
    }
    ssBulletStats st;
    ss_bullet_sub_stats(s, &st);
    printf("mass push (blow, 2000 pushes, lively motion): largest COM move %.3g mm, principal-frame turn %.3g mrad per push; "
           "hull moved %.2g m, hull-point velocity jump %.2g m/s\n", 1e3 * st.com_shift_max, 1e3 * st.axes_turn_max, worst_pos, worst_vel);
    motion_push_run_checks("pushes", st.com_shift_max, worst_pos, worst_vel);

    /* a large push: mass x0.6, COM 12 cm away, a rotated tensor with products */
    ssMassProps mp;
    double ma[6][6];
    motion_push_large(&probe, 1e-9, &mp, ma);
    ssBulletApplied ap;
    /* Bullet's world tensor = R_WH (engine tensor with products) R_WH^T */
    ss_bullet_sub_applied(s, &ap);
    double pos[3], R[3][3], Iw[3][3], dI = 0, off = 0;
    ss_bullet_sub_hull_pose(s, pos, R);
    for (int i = 0; i < 3; i++)
        for (int j = 0; j < 3; j++) {
            double v = 0;
            for (int k = 0; k < 3; k++)
                for (int l = 0; l < 3; l++) v += R[i][k] * ap.engine_inertia_b[k][l] * R[j][l];
            Iw[i][j] = v;
            dI = fmax(dI, fabs(ap.bullet_inertia_world[i][j] - v));
        }
    off = fmax(fabs(ap.engine_inertia_b[0][1]), fabs(ap.engine_inertia_b[0][2]));
    printf("mass push: Bullet mass %.6g kg (engine %.6g), world tensor vs R I_E R^T: %.2g kg m^2 (products up to %.1f kg m^2; Iw_xx %.2f)\n",
           ap.bullet_mass, ap.split.engine_mass, dI, off, Iw[0][0]);
    SS_CHECK_NEAR("Bullet mass = engine mass (kg)", ap.split.engine_mass, ap.bullet_mass, 1e-9 * ap.split.engine_mass);
    SS_CHECK_NEAR("Bullet world tensor = R I_E R^T, products included (kg m^2)", 0.0, dI, 1e-8);
    SS_CHECK("the tensor has products of inertia", off > 1.0);
    SS_CHECK("gyroscopic flag kept, world gravity disabled", (ap.flags & 8) && (ap.flags & 1));
    SS_CHECK_EQ_INT("deactivation disabled", 4, ap.activation_state);
    /* invalid pushes: rejected, nothing changes */
    SS_CHECK_NEAR("rejected pushes leave the body alone", 0.0, motion_push_invalid(&probe, &mp, SS_CONST_M6(ma), &err), 0.0);
    double xb[SS_MAX_STATE];
    ss_adapter_core_state(ss_bullet_sub_core(s), xb, &err);
    xb[3] = xb[4] = xb[5] = xb[6] = 0.0;
    SS_CHECK_EQ_INT("zero quaternion rejected", SS_ERR_INVALID, ss_adapter_core_set_state(ss_bullet_sub_core(s), xb, &err));
    ss_bullet_sub_destroy(s);
    ssBulletDef bd = def;
    bd.adapter.convex_sides = 3;
    SS_CHECK("convex_sides 3 rejected", ss_bullet_sub_create(ss_bullet_world_handle(w), m, &bd, &err) == NULL && strcmp(err.field, "bullet.convex_sides") == 0);
    bd = def;
    bd.frame.up_axis = 5;
    SS_CHECK("up_axis 5 rejected", ss_bullet_sub_create(ss_bullet_world_handle(w), m, &bd, &err) == NULL && strcmp(err.field, "frame.up_axis") == 0);
    SS_CHECK("NULL world rejected", ss_bullet_sub_create(NULL, m, &def, &err) == NULL);
    bd = def;
    bd.adapter.hull_shape = SS_BULLET_HULL_CAPSULE;
    s = ss_bullet_sub_create(ss_bullet_world_handle(w), m, &bd, &err);
    SS_CHECK("capsule hull", s != NULL);
    ss_bullet_sub_destroy(s);
    ss_bullet_world_destroy(w);
    ss_model_destroy(m);
}

/* ---- (f) resting on the seabed, blown: lifts off (deactivation disabled) -------------------- */

static void test_seabed_liftoff(void)
{
    ssScenario sc = ss_default_scenario();
    sc.boat.propeller.enabled = 0;
    memset(sc.init.nu, 0, sizeof sc.init.nu);
    sc.boat.trim.net_buoyancy = -100.0; /* 100 N heavy: sinks onto the seabed */
    sc.run.stop_on_surface = 0;
    for (int i = 0; i < sc.boat.n_tanks; i++) { /* rest 4 s (Bullet would sleep after 2 s) */
        sc.boat.tanks[i].schedule.t_start_s += 4.0;
        sc.boat.tanks[i].schedule.t_end_s += 4.0;
    }
    ssModel *m = model_or_die(&sc);
    ssBulletWorld *w = world_create();
    const double up[3] = {0, 0, 1};
    const double keel = 10.0 + 0.24; /* NED depth of the keel at the start */
    ss_bullet_world_add_static_plane(w, up, -(keel + 0.01), NULL, NULL); /* seabed 1 cm under the keel */
    ssBulletDef def = ss_default_bullet_def();
    ssBulletSub *s = sub_or_die(w, m, &def);
    ssError err = {0};
    double x[SS_MAX_STATE], z_rest = 0, vz_rest = 0, t_lift = -1, t_move = -1, z_end, low_rest = 0;
    const ssHullDef *hd = ss_hull_def(ss_model_hull(m));
    ssBulletContacts c_rest;
    ssLoads L_rest;
    ssBulletApplied ap;
    int asleep_ever = 0;
    for (int k = 0; k <= 20000; k++) {
        ss_adapter_core_state(ss_bullet_sub_core(s), x, &err);
        ss_bullet_sub_applied(s, &ap);
        if (ap.activation_state == 2) asleep_ever = 1; /* ISLAND_SLEEPING */
        /* the lowest keel point (engine world z; z up): lift-off when the whole hull has left */
        double low = 1e9;
        for (int j = -17; j <= 17; j++) {
            const double xk = 0.1 * j, pk[3] = {xk, 0.0, -ss_hull_radius(hd, xk)};
            double pw[3], vw[3];
            ss_bullet_sub_hull_point(s, pk, pw, vw);
            low = fmin(low, pw[2]);
        }
        if (k == 3900) {
            z_rest = x[2];
            vz_rest = fabs(x[9]);
            low_rest = low;
            ss_bullet_sub_contacts(s, &c_rest);
            ss_adapter_core_loads(ss_bullet_sub_core(s), &L_rest, &err);
        }
        if (k > 3900 && t_lift < 0 && low > low_rest + 0.001) t_lift = 1e-3 * k;
        if (k > 3900 && t_move < 0 && x[2] < z_rest - 0.001) t_move = 1e-3 * k;
        if (k < 20000) frame(w, 1e-3, 1);
    }
    z_end = x[2];
    /* when does the boat get lighter than its buoyancy? the load path tells (reference) */
    ssSim *ref = ss_sim_create(m, &err);
    double t_pos = -1;
    for (int k = 0; k < 20000 && t_pos < 0; k++) {
        ssLoads L;
        ss_sim_loads(ref, &L, &err);
        if (k > 4000 && L.buoyancy > L.weight) t_pos = 1e-3 * k;
        ss_sim_step(ref, 1e-3, &err);
    }
    ss_sim_destroy(ref);
    printf("seabed: resting at depth %.4f m (keel %.4f m, seabed %.4f m), |w| %.2e m/s at t = 3.9 s; net buoyancy turns positive "
           "at %.3f s; O starts rising (1 mm, bow first) at %.3f s, the whole keel clear (lowest keel point 1 mm up) at %.3f s; depth %.3f m at 20 s; slept: %d, activation state %d\n",
           z_rest, z_rest + 0.24, keel + 0.01, vz_rest, t_pos, t_move, t_lift, z_end, asleep_ever, ap.activation_state);
    SS_CHECK_NEAR("rests on the seabed (keel at the seabed within 1 cm, m)", keel + 0.01, z_rest + 0.24, 0.01);
    SS_CHECK("at rest before the blow", vz_rest < 1e-3);
    const double net_weight = L_rest.weight - L_rest.buoyancy;
    printf("seabed: at rest (t = 3.9 s): %d contact points, max penetration %.2f mm, contact force %.3f N up (%.3f, %.3f) vs weight - "
           "buoyancy %.3f N (%.3f %%)\n", c_rest.points, 1e3 * c_rest.max_penetration, c_rest.force_w[2], c_rest.force_w[0],
           c_rest.force_w[1], net_weight, 100.0 * (c_rest.force_w[2] - net_weight) / net_weight);
    SS_CHECK("in contact with the seabed at rest", c_rest.points > 0);
    SS_CHECK_NEAR("resting penetration <= 5 mm (m)", 0.0, c_rest.max_penetration, 0.005);
    SS_CHECK_REL("resting contact force = weight - buoyancy within 2 % (N)", net_weight, c_rest.force_w[2], 0.02, 0.0);
    SS_CHECK("never slept", !asleep_ever && ap.activation_state == 4);
    SS_CHECK("starts moving only once blown (after 4 s, by the time the net buoyancy is positive)", t_move > 4.0 && t_move <= t_pos + 0.2);
    SS_CHECK("the whole hull lifts off during the blow (before 12 s)", t_lift > t_move && t_lift < 12.0);
    SS_CHECK("rises well clear", z_end < z_rest - 1.0);
    ss_bullet_sub_destroy(s);
    ss_bullet_world_destroy(w);
    ss_model_destroy(m);
}

/* ---- the user's pre-tick callback and the runner --------------------------------------------- */

static void count_cb(void *world, double dt, void *user)
{
    (void)world;
    double *acc = user;
    acc[0] += 1.0;
    acc[1] += dt;
}

/* the runner layer's Bullet backend with an integrator */
static ssRunEngine *bullet_runner(const ssModel *m, const char *integ, ssError *err)
{
    ssRunEngineOptions o = ss_default_run_engine_options();
    o.integrator = integ;
    return ss_run_engine_create(ss_run_backend("bullet"), m, &o, err);
}

static void test_dispatch_and_runner(void)
{
    ssScenario sc = ss_default_scenario();
    ssModel *m = model_or_die(&sc);
    ssError err = {0};
    ssBulletWorld *w = world_create();
    double acc[2] = {0, 0};
    SS_CHECK_EQ_INT("user pre-tick refused without a sub", SS_ERR_INVALID, ss_bullet_set_user_pretick(ss_bullet_world_handle(w), count_cb, acc, &err));
    ssBulletDef def = ss_default_bullet_def();
    ssBulletSub *s = sub_or_die(w, m, &def);
    ssBulletSub *s2 = sub_or_die(w, m, &def); /* two subs share the dispatcher */
    SS_CHECK_EQ_INT("user pre-tick set", SS_OK, ss_bullet_set_user_pretick(ss_bullet_world_handle(w), count_cb, acc, &err));
    ssRunEngine *r = bullet_runner(m, NULL, &err);
    SS_CHECK("runner create", r != NULL);
    int ok = 1;
    for (int k = 0; k < 3000; k++) {
        frame(w, 1e-3, 4);
        ok &= ss_run_engine_step(r, 1e-3, &err) == SS_OK;
    }
    ss_bullet_sub_destroy(s2);
    for (int k = 0; k < 3000; k++) frame(w, 1e-3, 4);
    double x[SS_MAX_STATE];
    ss_adapter_core_state(ss_bullet_sub_core(s), x, &err);
    printf("dispatch: user pre-tick ran %.0f times over %.4f s (expected 24000, 6 s); second sub removed mid-run\n", acc[0], acc[1]);
    SS_CHECK_NEAR("user pre-tick runs every substep", 24000.0, acc[0], 0.0);
    SS_CHECK_NEAR("the sub's clock", 6.0, ss_adapter_core_time(ss_bullet_sub_core(s)), 1e-9);
    SS_CHECK("runner steps", ok);
    const double *xr = ss_run_engine_state(r);
    ssLoads L;
    SS_CHECK_EQ_INT("runner loads", SS_OK, ss_run_engine_loads(r, &L, &err));
    printf("runner: 3 s: t = %.3f s, depth %.4f m, water %.2f kg\n", ss_run_engine_time(r), xr[2], L.water[0].mass + L.water[1].mass);
    SS_CHECK_NEAR("runner time", 3.0, ss_run_engine_time(r), 1e-9);
    SS_CHECK_NEAR("runner loads at t = 3 s: tank 1 at 1/4 (kg)", 0.25 * 1025.0 * 3.14159265358979 * 0.13 * 0.13 * 0.60, L.water[0].mass, 0.3); /* r 0.13 x 0.60 m tank (issue 11 boat) */
    ss_run_engine_destroy(r);
    ss_bullet_sub_destroy(s);
    ss_bullet_world_destroy(w);
    ss_model_destroy(m);
}

/* ---- the runner's substeps ------------------------------------------------------------------- */

/* the runner's "substeps<N>" integrator: N calls stepSimulation(dt/N, 1, dt/N) per step make
 * the same internal steps as one stepSimulation(dt, N, dt/N) in the runner's world (gravity 0),
 * and as N runner steps of dt/N with one substep: the states agree to round-off. */
static void test_runner_substeps(void)
{
    ssScenario sc = ss_default_scenario();
    ssModel *m = model_or_die(&sc);
    ssError err = {0};
    SS_CHECK_EQ_INT("default integrator: one substep", 0, strcmp(ss_run_default_integrator("bullet"), "stepsimulation"));
    SS_CHECK("substeps 0 refused", bullet_runner(m, "substeps0", &err) == NULL && err.status == SS_ERR_INVALID);
    SS_CHECK("substeps 101 refused", bullet_runner(m, "substeps101", &err) == NULL && err.status == SS_ERR_INVALID);
    ssRunEngine *r4 = bullet_runner(m, "substeps4", &err);
    ssRunEngine *r1 = bullet_runner(m, NULL, &err);
    ssBulletWorld *w = ss_bullet_world_create(NULL, &err);
    ssBulletDef def = ss_default_bullet_def();
    ssBulletSub *s = w ? sub_or_die(w, m, &def) : NULL;
    SS_CHECK("runners and world", r4 && r1 && s);
    if (r4 && r1 && s) {
        const double dt = 0.004; /* 0.004 / (0.004 / 4) == 4 exactly: one call is safe here */
        int ok = 1, calls_ok = 1;
        for (int k = 0; k < 500; k++) {
            ok &= ss_run_engine_step(r4, dt, &err) == SS_OK;
            for (int j = 0; j < 4; j++) ok &= ss_run_engine_step(r1, dt / 4, &err) == SS_OK;
            int taken = 0;
            calls_ok &= ss_bullet_world_step(w, dt, 4, dt / 4, &taken, NULL) == SS_OK && taken == 4;
        }
        double x[SS_MAX_STATE], d_call = 0.0, d_one = 0.0;
        ss_adapter_core_state(ss_bullet_sub_core(s), x, &err);
        const double *x4 = ss_run_engine_state(r4), *x1 = ss_run_engine_state(r1);
        for (int i = 0; i < ss_model_state_size(m); i++) {
            d_call = fmax(d_call, fabs(x4[i] - x[i]));
            d_one = fmax(d_one, fabs(x4[i] - x1[i]));
        }
        printf("runner substeps 4 at dt 0.004 s over 2 s: depth %.6f m; max |state difference| vs one "
               "stepSimulation(dt, 4, dt/4) per frame %.3g, vs 4 runner steps of dt/4 %.3g\n", x4[2], d_call, d_one);
        SS_CHECK("runner steps", ok);
        SS_CHECK("stepSimulation(dt, 4, dt/4) took 4 substeps every frame", calls_ok);
        SS_CHECK_NEAR("runner time", 2.0, ss_run_engine_time(r4), 1e-9);
        SS_CHECK_NEAR("substeps 4 = one stepSimulation(dt, 4, dt/4)", 0.0, d_call, 1e-12);
        SS_CHECK_NEAR("substeps 4 at dt = substeps 1 at dt/4", 0.0, d_one, 1e-12);
    }
    ss_bullet_sub_destroy(s);
    ss_bullet_world_destroy(w);
    ss_run_engine_destroy(r1);
    ss_run_engine_destroy(r4);
    ss_model_destroy(m);
}

int main(int argc, char **argv)
{
    static const MotionCase own[] = {{"substeps", test_substeps},  {"push", test_mass_push},
                                     {"seabed", test_seabed_liftoff}, {"dispatch", test_dispatch_and_runner},
                                     {"substeps", test_runner_substeps}};
    motion_run_cases(&BULLET_ENGINE, argc > 1 ? argv[1] : "", own, (int)(sizeof own / sizeof own[0]));
    return ss_test_finish("bullet");
}
