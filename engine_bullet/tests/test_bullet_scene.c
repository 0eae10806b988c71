/* Wider Bullet scenes: a ball joint (btPoint2PointConstraint) on the hull keeps its hull point
 * across COM moves (re-pivoted) and the joint error stays bounded through a blow. (Two boats in
 * one world, one shared pre-tick dispatcher: the runner's copies, tests/test_runner.c.) */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "engine_motion.h"
#include "engine_test.h"
#include "ss_test.h"
#include "subsim/bullet.h"

#define DT 1e-3

#define model_or_die motion_model_or_die

static double dist3(const double *a, const double *b)
{
    return sqrt((a[0] - b[0]) * (a[0] - b[0]) + (a[1] - b[1]) * (a[1] - b[1]) + (a[2] - b[2]) * (a[2] - b[2]));
}

/* FRD -> the default z-up engine hull axes (x forward, y port, z up) */
static void frd_to_eng(const double f[3], double e[3])
{
    e[0] = f[0];
    e[1] = -f[1];
    e[2] = -f[2];
}

static void test_joint(void)
{
    ssScenario sc = ss_default_scenario();
    ssModel *m = model_or_die(&sc);
    const double g0[3] = {0, 0, 0};
    ssError e;
    ssBulletWorld *w = ss_bullet_world_create(g0, &e);
    ssBulletSub *sub = ss_bullet_sub_create(ss_bullet_world_handle(w), m, NULL, &e);
    if (!sub) { fprintf(stderr, "%s\n", e.message); exit(1); }
    const double anchor[3] = {0.35, 0.0, -0.55};
    double ae[3], pa[3], pv[3];
    frd_to_eng(anchor, ae);
    ss_bullet_sub_hull_point(sub, ae, pa, pv);
    const double bpos[3] = {pa[0], pa[1], pa[2] + 0.8};
    int ib = -1, ij = -1;
    ss_bullet_world_add_sphere(w, 0.05, 2.0, bpos, &ib, NULL);
    ss_bullet_world_add_ball_joint(w, ss_bullet_sub_body(sub), ss_bullet_world_body(w, ib), pa, &ij, NULL);
    SS_CHECK("joint created", ij >= 0);
    void *c = ss_bullet_world_joint(w, ij);
    SS_CHECK("constraint registered", ss_bullet_sub_attach_constraint(sub, c, anchor, &e) == SS_OK);

    ssLoads L;
    ss_adapter_core_loads(ss_bullet_sub_core(sub), &L, &e);
    ssMassProps mp = engine_test_com_move(&L);
    double before[3], after[3], j1[3], j2[3], j2_before[3];
    ss_bullet_sub_hull_point(sub, ae, before, pv);
    ss_bullet_world_joint_state(w, ij, NULL, j2_before, NULL, NULL);
    SS_CHECK("mass push", ss_adapter_core_set_mass(ss_bullet_sub_core(sub), &mp, SS_CONST_M6(L.ma), &e) == SS_OK);
    ss_bullet_sub_hull_point(sub, ae, after, pv);
    ss_bullet_world_joint_state(w, ij, j1, j2, NULL, NULL);
    engine_test_joint_push("bullet", "pivot", dist3(before, after), dist3(j1, after), dist3(j2, j2_before));

    SS_CHECK("detach", ss_bullet_sub_detach_constraint(sub, c) == 1);
    mp.com[0] += 0.25;
    ss_adapter_core_set_mass(ss_bullet_sub_core(sub), &mp, SS_CONST_M6(L.ma), &e);
    ss_bullet_sub_hull_point(sub, ae, after, pv);
    ss_bullet_world_joint_state(w, ij, j1, NULL, NULL, NULL);
    printf("bullet joint NOT registered, 0.25 m COM move: pivot off the hull point by %.3g m\n", dist3(j1, after));
    SS_CHECK("unregistered constraint drifts (COM move and principal-axes turn)", dist3(j1, after) > 0.1);
    ss_bullet_sub_attach_constraint(sub, c, anchor, &e);

    double max_anchor = 0.0, max_err = 0.0;
    for (int i = 0; i < 6000; i++) {
        ss_bullet_world_step(w, DT, 1, DT, NULL, NULL);
        ss_bullet_sub_hull_point(sub, ae, after, pv);
        ss_bullet_world_joint_state(w, ij, j1, j2, NULL, NULL);
        max_anchor = fmax(max_anchor, dist3(j1, after));
        max_err = fmax(max_err, dist3(j1, j2));
    }
    ssBulletStats st;
    ss_bullet_sub_stats(sub, &st);
    engine_test_joint_blow("bullet", "pivot", "step", st.com_shift_max, max_anchor, max_err);
    ss_bullet_sub_detach_constraint(sub, c);
    SS_CHECK("joint removed", ss_bullet_world_remove_joint(w, ij, NULL) == SS_OK);
    ss_bullet_sub_destroy(sub);
    ss_bullet_world_destroy(w);
    ss_model_destroy(m);
}

int main(void)
{
    test_joint();
    return ss_test_finish("bullet_scene");
}
