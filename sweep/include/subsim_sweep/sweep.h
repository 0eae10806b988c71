/** @file
 * Parameter sweeps ("subsim-sweep/1" files): the sweep file, its expansion into a run plan
 * (grid x zip x samples), the resolution of one run into a scenario with a hash, and the
 * execution of the plan over local workers and MPI ranks with results written complete or not
 * at all (docs/sweep.md).
 *
 * The run of ONE resolved case goes through one function pointer (ssSweepRunFn): the sweep
 * knows nothing of engines; the caller (the CLI) wires it to its runner. Nothing here keeps
 * global state; an ssSweep is immutable after loading and may be shared between threads.
 */
#ifndef SUBSIM_SWEEP_SWEEP_H
#define SUBSIM_SWEEP_SWEEP_H

#include <signal.h>
#include <stddef.h>

#include "subsim/sim.h"

#ifdef __cplusplus
extern "C" {
#endif

/** The format string every sweep file gives as its `format:` key. */
#define SS_SWEEP_FORMAT "subsim-sweep/1"
/** At most this many runs in one sweep, parameters, metrics per run. */
#define SS_SWEEP_MAX_RUNS 1000000
#define SS_SWEEP_MAX_PARAMS 32
#define SS_SWEEP_MAX_METRICS 64

/** Error of the sweep functions: the complete message names the file and line. */
typedef struct ssSweepError {
    ssStatus status;     /**< same as the return value */
    int line, column;    /**< 1-based position in the sweep file; 0 = not tied to one */
    char message[1024];  /**< e.g. "tank.yaml:7:5: grid.dt: expected a list of values, got 0.1" */
} ssSweepError;

/** A parsed, validated and expanded sweep (immutable). */
typedef struct ssSweep ssSweep;

/** Checks of the caller's, run at load time so that a bad value is a file:line error. */
typedef struct ssSweepLoadOptions {
    /** metric names a run can report (NULL-terminated; NULL: not checked) */
    const char *const *known_metrics;
    /** the default metrics when the file gives none (NULL-terminated; NULL: all reported) */
    const char *const *default_metrics;
    /** 0 if the engine / integrator pair can run in this build (integrator may be NULL), else
     *  nonzero with a message in msg; NULL: not checked */
    int (*check_engine)(void *user, const char *engine, const char *integrator, char *msg, size_t n);
    void *user;
} ssSweepLoadOptions;

/** Loads a sweep file and the scenario it names (relative to the sweep file). SS_ERR_INVALID
 *  with a file:line message for a bad file. *out is NULL on failure. */
ssStatus ss_sweep_load_file(const char *path, const ssSweepLoadOptions *opt, ssSweep **out,
                            ssSweepError *err);
/** The same from texts already read (MPI: read once on rank 0 and broadcast). scenario_path
 *  is the scenario's path as resolved (for messages and the results). */
ssStatus ss_sweep_load_texts(const char *sweep_text, size_t sweep_len, const char *sweep_path,
                             const char *scenario_text, size_t scenario_len,
                             const char *scenario_path, const ssSweepLoadOptions *opt,
                             ssSweep **out, ssSweepError *err);
/** Reads a sweep file and the scenario it names, without validating (for ss_sweep_load_texts).
 *  Returns malloc'ed texts (free them); SS_ERR_INVALID with a message on failure. */
ssStatus ss_sweep_read_texts(const char *path, char **sweep_text, size_t *sweep_len,
                             char **scenario_text, size_t *scenario_len, char *scenario_path,
                             size_t scenario_path_size, ssSweepError *err);
void ss_sweep_destroy(ssSweep *sw);

/** The sweep's name, number of runs, parameters (as written in the file, e.g. "condition",
 *  "boat.tanks[0].position_m[0]") and metrics (the file's list, or the default). */
const char *ss_sweep_name(const ssSweep *sw);
int ss_sweep_run_count(const ssSweep *sw);
int ss_sweep_param_count(const ssSweep *sw);
const char *ss_sweep_param_name(const ssSweep *sw, int p);
/** The value of parameter p in run r as YAML flow text ("0.6", "[0.6, 0, 0.06]", "ode"). */
const char *ss_sweep_param_value(const ssSweep *sw, int run, int p);

/** One resolved run. */
typedef struct ssSweepCase {
    int run;                    /**< 0-based run index */
    const ssScenario *scenario; /**< the resolved scenario (every override applied, checked) */
    const char *engine;         /**< "ref", "ode", "bullet" */
    const char *integrator;     /**< NULL: the engine's default (ref: the scenario's) */
    const char *run_dir;        /**< the run directory DIR/runs/NNNN: summary.json goes there */
    int keep_trajectories;      /**< 1: keep trajectory.csv and tanks.csv in run_dir */
} ssSweepCase;

/** What a run reports: named numbers (NaN: no value, e.g. time_to_surface_s of a boat that
 *  never surfaced). */
typedef struct ssSweepMetrics {
    int n;
    char name[SS_SWEEP_MAX_METRICS][64];
    double value[SS_SWEEP_MAX_METRICS];
} ssSweepMetrics;

/** Runs one resolved case, writes c->run_dir/summary.json (atomically) and fills *out.
 *  SS_OK: ok; SS_ERR_NUMERIC: the run failed numerically (a "failed" row with err->message,
 *  out still filled as far as known); SS_ERR_INVALID: the case is bad input (a "bad_input"
 *  row); SS_ERR_UNSUPPORTED: interrupted (the sweep stops, the run is redone on --resume);
 *  any other status is a failed row. Called from one thread per process at a time. */
typedef ssStatus (*ssSweepRunFn)(void *user, const ssSweepCase *c, ssSweepMetrics *out, ssError *err);

/** Fills *out with every number (and null, as NaN) at the top level of a summary.json file.
 *  0 on success, -1 if the file cannot be read. (For ssSweepRunFn implementations.) */
int ss_sweep_metrics_from_summary(const char *summary_json_path, ssSweepMetrics *out);

/** The parallel setting: local workers, and MPI when launched by mpirun / srun. */
typedef struct ssSweepComm {
    int rank, size;   /**< MPI rank and size (0 and 1 without MPI) */
    int mpi;          /**< 1 when MPI was initialised (launched with more than one rank) */
} ssSweepComm;

/** MPI when built with it and launched by a launcher with more than one rank (OpenMPI,
 *  MPICH/PMI or Slurm environment); otherwise a single process (no MPI_Init). */
void ss_sweep_comm_init(ssSweepComm *comm, int *argc, char ***argv);
void ss_sweep_comm_finalize(ssSweepComm *comm);
/** 1 if this build has MPI. */
int ss_sweep_have_mpi(void);
/** Rank 0 buffer to every rank (MPI): buf and len in on rank 0, malloc-ed out elsewhere. 0 ok. */
int ss_sweep_comm_bcast(const ssSweepComm *comm, char **buf, size_t *len);
/** The smallest of the ranks' codes on every rank (MPI; else the code itself). */
int ss_sweep_comm_agree(const ssSweepComm *comm, int code);

typedef struct ssSweepExecOptions {
    const char *out_dir;        /**< DIR: written as DIR.partial, renamed when complete */
    int jobs;                   /**< local workers: 1 = a thread, N > 1 = N forked processes */
    int resume;                 /**< reuse the complete runs of DIR.partial or DIR */
    int keep_trajectories;
    int plots;                  /**< gnuplot PNGs of each metric against each parameter */
    int quiet;                  /**< no progress at all */
    int progress_tty;           /**< 1: a bar redrawn in place (a terminal); 0: one line / 10 % */
    ssSweepRunFn run;
    void *user;
    volatile sig_atomic_t *stop; /**< set (by a signal handler) to stop: exit code 130 */
    const char *sweep_path;     /**< for the results */
} ssSweepExecOptions;

/** What an execution did. */
typedef struct ssSweepStats {
    int runs, ok, failed, bad_input, reused, executed;
    double wall_s;              /**< the whole execution */
    double run_wall_s;          /**< sum of the executed runs' wall times */
    double writer_s;            /**< rank 0's time receiving and recording results + final files */
} ssSweepStats;

/** Executes the plan (on every rank; rank 0 coordinates and writes the sweep's files). SS_OK:
 *  every run recorded (failed runs are rows); SS_ERR_IO: an I/O failure; SS_ERR_INVALID: bad
 *  usage; SS_ERR_INTERRUPTED: stopped by opt->stop (DIR.partial stays for --resume). err->field
 *  "sweep" and a message (err may be NULL); ss_run_exit_code() gives the CLI's exit code. */
ssStatus ss_sweep_execute(const ssSweep *sw, const ssSweepComm *comm, const ssSweepExecOptions *opt,
                          ssSweepStats *stats, ssError *err);

#ifdef __cplusplus
}
#endif

#endif
