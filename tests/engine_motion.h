/* The free-motion tests of issues 4 and 5, one code for every engine adapter: agreement with
 * the reference simulator and first-order convergence, the start-up spectral radius, the
 * predicted-acceleration option, world-frame independence, the pressure-driven blow, a tumbling
 * body with products of inertia, added-mass stability at A/m = 5 and 30, a 10-minute run; and the
 * parts of the mass-push tests that do not depend on the engine (lively state, hull points, large
 * and invalid pushes). Each engine's test supplies a MotionEngine table of its own calls (a
 * user's world with gravity on, one sub in it; state and counters come from the sub's adapter
 * core) and runs motion_run_cases; its engine-specific tests stay in its file. */
#ifndef SUBSIM_TEST_ENGINE_MOTION_H
#define SUBSIM_TEST_ENGINE_MOTION_H

#include "subsim/adapter.h"
#include "subsim/adapter_core.h"
#include "subsim/sim.h"

/* The harness's checks count in the engine test's totals (ss_test_finish): ss_test.h's counters
 * shared by the program, defined in engine_motion.c. */
#ifdef SS_TEST_H
#error "include engine_motion.h before ss_test.h: the check counters are shared"
#endif
#define SS_TEST_SHARED_COUNTERS
#include "ss_test.h"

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
    /* a user's world (gravity on: it must not act on the hull; the up axis of f where the
     * engine lets the user choose it) */
    void *(*world_create)(const ssWorldFrame *f);
    void (*world_destroy)(void *w);
    /* one sub of m in w: the engine's default definition with frame f and adapter settings a */
    void *(*sub_create)(void *w, const ssModel *m, const ssWorldFrame *f, const ssAdapterSettings *a, ssError *err);
    void (*sub_destroy)(void *s);
    /* one frame of dt as n equal (sub)steps */
    ssStatus (*frame)(void *w, void *s, double dt, int n, ssError *err);
    /* the sub's adapter core (ss_ode_sub_core, ss_bullet_sub_core): the sub API every engine has
     * (state, set_state, loads, set_mass: subsim/adapter_core.h) and the counters, once */
    ssAdapterCore *(*core)(void *s);
    int has_axes; /* 1: a principal frame (Bullet); 0: the engine takes the full tensor (ODE) */
    /* the engine's own checks for an added-mass model of A/m = ratio (schemes it refuses); NULL: none */
    void (*added_mass_extra)(const ssModel *m, double ratio);
} MotionEngine;

MotionOpts motion_default_opts(void);
/* The large mass push both engine tests apply: the mass x 0.6, the COM moved 12 cm, a rotated
 * tensor with products of inertia, the added mass's diagonal x 1.3 (from the current mass
 * properties cur and loads L). */
void motion_large_push(const ssMassProps *cur, const ssLoads *L, ssMassProps *mp, double ma[6][6]);
/* A lively state for the mass-push checks: x's velocities and attitude replaced (turning,
 * pitching, rolling, sideslip; roll 10, pitch -15, yaw 30 deg) */
void motion_lively_state(double x[SS_MAX_STATE]);
/* The hull points the push checks follow, fixed in the hull (engine hull axes from O: x fwd,
 * y port, z up): nose, tail, sail top, keel; their world positions and velocities */
#define MOTION_HULL_POINTS 4
extern const double motion_hull_points[MOTION_HULL_POINTS][3];
typedef struct MotionPoints {
    double pos[MOTION_HULL_POINTS][3], vel[MOTION_HULL_POINTS][3];
} MotionPoints;
/* *dpos, *dvel raised to the largest position / velocity change between a and b */
void motion_points_diff(const MotionPoints *a, const MotionPoints *b, double *dpos, double *dvel);
/* What must not move across a mass push, as the engine's test measures it: snap(sub, buf) takes
 * a snapshot (hull geometry, hull-point velocities) into a or b, diff gives the largest changes
 * of position (m) and velocity (m/s) between two; the push is e->set_mass. */
typedef struct MotionProbe {
    const MotionEngine *e;
    void *sub;
    void (*snap)(const void *sub, void *buf);
    void (*diff)(const void *a, const void *b, double *dpos, double *dvel);
    void *a, *b;
} MotionProbe;
/* One push of (mp, ma) between two snapshots: its status, the changes in *dpos, *dvel */
ssStatus motion_probe_push(const MotionProbe *p, const ssMassProps *mp, const double ma[6][6], double *dpos,
                           double *dvel, ssError *err);
/* The checks after a run of pushes (what: "presteps", "pushes"): the blow moved the COM by up to
 * com_shift_max (m) per push, the hull by worst_pos (m) and its points' velocities by worst_vel */
void motion_push_run_checks(const char *what, double com_shift_max, double worst_pos, double worst_vel);
/* motion_large_push from the mass properties in the body (the core's) and the loads now, pushed
 * and checked: the hull must not move (position 1e-9 m, velocity vel_tol m/s); the push in mp, ma */
void motion_push_large(const MotionProbe *p, double vel_tol, ssMassProps *mp, double ma[6][6]);
/* Two invalid pushes from mp (a non-positive-definite tensor, a NaN mass naming boat.mass):
 * rejected; the first one's error in *first; returns the largest change across both */
double motion_push_invalid(const MotionProbe *p, const ssMassProps *mp, const double ma[6][6], ssError *first);
/* The bars of the mass-push checks, the same for every engine: hull geometry (m) and hull-point
 * velocity (m/s) across a push. */
#define MOTION_PUSH_POS_TOL 1e-9
#define MOTION_PUSH_VEL_TOL 1e-9
/* p, or (p NULL) "what: field: message" of err on stderr and exit(1): for what a test cannot go
 * on without (a model, a world, a sub) */
void *motion_or_die(void *p, const char *what, const ssError *err);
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
void motion_test_added_mass(const MotionEngine *e);  /* + e->added_mass_extra */
void motion_test_long(const MotionEngine *e);

/* An engine test's main: only "long": motion_test_long; else the shared tests (agreement,
 * frames, tumbling, addedmass) and then the engine's own cases, each when only is empty or its
 * name */
typedef struct MotionCase {
    const char *name;
    void (*run)(void);
} MotionCase;
void motion_run_cases(const MotionEngine *e, const char *only, const MotionCase *own, int n_own);

#endif
