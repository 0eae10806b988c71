/* Wider ODE scenes: a ball joint on the hull keeps its hull point across COM moves (re-anchored)
 * and the joint error stays bounded through a blow. (Two boats in one world: the runner's copies,
 * tests/test_runner.c.) */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "engine_motion.h"
#include "engine_test.h"
#include "ss_test.h"
#include "subsim/ode.h"

#define DT 1e-3

#define model_or_die motion_model_or_die

static double dist3(const double *a, const double *b)
{
    return sqrt((a[0] - b[0]) * (a[0] - b[0]) + (a[1] - b[1]) * (a[1] - b[1]) + (a[2] - b[2]) * (a[2] - b[2]));
}

static void test_joint(void)
{
    ssScenario sc = ss_default_scenario();
    ssModel *m = model_or_die(&sc);
    dWorldID w = dWorldCreate();
    dWorldSetGravity(w, 0, 0, 0);
    ssError e;
    ssOdeSub *sub = ss_ode_sub_create(w, 0, m, NULL, &e);
    if (!sub) { fprintf(stderr, "%s\n", e.message); exit(1); }
    /* a 2 kg ball 0.8 m above the sail top, on a ball joint at the sail top */
    const double anchor[3] = {0.35, 0.0, -0.55};
    double pa[3];
    ss_ode_sub_hull_point(sub, anchor, pa, NULL);
    dBodyID ball = dBodyCreate(w);
    dMass bm;
    dMassSetSphereTotal(&bm, 2.0, 0.05);
    dBodySetMass(ball, &bm);
    dBodySetPosition(ball, pa[0], pa[1], pa[2] + 0.8);
    dJointID j = dJointCreateBall(w, 0);
    dJointAttach(j, ss_ode_sub_body(sub), ball);
    SS_CHECK("ball joint registered", ss_ode_sub_attach_joint(sub, j, anchor, &e) == SS_OK);
    dJointID hj = dJointCreateHinge(w, 0);
    dJointAttach(hj, ss_ode_sub_body(sub), 0);
    SS_CHECK("hinge refused", ss_ode_sub_attach_joint(sub, hj, anchor, &e) == SS_ERR_UNSUPPORTED);
    dJointDestroy(hj);

    /* a large COM move through the adapter's push path: 0.25 m aft and 0.1 m down */
    ssLoads L;
    ss_adapter_core_loads(ss_ode_sub_core(sub), &L, &e);
    ssMassProps mp = engine_test_com_move(&L);
    double before[3], a1[3], a2[3], after[3], a2_before[3];
    ss_ode_sub_hull_point(sub, anchor, before, NULL);
    dVector3 v;
    dJointGetBallAnchor2(j, v);
    for (int i = 0; i < 3; i++) a2_before[i] = v[i];
    SS_CHECK("mass push", ss_adapter_core_set_mass(ss_ode_sub_core(sub), &mp, SS_CONST_M6(L.ma), &e) == SS_OK);
    ss_ode_sub_hull_point(sub, anchor, after, NULL);
    dJointGetBallAnchor(j, v);
    for (int i = 0; i < 3; i++) a1[i] = v[i];
    dJointGetBallAnchor2(j, v);
    for (int i = 0; i < 3; i++) a2[i] = v[i];
    engine_test_joint_push("ode", "anchor", dist3(before, after), dist3(a1, after), dist3(a2, a2_before));

    /* control: without the registration the anchor would be off by the COM move */
    SS_CHECK("detach", ss_ode_sub_detach_joint(sub, j) == 1);
    mp.com[0] += 0.25;
    ss_adapter_core_set_mass(ss_ode_sub_core(sub), &mp, SS_CONST_M6(L.ma), &e);
    ss_ode_sub_hull_point(sub, anchor, after, NULL);
    dJointGetBallAnchor(j, v);
    for (int i = 0; i < 3; i++) a1[i] = v[i];
    printf("ode joint NOT registered, 0.25 m COM move: anchor off the hull point by %.3g m\n", dist3(a1, after));
    SS_CHECK("unregistered joint drifts by the COM move", fabs(dist3(a1, after) - 0.25) < 1e-9);
    ss_ode_sub_attach_joint(sub, j, anchor, &e);

    /* the blow: the COM moves every step; the anchor stays on the hull point and the joint holds */
    double max_anchor = 0.0, max_err = 0.0;
    for (int i = 0; i < 6000; i++) {
        ss_ode_sub_prestep(sub, DT, &e);
        ss_ode_sub_hull_point(sub, anchor, after, NULL);
        dJointGetBallAnchor(j, v);
        for (int k = 0; k < 3; k++) a1[k] = v[k];
        max_anchor = fmax(max_anchor, dist3(a1, after));
        dWorldStep(w, DT);
        dJointGetBallAnchor(j, v);
        for (int k = 0; k < 3; k++) a1[k] = v[k];
        dJointGetBallAnchor2(j, v);
        for (int k = 0; k < 3; k++) a2[k] = v[k];
        max_err = fmax(max_err, dist3(a1, a2));
    }
    ssOdeStats st;
    ss_ode_sub_stats(sub, &st);
    engine_test_joint_blow("ode", "anchor", "push", st.com_shift_max, max_anchor, max_err);
    dJointDestroy(j);
    ss_ode_sub_destroy(sub);
    dBodyDestroy(ball);
    dWorldDestroy(w);
    ss_model_destroy(m);
}

int main(void)
{
    dInitODE2(0);
    test_joint();
    dCloseODE();
    return ss_test_finish("ode_scene");
}
