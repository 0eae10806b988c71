/* The contact scenarios of issues 4 and 5 (ice and seabed), one test for every engine runner:
 * each engine's test supplies its runner through a ContactEngine table and calls
 * contact_tests_main (tests/engine_contact.c). */
#ifndef SUBSIM_TEST_ENGINE_CONTACT_H
#define SUBSIM_TEST_ENGINE_CONTACT_H

#include "subsim/sim.h"

typedef struct ContactEngine {
    const char *name;   /* "ode", "bullet": the suite is named <name>_contact */
    void *(*create)(const ssModel *model, ssError *err);
    void (*destroy)(void *runner);
    ssStatus (*step)(void *runner, double dt, ssError *err);
    double (*time)(const void *runner);
    const double *(*state)(const void *runner);
    ssStatus (*loads)(void *runner, ssLoads *out, ssError *err);
    /* ssContactStats so far: 1 if contacts occurred, 0 if none, -1 on error */
    int (*contacts)(void *runner, ssContactStats *out, ssError *err);
    /* after the last step: total normal contact force (N), penetration (m), contact points */
    void (*contact_now)(const void *runner, double *force_n, double *penetration_m, int *n_points);
    /* optional (NULL): the penetration by the libccd ruler and by the geometry (deepest shape
     * vertex), at the last step and their maxima, m (ruler values -1 when not built with it) */
    void (*penetration_check)(const void *runner, double *ruler_now, double *geom_now,
                              double *ruler_max, double *geom_max);
    /* 1: the contact impulse acts in the step whose collision pass finds it (Bullet), so the
     * impact speed is that of the step before; 0: the step into contact (ODE) */
    int impact_from_previous_step;
} ContactEngine;

/* Runs "ice" and "seabed" (argv[1] selects one); returns the exit code. */
int contact_tests_main(const ContactEngine *e, int argc, char **argv);

#endif
