/* The run and comparison plots: gnuplot scripts written from data, every string quoted
 * (ss_gp_fputq), run through ss_gnuplot_run (no shell). */
#define _POSIX_C_SOURCE 200809L
#include "subsim_io/plots.h"

#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <string.h>
#include <sys/stat.h>

/* One colour per run (run plots) or per engine/integrator pair (compare), never black (black is
 * the reference); colour-blind-safe first (Okabe-Ito), then Tableau. */
static const char *const COLOURS[] = {"#0072B2", "#D55E00", "#009E73", "#CC79A7", "#E69F00", "#56B4E9",
                                      "#8C564B", "#7F7F7F", "#BCBD22", "#9467BD", "#17BECF", "#F0E442"};
#define N_COLOURS ((int)(sizeof COLOURS / sizeof COLOURS[0]))
/* open markers of decreasing size: equal points of two pairs stay visible, one inside the other */
static const int MARKERS[] = {6, 4, 8, 12, 2, 1, 10, 14, 3};
static const double MARKER_SIZE[] = {2.6, 2.2, 1.9, 1.6, 1.4, 1.2, 1.1, 1.0, 1.0};
#define N_MARKERS ((int)(sizeof MARKERS / sizeof MARKERS[0]))

static void palette(FILE *g)
{
    for (int i = 0; i < N_COLOURS; i++) fprintf(g, "set linetype %d lc rgb '%s' lw 2\n", i + 1, COLOURS[i]);
    fprintf(g, "set linetype cycle %d\n", N_COLOURS);
}

/* `set TARGET 'head: what'."\n".'description'` (description cut to one readable line). */
static void title_cmd(FILE *g, const char *target, const char *head, const char *what, const char *desc)
{
    char t[600];
    snprintf(t, sizeof t, "%s%s%s", head ? head : "", head && what ? ": " : "", what ? what : "");
    fprintf(g, "set %s ", target);
    ss_gp_fputq(g, t);
    if (desc && desc[0]) {
        char d[200];
        size_t n = strlen(desc);
        if (n > 150) {
            snprintf(d, sizeof d, "%.146s ...", desc);
            /* no half UTF-8 character before the ellipsis */
            char *e = strstr(d, " ...");
            while (e > d && ((unsigned char)e[-1] & 0xC0) == 0x80) memmove(e - 1, e, strlen(e) + 1), e--;
            if (e > d && ((unsigned char)e[-1] & 0xC0) == 0xC0) memmove(e - 1, e, strlen(e) + 1);
        } else {
            snprintf(d, sizeof d, "%s", desc);
        }
        fputs(".\"\\n\".", g);
        ss_gp_fputq(g, d);
    }
    fputc('\n', g);
}

/* `'./DIR/FILE'` */
static void file_arg(FILE *g, const char *dir, const char *file)
{
    char p[1200];
    if (dir[0] == '/') snprintf(p, sizeof p, "%s/%s", dir, file);
    else if (!strcmp(dir, ".")) snprintf(p, sizeof p, "./%s", file);
    else if (!strncmp(dir, "./", 2) || !strncmp(dir, "../", 3)) snprintf(p, sizeof p, "%s/%s", dir, file);
    else snprintf(p, sizeof p, "./%s/%s", dir, file);
    ss_gp_fputq(g, p);
}

static ssStatus gp_close(FILE *g, const char *script, ssError *err)
{
    int bad = ferror(g);
    if (fclose(g) != 0 || bad) return ss_error_set(err, SS_ERR_IO, "plots", "cannot write %s: %s", script, strerror(errno));
    return SS_OK;
}

/* ---- run plots ---- */

static void tank_name(const ssRunPlotSpec *s, int k, char *out, size_t n)
{
    if (s->tank_names && s->tank_names[k] && s->tank_names[k][0]) snprintf(out, n, "%s", s->tank_names[k]);
    else snprintf(out, n, "tank %d", k + 1);
}

static double run_width(const ssRunPlotSpec *s, int r)
{
    return s->n_runs > 1 ? 1.5 + 1.5 * (double)(s->n_runs - 1 - r) : 2.0;
}

/* One multiplot panel: a column of a CSV over all runs (and all tanks when per_tank). A single
 * run colours its tanks; several runs colour the runs and dash the tanks. */
static void panel(FILE *g, const ssRunPlotSpec *s, const char *file, int col, const char *ylabel, const char *title,
                  int per_tank)
{
    fputs("set title ", g);
    ss_gp_fputq(g, title);
    fputs("\nset ylabel ", g);
    ss_gp_fputq(g, ylabel);
    fputc('\n', g);
    int entries = per_tank ? s->n_runs * s->n_tanks : s->n_runs;
    fputs(entries > 1 ? "set key outside bottom center horizontal\n" : "unset key\n", g);
    fputs("plot ", g);
    int first = 1;
    for (int r = 0; r < s->n_runs; r++) {
        int nk = per_tank ? s->n_tanks : 1;
        for (int k = 0; k < nk; k++) {
            if (!first) fputs(", \\\n     ", g);
            first = 0;
            file_arg(g, s->runs[r].dir, file);
            if (per_tank) {
                /* rows cycle through the tanks at each output time: every n_tanks-th row; the CG
                 * of an empty tank is only a convention (its deepest point): not drawn */
                if (col == 4) fprintf(g, " skip 1 every %d::%d using 1:4", s->n_tanks, k);
                else fprintf(g, " skip 1 every %d::%d using 1:(column(4) > 0 ? column(%d) : NaN)", s->n_tanks, k, col);
            } else {
                fprintf(g, " skip 1 using 1:%d", col);
            }
            int lt = s->n_runs > 1 ? r + 1 : (per_tank ? k + 1 : 1);
            /* several runs: the first drawn widest, so equal curves all stay visible */
            fprintf(g, " with lines lt %d dt %d lw %.1f title ", lt, s->n_runs > 1 && per_tank ? k + 1 : 1,
                    run_width(s, r));
            char t[300], tn[100];
            tank_name(s, k, tn, sizeof tn);
            if (per_tank && s->n_runs > 1) snprintf(t, sizeof t, "%s, %s", s->runs[r].label, tn);
            else if (per_tank) snprintf(t, sizeof t, "%s", tn);
            else snprintf(t, sizeof t, "%s", s->runs[r].label);
            ss_gp_fputq(g, t);
        }
    }
    fputc('\n', g);
}

static void obstacle_lines(FILE *g, const double depth[2])
{
    static const char *what[2] = {"ice underside", "seabed"};
    for (int i = 0; i < 2; i++)
        if (isfinite(depth[i])) fprintf(g, ", \\\n     %.9g with lines lc rgb '#5A3A1A' dt 2 lw 2 title '%s'", depth[i], what[i]);
}

static void contact_figure(FILE *g, const ssRunPlotSpec *s)
{
    fputs("set output 'contact.png'\nset terminal pngcairo size 1400,900 font 'Sans,10' noenhanced\n", g);
    title_cmd(g, "multiplot layout 2,1 title", s->title, "contact with the obstacles", s->description);
    fputs("set lmargin at screen 0.07\nset rmargin at screen 0.70\nset key at screen 0.72, graph 1 left top Left reverse vertical maxcols 1\n"
          "set xlabel 't (s)'\n", g);
    fputs("set title 'contact force on the hull (log axis: the impact and the resting force both readable)'\n"
          "set ylabel 'N'\nset logscale y\nset format y '%g'\nplot ", g);
    for (int r = 0; r < s->n_runs; r++) {
        if (r) fputs(", \\\n     ", g);
        file_arg(g, s->runs[r].dir, "contact.csv");
        fprintf(g, " skip 1 using 1:(column(2) > 0 ? column(2) : NaN) with lines lt %d lw %.1f title ", r + 1,
                run_width(s, r));
        char t[300];
        snprintf(t, sizeof t, "contact force");
        if (s->n_runs > 1) snprintf(t, sizeof t, "%s: contact force", s->runs[r].label);
        ss_gp_fputq(g, t);
        fputs(", \\\n     ", g);
        file_arg(g, s->runs[r].dir, "contact.csv");
        fprintf(g, " skip 1 using 1:(abs(column(5)) > 0 ? abs(column(5)) : NaN) with lines lt %d dt 2 lw 1 title ",
                r + 1);
        snprintf(t, sizeof t, "|net buoyancy| = |buoyancy - weight| (the force at rest)");
        if (s->n_runs > 1) snprintf(t, sizeof t, "%s: |net buoyancy|", s->runs[r].label);
        ss_gp_fputq(g, t);
    }
    fputs("\nunset logscale y\nset format y '% h'\n"
          "set title 'depth of O and the obstacles (z down)'\nset ylabel 'm'\nset yrange [*:*] reverse\nplot ", g);
    for (int r = 0; r < s->n_runs; r++) {
        if (r) fputs(", \\\n     ", g);
        file_arg(g, s->runs[r].dir, "trajectory.csv");
        fprintf(g, " skip 1 using 1:4 with lines lt %d lw %.1f title ", r + 1, run_width(s, r));
        ss_gp_fputq(g, s->n_runs > 1 ? s->runs[r].label : "depth of O");
    }
    obstacle_lines(g, s->obstacle_depth_m);
    fputs("\nset yrange [*:*] noreverse\nunset multiplot\nset lmargin\nset rmargin\n", g);
}

ssStatus ss_plot_run_figures(const ssRunPlotSpec *s, const char *out_dir, ssError *err)
{
    char script[1300];
    snprintf(script, sizeof script, "%s/plots.gp", out_dir);
    FILE *g = fopen(script, "w");
    if (!g) return ss_error_set(err, SS_ERR_IO, "plots", "cannot write %s: %s", script, strerror(errno));
    fprintf(g, "# gnuplot script written by subsim; run: gnuplot plots.gp (in this directory)\n"
               "set datafile separator ','\nset grid\n"
               "set terminal pngcairo size 1600,1100 font 'Sans,10' noenhanced\n");
    palette(g);
    /* the seed paper's Fig. 13: the tanks */
    fputs("set output 'fig13_tanks.png'\n", g);
    title_cmd(g, "multiplot layout 2,3 title", s->title, "ballast tanks", s->description);
    fputs("set xlabel 't (s)'\n", g);
    panel(g, s, "tanks.csv", 4, "kg", "(a) water mass", 1);
    panel(g, s, "tanks.csv", 7, "m (body z, down)", "(b) VCG of the water", 1);
    panel(g, s, "tanks.csv", 8, "kg m^2", "(c) Ixx of the water (own)", 1);
    panel(g, s, "tanks.csv", 9, "kg m^2", "(d) Iyy of the water (own)", 1);
    panel(g, s, "tanks.csv", 10, "kg m^2", "(e) Izz of the water (own)", 1);
    panel(g, s, "tanks.csv", 5, "m (body x)", "(f) LCG of the water", 1);
    fputs("unset multiplot\n", g);
    /* the seed paper's Fig. 14: the motions */
    fputs("set output 'fig14_motions.png'\n", g);
    title_cmd(g, "multiplot layout 3,3 title", s->title, "motions", s->description);
    panel(g, s, "trajectory.csv", 8, "m/s", "(a) surge u", 0);
    panel(g, s, "trajectory.csv", 9, "m/s", "(b) sway v", 0);
    panel(g, s, "trajectory.csv", 10, "m/s", "(c) heave w (down +)", 0);
    panel(g, s, "trajectory.csv", 6, "deg", "(d) pitch", 0);
    panel(g, s, "trajectory.csv", 5, "deg", "(e) roll", 0);
    panel(g, s, "trajectory.csv", 7, "deg", "(f) yaw", 0);
    fputs("set yrange [*:*] reverse\n", g);
    panel(g, s, "trajectory.csv", 4, "m", "depth of O (z down)", 0);
    fputs("set yrange [*:*] noreverse\n", g);
    panel(g, s, "trajectory.csv", 14, "kg", "boat mass", 0);
    panel(g, s, "trajectory.csv", 19, "kg m^2", "boat Iyy about its CG", 0);
    fputs("unset multiplot\n", g);
    if (s->contact) contact_figure(g, s);
    const ssStatus st = gp_close(g, script, err);
    if (st != SS_OK) return st;
    const char *outs[3] = {"fig13_tanks.png", "fig14_motions.png", "contact.png"};
    return ss_gnuplot_run(out_dir, "plots.gp", outs, s->contact ? 3 : 2, err);
}

ssStatus ss_plot_runs(const ssPlotRun *runs, int n_runs, int n_tanks, const char *tank_names[], const char *out_dir,
                      const char *title, ssError *err)
{
    ssRunPlotSpec s;
    memset(&s, 0, sizeof s);
    s.runs = runs;
    s.n_runs = n_runs;
    s.n_tanks = n_tanks;
    s.tank_names = tank_names;
    s.title = title;
    s.obstacle_depth_m[0] = s.obstacle_depth_m[1] = NAN;
    return ss_plot_run_figures(&s, out_dir, err);
}

/* ---- comparison plots ---- */

static const char *const CMP_PNG[SS_COMPARE_PLOT_NQ + 1] = {"depth.png", "pitch.png", "roll.png", "yaw.png",
                                                            "surge.png", "contact_force.png"};
static const char *const CMP_YLAB[SS_COMPARE_PLOT_NQ] = {"depth of O, z (m)", "pitch (deg)", "roll (deg)",
                                                         "yaw (deg)", "surge speed u (m/s)"};
static const char *const CMP_DLAB[SS_COMPARE_PLOT_NQ] = {"|dz| (m)", "|d pitch| (deg)", "|d roll| (deg)",
                                                         "|d yaw| (deg)", "|d u| (m/s)"};
static const char *const CMP_WHAT[SS_COMPARE_PLOT_NQ] = {"depth", "pitch", "roll", "yaw", "surge speed"};

/* plotdata/diff-<i>.csv: t_s and the |differences| of run i (0 written as NaN: log axis). */
static int write_diffs(const ssComparePlotSpec *s, const char *out_dir, int *any_pos)
{
    char p[1400];
    snprintf(p, sizeof p, "%s/plotdata", out_dir);
    if (mkdir(p, 0777) != 0 && errno != EEXIST) return -1;
    for (int q = 0; q < SS_COMPARE_PLOT_NQ; q++) any_pos[q] = 0;
    for (int i = 0; i < s->n_runs; i++) {
        const ssComparePlotRun *r = &s->runs[i];
        if (!r->diff) continue;
        snprintf(p, sizeof p, "%s/plotdata/diff-%d.csv", out_dir, i);
        FILE *f = fopen(p, "w");
        if (!f) return -1;
        fputs("t_s,dz_m,dpitch_deg,droll_deg,dyaw_deg,du_mps\n", f);
        for (long k = 0; k < r->n; k++) {
            fprintf(f, "%.6f", r->t[k]);
            for (int q = 0; q < SS_COMPARE_PLOT_NQ; q++) {
                double d = r->diff[k * SS_COMPARE_PLOT_NQ + q];
                if (d > 0 && isfinite(d)) {
                    fprintf(f, ",%.6g", d);
                    any_pos[q] = 1;
                } else {
                    fputs(",NaN", f);
                }
            }
            fputc('\n', f);
        }
        if (fclose(f) != 0) return -1;
    }
    return 0;
}

/* Colour by pair, dash by dt; the first pairs drawn wider, so equal curves of two pairs both stay
 * visible (a wide line under a narrow one). */
static void run_style(FILE *g, const ssComparePlotRun *r)
{
    double lw = fmax(1.0, 4.0 - 0.7 * (double)r->pair);
    fprintf(g, " with lines lt %d dt %d lw %.1f title ", r->pair % N_COLOURS + 1, r->dash % 5 + 1, lw);
    ss_gp_fputq(g, r->label);
}

/* One quantity: the overlay on top, log |Δ| from the reference below (same colours, same x). */
static void cmp_quantity(FILE *g, const ssComparePlotSpec *s, int q, int any_pos)
{
    fprintf(g, "set output '%s'\n", CMP_PNG[q]);
    title_cmd(g, "multiplot layout 2,1 title", s->title, CMP_WHAT[q], s->description);
    fputs("set lmargin at screen 0.08\nset rmargin at screen 0.70\nset key at screen 0.72, graph 1 left top Left reverse vertical maxcols 1\n", g);
    fputs("set title 'every run over the reference'\nset xlabel ''\nset ylabel ", g);
    ss_gp_fputq(g, CMP_YLAB[q]);
    fputc('\n', g);
    if (q == 0) fputs("set yrange [*:*] reverse\n", g);
    fputs("plot ", g);
    file_arg(g, ".", s->ref_csv);
    fprintf(g, " skip 1 using 1:%d with lines lw 4 lc rgb '#000000' title ", q + 2);
    ss_gp_fputq(g, s->ref_label);
    for (int i = 0; i < s->n_runs; i++) {
        fputs(", \\\n     ", g);
        file_arg(g, ".", s->runs[i].csv);
        fprintf(g, " skip 1 using 1:%d", q + 2);
        run_style(g, &s->runs[i]);
    }
    if (q == 0 && s->contact) obstacle_lines(g, s->obstacle_depth_m);
    fputc('\n', g);
    if (q == 0) fputs("set yrange [*:*] noreverse\n", g);
    char t[200];
    snprintf(t, sizeof t, "difference from the %s, log axis (the same line per run)", s->diff_label);
    fputs("set title ", g);
    ss_gp_fputq(g, t);
    fputs("\nset xlabel 't (s)'\nset ylabel ", g);
    ss_gp_fputq(g, CMP_DLAB[q]);
    fputs("\nunset key\n", g);
    if (!any_pos) {
        fputs("set label 1 'every run equals the reference here (all differences 0)' at graph 0.5, graph 0.5 center\n"
              "set yrange [-1:1]\nplot 0 lc rgb '#999999' notitle\nunset label 1\nset yrange [*:*]\n", g);
    } else {
        fputs("set logscale y\nset format y '%.0e'\nplot ", g);
        int first = 1;
        for (int i = 0; i < s->n_runs; i++) {
            if (!s->runs[i].diff) continue;
            if (!first) fputs(", \\\n     ", g);
            first = 0;
            char f[64];
            snprintf(f, sizeof f, "plotdata/diff-%d.csv", i);
            file_arg(g, ".", f);
            fprintf(g, " skip 1 using 1:%d", q + 2);
            run_style(g, &s->runs[i]);
        }
        fputs("\nunset logscale y\nset format y '% h'\n", g);
    }
    fputs("unset multiplot\nset lmargin\nset rmargin\n", g);
}

static void cmp_contact_force(FILE *g, const ssComparePlotSpec *s)
{
    fprintf(g, "set output '%s'\n", CMP_PNG[SS_COMPARE_PLOT_NQ]);
    int zoom = isfinite(s->net_buoyancy_n) && s->net_buoyancy_n > 0;
    title_cmd(g, zoom ? "multiplot layout 2,1 title" : "multiplot layout 1,1 title", s->title,
              "contact force on the hull", s->description);
    fputs("set lmargin at screen 0.08\nset rmargin at screen 0.70\nset key at screen 0.72, graph 1 left top Left reverse vertical maxcols 1\nset xlabel 't (s)'\n", g);
    for (int pass = 0; pass < (zoom ? 2 : 1); pass++) {
        if (pass == 0)
            fputs("set title 'log axis: the impact and the resting force'\nset logscale y\nset format y '%g'\n"
                  "set ylabel 'N'\n", g);
        else
            fprintf(g, "unset logscale y\nset format y '%% h'\nset title 'zoom on the resting force'\n"
                       "set yrange [0:%.9g]\nunset key\n", 2.5 * s->net_buoyancy_n);
        fputs("plot ", g);
        file_arg(g, ".", s->ref_csv);
        fputs(" skip 1 using 1:(column(7) > 0 ? column(7) : NaN) with lines lw 4 lc rgb '#000000' title ", g);
        ss_gp_fputq(g, s->ref_label);
        for (int i = 0; i < s->n_runs; i++) {
            fputs(", \\\n     ", g);
            file_arg(g, ".", s->runs[i].csv);
            fputs(" skip 1 using 1:(column(7) > 0 ? column(7) : NaN)", g);
            run_style(g, &s->runs[i]);
        }
        if (zoom) fprintf(g, ", \\\n     %.9g with lines lc rgb '#5A3A1A' dt 2 lw 2 title 'net buoyancy (buoyancy - weight)'",
                          s->net_buoyancy_n);
        fputc('\n', g);
    }
    fputs("set yrange [*:*]\nunset logscale y\nset format y '% h'\nunset multiplot\nset lmargin\nset rmargin\n", g);
}

/* error_vs_dt.dat (one block per pair) and error_vs_dt.png with guide slopes of order 1, 2, 4
 * through the geometric centre of the points. */
static int cmp_error_vs_dt(FILE *g, const ssComparePlotSpec *s, const char *out_dir)
{
    char p[1400];
    snprintf(p, sizeof p, "%s/error_vs_dt.dat", out_dir);
    FILE *f = fopen(p, "w");
    if (!f) return -1;
    fputs("# dt_s max_abs_dz_m: one block per engine/integrator pair\n", f);
    int blocks[64], nb = 0, top = -1, ndts = 0;
    double sx = 0, xmin = INFINITY, xmax = -INFINITY, top_y = -INFINITY, dts[32];
    int np = 0;
    for (int k = 0; k < s->n_pairs && nb < 64; k++) {
        int any = 0;
        for (int i = 0; i < s->pairs[k].n; i++) {
            double dt = s->pairs[k].dt[i], e = s->pairs[k].err[i];
            if (!(e > 0) || !(dt > 0) || !isfinite(e)) continue;
            fprintf(f, "%.9g %.9g\n", dt, e);
            sx += log(dt);
            if (e > top_y) {
                top_y = e;
                top = k;
            }
            int seen = 0;
            for (int j = 0; j < ndts; j++) seen = seen || fabs(dts[j] - dt) <= 1e-12 * dt;
            if (!seen && ndts < 32) dts[ndts++] = dt;
            xmin = fmin(xmin, dt);
            xmax = fmax(xmax, dt);
            np++;
            any = 1;
        }
        if (any) {
            fputs("\n\n", f);
            blocks[nb++] = k;
        }
    }
    if (fclose(f) != 0) return -1;
    if (nb == 0) return 0;
    /* the guides pass 3x below the geometric centre of the largest-error pair's points */
    double x0 = exp(sx / np), y0 = 0.0;
    {
        double ly = 0.0;
        int m = 0;
        for (int i = 0; i < s->pairs[top].n; i++)
            if (s->pairs[top].err[i] > 0 && isfinite(s->pairs[top].err[i])) ly += log(s->pairs[top].err[i]), m++;
        y0 = exp(ly / (m > 0 ? m : 1)) / 3.0;
    }
    fputs("set output 'error_vs_dt.png'\nset datafile separator whitespace\nset logscale xy\n"
          "set format x '%g'\nset format y '%.0e'\nset xlabel 'dt (s)'\nset ylabel 'max |dz| (m)'\n"
          "set key at screen 0.72, graph 1 left top Left reverse vertical maxcols 1\nset lmargin at screen 0.08\nset rmargin at screen 0.70\n", g);
    if (xmax > xmin) fprintf(g, "set xrange [%.9g:%.9g]\n", xmin / 1.3, xmax * 1.3);
    else fprintf(g, "set xrange [%.9g:%.9g]\n", xmin / 2, xmin * 2);
    fputs("set xtics (", g);
    for (int j = 0; j < ndts; j++) fprintf(g, "%s%.9g", j ? ", " : "", dts[j]);
    fputs(")\n", g);
    char what[200];
    snprintf(what, sizeof what, "error against dt (%s)", s->diff_label);
    title_cmd(g, "title", s->title, what, s->description);
    fputs("plot ", g);
    for (int b = 0; b < nb; b++) {
        int k = blocks[b];
        fprintf(g, "%s'./error_vs_dt.dat' index %d using 1:2 with linespoints lt %d lw 1.5 pt %d ps %.1f title ",
                b ? ", \\\n     " : "", b, k % N_COLOURS + 1, MARKERS[k % N_MARKERS], MARKER_SIZE[k % N_MARKERS]);
        ss_gp_fputq(g, s->pairs[k].label);
    }
    static const int orders[3] = {1, 2, 4};
    static const int gdt[3] = {2, 3, 4};
    for (int o = 0; o < 3; o++)
        fprintf(g, ", \\\n     %.9g*(x/%.9g)**%d with lines lc rgb '#999999' dt %d lw 1 title 'slope %d (order %d)'", y0,
                x0, orders[o], gdt[o], orders[o], orders[o]);
    if (isfinite(s->floor_m) && s->floor_m > 0)
        fprintf(g, ", \\\n     %.9g with lines lc rgb '#000000' dt 3 lw 2 title 'ground truth accuracy x 3'", s->floor_m);
    fputs("\nset datafile separator ','\nunset logscale xy\nset xrange [*:*]\nset xtics autofreq\nset lmargin\n"
          "set rmargin\n", g);
    return 1;
}

ssStatus ss_plot_compare(const ssComparePlotSpec *s, const char *out_dir, ssError *err)
{
    int any_pos[SS_COMPARE_PLOT_NQ];
    if (write_diffs(s, out_dir, any_pos) != 0)
        return ss_error_set(err, SS_ERR_IO, "plots", "cannot write the plot data in %s/plotdata: %s", out_dir,
                            strerror(errno));
    char script[1300];
    snprintf(script, sizeof script, "%s/compare.gp", out_dir);
    FILE *g = fopen(script, "w");
    if (!g) return ss_error_set(err, SS_ERR_IO, "plots", "cannot write %s: %s", script, strerror(errno));
    fputs("# subsim compare: overlay, difference and error-vs-dt plots (run: gnuplot compare.gp, in this directory)\n"
          "set terminal pngcairo size 1300,900 font 'Sans,10' noenhanced\nset datafile separator ','\nset grid\n", g);
    palette(g);
    for (int q = 0; q < SS_COMPARE_PLOT_NQ; q++) cmp_quantity(g, s, q, any_pos[q]);
    if (s->contact) cmp_contact_force(g, s);
    int evd = cmp_error_vs_dt(g, s, out_dir);
    if (evd < 0) {
        fclose(g);
        return ss_error_set(err, SS_ERR_IO, "plots", "cannot write %s/error_vs_dt.dat: %s", out_dir, strerror(errno));
    }
    const ssStatus st = gp_close(g, script, err);
    if (st != SS_OK) return st;
    const char *outs[SS_COMPARE_PLOT_NQ + 2];
    int no = 0;
    for (int q = 0; q < SS_COMPARE_PLOT_NQ; q++) outs[no++] = CMP_PNG[q];
    if (s->contact) outs[no++] = CMP_PNG[SS_COMPARE_PLOT_NQ];
    if (evd > 0) outs[no++] = "error_vs_dt.png";
    return ss_gnuplot_run(out_dir, "compare.gp", outs, no, err);
}
