/* subsim compare: one scenario on every engine/integrator pair and time step, against the
 * reference's adaptive integrator as ground truth (free-motion scenarios) or against a baseline
 * run of the engines themselves (contact scenarios: the reference has no contact); compare.json,
 * per-run trajectories, overlay and error-vs-dt plots (gnuplot) and a Markdown report. */
#define _POSIX_C_SOURCE 200809L
#include "cli_cmds.h"
#include "cli_util.h"

#include <jansson.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cli_scenario.h"
#include "runner_view.h"
#include "subsim/runner.h"
#include "subsim_io/plots.h"
#include "subsim_io/results.h"
#include "subsim_io/scenario_find.h"
#include "subsim_io/scenario_io.h"

static const char *COMPARE_HELP =
    "usage: subsim compare SCENARIO [--engines ref,ode,bullet] [--integrators rk4,adaptive,...]\n"
    "                      [--dt S[,S...]] [--condition 1|2|3] [--duration S] [--set KEY=VALUE ...]\n"
    "                      [--out DIR] [--force] [--no-plots] [--quiet]\n"
    "SCENARIO: a file, or a name looked up as NAME.yaml in ./, ./scenarios/, share/subsim/scenarios/.\n"
    "\n"
    "Runs the scenario on every engine/integrator pair at each time step and compares the runs,\n"
    "sampled at a common output interval (0.05 s, or the scenario's output_dt_s if coarser):\n"
    "  free motion (no obstacles): with the ground truth, the reference's adaptive integrator\n"
    "    (Dormand-Prince 5(4), rtol 1e-10), until its end time (it stops at surfacing like a run);\n"
    "  contact scenarios (obstacles.ice / obstacles.seabed): the reference cannot run them (no\n"
    "    contact; skipped with a note, an error if it is the only engine), so the engines are\n"
    "    compared with each other: with the baseline, the finest-dt ode dworldstep run (else the\n"
    "    finest-dt run of the first pair), over the whole duration; compare.json and report.md\n"
    "    also give each run's contact statistics side by side.\n"
    "Integrators:\n"
    "  ref     rk4 (classical RK4), adaptive (runs once, at the output interval and the ground\n"
    "          truth's tolerances: it differs by 0, a check of the comparison itself)\n"
    "  ode     dworldstep (dWorldStep), quickstep (dWorldQuickStep, 20 SOR sweeps),\n"
    "          quickstep<N> (N = 1..10000 sweeps, e.g. quickstep50)\n"
    "  bullet  stepsimulation (stepSimulation(dt, 1, dt)), substeps<N> (N = 1..100: N internal\n"
    "          substeps of dt/N per step, stepSimulation(dt, N, dt/N); substeps1 = stepsimulation)\n"
    "Default: every engine built in with its fixed-step integrators (ref rk4, ode dworldstep and\n"
    "quickstep, bullet stepsimulation and substeps4); engines not built in are skipped with a note.\n"
    "Each run is compared at the output times that fall on its steps (at least two are needed:\n"
    "e.g. dt 0.004 s is compared every 0.1 s).\n"
    "\n"
    "Writes, into DIR (default results/<scenario>/compare/), complete or not at all:\n";
static const char *COMPARE_HELP_FILES =
    "  compare.json    ground_truth (null for a contact scenario) and baseline, runs [{engine,\n"
    "                  integrator, dt_s, max_abs_diff and rms_diff of z_m, pitch_deg, roll_deg,\n"
    "                  yaw_deg, u_mps, time_to_surface_s, wall_time_s, realtime_factor, ...,\n"
    "                  contact {max_penetration_m, peak_contact_force_n, final_contact_force_n,\n"
    "                  mean_contact_force_end_n (last 1 s), final_net_buoyancy_n,\n"
    "                  first_contact_time_s, liftoff_time_s, ...}}],\n"
    "                  convergence [{engine, integrator, order, ...}]: the least-squares slope of\n"
    "                  log max|dz| against log dt over the dt list (contact: between successive\n"
    "                  dts, self-convergence), iteration_error [QuickStep against dWorldStep at\n"
    "                  the same dt]\n"
    "  ground_truth.csv (free motion), runs/<engine>-<integrator>-dt<dt>.csv   t_s,z_m,pitch_deg,\n"
    "                  roll_deg,yaw_deg,u_mps (+ contact_force_n) at the compared output times\n"
    "  depth.png, pitch.png, roll.png, yaw.png, surge.png: every run over the reference, and\n"
    "                  below it log |difference| from the reference against t (plotdata/);\n"
    "                  a colour per engine/integrator, a dash per dt, in every plot\n"
    "  contact_force.png (contact: log axis and a zoom on the resting force, |net buoyancy|)\n"
    "  error_vs_dt.png (log axes, a marker per pair, guide slopes of order 1, 2, 4, the ground\n"
    "                  truth's accuracy), compare.gp (gnuplot), report.md (Markdown tables;\n"
    "                  an order at the ground truth's accuracy is shown as -)\n"
    "\n"
    "  --engines LIST      engines to compare (default ref,ode,bullet)\n"
    "  --integrators LIST  integrators (names above; each applies to the engines it belongs to;\n"
    "                      default: each engine's fixed-step integrators)\n"
    "  --dt LIST           time steps, s (default the scenario's dt_s)\n"
    "  --condition N       the paper's mass condition 1, 2 or 3 (default the scenario's)\n"
    "  --duration S        simulated time, s\n"
    "  --set KEY=VALUE     override any scenario key\n"
    "  --out DIR           the results directory (at most 1023 bytes; an existing one subsim did\n"
    "                      not write is refused, exit 2)\n"
    "  --force             replace DIR even when subsim did not write it\n"
    "  --no-plots          skip the PNG plots\n"
    "  --quiet             no notes on stderr\n"
    "Exit codes: 0 success, 2 bad input (nothing written), 1 numerical or I/O failure (a plot that\n"
    "cannot be written too: the tables stay).\n";

#define CMP "compare"
#define MAX_DT CLI_MAX_DT
#define MAX_RUNS 64
#define MAX_PAIRS 24
#define GT_RTOL 1e-10
#define RAD2DEG (180.0 / 3.14159265358979323846)
#define NQ 5

static const char *QNAMES[NQ] = {"z_m", "pitch_deg", "roll_deg", "yaw_deg", "u_mps"};

/* One output sample: t, then z, pitch, roll, yaw, u; the contact force (contact scenarios). */
typedef struct Sample {
    double t, q[NQ], fc;
} Sample;

typedef struct Pair {
    const char *engine, *integrator;
} Pair;

typedef struct Run {
    const char *engine, *integrator;
    char detail[96];         /* runner_integrator_describe */
    double dt;
    Sample *s;               /* samples on the output times */
    long *k;                 /* their output-time index */
    long n;
    long compared;           /* samples compared (those the reference has too) */
    double max_d[NQ], rms_d[NQ];
    double tts;              /* NaN if not surfaced */
    double wall, sim_time;
    long steps;
    int failed;
    char failure[300];
    char csv[128];
    /* contact scenarios */
    int contacts;            /* runner_engine_contacts: 1 contacts occurred, 0 none */
    ssContactStats cs;
    ssContactEvents ev;
    double fmean_last, window; /* mean contact force over the last `window` s of the run (a
                                  resting force: one step's sample can flicker, Bullet's does) */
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
    s->fc = 0.0;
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

static const char *ALL_ENGINES[3] = {"ref", "ode", "bullet"};

/* The default pairs: every fixed-step integrator (the adaptive one only on request). */
static const char *DEFAULT_PAIRS[][2] = {{"ref", "rk4"},
                                         {"ode", "dworldstep"},
                                         {"ode", "quickstep"},
                                         {"bullet", "stepsimulation"},
                                         {"bullet", "substeps4"}};
#define N_DEFAULT_PAIRS 5

/* An integrator of some engine (runner_integrator_valid), built in or not. */
static int known_integrator(const char *s)
{
    for (int i = 0; i < 3; i++)
        if (ss_run_integrator_valid(ALL_ENGINES[i], s)) return 1;
    return 0;
}

/* What do_run's observer keeps between steps. */
typedef struct RunWatch {
    Run *r;
    double out_dt, T, dur, zs;
    long kmax;
    int gt_surfaced, stop_on_surface;
    double tp, zp, zdp, fsum;
    long fn;
    int have_prev;
} RunWatch;

/* After every step (and at the start): the time to surface, the samples on the output times,
 * the resting contact force; a plain stop (1) once past the compared span (and surfaced when
 * the ground truth did). */
static int watch_step(void *user, const ssRunFrame *f, ssError *err)
{
    (void)err;
    RunWatch *w = user;
    Run *r = w->r;
    const double *x = f->x, t = f->t, zd = zdot_of(x);
    const double fc = f->contact ? f->contact->force : 0.0;
    if (isnan(r->tts) && x[2] <= w->zs) r->tts = w->have_prev ? crossing(w->tp, w->zp, w->zdp, t, x[2], zd, w->zs) : t;
    const double kr = t / w->out_dt;
    const long k = (long)floor(kr + 0.5);
    if (k <= w->kmax && fabs(kr - (double)k) < 1e-6) {
        sample_of(x, t, &r->s[r->n]);
        r->s[r->n].fc = fc;
        r->k[r->n] = k;
        r->n++;
    }
    if (f->contact && t > w->T - r->window + 1e-9 && t <= w->T + 1e-9) {
        w->fsum += fc;
        w->fn++;
    }
    w->tp = t;
    w->zp = x[2];
    w->zdp = zd;
    w->have_prev = 1;
    const int more = t < w->T - 1e-9 * (1.0 + w->T) ||
                     (w->gt_surfaced && w->stop_on_surface && isnan(r->tts) && t < w->dur - 1e-9 * (1.0 + w->dur));
    return more ? 0 : 1;
}

/* Runs one engine on the runner's loop: steps of dt, sampled at the output times on its steps up
 * to index kmax, then on until it surfaces when the ground truth did (for its time to surface).
 * Contact scenarios: the contact force at each sample, the contact events and the contact
 * statistics of the loop's summary. */
static int do_run(const ssScenario *base, const char *engine, const char *integ, double dt, double out_dt,
                  long kmax, int gt_surfaced, int contact, Run *r, char *msg, size_t mn)
{
    (void)contact;
    ssScenario *sc = malloc(sizeof *sc);
    ssRunSummary *sum = malloc(sizeof *sum);
    r->s = malloc(sizeof(Sample) * (size_t)(kmax + 2));
    r->k = malloc(sizeof(long) * (size_t)(kmax + 2));
    if (!sc || !sum || !r->s || !r->k) {
        free(sc);
        free(sum);
        snprintf(msg, mn, "out of memory");
        return 1;
    }
    *sc = *base;
    const int adaptive = !strcmp(integ, "adaptive");
    if (!strcmp(engine, "ref")) sc->run.integrator = adaptive ? SS_INTEGRATOR_ADAPTIVE : SS_INTEGRATOR_RK4;
    if (adaptive) sc->run.rtol = GT_RTOL;
    sc->run.dt = dt;
    sc->run.stop_on_surface = 0;              /* the observer decides when to stop */
    sc->run.output_dt = 2.0 * base->run.duration; /* no load-path samples in the loop */
    r->engine = engine;
    r->integrator = integ;
    ss_run_integrator_describe(engine, integ, r->detail, sizeof r->detail);
    r->dt = dt;
    r->tts = NAN;
    r->n = 0;
    RunWatch w = {r, out_dt, (double)kmax * out_dt, base->run.duration, base->run.surfaced_depth, kmax, gt_surfaced,
                  base->run.stop_on_surface, 0, 0, 0, 0, 0, 0};
    r->window = fmin(1.0, 0.25 * w.T);
    ssError err = {0};
    ssModel *model = ss_model_create(sc, &err);
    ssRunEngineOptions eo = ss_default_run_engine_options();
    eo.integrator = integ;
    ssRunEngine *e = model ? ss_run_engine_create(ss_run_backend(engine), model, &eo, &err) : NULL;
    if (!e) {
        snprintf(msg, mn, "%s%s%s", model ? engine : "", model ? ": " : "", err.message);
        ss_model_destroy(model);
        free(sc);
        free(sum);
        return 1;
    }
    const ssRunObserver obs = {&w, watch_step, NULL, watch_step, NULL};
    const ssStatus st = ss_runner_loop(e, sc, NULL, &obs, 1, sum, &err);
    if (st != SS_OK) {
        snprintf(r->failure, sizeof r->failure, "%.290s", sum->failure[0] ? sum->failure : err.message);
        r->failed = 1;
    }
    r->steps = sum->steps;
    r->wall = sum->wall_time;
    r->sim_time = ss_run_engine_time(e);
    r->fmean_last = w.fn > 0 ? w.fsum / (double)w.fn : (double)NAN;
    r->ev = sum->contact;
    r->cs = sum->contacts;
    r->contacts = sum->has_contacts;
    ss_run_engine_destroy(e);
    ss_model_destroy(model);
    free(sc);
    free(sum);
    return 0;
}

/* Differences from the reference samples ref[k] (have[k] nonzero where it has one; NULL: all). */
static void diffs(Run *r, const Sample *ref, const unsigned char *have)
{
    long m = 0;
    for (int q = 0; q < NQ; q++) {
        double mx = 0.0, ss = 0.0;
        m = 0;
        for (long i = 0; i < r->n; i++) {
            if (have && !have[r->k[i]]) continue;
            double d = r->s[i].q[q] - ref[r->k[i]].q[q];
            if (q >= 1 && q <= 3) d = wrap180(d);
            d = fabs(d);
            mx = fmax(mx, d);
            ss += d * d;
            m++;
        }
        r->max_d[q] = mx;
        r->rms_d[q] = m > 0 ? sqrt(ss / (double)m) : 0.0;
    }
    r->compared = m;
}

static json_t *jnum(double v) { return isfinite(v) ? json_real(v) : json_null(); }

static int write_csv(const ssResultsDir *rd, const char *name, const Sample *s, long n, int contact)
{
    FILE *f = ss_results_open(rd, name);
    if (!f) return -1;
    fputs(contact ? "t_s,z_m,pitch_deg,roll_deg,yaw_deg,u_mps,contact_force_n\n" : "t_s,z_m,pitch_deg,roll_deg,yaw_deg,u_mps\n", f);
    for (long i = 0; i < n; i++) {
        fprintf(f, "%.6f,%.12g,%.12g,%.12g,%.12g,%.12g", s[i].t, s[i].q[0], s[i].q[1], s[i].q[2], s[i].q[3], s[i].q[4]);
        if (contact) fprintf(f, ",%.9g", s[i].fc);
        fputc('\n', f);
    }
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

static long run_vs_run(const Run *a, const Run *b, double *dz, double *dpitch, double *dfc);

/* Self-convergence: the runs of one pair sorted by dt, d_i = max |dz| between the runs at dt_i and
 * the next finer dt_{i+1} (at their common output times); the least-squares slope of log d_i
 * against log dt_i (exact for a geometric dt list when the error is C dt^p). Needs 3 dts. */
static double pair_self_order(const Run *runs, int nr, const char *eng, const char *integ, int *npts)
{
    int idx[MAX_RUNS], m = 0;
    for (int i = 0; i < nr; i++)
        if (!strcmp(runs[i].engine, eng) && !strcmp(runs[i].integrator, integ) && !runs[i].failed) idx[m++] = i;
    for (int a = 1; a < m; a++) /* by dt, descending */
        for (int b = a; b > 0 && runs[idx[b]].dt > runs[idx[b - 1]].dt; b--) {
            int t = idx[b];
            idx[b] = idx[b - 1];
            idx[b - 1] = t;
        }
    double sx = 0, sy = 0, sxx = 0, sxy = 0;
    int n = 0;
    for (int i = 0; i + 1 < m; i++) {
        double dz, dp, dfc;
        if (run_vs_run(&runs[idx[i]], &runs[idx[i + 1]], &dz, &dp, &dfc) < 2 || !(dz > 0)) continue;
        double x = log(runs[idx[i]].dt), y = log(dz);
        sx += x; sy += y; sxx += x * x; sxy += x * y;
        n++;
    }
    *npts = n;
    double den = (double)n * sxx - sx * sx;
    if (n < 2 || !(fabs(den) > 1e-12)) return NAN;
    return ((double)n * sxy - sx * sy) / den;
}

/* The reference line of the overlay plots: the ground truth's CSV (free motion) or the baseline
 * run's (contact; that run is then not drawn twice). */
typedef struct PlotRef {
    const char *csv, *title;
    int skip_run;            /* index of the baseline run, -1 for none */
    int contact;             /* add contact_force.png */
    const char *description; /* the scenario's (plot titles) */
    double net_buoyancy;     /* contact: the baseline's final net buoyancy, N */
    double obstacle_depth[2];
    double floor_m;          /* 3 x the ground truth's error estimate (NaN: contact) */
    const Sample *ref;       /* the reference samples by output index (have[k]: present; NULL: all) */
    const unsigned char *have;
} PlotRef;

/* The plots (subsim_io/plots.h) from the runs: |differences| from the reference per sample,
 * the error against dt per pair. */
static int write_plots(const ssResultsDir *rd, const Run *runs, int nr, const Pair *pairs, int np,
                       const char *title, const PlotRef *pr, char *msg, size_t mn)
{
    ssComparePlotRun pruns[MAX_RUNS];
    ssComparePlotPair ppairs[MAX_PAIRS];
    double pdt[MAX_PAIRS][MAX_RUNS], perr[MAX_PAIRS][MAX_RUNS];
    char plabels[MAX_PAIRS][80], rlabels[MAX_RUNS][100];
    double *buf[MAX_RUNS] = {0};
    int n = 0, rc = -1;
    for (int p = 0; p < np; p++) {
        snprintf(plabels[p], sizeof plabels[p], "%s %s", pairs[p].engine, pairs[p].integrator);
        ppairs[p].label = plabels[p];
        ppairs[p].n = 0;
        ppairs[p].dt = pdt[p];
        ppairs[p].err = perr[p];
    }
    for (int i = 0; i < nr; i++) {
        const Run *r = &runs[i];
        int p = 0, dash = 0;
        while (p < np && !(pairs[p].engine == r->engine && !strcmp(pairs[p].integrator, r->integrator))) p++;
        for (int j = 0; j < nr; j++)
            if (runs[j].engine == r->engine && !strcmp(runs[j].integrator, r->integrator) && runs[j].dt < r->dt) dash++;
        if (p < np && !r->failed && r->max_d[0] > 0 && (pr->skip_run < 0 || i != pr->skip_run)) {
            pdt[p][ppairs[p].n] = r->dt;
            perr[p][ppairs[p].n++] = r->max_d[0];
        }
        if (i == pr->skip_run) continue;
        ssComparePlotRun *o = &pruns[n];
        snprintf(rlabels[n], sizeof rlabels[n], "%s %s dt=%g%s", r->engine, r->integrator, r->dt,
                 r->failed ? " (failed)" : "");
        o->csv = r->csv;
        o->pair = p;
        o->dash = dash;
        o->label = rlabels[n];
        o->n = 0;
        o->t = o->diff = NULL;
        buf[n] = malloc(sizeof(double) * (size_t)(r->n + 1) * (SS_COMPARE_PLOT_NQ + 1));
        if (!buf[n]) {
            snprintf(msg, mn, "out of memory");
            goto done;
        }
        double *t = buf[n], *d = buf[n] + r->n + 1;
        long m = 0;
        for (long k = 0; k < r->n; k++) {
            if (pr->have && !pr->have[r->k[k]]) continue;
            const Sample *g = &pr->ref[r->k[k]];
            t[m] = r->s[k].t;
            for (int q = 0; q < SS_COMPARE_PLOT_NQ; q++) {
                double dq = r->s[k].q[q] - g->q[q];
                d[m * SS_COMPARE_PLOT_NQ + q] = fabs(q >= 1 && q <= 3 ? wrap180(dq) : dq);
            }
            m++;
        }
        o->n = m;
        o->t = t;
        o->diff = d;
        n++;
    }
    ssComparePlotSpec spec = {title, pr->description, pr->csv, pr->title, pr->contact ? "baseline" : "ground truth",
                              pruns, n, ppairs, np, pr->contact, pr->net_buoyancy,
                              {pr->obstacle_depth[0], pr->obstacle_depth[1]}, pr->floor_m};
    ssError pe = {0};
    rc = ss_plot_compare(&spec, rd->partial_dir, &pe) == SS_OK ? 0 : -1;
    if (rc) snprintf(msg, mn, "%s", pe.message);
done:
    for (int i = 0; i < n + 1 && i < MAX_RUNS; i++) free(buf[i]);
    return rc;
}

static void fmt_num(char *b, size_t n, double v, const char *fmt)
{
    if (isfinite(v)) snprintf(b, n, fmt, v);
    else snprintf(b, n, "-");
}


/* The ground truth: the reference's adaptive integrator at rtol GT_RTOL, sampled every out_dt
 * until the duration (or surfacing, like a run). */
typedef struct GroundTruth {
    Sample *s;               /* kmax + 1 samples */
    long kmax;
    double tts, wall;        /* tts NaN if it does not surface */
    long accepted, rejected;
} GroundTruth;

/* The ground truth's samples, as an observer of the runner's loop: at the start and after every
 * step (of out_dt). */
typedef struct GtWatch {
    GroundTruth *g;
    double out_dt, zs, tp, zp, zdp;
    long kcap;
} GtWatch;

static int gt_sample(void *user, const ssRunFrame *f, ssError *err)
{
    (void)err;
    GtWatch *w = user;
    GroundTruth *g = w->g;
    const long k = f->step;
    if (k >= w->kcap) return 1;
    const double t = (double)k * w->out_dt, zd = zdot_of(f->x);
    sample_of(f->x, t, &g->s[k]);
    g->kmax = k;
    if (isnan(g->tts) && f->x[2] <= w->zs) g->tts = k > 0 ? crossing(w->tp, w->zp, w->zdp, t, f->x[2], zd, w->zs) : t;
    w->tp = t;
    w->zp = f->x[2];
    w->zdp = zd;
    return 0;
}

static int ground_truth(const ssScenario *sc, double out_dt, double rtol, GroundTruth *g)
{
    memset(g, 0, sizeof *g);
    g->tts = NAN;
    ssScenario gsc = *sc;
    gsc.run.integrator = SS_INTEGRATOR_ADAPTIVE;
    gsc.run.rtol = rtol;
    gsc.run.dt = out_dt;
    gsc.run.output_dt = 2.0 * sc->run.duration; /* samples by the observer, no load path between steps */
    ssError err = {0};
    ssModel *gm = ss_model_create(&gsc, &err);
    if (!gm) {
        fprintf(stderr, "subsim compare: %s\n", err.message);
        return err.status == SS_ERR_INVALID ? CLI_USAGE : CLI_FAILURE;
    }
    ssRunEngine *e = ss_run_engine_create(ss_run_backend("ref"), gm, NULL, &err);
    if (!e) {
        ss_model_destroy(gm);
        return cli_failure(CMP, "ground truth: %s", err.message);
    }
    GtWatch w = {g, out_dt, sc->run.surfaced_depth, 0, 0, 0, (long)ceil(sc->run.duration / out_dt + 1e-9) + 1};
    g->s = malloc(sizeof(Sample) * (size_t)(w.kcap + 1));
    ssRunSummary *sum = malloc(sizeof *sum);
    int rc = CLI_OK;
    if (!g->s || !sum) {
        rc = cli_failure(CMP, "out of memory");
    } else {
        const ssRunObserver obs = {&w, gt_sample, NULL, gt_sample, NULL};
        if (ss_runner_loop(e, &gsc, NULL, &obs, 1, sum, &err) != SS_OK)
            rc = cli_failure(CMP, "ground truth failed: %s", err.message);
        g->wall = sum->wall_time;
        ss_run_engine_counters(e, &g->accepted, &g->rejected);
    }
    if (rc != CLI_OK) {
        free(g->s);
        g->s = NULL;
    }
    free(sum);
    ss_run_engine_destroy(e);
    ss_model_destroy(gm);
    return rc;
}

/* Largest differences between two runs at their common output times: depth, pitch and contact
 * force. Returns the number of common samples. */
static long run_vs_run(const Run *a, const Run *b, double *dz, double *dpitch, double *dfc)
{
    long i = 0, j = 0, n = 0;
    *dz = *dpitch = *dfc = 0.0;
    while (i < a->n && j < b->n) {
        if (a->k[i] < b->k[j]) i++;
        else if (a->k[i] > b->k[j]) j++;
        else {
            *dz = fmax(*dz, fabs(a->s[i].q[0] - b->s[j].q[0]));
            *dpitch = fmax(*dpitch, fabs(wrap180(a->s[i].q[1] - b->s[j].q[1])));
            *dfc = fmax(*dfc, fabs(a->s[i].fc - b->s[j].fc));
            n++;
            i++;
            j++;
        }
    }
    return n;
}

static const char *obstacle_names(const ssScenario *sc)
{
    const ssObstaclesDef *o = &sc->obstacles;
    return o->ice.enabled && o->seabed.enabled ? "obstacles.ice, obstacles.seabed"
           : o->ice.enabled                    ? "obstacles.ice"
                                               : "obstacles.seabed";
}

/* Everything a comparison holds between its stages (parse, plan, run, analyse, report). */
typedef struct Compare {
    const char *engines_s, *integ_s, *out, *path;
    int plots, quiet, force;
    char spath[4200];        /* the scenario file (a name looked up by cli_scenario_path) */
    char desc[400];          /* the scenario's description (plot titles) */
    char int_items[8][32];   /* the --integrators items (pairs[].integrator points here) */
    Pair pairs[MAX_PAIRS];
    int np;
    ssScenario sc;
    double out_dt, dts[MAX_DT];
    int ndt;
    char odir[SS_RESULTS_PATH_MAX + 2];
    int contact;
    GroundTruth G;
    double gt_err_z, gt_err_pitch;
    long kmax;
    const Sample *gt;
    double gt_tts, T_end;
    Run runs[MAX_RUNS];
    int nr, bi;
    Sample *bref;
    unsigned char *bhave;
    const char *bwhy;
    double base_tts, gt_floor;
    int any_floor;
    double orders[MAX_PAIRS];
    int at_floor[MAX_PAIRS]; /* the pair's finest run is at the ground truth's accuracy */
    int any_failed;          /* a run failed (reported; exit code 1) */
} Compare;

/* parse: the engines and integrators into engine/integrator pairs */
static int compare_pairs(Compare *cm)
{
    /* engines */
    char eng_items[8][32];
    int ne = parse_list(cm->engines_s, eng_items, 8);
    if (ne < 0) return cli_usage_error(CMP, "--engines: expected a comma-separated list of ref, ode, bullet, got '%s'", cm->engines_s);
    const char *engines[8];
    int n_eng = 0;
    for (int i = 0; i < ne; i++) {
        const char *nm = eng_items[i];
        if (strcmp(nm, "ref") && strcmp(nm, "ode") && strcmp(nm, "bullet"))
            return cli_usage_error(CMP, "--engines: unknown engine '%s' (expected ref, ode or bullet)", nm);
        int dup = 0;
        for (int j = 0; j < n_eng; j++) dup = dup || !strcmp(engines[j], nm);
        if (dup) continue;
        if (!ss_run_backend(nm)) {
            if (!cm->quiet) fprintf(stderr, "subsim compare: note: engine '%s' is not built in (engines: %s); skipped\n", nm, ss_run_backend_names());
            continue;
        }
        engines[n_eng++] = ss_run_backend_name(ss_run_backend(nm));
    }
    /* integrators: each applies to the engines it belongs to (runner_integrator_valid) */
    int ni = 0;
    if (cm->integ_s) {
        ni = parse_list(cm->integ_s, cm->int_items, 8);
        if (ni < 0) return cli_usage_error(CMP, "--integrators: expected a comma-separated list of up to 8, got '%s'", cm->integ_s);
        for (int i = 0; i < ni; i++)
            if (!known_integrator(cm->int_items[i]))
                return cli_usage_error(CMP, "--integrators: unknown integrator '%s' (expected ref: %s; ode: %s; bullet: %s)",
                                       cm->int_items[i], ss_run_integrator_names("ref"), ss_run_integrator_names("ode"),
                                       ss_run_integrator_names("bullet"));
    }
    cm->np = 0;
    for (int e = 0; e < n_eng; e++) {
        int found = 0;
        const int nk = cm->integ_s ? ni : N_DEFAULT_PAIRS;
        for (int k = 0; k < nk; k++) {
            const char *in = cm->integ_s ? cm->int_items[k] : DEFAULT_PAIRS[k][1];
            if (cm->integ_s ? !ss_run_integrator_valid(engines[e], in) : strcmp(DEFAULT_PAIRS[k][0], engines[e]) != 0) continue;
            int dup = 0;
            for (int p = 0; p < cm->np; p++) dup = dup || (cm->pairs[p].engine == engines[e] && !strcmp(cm->pairs[p].integrator, in));
            found = 1;
            if (dup) continue;
            if (cm->np >= MAX_PAIRS) return cli_usage_error(CMP, "too many engine/integrator pairs (max %d)", MAX_PAIRS);
            cm->pairs[cm->np].engine = engines[e];
            cm->pairs[cm->np].integrator = in;
            cm->np++;
        }
        if (!found && !cm->quiet)
            fprintf(stderr, "subsim compare: note: none of --integrators applies to engine '%s' (%s); skipped\n", engines[e],
                    ss_run_integrator_names(engines[e]));
    }
    if (cm->np == 0)
        return cli_usage_error(CMP, "no engine/integrator pair to run (--engines %s%s%s; engines built in: %s)",
                               cm->engines_s, cm->integ_s ? ", --integrators " : "", cm->integ_s ? cm->integ_s : "",
                               ss_run_backend_names());

    return CLI_OK;
}

/* plan: the scenario, the time steps, the contact mode, the output directory */
static int compare_plan(Compare *cm, CompareArgs *ca)
{
    /* scenario */
    ssIoError ioe;
    memset(&ioe, 0, sizeof ioe);
    if (ss_scenario_load_file(cm->path, ca->ov.sets, ca->ov.nsets, &cm->sc, &ioe) != SS_OK) {
        fprintf(stderr, "subsim compare: %s\n", ioe.message);
        return CLI_USAGE;
    }
    cli_overrides_apply(&ca->ov, &cm->sc);
    cm->out_dt = fmax(0.05, cm->sc.run.output_dt);
    cm->ndt = 0;
    if (ca->ov.ndt > 0) {
        for (int i = 0; i < ca->ov.ndt && i < MAX_DT; i++) cm->dts[cm->ndt++] = ca->ov.dt[i];
    } else {
        cm->dts[cm->ndt++] = cm->sc.run.dt;
    }
    for (int i = 0; i < cm->ndt; i++) {
        /* the cm->runs are compared at the output times that fall on their steps: at least two */
        int aligned = 0;
        for (long k = 1; k <= (long)floor(cm->sc.run.duration / cm->out_dt + 1e-9) && aligned < 2; k++) {
            double r = (double)k * cm->out_dt / cm->dts[i];
            if (fabs(r - floor(r + 0.5)) < 1e-6 * fmax(1.0, r)) aligned++;
        }
        if (aligned < 2)
            return cli_usage_error(CMP, "--dt: %g s: fewer than two output times (every %g s) over %g s fall on its steps", cm->dts[i], cm->out_dt, cm->sc.run.duration);
        if (cm->dts[i] > 0.5 * cm->sc.run.duration)
            return cli_usage_error(CMP, "--dt: %g s is longer than half the duration (%g s)", cm->dts[i], cm->sc.run.duration);
    }
    cm->sc.run.dt = cm->dts[0];
    if (ss_scenario_check(&cm->sc, cm->path, &ioe) != SS_OK) {
        fprintf(stderr, "subsim compare: %s\n", ioe.message);
        return CLI_USAGE;
    }
    char sname[sizeof cm->sc.name];
    ss_results_dirname(cm->sc.name, sname, sizeof sname);
    ss_scenario_description(cm->path, cm->desc, sizeof cm->desc);
    int ow = cm->out ? snprintf(cm->odir, sizeof cm->odir, "%s", cm->out)
                     : snprintf(cm->odir, sizeof cm->odir, "results/%s/compare", sname);
    if (ow < 0 || (size_t)ow > SS_RESULTS_PATH_MAX)
        return cli_usage_error(CMP, "--out: %d bytes long, over the limit of %d bytes", ow, SS_RESULTS_PATH_MAX);
    ssError te = {0};
    if (ss_results_check_target(cm->odir, cm->force ? SS_RESULTS_REPLACE_ANY : 0, &te) != SS_OK)
        return cli_usage_error(CMP, "%s%s", cm->out ? "--out: " : "", te.message);


    /* a cm->contact scenario: the engines against each other (the reference has no cm->contact) */
    cm->contact = SS_SCENARIO_HAS_OBSTACLES(&cm->sc);
    if (cm->contact) {
        int kept = 0, dropped = 0;
        for (int p = 0; p < cm->np; p++) {
            if (strcmp(cm->pairs[p].engine, "ref")) cm->pairs[kept++] = cm->pairs[p];
            else dropped++;
        }
        if (kept == 0)
            return cli_usage_error(CMP, "scenario '%s' has obstacles (%s): a contact scenario, which engine ref cannot run "
                                   "(it has no contact, so there is no ground truth either); use --engines ode,bullet: "
                                   "the engines are then compared with each other", cm->sc.name, obstacle_names(&cm->sc));
        if (dropped && !cm->quiet)
            fprintf(stderr, "subsim compare: note: '%s' is a contact scenario (%s): engine ref (no contact) skipped; the "
                            "engines are compared with each other\n", cm->sc.name, obstacle_names(&cm->sc));
        cm->np = kept;
    }

    return CLI_OK;
}

/* run: the ground truth (free motion) or the common end time (contact) */
static int compare_ground_truth(Compare *cm)
{
    cm->gt_err_z = 0.0, cm->gt_err_pitch = 0.0;
    memset(&cm->G, 0, sizeof cm->G);
    cm->G.tts = NAN;
    if (!cm->contact) {
        if (!cm->quiet) fprintf(stderr, "subsim compare: %s: ground truth (ref adaptive, rtol %g, output every %g s)\n", cm->sc.name, GT_RTOL, cm->out_dt);
        int grc = ground_truth(&cm->sc, cm->out_dt, GT_RTOL, &cm->G);
        if (grc != CLI_OK) return grc;
        /* its own accuracy: the largest difference from a second run at a tenth of the tolerance */
        GroundTruth G2;
        grc = ground_truth(&cm->sc, cm->out_dt, 0.1 * GT_RTOL, &G2);
        if (grc != CLI_OK) {
            free(cm->G.s);
            return grc;
        }
        for (long k = 0; k <= cm->G.kmax && k <= G2.kmax; k++) {
            cm->gt_err_z = fmax(cm->gt_err_z, fabs(cm->G.s[k].q[0] - G2.s[k].q[0]));
            cm->gt_err_pitch = fmax(cm->gt_err_pitch, fabs(wrap180(cm->G.s[k].q[1] - G2.s[k].q[1])));
        }
        free(G2.s);
    } else {
        cm->G.kmax = (long)floor(cm->sc.run.duration / cm->out_dt + 1e-9);
        if (!cm->quiet) fprintf(stderr, "subsim compare: %s: contact scenario, engines compared with each other every %g s over %g s\n",
                            cm->sc.name, cm->out_dt, (double)cm->G.kmax * cm->out_dt);
    }
    cm->kmax = cm->G.kmax;
    cm->gt = cm->G.s;
    cm->gt_tts = cm->G.tts;
    cm->T_end = (double)cm->kmax * cm->out_dt;

    return CLI_OK;
}

/* run: every engine/integrator pair at every time step on the runner's loop; contact: the
 * baseline */
static int compare_runs(Compare *cm)
{
    char msg[1024];
    int rc = CLI_OK;
    /* cm->runs */
    cm->nr = 0, rc = CLI_OK, cm->bi = -1;
    cm->bref = NULL;
    cm->bhave = NULL;
    cm->bwhy = NULL;
    memset(cm->runs, 0, sizeof cm->runs);
    for (int p = 0; p < cm->np; p++) {
        int adaptive = !strcmp(cm->pairs[p].integrator, "adaptive");
        for (int d = 0; d < (adaptive ? 1 : cm->ndt); d++) {
            double dt = adaptive ? cm->out_dt : cm->dts[d];
            int dup = 0;
            for (int i = 0; i < cm->nr; i++)
                dup = dup || (cm->runs[i].engine == cm->pairs[p].engine && cm->runs[i].integrator == cm->pairs[p].integrator && cm->runs[i].dt == dt);
            if (dup) continue;
            if (cm->nr >= MAX_RUNS) {
                rc = cli_failure(CMP, "too many runs (max %d)", MAX_RUNS);
                return rc;
            }
            Run *r = &cm->runs[cm->nr++];
            if (!cm->quiet) fprintf(stderr, "subsim compare: %s %s dt %g s ...", cm->pairs[p].engine, cm->pairs[p].integrator, dt);
            if (do_run(&cm->sc, cm->pairs[p].engine, cm->pairs[p].integrator, dt, cm->out_dt, cm->kmax, !isnan(cm->gt_tts), cm->contact, r, msg,
                       sizeof msg) != 0) {
                if (!cm->quiet) fputc('\n', stderr);
                rc = cli_failure(CMP, "%s %s dt %g s: %s", r->engine, r->integrator, dt, msg);
                return rc;
            }
            if (!cm->contact) diffs(r, cm->gt, NULL);
            snprintf(r->csv, sizeof r->csv, "runs/%s-%s-dt%g.csv", r->engine, r->integrator, dt);
            if (!cm->quiet) {
                if (r->failed) fprintf(stderr, " FAILED: %s\n", r->failure);
                else if (cm->contact)
                    fprintf(stderr, " max penetration %.2f mm, peak contact force %.0f N, mean at the end %.1f N (net buoyancy %.1f N), %.0fx real time\n",
                            1e3 * r->cs.max_penetration, r->cs.peak_contact_force, r->fmean_last,
                            r->cs.final_net_buoyancy, r->wall > 0 ? r->sim_time / r->wall : 0.0);
                else fprintf(stderr, " max |dz| %.3g m, max |dpitch| %.3g deg, %.0fx real time\n", r->max_d[0], r->max_d[1],
                             r->wall > 0 ? r->sim_time / r->wall : 0.0);
            }
            if (r->failed) cm->any_failed = 1;
        }
    }
    if (cm->contact) {
        /* the baseline: the finest-dt ode dworldstep run, else the finest-dt run of the first pair */
        for (int i = 0; i < cm->nr; i++)
            if (!cm->runs[i].failed && !strcmp(cm->runs[i].engine, "ode") && !strcmp(cm->runs[i].integrator, "dworldstep") &&
                (cm->bi < 0 || cm->runs[i].dt < cm->runs[cm->bi].dt))
                cm->bi = i;
        cm->bwhy = "the finest-dt ode dworldstep run: dWorldStep solves ODE's contact LCP exactly";
        for (int p = 0; cm->bi < 0 && p < cm->np; p++) {
            for (int i = 0; i < cm->nr; i++)
                if (!cm->runs[i].failed && cm->runs[i].engine == cm->pairs[p].engine && cm->runs[i].integrator == cm->pairs[p].integrator &&
                    (cm->bi < 0 || cm->runs[i].dt < cm->runs[cm->bi].dt))
                    cm->bi = i;
            cm->bwhy = "the finest-dt run of the first engine/integrator pair that ran (no ode dworldstep run)";
        }
        if (cm->bi < 0) {
            rc = cli_failure(CMP, "every run failed: nothing to compare");
            return rc;
        }
        cm->bref = calloc((size_t)cm->kmax + 1, sizeof *cm->bref);
        cm->bhave = calloc((size_t)cm->kmax + 1, 1);
        if (!cm->bref || !cm->bhave) {
            rc = cli_failure(CMP, "out of memory");
            return rc;
        }
        for (long i = 0; i < cm->runs[cm->bi].n; i++) {
            cm->bref[cm->runs[cm->bi].k[i]] = cm->runs[cm->bi].s[i];
            cm->bhave[cm->runs[cm->bi].k[i]] = 1;
        }
        for (int i = 0; i < cm->nr; i++) diffs(&cm->runs[i], cm->bref, cm->bhave);
        if (!cm->quiet)
            fprintf(stderr, "subsim compare: baseline: %s %s dt %g s (%s)\n", cm->runs[cm->bi].engine, cm->runs[cm->bi].integrator,
                    cm->runs[cm->bi].dt, cm->bwhy);
    }
    cm->base_tts = cm->contact ? cm->runs[cm->bi].tts : cm->gt_tts;

    return rc;
}

/* analyse: compare.json's content (runs, convergence orders, QuickStep's iteration error) */
static json_t *compare_analyse(Compare *cm)
{
    json_t *root = json_object();
    json_object_set_new(root, "mode", json_string(cm->contact ? "contact" : "free"));
    if (!cm->contact) {
        json_t *g = json_object();
        json_object_set_new(g, "engine", json_string("ref"));
        json_object_set_new(g, "integrator", json_string("adaptive"));
        json_object_set_new(g, "rtol", json_real(GT_RTOL));
        json_object_set_new(g, "atol", json_real(cm->sc.run.atol));
        json_object_set_new(g, "output_dt_s", json_real(cm->out_dt));
        json_object_set_new(g, "end_time_s", json_real(cm->T_end));
        json_object_set_new(g, "samples", json_integer(cm->kmax + 1));
        json_object_set_new(g, "surfaced", json_boolean(!isnan(cm->gt_tts)));
        json_object_set_new(g, "time_to_surface_s", jnum(cm->gt_tts));
        json_object_set_new(g, "final_depth_m", json_real(cm->gt[cm->kmax].q[0]));
        json_object_set_new(g, "steps_accepted", json_integer(cm->G.accepted));
        json_object_set_new(g, "steps_rejected", json_integer(cm->G.rejected));
        json_object_set_new(g, "wall_time_s", json_real(cm->G.wall));
        json_object_set_new(g, "realtime_factor", jnum(cm->G.wall > 0 ? cm->T_end / cm->G.wall : (double)NAN));
        json_object_set_new(g, "trajectory", json_string("ground_truth.csv"));
        json_t *ge = json_object();
        json_object_set_new(ge, "z_m", json_real(cm->gt_err_z));
        json_object_set_new(ge, "pitch_deg", json_real(cm->gt_err_pitch));
        json_object_set_new(ge, "method", json_string("largest difference from a second ground truth at rtol 1e-11"));
        json_object_set_new(g, "error_estimate", ge);
        json_object_set_new(root, "ground_truth", g);
    } else {
        json_object_set_new(root, "ground_truth", json_null());
    }
    {
        json_t *b = json_object();
        if (cm->contact) {
            json_object_set_new(b, "engine", json_string(cm->runs[cm->bi].engine));
            json_object_set_new(b, "integrator", json_string(cm->runs[cm->bi].integrator));
            json_object_set_new(b, "dt_s", json_real(cm->runs[cm->bi].dt));
            json_object_set_new(b, "integrator_detail", json_string(cm->runs[cm->bi].detail));
            json_object_set_new(b, "choice", json_string(cm->bwhy));
            json_object_set_new(b, "trajectory", json_string(cm->runs[cm->bi].csv));
        } else {
            json_object_set_new(b, "engine", json_string("ref"));
            json_object_set_new(b, "integrator", json_string("adaptive"));
            json_object_set_new(b, "dt_s", json_real(cm->out_dt));
            json_object_set_new(b, "integrator_detail", json_string("Dormand-Prince 5(4), adaptive step, rtol 1e-10"));
            json_object_set_new(b, "choice", json_string("the ground truth"));
            json_object_set_new(b, "trajectory", json_string("ground_truth.csv"));
        }
        json_object_set_new(b, "output_dt_s", json_real(cm->out_dt));
        json_object_set_new(b, "end_time_s", json_real(cm->T_end));
        json_object_set_new(root, "baseline", b);
    }
    json_t *ja = json_array();
    for (int i = 0; i < cm->nr; i++) {
        const Run *r = &cm->runs[i];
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
        json_object_set_new(o, "integrator_detail", json_string(r->detail));
        json_object_set_new(o, "baseline", json_boolean(cm->contact && i == cm->bi));
        json_object_set_new(o, "time_to_surface_diff_s", jnum(r->tts - cm->base_tts));
        json_object_set_new(o, "steps", json_integer(r->steps));
        json_object_set_new(o, "sim_time_s", json_real(r->sim_time));
        json_object_set_new(o, "compared_samples", json_integer(r->compared));
        json_object_set_new(o, "finite", json_boolean(!r->failed));
        json_object_set_new(o, "failure", r->failed ? json_string(r->failure) : json_null());
        json_object_set_new(o, "trajectory", json_string(r->csv));
        if (cm->contact) {
            json_t *c = json_object();
            json_object_set_new(c, "contact_steps", json_integer(r->cs.contact_steps));
            json_object_set_new(c, "max_penetration_m", json_real(r->cs.max_penetration));
            json_object_set_new(c, "peak_contact_force_n", json_real(r->cs.peak_contact_force));
            json_object_set_new(c, "final_contact_force_n", json_real(r->cs.final_contact_force));
            json_object_set_new(c, "final_net_buoyancy_n", json_real(r->cs.final_net_buoyancy));
            json_object_set_new(c, "mean_contact_force_end_n", jnum(r->fmean_last));
            json_object_set_new(c, "mean_window_s", json_real(r->window));
            json_object_set_new(c, "mean_force_over_net_buoyancy",
                                jnum(fabs(r->cs.final_net_buoyancy) > 0 ? r->fmean_last / fabs(r->cs.final_net_buoyancy)
                                                                        : (double)NAN));
            json_object_set_new(c, "first_contact_time_s", jnum(r->ev.first_contact_s));
            json_object_set_new(c, "liftoff_time_s", jnum(r->ev.liftoff_s));
            json_object_set_new(o, "contact", c);
        }
        json_array_append_new(ja, o);
    }
    json_object_set_new(root, "runs", ja);
    /* free motion: errors within 3x the ground truth's own error estimate measure it too */
    cm->gt_floor = 3.0 * cm->gt_err_z;
    cm->any_floor = 0;
    json_t *jc = json_array();
    for (int p = 0; p < cm->np; p++) {
        int npts = 0;
        int nself = 0;
        double vs = pair_order(cm->runs, cm->nr, cm->pairs[p].engine, cm->pairs[p].integrator, &npts);
        double self = pair_self_order(cm->runs, cm->nr, cm->pairs[p].engine, cm->pairs[p].integrator, &nself);
        /* free motion: against the ground truth; cm->contact: self-convergence (a baseline of another
         * engine or integrator differs by its model, not by dt) */
        cm->orders[p] = cm->contact ? self : vs;
        json_t *o = json_object();
        json_object_set_new(o, "engine", json_string(cm->pairs[p].engine));
        json_object_set_new(o, "integrator", json_string(cm->pairs[p].integrator));
        json_object_set_new(o, "order", jnum(cm->orders[p]));
        json_object_set_new(o, "quantity", json_string("max_abs_diff.z_m"));
        json_object_set_new(o, "against", json_string(cm->contact ? "self" : "ground_truth"));
        json_object_set_new(o, "points", json_integer(cm->contact ? nself : npts));
        json_object_set_new(o, cm->contact ? "order_vs_baseline" : "order_vs_ground_truth", jnum(vs));
        json_object_set_new(o, "self_order", jnum(self));
        json_object_set_new(o, "self_points", json_integer(nself));
        if (!cm->contact) {
            double emin = INFINITY;
            for (int i = 0; i < cm->nr; i++)
                if (!strcmp(cm->runs[i].engine, cm->pairs[p].engine) && !strcmp(cm->runs[i].integrator, cm->pairs[p].integrator) &&
                    !cm->runs[i].failed && strcmp(cm->runs[i].integrator, "adaptive"))
                    emin = fmin(emin, cm->runs[i].max_d[0]);
            const int lim = isfinite(emin) && emin < cm->gt_floor;
            cm->any_floor = cm->any_floor || lim;
            cm->at_floor[p] = lim;
            json_object_set_new(o, "at_ground_truth_accuracy", json_boolean(lim));
        }
        json_array_append_new(jc, o);
    }
    json_object_set_new(root, "convergence", jc);
    /* QuickStep's iteration error: each ode quickstep run against the dworldstep run at its dt */
    json_t *ji = json_array();
    for (int i = 0; i < cm->nr; i++) {
        if (strcmp(cm->runs[i].engine, "ode") || strncmp(cm->runs[i].integrator, "quickstep", 9) || cm->runs[i].failed) continue;
        for (int j = 0; j < cm->nr; j++) {
            if (strcmp(cm->runs[j].engine, "ode") || strcmp(cm->runs[j].integrator, "dworldstep") || cm->runs[j].dt != cm->runs[i].dt ||
                cm->runs[j].failed)
                continue;
            double dz, dp, dfc;
            long n = run_vs_run(&cm->runs[i], &cm->runs[j], &dz, &dp, &dfc);
            json_t *o = json_object();
            json_object_set_new(o, "engine", json_string("ode"));
            json_object_set_new(o, "integrator", json_string(cm->runs[i].integrator));
            json_object_set_new(o, "against", json_string("dworldstep"));
            json_object_set_new(o, "dt_s", json_real(cm->runs[i].dt));
            json_object_set_new(o, "max_abs_diff_z_m", json_real(dz));
            json_object_set_new(o, "max_abs_diff_pitch_deg", json_real(dp));
            if (cm->contact) {
                json_object_set_new(o, "max_abs_diff_contact_force_n", json_real(dfc));
                json_object_set_new(o, "final_contact_force_diff_n",
                                    json_real(cm->runs[i].cs.final_contact_force - cm->runs[j].cs.final_contact_force));
            }
            json_object_set_new(o, "compared_samples", json_integer(n));
            json_array_append_new(ji, o);
        }
    }
    json_object_set_new(root, "iteration_error", ji);
    json_object_set_new(root, "scenario", json_string(cm->sc.name));
    json_object_set_new(root, "scenario_file", json_string(cm->path));
    json_object_set_new(root, "condition", json_integer(cm->sc.run.condition));
    json_object_set_new(root, "duration_s", json_real(cm->sc.run.duration));
    return root;
}

/* report: the trajectory files, compare.json, report.md, the plots, all into the results
 * directory (committed whole) */
static int compare_report(Compare *cm)
{
    int rc = CLI_OK;
    /* output */
    ssResultsDir rd;
    ssError re = {0};
    if (ss_results_begin_flags(&rd, cm->odir, cm->force ? SS_RESULTS_REPLACE_ANY : 0, &re) != SS_OK)
        return cli_failure(CMP, "%s", re.message);
    {
        char rdir[1200];
        ss_results_path(&rd, "runs", rdir, sizeof rdir);
        int ok = ss_mkdirs(rdir) == 0 && (cm->contact || write_csv(&rd, "ground_truth.csv", cm->gt, cm->kmax + 1, 0) == 0);
        for (int i = 0; ok && i < cm->nr; i++) ok = write_csv(&rd, cm->runs[i].csv, cm->runs[i].s, cm->runs[i].n, cm->contact) == 0;
        if (!ok) {
            ss_results_abort(&rd);
            rc = cli_failure(CMP, "cannot write the trajectory files in %s", rd.partial_dir);
            return rc;
        }
    }
    json_t *root = compare_analyse(cm);
    {
        char jp[1200];
        ss_results_path(&rd, "compare.json", jp, sizeof jp);
        int jr = json_dump_file(root, jp, JSON_INDENT(2) | JSON_REAL_PRECISION(12) | JSON_PRESERVE_ORDER);
        FILE *f = ss_results_open(&rd, "report.md");
        if (jr != 0 || !f) {
            json_decref(root);
            if (f) fclose(f);
            ss_results_abort(&rd);
            rc = cli_failure(CMP, "cannot write compare.json / report.md in %s", rd.partial_dir);
            return rc;
        }
        if (!cm->contact) {
            fprintf(f, "# %s: engines and integrators against the ground truth\n\n", cm->sc.name);
            fprintf(f, "Ground truth: the reference's adaptive integrator (Dormand-Prince 5(4), rtol %g), "
                       "condition %d, compared every %g s over 0-%g s", GT_RTOL, (int)cm->sc.run.condition, cm->out_dt, cm->T_end);
            if (!isnan(cm->gt_tts)) fprintf(f, "; it surfaces at t = %.3f s", cm->gt_tts);
            else fprintf(f, "; it does not surface");
            fprintf(f, ". Its own error estimate (the largest difference from a second run at rtol %g): %.2g m in "
                       "depth, %.2g deg in pitch.\n\n", 0.1 * GT_RTOL, cm->gt_err_z, cm->gt_err_pitch);
        } else {
            fprintf(f, "# %s: the engines against each other (contact scenario)\n\n", cm->sc.name);
            fprintf(f, "A contact scenario (%s): the reference cannot run it (no contact), so there is no ground "
                       "truth. Baseline: %s %s at dt = %g s (%s), condition %d; every run is compared with it every "
                       "%g s over 0-%g s (at the output times both have). Differences from the baseline mix the step "
                       "error with the engines' different contact models, and an impact is not smooth: the largest "
                       "differences come from it.\n\n",
                    obstacle_names(&cm->sc), cm->runs[cm->bi].engine, cm->runs[cm->bi].integrator, cm->runs[cm->bi].dt, cm->bwhy, (int)cm->sc.run.condition,
                    cm->out_dt, cm->T_end);
        }
        fprintf(f, "| engine | integrator | dt (s) | max \\|Δz\\| (m) | max \\|Δpitch\\| (deg) | time to surface (s) "
                   "| real-time factor | order |\n|---|---|---:|---:|---:|---:|---:|---:|\n");
        for (int i = 0; i < cm->nr; i++) {
            const Run *r = &cm->runs[i];
            double ord = NAN;
            for (int p = 0; p < cm->np; p++)
                if (!strcmp(cm->pairs[p].engine, r->engine) && !strcmp(cm->pairs[p].integrator, r->integrator)) ord = cm->at_floor[p] ? (double)NAN : cm->orders[p]; /* not meaningful at the floor: "-" */
            char a[32], b[32], c[32], d[32], e[32];
            fmt_num(a, sizeof a, r->max_d[0], "%.3g");
            fmt_num(b, sizeof b, r->max_d[1], "%.3g");
            fmt_num(c, sizeof c, r->tts, "%.3f");
            fmt_num(d, sizeof d, r->wall > 0 ? r->sim_time / r->wall : (double)NAN, "%.0f");
            fmt_num(e, sizeof e, ord, "%.2f");
            fprintf(f, "| %s | %s%s%s | %g | %s | %s | %s | %s | %s |\n", r->engine, r->integrator,
                    r->failed ? " (failed)" : "", cm->contact && i == cm->bi ? " (baseline)" : "", r->dt, a, b, c, d, e);
        }
        if (cm->contact)
            fputs("\nOrder: self-convergence, the least-squares slope of log max |Δz| between the runs at successive "
                  "time steps (dt_i against the next finer one) against log dt_i (at least three time steps; the "
                  "differences from the baseline include the engines' different contact models).\n", f);
        else
            fputs("\nOrder: least-squares slope of log max |Δz| against log dt over the listed time steps.\n", f);
        if (cm->any_floor)
            fprintf(f, "\nSome max |Δz| are below %.2g m, 3 x the ground truth's own error estimate (%.2g m: its "
                       "largest difference from a second ground truth at rtol %g): there they measure the ground truth "
                       "as much as the run, and the order is not meaningful (shown as -; RK4 needs coarser steps, e.g. --dt "
                       "0.1,0.05,0.025).\n",
                    cm->gt_floor, cm->gt_err_z, 0.1 * GT_RTOL);
        if (cm->contact) {
            fputs("\n## Contact statistics\n\n"
                  "| engine | integrator | dt (s) | max penetration (mm) | peak contact force (N) | final contact force (N) "
                  "| mean force, end (N) | final net buoyancy (N) | mean force / net buoyancy | first contact (s) "
                  "| lift-off (s) |\n|---|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|\n", f);
            for (int i = 0; i < cm->nr; i++) {
                const Run *r = &cm->runs[i];
                char a[32], b[32], c[32], m[32], d[32], e[32], g[32], h[32];
                fmt_num(a, sizeof a, 1e3 * r->cs.max_penetration, "%.3f");
                fmt_num(b, sizeof b, r->cs.peak_contact_force, "%.1f");
                fmt_num(c, sizeof c, r->cs.final_contact_force, "%.2f");
                fmt_num(m, sizeof m, r->fmean_last, "%.2f");
                fmt_num(d, sizeof d, r->cs.final_net_buoyancy, "%.2f");
                fmt_num(e, sizeof e, fabs(r->cs.final_net_buoyancy) > 0 ? r->fmean_last / fabs(r->cs.final_net_buoyancy)
                                                                         : (double)NAN, "%.4f");
                fmt_num(g, sizeof g, r->ev.first_contact_s, "%.3f");
                fmt_num(h, sizeof h, r->ev.liftoff_s, "%.3f");
                fprintf(f, "| %s | %s%s | %g | %s | %s | %s | %s | %s | %s | %s | %s |\n", r->engine, r->integrator,
                        r->failed ? " (failed)" : "", r->dt, a, b, c, m, d, e, g, h);
            }
            fputs("\nContact force: the obstacles' total normal force on the hull after each step (final: after the "
                  "last one; mean, end: its mean over the last second of the run, or the last quarter if shorter - a "
                  "resting force, where one step's value can flicker); penetration: the "
                  "deepest point of the hull's collision shape beyond an obstacle (the libccd ruler when built in); "
                  "peak contact force: the largest after any (sub)step; both engines apply the obstacles' contact law "
                  "(a spring-damper, docs/contact.md), so it converges in dt; first contact: the end of the first step with a contact point; lift-off: the "
                  "first step end after "
                  "the blow starts at which the contact force has fallen to <= 0.5 % of its value at the blow start "
                  "(\"-\": no contact at the blow start).\n", f);
        }
        json_t *jie = json_object_get(root, "iteration_error");
        if (json_array_size(jie) > 0) {
            fprintf(f, "\n## QuickStep against dWorldStep at the same dt\n\n| integrator | dt (s) | max \\|Δz\\| (m) "
                       "| max \\|Δpitch\\| (deg) |%s\n|---|---:|---:|---:|%s\n",
                    cm->contact ? " max \\|Δ contact force\\| (N) |" : "", cm->contact ? "---:|" : "");
            for (size_t i = 0; i < json_array_size(jie); i++) {
                json_t *o = json_array_get(jie, i);
                fprintf(f, "| %s | %g | %.3g | %.3g |", json_string_value(json_object_get(o, "integrator")),
                        json_real_value(json_object_get(o, "dt_s")), json_real_value(json_object_get(o, "max_abs_diff_z_m")),
                        json_real_value(json_object_get(o, "max_abs_diff_pitch_deg")));
                if (cm->contact) fprintf(f, " %.3g |", json_real_value(json_object_get(o, "max_abs_diff_contact_force_n")));
                fputc('\n', f);
            }
        }
        fputs("\nIntegrators: ", f);
        for (int p = 0; p < cm->np; p++) {
            char det[96];
            ss_run_integrator_describe(cm->pairs[p].engine, cm->pairs[p].integrator, det, sizeof det);
            fprintf(f, "%s%s %s = %s", p ? "; " : "", cm->pairs[p].engine, cm->pairs[p].integrator, det);
        }
        fputs(".\n", f);
        json_decref(root);
        if (fclose(f) != 0) {
            ss_results_abort(&rd);
            rc = cli_failure(CMP, "cannot write report.md in %s", rd.partial_dir);
            return rc;
        }
    }
    if (cm->plots) {
        char title[128], btitle[160];
        snprintf(title, sizeof title, "%s, condition %d", cm->sc.name, (int)cm->sc.run.condition);
        const ssScenario *sc = &cm->sc;
        PlotRef pr = {"ground_truth.csv", "ground truth (ref adaptive)", -1, 0, cm->desc, (double)NAN,
                      {sc->obstacles.ice.enabled ? sc->env.sea_level_z + sc->obstacles.ice.underside_depth : (double)NAN,
                       sc->obstacles.seabed.enabled ? sc->env.sea_level_z + sc->obstacles.seabed.depth : (double)NAN},
                      cm->contact ? (double)NAN : cm->gt_floor, cm->gt, NULL};
        if (cm->contact) {
            snprintf(btitle, sizeof btitle, "baseline: %s %s dt=%g", cm->runs[cm->bi].engine, cm->runs[cm->bi].integrator, cm->runs[cm->bi].dt);
            pr.csv = cm->runs[cm->bi].csv;
            pr.title = btitle;
            pr.skip_run = cm->bi;
            pr.contact = 1;
            pr.net_buoyancy = fabs(cm->runs[cm->bi].cs.final_net_buoyancy);
            pr.ref = cm->bref;
            pr.have = cm->bhave;
        }
        char pm[600];
        if (write_plots(&rd, cm->runs, cm->nr, cm->pairs, cm->np, title, &pr, pm, sizeof pm) != 0) {
            /* the tables are complete: they are kept, the run fails */
            fprintf(stderr, "subsim compare: plots not written: %s (compare.json and report.md are complete; "
                            "--no-plots skips the plots)\n", pm);
            rc = CLI_FAILURE;
        }
    }
    { /* view.html: the ground truth and the finest-dt run of each pair, overlaid */
        const char *csv[MAX_RUNS + 1], *lab[MAX_RUNS + 1];
        char labs[MAX_RUNS][160];
        int nv = 0;
        const Run *runs = cm->runs;
        if (!cm->contact) csv[nv] = "ground_truth.csv", lab[nv++] = "ground truth (ref adaptive)";
        for (int i = 0; i < cm->nr; i++) {
            int finest = !runs[i].failed;
            for (int k = 0; k < cm->nr; k++)
                finest = finest && !(runs[k].engine == runs[i].engine && runs[k].integrator == runs[i].integrator &&
                                     !runs[k].failed && runs[k].dt < runs[i].dt);
            if (!finest) continue;
            snprintf(labs[i], sizeof labs[i], "%s %s dt %g s", runs[i].engine, runs[i].integrator, runs[i].dt);
            csv[nv] = runs[i].csv, lab[nv++] = labs[i];
        }
        runner_view_compare(&rd, &cm->sc, csv, lab, nv);
    }
    if (ss_results_commit(&rd, &re) != SS_OK) return cli_failure(CMP, "%s", re.message);
    if (!cm->quiet) fprintf(stderr, "subsim compare: %d runs compared; results in %s/\n", cm->nr, cm->odir);
    return rc;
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
        fputs(COMPARE_HELP_FILES, stdout);
        return CLI_OK;
    }
    static Compare cmp;
    Compare *c = &cmp;
    memset(c, 0, sizeof *c);
    char where[4400];
    if (cli_scenario_path(ca.path, c->spath, sizeof c->spath, where, sizeof where) != 0 && !strchr(ca.path, '/'))
        return cli_usage_error(CMP, "scenario '%s' not found (a file, or a name looked up as NAME.yaml in %s)", ca.path,
                               where);
    c->engines_s = ca.engines;
    c->integ_s = ca.integrators;
    c->out = ca.out;
    c->path = c->spath;
    c->force = ca.force;
    c->plots = ca.plots;
    c->quiet = ca.quiet;
    c->bi = -1;
    int rc = compare_pairs(c);
    if (rc == CLI_OK) rc = compare_plan(c, &ca);
    if (rc == CLI_OK) rc = compare_ground_truth(c);
    if (rc == CLI_OK) rc = compare_runs(c);
    if (rc == CLI_OK) rc = compare_report(c);
    /* a failed run is in the report, and the exit code says so */
    if (rc == CLI_OK && c->any_failed) rc = CLI_FAILURE;
    for (int i = 0; i < c->nr; i++) {
        free(c->runs[i].s);
        free(c->runs[i].k);
    }
    free(c->bref);
    free(c->bhave);
    free(c->G.s);
    return rc;
}
