/* Private to the runner layer: the scenario's obstacles (ice box, seabed plane) in an engine
 * world, engine-neutral, and the measures every contact backend takes after a step: the
 * penetration of the hull's collision pieces (the libccd ruler when built, else the deepest
 * vertex), the signed gap and its rate along each obstacle's normal, and the contact law's force. */
#ifndef SUBSIM_RUNNER_OBSTACLES_H
#define SUBSIM_RUNNER_OBSTACLES_H

#include "subsim/adapter_core.h"
#include "subsim/floater.h"
#include "subsim/runner.h"

enum { RUN_OBST_ICE = 0, RUN_OBST_SEABED = 1, RUN_N_OBST = 2 };
/* hull pieces: the hull shape, the casing box, the sail box */
#define RUN_MAX_PIECES 3

typedef struct RunObstacles {
    int any;                      /* the scenario has an obstacle */
    int has[RUN_N_OBST];          /* ice, seabed */
    ssContactLaw law[RUN_N_OBST]; /* the contact law of each */
    double up[3];                 /* engine world up, unit */
    double seabed_h;              /* up-coordinate of the seabed */
    double ice_h;                 /* up-coordinate of the ice underside */
    double ice_lo[3], ice_hi[3];  /* ice box, engine world, axis-aligned */
    double ice_center[3], ice_half[3];
    int poly_points, n_boxes;     /* hull pieces: polytope points (0: not convex), boxes */
    double gap_prev[RUN_N_OBST][RUN_MAX_PIECES]; /* previous signed gap per piece (> 0: penetrating), m */
    int have_prev;
    double (*pts)[3];             /* shape-point buffer (RUN_MAX_POINTS) */
    double pen_geom_max, pen_ruler_max, pen_geom_now, pen_ruler_now;
} RunObstacles;

#define RUN_MAX_POINTS 4096

/* The obstacles of sc in the engine world `frame`; the hull pieces from the boat's hull and the
 * adapter settings (the shape points the adapters list: polytope vertices, then 8 corners per
 * box). Allocates the point buffer when there is an obstacle. */
ssStatus run_obstacles_init(RunObstacles *o, const ssScenario *sc, const ssWorldFrame *frame,
                            const ssAdapterSettings *adapter, ssError *err);
void run_obstacles_free(RunObstacles *o);
/* After a step of dt with np shape points in o->pts (engine world): fills out's penetration,
 * gap, gap_rate and law_force (force, points and the per-obstacle engine forces are the
 * caller's). The law's force is summed over the hull's pieces (hull shape, casing, sail), which
 * the engines collide one by one, each with the obstacle's law; the rate is the backward
 * difference of each piece's signed gap. */
void run_obstacles_measure(RunObstacles *o, int np, double dt, ssContactNow *out);
/* The per-step bookkeeping of ssContactStats from one measure. */
void run_contact_stats_add(ssContactStats *st, const ssContactNow *now);
/* A floater's pose (NED) as a body pose for viewers. */
void run_body_pose(const ssFloaterPose *ps, ssBodyKind kind, int index, ssBodyPose *out);

#endif
