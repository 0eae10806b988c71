/* The reference backend of the runner layer (backend.h): sim.h's own integrator (RK4 or adaptive
 * Dormand-Prince, the scenario's run.integrator), no world, no contact. */
#include "backend.h"

static void *create(const ssModel *m, const ssRunEngineOptions *o, ssError *err)
{
    (void)o;
    return ss_sim_create(m, err);
}
static void destroy(void *s) { ss_sim_destroy(s); }
static ssStatus step(void *s, double dt, ssError *err) { return ss_sim_step(s, dt, err); }
static double time_of(const void *s) { return ss_sim_time(s); }
static const double *state_of(const void *s) { return ss_sim_state(s); }
static ssStatus loads(void *s, ssLoads *out, ssError *err) { return ss_sim_loads(s, out, err); }
static void counters(const void *s, long *accepted, long *rejected) { ss_sim_counters(s, accepted, rejected); }

const ssRunBackend ss_run_backend_ref = {"ref", 0, create, destroy, step, time_of, state_of, loads,
                                         NULL, NULL, NULL, NULL, NULL, counters, NULL, NULL, NULL};
