/* Consumer of an installed subsim (common + io): the default scenario's model, overridden by a
 * scenario text through the loader, and a few RK4 steps of the reference simulator, printing
 * the depth. Plain C11; exit 0 when everything ran and the numbers are sane. */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "subsim/sim.h"
#include "subsim_io/scenario_io.h"

static const char scenario_text[] =
    "format: subsim-scenario/1\n"
    "name: consumer_common\n"
    "run:\n"
    "  dt_s: 0.001\n";

int main(void)
{
    ssScenario sc;
    ssIoError ioerr;
    if (ss_scenario_load_string(scenario_text, strlen(scenario_text), "consumer.yaml", NULL, 0,
                                &sc, &ioerr) != SS_OK) {
        fprintf(stderr, "consumer_common: %s\n", ioerr.message);
        return 1;
    }
    ssError err;
    ssModel *model = ss_model_create(&sc, &err);
    if (!model) {
        fprintf(stderr, "consumer_common: %s\n", err.message);
        return 1;
    }
    ssSim *sim = ss_sim_create(model, &err);
    if (!sim) {
        fprintf(stderr, "consumer_common: %s\n", err.message);
        ss_model_destroy(model);
        return 1;
    }
    int ok = 1;
    const double z0 = ss_sim_state(sim)[2];
    for (int i = 1; i <= 200 && ok; i++) {
        if (ss_sim_step(sim, sc.run.dt, &err) != SS_OK) {
            fprintf(stderr, "consumer_common: step %d: %s\n", i, err.message);
            ok = 0;
        } else if (i % 50 == 0) {
            printf("t = %.3f s  depth = %.6f m\n", ss_sim_time(sim), ss_sim_state(sim)[2]);
        }
    }
    const double z = ss_sim_state(sim)[2];
    if (ok && !(isfinite(z) && fabs(z - z0) < 0.1)) {
        fprintf(stderr, "consumer_common: depth %g m after 0.2 s (start %g m)\n", z, z0);
        ok = 0;
    }
    printf("consumer_common (%s, subsim %d.%d.%d): %s\n", sc.name, SUBSIM_VERSION_MAJOR,
           SUBSIM_VERSION_MINOR, SUBSIM_VERSION_PATCH, ok ? "ok" : "FAILED");
    ss_sim_destroy(sim);
    ss_model_destroy(model);
    return ok ? 0 : 1;
}
