/* Consumer of an installed subsim (the Bullet adapter) in plain C11: the C helper world, the
 * default scenario's submarine in it, a few steps, printing the depth. */
#include <math.h>
#include <stdio.h>

#include "subsim/sim.h"
#include "subsim/bullet.h"

int main(void)
{
#ifndef BT_USE_DOUBLE_PRECISION
    fprintf(stderr, "consumer_bullet: BT_USE_DOUBLE_PRECISION did not reach the consumer\n");
    return 1;
#else
    const double dt = 1e-3;
    const double gravity[3] = {0.0, 0.0, -9.81};
    ssError err;
    int ok = 1;
    ssScenario sc = ss_default_scenario();
    ssBulletWorld *bw = ss_bullet_world_create(gravity, &err);
    ssModel *model = bw ? ss_model_create(&sc, &err) : NULL;
    ssBulletSub *sub = model ? ss_bullet_sub_create(ss_bullet_world_handle(bw), model, NULL, &err)
                             : NULL;
    if (!sub) {
        fprintf(stderr, "consumer_bullet: %s\n", err.message);
        ok = 0;
    }
    double x[SS_MAX_STATE];
    double z0 = 0.0;
    if (ok && ss_adapter_core_state(ss_bullet_sub_core(sub), x, &err) == SS_OK) z0 = x[2];
    for (int i = 1; i <= 200 && ok; i++) {
        ss_bullet_world_step(bw, dt, 1, dt, NULL, &err);
        if (ss_bullet_sub_error(sub, &err) != SS_OK || ss_adapter_core_state(ss_bullet_sub_core(sub), x, &err) != SS_OK) {
            fprintf(stderr, "consumer_bullet: step %d: %s\n", i, err.message);
            ok = 0;
        } else if (i % 50 == 0) {
            printf("t = %.3f s  depth = %.6f m\n", ss_adapter_core_time(ss_bullet_sub_core(sub)), x[2]);
        }
    }
    if (ok && !(isfinite(x[2]) && fabs(x[2] - z0) < 0.1)) {
        fprintf(stderr, "consumer_bullet: depth %g m after 0.2 s (start %g m)\n", x[2], z0);
        ok = 0;
    }
    printf("consumer_bullet: %s\n", ok ? "ok" : "FAILED");
    ss_bullet_sub_destroy(sub);
    ss_model_destroy(model);
    ss_bullet_world_destroy(bw);
    return ok ? 0 : 1;
#endif
}
