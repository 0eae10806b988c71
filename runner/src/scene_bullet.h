/* Private to the runner layer's Bullet backend: the scenario's scene bodies (bodies.floes, bodies.buoy; sim.h
 * ssSceneDef) in the runner's world — floaters on world-helper bodies (subsim/bullet.h), the
 * buoy's ball joint on the hull (re-pivoted by the adapter), and the per-body statistics. */
#ifndef SUBSIM_RUNNER_SCENE_BULLET_H
#define SUBSIM_RUNNER_SCENE_BULLET_H

#include "subsim/bullet.h"
#include "subsim/run_report.h"
#include "subsim/runner.h"

typedef struct BulletScene BulletScene;

/** Builds the bodies of sc->scene in the helper world w (frame `frame`), the buoy on sub's hull,
 *  offset by offset_ned (m; NULL: none; ssRunEngineOptions.copies); *out = NULL when the
 *  scenario has none. */
ssStatus bullet_scene_create(ssBulletWorld *w, ssBulletSub *sub, const ssScenario *sc, const ssWorldFrame *frame,
                             const double *offset_ned, BulletScene **out, ssError *err);
/** Detaches and frees the floaters and the joint (the bodies belong to the helper world). */
void bullet_scene_destroy(BulletScene *s);
/** After stepSimulation: floater errors, energies, speeds, joint error and tension. */
ssStatus bullet_scene_after_step(BulletScene *s, double dt, ssError *err);
/** The floaters' wall time so far (ss_bullet_floater_time summed), s (0 when s is NULL). */
double bullet_scene_floater_time(const BulletScene *s);
/** The statistics so far (zeros when s is NULL). */
void bullet_scene_stats(const BulletScene *s, ssSceneStats *out);
/** The poses of the floes, then the buoy (NED), at most max; returns how many (0 for NULL). */
int bullet_scene_bodies(const BulletScene *s, ssBodyPose *out, int max);

#endif
