/** @file
 * subsim in Bullet: a subsim submarine as one btRigidBody in a btDiscreteDynamicsWorld the USER
 * created and owns (their gravity, bodies, constraints). Pure C header: opaque handles, no C++
 * types; the world is passed as `void *` pointing at a btDiscreteDynamicsWorld built with
 * -DBT_USE_DOUBLE_PRECISION (Debian: `pkg-config bullet-float64`).
 *
 *     ssBulletWorld *bw = ss_bullet_world_create(gravity, &err);      (or your own world)
 *     ssModel *model = ss_model_create(&scenario, &err);
 *     ssBulletDef def = ss_default_bullet_def();                      (z up, sea at z = 0)
 *     ssBulletSub *sub = ss_bullet_sub_create(ss_bullet_world_handle(bw), model, &def, &err);
 *     for (;;) {
 *         ss_bullet_world_step(bw, dt, max_substeps, fixed_dt, NULL, &err);
 *         ss_adapter_core_state(ss_bullet_sub_core(sub), x, &err);  (sim.h's state; subsim/adapter_core.h)
 *     }
 *     ss_bullet_sub_destroy(sub);  ss_bullet_world_destroy(bw);  ss_model_destroy(model);
 *
 * Every internal substep (Bullet's pre-tick callback; stepSimulation applies gravity once per
 * call and clears forces once after all substeps, so nothing else is per-substep), the adapter:
 *   1. clears the hull's force/torque accumulators;
 *   2. maps the body to sim.h's state (subsim/adapter.h frames) and evaluates THE load path
 *      (ss_model_derivs -> ss_model_loads) at the sub's clock;
 *   3. pushes mass, full inertia tensor and COM (the added-mass split of subsim/adapter.h folded
 *      in): Bullet's body frame is the COM with principal axes, so the tensor is diagonalised
 *      relative to the previous principal frame (continuous), the hull shapes sit at fixed
 *      poses in an inner btCompoundShape, the single child of the body's compound, re-offset by
 *      the inverse of (Q, c), and the body is moved so that the hull does not move, with
 *      v' = v + w x dc (hull-point velocities unchanged);
 *   4. applies the load path's wrench (ss_adapter_engine_wrench: true weight at the true COM,
 *      hydrodynamics, explicit added-mass residual) as a central force and a torque. World
 *      gravity never acts on the hull (BT_DISABLE_WORLD_GRAVITY OR-ed into its flags, which keep
 *      BT_ENABLE_GYROSCOPIC_FORCE_IMPLICIT_BODY); the hull never deactivates;
 *   5. advances the states Bullet does not integrate (propeller integral, pressure-blow gas) by
 *      explicit Euler and the sub's clock by the substep.
 *
 * One pre-tick slot per world: the adapter installs a dispatcher (shared by all subs of that
 * world) that runs the user's own pre-tick callback first (an already-installed one is kept;
 * or set one with ss_bullet_set_user_pretick). Bullet stores one user pointer for both tick
 * callbacks: while a sub exists, btDynamicsWorld::getWorldUserInfo() returns the dispatcher; use
 * ss_bullet_world_user_info() for yours. Destroying the last sub restores the user's callback.
 *
 * Errors: every function returns an ssStatus and fills an ssError; nothing is printed. */
#ifndef SUBSIM_BULLET_H
#define SUBSIM_BULLET_H

#include "subsim/adapter.h"
#include "subsim/adapter_core.h"
#include "subsim/floater.h"
#include "subsim/sim.h"

#ifdef __cplusplus
extern "C" {
#endif

/* ---- a tiny world helper (for C programs; the adapter works in any world) ------------------- */

/** A helper-made Bullet world (opaque): the btDiscreteDynamicsWorld, its broadphase, dispatcher,
 *  solver and the static bodies added through the helper. Owned by the caller. */
typedef struct ssBulletWorld ssBulletWorld;

/** A btDiscreteDynamicsWorld (dbvt broadphase, default collision configuration, sequential
 *  impulse solver) with the given gravity (engine world, m/s^2; NULL = 0). */
ssBulletWorld *ss_bullet_world_create(const double gravity[3], ssError *err);
/** Destroys the world and every static body added through the helper. Destroy the subs first. */
void ss_bullet_world_destroy(ssBulletWorld *w);
/** The btDiscreteDynamicsWorld*, for ss_bullet_sub_create. */
void *ss_bullet_world_handle(ssBulletWorld *w);
/** btDiscreteDynamicsWorld::stepSimulation(dt, max_substeps, fixed_dt); *substeps (may be NULL)
 *  receives the number of internal substeps taken. SS_ERR_INVALID for a NULL world or a bad dt. */
ssStatus ss_bullet_world_step(ssBulletWorld *w, double dt, int max_substeps, double fixed_dt, int *substeps,
                              ssError *err);
/** A static plane n . p = constant (n normalised by Bullet), e.g. a seabed; *index (may be NULL)
 *  receives the body's index among the helper's bodies. SS_ERR_INVALID on bad arguments. */
ssStatus ss_bullet_world_add_static_plane(ssBulletWorld *w, const double normal[3], double constant, int *index,
                                          ssError *err);
/** A box of half extents `half` (m) and `mass` (kg; 0 = static) at `pos` (engine world, m),
 *  under the world's gravity (no water forces: it is the user's own body); *index (may be NULL)
 *  receives its index. SS_ERR_INVALID on bad arguments. */
ssStatus ss_bullet_world_add_box(ssBulletWorld *w, const double half[3], double mass, const double pos[3], int *index,
                                 ssError *err);
/** Gives body `index` of the helper (an obstacle: ice, seabed) the contact law `law`
 *  (subsim/sim.h ssContactLaw): Bullet's contact stiffness and damping
 *  (btCollisionObject::setContactStiffnessAndDamping), shared by the helper world's solver
 *  equally among the penetrating points of each manifold with it, so that the total force is the
 *  law's whatever the number of points; the law's friction is the contact's Coulomb coefficient
 *  (the manifold's combined friction, not Bullet's product of the two bodies'). Only in worlds
 *  made by ss_bullet_world_create. SS_ERR_INVALID for a bad index or law. */
ssStatus ss_bullet_world_set_contact_law(ssBulletWorld *w, int index, const ssContactLaw *law, ssError *err);
/** Position (engine world, m) of a body added through the helper. SS_ERR_INVALID if the index is
 *  out of range. */
ssStatus ss_bullet_world_body_position(const ssBulletWorld *w, int index, double pos[3], ssError *err);

/** The user's pre-tick callback, run by the dispatcher before the subs' work in every substep:
 *  cb(world, dt, user), world the btDiscreteDynamicsWorld*. NULL cb removes it. Fails
 *  (SS_ERR_INVALID) if no sub is attached to `world` (set the callback on the world yourself
 *  then: the first sub keeps it). */
typedef void (*ssBulletPreTick)(void *world, double dt, void *user);
/** Sets (cb != NULL) or removes (cb == NULL) the user's pre-tick callback of `world` (a
 *  btDiscreteDynamicsWorld* with at least one sub; see ssBulletPreTick). SS_OK, or
 *  SS_ERR_INVALID when no sub is attached to the world. */
ssStatus ss_bullet_set_user_pretick(void *world, ssBulletPreTick cb, void *user, ssError *err);
/** The world user pointer the user had set (Bullet's getWorldUserInfo returns the dispatcher
 *  while subs exist); the plain getWorldUserInfo() when no sub is attached. */
void *ss_bullet_world_user_info(void *world);

/* ---- the submarine ------------------------------------------------------------------------- */

/** Collision shape of the pressure hull: subsim/adapter_core.h's (the old names stay; NONE: a
 *  tiny sphere with collision response disabled keeps Bullet happy). */
typedef ssHullCollisionShape ssBulletHullShape;
#define SS_BULLET_HULL_CONVEX SS_HULL_COLLISION_CONVEX /**< = SS_HULL_COLLISION_CONVEX */
#define SS_BULLET_HULL_CAPSULE SS_HULL_COLLISION_CAPSULE /**< = SS_HULL_COLLISION_CAPSULE */
#define SS_BULLET_HULL_NONE SS_HULL_COLLISION_NONE /**< = SS_HULL_COLLISION_NONE */

/** Acceleration used for the explicit added-mass residual: subsim/adapter_core.h's. */
typedef ssAdapterAccel ssBulletAccel;
#define SS_BULLET_ACCEL_PREVIOUS SS_ADAPTER_ACCEL_PREVIOUS /**< = SS_ADAPTER_ACCEL_PREVIOUS */
#define SS_BULLET_ACCEL_PREDICTED SS_ADAPTER_ACCEL_PREDICTED /**< = SS_ADAPTER_ACCEL_PREDICTED */

/** How the submarine goes into the Bullet world. Start from ss_default_bullet_def(). */
typedef struct ssBulletDef {
    ssWorldFrame frame;           /**< up axis and sea level of the engine world (default z up, 0) */
    ssAdapterSettings adapter;    /**< added-mass scheme and balancing, acceleration, rho
                                       checks, hull shape (subsim/adapter_core.h) */
    int collision_group;          /**< addRigidBody group (default 1, btBroadphaseProxy default) */
    int collision_mask;           /**< addRigidBody mask (default -1: all) */
} ssBulletDef;

/** The defaults given at each ssBulletDef field (z up, sea at z = 0, balanced split, convex). */
ssBulletDef ss_default_bullet_def(void);

/** A subsim submarine in a Bullet world (opaque): its btRigidBody and shapes, the load path's
 *  memory and the states Bullet does not integrate. Owned by the caller; one thread at a time. */
typedef struct ssBulletSub ssBulletSub;

/** Creates the body at the model's initial state and adds it to `world` (a
 *  btDiscreteDynamicsWorld*). def may be NULL. SS_ERR_INVALID (bad arguments), SS_ERR_NUMERIC
 *  (start-up spectral radius >= def->max_spectral_radius), SS_ERR_NOMEM. The model and the
 *  world must outlive the sub. */
ssBulletSub *ss_bullet_sub_create(void *world, const ssModel *model, const ssBulletDef *def,
                                  ssError *err);
/** Removes the body from the world and frees it (the world and model stay). NULL: no-op. */
void ss_bullet_sub_destroy(ssBulletSub *sub);

/** The first error met inside a substep (the pre-tick callback cannot return one); SS_OK if
 *  none. After an error the sub stops applying loads until ss_bullet_sub_clear_error. */
ssStatus ss_bullet_sub_error(const ssBulletSub *sub, ssError *err);
/** Forgets the recorded substep error (and the acceleration history): the sub applies loads
 *  again from the next substep. NULL: no-op. */
void ss_bullet_sub_clear_error(ssBulletSub *sub);

/** Forgets the previous-substep acceleration (call after teleporting the body yourself). */
void ss_bullet_sub_reset_history(ssBulletSub *sub);
/** The btRigidBody* of the hull (its user pointer is the sub). */
void *ss_bullet_sub_body(const ssBulletSub *sub);

/** The hull frame (engine body axes at O) in the engine world: position of O, rotation
 *  (engine hull axes -> engine world, row-major). */
void ss_bullet_sub_hull_pose(const ssBulletSub *sub, double pos[3], double R[3][3]);
/** World position and velocity of the hull point p_hull (engine body axes, from O). */
void ss_bullet_sub_hull_point(const ssBulletSub *sub, const double p_hull[3], double pos[3],
                              double vel[3]);

/** The hull's contacts after the last stepSimulation (Bullet's persistent manifolds of the
 *  hull's body, last internal substep). */
typedef struct ssBulletContacts {
    int points;              /**< contact points with distance <= 0 or a normal impulse > 0 */
    double max_penetration;  /**< largest -distance of those points, m (0 if none) */
    double force_w[3];       /**< sum of normal impulses / substep on the hull over those points
                                  (a point just outside contact, distance > 0, can still take an
                                  impulse), engine world, N */
} ssBulletContacts;
/** The hull's contacts after the last stepSimulation, into out (see ssBulletContacts). */
void ss_bullet_sub_contacts(const ssBulletSub *sub, ssBulletContacts *out);
/** The same contact points one by one: pf[i] = the point on the hull (engine world) and the
 *  force on the hull there (normal and friction impulses / substep, engine world, N). Writes at most
 *  max points and returns how many it wrote. */
int ss_bullet_sub_contact_points(const ssBulletSub *sub, double (*pf)[6], int max);
/** The vertices of the hull's collision shape in the engine world now (convex hull vertices,
 *  box corners; capsule: its end caps' extreme points), for a geometric penetration measure.
 *  Writes at most max points to pts and returns the total count (may exceed max). */
int ss_bullet_sub_shape_points(const ssBulletSub *sub, double (*pts)[3], int max);

/** What the adapter last pushed into the body and applied (ss_bullet_sub_applied()). */
typedef struct ssBulletApplied {
    ssMassProps mass;              /**< the boat's true mass properties (FRD) */
    ssAddedMassSplit split;        /**< the split in the body */
    double engine_inertia_b[3][3]; /**< the full engine tensor, engine hull axes, kg m^2 */
    double principal[3][3];        /**< Q: columns = principal axes in engine hull axes */
    double diag[3];                /**< the diagonal given to setMassProps, kg m^2 */
    double com_b[3];               /**< COM relative to O, engine hull axes, m */
    double bullet_mass;            /**< 1 / getInvMass() */
    double bullet_inertia_world[3][3]; /**< inverse of getInvInertiaTensorWorld() */
    /** last force applied, engine world, N (torque_w: last torque, engine world, N m) */
    double force_w[3], torque_w[3];/**< last applied, engine world */
    /** acceleration used for the residual, FRD (m/s^2, rad/s^2) */
    double nudot[6];
    int flags;                     /**< btRigidBody::getFlags() */
    int activation_state;          /**< btCollisionObject::getActivationState() (4 = disabled) */
} ssBulletApplied;
/** Copies what the adapter last pushed and applied into out (diagnostics, tests). */
void ss_bullet_sub_applied(const ssBulletSub *sub, ssBulletApplied *out);

/** Counters and extremes of a sub's run so far (ss_bullet_sub_stats()): subsim/adapter_core.h's
 *  ssAdapterStats (steps = internal substeps). */
typedef ssAdapterStats ssBulletStats;
/** Copies the sub's counters into out. */
void ss_bullet_sub_stats(const ssBulletSub *sub, ssBulletStats *out);
/** The sub's adapter core: the sub API every adapter has (state, set_state, time, set_time,
 *  loads, set_mass: subsim/adapter_core.h, e.g. ss_adapter_core_state(ss_bullet_sub_core(sub), x,
 *  &err)). NULL for a NULL sub; valid until ss_bullet_sub_destroy. */
ssAdapterCore *ss_bullet_sub_core(ssBulletSub *sub);

/* ---- more world-helper bodies (scenes) ------------------------------------------------------ */

/** A sphere of `radius` (m) and `mass` (kg; 0 = static) at `pos` (engine world, m), under the
 *  world's gravity; *index (may be NULL) receives its index. SS_ERR_INVALID on bad arguments. */
ssStatus ss_bullet_world_add_sphere(ssBulletWorld *w, double radius, double mass, const double pos[3], int *index,
                                    ssError *err);
/** The btRigidBody* of a body added through the helper (NULL if the index is out of range); the
 *  helper owns it. */
void *ss_bullet_world_body(const ssBulletWorld *w, int index);
/** A static btBvhTriangleMeshShape body at `pos` (engine world, m) from n_vertices vertices
 *  (3 doubles each, m) and n_triangles triangles (3 vertex indices each), both copied into the
 *  helper (Bullet's triangle meshes collide as static bodies only; e.g. a pier, or a shape to
 *  derive a floater definition from); *index (may be NULL) receives its index. SS_ERR_INVALID
 *  on bad arguments (naming the triangle and vertex). */
ssStatus ss_bullet_world_add_static_trimesh(ssBulletWorld *w, const double *vertices, int n_vertices,
                                            const int *triangles, int n_triangles, const double pos[3], int *index,
                                            ssError *err);
/** Sets one body's own gravity (btRigidBody::setGravity, engine world m/s^2; e.g. scene bodies in
 *  a world whose gravity is 0 because the subs apply their weight themselves). Bullet resets it
 *  when the world's gravity is set again. SS_ERR_INVALID on bad arguments. */
ssStatus ss_bullet_body_set_gravity(void *body, const double g[3], ssError *err);

/* ---- joints on the hull --------------------------------------------------------------------- */
/* Bullet keeps a constraint's pivot in each body's frame, and the hull's body frame is its COM and
 * principal axes, which move at every mass push. Register a btPoint2PointConstraint acting on the
 * hull with its anchor in hull coordinates (FRD, from O): after every mass push the adapter sets
 * the hull side's pivot back to T_HB^-1 (the hull point), so the joint stays on the same hull point
 * in the world (docs/physics-model.md §9). */

/** Registers `constraint` (a btPoint2PointConstraint*, the hull's body as A or B) with its hull
 *  anchor anchor_frd (FRD, from O, m); sets the hull's pivot there now and the other body's pivot
 *  on the same world point (assembled). The constraint stays the user's. SS_ERR_INVALID (NULL,
 *  not on this hull, non-finite), SS_ERR_UNSUPPORTED (another constraint type). */
ssStatus ss_bullet_sub_attach_constraint(ssBulletSub *sub, void *constraint,
                                         const double anchor_frd[3], ssError *err);
/** Stops re-anchoring (call before deleting the constraint while the sub lives). 1 if it was
 *  registered, 0 if not. */
int ss_bullet_sub_detach_constraint(ssBulletSub *sub, void *constraint);
/** World-helper ball joint (btPoint2PointConstraint) between two dynamic bodies (btRigidBody*)
 *  at the world point `pivot` (engine world, m), with joint feedback; the helper owns it (freed
 *  by ss_bullet_world_destroy); *index (may be NULL) receives its index. SS_ERR_INVALID on bad
 *  arguments. */
ssStatus ss_bullet_world_add_ball_joint(ssBulletWorld *w, void *body_a, void *body_b, const double pivot[3], int *index,
                                        ssError *err);
/** Removes a helper joint from the world and frees it (its index is not reused). Remove the joints
 *  on a body before destroying that body (a sub: before ss_bullet_sub_destroy, after
 *  ss_bullet_sub_detach_constraint). SS_ERR_INVALID if out of range or already removed. */
ssStatus ss_bullet_world_remove_joint(ssBulletWorld *w, int index, ssError *err);
/** The btPoint2PointConstraint* of a helper joint (NULL if out of range or removed). */
void *ss_bullet_world_joint(const ssBulletWorld *w, int index);
/** A helper joint's two pivots in the engine world (m; their distance is the joint error) and
 *  the constraint force on body A in the last substep (engine world, N). Any pointer may be
 *  NULL. SS_ERR_INVALID if out of range or removed. */
ssStatus ss_bullet_world_joint_state(const ssBulletWorld *w, int index, double pa[3], double pb[3], double force_a[3],
                                     ssError *err);

/* ---- floaters: hydrostatics and drag for the USER's bodies (subsim/floater.h) --------------- */
/* A floater gives a btRigidBody the user created (an ice floe, a buoy, debris) buoyancy at the
 * centroid of its submerged volume cells and a simple drag, every internal substep, from the same
 * pre-tick dispatcher as the submarines (one per world, created by the first sub or floater).
 * Frames: the shape is given in the BODY frame Bullet uses for that body — its centre of mass and
 * principal axes (getCenterOfMassTransform) — and the engine world is mapped to NED by
 * subsim/adapter.h (ssWorldFrame); the floater definition's sea_z is the NED z the engine's sea
 * level maps to. Per substep the dispatcher, for each floater: clears the body's force and torque
 * accumulators and re-applies its gravity (btRigidBody::applyGravity: stepSimulation applies
 * gravity once per call and the accumulators persist over the substeps, so without this the loads
 * would pile up) BEFORE the user's pre-tick callback, so forces the user adds there survive (forces
 * applied before stepSimulation do not: add them in ss_bullet_set_user_pretick's callback); after
 * the subs it adds the floater's force at the COM (applyCentralForce) and its moment about the COM
 * (applyTorque), and keeps the body awake while any part of it is wet.
 * Ownership: the floater owns its ssFloater (cells), not the body; destroy the floater before the
 * body and the world. Threads: like the world. Errors: the creation functions return them; an error
 * inside a substep (a non-finite body) is kept (ss_bullet_floater_error) and the floater then stops
 * applying loads. */

/** A floater attached to one btRigidBody. */
typedef struct ssBulletFloater ssBulletFloater;

/** The floater shape of a btRigidBody* (void *) from its collision shape, in its body frame:
 *  btBoxShape, btSphereShape, btCylinderShape(X/Z), btCapsuleShape(X/Z) (axis = the shape's up
 *  axis), btBvhTriangleMeshShape (one subpart, float or double vertices, 16/32-bit indices, with
 *  the local scaling; the mesh must be closed), or a btCompoundShape with exactly one such child
 *  (its child transform becomes the shape's position and rotation). SS_ERR_UNSUPPORTED for other
 *  shapes. For a mesh, def->vertices/triangles are allocated here: free them with
 *  ss_bullet_floater_def_free after creating the floater. */
ssStatus ss_bullet_floater_def_from_body(void *body, ssFloaterDef *def, ssError *err);
/** Frees the mesh arrays of ss_bullet_floater_def_from_body (no-op for other shapes). */
void ss_bullet_floater_def_free(ssFloaterDef *def);
/** Attaches a floater to `body` (a btRigidBody* in `world`, a btDiscreteDynamicsWorld*; neither
 *  owned). def is copied; frame NULL = z up, sea at 0. NULL and err on bad arguments. */
ssBulletFloater *ss_bullet_floater_create(void *world, void *body, const ssFloaterDef *def,
                                          const ssWorldFrame *frame, ssError *err);
/** Detaches and frees the floater (the body stays). NULL is a no-op. */
void ss_bullet_floater_destroy(ssBulletFloater *f);
/** The loads applied in the last substep (NED; zeros before the first). */
void ss_bullet_floater_last(const ssBulletFloater *f, ssFloaterLoads *out);
/** The body's pose and velocity in NED (body frame = Bullet's COM frame). SS_ERR_INVALID if
 *  the body holds non-finite values. */
ssStatus ss_bullet_floater_pose(const ssBulletFloater *f, ssFloaterPose *out, ssError *err);
/** The first error met inside a substep (SS_OK if none). */
ssStatus ss_bullet_floater_error(const ssBulletFloater *f, ssError *err);
/** The floater model (owned by the floater). */
const ssFloater *ss_bullet_floater_model(const ssBulletFloater *f);
/** Wall time spent in this floater's substep work so far, s (steady clock; for benchmarks). */
double ss_bullet_floater_time(const ssBulletFloater *f);

#ifdef __cplusplus
}
#endif

#endif /* SUBSIM_BULLET_H */
