/* The Bullet adapter (issue 5): free-motion agreement with the reference and first-order
 * convergence; 1/4/10 substeps per stepSimulation (forces neither accumulate nor vanish); the
 * hull's geometry and point velocities continuous across mass-property pushes (principal frame
 * + compound re-offset); a tumbling body with products of inertia against the reference;
 * added-mass stability at A/m = 5 and 30; a resting hull on a seabed lifts off when blown; the
 * user's pre-tick callback still runs; the runner glue. Numbers, printed. C, not C++. */
#define _POSIX_C_SOURCE 200809L
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "ss_test.h"
#include "subsim_bullet.h"
#include "subsim_bullet_runner.h"

#define PI 3.14159265358979323846
#define DEG (PI / 180.0)

static double now_s(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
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

/* a user's world: gravity ON (it must not act on the hull), z up */
static ssBulletWorld *world_create(void)
{
    const double g[3] = {0, 0, -9.81};
    ssError err = {0};
    ssBulletWorld *w = ss_bullet_world_create(g, &err);
    if (!w) {
        fprintf(stderr, "world: %s\n", err.message);
        exit(1);
    }
    return w;
}

/* one frame of dt with n substeps of dt/n (the frame is nudged by 1e-12 relative so that
 * stepSimulation's accumulator never rounds to n - 1 substeps) */
static int frame(ssBulletWorld *w, double dt, int n)
{
    return ss_bullet_world_step(w, dt * (1.0 + 1e-12), n, dt / n);
}

static ssBulletSub *sub_or_die(ssBulletWorld *w, const ssModel *m, const ssBulletDef *def)
{
    ssError err = {0};
    ssBulletSub *s = ss_bullet_sub_create(ss_bullet_world_handle(w), m, def, &err);
    if (!s) {
        fprintf(stderr, "ss_bullet_sub_create: %s: %s\n", err.field, err.message);
        exit(1);
    }
    return s;
}

static double pitch_of(const double *x)
{
    double rpy[3];
    ss_quat_to_euler(x + 3, rpy);
    return rpy[1];
}

/* ---- (a) free-motion agreement ------------------------------------------------------------- */

typedef struct Track {
    int n;
    double *z, *pitch;
} Track;

static Track run_reference(const ssModel *m, int nmax, int *n_surf, double *peak)
{
    ssError err = {0};
    ssSim *s = ss_sim_create(m, &err);
    Track t = {nmax, calloc((size_t)nmax, sizeof(double)), calloc((size_t)nmax, sizeof(double))};
    const double surf = ss_model_scenario(m)->run.surfaced_depth;
    *peak = 0.0;
    *n_surf = -1;
    int k;
    for (k = 0; k < nmax; k++) {
        const double *x = ss_sim_state(s);
        t.z[k] = x[2];
        t.pitch[k] = pitch_of(x);
        *peak = fmax(*peak, fabs(t.pitch[k]));
        if (x[2] <= surf) {
            *n_surf = k;
            break;
        }
        ss_sim_step(s, 1e-3, &err);
    }
    t.n = k + 1 <= nmax ? k + 1 : nmax;
    ss_sim_destroy(s);
    return t;
}

typedef struct BtRun {
    double dz, dpitch, wall, adapter;
    long steps;
    int ok;
    ssBulletStats stats;
    double *z, *pitch; /* the samples (if keep) */
} BtRun;

/* frames of 1 ms with `sub` substeps each, sampled every frame against ref */
static BtRun run_bullet(const ssModel *m, int sub, const ssBulletDef *def, const Track *ref, int keep)
{
    BtRun r;
    memset(&r, 0, sizeof r);
    ssBulletWorld *w = world_create();
    ssBulletSub *s = sub_or_die(w, m, def);
    ssError err = {0};
    double x[SS_MAX_STATE];
    if (keep) {
        r.z = calloc((size_t)ref->n, sizeof(double));
        r.pitch = calloc((size_t)ref->n, sizeof(double));
    }
    r.ok = 1;
    double t0 = now_s();
    for (int k = 0; k < ref->n; k++) {
        if (ss_bullet_sub_state(s, x, &err) != SS_OK || ss_bullet_sub_error(s, &err) != SS_OK) {
            fprintf(stderr, "bullet run: %s\n", err.message);
            r.ok = 0;
            break;
        }
        if (fabs(ss_bullet_sub_time(s) - 1e-3 * k) > 1e-9) {
            fprintf(stderr, "bullet run: clock %.9f at frame %d\n", ss_bullet_sub_time(s), k);
            r.ok = 0;
            break;
        }
        if (keep) {
            r.z[k] = x[2];
            r.pitch[k] = pitch_of(x);
        }
        r.dz = fmax(r.dz, fabs(x[2] - ref->z[k]));
        r.dpitch = fmax(r.dpitch, fabs(pitch_of(x) - ref->pitch[k]));
        if (k == ref->n - 1) break;
        r.steps += frame(w, 1e-3, sub);
    }
    r.wall = now_s() - t0;
    ss_bullet_sub_stats(s, &r.stats);
    ss_bullet_sub_destroy(s);
    ss_bullet_world_destroy(w);
    SS_CHECK("Bullet run completed", r.ok);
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
    ssBulletDef def = ss_bullet_default_def();
    BtRun r[3];
    const int subs[3] = {1, 2, 4};
    for (int i = 0; i < 3; i++) {
        r[i] = run_bullet(m, subs[i], &def, &ref, 0);
        printf("agreement: Bullet dt = %.3g ms: max |depth diff| %.3e m, max |pitch diff| %.3e deg (%.3g %% of peak); "
               "%ld substeps in %.3f s = %.1fx real time (per substep: load path %.2f us, adapter mapping/push %.2f us = %.1f %% "
               "of the wall time, Bullet + harness %.2f us)\n",
               1.0 / subs[i], r[i].dz, r[i].dpitch / DEG, 100.0 * r[i].dpitch / peak, r[i].steps, r[i].wall,
               (n_surf * 1e-3) / r[i].wall, 1e6 * r[i].stats.model_time / (double)r[i].steps,
               1e6 * (r[i].stats.adapter_time - r[i].stats.model_time) / (double)r[i].steps,
               100.0 * (r[i].stats.adapter_time - r[i].stats.model_time) / r[i].wall,
               1e6 * (r[i].wall - r[i].stats.adapter_time) / (double)r[i].steps);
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
    printf("spectral radius: default boat rho = %.4f at start-up (plain split %.4f, scale %.4f), max %.4f during the rise; "
           "largest COM move %.3g mm/substep, largest principal-frame turn %.3g mrad/substep\n",
           r[0].stats.spectral_radius_start, r[0].stats.spectral_radius_unbalanced, r[0].stats.added_mass_scale,
           r[0].stats.spectral_radius_max, 1e3 * r[0].stats.com_shift_max, 1e3 * r[0].stats.axes_turn_max);
    SS_CHECK("start-up spectral radius < 1", r[0].stats.spectral_radius_start < 1.0 && r[0].stats.spectral_radius_start > 0.0);
    SS_CHECK_EQ_INT("no periodic check at or above 1", 0, r[0].stats.spectral_radius_exceeded);
    SS_CHECK("principal frame turns continuously (< 0.05 rad per substep)", r[0].stats.axes_turn_max < 0.05);

    /* (b) 1, 4 and 10 substeps per stepSimulation call */
    BtRun s1 = run_bullet(m, 1, &def, &ref, 1), s4 = run_bullet(m, 4, &def, &ref, 1), s10 = run_bullet(m, 10, &def, &ref, 1);
    double d4 = 0, d10 = 0, p4 = 0, p10 = 0;
    for (int k = 0; k < ref.n; k++) {
        d4 = fmax(d4, fabs(s4.z[k] - s1.z[k]));
        d10 = fmax(d10, fabs(s10.z[k] - s1.z[k]));
        p4 = fmax(p4, fabs(s4.pitch[k] - s1.pitch[k]));
        p10 = fmax(p10, fabs(s10.pitch[k] - s1.pitch[k]));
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
    BtRun q4;
    {
        ssBulletWorld *w = world_create();
        ssBulletSub *s = sub_or_die(w, m, &def);
        ssError err = {0};
        double x[SS_MAX_STATE];
        q4.dz = 0;
        for (int k = 0; k < 3000 && k < ref.n; k++) {
            ss_bullet_sub_state(s, x, &err);
            q4.dz = fmax(q4.dz, fabs(x[2] - s4.z[k]));
            for (int j = 0; j < 4; j++) frame(w, 0.25e-3, 1);
        }
        ss_bullet_sub_destroy(s);
        ss_bullet_world_destroy(w);
    }
    printf("substeps: 4 substeps per call vs 4 calls of 0.25 ms (3 s): max depth diff %.3e m\n", q4.dz);
    SS_CHECK_NEAR("4 substeps per call = 4 single-substep calls (m)", 0.0, q4.dz, 1e-9);
    free(s1.z); free(s1.pitch); free(s4.z); free(s4.pitch); free(s10.z); free(s10.pitch);
    free(ref.z);
    free(ref.pitch);
    ss_model_destroy(m);
}

/* ---- (c) geometry continuity across mass pushes --------------------------------------------- */

typedef struct Snap {
    double pos[4][3], vel[4][3];
} Snap;

static void snap(const ssBulletSub *s, Snap *o)
{
    /* hull points (engine hull axes from O: x fwd, y port, z up): nose, tail, sail top, keel */
    const double loc[4][3] = {{1.755, 0, 0}, {-1.755, 0, 0}, {0.6, 0, 0.57}, {0.0, 0.1, -0.24}};
    for (int k = 0; k < 4; k++) ss_bullet_sub_hull_point(s, loc[k], o->pos[k], o->vel[k]);
}

static void snap_diff(const Snap *a, const Snap *b, double *dp, double *dv)
{
    *dp = *dv = 0;
    for (int k = 0; k < 4; k++)
        for (int i = 0; i < 3; i++) {
            *dp = fmax(*dp, fabs(a->pos[k][i] - b->pos[k][i]));
            *dv = fmax(*dv, fabs(a->vel[k][i] - b->vel[k][i]));
        }
}

static void test_mass_push(void)
{
    ssScenario sc = ss_default_scenario();
    ssModel *m = model_or_die(&sc);
    ssBulletDef def = ss_bullet_default_def();
    ssBulletWorld *w = world_create();
    ssBulletSub *s = sub_or_die(w, m, &def);
    ssError err = {0};
    double x[SS_MAX_STATE];
    ss_bullet_sub_state(s, x, &err);
    const double nu[6] = {1.0, 0.2, -0.3, 0.3, -0.2, 0.4};
    for (int i = 0; i < 6; i++) x[7 + i] = nu[i];
    double q[4];
    ss_quat_from_euler((const double[3]){10 * DEG, -15 * DEG, 30 * DEG}, q);
    for (int i = 0; i < 4; i++) x[3 + i] = q[i];
    SS_CHECK_EQ_INT("set_state", SS_OK, ss_bullet_sub_set_state(s, x, &err));
    double x2[SS_MAX_STATE], dx = 0;
    ss_bullet_sub_state(s, x2, &err);
    for (int i = 0; i < 13; i++) dx = fmax(dx, fabs(x2[i] - x[i]));
    SS_CHECK_NEAR("state round trip (set_state -> state)", 0.0, dx, 1e-12);
    /* 2 s of the blow; before each step push what the substep will push (same path), observe */
    double worst_pos = 0, worst_vel = 0;
    Snap a, b;
    for (int k = 0; k < 2000; k++) {
        ssLoads L;
        ss_bullet_sub_loads(s, &L, &err);
        snap(s, &a);
        if (ss_bullet_sub_set_mass(s, &L.mass, SS_CONST_M6(L.ma), &err) != SS_OK) {
            fprintf(stderr, "push: %s\n", err.message);
            ss_test_failures++;
            break;
        }
        snap(s, &b);
        double dp, dv;
        snap_diff(&a, &b, &dp, &dv);
        worst_pos = fmax(worst_pos, dp);
        worst_vel = fmax(worst_vel, dv);
        frame(w, 1e-3, 1);
    }
    ssBulletStats st;
    ss_bullet_sub_stats(s, &st);
    printf("mass push (blow, 2000 pushes, lively motion): largest COM move %.3g mm, principal-frame turn %.3g mrad per push; "
           "hull moved %.2g m, hull-point velocity jump %.2g m/s\n", 1e3 * st.com_shift_max, 1e3 * st.axes_turn_max, worst_pos, worst_vel);
    SS_CHECK("the blow moves the COM", st.com_shift_max > 1e-6);
    SS_CHECK_NEAR("hull geometry across pushes (m)", 0.0, worst_pos, 1e-9);
    SS_CHECK_NEAR("hull-point velocities across pushes (m/s)", 0.0, worst_vel, 1e-9);

    /* a large push: mass x0.6, COM 12 cm away, a rotated tensor with products */
    ssBulletApplied ap;
    ss_bullet_sub_applied(s, &ap);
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
    ss_bullet_sub_loads(s, &L, &err);
    double ma[6][6];
    memcpy(ma, L.ma, sizeof ma);
    for (int i = 0; i < 6; i++) ma[i][i] *= 1.3;
    snap(s, &a);
    SS_CHECK_EQ_INT("large push", SS_OK, ss_bullet_sub_set_mass(s, &mp, SS_CONST_M6(ma), &err));
    snap(s, &b);
    double dp, dv;
    snap_diff(&a, &b, &dp, &dv);
    printf("mass push (large: mass x0.6, COM moved 12 cm, rotated tensor): hull moved %.2g m, velocity jump %.2g m/s\n", dp, dv);
    SS_CHECK_NEAR("large push: hull geometry (m)", 0.0, dp, 1e-9);
    SS_CHECK_NEAR("large push: hull-point velocities (m/s)", 0.0, dv, 1e-9);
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
    ssMassProps bad = mp;
    bad.inertia[0][1] = bad.inertia[1][0] = 200.0;
    snap(s, &a);
    SS_CHECK_EQ_INT("non-positive-definite tensor rejected", SS_ERR_INVALID, ss_bullet_sub_set_mass(s, &bad, SS_CONST_M6(ma), &err));
    bad = mp;
    bad.mass = NAN;
    SS_CHECK_EQ_INT("NaN mass rejected", SS_ERR_INVALID, ss_bullet_sub_set_mass(s, &bad, SS_CONST_M6(ma), &err));
    snap(s, &b);
    snap_diff(&a, &b, &dp, &dv);
    SS_CHECK_NEAR("rejected pushes leave the body alone", 0.0, dp + dv, 0.0);
    double xb[SS_MAX_STATE];
    ss_bullet_sub_state(s, xb, &err);
    xb[3] = xb[4] = xb[5] = xb[6] = 0.0;
    SS_CHECK_EQ_INT("zero quaternion rejected", SS_ERR_INVALID, ss_bullet_sub_set_state(s, xb, &err));
    ss_bullet_sub_destroy(s);
    ssBulletDef bd = def;
    bd.convex_sides = 3;
    SS_CHECK("convex_sides 3 rejected", ss_bullet_sub_create(ss_bullet_world_handle(w), m, &bd, &err) == NULL && strcmp(err.field, "bullet.convex_sides") == 0);
    bd = def;
    bd.frame.up_axis = 5;
    SS_CHECK("up_axis 5 rejected", ss_bullet_sub_create(ss_bullet_world_handle(w), m, &bd, &err) == NULL && strcmp(err.field, "frame.up_axis") == 0);
    SS_CHECK("NULL world rejected", ss_bullet_sub_create(NULL, m, &def, &err) == NULL);
    bd = def;
    bd.hull_shape = SS_BULLET_HULL_CAPSULE;
    s = ss_bullet_sub_create(ss_bullet_world_handle(w), m, &bd, &err);
    SS_CHECK("capsule hull", s != NULL);
    ss_bullet_sub_destroy(s);
    ss_bullet_world_destroy(w);
    ss_model_destroy(m);
}

/* ---- (d) tumbling with a full tensor -------------------------------------------------------- */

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
    double R[3][3], D[3] = {25.0, 300.0, 310.0}, q[4];
    ss_quat_from_euler((const double[3]){25 * DEG, 12 * DEG, -20 * DEG}, q);
    ss_quat_to_matrix(q, R);
    for (int i = 0; i < 3; i++)
        for (int j = 0; j < 3; j++) {
            double v = 0;
            for (int k = 0; k < 3; k++) v += R[i][k] * D[k] * R[j][k];
            sc.boat.dry.inertia[i][j] = (products || i == j) ? v : 0.0;
        }
    sc.init.position[2] = -200.0; /* in the air: torque-free free fall */
    const double nu[6] = {1.0, 0.0, 0.0, 1.0, 0.2, -0.25};
    memcpy(sc.init.nu, nu, sizeof nu);
    sc.run.stop_on_surface = 0;
    return sc;
}

typedef struct Hist {
    int n;
    double *x;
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

static Hist hist_bullet(const ssModel *m, double T, int sub, const ssBulletDef *def, double *vmax, int *finite)
{
    int n = (int)llround(T / 1e-3) + 1;
    Hist h = {n, calloc((size_t)n * 13, sizeof(double))};
    ssBulletWorld *w = world_create();
    ssBulletSub *s = sub_or_die(w, m, def);
    ssError err = {0};
    double x[SS_MAX_STATE];
    if (vmax) *vmax = 0;
    if (finite) *finite = 1;
    for (int k = 0; k < n; k++) {
        if (ss_bullet_sub_state(s, x, &err) != SS_OK || ss_bullet_sub_error(s, &err) != SS_OK) {
            if (finite) *finite = 0;
            break;
        }
        memcpy(h.x + 13 * k, x, 13 * sizeof(double));
        if (vmax)
            for (int j = 7; j < 13; j++) *vmax = fmax(*vmax, fabs(x[j]));
        if (k < n - 1) frame(w, 1e-3, sub);
    }
    ss_bullet_sub_destroy(s);
    ss_bullet_world_destroy(w);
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
    ssBulletDef def = ss_bullet_default_def();
    def.hull_shape = SS_BULLET_HULL_NONE;
    Hist ref = hist_ref(m, T), refd = hist_ref(md, T);
    Hist b1 = hist_bullet(m, T, 1, &def, NULL, NULL), b2 = hist_bullet(m, T, 2, &def, NULL, NULL);
    double a_d, r_d, p_d, a1, r1, p1, a2, r2, p2;
    hist_diff(&ref, &refd, &a_d, &r_d, &p_d);
    hist_diff(&ref, &b1, &a1, &r1, &p1);
    hist_diff(&ref, &b2, &a2, &r2, &p2);
    printf("tumbling (5 s in the air, full tensor): Bullet vs reference: attitude %.3e rad, rate %.3e rad/s, position %.3e m at 1 ms; "
           "%.3e rad, %.3e rad/s at 0.5 ms (order %.2f)\n", a1, r1, p1, a2, r2, log2(a1 / a2));
    printf("tumbling: dropping the products of inertia changes the reference by %.3f rad, %.3f rad/s (%.0fx the Bullet error)\n",
           a_d, r_d, a_d / a1);
    SS_CHECK_NEAR("tumbling: attitude vs reference at 1 ms (rad)", 0.0, a1, 0.05);
    SS_CHECK_NEAR("tumbling: body rates vs reference at 1 ms (rad/s)", 0.0, r1, 0.05);
    SS_CHECK_NEAR("tumbling: free fall vs reference = g T dt / 2 (m)", 9.81 * T * 0.5e-3, p1, 2e-3);
    SS_CHECK("tumbling: the products of inertia matter 20x more than the Bullet error", a_d > 20.0 * a1);
    SS_CHECK_NEAR("tumbling: first order (attitude error halves with dt)", 1.0, log2(a1 / a2), 0.35);
    free(ref.x); free(refd.x); free(b1.x); free(b2.x);
    ss_model_destroy(m);
    ss_model_destroy(md);
}

/* ---- (e) added-mass stability --------------------------------------------------------------- */

static void test_added_mass(void)
{
    const double ratios[2] = {5.0, 30.0};
    for (int k = 0; k < 2; k++) {
        ssScenario sc = ss_default_scenario();
        sc.boat.propeller.enabled = 0;
        const double nu[6] = {0.05, 0.03, 0.0, 0.02, 0.01, -0.01};
        memcpy(sc.init.nu, nu, sizeof nu);
        sc.boat.hydro.added_mass[1] = ratios[k] * 570.0;
        sc.boat.hydro.added_mass[2] = ratios[k] * 570.0;
        sc.run.stop_on_surface = 0;
        ssModel *m = model_or_die(&sc);
        const double T = ss_test_quick() ? 6.0 : 10.0; /* quick: the suite under valgrind */
        Hist ref = hist_ref(m, T);
        double rise = ref.x[2] - ref.x[13 * (ref.n - 1) + 2];
        ssBulletDef def = ss_bullet_default_def();
        def.hull_shape = SS_BULLET_HULL_NONE;
        ssBulletWorld *w = world_create();
        ssBulletSub *s = sub_or_die(w, m, &def);
        ssBulletStats st;
        ss_bullet_sub_stats(s, &st);
        ssBulletApplied ap;
        ss_bullet_sub_applied(s, &ap);
        ss_bullet_sub_destroy(s);
        double v1, v2, a, r, dz1, dz2;
        int f1, f2;
        Hist h1 = hist_bullet(m, T, 1, &def, &v1, &f1), h2 = hist_bullet(m, T, 2, &def, &v2, &f2);
        hist_diff(&ref, &h1, &a, &r, &dz1);
        hist_diff(&ref, &h2, &a, &r, &dz2);
        printf("added mass A/m = %2.0f: engine mass %.0f kg = %.3f x (m %.0f + alpha %.0f); start-up rho %.3f (plain split %.3f); "
               "10 s: max |nu| %.3f, rise %.3f m, position diff %.2e m at 1 ms, %.2e m at 0.5 ms\n",
               ratios[k], ap.split.engine_mass, st.added_mass_scale, ap.mass.mass, ap.split.alpha, st.spectral_radius_start,
               st.spectral_radius_unbalanced, v1, rise, dz1, dz2);
        SS_CHECK("added mass: the run stays finite", f1 && f2);
        SS_CHECK("added mass: start-up rho < 1", st.spectral_radius_start < 1.0);
        SS_CHECK("added mass: velocities stay bounded (< 2 m/s, 2 rad/s)", v1 < 2.0 && v2 < 2.0);
        SS_CHECK("added mass: the boat rises", rise > 0.5);
        SS_CHECK_NEAR("added mass: follows the reference within 3 % of the rise at 1 ms (m)", 0.0, dz1, 0.03 * rise);
        SS_CHECK_NEAR("added mass: first-order convergence (1 -> 0.5 ms)", 1.0, log2(dz1 / dz2), 0.35);
        /* the classic explicit scheme is refused by the start-up check */
        ssBulletDef de = def;
        de.balance_added_mass = 0;
        de.added_mass = SS_ADDED_MASS_EXPLICIT;
        ssError err = {0};
        s = ss_bullet_sub_create(ss_bullet_world_handle(w), m, &de, &err);
        SS_CHECK("explicit scheme refused at start-up", s == NULL && err.status == SS_ERR_NUMERIC);
        ss_bullet_sub_destroy(s);
        ss_bullet_world_destroy(w);
        free(ref.x); free(h1.x); free(h2.x);
        ss_model_destroy(m);
    }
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
    ss_bullet_world_add_static_plane(w, up, -(keel + 0.01)); /* seabed 1 cm under the keel */
    ssBulletDef def = ss_bullet_default_def();
    ssBulletSub *s = sub_or_die(w, m, &def);
    ssError err = {0};
    double x[SS_MAX_STATE], z_rest = 0, vz_rest = 0, t_lift = -1, t_move = -1, z_end, low_rest = 0;
    const ssHullDef *hd = ss_hull_def(ss_model_hull(m));
    ssBulletContacts c_rest;
    ssLoads L_rest;
    ssBulletApplied ap;
    int asleep_ever = 0;
    for (int k = 0; k <= 20000; k++) {
        ss_bullet_sub_state(s, x, &err);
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
            ss_bullet_sub_loads(s, &L_rest, &err);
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

/* ---- frames: a y-up world with the sea at y = 2 and an NED-like z-down world ------------- */

static void test_frames(void)
{
    ssScenario sc = ss_default_scenario();
    ssModel *m = model_or_die(&sc);
    int n_surf;
    double peak;
    Track ref = run_reference(m, 3001, &n_surf, &peak);
    ssBulletDef dz = ss_bullet_default_def();
    dz.hull_shape = SS_BULLET_HULL_NONE; /* the test worlds' gravity is along z */
    ssBulletDef dy = dz, dd = dz;
    dy.frame.up_axis = 1;
    dy.frame.up_sign = 1;
    dy.frame.sea_level = 2.0;
    dd.frame.up_sign = -1;
    BtRun rz = run_bullet(m, 1, &dz, &ref, 0), ry = run_bullet(m, 1, &dy, &ref, 0), rd = run_bullet(m, 1, &dd, &ref, 0);
    printf("frames: first 3 s, depth diff to the reference: z-up %.3e, y-up %.3e, z-down %.3e m\n", rz.dz, ry.dz, rd.dz);
    SS_CHECK_NEAR("y-up world = z-up world (depth diff to reference, m)", rz.dz, ry.dz, 1e-9);
    SS_CHECK_NEAR("z-down world = z-up world (depth diff to reference, m)", rz.dz, rd.dz, 1e-9);
    SS_CHECK_NEAR("y-up world = z-up world (pitch diff to reference, rad)", rz.dpitch, ry.dpitch, 1e-9);
    free(ref.z);
    free(ref.pitch);
    ss_model_destroy(m);
}

/* ---- long run: 10 simulated minutes stay finite --------------------------------------------- */

static void test_long(void)
{
    ssScenario sc = ss_default_scenario();
    ssModel *m = model_or_die(&sc);
    ssBulletWorld *w = world_create();
    ssBulletDef def = ss_bullet_default_def();
    ssBulletSub *s = sub_or_die(w, m, &def);
    ssError err = {0};
    double x[SS_MAX_STATE], t0 = now_s(), vmax = 0;
    int ok = 1;
    for (long i = 0; i < 600000 && ok; i++) {
        frame(w, 1e-3, 1);
        if (i % 1000 == 0) {
            ok = ss_bullet_sub_error(s, &err) == SS_OK && ss_bullet_sub_state(s, x, &err) == SS_OK;
            for (int j = 7; j < 13; j++) vmax = fmax(vmax, fabs(x[j]));
        }
    }
    ss_bullet_sub_state(s, x, &err);
    double rpy[3];
    ss_quat_to_euler(x + 3, rpy);
    printf("long run: 600 s at 1 ms in %.1f s wall: finite %d, final depth %.3f m, roll %.1f deg, pitch %.1f deg, max |nu| %.3f\n",
           now_s() - t0, ok, x[2], rpy[0] / DEG, rpy[1] / DEG, vmax);
    SS_CHECK("10-minute run stays finite", ok && isfinite(x[2]));
    SS_CHECK("10-minute run stays bounded", vmax < 5.0);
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

static void test_dispatch_and_runner(void)
{
    ssScenario sc = ss_default_scenario();
    ssModel *m = model_or_die(&sc);
    ssError err = {0};
    ssBulletWorld *w = world_create();
    double acc[2] = {0, 0};
    SS_CHECK_EQ_INT("user pre-tick refused without a sub", SS_ERR_INVALID, ss_bullet_set_user_pretick(ss_bullet_world_handle(w), count_cb, acc, &err));
    ssBulletDef def = ss_bullet_default_def();
    ssBulletSub *s = sub_or_die(w, m, &def);
    ssBulletSub *s2 = sub_or_die(w, m, &def); /* two subs share the dispatcher */
    SS_CHECK_EQ_INT("user pre-tick set", SS_OK, ss_bullet_set_user_pretick(ss_bullet_world_handle(w), count_cb, acc, &err));
    void *r = ss_bullet_runner_create(m, &err);
    SS_CHECK("runner create", r != NULL);
    int ok = 1;
    for (int k = 0; k < 3000; k++) {
        frame(w, 1e-3, 4);
        ok &= ss_bullet_runner_step(r, 1e-3, &err) == SS_OK;
    }
    ss_bullet_sub_destroy(s2);
    for (int k = 0; k < 3000; k++) frame(w, 1e-3, 4);
    double x[SS_MAX_STATE];
    ss_bullet_sub_state(s, x, &err);
    printf("dispatch: user pre-tick ran %.0f times over %.4f s (expected 24000, 6 s); second sub removed mid-run\n", acc[0], acc[1]);
    SS_CHECK_NEAR("user pre-tick runs every substep", 24000.0, acc[0], 0.0);
    SS_CHECK_NEAR("the sub's clock", 6.0, ss_bullet_sub_time(s), 1e-9);
    SS_CHECK("runner steps", ok);
    const double *xr = ss_bullet_runner_state(r);
    ssLoads L;
    SS_CHECK_EQ_INT("runner loads", SS_OK, ss_bullet_runner_loads(r, &L, &err));
    printf("runner: 3 s: t = %.3f s, depth %.4f m, water %.2f kg\n", ss_bullet_runner_time(r), xr[2], L.water[0].mass + L.water[1].mass);
    SS_CHECK_NEAR("runner time", 3.0, ss_bullet_runner_time(r), 1e-9);
    SS_CHECK_NEAR("runner loads at t = 3 s: tank 1 at 1/4 (kg)", 0.25 * 24.5, L.water[0].mass, 0.3);
    ss_bullet_runner_destroy(r);
    ss_bullet_sub_destroy(s);
    ss_bullet_world_destroy(w);
    ss_model_destroy(m);
}

int main(int argc, char **argv)
{
    const char *only = argc > 1 ? argv[1] : "";
    if (!strcmp(only, "long")) {
        test_long();
        return ss_test_finish("bullet");
    }
    if (!*only || !strcmp(only, "frames")) test_frames();
    if (!*only || !strcmp(only, "agreement")) test_agreement();
    if (!*only || !strcmp(only, "push")) test_mass_push();
    if (!*only || !strcmp(only, "tumbling")) test_tumbling();
    if (!*only || !strcmp(only, "addedmass")) test_added_mass();
    if (!*only || !strcmp(only, "seabed")) test_seabed_liftoff();
    if (!*only || !strcmp(only, "dispatch")) test_dispatch_and_runner();
    return ss_test_finish("bullet");
}
