/** @file
 * Result files of a run: a results directory that appears complete or not at all, the CSV
 * tables (trajectory.csv, tanks.csv), summary.json and the plots (gnuplot, PNG). */
#ifndef SUBSIM_IO_RESULTS_H
#define SUBSIM_IO_RESULTS_H

#include <stdio.h>

#include "subsim/sim.h"

#ifdef __cplusplus
extern "C" {
#endif

/** A results directory written atomically: everything goes into `DIR.partial-PID` and
 *  ss_results_commit() swaps it into place (an existing `DIR` is replaced whole, never
 *  half-overwritten). After an interruption the partial directory stays, clearly named.
 *  Not thread-safe for one directory; the functions below report errors as -1 with a message. */
typedef struct ssResultsDir {
    /** the directory the results end up in (`DIR`), NUL-terminated */
    char final_dir[1024];
    /** the directory written meanwhile (`DIR.partial-PID`), NUL-terminated */
    char partial_dir[1100];
} ssResultsDir;

/** Creates the parent directories and the partial directory. 0 on success, else -1 with a
 *  message in msg. */
int ss_results_begin(ssResultsDir *rd, const char *final_dir, char *msg, size_t msg_size);
/** Opens a file in the partial directory for writing. */
FILE *ss_results_open(const ssResultsDir *rd, const char *name);
/** Full path of a file in the partial directory. */
void ss_results_path(const ssResultsDir *rd, const char *name, char *out, size_t out_size);
/** Moves the partial directory into place. 0 on success, else -1 with a message. */
int ss_results_commit(ssResultsDir *rd, char *msg, size_t msg_size);
/** Removes the partial directory and its files. */
void ss_results_abort(ssResultsDir *rd);

/** Creates every missing directory of path (like mkdir -p). 0 on success. */
int ss_mkdirs(const char *path);

/** The trajectory.csv header (exactly the documented columns, then extras). */
void ss_write_trajectory_header(FILE *f);
/** One trajectory row at time t from the state and its loads. */
void ss_write_trajectory_row(FILE *f, double t, const double *x, const ssLoads *L);
/** The tanks.csv header (one row per tank and output time). */
void ss_write_tanks_header(FILE *f);
/** The tanks.csv rows at time t: each tank of sc with its water from the loads L. */
void ss_write_tanks_rows(FILE *f, double t, const ssScenario *sc, const ssLoads *L);

/** One run's curves for the plots. */
typedef struct ssPlotRun {
    const char *label;          /**< legend, e.g. "condition 3" */
    const char *dir;            /**< directory holding trajectory.csv and tanks.csv */
} ssPlotRun;

/** Run directories are given relative to out_dir (e.g. "." or "../ref-c1"). Writes fig13_tanks.png (water mass, VCG, Ixx/Iyy/Izz of each tank vs time) and
 *  fig14_motions.png (surge, sway, heave, roll, pitch, yaw and depth vs time) into out_dir,
 *  overlaying all runs, with gnuplot. Returns 0, or -1 with a message (gnuplot missing or
 *  failed). The gnuplot script is kept beside the images (plots.gp). */
int ss_plot_runs(const ssPlotRun *runs, int n_runs, int n_tanks, const char *tank_names[],
                 const char *out_dir, const char *title, char *msg, size_t msg_size);

#ifdef __cplusplus
}
#endif

#endif
