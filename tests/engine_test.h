/* Small pieces the engine tests share (header-only: its checks count in the including test's
 * ss_test.h counters). Include after engine_motion.h where both are used. */
#ifndef SUBSIM_TEST_ENGINE_TEST_H
#define SUBSIM_TEST_ENGINE_TEST_H

#include "ss_test.h"
#include "subsim/floater.h"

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

#endif
