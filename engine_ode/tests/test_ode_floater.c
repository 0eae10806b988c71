/* Floaters on user-created ODE bodies (subsim/ode_floater.h): a box floe settles at its analytic
 * draft in a z-up and a y-up world, a sphere at its analytic submerged fraction, shapes derived
 * from geoms (box, sphere, capsule, trimesh). */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "engine_test.h"
#include "ss_test.h"
#include "subsim/ode_floater.h"

/* A box floe of density rho_b dropped 0.2 m above its equilibrium, settled for `secs`;
 * returns the final draft (bottom depth), m. up = 2 (z up) or 1 (y up). */
static double floe_draft(int up, double rho_b, const double L[3], double secs, double *speed)
{
    dWorldID w = dWorldCreate();
    double g[3] = {0, 0, 0};
    g[up] = -9.81;
    dWorldSetGravity(w, g[0], g[1], g[2]);
    dBodyID b = dBodyCreate(w);
    dMass m;
    dMassSetBoxTotal(&m, rho_b * L[0] * L[1] * L[2], L[0], L[1], L[2]);
    dBodySetMass(b, &m);
    const double draft0 = rho_b / 1025.0 * L[2];
    double pos[3] = {5, -3, 7};
    pos[up] = 0.5 * L[2] - draft0 + 0.2;
    dBodySetPosition(b, pos[0], pos[1], pos[2]);
    ssFloaterDef fd = ss_default_floater_def();
    for (int k = 0; k < 3; k++) fd.size[k] = L[k];
    ssWorldFrame wf = ss_default_world_frame();
    wf.up_axis = up;
    if (up == 1) { /* the box's height is along the engine up axis: rotate L accordingly */
        dMassSetBoxTotal(&m, rho_b * L[0] * L[1] * L[2], L[0], L[2], L[1]);
        dBodySetMass(b, &m);
        fd.size[1] = L[2];
        fd.size[2] = L[1];
    }
    ssError e;
    ssOdeFloater *f = ss_ode_floater_create(b, &fd, &wf, &e);
    SS_CHECK("ode floater created", f != NULL);
    double draft = NAN;
    if (f) {
        const int n = (int)(secs / 1e-3);
        for (int i = 0; i < n; i++) {
            if (ss_ode_floater_prestep(f, 1e-3, &e) != SS_OK) break;
            dWorldStep(w, 1e-3);
        }
        const dReal *p = dBodyGetPosition(b), *v = dBodyGetLinearVel(b);
        draft = 0.5 * L[2] - p[up];
        *speed = sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]);
        ss_ode_floater_destroy(f);
    }
    dWorldDestroy(w);
    return draft;
}

static void test_floe(void)
{
    const double L[3] = {3.0, 2.0, 0.6}, exact = 917.0 / 1025.0 * 0.6;
    for (int up = 2; up >= 1; up--) {
        double speed = 0;
        double d = floe_draft(up, 917.0, L, 40.0, &speed);
        printf("ode floe (%s up): draft %.6f m, analytic %.6f m, rel. error %.3g, speed %.2g m/s\n",
               up == 2 ? "z" : "y", d, exact, fabs(d - exact) / exact, speed);
        SS_CHECK_REL("ode floe draft = rho_i/rho_w h (1 %)", exact, d, 0.01, 0);
        SS_CHECK_NEAR("ode floe at rest", 0.0, speed, 1e-3);
    }
}

static void test_sphere_and_geoms(void)
{
    dWorldID w = dWorldCreate();
    dWorldSetGravity(w, 0, 0, -9.81);
    dSpaceID sp = dSimpleSpaceCreate(0);
    dBodyID b = dBodyCreate(w);
    const double r = 0.5, rho_b = 400.0;
    dMass m;
    dMassSetSphereTotal(&m, rho_b * 4.0 / 3.0 * 3.14159265358979 * r * r * r, r);
    dBodySetMass(b, &m);
    dGeomID g = dCreateSphere(sp, r);
    dGeomSetBody(g, b);
    ssFloaterDef fd;
    ssError e;
    SS_CHECK("sphere def from geom", ss_ode_floater_def_from_geom(g, &fd, &e) == SS_OK && fd.shape == SS_FLOATER_SPHERE);
    fd.grid[0] = fd.grid[1] = fd.grid[2] = 32;
    ssOdeFloater *f = ss_ode_floater_create(b, &fd, NULL, &e);
    if (f) {
        for (int i = 0; i < 40000; i++) {
            ss_ode_floater_prestep(f, 1e-3, &e);
            dWorldStep(w, 1e-3);
        }
        ssFloaterLoads Lo;
        ss_ode_floater_last(f, &Lo);
        printf("ode sphere rho 400: submerged fraction %.5f, analytic %.5f\n", Lo.fraction, rho_b / 1025.0);
        SS_CHECK_REL("sphere floats with fraction rho_b/rho_w (1 %)", rho_b / 1025.0, Lo.fraction, 0.01, 0);
        ss_ode_floater_destroy(f);
    }
    /* capsule with an offset, and a trimesh box */
    dGeomID c = dCreateCapsule(sp, 0.2, 1.0);
    dGeomSetBody(c, b);
    dGeomSetOffsetPosition(c, 0.1, 0.2, 0.3);
    SS_CHECK("capsule def from geom", ss_ode_floater_def_from_geom(c, &fd, &e) == SS_OK &&
                                          fd.shape == SS_FLOATER_CAPSULE && fd.axis == 2 &&
                                          fabs(fd.length - 1.0) < 1e-15 && fabs(fd.position[1] - 0.2) < 1e-15);
    const double *V;
    const int *Ti;
    engine_test_box_mesh(&V, &Ti);
    static dTriIndex T[3 * ENGINE_TEST_BOX_TRIANGLES]; /* ODE keeps pointers to both arrays */
    for (int i = 0; i < 3 * ENGINE_TEST_BOX_TRIANGLES; i++) T[i] = (dTriIndex)Ti[i];
    dTriMeshDataID td = dGeomTriMeshDataCreate();
    dGeomTriMeshDataBuildDouble(td, V, 3 * sizeof(double), ENGINE_TEST_BOX_VERTICES, T, 3 * ENGINE_TEST_BOX_TRIANGLES,
                                3 * sizeof(dTriIndex));
    dGeomID tm = dCreateTriMesh(sp, td, NULL, NULL, NULL);
    dGeomSetBody(tm, b);
    ssStatus st = ss_ode_floater_def_from_geom(tm, &fd, &e);
    SS_CHECK("trimesh def from geom", st == SS_OK && fd.shape == SS_FLOATER_MESH && fd.n_vertices == ENGINE_TEST_BOX_VERTICES);
    if (st == SS_OK) {
        engine_test_box_mesh_floater(&fd);
        ss_ode_floater_def_free(&fd);
    }
    dGeomID pl = dCreatePlane(sp, 0, 0, 1, 0);
    SS_CHECK("plane refused", ss_ode_floater_def_from_geom(pl, &fd, &e) != SS_OK);
    dGeomDestroy(tm);
    dGeomTriMeshDataDestroy(td);
    dSpaceDestroy(sp);
    dWorldDestroy(w);
}

int main(void)
{
    dInitODE2(0);
    test_floe();
    test_sphere_and_geoms();
    dCloseODE();
    return ss_test_finish("ode_floater");
}
