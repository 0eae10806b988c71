/* subsim demo: the seed paper's tank validation (cube, cylinder) and the grid study. */
#define _POSIX_C_SOURCE 200809L
#include "cli_cmds.h"
#include "cli_util.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

#include "subsim/tank.h"

static const char *DEMO_HELP =
    "usage: subsim demo tanks [--grid N]\n"
    "       subsim demo convergence [--json]\n"
    "\n"
    "tanks        the seed paper's validation (section 2.3): the 0.2 m cube full, with 1.5 kg\n"
    "             removed, then pitched 30 deg; a vertical cylinder with 1.5 and 3.0 kg removed and\n"
    "             pitched 30 deg; the horizontal ballast-tank cylinder full (Eq. 1) and part-filled\n"
    "             (circular segment). Columns: the cell model at N^3 (default 100), the exact\n"
    "             evaluator, the analytic formula, the paper's printed value (z up in the paper,\n"
    "             z down here, so the paper's -18.75 mm reads +18.75 mm).\n"
    "convergence  Table-4-style study: cube of step 3 on grids 2^3 .. 100^3, errors of the\n"
    "             centre of mass and the inertia against the exact evaluator.\n";

#define PI 3.14159265358979323846
#define NA ((double)NAN)

typedef struct Case {
    ssWaterProps cells, exact;
    double R[3][3];
    double down[3];
} Case;

/* Evaluates one state with the cell model (grid n^3 or the given grid) and the exact evaluator. */
static int eval_case(const ssShape *shape, const int grid[3], double density, double volume,
                     double pitch_deg, Case *c)
{
    ssError err = {0};
    double p = pitch_deg * PI / 180.0;
    ss_rotation_from_euler(0, p, 0, c->R);
    ss_down_from_euler(0, p, 0, c->down);
    ssTankDef def = ss_default_tank_def();
    def.shape = *shape;
    def.density = density;
    memcpy(def.grid, grid, sizeof def.grid);
    ssTank *t = ss_tank_create(&def, &err);
    if (!t) {
        fprintf(stderr, "subsim demo: %s\n", err.message);
        return 0;
    }
    ssStatus s1 = ss_tank_evaluate(t, NULL, volume, c->down, &c->cells, &err);
    ss_tank_destroy(t);
    ssStatus s2 = s1 == SS_OK ? ss_exact_evaluate(shape, density, volume, c->down, &c->exact, &err) : s1;
    if (s2 != SS_OK) {
        fprintf(stderr, "subsim demo: %s\n", err.message);
        return 0;
    }
    return 1;
}

static double dotv(const double a[3], const double b[3])
{
    return a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
}

static void header(const char *title)
{
    printf("\n%s\n", title);
    printf("  %-34s %12s %12s %12s %12s %10s\n", "quantity", "cells", "exact", "analytic", "paper",
           "cells-exact");
}

static void row(const char *q, double cells, double exact, double analytic, double paper)
{
    printf("  %-34s %12.5f %12.5f ", q, cells, exact);
    if (isnan(analytic)) printf("%12s ", "-"); else printf("%12.5f ", analytic);
    if (isnan(paper)) printf("%12s ", "-"); else printf("%12.2f ", paper);
    printf("%10.2e\n", cells - exact);
}

/* Rows common to every state: mass, CM (tank z or world vertical) and the diagonal inertia. */
static void rows_props(const Case *c, double an_mass, double an_cmz, double paper_cmz,
                       int vertical, const double an_I[3])
{
    row("mass, kg", c->cells.mass, c->exact.mass, an_mass, NA);
    if (vertical)
        row("CM along world vertical, mm", 1e3 * dotv(c->cells.com, c->down),
            1e3 * dotv(c->exact.com, c->down), 1e3 * an_cmz, paper_cmz);
    else
        row("CM z (tank axes, down), mm", 1e3 * c->cells.com[2], 1e3 * c->exact.com[2],
            1e3 * an_cmz, paper_cmz);
    static const char *names[3] = {"Ixx about CM (tank), kg m^2", "Iyy about CM (tank), kg m^2",
                                   "Izz about CM (tank), kg m^2"};
    for (int i = 0; i < 3; i++)
        row(names[i], c->cells.inertia[i][i], c->exact.inertia[i][i], an_I ? an_I[i] : NA, NA);
}

static int demo_tanks(int n)
{
    const int grid[3] = {n, n, n};
    Case c;
    /* --- cube 0.2 m, rho 1000 (paper 2.3.1) --- */
    const double a = 0.2, rho = 1000.0;
    ssShape cube = ss_shape_box(a, a, a);
    printf("subsim tank validation (seed paper section 2.3); cells at %d^3, rho = 1000 kg/m^3\n", n);
    header("Cube 0.2 x 0.2 x 0.2 m, step 1: full");
    if (!eval_case(&cube, grid, rho, a * a * a, 0, &c)) return CLI_FAILURE;
    double m = 8.0, If[3] = {m * a * a / 6, m * a * a / 6, m * a * a / 6};
    rows_props(&c, m, 0.0, 0.0, 0, If);
    header("Cube, step 2: 1.5 kg removed from the top, level");
    if (!eval_case(&cube, grid, rho, 6.5e-3, 0, &c)) return CLI_FAILURE;
    double h = 6.5e-3 / (a * a);
    m = 6.5;
    double I2[3] = {m * (a * a + h * h) / 12, m * (a * a + h * h) / 12, m * (2 * a * a) / 12};
    rows_props(&c, m, (a - h) / 2, 18.75, 0, I2);
    header("Cube, step 3: step-2 water, tank pitched 30 deg, re-levelled");
    if (!eval_case(&cube, grid, rho, 6.5e-3, 30, &c)) return CLI_FAILURE;
    rows_props(&c, m, NA, 19.12, 1, NULL);

    /* --- vertical cylinder r = 0.07 (paper 2.3.2; length not printed: 0.30 m chosen) --- */
    const double r = 0.07, L = 0.30;
    ssShape vc = ss_shape_cylinder(r, L, 2);
    double area = PI * r * r, full = rho * area * L;
    printf("\nVertical cylinder r = 0.07 m (reproduces the paper's first value), length 0.30 m (not\n"
           "printed in the paper: chosen), full %.4f kg. Paper values are for its own tank.\n", full);
    const double removed[2] = {1.5, 3.0}, paper_cm[2] = {48.75, 96.01};
    for (int k = 0; k < 2; k++) {
        char title[96];
        snprintf(title, sizeof title, "Vertical cylinder, %.1f kg removed from the top, level", removed[k]);
        header(title);
        double mw = full - removed[k], hw = mw / (rho * area);
        if (!eval_case(&vc, grid, rho, mw / rho, 0, &c)) return CLI_FAILURE;
        double Ic[3] = {mw * (3 * r * r + hw * hw) / 12, mw * (3 * r * r + hw * hw) / 12, mw * r * r / 2};
        rows_props(&c, mw, (L - hw) / 2, paper_cm[k], 0, Ic);
    }
    header("Vertical cylinder, 3.0 kg removed, pitched 30 deg");
    if (!eval_case(&vc, grid, rho, (full - 3.0) / rho, 30, &c)) return CLI_FAILURE;
    rows_props(&c, full - 3.0, NA, 86.63, 1, NULL);

    /* --- horizontal ballast-tank cylinder (Eq. 1), axis x --- */
    const double rb = 0.15, B = 0.5;
    ssShape hc = ss_shape_cylinder(rb, B, 0);
    double mf = rho * PI * rb * rb * B;
    printf("\nHorizontal ballast-tank cylinder, axis x, r = 0.15 m, B = 0.5 m (paper Eq. 1)\n");
    header("Horizontal cylinder, full");
    if (!eval_case(&hc, grid, rho, mf / rho, 0, &c)) return CLI_FAILURE;
    double Ih[3] = {mf * rb * rb / 2, mf * (3 * rb * rb + B * B) / 12, mf * (3 * rb * rb + B * B) / 12};
    rows_props(&c, mf, 0.0, NA, 0, Ih);
    /* level part-fill with water depth h = r(1 - cos(alpha)): circular segment */
    const double alphas[2] = {PI / 2, PI / 3};
    for (int k = 0; k < 2; k++) {
        double al = alphas[k], As = rb * rb * (al - sin(al) * cos(al));
        double yc = 2 * rb * pow(sin(al), 3) / (3 * (al - sin(al) * cos(al)));
        char title[112];
        snprintf(title, sizeof title, "Horizontal cylinder, level, water depth %.4f m (segment half-angle %.0f deg)",
                 rb * (1 - cos(al)), al * 180 / PI);
        header(title);
        if (!eval_case(&hc, grid, rho, As * B, 0, &c)) return CLI_FAILURE;
        rows_props(&c, rho * As * B, yc, NA, 0, NULL);
    }
    printf("\nAll CM values in mm, z down (the paper prints z up: -18.75 there is +18.75 here).\n");
    return CLI_OK;
}

static int demo_convergence(int json)
{
    static const int ns[] = {2, 4, 6, 8, 16, 32, 50, 64, 100};
    const double a = 0.2, rho = 1000.0;
    ssShape cube = ss_shape_box(a, a, a);
    json_t *rows = json_array();
    if (!json) {
        printf("Grid study (seed paper Table 4): 0.2 m cube, 1.5 kg removed, pitched 30 deg,\n"
               "errors against the exact evaluator (CM error relative to |CM|, inertia relative).\n");
        printf("  %-10s %10s %14s %12s %12s %12s\n", "grid", "cells", "CM vert, mm", "CM err %",
               "I err % max", "Izz err %");
    }
    double worst_from16 = 0.0;
    for (size_t k = 0; k < sizeof ns / sizeof ns[0]; k++) {
        int n = ns[k], grid[3] = {n, n, n};
        Case c;
        if (!eval_case(&cube, grid, rho, 6.5e-3, 30, &c)) {
            json_decref(rows);
            return CLI_FAILURE;
        }
        double d[3] = {c.cells.com[0] - c.exact.com[0], c.cells.com[1] - c.exact.com[1],
                       c.cells.com[2] - c.exact.com[2]};
        double cm_err = 100.0 * sqrt(dotv(d, d) / dotv(c.exact.com, c.exact.com));
        double ierr = 0.0, ierr_i[3];
        for (int i = 0; i < 3; i++) {
            ierr_i[i] = 100.0 * fabs(c.cells.inertia[i][i] - c.exact.inertia[i][i]) / c.exact.inertia[i][i];
            ierr = fmax(ierr, ierr_i[i]);
        }
        if (n >= 16)
            worst_from16 = fmax(worst_from16, fmax(cm_err, ierr));
        if (json) {
            json_array_append_new(rows, json_pack("{s:i,s:i,s:f,s:f,s:f,s:[f,f,f]}", "n", n, "cells",
                                                  n * n * n, "com_vertical_mm", 1e3 * dotv(c.cells.com, c.down),
                                                  "com_error_pct", cm_err, "inertia_error_pct", ierr,
                                                  "inertia_diag_error_pct", ierr_i[0], ierr_i[1], ierr_i[2]));
        } else {
            char g[16];
            snprintf(g, sizeof g, "%d^3", n);
            printf("  %-10s %10d %14.4f %12.5f %12.5f %12.5f\n", g, n * n * n,
                   1e3 * dotv(c.cells.com, c.down), cm_err, ierr, ierr_i[2]);
        }
    }
    if (json)
        return cli_json_print(json_pack("{s:s,s:o,s:f}", "study", "cube step 3 (1.5 kg removed, pitch 30 deg)",
                                        "rows", rows, "max_error_pct_from_16", worst_from16));
    json_decref(rows);
    printf("largest error from 16^3 on: %.4f %%\n", worst_from16);
    return CLI_OK;
}

int cmd_demo(int argc, char **argv)
{
    DemoArgs a;
    char pmsg[1024];
    int prc = cli_parse_demo(argc, argv, &a, pmsg, sizeof pmsg);
    if (a.help) {
        fputs(DEMO_HELP, prc == CLI_OK ? stdout : stderr);
        return prc;
    }
    if (prc != CLI_OK) {
        fprintf(stderr, "%s\n", pmsg);
        return prc;
    }
    if (a.kind == CLI_DEMO_TANKS)
        return demo_tanks(a.grid);
    return demo_convergence(a.json);
}
