/* Consumer of an installed subsim (the ODE adapter): the consumer's own ODE world and space,
 * the default scenario's submarine in it, a few steps, printing the depth. Plain C11. */
#include <math.h>
#include <stdio.h>

#include <ode/ode.h>

#include "subsim/sim.h"
#include "subsim/ode.h"

int main(void)
{
    const double dt = 1e-3;
    dInitODE2(0);
    dWorldID world = dWorldCreate();
    dSpaceID space = dSimpleSpaceCreate(0);
    dWorldSetGravity(world, 0, 0, -9.81);   /* for the consumer's own bodies; not the hull's */

    ssScenario sc = ss_default_scenario();
    ssError err;
    int ok = 1;
    ssModel *model = ss_model_create(&sc, &err);
    ssOdeSub *sub = model ? ss_ode_sub_create(world, space, model, NULL, &err) : NULL;
    if (!sub) {
        fprintf(stderr, "consumer_ode: %s\n", err.message);
        ok = 0;
    }
    double x[SS_MAX_STATE];
    double z0 = 0.0;
    if (ok && ss_adapter_core_state(ss_ode_sub_core(sub), x, &err) == SS_OK) z0 = x[2];
    for (int i = 1; i <= 200 && ok; i++) {
        if (ss_ode_sub_prestep(sub, dt, &err) != SS_OK) {
            fprintf(stderr, "consumer_ode: prestep %d: %s\n", i, err.message);
            ok = 0;
            break;
        }
        dWorldStep(world, dt);
        if (ss_adapter_core_state(ss_ode_sub_core(sub), x, &err) != SS_OK) {
            fprintf(stderr, "consumer_ode: state %d: %s\n", i, err.message);
            ok = 0;
        } else if (i % 50 == 0) {
            printf("t = %.3f s  depth = %.6f m\n", ss_adapter_core_time(ss_ode_sub_core(sub)), x[2]);
        }
    }
    if (ok && !(isfinite(x[2]) && fabs(x[2] - z0) < 0.1)) {
        fprintf(stderr, "consumer_ode: depth %g m after 0.2 s (start %g m)\n", x[2], z0);
        ok = 0;
    }
    printf("consumer_ode: %s\n", ok ? "ok" : "FAILED");
    ss_ode_sub_destroy(sub);
    ss_model_destroy(model);
    dSpaceDestroy(space);
    dWorldDestroy(world);
    dCloseODE();
    return ok ? 0 : 1;
}
