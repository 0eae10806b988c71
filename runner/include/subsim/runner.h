/** @file
 * The runner layer (runner/, library subsim_runner): one scenario on one engine, below the CLI.
 * Used alike by `subsim run`, `subsim compare`, `subsim bench` and the tests.
 *
 *   - Backends: one typed table per engine (ref, ODE, Bullet), found by name
 *     (ss_run_backend). ss_run_engine_create builds the scenario's whole scene in the backend's
 *     own world — the boat, the obstacles (ice box, seabed plane), the scene bodies (floes,
 *     buoy) — and returns a typed opaque handle (ssRunEngine). Step, state, loads, contacts and
 *     body poses are read through it; nothing of an engine's types shows here.
 *   - Copies (ssRunEngineOptions.copies): up to SS_RUN_MAX_COPIES copies of the scenario's boat
 *     and scene bodies in ONE world on a grid, the obstacles shared (`subsim bench scene`: 16
 *     boats and 32 floes). One copy is the plain run, bit for bit. The queries read copy 0
 *     (ss_run_engine_copy_state / _copy_scene the others); ss_run_engine_times sums all copies.
 *     Hull-hull contact between copies: none in ODE (the hulls pass through each other), Bullet's
 *     defaults in Bullet (it collides every body pair); copies are meant to be far enough apart
 *     never to meet.
 *   - One step loop (ss_runner_loop) with observers: a struct of callbacks and a user pointer
 *     (ssRunObserver), called at the start, at every output sample, after every step and at the
 *     end. Results files, statistics, compare's sampling, the bench's timing and a viewer's
 *     frames are observers; none copies the loop.
 *   - ss_runner_run: a scenario to a results directory (trajectory.csv, tanks.csv,
 *     summary.json, plots; complete or not at all) and/or a summary, in-process. This is the
 *     entry point for programs that run many scenarios (sweeps) or watch one (viewers).
 *
 *     ssRunOptions o = ss_default_run_options();   o.engine = "ode";  o.out_dir = "results/x";
 *     ssRunSummary sum;  ssError err;
 *     ssStatus st = ss_runner_run(&scenario, &o, NULL, &sum, &err);
 *
 * Contact: the contact law of subsim/adapter_core.h (obstacles.ice.contact, obstacles.seabed.contact:
 * stiffness and damping) is what both engines apply; the runner reports the first impact
 * (ssImpactStats) from the law and the engine-neutral penetration (docs/contact.md).
 * Errors: ssStatus + ssError naming the field and the value. No global state: a stop request is
 * a flag the caller owns (ssRunOptions.stop). */
#ifndef SUBSIM_RUNNER_H
#define SUBSIM_RUNNER_H

#include <signal.h>
#include <stddef.h>

#include "subsim/adapter.h"
#include "subsim/guard.h"
#include "subsim/run_report.h"
#include "subsim/sim.h"
#include "subsim/validity.h"

#ifdef __cplusplus
extern "C" {
#endif

/* ---- backends -------------------------------------------------------------------------------- */

/** A backend (ref, ODE, Bullet): a table of functions, opaque. */
typedef struct ssRunBackend ssRunBackend;
/** One scenario's world on a backend (opaque; ss_run_engine_create). */
typedef struct ssRunEngine ssRunEngine;

/** The backend called `name` ("ref", "ode", "bullet"); NULL if unknown or not built in. */
const ssRunBackend *ss_run_backend(const char *name);
/** "ref, ode, bullet": the backends built in, for messages. */
const char *ss_run_backend_names(void);
/** The backend's name. */
const char *ss_run_backend_name(const ssRunBackend *b);
/** 1 if the backend has contact (obstacles and scene bodies), 0 for the reference. */
int ss_run_backend_has_contact(const ssRunBackend *b);

/** Integrators (steppers) per engine, by name, whether or not the engine is built in:
 *   ref     rk4, adaptive: the reference's (the scenario's run.integrator; the caller sets it
 *           before ss_model_create, ss_run_engine_create only checks the name)
 *   ode     dworldstep (dWorldStep, default), quickstep (dWorldQuickStep, 20 SOR sweeps),
 *           quickstep<N> (N = 1..10000 sweeps, e.g. quickstep50)
 *   bullet  stepsimulation (= substeps1, default), substeps<N> (N = 1..100: per step of dt,
 *           N internal substeps of dt/N)
 *  Returns 1 if `integrator` names one of `engine`'s, else 0. */
int ss_run_integrator_valid(const char *engine, const char *integrator);
/** The valid names of an engine's integrators, for messages. */
const char *ss_run_integrator_names(const char *engine);
/** The engine's default integrator: "rk4", "dworldstep", "stepsimulation" (NULL if unknown). */
const char *ss_run_default_integrator(const char *engine);
/** What the integrator does, e.g. "dWorldQuickStep, 20 SOR sweeps" (empty if invalid). */
void ss_run_integrator_describe(const char *engine, const char *integrator, char *out, size_t n);

/** How a backend builds its world (ss_run_engine_create). Start from ss_default_run_engine_options(). */
typedef struct ssRunEngineOptions {
    const char *integrator;     /**< the engine's integrator (ss_run_integrator_valid); NULL:
                                     the engine's default */
    ssWorldFrame frame;         /**< the engine world's up axis and sea level (default z up,
                                     sea at 0); ignored by ref */
    int copies;                 /**< copies of the scenario's boat and scene bodies in ONE world
                                     (default 1, 1..SS_RUN_MAX_COPIES; ref: 1 only). Copy k sits
                                     at north (k / copies_per_row) copy_spacing[0], east
                                     (k % copies_per_row) copy_spacing[1] from the scenario's
                                     positions (its boat's start, its floes and buoy); the
                                     obstacles (ice box, seabed plane) are built once and shared */
    int copies_per_row;         /**< copies per row of the grid (default 0: all in one row) */
    double copy_spacing[2];     /**< NED offset between neighbouring copies: [0] north between
                                     rows, [1] east within a row, m (default 25, 25) */
    int time_phases;            /**< nonzero: measure the step's phases (ss_run_engine_phase_times;
                                     default 0: no extra clock calls) */
} ssRunEngineOptions;
/** Most copies of a scenario in one world (ssRunEngineOptions.copies). */
#define SS_RUN_MAX_COPIES 64
/** integrator NULL, z up, sea at 0, one copy (per row 0, spacing 25 m, 25 m), phases not timed. */
ssRunEngineOptions ss_default_run_engine_options(void);

/** Builds the scenario's world on backend b for `model` (which must outlive the engine): the
 *  boat at its initial state, the obstacles and the scene bodies (o->copies copies of the boat
 *  and the scene bodies). o may be NULL (defaults).
 *  SS_ERR_INVALID (field "integrator": not one of the engine's; field "engine": the scenario
 *  has obstacles or scene bodies and the backend no contact; fields "copies", "copies_per_row",
 *  "copy_spacing": out of range, or copies > 1 on ref), SS_ERR_NOMEM, or the adapter's error. */
ssRunEngine *ss_run_engine_create(const ssRunBackend *b, const ssModel *model,
                                  const ssRunEngineOptions *o, ssError *err);
/** Destroys the world and everything in it. NULL: no-op. */
void ss_run_engine_destroy(ssRunEngine *e);
/** The model e runs. */
const ssModel *ss_run_engine_model(const ssRunEngine *e);
/** The backend of e. */
const ssRunBackend *ss_run_engine_backend(const ssRunEngine *e);
/** One step of dt > 0 s. */
ssStatus ss_run_engine_step(ssRunEngine *e, double dt, ssError *err);
/** The engine's clock, s. */
double ss_run_engine_time(const ssRunEngine *e);
/** sim.h's state vector after the last step (owned by e, valid until the next step). */
const double *ss_run_engine_state(const ssRunEngine *e);
/** The load path at the current state and clock. */
ssStatus ss_run_engine_loads(ssRunEngine *e, ssLoads *out, ssError *err);

/** The last step's contact with the obstacles (zeros without contact). */
typedef struct ssContactNow {
    double force;           /**< total normal force of the obstacles on the hull as the engine
                                 applied it, N (ODE: joint feedback; Bullet: impulse / dt) */
    double penetration;     /**< deepest penetration of the hull's collision pieces into an
                                 obstacle, m (>= 0; engine-neutral: the libccd ruler when built,
                                 else the deepest shape vertex) */
    double penetration_geom;/**< the geometric measure alone: the deepest shape vertex beyond an
                                 obstacle's surface, m (a cross-check of the ruler) */
    double penetration_ruler;/**< the libccd ruler's alone, m (-1 without the ruler) */
    double gap;             /**< signed distance along the obstacle normal of the deepest
                                 shape vertex (> 0 penetrating, < 0 apart), m */
    double gap_rate;        /**< its rate along the normal (> 0 closing), m/s */
    double law_force;       /**< the contact law's force kp d + kd d' at this penetration and
                                 rate (subsim/adapter_core.h), N */
    int points;             /**< contact points */
    double ice_force;       /**< the part of force from the ice, N */
    double seabed_force;    /**< the part from the seabed, N */
} ssContactNow;
/** The last step's contact (zeros for an engine without contact). */
void ss_run_engine_contact_now(const ssRunEngine *e, ssContactNow *out);
/** Contact statistics so far: 1 when contacts occurred (out filled), 0 when none or the engine
 *  has no contact, -1 on error (the load path failed at the final state). */
int ss_run_engine_contacts(ssRunEngine *e, ssContactStats *out, ssError *err);
/** Scene statistics (floes, buoy): 1 when the run has scene bodies (out filled), 0 otherwise. */
int ss_run_engine_scene(const ssRunEngine *e, ssSceneStats *out);
/** Wall time so far in the adapter (the whole prestep/substep work) and in common/'s load path
 *  inside it, s, summed over all copies; 0, or -1 when the backend does not measure it (ref). */
int ss_run_engine_times(const ssRunEngine *e, double *adapter_s, double *model_s);

/** Copies of the scenario in e's world (ssRunEngineOptions.copies; 0 for NULL). The other
 *  queries (state, time, loads, contacts, scene, bodies, contact points) are copy 0's, except
 *  ss_run_engine_times (all copies). */
int ss_run_engine_copies(const ssRunEngine *e);
/** Copy k's state vector (as ss_run_engine_state; copy 0's is ss_run_engine_state's); NULL if
 *  k is out of range. */
const double *ss_run_engine_copy_state(const ssRunEngine *e, int k);
/** Copy k's scene statistics, as ss_run_engine_scene (0 when k is out of range). */
int ss_run_engine_copy_scene(const ssRunEngine *e, int k, ssSceneStats *out);

/** Wall time so far in the phases of the steps, all copies, s (ssRunEngineOptions.time_phases). */
typedef struct ssRunPhaseTimes {
    double floaters_s;  /**< the scene bodies' buoyancy and drag (ODE: their prestep; Bullet:
                             ss_bullet_floater_time, inside stepSimulation) */
    double subs_s;      /**< the subs' adapter work (their prestep / substep work) */
    double collide_s;   /**< ODE: dSpaceCollide with its callback; NaN for Bullet (inside
                             stepSimulation) */
    double solver_s;    /**< ODE: dWorldStep / dWorldQuickStep, then the contact measures and
                             the scene bodies' bookkeeping (which empties their contact joints);
                             Bullet: stepSimulation less the subs and the floaters (its
                             collision and solver) */
} ssRunPhaseTimes;
/** The phase times so far: 0 (out filled), -1 when they were not measured (time_phases 0, or
 *  the backend does not measure them: ref), out zeros then. */
int ss_run_engine_phase_times(const ssRunEngine *e, ssRunPhaseTimes *out);

/** Accepted and rejected steps of an adaptive integrator so far (ref adaptive; 0 for the others).
 *  Either pointer may be NULL. */
void ss_run_engine_counters(const ssRunEngine *e, long *accepted, long *rejected);

/** What a body pose is (ssBodyPose.kind). */
typedef enum ssBodyKind {
    SS_BODY_HULL = 0,  /**< the submarine (origin O, FRD axes) */
    SS_BODY_FLOE = 1,  /**< an ice floe (bodies.floes; box axes) */
    SS_BODY_BUOY = 2   /**< the tethered buoy (bodies.buoy) */
} ssBodyKind;
/** A body's pose in subsim's world (NED), for viewers. */
typedef struct ssBodyPose {
    ssBodyKind kind;   /**< hull, floe, buoy */
    int index;         /**< floe number (scenario order), else 0 */
    double pos[3];     /**< position of the body's origin, NED, m (hull: O) */
    double quat[4];    /**< body axes -> NED, unit quaternion (w, x, y, z) */
} ssBodyPose;
/** The poses of every body now: the hull first, then the floes, then the buoy. Writes at most
 *  max; returns how many there are. */
int ss_run_engine_bodies(const ssRunEngine *e, ssBodyPose *out, int max);
/** The last step's contact points on the hull, for viewers: pf[i] = the point (NED, m) and the
 *  force on the hull there (NED, N). The obstacles' points come first, their forces scaled so
 *  that their normal components add up to the contact law's force (ssContactNow.law_force; the
 *  engine's own split of it among the points is kept); then the scene bodies' contacts with the
 *  hull (ODE: floes) as the engine applied them. Writes at most max; returns how many it wrote
 *  (0 for an engine without contact). */
int ss_run_engine_contact_points(const ssRunEngine *e, double (*pf)[6], int max);

/* ---- the step loop and its observers ---------------------------------------------------------- */

struct ssRunSummary;

/** One output sample or step as the observers see it. */
typedef struct ssRunFrame {
    long step;               /**< steps taken so far */
    double t;                /**< clock, s */
    const double *x;         /**< sim.h's state (ss_model_state_size entries) */
    const ssLoads *loads;    /**< the load path at (t, x): samples only (NULL in on_step) */
    const ssContactNow *contact; /**< the step's contact (NULL without obstacles) */
    const ssRunEngine *engine;   /**< for ss_run_engine_bodies and the other queries */
} ssRunFrame;

/** Observers of the loop: any callback may be NULL. A nonzero return from on_sample or on_step
 *  stops the run (as an error when it also set err, else as a plain stop). */
typedef struct ssRunObserver {
    void *user;   /**< passed to every callback */
    /** before the first step, with the initial state */
    int (*on_begin)(void *user, const ssRunFrame *f, ssError *err);
    /** every output sample (run.output_dt; and the last state), with the loads */
    int (*on_sample)(void *user, const ssRunFrame *f, ssError *err);
    /** after every step */
    int (*on_step)(void *user, const ssRunFrame *f, ssError *err);
    /** once at the end (also after a failure), with the summary so far */
    void (*on_end)(void *user, const struct ssRunSummary *sum);
} ssRunObserver;

/** What a run did (ss_runner_loop, ss_runner_run). */
typedef struct ssRunSummary {
    long steps;                  /**< steps taken */
    double sim_time;             /**< s */
    double wall_time;            /**< s */
    double max_abs_pitch_deg, max_abs_roll_deg, max_abs_yaw_deg; /**< deg */
    double max_abs_pitch_rate_degps; /**< max |q| over the run, deg/s */
    double tank_share_iyy;       /**< the tanks' water's share of the boat's Iyy about its CG at t = 0 */
    double min_depth;            /**< m (NED z of O) */
    double final_depth;          /**< m */
    int surfaced;                /**< 1 once z <= run.surfaced_depth */
    double time_to_surface;      /**< s, NaN if it never surfaced */
    int finite;                  /**< 0 after a numerical failure */
    int interrupted;             /**< 1 when stopped by ssRunOptions.stop */
    char failure[512];           /**< empty unless the state check, the run guard or a step
                                      stopped the run */
    ssError error;               /**< SS_ERR_INVALID from the model build or the run guard before
                                      the first step (ss_runner_run): error.field is the
                                      ssScenario struct path (io's ss_scenario_report maps it to
                                      a key and line); status SS_OK otherwise */
    ssValidity validity;         /**< incidence / drift while submerged against the model's
                                      range (subsim/validity.h), over the output samples */
    ssContactEvents contact;     /**< contact engines only (NaN times otherwise) */
    ssImpactStats impact;        /**< the first impact (contact engines with obstacles) */
    int has_contacts;            /**< 1: contacts occurred (contacts filled) */
    ssContactStats contacts;     /**< the run's contact statistics */
    int has_scene;               /**< 1: scene bodies (scene filled) */
    ssSceneStats scene;          /**< the scene bodies' statistics */
} ssRunSummary;

/** How to run (ss_runner_loop, ss_runner_run). Start from ss_default_run_options(). */
typedef struct ssRunOptions {
    const char *engine;          /**< backend name, default "ref" */
    const char *integrator;      /**< the engine's integrator; NULL: its default (ref: the
                                      scenario's run.integrator) */
    ssWorldFrame frame;          /**< the engine world (default z up, sea at 0) */
    const char *out_dir;         /**< results directory (NULL: no files, summary only) */
    const char *scenario_path;   /**< for summary.json (may be NULL) */
    int plots;                   /**< write PNG plots (default 0) */
    int progress;                /**< a progress line on stderr (default 0) */
    const volatile sig_atomic_t *stop; /**< the run stops (interrupted) once *stop is nonzero (may be
                                      NULL); e.g. set by the caller's signal handler. It also
                                      cancels the model build of ss_runner_run */
    int force;                   /**< replace an out_dir that subsim did not write (--force) */
    const char *description;     /**< the scenario's description for the plot titles (NULL: none) */
    int build_notice;            /**< not a terminal: one line when the model build takes > 1 s
                                      (progress: a progress line instead) */
    const ssGuardDef *guard;     /**< the run guard's in-run checks (ss_guard_step) after every
                                      step (NULL: none); ss_runner_run sets its own (the guard
                                      of ss_run_guard_def) */
} ssRunOptions;
/** engine "ref", everything else off/NULL. */
ssRunOptions ss_default_run_options(void);

/** The run guard (subsim/guard.h) for scenario sc on engine `engine`: the stepper's defaults,
 *  and for an engine with obstacles the contact stiffness of the scenario's contact law (the
 *  stiffest obstacle's obstacles.*.contact.stiffness), so the dt bound follows the law. */
ssGuardDef ss_run_guard_def(const ssScenario *sc, const char *engine);

/** A run refuses to start when its CSV outputs would exceed this many bytes, estimated from the
 *  output rows of the whole duration at about these sizes per row (measured: 363 and 107 bytes). */
#define SS_RUN_MAX_OUTPUT_BYTES (10.0 * 1073741824.0)
/** See SS_RUN_MAX_OUTPUT_BYTES. */
#define SS_RUN_TRAJ_ROW_BYTES 370.0
/** See SS_RUN_MAX_OUTPUT_BYTES. */
#define SS_RUN_TANK_ROW_BYTES 110.0

/** The step loop: steps e over sc->run (dt, duration, stop on surface), checks the state after
 *  every step (finite, speeds and rates bounded), feeds the contact events and the first-impact
 *  statistics, and calls the n observers. sum receives the summary (contact and scene
 *  statistics filled at the end). SS_OK; SS_ERR_NUMERIC (a step failed or the state check
 *  tripped: sum->failure says where); SS_ERR_IO when an observer failed (its err);
 *  SS_ERR_INTERRUPTED when *opt->stop was set. */
ssStatus ss_runner_loop(ssRunEngine *e, const ssScenario *sc, const ssRunOptions *opt,
                        const ssRunObserver *obs, int n_obs, ssRunSummary *sum, ssError *err);

/** Runs one scenario in-process: the model, the engine (opt->engine, opt->integrator), the loop,
 *  and, with opt->out_dir, the results directory written atomically (trajectory.csv, tanks.csv,
 *  summary.json; contact.csv for a contact run; bodies.csv, contacts.csv, scene.json and
 *  view.html for the viewer; plots with opt->plots, a plot that cannot be written is an
 *  SS_ERR_IO failure with the rest complete); a failed run keeps its complete files, ending at
 *  the last good state. Before anything is built: the CSV size estimate (SS_RUN_MAX_OUTPUT_BYTES);
 *  then the model (its build cancelled by *opt->stop: SS_ERR_INTERRUPTED, nothing written) and the run guard's up-front
 *  checks (SS_ERR_INVALID with sum->error set); during the run the guard's in-run checks.
 *  obs (may be NULL) observes the same loop. Returns SS_OK, SS_ERR_INVALID (bad input: engine,
 *  integrator, a contact scenario on ref, the guard), SS_ERR_NUMERIC, SS_ERR_IO,
 *  SS_ERR_INTERRUPTED (results kept in DIR.partial-PID, named in err), with err filled. */
ssStatus ss_runner_run(const ssScenario *sc, const ssRunOptions *opt, const ssRunObserver *obs,
                       ssRunSummary *sum, ssError *err);

/** The CLI's exit code for a status: 0 ok, 2 bad input, 130 interrupted or cancelled, 1
 *  otherwise. */
int ss_run_exit_code(ssStatus st);

#ifdef __cplusplus
}
#endif

#endif /* SUBSIM_RUNNER_H */
