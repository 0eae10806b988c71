/** @file
 * The adapter core: the one prestep sequence every engine adapter (ODE, Bullet) runs before the
 * engine integrates, behind a small engine interface (a struct of function pointers). Pure C11 +
 * libm, no engine header (the engine's calls arrive through ssAdapterEngine).
 *
 * One prestep (ss_adapter_core_prestep), the middle phase of a step in MuJoCo's sense:
 *   1. read pose: ops->read_body, checked finite, mapped to sim.h's state (subsim/adapter.h);
 *   2. loads: THE load path ss_model_derivs (ss_model_loads + the derivatives of the states the
 *      engine does not integrate) at the core's clock;
 *   3. mass target: ss_adapter_mass_target into the spare buffer (skipped when nothing changed),
 *      handed to ops->push_mass, which moves the engine body (COM, principal axes, shapes);
 *   4. wrench: ss_adapter_step_wrench, handed to ops->add_wrench (engine world, at the COM);
 *   5. the extra states (propeller speed integral, pressure-blow gas states) advanced over dt by
 *      ss_adapter_advance_states, and the clock by dt;
 *   6. checks: the periodic spectral-radius check (ss_adapter_rho_check) and the re-balancing.
 * Every SS_ADAPTER_TIMING_STRIDE-th prestep is timed with ops->clock (ssAdapterTiming).
 *
 * Also here, each once for both engines: the adapter settings (ssAdapterSettings, their defaults
 * and validation), the cost of one clock read, and the contact law's mapping into ERP/CFM
 * (ss_contact_soft_params). The hull's collision pieces come from subsim/hull.h
 * (ss_hull_collision). No allocation, no I/O; thread-safe for distinct cores. */
#ifndef SUBSIM_ADAPTER_CORE_H
#define SUBSIM_ADAPTER_CORE_H

#include "subsim/adapter.h"
#include "subsim/sim.h"

#ifdef __cplusplus
extern "C" {
#endif

/** Acceleration used for the explicit added-mass residual. */
typedef enum ssAdapterAccel {
    SS_ADAPTER_ACCEL_PREVIOUS = 0,  /**< the previous step's acceleration (default): right in contact */
    SS_ADAPTER_ACCEL_PREDICTED = 1  /**< the model's own 6x6 solve at the current state: removes the
                                         one-step lag in free flight; wrong in contact (it scales
                                         static contact loads), docs/physics-model.md §9 */
} ssAdapterAccel;

/** Collision shape of the pressure hull (the casing and the sail are always boxes). */
typedef enum ssHullCollisionShape {
    SS_HULL_COLLISION_CONVEX = 0,   /**< convex polyhedron of the body of revolution (default;
                                         ss_hull_collision) */
    SS_HULL_COLLISION_CAPSULE = 1,  /**< a capsule of the hull's radius and overall length */
    SS_HULL_COLLISION_NONE = 2      /**< no collision geometry (free motion only) */
} ssHullCollisionShape;

/** The settings every adapter shares (ssOdeDef.adapter, ssBulletDef.adapter). Start from
 *  ss_default_adapter_settings(). */
typedef struct ssAdapterSettings {
    ssAddedMassScheme added_mass;   /**< default SS_ADDED_MASS_SPLIT */
    int balance_added_mass;         /**< nonzero (default): scale the split's engine body by
                                         ss_added_mass_balance_scale at creation and at every
                                         periodic check, so rho stays < 1 whatever the couplings
                                         (1.00x for the default boat; adapter.h) */
    ssAdapterAccel accel;           /**< default SS_ADAPTER_ACCEL_PREVIOUS */
    double max_spectral_radius;     /**< creation fails when rho(M_E^-1 M_res) >= this at the
                                         initial state (the explicit residual would diverge);
                                         default 1, > 0 */
    int rho_check_interval;         /**< re-evaluate rho (and re-balance) every this many
                                         (sub)steps and record the maximum; 0 = only at creation;
                                         default 1000 */
    ssHullCollisionShape hull_shape;/**< default SS_HULL_COLLISION_CONVEX */
    int convex_sides;               /**< vertices per ring, 6..64 (default 24) */
    int convex_stations;            /**< rings along the bow and along the tail each, 1..32
                                         (default 8); the parallel middle body needs none */
} ssAdapterSettings;

/** The defaults given at each ssAdapterSettings field. */
ssAdapterSettings ss_default_adapter_settings(void);
/** SS_ERR_INVALID naming "<prefix>.<field>" and the bad value (prefix e.g. "ode", "bullet"). */
ssStatus ss_adapter_settings_check(const ssAdapterSettings *a, const char *prefix, ssError *err);

/** The arguments every adapter's create checks: SS_ERR_INVALID naming "world" (world NULL; the
 *  message says "no <world_what> (NULL)") or "model". */
ssStatus ss_adapter_check_create(const void *world, const char *world_what, const ssModel *model, ssError *err);

/** The engine calls of one adapter; `eng` is the adapter's own object (ssOdeSub, ssBulletSub). */
typedef struct ssAdapterEngine {
    const char *name;  /**< "ODE", "Bullet": for messages */
    /** The engine body with its reference point at the current COM, engine world. */
    void (*read_body)(void *eng, ssEngineBody *eb);
    /** Puts the engine body at eb (reference point at the current COM), velocities included. */
    void (*write_body)(void *eng, const ssEngineBody *eb);
    /** Moves the engine body from `cur` (what it holds; cur->valid 0 before the first push) to
     *  `next` (a fresh target): COM move with the velocity correction, shapes re-offset, mass
     *  and tensor set, joints re-anchored. in_step: called from the prestep (Bullet: inside its
     *  pre-tick). On an error the body must be unchanged. */
    ssStatus (*push_mass)(void *eng, const ssEngineMass *cur, const ssEngineMass *next, int in_step,
                          ssError *err);
    /** Adds the step's force (at the COM, N) and torque (about the COM, N m), engine world. */
    void (*add_wrench)(void *eng, const double force_w[3], const double torque_w[3]);
    /** A monotonic wall clock, s (for the sampled timing). */
    double (*clock)(void);
} ssAdapterEngine;

/** Counters and extremes of an adapter's run so far (ssOdeStats and ssBulletStats are this). */
typedef struct ssAdapterStats {
    long steps;                        /**< presteps (ODE) or substeps (Bullet) done */
    double spectral_radius_start;      /**< rho(M_E^-1 M_res) at creation (after balancing) */
    double spectral_radius_unbalanced; /**< rho at creation of the plain scheme (scale 1) */
    double added_mass_scale;           /**< the engine-body scale in use (1 = no balancing) */
    double spectral_radius_max;        /**< largest rho of the periodic checks (and creation) */
    long spectral_radius_exceeded;     /**< periodic checks with rho >= max_spectral_radius */
    double com_shift_max;              /**< largest COM move in one push, m */
    double axes_turn_max;              /**< largest principal-frame turn in one push, rad
                                            (Bullet; 0 in ODE, whose body frame keeps its axes) */
    double adapter_time;               /**< wall time of the presteps, s (the load path
                                            included): an estimate from sampled presteps
                                            (SS_ADAPTER_TIMING_STRIDE in subsim/adapter.h)
                                            scaled to all of them */
    double model_time;                 /**< the part of adapter_time inside common/'s load path
                                            (ss_model_derivs), s, estimated the same way; the
                                            adapter's own cost is adapter_time - model_time */
    long timed_steps;                  /**< presteps whose wall time was measured */
} ssAdapterStats;

/** The engine-independent state of one adapter: embedded in ssOdeSub / ssBulletSub. */
typedef struct ssAdapterCore {
    const ssAdapterEngine *ops; /**< the engine calls */
    void *eng;                /**< their object (the adapter's sub) */
    const ssModel *model;     /**< the model (outlives the adapter) */
    ssAdapterSettings set;    /**< the settings in use */
    ssFrameMap map;           /**< engine world <-> NED */
    int nstate;               /**< ss_model_state_size */
    ssWork work;              /**< the load path's mutable memory */
    double t;                 /**< clock of the next prestep, s */
    double x[SS_MAX_STATE];   /**< [13..nstate): the states the engine does not integrate */
    ssLoads loads;            /**< of the last prestep */
    ssEngineMass em_buf[2];   /**< two buffers: a push fills the other one and flips (no copy) */
    ssEngineMass *em;         /**< what the engine body holds now (one of em_buf) */
    double am_scale;          /**< engine-body scale of the split (balancing) */
    ssAdapterHistory hist;    /**< last prestep's velocities, for the residual's acceleration */
    double nudot[6];          /**< the acceleration the last wrench used, FRD */
    ssAdapterTiming timing;   /**< sampled wall time of the presteps */
    double model_dt;          /**< load-path wall time of the prestep being timed, s */
    double force_w[3];        /**< the last force, engine world, N */
    double torque_w[3];       /**< the last torque, engine world, N m */
    ssAdapterStats stats;     /**< counters (adapter_time and model_time: ss_adapter_core_stats) */
} ssAdapterCore;

/** Initialises the core for the model: the frame map, the initial state and its loads, the
 *  start-up check of the added-mass split (ss_adapter_startup_check; its stats filled even when
 *  it fails). The engine body is not touched: create it at ss_adapter_core_initial_body(), then
 *  call ss_adapter_core_push_mass(core, NULL, NULL, 0, err) for the first push. */
ssStatus ss_adapter_core_init(ssAdapterCore *c, const ssModel *model, const ssWorldFrame *frame,
                              const ssAdapterSettings *set, const ssAdapterEngine *ops, void *eng,
                              ssError *err);
/** The engine body at the model's initial state with its reference point at the initial COM
 *  (also sets em->mass and em->com_b to the initial mass properties). */
void ss_adapter_core_initial_body(ssAdapterCore *c, ssEngineBody *eb);
/** Pushes mass properties mp and added mass ma (NULL, NULL: the last loads') through
 *  ops->push_mass, unless the body already holds exactly them. On error nothing changes. */
ssStatus ss_adapter_core_push_mass(ssAdapterCore *c, const ssMassProps *mp, const double ma[6][6],
                                   int in_step, ssError *err);
/* ---- the sub API every adapter has ----------------------------------------------------------
 * One API for every engine's sub, on its core (ss_ode_sub_core(sub), ss_bullet_sub_core(sub)):
 *     ss_adapter_core_state(ss_ode_sub_core(sub), x, &err);
 * Code written against these functions runs unchanged on either engine. A NULL core is
 * SS_ERR_INVALID naming "sub" (NaN from ss_adapter_core_time), a NULL pointer argument
 * SS_ERR_INVALID naming it. */

/** sim.h's state vector (ss_model_state_size entries, at most SS_MAX_STATE) from the engine body
 *  now: position of O (NED), quaternion FRD->NED, nu about O; the propeller integral and the
 *  blow states from the core. SS_ERR_NUMERIC naming the non-finite body field and the clock. */
ssStatus ss_adapter_core_state(const ssAdapterCore *c, double x[SS_MAX_STATE], ssError *err);
/** Puts the engine body (through ops->write_body) and the extra states at x (validated: finite,
 *  unit-ish quaternion: SS_ERR_INVALID), keeping the current mass properties, and restarts the
 *  acceleration history (call it after teleporting the body). */
ssStatus ss_adapter_core_set_state(ssAdapterCore *c, const double *x, ssError *err);
/** The clock: the time of the next prestep (ODE) or substep (Bullet), s (t0 + the dts so far).
 *  NaN for a NULL core. */
double ss_adapter_core_time(const ssAdapterCore *c);
/** Sets the clock (e.g. to restart a scenario), s: SS_ERR_INVALID naming "t" unless finite. */
ssStatus ss_adapter_core_set_time(ssAdapterCore *c, double t, ssError *err);
/** The load path's output at the current body state and clock, evaluated afresh (ss_model_loads;
 *  for outputs). */
ssStatus ss_adapter_core_loads(ssAdapterCore *c, ssLoads *out, ssError *err);
/** Pushes mass properties mp (FRD, inertia about mp->com) and added mass ma (about O, FRD; as in
 *  ssLoads) into the body from outside a step, through the path the prestep uses
 *  (ss_adapter_core_push_mass: split, validation, COM move with the velocity correction, shapes
 *  re-offset), once the body is checked finite (ss_adapter_core_state). On an error nothing
 *  changes. The next prestep pushes the model's again; for tests and users who drive the mass
 *  themselves. */
ssStatus ss_adapter_core_set_mass(ssAdapterCore *c, const ssMassProps *mp, const double ma[6][6], ssError *err);
/** One prestep of dt > 0 s (the sequence at the top). On an error no force has been added and
 *  the clock has not advanced. */
ssStatus ss_adapter_core_prestep(ssAdapterCore *c, double dt, ssError *err);
/** The counters, with adapter_time and model_time estimated for all presteps so far. */
void ss_adapter_core_stats(const ssAdapterCore *c, ssAdapterStats *out);

/** x[13..n) + dt dx[13..n) into out[13..n): the states the engines do not integrate (the
 *  propeller speed integral, the pressure-blow gas states), advanced by explicit Euler with the
 *  derivatives of the prestep's load path (the engines' own scheme is first order too; the
 *  reference integrates the same derivatives with RK4 / Dormand-Prince). */
void ss_adapter_advance_states(int n, const double *x, const double *dx, double dt, double *out);

/** The cost of one call of `now` (s): the fastest of a few runs of back-to-back reads. */
double ss_adapter_clock_read_cost(double (*now)(void));


/* ---- the contact law (ssContactLaw: subsim/sim.h) ------------------------------------------ */


/** The law's force for penetration d (m) and rate d_rate (m/s): max(0, kp d + kd d_rate) for
 *  d > 0, else 0, N. */
double ss_contact_law_force(const ssContactLaw *law, double d, double d_rate);

/** The law of a body of mass M (kg, > 0) bouncing on its contact with natural period `period`
 *  (s, > 0) and damping ratio zeta (>= 0): kp = M (2 pi / period)^2, kd = 2 zeta sqrt(kp M). For
 *  contacts between free bodies (scene floes; ODE's mass-scaled default surface). */
ssContactLaw ss_contact_law_from_period(double M, double period, double zeta);

/** The law as the soft constraint of an implicit (semi-implicit Euler) step h (s) whose load is
 *  shared by n >= 1 contact points: ERP = h kp / (h kp + kd), per-point CFM = n / (h kp + kd)
 *  (ODE's units, m/(N s)). With these the constraint force is the spring-damper's, implicit in
 *  the end-of-step penetration and rate (ODE manual, "Soft constraint and constraint force
 *  mixing"). Bullet's contact stiffness/damping give the same pair from (kp, kd) directly. */
void ss_contact_soft_params(const ssContactLaw *law, double h, int n, double *erp, double *cfm);

#ifdef __cplusplus
}
#endif

#endif /* SUBSIM_ADAPTER_CORE_H */
