/* The free-motion tests shared by the engine adapters (tests/engine_motion.h). Numbers printed;
 * the bars are issue 4's and 5's. */
#define _POSIX_C_SOURCE 200809L
#include "engine_motion.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "ss_test.h"

int ss_test_failures = 0, ss_test_checks = 0; /* the program's (SS_TEST_SHARED_COUNTERS) */

#define PI 3.14159265358979323846
#define DEG (PI / 180.0)

static double now_s(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

void motion_large_push(const ssMassProps *cur, const ssLoads *L, ssMassProps *mp, double ma[6][6])
{
    *mp = *cur;
    mp->mass *= 0.6;
    mp->com[0] += 0.10;
    mp->com[1] -= 0.03;
    mp->com[2] += 0.06;
    double Rq[3][3], D[3] = {30.0, 250.0, 260.0};
    ss_quat_to_matrix((const double[4]){0.9, 0.3, -0.2, 0.25}, Rq);
    for (int i = 0; i < 3; i++)
        for (int j = 0; j < 3; j++) {
            double v = 0;
            for (int k = 0; k < 3; k++) v += Rq[i][k] * D[k] * Rq[j][k];
            mp->inertia[i][j] = v;
        }
    memcpy(ma, L->ma, sizeof(double) * 36);
    for (int i = 0; i < 6; i++) ma[i][i] *= 1.3;
}

/* one sub of an engine in its own world (MotionEngine) */
typedef struct MotionSub {
    const MotionEngine *e;
    void *world, *sub;
} MotionSub;

static MotionSub *sub_create(const MotionEngine *e, const ssModel *m, const MotionOpts *o, ssError *err)
{
    ssAdapterSettings a = ss_default_adapter_settings();
    if (o->predicted) a.accel = SS_ADAPTER_ACCEL_PREDICTED;
    if (o->no_shape) a.hull_shape = SS_HULL_COLLISION_NONE;
    MotionSub *h = calloc(1, sizeof *h);
    if (!h) return NULL;
    h->e = e;
    h->world = e->world_create(&o->frame);
    h->sub = e->sub_create(h->world, m, &o->frame, &a, err);
    if (!h->sub) {
        e->world_destroy(h->world);
        free(h);
        return NULL;
    }
    return h;
}

static void sub_destroy(MotionSub *h)
{
    h->e->sub_destroy(h->sub);
    h->e->world_destroy(h->world);
    free(h);
}

static ssStatus sub_frame(MotionSub *h, double dt, int n, ssError *err) { return h->e->frame(h->world, h->sub, dt, n, err); }

/* the sub's state (sim.h's vector) and its MotionStats, from the engine's adapter core */
static ssStatus sub_state(const MotionSub *h, double x[SS_MAX_STATE], ssError *err)
{
    return ss_adapter_core_state(h->e->core(h->sub), x, err);
}

static void sub_stats(const MotionSub *h, MotionStats *o)
{
    const ssAdapterCore *c = h->e->core(h->sub);
    ssAdapterStats st;
    ss_adapter_core_stats(c, &st);
    o->steps = st.steps;
    o->rho_start = st.spectral_radius_start;
    o->rho_unbalanced = st.spectral_radius_unbalanced;
    o->scale = st.added_mass_scale;
    o->rho_max = st.spectral_radius_max;
    o->rho_exceeded = st.spectral_radius_exceeded;
    o->com_shift_max = st.com_shift_max;
    o->axes_turn_max = h->e->has_axes ? st.axes_turn_max : (double)NAN;
    o->adapter_time = st.adapter_time;
    o->model_time = st.model_time;
    o->engine_mass = c->em->split.engine_mass;
    o->alpha = c->em->split.alpha;
    o->mass = c->em->mass.mass;
}

void motion_lively_state(double x[SS_MAX_STATE])
{
    const double nu[6] = {1.0, 0.2, -0.3, 0.3, -0.2, 0.4};
    for (int i = 0; i < 6; i++) x[7 + i] = nu[i];
    double q[4];
    ss_quat_from_euler((const double[3]){10 * DEG, -15 * DEG, 30 * DEG}, q);
    for (int i = 0; i < 4; i++) x[3 + i] = q[i];
}

const double motion_hull_points[MOTION_HULL_POINTS][3] = {{1.755, 0, 0}, {-1.755, 0, 0}, {0.6, 0, 0.57}, {0.0, 0.1, -0.24}};

void motion_points_diff(const MotionPoints *a, const MotionPoints *b, double *dpos, double *dvel)
{
    for (int k = 0; k < MOTION_HULL_POINTS; k++)
        for (int i = 0; i < 3; i++) {
            *dpos = fmax(*dpos, fabs(a->pos[k][i] - b->pos[k][i]));
            *dvel = fmax(*dvel, fabs(a->vel[k][i] - b->vel[k][i]));
        }
}

ssStatus motion_probe_push(const MotionProbe *p, const ssMassProps *mp, const double ma[6][6], double *dpos,
                           double *dvel, ssError *err)
{
    p->snap(p->sub, p->a);
    const ssStatus st = ss_adapter_core_set_mass(p->e->core(p->sub), mp, ma, err);
    p->snap(p->sub, p->b);
    p->diff(p->a, p->b, dpos, dvel);
    return st;
}

void motion_push_run_checks(const char *what, double com_shift_max, double worst_pos, double worst_vel)
{
    char name[96];
    SS_CHECK("the blow moves the COM", com_shift_max > 1e-6);
    snprintf(name, sizeof name, "hull geometry across %s (m)", what);
    SS_CHECK_NEAR(name, 0.0, worst_pos, MOTION_PUSH_POS_TOL);
    snprintf(name, sizeof name, "hull-point velocities across %s (m/s)", what);
    SS_CHECK_NEAR(name, 0.0, worst_vel, MOTION_PUSH_VEL_TOL);
}

void motion_push_large(const MotionProbe *p, double vel_tol, ssMassProps *mp, double ma[6][6])
{
    ssError err = {0};
    ssLoads L;
    SS_CHECK_EQ_INT("loads before the large push", SS_OK, ss_adapter_core_loads(p->e->core(p->sub), &L, &err));
    motion_large_push(&p->e->core(p->sub)->em->mass, &L, mp, ma);
    double dp, dv;
    SS_CHECK_EQ_INT("large push", SS_OK, motion_probe_push(p, mp, SS_CONST_M6(ma), &dp, &dv, &err));
    printf("mass push (large: mass x0.6, COM moved 12 cm, rotated tensor): hull moved %.2g m, velocity jump %.2g m/s\n", dp, dv);
    SS_CHECK_NEAR("large push: hull geometry (m)", 0.0, dp, 1e-9);
    SS_CHECK_NEAR("large push: hull-point velocities (m/s)", 0.0, dv, vel_tol);
}

double motion_push_invalid(const MotionProbe *p, const ssMassProps *mp, const double ma[6][6], ssError *first)
{
    ssMassProps bad = *mp;
    bad.inertia[0][1] = bad.inertia[1][0] = 200.0;
    p->snap(p->sub, p->a);
    SS_CHECK_EQ_INT("non-positive-definite tensor rejected", SS_ERR_INVALID, ss_adapter_core_set_mass(p->e->core(p->sub), &bad, ma, first));
    bad = *mp;
    bad.mass = NAN;
    ssError err = {0};
    SS_CHECK_EQ_INT("NaN mass rejected", SS_ERR_INVALID, ss_adapter_core_set_mass(p->e->core(p->sub), &bad, ma, &err));
    SS_CHECK("names boat.mass", strcmp(err.field, "boat.mass") == 0);
    p->snap(p->sub, p->b);
    double dp, dv;
    p->diff(p->a, p->b, &dp, &dv);
    return dp + dv;
}

MotionOpts motion_default_opts(void)
{
    MotionOpts o;
    memset(&o, 0, sizeof o);
    o.frame = ss_default_world_frame();
    return o;
}

void *motion_or_die(void *p, const char *what, const ssError *err)
{
    if (!p) {
        fprintf(stderr, "%s: %s%s%s\n", what, err->field, err->field[0] ? ": " : "", err->message);
        exit(1);
    }
    return p;
}

ssModel *motion_model_or_die(const ssScenario *sc)
{
    ssError err = {0};
    return motion_or_die(ss_model_create(sc, &err), "model", &err);
}

double motion_pitch_of(const double *x)
{
    double rpy[3];
    ss_quat_to_euler(x + 3, rpy);
    return rpy[1];
}

static MotionTrack track_alloc(int n)
{
    MotionTrack t = {n, calloc((size_t)n, sizeof(double)), calloc((size_t)n, sizeof(double))};
    if (!t.z || !t.pitch) {
        fprintf(stderr, "out of memory\n");
        exit(1);
    }
    return t;
}

void motion_track_free(MotionTrack *t)
{
    free(t->z);
    free(t->pitch);
    t->z = t->pitch = NULL;
}

MotionTrack motion_reference(const ssModel *m, int nmax, int *n_surf, double *peak_pitch)
{
    ssError err = {0};
    ssSim *s = ss_sim_create(m, &err);
    MotionTrack t = track_alloc(nmax);
    const double surf = ss_model_scenario(m)->run.surfaced_depth;
    *peak_pitch = 0.0;
    *n_surf = -1;
    int k;
    for (k = 0; k < nmax; k++) {
        const double *x = ss_sim_state(s);
        t.z[k] = x[2];
        t.pitch[k] = motion_pitch_of(x);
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

MotionRun motion_run(const MotionEngine *e, const ssModel *m, int sub, const MotionOpts *o,
                     const MotionTrack *ref, int keep)
{
    MotionRun r;
    memset(&r, 0, sizeof r);
    ssError err = {0};
    MotionSub *h = sub_create(e, m, o, &err);
    if (!h) {
        fprintf(stderr, "%s: create: %s\n", e->name, err.message);
        ss_test_failures++;
        return r;
    }
    if (keep) r.samples = track_alloc(ref->n);
    double x[SS_MAX_STATE];
    r.ok = 1;
    const double t0 = now_s();
    for (int k = 0; k < ref->n; k++) {
        if (sub_state(h, x, &err) != SS_OK) {
            fprintf(stderr, "%s run: %s\n", e->name, err.message);
            r.ok = 0;
            break;
        }
        const double p = motion_pitch_of(x);
        if (keep) {
            r.samples.z[k] = x[2];
            r.samples.pitch[k] = p;
        }
        r.dz = fmax(r.dz, fabs(x[2] - ref->z[k]));
        r.dpitch = fmax(r.dpitch, fabs(p - ref->pitch[k]));
        if (k == ref->n - 1) break;
        if (sub_frame(h, 1e-3, sub, &err) != SS_OK) {
            fprintf(stderr, "%s step: %s\n", e->name, err.message);
            r.ok = 0;
            break;
        }
    }
    r.wall = now_s() - t0;
    sub_stats(h, &r.stats);
    sub_destroy(h);
    SS_CHECK("engine run completed", r.ok);
    return r;
}

void motion_test_agreement(const MotionEngine *e)
{
    ssScenario sc = ss_default_scenario();
    ssModel *m = motion_model_or_die(&sc);
    int n_surf;
    double peak;
    const int quick = ss_test_quick(); /* the first 2 s only (the suite under valgrind) */
    MotionTrack ref = motion_reference(m, quick ? 2001 : 60001, &n_surf, &peak);
    if (!quick) SS_CHECK("reference surfaces", n_surf > 0);
    printf("agreement: reference (RK4, 1 ms) surfaces at t = %.3f s, peak |pitch| %.3f deg\n", n_surf * 1e-3, peak / DEG);
    const double tol_z = 0.01, tol_p = fmax(0.1 * DEG, 0.02 * peak);
    const MotionOpts def = motion_default_opts();
    MotionRun r[3];
    const int subs[3] = {1, 2, 4};
    for (int i = 0; i < 3; i++) {
        r[i] = motion_run(e, m, subs[i], &def, &ref, 0);
        const double n = (double)r[i].stats.steps;
        printf("agreement: %s dt = %.3g ms: max |depth diff| %.3e m, max |pitch diff| %.3e deg (%.3g %% of peak); "
               "%ld steps in %.3f s = %.1fx real time (per step: load path %.2f us, adapter %.2f us)\n",
               e->name, 1.0 / subs[i], r[i].dz, r[i].dpitch / DEG, 100.0 * r[i].dpitch / peak, r[i].stats.steps, r[i].wall,
               (n_surf * 1e-3) / r[i].wall, 1e6 * r[i].stats.model_time / n,
               1e6 * (r[i].stats.adapter_time - r[i].stats.model_time) / n);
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
    const MotionStats *st = &r[0].stats;
    printf("spectral radius: default boat rho(M_E^-1 M_res) = %.4f at start-up (plain split %.4f, balance scale %.4f), max %.4f "
           "during the rise; largest COM move %.3g mm per push\n", st->rho_start, st->rho_unbalanced, st->scale, st->rho_max,
           1e3 * st->com_shift_max);
    SS_CHECK("start-up spectral radius < 1", st->rho_start < 1.0 && st->rho_start > 0.0);
    SS_CHECK_EQ_INT("no periodic check at or above 1", 0, st->rho_exceeded);
    if (!isnan(st->axes_turn_max)) {
        printf("principal frame: largest turn %.3g mrad per push\n", 1e3 * st->axes_turn_max);
        SS_CHECK("principal frame turns continuously (< 0.05 rad per push)", st->axes_turn_max < 0.05);
    }
    /* the PREDICTED acceleration (free flight only): removes the lag */
    MotionOpts dp = def;
    dp.predicted = 1;
    MotionRun rp = motion_run(e, m, 1, &dp, &ref, 0);
    printf("agreement: %s dt = 1 ms with the predicted acceleration: depth %.3e m, pitch %.3e deg\n", e->name, rp.dz, rp.dpitch / DEG);
    SS_CHECK_NEAR("predicted-acceleration option: depth within 1 cm (m)", 0.0, rp.dz, tol_z);
    SS_CHECK_NEAR("predicted-acceleration option: pitch within tolerance (rad)", 0.0, rp.dpitch, tol_p);
    motion_track_free(&ref);
    ss_model_destroy(m);

    /* the pressure-driven blow from 25 m: the adapter integrates the gas states itself */
    ssScenario sp = ss_default_scenario();
    sp.blow_mode = SS_BLOW_PRESSURE;
    sp.init.position[2] = 25.0;
    ssModel *mp = motion_model_or_die(&sp);
    int np;
    double peakp;
    MotionTrack refp = motion_reference(mp, quick ? 2001 : 120001, &np, &peakp);
    if (!quick) SS_CHECK("pressure blow: reference surfaces", np > 0);
    MotionRun rpb = motion_run(e, mp, 1, &def, &refp, 0);
    printf("agreement: pressure blow from 25 m (surfaces at %.2f s, peak |pitch| %.2f deg): %s 1 ms depth %.3e m, pitch %.3e deg\n",
           np * 1e-3, peakp / DEG, e->name, rpb.dz, rpb.dpitch / DEG);
    SS_CHECK_NEAR("pressure blow: depth within 1 cm (m)", 0.0, rpb.dz, 0.01);
    SS_CHECK_NEAR("pressure blow: pitch within max(0.1 deg, 2 % of peak) (rad)", 0.0, rpb.dpitch, fmax(0.1 * DEG, 0.02 * peakp));
    motion_track_free(&refp);
    ss_model_destroy(mp);
}

void motion_test_frames(const MotionEngine *e)
{
    ssScenario sc = ss_default_scenario();
    ssModel *m = motion_model_or_die(&sc);
    int n_surf;
    double peak;
    MotionTrack ref = motion_reference(m, ss_test_quick() ? 1001 : 3001, &n_surf, &peak); /* quick: valgrind */
    MotionOpts dz = motion_default_opts();
    dz.no_shape = 1; /* the engines' test worlds have gravity along z: free motion only */
    MotionOpts dy = dz, dd = dz;
    dy.frame.up_axis = 1;
    dy.frame.up_sign = 1;
    dy.frame.sea_level = 2.0;
    dd.frame.up_sign = -1; /* an NED-like engine world */
    MotionRun rz = motion_run(e, m, 1, &dz, &ref, 0), ry = motion_run(e, m, 1, &dy, &ref, 0), rd = motion_run(e, m, 1, &dd, &ref, 0);
    printf("frames: %s, first %.0f s, depth diff to the reference: z-up %.3e, y-up %.3e, z-down %.3e m\n", e->name, 1e-3 * (ref.n - 1), rz.dz, ry.dz, rd.dz);
    SS_CHECK_NEAR("y-up world = z-up world (depth diff to reference, m)", rz.dz, ry.dz, 1e-9);
    SS_CHECK_NEAR("z-down world = z-up world (depth diff to reference, m)", rz.dz, rd.dz, 1e-9);
    SS_CHECK_NEAR("y-up world = z-up world (pitch diff to reference, rad)", rz.dpitch, ry.dpitch, 1e-9);
    motion_track_free(&ref);
    ss_model_destroy(m);
}

/* ---- tumbling with a full tensor ----------------------------------------------------------- */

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
    sc.init.position[2] = -200.0; /* in the air: no water loads, free fall, torque-free */
    const double nu[6] = {1.0, 0.0, 0.0, 1.0, 0.2, -0.25};
    memcpy(sc.init.nu, nu, sizeof nu);
    sc.run.stop_on_surface = 0;
    return sc;
}

/* full state histories, 1 ms samples */
typedef struct Hist {
    int n;
    double *x; /* n x 13 */
} Hist;

static Hist hist_alloc(double T)
{
    int n = (int)llround(T / 1e-3) + 1;
    Hist h = {n, calloc((size_t)n * 13, sizeof(double))};
    if (!h.x) {
        fprintf(stderr, "out of memory\n");
        exit(1);
    }
    return h;
}

static Hist hist_ref(const ssModel *m, double T)
{
    Hist h = hist_alloc(T);
    ssError err = {0};
    ssSim *s = ss_sim_create(m, &err);
    for (int k = 0; k < h.n; k++) {
        memcpy(h.x + 13 * k, ss_sim_state(s), 13 * sizeof(double));
        if (k < h.n - 1) ss_sim_step(s, 1e-3, &err);
    }
    ss_sim_destroy(s);
    return h;
}

/* the engine in 1 ms frames of `sub` substeps; *vmax the largest |nu| component, *finite */
static Hist hist_engine(const MotionEngine *e, const ssModel *m, double T, int sub, const MotionOpts *o, double *vmax,
                        int *finite, MotionStats *stats)
{
    Hist h = hist_alloc(T);
    ssError err = {0};
    MotionSub *s = sub_create(e, m, o, &err);
    *vmax = 0.0;
    *finite = s != NULL;
    if (!s) fprintf(stderr, "%s: create: %s\n", e->name, err.message);
    if (s && stats) sub_stats(s, stats);
    double x[SS_MAX_STATE];
    for (int k = 0; s && k < h.n; k++) {
        if (sub_state(s, x, &err) != SS_OK) {
            *finite = 0;
            break;
        }
        memcpy(h.x + 13 * k, x, 13 * sizeof(double));
        for (int j = 7; j < 13; j++) *vmax = fmax(*vmax, fabs(x[j]));
        if (k < h.n - 1 && sub_frame(s, 1e-3, sub, &err) != SS_OK) {
            *finite = 0;
            break;
        }
    }
    if (s) sub_destroy(s);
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

void motion_test_tumbling(const MotionEngine *e)
{
    const double T = ss_test_quick() ? 2.0 : 5.0; /* quick: the suite under valgrind */
    ssScenario sc = tumbling_scenario(1), sd = tumbling_scenario(0);
    ssModel *m = motion_model_or_die(&sc), *md = motion_model_or_die(&sd);
    MotionOpts o = motion_default_opts();
    o.no_shape = 1;
    double v;
    int f1, f2;
    Hist ref = hist_ref(m, T), refd = hist_ref(md, T);
    Hist b1 = hist_engine(e, m, T, 1, &o, &v, &f1, NULL), b2 = hist_engine(e, m, T, 2, &o, &v, &f2, NULL);
    double a_d, r_d, p_d, a1, r1, p1, a2, r2, p2;
    hist_diff(&ref, &refd, &a_d, &r_d, &p_d);
    hist_diff(&ref, &b1, &a1, &r1, &p1);
    hist_diff(&ref, &b2, &a2, &r2, &p2);
    printf("tumbling (5 s in the air, |w| = 1.05 rad/s, full tensor): %s vs reference: attitude %.3e rad, rate %.3e rad/s, "
           "position %.3e m at 1 ms; %.3e rad, %.3e rad/s at 0.5 ms (order %.2f)\n", e->name, a1, r1, p1, a2, r2, log2(a1 / a2));
    printf("tumbling: dropping the products of inertia changes the reference by %.3f rad, %.3f rad/s (%.0fx the %s error)\n",
           a_d, r_d, a_d / a1, e->name);
    SS_CHECK("tumbling: runs finite", f1 && f2);
    SS_CHECK_NEAR("tumbling: attitude vs reference at 1 ms (rad)", 0.0, a1, 0.05);
    SS_CHECK_NEAR("tumbling: body rates vs reference at 1 ms (rad/s)", 0.0, r1, 0.05);
    /* symplectic Euler under constant g: the position lags by g T dt / 2 = 2.45 cm after 5 s */
    SS_CHECK_NEAR("tumbling: free fall vs reference = g T dt / 2 (m)", 9.81 * T * 0.5e-3, p1, 2e-3);
    SS_CHECK("tumbling: the products of inertia matter 20x more than the engine's error", a_d > 20.0 * a1);
    SS_CHECK_NEAR("tumbling: first order (attitude error halves with dt)", 1.0, log2(a1 / a2), 0.35);
    free(ref.x);
    free(refd.x);
    free(b1.x);
    free(b2.x);
    ss_model_destroy(m);
    ss_model_destroy(md);
}

/* ---- added-mass stability -------------------------------------------------------------------- */

void motion_test_added_mass(const MotionEngine *e)
{
    const double ratios[2] = {5.0, 30.0};
    for (int k = 0; k < 2; k++) {
        ssScenario sc = ss_default_scenario();
        sc.boat.propeller.enabled = 0;
        const double nu[6] = {0.05, 0.03, 0.0, 0.02, 0.01, -0.01}; /* small disturbances */
        memcpy(sc.init.nu, nu, sizeof nu);
        sc.boat.hydro.added_mass[1] = ratios[k] * 570.0; /* ~ the displaced mass, kg */
        sc.boat.hydro.added_mass[2] = ratios[k] * 570.0;
        sc.run.stop_on_surface = 0;
        ssModel *m = motion_model_or_die(&sc);
        const double T = ss_test_quick() ? 6.0 : 10.0; /* quick: the suite under valgrind */
        Hist ref = hist_ref(m, T);
        double rise = ref.x[2] - ref.x[13 * (ref.n - 1) + 2];
        MotionOpts o = motion_default_opts(); /* the balanced split */
        o.no_shape = 1;
        double v1, v2, a, r, dz1, dz2;
        int f1, f2;
        MotionStats st;
        memset(&st, 0, sizeof st);
        Hist h1 = hist_engine(e, m, T, 1, &o, &v1, &f1, &st), h2 = hist_engine(e, m, T, 2, &o, &v2, &f2, NULL);
        hist_diff(&ref, &h1, &a, &r, &dz1);
        hist_diff(&ref, &h2, &a, &r, &dz2);
        printf("added mass A/m = %2.0f: %s engine mass %.0f kg = %.3f x (m %.0f + alpha %.0f); start-up rho %.3f (plain split "
               "%.3f); 10 s: max |nu| %.3f, rise %.3f m, position diff %.2e m at 1 ms, %.2e m at 0.5 ms\n",
               ratios[k], e->name, st.engine_mass, st.scale, st.mass, st.alpha, st.rho_start, st.rho_unbalanced, v1, rise, dz1, dz2);
        SS_CHECK("added mass: the run stays finite", f1 && f2);
        SS_CHECK("added mass: start-up rho < 1", st.rho_start < 1.0);
        SS_CHECK("added mass: velocities stay bounded (< 2 m/s, 2 rad/s)", v1 < 2.0 && v2 < 2.0);
        SS_CHECK("added mass: the boat rises", rise > 0.5);
        SS_CHECK_NEAR("added mass: follows the reference within 3 % of the rise at 1 ms (m)", 0.0, dz1, 0.03 * rise);
        SS_CHECK_NEAR("added mass: first-order convergence (1 -> 0.5 ms)", 1.0, log2(dz1 / dz2), 0.35);
        if (e->added_mass_extra) e->added_mass_extra(m, ratios[k]);
        free(ref.x);
        free(h1.x);
        free(h2.x);
        ss_model_destroy(m);
    }
}

/* ---- long run: 10 simulated minutes stay finite ------------------------------------------------ */

void motion_test_long(const MotionEngine *e)
{
    ssScenario sc = ss_default_scenario();
    ssModel *m = motion_model_or_die(&sc);
    MotionOpts o = motion_default_opts();
    ssError err = {0};
    MotionSub *s = sub_create(e, m, &o, &err);
    SS_CHECK("long run: create", s != NULL);
    if (!s) {
        ss_model_destroy(m);
        return;
    }
    double x[SS_MAX_STATE] = {0}, t0 = now_s(), vmax = 0;
    int ok = 1;
    for (long i = 0; i < 600000 && ok; i++) {
        if (sub_frame(s, 1e-3, 1, &err) != SS_OK) {
            fprintf(stderr, "long run, step %ld: %s\n", i, err.message);
            ok = 0;
            break;
        }
        if (i % 1000 == 0) {
            ok = sub_state(s, x, &err) == SS_OK;
            for (int j = 7; j < 13; j++) vmax = fmax(vmax, fabs(x[j]));
        }
    }
    sub_state(s, x, &err);
    double rpy[3];
    ss_quat_to_euler(x + 3, rpy);
    printf("long run: %s, 600 s at 1 ms in %.1f s wall: finite %d, final depth %.3f m, roll %.1f deg, pitch %.1f deg, max |nu| %.3f\n",
           e->name, now_s() - t0, ok, x[2], rpy[0] / DEG, rpy[1] / DEG, vmax);
    SS_CHECK("10-minute run stays finite", ok && isfinite(x[2]));
    SS_CHECK("10-minute run stays bounded", vmax < 5.0);
    sub_destroy(s);
    ss_model_destroy(m);
}

void motion_run_cases(const MotionEngine *e, const char *only, const MotionCase *own, int n_own)
{
    if (!strcmp(only, "long")) {
        motion_test_long(e);
        return;
    }
    static const struct {
        const char *name;
        void (*run)(const MotionEngine *e);
    } shared[] = {{"agreement", motion_test_agreement}, {"frames", motion_test_frames},
                  {"tumbling", motion_test_tumbling}, {"addedmass", motion_test_added_mass}};
    for (size_t i = 0; i < sizeof shared / sizeof shared[0]; i++)
        if (!*only || !strcmp(only, shared[i].name)) shared[i].run(e);
    for (int i = 0; i < n_own; i++)
        if (!*only || !strcmp(only, own[i].name)) own[i].run();
}

