/* Private to the runner layer: the scene plan — every scene body of a scenario (bodies.floes,
 * bodies.buoy; sim.h ssSceneDef) worked out once, engine-neutrally, in an engine's world (its
 * ssFrameMap) for one copy (ssRunEngineOptions.copies): the floes' centres, edges, masses and
 * floater defs, the buoy's mass, radius, hull point, tether and floater def, up and gravity. The
 * engine scene builders (scene_ode.c, scene_bullet.c) only turn it into their bodies, shapes and
 * joints (the inertia, the geoms, the contact handling stay theirs). */
#ifndef SUBSIM_RUNNER_SCENE_PLAN_H
#define SUBSIM_RUNNER_SCENE_PLAN_H

#include "subsim/adapter.h"
#include "subsim/floater.h"
#include "subsim/runner.h"

/* One floe, level (body axes = engine world axes). */
typedef struct RunPlanFloe {
    double center[3];     /* engine world, m */
    double L[3], half[3]; /* edge lengths and half extents along the engine axes, m */
    double mass;          /* kg */
    ssFloaterDef def;     /* box of edges L, tuned (run_plan_tune) */
} RunPlanFloe;

/* The tethered buoy (bodies.buoy). */
typedef struct RunPlanBuoy {
    int enabled;
    double mass, radius;     /* kg, m */
    double hull_point[3];    /* the tether's hull point, FRD from O, m (the scenario's) */
    double hull_point_e[3];  /* the same in engine hull axes, m */
    double tether[3];        /* the buoy's place from the hull point: tether_length * up, engine world, m */
    ssFloaterDef def;        /* sphere of the radius, tuned (run_plan_tune) */
} RunPlanBuoy;

typedef struct RunScenePlan {
    ssFrameMap map;       /* the engine world's */
    double up[3];         /* engine world up, unit */
    double g;             /* gravity, m/s^2 */
    double gvec[3];       /* gravity vector, engine world: -g up */
    double sea_z;         /* NED z of the calm sea, m */
    int n_floes;
    RunPlanFloe floe[SS_MAX_FLOES];
    RunPlanBuoy buoy;
} RunScenePlan;

/* The plan of sc's scene bodies in the world of `map`, offset by offset_ned (NED, m; NULL: none,
 * copy 0). */
void run_scene_plan(RunScenePlan *p, const ssScenario *sc, const ssFrameMap *map, const double *offset_ned);
/* Copies the plan's tuning of a floater def (grid, water, gravity, sea level, current, drag and
 * damping) from `from` onto d, keeping d's shape (an engine's def from its body's shape). */
void run_plan_tune(ssFloaterDef *d, const ssFloaterDef *from);

#endif
