/* The free-motion tests of issues 4 and 5, one code for every engine adapter: agreement with
 * the reference simulator and first-order convergence, the start-up spectral radius, the
 * predicted-acceleration option, world-frame independence, the pressure-driven blow, a tumbling
 * body with products of inertia, added-mass stability at A/m = 5 and 30, a 10-minute run. Each
 * engine's test supplies a MotionEngine table (a user's world with gravity on, one sub in it)
 * and calls these; its own engine-specific tests stay in its file. */
#ifndef SUBSIM_TEST_ENGINE_MOTION_H
#define SUBSIM_TEST_ENGINE_MOTION_H

#include "subsim/adapter.h"
#include "subsim/adapter_core.h"
#include "subsim/sim.h"

typedef struct MotionOpts {
    ssWorldFrame frame;  /* the engine world's up axis and sea level */
    int predicted;       /* the model-predicted acceleration for the residual (free flight) */
    int no_shape;        /* no collision geometry */
} MotionOpts;

typedef struct MotionStats {
    long steps;                               /* (sub)steps done */
    double rho_start, rho_unbalanced, scale;  /* start-up spectral radius, plain split's, scale */
    double rho_max;                           /* largest of the periodic checks */
    long rho_exceeded;                        /* periodic checks at or above the bound */
    double com_shift_max;                     /* largest COM move in one push, m */
    double axes_turn_max;                     /* largest principal-frame turn, rad (NAN: n/a) */
    double adapter_time, model_time;          /* s */
    double engine_mass, alpha, mass;          /* the split in use: engine mass, alpha, true mass */
} MotionStats;

typedef struct MotionEngine {
    const char *name; /* "ODE", "Bullet" */
    /* a user's world (gravity on: it must not act on the hull) with one sub of m in it */
    void *(*create)(const ssModel *m, const MotionOpts *o, ssError *err);
    void (*destroy)(void *h);
    /* one frame of dt as n equal (sub)steps */
    ssStatus (*frame)(void *h, double dt, int n, ssError *err);
    ssStatus (*state)(void *h, double x[SS_MAX_STATE], ssError *err);
    void (*stats)(void *h, MotionStats *out);
} MotionEngine;

MotionOpts motion_default_opts(void);
/* MotionStats from an adapter's counters (ssOdeStats = ssBulletStats = ssAdapterStats) and what
 * it last applied; has_axes 0: the engine takes the full tensor (no principal frame: NAN). */
void motion_stats_of(const ssAdapterStats *st, const ssAddedMassSplit *split, const ssMassProps *mass, int has_axes,
                     MotionStats *o);
/* The large mass push both engine tests apply: the mass x 0.6, the COM moved 12 cm, a rotated
 * tensor with products of inertia, the added mass's diagonal x 1.3 (from the current mass
 * properties cur and loads L). */
void motion_large_push(const ssMassProps *cur, const ssLoads *L, ssMassProps *mp, double ma[6][6]);
/* The bars of the mass-push checks, the same for every engine: hull geometry (m) and hull-point
 * velocity (m/s) across a push. */
#define MOTION_PUSH_POS_TOL 1e-9
#define MOTION_PUSH_VEL_TOL 1e-9
ssModel *motion_model_or_die(const ssScenario *sc);
double motion_pitch_of(const double *x);

/* reference RK4 at 1 ms: depth and pitch per millisecond until surfaced (or nmax samples) */
typedef struct MotionTrack {
    int n;
    double *z, *pitch;
} MotionTrack;
MotionTrack motion_reference(const ssModel *m, int nmax, int *n_surf, double *peak_pitch);
void motion_track_free(MotionTrack *t);

/* the engine in frames of 1 ms with `sub` substeps, against ref: the largest depth and pitch
 * differences; keep: also the samples (*samples, freed with motion_track_free) */
typedef struct MotionRun {
    double dz, dpitch, wall;
    MotionStats stats;
    int ok;
    MotionTrack samples;
} MotionRun;
MotionRun motion_run(const MotionEngine *e, const ssModel *m, int sub, const MotionOpts *o,
                     const MotionTrack *ref, int keep);

void motion_test_agreement(const MotionEngine *e);     /* + rho, predicted, pressure blow */
void motion_test_frames(const MotionEngine *e);        /* z-up = y-up (sea at 2) = z-down */
void motion_test_tumbling(const MotionEngine *e);
/* extra(m, ratio): the engine's own checks for that added-mass model (schemes it refuses) */
void motion_test_added_mass(const MotionEngine *e, void (*extra)(const ssModel *m, double ratio));
void motion_test_long(const MotionEngine *e);

#endif
