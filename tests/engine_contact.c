/* Contact scenarios of the engine runners (issues 4 and 5, "Tests (numbers)": ice and seabed),
 * on the repository's scenarios/ice_surfacing.yaml and scenarios/seabed_liftoff.yaml; the same
 * code and bars for every engine (tests/engine_contact.h).
 *
 * Penetration (contact_now, ssContactStats.max_penetration) is measured by the
 * engine-independent libccd ruler (contact/subsim_contact.h: MPR between the hull's convex
 * pieces and each obstacle) when the runner is built with it. Where the runner offers it, the
 * geometric measure - the deepest vertex of the collision shape (convex hull vertices, casing
 * and sail box corners) beyond the obstacle's surface, exact for convex polytopes against a
 * plane or a box face - is a cross-check: the two must agree within 0.1 mm at every step and in
 * their maxima.
 * Definitions used below:
 *   steady contact force: the mean total normal contact force over a window where the boat is at
 *     rest (ice: the last 5 s; seabed: 3-5 s, before the blow starts at 5 s);
 *   impact speed: the upward speed of O at the step before the first contact; rebound speed: the
 *     largest downward speed of O after the first contact (0 if it never moves down);
 *   predicted lift-off: the first time (1 ms grid) at which buoyancy - weight > 0 by the model's
 *     mass history (ss_model_loads at the resting state, advancing only the clock: the blow is
 *     prescribed, so the tank water depends on time alone);
 *   lift-off: the first time after the blow starts at which the seabed's normal contact force has
 *     fallen to <= 0.5 % of the pre-blow static force. */
#define _POSIX_C_SOURCE 200809L
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "ss_test.h"
#include "ss_test_scenario.h"
#include "subsim_io/scenario_io.h"
#include "engine_contact.h"

static ssModel *load(const char *file, ssScenario *sc)
{
    return ss_test_load_scenario(SUBSIM_SOURCE_DIR, file, sc);
}

/* The ruler-vs-geometry cross-check, per step: the largest |ruler - geometry| so far, m. */
static void ruler_step(const ContactEngine *e, const void *r, double *maxdiff)
{
    if (!e->penetration_check) return;
    double rn, gn;
    e->penetration_check(r, &rn, &gn, NULL, NULL);
    if (rn >= 0.0) *maxdiff = fmax(*maxdiff, fabs(rn - gn));
}

static void ruler_report(const ContactEngine *e, const char *what, const void *r, double maxdiff)
{
    if (!e->penetration_check) return;
    double rm, gm;
    e->penetration_check(r, NULL, NULL, &rm, &gm);
    if (rm < 0.0) {
        printf("%s: built without the libccd ruler; geometric max penetration %.4f mm\n", what, 1e3 * gm);
        return;
    }
    printf("%s: max penetration ruler %.6f mm vs geometry %.6f mm; largest per-step |ruler - geometry| %.3g mm\n",
           what, 1e3 * rm, 1e3 * gm, 1e3 * maxdiff);
    char label[96];
    snprintf(label, sizeof label, "%s: ruler = geometry per step (0.1 mm)", what);
    SS_CHECK_NEAR(label, 0.0, maxdiff, 1e-4);
    snprintf(label, sizeof label, "%s: ruler max = geometry max (0.1 mm)", what);
    SS_CHECK_NEAR(label, gm, rm, 1e-4);
    snprintf(label, sizeof label, "%s: ruler measured a contact", what);
    SS_CHECK(label, rm > 0.0);
}

static void test_ice(const ContactEngine *e)
{
    ssScenario sc;
    ssModel *m = load("ice_surfacing.yaml", &sc);
    SS_CHECK("ice model", m != NULL);
    if (!m) return;
    ssError err = {0};
    void *r = e->create(m, &err);
    SS_CHECK("ice runner", r != NULL);
    if (!r) {
        fprintf(stderr, "%s\n", err.message);
        ss_model_destroy(m);
        return;
    }
    const double dt = sc.run.dt, T = sc.run.duration;
    const long n = (long)floor(T / dt + 0.5);
    double impact = NAN, up_prev = 0.0, rebound = 0.0, t_first = NAN, fsum = 0.0, pen_rest = 0.0, vmax_rest = 0.0, rdiff = 0.0;
    long nwin = 0;
    int ok = 1;
    for (long i = 0; i < n && ok; i++) {
        double z0 = e->state(r)[2];
        if (e->step(r, dt, &err) != SS_OK) {
            fprintf(stderr, "ice step: %s\n", err.message);
            ok = 0;
            break;
        }
        const double *x = e->state(r);
        double t = e->time(r), up = -(x[2] - z0) / dt, f, pen;
        int np;
        e->contact_now(r, &f, &pen, &np);
        ruler_step(e, r, &rdiff);
        if (isnan(t_first) && np > 0) {
            t_first = t;
            /* the step into contact: O's speed was set before the contact acted; where the
             * impulse already acts in the step whose collision pass finds it, the step before */
            impact = e->impact_from_previous_step ? up_prev : up;
        } else if (!isnan(t_first)) {
            rebound = fmax(rebound, -up);
        }
        up_prev = up;
        if (t > T - 5.0) {
            fsum += f;
            nwin++;
            pen_rest = fmax(pen_rest, pen);
            vmax_rest = fmax(vmax_rest, fabs(up));
        }
    }
    SS_CHECK("ice run finished", ok);
    ruler_report(e, "ice", r, rdiff);
    ssContactStats cs;
    SS_CHECK("ice contacts occurred", e->contacts(r, &cs, &err) == 1);
    double fmean = nwin ? fsum / (double)nwin : (double)NAN;
    printf("%s ice: first contact at t = %.3f s, impact speed %.4f m/s, rebound speed %.5f m/s\n", e->name, t_first, impact, rebound);
    printf("ice: at rest (last 5 s): contact force %.3f N vs net buoyancy %.3f N (%.3f %%), penetration %.3f mm "
           "(max over the run %.3f mm), |w| <= %.2e m/s; peak force %.0f N; final depth %.4f m\n",
           fmean, cs.final_net_buoyancy, 100.0 * (fmean - cs.final_net_buoyancy) / cs.final_net_buoyancy,
           1e3 * pen_rest, 1e3 * cs.max_penetration, vmax_rest, cs.peak_contact_force, e->state(r)[2]);
    SS_CHECK("ice hit", isfinite(t_first) && impact > 0.05);
    SS_CHECK("ice at rest", vmax_rest < 1e-3);
    SS_CHECK_NEAR("ice penetration at rest <= 5 mm", 0.0, pen_rest, 5e-3);
    SS_CHECK_NEAR("ice max penetration <= 5 mm", 0.0, cs.max_penetration, 5e-3);
    SS_CHECK("ice net buoyancy positive", cs.final_net_buoyancy > 100.0);
    SS_CHECK_REL("ice steady contact force = net buoyancy (2 %)", cs.final_net_buoyancy, fmean, 0.02, 0.0);
    SS_CHECK("ice rebound speed < impact speed", rebound < impact);
    e->destroy(r);
    ss_model_destroy(m);
}

static void test_seabed(const ContactEngine *e)
{
    ssScenario sc;
    ssModel *m = load("seabed_liftoff.yaml", &sc);
    SS_CHECK("seabed model", m != NULL);
    if (!m) return;
    ssError err = {0};
    void *r = e->create(m, &err);
    SS_CHECK("seabed runner", r != NULL);
    if (!r) {
        fprintf(stderr, "%s\n", err.message);
        ss_model_destroy(m);
        return;
    }
    double t_blow = INFINITY;
    for (int k = 0; k < sc.boat.n_tanks; k++) t_blow = fmin(t_blow, sc.boat.tanks[k].schedule.t_start_s);
    const double dt = sc.run.dt, T = sc.run.duration;
    const long n = (long)floor(T / dt + 0.5);
    double fsum = 0.0, fstatic = NAN, t_lift = NAN, net_weight = NAN, x_rest[SS_MAX_STATE], f_after = 0.0, rdiff = 0.0;
    long nwin = 0;
    int ok = 1;
    for (long i = 0; i < n; i++) {
        if (e->step(r, dt, &err) != SS_OK) {
            fprintf(stderr, "seabed step: %s\n", err.message);
            ok = 0;
            break;
        }
        double t = e->time(r), f;
        e->contact_now(r, &f, NULL, NULL); /* the seabed is the only obstacle */
        ruler_step(e, r, &rdiff);
        if (t > t_blow - 2.0 && t <= t_blow) {
            fsum += f;
            nwin++;
        }
        if (fabs(t - (t_blow - 1.0)) < 0.5 * dt) { /* the resting state and its net weight */
            memcpy(x_rest, e->state(r), sizeof x_rest);
            ssLoads L;
            if (e->loads(r, &L, &err) == SS_OK) net_weight = L.weight - L.buoyancy;
        }
        if (t > t_blow && isnan(fstatic)) fstatic = fsum / (double)nwin;
        if (t > t_blow && isnan(t_lift) && f <= 0.005 * fstatic) t_lift = t;
        if (isfinite(t_lift) && t > t_lift + 0.5) f_after = fmax(f_after, f);
    }
    SS_CHECK("seabed run finished", ok);
    ruler_report(e, "seabed", r, rdiff);
    /* the mass history's prediction */
    double t_pred = NAN;
    ssWork w;
    memset(&w, 0, sizeof w);
    for (double t = t_blow; t < T; t += 1e-3) {
        ssLoads L;
        if (ss_model_loads(m, &w, t, x_rest, &L, &err) != SS_OK) break;
        if (L.buoyancy - L.weight > 0.0) {
            t_pred = t;
            break;
        }
    }
    ssContactStats cs;
    e->contacts(r, &cs, &err);
    printf("seabed: static contact force %.3f N vs net weight %.3f N (%.3f %%); max penetration %.3f mm\n", fstatic,
           net_weight, 100.0 * (fstatic - net_weight) / net_weight, 1e3 * cs.max_penetration);
    printf("seabed: lift-off at t = %.3f s, predicted by the mass history %.3f s (diff %+.3f s); final depth %.3f m\n",
           t_lift, t_pred, t_lift - t_pred, e->state(r)[2]);
    SS_CHECK("seabed heavy", net_weight > 10.0);
    SS_CHECK_REL("seabed static contact force = net weight (2 %)", net_weight, fstatic, 0.02, 0.0);
    SS_CHECK("seabed prediction found", isfinite(t_pred));
    SS_CHECK_NEAR("seabed lift-off within 0.2 s of the prediction", t_pred, t_lift, 0.2);
    SS_CHECK_NEAR("seabed stays off after lift-off", 0.0, f_after, 1e-9);
    SS_CHECK("seabed rises after lift-off", e->state(r)[2] < x_rest[2] - 0.1);
    e->destroy(r);
    ss_model_destroy(m);
}

int contact_tests_main(const ContactEngine *e, int argc, char **argv)
{
    const char *only = argc > 1 ? argv[1] : "";
    if (!*only || !strcmp(only, "ice")) test_ice(e);
    if (!*only || !strcmp(only, "seabed")) test_seabed(e);
    char suite[64];
    snprintf(suite, sizeof suite, "%s_contact", e->name);
    return ss_test_finish(suite);
}
