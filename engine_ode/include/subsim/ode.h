/** @file
 * subsim in ODE: a subsim submarine as one ODE rigid body in a world the USER created and owns.
 *
 * The user keeps everything ODE: dInitODE2/dCloseODE (this library never calls them and keeps
 * no global state), the world (its gravity, ERP/CFM, damping defaults, other bodies and
 * joints), the space and the collision callback. The submarine is a dBodyID plus a few geoms
 * (pressure hull, casing, sail) in the user's space.
 *
 *     dInitODE2(0);
 *     dWorldID world = dWorldCreate();          dSpaceID space = dHashSpaceCreate(0);
 *     ssModel *model = ss_model_create(&scenario, &err);        (subsim/sim.h)
 *     ssOdeDef def = ss_default_ode_def();      (z up, sea at z = 0)
 *     ssOdeSub *sub = ss_ode_sub_create(world, space, model, &def, &err);
 *     for (;;) {
 *         if (ss_ode_sub_prestep(sub, dt, &err) != SS_OK) break;   (loads + mass push)
 *         dSpaceCollide(space, ...);  dWorldStep(world, dt);  dJointGroupEmpty(contacts);
 *         ss_adapter_core_state(ss_ode_sub_core(sub), x, &err);  (sim.h's state; subsim/adapter_core.h)
 *     }
 *     ss_ode_sub_destroy(sub);  ss_model_destroy(model);  dSpaceDestroy(space); ...
 *
 * What ss_ode_sub_prestep does, before each dWorldStep (ODE clears force accumulators after
 * every step):
 *   1. reads the body and maps it to subsim's state (NED/FRD, subsim/adapter.h frames);
 *   2. evaluates THE load path of sim.h (ss_model_derivs -> ss_model_loads: tank water, mass
 *      composition, submergence, hydrostatics, hydrodynamics, propeller, blow) at the sub's
 *      clock t — no physics in this adapter;
 *   3. pushes the new mass, full inertia tensor and COM into the body (docs/physics-model.md §9): the body
 *      origin is always the COM, so a COM change by dc moves the body by R dc, adds
 *      omega x R dc to its velocity and re-offsets every geom (dGeomSetOffsetPosition): the
 *      hull does not move and hull-point velocities are unchanged; the mass goes in through
 *      dMassSetParameters with the products of inertia, after validation (ODE would abort);
 *   4. folds the added mass into the body (subsim/adapter.h split: mass m + alpha, inertia
 *      I_G + A_rot, both scaled by the balancing factor that keeps the explicit residual's
 *      spectral radius minimal; 1.00 for the default boat) and applies, with
 *      dBodyAddForce/dBodyAddTorque, the load path's wrench
 *      including the true weight at the true COM, minus the explicit added-mass residual and
 *      the engine's own Coriolis of the inflated part (body gravity is off:
 *      dBodySetGravityMode(body, 0), so the world's gravity never acts on the hull);
 *   5. advances the states ODE does not integrate (propeller speed integral, pressure-blow
 *      gas states) by explicit Euler over dt and advances the sub's clock to t + dt: after
 *      the prestep the body reaches t + dt when the user calls dWorldStep(world, dt).
 *
 * Contact: the geoms collide like any other ODE geoms; docs/physics-model.md §9's contact-softness rules apply
 * (derive ERP/CFM from the hull's mass and step): ss_ode_sub_contact_surface gives surface
 * parameters so derived (ssOdeDef contact_*), for a user's own collision callback; the
 * runner layer (subsim/runner.h, its ODE backend) uses the law's version against the scenario's ice and seabed. The added-mass residual uses the previous
 * step's acceleration by default, which keeps static contact loads right.
 *
 * Joints on the hull: ODE stores joint anchors relative to the body origin, which moves with the
 * COM. Register ball joints attached to the hull with ss_ode_sub_attach_joint (anchor in hull
 * coordinates, FRD from O): after every mass push that moves the COM the adapter sets the hull
 * side's anchor back to that hull point and keeps the other body's anchor where it was in that
 * body (dJointSetBallAnchor + dJointSetBallAnchor2), so the joint neither jumps nor forgets an
 * existing error (docs/physics-model.md §9). Other joint types are not re-anchored (SS_ERR_UNSUPPORTED).
 *
 * Lifetime: destroy the sub before the world, the space and the model. Several subs may share
 * one ssModel (it is immutable); each sub owns its mutable load-path memory (ssWork). A sub is
 * used from one thread at a time, like the ODE world it lives in.
 *
 * Errors: every function returns an ssStatus and fills an ssError naming the quantity and value;
 * invalid inputs (non-finite states, non-positive-definite tensors) are caught before they reach
 * ODE's assertions (Debian's libode aborts on them). Nothing is printed.
 */
#ifndef SUBSIM_ODE_H
#define SUBSIM_ODE_H

#include <ode/ode.h>

#include "subsim/adapter.h"
#include "subsim/adapter_core.h"
#include "subsim/sim.h"

#ifdef __cplusplus
extern "C" {
#endif

#define SS_ODE_MAX_GEOMS 3  /**< hull, casing, sail */

/** Collision shape of the pressure hull: subsim/adapter_core.h's (the old names stay). */
typedef ssHullCollisionShape ssOdeHullShape;
#define SS_ODE_HULL_CONVEX SS_HULL_COLLISION_CONVEX /**< = SS_HULL_COLLISION_CONVEX */
#define SS_ODE_HULL_CAPSULE SS_HULL_COLLISION_CAPSULE /**< = SS_HULL_COLLISION_CAPSULE */
#define SS_ODE_HULL_NONE SS_HULL_COLLISION_NONE /**< = SS_HULL_COLLISION_NONE */

/** Acceleration used for the explicit added-mass residual: subsim/adapter_core.h's. */
typedef ssAdapterAccel ssOdeAccel;
#define SS_ODE_ACCEL_PREVIOUS SS_ADAPTER_ACCEL_PREVIOUS /**< = SS_ADAPTER_ACCEL_PREVIOUS */
#define SS_ODE_ACCEL_PREDICTED SS_ADAPTER_ACCEL_PREDICTED /**< = SS_ADAPTER_ACCEL_PREDICTED */

/** How the submarine goes into the ODE world. Start from ss_default_ode_def(). */
typedef struct ssOdeDef {
    ssWorldFrame frame;           /**< up axis and sea level of the engine world (default z up,
                                       sea at 0) */
    ssAdapterSettings adapter;    /**< added-mass scheme and balancing, acceleration, rho
                                       checks, hull shape (subsim/adapter_core.h; defaults
                                       ss_default_adapter_settings()) */
    unsigned long category_bits;  /**< dGeomSetCategoryBits of every geom (default ~0) */
    unsigned long collide_bits;   /**< dGeomSetCollideBits of every geom (default ~0) */
    /* Contact surface defaults (ss_ode_sub_contact_surface; used by the CLI runner's collision
     * callback, offered to users with their own). ODE's softness is absolute (docs/physics-model.md §9), so it
     * is derived from the engine mass M of the hull (mass + folded added mass) and the step h:
     * total stiffness kp = M (2 pi / contact_period)^2, damping kd = 2 zeta sqrt(kp M), shared
     * by the n contact points of a geom pair: ERP = h kp / (h kp + kd), CFM = n / (h kp + kd). */
    double contact_period;        /**< natural period of the hull bouncing on its contacts, s
                                       (> 0; default 0.05: the static penetration under the
                                       default boat's 480 N net buoyancy is ~0.03 mm) */
    double contact_damping_ratio; /**< zeta, >= 0 (default 1: critically damped, no rebound) */
    double contact_mu;            /**< Coulomb friction coefficient, >= 0 (default 0.5) */
} ssOdeDef;

/** The defaults given at each ssOdeDef field (z up, sea at z = 0, balanced split, convex hull). */
ssOdeDef ss_default_ode_def(void);

/** A subsim submarine in an ODE world (opaque): its body, geoms, the load path's memory and the
 *  states ODE does not integrate. Owned by the caller; one thread at a time. */
typedef struct ssOdeSub ssOdeSub;

/** Creates the body (in `world`, at the model's initial state mapped to the engine frame) and
 *  its geoms (in `space`; space may be 0: geoms in no space). The model must outlive the sub.
 *  def may be NULL (defaults). Fails with SS_ERR_INVALID on bad arguments/definition fields,
 *  SS_ERR_UNSUPPORTED if libode is not double precision, SS_ERR_NUMERIC if the start-up
 *  spectral radius reaches def->max_spectral_radius, SS_ERR_NOMEM. ODE must be initialised
 *  (dInitODE2) by the caller. */
ssOdeSub *ss_ode_sub_create(dWorldID world, dSpaceID space, const ssModel *model,
                            const ssOdeDef *def, ssError *err);
/** Destroys the body and geoms (not the world, space or model). NULL is a no-op. */
void ss_ode_sub_destroy(ssOdeSub *sub);

/** Call before every dWorldStep(world, dt) (see above). dt > 0, s. No allocation.
 *  @return SS_OK; SS_ERR_INVALID (NULL sub, bad dt, mass properties an engine cannot take);
 *          SS_ERR_NUMERIC (a non-finite body state, a failing load path, a non-finite wrench).
 *          On an error no force has been added for this step and the clock has not advanced. */
ssStatus ss_ode_sub_prestep(ssOdeSub *sub, double dt, ssError *err);

/** Contact surface parameters for a geom pair with n_contacts contact points between this hull
 *  and a static obstacle at step dt (see ssOdeDef): mode dContactSoftERP | dContactSoftCFM |
 *  dContactApprox1, mu, soft_erp, soft_cfm from the hull's current engine mass. n_contacts >= 1,
 *  dt > 0. */
ssStatus ss_ode_sub_contact_surface(const ssOdeSub *sub, double dt, int n_contacts,
                                    dSurfaceParameters *out, ssError *err);

/** Contact surface parameters for n_contacts >= 1 points of a geom pair following the contact
 *  law `law` (subsim/sim.h ssContactLaw) at step dt > 0 s: mode dContactSoftERP | dContactSoftCFM |
 *  dContactApprox1, friction mu, ERP = h kp / (h kp + kd), CFM = n / (h kp + kd) per point
 *  (ss_contact_soft_params), so the pair's total force is the law's. */
void ss_ode_contact_surface_law(const ssContactLaw *law, double dt, int n_contacts, double mu,
                                dSurfaceParameters *out);

/** World positions (engine world, m) of the collision shape's vertices: the convex hull's
 *  vertices (or the capsule's two end centres for SS_ODE_HULL_CAPSULE), then the 8 corners of
 *  each box (casing, sail). Writes at most max points; returns the number available. For
 *  measuring penetration against planes and boxes from the geometry. */
int ss_ode_sub_shape_points(const ssOdeSub *sub, double (*out)[3], int max);

/** Maximum joints ss_ode_sub_attach_joint keeps per hull. */
#define SS_ODE_MAX_JOINTS 8

/** Registers a ball joint (dJointTypeBall) attached to this sub's body (as body 1 or 2; the other
 *  body may be 0 = the static world) at the hull point anchor_frd (FRD, from O, m), and sets its
 *  anchor there now (both sides: dJointSetBallAnchor at that point's world position). After every
 *  COM move the hull side is re-anchored to the same hull point (see "Joints on the hull"). The
 *  joint stays the user's (not destroyed with the sub); registering it again updates its anchor.
 *  SS_ERR_INVALID (NULL, not attached to the hull, non-finite anchor), SS_ERR_UNSUPPORTED (not a
 *  ball joint), SS_ERR_NOMEM (more than SS_ODE_MAX_JOINTS). */
ssStatus ss_ode_sub_attach_joint(ssOdeSub *sub, dJointID joint, const double anchor_frd[3],
                                 ssError *err);
/** Stops re-anchoring a joint (call before destroying it while the sub lives). Returns 1 if it
 *  was registered, 0 if not. */
int ss_ode_sub_detach_joint(ssOdeSub *sub, dJointID joint);
/** World position (engine world, m) and velocity (m/s) of the hull point p_frd (FRD, from O);
 *  pos or vel may be NULL. */
void ss_ode_sub_hull_point(const ssOdeSub *sub, const double p_frd[3], double pos[3], double vel[3]);

/** Forgets the previous-step acceleration (call after teleporting the body yourself). */
void ss_ode_sub_reset_history(ssOdeSub *sub);

/** The hull's ODE body (owned by the sub: do not destroy it; its origin is the COM). */
dBodyID ss_ode_sub_body(const ssOdeSub *sub);
/** Number of geoms of the sub (0 with SS_ODE_HULL_NONE, else 1 to SS_ODE_MAX_GEOMS). */
int ss_ode_sub_geom_count(const ssOdeSub *sub);
/** Geom i (0 = hull, then casing and sail when present); 0 if out of range. dGeomGetData of
 *  every geom and dBodyGetData of the body return the ssOdeSub pointer. */
dGeomID ss_ode_sub_geom(const ssOdeSub *sub, int i);
/** 1 if geom belongs to this sub. */
int ss_ode_sub_owns_geom(const ssOdeSub *sub, dGeomID geom);

/** What the adapter last pushed and applied. */
typedef struct ssOdeApplied {
    ssMassProps mass;             /**< the boat's true mass properties (FRD, about the COM) */
    ssAddedMassSplit split;       /**< the added-mass split (engine mass/inertia, residual) */
    double engine_inertia_b[3][3];/**< the tensor given to ODE, engine body axes, kg m^2 */
    double com_b[3];              /**< body origin (the COM) relative to O, engine body axes, m */
    double force_w[3];            /**< last force added, engine world, N */
    double torque_w[3];           /**< last torque added, engine world, N m */
    double nudot[6];              /**< acceleration used for the residual, FRD (m/s^2, rad/s^2) */
} ssOdeApplied;
/** Copies what the adapter last pushed and applied into out (diagnostics, tests). */
void ss_ode_sub_applied(const ssOdeSub *sub, ssOdeApplied *out);

/** Counters and extremes of a sub's run so far (ss_ode_sub_stats()): subsim/adapter_core.h's
 *  ssAdapterStats (steps = presteps; adapter_time = the whole ss_ode_sub_prestep, CLOCK_MONOTONIC). */
typedef ssAdapterStats ssOdeStats;
/** Copies the sub's counters into out. */
void ss_ode_sub_stats(const ssOdeSub *sub, ssOdeStats *out);
/** The sub's adapter core: the sub API every adapter has (state, set_state, time, set_time,
 *  loads, set_mass: subsim/adapter_core.h, e.g. ss_adapter_core_state(ss_ode_sub_core(sub), x,
 *  &err)). NULL for a NULL sub; valid until ss_ode_sub_destroy. */
ssAdapterCore *ss_ode_sub_core(ssOdeSub *sub);

/** rho(M_E^-1 M_res) of the split now in the body. */
double ss_ode_sub_spectral_radius(const ssOdeSub *sub);

#ifdef __cplusplus
}
#endif

#endif /* SUBSIM_ODE_H */
