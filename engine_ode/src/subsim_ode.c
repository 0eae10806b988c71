/* subsim in ODE: one rigid body in the user's world, driven by sim.h's load path through the
 * adapter core (subsim/adapter_core.h). See subsim/ode.h for the contract and subsim/adapter.h
 * for the frames, the added-mass split and the engine wrench. This file only moves numbers
 * between subsim and ODE: the engine calls of ssAdapterEngine, the geoms and the joints. */
/* clock_gettime(CLOCK_MONOTONIC) for the adapter/model timing of ss_ode_sub_prestep (POSIX) */
#define _POSIX_C_SOURCE 200809L
#include "subsim/ode.h"

#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

_Static_assert(sizeof(dReal) == sizeof(double), "subsim's ODE adapter needs ODE built with dDOUBLE");

struct ssOdeSub {
    ssAdapterCore core;       /* the engine-independent state and the prestep sequence */
    dWorldID world;
    dSpaceID space;
    ssOdeDef def;
    dBodyID body;
    int n_geoms;
    dGeomID geoms[SS_ODE_MAX_GEOMS];
    double geom_pos_b[SS_ODE_MAX_GEOMS][3]; /* geom frame origin relative to O, engine body axes */
    dReal *cvx_planes, *cvx_points;         /* convex hull data (ODE keeps the pointers) */
    unsigned int *cvx_polygons;
    int cvx_npoints;
    /* joints on the hull (scene block at the end): re-anchored after every COM move */
    int n_joints;
    dJointID joints[SS_ODE_MAX_JOINTS];
    double joint_anchor_b[SS_ODE_MAX_JOINTS][3]; /* hull point, engine body axes, from O */
};

static void reanchor_joints(ssOdeSub *s);

static double wall_now(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

ssOdeDef ss_default_ode_def(void)
{
    ssOdeDef d;
    memset(&d, 0, sizeof d);
    d.frame = ss_default_world_frame();
    d.adapter = ss_default_adapter_settings();
    d.category_bits = ~0ul;
    d.collide_bits = ~0ul;
    d.contact_period = 0.05;
    d.contact_damping_ratio = 1.0;
    d.contact_mu = 0.5;
    return d;
}

static ssStatus validate_def(const ssOdeDef *d, ssError *err)
{
    ssStatus st = ss_adapter_settings_check(&d->adapter, "ode", err);
    if (st != SS_OK) return st;
    if (!(isfinite(d->contact_period) && d->contact_period > 0.0))
        return ss_error_set(err, SS_ERR_INVALID, "ode.contact_period", "ode.contact_period = %g s: expected a finite number > 0", d->contact_period);
    if (!(isfinite(d->contact_damping_ratio) && d->contact_damping_ratio >= 0.0))
        return ss_error_set(err, SS_ERR_INVALID, "ode.contact_damping_ratio", "ode.contact_damping_ratio = %g: expected a finite number >= 0", d->contact_damping_ratio);
    if (!(isfinite(d->contact_mu) && d->contact_mu >= 0.0))
        return ss_error_set(err, SS_ERR_INVALID, "ode.contact_mu", "ode.contact_mu = %g: expected a finite number >= 0", d->contact_mu);
    return SS_OK;
}

/* ---- the engine calls of the adapter core (ssAdapterEngine) -------------------------------- */

static void cross3(const double a[3], const double b[3], double o[3])
{
    o[0] = a[1] * b[2] - a[2] * b[1];
    o[1] = a[2] * b[0] - a[0] * b[2];
    o[2] = a[0] * b[1] - a[1] * b[0];
}

/* body rotation (engine body -> engine world) as a plain 3x3 */
static void body_rotation(dBodyID b, double R[3][3])
{
    const dReal *r = dBodyGetRotation(b);
    for (int i = 0; i < 3; i++)
        for (int j = 0; j < 3; j++) R[i][j] = r[i * 4 + j];
}

static void read_body(void *eng, ssEngineBody *eb)
{
    const dBodyID b = ((const ssOdeSub *)eng)->body;
    const dReal *p = dBodyGetPosition(b), *q = dBodyGetQuaternion(b);
    const dReal *v = dBodyGetLinearVel(b), *w = dBodyGetAngularVel(b);
    for (int i = 0; i < 3; i++) {
        eb->pos[i] = p[i];
        eb->lin_vel[i] = v[i];
        eb->ang_vel[i] = w[i];
    }
    for (int i = 0; i < 4; i++) eb->quat[i] = q[i];
}

static void write_body(void *eng, const ssEngineBody *eb)
{
    const dBodyID b = ((ssOdeSub *)eng)->body;
    dQuaternion q = {eb->quat[0], eb->quat[1], eb->quat[2], eb->quat[3]};
    dBodySetPosition(b, eb->pos[0], eb->pos[1], eb->pos[2]);
    dBodySetQuaternion(b, q);
    dBodySetLinearVel(b, eb->lin_vel[0], eb->lin_vel[1], eb->lin_vel[2]);
    dBodySetAngularVel(b, eb->ang_vel[0], eb->ang_vel[1], eb->ang_vel[2]);
}

/* The mass push (docs/physics-model.md §9: COM at the body origin): move the body by R dc, add w x R dc to its
 * velocity, re-offset the geoms, set the mass, re-anchor the joints. */
static ssStatus push_mass(void *eng, const ssEngineMass *cur, const ssEngineMass *nm, int in_step, ssError *err)
{
    (void)in_step;
    (void)err;
    ssOdeSub *s = eng;
    /* (the split validated the engine body: mass > 0, tensor symmetric positive definite with
     * a margin, so dBodySetMass's own check cannot fail and abort) */
    const double *cb = nm->com_b;
    double dc[3] = {cb[0] - cur->com_b[0], cb[1] - cur->com_b[1], cb[2] - cur->com_b[2]};
    const int moved = dc[0] != 0.0 || dc[1] != 0.0 || dc[2] != 0.0;
    if (moved) {
        double R[3][3], Rdc[3], wxr[3];
        body_rotation(s->body, R);
        for (int i = 0; i < 3; i++) Rdc[i] = R[i][0] * dc[0] + R[i][1] * dc[1] + R[i][2] * dc[2];
        const dReal *p = dBodyGetPosition(s->body), *v = dBodyGetLinearVel(s->body), *w = dBodyGetAngularVel(s->body);
        double wv[3] = {w[0], w[1], w[2]};
        cross3(wv, Rdc, wxr);
        double np[3] = {p[0] + Rdc[0], p[1] + Rdc[1], p[2] + Rdc[2]};
        double nv[3] = {v[0] + wxr[0], v[1] + wxr[1], v[2] + wxr[2]};
        dBodySetPosition(s->body, np[0], np[1], np[2]);
        dBodySetLinearVel(s->body, nv[0], nv[1], nv[2]);
        for (int g = 0; g < s->n_geoms; g++)
            dGeomSetOffsetPosition(s->geoms[g], s->geom_pos_b[g][0] - cb[0], s->geom_pos_b[g][1] - cb[1], s->geom_pos_b[g][2] - cb[2]);
        double shift = sqrt(dc[0] * dc[0] + dc[1] * dc[1] + dc[2] * dc[2]);
        if (shift > s->core.stats.com_shift_max) s->core.stats.com_shift_max = shift;
    }
    /* ODE's dBodySetMass checks and inverts the tensor: skip it when nothing changed */
    if (!cur->valid || nm->split.engine_mass != cur->split.engine_mass ||
        memcmp(nm->inertia_b, cur->inertia_b, sizeof nm->inertia_b) != 0) {
        /* the dMass fields directly (public in ode/mass.h): dMassSetParameters would check
         * positive-definiteness once more by a Cholesky factorisation (libode 0.16 does so on
         * every call), which the split's own check already guarantees */
        dMass m;
        dMassSetZero(&m);
        m.mass = nm->split.engine_mass;
        for (int i = 0; i < 3; i++)
            for (int j = 0; j < 3; j++) m.I[i * 4 + j] = nm->inertia_b[i][j];
        dBodySetMass(s->body, &m);
    }
    s->core.em = (ssEngineMass *)nm; /* the joints are re-anchored about the new COM */
    if (moved) reanchor_joints(s);
    return SS_OK;
}

static void add_wrench(void *eng, const double f[3], const double t[3])
{
    const dBodyID b = ((ssOdeSub *)eng)->body;
    dBodyAddForce(b, f[0], f[1], f[2]);
    dBodyAddTorque(b, t[0], t[1], t[2]);
}

static const ssAdapterEngine ODE_ENGINE = {"ODE", read_body, write_body, push_mass, add_wrench, wall_now};

/* ---- collision geometry -------------------------------------------------------------------- */

/* The hull polytope of subsim/hull.h as a dConvex: points in engine body axes relative to O
 * (geom frame = body axes at O), faces (the nose and tail fans and the quads between rings)
 * oriented outwards, with their planes. */
static ssStatus build_convex(ssOdeSub *s, const ssHullDef *h, ssError *err)
{
    const int ns = s->def.adapter.convex_sides;
    const int npts = ss_hull_polytope(h, ns, s->def.adapter.convex_stations, NULL, 0);
    const int nr = (npts - 2) / ns, nfaces = ns * (nr + 1);
    s->cvx_npoints = npts;
    s->cvx_points = malloc(sizeof(dReal) * 3 * (size_t)npts);
    s->cvx_planes = malloc(sizeof(dReal) * 4 * (size_t)nfaces);
    s->cvx_polygons = malloc(sizeof(unsigned int) * (size_t)(nfaces * 5));
    double (*pf)[3] = malloc(sizeof *pf * (size_t)npts);
    if (!s->cvx_points || !s->cvx_planes || !s->cvx_polygons || !pf) {
        free(pf);
        return ss_error_set(err, SS_ERR_NOMEM, "ode.convex", "out of memory for the convex hull (%d points)", npts);
    }
    ss_hull_polytope(h, ns, s->def.adapter.convex_stations, pf, npts);
    for (int p = 0; p < npts; p++) ss_frame_vec_from_ned(&s->core.map, pf[p], s->cvx_points + 3 * p);
    free(pf);
    const double L = h->length;
    /* centroid of the points, to orient every face outwards */
    double cen[3] = {0, 0, 0};
    for (int p = 0; p < npts; p++)
        for (int i = 0; i < 3; i++) cen[i] += s->cvx_points[3 * p + i] / (double)npts;
    unsigned int *poly = s->cvx_polygons;
    int f = 0;
    for (int band = 0; band <= nr; band++) {
        for (int j = 0; j < ns; j++) {
            int jn = (j + 1) % ns;
            unsigned int idx[4];
            int n;
            if (band == 0) { /* nose fan */
                idx[0] = 0; idx[1] = (unsigned)(1 + jn); idx[2] = (unsigned)(1 + j); n = 3;
            } else if (band == nr) { /* tail fan */
                int r = nr - 1;
                idx[0] = (unsigned)(npts - 1); idx[1] = (unsigned)(1 + r * ns + j); idx[2] = (unsigned)(1 + r * ns + jn); n = 3;
            } else {
                int a = band - 1, b = band;
                idx[0] = (unsigned)(1 + a * ns + j); idx[1] = (unsigned)(1 + a * ns + jn);
                idx[2] = (unsigned)(1 + b * ns + jn); idx[3] = (unsigned)(1 + b * ns + j); n = 4;
            }
            /* Newell normal and centroid */
            double nrm[3] = {0, 0, 0}, fc[3] = {0, 0, 0};
            for (int k = 0; k < n; k++) {
                const dReal *p0 = s->cvx_points + 3 * idx[k], *p1 = s->cvx_points + 3 * idx[(k + 1) % n];
                nrm[0] += (p0[1] - p1[1]) * (p0[2] + p1[2]);
                nrm[1] += (p0[2] - p1[2]) * (p0[0] + p1[0]);
                nrm[2] += (p0[0] - p1[0]) * (p0[1] + p1[1]);
                for (int i = 0; i < 3; i++) fc[i] += p0[i] / (double)n;
            }
            double len = sqrt(nrm[0] * nrm[0] + nrm[1] * nrm[1] + nrm[2] * nrm[2]);
            if (!(len > 0.0))
                return ss_error_set(err, SS_ERR_INVALID, "ode.convex", "degenerate convex face %d (hull too thin for %d sides)", f, ns);
            for (int i = 0; i < 3; i++) nrm[i] /= len;
            double out = nrm[0] * (fc[0] - cen[0]) + nrm[1] * (fc[1] - cen[1]) + nrm[2] * (fc[2] - cen[2]);
            if (out < 0.0) { /* reverse: counter-clockwise seen from outside */
                for (int k = 0; k < n / 2; k++) {
                    unsigned int t = idx[k];
                    idx[k] = idx[n - 1 - k];
                    idx[n - 1 - k] = t;
                }
                for (int i = 0; i < 3; i++) nrm[i] = -nrm[i];
            }
            *poly++ = (unsigned)n;
            for (int k = 0; k < n; k++) *poly++ = idx[k];
            s->cvx_planes[4 * f + 0] = nrm[0];
            s->cvx_planes[4 * f + 1] = nrm[1];
            s->cvx_planes[4 * f + 2] = nrm[2];
            s->cvx_planes[4 * f + 3] = nrm[0] * fc[0] + nrm[1] * fc[1] + nrm[2] * fc[2];
            f++;
        }
    }
    /* self-check: a convex polyhedron has every vertex on or behind every face plane */
    for (int k = 0; k < nfaces; k++)
        for (int p = 0; p < npts; p++) {
            const dReal *pl = s->cvx_planes + 4 * k, *pt = s->cvx_points + 3 * p;
            double d = pl[0] * pt[0] + pl[1] * pt[1] + pl[2] * pt[2] - pl[3];
            if (d > 1e-9 * L)
                return ss_error_set(err, SS_ERR_INVALID, "ode.convex", "the hull polyhedron is not convex: vertex %d lies %.3g m outside face %d", p, d, k);
        }
    s->geoms[0] = dCreateConvex(s->space, s->cvx_planes, (unsigned)nfaces, s->cvx_points, (unsigned)npts, s->cvx_polygons);
    return SS_OK;
}


/* A geom attached to the body with its frame at p_frd (FRD, from O) and local axes given by the
 * columns of rot_frd (FRD axes). */
static void attach_geom(ssOdeSub *s, int g, const double p_frd[3], const double rot_frd[3][3])
{
    double pb[3], Rb[3][3];
    const ssFrameMap *map = &s->core.map;
    ss_frame_vec_from_ned(map, p_frd, pb);
    for (int i = 0; i < 3; i++)
        for (int j = 0; j < 3; j++) /* C^T rot */
            Rb[i][j] = map->C[0][i] * rot_frd[0][j] + map->C[1][i] * rot_frd[1][j] + map->C[2][i] * rot_frd[2][j];
    dMatrix3 R;
    for (int i = 0; i < 3; i++) {
        for (int j = 0; j < 3; j++) R[i * 4 + j] = Rb[i][j];
        R[i * 4 + 3] = 0.0;
    }
    const double *cb = s->core.em->com_b;
    dGeomSetBody(s->geoms[g], s->body);
    dGeomSetOffsetRotation(s->geoms[g], R);
    for (int i = 0; i < 3; i++) s->geom_pos_b[g][i] = pb[i];
    dGeomSetOffsetPosition(s->geoms[g], pb[0] - cb[0], pb[1] - cb[1], pb[2] - cb[2]);
    dGeomSetData(s->geoms[g], s);
    dGeomSetCategoryBits(s->geoms[g], s->def.category_bits);
    dGeomSetCollideBits(s->geoms[g], s->def.collide_bits);
}

static ssStatus build_geoms(ssOdeSub *s, ssError *err)
{
    if (s->def.adapter.hull_shape == SS_ODE_HULL_NONE) return SS_OK;
    const ssHullDef *h = ss_hull_def(ss_model_hull(s->core.model));
    const double O[3] = {0, 0, 0};
    const double I3[3][3] = {{1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
    if (s->def.adapter.hull_shape == SS_ODE_HULL_CONVEX) {
        ssStatus st = build_convex(s, h, err);
        if (st != SS_OK) return st;
        attach_geom(s, 0, O, I3);
    } else {
        double R = 0.5 * h->diameter, len = fmax(h->length - 2.0 * R, 1e-6);
        s->geoms[0] = dCreateCapsule(s->space, R, len);
        /* capsule axis = local z -> body x; local x -> body y, local y -> body z */
        const double rot[3][3] = {{0, 0, 1}, {1, 0, 0}, {0, 1, 0}};
        attach_geom(s, 0, O, rot);
    }
    s->n_geoms = 1;
    ssHullBox box[2];
    const int nbox = ss_hull_collision_boxes(h, box); /* casing, sail */
    for (int b = 0; b < nbox; b++) {
        s->geoms[s->n_geoms] = dCreateBox(s->space, box[b].size[0], box[b].size[1], box[b].size[2]);
        attach_geom(s, s->n_geoms, box[b].center, SS_CONST_M3(box[b].axes));
        s->n_geoms++;
    }
    return SS_OK;
}

/* ---- life cycle ---------------------------------------------------------------------------- */

void ss_ode_sub_destroy(ssOdeSub *s)
{
    if (!s) return;
    for (int g = 0; g < SS_ODE_MAX_GEOMS; g++)
        if (s->geoms[g]) dGeomDestroy(s->geoms[g]);
    if (s->body) dBodyDestroy(s->body);
    free(s->cvx_planes);
    free(s->cvx_points);
    free(s->cvx_polygons);
    free(s);
}

ssOdeSub *ss_ode_sub_create(dWorldID world, dSpaceID space, const ssModel *model,
                            const ssOdeDef *def_in, ssError *err)
{
    if (ss_adapter_check_create(world, "ODE world (dWorldID)", model, err) != SS_OK) return NULL;
    ssOdeDef def = def_in ? *def_in : ss_default_ode_def();
    if (validate_def(&def, err) != SS_OK) return NULL;
    if (!dCheckConfiguration("ODE_double_precision")) {
        ss_error_set(err, SS_ERR_UNSUPPORTED, "ode", "the ODE library is not built with double precision (dDOUBLE); subsim needs it");
        return NULL;
    }
    ssOdeSub *s = calloc(1, sizeof *s);
    if (!s) {
        ss_error_set(err, SS_ERR_NOMEM, "ode.sub", "out of memory");
        return NULL;
    }
    s->world = world;
    s->space = space;
    s->def = def;
    /* the initial state and its loads: mass properties, added mass, the start-up check */
    if (ss_adapter_core_init(&s->core, model, &def.frame, &def.adapter, &ODE_ENGINE, s, err) != SS_OK) goto fail;
    /* the body at the initial state, origin at the COM */
    s->body = dBodyCreate(world);
    if (!s->body) {
        ss_error_set(err, SS_ERR_NOMEM, "ode.body", "dBodyCreate failed");
        goto fail;
    }
    dBodySetData(s->body, s);
    dBodySetGravityMode(s->body, 0);        /* subsim applies the true weight itself */
    dBodySetAutoDisableFlag(s->body, 0);    /* a sleeping body would ignore the loads */
    dBodySetLinearDamping(s->body, 0);      /* no engine damping: the hydrodynamics are ours */
    dBodySetAngularDamping(s->body, 0);
    dBodySetMaxAngularSpeed(s->body, dInfinity);
    dBodySetGyroscopicMode(s->body, 1);     /* implicit gyroscopic term (docs/physics-model.md §9) */
    ssEngineBody eb;
    ss_adapter_core_initial_body(&s->core, &eb);
    write_body(s, &eb);
    if (build_geoms(s, err) != SS_OK) goto fail;
    if (ss_adapter_core_push_mass(&s->core, NULL, NULL, 0, err) != SS_OK) goto fail;
    return s;
fail:
    ss_ode_sub_destroy(s);
    return NULL;
}

/* ---- the step and the queries -------------------------------------------------------------- */

ssStatus ss_ode_sub_prestep(ssOdeSub *s, double dt, ssError *err)
{
    if (!s) return ss_error_set(err, SS_ERR_INVALID, "sub", "no sub (NULL)");
    return ss_adapter_core_prestep(&s->core, dt, err);
}

ssStatus ss_ode_sub_contact_surface(const ssOdeSub *s, double dt, int n, dSurfaceParameters *o, ssError *err)
{
    if (!s || !o) return ss_error_set(err, SS_ERR_INVALID, "sub", "NULL argument");
    if (!(isfinite(dt) && dt > 0.0)) return ss_error_set(err, SS_ERR_INVALID, "dt", "dt = %g s: expected a finite number > 0", dt);
    if (n < 1) return ss_error_set(err, SS_ERR_INVALID, "n_contacts", "n_contacts = %d: expected >= 1", n);
    const ssContactLaw law = ss_contact_law_from_period(s->core.em->split.engine_mass, s->def.contact_period,
                                                        s->def.contact_damping_ratio);
    ss_ode_contact_surface_law(&law, dt, n, s->def.contact_mu, o);
    return SS_OK;
}

void ss_ode_contact_surface_law(const ssContactLaw *law, double dt, int n, double mu, dSurfaceParameters *o)
{
    memset(o, 0, sizeof *o);
    o->mode = dContactSoftERP | dContactSoftCFM | dContactApprox1;
    o->mu = mu;
    ss_contact_soft_params(law, dt, n, &o->soft_erp, &o->soft_cfm);
}

static int put_point(double (*out)[3], int k, int max, const dReal *gp, const dReal *gr, const double l[3])
{
    if (k < max)
        for (int a = 0; a < 3; a++) out[k][a] = gp[a] + gr[4 * a] * l[0] + gr[4 * a + 1] * l[1] + gr[4 * a + 2] * l[2];
    return k + 1;
}

int ss_ode_sub_shape_points(const ssOdeSub *s, double (*out)[3], int max)
{
    if (!s) return 0;
    int k = 0;
    for (int g = 0; g < s->n_geoms; g++) {
        const int cls = dGeomGetClass(s->geoms[g]);
        const dReal *gp = dGeomGetPosition(s->geoms[g]), *gr = dGeomGetRotation(s->geoms[g]);
        if (cls == dConvexClass && s->cvx_points) { /* points in the geom frame */
            for (int p = 0; p < s->cvx_npoints; p++) {
                const double l[3] = {s->cvx_points[3 * p], s->cvx_points[3 * p + 1], s->cvx_points[3 * p + 2]};
                k = put_point(out, k, max, gp, gr, l);
            }
        } else if (cls == dCapsuleClass) {
            dReal rad, len;
            dGeomCapsuleGetParams(s->geoms[g], &rad, &len);
            const double l0[3] = {0, 0, 0.5 * len}, l1[3] = {0, 0, -0.5 * len};
            k = put_point(out, k, max, gp, gr, l0);
            k = put_point(out, k, max, gp, gr, l1);
        } else if (cls == dBoxClass) {
            dVector3 L;
            dGeomBoxGetLengths(s->geoms[g], L);
            for (int c = 0; c < 8; c++) {
                const double l[3] = {((c & 1) ? 0.5 : -0.5) * L[0], ((c & 2) ? 0.5 : -0.5) * L[1], ((c & 4) ? 0.5 : -0.5) * L[2]};
                k = put_point(out, k, max, gp, gr, l);
            }
        }
    }
    return k;
}

void ss_ode_sub_reset_history(ssOdeSub *s)
{
    if (s) s->core.hist.have_prev = 0;
}

dBodyID ss_ode_sub_body(const ssOdeSub *s) { return s ? s->body : 0; }
int ss_ode_sub_geom_count(const ssOdeSub *s) { return s ? s->n_geoms : 0; }
dGeomID ss_ode_sub_geom(const ssOdeSub *s, int i) { return (s && i >= 0 && i < s->n_geoms) ? s->geoms[i] : 0; }

int ss_ode_sub_owns_geom(const ssOdeSub *s, dGeomID g)
{
    if (!s || !g) return 0;
    for (int i = 0; i < s->n_geoms; i++)
        if (s->geoms[i] == g) return 1;
    return 0;
}

void ss_ode_sub_applied(const ssOdeSub *s, ssOdeApplied *o)
{
    memset(o, 0, sizeof *o);
    if (!s) return;
    o->mass = s->core.em->mass;
    o->split = s->core.em->split;
    memcpy(o->engine_inertia_b, s->core.em->inertia_b, sizeof s->core.em->inertia_b);
    memcpy(o->com_b, s->core.em->com_b, sizeof s->core.em->com_b);
    memcpy(o->force_w, s->core.force_w, sizeof s->core.force_w);
    memcpy(o->torque_w, s->core.torque_w, sizeof s->core.torque_w);
    memcpy(o->nudot, s->core.nudot, sizeof s->core.nudot);
}

void ss_ode_sub_stats(const ssOdeSub *s, ssOdeStats *o)
{
    if (!s) {
        memset(o, 0, sizeof *o);
        return;
    }
    ss_adapter_core_stats(&s->core, o);
}

ssAdapterCore *ss_ode_sub_core(ssOdeSub *s) { return s ? &s->core : NULL; }

double ss_ode_sub_spectral_radius(const ssOdeSub *s)
{
    return s ? ss_added_mass_spectral_radius(&s->core.em->split) : (double)NAN;
}

/* ==== joints on the hull (subsim/ode.h "Joints on the hull") ================================= */

/* hull point (engine body axes, from O) -> engine world, with the body origin at the COM */
static void hull_point_world(const ssOdeSub *s, const double pb[3], double pw[3])
{
    double R[3][3];
    body_rotation(s->body, R);
    const dReal *p = dBodyGetPosition(s->body);
    const double d[3] = {pb[0] - s->core.em->com_b[0], pb[1] - s->core.em->com_b[1], pb[2] - s->core.em->com_b[2]};
    for (int i = 0; i < 3; i++) pw[i] = p[i] + R[i][0] * d[0] + R[i][1] * d[1] + R[i][2] * d[2];
}

/* Ball joints: set the hull side's anchor to the hull point again, keep the other side's anchor
 * where it is in its own body (so an existing joint error is neither created nor forgiven).
 * dJointSetBallAnchor takes a world point (both sides); dJointSetBallAnchor2 takes body 2's LOCAL
 * coordinates (world coordinates when body 2 is the static world). */
static void local_of(dBodyID b, const double pw[3], double pl[3])
{
    if (!b) {
        memcpy(pl, pw, 3 * sizeof *pl);
        return;
    }
    const dReal *p = dBodyGetPosition(b), *R = dBodyGetRotation(b);
    const double d[3] = {pw[0] - p[0], pw[1] - p[1], pw[2] - p[2]};
    for (int i = 0; i < 3; i++) pl[i] = R[0 * 4 + i] * d[0] + R[1 * 4 + i] * d[1] + R[2 * 4 + i] * d[2];
}

static void reanchor_one(ssOdeSub *s, int k)
{
    dJointID j = s->joints[k];
    double pw[3], keep[3], l2[3];
    hull_point_world(s, s->joint_anchor_b[k], pw);
    dVector3 a;
    if (dJointGetBody(j, 0) == s->body) {
        dJointGetBallAnchor2(j, a);        /* body 2's anchor, world (body 2 has not moved) */
        for (int i = 0; i < 3; i++) keep[i] = a[i];
        local_of(dJointGetBody(j, 1), keep, l2);
        dJointSetBallAnchor(j, pw[0], pw[1], pw[2]);
    } else {
        dJointGetBallAnchor(j, a);         /* body 1's anchor, world */
        dJointSetBallAnchor(j, a[0], a[1], a[2]);
        local_of(s->body, pw, l2);
    }
    dJointSetBallAnchor2(j, l2[0], l2[1], l2[2]);
}

static void reanchor_joints(ssOdeSub *s)
{
    for (int k = 0; k < s->n_joints; k++) reanchor_one(s, k);
}

ssStatus ss_ode_sub_attach_joint(ssOdeSub *s, dJointID joint, const double anchor_frd[3], ssError *err)
{
    if (!s || !joint || !anchor_frd)
        return ss_error_set(err, SS_ERR_INVALID, !s ? "sub" : !joint ? "joint" : "anchor", "%s is NULL",
                            !s ? "sub" : !joint ? "joint" : "anchor");
    if (dJointGetType(joint) != dJointTypeBall)
        return ss_error_set(err, SS_ERR_UNSUPPORTED, "joint", "joint type %d: only ball joints (dJointTypeBall) are "
                            "re-anchored", (int)dJointGetType(joint));
    if (dJointGetBody(joint, 0) != s->body && dJointGetBody(joint, 1) != s->body)
        return ss_error_set(err, SS_ERR_INVALID, "joint", "the joint is not attached to this sub's hull body");
    for (int i = 0; i < 3; i++)
        if (!isfinite(anchor_frd[i]))
            return ss_error_set(err, SS_ERR_INVALID, "anchor", "anchor[%d] = %g m: must be finite", i, anchor_frd[i]);
    int k = 0;
    while (k < s->n_joints && s->joints[k] != joint) k++;
    if (k == SS_ODE_MAX_JOINTS)
        return ss_error_set(err, SS_ERR_NOMEM, "joint", "at most %d joints per hull", SS_ODE_MAX_JOINTS);
    s->joints[k] = joint;
    ss_frame_vec_from_ned(&s->core.map, anchor_frd, s->joint_anchor_b[k]);
    if (k == s->n_joints) s->n_joints++;
    double pw[3];
    hull_point_world(s, s->joint_anchor_b[k], pw);
    dJointSetBallAnchor(joint, pw[0], pw[1], pw[2]);
    return SS_OK;
}

int ss_ode_sub_detach_joint(ssOdeSub *s, dJointID joint)
{
    if (!s) return 0;
    for (int k = 0; k < s->n_joints; k++)
        if (s->joints[k] == joint) {
            for (int m = k + 1; m < s->n_joints; m++) {
                s->joints[m - 1] = s->joints[m];
                memcpy(s->joint_anchor_b[m - 1], s->joint_anchor_b[m], sizeof s->joint_anchor_b[m]);
            }
            s->n_joints--;
            return 1;
        }
    return 0;
}

void ss_ode_sub_hull_point(const ssOdeSub *s, const double p_frd[3], double pos[3], double vel[3])
{
    if (!s || !p_frd) return;
    double pb[3], pw[3];
    ss_frame_vec_from_ned(&s->core.map, p_frd, pb);
    hull_point_world(s, pb, pw);
    if (pos) memcpy(pos, pw, sizeof pw);
    if (vel) {
        dVector3 v;
        dBodyGetPointVel(s->body, pw[0], pw[1], pw[2], v);
        for (int i = 0; i < 3; i++) vel[i] = v[i];
    }
}
