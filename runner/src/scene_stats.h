/* Private to the runner layer: the scene bodies' bookkeeping both backends share (what
 * summary.json reports about floes and the buoy), from the floaters' poses and loads (NED), and
 * the bodies' poses for viewers.
 *
 * Energy per floe (NED): E = 1/2 m v^2 + 1/2 w.I w - m g z + U_b, with U_b the hydrostatic
 * potential accumulated as minus the work of the buoyancy (force at the submerged centroid) along
 * the path. Drag only removes energy; the hull's contact forces do work on the floes. */
#ifndef SUBSIM_RUNNER_SCENE_STATS_H
#define SUBSIM_RUNNER_SCENE_STATS_H

#include "subsim/floater.h"
#include "subsim/run_report.h"
#include "subsim/runner.h"

/* One floe's constants and running bookkeeping. */
typedef struct RunFloe {
    double mass, I[3];   /* kg; principal moments about the box axes, kg m^2 */
    double L[3];         /* edge lengths along the box axes, m */
    double E0, Ub;       /* the starting energy, the buoyancy's potential so far, J */
    double start[3];     /* the starting position, NED, m */
    ssFloeStats st;
} RunFloe;

/* At the start: E0, the start position, finite. */
void run_floe_start(RunFloe *f, const ssFloaterPose *ps, double g);
/* After a step of dt: the buoyancy's work, energies, speeds, draft below sea_z, position; returns
 * the floe's energy gain E - E0 (J). */
double run_floe_after_step(RunFloe *f, const ssFloaterPose *ps, const ssFloaterLoads *L, double g, double sea_z,
                           double dt);
/* A floe whose pose could not be read. */
void run_floe_lost(RunFloe *f);
/* The buoy's depth below sea_z and top speed. */
void run_buoy_after_step(ssSceneStats *st, const ssFloaterPose *ps, double sea_z);

/* The floes' energy gain E - E0 summed after a step and the hull's work on them so far (J; NULL:
 * not measured, energy_excess_max is then NaN). */
void run_scene_energy(ssSceneStats *st, double gain, const double *hull_work);
/* The hull's velocity (engine world, m/s): hull_max_speed. */
void run_hull_speed(ssSceneStats *st, const double v[3]);
/* The tether's hull-side anchor a against where its hull point is, hp (engine world, m):
 * buoy_anchor_error_max. */
void run_buoy_anchor(ssSceneStats *st, const double a[3], const double hp[3]);
/* The tether's two anchors (engine world, m) and its force on one body (N): buoy_joint_error_max,
 * buoy_tension_max. */
void run_buoy_joint(ssSceneStats *st, const double a1[3], const double a2[3], const double F[3]);

/* An engine's floater pose (the backends' adapters to ss_ode_floater_pose, ss_bullet_floater_pose). */
typedef ssStatus (*RunFloaterPose)(const void *floater, ssFloaterPose *out);
/* The poses of n floes and the buoy (NULL: none), NED, at most max; returns how many. */
int run_scene_bodies(RunFloaterPose pose, const void *const *floes, int n, const void *buoy, ssBodyPose *out, int max);

#endif
