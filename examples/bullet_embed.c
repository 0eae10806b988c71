/* Embedding a subsim submarine in a Bullet world, from C.
 *
 * Bullet is C++; subsim's adapter is one C++ file behind a C header (subsim/bullet.h), and a
 * tiny helper builds a btDiscreteDynamicsWorld for C programs (your own C++ code can pass its
 * own world instead: ss_bullet_sub_create takes the btDiscreteDynamicsWorld* as a void*).
 * subsim hooks Bullet's internal pre-tick callback (through a dispatcher: your own pre-tick
 * callback still runs, ss_bullet_set_user_pretick) and, in every internal substep, pushes the
 * submarine's mass, inertia (principal frame + compound shape) and centre of mass and applies
 * the hydrostatic, hydrodynamic and propeller loads.
 * Build against an installed subsim (README: "Use subsim in your own program"), a C compiler is
 * enough:  cc -std=c11 bullet_embed.c -o bullet_embed $(pkg-config --cflags --libs subsim-bullet)
 * Run: ./bullet_embed [seconds]   (default 20)
 */
#include <stdio.h>
#include <stdlib.h>

#include "subsim/sim.h"
#include "subsim/bullet.h"

int main(int argc, char **argv)
{
    double seconds = argc > 1 ? atof(argv[1]) : 20.0;
    const double dt = 1.0 / 240.0;      /* a typical game-engine frame */
    const double fixed_dt = 1e-3;       /* Bullet's internal substep */
    ssError err = {0};

    /* 1. Your world: z up, gravity on for your own bodies, a seabed 40 m down, three crates. */
    const double gravity[3] = {0.0, 0.0, -9.81};
    ssBulletWorld *w = ss_bullet_world_create(gravity, &err);
    if (!w) {
        fprintf(stderr, "world: %s\n", err.message);
        return 1;
    }
    const double up[3] = {0.0, 0.0, 1.0};
    ss_bullet_world_add_static_plane(w, up, -40.0, NULL, &err);
    int crates[3];
    for (int i = 0; i < 3; i++) {
        const double half[3] = {0.25, 0.25, 0.25}, pos[3] = {5.0 + 2.0 * i, 3.0, -38.0};
        ss_bullet_world_add_box(w, half, 20.0, pos, &crates[i], &err);
    }

    /* 2. The submarine: the seed paper's BB2 emergency rise (or a scenario file loaded with
     *    subsim_io's ss_scenario_load_file). */
    ssScenario sc = ss_default_scenario();
    ssModel *model = ss_model_create(&sc, &err);
    if (!model) {
        fprintf(stderr, "model: %s\n", err.message);
        return 1;
    }
    ssBulletDef def = ss_default_bullet_def();          /* z up, sea at z = 0 */
    ssBulletSub *sub = ss_bullet_sub_create(ss_bullet_world_handle(w), model, &def, &err);
    if (!sub) {
        fprintf(stderr, "submarine: %s\n", err.message);
        return 1;
    }
    /* the sub API every engine has (state, time, loads, ...: subsim/adapter_core.h) */
    ssAdapterCore *core = ss_bullet_sub_core(sub);

    /* 3. Your loop: plain stepSimulation; subsim works inside every internal substep. */
    long frames = (long)(seconds / dt);
    for (long i = 0; i <= frames; i++) {
        if (i % 240 == 0) {
            double x[SS_MAX_STATE], rpy[3], crate[3];
            ss_adapter_core_state(core, x, NULL);
            ss_quat_to_euler(x + 3, rpy);
            ss_bullet_world_body_position(w, crates[0], crate, &err);
            printf("t = %5.1f s  depth %7.3f m  pitch %7.2f deg  speed %5.2f m/s  (crate 1 at z = %.2f m)\n",
                   ss_adapter_core_time(core), x[2], rpy[1] * 180.0 / 3.14159265358979, x[7], crate[2]);
        }
        ss_bullet_world_step(w, dt, 10, fixed_dt, NULL, &err);
        if (ss_bullet_sub_error(sub, &err) != SS_OK) {   /* errors inside a substep are kept */
            fprintf(stderr, "substep: %s\n", err.message);
            break;
        }
    }

    ss_bullet_sub_destroy(sub);
    ss_model_destroy(model);
    ss_bullet_world_destroy(w);
    return 0;
}
