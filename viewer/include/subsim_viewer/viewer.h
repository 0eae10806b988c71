/** @file
 * subsim_viewer: see a run. Beside the CLI (not in common/): it writes files and uses jansson.
 *
 *  - scene.json: the geometry of a scenario as the model has it (the hull's body-of-revolution
 *    profile stations from ss_hull_radius, casing, sail, X-stern planes, each tank's shape and
 *    placement, the sea surface, ice sheet, seabed, floes, the buoy and its tether), written
 *    beside trajectory.csv by `subsim run` (ss_view_write_scene).
 *  - bodies.csv / contacts.csv: per output sample the NED poses of the scene's other bodies
 *    (floes, buoy) and the contact points with the force on the hull (ss_view_bodies_*).
 *  - view.html: one self-contained page (three.js r111 from Debian's libjs-three inlined at
 *    build time; no network) playing one or several runs (ss_view_write_html).
 *  - an animated glTF 2.0 binary (.glb) of a run (ss_view_export_glb).
 *
 * Frames: every file holds NED world / FRD body coordinates (m, z down); the page and the glTF
 * map them to y-up axes in one place each (docs/viewer.md). All functions return 0 on success,
 * 2 for bad input (a missing or malformed file: msg names it, with the line) and 1 for an I/O
 * failure, with a message in msg. No global state. */
#ifndef SUBSIM_VIEWER_H
#define SUBSIM_VIEWER_H

#include <stddef.h>
#include <stdio.h>

#include "subsim/sim.h"

#ifdef __cplusplus
extern "C" {
#endif

/** 1 if three.js was found at build time and is embedded (view.html can be written), else 0. */
int ss_view_available(void);

/** Writes scene.json (format "subsim-scene/1") for the scenario to `path`. SS_OK, or
 *  SS_ERR_IO (err->field "view"; err may be NULL). */
ssStatus ss_view_write_scene(const ssScenario *sc, const char *path, ssError *err);

/** One run of a page: its results directory and a label (NULL: the directory's name).
 *  trajectory: the trajectory file inside dir (NULL: "trajectory.csv"; compare's runs/<run>.csv
 *  files, which hold t_s,z_m,pitch_deg,roll_deg,yaw_deg,u_mps only, are accepted too: the
 *  horizontal track is then dead-reckoned from u, pitch and yaw). tanks.csv, bodies.csv and
 *  contacts.csv are read from dir when present and trajectory is NULL. */
typedef struct ssViewRun {
    const char *dir;
    const char *label;
    const char *trajectory;
} ssViewRun;

/** Writes the page for runs[0..n-1] (n 1..16) to out_path (atomically: a temporary file
 *  renamed). The geometry comes from scene_json (NULL: runs[0].dir/scene.json). SS_OK;
 *  SS_ERR_INVALID for bad input (n out of range, a malformed scene.json or CSV file: the message
 *  names the file and line), SS_ERR_UNSUPPORTED when three.js was not available at build time,
 *  SS_ERR_IO when a file cannot be read or written; err->field "view" (err may be NULL). */
ssStatus ss_view_write_html(const ssViewRun *runs, int n, const char *scene_json, const char *out_path, ssError *err);

/** Writes the run in `dir` (trajectory.csv, scene.json, bodies.csv if present) as an animated
 *  glTF 2.0 binary to out_path (atomically). SS_OK, SS_ERR_INVALID (bad input files, named with
 *  their line) or SS_ERR_IO; err->field "view" (err may be NULL). */
ssStatus ss_view_export_glb(const char *dir, const char *out_path, ssError *err);

/** bodies.csv: t_s,body,name,x_m,y_m,z_m,qw,qx,qy,qz (NED position of the body's centre and the
 *  quaternion of its rotation from its level-at-rest axes to NED). */
void ss_view_bodies_header(FILE *f);
/** One row per body: pose[i] = x, y, z, qw, qx, qy, qz. names[i] e.g. "floe0", "buoy". */
void ss_view_bodies_rows(FILE *f, double t, int n, const char *const *names, const double (*pose)[7]);
/** contacts.csv: t_s,x_m,y_m,z_m,fx_n,fy_n,fz_n (NED contact point, force on the hull, NED). */
void ss_view_contacts_header(FILE *f);
/** One row per contact point: pf[i] = x, y, z, fx, fy, fz. */
void ss_view_contacts_rows(FILE *f, double t, int n, const double (*pf)[6]);

#ifdef __cplusplus
}
#endif

#endif /* SUBSIM_VIEWER_H */
