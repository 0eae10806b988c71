/* Private to the runner layer's ODE backend: the scenario's scene bodies (bodies.floes, bodies.buoy; sim.h
 * ssSceneDef) in the runner's world — floaters (subsim/ode_floater.h), their contacts, the buoy's
 * ball joint on the hull (re-anchored by the adapter), and the per-body statistics. */
#ifndef SUBSIM_RUNNER_SCENE_ODE_H
#define SUBSIM_RUNNER_SCENE_ODE_H

#include "subsim/ode.h"
#include "subsim/run_report.h"
#include "subsim/runner.h"
#include "subsim/ode_floater.h"

typedef struct OdeScene OdeScene;

/** Which copy of the scenario a scene is (ssRunEngineOptions.copies). */
typedef struct OdeSceneCopy {
    ssOdeSub *const *subs;   /**< every copy's sub: the hulls its bodies may meet (kept, must
                                  outlive the scene) */
    int n_subs;
    int copy;                /**< this scene's copy: the buoy's hull is subs[copy] */
    const double *offset;    /**< NED offset of its bodies from the scenario's positions, m
                                  (NULL: none, copy 0) */
} OdeSceneCopy;

/** Builds the bodies of sc->scene for copy cp in `world`/`space` (world gravity off: the scene
 *  applies the bodies' weights itself), frame `frame`. *out = NULL when the scenario has no
 *  bodies. */
ssStatus ode_scene_create(dWorldID world, dSpaceID space, const OdeSceneCopy *cp, const ssScenario *sc,
                          const ssWorldFrame *frame, OdeScene **out, ssError *err);
void ode_scene_destroy(OdeScene *s);
/** Before dSpaceCollide: weights, buoyancy and drag of every body; the buoy's anchor check. */
ssStatus ode_scene_prestep(OdeScene *s, double dt, ssError *err);
/** From the runner's collision callback: handles every pair with one of this scene's bodies
 *  (and any copy's hull, another scene body or an obstacle; contact joints in `group`), returns 1
 *  if the pair was the scene's, 0 otherwise. */
int ode_scene_near(OdeScene *s, dGeomID g1, dGeomID g2, dJointGroupID group, double dt);
/** After dWorldStep: statistics (energies, speeds, joint error, tension, hull work). */
void ode_scene_after_step(OdeScene *s, double dt);
/** The statistics so far (zeros when s is NULL). */
void ode_scene_stats(const OdeScene *s, ssSceneStats *out);
/** The poses of the floes, then the buoy (NED), at most max; returns how many (0 for NULL). */
int ode_scene_bodies(const OdeScene *s, ssBodyPose *out, int max);

/** The last step's hull-floe contact points for viewers (ss_run_engine_contact_points): NED
 *  point, the force on the hull, NED; at most max, returns how many were written. */
int ode_scene_contact_points(const OdeScene *s, double (*pf)[6], int max);

#endif
