/* subsim in Bullet: one btRigidBody in the user's btDiscreteDynamicsWorld, driven by the adapter
 * core (subsim/adapter_core.h) every internal substep. See subsim/bullet.h for the contract and
 * subsim/adapter.h for the frames, the added-mass split and the engine wrench. This file moves
 * numbers between subsim and Bullet (principal frames, compound re-offsets) and keeps the
 * constraints on the hull re-pivoted. */
#include "bullet_internal.h"

#define SS_BT_MAX_CHILDREN 3

struct ssBulletSub {
    ssAdapterCore core;        /* the engine-independent state and the prestep sequence */
    btDiscreteDynamicsWorld *world;
    Dispatcher *disp;
    ssBulletDef def;
    btCompoundShape *compound; /* the body's shape: one child, `inner`, at T_BH (the hull frame in
                                  the body frame) — a COM or principal-axes move updates one
                                  child transform */
    btCompoundShape *inner;    /* the hull's pieces at their fixed poses in the hull frame H */
    int nchild;
    btCollisionShape *child[SS_BT_MAX_CHILDREN];
    btTransform child_h[SS_BT_MAX_CHILDREN]; /* child poses in the hull frame H (engine body axes at O) */
    btRigidBody *body;
    btMatrix3x3 Q; /* principal axes (columns) in hull axes: T_HB = (Q, c) */
    btVector3 c;   /* COM in hull axes (engine), from O */
    double diag[3];
    double dt_last; /* the last substep, s */
    ssStatus err_status;
    ssError err;
    /* constraints on the hull (scene block at the end): re-pivoted after every mass push */
    std::vector<std::pair<btTypedConstraint *, btVector3>> joints; /* pivot: engine hull axes, from O */
};

static void reanchor_constraints(ssBulletSub *s);

/* ---- definition -------------------------------------------------------------------------- */

extern "C" ssBulletDef ss_default_bullet_def(void)
{
    ssBulletDef d;
    std::memset(&d, 0, sizeof d);
    d.frame = ss_default_world_frame();
    d.adapter = ss_default_adapter_settings();
    d.collision_group = 1;
    d.collision_mask = -1;
    return d;
}

/* ---- frames ------------------------------------------------------------------------------- */


/* T_HB = (Q, c): the body (COM, principal) frame in the hull frame */
static btTransform t_hb(const ssBulletSub *s) { return btTransform(s->Q, s->c); }

/* hull frame in the world: T_WH = T_WB T_HB^-1 */
static btTransform hull_pose(const ssBulletSub *s)
{
    return s->body->getCenterOfMassTransform() * t_hb(s).inverse();
}

static void read_body(void *eng, ssEngineBody *eb)
{
    const ssBulletSub *s = static_cast<const ssBulletSub *>(eng);
    const btTransform &T = s->body->getCenterOfMassTransform();
    btQuaternion q;
    T.getBasis().timesTranspose(s->Q).getRotation(q); /* R_WH = R_WB Q^T */
    put3(T.getOrigin(), eb->pos);
    eb->quat[0] = q.w();
    eb->quat[1] = q.x();
    eb->quat[2] = q.y();
    eb->quat[3] = q.z();
    put3(s->body->getLinearVelocity(), eb->lin_vel);
    put3(s->body->getAngularVelocity(), eb->ang_vel);
}

/* the body at engine pose eb (reference point = COM, quaternion = hull axes) */
static void write_body(void *eng, const ssEngineBody *eb)
{
    ssBulletSub *s = static_cast<ssBulletSub *>(eng);
    btQuaternion qh(eb->quat[1], eb->quat[2], eb->quat[3], eb->quat[0]);
    btMatrix3x3 Rh(qh);
    btTransform T(Rh * s->Q, v3(eb->pos));
    s->body->setCenterOfMassTransform(T);
    s->body->setLinearVelocity(v3(eb->lin_vel));
    s->body->setAngularVelocity(v3(eb->ang_vel));
    s->body->updateInertiaTensor();
    if (s->body->getBroadphaseHandle()) s->world->updateSingleAabb(s->body);
    s->body->activate(true);
}

/* ---- the mass push (docs/physics-model.md §9: COM + principal axes, diagonalised relative to the previous
 *      frame, the compound re-offset, the order of operations) -------------------------------- */

static void update_children(ssBulletSub *s)
{
    s->compound->updateChildTransform(0, t_hb(s).inverse(), true);
}

/* in_tick: called from the pre-tick callback, where the world recomputes every active body's
 * AABB in its collision detection right after (btCollisionWorld::updateAabbs): no need to do it
 * here too */
static ssStatus push_mass(void *eng, const ssEngineMass *cur, const ssEngineMass *nm, int in_tick, ssError *err)
{
    ssBulletSub *s = static_cast<ssBulletSub *>(eng);
    const double(*Ib)[3] = nm->inertia_b;
    const double *cb = nm->com_b;
    /* principal frame relative to the previous one: continuous through eigenvalue crossings */
    btMatrix3x3 I(Ib[0][0], Ib[0][1], Ib[0][2], Ib[1][0], Ib[1][1], Ib[1][2], Ib[2][0], Ib[2][1], Ib[2][2]);
    btMatrix3x3 M = s->Q.transpose() * I * s->Q, rot;
    M.diagonalize(rot, 1e-15, 64);
    btMatrix3x3 Qn = s->Q * rot;
    btVector3 dg(M[0][0], M[1][1], M[2][2]);
    for (int i = 0; i < 3; i++)
        if (!(dg[i] > 0.0 && std::isfinite(dg[i])))
            return ss_error_set(err, SS_ERR_NUMERIC, "engine.inertia", "principal moment %d of the engine tensor is %g after diagonalisation", i, dg[i]);
    btQuaternion qr;
    rot.getRotation(qr);
    double turn = qr.getAngleShortestPath();
    /* docs/physics-model.md §9's order: T_WH = T_WB T_BH(old); T_WB' = T_WH T_HB(new); v' = v + w x dx */
    const btTransform Twh = hull_pose(s);
    const btVector3 x_old = s->body->getCenterOfMassPosition();
    const btVector3 cn = v3(cb);
    const btTransform Twb(Twh.getBasis() * Qn, Twh * cn);
    const btVector3 vn = s->body->getLinearVelocity() + s->body->getAngularVelocity().cross(Twb.getOrigin() - x_old);
    double shift = (cn - s->c).length();
    s->Q = Qn;
    s->c = cn;
    s->body->setMassProps(nm->split.engine_mass, dg);
    s->body->setCenterOfMassTransform(Twb);
    s->body->updateInertiaTensor();
    s->body->setLinearVelocity(vn);
    update_children(s);
    if (!in_tick && s->body->getBroadphaseHandle()) s->world->updateSingleAabb(s->body);
    s->body->activate(true);
    ssAdapterStats *st = &s->core.stats;
    if (shift > st->com_shift_max) st->com_shift_max = shift;
    if (cur->valid && turn > st->axes_turn_max) st->axes_turn_max = turn;
    s->core.em = const_cast<ssEngineMass *>(nm); /* the constraints are re-pivoted about the new COM */
    put3(dg, s->diag);
    reanchor_constraints(s);
    return SS_OK;
}

/* ---- collision shapes -------------------------------------------------------------------- */

/* child i at p_frd (FRD, from O) with local axes = columns of rot_frd (FRD) */
static void add_child(ssBulletSub *s, btCollisionShape *shape, const double p_frd[3], const double rot_frd[3][3])
{
    double pb[3], Rb[3][3];
    ss_frame_vec_from_ned(&s->core.map, p_frd, pb);
    for (int i = 0; i < 3; i++)
        for (int j = 0; j < 3; j++)
            Rb[i][j] = s->core.map.C[0][i] * rot_frd[0][j] + s->core.map.C[1][i] * rot_frd[1][j] + s->core.map.C[2][i] * rot_frd[2][j];
    btMatrix3x3 R(Rb[0][0], Rb[0][1], Rb[0][2], Rb[1][0], Rb[1][1], Rb[1][2], Rb[2][0], Rb[2][1], Rb[2][2]);
    int i = s->nchild++;
    s->child[i] = shape;
    s->child_h[i] = btTransform(R, v3(pb));
    s->inner->addChildShape(s->child_h[i], shape);
}

static ssStatus build_shapes(ssBulletSub *s, ssError *err)
{
    const double O[3] = {0, 0, 0};
    const double I3[3][3] = {{1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
    s->compound = new btCompoundShape(true, 1);
    s->inner = new btCompoundShape(true, SS_BT_MAX_CHILDREN);
    if (!s->compound || !s->inner) return ss_error_set(err, SS_ERR_NOMEM, "bullet.shape", "out of memory for the compound shape");
    if (s->def.adapter.hull_shape == SS_BULLET_HULL_NONE) {
        add_child(s, new btSphereShape(0.01), O, I3);
        s->compound->addChildShape(t_hb(s).inverse(), s->inner);
        return SS_OK;
    }
    const ssHullDef *h = ss_hull_def(ss_model_hull(s->core.model));
    if (s->def.adapter.hull_shape == SS_BULLET_HULL_CONVEX) {
        const int ns = s->def.adapter.convex_sides, nst = s->def.adapter.convex_stations;
        std::vector<double> p(3 * (size_t)ss_hull_polytope(h, ns, nst, nullptr, 0));
        const int np = ss_hull_polytope(h, ns, nst, reinterpret_cast<double(*)[3]>(p.data()), (int)(p.size() / 3));
        btConvexHullShape *cv = new btConvexHullShape();
        for (int k = 0; k < np; k++) cv->addPoint(btVector3(p[3 * k], p[3 * k + 1], p[3 * k + 2]), k == np - 1);
        cv->setMargin(0.0); /* Bullet inflates convex hulls by the margin: none, so that a contact's
                               depth is the geometry's and the contact law acts on it */
        add_child(s, cv, O, I3);  /* points in FRD, local axes = FRD */
    } else {
        double R = 0.5 * h->diameter, len = std::fmax(h->length - 2.0 * R, 1e-6);
        add_child(s, new btCapsuleShapeX(R, len), O, I3);
    }
    ssHullBox box[2];
    const int nbox = ss_hull_collision_boxes(h, box); /* casing, sail */
    for (int b = 0; b < nbox; b++)
        add_child(s, new btBoxShape(btVector3(0.5 * box[b].size[0], 0.5 * box[b].size[1], 0.5 * box[b].size[2])),
                  box[b].center, SS_CONST_M3(box[b].axes));
    s->compound->addChildShape(t_hb(s).inverse(), s->inner);
    return SS_OK;
}

/* ---- the substep ---------------------------------------------------------------------------- */

static double steady_now()
{
    return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

static void add_wrench(void *eng, const double f[3], const double t[3])
{
    btRigidBody *b = static_cast<ssBulletSub *>(eng)->body;
    b->applyCentralForce(v3(f));
    b->applyTorque(v3(t));
}

static const ssAdapterEngine BULLET_ENGINE = {"Bullet", read_body, write_body, push_mass, add_wrench, steady_now};

/* the dispatcher's call, every substep */
static void sub_tick(void *self, double dt)
{
    ssBulletSub *s = static_cast<ssBulletSub *>(self);
    s->body->clearForces();
    if (s->err_status != SS_OK) return;
    s->err_status = ss_adapter_core_prestep(&s->core, dt, &s->err);
    if (s->err_status == SS_OK) s->dt_last = dt;
    else s->body->clearForces();
}

/* ---- life cycle ----------------------------------------------------------------------------- */

static void detach(ssBulletSub *s)
{
    ss_bt_dispatcher_remove(s->disp, s);
    s->disp = nullptr;
}

extern "C" void ss_bullet_sub_destroy(ssBulletSub *s)
{
    if (!s) return;
    detach(s);
    if (s->body) {
        if (s->body->isInWorld()) s->world->removeRigidBody(s->body);
        delete s->body;
    }
    for (int i = 0; i < s->nchild; i++) delete s->child[i];
    delete s->compound;
    delete s->inner;
    delete s;
}

extern "C" ssBulletSub *ss_bullet_sub_create(void *world, const ssModel *model, const ssBulletDef *def_in, ssError *err)
{
    if (ss_adapter_check_create(world, "Bullet world", model, err) != SS_OK) return nullptr;
    ssBulletDef def = def_in ? *def_in : ss_default_bullet_def();
    if (ss_adapter_settings_check(&def.adapter, "bullet", err) != SS_OK) return nullptr;
    ssBulletSub *s = new (std::nothrow) ssBulletSub();
    if (!s) {
        ss_error_set(err, SS_ERR_NOMEM, "bullet.sub", "out of memory");
        return nullptr;
    }
    s->world = static_cast<btDiscreteDynamicsWorld *>(static_cast<btDynamicsWorld *>(world));
    s->def = def;
    s->Q.setIdentity();
    s->c.setZero();
    s->err_status = SS_OK;
    ssEngineBody eb;
    /* the initial state and its loads: mass properties, added mass, the start-up check */
    if (ss_adapter_core_init(&s->core, model, &def.frame, &def.adapter, &BULLET_ENGINE, s, err) != SS_OK) goto bad;
    if (build_shapes(s, err) != SS_OK) goto bad;
    {
        btRigidBody::btRigidBodyConstructionInfo ci(1.0, nullptr, s->compound, btVector3(1, 1, 1));
        ci.m_linearDamping = 0.0;
        ci.m_angularDamping = 0.0;
        s->body = new btRigidBody(ci);
    }
    if (!s->body) {
        ss_error_set(err, SS_ERR_NOMEM, "bullet.body", "out of memory for the rigid body");
        goto bad;
    }
    s->body->setUserPointer(s);
    /* keep the default gyroscopic flag, add ours: world gravity never acts on the hull */
    s->body->setFlags(s->body->getFlags() | BT_DISABLE_WORLD_GRAVITY);
    s->body->setGravity(btVector3(0, 0, 0));
    s->body->setActivationState(DISABLE_DEACTIVATION);
    if (def.adapter.hull_shape == SS_BULLET_HULL_NONE)
        s->body->setCollisionFlags(s->body->getCollisionFlags() | btCollisionObject::CF_NO_CONTACT_RESPONSE);
    /* pose at the initial state with the body frame at the initial COM, then the first push */
    ss_adapter_core_initial_body(&s->core, &eb);
    s->c = v3(s->core.em->com_b);
    update_children(s);
    write_body(s, &eb);
    if (ss_adapter_core_push_mass(&s->core, nullptr, nullptr, 0, err) != SS_OK) goto bad;
    s->world->addRigidBody(s->body, def.collision_group, def.collision_mask);
    s->body->setGravity(btVector3(0, 0, 0));
    /* the pre-tick dispatcher of this world (shared by its subs) */
    {
        Dispatcher *d = ss_bt_dispatcher_add(s->world, SS_BT_TICK, sub_tick, s);
        if (!d) {
            ss_error_set(err, SS_ERR_NOMEM, "bullet.dispatcher", "out of memory");
            goto bad;
        }
        s->disp = d;
    }
    return s;
bad:
    ss_bullet_sub_destroy(s);
    return nullptr;
}

/* ---- queries --------------------------------------------------------------------------------- */

extern "C" ssStatus ss_bullet_sub_error(const ssBulletSub *s, ssError *err)
{
    if (!s) return ss_error_set(err, SS_ERR_INVALID, "sub", "no sub (NULL)");
    if (s->err_status != SS_OK && err) *err = s->err;
    return s->err_status;
}

extern "C" void ss_bullet_sub_clear_error(ssBulletSub *s)
{
    if (s) {
        s->err_status = SS_OK;
        s->core.hist.have_prev = 0;
    }
}

extern "C" void ss_bullet_sub_reset_history(ssBulletSub *s)
{
    if (s) s->core.hist.have_prev = 0;
}

extern "C" void *ss_bullet_sub_body(const ssBulletSub *s) { return s ? static_cast<void *>(s->body) : nullptr; }

extern "C" void ss_bullet_sub_hull_pose(const ssBulletSub *s, double pos[3], double R[3][3])
{
    btTransform T = hull_pose(s);
    put3(T.getOrigin(), pos);
    for (int i = 0; i < 3; i++)
        for (int j = 0; j < 3; j++) R[i][j] = T.getBasis()[i][j];
}

extern "C" void ss_bullet_sub_hull_point(const ssBulletSub *s, const double p_hull[3], double pos[3], double vel[3])
{
    btVector3 p = hull_pose(s) * v3(p_hull);
    put3(p, pos);
    put3(s->body->getVelocityInLocalPoint(p - s->body->getCenterOfMassPosition()), vel);
}

extern "C" void ss_bullet_sub_applied(const ssBulletSub *s, ssBulletApplied *o)
{
    std::memset(o, 0, sizeof *o);
    if (!s) return;
    o->mass = s->core.em->mass;
    o->split = s->core.em->split;
    std::memcpy(o->engine_inertia_b, s->core.em->inertia_b, sizeof s->core.em->inertia_b);
    for (int i = 0; i < 3; i++)
        for (int j = 0; j < 3; j++) o->principal[i][j] = s->Q[i][j];
    std::memcpy(o->diag, s->diag, sizeof s->diag);
    put3(s->c, o->com_b);
    o->bullet_mass = 1.0 / s->body->getInvMass();
    btMatrix3x3 Iw = s->body->getInvInertiaTensorWorld().inverse();
    for (int i = 0; i < 3; i++)
        for (int j = 0; j < 3; j++) o->bullet_inertia_world[i][j] = Iw[i][j];
    std::memcpy(o->force_w, s->core.force_w, sizeof s->core.force_w);
    std::memcpy(o->torque_w, s->core.torque_w, sizeof s->core.torque_w);
    std::memcpy(o->nudot, s->core.nudot, sizeof s->core.nudot);
    o->flags = s->body->getFlags();
    o->activation_state = s->body->getActivationState();
}

extern "C" void ss_bullet_sub_stats(const ssBulletSub *s, ssBulletStats *o)
{
    if (!s) {
        std::memset(o, 0, sizeof *o);
        return;
    }
    ss_adapter_core_stats(&s->core, o);
}

extern "C" ssAdapterCore *ss_bullet_sub_core(ssBulletSub *s) { return s ? &s->core : nullptr; }

extern "C" void ss_bullet_sub_contacts(const ssBulletSub *s, ssBulletContacts *o)
{
    std::memset(o, 0, sizeof *o);
    if (!s || !(s->dt_last > 0.0)) return;
    btDispatcher *d = s->world->getDispatcher();
    btVector3 f(0, 0, 0);
    for (int i = 0; i < d->getNumManifolds(); i++) {
        const btPersistentManifold *pm = d->getManifoldByIndexInternal(i);
        double sign;
        /* m_normalWorldOnB points from B towards A: +normal * impulse acts on A */
        if (pm->getBody0() == s->body) sign = 1.0;
        else if (pm->getBody1() == s->body) sign = -1.0;
        else continue;
        for (int j = 0; j < pm->getNumContacts(); j++) {
            const btManifoldPoint &cp = pm->getContactPoint(j);
            /* a point kept within the contact threshold (distance > 0) still takes impulses
             * (Bullet solves it as a speculative contact): count its force too */
            if (cp.getDistance() > 0.0 && !(cp.getAppliedImpulse() > 0.0)) continue;
            o->points++;
            o->max_penetration = std::fmax(o->max_penetration, -cp.getDistance());
            f += sign * cp.m_normalWorldOnB * (cp.getAppliedImpulse() / s->dt_last);
        }
    }
    put3(f, o->force_w);
}

extern "C" int ss_bullet_sub_contact_points(const ssBulletSub *s, double (*pf)[6], int max)
{
    if (!s || !pf || !(s->dt_last > 0.0)) return 0;
    btDispatcher *d = s->world->getDispatcher();
    int n = 0;
    for (int i = 0; i < d->getNumManifolds(); i++) {
        const btPersistentManifold *pm = d->getManifoldByIndexInternal(i);
        const int hull0 = pm->getBody0() == s->body;
        if (!hull0 && pm->getBody1() != s->body) continue;
        for (int j = 0; j < pm->getNumContacts() && n < max; j++) {
            const btManifoldPoint &cp = pm->getContactPoint(j);
            if (cp.getDistance() > 0.0 && !(cp.getAppliedImpulse() > 0.0)) continue; /* as ss_bullet_sub_contacts */
            put3(hull0 ? cp.getPositionWorldOnA() : cp.getPositionWorldOnB(), pf[n]);
            /* the normal impulse and the two friction impulses (on A along the directions) */
            const btVector3 imp = cp.m_normalWorldOnB * cp.getAppliedImpulse() +
                                  cp.m_lateralFrictionDir1 * cp.m_appliedImpulseLateral1 +
                                  cp.m_lateralFrictionDir2 * cp.m_appliedImpulseLateral2;
            put3((hull0 ? 1.0 : -1.0) * imp / s->dt_last, pf[n] + 3);
            n++;
        }
    }
    return n;
}

extern "C" int ss_bullet_sub_shape_points(const ssBulletSub *s, double (*pts)[3], int max)
{
    if (!s) return 0;
    int n = 0;
    const btTransform &tb = s->body->getWorldTransform();
    auto put = [&](const btTransform &t, const btVector3 &p) {
        if (n < max && pts) put3(t * p, pts[n]);
        n++;
    };
    const btTransform twh = tb * s->compound->getChildTransform(0);
    for (int i = 0; i < s->inner->getNumChildShapes(); i++) {
        const btTransform t = twh * s->inner->getChildTransform(i);
        const btCollisionShape *cs = s->inner->getChildShape(i);
        if (const btConvexHullShape *cv = dynamic_cast<const btConvexHullShape *>(cs)) {
            for (int k = 0; k < cv->getNumPoints(); k++) put(t, cv->getUnscaledPoints()[k]);
        } else if (const btBoxShape *bx = dynamic_cast<const btBoxShape *>(cs)) {
            const btVector3 h = bx->getHalfExtentsWithMargin();
            for (int k = 0; k < 8; k++)
                put(t, btVector3((k & 1) ? h.x() : -h.x(), (k & 2) ? h.y() : -h.y(), (k & 4) ? h.z() : -h.z()));
        } else if (const btCapsuleShape *cp = dynamic_cast<const btCapsuleShape *>(cs)) {
            const int up = cp->getUpAxis();
            const double r = cp->getRadius(), hh = cp->getHalfHeight();
            for (int e = -1; e <= 1; e += 2)
                for (int a = 0; a < 3; a++)
                    for (int sg = -1; sg <= 1; sg += 2) {
                        btVector3 p(0, 0, 0);
                        p[up] = e * hh;
                        p[a] += sg * r;
                        put(t, p);
                    }
        }
    }
    return n;
}

/* ---- constraints on the hull (subsim/bullet.h "Joints on the hull") ------------------------- */

/* Bullet keeps a constraint's pivots in each body's COM/principal frame, which push_mass moves:
 * put the hull side's pivot back on its hull point, T_HB^-1 p = Q^T (p - c). */
static void reanchor_constraints(ssBulletSub *s)
{
    const btTransform tbh = t_hb(s).inverse();
    for (auto &jp : s->joints) {
        btPoint2PointConstraint *c = static_cast<btPoint2PointConstraint *>(jp.first);
        const btVector3 pb = tbh * jp.second;
        if (&c->getRigidBodyA() == s->body) c->setPivotA(pb);
        else c->setPivotB(pb);
    }
}

extern "C" ssStatus ss_bullet_sub_attach_constraint(ssBulletSub *s, void *constraint, const double anchor_frd[3], ssError *err)
{
    if (!s || !constraint || !anchor_frd)
        return ss_error_set(err, SS_ERR_INVALID, !s ? "sub" : !constraint ? "constraint" : "anchor", "%s is NULL",
                            !s ? "sub" : !constraint ? "constraint" : "anchor");
    btTypedConstraint *c = static_cast<btTypedConstraint *>(constraint);
    if (c->getConstraintType() != POINT2POINT_CONSTRAINT_TYPE)
        return ss_error_set(err, SS_ERR_UNSUPPORTED, "constraint", "constraint type %d: only btPoint2PointConstraint is "
                            "re-anchored", (int)c->getConstraintType());
    if (&c->getRigidBodyA() != s->body && &c->getRigidBodyB() != s->body)
        return ss_error_set(err, SS_ERR_INVALID, "constraint", "the constraint does not act on this sub's hull body");
    for (int i = 0; i < 3; i++)
        if (!std::isfinite(anchor_frd[i]))
            return ss_error_set(err, SS_ERR_INVALID, "anchor", "anchor[%d] = %g m: must be finite", i, anchor_frd[i]);
    double ph[3];
    ss_frame_vec_from_ned(&s->core.map, anchor_frd, ph); /* FRD -> engine hull axes */
    size_t k = 0;
    while (k < s->joints.size() && s->joints[k].first != c) k++;
    if (k == s->joints.size()) s->joints.emplace_back(c, v3(ph));
    else s->joints[k].second = v3(ph);
    /* the hull side now; the other side is put on the same world point (assembled here) */
    btPoint2PointConstraint *p = static_cast<btPoint2PointConstraint *>(c);
    const btVector3 pw = hull_pose(s) * v3(ph);
    const int hull_is_a = &c->getRigidBodyA() == s->body;
    btRigidBody &other = hull_is_a ? c->getRigidBodyB() : c->getRigidBodyA();
    const btVector3 po = other.getCenterOfMassTransform().inverse() * pw;
    if (hull_is_a) p->setPivotB(po);
    else p->setPivotA(po);
    reanchor_constraints(s);
    return SS_OK;
}

extern "C" int ss_bullet_sub_detach_constraint(ssBulletSub *s, void *constraint)
{
    if (!s) return 0;
    for (size_t k = 0; k < s->joints.size(); k++)
        if (s->joints[k].first == constraint) {
            s->joints.erase(s->joints.begin() + static_cast<long>(k));
            return 1;
        }
    return 0;
}

