/* The ODE backend of the runner layer (backend.h): its own world and space (world gravity off:
 * the hull's weight is applied by subsim), one sub (subsim/ode.h) per copy at the model's
 * initial state (offset by the copy's place), the scenario's obstacles as static geoms (the ice
 * a box, the seabed a plane; shared by the copies), the scene bodies of every copy
 * (scene_ode.c). One copy: a simple space (as ever); more: a sweep-and-prune space (ODE's hash
 * space allocates its cell lists in every dSpaceCollide). ODE is initialised per instance
 * (dInitODE2 in create, dCloseODE in destroy; ODE counts the calls, so instances may coexist).
 *
 * step(dt) = ss_ode_sub_prestep (every copy) + the scene bodies' prestep + dSpaceCollide +
 * dWorldStep(dt) (or dWorldQuickStep) + dJointGroupEmpty. The collision callback joins any
 * copy's hull geoms to the obstacles with contact joints whose surface follows the obstacle's
 * contact law (ss_ode_contact_surface_law); at most RUN_ODE_MAX_CONTACTS points per geom pair.
 * Two hulls (copies) never collide: they pass through each other. The contact force and the
 * measures are copy 0's: the joints' feedback along the world up. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "backend.h"
#include "obstacles.h"
#include "scene_ode.h"
#include "subsim/ode.h"
#include "subsim/profile.h"

/** Most contact points generated per geom pair in the collision callback. */
#define RUN_ODE_MAX_CONTACTS 16
/** Default QuickStep sweeps, ODE's own default. Measured on scenarios/ice_surfacing.yaml
 *  (subsim compare, dt 1-2 ms): from 5 sweeps on the resting contact force equals the net
 *  buoyancy to 1e-5 (1 sweep: 0.2 % off); the largest depth difference from dWorldStep falls
 *  from 8 mm (1 sweep) to 0.2-0.6 mm (5) and 0.05-0.15 mm (20), and no lower with 50 or 200
 *  sweeps (most likely because up to 16 points per geom pair make the contact LCP's solution
 *  non-unique, and the two solvers share the load among them differently). In free motion
 *  (no joints) QuickStep and dWorldStep give the same trajectory to the last bit. */
#define RUN_ODE_QUICKSTEP_ITERATIONS 20
#define RUN_ODE_QUICKSTEP_MAX 10000
#define MAX_JOINTS (4 * SS_ODE_MAX_GEOMS * RUN_ODE_MAX_CONTACTS)

typedef struct OdeBackend {
    dWorldID world;
    dSpaceID space;
    int quick_iterations;          /* 0: dWorldStep; > 0: dWorldQuickStep with that many sweeps */
    int n_copies;                  /* ssRunEngineOptions.copies */
    int time_phases;               /* ssRunEngineOptions.time_phases */
    ssRunPhaseTimes phases;
    ssOdeSub *sub[SS_RUN_MAX_COPIES];      /* copy k's sub; the queries read copy 0's */
    double x[SS_RUN_MAX_COPIES][SS_MAX_STATE];
    RunObstacles ob;
    dGeomID obst[RUN_N_OBST];      /* 0 when absent */
    dJointGroupID contacts;
    dJointFeedback fb[MAX_JOINTS];
    int fb_obst[MAX_JOINTS];       /* copy 0's obstacle contacts (the others have no feedback) */
    int fb_hull2[MAX_JOINTS];      /* 1: the hull is the joint's second body (force in f2) */
    double cpos[MAX_JOINTS][3];    /* contact point, engine world (ss_run_engine_contact_points) */
    int n_joints;
    double dt;                     /* the step */
    ssStatus cb_status;
    ssError cb_err;
    ssContactNow now;
    ssContactStats stats;
    OdeScene *scene[SS_RUN_MAX_COPIES]; /* copy k's bodies.floes / bodies.buoy (scene_ode.c); NULL if none */
    ssFrameMap map;                /* the sub's world frame (contact points in NED) */
} OdeBackend;

int ss_run_ode_quickstep_iterations(const char *integ)
{
    if (!strcmp(integ, "dworldstep")) return 0;
    if (!strcmp(integ, "quickstep")) return RUN_ODE_QUICKSTEP_ITERATIONS;
    const int n = ss_run_suffix_number(integ, "quickstep", RUN_ODE_QUICKSTEP_MAX);
    return n > 0 ? n : -1;
}

static void destroy(void *self)
{
    OdeBackend *r = self;
    if (!r) return;
    for (int k = 0; k < r->n_copies; k++) ode_scene_destroy(r->scene[k]);
    for (int k = 0; k < r->n_copies; k++) ss_ode_sub_destroy(r->sub[k]);
    for (int k = 0; k < RUN_N_OBST; k++)
        if (r->obst[k]) dGeomDestroy(r->obst[k]);
    if (r->contacts) dJointGroupDestroy(r->contacts);
    run_obstacles_free(&r->ob);
    if (r->space) dSpaceDestroy(r->space);
    if (r->world) dWorldDestroy(r->world);
    free(r);
    dCloseODE();
}

/* The obstacles as static geoms (no body), in the engine world. */
static ssStatus setup_obstacles(OdeBackend *r, const ssScenario *sc, const ssOdeDef *def, ssError *err)
{
    ssStatus st = run_obstacles_init(&r->ob, sc, &def->frame, &def->adapter, err);
    if (st != SS_OK || !r->ob.any) return st;
    r->contacts = dJointGroupCreate(0);
    if (!r->contacts) return ss_error_set(err, SS_ERR_NOMEM, "engine", "out of memory creating the contact group");
    const double *up = r->ob.up;
    if (r->ob.has[RUN_OBST_SEABED]) r->obst[RUN_OBST_SEABED] = dCreatePlane(r->space, up[0], up[1], up[2], r->ob.seabed_h);
    if (r->ob.has[RUN_OBST_ICE]) {
        const double *h = r->ob.ice_half, *c = r->ob.ice_center;
        r->obst[RUN_OBST_ICE] = dCreateBox(r->space, 2.0 * h[0], 2.0 * h[1], 2.0 * h[2]);
        dGeomSetPosition(r->obst[RUN_OBST_ICE], c[0], c[1], c[2]);
    }
    return SS_OK;
}

/* the copy whose hull owns geom g, -1 if none */
static int hull_copy(const OdeBackend *r, dGeomID g)
{
    for (int k = 0; k < r->n_copies; k++)
        if (ss_ode_sub_owns_geom(r->sub[k], g)) return k;
    return -1;
}

static void near_cb(void *data, dGeomID g1, dGeomID g2)
{
    OdeBackend *r = data;
    if (r->cb_status != SS_OK) return;
    for (int k = 0; k < r->n_copies; k++)
        if (r->scene[k] && ode_scene_near(r->scene[k], g1, g2, r->contacts, r->dt)) return;
    int k1 = -1, k2 = -1;
    for (int k = 0; k < RUN_N_OBST; k++) {
        if (r->obst[k] && g1 == r->obst[k]) k1 = k;
        if (r->obst[k] && g2 == r->obst[k]) k2 = k;
    }
    const int ob = k1 >= 0 ? k1 : k2;
    dGeomID hull = k1 >= 0 ? g2 : g1;
    if ((k1 >= 0) == (k2 >= 0)) return;
    const int copy = hull_copy(r, hull);
    if (copy < 0) return;
    dContact c[RUN_ODE_MAX_CONTACTS];
    memset(c, 0, sizeof c);
    const int n = dCollide(g1, g2, RUN_ODE_MAX_CONTACTS, &c[0].geom, sizeof(dContact));
    if (n <= 0) return;
    dSurfaceParameters sp; /* the obstacle's contact law, the same as Bullet's */
    ss_ode_contact_surface_law(&r->ob.law[ob], r->dt, n, r->ob.law[ob].friction, &sp); /* the law's friction too */
    dBodyID b1 = dGeomGetBody(g1), b2 = dGeomGetBody(g2);
    for (int i = 0; i < n && (copy > 0 || r->n_joints < MAX_JOINTS); i++) {
        c[i].surface = sp;
        dJointID j = dJointCreateContact(r->world, r->contacts, &c[i]);
        dJointAttach(j, b1, b2);
        if (copy > 0) continue; /* the forces and measures are copy 0's */
        dJointSetFeedback(j, &r->fb[r->n_joints]);
        r->fb_obst[r->n_joints] = ob;
        for (int k = 0; k < 3; k++) r->cpos[r->n_joints][k] = c[i].geom.pos[k];
        r->fb_hull2[r->n_joints] = b1 == 0;
        r->n_joints++;
    }
}

/* After the stepper: contact forces from the joint feedback, the engine-neutral measures. */
static void contact_measure(OdeBackend *r)
{
    double f[RUN_N_OBST][3] = {{0}};
    for (int i = 0; i < r->n_joints; i++) {
        /* the obstacle has no body: the hull's force is f1 or f2 by the attach order */
        const dReal *fh = r->fb_hull2[i] ? r->fb[i].f2 : r->fb[i].f1;
        for (int a = 0; a < 3; a++) f[r->fb_obst[i]][a] += fh[a];
    }
    const double *up = r->ob.up;
    double fn[RUN_N_OBST];
    for (int k = 0; k < RUN_N_OBST; k++) fn[k] = fabs(f[k][0] * up[0] + f[k][1] * up[1] + f[k][2] * up[2]);
    r->now.force = fn[RUN_OBST_ICE] + fn[RUN_OBST_SEABED];
    r->now.ice_force = fn[RUN_OBST_ICE];
    r->now.seabed_force = fn[RUN_OBST_SEABED];
    r->now.points = r->n_joints;
    run_obstacles_measure(&r->ob, ss_ode_sub_shape_points(r->sub[0], r->ob.pts, RUN_MAX_POINTS), r->dt, &r->now);
    run_contact_stats_add(&r->stats, &r->now);
}

static void *create(const ssModel *model, const ssRunEngineOptions *o, ssError *err)
{
    OdeBackend *r = calloc(1, sizeof *r);
    if (!r) {
        ss_error_set(err, SS_ERR_NOMEM, "engine", "out of memory creating the ODE engine");
        return NULL;
    }
    r->quick_iterations = ss_run_ode_quickstep_iterations(o->integrator ? o->integrator : "dworldstep");
    r->n_copies = o->copies;
    r->time_phases = o->time_phases;
    dInitODE2(0); /* matched by dCloseODE in destroy */
    r->world = dWorldCreate();
    r->space = r->n_copies > 1 ? dSweepAndPruneSpaceCreate(0, dSAP_AXES_XYZ) : dSimpleSpaceCreate(0);
    dWorldSetGravity(r->world, 0, 0, 0);
    if (r->quick_iterations > 0) dWorldSetQuickStepNumIterations(r->world, r->quick_iterations);
    ssOdeDef def = ss_default_ode_def();
    def.frame = o->frame;
    const ssScenario *sc = ss_model_scenario(model);
    if (ss_frame_map_init(&r->map, &def.frame, sc->env.sea_level_z, err) != SS_OK) {
        destroy(r);
        return NULL;
    }
    ssStatus st = SS_OK;
    for (int k = 0; k < r->n_copies && st == SS_OK; k++) {
        r->sub[k] = ss_ode_sub_create(r->world, r->space, model, &def, err);
        st = r->sub[k] ? ss_run_copy_start(o, k, ss_ode_sub_core(r->sub[k]), r->x[k], err) : SS_ERR_INVALID;
    }
    if (st == SS_OK) st = setup_obstacles(r, sc, &def, err);
    for (int k = 0; k < r->n_copies && st == SS_OK; k++) {
        double off[3];
        ss_run_copy_offset(o, k, off);
        const OdeSceneCopy cp = {r->sub, r->n_copies, k, k > 0 ? off : NULL};
        st = ode_scene_create(r->world, r->space, &cp, sc, &def.frame, &r->scene[k], err);
    }
    if (st != SS_OK) {
        destroy(r);
        return NULL;
    }
    return r;
}

/* the phase clock: adds the time since *t0 to *acc and restarts it (only with time_phases) */
static void phase_lap(const OdeBackend *r, double *t0, double *acc)
{
    if (!r->time_phases) return;
    const double t = ss_profile_now();
    *acc += t - *t0;
    *t0 = t;
}

static ssStatus step(void *self, double dt, ssError *err)
{
    OdeBackend *r = self;
    double t0 = r->time_phases ? ss_profile_now() : 0.0;
    ssStatus st = SS_OK;
    for (int k = 0; k < r->n_copies && st == SS_OK; k++) st = ss_ode_sub_prestep(r->sub[k], dt, err);
    if (st != SS_OK) return st;
    phase_lap(r, &t0, &r->phases.subs_s);
    r->n_joints = 0;
    r->dt = dt;
    int any_scene = 0;
    for (int k = 0; k < r->n_copies; k++) {
        if (!r->scene[k]) continue;
        any_scene = 1;
        if ((st = ode_scene_prestep(r->scene[k], dt, err)) != SS_OK) return st;
    }
    phase_lap(r, &t0, &r->phases.floaters_s);
    if (r->contacts || any_scene) {
        r->cb_status = SS_OK;
        dSpaceCollide(r->space, r, near_cb);
        if (r->cb_status != SS_OK) {
            if (r->contacts) dJointGroupEmpty(r->contacts);
            if (err) *err = r->cb_err;
            return r->cb_status;
        }
    }
    phase_lap(r, &t0, &r->phases.collide_s);
    const int quick = r->quick_iterations > 0;
    if (!(quick ? dWorldQuickStep(r->world, dt) : dWorldStep(r->world, dt)))
        return ss_error_set(err, SS_ERR_NOMEM, "engine", "%s failed (out of memory for its work area)",
                            quick ? "dWorldQuickStep" : "dWorldStep");
    if (r->contacts) {
        contact_measure(r);
        dJointGroupEmpty(r->contacts);
    }
    for (int k = 0; k < r->n_copies; k++)
        if (r->scene[k]) ode_scene_after_step(r->scene[k], dt);
    phase_lap(r, &t0, &r->phases.solver_s);
    for (int k = 0; k < r->n_copies && st == SS_OK; k++) st = ss_adapter_core_state(ss_ode_sub_core(r->sub[k]), r->x[k], err);
    return st;
}

static const ssContactStats *contacts(const void *self) { return &((const OdeBackend *)self)->stats; }

static void contact_now(const void *self, ssContactNow *out) { *out = ((const OdeBackend *)self)->now; }

static void adapter_stats(const void *self, int copy, ssAdapterStats *out)
{
    ss_ode_sub_stats(((const OdeBackend *)self)->sub[copy], out);
}

static double time_of(const void *self) { return ss_adapter_core_time(ss_ode_sub_core(((const OdeBackend *)self)->sub[0])); }
static const double *state_of(const void *self) { return ((const OdeBackend *)self)->x[0]; }
static const double *copy_state(const void *self, int k) { return ((const OdeBackend *)self)->x[k]; }
static void phase_times(const void *self, ssRunPhaseTimes *out) { *out = ((const OdeBackend *)self)->phases; }
static ssStatus loads(void *self, ssLoads *out, ssError *err) { return ss_adapter_core_loads(ss_ode_sub_core(((OdeBackend *)self)->sub[0]), out, err); }

static int scene(const void *self, int copy, ssSceneStats *out)
{
    const OdeBackend *r = self;
    ode_scene_stats(r->scene[copy], out);
    return r->scene[copy] ? 1 : 0;
}

static int scene_bodies(const void *self, ssBodyPose *out, int max)
{
    const OdeBackend *r = self;
    return ode_scene_bodies(r->scene[0], out, max);
}

/* the obstacles' contact joints (their feedback is kept after the group is emptied), then the
 * scene's hull-floe contacts */
static int contact_points(const void *self, double (*pf)[6], int max, int *n_obstacle)
{
    const OdeBackend *r = self;
    int n = 0;
    for (int i = 0; i < r->n_joints && n < max; i++, n++) {
        const dReal *fh = r->fb_hull2[i] ? r->fb[i].f2 : r->fb[i].f1;
        const double fe[3] = {fh[0], fh[1], fh[2]};
        ss_frame_pos_to_ned(&r->map, r->cpos[i], pf[n]);
        ss_frame_vec_to_ned(&r->map, fe, pf[n] + 3);
    }
    *n_obstacle = n;
    return n + ode_scene_contact_points(r->scene[0], pf + n, max - n);
}

const ssRunBackend ss_run_backend_ode = {"ode", 1, create, destroy, step, time_of, state_of, loads,
                                         contact_now, contacts, scene, adapter_stats, scene_bodies, NULL,
                                         contact_points, copy_state, phase_times};
