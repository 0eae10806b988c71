/* The one step loop of the runner layer (subsim/runner.h ss_runner_loop): every run — the CLI's
 * run, compare, the bench, the tests, a sweep or a viewer — steps through here; output and
 * statistics hook in as observers. Also the engine-neutral bookkeeping fed after every step: the
 * contact events and the first impact from the contact law. */
#define _POSIX_C_SOURCE 200809L
#include <math.h>
#include <stdio.h>
#include <string.h>
#include <time.h>

#include "backend.h"

#define RAD2DEG (180.0 / 3.14159265358979323846)

double ss_run_now(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

ssRunOptions ss_default_run_options(void)
{
    ssRunOptions o;
    memset(&o, 0, sizeof o);
    o.engine = "ref";
    o.frame = ss_default_world_frame();
    return o;
}

int ss_run_exit_code(ssStatus st)
{
    switch (st) {
    case SS_OK: return 0;
    case SS_ERR_INVALID: return 2;
    case SS_ERR_INTERRUPTED: return 130;
    case SS_ERR_CANCELLED: return 130;
    default: return 1;
    }
}

/* ---- contact events and the first impact ---- */

void ss_contact_events_init(ssContactEvents *ev, const ssScenario *sc)
{
    double tb = INFINITY;
    for (int k = 0; k < sc->boat.n_tanks; k++) {
        const ssTankPlacement *tp = &sc->boat.tanks[k];
        if (sc->blow_mode == SS_BLOW_PRESSURE) tb = fmin(tb, tp->pressure.valve_open_time_s);
        else tb = fmin(tb, tp->schedule.t_start_s);
    }
    ev->t_blow = tb;
    ev->first_contact_s = NAN;
    ev->liftoff_s = NAN;
    ev->f_blow = NAN;
}

void ss_contact_events_step(ssContactEvents *ev, double t, double force_n, int points)
{
    if (points > 0 && isnan(ev->first_contact_s)) ev->first_contact_s = t;
    if (!(t >= ev->t_blow - 1e-9)) return;
    if (isnan(ev->f_blow)) {
        ev->f_blow = points > 0 ? force_n : 0.0;
        return;
    }
    if (isnan(ev->liftoff_s) && ev->f_blow > 0.0 && force_n <= 0.005 * ev->f_blow) ev->liftoff_s = t;
}

typedef struct Impact {
    ssImpactStats st;
    int phase;          /* 0 before, 1 during, 2 after the first impact */
    int past_peak;
    double peak_in;     /* the largest law force during the impact */
    double rest;        /* the resting load: |net buoyancy| at the last sample, N */
} Impact;

static void impact_init(Impact *im)
{
    memset(im, 0, sizeof *im);
    im->st.start_s = im->st.impulse = im->st.max_penetration = im->st.duration = NAN;
    im->st.peak_force = 0.0;
    im->rest = NAN;
}

static void impact_step(Impact *im, double t, double dt, const ssContactNow *c)
{
    const int touching = c->points > 0 || c->penetration > 0.0;
    im->st.peak_force = fmax(im->st.peak_force, c->law_force);
    im->st.resting_force = c->law_force;
    if (im->phase == 0 && touching) {
        im->phase = 1;
        im->st.start_s = t;
        im->st.impulse = 0.0;
        im->st.max_penetration = 0.0;
    }
    if (im->phase != 1) return;
    if (!touching) { /* separated */
        im->phase = 2;
        im->st.duration = t - dt - im->st.start_s;
        return;
    }
    im->st.impulse += c->law_force * dt;
    im->st.max_penetration = fmax(im->st.max_penetration, c->penetration);
    if (c->law_force >= im->peak_in) im->peak_in = c->law_force;
    else im->past_peak = 1;
    if (im->past_peak && isfinite(im->rest) && c->law_force <= im->rest) {
        im->phase = 2;
        im->st.duration = t - im->st.start_s;
    }
}

/* ---- the loop ---- */

/* State check after every step: finite, speeds and rates bounded. */
static int check_state(const double *x, int n, double t, char *why, size_t wn)
{
    static const char *names[] = {"x_m", "y_m", "z_m", "q_w", "q_x", "q_y", "q_z", "u_mps", "v_mps",
                                  "w_mps", "p_radps", "q_radps", "r_radps", "speed_integral_m"};
    for (int i = 0; i < n; i++)
        if (!isfinite(x[i])) {
            snprintf(why, wn, "state %s is not finite (%g) at t = %.6f s", i < 14 ? names[i] : "blow state", x[i], t);
            return 0;
        }
    for (int i = 7; i < 13; i++)
        if (fabs(x[i]) > 50.0) {
            snprintf(why, wn, "%s = %g exceeds 50 %s at t = %.6f s (diverging)", names[i], x[i], i < 10 ? "m/s" : "rad/s", t);
            return 0;
        }
    return 1;
}

static void track(ssRunSummary *s, const ssScenario *sc, double t, const double *x, double *surfaced_at)
{
    double rpy[3];
    ss_quat_to_euler(x + 3, rpy);
    s->max_abs_roll_deg = fmax(s->max_abs_roll_deg, fabs(rpy[0]) * RAD2DEG);
    s->max_abs_pitch_deg = fmax(s->max_abs_pitch_deg, fabs(rpy[1]) * RAD2DEG);
    s->max_abs_yaw_deg = fmax(s->max_abs_yaw_deg, fabs(rpy[2]) * RAD2DEG);
    s->max_abs_pitch_rate_degps = fmax(s->max_abs_pitch_rate_degps, fabs(x[11]) * RAD2DEG);
    s->min_depth = fmin(s->min_depth, x[2]);
    s->final_depth = x[2];
    s->sim_time = t;
    if (!s->surfaced && x[2] <= sc->run.surfaced_depth) {
        s->surfaced = 1;
        s->time_to_surface = t;
        *surfaced_at = t;
    }
}

/* Calls one callback of every observer: 0 to go on, 1 for a plain stop, -1 for an observer's
 * error (in err). */
static int notify(const ssRunObserver *obs, int n, int which, const ssRunFrame *f, ssError *err)
{
    for (int k = 0; k < n; k++) {
        int (*cb)(void *, const ssRunFrame *, ssError *) =
            which == 0 ? obs[k].on_begin : which == 1 ? obs[k].on_sample : obs[k].on_step;
        ssError oe = {0};
        if (cb && cb(obs[k].user, f, &oe) != 0) {
            if (oe.status == SS_OK) return 1;
            if (err) *err = oe;
            return -1;
        }
    }
    return 0;
}

static void progress_line(const ssRunOptions *opt, const ssScenario *sc, double t, const double *x, double t0,
                          double *last)
{
    if (!opt || !opt->progress) return;
    const double w = ss_run_now();
    if (w - *last <= 0.25) return;
    *last = w;
    double rpy[3];
    ss_quat_to_euler(x + 3, rpy);
    fprintf(stderr, "\r  t = %7.2f / %.1f s   depth %7.3f m   pitch %6.2f deg   %6.1fx real time ", t,
            sc->run.duration, x[2], rpy[1] * RAD2DEG, t / (w - t0));
    fflush(stderr);
}

static void summary_init(ssRunSummary *s, const ssScenario *sc)
{
    memset(s, 0, sizeof *s);
    s->time_to_surface = NAN;
    s->finite = 1;
    s->min_depth = INFINITY;
    ss_contact_events_init(&s->contact, sc);
    ss_validity_init(&s->validity, NULL);
}

/* The water's share of the boat's Iyy about its CG: each tank's own Iyy plus its positional
 * part m ((x - xG)^2 + (z - zG)^2), over the whole boat's Iyy. */
static double tank_share_iyy(const ssScenario *sc, const ssLoads *L)
{
    double w = 0.0;
    for (int k = 0; k < sc->boat.n_tanks; k++) {
        const ssMassProps *m = &L->water[k];
        double dx = m->com[0] - L->mass.com[0], dz = m->com[2] - L->mass.com[2];
        w += m->inertia[1][1] + m->mass * (dx * dx + dz * dz);
    }
    return L->mass.inertia[1][1] > 0.0 ? w / L->mass.inertia[1][1] : 0.0;
}

/* After the loop: the engine's contact and scene statistics, the observers' end. */
static ssStatus finish(ssRunEngine *e, const ssScenario *sc, const ssRunObserver *obs, int n_obs, ssRunSummary *s,
                       const Impact *im, ssStatus st, ssError *err)
{
    ssError cerr = {0};
    const int hc = ss_run_engine_contacts(e, &s->contacts, &cerr);
    if (hc < 0 && st == SS_OK) {
        st = ss_error_set(err, SS_ERR_NUMERIC, "engine", "contact statistics: %s", cerr.message);
    }
    s->has_contacts = hc > 0;
    if (SS_SCENARIO_HAS_OBSTACLES(sc)) s->impact = im->st;
    s->has_scene = ss_run_engine_scene(e, &s->scene) > 0;
    for (int k = 0; k < n_obs; k++)
        if (obs[k].on_end) obs[k].on_end(obs[k].user, s);
    return st;
}

ssStatus ss_runner_loop(ssRunEngine *e, const ssScenario *sc, const ssRunOptions *opt, const ssRunObserver *obs,
                        int n_obs, ssRunSummary *s, ssError *err)
{
    if (!e || !sc || !s || (n_obs > 0 && !obs))
        return ss_error_set(err, SS_ERR_INVALID, !e ? "engine" : !sc ? "scenario" : !s ? "summary" : "observers", "%s",
                            "NULL argument");
    summary_init(s, sc);
    const int contact = SS_SCENARIO_HAS_OBSTACLES(sc);
    const double dt = sc->run.dt;
    const long nsteps = (long)ceil(sc->run.duration / dt - 1e-9);
    const long out_every = (long)fmax(1.0, floor(sc->run.output_dt / dt + 0.5));
    Impact im;
    impact_init(&im);
    ssLoads L;
    double x_good[SS_MAX_STATE];
    ssContactNow cn;
    memset(&cn, 0, sizeof cn);
    double t0 = ss_run_now(), last_progress = t0, surfaced_at = NAN;
    ssStatus st = SS_OK;
    ssRunFrame f = {0, ss_run_engine_time(e), ss_run_engine_state(e), NULL, contact ? &cn : NULL, e};
    int nr = notify(obs, n_obs, 0, &f, err);
    if (nr < 0) st = SS_ERR_IO;
    for (long i = 0; st == SS_OK && nr == 0; i++) {
        const double *x = ss_run_engine_state(e);
        const double t = ss_run_engine_time(e);
        track(s, sc, t, x, &surfaced_at);
        const int last = i >= nsteps || (sc->run.stop_on_surface && s->surfaced && t >= surfaced_at + sc->run.surfaced_hold - 1e-12);
        const int written = i % out_every == 0 || last;
        if (written) {
            if ((st = ss_run_engine_loads(e, &L, err)) != SS_OK) {
                snprintf(s->failure, sizeof s->failure, "%s", err ? err->message : "the load path failed");
                s->finite = 0;
                st = SS_ERR_NUMERIC;
                break;
            }
            im.rest = fabs(L.buoyancy - L.weight);
            ss_validity_update_state(&s->validity, t, x, sc->env.current, L.sub.fraction);
            if (i == 0) s->tank_share_iyy = tank_share_iyy(sc, &L);
            f = (ssRunFrame){s->steps, t, x, &L, contact ? &cn : NULL, e};
            if ((nr = notify(obs, n_obs, 1, &f, err)) != 0) {
                if (nr < 0) st = SS_ERR_IO;
                break;
            }
        }
        if (last) break;
        if (opt && opt->stop && *opt->stop) {
            s->interrupted = 1;
            st = ss_error_set(err, SS_ERR_INTERRUPTED, "run", "interrupted at t = %.3f s", t);
            break;
        }
        /* the state before the step: the last good one if the step fails */
        const int n = ss_model_state_size(ss_run_engine_model(e));
        memcpy(x_good, x, sizeof(double) * (size_t)n);
        char why[200];
        ssError serr = {0};
        if (ss_run_engine_step(e, dt, &serr) != SS_OK) {
            snprintf(s->failure, sizeof s->failure, "at t = %.6f s: %.255s", t, serr.message);
        } else if (s->steps++, !check_state(ss_run_engine_state(e), n, ss_run_engine_time(e), why, sizeof why)) {
            snprintf(s->failure, sizeof s->failure, "%.200s; the last good state (t = %.6f s) is the last row of trajectory.csv", why, t);
        } else if (opt && opt->guard &&
                   ss_guard_step(ss_run_engine_model(e), opt->guard, ss_run_engine_time(e), ss_run_engine_state(e), &serr) != SS_OK) {
            snprintf(s->failure, sizeof s->failure, "%.300s; the last good state (t = %.6f s) is the last row of trajectory.csv",
                     serr.message, t);
        }
        if (s->failure[0]) {
            /* the last good state as a sample, when it was not one (the load path is the
             * engine-independent model's) */
            if (!written && ss_model_loads(ss_run_engine_model(e), NULL, t, x_good, &L, &serr) == SS_OK) {
                f = (ssRunFrame){s->steps, t, x_good, &L, contact ? &cn : NULL, e};
                notify(obs, n_obs, 1, &f, &serr);
            }
            s->finite = 0;
            st = ss_error_set(err, SS_ERR_NUMERIC, "run", "numerical failure: %s", s->failure);
            break;
        }
        const double t1 = ss_run_engine_time(e);
        if (contact) {
            ss_run_engine_contact_now(e, &cn);
            ss_contact_events_step(&s->contact, t1, cn.force, cn.points);
            impact_step(&im, t1, dt, &cn);
        }
        f = (ssRunFrame){s->steps, t1, ss_run_engine_state(e), NULL, contact ? &cn : NULL, e};
        if ((nr = notify(obs, n_obs, 2, &f, err)) != 0) {
            if (nr < 0) st = SS_ERR_IO;
            break;
        }
        progress_line(opt, sc, t1, ss_run_engine_state(e), t0, &last_progress);
    }
    s->wall_time = ss_run_now() - t0;
    if (opt && opt->progress) fputs("\r\033[K", stderr);
    return finish(e, sc, obs, n_obs, s, &im, st, err);
}
