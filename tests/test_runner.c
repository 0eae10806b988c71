/* The runner layer's API (subsim/runner.h, label "runner"): ss_runner_run in-process with an
 * observer, the loop's callbacks and counts, the stop flag, bad input, the bodies' poses a
 * viewer reads every frame, and copies of a scenario in one world (ssRunEngineOptions.copies) on
 * every backend of the table that has them, with their bad values. */
#include <math.h>
#include <signal.h>
#include <stdio.h>
#include <string.h>

#include "ss_test.h"
#include "ss_test_scenario.h"
#include "subsim/runner.h"

static const char *g_src = ".";

typedef struct Count {
    long begin, samples, steps, ends, last_step;
    int bodies_max, bodies_min;
    double hull_pose_err;   /* |pose of the hull - the state|, largest */
    long stop_after;        /* plain stop after this many steps (0: never) */
} Count;

static int on_begin(void *u, const ssRunFrame *f, ssError *err)
{
    (void)f;
    (void)err;
    ((Count *)u)->begin++;
    return 0;
}
static int on_sample(void *u, const ssRunFrame *f, ssError *err)
{
    (void)err;
    Count *c = u;
    c->samples++;
    return f->loads ? 0 : 1;
}
static int on_step(void *u, const ssRunFrame *f, ssError *err)
{
    (void)err;
    Count *c = u;
    c->steps++;
    c->last_step = f->step;
    ssBodyPose p[80];
    const int n = ss_run_engine_bodies(f->engine, p, 80);
    c->bodies_max = n > c->bodies_max ? n : c->bodies_max;
    c->bodies_min = c->bodies_min == 0 || n < c->bodies_min ? n : c->bodies_min;
    for (int i = 0; i < 3; i++) c->hull_pose_err = fmax(c->hull_pose_err, fabs(p[0].pos[i] - f->x[i]));
    return c->stop_after > 0 && c->steps >= c->stop_after;
}
static void on_end(void *u, const ssRunSummary *s)
{
    (void)s;
    ((Count *)u)->ends++;
}

static void test_ref(void)
{
    ssScenario sc;
    ssModel *m = ss_test_load_scenario(g_src, "bb2_emergency_rise.yaml", &sc);
    SS_CHECK("ref model", m != NULL);
    if (!m) return;
    ss_model_destroy(m);
    sc.run.duration = 2.0;
    sc.run.output_dt = 0.1;
    Count c;
    memset(&c, 0, sizeof c);
    const ssRunObserver obs = {&c, on_begin, on_sample, on_step, on_end};
    ssRunOptions o = ss_default_run_options();
    ssRunSummary sum;
    ssError err = {0};
    SS_CHECK_EQ_INT("ref run", SS_OK, ss_runner_run(&sc, &o, &obs, &sum, &err));
    const long n = (long)ceil(sc.run.duration / sc.run.dt - 1e-9);
    printf("runner ref: %ld steps (expected %ld), %ld samples, %ld step callbacks, bodies %d\n", sum.steps, n, c.samples,
           c.steps, c.bodies_max);
    SS_CHECK_EQ_INT("steps = duration / dt", (int)n, (int)sum.steps);
    SS_CHECK_EQ_INT("one on_step per step", (int)n, (int)c.steps);
    SS_CHECK_EQ_INT("the frame's step count", (int)n, (int)c.last_step);
    SS_CHECK_EQ_INT("samples every output_dt and the last", (int)(2.0 / 0.1) + 1, (int)c.samples);
    SS_CHECK_EQ_INT("one begin, one end", 2, (int)(c.begin + c.ends));
    SS_CHECK_EQ_INT("ref: the hull is the only body", 1, c.bodies_max);
    SS_CHECK_NEAR("the hull pose is the state's", 0.0, c.hull_pose_err, 0.0);
    /* a plain stop from the observer */
    memset(&c, 0, sizeof c);
    c.stop_after = 10;
    SS_CHECK_EQ_INT("observer stop: not an error", SS_OK, ss_runner_run(&sc, &o, &obs, &sum, &err));
    SS_CHECK_EQ_INT("observer stop after 10 steps", 10, (int)sum.steps);
    /* the caller's stop flag */
    volatile sig_atomic_t stop = 1;
    o.stop = &stop;
    SS_CHECK_EQ_INT("stop flag: interrupted", SS_ERR_INTERRUPTED, ss_runner_run(&sc, &o, NULL, &sum, &err));
    SS_CHECK("interrupted flagged", sum.interrupted == 1);
    o.stop = NULL;
    /* bad input */
    o.engine = "warp";
    SS_CHECK_EQ_INT("unknown engine", SS_ERR_INVALID, ss_runner_run(&sc, &o, NULL, &sum, &err));
    printf("unknown engine: %s\n", err.message);
    o.engine = "ref";
    o.integrator = "quickstep";
    SS_CHECK_EQ_INT("an integrator of another engine", SS_ERR_INVALID, ss_runner_run(&sc, &o, NULL, &sum, &err));
    SS_CHECK_EQ_INT("exit code of bad input", 2, ss_run_exit_code(SS_ERR_INVALID));
    SS_CHECK_EQ_INT("exit code of an interrupt", 130, ss_run_exit_code(SS_ERR_INTERRUPTED));
}

/* a scene: every body's pose every frame (a viewer's view) */
static void test_bodies(const char *engine)
{
    if (!ss_run_backend(engine)) return;
    ssScenario sc;
    ssModel *m = ss_test_load_scenario(g_src, "ice_floes.yaml", &sc);
    SS_CHECK("floes model", m != NULL);
    if (!m) return;
    ss_model_destroy(m);
    sc.run.duration = 0.2;
    Count c;
    memset(&c, 0, sizeof c);
    const ssRunObserver obs = {&c, NULL, NULL, on_step, NULL};
    ssRunOptions o = ss_default_run_options();
    o.engine = engine;
    ssRunSummary sum;
    ssError err = {0};
    SS_CHECK_EQ_INT("floes run", SS_OK, ss_runner_run(&sc, &o, &obs, &sum, &err));
    const int expect = 1 + sc.scene.floes.count + (sc.scene.buoy.enabled ? 1 : 0);
    printf("runner %s ice_floes: %d bodies per frame (expected %d: hull + %d floes), hull pose vs state %.3g m\n", engine,
           c.bodies_max, expect, sc.scene.floes.count, c.hull_pose_err);
    SS_CHECK_EQ_INT("every body every frame", expect, c.bodies_max);
    SS_CHECK_EQ_INT("the same bodies in every frame", c.bodies_max, c.bodies_min);
    SS_CHECK_NEAR("the hull pose is the state's", 0.0, c.hull_pose_err, 0.0);
    SS_CHECK("scene statistics in the summary", sum.has_scene && sum.scene.n_floes == sc.scene.floes.count);
}

/* copies (ssRunEngineOptions.copies): two boats 1 km apart in ONE world move exactly as each
 * alone (the second alone: the scenario started 1 km east), bit for bit, over the same steps;
 * the boats never meet. Quick scale: 500 steps instead of 3000. */
#define COPY_STEPS 3000
static double g_copy_traj[2][COPY_STEPS][13]; /* alone at 0, alone 1 km east */
static double g_copy_both[2][COPY_STEPS][13]; /* copy 0, copy 1 */

/* n steps of 1 ms of sc on engine b with o; the first `copies` copies' states into traj */
static int run_copies(const ssRunBackend *b, const ssScenario *sc, const ssRunEngineOptions *o, long n,
                      double (*traj)[COPY_STEPS][13])
{
    ssError err = {0};
    ssModel *m = ss_model_create(sc, &err);
    ssRunEngine *e = m ? ss_run_engine_create(b, m, o, &err) : NULL;
    int rc = e ? 0 : 1;
    for (long i = 0; i < n && !rc; i++) {
        rc = ss_run_engine_step(e, 1e-3, &err) != SS_OK;
        for (int k = 0; k < o->copies && !rc; k++) memcpy(traj[k][i], ss_run_engine_copy_state(e, k), sizeof traj[k][i]);
    }
    if (rc) fprintf(stderr, "copies %s: %s\n", ss_run_backend_name(b), err.message);
    ss_run_engine_destroy(e);
    ss_model_destroy(m);
    return rc;
}

static void test_copies(const char *engine)
{
    const ssRunBackend *b = ss_run_backend(engine);
    if (!b) return;
    const long n = ss_test_quick() ? 500 : COPY_STEPS;
    ssScenario sc = ss_default_scenario();
    ssRunEngineOptions one = ss_default_run_engine_options(), two = one;
    two.copies = 2;
    two.copy_spacing[1] = 1000.0; /* one row: copy 1 1 km east */
    int rc = run_copies(b, &sc, &one, n, &g_copy_traj[0]);
    sc.init.position[1] += 1000.0;
    rc |= run_copies(b, &sc, &one, n, &g_copy_traj[1]);
    sc.init.position[1] -= 1000.0;
    rc |= run_copies(b, &sc, &two, n, g_copy_both);
    SS_CHECK("copies runs", rc == 0);
    long diff[2] = {0, 0};
    for (int k = 0; k < 2; k++)
        for (long i = 0; i < n; i++)
            for (int j = 0; j < 13; j++) diff[k] += memcmp(&g_copy_both[k][i][j], &g_copy_traj[k][i][j], sizeof(double)) != 0;
    printf("%s two copies 1 km apart, %ld steps: state entries differing from alone: copy 0 %ld, copy 1 %ld; final "
           "depth %.6f m\n", engine, n, diff[0], diff[1], g_copy_both[0][n - 1][2]);
    SS_CHECK_EQ_INT("copy 0 as alone, bit for bit", 0, (int)diff[0]);
    SS_CHECK_EQ_INT("copy 1 as alone 1 km east, bit for bit", 0, (int)diff[1]);
}

/* the copies' options: out of range, or more than one on an engine without copies */
static void test_copies_invalid(void)
{
    ssScenario sc = ss_default_scenario();
    ssError err = {0};
    ssModel *const m = ss_model_create(&sc, &err);
    if (!m) {
        SS_CHECK("default model", 0);
        return;
    }
    static const struct {
        const char *engine, *field;
        int copies, per_row;
        double spacing;
    } ROWS[] = {{"ode", "copies", 0, 0, 25.0},           {"bullet", "copies", 65, 0, 25.0},
                {"ref", "copies", 2, 0, 25.0},           {"ode", "copies_per_row", 2, -1, 25.0},
                {"bullet", "copy_spacing", 2, 0, NAN}};
    for (size_t i = 0; i < sizeof ROWS / sizeof ROWS[0]; i++) {
        const ssRunBackend *b = ss_run_backend(ROWS[i].engine);
        if (!b) continue;
        ssRunEngineOptions o = ss_default_run_engine_options();
        o.copies = ROWS[i].copies;
        o.copies_per_row = ROWS[i].per_row;
        o.copy_spacing[0] = ROWS[i].spacing;
        memset(&err, 0, sizeof err);
        ssRunEngine *e = ss_run_engine_create(b, m, &o, &err);
        printf("copies %d, per row %d, spacing %g on %s: %s\n", o.copies, o.copies_per_row, o.copy_spacing[0],
               ROWS[i].engine, e ? "accepted" : err.message);
        SS_CHECK("bad copies refused", e == NULL && err.status == SS_ERR_INVALID);
        SS_CHECK("the error names the field", !strcmp(err.field, ROWS[i].field));
        ss_run_engine_destroy(e);
    }
    ssRunEngine *e = ss_run_engine_create(ss_run_backend("ref"), m, NULL, &err);
    SS_CHECK_EQ_INT("one copy by default", 1, ss_run_engine_copies(e));
    SS_CHECK("copy 1 of one: NULL", e && ss_run_engine_copy_state(e, 1) == NULL && ss_run_engine_copy_state(e, -1) == NULL);
    SS_CHECK("copy 0 is the state", e && ss_run_engine_copy_state(e, 0) == ss_run_engine_state(e));
    ssRunPhaseTimes ph;
    SS_CHECK_EQ_INT("phases not timed by default", -1, ss_run_engine_phase_times(e, &ph));
    ss_run_engine_destroy(e);
    ss_model_destroy(m);
}

int main(int argc, char **argv)
{
    if (argc > 1) g_src = argv[1];
    test_ref();
    test_bodies("ode");
    test_bodies("bullet");
    test_copies("ode");
    test_copies("bullet");
    test_copies_invalid();
    return ss_test_finish("runner");
}
