/* subsim sweep: a "subsim-sweep/1" file over local workers or MPI ranks (sweep/ does the work;
 * this file parses the options and wires the run of one case to the runner). */
#define _DEFAULT_SOURCE /* realpath, mkdtemp, readlink */
#define _POSIX_C_SOURCE 200809L
#include "cli_cmds.h"
#include "cli_util.h"

#include <errno.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/resource.h>
#include <sys/time.h>
#include <sys/wait.h>
#include <unistd.h>

#include <jansson.h>

#include "subsim/runner.h"
#include "subsim_sweep/sweep.h"

static const char *SWEEP_HELP =
    "usage: subsim sweep SWEEP.yaml [--out DIR] [--jobs N] [--resume] [--keep trajectories]\n"
    "                    [--no-plots] [--quiet]\n"
    "       mpirun -n R subsim sweep SWEEP.yaml --out DIR      (built with MPI)\n"
    "\n"
    "Runs every case of a sweep file (format: subsim-sweep/1, docs/sweep.md): the scenario it\n"
    "names with the fixed overrides (set:, engine:, integrator:, dt:) and each combination of the\n"
    "grid: (full factorial), zip: (keys that move together) and samples: (lhs or random, seeded)\n"
    "parameters; any scenario key, one element of a vector key (initial.position_m[2]), engine,\n"
    "integrator, dt, condition and duration can be parameters. Writes into DIR (default\n"
    "results/<sweep name>/), complete or not at all (DIR.partial meanwhile):\n"
    "  sweep.csv     one row per run in run order: run, the parameters, status (ok | failed |\n"
    "                bad_input), the metrics, wall_time_s (last: the one column that depends on\n"
    "                the machine; the rest is byte-identical whatever --jobs or ranks)\n"
    "  sweep.json    the same with the resolved sweep and each failure's message\n"
    "  runs/NNNN/    summary.json and run.json (the run's record: hash of the resolved case,\n"
    "                status, metrics); trajectory.csv, tanks.csv only with --keep trajectories\n"
    "  plots/        each metric against each numeric parameter (lines per value of a second\n"
    "                one), heat maps over the first two parameters (gnuplot; sweep.gp)\n"
    "  report.md     parameters, metric ranges, plots, failures, the runs\n"
    "  timing.json   this execution's wall time, the runs' and the coordinator's share\n"
    "A run that fails numerically or whose combination is rejected is a row with its message.\n"
    "\n"
    "  --out DIR         results directory\n"
    "  --jobs N          N local workers (1 = in this process; N > 1 = N worker processes)\n"
    "  --resume          reuse the runs already complete in DIR.partial (a killed or interrupted\n"
    "                    sweep) or DIR, identified by the hash of the resolved case; only the\n"
    "                    runs that were in flight run again\n"
    "  --keep trajectories  keep each run's trajectory.csv and tanks.csv\n"
    "  --no-plots        skip the PNG plots\n"
    "  --quiet           no progress (a bar on a terminal, otherwise a line per 10 %)\n"
    "Under mpirun / srun rank 0 hands out the runs one at a time as ranks ask (and runs cases in\n"
    "a thread of its own); DIR must be on a file system every rank sees.\n"
    "Exit codes: 0 every run recorded (failed runs included), 2 bad sweep file or usage (the\n"
    "message names the file and line), 1 I/O failure, 130 interrupted (--resume goes on).\n";

/* summary.json numbers a run reports (the metrics a sweep may name) and the default metrics:
 * the deterministic ones (not wall_time_s, realtime_factor; not the parameters dt_s, condition) */
static const char *const KNOWN_METRICS[] = {
    "steps", "sim_time_s", "wall_time_s", "realtime_factor", "dt_s", "condition", "max_abs_pitch_deg",
    "max_abs_roll_deg", "max_abs_yaw_deg", "max_abs_pitch_rate_degps", "tank_share_iyy", "min_depth_m",
    "final_depth_m", "time_to_surface_s", "contact_steps", "max_penetration_m", "peak_contact_force_n",
    "final_contact_force_n", "final_net_buoyancy_n", "first_contact_time_s", "liftoff_time_s", NULL};
static const char *const DEFAULT_METRICS[] = {
    "max_abs_pitch_deg", "max_abs_roll_deg", "max_abs_yaw_deg", "max_abs_pitch_rate_degps", "tank_share_iyy",
    "min_depth_m", "final_depth_m", "time_to_surface_s", "steps", "sim_time_s", "contact_steps", "max_penetration_m",
    "peak_contact_force_n", "final_contact_force_n", "final_net_buoyancy_n", "first_contact_time_s", "liftoff_time_s",
    NULL};

static volatile sig_atomic_t g_sweep_stop = 0;
static void on_stop(int sig)
{
    (void)sig;
    g_sweep_stop = 1;
}

static int check_engine(void *user, const char *engine, const char *integ, char *msg, size_t n)
{
    (void)user;
    if (!ss_run_backend(engine)) {
        snprintf(msg, n, "'%s' is not available in this build (engines: %s)", engine, ss_run_backend_names());
        return -1;
    }
    if (integ && !ss_run_integrator_valid(engine, integ)) {
        snprintf(msg, n, "'%s' is not an integrator of engine %s (expected %s)", integ, engine,
                 ss_run_integrator_names(engine));
        return -1;
    }
    return 0;
}

typedef struct SweepUser {
    const char *scenario_path;
} SweepUser;

/* The run of one case: the runner layer's in-process entry point (ss_runner_run) into c->run_dir,
 * metrics from its summary.json. */
static ssStatus run_case(void *user, const ssSweepCase *c, ssSweepMetrics *out, ssError *err)
{
    const SweepUser *u = user;
    memset(out, 0, sizeof *out);
    char why[600];
    if (check_engine(NULL, c->engine, c->integrator, why, sizeof why) != 0) {
        err->status = SS_ERR_INVALID;
        snprintf(err->message, sizeof err->message, "%.250s", why);
        return SS_ERR_INVALID;
    }
    ssScenario *sc = malloc(sizeof *sc);
    if (!sc) {
        snprintf(err->message, sizeof err->message, "out of memory");
        return SS_ERR_NOMEM;
    }
    memcpy(sc, c->scenario, sizeof *sc);
    const char *integ = c->integrator;
    if (integ && !strcmp(c->engine, "ref")) { /* ref's integrator is the scenario's, as in run */
        sc->run.integrator = !strcmp(integ, "adaptive") ? SS_INTEGRATOR_ADAPTIVE : SS_INTEGRATOR_RK4;
        integ = NULL;
    }
    ssRunOptions ro = ss_default_run_options();
    ro.scenario_path = u->scenario_path;
    ro.engine = c->engine;
    ro.out_dir = c->run_dir;
    ro.integrator = integ;
    ro.force = 1; /* the sweep owns runs/ */
    ssRunSummary *s = malloc(sizeof *s);
    ssError rerr = {0};
    ssStatus st = s ? ss_runner_run(sc, &ro, NULL, s, &rerr) : ss_error_set(&rerr, SS_ERR_NOMEM, "run", "out of memory");
    const int rc = ss_run_exit_code(st);
    char msg[1024];
    if (st == SS_ERR_NUMERIC && s && s->failure[0]) snprintf(msg, sizeof msg, "numerical failure: %s", s->failure);
    else snprintf(msg, sizeof msg, "%s", rerr.message);
    free(s);
    free(sc);
    char p[1200];
    snprintf(p, sizeof p, "%s/summary.json", c->run_dir);
    ss_sweep_metrics_from_summary(p, out);
    if (!c->keep_trajectories) {
        snprintf(p, sizeof p, "%s/trajectory.csv", c->run_dir);
        remove(p);
        snprintf(p, sizeof p, "%s/tanks.csv", c->run_dir);
        remove(p);
    }
    if (rc == 0) return SS_OK;
    snprintf(err->message, sizeof err->message, "%.255s", msg);
    if (rc == 130) return SS_ERR_UNSUPPORTED;
    err->status = rc == 2 ? SS_ERR_INVALID : SS_ERR_NUMERIC;
    return err->status;
}

typedef struct SweepArgs {
    const char *path, *out;
    int jobs, resume, keep, plots, quiet, help;
} SweepArgs;

static int parse_args(int argc, char **argv, SweepArgs *a)
{
    memset(a, 0, sizeof *a);
    a->jobs = 1;
    a->plots = 1;
    for (int i = 1; i < argc; i++) {
        const char *o = argv[i];
        if (!strcmp(o, "--help") || !strcmp(o, "-h")) a->help = 1;
        else if (!strcmp(o, "--resume")) a->resume = 1;
        else if (!strcmp(o, "--quiet")) a->quiet = 1;
        else if (!strcmp(o, "--no-plots")) a->plots = 0;
        else if (!strcmp(o, "--out") || !strcmp(o, "--jobs") || !strcmp(o, "--keep")) {
            if (i + 1 >= argc) return cli_usage_error("sweep", "%s needs a value (see subsim sweep --help)", o);
            const char *v = argv[++i];
            if (!strcmp(o, "--out")) {
                if (!v[0]) return cli_usage_error("sweep", "--out: expected a directory, got ''");
                a->out = v;
            } else if (!strcmp(o, "--keep")) {
                if (strcmp(v, "trajectories")) return cli_usage_error("sweep", "--keep: expected 'trajectories', got '%s'", v);
                a->keep = 1;
            } else {
                char *e;
                errno = 0;
                long n = strtol(v, &e, 10);
                if (*e || errno || n < 1 || n > 256) return cli_usage_error("sweep", "--jobs: expected 1..256, got '%s'", v);
                a->jobs = (int)n;
            }
        } else if (o[0] == '-' && o[1]) {
            return cli_usage_error("sweep", "unknown option '%s' (see subsim sweep --help)", o);
        } else if (!a->path) {
            a->path = o;
        } else {
            return cli_usage_error("sweep", "unexpected argument '%s' (one sweep file)", o);
        }
    }
    if (!a->help && !a->path) return cli_usage_error("sweep", "expected a sweep file (see subsim sweep --help)");
    return CLI_OK;
}

/* Rank 0 reads the sweep file and the scenario, every rank gets them (MPI) and loads the sweep. */
static int load(const ssSweepComm *comm, const char *path, ssSweep **sw, char *scen_path, size_t spn)
{
    char *t = NULL, *s = NULL;
    size_t tl = 0, sl = 0, pl = 0;
    ssSweepError e;
    int bad = 0;
    memset(&e, 0, sizeof e);
    if (comm->rank == 0 && ss_sweep_read_texts(path, &t, &tl, &s, &sl, scen_path, spn, &e) != SS_OK) {
        fprintf(stderr, "subsim sweep: %s\n", e.message);
        bad = 1;
    }
    if (ss_sweep_comm_agree(comm, -bad) != 0) {
        free(t);
        free(s);
        return CLI_USAGE;
    }
    char *sp = scen_path;
    pl = strlen(scen_path) + 1;
    if (comm->rank != 0) sp = NULL;
    ss_sweep_comm_bcast(comm, &t, &tl);
    ss_sweep_comm_bcast(comm, &s, &sl);
    ss_sweep_comm_bcast(comm, &sp, &pl);
    if (comm->rank != 0) {
        snprintf(scen_path, spn, "%s", sp);
        free(sp);
    }
    ssSweepLoadOptions lo = {KNOWN_METRICS, DEFAULT_METRICS, check_engine, NULL};
    ssStatus st = ss_sweep_load_texts(t, tl, path, s, sl, scen_path, &lo, sw, &e);
    free(t);
    free(s);
    if (st != SS_OK) {
        if (comm->rank == 0) fprintf(stderr, "subsim sweep: %s\n", e.message);
        return st == SS_ERR_NOMEM ? CLI_FAILURE : CLI_USAGE;
    }
    return CLI_OK;
}

int cmd_sweep(int argc, char **argv)
{
    SweepArgs a;
    int prc = parse_args(argc, argv, &a);
    if (prc != CLI_OK) return prc;
    if (a.help) {
        fputs(SWEEP_HELP, stdout);
        return CLI_OK;
    }
    ssSweepComm comm;
    ss_sweep_comm_init(&comm, NULL, NULL);
    const char *ntasks = getenv("SLURM_NTASKS");
    if (comm.size == 1 && getenv("SLURM_STEP_ID") && ntasks && atoi(ntasks) > 1) {
        /* srun started tasks that are not one MPI job: each would run the whole sweep */
        ss_sweep_comm_finalize(&comm);
        return cli_usage_error("sweep", "started by srun as %s tasks that are not one MPI job (%s); use srun --mpi=pmix "
                               "(or pmi2) with an MPI build of subsim", ntasks,
                               ss_sweep_have_mpi() ? "no MPI process manager interface" : "this build has no MPI");
    }
    char scen_path[1024] = "";
    ssSweep *sw = NULL;
    int rc = load(&comm, a.path, &sw, scen_path, sizeof scen_path);
    if (rc != CLI_OK) {
        ss_sweep_comm_finalize(&comm);
        return rc;
    }
    if (comm.mpi && comm.size > 1 && a.jobs > 1 && comm.rank == 0 && !a.quiet)
        fprintf(stderr, "subsim sweep: under MPI every rank runs one case at a time; --jobs %d is not used\n", a.jobs);
    char out[1100];
    if (a.out) snprintf(out, sizeof out, "%s", a.out);
    else snprintf(out, sizeof out, "results/%s", ss_sweep_name(sw));
    struct sigaction sa;
    memset(&sa, 0, sizeof sa);
    sa.sa_handler = on_stop;
    sigemptyset(&sa.sa_mask);
    sigaction(SIGINT, &sa, NULL);
    sigaction(SIGTERM, &sa, NULL);
    SweepUser u = {scen_path};
    ssSweepExecOptions eo = {out, a.jobs, a.resume, a.keep, a.plots, a.quiet, isatty(STDERR_FILENO), run_case, &u,
                             &g_sweep_stop, a.path};
    if (comm.rank == 0 && !a.quiet)
        fprintf(stderr, "subsim sweep: %s, %d runs on %d %s -> %s\n", ss_sweep_name(sw), ss_sweep_run_count(sw),
                comm.size > 1 ? comm.size : a.jobs, comm.size > 1 ? "MPI ranks" : a.jobs > 1 ? "worker processes" : "worker",
                out);
    ssSweepStats st;
    ssError xe = {0};
    rc = ss_run_exit_code(ss_sweep_execute(sw, &comm, &eo, &st, &xe));
    if (comm.rank == 0) {
        if (rc != 0) fprintf(stderr, "subsim sweep: %s\n", xe.message);
        else if (!a.quiet)
            fprintf(stderr, "subsim sweep: %d runs (ok %d, failed %d, bad_input %d; %d reused, %d run) in %.2f s -> %s/\n",
                    st.runs, st.ok, st.failed, st.bad_input, st.reused, st.executed, st.wall_s, out);
    }
    ss_sweep_destroy(sw);
    ss_sweep_comm_finalize(&comm);
    return comm.rank == 0 ? rc : 0;
}

/* ---- subsim bench sweep ------------------------------------------------------------------- */

static double now_wall(void) { return cli_now(); }

/* Runs argv with stdout/stderr to /dev/null; the exit code, the wall time and (cpu != NULL) the
 * CPU time of the process and every descendant it waited for. */
static int spawn_wait_cpu(char *const argv[], double *wall, double *cpu)
{
    double t0 = now_wall();
    fflush(NULL);
    pid_t pid = fork();
    if (pid < 0) return -1;
    if (pid == 0) {
        if (!freopen("/dev/null", "w", stdout) || !freopen("/dev/null", "w", stderr)) _exit(126);
        execvp(argv[0], argv);
        _exit(127);
    }
    int st;
    struct rusage ru;
    while (wait4(pid, &st, 0, &ru) < 0)
        if (errno != EINTR) return -1;
    *wall = now_wall() - t0;
    if (cpu)
        *cpu = (double)ru.ru_utime.tv_sec + 1e-6 * (double)ru.ru_utime.tv_usec + (double)ru.ru_stime.tv_sec +
               1e-6 * (double)ru.ru_stime.tv_usec;
    return WIFEXITED(st) ? WEXITSTATUS(st) : -1;
}

static int spawn_wait(char *const argv[], double *wall) { return spawn_wait_cpu(argv, wall, NULL); }

static double json_num_file(const char *path, const char *key)
{
    json_error_t e;
    json_t *o = json_load_file(path, 0, &e);
    double v = o && json_is_number(json_object_get(o, key)) ? json_number_value(json_object_get(o, key)) : -1.0;
    json_decref(o);
    return v;
}

/* A sweep of n identical runs of the scenario (a parameter that changes nothing: stop.hold_s = 0
 * with stop.on_surface) or of tiny runs (the coordinator's and the case set-up's own cost). */
static int bench_sweep_file(const char *path, const char *scen, int n, int tiny)
{
    FILE *f = fopen(path, "w");
    if (!f) return -1;
    fprintf(f, "format: subsim-sweep/1\nname: bench_sweep\nscenario: '%s'\n", scen);
    if (tiny) fputs("set: {run.duration_s: 0.002, run.dt_s: 0.001}\n", f);
    fputs("grid:\n  stop.hold_s: [", f);
    for (int i = 0; i < n; i++) fprintf(f, "%s0", i ? ", " : "");
    fputs("]\n", f);
    return fclose(f) == 0 ? 0 : -1;
}

typedef struct BenchSweepRun {
    double wall;   /* the whole process (mpirun included) */
    double inner;  /* the sweep's own wall time (timing.json) */
    double record_s, final_write_s, run_wall_s;
    double cpu;    /* CPU time of the processes */
} BenchSweepRun;

static int bench_once(const char *self, const char *file, const char *dir, int jobs, int ranks, const char *mpirun,
                      BenchSweepRun *r)
{
    char js[16], rs[16], tp[1200];
    snprintf(js, sizeof js, "%d", jobs);
    snprintf(rs, sizeof rs, "%d", ranks);
    char *local[] = {(char *)self, "sweep", (char *)file, "--out", (char *)dir, "--jobs", js, "--quiet", "--no-plots", NULL};
    char *mpi[] = {(char *)mpirun, "--oversubscribe", "-n", rs, (char *)self, "sweep", (char *)file, "--out", (char *)dir,
                   "--quiet", "--no-plots", NULL};
    int rc = spawn_wait_cpu(ranks > 0 ? mpi : local, &r->wall, &r->cpu);
    if (rc != 0) return -1;
    snprintf(tp, sizeof tp, "%s/timing.json", dir);
    r->inner = json_num_file(tp, "wall_s");
    r->record_s = json_num_file(tp, "record_s");
    r->final_write_s = json_num_file(tp, "final_write_s");
    r->run_wall_s = json_num_file(tp, "run_wall_s");
    return r->inner > 0 ? 0 : -1;
}

/* The fastest of `reps` (the machine may be shared: the fastest is the least disturbed). */
static int bench_one(const char *self, const char *file, const char *dir, int jobs, int ranks, const char *mpirun,
                     BenchSweepRun *r, int reps)
{
    BenchSweepRun b = {0};
    for (int k = 0; k < reps; k++) {
        if (bench_once(self, file, dir, jobs, ranks, mpirun, &b) != 0) return -1;
        if (k == 0 || b.inner < r->inner) *r = b;
    }
    return 0;
}

int cmd_bench_sweep(int argc, char **argv)
{
    const char *scen = "scenarios/bb2_emergency_rise.yaml";
    int json = 0, n = 8, use_mpi = 1, reps = 3;
    for (int i = 1; i < argc; i++) {
        if (!strcmp(argv[i], "--json")) json = 1;
        else if (!strcmp(argv[i], "--no-mpi")) use_mpi = 0;
        else if (!strcmp(argv[i], "--runs") && i + 1 < argc) {
            n = atoi(argv[++i]);
            if (n < 2 || n > 10000) return cli_usage_error("bench sweep", "--runs: expected 2..10000, got '%s'", argv[i]);
        } else if (!strcmp(argv[i], "--repeat") && i + 1 < argc) {
            reps = atoi(argv[++i]);
            if (reps < 1 || reps > 20) return cli_usage_error("bench sweep", "--repeat: expected 1..20");
        } else if (!strcmp(argv[i], "--help") || !strcmp(argv[i], "-h")) {
            fputs("usage: subsim bench sweep [SCENARIO.yaml] [--runs N] [--repeat K] [--no-mpi] [--json]\n"
                  "Per-run overhead of subsim sweep against a solo subsim run of the same scenario (default\n"
                  "scenarios/bb2_emergency_rise.yaml), throughput with 1 and 2 local workers and with 1 and 2\n"
                  "MPI ranks (mpirun, when built with MPI), N runs each (default 8), and the coordinator's own\n"
                  "cost per run and for the final files (2000 tiny runs); each the fastest of K runs (default 3).\n"
                  "docs/sweep.md reads the figures.\n",
                  stdout);
            return CLI_OK;
        } else if (argv[i][0] != '-') scen = argv[i];
        else return cli_usage_error("bench sweep", "unknown option '%s'", argv[i]);
    }
    char self[1024], abs_scen[1100], tmpl[] = "/tmp/subsim-bench-sweep-XXXXXX";
    ssize_t sl = readlink("/proc/self/exe", self, sizeof self - 1);
    if (sl <= 0) return cli_failure("bench sweep", "cannot find the subsim binary (/proc/self/exe)");
    self[sl] = '\0';
    if (!realpath(scen, abs_scen)) return cli_usage_error("bench sweep", "%s: %s", scen, strerror(errno));
    char *tmp = mkdtemp(tmpl);
    if (!tmp) return cli_failure("bench sweep", "cannot create a temporary directory");
    char file[1200], tiny[1200], solo[1200], d[1300];
    snprintf(file, sizeof file, "%s/bench.yaml", tmp);
    snprintf(tiny, sizeof tiny, "%s/tiny.yaml", tmp);
    snprintf(solo, sizeof solo, "%s/solo", tmp);
    if (bench_sweep_file(file, abs_scen, n, 0) != 0 || bench_sweep_file(tiny, abs_scen, 2000, 1) != 0)
        return cli_failure("bench sweep", "cannot write in %s", tmp);
    if (geteuid() == 0) { /* OpenMPI refuses root without these */
        setenv("OMPI_ALLOW_RUN_AS_ROOT", "1", 1);
        setenv("OMPI_ALLOW_RUN_AS_ROOT_CONFIRM", "1", 1);
    }
    /* a solo run: the process, 3 times, the fastest */
    double solo_s = 1e30, solo_cpu = 1e30, w, cw;
    char *sa[] = {self, "run", abs_scen, "--no-plots", "--quiet", "--out", solo, NULL};
    for (int k = 0; k < 3; k++) {
        if (spawn_wait_cpu(sa, &w, &cw) != 0) return cli_failure("bench sweep", "subsim run %s failed", abs_scen);
        if (w < solo_s) solo_s = w;
        if (cw < solo_cpu) solo_cpu = cw;
    }
    snprintf(d, sizeof d, "%s/summary.json", solo);
    double solo_loop = json_num_file(d, "wall_time_s");
    BenchSweepRun j1 = {0}, j2 = {0}, m1 = {0}, m2 = {0}, tw = {0};
    double load[3] = {0, 0, 0};
    if (getloadavg(load, 3) < 1) load[0] = -1;
    int have_mpi = 0;
    snprintf(d, sizeof d, "%s/j1", tmp);
    if (bench_one(self, file, d, 1, 0, NULL, &j1, reps) != 0) return cli_failure("bench sweep", "the sweep with --jobs 1 failed");
    snprintf(d, sizeof d, "%s/j2", tmp);
    if (bench_one(self, file, d, 2, 0, NULL, &j2, reps) != 0) return cli_failure("bench sweep", "the sweep with --jobs 2 failed");
    if (use_mpi && ss_sweep_have_mpi()) {
        char d1[1300], d2[1300];
        snprintf(d1, sizeof d1, "%s/m1", tmp);
        snprintf(d2, sizeof d2, "%s/m2", tmp);
        have_mpi = bench_one(self, file, d1, 1, 1, "mpirun", &m1, reps) == 0 && bench_one(self, file, d2, 1, 2, "mpirun", &m2, reps) == 0;
    }
    snprintf(d, sizeof d, "%s/tiny", tmp);
    if (bench_one(self, tiny, d, 1, 0, NULL, &tw, 1) != 0) return cli_failure("bench sweep", "the sweep of tiny runs failed");
    char rm[1300];
    snprintf(rm, sizeof rm, "%s", tmp);
    char *ra[] = {"rm", "-rf", rm, NULL};
    spawn_wait(ra, &w);

    double per_run = j1.wall / n, overhead = 100.0 * (per_run / solo_s - 1.0);
    double overhead_cpu = 100.0 * (j1.cpu / n / solo_cpu - 1.0); /* robust on a loaded machine */
    double t_run = j1.run_wall_s / n;                       /* one run inside the sweep (wall) */
    double t_cpu = j1.cpu / n;                              /* what a dedicated core takes per run */
    double rec_us = 1e6 * tw.record_s / 2000.0;             /* rank 0 per record */
    double case_ms = 1e3 * (tw.inner - tw.run_wall_s - tw.final_write_s) / 2000.0; /* dispatch + resolve + record */
    double final10k = tw.final_write_s * 10000.0 / 2000.0;
    double est[2], cores[2] = {64, 1024};
    for (int k = 0; k < 2; k++) /* the waves of runs, the last one's tail, rank 0's final files */
        est[k] = 10000.0 * t_cpu / cores[k] + t_cpu + final10k;
    json_t *o = json_pack("{s:s, s:i, s:i, s:f, s:f, s:f, s:f, s:f, s:f, s:f, s:f}", "scenario", abs_scen, "runs", n,
                          "repeats", reps, "load_average_1min", load[0], "solo_run_process_cpu_s", solo_cpu,
                          "overhead_vs_solo_cpu_pct", overhead_cpu, "solo_run_process_s", solo_s,
                          "solo_run_loop_s", solo_loop, "sweep_per_run_s", per_run, "overhead_vs_solo_pct", overhead,
                          "run_in_sweep_s", t_run);
    /* on a shared machine the wall-clock speedup measures the scheduler's share (Linux autogroup:
     * the workers of one session share one group's CPU); the CPU time per run shows what two
     * free cores give: 2 x cpu(1 worker) / cpu(2 workers) */
    json_object_set_new(o, "local", json_pack("{s:f, s:f, s:f, s:f, s:f, s:f, s:f, s:f}", "jobs1_wall_s", j1.wall, "jobs2_wall_s",
                                              j2.wall, "jobs1_runs_per_s", n / j1.inner, "jobs2_runs_per_s", n / j2.inner,
                                              "speedup_2", j1.inner / j2.inner, "jobs1_cpu_per_run_s", j1.cpu / n,
                                              "jobs2_cpu_per_run_s", j2.cpu / n, "speedup_2_free_cores", 2.0 * j1.cpu / j2.cpu));
    if (have_mpi)
        json_object_set_new(o, "mpi", json_pack("{s:f, s:f, s:f, s:f, s:f, s:f, s:f, s:f, s:f}", "ranks1_wall_s", m1.wall,
                                                "ranks2_wall_s", m2.wall, "ranks1_sweep_s", m1.inner, "ranks2_sweep_s",
                                                m2.inner, "ranks1_runs_per_s", n / m1.inner, "speedup_2", m1.inner / m2.inner,
                                                "ranks1_cpu_per_run_s", m1.cpu / n, "ranks2_cpu_per_run_s", m2.cpu / n,
                                                "speedup_2_free_cores", 2.0 * m1.cpu / m2.cpu));
    else
        json_object_set_new(o, "mpi", json_null());
    json_object_set_new(o, "coordinator", json_pack("{s:i, s:f, s:f, s:f, s:f}", "tiny_runs", 2000, "record_us_per_run", rec_us,
                                                    "case_overhead_ms", case_ms, "final_write_s", tw.final_write_s,
                                                    "final_write_s_10000", final10k));
    json_object_set_new(o, "estimate_10000_runs", json_pack("{s:f, s:f, s:f, s:f}", "cores64_s", est[0], "cores1024_s", est[1],
                                                            "rank0_saturates_at_cores", t_cpu / (rec_us * 1e-6),
                                                            "run_cpu_s", t_cpu));
    if (json) return cli_json_print(o);
    printf("solo subsim run: %.3f s (run loop %.3f s, CPU %.3f s); in a sweep of %d: %.3f s per run (overhead %+.1f %%; "
           "CPU %.3f s per run, %+.1f %%)\n", solo_s, solo_loop, solo_cpu, n, per_run, overhead, j1.cpu / n, overhead_cpu);
    printf("local workers: 1: %.2f runs/s, 2: %.2f runs/s (%.2fx; CPU per run %.3f / %.3f s: %.2fx on free cores)\n",
           n / j1.inner, n / j2.inner, j1.inner / j2.inner, j1.cpu / n, j2.cpu / n, 2.0 * j1.cpu / j2.cpu);
    if (have_mpi)
        printf("MPI ranks: 1: %.2f runs/s, 2: %.2f runs/s (%.2fx; CPU per run %.3f / %.3f s: %.2fx on free cores; mpirun "
               "start-up %.2f s not counted)\n", n / m1.inner, n / m2.inner, m1.inner / m2.inner, m1.cpu / n, m2.cpu / n,
               2.0 * m1.cpu / m2.cpu, m2.wall - m2.inner);
    printf("coordinator: %.1f us per record, %.2f ms set-up per case, final files %.3f s for 2000 runs\n", rec_us, case_ms,
           tw.final_write_s);
    printf("10000 runs: %.0f s on 64 cores, %.1f s on 1024 cores\n", est[0], est[1]);
    json_decref(o);
    return CLI_OK;
}
