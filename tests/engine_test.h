/* Small pieces the engine tests share (header-only: its checks count in the including test's
 * ss_test.h counters). Include after engine_motion.h where both are used. */
#ifndef SUBSIM_TEST_ENGINE_TEST_H
#define SUBSIM_TEST_ENGINE_TEST_H

#include "ss_test.h"
#include "subsim/floater.h"
#include "subsim/sim.h"

/* A 2 x 1 x 0.5 m box centred on its body's origin (volume 1 m^3) as a closed triangle mesh:
 * *v 8 vertices (x, y, z), *t 12 outward triangles (vertex indices) */
enum { ENGINE_TEST_BOX_VERTICES = 8, ENGINE_TEST_BOX_TRIANGLES = 12 };
static inline void engine_test_box_mesh(const double **v, const int **t)
{
    static const double V[24] = {-1, -0.5, -0.25, 1, -0.5, -0.25, -1, 0.5, -0.25, 1, 0.5, -0.25,
                                 -1, -0.5, 0.25,  1, -0.5, 0.25,  -1, 0.5, 0.25,  1, 0.5, 0.25};
    static const int T[36] = {0, 2, 1, 1, 2, 3,  4, 5, 6, 5, 7, 6,  0, 1, 4, 1, 5, 4,
                              2, 6, 3, 3, 6, 7,  0, 4, 2, 2, 4, 6,  1, 3, 5, 3, 7, 5};
    *v = V;
    *t = T;
}

/* A floater built from a definition an engine derived from the box mesh has its volume, 1 m^3 */
static inline void engine_test_box_mesh_floater(const ssFloaterDef *fd)
{
    ssError e;
    ssFloater *fm = ss_floater_create(fd, &e);
    SS_CHECK("trimesh floater", fm != NULL);
    if (fm) SS_CHECK_REL("trimesh volume", 1.0, ss_floater_volume(fm), 1e-12, 0);
    ss_floater_destroy(fm);
}

/* ---- the ball joint on the hull (the scene tests): engine "ode" / "bullet", point what the
 * engine calls the joint's attachment point ("anchor", "pivot") ------------------------------ */

/* The large COM move the joint tests push: the loads' mass properties moved 0.25 m aft, 0.1 m down */
static inline ssMassProps engine_test_com_move(const ssLoads *L)
{
    ssMassProps mp = L->mass;
    mp.com[0] -= 0.25;
    mp.com[2] += 0.1;
    return mp;
}

/* After the COM move (m): the hull point moved by `moved`, the joint's hull-side point is
 * `on_hull` off it, its other side moved by `other`: none may */
static inline void engine_test_joint_push(const char *engine, const char *point, double moved, double on_hull,
                                          double other)
{
    printf("%s joint after a 0.27 m COM move: hull point moved %.3g m, %s on the hull vs hull point %.3g m, "
           "ball-side %s moved %.3g m\n", engine, moved, point, on_hull, point, other);
    char name[96];
    SS_CHECK_NEAR("hull point does not move", 0.0, moved, 1e-9);
    snprintf(name, sizeof name, "joint %s stays on the hull point", point);
    SS_CHECK_NEAR(name, 0.0, on_hull, 1e-9);
    snprintf(name, sizeof name, "other side's %s untouched", point);
    SS_CHECK_NEAR(name, 0.0, other, 1e-12);
}

/* Over the 6 s blow (after every `each`, "push" or "step"): the largest distance of the
 * hull-side point from the hull point and the largest joint error (m); com_shift_max the largest
 * COM step */
static inline void engine_test_joint_blow(const char *engine, const char *point, const char *each, double com_shift_max,
                                          double max_on_hull, double max_err)
{
    printf("%s joint over a 6 s blow (largest COM step %.3g m): %s vs hull point max %.3g m, joint error max %.3g m\n",
           engine, com_shift_max, point, max_on_hull, max_err);
    char name[96];
    snprintf(name, sizeof name, "%s on the hull point after every %s", point, each);
    SS_CHECK_NEAR(name, 0.0, max_on_hull, 1e-9);
    SS_CHECK_NEAR("joint error bounded (< 1 mm)", 0.0, max_err, 1e-3);
}

#endif
