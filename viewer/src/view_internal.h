/* Private to subsim_viewer: a run's data read back from its results directory, and the meshes
 * built from scene.json (one geometry source for the page and the glTF export). */
#ifndef SUBSIM_VIEW_INTERNAL_H
#define SUBSIM_VIEW_INTERNAL_H

#include <jansson.h>
#include <stddef.h>

#include "subsim/sim.h"

#define VW_MAX_BODIES 80
#define VW_MAX_TANKS 16

/* A run: samples at the trajectory's output times. */
typedef struct VwRun {
    long n;
    double *t, *x, *y, *z, *roll, *pitch, *yaw, *u, *v, *w; /* NED m, deg, body m/s */
    int n_tanks;
    char tank_name[VW_MAX_TANKS][32];
    double *tank_mass, *tank_level;  /* n * n_tanks (row-major by sample), NULL without tanks.csv */
    int n_bodies;
    char body_name[VW_MAX_BODIES][32];
    double *body_pose;               /* n * n_bodies * 7, NULL without bodies.csv */
    long n_contacts;                 /* rows of contacts.csv */
    long *contact_sample;            /* the sample index of each contact row */
    double *contact;                 /* n_contacts * 6: x y z fx fy fz, NED */
} VwRun;

/* Reads dir/trajectory (NULL: trajectory.csv, plus tanks.csv, bodies.csv, contacts.csv when
 * present). 0, or 2 with msg naming the file and line. */
int vw_run_load(VwRun *r, const char *dir, const char *trajectory, char *msg, size_t mn);
void vw_run_free(VwRun *r);

/* A triangle mesh in a part's own frame (FRD body axes for the hull parts and tanks, the body's
 * level-at-rest NED axes for floes and the buoy, NED for the world planes). */
typedef struct VwMesh {
    char name[48];
    int nv, ni;
    float *pos;      /* nv * 3 */
    unsigned *idx;   /* ni (triangles) */
} VwMesh;

/* Meshes of the scene: the hull parts (body, casing, sail, planes), one shell per tank, one per
 * body (floe, buoy). 0, or 2 for a malformed scene.json (msg). Free with vw_meshes_free. */
typedef struct VwMeshes {
    int n_hull;
    VwMesh hull[12];
    int n_tanks;
    VwMesh tank[VW_MAX_TANKS];
    double tank_pos[VW_MAX_TANKS][3], tank_rpy_deg[VW_MAX_TANKS][3]; /* placement in the body */
    int n_bodies;
    VwMesh body[VW_MAX_BODIES];
} VwMeshes;
int vw_meshes_build(const json_t *scene, VwMeshes *m, char *msg, size_t mn);
void vw_meshes_free(VwMeshes *m);

/* The scenario's scene.json as a JSON object (scene.c). */
json_t *vw_scene_json(const ssScenario *sc);
/* Loads a JSON file (2 with msg on error). */
json_t *vw_load_json(const char *path, char *msg, size_t mn);
/* Writes size bytes at data to path atomically (path.tmp-PID, renamed). 0 or 1 (msg). */
int vw_write_atomic(const char *path, const void *const *parts, const size_t *sizes, int nparts, char *msg, size_t mn);
/* The public functions' status from the internal result: 0 SS_OK, 2 (bad input) SS_ERR_INVALID,
 * else SS_ERR_IO; err->field "view", the message msg. */
ssStatus vw_status(int rc, const char *msg, ssError *err);

/* The embedded page sources (view_assets.c, generated at build time). */
extern const unsigned char vw_three_js[];
extern const size_t vw_three_js_size;
extern const unsigned char vw_orbit_js[];
extern const size_t vw_orbit_js_size;
extern const unsigned char vw_template_html[];
extern const size_t vw_template_html_size;
extern const int vw_have_three;

#endif
