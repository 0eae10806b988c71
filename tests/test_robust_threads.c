/* Issue 7, library hygiene: no global mutable state. Two independent simulations (the default
 * scenario and a variant) run concurrently in two threads must give bit-identical state
 * histories to running each alone: the final states compare equal with memcmp and a hash of
 * every step's state (FNV-1a over the bytes of the time and state) matches. */
#define _POSIX_C_SOURCE 200809L
#include <pthread.h>
#include <stdint.h>
#include <stdio.h>
#include <string.h>

#include "ss_test.h"
#include "subsim/sim.h"

typedef struct Job {
    ssScenario sc;
    long steps;
    const ssModel *shared; /* non-NULL: use this model (shared between threads) instead */
    /* results */
    int ok;
    uint64_t hash;
    double t_final;
    double x_final[SS_MAX_STATE];
    int n;
    char msg[512];
} Job;

static uint64_t fnv1a(uint64_t h, const void *p, size_t n)
{
    const unsigned char *b = p;
    for (size_t i = 0; i < n; i++) {
        h ^= b[i];
        h *= 1099511628211ull;
    }
    return h;
}

static void *run_job(void *arg)
{
    Job *j = arg;
    ssError err = {0};
    j->ok = 0;
    j->hash = 1469598103934665603ull;
    ssModel *own = j->shared ? NULL : ss_model_create(&j->sc, &err);
    const ssModel *m = j->shared ? j->shared : own;
    if (!m) {
        snprintf(j->msg, sizeof j->msg, "ss_model_create: %s", err.message);
        return NULL;
    }
    ssSim *s = ss_sim_create(m, &err);
    if (!s) {
        snprintf(j->msg, sizeof j->msg, "ss_sim_create: %s", err.message);
        ss_model_destroy(own);
        return NULL;
    }
    j->n = ss_model_state_size(m);
    for (long i = 0; i < j->steps; i++) {
        if (ss_sim_step(s, j->sc.run.dt, &err) != SS_OK) {
            snprintf(j->msg, sizeof j->msg, "ss_sim_step %ld: %s", i, err.message);
            goto out;
        }
        double t = ss_sim_time(s);
        j->hash = fnv1a(j->hash, &t, sizeof t);
        j->hash = fnv1a(j->hash, ss_sim_state(s), (size_t)j->n * sizeof(double));
    }
    /* the loads at the end too (they use the per-sim tank caches) */
    ssLoads L;
    if (ss_sim_loads(s, &L, &err) != SS_OK) {
        snprintf(j->msg, sizeof j->msg, "ss_sim_loads: %s", err.message);
        goto out;
    }
    j->hash = fnv1a(j->hash, L.tau_ext, sizeof L.tau_ext);
    j->hash = fnv1a(j->hash, &L.mass.mass, sizeof L.mass.mass);
    j->t_final = ss_sim_time(s);
    memset(j->x_final, 0, sizeof j->x_final);
    memcpy(j->x_final, ss_sim_state(s), (size_t)j->n * sizeof(double));
    j->ok = 1;
out:
    ss_sim_destroy(s);
    ss_model_destroy(own);
    return NULL;
}

static void compare(const char *what, const Job *alone, const Job *conc)
{
    char w[256];
    snprintf(w, sizeof w, "%s: ran alone", what);
    SS_CHECK(w, alone->ok);
    if (!alone->ok) fprintf(stderr, "  %s\n", alone->msg);
    snprintf(w, sizeof w, "%s: ran concurrently", what);
    SS_CHECK(w, conc->ok);
    if (!conc->ok) fprintf(stderr, "  %s\n", conc->msg);
    if (!alone->ok || !conc->ok) return;
    snprintf(w, sizeof w, "%s: per-step state hash identical", what);
    SS_CHECK(w, alone->hash == conc->hash);
    snprintf(w, sizeof w, "%s: final state bit-identical (memcmp)", what);
    SS_CHECK(w, memcmp(alone->x_final, conc->x_final, sizeof alone->x_final) == 0);
    snprintf(w, sizeof w, "%s: final time bit-identical", what);
    SS_CHECK(w, memcmp(&alone->t_final, &conc->t_final, sizeof(double)) == 0);
    printf("%s: %ld steps, t = %.3f s, hash %016llx, depth %.6f m\n", what, alone->steps,
           alone->t_final, (unsigned long long)alone->hash, alone->x_final[2]);
}

static void run_pair(Job *a, Job *b)
{
    pthread_t ta, tb;
    int ea = pthread_create(&ta, NULL, run_job, a);
    int eb = pthread_create(&tb, NULL, run_job, b);
    SS_CHECK("pthread_create a", ea == 0);
    SS_CHECK("pthread_create b", eb == 0);
    if (ea == 0) pthread_join(ta, NULL);
    if (eb == 0) pthread_join(tb, NULL);
}

int main(int argc, char **argv)
{
    long steps = 9000; /* 9 s at the default 1 ms: through both blows */
    if ((argc > 1 && !strcmp(argv[1], "quick")) || ss_test_quick()) steps = 400; /* quick: under valgrind */

    static Job a_alone, b_alone, a_conc, b_conc, a2_conc;
    a_alone.sc = ss_default_scenario();
    a_alone.steps = steps;
    /* the variant: pitched and rolled, faster, the other integrator, an earlier blow */
    b_alone.sc = ss_default_scenario();
    b_alone.sc.init.rpy[0] = 0.2;
    b_alone.sc.init.rpy[1] = -0.1;
    b_alone.sc.init.nu[0] = 1.3;
    b_alone.sc.init.nu[5] = 0.05;
    b_alone.sc.run.integrator = SS_INTEGRATOR_ADAPTIVE;
    b_alone.sc.run.rtol = 1e-7;
    b_alone.sc.run.atol = 1e-10;
    b_alone.sc.run.dt = 0.005;
    b_alone.steps = steps / 5;
    ssError err = {0};
    SS_CHECK("the variant validates", ss_scenario_validate(&b_alone.sc, &err) == SS_OK);

    run_job(&a_alone);
    run_job(&b_alone);

    a_conc.sc = a_alone.sc;
    a_conc.steps = a_alone.steps;
    b_conc.sc = b_alone.sc;
    b_conc.steps = b_alone.steps;
    run_pair(&a_conc, &b_conc);
    compare("default scenario (RK4)", &a_alone, &a_conc);
    compare("variant (adaptive)", &b_alone, &b_conc);
    SS_CHECK("the two scenarios really differ", a_alone.hash != b_alone.hash);

    /* the same scenario twice at once (both threads walk the same code paths at once) */
    a2_conc = a_conc;
    a_conc.ok = a2_conc.ok = 0;
    run_pair(&a_conc, &a2_conc);
    compare("default scenario, thread 1 of 2 identical", &a_alone, &a_conc);
    compare("default scenario, thread 2 of 2 identical", &a_alone, &a2_conc);

    /* one model (documented as immutable and shareable) driving two simulations at once */
    ssModel *shared = ss_model_create(&a_alone.sc, &err);
    SS_CHECK("shared model", shared != NULL);
    if (shared) {
        static Job s1, s2;
        s1.sc = s2.sc = a_alone.sc;
        s1.steps = s2.steps = a_alone.steps;
        s1.shared = s2.shared = shared;
        run_pair(&s1, &s2);
        compare("one shared model, simulation 1 of 2", &a_alone, &s1);
        compare("one shared model, simulation 2 of 2", &a_alone, &s2);
        ss_model_destroy(shared);
    }

    return ss_test_finish("robust_threads");
}
