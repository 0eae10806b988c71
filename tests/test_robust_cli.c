/* Issue 7 through the CLI: determinism, output safety, numerics and extreme cases.
 * argv[1] is the subsim binary, argv[2] the project source dir (scenarios/).
 *  (a) the same run twice gives bit-identical trajectory.csv and tanks.csv (FNV-1a hash);
 *  (b) SIGINT / SIGTERM during a long run: exit 130, no DIR, DIR.partial-PID with a non-empty
 *      trajectory.csv; an existing complete results directory is left byte for byte unchanged by
 *      a later bad-input run (exit 2) and by a later interrupted run into it;
 *  (c) a step too long for the boat is refused up front (exit 2); a run the guard stops during
 *      the run exits 1 naming the time, and its trajectory.csv is all finite and ends at the
 *      last good state; SIGINT / SIGTERM during a long model build exit 130 at once;
 *  (d) extreme cases run finite (exit 0, "finite": true, every CSV value finite). */
#define _XOPEN_SOURCE 700 /* realpath */
#include <errno.h>
#include <fcntl.h>
#include <jansson.h>
#include <math.h>
#include <signal.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <sys/types.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

#include "ss_test.h"
#include "ss_test_proc.h"

static const char *bin;
static char scen[4096];    /* scenarios/bb2_emergency_rise.yaml */
static char scen_dir[4096]; /* scenarios/ */
static char tmpdir[4096];  /* our scratch directory */
static char outbuf[65536]; /* stdout + stderr of the last run */

#define MAXARG 40

static void sleep_s(double s)
{
    struct timespec ts = {(time_t)s, (long)((s - (double)(time_t)s) * 1e9)};
    while (nanosleep(&ts, &ts) != 0 && errno == EINTR) {
    }
}

/* tmpdir/out.txt: where a run's stdout and stderr go */
static void out_path(char *p, size_t n) { snprintf(p, n, "%s/out.txt", tmpdir); }

/* Starts `subsim ARGS...` (NULL-terminated) in tmpdir with stdout+stderr to tmpdir/out.txt. */
static pid_t start(const char *const *args)
{
    const char *argv[MAXARG + 2];
    ss_test_argv(bin, args, argv, MAXARG + 2);
    char p[4200];
    out_path(p, sizeof p);
    return ss_test_spawn(argv, tmpdir, p, 0);
}

/* Waits for pid; returns the exit code (1000 + signal when killed: never mistaken for the exit
 * code 130 of a handled SIGINT), reads out.txt into outbuf. */
static int finish(pid_t pid)
{
    char p[4200];
    out_path(p, sizeof p);
    return ss_test_wait(pid, p, outbuf, sizeof outbuf);
}

static int run(const char *const *args) { return finish(start(args)); }

static void path_in(char *out, size_t n, const char *a, const char *b)
{
    if (b)
        snprintf(out, n, "%s/%s/%s", tmpdir, a, b);
    else
        snprintf(out, n, "%s/%s", tmpdir, a);
}

static int exists(const char *dir, const char *file)
{
    char p[8400];
    path_in(p, sizeof p, dir, file);
    struct stat st;
    return stat(p, &st) == 0;
}

/* Whole file (malloc'd, NUL-terminated) or NULL. */
static char *slurp(const char *dir, const char *file, size_t *len)
{
    char p[8400];
    path_in(p, sizeof p, dir, file);
    return ss_test_slurp(p, len);
}

static uint64_t fnv1a_file(const char *dir, const char *file, size_t *len)
{
    size_t n = 0;
    char *b = slurp(dir, file, &n);
    uint64_t h = 1469598103934665603ull;
    if (!b) return 0;
    for (size_t i = 0; i < n; i++) {
        h ^= (unsigned char)b[i];
        h *= 1099511628211ull;
    }
    free(b);
    if (len) *len = n;
    return h;
}

/* Checks that every value of every data row of a CSV is a finite number; returns the number of
 * data rows and the first column (time) of the last row. */
static long csv_all_finite(const char *what, const char *dir, const char *file, double *last_t)
{
    char *b = slurp(dir, file, NULL);
    char w[512];
    snprintf(w, sizeof w, "%s: %s/%s readable", what, dir, file);
    SS_CHECK(w, b != NULL);
    if (!b) return 0;
    long rows = 0, bad = 0;
    char *save = NULL;
    char *line = strtok_r(b, "\n", &save);
    if (line) line = strtok_r(NULL, "\n", &save); /* skip the header */
    for (; line; line = strtok_r(NULL, "\n", &save)) {
        rows++;
        int col = 0;
        char *fsave = NULL;
        for (char *fld = strtok_r(line, ",\r", &fsave); fld; fld = strtok_r(NULL, ",\r", &fsave), col++) {
            char *end;
            double v = strtod(fld, &end);
            if (end != fld && *end == '\0') {
                if (!isfinite(v) && bad++ < 3)
                    fprintf(stderr, "%s: %s row %ld column %d not finite: %s\n", what, file, rows, col, fld);
                if (col == 0 && last_t) *last_t = v;
            } else if (strpbrk(fld, "0123456789") == NULL && strstr(fld, "nan") == NULL &&
                       strstr(fld, "inf") == NULL && strstr(fld, "NAN") == NULL && strstr(fld, "INF") == NULL) {
                /* a label column (tank name) */
            } else if (col > 0 && strpbrk(fld, "+-.0123456789") == fld) {
                if (bad++ < 3) fprintf(stderr, "%s: %s row %ld column %d not a number: %s\n", what, file, rows, col, fld);
            }
        }
    }
    free(b);
    snprintf(w, sizeof w, "%s: every value of %s finite", what, file);
    SS_CHECK_EQ_INT(w, 0, bad);
    snprintf(w, sizeof w, "%s: %s has data rows", what, file);
    SS_CHECK(w, rows > 0);
    return rows;
}

static json_t *summary(const char *dir)
{
    char p[8400];
    path_in(p, sizeof p, dir, "summary.json");
    json_error_t e;
    return json_load_file(p, 0, &e);
}

/* ---- (a) determinism ---- */
static void test_determinism(void)
{
    const char *a1[] = {"run", scen, "--duration", "3", "--no-plots", "--quiet", "--out", "D1", NULL};
    const char *a2[] = {"run", scen, "--duration", "3", "--no-plots", "--quiet", "--out", "D2", NULL};
    SS_CHECK_EQ_INT("determinism: run 1 exit code", 0, run(a1));
    SS_CHECK_EQ_INT("determinism: run 2 exit code", 0, run(a2));
    size_t n1 = 0, n2 = 0;
    uint64_t h1 = fnv1a_file("D1", "trajectory.csv", &n1), h2 = fnv1a_file("D2", "trajectory.csv", &n2);
    SS_CHECK("determinism: trajectory.csv written", n1 > 1000);
    SS_CHECK("determinism: trajectory.csv bit-identical (FNV-1a)", h1 == h2 && n1 == n2);
    uint64_t k1 = fnv1a_file("D1", "tanks.csv", NULL), k2 = fnv1a_file("D2", "tanks.csv", NULL);
    SS_CHECK("determinism: tanks.csv bit-identical (FNV-1a)", k1 == k2 && k1 != 0);
    printf("determinism: trajectory.csv %zu bytes, FNV-1a %016llx / %016llx\n", n1, (unsigned long long)h1,
           (unsigned long long)h2);
    /* the adaptive integrator too */
    const char *b1[] = {"run", scen, "--duration", "2", "--integrator", "adaptive", "--no-plots", "--quiet", "--out", "A1", NULL};
    const char *b2[] = {"run", scen, "--duration", "2", "--integrator", "adaptive", "--no-plots", "--quiet", "--out", "A2", NULL};
    SS_CHECK_EQ_INT("determinism (adaptive): run 1", 0, run(b1));
    SS_CHECK_EQ_INT("determinism (adaptive): run 2", 0, run(b2));
    SS_CHECK("determinism (adaptive): trajectory.csv bit-identical",
             fnv1a_file("A1", "trajectory.csv", NULL) == fnv1a_file("A2", "trajectory.csv", NULL));
}

/* the engine adapters too, when built */
static void test_determinism_engines(void)
{
    const char *engines[] = {"ode", "bullet"};
    for (int e = 0; e < 2; e++) {
        char o1[32], o2[32], w[256];
        snprintf(o1, sizeof o1, "E%s1", engines[e]);
        snprintf(o2, sizeof o2, "E%s2", engines[e]);
        const char *a1[] = {"run", scen, "--engine", engines[e], "--duration", "2", "--no-plots", "--quiet", "--out", o1, NULL};
        const char *a2[] = {"run", scen, "--engine", engines[e], "--duration", "2", "--no-plots", "--quiet", "--out", o2, NULL};
        int rc = run(a1);
        if (rc == 2 && strstr(outbuf, "not available")) {
            printf("determinism --engine %s: skipped (not in this build)\n", engines[e]);
            continue;
        }
        snprintf(w, sizeof w, "determinism --engine %s: run 1 exit code", engines[e]);
        SS_CHECK_EQ_INT(w, 0, rc);
        snprintf(w, sizeof w, "determinism --engine %s: run 2 exit code", engines[e]);
        SS_CHECK_EQ_INT(w, 0, run(a2));
        size_t n1 = 0, n2 = 0;
        uint64_t h1 = fnv1a_file(o1, "trajectory.csv", &n1), h2 = fnv1a_file(o2, "trajectory.csv", &n2);
        snprintf(w, sizeof w, "determinism --engine %s: trajectory.csv bit-identical (FNV-1a)", engines[e]);
        SS_CHECK(w, n1 > 100 && n1 == n2 && h1 == h2);
        printf("determinism --engine %s: trajectory.csv %zu bytes, FNV-1a %016llx / %016llx\n", engines[e], n1,
               (unsigned long long)h1, (unsigned long long)h2);
    }
}

/* ---- (b) output safety ---- */
static uint64_t dir_hash(const char *dir)
{
    const char *files[] = {"trajectory.csv", "tanks.csv", "summary.json"};
    uint64_t h = 0;
    for (int i = 0; i < 3; i++) h = h * 31 + fnv1a_file(dir, files[i], NULL);
    return h;
}

/* Starts a long run into `out`, waits until its partial directory exists plus `delay` s, sends
 * `sig`, and checks the outcome. */
static void interrupt_run(const char *what, const char *out, int sig, double delay)
{
    const char *a[] = {"run", scen, "--duration", "60", "--set", "stop.on_surface=false", "--no-plots", "--quiet",
                       "--out", out, NULL};
    pid_t pid = start(a);
    SS_CHECK("fork", pid > 0);
    if (pid <= 0) return;
    char partial[256];
    snprintf(partial, sizeof partial, "%s.partial-%ld", out, (long)pid);
    /* up to 10 s for the run to start writing (10 min under valgrind: SUBSIM_TEST_SCALE=quick) */
    for (int i = 0; i < (ss_test_quick() ? 60000 : 1000) && !exists(partial, NULL); i++) sleep_s(0.01);
    sleep_s(delay);
    kill(pid, sig);
    int rc = finish(pid);
    char w[512];
    snprintf(w, sizeof w, "%s: exit code 130 (output: %.300s)", what, outbuf);
    SS_CHECK_EQ_INT(w, 130, rc);
    snprintf(w, sizeof w, "%s: message says interrupted and names %s", what, partial);
    SS_CHECK(w, strstr(outbuf, "interrupted") && strstr(outbuf, partial));
    snprintf(w, sizeof w, "%s: %s exists", what, partial);
    SS_CHECK(w, exists(partial, NULL));
    size_t n = 0;
    fnv1a_file(partial, "trajectory.csv", &n);
    snprintf(w, sizeof w, "%s: %s/trajectory.csv non-empty", what, partial);
    SS_CHECK(w, n > 0);
    double last_t = -1;
    long rows = csv_all_finite(what, partial, "trajectory.csv", &last_t);
    printf("%s: interrupted at t = %.2f s, %ld rows in %s\n", what, last_t, rows, partial);
    snprintf(w, sizeof w, "%s: the run was really interrupted before its end", what);
    SS_CHECK(w, last_t < 59.0);
}

static double mono_s(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

/* SIGINT / SIGTERM while the model is built (1000^3 grids of the hull and both tanks: since the
 * tank kernels' speed-up the two tanks alone build in 0.9 s, under the 1 s after which the
 * progress line appears; with the hull's grid ~4 s on this machine): exit 130 soon
 * after the signal (the build polls the flag once per grid row, milliseconds apart; measured
 * ~0.05 s, asserted <= 2 s since machines are noisy), the progress line of a build over 1 s,
 * no results directory. */
static void build_cancel(const char *what, int sig)
{
    /* the hull's and both tanks' grids: the two tanks alone build in under a second */
    const char *a[] = {"run", scen, "--set", "boat.tanks[0].grid=[1000,1000,1000]", "--set",
                       "boat.tanks[1].grid=[1000,1000,1000]", "--set", "boat.hull.grid=[1000,1000,1000]",
                       "--no-plots", "--out", "B1", NULL};
    pid_t pid = start(a);
    SS_CHECK("fork", pid > 0);
    if (pid <= 0) return;
    /* wait for the progress line (the build has run for over 1 s), not a fixed time: on a loaded
     * machine or under a sanitizer the process may take long to start */
    {
        char p[4200];
        snprintf(p, sizeof p, "%s/out.txt", tmpdir);
        const double t_wait = mono_s();
        int seen = 0;
        while (!seen && mono_s() - t_wait < 120.0) {
            sleep_s(0.05);
            FILE *f = fopen(p, "rb");
            if (!f) continue;
            char buf[2048];
            size_t k = fread(buf, 1, sizeof buf - 1, f);
            buf[k] = '\0';
            fclose(f);
            seen = strstr(buf, "building the model: boat.") != NULL; /* boat.hull.grid or boat.tanks[k] */
        }
        printf("%s during the model build: progress line seen after %.2f s\n", what, mono_s() - t_wait);
    }
    double t0 = mono_s();
    kill(pid, sig);
    int rc = finish(pid);
    double took = mono_s() - t0;
    char w[512];
    printf("%s during the model build: exit %d %.3f s after the signal\n", what, rc, took);
    snprintf(w, sizeof w, "%s during the model build: exit code 130 (output: %.300s)", what, outbuf);
    SS_CHECK_EQ_INT(w, 130, rc);
    snprintf(w, sizeof w, "%s during the model build: exit within 2 s of the signal (took %.3f s)", what, took);
    SS_CHECK(w, took <= (ss_test_quick() ? 60.0 : 2.0));
    snprintf(w, sizeof w, "%s during the model build: progress line and 'interrupted while building' (%.300s)", what, outbuf);
    SS_CHECK(w, strstr(outbuf, "building the model: boat.") &&
                    strstr(outbuf, "interrupted while building the model"));
    SS_CHECK("build cancelled: no results directory B1", !exists("B1", NULL));
}

static void test_output_safety(void)
{
    build_cancel("SIGINT", SIGINT);
    build_cancel("SIGTERM", SIGTERM);
    /* a fresh directory: interrupted -> no D3, a D3.partial-PID */
    interrupt_run("SIGINT", "D3", SIGINT, 0.3);
    SS_CHECK("SIGINT: D3 does not exist", !exists("D3", NULL));
    interrupt_run("SIGTERM", "D4", SIGTERM, 0.3);
    SS_CHECK("SIGTERM: D4 does not exist", !exists("D4", NULL));

    /* an existing complete D2 survives a failing run into it */
    uint64_t before = dir_hash("D2");
    SS_CHECK("D2 is complete", exists("D2", "summary.json") && exists("D2", "trajectory.csv") && exists("D2", "tanks.csv"));
    const char *bad[] = {"run", scen, "--duration", "3", "--set", "run.dt_s=-1", "--no-plots", "--quiet", "--out", "D2", NULL};
    SS_CHECK_EQ_INT("bad input into D2: exit code 2", 2, run(bad));
    SS_CHECK("bad input into D2: message names run.dt_s", strstr(outbuf, "run.dt_s") != NULL);
    SS_CHECK("bad input into D2: D2 unchanged byte for byte", dir_hash("D2") == before);
    const char *bad2[] = {"run", scen, "--duration", "3", "--set", "boat.hull.length_m=abc", "--no-plots", "--quiet", "--out", "D2", NULL};
    SS_CHECK_EQ_INT("bad value into D2: exit code 2", 2, run(bad2));
    SS_CHECK("bad value into D2: D2 unchanged", dir_hash("D2") == before);
    /* an interrupted run into the existing D2 leaves D2 alone */
    interrupt_run("SIGINT into existing D2", "D2", SIGINT, 0.3);
    SS_CHECK("SIGINT into existing D2: D2 unchanged byte for byte", dir_hash("D2") == before);
}

/* ---- (c) numerics ---- */
static void test_divergence(void)
{
    /* absurd propeller gain at a 50 ms step: decidable before the first step (the guard,
     * subsim/guard.h: the controller's damping needs dt <= ~1e-6 s): exit 2, no directory */
    const char *a[] = {"run", scen, "--duration", "10", "--dt", "0.05", "--set", "boat.propeller.max_thrust_n=1e9",
                       "--set", "boat.propeller.kp_n_per_mps=1e9", "--no-plots", "--quiet", "--out", "N1", NULL};
    int rc = run(a);
    char w[1024];
    snprintf(w, sizeof w, "absurd gain at dt 0.05 s: exit code 2 (output: %.300s)", outbuf);
    SS_CHECK_EQ_INT(w, 2, rc);
    SS_CHECK("absurd gain: the message names the step and its bound", strstr(outbuf, "time step 0.05 s") && strstr(outbuf, "dt <="));
    SS_CHECK("absurd gain: no results directory", !exists("N1", NULL));

    /* found during the run: a boat thrown out of the water (started just above the sea, rising
     * at 2 m/s): exit 1 naming the time; the output interval (4 steps) is not a multiple of the
     * failing step, so the last good state must be written although it is not an output step */
    const char *b[] = {"run", scen, "--duration", "2", "--dt", "0.01", "--set", "initial.position_m=[0,0,-0.6]", "--set",
                       "initial.velocity_mps=[0,0,-2]", "--set", "stop.on_surface=false", "--set", "run.output_dt_s=0.04",
                       "--no-plots", "--quiet", "--out", "N2", NULL};
    rc = run(b);
    snprintf(w, sizeof w, "thrown out of the water: exit code 1 (output: %.300s)", outbuf);
    SS_CHECK_EQ_INT(w, 1, rc);
    SS_CHECK("thrown out of the water: message says so and gives the time",
             strstr(outbuf, "out of the water and still rising at t = ") != NULL);
    const char *lg = strstr(outbuf, "last good state (t = ");
    SS_CHECK("thrown out of the water: message gives the last good state's time", lg != NULL);
    double t_good = lg ? strtod(lg + strlen("last good state (t = "), NULL) : (double)NAN;
    double last_t = NAN;
    csv_all_finite("thrown out of the water", "N2", "trajectory.csv", &last_t);
    SS_CHECK_NEAR("thrown out of the water: trajectory.csv ends at the last good state (not an output step)", t_good,
                  last_t, 1e-9);
    SS_CHECK("thrown out of the water: the failing step is not an output step", fmod(t_good + 1e-9, 0.04) > 1e-6);
    json_t *j = summary("N2");
    SS_CHECK("thrown out of the water: summary.json", j != NULL);
    if (j) {
        SS_CHECK("thrown out of the water: summary finite = false", json_is_false(json_object_get(j, "finite")));
        SS_CHECK("thrown out of the water: summary failure says so",
                 json_is_string(json_object_get(j, "failure")) &&
                     strstr(json_string_value(json_object_get(j, "failure")), "out of the water"));
        json_decref(j);
    }
}

/* ---- (e) the reproductions of issue 15.7 and 15.10 through the CLI, table-driven ---- */
typedef struct Repro {
    const char *what;
    const char *engine;        /* NULL: ref; skipped when the engine is not built in */
    const char *file;          /* in scenarios/, or a file written to the scratch directory */
    const char *text;          /* the file's text when written here (NULL: scenarios/file) */
    const char *args[8];       /* further arguments (NULL-terminated) */
    int rc;
    const char *needles[3];
} Repro;

static const Repro REPROS[] = {
    {"--engine ode --dt 10", "ode", "bb2_emergency_rise.yaml", NULL, {"--dt", "10", NULL}, 2,
     {"--dt 10:", "too long for this boat", "dt <= 0.1"}},
    {"--engine bullet --dt 10", "bullet", "bb2_emergency_rise.yaml", NULL, {"--dt", "10", NULL}, 2,
     {"--dt 10:", "too long for this boat", NULL}},
    {"--dt 10 on the reference RK4", NULL, "bb2_emergency_rise.yaml", NULL, {"--dt", "10", NULL}, 2,
     {"--dt 10:", "too long for this boat", NULL}},
    {"bullet, hull started inside the seabed", "bullet", "seabed_liftoff.yaml", NULL,
     {"--set", "initial.position_m=[0,0,30]", NULL}, 2, {"initial.position_m", "inside the seabed", "10.2 m"}},
    {"ode, hull started inside the seabed", "ode", "seabed_liftoff.yaml", NULL,
     {"--set", "initial.position_m=[0,0,30]", NULL}, 2, {"initial.position_m", "inside the seabed", NULL}},
    {"bullet, ice start at 0.5 m", "bullet", "ice_surfacing.yaml", NULL, {"--set", "initial.position_m=[0,0,0.5]", NULL}, 2,
     {"initial.position_m", "inside the ice sheet", NULL}},
    {"ode, boat.dry.mass_kg: 1e-9", "ode", "tiny_dry.yaml",
     "format: subsim-scenario/1\nname: tiny\nboat:\n  dry:\n    mass_kg: 1e-9\n    cg_m: [0, 0, 0.02]\n"
     "    radii_of_gyration_m: [0.158, 0.876, 0.876]\n", {NULL}, 2, {"tiny_dry.yaml:5:", "boat.dry.mass_kg", "A/m"}},
    {"bullet, boat.dry.mass_kg: 1e-9", "bullet", "tiny_dry.yaml",
     "format: subsim-scenario/1\nname: tiny\nboat:\n  dry:\n    mass_kg: 1e-9\n    cg_m: [0, 0, 0.02]\n"
     "    radii_of_gyration_m: [0.158, 0.876, 0.876]\n", {NULL}, 2, {"tiny_dry.yaml:5:", "A/m", "verified"}},
    {"dt_s: 1 in a file", NULL, "dt1.yaml", "format: subsim-scenario/1\nname: dt1\nrun:\n  dt_s: 1\n", {NULL}, 2,
     {"dt1.yaml:4:", "run.dt_s", "too long for this boat"}},
    {"the trim's total mass names its key", NULL, "heavy.yaml",
     "format: subsim-scenario/1\nname: heavy\nboat:\n  trim:\n    net_buoyancy_n: 1e9\n", {NULL}, 2,
     {"heavy.yaml:5:", "boat.trim.net_buoyancy_n", "total mass"}},
    {"--duration 5e7 (the file's range)", NULL, "bb2_emergency_rise.yaml", NULL, {"--duration", "5e7", NULL}, 2,
     {"--duration", "run.duration_s", "5e7"}},
    {"--dt 0x10 (not decimal, as in files)", NULL, "bb2_emergency_rise.yaml", NULL, {"--dt", "0x10", NULL}, 2,
     {"--dt", "0x10", "not a decimal number"}},
    {"--dt 1e-320 (subnormal)", NULL, "bb2_emergency_rise.yaml", NULL, {"--dt", "1e-320", NULL}, 2, {"--dt", "subnormal", NULL}},
    {"a 1e7 s run would write ~590 GB of CSV", NULL, "bb2_emergency_rise.yaml", NULL, {"--duration", "1e7", NULL}, 2,
     {"GB of CSV", "10 GiB", "run.output_dt_s"}},
};

static void test_repros(void)
{
    for (size_t i = 0; i < sizeof REPROS / sizeof REPROS[0]; i++) {
        const Repro *r = &REPROS[i];
        char file[8200], w[1200];
        if (r->text) {
            snprintf(file, sizeof file, "%s/%s", tmpdir, r->file);
            FILE *f = fopen(file, "wb");
            if (!f || fputs(r->text, f) < 0) SS_CHECK("write the scenario", 0);
            if (f) fclose(f);
        } else {
            snprintf(file, sizeof file, "%s/%s", scen_dir, r->file);
        }
        const char *a[MAXARG];
        int n = 0;
        a[n++] = "run";
        a[n++] = file;
        if (r->engine) {
            a[n++] = "--engine";
            a[n++] = r->engine;
        }
        for (int k = 0; r->args[k]; k++) a[n++] = r->args[k];
        const char *tail[] = {"--no-plots", "--quiet", "--out", "R1", NULL};
        for (int k = 0; tail[k]; k++) a[n++] = tail[k];
        a[n] = NULL;
        int rc = run(a);
        if (r->engine && strstr(outbuf, "not available in this build")) {
            printf("%s: skipped (engine %s not built in)\n", r->what, r->engine);
            continue;
        }
        printf("%s: exit %d: %.300s", r->what, rc, outbuf);
        snprintf(w, sizeof w, "%s: exit code %d (output: %.400s)", r->what, r->rc, outbuf);
        SS_CHECK_EQ_INT(w, r->rc, rc);
        for (int k = 0; k < 3 && r->needles[k]; k++) {
            snprintf(w, sizeof w, "%s: the message names '%s' (output: %.400s)", r->what, r->needles[k], outbuf);
            SS_CHECK(w, strstr(outbuf, r->needles[k]) != NULL);
        }
        snprintf(w, sizeof w, "%s: no results directory", r->what);
        SS_CHECK(w, !exists("R1", NULL));
    }
}

/* ---- (d) extreme cases ---- */
static void extreme(const char *what, const char *out, const char *const *extra)
{
    const char *a[MAXARG];
    int n = 0;
    /* quick (the suite under valgrind): 2 s, past every event of the extreme cases */
    const char *base[] = {"run", scen, "--duration", ss_test_quick() ? "2" : "10", "--no-plots", "--quiet", "--out", out};
    for (size_t i = 0; i < sizeof base / sizeof base[0]; i++) a[n++] = base[i];
    for (int i = 0; extra[i] && n < MAXARG - 1; i++) a[n++] = extra[i];
    a[n] = NULL;
    int rc = run(a);
    char w[1024];
    snprintf(w, sizeof w, "%s: exit code 0 (output: %.400s)", what, outbuf);
    SS_CHECK_EQ_INT(w, 0, rc);
    json_t *j = summary(out);
    snprintf(w, sizeof w, "%s: summary.json", what);
    SS_CHECK(w, j != NULL);
    if (j) {
        snprintf(w, sizeof w, "%s: summary finite = true", what);
        SS_CHECK(w, json_is_true(json_object_get(j, "finite")));
        printf("%s: sim_time %.2f s, max |pitch| %.1f deg, max |roll| %.1f deg, min depth %.3f m\n", what,
               json_number_value(json_object_get(j, "sim_time_s")),
               json_number_value(json_object_get(j, "max_abs_pitch_deg")),
               json_number_value(json_object_get(j, "max_abs_roll_deg")),
               json_number_value(json_object_get(j, "min_depth_m")));
        json_decref(j);
    }
    csv_all_finite(what, out, "trajectory.csv", NULL);
    csv_all_finite(what, out, "tanks.csv", NULL);
}

static void test_extremes(void)
{
    const char *e1[] = {"--set", "initial.attitude_deg=[179, 89, 0]", NULL};
    extreme("pitch 89 deg, roll 179 deg (upside down)", "X1", e1);
    const char *e2[] = {"--set", "initial.attitude_deg=[0, 89, 0]", NULL};
    extreme("pitch 89 deg", "X2", e2);
    const char *e3[] = {"--set", "initial.attitude_deg=[0, -89, 0]", NULL};
    extreme("pitch -89 deg", "X3", e3);
    const char *e4[] = {"--set", "initial.attitude_deg=[180, 0, 0]", NULL};
    extreme("roll 180 deg (upside down)", "X4", e4);
    const char *e5[] = {"--set", "initial.rates_degps=[0, 90, 0]", "--set", "initial.attitude_deg=[0, 80, 0]", NULL};
    extreme("pitching through 90 deg", "X5", e5);
    const char *e6[] = {"--set", "boat.tanks[0].schedule={t_start_s: 1, t_end_s: 1.001, mass_end_kg: 0, profile: linear}",
                        NULL};
    extreme("tank 1 emptied in one step (1 ms)", "X6", e6);
    const char *e7[] = {"--set", "boat.tanks[0].schedule={t_start_s: 1, t_end_s: 1.001, mass_end_kg: 0, profile: linear}",
                        "--integrator", "adaptive", NULL};
    extreme("tank 1 emptied in one step, adaptive", "X7", e7);
    const char *e8[] = {"--set", "initial.position_m=[0, 0, -5]", "--set", "stop.on_surface=false", NULL};
    extreme("hull fully out of the water (z = -5 m)", "X8", e8);
    const char *e9[] = {"--dt", "0.01", NULL};
    extreme("time step 10x the scenario's (10 ms, RK4)", "X9", e9);
    const char *e10[] = {"--dt", "0.01", "--integrator", "adaptive", NULL};
    extreme("output step 10x the scenario's (adaptive)", "X10", e10);
}

int main(int argc, char **argv)
{
    if (argc < 3) {
        fprintf(stderr, "usage: test_robust_cli PATH-TO-subsim PROJECT-SOURCE-DIR\n");
        return 2;
    }
    static char bin_abs[4096];
    if (!realpath(argv[1], bin_abs)) {
        fprintf(stderr, "%s: %s\n", argv[1], strerror(errno));
        return 1;
    }
    bin = bin_abs; /* the runs chdir into the scratch directory */
    static char src_abs[4096];
    if (!realpath(argv[2], src_abs)) {
        fprintf(stderr, "%s: %s\n", argv[2], strerror(errno));
        return 1;
    }
    snprintf(scen, sizeof scen, "%.4000s/scenarios/bb2_emergency_rise.yaml", src_abs);
    snprintf(scen_dir, sizeof scen_dir, "%.4000s/scenarios", src_abs);
    if (ss_test_scratch(tmpdir, sizeof tmpdir, "subsim_robust_cli") != 0) return 1;
    printf("scratch directory %s\n", tmpdir);
    test_determinism();
    test_determinism_engines();
    test_output_safety();
    test_divergence();
    test_repros();
    test_extremes();
    return ss_test_scratch_end(ss_test_finish("robust_cli"), tmpdir);
}
