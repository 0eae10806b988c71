/* Issue 13: subsim sweep. argv: PATH-TO-subsim PROJECT-SOURCE-DIR WORK-DIR [MODE [MPIEXEC]]
 *   MODE local (default): --jobs 1 and --jobs 2 give the same sweep.csv (the timing column
 *        wall_time_s, the last, cut), failures and rejected combinations are rows with their
 *        messages, the outputs are there, --resume after a SIGKILL mid-way reuses every finished
 *        run and gives the same CSV, and bad sweep files exit 2 with file:line messages;
 *   MODE mpi: `MPIEXEC --oversubscribe -n 3 subsim sweep` gives the same CSV as --jobs 1. */
#define _POSIX_C_SOURCE 200809L
#include <dirent.h>
#include <jansson.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

#include "ss_test.h"
#include "ss_test_proc.h"

static const char *bin, *src, *work;

/* Runs argv (NULL-terminated) with stdout+stderr into out (may be NULL); returns the exit code. */
static int run_argv(char *const argv[], char *out, size_t cap)
{
    char outp[1300];
    snprintf(outp, sizeof outp, "%s/.output.txt", work);
    return ss_test_wait(ss_test_spawn((const char *const *)argv, NULL, outp, 0), outp, out, cap);
}

/* The CSV without its last column (wall_time_s). */
static char *csv_cut(const char *dir)
{
    char p[1200];
    snprintf(p, sizeof p, "%s/sweep.csv", dir);
    char *t = ss_test_slurp(p, NULL);
    if (!t) return NULL;
    char *o = malloc(strlen(t) + 1);
    size_t n = 0;
    for (char *line = t; *line;) {
        char *nl = strchr(line, '\n');
        size_t len = nl ? (size_t)(nl - line) : strlen(line);
        size_t cut = len;
        while (cut > 0 && line[cut - 1] != ',') cut--;
        memcpy(o + n, line, cut);
        n += cut;
        o[n++] = '\n';
        line += len + (nl ? 1 : 0);
    }
    o[n] = '\0';
    free(t);
    return o;
}

static void same_csv(const char *what, const char *a, const char *b)
{
    char *x = csv_cut(a), *y = csv_cut(b);
    ss_test_checks++;
    if (!x || !y || strcmp(x, y)) {
        ss_test_failures++;
        fprintf(stderr, "FAIL %s: %s/sweep.csv and %s/sweep.csv differ (timing column cut):\n%s\n---\n%s\n", what, a, b,
                x ? x : "(missing)", y ? y : "(missing)");
    }
    free(x);
    free(y);
}

static int count_records(const char *runs)
{
    DIR *d = opendir(runs);
    if (!d) return 0;
    int n = 0;
    struct dirent *e;
    while ((e = readdir(d))) {
        if (e->d_name[0] == '.' || strchr(e->d_name, '.')) continue;
        char p[1500];
        snprintf(p, sizeof p, "%s/%s/run.json", runs, e->d_name);
        n += access(p, F_OK) == 0;
    }
    closedir(d);
    return n;
}

/* A sweep of the emergency rise, short runs: 2 conditions x 2 tank spacings (the wider one
 * puts tank 2 outside the hull: bad_input) x 2 starts (10 m deep at rest, or 0.6 m above the sea
 * rising at 2 m/s: the run guard stops it during the run when it leaves the water, a failure). */
static void sweep_file(const char *path, double duration, int depths)
{
    char t[2048];
    snprintf(t, sizeof t,
             "format: subsim-sweep/1\n"
             "name: t_sweep\n"
             "scenario: %s/scenarios/bb2_emergency_rise.yaml\n"
             "engine: ref\n"
             "dt: 0.01\n"
             "set: {run.duration_s: %g, boat.propeller.max_thrust_n: 1e9%s}\n"
             "grid:\n"
             "  condition: [1, 3]\n"
             "%s"
             "zip:\n"
             "  - boat.tanks[0].position_m[0]: [0.6, 0.9]\n"
             "    boat.tanks[1].position_m[0]: [-0.6, -0.9]\n"
             "%s"
             "metrics: [max_abs_pitch_deg, max_abs_pitch_rate_degps, tank_share_iyy, final_depth_m, time_to_surface_s]\n",
             src, duration, depths ? ", stop.on_surface: true" : "",
             depths ? "  initial.position_m[2]: [5, 6, 7, 8, 9, 10]\n  boat.propeller.kp_n_per_mps: [200, 300]\n" : "",
             depths ? "" : "  - initial.position_m[2]: [10, -0.6]\n    initial.velocity_mps[2]: [0, -2]\n    stop.on_surface: [true, false]\n");
    ss_test_write_file(path, t);
}

static void check_rows(const char *dir)
{
    char p[1200];
    snprintf(p, sizeof p, "%s/sweep.json", dir);
    json_error_t e;
    json_t *j = json_load_file(p, 0, &e);
    SS_CHECK("sweep.json parses", j != NULL);
    if (!j) return;
    json_t *runs = json_object_get(j, "runs");
    SS_CHECK_EQ_INT("8 rows", 8, (long)json_array_size(runs));
    int ok = 0, failed = 0, bad = 0;
    for (size_t i = 0; i < json_array_size(runs); i++) {
        json_t *r = json_array_get(runs, i);
        const char *st = json_string_value(json_object_get(r, "status"));
        const char *msg = json_string_value(json_object_get(r, "message"));
        double w0 = json_number_value(json_object_get(json_object_get(r, "parameters"), "initial.velocity_mps[2]"));
        double x0 = json_number_value(json_object_get(json_object_get(r, "parameters"), "boat.tanks[0].position_m[0]"));
        if (!st) continue;
        if (!strcmp(st, "ok")) ok++;
        if (!strcmp(st, "failed")) {
            failed++;
            SS_CHECK("a failed run is the one thrown out of the water (0.6 m above the sea, rising at 2 m/s)", w0 < -1);
            SS_CHECK("its message says why", msg && strstr(msg, "out of the water"));
        }
        if (!strcmp(st, "bad_input")) {
            bad++;
            SS_CHECK("a bad_input row is the tank outside the hull", x0 > 0.8);
            SS_CHECK("its message names the key", msg && strstr(msg, "boat.tanks[1].position_m"));
        }
    }
    SS_CHECK_EQ_INT("ok rows", 2, ok);
    SS_CHECK_EQ_INT("failed rows (thrown out of the water, tanks inside)", 2, failed);
    SS_CHECK_EQ_INT("bad_input rows (tank 2 outside the hull)", 4, bad);
    /* the tank share of Iyy at t = 0, from the run's masses: independent of condition 1 vs 3 */
    double s0 = json_number_value(json_object_get(json_object_get(json_array_get(runs, 0), "metrics"), "tank_share_iyy"));
    double s4 = json_number_value(json_object_get(json_object_get(json_array_get(runs, 4), "metrics"), "tank_share_iyy"));
    SS_CHECK("tank share in (0, 1)", s0 > 0.0 && s0 < 1.0);
    SS_CHECK_NEAR("tank share, condition 1 vs 3", s0, s4, 1e-12);
    json_decref(j);
    const char *files[] = {"sweep.csv", "sweep.json", "report.md", "runs/0000/summary.json", "runs/0000/run.json", NULL};
    for (int i = 0; files[i]; i++) {
        snprintf(p, sizeof p, "%s/%s", dir, files[i]);
        SS_CHECK(files[i], access(p, F_OK) == 0);
    }
    snprintf(p, sizeof p, "%s/runs/0000/trajectory.csv", dir);
    SS_CHECK("no trajectory without --keep trajectories", access(p, F_OK) != 0);
}

static void local_tests(void)
{
    char f[1200], d1[1200], d2[1200], out[16384];
    snprintf(f, sizeof f, "%s/s.yaml", work);
    snprintf(d1, sizeof d1, "%s/j1", work);
    snprintf(d2, sizeof d2, "%s/j2", work);
    sweep_file(f, ss_test_quick() ? 0.5 : 2.0, 0);
    char *a1[] = {(char *)bin, "sweep", f, "--out", d1, "--jobs", "1", "--quiet", NULL};
    char *a2[] = {(char *)bin, "sweep", f, "--out", d2, "--jobs", "2", "--no-plots", NULL};
    SS_CHECK_EQ_INT("sweep --jobs 1", 0, run_argv(a1, out, sizeof out));
    int rc = run_argv(a2, out, sizeof out);
    SS_CHECK_EQ_INT("sweep --jobs 2", 0, rc);
    if (rc) fprintf(stderr, "%s\n", out);
    SS_CHECK("progress lines without a terminal", strstr(out, "runs (100 %)") != NULL);
    same_csv("--jobs 1 vs --jobs 2", d1, d2);
    check_rows(d1);

    if (ss_test_quick()) { /* under valgrind (scripts/memcheck.sh): a killed process leaves no
                              * memcheck summary, which that script counts as a failure; resume
                              * a complete sweep instead: every run is reused */
        char *ar[] = {(char *)bin, "sweep", f, "--out", d1, "--jobs", "2", "--resume", "--no-plots", NULL};
        rc = run_argv(ar, out, sizeof out);
        SS_CHECK_EQ_INT("sweep --resume of a complete sweep", 0, rc);
        SS_CHECK("every run reused", strstr(out, "8 reused, 0 run)") != NULL);
        same_csv("resumed vs first", d1, d2);
        return;
    }
    /* resume after a SIGKILL mid-way: 48 runs, killed when at least 8 are recorded */
    char fk[1200], dk[1200], dr[1200], runs[1300];
    snprintf(fk, sizeof fk, "%s/k.yaml", work);
    snprintf(dk, sizeof dk, "%s/kill", work);
    snprintf(dr, sizeof dr, "%s/fresh", work);
    snprintf(runs, sizeof runs, "%s.partial/runs", dk);
    sweep_file(fk, ss_test_quick() ? 1.0 : 8.0, 1);
    char *ak[] = {(char *)bin, "sweep", fk, "--out", dk, "--jobs", "2", "--quiet", "--no-plots", NULL};
    pid_t pid = ss_test_spawn((const char *const *)ak, NULL, "/dev/null", 0);
    struct timespec ts = {0, 20 * 1000 * 1000};
    int waited = 0, st;
    while (count_records(runs) < 8 && waited < 30000 && waitpid(pid, &st, WNOHANG) == 0) {
        nanosleep(&ts, NULL);
        waited += 20;
    }
    kill(pid, SIGKILL);
    waitpid(pid, &st, 0);
    struct timespec settle = {0, 300 * 1000 * 1000}; /* the workers die with their parent */
    nanosleep(&settle, NULL);
    int done = count_records(runs);
    SS_CHECK("killed mid-way (some, not all runs recorded)", done >= 8 && done < 48);
    char *ar[] = {(char *)bin, "sweep", fk, "--out", dk, "--jobs", "2", "--resume", "--no-plots", NULL};
    rc = run_argv(ar, out, sizeof out);
    SS_CHECK_EQ_INT("sweep --resume", 0, rc);
    char want[128];
    snprintf(want, sizeof want, "%d reused, %d run)", done, 48 - done);
    ss_test_checks++;
    if (!strstr(out, want)) {
        ss_test_failures++;
        fprintf(stderr, "FAIL resume: expected '%s' (every finished run reused, only the rest run) in:\n%s\n", want, out);
    }
    char *af[] = {(char *)bin, "sweep", fk, "--out", dr, "--quiet", "--no-plots", NULL};
    SS_CHECK_EQ_INT("fresh sweep", 0, run_argv(af, out, sizeof out));
    same_csv("resumed vs fresh", dk, dr);
    char partial[1300];
    snprintf(partial, sizeof partial, "%s.partial", dk);
    SS_CHECK("the partial directory is gone", access(partial, F_OK) != 0);

    /* SIGINT: no more runs handed out, the runs in flight recorded, exit 130, DIR.partial kept */
    char di[1200], ri[1300];
    snprintf(di, sizeof di, "%s/int", work);
    snprintf(ri, sizeof ri, "%s.partial/runs", di);
    char *ai[] = {(char *)bin, "sweep", fk, "--out", di, "--jobs", "2", "--quiet", "--no-plots", NULL};
    int pfd[2];
    if (pipe(pfd) != 0) return;
    pid = fork();
    if (pid == 0) {
        dup2(pfd[1], 2);
        close(pfd[0]);
        close(pfd[1]);
        execvp(ai[0], ai);
        _exit(127);
    }
    close(pfd[1]);
    waited = 0;
    while (count_records(ri) < 4 && waited < 30000 && waitpid(pid, &st, WNOHANG) == 0) {
        nanosleep(&ts, NULL);
        waited += 20;
    }
    kill(pid, SIGINT);
    ssize_t k = read(pfd[0], out, sizeof out - 1);
    out[k > 0 ? k : 0] = '\0';
    close(pfd[0]);
    waitpid(pid, &st, 0);
    SS_CHECK_EQ_INT("SIGINT: exit 130", 130, WIFEXITED(st) ? WEXITSTATUS(st) : -1);
    SS_CHECK("SIGINT: the message says how to go on", strstr(out, "--resume") != NULL);
    int rec = count_records(ri);
    SS_CHECK("SIGINT: the finished runs are kept, not all ran", rec >= 4 && rec < 48);
    snprintf(partial, sizeof partial, "%s.partial", di);
    SS_CHECK("SIGINT: DIR.partial stays", access(partial, F_OK) == 0);
}

/* Bad sweep files: exit 2, the message names file:line and says what is wrong. */
static void bad_files(void)
{
    static const struct { const char *body, *where, *needle; } T[] = {
        {"format: subsim-scenario/1\n", ":1:9:", "a scenario file"},
        {"name: x\n", ":1:1:", "format: missing"},
        {"format: subsim-sweep/1\nname: x\nscenario: nope.yaml\n", ":3:11:", "cannot open"},
        {"format: subsim-sweep/1\nname: x\nscenario: S\ngrid:\n  boat.hull.lenght_m: [1, 2]\n", ":5:", "unknown key"},
        {"format: subsim-sweep/1\nname: x\nscenario: S\ngrid:\n  run.dt_s: [0.01, -1]\n", ":5:20:", "value -1"},
        {"format: subsim-sweep/1\nname: x\nscenario: S\ngrid:\n  condition: 3\n", ":5:14:", "non-empty list"},
        {"format: subsim-sweep/1\nname: x\nscenario: S\nzip:\n  - {dt: [0.1, 0.2], condition: [1]}\n", ":5:", "zipped keys"},
        {"format: subsim-sweep/1\nname: x\nscenario: S\ngrid: {condition: [1]}\nzip: [{condition: [2]}]\n", ":5:", "given twice"},
        {"format: subsim-sweep/1\nname: x\nscenario: S\nsamples: {count: 0, ranges: {dt: [0.01, 0.02]}}\n", ":4:", "samples.count"},
        {"format: subsim-sweep/1\nname: x\nscenario: S\nsamples: {count: 4, method: sobol, ranges: {dt: [0.01, 0.02]}}\n", ":4:", "lhs or random"},
        {"format: subsim-sweep/1\nname: x\nscenario: S\nsamples: {count: 4, ranges: {dt: [0.02, 0.01]}}\n", ":4:", "LO < HI"},
        {"format: subsim-sweep/1\nname: x\nscenario: S\nmetrics: [max_pitch]\n", ":4:11:", "unknown metric"},
        {"format: subsim-sweep/1\nname: x\nscenario: S\nengine: warp\n", "", "not available"},
        {"format: subsim-sweep/1\nname: x\nscenario: S\ngrid:\n  engine: [ref, warp]\n", ":5:17:", "not available"},
        {"format: subsim-sweep/1\nname: x\nscenario: S\ngrid:\n  initial.position_m[7]: [1]\n", ":5:", "no such element"},
        {"format: subsim-sweep/1\nname: x\nscenario: S\nplot: yes\n", ":4:1:", "unknown key"},
        {"format: subsim-sweep/1\nname: x\nscenario: S\ngrid: [1, 2\n", ":", "YAML syntax error"},
    };
    char f[1200], out[8192], body[4096], scen[1100];
    snprintf(f, sizeof f, "%s/bad.yaml", work);
    snprintf(scen, sizeof scen, "%s/scenarios/bb2_emergency_rise.yaml", src);
    for (size_t i = 0; i < sizeof T / sizeof T[0]; i++) {
        const char *s = strstr(T[i].body, "scenario: S\n");
        if (s) snprintf(body, sizeof body, "%.*sscenario: %s\n%s", (int)(s - T[i].body), T[i].body, scen, s + 12);
        else snprintf(body, sizeof body, "%s", T[i].body);
        ss_test_write_file(f, body);
        char *a[] = {(char *)bin, "sweep", f, "--out", (char *)work, NULL};
        int rc = run_argv(a, out, sizeof out);
        char where[1300];
        snprintf(where, sizeof where, "%s%s", f, T[i].where);
        ss_test_checks++;
        if (rc != 2 || !strstr(out, where) || !strstr(out, T[i].needle)) {
            ss_test_failures++;
            fprintf(stderr, "FAIL bad sweep file %zu: expected exit 2 and '%s' ... '%s', got %d: %s\n", i, where,
                    T[i].needle, rc, out);
        }
    }
    char *u[] = {(char *)bin, "sweep", f, "--jobs", "0", NULL};
    SS_CHECK_EQ_INT("--jobs 0", 2, run_argv(u, out, sizeof out));
}

/* Latin hypercube samples: with count 10 over [5, 15] and [-5, 5] every tenth of each range
 * holds exactly one point; the same seed gives the same points, another seed others. */
static void lhs_samples(void)
{
    char f[1200], d[1200], out[8192];
    double first[3] = {0, 0, 0};
    const int seeds[3] = {5, 5, 6};
    for (int k = 0; k < 3; k++) {
        snprintf(f, sizeof f, "%s/lhs%d.yaml", work, k);
        snprintf(d, sizeof d, "%s/lhs%d", work, k);
        char t[1400];
        snprintf(t, sizeof t,
                 "format: subsim-sweep/1\nname: lhs\nscenario: %s/scenarios/bb2_emergency_rise.yaml\n"
                 "set: {run.duration_s: 0.02, run.dt_s: 0.01}\n"
                 "samples:\n  count: 10\n  seed: %d\n  method: lhs\n  ranges:\n"
                 "    initial.position_m[2]: [5, 15]\n    initial.attitude_deg[1]: [-5, 5]\n",
                 src, seeds[k]);
        ss_test_write_file(f, t);
        char *a[] = {(char *)bin, "sweep", f, "--out", d, "--quiet", "--no-plots", NULL};
        SS_CHECK_EQ_INT("lhs sweep", 0, run_argv(a, out, sizeof out));
        char p[1300];
        snprintf(p, sizeof p, "%s/sweep.json", d);
        json_error_t e;
        json_t *j = json_load_file(p, 0, &e);
        json_t *runs = json_object_get(j, "runs");
        SS_CHECK_EQ_INT("lhs: 10 runs", 10, (long)json_array_size(runs));
        int hit_z[10] = {0}, hit_p[10] = {0};
        for (size_t i = 0; i < json_array_size(runs); i++) {
            json_t *pv = json_object_get(json_array_get(runs, i), "parameters");
            double z = json_number_value(json_object_get(pv, "initial.position_m[2]"));
            double th = json_number_value(json_object_get(pv, "initial.attitude_deg[1]"));
            int iz = (int)floor(z - 5.0), ip = (int)floor(th + 5.0);
            if (iz >= 0 && iz < 10) hit_z[iz]++;
            if (ip >= 0 && ip < 10) hit_p[ip]++;
            const char *st = json_string_value(json_object_get(json_array_get(runs, i), "status"));
            SS_CHECK("lhs run ok", st && !strcmp(st, "ok"));
            if (i == 0) first[k] = z;
        }
        for (int b = 0; b < 10; b++) {
            SS_CHECK_EQ_INT("lhs: one depth per stratum", 1, hit_z[b]);
            SS_CHECK_EQ_INT("lhs: one pitch per stratum", 1, hit_p[b]);
        }
        json_decref(j);
    }
    SS_CHECK("lhs: the same seed, the same points", first[0] == first[1]);
    SS_CHECK("lhs: another seed, other points", first[0] != first[2]);
}

static void mpi_tests(const char *mpiexec)
{
    char f[1200], d1[1200], d3[1200], out[16384];
    snprintf(f, sizeof f, "%s/m.yaml", work);
    snprintf(d1, sizeof d1, "%s/m1", work);
    snprintf(d3, sizeof d3, "%s/m3", work);
    sweep_file(f, 2.0, 0);
    setenv("OMPI_ALLOW_RUN_AS_ROOT", "1", 1);
    setenv("OMPI_ALLOW_RUN_AS_ROOT_CONFIRM", "1", 1);
    char *a1[] = {(char *)bin, "sweep", f, "--out", d1, "--quiet", "--no-plots", NULL};
    char *a3[] = {(char *)mpiexec, "--oversubscribe", "-n", "3", (char *)bin, "sweep", f, "--out", d3, "--no-plots", NULL};
    SS_CHECK_EQ_INT("sweep, one process", 0, run_argv(a1, out, sizeof out));
    int rc = run_argv(a3, out, sizeof out);
    SS_CHECK_EQ_INT("mpirun -n 3 subsim sweep", 0, rc);
    SS_CHECK("3 MPI ranks", strstr(out, "on 3 MPI ranks") != NULL);
    if (rc) fprintf(stderr, "%s\n", out);
    same_csv("1 process vs 3 MPI ranks", d1, d3);
    check_rows(d3);
}

int main(int argc, char **argv)
{
    if (argc < 4) {
        fprintf(stderr, "usage: test_sweep PATH-TO-subsim PROJECT-SOURCE-DIR WORK-DIR [local|mpi MPIEXEC]\n");
        return 2;
    }
    bin = argv[1];
    src = argv[2];
    work = argv[3];
    char cmd[1300];
    snprintf(cmd, sizeof cmd, "rm -rf '%s' && mkdir -p '%s'", work, work);
    if (system(cmd) != 0) return 1;
    if (argc > 5 && !strcmp(argv[4], "mpi")) mpi_tests(argv[5]);
    else {
        local_tests();
        lhs_samples();
        bad_files();
    }
    return ss_test_finish("sweep");
}
