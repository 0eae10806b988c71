/* Floaters on user-created Bullet bodies (subsim/bullet.h "floaters"): a box floe settles at its
 * analytic draft in a z-up and a y-up world, a sphere at its analytic submerged fraction; shapes
 * derived from the bodies' collision shapes. */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "engine_test.h"
#include "ss_test.h"
#include "subsim/bullet.h"

static void test_floe(int up)
{
    const double L[3] = {3.0, 2.0, 0.6}, rho_i = 917.0, exact = rho_i / 1025.0 * L[2];
    double g[3] = {0, 0, 0}, half[3] = {1.5, 1.0, 0.3}, pos[3] = {5, -3, 7};
    g[up] = -9.81;
    if (up == 1) { half[1] = 0.3; half[2] = 1.0; }
    pos[up] = 0.3 - exact + 0.2;
    ssError e;
    ssBulletWorld *w = ss_bullet_world_create(g, &e);
    int idx = -1;
    ss_bullet_world_add_box(w, half, rho_i * L[0] * L[1] * L[2], pos, &idx, NULL);
    void *body = ss_bullet_world_body(w, idx);
    ssFloaterDef fd;
    SS_CHECK("box def from body", ss_bullet_floater_def_from_body(body, &fd, &e) == SS_OK && fd.shape == SS_FLOATER_BOX);
    SS_CHECK_NEAR("box size from the shape (margin included)", 2.0 * half[up], fd.size[up], 1e-12);
    ssWorldFrame wf = ss_default_world_frame();
    wf.up_axis = up;
    ssBulletFloater *f = ss_bullet_floater_create(ss_bullet_world_handle(w), body, &fd, &wf, &e);
    SS_CHECK("bullet floater created", f != NULL);
    if (f) {
        for (int i = 0; i < 40000; i++) ss_bullet_world_step(w, 1e-3, 1, 1e-3, NULL, NULL);
        double p[3];
        ss_bullet_world_body_position(w, idx, p, NULL);
        ssFloaterPose ps;
        ss_bullet_floater_pose(f, &ps, &e);
        const double draft = 0.3 - p[up];
        const double speed = sqrt(ps.velocity[0] * ps.velocity[0] + ps.velocity[1] * ps.velocity[1] + ps.velocity[2] * ps.velocity[2]);
        printf("bullet floe (%s up): draft %.6f m, analytic %.6f m, rel. error %.3g, speed %.2g m/s\n",
               up == 2 ? "z" : "y", draft, exact, fabs(draft - exact) / exact, speed);
        SS_CHECK_REL("bullet floe draft = rho_i/rho_w h (1 %)", exact, draft, 0.01, 0);
        SS_CHECK_NEAR("bullet floe at rest", 0.0, speed, 1e-3);
        SS_CHECK("no substep error", ss_bullet_floater_error(f, &e) == SS_OK);
        ss_bullet_floater_destroy(f);
    }
    ss_bullet_world_destroy(w);
}

static void test_sphere(void)
{
    const double g[3] = {0, 0, -9.81}, r = 0.5, rho_b = 400.0, pos[3] = {0, 0, 1.0};
    ssError e;
    ssBulletWorld *w = ss_bullet_world_create(g, &e);
    int idx = -1;
    ss_bullet_world_add_sphere(w, r, rho_b * 4.0 / 3.0 * 3.14159265358979 * r * r * r, pos, &idx, NULL);
    void *body = ss_bullet_world_body(w, idx);
    ssFloaterDef fd;
    SS_CHECK("sphere def from body", ss_bullet_floater_def_from_body(body, &fd, &e) == SS_OK && fd.shape == SS_FLOATER_SPHERE);
    fd.grid[0] = fd.grid[1] = fd.grid[2] = 32;
    ssBulletFloater *f = ss_bullet_floater_create(ss_bullet_world_handle(w), body, &fd, NULL, &e);
    if (f) {
        for (int i = 0; i < 40000; i++) ss_bullet_world_step(w, 1e-3, 1, 1e-3, NULL, NULL);
        ssFloaterLoads Lo;
        ss_bullet_floater_last(f, &Lo);
        printf("bullet sphere rho 400: submerged fraction %.5f, analytic %.5f\n", Lo.fraction, rho_b / 1025.0);
        SS_CHECK_REL("sphere floats with fraction rho_b/rho_w (1 %)", rho_b / 1025.0, Lo.fraction, 0.01, 0);
        ss_bullet_floater_destroy(f);
    }
    /* a static body is refused */
    const double n[3] = {0, 0, 1};
    int ip = -1;
    ss_bullet_world_add_static_plane(w, n, -20.0, &ip, NULL);
    SS_CHECK("plane shape unsupported", ss_bullet_floater_def_from_body(ss_bullet_world_body(w, ip), &fd, &e) == SS_ERR_UNSUPPORTED);
    /* a triangle-mesh body: the shape read back through btStridingMeshInterface */
    const double *V;
    const int *T;
    engine_test_box_mesh(&V, &T);
    const double mp[3] = {10, 0, 0};
    int im = -1;
    ss_bullet_world_add_static_trimesh(w, V, ENGINE_TEST_BOX_VERTICES, T, ENGINE_TEST_BOX_TRIANGLES, mp, &im, NULL);
    SS_CHECK("trimesh body", im >= 0);
    ssStatus ms = ss_bullet_floater_def_from_body(ss_bullet_world_body(w, im), &fd, &e);
    SS_CHECK("trimesh def from body", ms == SS_OK && fd.shape == SS_FLOATER_MESH && fd.n_vertices == ENGINE_TEST_BOX_VERTICES && fd.n_triangles == ENGINE_TEST_BOX_TRIANGLES);
    if (ms == SS_OK) {
        engine_test_box_mesh_floater(&fd);
        ss_bullet_floater_def_free(&fd);
    }
    fd = ss_default_floater_def();
    SS_CHECK("static body refused", ss_bullet_floater_create(ss_bullet_world_handle(w), ss_bullet_world_body(w, ip), &fd, NULL, &e) == NULL);
    ss_bullet_world_destroy(w);
}

int main(void)
{
    test_floe(2);
    test_floe(1);
    test_sphere();
    return ss_test_finish("bullet_floater");
}
