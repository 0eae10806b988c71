/* The Bullet backend of the runner layer (backend.h): a world made by ss_bullet_world_create
 * (gravity 0, z up, sea at z = 0), one sub (subsim/bullet.h) per copy at the model's initial
 * state (offset by the copy's place), the scenario's obstacles (the ice a static btBoxShape, the
 * seabed a static btStaticPlaneShape; shared by the copies) and every copy's scene bodies
 * (scene_bullet.c). Bullet collides every body with every other, so two copies' hulls that meet
 * collide with Bullet's defaults (friction 0.5, restitution 0); the contact measures are copy 0's.
 *
 * step(dt) = N calls stepSimulation(dt/N, 1, dt/N), N = the integrator's substeps (default 1):
 * exactly N internal substeps of dt/N, in each of which the adapter's pre-tick dispatcher applies
 * the loads. Bullet's own accumulator (one call stepSimulation(dt, N, dt/N)) would, for some
 * (dt, N), lose a substep to rounding (dt 0.001 s, N 61: 0.001 / (0.001 / 61) < 61 in double
 * precision); in this world (gravity 0, no kinematic bodies, the hull's forces set afresh in
 * every substep) the N calls make the same internal steps as one call. The contact measures are
 * taken after every internal substep (contact_steps counts substeps; the peak force and the
 * deepest penetration are over all of them); the step's force is its impulse over dt, the mean
 * over its substeps. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "backend.h"
#include "obstacles.h"
#include "scene_bullet.h"
#include "subsim/bullet.h"
#include "subsim/profile.h"

#define RUN_BULLET_MAX_SUBSTEPS 100

typedef struct BulletBackend {
    ssBulletWorld *world;
    ssBulletSub *sub[SS_RUN_MAX_COPIES];   /* copy k's sub; the queries read copy 0's */
    const ssModel *model;
    int substeps;
    int n_copies;                          /* ssRunEngineOptions.copies */
    int time_phases;                       /* ssRunEngineOptions.time_phases */
    double world_step_s;                   /* wall time in stepSimulation (time_phases) */
    double x[SS_RUN_MAX_COPIES][SS_MAX_STATE];
    RunObstacles ob;
    ssContactNow now;
    ssContactStats stats;
    BulletScene *scene[SS_RUN_MAX_COPIES]; /* copy k's bodies.floes / bodies.buoy (scene_bullet.c); NULL if none */
    ssFrameMap map;           /* the sub's world frame (contact points in NED) */
} BulletBackend;

int ss_run_bullet_substeps(const char *integ)
{
    if (!strcmp(integ, "stepsimulation")) return 1;
    const int n = ss_run_suffix_number(integ, "substeps", RUN_BULLET_MAX_SUBSTEPS);
    return n > 0 ? n : -1;
}

static ssStatus setup_obstacles(BulletBackend *r, const ssBulletDef *def, ssError *err)
{
    ssStatus st = run_obstacles_init(&r->ob, ss_model_scenario(r->model), &def->frame, &def->adapter, err);
    if (st != SS_OK || !r->ob.any) return st;
    /* each obstacle with its contact law (the same as ODE's: subsim/sim.h ssContactLaw) */
    if (r->ob.has[RUN_OBST_SEABED]) {
        int k = -1;
        if ((st = ss_bullet_world_add_static_plane(r->world, r->ob.up, r->ob.seabed_h, &k, err)) != SS_OK) return st;
        if ((st = ss_bullet_world_set_contact_law(r->world, k, &r->ob.law[RUN_OBST_SEABED], err)) != SS_OK) return st;
    }
    if (r->ob.has[RUN_OBST_ICE]) {
        int k = -1;
        if ((st = ss_bullet_world_add_box(r->world, r->ob.ice_half, 0.0, r->ob.ice_center, &k, err)) != SS_OK) return st;
        if ((st = ss_bullet_world_set_contact_law(r->world, k, &r->ob.law[RUN_OBST_ICE], err)) != SS_OK) return st;
    }
    return SS_OK;
}

/* After a substep of h: contact force from the manifolds, the engine-neutral measures. */
static void contact_measure(BulletBackend *r, double h)
{
    ssBulletContacts bc;
    ss_bullet_sub_contacts(r->sub[0], &bc);
    const double *up = r->ob.up;
    r->now.force = fabs(bc.force_w[0] * up[0] + bc.force_w[1] * up[1] + bc.force_w[2] * up[2]);
    r->now.points = bc.points;
    r->now.ice_force = r->ob.has[RUN_OBST_ICE] ? r->now.force : 0.0;
    r->now.seabed_force = r->ob.has[RUN_OBST_ICE] ? 0.0 : r->now.force;
    run_obstacles_measure(&r->ob, ss_bullet_sub_shape_points(r->sub[0], r->ob.pts, RUN_MAX_POINTS), h, &r->now);
    run_contact_stats_add(&r->stats, &r->now);
}

static void destroy(void *self)
{
    BulletBackend *r = self;
    if (!r) return;
    for (int k = 0; k < r->n_copies; k++) bullet_scene_destroy(r->scene[k]);
    for (int k = 0; k < r->n_copies; k++) ss_bullet_sub_destroy(r->sub[k]);
    ss_bullet_world_destroy(r->world);
    run_obstacles_free(&r->ob);
    free(r);
}

static void *create(const ssModel *model, const ssRunEngineOptions *o, ssError *err)
{
    BulletBackend *r = calloc(1, sizeof *r);
    if (!r) {
        ss_error_set(err, SS_ERR_NOMEM, "engine", "out of memory creating the Bullet engine");
        return NULL;
    }
    r->world = ss_bullet_world_create(NULL, err);
    if (!r->world) {
        free(r);
        return NULL;
    }
    r->model = model;
    r->n_copies = o->copies;
    r->time_phases = o->time_phases;
    r->substeps = ss_run_bullet_substeps(o->integrator ? o->integrator : "stepsimulation");
    ssBulletDef def = ss_default_bullet_def();
    def.frame = o->frame;
    if (ss_frame_map_init(&r->map, &def.frame, ss_model_scenario(model)->env.sea_level_z, err) != SS_OK) {
        destroy(r);
        return NULL;
    }
    ssStatus st = SS_OK;
    for (int k = 0; k < r->n_copies && st == SS_OK; k++) {
        r->sub[k] = ss_bullet_sub_create(ss_bullet_world_handle(r->world), model, &def, err);
        st = r->sub[k] ? ss_run_copy_start(o, k, ss_bullet_sub_core(r->sub[k]), r->x[k], err) : SS_ERR_INVALID;
    }
    if (st == SS_OK) st = setup_obstacles(r, &def, err);
    for (int k = 0; k < r->n_copies && st == SS_OK; k++) {
        double off[3];
        ss_run_copy_offset(o, k, off);
        st = bullet_scene_create(r->world, r->sub[k], ss_model_scenario(model), &def.frame, k > 0 ? off : NULL,
                                 &r->scene[k], err);
    }
    if (st != SS_OK) {
        destroy(r);
        return NULL;
    }
    return r;
}

static ssStatus step(void *self, double dt, ssError *err)
{
    BulletBackend *r = self;
    if (!(isfinite(dt) && dt > 0.0))
        return ss_error_set(err, SS_ERR_INVALID, "dt", "time step dt = %g s: expected a finite step > 0", dt);
    /* N substeps of h = dt/N, one stepSimulation(h, 1, h) each (the top of the file says why) */
    const double h = r->substeps == 1 ? dt : dt / r->substeps;
    double fsum = 0.0;
    for (int k = 0; k < r->substeps; k++) {
        int n = 0;
        const double t0 = r->time_phases ? ss_profile_now() : 0.0;
        ssStatus st = ss_bullet_world_step(r->world, h, 1, h, &n, err);
        if (r->time_phases) r->world_step_s += ss_profile_now() - t0;
        if (st != SS_OK) return st;
        for (int c = 0; c < r->n_copies && st == SS_OK; c++) st = ss_bullet_sub_error(r->sub[c], err);
        if (st != SS_OK) return st;
        if (n != 1)
            return ss_error_set(err, SS_ERR_NUMERIC, "engine", "stepSimulation(%g, 1, %g) took %d substeps, expected 1", h, h, n);
        if (r->ob.any) { /* every substep: the peak force and depth over all of them */
            contact_measure(r, h);
            fsum += r->now.force;
        }
    }
    if (r->ob.any && r->substeps > 1) { /* the step's force: its impulse over dt, the substeps' mean */
        r->now.force = fsum / r->substeps;
        r->stats.final_contact_force = r->now.force;
    }
    ssStatus st = SS_OK;
    for (int k = 0; k < r->n_copies && st == SS_OK; k++)
        if (r->scene[k]) st = bullet_scene_after_step(r->scene[k], dt, err);
    for (int k = 0; k < r->n_copies && st == SS_OK; k++) st = ss_adapter_core_state(ss_bullet_sub_core(r->sub[k]), r->x[k], err);
    return st;
}

static const ssContactStats *contacts(const void *self) { return &((const BulletBackend *)self)->stats; }

static void contact_now(const void *self, ssContactNow *out) { *out = ((const BulletBackend *)self)->now; }

static void adapter_stats(const void *self, int copy, ssAdapterStats *out)
{
    ss_bullet_sub_stats(((const BulletBackend *)self)->sub[copy], out);
}

static double time_of(const void *self) { return ss_adapter_core_time(ss_bullet_sub_core(((const BulletBackend *)self)->sub[0])); }
static const double *state_of(const void *self) { return ((const BulletBackend *)self)->x[0]; }
static const double *copy_state(const void *self, int k) { return ((const BulletBackend *)self)->x[k]; }
static ssStatus loads(void *self, ssLoads *out, ssError *err)
{
    return ss_adapter_core_loads(ss_bullet_sub_core(((BulletBackend *)self)->sub[0]), out, err);
}

/* inside stepSimulation: the floaters (their own clock) and the subs (the adapter's); the rest
 * is Bullet's collision and solver, which cannot be told apart from outside */
static void phase_times(const void *self, ssRunPhaseTimes *out)
{
    const BulletBackend *r = self;
    memset(out, 0, sizeof *out);
    for (int k = 0; k < r->n_copies; k++) {
        ssAdapterStats st;
        ss_bullet_sub_stats(r->sub[k], &st);
        out->subs_s += st.adapter_time;
        out->floaters_s += bullet_scene_floater_time(r->scene[k]);
    }
    out->collide_s = NAN;
    out->solver_s = r->world_step_s - out->subs_s - out->floaters_s;
}

static int scene(const void *self, int copy, ssSceneStats *out)
{
    const BulletBackend *r = self;
    bullet_scene_stats(r->scene[copy], out);
    return r->scene[copy] ? 1 : 0;
}

static int scene_bodies(const void *self, ssBodyPose *out, int max)
{
    return bullet_scene_bodies(((const BulletBackend *)self)->scene[0], out, max);
}

/* every manifold point on the hull (obstacles and floes alike: the obstacles' alone without
 * scene bodies) */
static int contact_points(const void *self, double (*pf)[6], int max, int *n_obstacle)
{
    const BulletBackend *r = self;
    const int n = ss_bullet_sub_contact_points(r->sub[0], pf, max);
    for (int i = 0; i < n; i++) {
        double p[3], f[3];
        ss_frame_pos_to_ned(&r->map, pf[i], p);
        ss_frame_vec_to_ned(&r->map, pf[i] + 3, f);
        for (int k = 0; k < 3; k++) {
            pf[i][k] = p[k];
            pf[i][3 + k] = f[k];
        }
    }
    *n_obstacle = r->scene[0] ? 0 : n;
    return n;
}

const ssRunBackend ss_run_backend_bullet = {"bullet", 1, create, destroy, step, time_of, state_of, loads,
                                            contact_now, contacts, scene, adapter_stats, scene_bodies, NULL,
                                            contact_points, copy_state, phase_times};
