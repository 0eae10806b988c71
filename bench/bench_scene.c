/* Scene benchmark (`subsim bench scene`): 16 submarines and 32 ice floes in ONE engine world,
 * built by the runner layer's scene builder (subsim/runner.h: ssRunEngineOptions.copies).
 *
 * Layout: the default scenario (ss_default_scenario: BB2 1/20, default grids, 10 m depth heading
 * north at 1 m/s, both tanks blown over 0-8 s; it surfaces ~16.5 m north of its start after
 * ~17 s) with two floes (1.2 x 1.2 x 0.3 m, 917 kg/m^3, afloat at their draft, 16^3 cells): one on
 * its track where it surfaces (16 m north), one beside it (2 m east of that), so every boat
 * surfaces under a floe and may shove it into its neighbour; 16 copies of boat and floes on a
 * 4 x 4 grid 25 m apart (north and east), in one world; boats never meet each other. dt = 1 ms,
 * the runner's step loop (ss_runner_loop, the one every run takes) with an observer. Times (ss_run_engine_times, ss_run_engine_phase_times): the whole
 * step, the subs' adapter (prestep / substep work incl. the load path), the load path alone, the
 * floaters, and the engine's collision and solver. Target: >= 5x real time. */
#include "bench.h"

#include <jansson.h>
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "subsim/runner.h"
#include "subsim/sim.h"

#define N_SUBS 16
#define PER_ROW 4
#define SPACING 25.0
#define FLOES_PER_SUB 2
#define N_FLOES (N_SUBS * FLOES_PER_SUB)
#define FLOE_GRID 16
#define DT 1e-3

typedef struct SceneResult {
    double sim, wall, adapter, model;
    ssRunPhaseTimes ph;
    long steps;
    int surfaced;
    double min_depth_mean;   /* mean over the subs of the shallowest depth of O reached, m */
    double max_floe_speed;
} SceneResult;

/* the default boat with its two floes: 16 m north of its start on its track, and 2 m east of it;
 * `duration` s at DT, run to the end (no stop at the surface) */
static ssScenario bench_scenario(double duration)
{
    ssScenario sc = ss_default_scenario();
    sc.run.dt = DT;
    sc.run.duration = duration;
    sc.run.stop_on_surface = 0;
    ssFloesDef *f = &sc.scene.floes;
    f->count = FLOES_PER_SUB;
    f->size[0] = f->size[1] = 1.2;
    f->size[2] = 0.3;
    f->density = 917.0;
    f->first[0] = sc.init.position[0] + 16.0;
    f->first[1] = sc.init.position[1];
    f->first[2] = 0.0;
    f->spacing[0] = f->spacing[2] = 0.0;
    f->spacing[1] = 2.0;
    f->afloat = 1;
    f->grid = FLOE_GRID;
    return sc;
}

/* The runner's step loop (ss_runner_loop) with one observer: every 100 steps the copies'
 * shallowest depths; at the end the timings and the copies' results. */
typedef struct Watch {
    double min_depth[N_SUBS];
} Watch;

static int on_step(void *user, const ssRunFrame *f, ssError *err)
{
    (void)err;
    Watch *w = user;
    if (f->step % 100 == 0)
        for (int k = 0; k < N_SUBS; k++) w->min_depth[k] = fmin(w->min_depth[k], ss_run_engine_copy_state(f->engine, k)[2]);
    return 0;
}

static ssStatus run_steps(ssRunEngine *e, const ssScenario *sc, SceneResult *r, ssError *err)
{
    Watch w;
    for (int k = 0; k < N_SUBS; k++) w.min_depth[k] = INFINITY;
    const ssRunObserver obs = {&w, NULL, NULL, on_step, NULL};
    ssRunSummary sum;
    const ssStatus st = ss_runner_loop(e, sc, NULL, &obs, 1, &sum, err);
    r->wall = sum.wall_time;
    r->steps = sum.steps;
    r->sim = sum.sim_time;
    ss_run_engine_times(e, &r->adapter, &r->model);
    ss_run_engine_phase_times(e, &r->ph);
    for (int k = 0; k < N_SUBS; k++) {
        if (ss_run_engine_copy_state(e, k)[2] <= sc->run.surfaced_depth) r->surfaced++;
        r->min_depth_mean += w.min_depth[k] / N_SUBS;
        ssSceneStats ss;
        ss_run_engine_copy_scene(e, k, &ss);
        for (int j = 0; j < ss.n_floes; j++) r->max_floe_speed = fmax(r->max_floe_speed, ss.floes[j].max_speed);
    }
    return st;
}

static json_t *num_or_null(double v) { return isfinite(v) ? json_real(v) : json_null(); }

static int print_json(const char *engine, const ssScenario *sc, const SceneResult *r, double rtf)
{
    json_t *o = json_pack("{s:s,s:s,s:i,s:i,s:f,s:f,s:f,s:I,s:f,s:f}", "benchmark", "scene", "engine", engine, "subs",
                          N_SUBS, "floes", N_FLOES, "dt_s", DT, "sim_time_s", r->sim, "wall_time_s", r->wall, "steps",
                          (json_int_t)r->steps, "realtime_factor", rtf, "target_realtime_factor", 5.0);
    json_object_set_new(o, "meets_target", json_boolean(rtf >= 5.0));
    json_object_set_new(o, "step_us", json_real(r->steps ? 1e6 * r->wall / (double)r->steps : 0.0));
    json_t *p = json_object();
    json_object_set_new(p, "subs_adapter_s", json_real(r->adapter));
    json_object_set_new(p, "subs_load_path_s", json_real(r->model));
    json_object_set_new(p, "floaters_s", json_real(r->ph.floaters_s));
    json_object_set_new(p, "collision_s", num_or_null(r->ph.collide_s));
    json_object_set_new(p, strcmp(engine, "ode") ? "engine_collision_and_solver_s" : "world_step_s",
                        json_real(r->ph.solver_s));
    json_object_set_new(o, "parts", p);
    json_object_set_new(o, "subs_surfaced", json_integer(r->surfaced));
    json_object_set_new(o, "subs_min_depth_mean_m", num_or_null(r->min_depth_mean));
    json_object_set_new(o, "max_floe_speed_mps", json_real(r->max_floe_speed));
    json_object_set_new(o, "grids", json_pack("{s:[i,i,i],s:[i,i,i],s:[i,i,i]}", "hull", sc->boat.hull.grid[0],
                                              sc->boat.hull.grid[1], sc->boat.hull.grid[2], "tank",
                                              sc->boat.tanks[0].tank.grid[0], sc->boat.tanks[0].tank.grid[1],
                                              sc->boat.tanks[0].tank.grid[2], "floe", FLOE_GRID, FLOE_GRID, FLOE_GRID));
    int jrc = json_dumpf(o, stdout, JSON_INDENT(2) | JSON_REAL_PRECISION(6) | JSON_PRESERVE_ORDER);
    json_decref(o);
    printf("\n");
    return jrc ? 1 : 0;
}

static void print_text(const char *engine, const SceneResult *r, double rtf)
{
    printf("scene: %d subs + %d floes in one %s world, dt %g s\n", N_SUBS, N_FLOES, engine, DT);
    printf("  %.2f s simulated in %.3f s: %.2fx real time (target >= 5x) %s\n", r->sim, r->wall, rtf,
           rtf >= 5.0 ? "" : "- BELOW TARGET");
    printf("  subs' adapter %.3f s (load path %.3f s), floaters %.3f s, ", r->adapter, r->model, r->ph.floaters_s);
    if (isfinite(r->ph.collide_s)) printf("collision %.3f s, world step %.3f s\n", r->ph.collide_s, r->ph.solver_s);
    else printf("Bullet collision + solver %.3f s\n", r->ph.solver_s);
    printf("  %d of %d subs surfaced (O within a hull radius of the sea; mean shallowest depth %.2f m: the floes "
           "hold them); fastest floe %.3f m/s\n", r->surfaced, N_SUBS, r->min_depth_mean, r->max_floe_speed);
}

int ss_bench_scene(const char *engine, double duration, int json)
{
    if (!(isfinite(duration) && duration > 0.0 && duration <= 3600.0)) {
        fprintf(stderr, "subsim bench scene: --duration %g: expected seconds in (0, 3600]\n", duration);
        return 2;
    }
    const ssRunBackend *b = ss_run_backend(engine);
    if (!b || !ss_run_backend_has_contact(b)) {
        fprintf(stderr, "subsim bench scene: --engine: '%s' %s (engines: %s; the scene needs ode or bullet)\n", engine,
                b ? "has no contact" : "is not available in this build", ss_run_backend_names());
        return 2;
    }
    ssScenario sc = bench_scenario(duration);
    ssError err = {0};
    ssModel *m = ss_model_create(&sc, &err);
    ssRunEngineOptions o = ss_default_run_engine_options();
    o.copies = N_SUBS;
    o.copies_per_row = PER_ROW;
    o.copy_spacing[0] = o.copy_spacing[1] = SPACING;
    o.time_phases = 1;
    ssRunEngine *e = m ? ss_run_engine_create(b, m, &o, &err) : NULL;
    SceneResult r;
    memset(&r, 0, sizeof r);
    const ssStatus st = e ? run_steps(e, &sc, &r, &err) : SS_ERR_INVALID;
    ss_run_engine_destroy(e);
    ss_model_destroy(m);
    if (st != SS_OK) {
        fprintf(stderr, "subsim bench scene: %s\n", err.message);
        return 1;
    }
    const double rtf = r.wall > 0 ? r.sim / r.wall : 0.0;
    if (json) return print_json(engine, &sc, &r, rtf);
    print_text(engine, &r, rtf);
    return 0;
}
