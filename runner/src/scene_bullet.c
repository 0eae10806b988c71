/* The Bullet runner's scene bodies (scene_bullet.h): floes and a tethered buoy as floaters
 * (subsim/bullet.h) on world-helper bodies, and what summary.json reports about them.
 *
 * Bullet collides them with everything (its defaults: friction 0.5, restitution 0, split impulse);
 * the runner's world has gravity 0 (the sub applies its own weight), so each scene body gets its
 * own gravity (ss_bullet_body_set_gravity). Energies as in the ODE backend (scene_ode.c, scene_stats.c):
 * E = kinetic - m g z + U_b, U_b minus the buoyancy's work along the path. The hull's work on the
 * floes is not measured here (hull_work = -1): Bullet's manifolds give impulses per pair only
 * after the fact. Where each body goes, its edges, mass and floater tuning come from the scene plan
 * (scene_plan.h); the Bullet bodies, their floater shapes (from the bodies) and the joint are this
 * file's. */
#include "scene_bullet.h"
#include "obstacles.h"
#include "scene_plan.h"
#include "scene_stats.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

typedef struct BFloe {
    void *body;
    ssBulletFloater *fl;
    RunFloe rf;               /* the engine-neutral bookkeeping (scene_stats.h) */
} BFloe;

struct BulletScene {
    ssBulletWorld *w;
    ssBulletSub *sub;
    RunScenePlan plan;        /* the scene's bodies in this world (scene_plan.h) */
    int n;
    BFloe floe[SS_MAX_FLOES];
    int has_buoy, joint;
    void *buoy;
    ssBulletFloater *buoy_fl;
    ssSceneStats st;
};


void bullet_scene_destroy(BulletScene *s)
{
    if (!s) return;
    if (s->has_buoy) {
        ss_bullet_sub_detach_constraint(s->sub, ss_bullet_world_joint(s->w, s->joint));
        ss_bullet_world_remove_joint(s->w, s->joint, NULL);
    }
    ss_bullet_floater_destroy(s->buoy_fl);
    for (int i = 0; i < s->n; i++) ss_bullet_floater_destroy(s->floe[i].fl);
    free(s);
}

/* a world-helper body's floater: its shape from the body, the plan's tuning */
static ssBulletFloater *floater_of(void *world, void *body, const ssFloaterDef *tuning, const ssWorldFrame *frame,
                                   ssStatus *st, ssError *err)
{
    ssFloaterDef d;
    if ((*st = ss_bullet_floater_def_from_body(body, &d, err)) != SS_OK) return NULL;
    run_plan_tune(&d, tuning);
    ssBulletFloater *fl = ss_bullet_floater_create(world, body, &d, frame, err);
    if (!fl) *st = err ? err->status : SS_ERR_INVALID;
    return fl;
}

ssStatus bullet_scene_create(ssBulletWorld *w, ssBulletSub *sub, const ssScenario *sc, const ssWorldFrame *frame,
                             const double *offset_ned, BulletScene **out, ssError *err)
{
    *out = NULL;
    if (!SS_SCENARIO_HAS_BODIES(sc)) return SS_OK;
    BulletScene *s = calloc(1, sizeof *s);
    if (!s) return ss_error_set(err, SS_ERR_NOMEM, "bodies", "out of memory creating the scene bodies");
    s->w = w;
    s->sub = sub;
    ssFrameMap map;
    ssStatus st = ss_frame_map_init(&map, frame, sc->env.sea_level_z, err);
    if (st != SS_OK) goto fail;
    run_scene_plan(&s->plan, sc, &map, offset_ned);
    const RunScenePlan *p = &s->plan;
    void *world = ss_bullet_world_handle(w);
    for (int i = 0; i < p->n_floes; i++) {
        BFloe *f = &s->floe[i];
        const RunPlanFloe *pf = &p->floe[i];
        memcpy(f->rf.L, pf->L, sizeof f->rf.L);
        f->rf.mass = pf->mass;
        for (int j = 0; j < 3; j++) f->rf.I[j] = f->rf.mass / 12.0 * (f->rf.L[(j + 1) % 3] * f->rf.L[(j + 1) % 3] + f->rf.L[(j + 2) % 3] * f->rf.L[(j + 2) % 3]);
        int idx = -1;
        if ((st = ss_bullet_world_add_box(w, pf->half, pf->mass, pf->center, &idx, err)) != SS_OK) goto fail;
        f->body = ss_bullet_world_body(w, idx);
        if ((st = ss_bullet_body_set_gravity(f->body, p->gvec, err)) != SS_OK) goto fail;
        f->fl = floater_of(world, f->body, &pf->def, frame, &st, err);
        s->n = i + 1;
        if (!f->fl) goto fail;
        ssFloaterPose ps;
        ss_bullet_floater_pose(f->fl, &ps, NULL);
        run_floe_start(&f->rf, &ps, p->g);
    }
    const RunPlanBuoy *pb = &p->buoy;
    if (pb->enabled) {
        double hp[3], hv[3], bp[3];
        ss_bullet_sub_hull_point(sub, pb->hull_point_e, hp, hv);
        for (int k = 0; k < 3; k++) bp[k] = hp[k] + pb->tether[k];
        int idx = -1;
        if ((st = ss_bullet_world_add_sphere(w, pb->radius, pb->mass, bp, &idx, err)) != SS_OK) goto fail;
        s->buoy = ss_bullet_world_body(w, idx);
        if ((st = ss_bullet_body_set_gravity(s->buoy, p->gvec, err)) != SS_OK) goto fail;
        s->buoy_fl = floater_of(world, s->buoy, &pb->def, frame, &st, err);
        if (!s->buoy_fl) goto fail;
        if ((st = ss_bullet_world_add_ball_joint(w, ss_bullet_sub_body(sub), s->buoy, hp, &s->joint, err)) != SS_OK) goto fail;
        s->has_buoy = 1;
        if ((st = ss_bullet_sub_attach_constraint(sub, ss_bullet_world_joint(w, s->joint), pb->hull_point, err)) != SS_OK) goto fail;
    }
    s->st.n_floes = s->n;
    s->st.has_buoy = s->has_buoy;
    s->st.hull_work = -1.0;
    *out = s;
    return SS_OK;
fail:
    bullet_scene_destroy(s);
    return st;
}

ssStatus bullet_scene_after_step(BulletScene *s, double dt, ssError *err)
{
    double gain = 0.0;
    for (int i = 0; i < s->n; i++) {
        BFloe *f = &s->floe[i];
        ssStatus st = ss_bullet_floater_error(f->fl, err);
        if (st != SS_OK) return st;
        ssFloaterLoads L;
        ssFloaterPose ps;
        ss_bullet_floater_last(f->fl, &L);
        if (ss_bullet_floater_pose(f->fl, &ps, NULL) != SS_OK) run_floe_lost(&f->rf);
        else gain += run_floe_after_step(&f->rf, &ps, &L, s->plan.g, s->plan.sea_z, dt);
    }
    run_scene_energy(&s->st, gain, NULL); /* the hull's work is not measured in Bullet */
    double hp[3], hv[3], o[3], vo[3];
    const double zero[3] = {0, 0, 0};
    ss_bullet_sub_hull_point(s->sub, s->plan.buoy.hull_point_e, hp, hv);
    ss_bullet_sub_hull_point(s->sub, zero, o, vo); /* O */
    run_hull_speed(&s->st, vo);
    if (s->has_buoy) {
        ssStatus st = ss_bullet_floater_error(s->buoy_fl, err);
        if (st != SS_OK) return st;
        double pa[3], pb[3], fa[3];
        if ((st = ss_bullet_world_joint_state(s->w, s->joint, pa, pb, fa, err)) != SS_OK) return st;
        run_buoy_joint(&s->st, pa, pb, fa);
        run_buoy_anchor(&s->st, pa, hp);
        ssFloaterPose ps;
        if (ss_bullet_floater_pose(s->buoy_fl, &ps, NULL) == SS_OK) run_buoy_after_step(&s->st, &ps, s->plan.sea_z);
    }
    return SS_OK;
}

double bullet_scene_floater_time(const BulletScene *s)
{
    double t = 0.0;
    for (int i = 0; s && i < s->n; i++) t += ss_bullet_floater_time(s->floe[i].fl);
    if (s && s->has_buoy) t += ss_bullet_floater_time(s->buoy_fl);
    return t;
}

void bullet_scene_stats(const BulletScene *s, ssSceneStats *out)
{
    memset(out, 0, sizeof *out);
    if (!s) return;
    *out = s->st;
    for (int i = 0; i < s->n; i++) out->floes[i] = s->floe[i].rf.st;
}

static ssStatus pose_of(const void *fl, ssFloaterPose *out) { return ss_bullet_floater_pose(fl, out, NULL); }

int bullet_scene_bodies(const BulletScene *s, ssBodyPose *out, int max)
{
    if (!s) return 0;
    const void *fl[SS_MAX_FLOES];
    for (int i = 0; i < s->n; i++) fl[i] = s->floe[i].fl;
    return run_scene_bodies(pose_of, fl, s->n, s->has_buoy ? s->buoy_fl : NULL, out, max);
}
