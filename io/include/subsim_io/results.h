/** @file
 * Result files of a run: a results directory that appears complete or not at all, the CSV
 * tables (trajectory.csv, tanks.csv); the plots are in subsim_io/plots.h (included). */
#ifndef SUBSIM_IO_RESULTS_H
#define SUBSIM_IO_RESULTS_H

#include <stdio.h>

#include "subsim/sim.h"
#include "subsim_io/plots.h"

#ifdef __cplusplus
extern "C" {
#endif

/** The longest results directory name accepted, bytes (a longer one is an error, never cut). */
#define SS_RESULTS_PATH_MAX 1023
/** The file that marks a directory as written by subsim: only such a directory is replaced by
 *  a later run into it (anything else needs SS_RESULTS_REPLACE_ANY, the CLI's --force). */
#define SS_RESULTS_MARKER ".subsim-results"
/** ss_results_begin_flags(): replace an existing file or directory that subsim did not write. */
#define SS_RESULTS_REPLACE_ANY 1u

/** A results directory written atomically: everything goes into `DIR.partial-PID` (which gets
 *  the SS_RESULTS_MARKER file first) and ss_results_commit() swaps it into place in one step (an
 *  existing `DIR` is replaced whole, never half-overwritten; concurrent commits into one `DIR`
 *  all succeed, the last one wins). An existing `DIR` that subsim did not write (unless empty), the current
 *  directory or one of its parents, `/`, and names ending in `.` or `..` are refused. After an
 *  interruption the partial directory stays, clearly named; the next ss_results_begin() on the
 *  same `DIR` removes the `DIR.partial-PID` and `DIR.old-PID` of processes that are gone.
 *  The functions below report errors as an ssStatus with an ssError (subsim/base.h). */
typedef struct ssResultsDir {
    /** the directory the results end up in (`DIR`), NUL-terminated */
    char final_dir[SS_RESULTS_PATH_MAX + 1];
    /** the directory written meanwhile (`DIR.partial-PID`), NUL-terminated */
    char partial_dir[SS_RESULTS_PATH_MAX + 77];
    /** SS_RESULTS_REPLACE_ANY or 0 */
    unsigned flags;
} ssResultsDir;

/** Whether final_dir may receive results: SS_OK when it does not exist, is empty or is a subsim
 *  results directory (or flags has SS_RESULTS_REPLACE_ANY and it is neither `/` nor the current
 *  directory or a parent of it); else SS_ERR_INVALID (the name refused, names over
 *  SS_RESULTS_PATH_MAX bytes too) or SS_ERR_IO (it cannot be examined), with err->field "out"
 *  and a message naming the directory. Called by ss_results_begin_flags(); a caller checks
 *  early with it before a long run. err may be NULL. */
ssStatus ss_results_check_target(const char *final_dir, unsigned flags, ssError *err);
/** 1 when dir holds the SS_RESULTS_MARKER file. */
int ss_results_is_marked(const char *dir);
/** Removes `DIR.partial-PID` and `DIR.old-PID` beside final_dir whose process no longer
 *  exists; returns how many were removed. */
int ss_results_clean_stale(const char *final_dir);
/** Creates the parent directories and the partial directory. SS_OK, or the error of
 *  ss_results_check_target(), or SS_ERR_IO (a directory could not be created), err->field
 *  "out". flags: 0 or SS_RESULTS_REPLACE_ANY. */
ssStatus ss_results_begin_flags(ssResultsDir *rd, const char *final_dir, unsigned flags, ssError *err);
/** ss_results_begin_flags() with flags 0. */
ssStatus ss_results_begin(ssResultsDir *rd, const char *final_dir, ssError *err);
/** Opens a file in the partial directory for writing (NULL if the path would be too long). */
FILE *ss_results_open(const ssResultsDir *rd, const char *name);
/** Full path of a file in the partial directory (empty if it does not fit). */
void ss_results_path(const ssResultsDir *rd, const char *name, char *out, size_t out_size);
/** Moves the partial directory into place. SS_OK, else SS_ERR_IO with err->field "out" and a
 *  message saying where the results are. */
ssStatus ss_results_commit(ssResultsDir *rd, ssError *err);
/** Removes the partial directory and its files. */
void ss_results_abort(ssResultsDir *rd);

/** Creates every missing directory of path (like mkdir -p). 0 on success, -1 with errno
 *  (ENAMETOOLONG over SS_RESULTS_PATH_MAX bytes). */
int ss_mkdirs(const char *path);
/** A directory name made from a scenario name: every byte other than ASCII letters, digits,
 *  underscore, hyphen, non-ASCII (UTF-8) and a dot after the first character becomes an
 *  underscore (so no slash, no leading dot, no "..": the name cannot leave results/);
 *  "scenario" for an empty name. */
int ss_results_dirname(const char *name, char *out, size_t out_size);

/** The trajectory.csv header (exactly the documented columns, then extras). */
void ss_write_trajectory_header(FILE *f);
/** One trajectory row at time t from the state and its loads. */
void ss_write_trajectory_row(FILE *f, double t, const double *x, const ssLoads *L);
/** The tanks.csv header (one row per tank and output time). */
void ss_write_tanks_header(FILE *f);
/** The tanks.csv rows at time t: each tank of sc with its water from the loads L. */
void ss_write_tanks_rows(FILE *f, double t, const ssScenario *sc, const ssLoads *L);
/** The contact.csv header of a contact run: t_s, contact_force_n (the obstacles' total normal
 *  force on the hull after the last step), penetration_m, points, net_buoyancy_n (buoyancy minus
 *  weight from the loads L at t). */
void ss_write_contact_header(FILE *f);
/** One contact.csv row. */
void ss_write_contact_row(FILE *f, double t, double force_n, double penetration_m, int points, const ssLoads *L);

#ifdef __cplusplus
}
#endif

#endif
