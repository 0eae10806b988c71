/* The backends by name, the engine handle and the integrators per engine (subsim/runner.h). */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "backend.h"

struct ssRunEngine {
    const ssRunBackend *b;
    void *impl;
    const ssModel *model;
    int copies;
    int time_phases;
};

/* ---- backends ---- */

static const ssRunBackend *const BACKENDS[] = {
    &ss_run_backend_ref,
#ifdef SUBSIM_HAVE_ODE
    &ss_run_backend_ode,
#endif
#ifdef SUBSIM_HAVE_BULLET
    &ss_run_backend_bullet,
#endif
};

const ssRunBackend *ss_run_backend(const char *name)
{
    if (!name) return NULL;
    for (size_t i = 0; i < sizeof BACKENDS / sizeof BACKENDS[0]; i++)
        if (!strcmp(BACKENDS[i]->name, name)) return BACKENDS[i];
    return NULL;
}

const char *ss_run_backend_names(void)
{
    return "ref"
#ifdef SUBSIM_HAVE_ODE
           ", ode"
#endif
#ifdef SUBSIM_HAVE_BULLET
           ", bullet"
#endif
        ;
}

const char *ss_run_backend_name(const ssRunBackend *b) { return b ? b->name : ""; }
int ss_run_backend_has_contact(const ssRunBackend *b) { return b ? b->has_contact : 0; }

/* ---- integrators per engine (whether or not the engine is built in) ---- */

int ss_run_suffix_number(const char *s, const char *prefix, int max)
{
    const size_t n = strlen(prefix);
    if (strncmp(s, prefix, n)) return 0;
    s += n;
    if (*s < '1' || *s > '9') return 0;
    long v = 0;
    for (; *s; s++) {
        if (*s < '0' || *s > '9') return 0;
        v = v * 10 + (*s - '0');
        if (v > max) return 0;
    }
    return (int)v;
}

#ifndef SUBSIM_HAVE_ODE
int ss_run_ode_quickstep_iterations(const char *integ)
{
    if (!strcmp(integ, "dworldstep")) return 0;
    if (!strcmp(integ, "quickstep")) return 20;
    const int n = ss_run_suffix_number(integ, "quickstep", 10000);
    return n > 0 ? n : -1;
}
#endif
#ifndef SUBSIM_HAVE_BULLET
int ss_run_bullet_substeps(const char *integ)
{
    if (!strcmp(integ, "stepsimulation")) return 1;
    const int n = ss_run_suffix_number(integ, "substeps", 100);
    return n > 0 ? n : -1;
}
#endif

int ss_run_integrator_valid(const char *engine, const char *integ)
{
    if (!engine || !integ) return 0;
    if (!strcmp(engine, "ref")) return !strcmp(integ, "rk4") || !strcmp(integ, "adaptive");
    if (!strcmp(engine, "ode")) return ss_run_ode_quickstep_iterations(integ) >= 0;
    if (!strcmp(engine, "bullet")) return ss_run_bullet_substeps(integ) > 0;
    return 0;
}

const char *ss_run_integrator_names(const char *engine)
{
    if (!engine) return "";
    if (!strcmp(engine, "ref")) return "rk4, adaptive";
    if (!strcmp(engine, "ode")) return "dworldstep, quickstep, quickstep<N> (N = 1..10000 sweeps)";
    if (!strcmp(engine, "bullet")) return "stepsimulation, substeps<N> (N = 1..100)";
    return "";
}

const char *ss_run_default_integrator(const char *engine)
{
    if (!engine) return NULL;
    if (!strcmp(engine, "ref")) return "rk4";
    if (!strcmp(engine, "ode")) return "dworldstep";
    if (!strcmp(engine, "bullet")) return "stepsimulation";
    return NULL;
}

void ss_run_integrator_describe(const char *engine, const char *integ, char *out, size_t n)
{
    if (n == 0) return;
    out[0] = '\0';
    if (!ss_run_integrator_valid(engine, integ)) return;
    if (!strcmp(engine, "ref")) {
        snprintf(out, n, "%s", !strcmp(integ, "rk4") ? "classical RK4, fixed step" : "Dormand-Prince 5(4), adaptive step");
    } else if (!strcmp(engine, "ode")) {
        const int it = ss_run_ode_quickstep_iterations(integ);
        if (it == 0) snprintf(out, n, "dWorldStep");
        else snprintf(out, n, "dWorldQuickStep, %d SOR sweep%s", it, it == 1 ? "" : "s");
    } else {
        const int k = ss_run_bullet_substeps(integ);
        if (k == 1) snprintf(out, n, "stepSimulation(dt, 1, dt)");
        else snprintf(out, n, "stepSimulation(dt, %d, dt/%d)", k, k);
    }
}

/* ---- the engine handle ---- */

ssRunEngineOptions ss_default_run_engine_options(void)
{
    ssRunEngineOptions o;
    memset(&o, 0, sizeof o);
    o.frame = ss_default_world_frame();
    o.copies = 1;
    o.copy_spacing[0] = o.copy_spacing[1] = 25.0;
    return o;
}

/* ssRunEngineOptions' copies, copies_per_row, copy_spacing */
static ssStatus check_copies(const ssRunBackend *b, const ssRunEngineOptions *o, ssError *err)
{
    if (o->copies < 1 || o->copies > SS_RUN_MAX_COPIES)
        return ss_error_set(err, SS_ERR_INVALID, "copies", "copies = %d: expected 1..%d", o->copies, SS_RUN_MAX_COPIES);
    if (o->copies > 1 && !b->copy_state)
        return ss_error_set(err, SS_ERR_INVALID, "copies", "copies = %d: engine %s runs one copy only", o->copies,
                            b->name);
    if (o->copies_per_row < 0 || o->copies_per_row > SS_RUN_MAX_COPIES)
        return ss_error_set(err, SS_ERR_INVALID, "copies_per_row", "copies_per_row = %d: expected 0 (one row) or 1..%d",
                            o->copies_per_row, SS_RUN_MAX_COPIES);
    for (int i = 0; i < 2; i++)
        if (!(isfinite(o->copy_spacing[i]) && fabs(o->copy_spacing[i]) <= 1e6))
            return ss_error_set(err, SS_ERR_INVALID, "copy_spacing", "copy_spacing[%d] = %g m: expected a finite offset within 1e6 m",
                                i, o->copy_spacing[i]);
    return SS_OK;
}

void ss_run_copy_offset(const ssRunEngineOptions *o, int k, double off_ned[3])
{
    const int per_row = o->copies_per_row > 0 ? o->copies_per_row : SS_RUN_MAX_COPIES;
    off_ned[0] = (double)(k / per_row) * o->copy_spacing[0];
    off_ned[1] = (double)(k % per_row) * o->copy_spacing[1];
    off_ned[2] = 0.0;
}

ssStatus ss_run_copy_start(const ssRunEngineOptions *o, int k, ssAdapterCore *c, double *x, ssError *err)
{
    ssStatus st = ss_adapter_core_state(c, x, err);
    if (st != SS_OK || k == 0) return st;
    double off[3];
    ss_run_copy_offset(o, k, off);
    for (int i = 0; i < 3; i++) x[i] += off[i];
    return ss_adapter_core_set_state(c, x, err);
}

ssRunEngine *ss_run_engine_create(const ssRunBackend *b, const ssModel *model, const ssRunEngineOptions *opt,
                                  ssError *err)
{
    if (!b || !model) {
        ss_error_set(err, SS_ERR_INVALID, b ? "model" : "engine", "%s is NULL", b ? "the model" : "the backend");
        return NULL;
    }
    const ssRunEngineOptions o = opt ? *opt : ss_default_run_engine_options();
    const char *integ = o.integrator ? o.integrator : ss_run_default_integrator(b->name);
    if (!ss_run_integrator_valid(b->name, integ)) {
        ss_error_set(err, SS_ERR_INVALID, "integrator", "'%s' is not an integrator of engine %s (%s: %s)",
                     integ ? integ : "(null)", b->name, b->name, ss_run_integrator_names(b->name));
        return NULL;
    }
    if (check_copies(b, &o, err) != SS_OK) return NULL;
    const ssScenario *sc = ss_model_scenario(model);
    if (!b->has_contact && (SS_SCENARIO_HAS_OBSTACLES(sc) || SS_SCENARIO_HAS_BODIES(sc))) {
        ss_error_set(err, SS_ERR_INVALID, "engine",
                     "scenario '%s' has %s: a contact scenario, which --engine %s cannot run (it has no contact); use "
                     "--engine ode or bullet",
                     sc->name, SS_SCENARIO_HAS_OBSTACLES(sc) ? "obstacles" : "scene bodies", b->name);
        return NULL;
    }
    ssRunEngine *e = calloc(1, sizeof *e);
    if (!e) {
        ss_error_set(err, SS_ERR_NOMEM, "engine", "out of memory");
        return NULL;
    }
    ssRunEngineOptions oi = o;
    oi.integrator = integ;
    e->b = b;
    e->model = model;
    e->copies = o.copies;
    e->time_phases = o.time_phases;
    e->impl = b->create(model, &oi, err);
    if (!e->impl) {
        free(e);
        return NULL;
    }
    return e;
}

void ss_run_engine_destroy(ssRunEngine *e)
{
    if (!e) return;
    e->b->destroy(e->impl);
    free(e);
}

const ssModel *ss_run_engine_model(const ssRunEngine *e) { return e ? e->model : NULL; }
const ssRunBackend *ss_run_engine_backend(const ssRunEngine *e) { return e ? e->b : NULL; }
static ssStatus no_engine(ssError *err) { return ss_error_set(err, SS_ERR_INVALID, "engine", "%s", "no engine (NULL)"); }

ssStatus ss_run_engine_step(ssRunEngine *e, double dt, ssError *err)
{
    if (!e) return no_engine(err);
    if (!(isfinite(dt) && dt > 0.0))
        return ss_error_set(err, SS_ERR_INVALID, "dt", "time step dt = %g s: expected a finite step > 0", dt);
    return e->b->step(e->impl, dt, err);
}
double ss_run_engine_time(const ssRunEngine *e) { return e ? e->b->time(e->impl) : (double)NAN; }
const double *ss_run_engine_state(const ssRunEngine *e) { return e ? e->b->state(e->impl) : NULL; }
ssStatus ss_run_engine_loads(ssRunEngine *e, ssLoads *out, ssError *err)
{
    if (!e) return no_engine(err);
    if (!out) return ss_error_set(err, SS_ERR_INVALID, "out", "%s", "no output (NULL)");
    return e->b->loads(e->impl, out, err);
}

void ss_run_engine_contact_now(const ssRunEngine *e, ssContactNow *out)
{
    if (!out) return;
    memset(out, 0, sizeof *out);
    if (e && e->b->contact_now) e->b->contact_now(e->impl, out);
}

int ss_run_engine_contacts(ssRunEngine *e, ssContactStats *out, ssError *err)
{
    if (!e || !out) {
        ss_error_set(err, SS_ERR_INVALID, e ? "out" : "engine", "%s", "NULL argument");
        return -1;
    }
    memset(out, 0, sizeof *out);
    if (!e->b->contacts) return 0;
    *out = *e->b->contacts(e->impl);
    /* the net buoyancy at the current state and clock, by the load path */
    ssLoads L;
    if (e->b->loads(e->impl, &L, err) != SS_OK) return -1;
    out->final_net_buoyancy = L.buoyancy - L.weight;
    return out->contact_steps > 0;
}

int ss_run_engine_contact_points(const ssRunEngine *e, double (*pf)[6], int max)
{
    if (!e || !pf || max <= 0 || !e->b->contact_points) return 0;
    int n_obst = 0;
    const int n = e->b->contact_points(e->impl, pf, max, &n_obst);
    /* the obstacles' points carry the contact law's force: the engine's split among them, scaled */
    ssContactNow now;
    ss_run_engine_contact_now(e, &now);
    if (n_obst > 0 && now.force > 0.0) {
        const double k = now.law_force / now.force;
        for (int i = 0; i < n_obst; i++)
            for (int a = 3; a < 6; a++) pf[i][a] *= k;
    }
    return n;
}

int ss_run_engine_scene(const ssRunEngine *e, ssSceneStats *out)
{
    if (!out) return 0;
    memset(out, 0, sizeof *out);
    return e && e->b->scene ? e->b->scene(e->impl, 0, out) : 0;
}

int ss_run_engine_copies(const ssRunEngine *e) { return e ? e->copies : 0; }

const double *ss_run_engine_copy_state(const ssRunEngine *e, int k)
{
    if (!e || k < 0 || k >= e->copies) return NULL;
    return k == 0 ? e->b->state(e->impl) : e->b->copy_state(e->impl, k);
}

int ss_run_engine_copy_scene(const ssRunEngine *e, int k, ssSceneStats *out)
{
    if (!out) return 0;
    memset(out, 0, sizeof *out);
    if (!e || k < 0 || k >= e->copies || !e->b->scene) return 0;
    return e->b->scene(e->impl, k, out);
}

int ss_run_engine_phase_times(const ssRunEngine *e, ssRunPhaseTimes *out)
{
    if (!out) return -1;
    memset(out, 0, sizeof *out);
    if (!e || !e->time_phases || !e->b->phase_times) return -1;
    e->b->phase_times(e->impl, out);
    return 0;
}

int ss_run_engine_times(const ssRunEngine *e, double *adapter_s, double *model_s)
{
    double a = 0.0, m = 0.0;
    int rc = -1;
    if (e && e->b->adapter_stats) {
        for (int k = 0; k < e->copies; k++) { /* summed over the copies */
            ssAdapterStats st;
            e->b->adapter_stats(e->impl, k, &st);
            a += st.adapter_time;
            m += st.model_time;
        }
        rc = 0;
    }
    if (adapter_s) *adapter_s = a;
    if (model_s) *model_s = m;
    return rc;
}

void ss_run_engine_counters(const ssRunEngine *e, long *accepted, long *rejected)
{
    long a = 0, r = 0;
    if (e->b->counters) e->b->counters(e->impl, &a, &r);
    if (accepted) *accepted = a;
    if (rejected) *rejected = r;
}

int ss_run_engine_bodies(const ssRunEngine *e, ssBodyPose *out, int max)
{
    if (!e || (!out && max > 0)) return 0;
    const double *x = e->b->state(e->impl);
    if (max > 0) {
        out[0].kind = SS_BODY_HULL;
        out[0].index = 0;
        for (int i = 0; i < 3; i++) out[0].pos[i] = x[i];
        for (int i = 0; i < 4; i++) out[0].quat[i] = x[3 + i];
    }
    const int n = e->b->scene_bodies ? e->b->scene_bodies(e->impl, max > 1 ? out + 1 : NULL, max > 1 ? max - 1 : 0) : 0;
    return 1 + n;
}

ssGuardDef ss_run_guard_def(const ssScenario *sc, const char *engine)
{
    const int ref = !engine || !strcmp(engine, "ref");
    ssGuardDef g = ss_default_guard_def(!ref ? SS_GUARD_ENGINE
                                              : sc && sc->run.integrator == SS_INTEGRATOR_ADAPTIVE ? SS_GUARD_ADAPTIVE
                                                                                                : SS_GUARD_RK4);
    if (!ref && sc) { /* the contact law's stiffness: the stiffest obstacle's */
        double k = 0.0;
        if (sc->obstacles.ice.enabled) k = fmax(k, sc->obstacles.ice.contact.stiffness);
        if (sc->obstacles.seabed.enabled) k = fmax(k, sc->obstacles.seabed.contact.stiffness);
        if (k > 0.0 && isfinite(k)) g.contact_stiffness = k;
    }
    return g;
}
