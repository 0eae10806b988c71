/* Private to the runner layer: the backend table behind ssRunBackend / ssRunEngine. Each backend
 * (backend_ref.c, backend_ode.c, backend_bullet.c) defines one table; nothing else in the runner
 * knows an engine. */
#ifndef SUBSIM_RUNNER_BACKEND_H
#define SUBSIM_RUNNER_BACKEND_H

#include "subsim/adapter_core.h"
#include "subsim/runner.h"

struct ssRunBackend {
    const char *name;
    int has_contact;
    /* the scenario's whole world on this backend; the integrator name and the copies
     * (o->copies etc.) are already validated */
    void *(*create)(const ssModel *model, const ssRunEngineOptions *o, ssError *err);
    void (*destroy)(void *self);
    ssStatus (*step)(void *self, double dt, ssError *err);
    double (*time)(const void *self);
    const double *(*state)(const void *self);
    ssStatus (*loads)(void *self, ssLoads *out, ssError *err);
    /* optional (NULL: no contact / no scene / not measured / the hull only) */
    void (*contact_now)(const void *self, ssContactNow *out);
    const ssContactStats *(*contacts)(const void *self); /* so far (final_net_buoyancy unset) */
    int (*scene)(const void *self, int copy, ssSceneStats *out); /* copy k's; 0 if none */
    void (*adapter_stats)(const void *self, int copy, ssAdapterStats *out); /* copy k's */
    int (*scene_bodies)(const void *self, ssBodyPose *out, int max); /* floes, buoy */
    void (*counters)(const void *self, long *accepted, long *rejected); /* an adaptive integrator's */
    /* the last step's contact points on the hull, NED (point, force on the hull): the obstacles'
     * first (*n_obstacle of them), then the scene bodies'; at most max, returns how many */
    int (*contact_points)(const void *self, double (*pf)[6], int max, int *n_obstacle);
    /* copies (NULL: one copy only): copy k's state, 0 <= k < o->copies */
    const double *(*copy_state)(const void *self, int copy);
    /* the phase times so far (NULL: not measured); called only with o->time_phases set */
    void (*phase_times)(const void *self, ssRunPhaseTimes *out);
};

extern const ssRunBackend ss_run_backend_ref;
#ifdef SUBSIM_HAVE_ODE
extern const ssRunBackend ss_run_backend_ode;
#endif
#ifdef SUBSIM_HAVE_BULLET
extern const ssRunBackend ss_run_backend_bullet;
#endif

/* "<prefix><N>", N decimal without sign or leading zero, 1..max: N; else 0. */
int ss_run_suffix_number(const char *s, const char *prefix, int max);
/* ODE: QuickStep sweeps (> 0) for quickstep[N], 0 for dworldstep, -1 if invalid. */
int ss_run_ode_quickstep_iterations(const char *integrator);
/* Bullet: substeps (> 0) for stepsimulation / substeps<N>, -1 if invalid. */
int ss_run_bullet_substeps(const char *integrator);
/* Copy k's NED offset from the scenario's positions (ssRunEngineOptions.copies; [2] = 0). */
void ss_run_copy_offset(const ssRunEngineOptions *o, int k, double off_ned[3]);
/* Copy k's start on the sub's core c: its state into x, and for k > 0 moved by the copy's offset
 * (NED position) and put back into the body; copy 0 stays as built. */
ssStatus ss_run_copy_start(const ssRunEngineOptions *o, int k, ssAdapterCore *c, double *x, ssError *err);
/* The runner's wall clock (CLOCK_MONOTONIC), s: the loop's and the model build's timing. */
double ss_run_now(void);

#endif
