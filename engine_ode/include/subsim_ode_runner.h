/* The ODE engine as the CLI's runner sees it (apps/runner.h, RunnerEngine): each instance owns
 * an ODE world (world gravity off: the hull's weight is applied by subsim; nothing else lives in
 * it), a simple space holding the hull's geoms, and one subsim submarine (subsim_ode.h) at the
 * model's initial state, z up, sea at z = 0. ODE is initialised per instance (dInitODE2 in
 * create, dCloseODE in destroy; ODE counts the calls, so instances may coexist).
 *
 * step(dt) = ss_ode_sub_prestep + dSpaceCollide + dWorldStep(dt) + dJointGroupEmpty. When the
 * scenario has obstacles (sim.h ssObstaclesDef) they are static geoms in the space (the ice a
 * box, the seabed a plane) and the collision callback joins the hull's geoms to them with contact
 * joints whose surface comes from ss_ode_sub_contact_surface (softness from the hull's engine
 * mass and dt, engines.md); at most SS_ODE_RUNNER_MAX_CONTACTS points per geom pair.
 * state() points at the instance's copy of sim.h's state vector, refreshed by create and step.
 * No ODE type appears here, so the CLI does not need ODE's headers. */
#ifndef SUBSIM_ODE_RUNNER_H
#define SUBSIM_ODE_RUNNER_H

#include "subsim/sim.h"

#ifdef __cplusplus
extern "C" {
#endif

void *ss_ode_runner_create(const ssModel *model, ssError *err);
void ss_ode_runner_destroy(void *self);
ssStatus ss_ode_runner_step(void *self, double dt, ssError *err);
double ss_ode_runner_time(const void *self);
const double *ss_ode_runner_state(const void *self);
ssStatus ss_ode_runner_loads(void *self, ssLoads *out, ssError *err);

#define SS_ODE_RUNNER_MAX_CONTACTS 16

/** Contact statistics so far (sim.h); final_net_buoyancy evaluates the loads now. Returns 1 if
 *  any contact occurred, 0 if none (stats still filled), -1 on error. */
int ss_ode_runner_contacts(void *self, ssContactStats *out, ssError *err);
/** The last step's contacts: total normal force of the obstacles on the hull (N), the
 *  penetration (m, >= 0: the engine-independent libccd ruler of subsim_contact.h over the hull's
 *  convex pieces when built with it, ss_ode_runner_has_ruler; otherwise the deepest shape vertex
 *  beyond an obstacle surface, from the geometry), contact points (-), and the same force split
 *  per obstacle (ice, seabed), N. Any pointer may be NULL. ssContactStats.max_penetration is the
 *  maximum of the same measure. */
void ss_ode_runner_contact_now(const void *self, double *force_n, double *penetration_m,
                               int *n_points, double *ice_force_n, double *seabed_force_n);
/** 1 if the runner measures penetration with the libccd ruler (subsim_contact), 0 if not. */
int ss_ode_runner_has_ruler(void);
/** Both penetration measures, m: the ruler's and the geometric one (deepest shape vertex),
 *  at the last step and the maximum so far; the ruler's are -1 without the ruler. Any pointer
 *  may be NULL. A cross-check: for these polytopes against a box or plane they agree. */
void ss_ode_runner_penetration_check(const void *self, double *ruler_now, double *geom_now,
                                     double *ruler_max, double *geom_max);
/** Wall time so far in the sub's prestep (adapter_s, the whole ss_ode_sub_prestep) and in
 *  common/'s load path inside it (model_s), s (ssOdeStats adapter_time, model_time; the
 *  adapter's own share is adapter_s - model_s). Returns 0, -1 on a NULL runner. */
int ss_ode_runner_stats(const void *self, double *adapter_s, double *model_s);

/** Scene statistics (sim.h ssSceneStats: floes, buoy) so far. The scenario's bodies (bodies.floes,
 *  bodies.buoy) live in the runner's world as floaters (subsim_ode_floater.h) with their weights
 *  applied by the runner, colliding with the hull, each other and the obstacles; the buoy hangs on
 *  a ball joint at its hull point (ss_ode_sub_attach_joint). Returns 1 if the scenario has bodies,
 *  0 if not (out zeroed). */
int ss_ode_runner_scene(const void *self, ssSceneStats *out);

#ifdef __cplusplus
}
#endif

#endif /* SUBSIM_ODE_RUNNER_H */
