/* The adapter core (subsim/adapter_core.h): the prestep sequence shared by the ODE and Bullet
 * adapters, their settings, and the contact law's mapping. Engine calls arrive through
 * ssAdapterEngine; nothing here knows an engine. */
#include "subsim/adapter_core.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

/* ---- settings ------------------------------------------------------------------------------ */

ssAdapterSettings ss_default_adapter_settings(void)
{
    ssAdapterSettings a;
    memset(&a, 0, sizeof a);
    a.added_mass = SS_ADDED_MASS_SPLIT;
    a.balance_added_mass = 1;
    a.accel = SS_ADAPTER_ACCEL_PREVIOUS;
    a.max_spectral_radius = 1.0;
    a.rho_check_interval = 1000;
    a.hull_shape = SS_HULL_COLLISION_CONVEX;
    a.convex_sides = 24;
    a.convex_stations = 8;
    return a;
}

ssStatus ss_adapter_settings_check(const ssAdapterSettings *d, const char *p, ssError *err)
{
    char f[48];
#define FIELD(name) (snprintf(f, sizeof f, "%s.%s", p, name), f)
    if (d->added_mass != SS_ADDED_MASS_SPLIT && d->added_mass != SS_ADDED_MASS_EXPLICIT)
        return ss_error_set(err, SS_ERR_INVALID, FIELD("added_mass"), "%s = %d: expected SS_ADDED_MASS_SPLIT (0) or SS_ADDED_MASS_EXPLICIT (1)", f, (int)d->added_mass);
    if (d->accel != SS_ADAPTER_ACCEL_PREVIOUS && d->accel != SS_ADAPTER_ACCEL_PREDICTED)
        return ss_error_set(err, SS_ERR_INVALID, FIELD("accel"), "%s = %d: expected SS_ADAPTER_ACCEL_PREVIOUS (0) or SS_ADAPTER_ACCEL_PREDICTED (1)", f, (int)d->accel);
    if (!(isfinite(d->max_spectral_radius) && d->max_spectral_radius > 0.0))
        return ss_error_set(err, SS_ERR_INVALID, FIELD("max_spectral_radius"), "%s = %g: expected a finite number > 0", f, d->max_spectral_radius);
    if (d->rho_check_interval < 0)
        return ss_error_set(err, SS_ERR_INVALID, FIELD("rho_check_interval"), "%s = %d: expected >= 0", f, d->rho_check_interval);
    if (d->hull_shape != SS_HULL_COLLISION_CONVEX && d->hull_shape != SS_HULL_COLLISION_CAPSULE && d->hull_shape != SS_HULL_COLLISION_NONE)
        return ss_error_set(err, SS_ERR_INVALID, FIELD("hull_shape"), "%s = %d: expected CONVEX (0), CAPSULE (1) or NONE (2)", f, (int)d->hull_shape);
    if (d->hull_shape == SS_HULL_COLLISION_CONVEX) {
        if (d->convex_sides < 6 || d->convex_sides > 64)
            return ss_error_set(err, SS_ERR_INVALID, FIELD("convex_sides"), "%s = %d: expected 6..64", f, d->convex_sides);
        if (d->convex_stations < 1 || d->convex_stations > 32)
            return ss_error_set(err, SS_ERR_INVALID, FIELD("convex_stations"), "%s = %d: expected 1..32", f, d->convex_stations);
    }
#undef FIELD
    return SS_OK;
}

ssStatus ss_adapter_check_create(const void *world, const char *world_what, const ssModel *model, ssError *err)
{
    if (!world) return ss_error_set(err, SS_ERR_INVALID, "world", "no %s (NULL)", world_what);
    if (!model) return ss_error_set(err, SS_ERR_INVALID, "model", "no subsim model (NULL)");
    return SS_OK;
}

/* ---- small pieces -------------------------------------------------------------------------- */

double ss_adapter_clock_read_cost(double (*now)(void))
{
    double best = HUGE_VAL;
    for (int trial = 0; trial < 4; trial++) {
        const double a = now();
        double b = a;
        for (int i = 0; i < 64; i++) b = now();
        if ((b - a) / 64.0 < best) best = (b - a) / 64.0;
    }
    return best;
}

void ss_adapter_advance_states(int n, const double *x, const double *dx, double dt, double *out)
{
    for (int i = 13; i < n; i++) out[i] = x[i] + dt * dx[i];
}

double ss_contact_law_force(const ssContactLaw *law, double d, double d_rate)
{
    if (!(d > 0.0)) return 0.0;
    const double f = law->stiffness * d + law->damping * d_rate;
    return f > 0.0 ? f : 0.0;
}

ssContactLaw ss_contact_law_from_period(double M, double period, double zeta)
{
    const double w = 2.0 * 3.14159265358979323846 / period;
    ssContactLaw law;
    law.stiffness = M * w * w;
    law.damping = 2.0 * zeta * sqrt(law.stiffness * M);
    law.friction = 0.5;
    return law;
}

void ss_contact_soft_params(const ssContactLaw *law, double h, int n, double *erp, double *cfm)
{
    const double denom = h * law->stiffness + law->damping;
    *erp = h * law->stiffness / denom;
    *cfm = (double)(n < 1 ? 1 : n) / denom;
}

/* ---- the core ------------------------------------------------------------------------------ */

static ssStatus check_body(const ssAdapterCore *c, const ssEngineBody *eb, ssError *err)
{
    static const char *names[4] = {"body.position", "body.quaternion", "body.linear_velocity", "body.angular_velocity"};
    const double *v[4] = {eb->pos, eb->quat, eb->lin_vel, eb->ang_vel};
    for (int k = 0; k < 4; k++)
        for (int i = 0; i < (k == 1 ? 4 : 3); i++)
            if (!isfinite(v[k][i]))
                return ss_error_set(err, SS_ERR_NUMERIC, names[k], "%s[%d] of the %s body is not finite (%g) at t = %.6f s",
                                    names[k], i, c->ops->name, v[k][i], c->t);
    return SS_OK;
}

ssStatus ss_adapter_core_init(ssAdapterCore *c, const ssModel *model, const ssWorldFrame *frame,
                              const ssAdapterSettings *set, const ssAdapterEngine *ops, void *eng,
                              ssError *err)
{
    memset(c, 0, sizeof *c);
    c->ops = ops;
    c->eng = eng;
    c->model = model;
    c->set = *set;
    c->em = &c->em_buf[0];
    c->nstate = ss_model_state_size(model);
    c->am_scale = 1.0;
    ssStatus st = ss_frame_map_init(&c->map, frame, ss_model_scenario(model)->env.sea_level_z, err);
    if (st != SS_OK) return st;
    double x0[SS_MAX_STATE];
    ss_model_initial_state(model, x0);
    memcpy(c->x, x0, sizeof x0);
    st = ss_model_loads(model, &c->work, 0.0, x0, &c->loads, err);
    if (st != SS_OK) return st;
    double rho = 0.0;
    st = ss_adapter_startup_check(&c->loads.mass, SS_CONST_M6(c->loads.ma), set->added_mass, set->balance_added_mass,
                                  set->max_spectral_radius, &c->am_scale, &rho, &c->stats.spectral_radius_unbalanced, err);
    c->stats.spectral_radius_start = c->stats.spectral_radius_max = rho;
    c->stats.added_mass_scale = c->am_scale;
    c->timing.clock_read = ss_adapter_clock_read_cost(ops->clock);
    return st;
}

void ss_adapter_core_initial_body(ssAdapterCore *c, ssEngineBody *eb)
{
    double x0[SS_MAX_STATE];
    ss_model_initial_state(c->model, x0);
    ss_frame_vec_from_ned(&c->map, c->loads.mass.com, c->em->com_b);
    c->em->mass = c->loads.mass;
    ss_frame_state_to_engine(&c->map, x0, c->em->mass.com, eb);
}

ssStatus ss_adapter_core_push_mass(ssAdapterCore *c, const ssMassProps *mp, const double ma[6][6], int in_step,
                                   ssError *err)
{
    if (!mp) mp = &c->loads.mass;
    if (!ma) ma = SS_CONST_M6(c->loads.ma);
    /* nothing changed (tanks empty or full and not re-levelling, M_A at full submergence): the
     * body already holds exactly this */
    if (ss_adapter_mass_unchanged(c->em, mp, ma, c->am_scale)) return SS_OK;
    ssEngineMass *nm = c->em == &c->em_buf[0] ? &c->em_buf[1] : &c->em_buf[0];
    ssStatus st = ss_adapter_mass_target(&c->map, mp, ma, c->set.added_mass, c->am_scale, c->em, nm, err);
    if (st != SS_OK) return st;
    st = c->ops->push_mass(c->eng, c->em, nm, in_step, err);
    if (st != SS_OK) return st;
    c->em = nm; /* on an error above c->em is untouched */
    return SS_OK;
}

static ssStatus no_sub(ssError *err) { return ss_error_set(err, SS_ERR_INVALID, "sub", "%s", "no sub (NULL)"); }

ssStatus ss_adapter_core_state(const ssAdapterCore *c, double x[SS_MAX_STATE], ssError *err)
{
    if (!c) return no_sub(err);
    if (!x) return ss_error_set(err, SS_ERR_INVALID, "x", "%s", "no state vector (NULL)");
    ssEngineBody eb;
    c->ops->read_body(c->eng, &eb);
    ssStatus st = check_body(c, &eb, err);
    if (st != SS_OK) return st;
    for (int i = 13; i < c->nstate; i++) x[i] = c->x[i];
    ss_frame_state_from_engine(&c->map, &eb, c->em->mass.com, x);
    return SS_OK;
}

ssStatus ss_adapter_core_set_state(ssAdapterCore *c, const double *x, ssError *err)
{
    if (!c) return no_sub(err);
    if (!x) return ss_error_set(err, SS_ERR_INVALID, "x", "%s", "no state vector (NULL)");
    for (int i = 0; i < c->nstate; i++)
        if (!isfinite(x[i]))
            return ss_error_set(err, SS_ERR_INVALID, "state", "state component %d is not finite (%g)", i, x[i]);
    const double qn = sqrt(x[3] * x[3] + x[4] * x[4] + x[5] * x[5] + x[6] * x[6]);
    if (!(qn > 1e-9))
        return ss_error_set(err, SS_ERR_INVALID, "state.quaternion", "the attitude quaternion has norm %g: expected a unit quaternion", qn);
    ssEngineBody eb;
    ss_frame_state_to_engine(&c->map, x, c->em->mass.com, &eb);
    c->ops->write_body(c->eng, &eb);
    for (int i = 13; i < c->nstate; i++) c->x[i] = x[i];
    c->hist.have_prev = 0;
    return SS_OK;
}

ssStatus ss_adapter_core_loads(ssAdapterCore *c, ssLoads *out, ssError *err)
{
    if (!c) return no_sub(err);
    if (!out) return ss_error_set(err, SS_ERR_INVALID, "out", "%s", "no output (NULL)");
    double x[SS_MAX_STATE];
    ssStatus st = ss_adapter_core_state(c, x, err);
    if (st != SS_OK) return st;
    return ss_model_loads(c->model, &c->work, c->t, x, out, err);
}

double ss_adapter_core_time(const ssAdapterCore *c) { return c ? c->t : (double)NAN; }

ssStatus ss_adapter_core_set_time(ssAdapterCore *c, double t, ssError *err)
{
    if (!c) return no_sub(err);
    if (!isfinite(t)) return ss_error_set(err, SS_ERR_INVALID, "t", "time %g s: expected a finite time", t);
    c->t = t;
    return SS_OK;
}

ssStatus ss_adapter_core_set_mass(ssAdapterCore *c, const ssMassProps *mp, const double ma[6][6], ssError *err)
{
    if (!c) return no_sub(err);
    if (!mp || !ma) return ss_error_set(err, SS_ERR_INVALID, mp ? "ma" : "mp", "%s", "NULL argument");
    double x[SS_MAX_STATE];
    ssStatus st = ss_adapter_core_state(c, x, err); /* a finite body first */
    if (st != SS_OK) return st;
    return ss_adapter_core_push_mass(c, mp, ma, 0, err);
}

static ssStatus prestep(ssAdapterCore *c, double dt, int timed, ssError *err)
{
    if (!(isfinite(dt) && dt > 0.0))
        return ss_error_set(err, SS_ERR_INVALID, "dt", "time step dt = %g s: expected a finite step > 0", dt);
    double x[SS_MAX_STATE], dx[SS_MAX_STATE];
    ssStatus st = ss_adapter_core_state(c, x, err);                                  /* 1. pose */
    if (st != SS_OK) return st;
    const double tm = timed ? c->ops->clock() : 0.0;
    st = ss_model_derivs(c->model, &c->work, c->t, x, dx, &c->loads, err);            /* 2. loads */
    if (timed) c->model_dt = c->ops->clock() - tm;
    if (st != SS_OK) return st;
    st = ss_adapter_core_push_mass(c, &c->loads.mass, SS_CONST_M6(c->loads.ma), 1, err); /* 3. mass */
    if (st != SS_OK) return st;
    st = ss_adapter_step_wrench(&c->map, &c->loads, &c->em->split, x,                  /* 4. wrench */
                                c->set.accel == SS_ADAPTER_ACCEL_PREDICTED ? dx + 7 : NULL, dt, c->t, &c->hist,
                                c->nudot, c->force_w, c->torque_w, err);
    if (st != SS_OK) return st;
    c->ops->add_wrench(c->eng, c->force_w, c->torque_w);
    ss_adapter_advance_states(c->nstate, x, dx, dt, c->x);                            /* 5. states */
    c->t += dt;
    c->stats.steps++;
    /* 6. every rho_check_interval steps; a re-balanced scale takes effect at the next push */
    c->am_scale = ss_adapter_rho_check(&c->em->split, c->stats.steps, c->set.rho_check_interval,
                                       c->set.max_spectral_radius, c->set.balance_added_mass, c->am_scale,
                                       &c->stats.spectral_radius_max, &c->stats.spectral_radius_exceeded);
    c->stats.added_mass_scale = c->am_scale;
    return SS_OK;
}

ssStatus ss_adapter_core_prestep(ssAdapterCore *c, double dt, ssError *err)
{
    /* sampled timing (subsim/adapter.h, SS_ADAPTER_TIMING_STRIDE) */
    if (c->stats.steps % SS_ADAPTER_TIMING_STRIDE != 0) return prestep(c, dt, 0, err);
    const double t0 = c->ops->clock();
    const ssStatus st = prestep(c, dt, 1, err);
    ss_adapter_timing_add(&c->timing, c->ops->clock() - t0, c->model_dt);
    c->stats.timed_steps++;
    return st;
}

void ss_adapter_core_stats(const ssAdapterCore *c, ssAdapterStats *out)
{
    *out = c->stats;
    /* the timed presteps stand for all of them */
    ss_adapter_timing_estimate(&c->timing, c->stats.steps, &out->adapter_time, &out->model_time);
}
