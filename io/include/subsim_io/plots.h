/** @file
 * Plots of runs and comparisons (PNG through gnuplot), and the safe way to start gnuplot.
 *
 * Nothing a user wrote ever becomes gnuplot code or reaches a shell: gnuplot is started with
 * an argument vector (fork + execvp, the working directory set in the child), and every string
 * that goes into a script (titles, descriptions, tank names, labels, file names) is written as
 * single-quoted gnuplot strings (ss_gp_quote), in which gnuplot substitutes nothing (no
 * backquoted command, no `@` macro), each `'` joined in as the double-quoted string "'"; file names are always relative to the script's directory
 * and start with `./` (never `<`, gnuplot's pipe). A plot counts as written only when gnuplot
 * exits 0 and every PNG it was to write is complete (signature and final IEND chunk): a disk
 * that fills up while plotting is a failure, and the incomplete PNGs are removed. */
#ifndef SUBSIM_IO_PLOTS_H
#define SUBSIM_IO_PLOTS_H

#include <stddef.h>
#include <stdio.h>

#include "subsim/base.h"

#ifdef __cplusplus
extern "C" {
#endif

/** s as a gnuplot string expression of single-quoted strings, quotes included, into out: each
 *  `'` as `'."'".'` (gnuplot's doubled-quote escape misparses at the start of a string), control
 *  characters (newline, tab, ...) as spaces; cut at out_size (at a UTF-8 character boundary,
 *  still closed). Returns 0, or -1 when it was cut. */
int ss_gp_quote(const char *s, char *out, size_t out_size);
/** Writes s to f as ss_gp_quote() does (any length). */
void ss_gp_fputq(FILE *f, const char *s);

/** Runs `gnuplot SCRIPT` with dir as its working directory (no shell), stdout discarded,
 *  stderr into dir/gnuplot.log (removed on success), then checks that each of the n_outputs
 *  PNG files (names relative to dir) is complete. SS_OK; else SS_ERR_IO with err->field "plots"
 *  and a message (gnuplot missing, killed, failed with its first error line, or an incomplete
 *  PNG, which is removed). err may be NULL. */
ssStatus ss_gnuplot_run(const char *dir, const char *script, const char *const *outputs, int n_outputs,
                        ssError *err);

/** 1 when the file is a complete PNG (its signature, and an IEND chunk at its end). */
int ss_png_complete(const char *path);

/** One run's curves for the run plots. */
typedef struct ssPlotRun {
    const char *label;          /**< legend, e.g. "condition 3" */
    const char *dir;            /**< directory holding trajectory.csv and tanks.csv (and
                                     contact.csv for a contact run), relative to the output
                                     directory, e.g. "." or "../ref-c1" */
} ssPlotRun;

/** What the run plots show. */
typedef struct ssRunPlotSpec {
    const ssPlotRun *runs;      /**< the runs overlaid (colour per run) */
    int n_runs;                 /**< number of runs */
    int n_tanks;                /**< tanks per run (rows per output time in tanks.csv) */
    const char *const *tank_names; /**< the scenario's tank names (NULL: "tank 1", ...) */
    const char *title;          /**< the scenario's name, e.g. "bb2_emergency_rise, conditions 1-3" */
    const char *description;    /**< the scenario's description (NULL or "": none) */
    int contact;                /**< 1: each run directory has contact.csv; adds contact.png */
    double obstacle_depth_m[2]; /**< world depth of the ice underside and of the seabed, NaN where none */
} ssRunPlotSpec;

/** Writes plots.gp and runs it in out_dir: fig13_tanks.png (water mass, VCG, LCG, Ixx, Iyy,
 *  Izz of each tank, legends with the scenario's tank names), fig14_motions.png (surge, sway,
 *  heave, roll, pitch, yaw, depth, mass, Iyy), and for a contact run contact.png (the contact
 *  force on a log axis with the net buoyancy, and the depth of O beside the obstacles'). A single
 *  run gets no legend of one entry. SS_OK, or SS_ERR_IO (err->field "plots") with a message. */
ssStatus ss_plot_run_figures(const ssRunPlotSpec *spec, const char *out_dir, ssError *err);

/** ss_plot_run_figures() of free runs, without a description (the earlier API). */
ssStatus ss_plot_runs(const ssPlotRun *runs, int n_runs, int n_tanks, const char *tank_names[], const char *out_dir,
                      const char *title, ssError *err);

/** One run of a comparison. */
typedef struct ssComparePlotRun {
    const char *csv;            /**< its samples, relative to the output directory: columns t_s,
                                     z_m, pitch_deg, roll_deg, yaw_deg, u_mps[, contact_force_n] */
    int pair;                   /**< index of its engine/integrator pair: colour (overlays) and
                                     marker (error vs dt), the same in every plot */
    int dash;                   /**< 0 for the pair's finest dt, 1, 2, ... coarser: dash type */
    const char *label;          /**< legend, e.g. "ode dworldstep dt=0.001" */
    long n;                     /**< samples with a difference from the reference */
    const double *t;            /**< their times, s */
    const double *diff;         /**< n x SS_COMPARE_PLOT_NQ |differences| (row-major), NULL: none */
} ssComparePlotRun;

/** The quantities of a comparison: depth, pitch, roll, yaw, surge (columns 2..6). */
#define SS_COMPARE_PLOT_NQ 5

/** The error of one engine/integrator pair against dt. */
typedef struct ssComparePlotPair {
    const char *label;          /**< e.g. "ode dworldstep" */
    int n;                      /**< number of points */
    const double *dt;           /**< n time steps, s */
    const double *err;          /**< n errors max |dz|, m (> 0) */
} ssComparePlotPair;

/** What the comparison plots show. */
typedef struct ssComparePlotSpec {
    const char *title;          /**< the scenario's name and condition */
    const char *description;    /**< the scenario's description (NULL: none) */
    const char *ref_csv;        /**< the reference's samples (ground truth or baseline) */
    const char *ref_label;      /**< its legend */
    const char *diff_label;     /**< "ground truth" or "baseline": what |Δ| is taken from */
    const ssComparePlotRun *runs;   /**< the runs (the reference not among them) */
    int n_runs;                     /**< number of runs */
    const ssComparePlotPair *pairs; /**< the engine/integrator pairs, indexed by ssComparePlotRun.pair */
    int n_pairs;                    /**< number of pairs */
    int contact;                /**< 1: contact_force.png and the obstacle lines on depth.png */
    double net_buoyancy_n;      /**< drawn on contact_force.png (NaN: none) */
    double obstacle_depth_m[2]; /**< world depth of the ice underside and the seabed, NaN where none */
    double floor_m;             /**< error_vs_dt.png: 3 x the ground truth's own error estimate, m
                                     (a line: errors below it are not meaningful; NaN: none) */
} ssComparePlotSpec;

/** Writes error_vs_dt.dat, plotdata/, compare.gp and runs it in out_dir: depth.png, pitch.png,
 *  roll.png, yaw.png, surge.png (each: the runs over the reference, and beside it log |Δ| from
 *  the reference against t per run), contact_force.png (contact: log axis, net buoyancy line),
 *  error_vs_dt.png (max |Δz| against dt, log axes, a marker per pair, guide slopes of order 1, 2
 *  and 4, the ground truth's accuracy floor). SS_OK, or SS_ERR_IO (err->field "plots"). */
ssStatus ss_plot_compare(const ssComparePlotSpec *spec, const char *out_dir, ssError *err);

#ifdef __cplusplus
}
#endif

#endif
