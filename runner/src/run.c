/* One scenario in-process (subsim/runner.h ss_runner_run): the model, the engine, the loop, and
 * the results directory written by an observer (trajectory.csv, tanks.csv, summary.json, plots),
 * complete or not at all. */
#define _POSIX_C_SOURCE 200809L
#include <jansson.h>
#include <math.h>
#include <stdio.h>
#include <string.h>


#include "backend.h"
#include "subsim_io/plots.h"
#include "subsim_io/results.h"
#include "view.h"

/* ---- the results directory as an observer ---- */

typedef struct ResultsWriter {
    const ssScenario *sc;
    ssResultsDir rd;
    FILE *ft, *fk, *fc;  /* trajectory.csv, tanks.csv, contact.csv (contact runs; else NULL) */
    RunView view;        /* bodies.csv, contacts.csv; scene.json and view.html at the end */
} ResultsWriter;

static int write_sample(void *user, const ssRunFrame *f, ssError *err)
{
    (void)err;
    ResultsWriter *w = user;
    ss_write_trajectory_row(w->ft, f->t, f->x, f->loads);
    ss_write_tanks_rows(w->fk, f->t, w->sc, f->loads);
    /* contact.csv: the contact law's force (kp d + kd d') at the last step's penetration */
    if (w->fc && f->contact)
        ss_write_contact_row(w->fc, f->t, f->contact->law_force, f->contact->penetration, f->contact->points, f->loads);
    run_view_sample(&w->view, f->engine, f->t);
    return 0;
}

/* ---- summary.json ---- */

#define RAD2DEG (180.0 / 3.14159265358979323846)

static json_t *num_or_null(double v) { return isfinite(v) ? json_real(v) : json_null(); }

/* summary.json "bodies": per-floe and buoy statistics */
static json_t *scene_json(const ssSceneStats *b)
{
    json_t *o = json_object();
    json_object_set_new(o, "hull_max_speed_mps", json_real(b->hull_max_speed));
    json_object_set_new(o, "hull_work_on_floes_j", json_real(b->hull_work));
    json_object_set_new(o, "floes_energy_gain_max_j", json_real(b->floes_energy_gain_max));
    json_object_set_new(o, "energy_excess_max_j", json_real(b->energy_excess_max));
    json_t *fl = json_array();
    for (int i = 0; i < b->n_floes; i++) {
        const ssFloeStats *f = &b->floes[i];
        json_t *x = json_object();
        json_object_set_new(x, "max_speed_mps", json_real(f->max_speed));
        json_object_set_new(x, "final_draft_m", json_real(f->final_draft));
        json_object_set_new(x, "final_submerged_fraction", json_real(f->final_fraction));
        json_object_set_new(x, "max_kinetic_energy_j", json_real(f->max_kinetic_energy));
        json_object_set_new(x, "final_kinetic_energy_j", json_real(f->final_kinetic_energy));
        json_object_set_new(x, "max_energy_gain_j", json_real(f->max_energy));
        json_object_set_new(x, "displacement_m", json_real(f->displacement));
        json_t *p = json_array();
        for (int k = 0; k < 3; k++) json_array_append_new(p, json_real(f->final_position[k]));
        json_object_set_new(x, "final_position_m", p);
        json_object_set_new(x, "finite", json_boolean(f->finite));
        json_array_append_new(fl, x);
    }
    json_object_set_new(o, "floes", fl);
    if (b->has_buoy) {
        json_t *y = json_object();
        json_object_set_new(y, "joint_error_max_m", json_real(b->buoy_joint_error_max));
        json_object_set_new(y, "anchor_error_max_m", json_real(b->buoy_anchor_error_max));
        json_object_set_new(y, "tether_tension_max_n", json_real(b->buoy_tension_max));
        json_object_set_new(y, "final_depth_m", json_real(b->buoy_final_depth));
        json_object_set_new(y, "max_speed_mps", json_real(b->buoy_max_speed));
        json_object_set_new(o, "buoy", y);
    }
    return o;
}

/* the contact block (only when contacts occurred) */
static void contact_json(json_t *o, const ssRunSummary *s)
{
    const ssContactStats *cs = &s->contacts;
    const ssImpactStats *im = &s->impact;
    json_object_set_new(o, "contact_steps", json_integer(cs->contact_steps));
    json_object_set_new(o, "max_penetration_m", json_real(cs->max_penetration));
    json_object_set_new(o, "peak_contact_force_n", json_real(im->peak_force));
    json_object_set_new(o, "impact_impulse_ns", num_or_null(im->impulse));
    json_object_set_new(o, "impact_max_penetration_m", num_or_null(im->max_penetration));
    json_object_set_new(o, "contact_duration_s", num_or_null(im->duration));
    json_object_set_new(o, "resting_contact_force_n", json_real(im->resting_force));
    json_object_set_new(o, "peak_engine_contact_force_n", json_real(cs->peak_contact_force));
    json_object_set_new(o, "final_contact_force_n", json_real(cs->final_contact_force));
    json_object_set_new(o, "final_net_buoyancy_n", json_real(cs->final_net_buoyancy));
    json_object_set_new(o, "first_contact_time_s", num_or_null(s->contact.first_contact_s));
    json_object_set_new(o, "liftoff_time_s", num_or_null(s->contact.liftoff_s));
}

static int write_summary(const ssResultsDir *rd, const ssScenario *sc, const ssRunOptions *opt, const ssRunSummary *s)
{
    json_t *o = json_object();
    json_object_set_new(o, "scenario", json_string(sc->name));
    json_object_set_new(o, "scenario_file", opt->scenario_path ? json_string(opt->scenario_path) : json_null());
    json_object_set_new(o, "engine", json_string(opt->engine));
    const char *integ = !strcmp(opt->engine, "ref") ? (sc->run.integrator == SS_INTEGRATOR_RK4 ? "rk4" : "adaptive")
                        : opt->integrator ? opt->integrator : ss_run_default_integrator(opt->engine);
    char detail[96];
    ss_run_integrator_describe(opt->engine, integ, detail, sizeof detail);
    json_object_set_new(o, "integrator", json_string(integ));
    json_object_set_new(o, "integrator_detail", json_string(detail));
    json_object_set_new(o, "condition", json_integer(sc->run.condition));
    json_object_set_new(o, "dt_s", json_real(sc->run.dt));
    json_object_set_new(o, "steps", json_integer(s->steps));
    json_object_set_new(o, "sim_time_s", json_real(s->sim_time));
    json_object_set_new(o, "wall_time_s", json_real(s->wall_time));
    json_object_set_new(o, "realtime_factor", json_real(s->wall_time > 0 ? s->sim_time / s->wall_time : 0.0));
    json_object_set_new(o, "max_abs_pitch_deg", json_real(s->max_abs_pitch_deg));
    json_object_set_new(o, "max_abs_roll_deg", json_real(s->max_abs_roll_deg));
    json_object_set_new(o, "max_abs_yaw_deg", json_real(s->max_abs_yaw_deg));
    json_object_set_new(o, "max_abs_pitch_rate_degps", json_real(s->max_abs_pitch_rate_degps));
    json_object_set_new(o, "tank_share_iyy", json_real(s->tank_share_iyy));
    json_object_set_new(o, "min_depth_m", json_real(s->min_depth));
    json_object_set_new(o, "final_depth_m", json_real(s->final_depth));
    json_object_set_new(o, "surfaced", json_boolean(s->surfaced));
    json_object_set_new(o, "time_to_surface_s", num_or_null(s->time_to_surface));
    json_object_set_new(o, "finite", json_boolean(s->finite));
    json_object_set_new(o, "failure", s->failure[0] ? json_string(s->failure) : json_null());
    /* validity of the hydrodynamic model (subsim/validity.h) */
    json_object_set_new(o, "max_incidence_deg", json_real(s->validity.max_incidence * RAD2DEG));
    json_object_set_new(o, "max_drift_deg", json_real(s->validity.max_drift * RAD2DEG));
    json_object_set_new(o, "time_outside_validity_s", json_real(s->validity.time_outside));
    json_object_set_new(o, "validity_range_deg", json_real(s->validity.range.max_incidence * RAD2DEG));
    if (s->has_contacts) contact_json(o, s);
    if (s->has_scene) json_object_set_new(o, "bodies", scene_json(&s->scene));
    FILE *f = ss_results_open(rd, "summary.json");
    if (!f) {
        json_decref(o);
        return -1;
    }
    const int rc = json_dumpf(o, f, JSON_INDENT(2) | JSON_REAL_PRECISION(12) | JSON_PRESERVE_ORDER);
    json_decref(o);
    fputc('\n', f);
    return (fclose(f) == 0 && rc == 0) ? 0 : -1;
}

/* ---- the run ---- */

/* A contact scenario on an engine without contact: the message names the keys. */
static ssStatus check_engine(const ssScenario *sc, const ssRunBackend *b, const char *engine, ssError *err)
{
    if (!b)
        return ss_error_set(err, SS_ERR_INVALID, "engine", "--engine: '%s' is not available in this build (engines: %s)",
                            engine ? engine : "(null)", ss_run_backend_names());
    if (ss_run_backend_has_contact(b)) return SS_OK;
    const ssIceDef *ice = &sc->obstacles.ice;
    const ssSeabedDef *sb = &sc->obstacles.seabed;
    if (SS_SCENARIO_HAS_OBSTACLES(sc))
        return ss_error_set(err, SS_ERR_INVALID, "engine",
                            "scenario '%s' has obstacles (%s%s%s): a contact scenario, which --engine %s cannot run "
                            "(it has no contact); use --engine ode or bullet",
                            sc->name, ice->enabled ? "obstacles.ice" : "", ice->enabled && sb->enabled ? ", " : "",
                            sb->enabled ? "obstacles.seabed" : "", engine);
    if (SS_SCENARIO_HAS_BODIES(sc))
        return ss_error_set(err, SS_ERR_INVALID, "engine",
                            "scenario '%s' has scene bodies (%s%s%s): they need an engine, which --engine %s is not; "
                            "use --engine ode or bullet",
                            sc->name, sc->scene.floes.count > 0 ? "bodies.floes" : "",
                            sc->scene.floes.count > 0 && sc->scene.buoy.enabled ? ", " : "",
                            sc->scene.buoy.enabled ? "bodies.buoy" : "", engine);
    return SS_OK;
}

/* The run's plots (fig13_tanks.png, fig14_motions.png, contact.png for a contact run); a plot that
 * cannot be written is a failure (the CSV files stay). */
static ssStatus write_plots(const ssScenario *sc, const ssRunOptions *opt, const char *dir, ssError *err)
{
    const char *names[SS_MAX_TANKS];
    for (int k = 0; k < sc->boat.n_tanks; k++) names[k] = sc->boat.tanks[k].name;
    ssPlotRun pr = {sc->name, "."};
    ssRunPlotSpec ps = {&pr, 1, sc->boat.n_tanks, names, sc->name, opt->description, SS_SCENARIO_HAS_OBSTACLES(sc),
                        {sc->obstacles.ice.enabled ? sc->env.sea_level_z + sc->obstacles.ice.underside_depth : (double)NAN,
                         sc->obstacles.seabed.enabled ? sc->env.sea_level_z + sc->obstacles.seabed.depth : (double)NAN}};
    ssError pe = {0};
    if (ss_plot_run_figures(&ps, dir, &pe) == SS_OK) return SS_OK;
    return ss_error_set(err, SS_ERR_IO, "plots", "plots not written: %.200s (the CSV files and summary.json are complete; "
                        "--no-plots skips the plots)", pe.message);
}

static void writer_close_all(ResultsWriter *w)
{
    if (w->ft) fclose(w->ft);
    if (w->fk) fclose(w->fk);
    if (w->fc) fclose(w->fc);
    w->ft = w->fk = w->fc = NULL;
    run_view_close(&w->view);
}

/* The loop with the results writer in front of the caller's observer; the directory committed
 * (a failed run's too: its files end at the last good state) or kept as DIR.partial-PID when
 * interrupted. */
static ssStatus run_to_dir(ssRunEngine *e, const ssScenario *sc, const ssRunOptions *opt, const ssRunObserver *obs,
                           ssRunSummary *sum, ssError *err)
{
    ResultsWriter w;
    memset(&w, 0, sizeof w);
    w.sc = sc;
    ssError re = {0}; /* every results-directory failure is SS_ERR_IO here, whatever its cause */
    if (ss_results_begin_flags(&w.rd, opt->out_dir, opt->force ? SS_RESULTS_REPLACE_ANY : 0, &re) != SS_OK)
        return ss_error_set(err, SS_ERR_IO, "out", "%s", re.message);
    w.ft = ss_results_open(&w.rd, "trajectory.csv");
    w.fk = ss_results_open(&w.rd, "tanks.csv");
    const int contact = SS_SCENARIO_HAS_OBSTACLES(sc);
    if (contact && w.ft && w.fk && (w.fc = ss_results_open(&w.rd, "contact.csv")) != NULL) ss_write_contact_header(w.fc);
    ssStatus st = SS_OK;
    if (!w.ft || !w.fk || (contact && !w.fc)) {
        st = ss_error_set(err, SS_ERR_IO, "out", "cannot create the result files in %s", w.rd.partial_dir);
        goto abort;
    }
    ss_write_trajectory_header(w.ft);
    ss_write_tanks_header(w.fk);
    char msg[512];
    if (run_view_begin(&w.view, &w.rd, sc, opt, ss_run_backend_has_contact(ss_run_engine_backend(e)), msg, sizeof msg) != 0) {
        st = ss_error_set(err, SS_ERR_IO, "out", "%s", msg);
        goto abort;
    }
    ssRunObserver all[2] = {{&w, NULL, write_sample, NULL, NULL}, {0}};
    int n = 1;
    if (obs) all[n++] = *obs;
    st = ss_runner_loop(e, sc, opt, all, n, sum, err);
    int cf = fclose(w.ft) != 0;
    cf = (fclose(w.fk) != 0) || cf;
    if (w.fc) cf = (fclose(w.fc) != 0) || cf;
    cf = (run_view_close(&w.view) != 0) || cf;
    w.ft = w.fk = w.fc = NULL;
    if (cf) {
        st = ss_error_set(err, SS_ERR_IO, "out", "error writing the result files in %s", w.rd.partial_dir);
        goto abort;
    }
    if (st == SS_ERR_INTERRUPTED) {
        ss_error_set(err, SS_ERR_INTERRUPTED, "run", "interrupted at t = %.3f s; the partial results are in %s", sum->sim_time,
                     w.rd.partial_dir);
        return st;
    }
    if (st != SS_OK && st != SS_ERR_NUMERIC) goto abort;
    if (write_summary(&w.rd, sc, opt, sum) != 0) {
        st = ss_error_set(err, SS_ERR_IO, "out", "cannot write summary.json in %s", w.rd.partial_dir);
        goto abort;
    }
    if (opt->plots && st == SS_OK) st = write_plots(sc, opt, w.rd.partial_dir, err);
    {
        const char *slash = strrchr(w.rd.final_dir, '/');
        run_view_finish(&w.rd, sc, slash ? slash + 1 : w.rd.final_dir);
    }
    /* a failed run keeps its (complete) files too: they end at the last good state */
    if (ss_results_commit(&w.rd, &re) != SS_OK) return ss_error_set(err, SS_ERR_IO, "out", "%s", re.message);
    return st;
abort:
    writer_close_all(&w);
    ss_results_abort(&w.rd);
    return st;
}

/* ---- before the first step: the output size, the model build, the guard ---- */

/* The model build's progress line once it takes over 1 s (a terminal: a live line; else one
 * notice line when asked for). */
typedef struct BuildProgress {
    double t0, last;
    int tty, notice, shown;
} BuildProgress;

static void on_build_progress(void *user, const char *part, double fraction)
{
    BuildProgress *p = user;
    double now = ss_run_now();
    if (now - p->t0 < 1.0) return;
    if (p->tty) {
        if (now - p->last >= 0.25 || fraction >= 1.0) {
            fprintf(stderr, "\r  building the model: %s %3.0f%%   ", part, 100.0 * fraction);
            fflush(stderr);
            p->last = now;
            p->shown = 1;
        }
    } else if (p->notice && !p->shown) {
        fprintf(stderr, "  building the model: %s (%.0f%% after %.1f s) ...\n", part, 100.0 * fraction, now - p->t0);
        p->shown = 1;
    }
}

/* The CSV outputs of the whole duration, estimated before anything is built: SS_ERR_INVALID
 * when they would exceed SS_RUN_MAX_OUTPUT_BYTES. */
static ssStatus check_output_size(const ssScenario *sc, ssError *err)
{
    const double steps = ceil(sc->run.duration / sc->run.dt - 1e-9);
    const double every = fmax(1.0, floor(sc->run.output_dt / sc->run.dt + 0.5));
    const double rows = floor(steps / every) + 2.0;
    const double bytes = rows * (SS_RUN_TRAJ_ROW_BYTES + SS_RUN_TANK_ROW_BYTES * sc->boat.n_tanks);
    if (!(bytes > SS_RUN_MAX_OUTPUT_BYTES)) return SS_OK;
    return ss_error_set(err, SS_ERR_INVALID, "run.output_dt",
                        "run.output_dt_s: the run would write about %.3g GB of CSV (%.3g output rows of run.duration_s = "
                        "%g s every %g s), more than the bound of %.0f GiB: raise run.output_dt_s or shorten the run",
                        bytes / 1e9, rows, sc->run.duration, every * sc->run.dt, SS_RUN_MAX_OUTPUT_BYTES / 1073741824.0);
}

/* The model (cancelled by *opt->stop, a progress line after 1 s) and the guard's checks before
 * the first step (subsim/guard.h): SS_OK with *model, or the status with err (and sum->error for
 * bad input) set. */
static ssStatus build_model(const ssScenario *sc, const ssRunOptions *opt, const ssGuardDef *guard, ssRunSummary *sum,
                            ssModel **model, ssError *err)
{
    ssError e = {0};
    BuildProgress bp = {ss_run_now(), 0.0, opt->progress, opt->build_notice, 0};
    const ssBuildOptions bo = {opt->stop, on_build_progress, &bp};
    ssModel *m = ss_model_create_with(sc, &bo, &e);
    if (bp.shown && bp.tty) fputs("\r\033[K", stderr);
    if (!m && e.status == SS_ERR_CANCELLED) {
        sum->interrupted = 1;
        /* the caller's stop flag cancelled the build: an interrupted run (nothing written) */
        return ss_error_set(err, SS_ERR_INTERRUPTED, "run", "interrupted while building the model (%.200s)", e.message);
    }
    if (!m) {
        if (err) *err = e;
        if (e.status == SS_ERR_NOMEM || e.status == SS_ERR_INVALID) {
            sum->error = e;
            if (err) err->status = SS_ERR_INVALID;
            return SS_ERR_INVALID; /* bad input */
        }
        return SS_ERR_NUMERIC;
    }
    if (ss_guard_check(m, guard, sc->run.dt, NULL, &e) != SS_OK) {
        if (err) *err = e;
        ss_model_destroy(m);
        if (e.status != SS_ERR_INVALID) return SS_ERR_NUMERIC;
        sum->error = e;
        return SS_ERR_INVALID;
    }
    *model = m;
    return SS_OK;
}

ssStatus ss_runner_run(const ssScenario *sc, const ssRunOptions *opt_in, const ssRunObserver *obs, ssRunSummary *sum,
                       ssError *err)
{
    if (!sc || !sum) return ss_error_set(err, SS_ERR_INVALID, sc ? "summary" : "scenario", "%s", "NULL argument");
    ssRunOptions opt = opt_in ? *opt_in : ss_default_run_options();
    memset(sum, 0, sizeof *sum);
    sum->time_to_surface = NAN;
    ss_validity_init(&sum->validity, NULL);
    const ssRunBackend *b = ss_run_backend(opt.engine);
    ssStatus st = check_engine(sc, b, opt.engine, err);
    if (st != SS_OK) return st;
    if (opt.out_dir && (st = check_output_size(sc, err)) != SS_OK) return st;
    const ssGuardDef guard = ss_run_guard_def(sc, opt.engine);
    opt.guard = &guard;
    ssModel *model = NULL;
    if ((st = build_model(sc, &opt, &guard, sum, &model, err)) != SS_OK) return st;
    ssRunEngineOptions eo = ss_default_run_engine_options();
    eo.integrator = opt.integrator;
    eo.frame = opt.frame;
    ssRunEngine *e = ss_run_engine_create(b, model, &eo, err);
    if (!e) {
        /* a wrong integrator is bad input; anything else the engine's failure */
        st = err && !strcmp(err->field, "integrator") ? SS_ERR_INVALID : SS_ERR_NUMERIC;
        ss_model_destroy(model);
        return st;
    }
    st = opt.out_dir ? run_to_dir(e, sc, &opt, obs, sum, err) : ss_runner_loop(e, sc, &opt, obs, obs ? 1 : 0, sum, err);
    ss_run_engine_destroy(e);
    ss_model_destroy(model);
    return st;
}
