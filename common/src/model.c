/* The submarine model: built once from a scenario; THE load path (ss_model_loads) shared by the
 * reference integrator and the engine adapters; the state derivative for the reference
 * integrators. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "error_internal.h"
#include "ss_math.h"
#include "subsim/profile.h"
#include "subsim/sim.h"

#define SS_CM6(m) ((const double(*)[6])(m))

struct ssModel {
    ssScenario sc;
    ssTank *tanks[SS_MAX_TANKS];
    ssHull *hull;
    ssHydro hydro;
    double hull_volume;
    double hull_cb[3];
    double tank_R[SS_MAX_TANKS][3][3];   /* tank axes -> body */
    double tank_cap[SS_MAX_TANKS];       /* m^3 */
    double tank_m0[SS_MAX_TANKS];        /* initial water mass, kg */
    ssMassProps water_full[SS_MAX_TANKS];/* body frame, the initial (t = 0) water: condition 1 */
    ssMassProps dry;                     /* the dry boat actually used (after the trim) */
    double thrust_ff;                    /* feed-forward thrust at the target speed, N */
    int nstate;
    ssProfile *profile;                  /* sampled timing of the load path (NULL: off) */
};

void ss_model_set_profile(ssModel *m, ssProfile *p) { if (m) m->profile = p; }


const ssScenario *ss_model_scenario(const ssModel *m) { return m ? &m->sc : NULL; }
const ssTank *ss_model_tank(const ssModel *m, int i) { return (m && i >= 0 && i < m->sc.boat.n_tanks) ? m->tanks[i] : NULL; }
const ssHull *ss_model_hull(const ssModel *m) { return m ? m->hull : NULL; }
const ssHydro *ss_model_hydro(const ssModel *m) { return m ? &m->hydro : NULL; }
int ss_model_state_size(const ssModel *m) { return m ? m->nstate : 0; }

void ss_model_destroy(ssModel *m)
{
    if (!m) return;
    for (int i = 0; i < SS_MAX_TANKS; i++) ss_tank_destroy(m->tanks[i]);
    ss_hull_destroy(m->hull);
    free(m);
}

/* Water of tank k at volume V under body gravity direction down_b: tank-axes props and body. */
static ssStatus tank_water(const ssModel *m, ssTankCache *cache, int k, double V,
                           const double down_b[3], ssWaterProps *wt, ssMassProps *wb, ssError *err)
{
    double n_t[3];
    ss_m3_tmulv(SS_CM3(m->tank_R[k]), down_b, n_t);
    V = fmin(fmax(V, 0.0), m->tank_cap[k]);
    ssStatus st = ss_tank_evaluate(m->tanks[k], cache, V, n_t, wt, err);
    if (st != SS_OK) return st;
    ss_water_to_body(wt, SS_CM3(m->tank_R[k]), m->sc.boat.tanks[k].position, wb);
    return SS_OK;
}

/* The dry boat from the trim: neutral (or the given net buoyancy) and CG below CB by bg with
 * the initial water; inertia from the radii of gyration of the whole boat. */
static ssStatus trim_dry(ssModel *m, ssError *err)
{
    const ssScenario *sc = &m->sc;
    const ssTrimDef *t = &sc->boat.trim;
    const double rho = sc->env.water_density, g = sc->env.gravity;
    double M = (rho * m->hull_volume * g - t->net_buoyancy) / g;   /* total mass, kg */
    double mw = 0.0, sw[3] = {0, 0, 0};
    for (int k = 0; k < sc->boat.n_tanks; k++) {
        mw += m->water_full[k].mass;
        for (int i = 0; i < 3; i++) sw[i] += m->water_full[k].mass * m->water_full[k].com[i];
    }
    double md = M - mw;
    if (!(md > 0.0)) {
        char msg[200];
        snprintf(msg, sizeof msg, "the tank water (%.3f kg) is at least the boat's total mass %.3f kg (from the hull's displacement and boat.trim.net_buoyancy)", mw, M);
        return ss_error_set(err, SS_ERR_INVALID, "boat.trim.net_buoyancy", "%s", msg);
    }
    double G[3] = {m->hull_cb[0], m->hull_cb[1], m->hull_cb[2] + t->bg};
    m->dry.mass = md;
    for (int i = 0; i < 3; i++) m->dry.com[i] = (M * G[i] - sw[i]) / md;
    /* total inertia about G (diagonal from the radii), minus the water about G, moved to the
     * dry CG */
    double Itot[3][3] = {{0}};
    for (int i = 0; i < 3; i++) Itot[i][i] = M * t->gyradius[i] * t->gyradius[i];
    for (int k = 0; k < sc->boat.n_tanks; k++) {
        double Iw[3][3];
        ss_massprops_inertia_about(&m->water_full[k], G, Iw);
        for (int i = 0; i < 3; i++) for (int j = 0; j < 3; j++) Itot[i][j] -= Iw[i][j];
    }
    /* dry about G -> about the dry CG: I_G = I_cg + md[(d.d)1 - d d^T] */
    double d[3] = {m->dry.com[0] - G[0], m->dry.com[1] - G[1], m->dry.com[2] - G[2]};
    double dd = ss_v3_dot(d, d);
    for (int i = 0; i < 3; i++)
        for (int j = 0; j < 3; j++)
            m->dry.inertia[i][j] = Itot[i][j] - md * ((i == j ? dd : 0.0) - d[i] * d[j]);
    double I0 = m->dry.inertia[0][0], I1 = m->dry.inertia[1][1], I2 = m->dry.inertia[2][2];
    if (!(I0 > 0 && I1 > 0 && I2 > 0 && I0 + I1 >= I2 && I1 + I2 >= I0 && I0 + I2 >= I1)) {
        char msg[220];
        snprintf(msg, sizeof msg, "boat.trim.gyradius: radii (%.3f, %.3f, %.3f) m leave the dry boat a non-physical inertia (%.3g, %.3g, %.3g) kg m^2",
                 t->gyradius[0], t->gyradius[1], t->gyradius[2], I0, I1, I2);
        return ss_error_set(err, SS_ERR_INVALID, "boat.trim.gyradius", "%s", msg);
    }
    return SS_OK;
}

ssModel *ss_model_create(const ssScenario *sc, ssError *err) { return ss_model_create_with(sc, NULL, err); }

ssModel *ss_model_create_with(const ssScenario *sc, const ssBuildOptions *opt, ssError *err)
{
    if (!sc) {
        ss_error_set(err, SS_ERR_INVALID, "scenario", "%s", "no scenario (NULL)");
        return NULL;
    }
    if (ss_scenario_validate(sc, err) != SS_OK) return NULL;
    ssModel *m = calloc(1, sizeof *m);
    if (!m) {
        ss_error_set(err, SS_ERR_NOMEM, "model", "%s", "out of memory allocating the model");
        return NULL;
    }
    m->sc = *sc;
    const double rho = sc->env.water_density;
    m->hull = ss_hull_create_with(&sc->boat.hull, opt, err);
    if (!m->hull) {
        ss_error_reroot(err, "hull.", "boat.hull.");
        ss_error_reroot(err, "grid", "boat.hull.grid");
        goto fail;
    }
    m->hull_volume = ss_hull_volume(m->hull, m->hull_cb);
    ssHydroDef hd = sc->boat.hydro;
    hd.kinematic_viscosity = sc->env.kinematic_viscosity; /* one viscosity: the environment's */
    if (ss_hydro_build(&hd, &sc->boat.hull, rho, &m->hydro, err) != SS_OK) {
        ss_error_reroot(err, "hull.", "boat.hull.");
        ss_error_reroot(err, "hydro.", "boat.hydro.");
        goto fail;
    }
    double down_b[3] = {0, 0, 1};
    for (int k = 0; k < sc->boat.n_tanks; k++) {
        const ssTankPlacement *tp = &sc->boat.tanks[k];
        ssTankDef td = tp->tank;
        td.density = rho;
        char part[48];
        snprintf(part, sizeof part, "boat.tanks[%d].tank.grid", k);
        m->tanks[k] = ss_tank_create_with(&td, opt, part, err);
        if (!m->tanks[k] && err && err->status == SS_ERR_CANCELLED) goto fail;
        if (!m->tanks[k]) {
            char pre[32], root[48];
            snprintf(root, sizeof root, "boat.tanks[%d].tank.", k);
            ss_error_reroot(err, "", root);
            snprintf(pre, sizeof pre, "boat.tanks[%d]: ", k);
            ss_error_prefix(err, pre);
            goto fail;
        }
        ss_rotation_from_euler(tp->rpy[0], tp->rpy[1], tp->rpy[2], m->tank_R[k]);
        m->tank_cap[k] = ss_tank_capacity(m->tanks[k]);
        m->tank_m0[k] = rho * tp->initial_fill * m->tank_cap[k];
        ssWaterProps wt;
        /* condition 1 keeps the initial water's inertia; evaluated level (straight and level
         * at t = 0 is the reference attitude of the paper's case) */
        if (tank_water(m, NULL, k, tp->initial_fill * m->tank_cap[k], down_b, &wt, &m->water_full[k], err) != SS_OK)
            goto fail;
    }
    if (sc->boat.trim.enabled) {
        if (trim_dry(m, err) != SS_OK) goto fail;
    } else {
        m->dry = sc->boat.dry;
    }
    m->thrust_ff = sc->boat.propeller.enabled ? ss_hydro_resistance(&m->hydro, sc->boat.propeller.target_speed) : 0.0;
    m->nstate = SS_STATE_FIXED + (sc->blow_mode == SS_BLOW_PRESSURE ? 3 * sc->boat.n_tanks : 0);
    return m;
fail:
    ss_model_destroy(m);
    return NULL;
}

const ssMassProps *ss_model_dry(const ssModel *m) { return m ? &m->dry : NULL; }

/* ---- quaternions --------------------------------------------------------------------------- */

void ss_quat_to_matrix(const double q[4], double R[3][3])
{
    if (!q || !R) return;
    double w = q[0], x = q[1], y = q[2], z = q[3];
    double n = w * w + x * x + y * y + z * z, s = n > 0 ? 2.0 / n : 0.0;
    R[0][0] = 1 - s * (y * y + z * z); R[0][1] = s * (x * y - w * z);     R[0][2] = s * (x * z + w * y);
    R[1][0] = s * (x * y + w * z);     R[1][1] = 1 - s * (x * x + z * z); R[1][2] = s * (y * z - w * x);
    R[2][0] = s * (x * z - w * y);     R[2][1] = s * (y * z + w * x);     R[2][2] = 1 - s * (x * x + y * y);
}

void ss_quat_from_matrix(const double R[3][3], double q[4])
{
    if (!R || !q) return;
    const double tr = R[0][0] + R[1][1] + R[2][2];
    if (tr >= R[0][0] && tr >= R[1][1] && tr >= R[2][2]) {
        const double s = 2.0 * sqrt(1.0 + tr);
        q[0] = 0.25 * s;
        q[1] = (R[2][1] - R[1][2]) / s;
        q[2] = (R[0][2] - R[2][0]) / s;
        q[3] = (R[1][0] - R[0][1]) / s;
    } else if (R[0][0] >= R[1][1] && R[0][0] >= R[2][2]) {
        const double s = 2.0 * sqrt(1.0 + R[0][0] - R[1][1] - R[2][2]);
        q[0] = (R[2][1] - R[1][2]) / s;
        q[1] = 0.25 * s;
        q[2] = (R[0][1] + R[1][0]) / s;
        q[3] = (R[0][2] + R[2][0]) / s;
    } else if (R[1][1] >= R[2][2]) {
        const double s = 2.0 * sqrt(1.0 + R[1][1] - R[0][0] - R[2][2]);
        q[0] = (R[0][2] - R[2][0]) / s;
        q[1] = (R[0][1] + R[1][0]) / s;
        q[2] = 0.25 * s;
        q[3] = (R[1][2] + R[2][1]) / s;
    } else {
        const double s = 2.0 * sqrt(1.0 + R[2][2] - R[0][0] - R[1][1]);
        q[0] = (R[1][0] - R[0][1]) / s;
        q[1] = (R[0][2] + R[2][0]) / s;
        q[2] = (R[1][2] + R[2][1]) / s;
        q[3] = 0.25 * s;
    }
    const double n = sqrt(q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3]);
    if (n > 0.0)
        for (int i = 0; i < 4; i++) q[i] /= n;
}

void ss_quat_from_euler(const double rpy[3], double q[4])
{
    if (!rpy || !q) return;
    double cr = cos(0.5 * rpy[0]), sr = sin(0.5 * rpy[0]);
    double cp = cos(0.5 * rpy[1]), sp = sin(0.5 * rpy[1]);
    double cy = cos(0.5 * rpy[2]), sy = sin(0.5 * rpy[2]);
    q[0] = cr * cp * cy + sr * sp * sy;
    q[1] = sr * cp * cy - cr * sp * sy;
    q[2] = cr * sp * cy + sr * cp * sy;
    q[3] = cr * cp * sy - sr * sp * cy;
}

void ss_quat_to_euler(const double q[4], double rpy[3])
{
    if (!q || !rpy) return;
    double R[3][3];
    ss_quat_to_matrix(q, R);
    rpy[1] = asin(fmax(-1.0, fmin(1.0, -R[2][0])));
    rpy[0] = atan2(R[2][1], R[2][2]);
    rpy[2] = atan2(R[1][0], R[0][0]);
}

void ss_model_initial_state(const ssModel *m, double *x)
{
    if (!m || !x) return;
    const ssScenario *sc = &m->sc;
    memset(x, 0, sizeof(double) * (size_t)m->nstate);
    for (int i = 0; i < 3; i++) x[i] = sc->init.position[i];
    ss_quat_from_euler(sc->init.rpy, x + 3);
    for (int i = 0; i < 6; i++) x[7 + i] = sc->init.nu[i];
    if (sc->blow_mode == SS_BLOW_PRESSURE) {
        double R[3][3];
        ss_quat_to_matrix(x + 3, R);
        for (int k = 0; k < sc->boat.n_tanks; k++) {
            const ssTankPlacement *tp = &sc->boat.tanks[k];
            double pc[3];
            ss_m3_mulv(SS_CM3(R), tp->position, pc);
            /* depth of the interface: a full tank's top, else its level (upright start) */
            double top = x[2] + pc[2] - 0.5 * (tp->tank.shape.type == SS_SHAPE_BOX ? tp->tank.shape.size[2]
                                                                                      : (tp->tank.shape.axis == 2 ? tp->tank.shape.length : 2 * tp->tank.shape.radius));
            double depth = top + (1.0 - tp->initial_fill) * (x[2] + pc[2] - top) * 2.0;
            ssBlowState bs;
            if (ss_blow_pressure_init(&tp->pressure, m->tank_cap[k], tp->initial_fill * m->tank_cap[k], depth,
                                      sc->env.p_atm, sc->env.water_density, sc->env.gravity, &bs, NULL) == SS_OK) {
                x[SS_STATE_FIXED + 3 * k + 0] = bs.m_b;
                x[SS_STATE_FIXED + 3 * k + 1] = bs.m_a;
                x[SS_STATE_FIXED + 3 * k + 2] = bs.V_a;
            }
        }
    }
}

/* ---- the load path ------------------------------------------------------------------------- */

/* A smooth saturation of the thrust demand to [0, tmax] (softplus corners 0.2 N wide), so the
 * right-hand side stays smooth and RK4 keeps its order when the propeller saturates. */
static double softplus(double x, double d)
{
    return x > 40.0 * d ? x : d * log1p(exp(x / d));
}

static double smooth_clamp(double t, double tmax)
{
    const double d = 0.2;
    double lo = softplus(t, d);                 /* ~max(t, 0) */
    return tmax - softplus(tmax - lo, d);       /* ~min(lo, tmax) */
}

/* wrench about O of a force f (body axes) acting at point r (body) */
static void add_wrench(double tau[6], const double f[3], const double r[3])
{
    double mo[3];
    ss_v3_cross(r, f, mo);
    for (int i = 0; i < 3; i++) {
        tau[i] += f[i];
        tau[3 + i] += mo[i];
    }
}

static int solve6(const double A[6][6], const double b[6], double z[6]);
static void coriolis(const double M[6][6], const double nu[6], double c[6]);

/* One pass of the load path; down_tank[k] (body axes, unit) is the direction tank k's water
 * levels to, NULL = true gravity for every tank. */
static ssStatus loads_pass(const ssModel *m, ssWork *work, double t, const double *x,
                           const double (*down_tank)[3], ssLoads *L, ssError *err, double *marks);
static ssStatus model_loads(const ssModel *m, ssWork *work, double t, const double *x, ssLoads *L,
                            ssError *err, double *marks);

/* The acceleration of the body point r (body axes) from the loads L at state x: nudot from
 * (M_RB + M_A) nudot = tau - C_RB nu, then a = vdot + w x v + wdot x r + w x (w x r). Returns 0
 * when the mass matrix is not positive definite. */
static int point_accel(const ssLoads *L, const double *x, const double r[3], double a[3])
{
    const double *nu = x + 7;
    double M[6][6], rhs[6], c[6], nd[6];
    for (int i = 0; i < 6; i++)
        for (int j = 0; j < 6; j++) M[i][j] = L->mrb[i][j] + L->ma[i][j];
    coriolis(SS_CM6(L->mrb), nu, c);
    for (int i = 0; i < 6; i++) rhs[i] = L->tau_ext[i] - c[i];
    if (!solve6(SS_CM6(M), rhs, nd)) return 0;
    double wv[3], wr[3], wwr[3], ar[3];
    ss_v3_cross(nu + 3, nu, wv);
    ss_v3_cross(nu + 3, r, wr);
    ss_v3_cross(nu + 3, wr, wwr);
    ss_v3_cross(nd + 3, r, ar);
    for (int i = 0; i < 3; i++) a[i] = nd[i] + wv[i] + ar[i] + wwr[i];
    return 1;
}

/* The load path, timed when a profile is attached (profile.h): one evaluation in p->every. */
ssStatus ss_model_loads(const ssModel *m, ssWork *work, double t, const double *x, ssLoads *L,
                        ssError *err)
{
    ssProfile *p = m ? m->profile : NULL;
    if (!p || !ss_profile_begin(p)) return model_loads(m, work, t, x, L, err, NULL);
    double marks[2] = {0.0, 0.0};
    const double t0 = ss_profile_now();
    const ssStatus st = model_loads(m, work, t, x, L, err, marks);
    ss_profile_end(p, t0, marks[0], marks[1], ss_profile_now());
    return st;
}

/* The checks, then one pass of the load path (two with apparent gravity). marks (may be NULL):
 * the clock after the tank water [0] and after the hull [1] (of the last pass). */
static ssStatus model_loads(const ssModel *m, ssWork *work, double t, const double *x, ssLoads *L,
                            ssError *err, double *marks)
{
    if (!m || !x || !L)
        return ss_error_set(err, SS_ERR_INVALID, !m ? "model" : !x ? "x" : "out", "%s is NULL",
                            !m ? "the model" : !x ? "the state x" : "the output");
    if (!isfinite(t))
        return ss_error_set(err, SS_ERR_INVALID, "t", "time t = %g s: expected a finite number", t);
    {
        const double qn = x[3] * x[3] + x[4] * x[4] + x[5] * x[5] + x[6] * x[6];
        if (isfinite(qn) && !(qn > 1e-12))
            return ss_error_set(err, SS_ERR_INVALID, "x[3..6]",
                                "the attitude quaternion (%g, %g, %g, %g) is zero: expected a unit quaternion",
                                x[3], x[4], x[5], x[6]);
    }
    ssStatus st = loads_pass(m, work, t, x, NULL, L, err, marks);
    if (st != SS_OK || !m->sc.boat.apparent_gravity) return st;
    /* quasi-static apparent gravity: the water levels to g - a of its tank's centre, a from the
     * first pass at the same state (one fixed-point pass; the water's shift changes a by a few
     * per cent of itself, so the second pass is accurate to that order squared) */
    const ssBoatDef *b = &m->sc.boat;
    const double g = m->sc.env.gravity;
    double down[SS_MAX_TANKS][3];
    for (int k = 0; k < b->n_tanks; k++) {
        double a[3], ga[3];
        if (!point_accel(L, x, b->tanks[k].position, a))
            return ss_error_set(err, SS_ERR_NUMERIC, "mass matrix", "%s", "the 6x6 mass matrix M_RB + M_A is not positive definite");
        for (int i = 0; i < 3; i++) ga[i] = g * L->tank_down[k][i] - a[i];
        double n = sqrt(ss_v3_dot(ga, ga));
        if (!(n > 0.05 * g)) n = 0.0; /* near free fall: keep true gravity */
        for (int i = 0; i < 3; i++) down[k][i] = n > 0.0 ? ga[i] / n : L->tank_down[k][i];
    }
    return loads_pass(m, work, t, x, SS_CM3(down), L, err, marks);
}

static ssStatus loads_pass(const ssModel *m, ssWork *work, double t, const double *x,
                           const double (*down_tank)[3], ssLoads *L, ssError *err, double *marks)
{
    const ssScenario *sc = &m->sc;
    const ssBoatDef *b = &sc->boat;
    const double rho = sc->env.water_density, g = sc->env.gravity;
    for (int i = 0; i < m->nstate; i++)
        if (!isfinite(x[i])) {
            char msg[128];
            snprintf(msg, sizeof msg, "state component %d is not finite (%g) at t = %g s", i, x[i], t);
            return ss_error_set(err, SS_ERR_NUMERIC, "state", "%s", msg);
        }
    memset(L, 0, sizeof *L);
    double R[3][3], down_b[3];
    ss_quat_to_matrix(x + 3, R);
    for (int i = 0; i < 3; i++) down_b[i] = R[2][i]; /* R^T e_z */
    const double *nu = x + 7;

    /* ---- ballast water: volume per tank, the cell model, the composition ---- */
    ssMassProps water_now[SS_MAX_TANKS];
    double centres[SS_MAX_TANKS][3];
    for (int k = 0; k < b->n_tanks; k++) {
        const ssTankPlacement *tp = &b->tanks[k];
        double V;
        if (sc->blow_mode == SS_BLOW_SCHEDULE) {
            V = ss_blow_schedule_mass(&tp->schedule, m->tank_m0[k], t) / rho;
            L->water_rate[k] = ss_blow_schedule_rate(&tp->schedule, m->tank_m0[k], t);
        } else {
            V = m->tank_cap[k] - x[SS_STATE_FIXED + 3 * k + 2];
        }
        const double *dk = down_tank ? down_tank[k] : down_b;
        for (int i = 0; i < 3; i++) L->tank_down[k][i] = dk[i];
        ssStatus st = tank_water(m, work ? &work->tank_cache[k] : NULL, k, V, dk, &L->water_tank[k], &water_now[k], err);
        if (st != SS_OK) return st;
        L->water[k] = water_now[k];
        /* condition 1 keeps the water's CG where it was at t = 0 (the tank centre for a full
           tank), so that all three conditions start as the same boat */
        for (int i = 0; i < 3; i++) centres[k][i] = m->water_full[k].com[i];
    }
    if (marks) marks[0] = ss_profile_now();
    ssMassProps boat;
    ssStatus st = ss_compose_boat(&m->dry, b->n_tanks, water_now, m->water_full, SS_CM3(centres), sc->run.condition, &boat, err);
    if (st != SS_OK) return st;

    /* ---- hull below the sea surface, the free-flooding casing's water, hydrostatics ---- */
    st = ss_hull_submergence(m->hull, SS_CM3(R), x[2], sc->env.sea_level_z, &L->sub, err);
    if (st != SS_OK) return st;
    ssWaterProps fw;
    st = ss_hull_flooded(m->hull, SS_CM3(R), x[2], sc->env.sea_level_z, &fw, err);
    if (st != SS_OK) return st;
    L->flood.mass = rho * fw.volume;
    for (int i = 0; i < 3; i++) {
        L->flood.com[i] = fw.com[i];
        for (int j = 0; j < 3; j++) L->flood.inertia[i][j] = rho * fw.inertia[i][j];
    }
    if (L->flood.mass > 0.0) {
        ssMassProps parts[2] = {boat, L->flood};
        st = ss_massprops_combine(parts, 2, &L->mass, err);
        if (st != SS_OK) return st;
    } else {
        L->mass = boat;
    }
    ss_massprops_mrb(&L->mass, L->mrb);
    if (marks) marks[1] = ss_profile_now();
    L->weight = L->mass.mass * g;
    L->buoyancy = rho * g * (L->sub.volume + fw.volume);
    for (int i = 0; i < 3; i++) {
        L->f_weight[i] = L->weight * down_b[i];
        L->f_buoyancy[i] = -L->buoyancy * down_b[i];
    }
    add_wrench(L->tau_hydrostatic, L->f_weight, L->mass.com);
    if (L->sub.volume > 0.0) {
        double fs[3];
        for (int i = 0; i < 3; i++) fs[i] = -rho * g * L->sub.volume * down_b[i];
        add_wrench(L->tau_hydrostatic, fs, L->sub.cb);
    }
    if (fw.volume > 0.0) { /* the casing water's buoyancy: cancels its weight exactly */
        double ff[3];
        for (int i = 0; i < 3; i++) ff[i] = -L->flood.mass * g * down_b[i];
        add_wrench(L->tau_hydrostatic, ff, L->flood.com);
    }

    /* ---- hydrodynamics on the velocity relative to the water ---- */
    double cur_b[3], nu_r[6];
    ss_m3_tmulv(SS_CM3(R), sc->env.current, cur_b);
    for (int i = 0; i < 6; i++) nu_r[i] = nu[i] - (i < 3 ? cur_b[i] : 0.0);
    ss_hydro_added_mass(&m->hydro, L->sub.fraction, L->ma);
    ss_hydro_loads(&m->hydro, nu_r, L->sub.fraction, L->tau_hydro, &L->hydro_terms);

    /* ---- propeller: PI speed control with feed-forward of the straight-running drag ---- */
    const ssPropellerDef *p = &b->propeller;
    if (p->enabled) {
        L->speed_error = p->target_speed - nu_r[0];
        L->thrust_demand = m->thrust_ff + p->kp * L->speed_error + p->ki * x[13];
        L->thrust = smooth_clamp(L->thrust_demand, p->max_thrust) * L->sub.fraction;
        double f[3] = {L->thrust, 0.0, 0.0};
        add_wrench(L->tau_prop, f, p->position);
        L->tau_prop[3] -= p->torque_ratio * L->thrust;  /* reaction of the shaft torque */
    }

    /* ---- pressure blow: rates from the boat's depth and attitude ---- */
    if (sc->blow_mode == SS_BLOW_PRESSURE) {
        for (int k = 0; k < b->n_tanks; k++) {
            const ssTankPlacement *tp = &b->tanks[k];
            double hole_b[3], tmp[3], c_w[3], h_w[3];
            ss_m3_mulv(SS_CM3(m->tank_R[k]), tp->pressure.flood_hole_pos, tmp);
            for (int i = 0; i < 3; i++) hole_b[i] = tp->position[i] + tmp[i];
            ss_m3_mulv(SS_CM3(R), tp->position, c_w);
            ss_m3_mulv(SS_CM3(R), hole_b, h_w);
            double z_c = x[2] + c_w[2], z_hole = x[2] + h_w[2];
            ssBlowEnv env = {0};
            env.p_sea_hole = ss_blow_sea_pressure(sc->env.p_atm, rho, g, z_hole - sc->env.sea_level_z);
            env.h_w = z_hole - (z_c + L->water_tank[k].level);
            env.tank_volume = m->tank_cap[k];
            env.rho = rho;
            env.g = g;
            env.p_atm = sc->env.p_atm;
            env.p_vent = sc->env.p_atm;
            ssBlowState bs = {x[SS_STATE_FIXED + 3 * k], x[SS_STATE_FIXED + 3 * k + 1], x[SS_STATE_FIXED + 3 * k + 2]};
            st = ss_blow_pressure_derivs(&tp->pressure, &bs, t, &env, &L->blow[k], err);
            if (st != SS_OK) return st;
            L->water_rate[k] = -rho * L->blow[k].dV_a;
        }
    }

    /* ---- jet reaction of the expelled water (optional, off by default) ---- */
    if (b->jet_thrust) {
        for (int k = 0; k < b->n_tanks; k++) {
            const ssTankPlacement *tp = &b->tanks[k];
            double mdot = -L->water_rate[k];  /* kg/s leaving */
            if (mdot <= 0.0) continue;
            double ve = (mdot / rho) / tp->pressure.flood_area_m2;  /* jet speed through the holes */
            /* the jet leaves through the hole along the tank's +z (down in tank axes) */
            double dir_t[3] = {0, 0, 1}, dir_b[3], hole_b[3], tmp[3];
            ss_m3_mulv(SS_CM3(m->tank_R[k]), dir_t, dir_b);
            ss_m3_mulv(SS_CM3(m->tank_R[k]), tp->pressure.flood_hole_pos, tmp);
            for (int i = 0; i < 3; i++) hole_b[i] = tp->position[i] + tmp[i];
            double f[3] = {-mdot * ve * dir_b[0], -mdot * ve * dir_b[1], -mdot * ve * dir_b[2]};
            add_wrench(L->tau_jet, f, hole_b);
        }
    }
    for (int i = 0; i < 6; i++)
        L->tau_ext[i] = L->tau_hydrostatic[i] + L->tau_hydro[i] + L->tau_prop[i] + L->tau_jet[i];
    return SS_OK;
}

/* Solves A z = b (6x6, symmetric positive definite) by Cholesky; returns 0 if not SPD. */
static int solve6(const double A[6][6], const double b[6], double z[6])
{
    double Lc[6][6] = {{0}};
    for (int i = 0; i < 6; i++) {
        for (int j = 0; j <= i; j++) {
            double s = A[i][j];
            for (int k = 0; k < j; k++) s -= Lc[i][k] * Lc[j][k];
            if (i == j) {
                if (!(s > 0.0)) return 0;
                Lc[i][i] = sqrt(s);
            } else {
                Lc[i][j] = s / Lc[j][j];
            }
        }
    }
    double y[6];
    for (int i = 0; i < 6; i++) {
        double s = b[i];
        for (int k = 0; k < i; k++) s -= Lc[i][k] * y[k];
        y[i] = s / Lc[i][i];
    }
    for (int i = 5; i >= 0; i--) {
        double s = y[i];
        for (int k = i + 1; k < 6; k++) s -= Lc[k][i] * z[k];
        z[i] = s / Lc[i][i];
    }
    return 1;
}

/* Kirchhoff form of the Coriolis-centripetal vector of a symmetric 6x6 mass matrix:
 * C(nu) nu = [w x p1 ; w x p2 + v x p1] with [p1; p2] = M nu. */
static void coriolis(const double M[6][6], const double nu[6], double c[6])
{
    double p[6];
    for (int i = 0; i < 6; i++) {
        p[i] = 0.0;
        for (int j = 0; j < 6; j++) p[i] += M[i][j] * nu[j];
    }
    double a[3], bb[3], cc[3];
    ss_v3_cross(nu + 3, p, a);
    ss_v3_cross(nu + 3, p + 3, bb);
    ss_v3_cross(nu, p, cc);
    for (int i = 0; i < 3; i++) {
        c[i] = a[i];
        c[3 + i] = bb[i] + cc[i];
    }
}

ssStatus ss_model_derivs(const ssModel *m, ssWork *work, double t, const double *x, double *dx,
                         ssLoads *loads, ssError *err)
{
    if (!dx) return ss_error_set(err, SS_ERR_INVALID, "dxdt", "%s", "the output dxdt is NULL");
    ssLoads local;
    ssLoads *L = loads ? loads : &local;
    ssStatus st = ss_model_loads(m, work, t, x, L, err);
    if (st != SS_OK) return st;
    const double *nu = x + 7;
    double R[3][3];
    ss_quat_to_matrix(x + 3, R);
    ss_m3_mulv(SS_CM3(R), nu, dx);                         /* position rate, world */
    const double *q = x + 3;
    double p = nu[3], qq = nu[4], r = nu[5];
    dx[3] = 0.5 * (-q[1] * p - q[2] * qq - q[3] * r);       /* qdot = 1/2 q (x) (0, w) */
    dx[4] = 0.5 * (q[0] * p + q[2] * r - q[3] * qq);
    dx[5] = 0.5 * (q[0] * qq - q[1] * r + q[3] * p);
    dx[6] = 0.5 * (q[0] * r + q[1] * qq - q[2] * p);
    /* keep |q| = 1 against drift: a gentle pull towards the unit sphere */
    double qn = q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3];
    for (int i = 0; i < 4; i++) dx[3 + i] += 0.5 * (1.0 - qn) * q[i];
    double M[6][6], rhs[6], c[6];
    for (int i = 0; i < 6; i++)
        for (int j = 0; j < 6; j++) M[i][j] = L->mrb[i][j] + L->ma[i][j];
    coriolis(SS_CM6(L->mrb), nu, c);
    for (int i = 0; i < 6; i++) rhs[i] = L->tau_ext[i] - c[i];
    if (!solve6(SS_CM6(M), rhs, dx + 7))
        return ss_error_set(err, SS_ERR_NUMERIC, "mass matrix", "%s", "the 6x6 mass matrix M_RB + M_A is not positive definite");
    const ssPropellerDef *pd = &m->sc.boat.propeller;
    /* integral of the speed error with back-calculation anti-windup (tracking time 1 s): the
     * integral is pulled back by the part of the demand the saturated propeller cannot give */
    if (pd->enabled && pd->ki > 0.0) {
        double sat = L->sub.fraction > 0.0 ? L->thrust / L->sub.fraction : 0.0;
        dx[13] = L->speed_error - (L->thrust_demand - sat) / pd->ki;
    } else {
        dx[13] = 0.0;
    }
    if (m->sc.blow_mode == SS_BLOW_PRESSURE) {
        for (int k = 0; k < m->sc.boat.n_tanks; k++) {
            dx[SS_STATE_FIXED + 3 * k + 0] = L->blow[k].dm_b;
            dx[SS_STATE_FIXED + 3 * k + 1] = L->blow[k].dm_a;
            dx[SS_STATE_FIXED + 3 * k + 2] = L->blow[k].dV_a;
        }
    }
    return SS_OK;
}
