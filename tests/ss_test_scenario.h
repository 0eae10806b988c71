/* Test helper: a shipped scenario file and its model (needs subsim::io). */
#ifndef SS_TEST_SCENARIO_H
#define SS_TEST_SCENARIO_H

#include <stdio.h>
#include <string.h>

#include "subsim/sim.h"
#include "subsim_io/scenario_io.h"

/* Loads DIR/scenarios/FILE into *sc and builds its model; NULL (the reason printed) on failure. */
static inline ssModel *ss_test_load_scenario(const char *dir, const char *file, ssScenario *sc)
{
    char path[1024];
    snprintf(path, sizeof path, "%s/scenarios/%s", dir, file);
    ssIoError ie;
    memset(&ie, 0, sizeof ie);
    if (ss_scenario_load_file(path, NULL, 0, sc, &ie) != SS_OK) {
        fprintf(stderr, "cannot load %s: %s\n", path, ie.message);
        return NULL;
    }
    ssError err = {0};
    ssModel *m = ss_model_create(sc, &err);
    if (!m) fprintf(stderr, "model %s: %s\n", file, err.message);
    return m;
}

#endif
