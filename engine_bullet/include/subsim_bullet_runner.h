/* The Bullet engine as the CLI's runner sees it (apps/runner.h, RunnerEngine): each instance owns
 * a Bullet world made by ss_bullet_world_create (gravity 0, z up, sea at z = 0; nothing else in
 * it but the scenario's obstacles, if any) and one subsim submarine (subsim_bullet.h) at the model's initial state.
 *
 * step(dt) = stepSimulation(dt, 1, dt): exactly one internal substep of dt, in which the adapter's
 * pre-tick dispatcher applies the loads. state() points at the instance's copy of sim.h's state
 * vector, refreshed by create and step. No Bullet or C++ type appears here. */
#ifndef SUBSIM_BULLET_RUNNER_H
#define SUBSIM_BULLET_RUNNER_H

#include "subsim/sim.h"

#ifdef __cplusplus
extern "C" {
#endif

void *ss_bullet_runner_create(const ssModel *model, ssError *err);
void ss_bullet_runner_destroy(void *self);
ssStatus ss_bullet_runner_step(void *self, double dt, ssError *err);
double ss_bullet_runner_time(const void *self);
const double *ss_bullet_runner_state(const void *self);
ssStatus ss_bullet_runner_loads(void *self, ssLoads *out, ssError *err);
/** Contact statistics of the run so far with the scenario's obstacles (the ice as a static box,
 *  the seabed as a static plane, in the runner's world; same meaning as sim.h's ssContactStats
 *  and the ODE runner's): final_net_buoyancy by the load path at the current state. Returns 1
 *  when contacts occurred, 0 when none, -1 if the load path failed. */
int ss_bullet_runner_contacts(const void *self, ssContactStats *out);
/** After the last step: total normal contact force on the hull (N, along the world up),
 *  geometric penetration (m) and the number of contact points. NULL outputs are skipped. */
void ss_bullet_runner_contact_now(const void *self, double *force_n, double *penetration_m, int *n_points);

/** Wall time spent in the adapter's substep work so far (adapter_s, s; the load path included)
 *  and the part of it inside the load path (model_s, s). 0 on success, -1 for a NULL runner. */
int ss_bullet_runner_stats(const void *self, double *adapter_s, double *model_s);

/** Scene statistics (sim.h ssSceneStats) so far: the scenario's bodies (bodies.floes,
 *  bodies.buoy) live in the runner's world as floaters on world-helper bodies with their own
 *  gravity, colliding through Bullet with the hull, each other and the obstacles (their contacts
 *  with the hull count in the hull's contact statistics); the buoy hangs on a
 *  btPoint2PointConstraint at its hull point (ss_bullet_sub_attach_constraint). hull_work is -1
 *  (not measured). Returns 1 if the scenario has bodies, 0 if not (out zeroed). */
int ss_bullet_runner_scene(const void *self, ssSceneStats *out);

#ifdef __cplusplus
}
#endif

#endif /* SUBSIM_BULLET_RUNNER_H */
