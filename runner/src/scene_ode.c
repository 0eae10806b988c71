/* The ODE runner's scene bodies (scene_ode.h): floes and a tethered buoy as floaters in the
 * runner's world, their contacts, and what summary.json reports about them.
 *
 * Contacts between a scene body and the hull, another scene body or an obstacle use ODE contact
 * joints whose softness follows the adapter's rule (subsim/ode.h, docs/physics-model.md §9): the stiffness kp =
 * M (2 pi / T)^2 and damping kd = 2 zeta sqrt(kp M) with M the pair's reduced mass (the hull's
 * engine mass, a floe's mass; an obstacle is infinitely heavy), T and zeta the ssOdeDef defaults,
 * shared by the n points of the pair: ERP = h kp / (h kp + kd), CFM = n / (h kp + kd).
 *
 * Energy bookkeeping per floe (NED): E = 1/2 m v^2 + 1/2 w.I w - m g z + U_b, with U_b the
 * hydrostatic potential accumulated as minus the work of the buoyancy (force at the submerged
 * centroid) along the path. Drag only removes energy; the hull's contact forces do work W (the
 * integral of F.v + T.w on the floes).
 *
 * Where each body goes, its edges, mass and floater def come from the scene plan (scene_plan.h);
 * the ODE masses, geoms, the ball joint and the contacts are this file's. */
#include "scene_ode.h"
#include "obstacles.h"
#include "scene_plan.h"
#include "scene_stats.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#define SCENE_MAX_CONTACTS 8
#define SCENE_MAX_JOINTS 4096
#define SCENE_VIEW_POINTS 256

typedef struct Floe {
    dBodyID body;
    dGeomID geom;
    ssOdeFloater *fl;
    RunFloe rf;               /* mass, moments, edges, energy bookkeeping (scene_stats.h) */
} Floe;

struct OdeScene {
    dWorldID world;
    dSpaceID space;
    ssOdeSub *sub;                /* this copy's (the buoy's hull) */
    ssOdeSub *const *subs;        /* every copy's: the hulls the bodies may meet */
    int n_subs;
    RunScenePlan plan;            /* the scene's bodies in this world (scene_plan.h) */
    ssOdeDef def;
    int n;
    Floe floe[SS_MAX_FLOES];
    /* buoy */
    int has_buoy;
    dBodyID buoy;
    dGeomID buoy_geom;
    ssOdeFloater *buoy_fl;
    dJointID joint;
    dJointFeedback joint_fb;
    /* contacts with scene bodies */
    dJointGroupID contacts;
    dJointFeedback fb[SCENE_MAX_JOINTS];
    int fb_floe[SCENE_MAX_JOINTS];   /* the floe of a hull-floe contact (any copy's hull), -1 for others */
    int fb_floe_is2[SCENE_MAX_JOINTS];
    double cpos[SCENE_MAX_JOINTS][3]; /* contact point, engine world (the viewer's contacts.csv) */
    int n_joints;
    double last_pf[SCENE_VIEW_POINTS][6]; /* the last step's hull-floe contacts: NED point, force on the hull */
    int n_last;
    /* stats */
    ssSceneStats st;
    double hull_work;
};

static int floe_of_geom(const OdeScene *s, dGeomID g)
{
    for (int i = 0; i < s->n; i++)
        if (s->floe[i].geom == g) return i;
    return -1;
}


void ode_scene_destroy(OdeScene *s)
{
    if (!s) return;
    if (s->joint) {
        ss_ode_sub_detach_joint(s->sub, s->joint);
        dJointDestroy(s->joint);
    }
    ss_ode_floater_destroy(s->buoy_fl);
    if (s->buoy_geom) dGeomDestroy(s->buoy_geom);
    if (s->buoy) dBodyDestroy(s->buoy);
    for (int i = 0; i < s->n; i++) {
        ss_ode_floater_destroy(s->floe[i].fl);
        if (s->floe[i].geom) dGeomDestroy(s->floe[i].geom);
        if (s->floe[i].body) dBodyDestroy(s->floe[i].body);
    }
    if (s->contacts) dJointGroupDestroy(s->contacts);
    free(s);
}

ssStatus ode_scene_create(dWorldID world, dSpaceID space, const OdeSceneCopy *cp, const ssScenario *sc,
                          const ssWorldFrame *frame, OdeScene **out, ssError *err)
{
    ssOdeSub *sub = cp->subs[cp->copy];
    *out = NULL;
    if (!SS_SCENARIO_HAS_BODIES(sc)) return SS_OK;
    OdeScene *s = calloc(1, sizeof *s);
    if (!s) return ss_error_set(err, SS_ERR_NOMEM, "bodies", "out of memory creating the scene bodies");
    s->world = world;
    s->space = space;
    s->sub = sub;
    s->subs = cp->subs;
    s->n_subs = cp->n_subs;
    s->def = ss_default_ode_def();
    ssFrameMap map;
    ssStatus st = ss_frame_map_init(&map, frame, sc->env.sea_level_z, err);
    if (st != SS_OK) goto fail;
    run_scene_plan(&s->plan, sc, &map, cp->offset);
    const RunScenePlan *p = &s->plan;
    s->contacts = dJointGroupCreate(0);
    for (int i = 0; i < p->n_floes; i++) {
        Floe *f = &s->floe[i];
        const RunPlanFloe *pf = &p->floe[i];
        memcpy(f->rf.L, pf->L, sizeof f->rf.L);
        f->rf.mass = pf->mass;
        f->body = dBodyCreate(world);
        dMass m;
        dMassSetBoxTotal(&m, pf->mass, pf->L[0], pf->L[1], pf->L[2]);
        dBodySetMass(f->body, &m);
        for (int k = 0; k < 3; k++) f->rf.I[k] = m.I[k * 4 + k];
        dBodySetPosition(f->body, pf->center[0], pf->center[1], pf->center[2]);
        dBodySetGravityMode(f->body, 0);
        f->geom = dCreateBox(space, pf->L[0], pf->L[1], pf->L[2]);
        dGeomSetBody(f->geom, f->body);
        f->fl = ss_ode_floater_create(f->body, &pf->def, frame, err);
        s->n = i + 1;
        if (!f->fl) {
            st = err ? err->status : SS_ERR_INVALID;
            goto fail;
        }
        ssFloaterPose ps;
        ss_ode_floater_pose(f->fl, &ps, NULL);
        run_floe_start(&f->rf, &ps, p->g);
    }
    const RunPlanBuoy *pb = &p->buoy;
    if (pb->enabled) {
        double hp[3], bp[3];
        ss_ode_sub_hull_point(sub, pb->hull_point, hp, NULL);
        for (int k = 0; k < 3; k++) bp[k] = hp[k] + pb->tether[k];
        s->buoy = dBodyCreate(world);
        dMass m;
        dMassSetSphereTotal(&m, pb->mass, pb->radius);
        dBodySetMass(s->buoy, &m);
        dBodySetPosition(s->buoy, bp[0], bp[1], bp[2]);
        dBodySetGravityMode(s->buoy, 0);
        s->buoy_geom = dCreateSphere(space, pb->radius);
        dGeomSetBody(s->buoy_geom, s->buoy);
        s->buoy_fl = ss_ode_floater_create(s->buoy, &pb->def, frame, err);
        if (!s->buoy_fl) {
            st = err ? err->status : SS_ERR_INVALID;
            goto fail;
        }
        s->joint = dJointCreateBall(world, 0);
        dJointAttach(s->joint, ss_ode_sub_body(sub), s->buoy);
        dJointSetFeedback(s->joint, &s->joint_fb);
        st = ss_ode_sub_attach_joint(sub, s->joint, pb->hull_point, err);
        if (st != SS_OK) goto fail;
        s->has_buoy = 1;
    }
    s->st.n_floes = s->n;
    s->st.has_buoy = s->has_buoy;
    *out = s;
    return SS_OK;
fail:
    ode_scene_destroy(s);
    return st;
}

static void add_weight(const OdeScene *s, dBodyID b, double m)
{
    const double w = m * s->plan.g;
    dBodyAddForce(b, -w * s->plan.up[0], -w * s->plan.up[1], -w * s->plan.up[2]);
}

ssStatus ode_scene_prestep(OdeScene *s, double dt, ssError *err)
{
    for (int i = 0; i < s->n; i++) {
        ssStatus st = ss_ode_floater_prestep(s->floe[i].fl, dt, err);
        if (st != SS_OK) return st;
        add_weight(s, s->floe[i].body, s->floe[i].rf.mass);
    }
    if (s->has_buoy) {
        ssStatus st = ss_ode_floater_prestep(s->buoy_fl, dt, err);
        if (st != SS_OK) return st;
        add_weight(s, s->buoy, s->plan.buoy.mass);
        /* the sub's prestep has pushed the mass (and re-anchored): the hull-side anchor must sit
           on its hull point */
        double hp[3];
        dVector3 a1;
        ss_ode_sub_hull_point(s->sub, s->plan.buoy.hull_point, hp, NULL);
        dJointGetBallAnchor(s->joint, a1);
        run_buoy_anchor(&s->st, a1, hp);
    }
    return SS_OK;
}

/* the copy's sub whose hull body is b, NULL if none */
static const ssOdeSub *hull_of(const OdeScene *s, dBodyID b)
{
    for (int k = 0; b && k < s->n_subs; k++)
        if (b == ss_ode_sub_body(s->subs[k])) return s->subs[k];
    return NULL;
}

static double body_mass_of(const OdeScene *s, dBodyID b)
{
    if (!b) return INFINITY;
    const ssOdeSub *h = hull_of(s, b);
    if (h) {
        ssOdeApplied a;
        ss_ode_sub_applied(h, &a);
        return a.split.engine_mass;
    }
    dMass m;
    dBodyGetMass(b, &m);
    return m.mass;
}

int ode_scene_near(OdeScene *s, dGeomID g1, dGeomID g2, dJointGroupID group, double dt)
{
    (void)group;
    const int f1 = floe_of_geom(s, g1), f2 = floe_of_geom(s, g2);
    const int is_b1 = s->has_buoy && g1 == s->buoy_geom, is_b2 = s->has_buoy && g2 == s->buoy_geom;
    if (f1 < 0 && f2 < 0 && !is_b1 && !is_b2) return 0;
    dBodyID b1 = dGeomGetBody(g1), b2 = dGeomGetBody(g2);
    /* the buoy and the hull: the tether (contact joints of this pass do not count: a hull has
       several geoms) */
    if (b1 && b2 && dAreConnectedExcluding(b1, b2, dJointTypeContact)) return 1;
    dContact c[SCENE_MAX_CONTACTS];
    memset(c, 0, sizeof c);
    const int n = dCollide(g1, g2, SCENE_MAX_CONTACTS, &c[0].geom, sizeof(dContact));
    if (n <= 0) return 1;
    const double m1 = body_mass_of(s, b1), m2 = body_mass_of(s, b2);
    const double M = isinf(m1) ? m2 : isinf(m2) ? m1 : m1 * m2 / (m1 + m2);
    const ssContactLaw law = ss_contact_law_from_period(M, s->def.contact_period, s->def.contact_damping_ratio);
    const int hull2 = hull_of(s, b2) != NULL;
    const int hull_floe = (f2 >= 0 && hull_of(s, b1)) ? f2 : (hull2 && f1 >= 0) ? f1 : -1;
    for (int i = 0; i < n && s->n_joints < SCENE_MAX_JOINTS; i++) {
        ss_ode_contact_surface_law(&law, dt, n, s->def.contact_mu, &c[i].surface);
        dJointID j = dJointCreateContact(s->world, s->contacts, &c[i]);
        dJointAttach(j, b1, b2);
        dJointSetFeedback(j, &s->fb[s->n_joints]);
        for (int k = 0; k < 3; k++) s->cpos[s->n_joints][k] = c[i].geom.pos[k];
        s->fb_floe[s->n_joints] = hull_floe;
        s->fb_floe_is2[s->n_joints] = !hull2;
        s->n_joints++;
    }
    return 1;
}

void ode_scene_after_step(OdeScene *s, double dt)
{
    /* the hull's work on the floes: contact force and torque on the floe times its velocity */
    for (int k = 0; k < s->n_joints; k++) {
        const int i = s->fb_floe[k];
        if (i < 0) continue;
        const dReal *F = s->fb_floe_is2[k] ? s->fb[k].f2 : s->fb[k].f1;
        const dReal *T = s->fb_floe_is2[k] ? s->fb[k].t2 : s->fb[k].t1;
        const dReal *v = dBodyGetLinearVel(s->floe[i].body), *w = dBodyGetAngularVel(s->floe[i].body);
        s->hull_work += dt * (F[0] * v[0] + F[1] * v[1] + F[2] * v[2] + T[0] * w[0] + T[1] * w[1] + T[2] * w[2]);
    }
    /* the hull-floe contacts for viewers (ss_run_engine_contact_points) */
    s->n_last = 0;
    for (int k = 0; k < s->n_joints && s->n_last < SCENE_VIEW_POINTS; k++) {
        if (s->fb_floe[k] < 0) continue;
        const dReal *F = s->fb_floe_is2[k] ? s->fb[k].f1 : s->fb[k].f2; /* the hull's side */
        double fe[3] = {F[0], F[1], F[2]};
        ss_frame_pos_to_ned(&s->plan.map, s->cpos[k], s->last_pf[s->n_last]);
        ss_frame_vec_to_ned(&s->plan.map, fe, s->last_pf[s->n_last] + 3);
        s->n_last++;
    }
    dJointGroupEmpty(s->contacts);
    s->n_joints = 0;
    /* floes: the buoyancy's work, energies, speeds */
    double gain = 0.0;
    for (int i = 0; i < s->n; i++) {
        Floe *f = &s->floe[i];
        ssFloaterLoads L;
        ssFloaterPose ps;
        ss_ode_floater_last(f->fl, &L);
        if (ss_ode_floater_pose(f->fl, &ps, NULL) != SS_OK) run_floe_lost(&f->rf);
        else gain += run_floe_after_step(&f->rf, &ps, &L, s->plan.g, s->plan.sea_z, dt);
    }
    run_scene_energy(&s->st, gain, &s->hull_work);
    run_hull_speed(&s->st, dBodyGetLinearVel(ss_ode_sub_body(s->sub)));
    /* buoy */
    if (s->has_buoy) {
        dVector3 a1, a2;
        dJointGetBallAnchor(s->joint, a1);
        dJointGetBallAnchor2(s->joint, a2);
        run_buoy_joint(&s->st, a1, a2, s->joint_fb.f1);
        ssFloaterPose ps;
        if (ss_ode_floater_pose(s->buoy_fl, &ps, NULL) == SS_OK) run_buoy_after_step(&s->st, &ps, s->plan.sea_z);
    }
}

void ode_scene_stats(const OdeScene *s, ssSceneStats *out)
{
    memset(out, 0, sizeof *out);
    if (!s) return;
    *out = s->st;
    for (int i = 0; i < s->n; i++) out->floes[i] = s->floe[i].rf.st;
}

static ssStatus pose_of(const void *fl, ssFloaterPose *out) { return ss_ode_floater_pose(fl, out, NULL); }

int ode_scene_bodies(const OdeScene *s, ssBodyPose *out, int max)
{
    if (!s) return 0;
    const void *fl[SS_MAX_FLOES];
    for (int i = 0; i < s->n; i++) fl[i] = s->floe[i].fl;
    return run_scene_bodies(pose_of, fl, s->n, s->has_buoy ? s->buoy_fl : NULL, out, max);
}

int ode_scene_contact_points(const OdeScene *s, double (*pf)[6], int max)
{
    if (!s) return 0;
    int n = s->n_last < max ? s->n_last : max;
    memcpy(pf, s->last_pf, sizeof(double[6]) * (size_t)n);
    return n;
}
