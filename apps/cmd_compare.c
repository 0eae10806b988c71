/* subsim compare: one scenario on every engine/integrator pair and time step, against the
 * reference's adaptive integrator as ground truth; compare.json, per-run trajectories, overlay
 * and error-vs-dt plots (gnuplot) and a Markdown report table. */
#define _POSIX_C_SOURCE 200809L
#include "cli_cmds.h"
#include "cli_util.h"

#include <jansson.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "runner.h"
#include "subsim_io/results.h"
#include "subsim_io/scenario_io.h"

static const char *COMPARE_HELP =
    "usage: subsim compare SCENARIO.yaml [--engines ref,ode,bullet] [--integrators rk4,adaptive,...]\n"
    "                      [--dt S[,S...]] [--condition 1|2|3] [--duration S] [--set KEY=VALUE ...]\n"
    "                      [--out DIR] [--no-plots] [--quiet]\n"
    "\n"
    "Runs the scenario on every engine/integrator pair at each time step and compares each run\n"
    "with the ground truth: the reference's adaptive integrator (Dormand-Prince 5(4), rtol 1e-10),\n"
    "sampled at a common output interval (0.05 s, or the scenario's output_dt_s if coarser) until\n"
    "its end time (it stops at surfacing like a run). Integrators: ref rk4 and adaptive, ode\n"
    "dworldstep (dWorldStep), bullet stepsimulation (stepSimulation, one substep). Default: every\n"
    "engine built in with its fixed-step integrator (ref rk4, ode dworldstep, bullet\n"
    "stepsimulation); engines not built in are skipped with a note. The adaptive integrator runs\n"
    "once, at the output interval and the ground truth's tolerances (it differs by 0: a check of\n"
    "the comparison itself). Each run is compared at the output times that fall on its steps\n"
    "(at least two are needed: e.g. dt 0.004 s is compared every 0.1 s).\n"
    "\n"
    "Writes, into DIR (default results/<scenario>/compare/), complete or not at all:\n"
    "  compare.json    ground_truth, runs [{engine, integrator, dt_s, max_abs_diff and rms_diff of\n"
    "                  z_m, pitch_deg, roll_deg, yaw_deg, u_mps, time_to_surface_s, wall_time_s,\n"
    "                  realtime_factor, ...}], convergence [{engine, integrator, order, ...}]: the\n"
    "                  least-squares slope of log max|dz| against log dt over the dt list\n"
    "  ground_truth.csv, runs/<engine>-<integrator>-dt<dt>.csv   t_s,z_m,pitch_deg,roll_deg,\n"
    "                  yaw_deg,u_mps at the compared output times\n"
    "  depth.png, pitch.png, roll.png, yaw.png, surge.png (all runs and the ground truth),\n"
    "  error_vs_dt.png (log axes), compare.gp (gnuplot), report.md (a Markdown table)\n"
    "\n"
    "  --engines LIST      engines to compare (default ref,ode,bullet)\n"
    "  --integrators LIST  rk4, adaptive, dworldstep, stepsimulation (default: each engine's\n"
    "                      fixed-step integrator)\n"
    "  --dt LIST           time steps, s (default the scenario's dt_s)\n"
    "  --condition N       the paper's mass condition 1, 2 or 3 (default the scenario's)\n"
    "  --duration S        simulated time, s\n"
    "  --set KEY=VALUE     override any scenario key\n"
    "  --no-plots          skip the PNG plots\n"
    "  --quiet             no notes on stderr\n"
    "Exit codes: 0 success, 2 bad input (nothing written), 1 numerical or I/O failure.\n";

#define CMP "compare"
#define MAX_DT CLI_MAX_DT
#define MAX_RUNS 64
#define GT_RTOL 1e-10
#define RAD2DEG (180.0 / 3.14159265358979323846)
#define NQ 5

static const char *QNAMES[NQ] = {"z_m", "pitch_deg", "roll_deg", "yaw_deg", "u_mps"};

/* One output sample: t, then z, pitch, roll, yaw, u. */
typedef struct Sample {
    double t, q[NQ];
} Sample;

typedef struct Pair {
    const char *engine, *integrator;
} Pair;

typedef struct Run {
    const char *engine, *integrator;
    double dt;
    Sample *s;               /* compared samples */
    long *k;                 /* their output-time index */
    long n;
    double max_d[NQ], rms_d[NQ];
    double tts;              /* NaN if not surfaced */
    double wall, sim_time;
    long steps;
    int failed;
    char failure[300];
    char csv[128];
} Run;

static void sample_of(const double *x, double t, Sample *s)
{
    double rpy[3];
    ss_quat_to_euler(x + 3, rpy);
    s->t = t;
    s->q[0] = x[2];
    s->q[1] = rpy[1] * RAD2DEG;
    s->q[2] = rpy[0] * RAD2DEG;
    s->q[3] = rpy[2] * RAD2DEG;
    s->q[4] = x[7];
}

/* World depth rate dz/dt of O. */
static double zdot_of(const double *x)
{
    double R[3][3];
    ss_quat_to_matrix(x + 3, R);
    return R[2][0] * x[7] + R[2][1] * x[8] + R[2][2] * x[9];
}

/* Time at which the cubic Hermite between (t0,z0,zd0) and (t1,z1,zd1) crosses zs. */
static double crossing(double t0, double z0, double zd0, double t1, double z1, double zd1, double zs)
{
    double h = t1 - t0, a = 0.0, b = 1.0;
    for (int it = 0; it < 60; it++) {
        double s = 0.5 * (a + b), s2 = s * s, s3 = s2 * s;
        double z = (2 * s3 - 3 * s2 + 1) * z0 + (s3 - 2 * s2 + s) * h * zd0 + (-2 * s3 + 3 * s2) * z1 +
                   (s3 - s2) * h * zd1;
        if (z > zs) a = s;
        else b = s;
    }
    return t0 + 0.5 * (a + b) * h;
}

static double wrap180(double d)
{
    while (d > 180.0) d -= 360.0;
    while (d < -180.0) d += 360.0;
    return d;
}

static int parse_list(const char *text, char items[][32], int max)
{
    int n = 0;
    const char *p = text;
    for (;;) {
        const char *c = strchr(p, ',');
        size_t len = c ? (size_t)(c - p) : strlen(p);
        if (n >= max || len == 0 || len >= 32) return -1;
        memcpy(items[n], p, len);
        items[n][len] = '\0';
        n++;
        if (!c) break;
        p = c + 1;
    }
    return n;
}

static const char *ENGINE_INTEG[][2] = {
    {"ref", "rk4"}, {"ref", "adaptive"}, {"ode", "dworldstep"}, {"bullet", "stepsimulation"}};
#define N_EI 4

static int known_integrator(const char *s)
{
    for (int i = 0; i < N_EI; i++)
        if (!strcmp(ENGINE_INTEG[i][1], s)) return 1;
    return 0;
}

/* Runs one engine: steps of dt, sampled at the output times on its steps up to the ground truth's
 * end (index kmax), then on until it surfaces when the ground truth did (for its time to surface). */
static int do_run(const ssScenario *base, const char *engine, const char *integ, double dt, double out_dt,
                  long kmax, int gt_surfaced, Run *r, char *msg, size_t mn)
{
    ssScenario *sc = malloc(sizeof *sc);
    if (!sc) {
        snprintf(msg, mn, "out of memory");
        return 1;
    }
    *sc = *base;
    int adaptive = !strcmp(integ, "adaptive");
    sc->run.integrator = adaptive ? SS_INTEGRATOR_ADAPTIVE : SS_INTEGRATOR_RK4;
    if (adaptive) sc->run.rtol = GT_RTOL;
    r->engine = engine;
    r->integrator = integ;
    r->dt = dt;
    r->tts = NAN;
    r->n = 0;
    r->s = malloc(sizeof(Sample) * (size_t)(kmax + 2));
    r->k = malloc(sizeof(long) * (size_t)(kmax + 2));
    const RunnerEngine *eng = runner_engine(engine);
    ssError err = {0};
    ssModel *model = r->s && r->k ? ss_model_create(sc, &err) : NULL;
    free(sc);
    if (!model) {
        snprintf(msg, mn, "%s", r->s && r->k ? err.message : "out of memory");
        return 1;
    }
    void *e = eng->create(model, &err);
    if (!e) {
        snprintf(msg, mn, "%s: %s", engine, err.message);
        ss_model_destroy(model);
        return 1;
    }
    const double T = (double)kmax * out_dt, dur = base->run.duration, zs = base->run.surfaced_depth;
    double t0 = cli_now();
    double tp = 0.0, zp = 0.0, zdp = 0.0;
    int have_prev = 0;
    for (long i = 0;; i++) {
        const double *x = eng->state(e);
        double t = eng->time(e);
        double zd = zdot_of(x);
        if (isnan(r->tts) && x[2] <= zs) {
            r->tts = have_prev ? crossing(tp, zp, zdp, t, x[2], zd, zs) : t;
        }
        double kr = t / out_dt;
        long k = (long)floor(kr + 0.5);
        if (k <= kmax && fabs(kr - (double)k) < 1e-6) {
            sample_of(x, t, &r->s[r->n]);
            r->k[r->n] = k;
            r->n++;
        }
        tp = t;
        zp = x[2];
        zdp = zd;
        have_prev = 1;
        int more = t < T - 1e-9 * (1.0 + T) ||
                   (gt_surfaced && base->run.stop_on_surface && isnan(r->tts) && t < dur - 1e-9 * (1.0 + dur));
        if (!more) break;
        if (eng->step(e, dt, &err) != SS_OK) {
            snprintf(r->failure, sizeof r->failure, "at t = %.6f s: %.200s", t, err.message);
            r->failed = 1;
            break;
        }
        r->steps++;
        const double *y = eng->state(e);
        int ok = 1;
        for (int j = 0; j < ss_model_state_size(model); j++) ok = ok && isfinite(y[j]);
        if (!ok) {
            snprintf(r->failure, sizeof r->failure, "the state is not finite at t = %.6f s", eng->time(e));
            r->failed = 1;
            break;
        }
        (void)i;
    }
    r->wall = cli_now() - t0;
    r->sim_time = eng->time(e);
    eng->destroy(e);
    ss_model_destroy(model);
    return 0;
}

static void diffs(Run *r, const Sample *gt)
{
    for (int q = 0; q < NQ; q++) {
        double mx = 0.0, ss = 0.0;
        for (long i = 0; i < r->n; i++) {
            double d = r->s[i].q[q] - gt[r->k[i]].q[q];
            if (q >= 1 && q <= 3) d = wrap180(d);
            d = fabs(d);
            mx = fmax(mx, d);
            ss += d * d;
        }
        r->max_d[q] = mx;
        r->rms_d[q] = r->n > 0 ? sqrt(ss / (double)r->n) : 0.0;
    }
}

static json_t *jnum(double v) { return isfinite(v) ? json_real(v) : json_null(); }

static int write_csv(const ssResultsDir *rd, const char *name, const Sample *s, long n)
{
    FILE *f = ss_results_open(rd, name);
    if (!f) return -1;
    fputs("t_s,z_m,pitch_deg,roll_deg,yaw_deg,u_mps\n", f);
    for (long i = 0; i < n; i++)
        fprintf(f, "%.6f,%.12g,%.12g,%.12g,%.12g,%.12g\n", s[i].t, s[i].q[0], s[i].q[1], s[i].q[2], s[i].q[3],
                s[i].q[4]);
    return fclose(f) == 0 ? 0 : -1;
}

/* Least-squares slope of log e against log dt over the runs of one pair with e > 0. */
static double pair_order(const Run *runs, int nr, const char *eng, const char *integ, int *npts)
{
    double sx = 0, sy = 0, sxx = 0, sxy = 0;
    int n = 0;
    for (int i = 0; i < nr; i++) {
        const Run *r = &runs[i];
        if (strcmp(r->engine, eng) || strcmp(r->integrator, integ) || r->failed || !(r->max_d[0] > 0)) continue;
        double x = log(r->dt), y = log(r->max_d[0]);
        sx += x; sy += y; sxx += x * x; sxy += x * y;
        n++;
    }
    *npts = n;
    double den = (double)n * sxx - sx * sx;
    if (n < 2 || !(fabs(den) > 1e-12)) return NAN;
    return ((double)n * sxy - sx * sy) / den;
}

static void shell_quote(char *out, size_t n, const char *s)
{
    size_t j = 0;
    if (j + 1 < n) out[j++] = '\'';
    for (; *s && j + 5 < n; s++) {
        if (*s == '\'') {
            memcpy(out + j, "'\\''", 4);
            j += 4;
        } else {
            out[j++] = *s;
        }
    }
    if (j + 1 < n) out[j++] = '\'';
    out[j] = '\0';
}

static int write_plots(const ssResultsDir *rd, const Run *runs, int nr, const Pair *pairs, int np,
                       const char *title, char *msg, size_t mn)
{
    /* error-vs-dt data: one block per pair */
    FILE *f = ss_results_open(rd, "error_vs_dt.dat");
    if (!f) {
        snprintf(msg, mn, "cannot write error_vs_dt.dat");
        return -1;
    }
    int blocks[MAX_RUNS], nb = 0;
    fputs("# dt_s max_abs_dz_m max_abs_dpitch_deg\n", f);
    for (int p = 0; p < np; p++) {
        int any = 0;
        for (int i = 0; i < nr; i++) {
            const Run *r = &runs[i];
            if (strcmp(r->engine, pairs[p].engine) || strcmp(r->integrator, pairs[p].integrator) || r->failed ||
                !(r->max_d[0] > 0))
                continue;
            fprintf(f, "%.9g %.9g %.9g\n", r->dt, r->max_d[0], r->max_d[1] > 0 ? r->max_d[1] : (double)NAN);
            any = 1;
        }
        if (any) {
            fputs("\n\n", f);
            blocks[nb++] = p;
        }
    }
    if (fclose(f) != 0) {
        snprintf(msg, mn, "cannot write error_vs_dt.dat");
        return -1;
    }
    f = ss_results_open(rd, "compare.gp");
    if (!f) {
        snprintf(msg, mn, "cannot write compare.gp");
        return -1;
    }
    static const char *png[NQ] = {"depth.png", "pitch.png", "roll.png", "yaw.png", "surge.png"};
    static const char *ylab[NQ] = {"depth of O, z (m)", "pitch (deg)", "roll (deg)", "yaw (deg)",
                                   "surge speed u (m/s)"};
    fprintf(f, "# subsim compare: overlay and error-vs-dt plots (run with gnuplot in this directory)\n"
               "set terminal pngcairo size 1000,650 noenhanced\nset datafile separator ','\n"
               "set grid\nset key outside right top\nset xlabel 't (s)'\n");
    for (int q = 0; q < NQ; q++) {
        fprintf(f, "set output '%s'\nset title '%s: %s'\nset ylabel '%s'\n", png[q], title, QNAMES[q], ylab[q]);
        if (q == 0) fputs("set yrange [*:*] reverse\n", f);
        fprintf(f, "plot 'ground_truth.csv' using 1:%d with lines lw 3 lc rgb '#000000' title 'ground truth (ref adaptive)'", q + 2);
        for (int i = 0; i < nr; i++)
            fprintf(f, ", \\\n     '%s' using 1:%d with lines lw 1.5 title '%s %s dt=%g'", runs[i].csv, q + 2,
                    runs[i].engine, runs[i].integrator, runs[i].dt);
        fputs("\n", f);
        if (q == 0) fputs("set yrange [*:*] noreverse\n", f);
    }
    if (nb > 0) {
        fprintf(f, "set output 'error_vs_dt.png'\nset datafile separator whitespace\nset logscale xy\n"
                   "set format x '%%g'\nset format y '%%.0e'\nset xlabel 'dt (s)'\nset ylabel 'max |dz| (m)'\n"
                   "set title '%s: error against the ground truth'\nplot ", title);
        for (int b = 0; b < nb; b++)
            fprintf(f, "%s'error_vs_dt.dat' index %d using 1:2 with linespoints lw 2 pt 7 title '%s %s'",
                    b ? ", \\\n     " : "", b, pairs[blocks[b]].engine, pairs[blocks[b]].integrator);
        fputs("\n", f);
    }
    if (fclose(f) != 0) {
        snprintf(msg, mn, "cannot write compare.gp");
        return -1;
    }
    char q[2400], cmd[5000];
    shell_quote(q, sizeof q, rd->partial_dir);
    snprintf(cmd, sizeof cmd, "cd %s && gnuplot compare.gp >/dev/null 2>gnuplot.log", q);
    int rc = system(cmd);
    if (rc != 0) {
        snprintf(msg, mn, "gnuplot failed or is missing (exit status %d; see gnuplot.log)", rc);
        return -1;
    }
    char lp[1200];
    ss_results_path(rd, "gnuplot.log", lp, sizeof lp);
    remove(lp);
    return 0;
}

static void fmt_num(char *b, size_t n, double v, const char *fmt)
{
    if (isfinite(v)) snprintf(b, n, fmt, v);
    else snprintf(b, n, "-");
}

int cmd_compare(int argc, char **argv)
{
    CompareArgs ca;
    char pmsg[1024];
    int prc = cli_parse_compare(argc, argv, &ca, pmsg, sizeof pmsg);
    if (prc != CLI_OK) {
        fprintf(stderr, "%s\n", pmsg);
        return prc;
    }
    if (ca.help) {
        fputs(COMPARE_HELP, stdout);
        return CLI_OK;
    }
    const char *engines_s = ca.engines, *integ_s = ca.integrators, *out = ca.out, *path = ca.path;
    int plots = ca.plots, quiet = ca.quiet;

    /* engines */
    char eng_items[8][32], int_items[8][32];
    int ne = parse_list(engines_s, eng_items, 8);
    if (ne < 0) return cli_usage_error(CMP, "--engines: expected a comma-separated list of ref, ode, bullet, got '%s'", engines_s);
    const char *engines[8];
    int n_eng = 0;
    for (int i = 0; i < ne; i++) {
        const char *nm = eng_items[i];
        if (strcmp(nm, "ref") && strcmp(nm, "ode") && strcmp(nm, "bullet"))
            return cli_usage_error(CMP, "--engines: unknown engine '%s' (expected ref, ode or bullet)", nm);
        int dup = 0;
        for (int j = 0; j < n_eng; j++) dup = dup || !strcmp(engines[j], nm);
        if (dup) continue;
        if (!runner_engine(nm)) {
            if (!quiet) fprintf(stderr, "subsim compare: note: engine '%s' is not built in (engines: %s); skipped\n", nm, runner_engine_names());
            continue;
        }
        engines[n_eng++] = runner_engine(nm)->name;
    }
    /* integrators */
    int ni = 0;
    if (integ_s) {
        ni = parse_list(integ_s, int_items, 8);
        if (ni < 0) return cli_usage_error(CMP, "--integrators: expected a comma-separated list, got '%s'", integ_s);
        for (int i = 0; i < ni; i++)
            if (!known_integrator(int_items[i]))
                return cli_usage_error(CMP, "--integrators: unknown integrator '%s' (expected rk4, adaptive, dworldstep or stepsimulation)", int_items[i]);
    }
    Pair pairs[8];
    int np = 0;
    for (int e = 0; e < n_eng; e++) {
        int found = 0;
        for (int k = 0; k < N_EI; k++) {
            if (strcmp(ENGINE_INTEG[k][0], engines[e])) continue;
            int want;
            if (integ_s) {
                want = 0;
                for (int i = 0; i < ni; i++) want = want || !strcmp(int_items[i], ENGINE_INTEG[k][1]);
            } else {
                want = strcmp(ENGINE_INTEG[k][1], "adaptive") != 0;
            }
            if (want) {
                pairs[np].engine = engines[e];
                pairs[np].integrator = ENGINE_INTEG[k][1];
                np++;
                found = 1;
            }
        }
        if (!found && !quiet)
            fprintf(stderr, "subsim compare: note: none of --integrators applies to engine '%s'; skipped\n", engines[e]);
    }
    if (np == 0)
        return cli_usage_error(CMP, "no engine/integrator pair to run (--engines %s%s%s; engines built in: %s)",
                               engines_s, integ_s ? ", --integrators " : "", integ_s ? integ_s : "",
                               runner_engine_names());

    /* scenario */
    static ssScenario sc;
    ssIoError ioe;
    memset(&ioe, 0, sizeof ioe);
    if (ss_scenario_load_file(path, ca.ov.sets, ca.ov.nsets, &sc, &ioe) != SS_OK) {
        fprintf(stderr, "subsim compare: %s\n", ioe.message);
        return CLI_USAGE;
    }
    cli_overrides_apply(&ca.ov, &sc);
    double out_dt = fmax(0.05, sc.run.output_dt);
    double dts[MAX_DT] = {0};
    int ndt = 0;
    if (ca.ov.ndt > 0) {
        for (int i = 0; i < ca.ov.ndt && i < MAX_DT; i++) dts[ndt++] = ca.ov.dt[i];
    } else {
        dts[ndt++] = sc.run.dt;
    }
    for (int i = 0; i < ndt; i++) {
        /* the runs are compared at the output times that fall on their steps: at least two */
        int aligned = 0;
        for (long k = 1; k <= (long)floor(sc.run.duration / out_dt + 1e-9) && aligned < 2; k++) {
            double r = (double)k * out_dt / dts[i];
            if (fabs(r - floor(r + 0.5)) < 1e-6 * fmax(1.0, r)) aligned++;
        }
        if (aligned < 2)
            return cli_usage_error(CMP, "--dt: %g s: fewer than two output times (every %g s) over %g s fall on its steps", dts[i], out_dt, sc.run.duration);
        if (dts[i] > 0.5 * sc.run.duration)
            return cli_usage_error(CMP, "--dt: %g s is longer than half the duration (%g s)", dts[i], sc.run.duration);
    }
    sc.run.dt = dts[0];
    if (ss_scenario_check(&sc, path, &ioe) != SS_OK) {
        fprintf(stderr, "subsim compare: %s\n", ioe.message);
        return CLI_USAGE;
    }
    char odir[1024];
    if (out) snprintf(odir, sizeof odir, "%s", out);
    else snprintf(odir, sizeof odir, "results/%s/compare", sc.name);

    /* ground truth */
    char msg[1024];
    ssScenario gsc = sc;
    gsc.run.integrator = SS_INTEGRATOR_ADAPTIVE;
    gsc.run.rtol = GT_RTOL;
    gsc.run.dt = out_dt;
    ssError err = {0};
    ssModel *gm = ss_model_create(&gsc, &err);
    if (!gm) {
        fprintf(stderr, "subsim compare: %s\n", err.message);
        return err.status == SS_ERR_INVALID ? CLI_USAGE : CLI_FAILURE;
    }
    ssSim *gs = ss_sim_create(gm, &err);
    if (!gs) {
        ss_model_destroy(gm);
        return cli_failure(CMP, "ground truth: %s", err.message);
    }
    long kcap = (long)ceil(sc.run.duration / out_dt + 1e-9) + 1;
    Sample *gt = malloc(sizeof(Sample) * (size_t)(kcap + 1));
    if (!gt) {
        ss_sim_destroy(gs);
        ss_model_destroy(gm);
        return cli_failure(CMP, "out of memory");
    }
    if (!quiet) fprintf(stderr, "subsim compare: %s: ground truth (ref adaptive, rtol %g, output every %g s)\n", sc.name, GT_RTOL, out_dt);
    double gt_tts = NAN, gsurf = NAN, w0 = cli_now(), tp = 0, zp = 0, zdp = 0;
    long kmax = 0;
    for (long k = 0;; k++) {
        const double *x = ss_sim_state(gs);
        double t = (double)k * out_dt, zd = zdot_of(x);
        sample_of(x, t, &gt[k]);
        kmax = k;
        if (isnan(gt_tts) && x[2] <= sc.run.surfaced_depth) {
            gt_tts = k > 0 ? crossing(tp, zp, zdp, t, x[2], zd, sc.run.surfaced_depth) : t;
            gsurf = t;
        }
        tp = t; zp = x[2]; zdp = zd;
        int last = k + 1 >= kcap || (double)(k + 1) * out_dt > sc.run.duration + 1e-9 ||
                   (sc.run.stop_on_surface && !isnan(gsurf) && t >= gsurf + sc.run.surfaced_hold - 1e-12);
        if (last) break;
        if (ss_sim_step(gs, out_dt, &err) != SS_OK) {
            free(gt);
            ss_sim_destroy(gs);
            ss_model_destroy(gm);
            return cli_failure(CMP, "ground truth failed at t = %.3f s: %s", t, err.message);
        }
    }
    double gt_wall = cli_now() - w0;
    long gacc = 0, grej = 0;
    ss_sim_counters(gs, &gacc, &grej);
    ss_sim_destroy(gs);
    ss_model_destroy(gm);
    const double T_end = (double)kmax * out_dt;

    /* runs */
    static Run runs[MAX_RUNS];
    int nr = 0, rc = CLI_OK;
    memset(runs, 0, sizeof runs);
    for (int p = 0; p < np; p++) {
        int adaptive = !strcmp(pairs[p].integrator, "adaptive");
        for (int d = 0; d < (adaptive ? 1 : ndt); d++) {
            double dt = adaptive ? out_dt : dts[d];
            int dup = 0;
            for (int i = 0; i < nr; i++)
                dup = dup || (runs[i].engine == pairs[p].engine && runs[i].integrator == pairs[p].integrator && runs[i].dt == dt);
            if (dup) continue;
            if (nr >= MAX_RUNS) {
                rc = cli_failure(CMP, "too many runs (max %d)", MAX_RUNS);
                goto cleanup;
            }
            Run *r = &runs[nr++];
            if (!quiet) fprintf(stderr, "subsim compare: %s %s dt %g s ...", pairs[p].engine, pairs[p].integrator, dt);
            if (do_run(&sc, pairs[p].engine, pairs[p].integrator, dt, out_dt, kmax, !isnan(gt_tts), r, msg, sizeof msg) != 0) {
                if (!quiet) fputc('\n', stderr);
                rc = cli_failure(CMP, "%s %s dt %g s: %s", r->engine, r->integrator, dt, msg);
                goto cleanup;
            }
            diffs(r, gt);
            snprintf(r->csv, sizeof r->csv, "runs/%s-%s-dt%g.csv", r->engine, r->integrator, dt);
            if (!quiet) {
                if (r->failed) fprintf(stderr, " FAILED: %s\n", r->failure);
                else fprintf(stderr, " max |dz| %.3g m, max |dpitch| %.3g deg, %.0fx real time\n", r->max_d[0], r->max_d[1],
                             r->wall > 0 ? r->sim_time / r->wall : 0.0);
            }
            if (r->failed) rc = CLI_FAILURE;
        }
    }

    /* output */
    ssResultsDir rd;
    if (ss_results_begin(&rd, odir, msg, sizeof msg) != 0) {
        rc = cli_failure(CMP, "%s", msg);
        goto cleanup;
    }
    {
        char rdir[1200];
        ss_results_path(&rd, "runs", rdir, sizeof rdir);
        int ok = ss_mkdirs(rdir) == 0 && write_csv(&rd, "ground_truth.csv", gt, kmax + 1) == 0;
        for (int i = 0; ok && i < nr; i++) ok = write_csv(&rd, runs[i].csv, runs[i].s, runs[i].n) == 0;
        if (!ok) {
            ss_results_abort(&rd);
            rc = cli_failure(CMP, "cannot write the trajectory files in %s", rd.partial_dir);
            goto cleanup;
        }
    }
    json_t *root = json_object();
    json_t *g = json_object();
    json_object_set_new(g, "engine", json_string("ref"));
    json_object_set_new(g, "integrator", json_string("adaptive"));
    json_object_set_new(g, "rtol", json_real(GT_RTOL));
    json_object_set_new(g, "atol", json_real(sc.run.atol));
    json_object_set_new(g, "output_dt_s", json_real(out_dt));
    json_object_set_new(g, "end_time_s", json_real(T_end));
    json_object_set_new(g, "samples", json_integer(kmax + 1));
    json_object_set_new(g, "surfaced", json_boolean(!isnan(gt_tts)));
    json_object_set_new(g, "time_to_surface_s", jnum(gt_tts));
    json_object_set_new(g, "final_depth_m", json_real(gt[kmax].q[0]));
    json_object_set_new(g, "steps_accepted", json_integer(gacc));
    json_object_set_new(g, "steps_rejected", json_integer(grej));
    json_object_set_new(g, "wall_time_s", json_real(gt_wall));
    json_object_set_new(g, "realtime_factor", jnum(gt_wall > 0 ? T_end / gt_wall : (double)NAN));
    json_object_set_new(g, "trajectory", json_string("ground_truth.csv"));
    json_object_set_new(root, "ground_truth", g);
    json_t *ja = json_array();
    for (int i = 0; i < nr; i++) {
        const Run *r = &runs[i];
        json_t *o = json_object(), *mx = json_object(), *rm = json_object();
        json_object_set_new(o, "engine", json_string(r->engine));
        json_object_set_new(o, "integrator", json_string(r->integrator));
        json_object_set_new(o, "dt_s", json_real(r->dt));
        for (int q = 0; q < NQ; q++) {
            json_object_set_new(mx, QNAMES[q], json_real(r->max_d[q]));
            json_object_set_new(rm, QNAMES[q], json_real(r->rms_d[q]));
        }
        json_object_set_new(o, "max_abs_diff", mx);
        json_object_set_new(o, "rms_diff", rm);
        json_object_set_new(o, "time_to_surface_s", jnum(r->tts));
        json_object_set_new(o, "wall_time_s", json_real(r->wall));
        json_object_set_new(o, "realtime_factor", jnum(r->wall > 0 ? r->sim_time / r->wall : (double)NAN));
        json_object_set_new(o, "time_to_surface_diff_s", jnum(r->tts - gt_tts));
        json_object_set_new(o, "steps", json_integer(r->steps));
        json_object_set_new(o, "sim_time_s", json_real(r->sim_time));
        json_object_set_new(o, "compared_samples", json_integer(r->n));
        json_object_set_new(o, "finite", json_boolean(!r->failed));
        json_object_set_new(o, "failure", r->failed ? json_string(r->failure) : json_null());
        json_object_set_new(o, "trajectory", json_string(r->csv));
        json_array_append_new(ja, o);
    }
    json_object_set_new(root, "runs", ja);
    json_t *jc = json_array();
    double orders[8];
    for (int p = 0; p < np; p++) {
        int npts = 0;
        orders[p] = pair_order(runs, nr, pairs[p].engine, pairs[p].integrator, &npts);
        json_t *o = json_object();
        json_object_set_new(o, "engine", json_string(pairs[p].engine));
        json_object_set_new(o, "integrator", json_string(pairs[p].integrator));
        json_object_set_new(o, "order", jnum(orders[p]));
        json_object_set_new(o, "quantity", json_string("max_abs_diff.z_m"));
        json_object_set_new(o, "points", json_integer(npts));
        json_array_append_new(jc, o);
    }
    json_object_set_new(root, "convergence", jc);
    json_object_set_new(root, "scenario", json_string(sc.name));
    json_object_set_new(root, "scenario_file", json_string(path));
    json_object_set_new(root, "condition", json_integer(sc.run.condition));
    json_object_set_new(root, "duration_s", json_real(sc.run.duration));
    {
        char jp[1200];
        ss_results_path(&rd, "compare.json", jp, sizeof jp);
        int jr = json_dump_file(root, jp, JSON_INDENT(2) | JSON_REAL_PRECISION(12) | JSON_PRESERVE_ORDER);
        json_decref(root);
        FILE *f = ss_results_open(&rd, "report.md");
        if (jr != 0 || !f) {
            if (f) fclose(f);
            ss_results_abort(&rd);
            rc = cli_failure(CMP, "cannot write compare.json / report.md in %s", rd.partial_dir);
            goto cleanup;
        }
        fprintf(f, "# %s: engines and integrators against the ground truth\n\n", sc.name);
        fprintf(f, "Ground truth: the reference's adaptive integrator (Dormand-Prince 5(4), rtol %g), "
                   "condition %d, compared every %g s over 0-%g s", GT_RTOL, (int)sc.run.condition, out_dt, T_end);
        if (!isnan(gt_tts)) fprintf(f, "; it surfaces at t = %.3f s.\n\n", gt_tts);
        else fprintf(f, "; it does not surface.\n\n");
        fputs("| engine | integrator | dt (s) | max \\|Δz\\| (m) | max \\|Δpitch\\| (deg) | time to surface (s) "
              "| real-time factor | order |\n|---|---|---:|---:|---:|---:|---:|---:|\n", f);
        for (int i = 0; i < nr; i++) {
            const Run *r = &runs[i];
            double ord = NAN;
            for (int p = 0; p < np; p++)
                if (!strcmp(pairs[p].engine, r->engine) && !strcmp(pairs[p].integrator, r->integrator)) ord = orders[p];
            char a[32], b[32], c[32], d[32], e[32];
            fmt_num(a, sizeof a, r->max_d[0], "%.3g");
            fmt_num(b, sizeof b, r->max_d[1], "%.3g");
            fmt_num(c, sizeof c, r->tts, "%.3f");
            fmt_num(d, sizeof d, r->wall > 0 ? r->sim_time / r->wall : (double)NAN, "%.0f");
            fmt_num(e, sizeof e, ord, "%.2f");
            fprintf(f, "| %s | %s | %g | %s | %s | %s | %s | %s |%s\n", r->engine, r->integrator, r->dt, a, b, c, d, e,
                    r->failed ? " (failed)" : "");
        }
        fputs("\nOrder: least-squares slope of log max |Δz| against log dt over the listed time steps.\n", f);
        if (fclose(f) != 0) {
            ss_results_abort(&rd);
            rc = cli_failure(CMP, "cannot write report.md in %s", rd.partial_dir);
            goto cleanup;
        }
    }
    if (plots) {
        char title[128];
        snprintf(title, sizeof title, "%s, condition %d", sc.name, (int)sc.run.condition);
        char pm[512];
        if (write_plots(&rd, runs, nr, pairs, np, title, pm, sizeof pm) != 0 && !quiet)
            fprintf(stderr, "subsim compare: warning: plots not written: %s\n", pm);
    }
    if (ss_results_commit(&rd, msg, sizeof msg) != 0) {
        rc = cli_failure(CMP, "%s", msg);
        goto cleanup;
    }
    if (!quiet) fprintf(stderr, "subsim compare: %d runs compared; results in %s/\n", nr, odir);
cleanup:
    for (int i = 0; i < nr; i++) {
        free(runs[i].s);
        free(runs[i].k);
    }
    free(gt);
    return rc;
}
