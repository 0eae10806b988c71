/* Embedding a subsim submarine in your own ODE world.
 *
 * The world, the space, the gravity, the other bodies and the collision callback are all yours;
 * subsim adds one rigid body (the submarine) and, before every dWorldStep, pushes its mass,
 * inertia tensor and centre of mass (the ballast water moves and drains) and applies the
 * hydrostatic, hydrodynamic and propeller loads. Build: see examples/CMakeLists.txt, or, against
 * an installed subsim (README: "Use subsim in your own program"),
 *   cc -std=c11 ode_embed.c -o ode_embed $(pkg-config --cflags --libs subsim-ode)
 * Run: ./ode_embed [seconds]   (default 20)
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>

#include <ode/ode.h>

#include "subsim/sim.h"
#include "subsim/ode.h"

#define MAX_CONTACTS 8

typedef struct Scene {
    dWorldID world;
    dJointGroupID contacts;
} Scene;

/* Your own collision callback: plain ODE contacts between any two geoms that touch. */
static void near_callback(void *data, dGeomID a, dGeomID b)
{
    const Scene *scene = data;
    dBodyID ba = dGeomGetBody(a), bb = dGeomGetBody(b);
    if (ba && bb && dAreConnected(ba, bb)) return;
    dContact c[MAX_CONTACTS];
    int n = dCollide(a, b, MAX_CONTACTS, &c[0].geom, sizeof(dContact));
    for (int i = 0; i < n; i++) {
        c[i].surface.mode = dContactSoftERP | dContactSoftCFM;
        c[i].surface.mu = 0.5;
        c[i].surface.soft_erp = 0.2;
        c[i].surface.soft_cfm = 1e-7;   /* stiff enough for a 570 kg hull (docs/physics-model.md §9) */
        dJointAttach(dJointCreateContact(scene->world, scene->contacts, &c[i]), ba, bb);
    }
}

int main(int argc, char **argv)
{
    double seconds = argc > 1 ? atof(argv[1]) : 20.0;
    const double dt = 1e-3;

    /* 1. Your world: z up, gravity on for your own bodies, a seabed 40 m down. */
    dInitODE2(0);
    dWorldID world = dWorldCreate();
    dSpaceID space = dHashSpaceCreate(0);
    dJointGroupID contacts = dJointGroupCreate(0);
    dWorldSetGravity(world, 0, 0, -9.81);
    dCreatePlane(space, 0, 0, 1, -40.0);                 /* seabed: z = -40 m */
    for (int i = 0; i < 3; i++) {                         /* a few crates of your own */
        dBodyID crate = dBodyCreate(world);
        dMass m;
        dMassSetBoxTotal(&m, 20.0, 0.5, 0.5, 0.5);
        dBodySetMass(crate, &m);
        dBodySetPosition(crate, 5.0 + 2.0 * i, 3.0, -38.0);
        dGeomSetBody(dCreateBox(space, 0.5, 0.5, 0.5), crate);
    }

    /* 2. The submarine: the paper's BB2 emergency rise (any ssScenario works, e.g. one loaded
     *    from a YAML file with subsim_io's ss_scenario_load_file). */
    ssScenario sc = ss_default_scenario();
    ssError err = {0};
    ssModel *model = ss_model_create(&sc, &err);
    if (!model) {
        fprintf(stderr, "model: %s\n", err.message);
        return 1;
    }
    ssOdeDef def = ss_default_ode_def();                 /* z up, sea at z = 0 */
    ssOdeSub *sub = ss_ode_sub_create(world, space, model, &def, &err);
    if (!sub) {
        fprintf(stderr, "submarine: %s\n", err.message);
        return 1;
    }
    /* the sub API every engine has (state, time, loads, ...: subsim/adapter_core.h) */
    ssAdapterCore *core = ss_ode_sub_core(sub);

    /* 3. Your loop: subsim's prestep, then your collisions, then dWorldStep. */
    Scene scene = {world, contacts};
    long steps = (long)(seconds / dt);
    for (long i = 0; i <= steps; i++) {
        if (i % 1000 == 0) {
            double x[SS_MAX_STATE], rpy[3];
            ss_adapter_core_state(core, x, NULL);
            ss_quat_to_euler(x + 3, rpy);
            printf("t = %5.1f s  depth %7.3f m  pitch %7.2f deg  speed %5.2f m/s\n", ss_adapter_core_time(core), x[2],
                   rpy[1] * 180.0 / 3.14159265358979, x[7]);
        }
        if (ss_ode_sub_prestep(sub, dt, &err) != SS_OK) {   /* loads + mass properties */
            fprintf(stderr, "prestep: %s\n", err.message);
            break;
        }
        dSpaceCollide(space, &scene, near_callback);
        dWorldStep(world, dt);
        dJointGroupEmpty(contacts);
    }

    ss_ode_sub_destroy(sub);
    ss_model_destroy(model);
    dJointGroupDestroy(contacts);
    dSpaceDestroy(space);
    dWorldDestroy(world);
    dCloseODE();
    return 0;
}
