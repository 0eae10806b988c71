/* Every public function of common/ with NULL or invalid arguments (issue 15.9): each row of the
 * table calls one function the way a careless caller would and checks the documented answer
 * (SS_ERR_INVALID for an ssStatus, NULL / 0 / NaN for a getter, a no-op for a void function).
 * Each row runs in a child process, so a crash fails that row (and names it) instead of ending
 * the suite. Plus the invalid values the load path and the simulator must refuse: an all-zero
 * quaternion, t = NaN, and ss_sim_step(sim, 1e6), which must not return SS_OK with a state
 * thrown to z = 6e34. */
#define _POSIX_C_SOURCE 200809L
#include <math.h>
#include <stdio.h>
#include <string.h>
#include <sys/wait.h>
#include <unistd.h>

#include "ss_test.h"
#include "subsim/adapter.h"
#include "subsim/floater.h"
#include "subsim/guard.h"
#include "subsim/sim.h"

#define INV(call) ((call) == SS_ERR_INVALID)

static ssModel *g_model;  /* a small model for the rows that need a valid one */
static ssSim *g_sim;

static int r_model_loads(void)
{
    ssLoads L;
    double x[SS_MAX_STATE] = {0};
    ssError e;
    return INV(ss_model_loads(NULL, NULL, 0, x, &L, &e)) && INV(ss_model_loads(g_model, NULL, 0, NULL, &L, &e)) &&
           INV(ss_model_loads(g_model, NULL, 0, x, NULL, &e)) && INV(ss_model_loads(NULL, NULL, 0, NULL, NULL, NULL));
}
static int r_model_derivs(void)
{
    ssLoads L;
    double x[SS_MAX_STATE] = {0}, dx[SS_MAX_STATE];
    return INV(ss_model_derivs(NULL, NULL, 0, x, dx, &L, NULL)) && INV(ss_model_derivs(g_model, NULL, 0, NULL, dx, &L, NULL)) &&
           INV(ss_model_derivs(g_model, NULL, 0, x, NULL, &L, NULL));
}
static int r_model_getters(void)
{
    double x[SS_MAX_STATE];
    ss_model_initial_state(NULL, x);
    ss_model_initial_state(g_model, NULL);
    ss_model_destroy(NULL);
    return !ss_model_tank(NULL, 0) && !ss_model_tank(g_model, -1) && !ss_model_tank(g_model, 99) && !ss_model_hull(NULL) &&
           !ss_model_hydro(NULL) && !ss_model_dry(NULL) && !ss_model_scenario(NULL) && ss_model_state_size(NULL) == 0;
}
static int r_model_create(void)
{
    ssError e;
    return !ss_model_create(NULL, &e) && e.status == SS_ERR_INVALID && !ss_model_create(NULL, NULL);
}
static int r_scenario_validate(void) { return INV(ss_scenario_validate(NULL, NULL)); }
static int r_sim(void)
{
    ssError e;
    ssLoads L;
    long a = -1;
    ss_sim_destroy(NULL);
    ss_sim_counters(NULL, &a, NULL);
    return !ss_sim_create(NULL, &e) && INV(ss_sim_step(NULL, 1e-3, &e)) && isnan(ss_sim_time(NULL)) && !ss_sim_state(NULL) &&
           INV(ss_sim_loads(NULL, &L, &e)) && INV(ss_sim_loads(g_sim, NULL, &e)) && a == 0 &&
           INV(ss_sim_step(g_sim, NAN, &e)) && INV(ss_sim_step(g_sim, -1.0, &e)) && INV(ss_sim_step(g_sim, INFINITY, &e));
}
static int r_quat(void)
{
    double q[4] = {1, 0, 0, 0}, r[3] = {0, 0, 0}, R[3][3];
    ss_quat_to_euler(NULL, r);
    ss_quat_to_euler(q, NULL);
    ss_quat_from_euler(NULL, q);
    ss_quat_from_euler(r, NULL);
    ss_quat_to_matrix(NULL, R);
    ss_quat_to_matrix(q, NULL);
    const double I[3][3] = {{1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
    ss_quat_from_matrix(NULL, q);
    ss_quat_from_matrix(I, NULL);
    return 1;
}
static int r_tank(void)
{
    ssError e;
    ssWaterProps w;
    double d[3] = {0, 0, 1};
    ssTankDef td = ss_default_tank_def();
    td.shape = ss_shape_box(1, 1, 1);
    td.grid[0] = td.grid[1] = td.grid[2] = 8;
    ssTank *t = ss_tank_create(&td, &e);
    int ok = t && !ss_tank_create(NULL, &e) && INV(ss_shape_validate(NULL, &e)) && ss_shape_volume(NULL) == 0.0 &&
             ss_tank_memory_estimate(NULL) == 0 && !ss_tank_def(NULL) && ss_tank_capacity(NULL) == 0.0 &&
             ss_tank_cell_count(NULL) == 0 && !ss_tank_full(NULL) && INV(ss_tank_evaluate(NULL, NULL, 0.5, d, &w, &e)) &&
             INV(ss_tank_evaluate(t, NULL, 0.5, NULL, &w, &e)) && INV(ss_tank_evaluate(t, NULL, 0.5, d, NULL, &e)) &&
             INV(ss_tank_evaluate(t, NULL, NAN, d, &w, &e)) && INV(ss_tank_evaluate_sort(NULL, 0.5, d, &w, &e)) &&
             INV(ss_tank_moments_below(NULL, d, 0, &w, &e)) && INV(ss_tank_moments_below(t, NULL, 0, &w, &e)) &&
             INV(ss_tank_moments_below(t, d, 0, NULL, &e)) && INV(ss_exact_evaluate(NULL, 1000, 0.5, d, &w, &e)) &&
             INV(ss_exact_evaluate(&td.shape, 1000, 0.5, NULL, &w, &e)) && INV(ss_exact_evaluate(&td.shape, 1000, 0.5, d, NULL, &e));
    ss_tank_destroy(t);
    ss_tank_destroy(NULL);
    double R[3][3], c[3], I[3][3];
    ss_down_from_euler(0, 0, 0, NULL);
    ss_rotation_from_euler(0, 0, 0, NULL);
    ss_props_to_world(NULL, &w, c, I);
    ss_props_to_world(SS_CONST_M3(R), NULL, c, I);
    return ok;
}
static int r_hull(void)
{
    ssError e;
    ssSubmergence s;
    double R[3][3] = {{1, 0, 0}, {0, 1, 0}, {0, 0, 1}}, t[6];
    ss_hull_destroy(NULL);
    return INV(ss_hull_validate(NULL, &e)) && ss_hull_radius(NULL, 0) == 0.0 && ss_hull_wetted_area(NULL) == 0.0 &&
           !ss_hull_create(NULL, &e) && !ss_hull_def(NULL) && ss_hull_line_intervals(NULL, 2, 0, 0, t, 3) == 0 &&
           ss_hull_line_intervals(ss_model_hull(g_model), 2, 0, 0, NULL, 3) == 0 && ss_hull_cell_count(NULL) == 0 &&
           ss_hull_volume(NULL, NULL) == 0.0 && INV(ss_hull_submergence(NULL, SS_CONST_M3(R), 0, 0, &s, &e)) &&
           INV(ss_hull_submergence(ss_model_hull(g_model), NULL, 0, 0, &s, &e)) &&
           INV(ss_hull_submergence(ss_model_hull(g_model), SS_CONST_M3(R), 0, 0, NULL, &e));
}
static int r_hydro(void)
{
    ssError e;
    ssHydro h;
    ssHydroDef d = ss_default_hydro_def();
    ssHullDef hd = ss_default_hull_def();
    double k[3], MA[6][6], nu[6] = {1, 0, 0, 0, 0, 0}, tau[6], der[SS_DERIV_COUNT];
    ss_hydro_added_mass(NULL, 1, MA);
    ss_hydro_added_mass(ss_model_hydro(g_model), 1, NULL);
    ss_hydro_loads(NULL, nu, 1, tau, NULL);
    ss_hydro_loads(ss_model_hydro(g_model), NULL, 1, tau, NULL);
    ss_hydro_loads(ss_model_hydro(g_model), nu, 1, NULL, NULL);
    ss_hydro_linear_derivatives(NULL, 1, der);
    ss_hydro_linear_derivatives(ss_model_hydro(g_model), 1, NULL);
    return INV(ss_hydro_validate(NULL, &e)) && INV(ss_hydro_spheroid_k(1, 0.1, NULL)) &&
           INV(ss_hydro_spheroid_k(NAN, 0.1, k)) && INV(ss_hydro_build(NULL, &hd, 1025, &h, &e)) &&
           INV(ss_hydro_build(&d, NULL, 1025, &h, &e)) && INV(ss_hydro_build(&d, &hd, 1025, NULL, &e)) &&
           isnan(ss_hydro_resistance(NULL, 1.0));
}
static int r_massprops(void)
{
    ssError e;
    ssMassProps mp = {0}, out;
    double I[3][3], p[3] = {0, 0, 0}, M[6][6], cen[1][3] = {{0, 0, 0}};
    ssWaterProps w = {0};
    mp.mass = 1;
    mp.inertia[0][0] = mp.inertia[1][1] = mp.inertia[2][2] = 1;
    ss_massprops_inertia_about(NULL, p, I);
    ss_massprops_inertia_about(&mp, NULL, I);
    ss_massprops_inertia_about(&mp, p, NULL);
    ss_water_to_body(NULL, SS_CONST_M3(I), p, &out);
    ss_water_to_body(&w, NULL, p, &out);
    ss_massprops_mrb(NULL, M);
    ss_massprops_mrb(&mp, NULL);
    return INV(ss_massprops_combine(NULL, 1, &out, &e)) && INV(ss_massprops_combine(&mp, 1, NULL, &e)) &&
           INV(ss_compose_boat(NULL, 0, NULL, NULL, SS_CONST_M3(cen), SS_CONDITION_FULL, &out, &e)) &&
           INV(ss_compose_boat(&mp, 0, NULL, NULL, NULL, SS_CONDITION_FULL, NULL, &e)) &&
           INV(ss_compose_boat(&mp, 1, NULL, NULL, SS_CONST_M3(cen), SS_CONDITION_FULL, &out, &e));
}
static int r_blow(void)
{
    ssError e;
    ssBlowPressureDef d = ss_default_blow_pressure_def();
    ssBlowState s = {0};
    ssBlowEnv env = {0};
    ssBlowRates r;
    ssBlowQuasiSteady q;
    double a, b;
    return INV(ss_blow_schedule_validate(NULL, &e)) && isnan(ss_blow_schedule_mass(NULL, 1, 0)) &&
           isnan(ss_blow_schedule_rate(NULL, 1, 0)) && INV(ss_blow_pressure_validate(NULL, &e)) &&
           ss_blow_flask_mass0(NULL) == 0.0 && INV(ss_blow_flask_state(NULL, 1, &a, &b, &e)) &&
           INV(ss_blow_flask_state(&d, 1, NULL, &b, &e)) && INV(ss_blow_pressure_init(NULL, 1, 0.5, 1, 1e5, 1025, 9.81, &s, &e)) &&
           INV(ss_blow_pressure_init(&d, 1, 0.5, 1, 1e5, 1025, 9.81, NULL, &e)) &&
           INV(ss_blow_pressure_derivs(NULL, &s, 0, &env, &r, &e)) && INV(ss_blow_pressure_derivs(&d, NULL, 0, &env, &r, &e)) &&
           INV(ss_blow_pressure_derivs(&d, &s, 0, NULL, &r, &e)) && INV(ss_blow_pressure_derivs(&d, &s, 0, &env, NULL, &e)) &&
           INV(ss_blow_quasi_steady(NULL, 1, 0, &env, &q, &e)) && INV(ss_blow_quasi_steady(&d, 1, 0, NULL, &q, &e)) &&
           INV(ss_blow_quasi_steady(&d, 1, 0, &env, NULL, &e)) && INV(ss_blow_choked_delivery_time(NULL, 1, &a, &b, &e)) &&
           INV(ss_blow_choked_delivery_time(&d, 1, NULL, &b, &e));
}
static int r_floater(void)
{
    ssError e;
    ssFloaterLoads L;
    ssFloaterPose ps;
    memset(&ps, 0, sizeof ps);
    double c[3], I[3][3], a[3], p[3] = {0, 0, 0}, R[3][3] = {{1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
    ss_floater_destroy(NULL);
    ss_floater_solid(NULL, c, I);
    ss_floater_projected_areas(NULL, a);
    return !ss_floater_create(NULL, &e) && !ss_floater_def(NULL) && ss_floater_volume(NULL) == 0.0 &&
           INV(ss_floater_loads(NULL, &ps, &L, &e)) && ss_floater_submerged(NULL, p, SS_CONST_M3(R), c) == 0.0;
}
static int r_adapter(void)
{
    ssError e;
    ssFrameMap map;
    ssWorldFrame wf = ss_default_world_frame();
    ssMassProps mp = {0};
    ssAddedMassSplit sp;
    ssEngineMass em;
    ssLoads L;
    ssAdapterHistory h = {0};
    ssEngineBody eb;
    memset(&eb, 0, sizeof eb);
    double ma[6][6] = {{0}}, v[3] = {0, 0, 0}, q[4] = {1, 0, 0, 0}, R[3][3], x[13] = {0}, f[3], t[3], nu[6] = {0};
    double sc, rho, rho0, eig[6], A[36] = {0};
    memset(&L, 0, sizeof L);
    ss_frame_map_init(&map, &wf, 0, &e);
    ss_frame_vec_to_ned(NULL, v, v);
    ss_frame_vec_from_ned(&map, NULL, v);
    ss_frame_pos_to_ned(&map, v, NULL);
    ss_frame_pos_from_ned(NULL, v, v);
    ss_frame_quat_to_ned(NULL, q, q);
    ss_frame_quat_from_ned(&map, NULL, q);
    ss_frame_rot_body_to_ned(NULL, SS_CONST_M3(R), R);
    ss_frame_tensor_from_frd(&map, NULL, R);
    ss_frame_state_from_engine(NULL, &eb, v, x);
    ss_frame_state_from_engine(&map, NULL, v, x);
    ss_frame_state_to_engine(&map, NULL, v, &eb);
    ss_frame_state_to_engine(&map, x, v, NULL);
    ss_adapter_engine_wrench(NULL, &sp, nu, nu, f, t);
    ss_adapter_engine_wrench(&L, NULL, nu, nu, f, t);
    ss_adapter_nu_dot(NULL, nu, v, v, v, v, 0.1, nu);
    ss_adapter_timing_add(NULL, 1, 1);
    ss_adapter_timing_estimate(NULL, 1, &sc, &rho);
    return INV(ss_frame_map_init(NULL, &wf, 0, &e)) && INV(ss_frame_map_init(&map, NULL, 0, &e)) &&
           INV(ss_massprops_check(NULL, "boat", &e)) && INV(ss_added_mass_split(NULL, SS_CONST_M6(ma), 0, 1, &sp, &e)) &&
           INV(ss_added_mass_split(&mp, NULL, 0, 1, &sp, &e)) && INV(ss_added_mass_split(&mp, SS_CONST_M6(ma), 0, 1, NULL, &e)) &&
           INV(ss_adapter_mass_target(NULL, &mp, SS_CONST_M6(ma), 0, 1, NULL, &em, &e)) &&
           INV(ss_adapter_mass_target(&map, NULL, SS_CONST_M6(ma), 0, 1, NULL, &em, &e)) &&
           INV(ss_adapter_mass_target(&map, &mp, SS_CONST_M6(ma), 0, 1, NULL, NULL, &e)) &&
           ss_adapter_mass_unchanged(NULL, &mp, SS_CONST_M6(ma), 1) == 0 && isinf(ss_added_mass_spectral_radius(NULL)) &&
           ss_added_mass_balance_scale(NULL, &rho) == 1.0 && ss_sym_eigenvalues(6, NULL, eig) == -1 &&
           ss_sym_eigenvalues(6, A, NULL) == -1 &&
           INV(ss_adapter_startup_check(NULL, SS_CONST_M6(ma), 0, 1, 1, &sc, &rho, &rho0, &e)) &&
           INV(ss_adapter_step_wrench(NULL, &L, &sp, x, NULL, 0.1, 0, &h, NULL, f, t, &e)) &&
           INV(ss_adapter_step_wrench(&map, NULL, &sp, x, NULL, 0.1, 0, &h, NULL, f, t, &e)) &&
           INV(ss_adapter_step_wrench(&map, &L, NULL, x, NULL, 0.1, 0, &h, NULL, f, t, &e)) &&
           INV(ss_adapter_step_wrench(&map, &L, &sp, NULL, NULL, 0.1, 0, &h, NULL, f, t, &e)) &&
           INV(ss_adapter_step_wrench(&map, &L, &sp, x, NULL, 0.1, 0, NULL, NULL, f, t, &e)) &&
           ss_adapter_rho_check(NULL, 1000, 1000, 1, 1, 1.5, &rho, NULL) == 1.5;
}
static int r_guard(void)
{
    ssError e;
    double x[SS_MAX_STATE] = {0};
    double p[4][3];
    return INV(ss_guard_check(NULL, NULL, 1e-3, NULL, &e)) && INV(ss_guard_step(NULL, NULL, 0, x, &e)) &&
           INV(ss_guard_step(g_model, NULL, 0, NULL, &e)) && ss_guard_hull_points(NULL, p, 4) == 0;
}
static int r_error(void)
{
    return ss_error_set(NULL, SS_ERR_NUMERIC, NULL, "%s", "x") == SS_ERR_NUMERIC && ss_status_string((ssStatus)99) != NULL;
}

/* The load path refuses states that are not states. */
static int r_bad_states(void)
{
    ssError e;
    ssLoads L;
    double x[SS_MAX_STATE];
    ss_model_initial_state(g_model, x);
    x[3] = x[4] = x[5] = x[6] = 0.0; /* all-zero quaternion */
    int q0 = ss_model_loads(g_model, NULL, 0.0, x, &L, &e) == SS_ERR_INVALID;
    if (!q0) fprintf(stderr, "all-zero quaternion: status %d (%s)\n", (int)e.status, e.message);
    ss_model_initial_state(g_model, x);
    int tn = ss_model_loads(g_model, NULL, NAN, x, &L, &e) == SS_ERR_INVALID;
    if (!tn) fprintf(stderr, "t = NaN: status %d (%s)\n", (int)e.status, e.message);
    return q0 && tn;
}

/* ss_sim_step with an absurd step must not report success with an absurd state. */
static int r_huge_step(void)
{
    ssError e;
    ssSim *s = ss_sim_create(g_model, &e);
    if (!s) return 0;
    ssStatus st = ss_sim_step(s, 1e6, &e);
    const double *x = ss_sim_state(s);
    int ok = st != SS_OK || (fabs(x[2]) < 1e6 && isfinite(x[2]));
    printf("ss_sim_step(sim, 1e6): status %d (%s), z = %g m, t = %g s\n", (int)st, st ? e.message : "", x[2], ss_sim_time(s));
    ss_sim_destroy(s);
    return ok;
}

typedef struct Row {
    const char *what;
    int (*fn)(void);
} Row;

static const Row ROWS[] = {
    {"ss_model_loads: NULL model / x / out", r_model_loads},
    {"ss_model_derivs: NULL model / x / dxdt", r_model_derivs},
    {"ss_model_tank/hull/hydro/dry/scenario/state_size/initial_state: NULL", r_model_getters},
    {"ss_model_create(NULL)", r_model_create},
    {"ss_scenario_validate(NULL)", r_scenario_validate},
    {"ss_sim_*: NULL sim, bad dt", r_sim},
    {"ss_quat_*: NULL", r_quat},
    {"tank.h: NULL tank / def / shape / down / out, NaN volume", r_tank},
    {"hull.h: NULL hull / def / R / out", r_hull},
    {"hydro.h: NULL def / hull / out / hydro", r_hydro},
    {"massprops.h: NULL parts / out / tank centres", r_massprops},
    {"blow.h: NULL def / state / env / out", r_blow},
    {"floater.h: NULL floater / def / pose", r_floater},
    {"adapter.h: NULL map / mass / split / loads / history", r_adapter},
    {"guard.h: NULL model / state", r_guard},
    {"base.h: ss_error_set(NULL), ss_status_string(99)", r_error},
    {"ss_model_loads: all-zero quaternion, t = NaN", r_bad_states},
    {"ss_sim_step(sim, 1e6): no SS_OK at an absurd state", r_huge_step},
};

int main(void)
{
    ssError e;
    ssScenario sc = ss_default_scenario();
    sc.boat.hull.grid[0] = 44; /* a coarse model: the rows need one, not its accuracy */
    sc.boat.hull.grid[1] = 10;
    sc.boat.hull.grid[2] = 16;
    for (int k = 0; k < sc.boat.n_tanks; k++) sc.boat.tanks[k].tank.grid[0] = sc.boat.tanks[k].tank.grid[1] = sc.boat.tanks[k].tank.grid[2] = 8;
    g_model = ss_model_create(&sc, &e);
    if (!g_model) {
        fprintf(stderr, "model: %s\n", e.message);
        return 1;
    }
    g_sim = ss_sim_create(g_model, &e);
    for (size_t i = 0; i < sizeof ROWS / sizeof ROWS[0]; i++) {
        fflush(stdout);
        fflush(stderr);
        pid_t pid = fork();
        if (pid == 0) _exit(ROWS[i].fn() ? 0 : 1);
        int st = 0;
        waitpid(pid, &st, 0);
        char w[256];
        if (WIFSIGNALED(st)) {
            snprintf(w, sizeof w, "%s: crashed (signal %d)", ROWS[i].what, WTERMSIG(st));
            SS_CHECK(w, 0);
        } else {
            snprintf(w, sizeof w, "%s: documented error", ROWS[i].what);
            SS_CHECK(w, WIFEXITED(st) && WEXITSTATUS(st) == 0);
        }
    }
    ss_sim_destroy(g_sim);
    ss_model_destroy(g_model);
    return ss_test_finish("robust_api");
}
